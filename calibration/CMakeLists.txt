# Calibration: Mohr-Coulomb envelopes from failure states (mohr_coulomb.h) and their input files
# (peaks_csv.h); later parameter spaces, objectives and the NLopt/Ceres drivers.
add_library(demcal_calibration STATIC
  mohr_coulomb.cpp
  peaks_csv.cpp
)
target_include_directories(demcal_calibration
  PUBLIC ${CMAKE_SOURCE_DIR}
  PRIVATE ${FCCP_INCLUDE_DIR})
target_link_libraries(demcal_calibration
  PUBLIC demcal_solver Eigen3::Eigen nlohmann_json::nlohmann_json)
