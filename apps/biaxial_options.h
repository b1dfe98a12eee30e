// The arguments of `demcal biaxial` (biaxial_command.h) and the suite options they give:
// one translation for the command line and the Python module (apps/python, demcal.biaxial),
// so both run the same suite from the same arguments.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "calibration/biaxial_suite.h"
#include "experiments/material/dem_material.h"

namespace demcal::cli {

struct BiaxialArguments {
  std::string material;
  std::string out;                    ///< empty = out/biaxial_<material name>
  std::vector<double> pressures_mpa = {10.0, 20.0, 40.0, 60.0, 80.0};  ///< the paper's
  double width = std::nan("");       ///< specimen width [m]; NaN: the profile's
  double height = std::nan("");      ///< specimen height [m]; NaN: the profile's
  uint64_t seed = 1;                  ///< first specimen seed
  int seeds = 1;                      ///< number of specimen seeds (seed, seed + 1, ...)
  double compaction_mpa = std::nan("");  ///< specimen compaction stress [MPa]; NaN: the
                                         ///< material's [laboratory] value, else 2 MPa
  std::string profile = "paper";      ///< calibration/biaxial_suite.h SuiteProfile
  // NaN: the profile's value.
  double strain_rate = std::nan("");  ///< [1/s]
  double max_strain = std::nan("");   ///< [-]
  double post_peak_stop = std::nan("");  ///< fraction of the peak [-]; 0 = off
  double wall_friction = 0.0;         ///< [-]
  double gravity = 0.0;               ///< along -y [m/s^2]
  double preparation_friction = 0.0;  ///< particle friction of the specimen preparation [-]
  int dt_retries = 2;                 ///< BiaxialOptions::dt_retries
  bool bond_after_confinement = false;
  int threads = 1;                    ///< per test
  double dt = std::nan("");           ///< time step [s] of the tests; NaN: the material's
                                      ///< [laboratory] time step, else 0.05 s (the specimen keeps its own)
  int averaging_steps = 0;            ///< window of the peak and servo means [steps]; 0: 100
  std::string boundary = "rigid";
  double membrane_stiffness = std::nan("");  ///< chain springs k_c / (sigma_3 t) [-]; NaN: 20
  std::string membrane_ends = "free";        ///< "free" (in x) or "clamped" (to the platens during the loading)
  int jobs = 0;                       ///< tests run at the same time; 0 = cores / threads
  bool quiet = false;
  bool no_figures = false;
  std::string paper_peaks;            ///< PEAKS.csv overlaid on the Mohr figure (optional)
};

/// The suite's options from the arguments: the profile, then the material's [laboratory]
/// defaults (calibration::apply_laboratory_defaults), then every argument given. Not
/// validated: call IsValid() on the result.
calibration::BiaxialSuiteOptions biaxial_suite_options(const BiaxialArguments& args,
                                                       const biaxial::DemMaterial& material);

/// The suite's output folder `dir` (created if needed): material.toml (the material as used,
/// its header naming `material_file`) and calibration::write_suite_outputs. Throws
/// std::runtime_error naming a file that cannot be written.
void write_biaxial_outputs(const biaxial::DemMaterial& material, const std::string& material_file,
                           const calibration::BiaxialSuiteResult& result,
                           const calibration::BiaxialSuiteOptions& options,
                           const std::filesystem::path& dir);

}  // namespace demcal::cli
