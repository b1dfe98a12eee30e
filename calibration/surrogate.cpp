#include "calibration/surrogate.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>
#include <nlopt.hpp>

namespace demcal::calibration {

namespace {

// Random numbers, written out so that a seed gives the same design with any standard
// library (std::mt19937_64's output sequence is fixed by the standard; its distributions and
// std::shuffle are not).

/// Uniform in [0, 1): the top 53 bits of one draw.
double uniform01(std::mt19937_64& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

/// Uniform in {0, .., n - 1}, n >= 1, without modulo bias (rejection of the incomplete top block).
uint64_t uniform_below(std::mt19937_64& engine, uint64_t n) {
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  const uint64_t limit = max - (max % n + 1) % n;  // values above `limit` are rejected
  uint64_t x = engine();
  while (x > limit) x = engine();
  return x % n;
}

/// Fisher-Yates.
void shuffle(std::vector<int>& v, std::mt19937_64& engine) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(uniform_below(engine, i));
    std::swap(v[i - 1], v[j]);
  }
}

/// A value of interval `cell` of `cells`, at fraction `t` in [0, 1) of it, such that
/// floor(cells * value) == cell even after rounding.
double in_cell(int cell, int cells, double t) {
  double x = (cell + t) / cells;
  const double low = static_cast<double>(cell) / cells;
  while (x > low && static_cast<int>(std::floor(x * cells)) > cell) x = std::nextafter(x, 0.0);
  while (static_cast<int>(std::floor(x * cells)) < cell) x = std::nextafter(x, 1.0);
  return x;
}

std::vector<UnitPoint> one_latin_hypercube(int points, int dims, std::mt19937_64& engine) {
  std::vector<UnitPoint> design(points, UnitPoint(dims));
  std::vector<int> cells(points);
  for (int k = 0; k < dims; ++k) {
    std::iota(cells.begin(), cells.end(), 0);
    shuffle(cells, engine);
    for (int i = 0; i < points; ++i) design[i][k] = in_cell(cells[i], points, uniform01(engine));
  }
  return design;
}

double squared_distance(const UnitPoint& a, const UnitPoint& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}

double max_norm_distance(const UnitPoint& a, const UnitPoint& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

/// A seed for the design of trust-region iteration `iteration` (splitmix64 of both).
uint64_t derived_seed(uint64_t seed, uint64_t iteration) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (iteration + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Fitting helpers.

/// Centre and half-width of the data's bounding box in each dimension (half-width 1 where the
/// data do not vary).
void bounding_box(const std::vector<UnitPoint>& points, int dims, std::vector<double>& centre,
                  std::vector<double>& half_width) {
  centre.assign(dims, 0.0);
  half_width.assign(dims, 1.0);
  for (int k = 0; k < dims; ++k) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const UnitPoint& p : points) {
      lo = std::min(lo, p[k]);
      hi = std::max(hi, p[k]);
    }
    centre[k] = 0.5 * (lo + hi);
    if (hi - lo > 1e-12) half_width[k] = 0.5 * (hi - lo);
  }
}

/// Checks the common input of a fit; an empty string when it is fine.
std::string check_data(const std::vector<UnitPoint>& points, const std::vector<double>& values,
                       const std::vector<double>& weights) {
  if (points.empty()) return "no data points";
  if (points.size() != values.size()) return "points and values differ in number";
  if (!weights.empty() && weights.size() != points.size()) return "points and weights differ in number";
  for (double w : weights)
    if (!(w > 0.0) || !std::isfinite(w)) return "a weight that is not finite and > 0";
  const std::size_t n = points.front().size();
  if (n == 0) return "points of dimension 0";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != n) return "points of different dimensions";
    for (double x : points[i])
      if (!std::isfinite(x)) return "a non-finite coordinate";
    if (!std::isfinite(values[i])) return "a non-finite value";
  }
  return "";
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// (Weighted) R^2 of fitted values; 1 for (numerically) constant data fitted exactly.
double r_squared(const std::vector<double>& y, const Eigen::VectorXd& fitted, const Eigen::VectorXd& w) {
  double m = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) m += w(static_cast<Eigen::Index>(i)) * y[i];
  m /= w.sum();
  double ss_tot = 0.0, ss_res = 0.0, ss = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const Eigen::Index e = static_cast<Eigen::Index>(i);
    ss_tot += w(e) * (y[i] - m) * (y[i] - m);
    ss_res += w(e) * (y[i] - fitted(e)) * (y[i] - fitted(e));
    ss += w(e) * y[i] * y[i];
  }
  const double tiny = 1e-28 * std::max(1.0, ss);
  if (ss_tot <= tiny) return ss_res <= tiny ? 1.0 : 0.0;
  return 1.0 - ss_res / ss_tot;
}

