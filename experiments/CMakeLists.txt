# Scene builders and test protocols (see README). Filled by the scene runner.
add_library(demcal_experiments INTERFACE)
target_link_libraries(demcal_experiments INTERFACE demcal_solver)
