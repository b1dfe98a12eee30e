#include "calibration/confidence.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "experiments/scene/json_number.h"

namespace demcal::calibration {

namespace {
using ojson = nlohmann::ordered_json;
using scene::json_number;
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % of the normal distribution
}  // namespace

double unit_to_value(const Parameter& p, double u) {
  if (p.scaling == Scaling::kLog) return p.lower * std::pow(p.upper / p.lower, u);
  return p.lower + u * (p.upper - p.lower);
}

std::vector<std::vector<double>> local_slopes(
    const std::vector<std::pair<std::vector<double>, std::vector<double>>>& pts, const std::vector<double>& u0,
    int n, int m, int* used) {
  std::vector<std::pair<double, std::size_t>> by_distance;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    double d = 0.0;
    for (int j = 0; j < n; ++j) d += (pts[k].first[j] - u0[j]) * (pts[k].first[j] - u0[j]);
    by_distance.emplace_back(d, k);
  }
  std::sort(by_distance.begin(), by_distance.end());
  const int use = std::min<int>(static_cast<int>(pts.size()), 3 * n + 3);
  if (used) *used = use;
  Eigen::MatrixXd a(use, n + 1), b(use, m);
  for (int row = 0; row < use; ++row) {
    const auto& p = pts[by_distance[row].second];
    a(row, 0) = 1.0;
    for (int j = 0; j < n; ++j) a(row, j + 1) = p.first[j] - u0[j];
    for (int i = 0; i < m; ++i) b(row, i) = p.second[i];
  }
  const Eigen::MatrixXd coef = a.completeOrthogonalDecomposition().solve(b);  // (n+1) x m
  std::vector<std::vector<double>> out(n, std::vector<double>(m));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) out[j][i] = coef(j + 1, i);
  return out;
}

ConfidenceRegion confidence_region(const ParameterSpace& space, const std::vector<double>& u0,
                                   const std::vector<std::pair<std::vector<double>, std::vector<double>>>& pts,
                                   const std::vector<double>& noise) {
  ConfidenceRegion out;
  const int n = space.size();
  const int m = static_cast<int>(noise.size());
  out.observable_noise = noise;
  if (m < n) {
    out.message = std::to_string(m) + " targets for " + std::to_string(n) +
                  " parameters: a combination of parameters is not identifiable from these targets";
    return out;
  }
  for (double s : noise)
    if (!(s > 0.0) || !std::isfinite(s)) {
      out.message = "no specimen noise of the targets (search on several seeds, or validate on two or more)";
      return out;
    }
  if (static_cast<int>(pts.size()) < n + 1) {
    out.message = "too few successful evaluations (" + std::to_string(pts.size()) + ") for a local model";
    return out;
  }
  const std::vector<std::vector<double>> slopes = local_slopes(pts, u0, n, m, &out.points_used);
  Eigen::MatrixXd jac(m, n);  // dy_i / du_j
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) jac(i, j) = slopes[j][i];
  Eigen::MatrixXd whitened = jac;
  for (int i = 0; i < m; ++i) whitened.row(i) /= noise[i];
  const Eigen::MatrixXd fisher = whitened.transpose() * whitened;  // J^T S^-1 J
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(whitened);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv.size() == n && sv[n - 1] > 1e-12 * sv[0])) {
    out.message = "the local Jacobian is rank deficient: a combination of parameters does not move the targets";
    return out;
  }
  const Eigen::MatrixXd cov = fisher.inverse();
  for (int j = 0; j < n; ++j) {
    const Parameter& p = space.parameters[j];
    ParameterInterval x;
    x.name = p.name;
    x.unit_std = std::sqrt(cov(j, j));
    const double lo = u0[j] - kZ95 * x.unit_std, hi = u0[j] + kZ95 * x.unit_std;
    x.value = unit_to_value(p, u0[j]);
    x.lower95 = unit_to_value(p, lo);
    x.upper95 = unit_to_value(p, hi);
    x.beyond_bounds = lo < 0.0 || hi > 1.0;
    out.parameters.push_back(x);
  }
  out.correlation.assign(n, std::vector<double>(n, 0.0));
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) out.correlation[j][k] = cov(j, k) / std::sqrt(cov(j, j) * cov(k, k));
  out.ok = true;
  return out;
}

nlohmann::ordered_json confidence_json(const ConfidenceRegion& r) {
  ojson noise = ojson::array();
  for (double s : r.observable_noise) noise.push_back(json_number(s));
  ojson corr = ojson::array();
  for (const auto& row : r.correlation) {
    ojson x = ojson::array();
    for (double v : row) x.push_back(json_number(v));
    corr.push_back(x);
  }
  ojson params = ojson::array();
  for (const ParameterInterval& p : r.parameters)
    params.push_back({{"name", p.name},
                      {"value", p.value},
                      {"lower95", json_number(p.lower95)},
                      {"upper95", json_number(p.upper95)},
                      {"unit_std", json_number(p.unit_std)},
                      {"beyond_bounds", p.beyond_bounds}});
  return ojson{{"ok", r.ok},
               {"message", r.message},
               {"method", "local linear model of the observables (3 n + 3 nearest evaluations), "
                          "Cov(u) = (J^T S^-1 J)^-1 with S the specimen noise of the judged mean"},
               {"noise_from", r.noise},
               {"seeds", r.seeds},
               {"points_used", r.points_used},
               {"observable_noise", noise},
               {"parameters", params},
               {"correlation", corr}};
}

}  // namespace demcal::calibration