/// Basis row of the quadratic (or linear) model at scaled coordinates x.
void quadratic_basis(const std::vector<double>& x, bool linear, double* row) {
  const int n = static_cast<int>(x.size());
  int t = 0;
  row[t++] = 1.0;
  for (int i = 0; i < n; ++i) row[t++] = x[i];
  if (linear) return;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) row[t++] = x[i] * x[j];
}

double rbf_phi(RbfKernel kernel, double r) {
  switch (kernel) {
    case RbfKernel::cubic: return r * r * r;
    case RbfKernel::thin_plate: return r > 0.0 ? r * r * std::log(r) : 0.0;
  }
  return 0.0;
}

}  // namespace

// Designs.

std::vector<UnitPoint> latin_hypercube(int points, int dims, uint64_t seed, int candidates) {
  if (points < 1 || dims < 1) return {};
  std::mt19937_64 engine(seed);
  std::vector<UnitPoint> best;
  double best_distance = -1.0;
  for (int c = 0; c < std::max(1, candidates); ++c) {
    std::vector<UnitPoint> design = one_latin_hypercube(points, dims, engine);
    const double d = min_pairwise_distance(design);
    if (d > best_distance) {
      best_distance = d;
      best = std::move(design);
    }
  }
  return best;
}

double min_pairwise_distance(const std::vector<UnitPoint>& points) {
  double best = HUGE_VAL;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = i + 1; j < points.size(); ++j) best = std::min(best, squared_distance(points[i], points[j]));
  return best == HUGE_VAL ? HUGE_VAL : std::sqrt(best);
}

// Quadratic surface.

int quadratic_term_count(int dims) { return 1 + dims + dims * (dims + 1) / 2; }

SurfaceQuality QuadraticSurface::fit(const std::vector<UnitPoint>& points, const std::vector<double>& values,
                                     const std::vector<double>& weights) {
  SurfaceQuality q;
  *this = QuadraticSurface();
  mean_ = mean_of(values);
  q.points = static_cast<int>(points.size());
  const std::string bad = check_data(points, values, weights);
  if (!bad.empty()) {
    q.message = bad;
    mean_ = 0.0;
    return q;
  }
  const int n = static_cast<int>(points.front().size());
  const int N = q.points;
  dims_ = n;
  if (N < n + 1) {
    q.message = std::to_string(N) + " points cannot fit a linear model of " + std::to_string(n) +
                " variables (needs " + std::to_string(n + 1) + ")";
    return q;
  }
  const int full = quadratic_term_count(n);
  linear_ = N < full;
  const int T = linear_ ? n + 1 : full;
  bounding_box(points, n, centre_, scale_);

  // Weighted least squares: rows scaled by sqrt(w_i).
  Eigen::VectorXd w = Eigen::VectorXd::Ones(N);
  for (std::size_t i = 0; i < weights.size(); ++i) w(static_cast<Eigen::Index>(i)) = weights[i];
  Eigen::MatrixXd X(N, T);
  Eigen::VectorXd y(N);
  std::vector<double> x(n), row(T);
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < n; ++k) x[k] = (points[i][k] - centre_[k]) / scale_[k];
    quadratic_basis(x, linear_, row.data());
    for (int t = 0; t < T; ++t) X(i, t) = row[t];
    y(i) = values[i];
  }
  const Eigen::VectorXd root_w = w.cwiseSqrt();
  const Eigen::MatrixXd Xw = root_w.asDiagonal() * X;
  const Eigen::VectorXd yw = root_w.cwiseProduct(y);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  cod.setThreshold(1e-10);
  cod.compute(Xw);
  const Eigen::VectorXd c = cod.solve(yw);
  coef_.assign(c.data(), c.data() + T);
  const Eigen::VectorXd fitted = X * c;

  // PRESS: the hat matrix of the weighted problem H = Q_r Q_r^T, Q_r the first rank columns
  // of the QR factor of sqrt(W) X; deleting point i changes its residual to e_i / (1 - h_ii).
  const int rank = static_cast<int>(cod.rank());
  const Eigen::MatrixXd Q = cod.householderQ();
  double press = 0.0;
  bool estimable = true;
  for (int i = 0; i < N; ++i) {
    const double h = Q.row(i).head(rank).squaredNorm();
    if (1.0 - h < 1e-8) {
      estimable = false;
      break;
    }
    const double e = (y(i) - fitted(i)) / (1.0 - h);
    press += w(i) * e * e;
  }
  q.ok = true;
  q.terms = T;
  q.rank = rank;
  q.linear_fallback = linear_;
  q.r_squared = r_squared(values, fitted, w);
  q.loo_rms = estimable ? std::sqrt(press / w.sum()) : HUGE_VAL;
  q.message = linear_ ? "linear fallback: " + std::to_string(N) + " points < " + std::to_string(full) +
                            " quadratic terms"
                      : "quadratic";
  if (rank < T) q.message += ", rank " + std::to_string(rank) + " of " + std::to_string(T) + " (minimum-norm fit)";
  return q;
}

