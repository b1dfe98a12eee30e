#include "lab_command.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "exit_codes.h"
#include "experiments/material/material_file.h"
#include "experiments/scene/config_error.h"
#include "figure_script.h"

namespace demcal::cli {

using lab::BrazilianOptions;
using lab::LabResult;
using lab::LabSeedsResult;
using lab::LabTestFunction;
using lab::Property;
using lab::PropertySpread;
using lab::ReposeOptions;
using lab::UcsOptions;

namespace {

// One line of the main properties (mean over the seeds) for --quiet.
std::string quiet_line(const LabSeedsResult& r, const std::vector<std::string>& keys) {
  std::string line = r.test + ":";
  char buf[160];
  for (const std::string& k : keys) {
    const auto it = r.summary.find(k);
    if (it == r.summary.end()) continue;
    const bool pa = it->second.unit == "Pa";
    std::snprintf(buf, sizeof buf, " %s = %.4g %s;", k.c_str(), it->second.mean * (pa ? 1e-6 : 1.0),
                  pa ? "MPa" : it->second.unit.c_str());
    line += buf;
  }
  return line + " " + lab::to_string(r.status) + "\n";
}

// The options of every lab command: the material, the outputs, the seeds and threads.
void add_seed_options(CLI::App* cmd, LabArguments& a) {
  cmd->add_option("material", a.material, "Material file (TOML, docs/materials.md)")->required();
  cmd->add_option("--out", a.out, "Output folder (default out/" + cmd->get_name() + "_<material name>)");
  cmd->add_option("--seed", a.seed, "First specimen seed (default 1)");
  cmd->add_option("--seeds", a.seeds, "Number of specimen seeds: seed, seed+1, ... (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", a.threads, "OpenMP threads per seed (default 1; 0 = OpenMP default)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--jobs", a.jobs, "Seeds run at the same time (default 0: cores / threads)")
      ->check(CLI::NonNegativeNumber);
}

void add_output_flags(CLI::App* cmd, LabArguments& a) {
  cmd->add_flag("--no-figures", a.no_figures, "Do not draw the figures");
  cmd->add_flag("--quiet", a.quiet, "Only the summary line(s) on stdout");
}

// The options of the platen tests (ucs, brazilian).
void add_common_options(CLI::App* cmd, LabArguments& a) {
  add_seed_options(cmd, a);
  cmd->add_option("--compaction", a.compaction_mpa, "Specimen compaction stress [MPa] (default: the material's [laboratory], else 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dt", a.dt, "Time step [s] of the test (default: the material's [laboratory] time step, else 0.05 s; the specimen is prepared at that default)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dt-retries", a.dt_retries,
                  "Reruns of a test stopped by the time-step guard, each at 0.7 x its dt (default 2; 0: off)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--wall-friction", a.wall_friction, "Platen friction [-] (default 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seating-stress", a.seating_mpa,
                  "Platen stress held while the specimen relaxes before the loading [MPa] (default 0.05 UCS, "
                  "0.02 Brazilian); a peak counts above 10 x it")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--post-peak-stop", a.stop_fraction,
                  "Stop when the load falls below this fraction of the peak (default 0.5)")
      ->check(CLI::Range(0.01, 0.99));
  add_output_flags(cmd, a);
  cmd->footer("Procedures, options and outputs: docs/lab-tests.md. Material format: docs/materials.md "
              "(example: data/materials/li2022.toml).\nExit codes: 0 every seed finished, 2 a bad material "
              "file or command line, 3 a test did not finish (unstable, no peak, specimen failed), 1 an "
              "output error.\n");
}

std::optional<material::DemMaterial> read_material(const std::string& file, std::ostream& err) {
  try {
    return material::read_material_file(file);
  } catch (const scene::ConfigError& e) {
    err << "error: " << e.what() << "\n";
    return std::nullopt;
  }
}

// Runs the seeds, writes the outputs and the figures, prints; returns the exit code.
// `amend` (may be empty) changes the result before it is written (the UCS/T ratio).
int run_and_report(const std::string& test, const LabTestFunction& function,
                   const std::map<std::string, Property>& options, const material::DemMaterial& material,
                   const LabArguments& a, const std::vector<std::string>& quiet_keys, std::ostream& out,
                   std::ostream& err, const std::function<void(LabSeedsResult&)>& amend = {}) {
  const std::filesystem::path dir = a.out.empty() ? "out/" + test + "_" + material.name : a.out;
  try {
    prepare_lab_folder(dir, material, a.material);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitError;
  }
  std::function<void(const LabResult&, int, int)> progress;
  if (!a.quiet)
    progress = [&](const LabResult& r, int done, int total) {
      char line[400];
      std::snprintf(line, sizeof line, "[%d/%d] seed %llu: %s, %d particles, %.1f s%s%s\n", done, total,
                    static_cast<unsigned long long>(r.seed), lab::to_string(r.status), r.particles, r.seconds,
                    r.message.empty() ? "" : ": ", r.message.c_str());
      out << line << std::flush;
    };
  LabSeedsResult r = lab::run_lab_seeds(test, function, material, lab_seed_list(a), a.threads, a.jobs, progress);
  r.options = options;
  if (amend) amend(r);
  try {
    lab::write_lab_outputs(r, a.material, dir);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitError;
  }
  out << (a.quiet ? quiet_line(r, quiet_keys) : lab::lab_table(r));
  if (!a.no_figures && !r.seeds.empty())
    run_figure_script("reports/lab/plot_lab.py", {dir.string(), "--quiet"}, err);
  if (!a.quiet) out << "outputs in " << dir.string() << "\n";
  if (r.ok()) return kExitOk;
  if (r.status == LabResult::kInvalidInput) {
    err << "error: " << r.message << "\n";
    return kExitInvalidInput;
  }
  return kExitRunFailed;
}

void print_line(std::ostream& out, const char* fmt, double a, double b = 0.0) {
  char line[256];
  std::snprintf(line, sizeof line, fmt, a, b);
  out << line;
}

}  // namespace

