#include "biaxial_command.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "calibration/biaxial_suite.h"
#include "calibration/suite_report.h"
#include "exit_codes.h"
#include "figure_script.h"
#include "experiments/material/material_file.h"
#include "experiments/scene/config_error.h"

namespace demcal::cli {

namespace {

/// Draws the figures of `dir`; returns false (and says why on `err`) when it could not.
bool draw_figures(const std::filesystem::path& dir, const std::string& paper_peaks, std::ostream& err) {
  std::vector<std::string> args = {dir.string(), "--quiet"};
  if (!paper_peaks.empty()) {
    args.push_back("--paper");
    args.push_back(paper_peaks);
  }
  return run_figure_script("reports/biaxial/plot_biaxial.py", args, err);
}

}  // namespace

CLI::App* add_biaxial_command(CLI::App& app, BiaxialArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "biaxial", "Biaxial suite of a DEM rock material: tests at several confining pressures and "
                 "specimen seeds, Mohr-Coulomb envelopes, figures");
  cmd->footer("Material format: docs/materials.md (example: "
              "data/materials/li2022.toml).\nOutputs: calibration/suite_report.h.\nExit codes: 0 "
              "every test converged (envelope or not), 2 a bad material file or command line, 3 the specimen or a "
              "test failed, 1 an output error.\n");
  cmd->add_option("material", a.material, "Material file (TOML)")->required();
  cmd->add_option("--out", a.out, "Output folder (default out/biaxial_<material name>)");
  cmd->add_option("--pressures,--pressure", a.pressures_mpa,
                  "Confining pressures [MPa], comma-separated (default 10,20,40,60,80)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", a.seed, "First specimen seed (default 1)");
  cmd->add_option("--seeds", a.seeds, "Number of specimen seeds: seed, seed+1, ... (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--width", a.width, "Specimen width [m] (paper 4000, fast 5600)")->check(CLI::PositiveNumber);
  cmd->add_option("--height", a.height, "Specimen height [m] (paper 8000, fast 11200)")->check(CLI::PositiveNumber);
  cmd->add_option("--compaction", a.compaction_mpa,
                  "Specimen compaction stress [MPa] (default: the material's [laboratory] value, else 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--preparation-friction", a.preparation_friction,
                  "Particle friction while the specimen is expanded and compacted [-] (default 0:\n"
                  "the densest specimen; experiments/biaxial/specimen.h)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--profile", a.profile,
                  "Settings: paper (4 km x 8 km, 2e-5 /s to 20 % strain, full curves; default) or fast "
                  "(5.6 km x 11.2 km, 8e-5 /s, stop at 70 % of the peak after the peak: for calibration)")
      ->check(CLI::IsMember({"paper", "fast"}));
  cmd->add_option("--strain-rate", a.strain_rate, "Axial strain rate [1/s] (paper 2e-5, fast 8e-5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-strain", a.max_strain, "Axial strain at the end [-] (default 0.2)")
      ->check(CLI::Range(1e-9, 0.999));
  cmd->add_option("--post-peak-stop", a.post_peak_stop,
                  "Stop when the deviator falls below this fraction of the peak (paper 0: off, fast 0.7)")
      ->check(CLI::Range(0.0, 0.999));
  cmd->add_option("--dt", a.dt, "Time step [s] of the tests (default: the material's [laboratory] time step, else\n"
                                  "0.05 s; the specimen keeps its own time step, so changing dt keeps the specimen)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--dt-retries", a.dt_retries,
                  "Reruns of a test stopped by the time-step guard, each at 0.7 x its dt (default 2;\n"
                  "0: such a test ends unstable)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--averaging-steps", a.averaging_steps,
                  "Window [steps] of the means that define the peak and the servo deviation (default 100)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--boundary", a.boundary,
                  "Lateral boundary: rigid (servo-controlled walls, default) or membrane (a chain of discs\n"
                  "carrying sigma_3 as a pressure; experiments/biaxial/membrane.h)")
      ->check(CLI::IsMember({"rigid", "membrane"}));
  cmd->add_option("--membrane-stiffness", a.membrane_stiffness,
                  "Membrane chain springs k_c / (sigma_3 t) [-] (default 20; experiments/biaxial/membrane.h)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--membrane-ends", a.membrane_ends,
                  "Membrane end discs during the loading: free in x (default; after a shear band the\n"
                  "specimen can drift along the platens), anchored (each end pair's mean x held by a\n"
                  "spring) or clamped to the platens (sigma_3 departs by 1-3 % at large strain; docs/biaxial.md)")
      ->check(CLI::IsMember({"free", "anchored", "clamped"}));
  cmd->add_option("--wall-friction", a.wall_friction, "Friction of platens and walls [-] (default 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--gravity", a.gravity,
                  "Gravity along -y during the whole test [m/s^2] (default 0; sigma_1 stays the\n"
                  "mean of the two platens)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--bond-after-confinement", a.bond_after_confinement,
                "Create the bonds at sigma_3 instead of at the compaction stress");
  cmd->add_option("--threads", a.threads, "OpenMP threads per test (default 1; 0 = OpenMP default)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--jobs", a.jobs, "Tests run at the same time (default 0: cores / threads)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--paper", a.paper_peaks, "PEAKS.csv to overlay on the Mohr figure "
                                            "(e.g. data/biaxial/li2022_peaks.csv)");
  cmd->add_flag("--no-figures", a.no_figures, "Do not draw the figures");
  cmd->add_flag("--quiet", a.quiet, "Only the envelope line on stdout");
  return cmd;
}