double QuadraticSurface::predict(const UnitPoint& u) const {
  if (coef_.empty() || static_cast<int>(u.size()) != dims_) return mean_;
  std::vector<double> x(dims_), row(coef_.size());
  for (int k = 0; k < dims_; ++k) x[k] = (u[k] - centre_[k]) / scale_[k];
  quadratic_basis(x, linear_, row.data());
  double f = 0.0;
  for (std::size_t t = 0; t < coef_.size(); ++t) f += coef_[t] * row[t];
  return f;
}

std::vector<double> QuadraticSurface::coefficients() const {
  if (coef_.empty()) return {};
  // f = a + b.x + x^T S x with x = D (u - c), D = diag(1 / scale), S symmetric (S_ii = c_ii,
  // S_ij = c_ij / 2). In u: with B = D b and U = D S D,
  //   f = (a - B.c + c^T U c) + (B - 2 U c).u + u^T U u.
  const int n = dims_;
  Eigen::VectorXd b(n), c(n), D(n);
  for (int k = 0; k < n; ++k) {
    b(k) = coef_[1 + k];
    c(k) = centre_[k];
    D(k) = 1.0 / scale_[k];
  }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  if (!linear_) {
    int t = 1 + n;
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j, ++t) {
        if (i == j)
          S(i, i) = coef_[t];
        else
          S(i, j) = S(j, i) = 0.5 * coef_[t];
      }
  }
  const Eigen::VectorXd B = D.asDiagonal() * b;
  const Eigen::MatrixXd U = D.asDiagonal() * S * D.asDiagonal();
  const Eigen::VectorXd Uc = U * c;
  const Eigen::VectorXd linear = B - 2.0 * Uc;
  std::vector<double> out;
  out.push_back(coef_[0] - B.dot(c) + c.dot(Uc));
  for (int k = 0; k < n; ++k) out.push_back(linear(k));
  if (!linear_)
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) out.push_back(i == j ? U(i, i) : 2.0 * U(i, j));
  return out;
}

// Radial basis surface.

std::string rbf_kernel_name(RbfKernel kernel) { return kernel == RbfKernel::cubic ? "cubic" : "thin_plate"; }

std::optional<RbfKernel> rbf_kernel_from_name(const std::string& name) {
  if (name == "cubic") return RbfKernel::cubic;
  if (name == "thin_plate") return RbfKernel::thin_plate;
  return std::nullopt;
}