CLI::App* add_ucs_command(CLI::App& app, UcsArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "ucs", "Unconfined compression test of a DEM rock material: UCS, Young's modulus, Poisson's ratio, "
             "crack initiation stress over specimen seeds");
  add_common_options(cmd, a);
  cmd->add_option("--strain-rate", a.strain_rate, "Axial strain rate [1/s] (default: [laboratory] strain_rate, else 2e-5)")->check(CLI::PositiveNumber);
  cmd->add_option("--width", a.width, "Specimen width [m] (default: [laboratory] specimen_width, else 4000)")->check(CLI::PositiveNumber);
  cmd->add_option("--height", a.height, "Specimen height [m] (default: [laboratory] specimen_height, else 8000)")->check(CLI::PositiveNumber);
  cmd->add_option("--max-strain", a.max_strain, "Axial strain at which a test without a peak ends [-] (default 0.1)")
      ->check(CLI::Range(1e-6, 0.999));
  return cmd;
}

CLI::App* add_brazilian_command(CLI::App& app, BrazilianArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "brazilian", "Brazilian (indirect tension) test of a disc of a DEM rock material: tensile strength, "
                   "fracture pattern over specimen seeds");
  add_common_options(cmd, a);
  cmd->add_option("--loading-rate", a.loading_rate, "Platen closing speed / diameter [1/s] (default: [laboratory] strain_rate, else 8e-5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--diameter", a.diameter, "Disc diameter [m] (default: [laboratory] specimen_width, else 4000)")->check(CLI::PositiveNumber);
  cmd->add_option("--ucs", a.ucs_summary,
                  "summary.json of a `demcal ucs` run of the same material: adds ucs_to_tensile_ratio");
  return cmd;
}

int run_ucs_command(const UcsArguments& a, std::ostream& out, std::ostream& err) {
  const std::optional<material::DemMaterial> material = read_material(a.material, err);
  if (!material) return kExitInvalidInput;
  const UcsOptions o = ucs_options(a, *material);
  std::string problem;
  if (!o.IsValid(&problem)) {
    err << "error: " << problem << "\n";
    return kExitInvalidInput;
  }
  return run_and_report("ucs", lab::ucs_test(o), lab::describe(o), *material, a,
                        {"ucs", "youngs_modulus", "poisson_ratio", "crack_initiation_stress"}, out, err);
}

