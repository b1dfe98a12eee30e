#include "calibration/suite_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "demcal_version.h"
#include "experiments/scene/output_files.h"
#include "experiments/scene/json_number.h"

namespace demcal::calibration {

namespace {

using ojson = nlohmann::ordered_json;

using scene::json_number;

ojson spread_json(const SeedSpread& s) {
  return ojson{{"count", s.count},         {"mean", json_number(s.mean)}, {"std_dev", json_number(s.std_dev)},
               {"std_error", json_number(s.std_error)}, {"min", json_number(s.min)}, {"max", json_number(s.max)}};
}

ojson specimen_json(const biaxial::Specimen& s) {
  return ojson{{"status", biaxial::to_string(s.status)},
               {"message", s.message},
               {"seed", s.seed},
               {"particles", s.size() > 0 ? s.size() : 0},
               {"width_m", s.box.width()},
               {"height_m", s.box.height()},
               {"packing", s.packing},
               {"packing_thickness_m", s.packing_thickness},
               {"compaction_stress_Pa", s.compaction_stress},
               {"contacts", s.contacts},
               {"coordination_number", s.coordination_number},
               {"steps", s.steps},
               {"build_time_s", s.build_time_s}};
}

ojson test_json(const SuiteTest& t) {
  const biaxial::BiaxialResult& r = t.result;
  const biaxial::BiaxialSummary& s = r.summary;
  return ojson{{"seed", t.seed},
               {"confining_pressure", t.confining_pressure},
               {"termination", biaxial::to_string(s.termination)},
               {"message", s.message},
               {"peak_deviator", json_number(r.peak_deviator)},
               {"axial_strain_at_peak", json_number(r.axial_strain_at_peak)},
               {"peak_sigma1", json_number(r.peak_sigma1)},
               {"peak_sigma3", json_number(r.peak_sigma3)},
               {"residual_deviator", json_number(r.residual_deviator)},
               {"youngs_modulus", json_number(r.youngs_modulus)},
               {"poisson_ratio", json_number(r.poisson_ratio)},
               {"worst_servo_deviation", json_number(r.worst_servo_deviation)},
               {"axial_strain_at_worst_servo", json_number(r.axial_strain_at_worst_servo)},
               {"worst_servo_deviation_instantaneous", json_number(r.worst_servo_deviation_instantaneous)},
               {"final_axial_strain", json_number(r.final_axial_strain)},
               {"particles", s.particles},
               {"bonds_created", s.bonds_created},
               {"membrane_discs", s.membrane_discs},
               {"bonds_broken_tension", s.bonds_broken_tension},
               {"bonds_broken_shear", s.bonds_broken_shear},
               {"confinement_steps", s.confinement_steps},
               {"loading_steps", s.loading_steps},
               {"dt_s", s.dt_s},
               {"dt_critical_s", s.dt_critical_s},
               {"max_dt_ratio", s.max_dt_ratio},
               {"dt_reruns", s.dt_reruns},
               {"dt_requested_s", s.dt_requested_s},
               {"threads", s.threads},
               {"wall_time_s", s.total_time_s},
               {"particle_steps_per_second", s.particle_steps_per_second},
               {"curve", suite_curve_path(t)}};
}

ojson options_json(const BiaxialSuiteOptions& o) {
  const biaxial::SpecimenOptions& s = o.specimen;
  const biaxial::BiaxialOptions& t = o.test;
  ojson j{{"specimen",
                {{"width_m", s.width},
                 {"height_m", s.height},
                 {"compaction_stress_Pa", s.compaction_stress},
                 {"dt_s", s.dt}}},
               {"test",
                {{"strain_rate_per_s", t.strain_rate},
                 {"max_axial_strain", t.max_axial_strain},
                 {"post_peak_stop_fraction", t.post_peak_stop_fraction},
                 {"output_every_steps", t.output_every},
                 {"averaging_steps", t.averaging_steps},
                 {"dt_s", t.dt},
                 {"wall_friction", t.wall_friction},
                 {"bond_after_confinement", t.bond_after_confinement},
                 {"boundary", biaxial::to_string(t.boundary)},
                 {"servo_tolerance", t.servo_tolerance},
                 {"max_dt_ratio", t.max_dt_ratio},
                 {"dt_retries", t.dt_retries},
                 {"dt_retry_factor", t.dt_retry_factor},
                 {"threads", t.threads}}},
               {"jobs", o.jobs}};
  // The membrane's options only with the membrane, so that a rigid test's summary keeps its keys.
  if (t.boundary == biaxial::BiaxialOptions::Boundary::kMembrane)
    j["test"]["membrane"] = ojson{{"stiffness_factor", t.membrane.stiffness_factor},
                                  {"radius_factor", t.membrane.radius_factor},
                                  {"spacing_factor", t.membrane.spacing_factor},
                                  {"ends", t.membrane.clamp_ends ? "clamped" : (t.membrane.anchor_ends ? "anchored" : "free")}};
  if (s.friction > 0.0) j["specimen"]["preparation_friction"] = s.friction;
  // Gravity only when on (the default 0 keeps the summaries of earlier runs unchanged).
  if (t.gravity > 0.0) j["test"]["gravity_m_s2"] = t.gravity;
  return j;
}

ojson units_json() {
  return ojson{{"confining_pressure", "Pa"}, {"peak_deviator", "Pa"},   {"peak_sigma1", "Pa"},
               {"peak_sigma3", "Pa"},        {"residual_deviator", "Pa"}, {"youngs_modulus", "Pa"},
               {"axial_strain_at_peak", "-"}, {"poisson_ratio", "-"},    {"cohesion", "Pa"},
               {"friction_angle_deg", "deg"}, {"thickness_m", "m"},      {"wall_time_s", "s"},
               {"stress_convention", "compression positive; stress = wall force / (length x thickness_m)"}};
}

std::string csv_number(double v) {
  std::string s;
  scene::append_number(s, v);
  return s;
}

std::string peaks_csv(const BiaxialSuiteResult& r, bool residual) {
  std::ostringstream out;
  out << "# " << (residual ? "residual" : "peak") << " deviators of the converged tests of demcal biaxial ("
      << r.material << ", thickness " << r.thickness << " m); fit: demcal mohr-coulomb "
      << (residual ? "residuals.csv" : "peaks.csv") << "\nsigma3[MPa],deviator[MPa],seed[-]\n";
  for (const SuiteTest& t : r.tests) {
    if (!t.result.ok()) continue;
    const double q = residual ? t.result.residual_deviator : t.result.peak_deviator;
    out << csv_number(t.confining_pressure * 1e-6) << "," << csv_number(q * 1e-6) << "," << t.seed << "\n";
  }
  return out.str();
}

std::string tests_csv(const BiaxialSuiteResult& r) {
  std::ostringstream out;
  out << "# demcal biaxial suite of " << r.material << "; thickness[m] = " << r.thickness
      << "; compression positive\n"
         "seed[-],confining_pressure[Pa],termination,peak_deviator[Pa],axial_strain_at_peak[-],"
         "residual_deviator[Pa],youngs_modulus[Pa],poisson_ratio[-],worst_servo_deviation[-],"
         "bonds_created[-],bonds_broken_tension[-],bonds_broken_shear[-],loading_steps[-],"
         "wall_time_s[s]\n";
  for (const SuiteTest& t : r.tests) {
    const biaxial::BiaxialResult& x = t.result;
    const biaxial::BiaxialSummary& s = x.summary;
    out << t.seed << "," << csv_number(t.confining_pressure) << "," << biaxial::to_string(s.termination)
        << "," << csv_number(x.peak_deviator) << "," << csv_number(x.axial_strain_at_peak) << ","
        << csv_number(x.residual_deviator) << "," << csv_number(x.youngs_modulus) << ","
        << csv_number(x.poisson_ratio) << "," << csv_number(x.worst_servo_deviation) << ","
        << s.bonds_created << "," << s.bonds_broken_tension << "," << s.bonds_broken_shear << ","
        << s.loading_steps << "," << csv_number(s.total_time_s) << "\n";
  }
  return out.str();
}

void append_envelope_line(std::ostringstream& out, const char* label, const MohrCoulombEnvelope& e) {
  char line[256];
  if (e.ok()) {
    std::snprintf(line, sizeof line, "%s: c = %.4g MPa, phi = %.4g deg, R^2 = %.4f (%d points", label,
                  e.cohesion * 1e-6, e.friction_angle_deg, e.r_squared, e.points);
    out << line;
    if (e.has_standard_errors) {
      std::snprintf(line, sizeof line, "; std. errors %.2g MPa, %.2g deg", e.cohesion_std_error * 1e-6,
                    e.friction_angle_std_error_deg);
      out << line;
    }
    out << ")\n";
  } else {
    out << label << ": no envelope (" << e.message << ")\n";
  }
}

}  // namespace

std::string suite_curve_path(const SuiteTest& test) {
  return "curves/seed" + std::to_string(test.seed) + "_" + biaxial_pressure_label(test.confining_pressure) +
         ".csv";
}

std::string biaxial_pressure_label(double pressure) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%gMPa", pressure * 1e-6);
  return buf;
}