SurfaceQuality RbfSurface::fit(const std::vector<UnitPoint>& points, const std::vector<double>& values,
                               const std::vector<double>& weights) {
  SurfaceQuality q;
  *this = RbfSurface(kernel_, ridge_);
  mean_ = mean_of(values);
  q.points = static_cast<int>(points.size());
  const std::string bad = check_data(points, values, weights);
  if (!bad.empty()) {
    q.message = bad;
    mean_ = 0.0;
    return q;
  }
  if (!(ridge_ >= 0.0) || !std::isfinite(ridge_)) {
    q.message = "the ridge must be finite and >= 0";
    return q;
  }
  const int n = static_cast<int>(points.front().size());
  const int N = q.points;
  dims_ = n;
  if (N < n + 1) {
    q.message = std::to_string(N) + " points cannot fit a radial basis with a linear tail in " +
                std::to_string(n) + " variables (needs " + std::to_string(n + 1) + ")";
    return q;
  }
  std::vector<double> half_width;
  bounding_box(points, n, centre_, half_width);
  scale_ = *std::max_element(half_width.begin(), half_width.end());
  nodes_.assign(N, UnitPoint(n));
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < n; ++k) nodes_[i][k] = (points[i][k] - centre_[k]) / scale_;

  const int K = N + n + 1;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(K, K);
  double phi_max = 0.0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      M(i, j) = rbf_phi(kernel_, std::sqrt(squared_distance(nodes_[i], nodes_[j])));
      phi_max = std::max(phi_max, std::abs(M(i, j)));
    }
  if (ridge_ > 0.0)
    for (int i = 0; i < N; ++i) M(i, i) += ridge_ * phi_max;
  for (int i = 0; i < N; ++i) {
    M(i, N) = M(N, i) = 1.0;
    for (int k = 0; k < n; ++k) M(i, N + 1 + k) = M(N + 1 + k, i) = nodes_[i][k];
  }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(K);
  for (int i = 0; i < N; ++i) rhs(i) = values[i];

  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
  cod.setThreshold(1e-13);
  cod.compute(M);
  const Eigen::MatrixXd inverse = cod.pseudoInverse();
  const Eigen::VectorXd c = inverse * rhs;
  weights_.assign(c.data(), c.data() + N);
  tail_.assign(c.data() + N, c.data() + K);

  Eigen::VectorXd fitted = M.topRows(N) * c;
  double press = 0.0;
  bool estimable = true;
  for (int i = 0; i < N; ++i) {
    if (std::abs(inverse(i, i)) < 1e-14 * (1.0 + inverse.diagonal().cwiseAbs().maxCoeff())) {
      estimable = false;
      break;
    }
    const double e = c(i) / inverse(i, i);
    press += e * e;
  }
  q.ok = true;
  q.terms = K;
  q.rank = static_cast<int>(cod.rank());
  q.r_squared = r_squared(values, fitted, Eigen::VectorXd::Ones(N));
  q.loo_rms = estimable ? std::sqrt(press / N) : HUGE_VAL;
  q.message = "rbf " + rbf_kernel_name(kernel_) + (ridge_ > 0.0 ? " with ridge" : "");
  if (q.rank < K) q.message += ", rank " + std::to_string(q.rank) + " of " + std::to_string(K);
  return q;
}

double RbfSurface::predict(const UnitPoint& u) const {
  if (tail_.empty() || static_cast<int>(u.size()) != dims_) return mean_;
  UnitPoint x(dims_);
  for (int k = 0; k < dims_; ++k) x[k] = (u[k] - centre_[k]) / scale_;
  double f = tail_[0];
  for (int k = 0; k < dims_; ++k) f += tail_[1 + k] * x[k];
  for (std::size_t j = 0; j < nodes_.size(); ++j)
    f += weights_[j] * rbf_phi(kernel_, std::sqrt(squared_distance(x, nodes_[j])));
  return f;
}

// Factory.

const std::vector<std::string>& surface_names() {
  static const std::vector<std::string> names = {"quadratic", "rbf"};
  return names;
}

std::unique_ptr<ResponseSurface> make_surface(const std::string& name, RbfKernel kernel, double rbf_ridge) {
  if (name == "quadratic") return std::make_unique<QuadraticSurface>();
  if (name == "rbf") return std::make_unique<RbfSurface>(kernel, rbf_ridge);
  return nullptr;
}

// Surrogate of a residual vector.

