# The command-line program `demcal` (subcommands in apps/*.cpp).
add_executable(demcal demcal.cpp run_command.cpp mohr_coulomb_command.cpp biaxial_command.cpp biaxial_options.cpp figure_script.cpp
  calibrate_command.cpp calibrate_options.cpp analyze_command.cpp analyze_options.cpp basal_friction_command.cpp critical_taper_command.cpp
  lab_command.cpp lab_options.cpp
  sensitivity_command.cpp shortening_command.cpp wait_policy.cpp)
target_link_libraries(demcal PRIVATE demcal_calibration demcal_experiments CLI11::CLI11)
target_include_directories(demcal PRIVATE ${CMAKE_BINARY_DIR}/generated)
# `demcal run --help` prints where the scene format is documented.
target_compile_definitions(demcal PRIVATE DEMCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