ojson suite_options_json(const BiaxialSuiteOptions& o) { return options_json(o); }

nlohmann::ordered_json suite_summary_json(const BiaxialSuiteResult& r, const BiaxialSuiteOptions& o,
                                          const std::string& material_file) {
  ojson j{{"version", DEMCAL_VERSION},
          {"material", r.material},
          {"material_file", material_file},
          {"status", to_string(r.status)},
          {"message", r.message},
          {"all_finished", r.status == BiaxialSuiteResult::kOk || r.status == BiaxialSuiteResult::kNoEnvelope},
          {"thickness_m", r.thickness},
          {"seeds", o.seeds},
          {"confining_pressures", o.confining_pressures},
          {"units", units_json()},
          {"envelope", to_json(r.pooled.peak)},
          {"residual_envelope", to_json(r.pooled.residual)},
          {"seed_spread",
           {{"cohesion", spread_json(r.cohesion)},
            {"friction_angle_deg", spread_json(r.friction_angle_deg)},
            {"residual_cohesion", spread_json(r.residual_cohesion)},
            {"residual_friction_angle_deg", spread_json(r.residual_friction_angle_deg)},
            {"youngs_modulus", spread_json(r.youngs_modulus)},
            {"poisson_ratio", spread_json(r.poisson_ratio)}}}};
  j["by_seed"] = ojson::array();
  for (const SuiteSeed& s : r.seeds)
    j["by_seed"].push_back(ojson{{"seed", s.seed},
                                 {"specimen", specimen_json(s.specimen)},
                                 {"envelope", to_json(s.envelopes.peak)},
                                 {"residual_envelope", to_json(s.envelopes.residual)},
                                 {"mean_youngs_modulus", json_number(s.mean_youngs_modulus)},
                                 {"mean_poisson_ratio", json_number(s.mean_poisson_ratio)},
                                 {"all_converged", s.all_converged}});
  j["tests"] = ojson::array();
  for (const SuiteTest& t : r.tests) j["tests"].push_back(test_json(t));
  j["options"] = options_json(o);
  j["timing"] = ojson{{"wall_time_s", r.wall_time_s},
                      {"test_time_s", r.test_time_s},
                      {"tests_run", r.tests_run},
                      {"tests_converged", r.tests_converged},
                      {"tests_rerun_at_smaller_dt", r.tests_rerun_dt},
                      {"jobs", r.jobs},
                      {"worst_servo_deviation", r.worst_servo_deviation}};
  return j;
}