SurrogateModel fit_surrogate(const std::vector<UnitPoint>& points,
                             const std::vector<std::optional<std::vector<double>>>& values, int residual_count,
                             const SurrogateSearchOptions& options, const std::vector<double>& weights) {
  SurrogateModel model;
  const auto kernel = rbf_kernel_from_name(options.rbf_kernel);
  if (!kernel) {
    model.message = "rbf_kernel '" + options.rbf_kernel + "' is not one of cubic, thin_plate";
    return model;
  }
  if (residual_count < 1) {
    model.message = "no residuals";
    return model;
  }
  if (!weights.empty() && weights.size() != points.size()) {
    model.message = "points and weights differ in number";
    return model;
  }
  std::vector<UnitPoint> used;
  std::vector<double> used_weights;
  std::vector<std::vector<double>> columns(residual_count);
  for (std::size_t i = 0; i < points.size() && i < values.size(); ++i) {
    if (!values[i] || static_cast<int>(values[i]->size()) != residual_count) continue;
    bool finite = true;
    for (double v : *values[i]) finite = finite && std::isfinite(v);
    if (!finite) continue;
    used.push_back(points[i]);
    used_weights.push_back(weights.empty() ? 1.0 : weights[i]);
    for (int k = 0; k < residual_count; ++k) columns[k].push_back((*values[i])[k]);
  }
  model.points = static_cast<int>(used.size());
  model.ok = true;
  for (int k = 0; k < residual_count; ++k) {
    auto surface = make_surface(options.surface, *kernel, options.rbf_ridge);
    if (!surface) {
      model.ok = false;
      model.message = "surface '" + options.surface + "' is not one of quadratic, rbf";
      return model;
    }
    SurfaceQuality q = surface->fit(used, columns[k], used_weights);
    if (!q.ok && model.ok) {
      model.ok = false;
      model.message = "residual " + std::to_string(k) + ": " + q.message;
    }
    model.quality.push_back(std::move(q));
    model.surfaces.push_back(std::move(surface));
  }
  if (model.ok) model.message = model.quality.front().message;
  return model;
}

std::vector<double> trust_region_weights(const std::vector<UnitPoint>& points, const UnitPoint& centre,
                                         double radius, double locality) {
  std::vector<double> w(points.size(), 1.0);
  if (!(locality > 0.0) || !(radius > 0.0)) return w;
  const double bandwidth = locality * radius;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = max_norm_distance(points[i], centre) / bandwidth;
    w[i] = std::max(1e-3, std::exp(-d * d));
  }
  return w;
}

std::vector<double> surrogate_residuals(const SurrogateModel& model, const UnitPoint& u) {
  std::vector<double> r;
  r.reserve(model.surfaces.size());
  for (const auto& s : model.surfaces) r.push_back(s->predict(u));
  return r;
}

double surrogate_value(const SurrogateModel& model, const UnitPoint& u) {
  double f = 0.0;
  for (const auto& s : model.surfaces) {
    const double r = s->predict(u);
    f += r * r;
  }
  return f;
}

// Search.

bool SurrogateSearchOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (std::find(surface_names().begin(), surface_names().end(), surface) == surface_names().end())
    return fail("surface '" + surface + "' is not one of quadratic, rbf");
  if (!rbf_kernel_from_name(rbf_kernel)) return fail("rbf_kernel '" + rbf_kernel + "' is not one of cubic, thin_plate");
  if (!(rbf_ridge >= 0.0) || !std::isfinite(rbf_ridge)) return fail("rbf_ridge must be finite and >= 0");
  if (!(locality >= 0.0) || !std::isfinite(locality)) return fail("locality must be finite and >= 0");
  if (initial_points < 0) return fail("initial_points must be >= 0 (0 = automatic)");
  if (lhs_candidates < 1) return fail("lhs_candidates must be >= 1");
  if (refine_points < 0) return fail("refine_points must be >= 0");
  if (max_evaluations < 1) return fail("max_evaluations must be >= 1");
  if (!(hit_threshold > 0.0)) return fail("hit_threshold must be > 0");
  if (!(min_radius > 0.0)) return fail("min_radius must be > 0");
  if (!(initial_radius >= min_radius && initial_radius <= max_radius))
    return fail("initial_radius must be in [min_radius, max_radius]");
  if (!std::isfinite(max_radius)) return fail("max_radius must be finite");
  if (!(shrink_factor > 0.0 && shrink_factor < 1.0)) return fail("shrink_factor must be in (0, 1)");
  if (!(expand_factor >= 1.0) || !std::isfinite(expand_factor)) return fail("expand_factor must be >= 1");
  if (!(accept_ratio <= expand_ratio)) return fail("accept_ratio must be <= expand_ratio");
  if (multistart < 0) return fail("multistart must be >= 0");
  if (inner_max_evaluations < 10) return fail("inner_max_evaluations must be >= 10");
  if (!(duplicate_distance >= 0.0)) return fail("duplicate_distance must be >= 0");
  if (max_failed_batches < 1) return fail("max_failed_batches must be >= 1");
  return true;
}

