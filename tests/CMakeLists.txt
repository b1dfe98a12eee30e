# Catch2 v2 test suite. Every tests/test_*.cpp is compiled into one executable.
# Test cases tagged [slow] (end-to-end checks, large scenes) form their own CTest entry with the
# label "slow", so a developer can skip them locally with `ctest -LE slow`; CI runs them.
find_package(Catch2 2 REQUIRED)
file(GLOB DEMCAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(demcal_tests test_main.cpp ${DEMCAL_TEST_SOURCES})
target_link_libraries(demcal_tests PRIVATE demcal_calibration demcal_experiments Catch2::Catch2)
target_include_directories(demcal_tests PRIVATE ${CMAKE_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(demcal_tests PRIVATE
  DEMCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  DEMCAL_BINARY="$<TARGET_FILE:demcal>")

add_test(NAME unit COMMAND demcal_tests "~[slow]" --order decl)
add_test(NAME slow COMMAND demcal_tests "[slow]" --order decl)
set_tests_properties(slow PROPERTIES LABELS slow)
set_tests_properties(unit slow PROPERTIES ENVIRONMENT "DEMCAL_SHARED_DIR=${DEMCAL_SHARED_DIR}")

# tests/test_lab_repose.cpp runs the `demcal repose` command in-process (its parser and runner,
# apps/lab_command.h): the command's sources are compiled into the tests as well.
target_sources(demcal_tests PRIVATE ${CMAKE_SOURCE_DIR}/apps/lab_command.cpp ${CMAKE_SOURCE_DIR}/apps/lab_options.cpp
               ${CMAKE_SOURCE_DIR}/apps/figure_script.cpp)
target_link_libraries(demcal_tests PRIVATE CLI11::CLI11)

# The Python module's tests (tests/python, pytest): each binding against the command's output
# on small cases. Only when the module is built (apps/python).
if(DEMCAL_PYTHON_BUILT)
  add_test(NAME python COMMAND ${DEMCAL_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;DEMCAL_BINARY=$<TARGET_FILE:demcal>;DEMCAL_SOURCE_DIR=${CMAKE_SOURCE_DIR};OMP_WAIT_POLICY=PASSIVE")
  add_dependencies(demcal_tests demcal_python)
endif()