void write_suite_outputs(const BiaxialSuiteResult& r, const BiaxialSuiteOptions& o,
                         const std::string& material_file, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "curves", ec);
  if (ec) throw std::runtime_error("cannot create " + (dir / "curves").string() + ": " + ec.message());
  for (const SuiteTest& t : r.tests) {
    if (t.result.rows.empty() && !t.result.ok()) continue;  // nothing was run
    std::ostringstream curve;
    biaxial::write_biaxial_csv(t.result, curve);
    scene::write_file_atomically(dir / suite_curve_path(t), curve.str());
  }
  scene::write_file_atomically(dir / "tests.csv", tests_csv(r));
  scene::write_file_atomically(dir / "peaks.csv", peaks_csv(r, false));
  scene::write_file_atomically(dir / "residuals.csv", peaks_csv(r, true));
  scene::write_file_atomically(dir / "summary.json", suite_summary_json(r, o, material_file).dump(2) + "\n");
}

std::string suite_table(const BiaxialSuiteResult& r) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%6s %9s %-13s %10s %8s %10s %8s %6s %8s %7s\n", "seed", "sigma_3",
                "termination", "peak q", "eps_a", "residual q", "E", "nu", "servo", "time");
  out << line;
  std::snprintf(line, sizeof line, "%6s %9s %-13s %10s %8s %10s %8s %6s %8s %7s\n", "", "[MPa]", "", "[MPa]",
                "[-]", "[MPa]", "[GPa]", "[-]", "[%]", "[s]");
  out << line;
  for (const SuiteTest& t : r.tests) {
    const biaxial::BiaxialResult& x = t.result;
    std::snprintf(line, sizeof line, "%6llu %9.4g %-13s %10.4g %8.4f %10.4g %8.4g %6.3f %8.3g %7.1f\n",
                  static_cast<unsigned long long>(t.seed), t.confining_pressure * 1e-6,
                  biaxial::to_string(x.summary.termination), x.peak_deviator * 1e-6, x.axial_strain_at_peak,
                  x.residual_deviator * 1e-6, x.youngs_modulus * 1e-9, x.poisson_ratio,
                  100.0 * x.worst_servo_deviation, x.summary.total_time_s);
    out << line;
    if (!x.ok() && !x.summary.message.empty()) out << "       " << x.summary.message << "\n";
  }
  std::snprintf(line, sizeof line, "thickness t = %.4g m (stress = force / (length x t))\n", r.thickness);
  out << line;
  append_envelope_line(out, "peak envelope", r.pooled.peak);
  append_envelope_line(out, "residual envelope", r.pooled.residual);
  if (r.seeds.size() > 1) {
    std::snprintf(line, sizeof line,
                  "over %d seeds: c = %.4g +- %.2g MPa (std; range %.4g-%.4g), phi = %.4g +- %.2g deg "
                  "(range %.4g-%.4g)\n",
                  r.cohesion.count, r.cohesion.mean * 1e-6, r.cohesion.std_dev * 1e-6, r.cohesion.min * 1e-6,
                  r.cohesion.max * 1e-6, r.friction_angle_deg.mean, r.friction_angle_deg.std_dev,
                  r.friction_angle_deg.min, r.friction_angle_deg.max);
    out << line;
  }
  std::snprintf(line, sizeof line, "%d of %d tests converged, worst servo deviation %.3g %%, %.1f s wall (%.1f s of tests, %d jobs)\n",
                r.tests_converged, r.tests_run, 100.0 * r.worst_servo_deviation, r.wall_time_s, r.test_time_s,
                r.jobs);
  out << line;
  if (r.tests_rerun_dt > 0)
    out << r.tests_rerun_dt << " test" << (r.tests_rerun_dt == 1 ? " was" : "s were")
        << " rerun at a smaller dt after the time-step guard (summary.json: tests[].dt_reruns, dt_s)\n";
  return out.str();
}

}  // namespace demcal::calibration