std::string SurrogateSearchResult::BriefReport() const {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, ", best sum r^2 %.6g, %s, %d evaluations (%d failed), %d iterations, %d batches",
                best_value, hit ? "hit" : "no hit", evaluations, failures, iterations, batches);
  return message + buffer;
}

namespace {

bool is_hit(const std::vector<double>& r, double threshold) {
  for (double x : r)
    if (!(std::abs(x) < threshold)) return false;
  return true;
}

double sum_of_squares(const std::vector<double>& r) {
  double s = 0.0;
  for (double x : r) s += x * x;
  return s;
}

/// The search's bookkeeping of real evaluations.
class Ledger {
 public:
  Ledger(const UnitBatch& f, int residual_count, double threshold, SurrogateSearchResult& result)
      : f_(f), m_(residual_count), threshold_(threshold), r_(result) {}

  /// Evaluates `batch` in one call; returns the number of successes (or -1 if the call threw).
  int run(const std::vector<UnitPoint>& batch) {
    if (batch.empty()) return 0;
    ++r_.batches;
    std::vector<std::optional<std::vector<double>>> out;
    bool threw = false;
    try {
      out = f_(batch);
    } catch (const std::exception& e) {
      threw = true;
      error_ = std::string("batch function threw: ") + e.what();
    } catch (...) {
      threw = true;
      error_ = "batch function threw";
    }
    int successes = 0;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      std::optional<std::vector<double>> v;
      if (!threw && i < out.size()) v = std::move(out[i]);
      if (v && (static_cast<int>(v->size()) != m_ ||
                !std::all_of(v->begin(), v->end(), [](double x) { return std::isfinite(x); })))
        v.reset();
      ++r_.evaluations;
      if (v) {
        ++successes;
        const bool hit = is_hit(*v, threshold_);
        const double value = sum_of_squares(*v);
        const bool better = r_.best_unit.empty() || (hit != r_.hit ? hit : value < r_.best_value);
        if (better) {
          r_.best_unit = batch[i];
          r_.best_residuals = *v;
          r_.best_value = value;
          r_.hit = hit;
        }
      } else {
        ++r_.failures;
      }
      r_.best_so_far.push_back(r_.best_value);
      r_.points.push_back(batch[i]);
      r_.values.push_back(std::move(v));
    }
    return threw ? -1 : successes;
  }

  /// The evaluated point nearest to `u` (max norm) and its distance; -1 if there is none.
  std::pair<int, double> nearest(const UnitPoint& u) const {
    int best = -1;
    double d = HUGE_VAL;
    for (std::size_t i = 0; i < r_.points.size(); ++i) {
      const double di = max_norm_distance(u, r_.points[i]);
      if (di < d) {
        d = di;
        best = static_cast<int>(i);
      }
    }
    return {best, d};
  }

  const std::string& error() const { return error_; }

 private:
  const UnitBatch& f_;
  int m_;
  double threshold_;
  SurrogateSearchResult& r_;
  std::string error_;
};

struct InnerContext {
  const SurrogateModel* model;
  double best = HUGE_VAL;
  std::vector<double> best_x;
};

double inner_objective(const std::vector<double>& x, std::vector<double>& /*grad: derivative-free*/, void* data) {
  InnerContext& c = *static_cast<InnerContext*>(data);
  const double f = surrogate_value(*c.model, x);
  if (f < c.best) {
    c.best = f;
    c.best_x = x;
  }
  return f;
}

