# The reduced build (top-level option DEMCAL_SOLVER_ONLY): the DEM core and its physics tests
# (tests/test_physics_*.cpp, which use solver/ alone), without the scene runner, the
# experiments, the calibration and the program. CI builds it with DEMCAL_SANITIZE=ON and runs
# it (.ci/run), where the full sanitized build would take too long.
find_package(Catch2 2 REQUIRED)
file(GLOB DEMCAL_SOLVER_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_physics_*.cpp)
add_executable(demcal_solver_tests ${CMAKE_SOURCE_DIR}/tests/test_main.cpp ${DEMCAL_SOLVER_TEST_SOURCES})
target_link_libraries(demcal_solver_tests PRIVATE demcal_solver Catch2::Catch2)
target_include_directories(demcal_solver_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(demcal_solver_tests PRIVATE DEMCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME solver_unit COMMAND demcal_solver_tests "~[slow]" --order decl)
set_tests_properties(solver_unit PROPERTIES ENVIRONMENT "DEMCAL_SHARED_DIR=${DEMCAL_SHARED_DIR}")
