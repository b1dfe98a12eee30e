# The Python module `demcal` (docs/python.md): pybind11 bindings over the same libraries as
# the command line. Built into <build>/python/demcal; import it from the build tree with
#   PYTHONPATH=<build>/python python3 -c "import demcal"
# On by default when pybind11 (Debian python3-pybind11) and the Python headers (python3-dev)
# are found; -DDEMCAL_PYTHON=OFF leaves it out.
# Debian's python3 (the one with python3-numpy, python3-pytest and python3-pybind11), not a
# python3 that another tool put first on PATH; -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "demcal Python module: off (needs python3-dev and python3-pybind11)")
  return()
endif()

# The extension links the static libraries: they must be position independent (-fPIC; the
# arithmetic, and so every result, is the same as with Debian's default -fPIE).
set_target_properties(demcal_solver demcal_experiments demcal_calibration PROPERTIES
                      POSITION_INDEPENDENT_CODE ON)
set(DEMCAL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/demcal)
pybind11_add_module(demcal_python MODULE module.cpp py_material.cpp py_scene.cpp py_biaxial.cpp py_objective.cpp
                    py_analysis.cpp py_shortening.cpp py_lab.cpp py_campaign.cpp
                    ../biaxial_options.cpp ../analyze_options.cpp ../lab_options.cpp
                    ../calibrate_options.cpp)
set_target_properties(demcal_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${DEMCAL_PYTHON_DIR})
target_link_libraries(demcal_python PRIVATE demcal_calibration demcal_experiments)
target_include_directories(demcal_python PRIVATE ${CMAKE_BINARY_DIR}/generated ${CMAKE_SOURCE_DIR}/apps)
# The pure-Python part of the package, copied beside the extension whenever it changes (a
# build after an edit of __init__.py alone updates the build tree too).
add_custom_command(OUTPUT ${DEMCAL_PYTHON_DIR}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/demcal/__init__.py
          ${DEMCAL_PYTHON_DIR}/__init__.py
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/demcal/__init__.py
  COMMENT "demcal Python package: __init__.py")
add_custom_target(demcal_python_package ALL DEPENDS ${DEMCAL_PYTHON_DIR}/__init__.py)
add_dependencies(demcal_python demcal_python_package)
# `cmake --install`: into Python's site-packages of the install prefix.
set(DEMCAL_PYTHON_INSTALL_DIR lib/python3/dist-packages/demcal CACHE STRING
    "Install folder of the Python package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS demcal_python LIBRARY DESTINATION ${DEMCAL_PYTHON_INSTALL_DIR})
install(FILES demcal/__init__.py DESTINATION ${DEMCAL_PYTHON_INSTALL_DIR})
set(DEMCAL_PYTHON_BUILT ON PARENT_SCOPE)
set(DEMCAL_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