/// One bounded local minimisation of the surrogate's sum of squares from `start` (BOBYQA;
/// Nelder-Mead where NLopt refuses BOBYQA). Returns the best point seen and its value.
std::pair<UnitPoint, double> local_minimum(const SurrogateModel& model, const UnitPoint& start, const UnitPoint& lo,
                                           const UnitPoint& hi, int max_evaluations) {
  const unsigned n = static_cast<unsigned>(start.size());
  InnerContext context{&model};
  context.best = surrogate_value(model, start);
  context.best_x = start;
  for (nlopt::algorithm algorithm : {nlopt::LN_BOBYQA, nlopt::LN_NELDERMEAD}) {
    try {
      nlopt::opt opt(algorithm, n);
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      std::vector<double> step(n);
      for (unsigned k = 0; k < n; ++k) step[k] = 0.25 * (hi[k] - lo[k]);
      opt.set_initial_step(step);
      opt.set_maxeval(max_evaluations);
      opt.set_xtol_abs(1e-10);
      opt.set_min_objective(inner_objective, &context);
      std::vector<double> x = start;
      double value = 0.0;
      opt.optimize(x, value);
      break;
    } catch (const std::invalid_argument&) {
      continue;  // the next method
    } catch (const std::exception&) {
      break;  // round-off or a forced stop: keep the best point seen
    }
  }
  return {context.best_x, context.best};
}

}  // namespace

