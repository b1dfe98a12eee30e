# The DEM core. Depends on OpenMP only (Eigen where a routine needs linear algebra).
add_library(demcal_solver
  bond.cpp
  material.cpp
  world.cpp
  world_checkpoint.cpp
)
target_include_directories(demcal_solver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(demcal_solver PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
