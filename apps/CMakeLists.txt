add_executable(smoke smoke.cpp)
target_link_libraries(smoke PRIVATE demcal_solver)