int run_brazilian_command(const BrazilianArguments& a, std::ostream& out, std::ostream& err) {
  const std::optional<material::DemMaterial> material = read_material(a.material, err);
  if (!material) return kExitInvalidInput;
  const BrazilianOptions o = brazilian_options(a, *material);
  std::string problem;
  if (!o.IsValid(&problem)) {
    err << "error: " << problem << "\n";
    return kExitInvalidInput;
  }
  // The UCS summary is read (and checked) before anything runs.
  std::optional<PropertySpread> ucs;
  if (!a.ucs_summary.empty()) {
    try {
      ucs = read_ucs_for_ratio(a.ucs_summary, *material, a.material);
    } catch (const std::exception& e) {
      err << "error: --ucs " << a.ucs_summary << ": " << e.what() << "\n";
      return kExitInvalidInput;
    }
  }
  double ratio = std::nan("");
  auto amend = [&](LabSeedsResult& r) {
    if (ucs) ratio = add_ucs_ratio(r, *ucs, a.ucs_summary);
  };
  const int code = run_and_report("brazilian", lab::brazilian_test(o), lab::describe(o), *material, a,
                                  {"tensile_strength", "peak_force", "central_break_fraction"}, out, err, amend);
  if (ucs) {
    if (std::isfinite(ratio))
      print_line(out, "UCS / tensile strength = %.4g (UCS %.4g MPa from --ucs)\n", ratio, ucs->mean * 1e-6);
    else
      err << "warning: no tensile strength measured: no UCS / tensile strength ratio\n";
  }
  return code;
}

CLI::App* add_repose_command(CLI::App& app, ReposeArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "repose", "Angle of repose of a granular DEM material: a block collapses onto a base; the slope of "
                "the heap's flanks over specimen seeds");
  add_seed_options(cmd, a);
  cmd->add_option("--friction", a.friction, "Particle friction [-] (default: the material's)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--base-friction", a.base_friction, "Friction of the base [-] (default: the particle friction)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--width", a.width, "Block width W0 [m] (default 0.10)")->check(CLI::PositiveNumber);
  cmd->add_option("--height", a.height, "Block height H0 [m] (default 0.025)")->check(CLI::PositiveNumber);
  cmd->add_option("--base-length", a.base_length, "Length of the base [m] (default 3 x width)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--gravity", a.gravity, "Gravity [m/s^2] (default 10)")->check(CLI::PositiveNumber);
  cmd->add_option("--compaction-stress", a.compaction_pa,
                  "Compaction stress of the block [Pa] (default: half its weight stress, about 133 Pa for the "
                  "companion paper's sand)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dt", a.dt, "Time step [s] (default: 0.4 x the critical time step, at each phase)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-time", a.max_time, "Collapse time after which a heap not at rest ends the test [s] "
                                            "(default 10)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dt-safety", a.dt_safety, "Time step / critical time step [-] when --dt is not given "
                                              "(default 0.4)")
      ->check(CLI::Range(1e-3, 1.0));
  cmd->add_option("--rest-energy-ratio", a.rest_energy_ratio,
                  "Kinetic energy / (M g d) below which the heap is at rest [-] (default 1e-6)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rest-window", a.rest_window, "Time the heap must stay at rest [s] (default 0.05)")
      ->check(CLI::PositiveNumber);
  add_output_flags(cmd, a);
  cmd->footer("Procedure, options and outputs: docs/lab-tests.md (angle of repose). Material format: "
              "docs/materials.md.\nExit codes: 0 every seed finished, 2 a bad material file or command line, "
              "3 a test did not finish (unstable, not at rest, block failed), 1 an output error.\n");
  return cmd;
}

int run_repose_command(const ReposeArguments& a, std::ostream& out, std::ostream& err) {
  const std::optional<material::DemMaterial> material = read_material(a.material, err);
  if (!material) return kExitInvalidInput;
  const ReposeOptions o = repose_options(a);
  std::string problem;
  if (!o.IsValid(&problem)) {
    err << "error: " << problem << "\n";
    return kExitInvalidInput;
  }
  return run_and_report("repose", lab::repose_test(o), lab::describe(o), *material, a,
                        {"repose_angle_deg", "repose_angle_left_deg", "repose_angle_right_deg", "heap_height"}, out,
                        err);
}

}  // namespace demcal::cli