SurrogateSearchResult surrogate_search(const UnitBatch& residuals, int residual_count, UnitPoint start,
                                       const SurrogateSearchOptions& o) {
  SurrogateSearchResult r;
  std::string why;
  if (!o.IsValid(&why)) {
    r.message = why;
    return r;
  }
  if (start.empty() || residual_count < 1) {
    r.message = "no parameters or no residuals";
    return r;
  }
  if (!residuals) {
    r.message = "no batch function";
    return r;
  }
  for (double& u : start) u = std::clamp(std::isfinite(u) ? u : 0.5, 0.0, 1.0);
  const int n = static_cast<int>(start.size());
  r.final_radius = o.initial_radius;
  Ledger ledger(residuals, residual_count, o.hit_threshold, r);
  auto remaining = [&] { return o.max_evaluations - r.evaluations; };
  auto finish = [&](const std::string& message) {
    r.message = message;
    r.ok = !r.best_unit.empty() && ledger.error().empty();
    r.unmet.clear();
    for (std::size_t k = 0; k < r.best_residuals.size(); ++k)
      if (!(std::abs(r.best_residuals[k]) < o.hit_threshold)) r.unmet.push_back(static_cast<int>(k));
    return r;
  };
  auto hit_message = [&] {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", o.hit_threshold);
    return std::string("hit: every |r| < ") + b + " after " + std::to_string(r.evaluations) + " evaluations";
  };
  auto radius_text = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return std::string(b);
  };

  // Design: the start and an LHS, one batch.
  const int design_points =
      o.initial_points > 0 ? o.initial_points : std::max(quadratic_term_count(n) + 2, n + 3);
  std::vector<UnitPoint> design = {start};
  for (UnitPoint& p : latin_hypercube(design_points, n, o.seed, o.lhs_candidates)) design.push_back(std::move(p));
  if (static_cast<int>(design.size()) > o.max_evaluations) design.resize(o.max_evaluations);
  const int design_successes = ledger.run(design);
  if (design_successes < 0) return finish(ledger.error());
  if (design_successes == 0)
    return finish("every design evaluation failed (" + std::to_string(design.size()) + " of " +
                  std::to_string(design.size()) + ")");
  if (r.hit) return finish(hit_message());
  if (remaining() <= 0) return finish("evaluation limit reached (" + std::to_string(o.max_evaluations) + ")");

  double radius = o.initial_radius;
  int failed_batches = 0;
  while (true) {
    SurrogateIteration it;
    it.iteration = r.iterations + 1;
    it.centre = r.best_unit;
    it.centre_value = r.best_value;
    it.radius = radius;
    const std::vector<double> weights = trust_region_weights(r.points, it.centre, radius, o.locality);
    const SurrogateModel model = fit_surrogate(r.points, r.values, residual_count, o, weights);
    it.points_fitted = model.points;
    if (!model.ok) {
      r.final_radius = radius;
      return finish("surrogate fit failed: " + model.message);
    }
    for (const SurfaceQuality& q : model.quality) {
      it.r_squared.push_back(q.r_squared);
      it.loo_rms.push_back(q.loo_rms);
      it.linear_fallback = it.linear_fallback || q.linear_fallback;
    }

    // The region: the box of half-width `radius` around the centre, inside the cube.
    UnitPoint lo(n), hi(n);
    for (int k = 0; k < n; ++k) {
      lo[k] = std::max(0.0, it.centre[k] - radius);
      hi[k] = std::min(1.0, it.centre[k] + radius);
    }
    auto inside = [&](const UnitPoint& p) {
      for (int k = 0; k < n; ++k)
        if (p[k] < lo[k] || p[k] > hi[k]) return false;
      return true;
    };

    // Multi-start minimisation of the surrogate from the centre and the best data points.
    std::vector<std::pair<double, int>> ranked;
    for (std::size_t i = 0; i < r.points.size(); ++i)
      if (r.values[i] && static_cast<int>(r.values[i]->size()) == residual_count && inside(r.points[i]) &&
          r.points[i] != it.centre)
        ranked.push_back({sum_of_squares(*r.values[i]), static_cast<int>(i)});
    std::stable_sort(ranked.begin(), ranked.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<UnitPoint> starts = {it.centre};
    for (std::size_t s = 0; s < ranked.size() && static_cast<int>(s) < o.multistart; ++s)
      starts.push_back(r.points[ranked[s].second]);
    it.centre_predicted = surrogate_value(model, it.centre);
    it.candidate = it.centre;
    it.predicted_value = it.centre_predicted;
    for (const UnitPoint& s : starts) {
      auto [x, value] = local_minimum(model, s, lo, hi, o.inner_max_evaluations);
      if (value < it.predicted_value) {
        it.predicted_value = value;
        it.candidate = x;
      }
    }

    // Verification batch: the candidate (unless already evaluated) and refinement points.
    const auto [nearest_index, nearest_distance] = ledger.nearest(it.candidate);
    const bool duplicate = nearest_index >= 0 && nearest_distance <= o.duplicate_distance;
    std::vector<UnitPoint> batch;
    if (!duplicate) batch.push_back(it.candidate);
    const int refine = o.refine_points + (duplicate && o.refine_points == 0 ? 1 : 0);
    for (UnitPoint& p : latin_hypercube(refine, n, derived_seed(o.seed, it.iteration), o.lhs_candidates)) {
      for (int k = 0; k < n; ++k) p[k] = lo[k] + p[k] * (hi[k] - lo[k]);
      batch.push_back(std::move(p));
    }
    if (static_cast<int>(batch.size()) > remaining()) batch.resize(remaining());
    const std::size_t first = r.points.size();
    const int successes = ledger.run(batch);
    it.batch_size = static_cast<int>(batch.size());
    it.candidate_evaluated = !duplicate && !batch.empty();
    if (it.candidate_evaluated && r.values[first]) it.actual_value = sum_of_squares(*r.values[first]);

    // Ratio of the actual to the predicted reduction, both from the real value at the centre
    // (a regression surface need not pass through it), and the radius update of Powell's
    // BOBYQA (Powell 2009, Cambridge NA report 2009/06): a poor step shrinks the region, a
    // fair one sets it to the step length, a good one to expand_factor times the step; never
    // by more than shrink_factor at once.
    const double predicted_reduction = it.centre_value - it.predicted_value;
    if (duplicate)
      it.ratio = 0.0;
    else if (!(it.actual_value == it.actual_value))
      it.ratio = -HUGE_VAL;
    else if (predicted_reduction > 1e-14 * (1.0 + std::abs(it.centre_value)))
      it.ratio = (it.centre_value - it.actual_value) / predicted_reduction;
    else
      it.ratio = 0.0;
    const double step = max_norm_distance(it.candidate, it.centre);
    if (it.ratio < o.accept_ratio)
      radius *= o.shrink_factor;
    else if (it.ratio < o.expand_ratio)
      radius = std::max(o.shrink_factor * radius, step);
    else
      radius = std::min(o.max_radius, std::max(o.shrink_factor * radius, o.expand_factor * step));
    r.final_radius = radius;
    ++r.iterations;
    r.history.push_back(std::move(it));

    if (successes < 0) return finish(ledger.error());
    if (r.hit) return finish(hit_message());
    if (remaining() <= 0) return finish("evaluation limit reached (" + std::to_string(o.max_evaluations) + ")");
    failed_batches = (successes == 0 && !batch.empty()) ? failed_batches + 1 : 0;
    if (failed_batches >= o.max_failed_batches)
      return finish("every evaluation failed in " + std::to_string(failed_batches) + " batches in a row");
    if (radius < o.min_radius)
      return finish("trust region radius " + radius_text(radius) + " below min_radius " + radius_text(o.min_radius));
  }
}

}  // namespace demcal::calibration
