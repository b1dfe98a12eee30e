#include "calibration/validation.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace demcal::calibration {

namespace {

using ojson = nlohmann::ordered_json;

ojson number(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

// Values in the observable's unit as a reader wants them: Pa as MPa, others as they are.
std::string shown(double v, const std::string& unit) {
  if (!std::isfinite(v)) return "-";
  char b[48];
  if (unit == "Pa") std::snprintf(b, sizeof b, "%.4g MPa", v * 1e-6);
  else if (unit == "deg") std::snprintf(b, sizeof b, "%.4g deg", v);
  else std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

ValidationResult validate(const biaxial::DemMaterial& material, const BiaxialSuiteOptions& suite,
                          const TargetSet& targets, const std::vector<uint64_t>& seeds, int jobs) {
  ValidationResult v;
  v.seeds = seeds;
  if (seeds.empty()) {
    v.message = "no validation seeds";
    return v;
  }
  BiaxialSuiteOptions o = suite;
  o.seeds = seeds;
  if (jobs > 0) o.jobs = jobs;
  const BiaxialSuiteResult s = run_biaxial_suite(material, o);
  v.run = true;
  v.status = to_string(s.status);
  v.message = s.message;
  v.tests_run = s.tests_run;
  v.tests_converged = s.tests_converged;
  v.tests_rerun_dt = s.tests_rerun_dt;
  v.wall_time_s = s.wall_time_s;
  v.all_within_two_stderr = true;
  for (const Target& t : targets.targets) {
    TargetValidation x;
    x.observable = t.observable;
    is_observable(t.observable, &x.unit);
    x.target = t.value;
    x.tolerance = t.tolerance;
    x.values = suite_seed_observables(s, t.observable);
    x.spread = seed_spread(x.values);
    x.within_known = x.spread.count >= 2 && std::isfinite(x.spread.std_error);
    const double miss = std::abs(x.spread.mean - t.value);
    x.within_two_stderr = x.within_known && miss <= 2.0 * x.spread.std_error;
    x.within_tolerance = std::isfinite(miss) && miss <= t.tolerance;
    v.all_within_two_stderr = v.all_within_two_stderr && x.within_known && x.within_two_stderr;
    v.targets.push_back(std::move(x));
  }
  return v;
}

nlohmann::ordered_json validation_json(const ValidationResult& v) {
  ojson seeds = ojson::array();
  for (uint64_t s : v.seeds) seeds.push_back(s);
  ojson j{{"run", v.run},
          {"status", v.status},
          {"message", v.message},
          {"seeds", seeds},
          {"all_within_two_stderr", v.all_within_two_stderr},
          {"tests_run", v.tests_run},
          {"tests_converged", v.tests_converged},
          {"tests_rerun_at_smaller_dt", v.tests_rerun_dt},
          {"wall_time_s", v.wall_time_s}};
  ojson targets = ojson::array();
  for (const TargetValidation& t : v.targets) {
    ojson values = ojson::array();
    for (double x : t.values) values.push_back(number(x));
    targets.push_back(ojson{{"observable", t.observable},
                            {"unit", t.unit},
                            {"target", t.target},
                            {"tolerance", t.tolerance},
                            {"values", values},
                            {"count", t.spread.count},
                            {"mean", number(t.spread.mean)},
                            {"std", number(t.spread.std_dev)},
                            {"stderr", number(t.spread.std_error)},
                            {"within_two_stderr", t.within_known ? ojson(t.within_two_stderr) : ojson(nullptr)},
                            {"within_tolerance", t.within_tolerance}});
  }
  j["targets"] = targets;
  return j;
}

std::string validation_markdown(const ValidationResult& v, bool search_hit) {
  std::ostringstream s;
  s << "## Validation on fresh specimens\n\n";
  if (!v.run) {
    s << "Not run (" << v.message << ").\n";
    return s.str();
  }
  s << "The calibrated material on seeds";
  for (uint64_t x : v.seeds) s << " " << x;
  s << " (not used by the search), the campaign's suite: " << v.tests_converged << " of " << v.tests_run
    << " tests converged";
  if (v.tests_rerun_dt > 0) s << ", " << v.tests_rerun_dt << " rerun at a smaller dt";
  s << ", " << std::lround(v.wall_time_s) << " s.\n\n";
  s << "| target | value | mean over the seeds | std | std. error | within 2 std. errors | within the tolerance |\n";
  s << "|---|---|---|---|---|---|---|\n";
  for (const TargetValidation& t : v.targets) {
    s << "| " << t.observable << " | " << shown(t.target, t.unit) << " +- " << shown(t.tolerance, t.unit)
      << " | " << shown(t.spread.mean, t.unit) << " (" << t.spread.count << " seeds) | "
      << shown(t.spread.std_dev, t.unit) << " | " << shown(t.spread.std_error, t.unit) << " | "
      << (t.within_known ? (t.within_two_stderr ? "yes" : "**no**") : "unknown") << " | "
      << (t.within_tolerance ? "yes" : "no") << " |\n";
  }
  s << "\n";
  if (v.all_within_two_stderr) {
    s << "Every target lies within two standard errors of the fresh specimens' mean.\n";
  } else if (search_hit) {
    s << "**The calibration hit its targets on its own seeds but not on fresh ones**: the targets "
         "marked no (or unknown) lie outside two standard errors of the mean over the validation "
         "seeds, i.e. the hit was a property of the search's specimens. Search on several seeds "
         "([suite] seeds) to calibrate the material rather than one specimen.\n";
  } else {
    s << "Not every target lies within two standard errors of the fresh specimens' mean (the search "
         "did not hit them on its own seeds either).\n";
  }
  return s.str();
}

}  // namespace demcal::calibration
