#include "calibration/ceres_search.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <ceres/ceres.h>

namespace demcal::calibration {

namespace {

class DifferencedCost : public ceres::CostFunction {
 public:
  DifferencedCost(const UnitResiduals& f, int m, int n, double h, CeresSearchResult& stats)
      : f_(f), m_(m), n_(n), h_(h), stats_(stats) {
    set_num_residuals(m);
    mutable_parameter_block_sizes()->push_back(n);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    std::vector<double> u(parameters[0], parameters[0] + n_);
    const auto r0 = call(u, true);
    if (!r0) return false;
    std::copy(r0->begin(), r0->end(), residuals);
    if (!jacobians || !jacobians[0]) return true;
    double* jac = jacobians[0];  // row-major m x n
    for (int k = 0; k < n_; ++k) {
      const double up = std::min(1.0, u[k] + h_), down = std::max(0.0, u[k] - h_);
      std::vector<double> a = u, b = u;
      a[k] = up;
      b[k] = down;
      const auto ra = call(a, false);
      const auto rb = call(b, false);
      // A failed side falls back to the one-sided difference with the centre value (a point
      // next to a region where the runs fail still has a slope); both sides failed: false.
      if (ra && rb)
        for (int i = 0; i < m_; ++i) jac[i * n_ + k] = ((*ra)[i] - (*rb)[i]) / (up - down);
      else if (ra && up > u[k])
        for (int i = 0; i < m_; ++i) jac[i * n_ + k] = ((*ra)[i] - (*r0)[i]) / (up - u[k]);
      else if (rb && down < u[k])
        for (int i = 0; i < m_; ++i) jac[i * n_ + k] = ((*r0)[i] - (*rb)[i]) / (u[k] - down);
      else
        return false;
    }
    return true;
  }

 private:
  std::optional<std::vector<double>> call(const std::vector<double>& u, bool value) const {
    ++stats_.evaluations;
    std::optional<std::vector<double>> r;
    try {
      r = f_(u);
    } catch (const std::exception&) {
      r.reset();
    }
    bool finite = r && static_cast<int>(r->size()) == m_;
    if (finite)
      for (double x : *r) finite = finite && std::isfinite(x);
    if (!finite) {
      ++stats_.failures;
      return std::nullopt;
    }
    if (value) {
      double c = 0.0;
      for (double x : *r) c += 0.5 * x * x;
      stats_.cost_history.push_back(c);
    }
    return r;
  }

  const UnitResiduals& f_;
  int m_, n_;
  double h_;
  CeresSearchResult& stats_;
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
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    r.iterations = static_cast<int>(summary.iterations.size());
    r.best_unit = x;
    r.best_cost = summary.final_cost;
    r.ok = summary.IsSolutionUsable();
    r.message = summary.BriefReport();
  } catch (const std::exception& e) {
    r.message = std::string("ceres stopped: ") + e.what();
  }
  return r;
}

}  // namespace demcal::calibration
