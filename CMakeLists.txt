cmake_minimum_required(VERSION 3.25)
project(demcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Same binary, same results: no fused multiply-add contraction decided by the optimiser, no
# fast-math. (Results are bitwise reproducible for any thread count on one build.)
# -Wno-missing-field-initializers: aggregates such as Group{"name"} rely on default member
# initializers for the fields they omit, which is well defined.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers -ffp-contract=off)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(DEMCAL_BUILD_TESTS "Build the Catch2 test suite" ON)
# AddressSanitizer and UndefinedBehaviorSanitizer for every target (a separate build folder:
# cmake -B build-asan -DDEMCAL_SANITIZE=ON; README "Development notes"). Off by default: it
# costs 2-3x in speed. UBSan stops at the first finding, so a test run fails on any.
option(DEMCAL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(DEMCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Open MPI (Debian libopenmpi-dev) spreads the evaluations of a calibration over ranks
# (calibration/mpi_runner.h). Without it demcal builds and runs on the local cores only.
option(DEMCAL_WITH_MPI "Distribute calibration evaluations over MPI ranks" ON)
if(DEMCAL_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    message(WARNING "MPI not found: building without it (apt-get install libopenmpi-dev)")
    set(DEMCAL_WITH_MPI OFF)
  endif()
endif()
find_path(FCCP_INCLUDE_DIR libfccp/csv.h REQUIRED)

set(DEMCAL_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Location of the shared reference data")
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/demcal_version.h @ONLY)

# Only the DEM core and its physics tests (tests/solver_only): the reduced build that CI runs
# under the sanitizers.
option(DEMCAL_SOLVER_ONLY "Build only solver/ and its physics tests" OFF)
if(DEMCAL_SOLVER_ONLY)
  add_subdirectory(solver)
  enable_testing()
  add_subdirectory(tests/solver_only)
  return()
endif()

add_subdirectory(solver)
add_subdirectory(experiments)
add_subdirectory(calibration)
add_subdirectory(apps)
# The Python module (apps/python, docs/python.md): on when pybind11 and the Python headers
# are found. Its extension links the static libraries, so they are position independent.
option(DEMCAL_PYTHON "Build the Python module demcal (needs python3-pybind11, python3-dev)" ON)
if(DEMCAL_PYTHON)
  add_subdirectory(apps/python)
endif()
if(DEMCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_dependencies(demcal_tests demcal)  # the scene tests run the built binary (DEMCAL_BINARY)
endif()
