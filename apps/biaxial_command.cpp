#include "biaxial_command.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "calibration/mohr_coulomb.h"
#include "demcal_version.h"
#include "exit_codes.h"
#include "experiments/biaxial/biaxial_test.h"
#include "experiments/biaxial/material_file.h"
#include "experiments/scene/config_error.h"

namespace demcal::cli {

namespace {

using biaxial::BiaxialOptions;
using biaxial::BiaxialResult;
using biaxial::BiaxialSummary;
using ojson = nlohmann::ordered_json;

ojson number(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

std::string pressure_label(double mpa) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", mpa);
  return buf;
}

ojson result_json(const BiaxialResult& r) {
  const BiaxialSummary& s = r.summary;
  return ojson{{"confining_pressure_Pa", r.confining_pressure},
               {"termination", biaxial::to_string(s.termination)},
               {"message", s.message},
               {"thickness_m", r.thickness},
               {"peak_deviator_Pa", number(r.peak_deviator)},
               {"axial_strain_at_peak", number(r.axial_strain_at_peak)},
               {"peak_sigma1_Pa", number(r.peak_sigma1)},
               {"peak_sigma3_Pa", number(r.peak_sigma3)},
               {"residual_deviator_Pa", number(r.residual_deviator)},
               {"youngs_modulus_Pa", number(r.youngs_modulus)},
               {"poisson_ratio", number(r.poisson_ratio)},
               {"worst_servo_deviation", number(r.worst_servo_deviation)},
               {"worst_servo_deviation_instantaneous", number(r.worst_servo_deviation_instantaneous)},
               {"final_axial_strain", number(r.final_axial_strain)},
               {"bonds_created", s.bonds_created},
               {"bonds_broken_tension", s.bonds_broken_tension},
               {"bonds_broken_shear", s.bonds_broken_shear},
               {"confinement_steps", s.confinement_steps},
               {"loading_steps", s.loading_steps},
               {"dt_s", s.dt_s},
               {"dt_critical_s", s.dt_critical_s},
               {"threads", s.threads},
               {"total_time_s", s.total_time_s},
               {"particle_steps_per_second", s.particle_steps_per_second}};
}

}  // namespace

CLI::App* add_biaxial_command(CLI::App& app, BiaxialArguments& a) {
  CLI::App* cmd = app.add_subcommand(
      "biaxial", "Biaxial compression tests of a DEM rock material at several confining pressures");
  cmd->footer("Material format: experiments/biaxial/material_file.h (example: "
              "data/materials/li2022.toml).\nExit codes: 0 all tests converged, 2 a bad material "
              "file or command line, 3 the specimen or a test failed, 1 an output error.\n");
  cmd->add_option("material", a.material, "Material file (TOML)")->required();
  cmd->add_option("--out", a.out, "Output folder (default out/biaxial_<material name>)");
  cmd->add_option("--pressure", a.pressures_mpa, "Confining pressures [MPa] (default 10 20 40 60 80)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--width", a.width, "Specimen width [m] (default 4000)")->check(CLI::PositiveNumber);
  cmd->add_option("--height", a.height, "Specimen height [m] (default 8000)")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", a.seed, "Specimen seed (default 1)");
  cmd->add_option("--compaction", a.compaction_mpa, "Specimen compaction stress [MPa] (default 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--strain-rate", a.strain_rate, "Axial strain rate [1/s] (default 2e-5)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-strain", a.max_strain, "Axial strain at the end [-] (default 0.2)")
      ->check(CLI::Range(1e-9, 0.999));
  cmd->add_option("--post-peak-stop", a.post_peak_stop,
                  "Stop when the deviator falls below this fraction of the peak (default 0: off)")
      ->check(CLI::Range(0.0, 0.999));
  cmd->add_option("--wall-friction", a.wall_friction, "Friction of platens and walls [-] (default 0)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--bond-after-confinement", a.bond_after_confinement,
                "Create the bonds at sigma_3 instead of at the compaction stress");
  cmd->add_option("--threads", a.threads, "OpenMP threads per test (default 1; 0 = OpenMP default)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--jobs", a.jobs, "Tests run at the same time (default 1)")->check(CLI::PositiveNumber);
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
  biaxial::SpecimenOptions so;
  so.width = a.width;
  so.height = a.height;
  so.seed = a.seed;
  so.compaction_stress = a.compaction_mpa * 1e6;
  so.threads = a.threads;
  BiaxialOptions bo;
  bo.strain_rate = a.strain_rate;
  bo.max_axial_strain = a.max_strain;
  bo.post_peak_stop_fraction = a.post_peak_stop;
  bo.wall_friction = a.wall_friction;
  bo.bond_after_confinement = a.bond_after_confinement;
  bo.threads = a.threads;
  std::string problem;
  if (!so.IsValid(&problem) || !bo.IsValid(&problem)) {
    err << "error: " << problem << "\n";
    return kExitInvalidInput;
  }
  const std::filesystem::path dir = a.out.empty() ? "out/biaxial_" + material.name : a.out;
  try {
    std::filesystem::create_directories(dir);
    biaxial::write_material_file(material, dir / "material.toml",
                                 "Material of this run, as read from " + a.material);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return kExitError;
  }

  const biaxial::Specimen specimen = biaxial::build_specimen(material, so);
  if (!a.quiet) out << specimen.BriefReport();
  ojson summary{{"version", DEMCAL_VERSION},
                {"material_file", a.material},
                {"material", material.name},
                {"specimen",
                 {{"status", biaxial::to_string(specimen.status)},
                  {"message", specimen.message},
                  {"seed", a.seed},
                  {"particles", specimen.size()},
                  {"width_m", specimen.box.width()},
                  {"height_m", specimen.box.height()},
                  {"packing", specimen.packing},
                  {"packing_thickness_m", specimen.packing_thickness},
                  {"compaction_stress_Pa", specimen.compaction_stress},
                  {"build_time_s", specimen.build_time_s}}},
                {"options",
                 {{"strain_rate_per_s", bo.strain_rate},
                  {"max_axial_strain", bo.max_axial_strain},
                  {"post_peak_stop_fraction", bo.post_peak_stop_fraction},
                  {"wall_friction", bo.wall_friction},
                  {"bond_after_confinement", bo.bond_after_confinement},
                  {"dt_s", bo.dt},
                  {"threads", bo.threads},
                  {"jobs", a.jobs}}}};
  if (!specimen.ok()) {
    err << "error: the specimen could not be prepared: " << specimen.message << "\n";
    std::ofstream(dir / "summary.json") << summary.dump(2) << "\n";
    return kExitRunFailed;
  }

  // The tests, `jobs` at a time (each is independent and deterministic).
  std::vector<BiaxialResult> results(a.pressures_mpa.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t k = next++; k < results.size(); k = next++) {
      BiaxialOptions o = bo;
      o.confining_pressure = a.pressures_mpa[k] * 1e6;
      results[k] = biaxial::run_biaxial_test(material, specimen, o);
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < a.jobs && j < static_cast<int>(results.size()); ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();

  bool all_ok = true;
  std::vector<calibration::FailureState> peaks;
  std::ofstream peaks_csv(dir / "peaks.csv");
  peaks_csv << "# peaks of demcal biaxial " << a.material << " (thickness " << results.front().thickness
            << " m); fit: demcal mohr-coulomb peaks.csv\nsigma3[MPa],deviator[MPa]\n";
  summary["tests"] = ojson::array();
  for (std::size_t k = 0; k < results.size(); ++k) {
    const BiaxialResult& r = results[k];
    const std::string file = "biaxial_" + pressure_label(a.pressures_mpa[k]) + "MPa.csv";
    try {
      biaxial::write_biaxial_csv(r, dir / file);
    } catch (const std::exception& e) {
      err << "error: " << e.what() << "\n";
      return kExitError;
    }
    ojson j = result_json(r);
    j["curve"] = file;
    summary["tests"].push_back(j);
    if (!a.quiet) {
      char line[512];
      std::snprintf(line, sizeof line,
                    "sigma_3 %7.3g MPa: %-12s peak %8.4g MPa at %6.4f, residual %8.4g MPa, E %7.4g GPa, "
                    "nu %5.3f, servo %.3g %%, %.3g s\n",
                    a.pressures_mpa[k], biaxial::to_string(r.summary.termination), r.peak_deviator * 1e-6,
                    r.axial_strain_at_peak, r.residual_deviator * 1e-6, r.youngs_modulus * 1e-9,
                    r.poisson_ratio, 100.0 * r.worst_servo_deviation, r.summary.total_time_s);
      out << line;
      if (!r.ok()) out << "  " << r.summary.message << "\n";
    }
    if (!r.ok()) {
      all_ok = false;
      continue;
    }
    peaks.push_back({r.confining_pressure, r.confining_pressure + r.peak_deviator});
    peaks_csv << pressure_label(a.pressures_mpa[k]) << "," << r.peak_deviator * 1e-6 << "\n";
  }
  if (peaks.size() >= 2) {
    const calibration::MohrCoulombEnvelope env = calibration::fit_mohr_coulomb(peaks);
    char line[256];
    if (env.ok())
      std::snprintf(line, sizeof line,
                    "Mohr-Coulomb (sigma1 on sigma3, %zu peaks, t = %.4g m): c = %.4g MPa, phi = %.4g deg\n",
                    peaks.size(), results.front().thickness, env.cohesion * 1e-6, env.friction_angle_deg);
    else
      std::snprintf(line, sizeof line, "Mohr-Coulomb: no envelope (%s)\n", env.message.c_str());
    out << line;
    summary["envelope"] = {{"ok", env.ok()},
                           {"cohesion_Pa", number(env.cohesion)},
                           {"friction_angle_deg", number(env.friction_angle_deg)},
                           {"message", env.message}};
  }
  std::ofstream summary_file(dir / "summary.json");
  summary_file << summary.dump(2) << "\n";
  if (!summary_file || !peaks_csv) {
    err << "error: cannot write the outputs in " << dir.string() << "\n";
    return kExitError;
  }
  return all_ok ? kExitOk : kExitRunFailed;
}

}  // namespace demcal::cli
