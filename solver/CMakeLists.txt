# The DEM core. Depends on OpenMP only (Eigen where a routine needs linear algebra).
add_library(demcal_solver
  bond.cpp
  material.cpp
  world.cpp
  world_checkpoint.cpp
)
target_include_directories(demcal_solver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(demcal_solver PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen)
# The step kernels compiled for the building machine's instruction set (AVX2 and its wider
# loads on the machines here: +8 % on the compress benchmark). Results are bitwise those of
# the portable build: -ffp-contract=off (top-level CMakeLists.txt) forbids fused multiply-adds,
# the kernels have no reductions the compiler could reorder, and libm picks its code path at run
# time either way (checked with reports/bench/bitwise_paper_scenes.sh). Turn off for a binary
# that must run on older processors than the one that built it.
option(DEMCAL_NATIVE "Compile the DEM core with -march=native" ON)
if(DEMCAL_NATIVE)
  target_compile_options(demcal_solver PRIVATE -march=native)
endif()
