#include "calibration/objective.h"

#include <cmath>
#include <stdexcept>

namespace demcal::calibration {

SuiteObjective::SuiteObjective(biaxial::DemMaterial base, ParameterSpace space, TargetSet targets,
                               BiaxialSuiteOptions suite, EvaluationLog* log)
    : base_(std::move(base)), space_(std::move(space)), targets_(std::move(targets)), suite_(std::move(suite)),
      log_(log) {
  std::string why;
  if (!space_.IsValid(&why)) throw std::invalid_argument("parameter space: " + why);
  if (!targets_.IsValid(&why)) throw std::invalid_argument("targets: " + why);
  if (!suite_.IsValid(&why)) throw std::invalid_argument("suite: " + why);
}

biaxial::DemMaterial SuiteObjective::material(const std::vector<double>& values) const {
  return space_.apply(base_, values);
}

std::vector<LogColumn> SuiteObjective::parameter_columns() const {
  std::vector<LogColumn> c;
  for (const Parameter& p : space_.parameters) c.push_back({p.name, find_material_parameter(p.name)->unit});
  return c;
}

std::vector<LogColumn> SuiteObjective::observable_columns() const {
  std::vector<LogColumn> c;
  for (const Target& t : targets_.targets) {
    std::string unit;
    is_observable(t.observable, &unit);
    c.push_back({t.observable, unit});
  }
  return c;
}

Evaluation SuiteObjective::evaluate(const std::vector<double>& values) {
  Evaluation e;
  if (log_) {
    if (auto r = log_->find(values)) {
      e.record = *r;
      e.from_log = true;
      return e;
    }
  }
  EvaluationRecord& r = e.record;
  r.parameters = values;
  const std::size_t nt = targets_.targets.size();
  r.observables.assign(nt, std::nan(""));
  r.residuals.assign(nt, std::nan(""));
  r.objective = std::nan("");
  const biaxial::DemMaterial m = material(values);
  std::string why;
  if (!m.IsValid(&why)) {
    r.status = "invalid_material";
    r.message = why;
  } else {
    const BiaxialSuiteResult s = run_biaxial_suite(m, suite_);
    ++simulations_;
    r.wall_time_s = s.wall_time_s;
    for (std::size_t k = 0; k < nt; ++k) r.observables[k] = suite_observable(s, targets_.targets[k].observable);
    r.residuals = target_residuals(targets_, s);
    double sum = 0.0;
    bool finite = true;
    for (double x : r.residuals) {
      finite = finite && std::isfinite(x);
      sum += x * x;
    }
    if (!s.ok()) {
      r.status = to_string(s.status);
      r.message = s.message;
    } else if (!finite) {
      r.status = "no_observable";
      r.message = "an observable of the targets is not defined for this suite";
    } else {
      r.status = "ok";
      r.objective = sum;
    }
  }
  if (log_) r = log_->append(r);
  return e;
}

}  // namespace demcal::calibration
