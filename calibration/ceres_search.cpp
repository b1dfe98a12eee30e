#include "calibration/ceres_search.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <ceres/ceres.h>

namespace demcal::calibration {

namespace {

// The point and its 2n difference points go to the batch function together (the values of a
// Jacobian are independent simulations that can run at the same time).
class DifferencedCost : public ceres::CostFunction {
 public:
  DifferencedCost(const UnitBatch& f, int m, int n, double h, CeresSearchResult& stats)
      : f_(f), m_(m), n_(n), h_(h), stats_(stats) {
    set_num_residuals(m);
    mutable_parameter_block_sizes()->push_back(n);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::vector<double> u(parameters[0], parameters[0] + n_);
    const bool want_jacobian = jacobians && jacobians[0];
    std::vector<UnitPoint> points = {u};
    std::vector<double> up(n_), down(n_);
    if (want_jacobian) {
      for (int k = 0; k < n_; ++k) {
        up[k] = std::min(1.0, u[k] + h_);
        down[k] = std::max(0.0, u[k] - h_);
        std::vector<double> a = u, b = u;
        a[k] = up[k];
        b[k] = down[k];
        points.push_back(a);
        points.push_back(b);
      }
    }
    const std::vector<std::optional<std::vector<double>>> r = call(points);
    const auto& r0 = r[0];
    if (!r0) return false;
    std::copy(r0->begin(), r0->end(), residuals);
    double c = 0.0;
    for (double x : *r0) c += 0.5 * x * x;
    stats_.cost_history.push_back(c);
    if (!want_jacobian) return true;
    double* jac = jacobians[0];  // row-major m x n
    for (int k = 0; k < n_; ++k) {
      const auto& ra = r[1 + 2 * k];
      const auto& rb = r[2 + 2 * k];
      // A failed side falls back to the one-sided difference with the centre value (a point
      // next to a region where the runs fail still has a slope); both sides failed: false.
      if (ra && rb && up[k] > down[k])
        for (int i = 0; i < m_; ++i) jac[i * n_ + k] = ((*ra)[i] - (*rb)[i]) / (up[k] - down[k]);
      else if (ra && up[k] > u[k])
        for (int i = 0; i < m_; ++i) jac[i * n_ + k] = ((*ra)[i] - (*r0)[i]) / (up[k] - u[k]);
      else if (rb && down[k] < u[k])
        for (int i = 0; i < m_; ++i) jac[i * n_ + k] = ((*r0)[i] - (*rb)[i]) / (u[k] - down[k]);
      else
        return false;
    }
    return true;
  }

 private:
  std::vector<std::optional<std::vector<double>>> call(const std::vector<UnitPoint>& points) const {
    stats_.evaluations += static_cast<int>(points.size());
    ++stats_.batches;
    std::vector<std::optional<std::vector<double>>> r;
    try {
      r = f_(points);
    } catch (const std::exception&) {
      r.clear();
    }
    r.resize(points.size());
    for (auto& x : r) {
      bool finite = x && static_cast<int>(x->size()) == m_;
      if (finite)
        for (double v : *x) finite = finite && std::isfinite(v);
      if (!finite) {
        ++stats_.failures;
        x.reset();
      }
    }
    return r;
  }

  const UnitBatch& f_;
  int m_, n_;
  double h_;
  CeresSearchResult& stats_;
};

// Ends the solve when options.should_stop says so (e.g. every target hit).
class StopCallback : public ceres::IterationCallback {
 public:
  explicit StopCallback(const std::function<bool()>& stop, bool& stopped) : stop_(stop), stopped_(stopped) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (stop_ && stop_()) {
      stopped_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<bool()>& stop_;
  bool& stopped_;
};

}  // namespace

bool CeresSearchOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (method != "levenberg_marquardt" && method != "dogleg")
    return fail("method '" + method + "' is not one of levenberg_marquardt, dogleg");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(difference_step > 0.0 && difference_step <= 0.5)) return fail("difference_step must be in (0, 0.5]");
  if (!(function_tolerance >= 0.0)) return fail("function_tolerance must be >= 0");
  return true;
}

CeresSearchResult ceres_search(const UnitResiduals& f, int residual_count, std::vector<double> start,
                               const CeresSearchOptions& o) {
  const UnitBatch batch = [&f](const std::vector<UnitPoint>& points) {
    std::vector<std::optional<std::vector<double>>> r;
    for (const UnitPoint& p : points) r.push_back(f(p));
    return r;
  };
  return ceres_search(batch, residual_count, std::move(start), o);
}

CeresSearchResult ceres_search(const UnitBatch& f, int residual_count, std::vector<double> start,
                               const CeresSearchOptions& o) {
  CeresSearchResult r;
  std::string why;
  if (!o.IsValid(&why)) {
    r.message = why;
    return r;
  }
  if (start.empty() || residual_count < 1) {
    r.message = "no parameters or no residuals";
    return r;
  }
  for (double& u : start) u = std::clamp(std::isfinite(u) ? u : 0.5, 0.0, 1.0);
  const int n = static_cast<int>(start.size());
  try {
    ceres::Problem problem;
    std::vector<double> x = start;
    problem.AddResidualBlock(new DifferencedCost(f, residual_count, n, o.difference_step, r), nullptr, x.data());
    for (int k = 0; k < n; ++k) {
      problem.SetParameterLowerBound(x.data(), k, 0.0);
      problem.SetParameterUpperBound(x.data(), k, 1.0);
    }
    ceres::Solver::Options so;
    so.trust_region_strategy_type = o.method == "dogleg" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = o.function_tolerance;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    StopCallback stop(o.should_stop, r.stopped);
    so.callbacks.push_back(&stop);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    r.iterations = static_cast<int>(summary.iterations.size());
    r.best_unit = x;
    r.best_cost = summary.final_cost;
    r.ok = summary.IsSolutionUsable();
    r.message = r.stopped ? "stopped on request (should_stop); " + summary.BriefReport() : summary.BriefReport();
  } catch (const std::exception& e) {
    r.message = std::string("ceres stopped: ") + e.what();
  }
  return r;
}

}  // namespace demcal::calibration