int run_biaxial_command(const BiaxialArguments& a, std::ostream& out, std::ostream& err) {
  biaxial::DemMaterial material;
  try {
    material = biaxial::read_material_file(a.material);
  } catch (const scene::ConfigError& e) {
    err << "error: " << e.what() << "\n";
    return kExitInvalidInput;
  }
  if (!a.paper_peaks.empty() && !std::filesystem::exists(a.paper_peaks)) {
    err << "error: --paper " << a.paper_peaks << ": no such file\n";
    return kExitInvalidInput;
  }
  const calibration::BiaxialSuiteOptions o = biaxial_suite_options(a, material);
  std::string problem;
  if (!o.IsValid(&problem)) {
    err << "error: " << problem << "\n";
    return kExitInvalidInput;
  }
  const std::filesystem::path dir = a.out.empty() ? "out/biaxial_" + material.name : a.out;
  try {
    std::filesystem::create_directories(dir);  // before the tests: a bad folder fails at once
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitError;
  }

  calibration::SuiteProgress progress;
  if (!a.quiet)
    progress = [&](const calibration::SuiteTest& t, int done, int total) {
      char line[320];
      std::snprintf(line, sizeof line, "[%d/%d] seed %llu, sigma_3 %g MPa: %s, peak %.4g MPa, %.1f s\n", done,
                    total, static_cast<unsigned long long>(t.seed), t.confining_pressure * 1e-6,
                    biaxial::to_string(t.result.summary.termination), t.result.peak_deviator * 1e-6,
                    t.result.summary.total_time_s);
      out << line << std::flush;
    };
  const calibration::BiaxialSuiteResult r = calibration::run_biaxial_suite(material, o, progress);
  if (r.status == calibration::BiaxialSuiteResult::kInvalidInput) {
    err << "error: " << r.message << "\n";
    return kExitInvalidInput;
  }
  try {
    write_biaxial_outputs(material, a.material, r, o, dir);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitError;
  }
  if (a.quiet) {
    const calibration::MohrCoulombEnvelope& e = r.envelope();
    char line[256];
    if (e.ok())
      std::snprintf(line, sizeof line, "c = %.4g MPa, phi = %.4g deg, R^2 = %.4f\n", e.cohesion * 1e-6,
                    e.friction_angle_deg, e.r_squared);
    else
      std::snprintf(line, sizeof line, "no envelope: %s\n", e.message.c_str());
    out << line;
  } else {
    for (const calibration::SuiteSeed& s : r.seeds)
      if (!s.specimen.ok()) out << "specimen of seed " << s.seed << ": " << s.specimen.message << "\n";
    out << calibration::suite_table(r);
    if (!r.ok()) out << "suite: " << calibration::to_string(r.status) << ": " << r.message << "\n";
  }
  if (!a.no_figures) draw_figures(dir, a.paper_peaks, err);
  if (!a.quiet) out << "outputs in " << dir.string() << "\n";
  // Exit 0 when every test finished, even if no envelope could be fitted (one pressure, or
  // phi <= 0): the envelope's status says so in summary.json.
  const bool all_finished =
      r.ok() || r.status == calibration::BiaxialSuiteResult::kNoEnvelope;
  return all_finished ? kExitOk : kExitRunFailed;
}

}  // namespace demcal::cli
