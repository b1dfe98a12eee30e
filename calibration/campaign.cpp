#include "calibration/campaign.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include <Eigen/Dense>

#include "calibration/ceres_search.h"
#include "calibration/model_hints.h"
#include "calibration/nlopt_search.h"
#include "calibration/objective.h"
#include "calibration/surrogate.h"

namespace demcal::calibration {

namespace {

using Clock = std::chrono::steady_clock;

std::string fmt(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// The objective seen through the unit cube, with the budget, the hit test and the history.
class Tracker {
 public:
  Tracker(const CampaignConfig& c, SuiteObjective& f, const CampaignRunOptions& o)
      : c_(c), f_(f), o_(o), start_(Clock::now()) {}

  /// Residuals of a batch of unit points; nullopt for failures and for points over the budget.
  std::vector<std::optional<std::vector<double>>> residuals(const std::vector<UnitPoint>& unit) {
    ask_interrupt();
    ++batches_;
    std::vector<std::optional<std::vector<double>>> out(unit.size());
    std::vector<std::vector<double>> values;
    std::vector<std::size_t> where;
    for (std::size_t k = 0; k < unit.size(); ++k) {
      std::vector<double> v = c_.space.from_unit(unit[k]);
      const bool known = seen_.count(v) > 0;
      if (!known && (stop_ || static_cast<int>(seen_.size() + values.size()) >= c_.method.max_evaluations)) {
        exhausted_ = exhausted_ || !stop_;
        continue;  // over the budget (or after a hit): not run
      }
      values.push_back(std::move(v));
      where.push_back(k);
    }
    if (values.empty()) return out;
    const std::vector<Evaluation> ev = f_.evaluate_batch(values);
    for (std::size_t i = 0; i < ev.size(); ++i) {
      note(values[i], ev[i]);
      if (ev[i].ok()) out[where[i]] = ev[i].record.residuals;
    }
    ask_interrupt();
    return out;
  }

  /// CampaignRunOptions::interrupt: once it says stop, no point is run any more and the
  /// methods see should_stop(), as after a hit.
  void ask_interrupt() {
    if (interrupted_ || !o_.interrupt || !o_.interrupt()) return;
    interrupted_ = true;
    stop_ = true;
  }
  bool interrupted() const { return interrupted_; }

  std::optional<double> objective(const UnitPoint& u) {
    const auto r = residuals({u});
    if (!r[0]) return std::nullopt;
    double s = 0.0;
    for (double x : *r[0]) s += x * x;
    return s;
  }

  bool should_stop() const { return stop_ || exhausted_; }
  bool hit() const { return hit_; }
  bool exhausted() const { return exhausted_; }
  int batches() const { return batches_; }

  void fill(CampaignResult& r) const {
    r.points = static_cast<int>(seen_.size());
    r.simulations = simulations_;
    r.from_log = from_log_;
    r.failures = failures_;
    r.tests_rerun_dt = tests_rerun_dt_;
    r.points_with_dt_reruns = points_with_dt_reruns_;
    r.batches = batches_;
    r.history = history_;
    if (best_) {
      r.has_best = true;
      r.best = *best_;
      r.best_unit = c_.space.to_unit(best_->parameters);
    }
  }
  /// Successful points: unit coordinates and residuals (for the diagnosis).
  const std::vector<std::pair<std::vector<double>, std::vector<double>>>& successes() const { return ok_points_; }
  /// The same points with their observables (for the confidence region).
  const std::vector<std::pair<std::vector<double>, std::vector<double>>>& observed() const { return ok_observed_; }

 private:
  void note(const std::vector<double>& v, const Evaluation& e) {
    if (!seen_.insert(v).second) return;  // asked before: counted once
    if (e.from_log) ++from_log_;
    else ++simulations_;
    const EvaluationRecord& rec = e.record;
    tests_rerun_dt_ += rec.dt_reruns;
    if (rec.dt_reruns > 0) ++points_with_dt_reruns_;
    CampaignStep step;
    step.point = static_cast<int>(seen_.size());
    step.simulations = simulations_;
    step.log_index = rec.index;
    step.objective = rec.objective;
    if (e.ok()) {
      ok_points_.emplace_back(c_.space.to_unit(rec.parameters), rec.residuals);
      ok_observed_.emplace_back(ok_points_.back().first, rec.observables);
      if (!best_ || rec.objective < best_->objective) best_ = rec;
      bool all = true;
      for (double x : rec.residuals) all = all && std::abs(x) < c_.method.hit_threshold;
      if (all) {
        hit_ = true;
        stop_ = true;
      }
    } else {
      ++failures_;
    }
    step.best_objective = best_ ? best_->objective : std::nan("");
    step.best_observables = best_ ? best_->observables : std::vector<double>(c_.targets.targets.size(), std::nan(""));
    step.elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
    history_.push_back(step);
    if (o_.progress) {
      std::ostringstream s;
      s << "[" << step.point << "/" << c_.method.max_evaluations << "] " << (e.from_log ? "(log) " : "");
      for (std::size_t k = 0; k < c_.space.parameters.size(); ++k)
        s << c_.space.parameters[k].name << "=" << fmt(rec.parameters[k]) << " ";
      if (e.ok()) {
        s << "->";
        for (std::size_t k = 0; k < c_.targets.targets.size(); ++k) {
          const Target& t = c_.targets.targets[k];
          std::string unit;
          is_observable(t.observable, &unit);
          const bool pa = unit == "Pa";  // pascals in MPa, anything else in its unit
          s << " " << t.observable << "="
            << (pa ? fmt(rec.observables[k] / 1e6) + " MPa" : fmt(rec.observables[k]) + (unit == "-" || unit.empty() ? "" : " " + unit));
        }
        s << "  objective " << fmt(rec.objective) << (hit_ ? "  HIT" : "");
      } else {
        s << "-> " << rec.status << ": " << rec.message;
      }
      s << "  (" << fmt(rec.wall_time_s, 3) << " s)";
      o_.progress(s.str());
    }
  }

  const CampaignConfig& c_;
  SuiteObjective& f_;
  const CampaignRunOptions& o_;
  Clock::time_point start_;
  std::set<std::vector<double>> seen_;  // distinct points asked (physical values)
  std::optional<EvaluationRecord> best_;
  std::vector<std::pair<std::vector<double>, std::vector<double>>> ok_points_, ok_observed_;
  std::vector<CampaignStep> history_;
  int simulations_ = 0, from_log_ = 0, failures_ = 0, batches_ = 0;
  int tests_rerun_dt_ = 0, points_with_dt_reruns_ = 0;
  bool hit_ = false, stop_ = false, exhausted_ = false, interrupted_ = false;
};

// When the targets were not all hit: a linear model of the residuals around the best point
// (least squares over its nearest successful neighbours) says, for each unmet target, which
// way it would improve, whether a bound is in the way, and which other targets would get
// worse on the way.
std::vector<std::string> diagnose(const CampaignConfig& c, const CampaignResult& r,
                                  const std::vector<std::pair<std::vector<double>, std::vector<double>>>& pts) {
  std::vector<std::string> out;
  const int n = c.space.size();
  const int m = static_cast<int>(c.targets.targets.size());
  const std::vector<double>& u0 = r.best_unit;
  for (int j = 0; j < n; ++j) {
    if (u0[j] <= 0.01) out.push_back("parameter " + c.space.parameters[j].name + " is at its lower bound");
    if (u0[j] >= 0.99) out.push_back("parameter " + c.space.parameters[j].name + " is at its upper bound");
  }
  // What could reach a target the parameters do not: the model or key to change (model_hints.h).
  auto hint = [&](int i) {
    const std::string h = model_hint(c.targets.targets[i].observable, r.best.residuals[i] > 0, c.material, c.space);
    return h.empty() ? std::string() : "; " + h;
  };
  if (static_cast<int>(pts.size()) < n + 1) {
    out.push_back("too few successful evaluations (" + std::to_string(pts.size()) +
                  ") for a local model of the residuals");
    return out;  // (no model hint: with so few points the search may only have run out of budget)
  }
  int use = 0;
  const std::vector<std::vector<double>> slopes = local_slopes(pts, u0, n, m, &use);
  Eigen::MatrixXd grad(n, m);  // d r_i / d u_j
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) grad(j, i) = slopes[j][i];
  const std::vector<double>& res = r.best.residuals;
  const double hit = c.method.hit_threshold;
  // Where the linear model puts the solution of a set of targets (least squares, then clamped
  // into the cube), and the model's residuals there.
  auto solve = [&](const std::vector<int>& rows) {
    Eigen::MatrixXd g(rows.size(), n);
    Eigen::VectorXd rhs(rows.size());
    for (std::size_t q = 0; q < rows.size(); ++q) {
      g.row(q) = grad.col(rows[q]).transpose();
      rhs[q] = -res[rows[q]];
    }
    Eigen::VectorXd step = g.completeOrthogonalDecomposition().solve(rhs);
    for (int k = 0; k < n; ++k) step[k] = std::clamp(u0[k] + step[k], 0.0, 1.0) - u0[k];
    std::vector<double> predicted(m);
    for (int q = 0; q < m; ++q) predicted[q] = res[q] + grad.col(q).dot(step);
    return predicted;
  };
  std::vector<int> all(m);
  for (int q = 0; q < m; ++q) all[q] = q;
  const std::vector<double> joint = solve(all);
  bool joint_ok = true;
  for (double x : joint) joint_ok = joint_ok && std::abs(x) < hit;
  if (joint_ok) {
    out.push_back("a linear model of the residuals around the closest point (" + std::to_string(use) +
                  " nearest runs) puts a point hitting every target inside the bounds: the targets do not "
                  "conflict; the search ran out of budget, or the suite's noise at this scale hides the last "
                  "step (more evaluations, a larger specimen or more seeds)");
    return out;
  }
  for (int i : r.unmet) {
    const std::string& ti = c.targets.targets[i].observable;
    const std::string way = res[i] > 0 ? "too high" : "too low";
    const std::vector<double> alone = solve({i});
    if (!(std::abs(alone[i]) < hit)) {
      std::string list;
      for (int k = 0; k < n; ++k) {
        const double g = grad(k, i) * (res[i] > 0 ? -1.0 : 1.0);  // the way that helps
        if ((u0[k] <= 0.01 && g < 0) || (u0[k] >= 0.99 && g > 0)) list += (list.empty() ? "" : ", ") + c.space.parameters[k].name;
      }
      out.push_back("target " + ti + " is " + way + " and out of reach within the bounds even alone" +
                    (list.empty() ? std::string(" (the parameters move it too little)") : " (the bound of " + list + " is in the way)") +
                    hint(i));
      continue;
    }
    for (int k = 0; k < m; ++k) {
      if (k == i) continue;
      if (!(std::abs(alone[k]) < hit))
        out.push_back("targets " + ti + " and " + c.targets.targets[k].observable + " conflict: where " + ti +
                      " is hit, " + c.targets.targets[k].observable + " is off by " +
                      std::to_string(std::abs(alone[k])) + " tolerances (linear model within the bounds)");
    }
  }
  return out;
}

}  // namespace

const char* to_string(CampaignResult::Status s) {
  switch (s) {
    case CampaignResult::kHit: return "hit";
    case CampaignResult::kNotReached: return "not_reached";
    case CampaignResult::kFailed: return "failed";
    case CampaignResult::kInterrupted: return "interrupted";
  }
  return "?";
}

CampaignResult run_campaign(const CampaignConfig& c, const CampaignRunOptions& o) {
  const auto t0 = Clock::now();
  CampaignResult r;
  r.method = c.method.name;
  std::filesystem::create_directories(o.out_dir);
  // Probe objective for the log's columns (the log must exist before the real objective).
  SuiteObjective probe(c.material, c.space, c.targets, c.tests, nullptr);
  EvaluationLog log(o.out_dir / "evaluations.csv", probe.parameter_columns(), probe.observable_columns(),
                    o.resume, "campaign " + c.name + " (" + c.file.string() + ")", c.tests.suite.seeds.size() > 1);
  SuiteObjective f(c.material, c.space, c.targets, c.tests, &log);
  if (o.runner) f.set_runner(o.runner);
  LocalRunner local;
  r.cores = o.runner ? o.runner->cores() : local.cores();
  Tracker tracker(c, f, o);
  const std::vector<double> start = c.space.to_unit(c.start);
  const int m = static_cast<int>(c.targets.targets.size());
  const UnitBatch batch = [&](const std::vector<UnitPoint>& p) { return tracker.residuals(p); };
  std::string method_message;
  const std::string& name = c.method.name;
  if (name == "surrogate") {
    SurrogateSearchOptions so;
    so.max_evaluations = c.method.max_evaluations;
    so.hit_threshold = c.method.hit_threshold;
    so.seed = c.method.seed;
    so.initial_points = c.method.initial_points;
    const SurrogateSearchResult s = surrogate_search(batch, m, start, so);
    method_message = s.message;
  } else if (name == "ceres_lm" || name == "ceres_dogleg") {
    CeresSearchOptions co;
    co.method = name == "ceres_lm" ? "levenberg_marquardt" : "dogleg";
    co.max_iterations = c.method.max_evaluations;  // the budget stops it first
    co.difference_step = c.method.difference_step;
    co.should_stop = [&] { return tracker.should_stop(); };
    const CeresSearchResult s = ceres_search(batch, m, start, co);
    method_message = s.message;
  } else {
    NloptSearchOptions no;
    no.method = name;
    no.max_evaluations = c.method.max_evaluations;
    no.initial_step = c.method.initial_step;
    no.seed = c.method.seed;
    no.xtol_rel = 1e-3;
    no.should_stop = [&] { return tracker.should_stop(); };
    const SearchResult s = nlopt_search([&](const UnitPoint& u) { return tracker.objective(u); }, start, no);
    method_message = s.message;
  }
  tracker.fill(r);
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto interrupted = [&](const std::string& where) {
    r.status = CampaignResult::kInterrupted;
    r.message = "interrupted " + where + " after " + std::to_string(r.points) +
                " points; evaluations.csv holds every finished evaluation: resume continues the campaign";
    r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  };
  if (tracker.interrupted()) return interrupted("during the search");
  // After the search the interrupt is asked after each phase: the search asked it after its
  // last batch, and a Ctrl-C's cancellation ends a phase at once (solver/cancellation.h).
  const auto interrupt_asked = [&] { return o.interrupt && o.interrupt(); };
  if (!r.has_best) {
    r.status = CampaignResult::kFailed;
    r.message = "no successful evaluation (" + method_message + ")";
    return r;
  }
  for (int i = 0; i < m; ++i)
    if (!(std::abs(r.best.residuals[i]) < c.method.hit_threshold)) r.unmet.push_back(i);
  if (tracker.hit()) {
    r.status = CampaignResult::kHit;
    r.message = "every target hit after " + std::to_string(r.points) + " points (" + method_message + ")";
  } else {
    r.status = CampaignResult::kNotReached;
    r.message = std::string(tracker.exhausted() ? "evaluation budget used up" : "the method stopped") +
                " without hitting every target: the closest point is reported (" + method_message + ")";
    r.diagnosis = diagnose(c, r, tracker.successes());
  }
  // The calibrated material on fresh specimens (on this process's cores; with MPI on rank 0).
  if (!c.validation.seeds.empty()) {
    if (o.progress) o.progress("validation of the calibrated material on " + std::to_string(c.validation.seeds.size()) +
                               " fresh seeds ...");
    r.validation = validate(f.material(r.best.parameters), c.tests, c.targets, c.validation.seeds, local.cores());
    if (interrupt_asked()) return interrupted("during the validation");
    if (o.progress) {
      std::string line = "validation: " + r.validation.status + ",";
      for (const TargetValidation& t : r.validation.targets)
        line += " " + t.observable + " " + fmt(t.spread.mean) + " +- " + fmt(t.spread.std_error) + " (target " +
                fmt(t.target) +
                (!t.within_known ? ", no standard error from fewer than two seeds)"
                                 : t.within_two_stderr ? ", within 2 s.e.)" : ", NOT within 2 s.e.)");
      o.progress(line);
    }
  }
  // Confidence region: the noise of the judged observables is the search seeds' std / sqrt(K)
  // (K > 1), else one specimen's, measured on the validation seeds.
  {
    const std::size_t K = c.tests.suite.seeds.size();
    std::vector<double> noise(m, std::nan(""));
    std::string from;
    if (K > 1 && static_cast<int>(r.best.observable_std.size()) == m) {
      for (int i = 0; i < m; ++i) noise[i] = r.best.observable_std[i] / std::sqrt(static_cast<double>(K));
      from = "search seeds";
    } else if (K == 1 && r.validation.run && static_cast<int>(r.validation.targets.size()) == m) {
      for (int i = 0; i < m; ++i) noise[i] = r.validation.targets[i].spread.std_dev;
      from = "validation seeds (the noise of one specimen)";
    }
    r.confidence = confidence_region(c.space, r.best_unit, tracker.observed(), noise);
    r.confidence.noise = from;
    r.confidence.seeds = static_cast<int>(K);
    // The Bayesian posterior on the surrogate, with the same noise (posterior.h).
    if (c.bayesian.enabled) {
      if (o.progress) o.progress("posterior on the surrogate (" + std::to_string(c.bayesian.iterations) + " rounds of " +
                                 std::to_string(c.bayesian.points_per_iteration) + " simulations) ...");
      std::vector<double> steps;
      for (const ParameterInterval& p : r.confidence.parameters) steps.push_back(r.confidence.ok ? p.unit_std : 0.0);
      const PosteriorSimulate simulate = [&](const std::vector<std::vector<double>>& unit) {
        std::vector<std::vector<double>> values;
        for (const auto& u : unit) values.push_back(c.space.from_unit(u));
        const std::vector<Evaluation> ev = f.evaluate_batch(values);
        std::vector<std::optional<std::vector<double>>> out;
        for (const Evaluation& e : ev) {
          if (e.ok()) out.push_back(e.record.observables);
          else out.push_back(std::nullopt);
          if (!e.from_log) ++r.posterior_simulations_run;
        }
        return out;
      };
      r.posterior = posterior_filter(c.space, c.targets, r.best_unit, tracker.observed(), noise, steps, c.bayesian,
                                     simulate);
      if (interrupt_asked()) return interrupted("during the posterior");
      if (o.progress) o.progress("posterior: " + r.posterior.message);
    }
  }
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace demcal::calibration
