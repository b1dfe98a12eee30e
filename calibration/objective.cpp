#include "calibration/objective.h"

#include "solver/cancellation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace demcal::calibration {

SuiteObjective::SuiteObjective(biaxial::DemMaterial base, ParameterSpace space, TargetSet targets,
                               CampaignTests tests, EvaluationLog* log)
    : base_(std::move(base)), space_(std::move(space)), targets_(std::move(targets)), tests_(std::move(tests)),
      log_(log) {
  std::string why;
  if (!space_.IsValid(&why)) throw std::invalid_argument("parameter space: " + why);
  if (!targets_.IsValid(&why)) throw std::invalid_argument("targets: " + why);
  if (!tests_.IsValid(&why)) throw std::invalid_argument("tests: " + why);
  const std::vector<std::string> run = tests_.names();
  for (const Target& t : targets_.targets)
    for (const std::string& need : observable_tests(t.observable))
      if (std::find(run.begin(), run.end(), need) == run.end())
        throw std::invalid_argument("target " + t.observable + " needs the " + need + " test, which is not run");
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

EvaluationRecord SuiteObjective::simulate(const std::vector<double>& values, int jobs) const {
  EvaluationRecord r;
  r.parameters = values;
  const std::size_t nt = targets_.targets.size();
  r.observables.assign(nt, std::nan(""));
  r.residuals.assign(nt, std::nan(""));
  const bool several_seeds = tests_.seeds().size() > 1;
  if (several_seeds) r.observable_std.assign(nt, std::nan(""));
  r.objective = std::nan("");
  try {
    const biaxial::DemMaterial m = material(values);
    std::string why;
    if (!m.IsValid(&why)) {
      r.status = "invalid_material";
      r.message = why;
      return r;
    }
    CampaignTests tests = tests_;
    if (jobs > 0) tests.suite.jobs = jobs;
    const CampaignTestsResult s = run_campaign_tests(m, tests);
    r.wall_time_s = s.wall_time_s;
    for (std::size_t k = 0; k < nt; ++k) {
      const Target& t = targets_.targets[k];
      r.observables[k] = campaign_observable(s, t.observable);
      if (several_seeds) r.observable_std[k] = seed_spread(campaign_seed_observables(s, t.observable)).std_dev;
      r.residuals[k] = target_residual(t, r.observables[k]);
    }
    double sum = 0.0;
    bool finite = true;
    for (double x : r.residuals) {
      finite = finite && std::isfinite(x);
      sum += x * x;
    }
    r.dt_reruns = s.tests_rerun_dt;
    if (!s.ok()) {
      r.status = s.status;
      r.message = s.message;
    } else if (!finite) {
      r.status = "no_observable";
      r.message = "an observable of the targets is not defined for this suite";
    } else {
      r.status = "ok";
      r.objective = sum;
    }
  } catch (const std::exception& e) {
    r.status = "error";
    r.message = e.what();
  }
  if (r.dt_reruns > 0)
    r.message += (r.message.empty() ? "" : "; ") + std::string("dt reruns: ") + std::to_string(r.dt_reruns);
  return r;
}

Evaluation SuiteObjective::evaluate(const std::vector<double>& values) {
  return evaluate_batch({values}).front();
}

std::vector<Evaluation> SuiteObjective::evaluate_batch(const std::vector<std::vector<double>>& points) {
  std::vector<Evaluation> out(points.size());
  std::vector<std::vector<double>> to_run;
  std::vector<std::vector<std::size_t>> owners;  // batch indices of each point run
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (log_) {
      if (auto r = log_->find(points[k])) {
        out[k].record = *r;
        out[k].from_log = true;
        continue;
      }
    }
    const auto same = std::find(to_run.begin(), to_run.end(), points[k]);
    if (same != to_run.end()) {
      owners[same - to_run.begin()].push_back(k);
      continue;
    }
    to_run.push_back(points[k]);
    owners.push_back({k});
  }
  if (to_run.empty()) return out;
  const BatchRunner::Simulate sim = [this](const std::vector<double>& v, int jobs) { return simulate(v, jobs); };
  runner_->run(to_run, sim, [&](int i, EvaluationRecord r) {
    if (r.status != "invalid_material") ++simulations_;  // (nothing was run for those)
    if (cancellation_requested()) {
      // Its tests may have been stopped part-way (solver/cancellation.h): not a result, and
      // never logged, so that a resumed campaign runs the point again.
      r.status = "cancelled";
      r.message = "cancelled before it finished (not logged)";
    } else if (log_) {
      r = log_->append(r);
    }
    for (std::size_t n = 0; n < owners[i].size(); ++n) {
      Evaluation& e = out[owners[i][n]];
      e.record = r;
      e.from_log = n > 0;  // a repeat within the batch is served by the first
    }
    if (observer_) observer_(out[owners[i].front()]);
  });
  return out;
}

}  // namespace demcal::calibration
