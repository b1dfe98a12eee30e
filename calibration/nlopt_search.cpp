#include "calibration/nlopt_search.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <nlopt.hpp>

namespace demcal::calibration {

namespace {

struct Method {
  const char* name;
  nlopt::algorithm algorithm;
};

const std::vector<Method>& methods() {
  static const std::vector<Method> m = {
      {"bobyqa", nlopt::LN_BOBYQA},      {"neldermead", nlopt::LN_NELDERMEAD},
      {"cobyla", nlopt::LN_COBYLA},      {"direct_l", nlopt::GN_DIRECT_L},
      {"crs2", nlopt::GN_CRS2_LM},       {"isres", nlopt::GN_ISRES},
  };
  return m;
}

struct Context {
  const UnitObjective* f;
  const NloptSearchOptions* options;
  SearchResult* result;
};

double trampoline(const std::vector<double>& x, std::vector<double>& /*grad: derivative-free*/, void* data) {
  Context& c = *static_cast<Context*>(data);
  SearchResult& r = *c.result;
  ++r.evaluations;
  std::optional<double> v;
  try {
    v = (*c.f)(x);
  } catch (const std::exception& e) {
    r.message = std::string("objective threw: ") + e.what();
    v.reset();
  }
  double seen = c.options->failure_penalty;
  if (v && std::isfinite(*v)) {
    seen = *v;
    if (*v < r.best_value) {
      r.best_value = *v;
      r.best_unit = x;
    }
  } else {
    ++r.failures;
  }
  r.best_so_far.push_back(r.best_value);
  if (c.options->should_stop && c.options->should_stop()) {
    r.stopped = true;
    throw nlopt::forced_stop();
  }
  return seen;
}

std::string stop_reason(nlopt::result code) {
  switch (code) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stop value reached";
    case nlopt::FTOL_REACHED: return "value tolerance reached";
    case nlopt::XTOL_REACHED: return "step tolerance reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation limit reached";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    default: return "nlopt code " + std::to_string(static_cast<int>(code));
  }
}

}  // namespace

const std::vector<std::string>& nlopt_method_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Method& m : methods()) n.push_back(m.name);
    return n;
  }();
  return names;
}

bool NloptSearchOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  const auto& names = nlopt_method_names();
  if (std::find(names.begin(), names.end(), method) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return fail("method '" + method + "' is not one of " + list);
  }
  if (max_evaluations < 1) return fail("max_evaluations must be >= 1");
  if (!(xtol_rel >= 0.0) || !(ftol_abs >= 0.0)) return fail("tolerances must be >= 0");
  if (!(initial_step > 0.0 && initial_step <= 1.0)) return fail("initial_step must be in (0, 1]");
  if (!std::isfinite(failure_penalty)) return fail("failure_penalty must be finite");
  return true;
}

SearchResult nlopt_search(const UnitObjective& f, std::vector<double> start, const NloptSearchOptions& o) {
  SearchResult r;
  std::string why;
  if (!o.IsValid(&why)) {
    r.message = why;
    return r;
  }
  if (start.empty()) {
    r.message = "no parameters to search";
    return r;
  }
  for (double& u : start) u = std::clamp(std::isfinite(u) ? u : 0.5, 0.0, 1.0);
  const unsigned n = static_cast<unsigned>(start.size());
  nlopt::algorithm algorithm = nlopt::LN_BOBYQA;
  for (const Method& m : methods())
    if (o.method == m.name) algorithm = m.algorithm;
  try {
    nlopt::srand(o.seed);
    nlopt::opt opt(algorithm, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_maxeval(o.max_evaluations);
    opt.set_xtol_rel(o.xtol_rel);
    if (o.ftol_abs > 0.0) opt.set_ftol_abs(o.ftol_abs);
    opt.set_stopval(o.stop_value);
    opt.set_initial_step(std::vector<double>(n, o.initial_step));
    Context c{&f, &o, &r};
    opt.set_min_objective(trampoline, &c);
    double value = 0.0;
    const nlopt::result code = opt.optimize(start, value);
    if (r.message.empty()) r.message = stop_reason(code);
    r.ok = !r.best_unit.empty();
    if (!r.ok) r.message = "no successful evaluation (" + r.message + ")";
  } catch (const std::exception& e) {
    r.ok = !r.best_unit.empty();
    r.message = r.stopped ? "stopped on request (should_stop)" : std::string("nlopt stopped: ") + e.what();
  }
  return r;
}

}  // namespace demcal::calibration
