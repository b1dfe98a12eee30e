// The arguments of `demcal ucs`, `demcal brazilian` and `demcal repose` (lab_command.h) and
// the test options they give: one translation for the command line and the Python module
// (apps/python, demcal.ucs / brazilian / repose), so both run the same tests from the same
// arguments and write the same files.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "experiments/lab/brazilian_test.h"
#include "experiments/lab/lab_test.h"
#include "experiments/lab/repose_test.h"
#include "experiments/lab/ucs_test.h"
#include "experiments/material/dem_material.h"

namespace demcal::cli {

/// What every lab command takes (repose: not the platen options compaction_mpa, wall_friction,
/// stop_fraction). NaN: the test's default.
struct LabArguments {
  std::string material;
  std::string out;                       ///< empty = out/<test>_<material name>
  uint64_t seed = 1;                     ///< first specimen seed
  int seeds = 1;                         ///< number of seeds (seed, seed + 1, ...)
  int threads = 1;                       ///< OpenMP threads per seed
  int jobs = 0;                          ///< seeds at the same time; 0 = cores / threads
  double compaction_mpa = std::nan("");  ///< specimen compaction stress [MPa]
  double dt = std::nan("");              ///< time step [s]
  double wall_friction = std::nan("");   ///< platen friction [-]
  int dt_retries = 2;                    ///< reruns at the time-step guard (UcsOptions::dt_retries)
  double stop_fraction = std::nan("");   ///< post-peak stop fraction [-]
  double seating_mpa = std::nan("");     ///< seating stress of the relaxation [MPa]
  bool quiet = false;
  bool no_figures = false;
};

struct UcsArguments : LabArguments {
  double strain_rate = std::nan("");  ///< [1/s]
  double width = std::nan("");        ///< [m]
  double height = std::nan("");       ///< [m]
  double max_strain = std::nan("");   ///< [-]
};

struct BrazilianArguments : LabArguments {
  double loading_rate = std::nan("");  ///< [1/s]
  double diameter = std::nan("");      ///< [m]
  std::string ucs_summary;             ///< --ucs PATH/summary.json (optional)
};

/// `demcal repose`: the family's seed, output and --dt options, no platen options.
struct ReposeArguments : LabArguments {
  double friction = std::nan("");       ///< particle friction [-]
  double base_friction = std::nan("");  ///< [-]
  double width = std::nan("");          ///< block width W0 [m]
  double height = std::nan("");         ///< block height H0 [m]
  double base_length = std::nan("");    ///< [m]
  double gravity = std::nan("");        ///< [m/s^2]
  double compaction_pa = std::nan("");  ///< block compaction stress [Pa]
  double max_time = std::nan("");       ///< collapse time limit [s]
  double dt_safety = std::nan("");      ///< dt / critical time step [-] (when --dt is not given)
  double rest_energy_ratio = std::nan("");  ///< K / (M g d) of a heap at rest [-]
  double rest_window = std::nan("");    ///< time the heap must stay at rest [s]
};

/// The tests' options from the arguments: the material's [laboratory] defaults
/// (lab::apply_laboratory_defaults; not for repose), then every argument given. Not
/// validated: call IsValid() on the result.
lab::UcsOptions ucs_options(const UcsArguments& args, const material::DemMaterial& material);
lab::BrazilianOptions brazilian_options(const BrazilianArguments& args, const material::DemMaterial& material);
lab::ReposeOptions repose_options(const ReposeArguments& args);

/// seed, seed + 1, ..., seed + seeds - 1.
std::vector<uint64_t> lab_seed_list(const LabArguments& args);

/// The output folder `dir` before the tests run: created, with material.toml (the material as
/// used, its header naming `material_file`). Throws std::runtime_error naming what failed.
void prepare_lab_folder(const std::filesystem::path& dir, const material::DemMaterial& material,
                        const std::string& material_file);

/// The mean UCS of a `demcal ucs` summary.json for the Brazilian test's UCS / T ratio, checked
/// to be of `material` (its material.toml, when beside it, equal; else the same name). Throws
/// std::runtime_error saying what is wrong with the file.
lab::PropertySpread read_ucs_for_ratio(const std::string& ucs_summary, const material::DemMaterial& material,
                                       const std::string& material_file);
/// Adds ucs_to_tensile_ratio to a Brazilian result's summary; returns the ratio (NaN when no
/// tensile strength was measured).
double add_ucs_ratio(lab::LabSeedsResult& result, const lab::PropertySpread& ucs, const std::string& ucs_summary);

}  // namespace demcal::cli
