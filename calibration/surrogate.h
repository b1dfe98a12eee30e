// Surrogate (response-surface) search of the unit cube, for calibrations whose evaluations are
// expensive (a DEM suite: seconds to minutes each) and a little noisy, run in batches
// (batch.h).
//
// The pieces, usable alone:
//   - latin_hypercube: a maximin Latin hypercube design of [0, 1]^n, repeatable for a seed;
//   - response surfaces fitted to scattered values: QuadraticSurface (least squares, robust
//     to noise) and RbfSurface (radial basis interpolation, follows any smooth shape), behind
//     one interface (ResponseSurface) and created by name ("quadratic", "rbf");
//   - fit_surrogate / surrogate_residuals: one surface per residual, fitted on the successful
//     points of an evaluation log, evaluated at any point (for reports);
//   - surrogate_search: minimises sum_k r_k(u)^2 in a trust region. A design (the start and an
//     LHS) is evaluated in one batch; then, each iteration, the surfaces are refitted on all
//     successful points (a quadratic with weights that favour the points near the region:
//     options.locality), their sum of squares is minimised in the region (NLopt BOBYQA,
//     multi-start, cheap), the surrogate optimum is evaluated for real (with
//     options.refine_points extra LHS points of the region in the same batch), and the region
//     grows or shrinks by the ratio of the actual to the predicted reduction (from the real
//     value at the centre) and is recentred on the best real point.
//
// Residuals are expected normalised by each target's tolerance, so |r_k| < 1 means target k
// is met ("hit"); the search stops as soon as one evaluated point meets every target.
//
// Failed evaluations (std::nullopt, a value vector of the wrong length, a non-finite value)
// are counted and left out of the fits; a search never throws for them, nor for bad options.
// Determinism: the designs come from std::mt19937_64 with explicit uniform and shuffle code,
// NLopt's local methods are deterministic, so a search repeats exactly for a seed (given a
// batch function that returns the same values for the same points).
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "calibration/batch.h"

namespace demcal::calibration {

/// A Latin hypercube of `points` points in [0, 1]^dims: in every dimension k and for every
/// interval j = 0 .. points-1, exactly one point has floor(points * u_k) = j, at a uniformly
/// random position inside the interval. Of `candidates` (>= 1) such designs drawn in turn, the
/// one with the largest minimum pairwise distance is returned (the first of equals; so the
/// first candidate is the design of candidates = 1). Same seed, same design, on any platform.
/// Empty for points < 1 or dims < 1.
std::vector<UnitPoint> latin_hypercube(int points, int dims, uint64_t seed, int candidates = 20);

/// The smallest Euclidean distance between two points of `points` (HUGE_VAL for fewer than 2).
double min_pairwise_distance(const std::vector<UnitPoint>& points);

/// How well a surface fits its data.
struct SurfaceQuality {
  bool ok = false;               ///< the surface can predict
  std::string message;           ///< what was fitted, fallbacks, or why it failed
  int points = 0;                ///< data points used
  int terms = 0;                 ///< basis functions (coefficients) of the model
  int rank = 0;                  ///< numerical rank of the least-squares / interpolation system
  bool linear_fallback = false;  ///< quadratic: too few points, a linear model was fitted
  double r_squared = 0.0;        ///< 1 - SS_res / SS_tot on the data [-] (1 for constant data fitted exactly)
  double loo_rms = HUGE_VAL;     ///< leave-one-out RMS prediction error [unit of the values];
                                 ///< HUGE_VAL when a point determines its own coefficient
};

/// A scalar function of [0, 1]^n fitted to scattered values.
class ResponseSurface {
 public:
  virtual ~ResponseSurface() = default;
  /// Fits the values at the points (all of one dimension n >= 1), each point with a weight
  /// in (0, 1] (empty: all 1; a surface may ignore them). A failed fit leaves a surface that
  /// predicts the mean of the values (0 without values).
  virtual SurfaceQuality fit(const std::vector<UnitPoint>& points, const std::vector<double>& values,
                             const std::vector<double>& weights) = 0;
  SurfaceQuality fit(const std::vector<UnitPoint>& points, const std::vector<double>& values) {
    return fit(points, values, {});
  }
  /// The fitted value at `u` (of the fitted dimension).
  virtual double predict(const UnitPoint& u) const = 0;
  /// The name make_surface takes.
  virtual std::string name() const = 0;
};

/// Coefficients of a full quadratic in n variables: 1 + n + n (n + 1) / 2.
int quadratic_term_count(int dims);

/// Full quadratic f(u) = a + sum_i b_i u_i + sum_{i<=j} c_ij u_i u_j, by (weighted) least
/// squares (complete orthogonal decomposition: rank-revealing, minimum-norm when rank
/// deficient) in coordinates centred and scaled to the data's bounding box. With fewer points
/// than terms (but at least n + 1) the linear model a + b.u is fitted instead and the quality
/// says so; fewer than n + 1 points: not ok. Leave-one-out errors by PRESS from the hat matrix
/// of the weighted problem, e_i / (1 - h_ii); with weights, R^2 and the LOO RMS are weighted.
class QuadraticSurface final : public ResponseSurface {
 public:
  using ResponseSurface::fit;
  SurfaceQuality fit(const std::vector<UnitPoint>& points, const std::vector<double>& values,
                     const std::vector<double>& weights) override;
  double predict(const UnitPoint& u) const override;
  std::string name() const override { return "quadratic"; }
  /// The coefficients in unit-cube coordinates, ordered a, b_0 .. b_{n-1}, then c_ij for
  /// i <= j row by row (c_00, c_01, .., c_0(n-1), c_11, ..). Linear fallback: a and b only.
  std::vector<double> coefficients() const;
  bool is_linear() const { return linear_; }

 private:
  int dims_ = 0;
  bool linear_ = false;
  double mean_ = 0.0;           // prediction of a failed fit
  std::vector<double> centre_;  // x = (u - centre) / scale
  std::vector<double> scale_;
  std::vector<double> coef_;    // in x coordinates, same order as coefficients()
};

/// Radial function of RbfSurface, of the distance r in the scaled coordinates.
enum class RbfKernel {
  cubic,       ///< phi(r) = r^3
  thin_plate,  ///< phi(r) = r^2 log r (0 at r = 0)
};

/// Name of a kernel ("cubic", "thin_plate"), and the kernel of a name (nullopt if unknown).
std::string rbf_kernel_name(RbfKernel kernel);
std::optional<RbfKernel> rbf_kernel_from_name(const std::string& name);

/// Radial basis interpolation with a linear polynomial tail,
///   f(u) = sum_j w_j phi(|x - x_j|) + v_0 + v.x,  sum_j w_j = 0, sum_j w_j x_j = 0,
/// with x the points centred and scaled (one scale for all dimensions) to the data's box. With
/// ridge = 0 it interpolates the data; ridge > 0 adds ridge * max|phi_ij| to the kernel
/// diagonal (a smoother, more stable fit of near-coincident points). Needs n + 1 points.
/// Leave-one-out errors by Rippa's formula, e_i = c_i / (M^-1)_ii (Rippa 1999, Adv. Comput.
/// Math. 11:193), M the augmented system and c its solution. Weights are ignored (every point
/// is interpolated).
class RbfSurface final : public ResponseSurface {
 public:
  explicit RbfSurface(RbfKernel kernel = RbfKernel::cubic, double ridge = 0.0) : kernel_(kernel), ridge_(ridge) {}
  using ResponseSurface::fit;
  SurfaceQuality fit(const std::vector<UnitPoint>& points, const std::vector<double>& values,
                     const std::vector<double>& weights) override;
  double predict(const UnitPoint& u) const override;
  std::string name() const override { return "rbf"; }

 private:
  RbfKernel kernel_;
  double ridge_;
  int dims_ = 0;
  double mean_ = 0.0;
  double scale_ = 1.0;
  std::vector<double> centre_;
  std::vector<UnitPoint> nodes_;  // scaled data points
  std::vector<double> weights_;   // w_j
  std::vector<double> tail_;      // v_0, v_1 .. v_n
};

/// The surface names make_surface accepts: "quadratic", "rbf".
const std::vector<std::string>& surface_names();

/// A new unfitted surface of that name (the kernel and ridge are for "rbf"), or nullptr for
/// an unknown name.
std::unique_ptr<ResponseSurface> make_surface(const std::string& name, RbfKernel kernel = RbfKernel::cubic,
                                              double rbf_ridge = 0.0);

struct SurrogateSearchOptions {
  std::string surface = "quadratic";  ///< response surface of each residual: "quadratic" or "rbf"
  std::string rbf_kernel = "cubic";   ///< "cubic" or "thin_plate" (surface "rbf" only)
  double rbf_ridge = 0.0;             ///< relative ridge of the RBF kernel matrix [-], >= 0
  double locality = 2.0;              ///< quadratic: weight of a point at max-norm distance d from
                                      ///< the region centre, max(1e-3, exp(-(d / (locality radius))^2)),
                                      ///< so the fit follows the function near the region while every
                                      ///< point still counts; 0 = all weights 1 [-], >= 0
  int initial_points = 0;             ///< LHS design points besides the start; 0 = automatic:
                                      ///< max(quadratic_term_count(n) + 2, n + 3)
  int lhs_candidates = 20;            ///< maximin candidates of every LHS design, >= 1
  int refine_points = 0;              ///< extra LHS points of the trust region per iteration, >= 0
  int max_evaluations = 40;           ///< real evaluations in all, design included, >= 1
                                      ///< (never exceeded: the last batch is truncated)
  double hit_threshold = 1.0;         ///< a target is met when |r_k| < this [-] (residuals in tolerances), > 0
  double initial_radius = 0.5;        ///< half-width of the first trust region, max norm (unit cube) [-]
  double max_radius = 1.0;            ///< largest half-width [-], >= initial_radius
  double min_radius = 1e-3;           ///< stop when the half-width falls below this [-], > 0
  double shrink_factor = 0.5;         ///< radius multiplier after a poor step, and the largest
                                      ///< reduction in one iteration, in (0, 1)
  double expand_factor = 2.0;         ///< after a good step the radius is expand_factor times the step, >= 1
  double accept_ratio = 0.1;          ///< actual / predicted reduction below this: shrink [-]
  double expand_ratio = 0.7;          ///< at or above this: expand_factor x step; between the two:
                                      ///< the step length [-]
  int multistart = 4;                 ///< surrogate minimisation: local searches from the region
                                      ///< centre and up to this many best data points in the region, >= 0
  int inner_max_evaluations = 500;    ///< surrogate evaluations of each local search, >= 10
  double duplicate_distance = 1e-6;   ///< a candidate this close (max norm) to an evaluated point
                                      ///< is not evaluated again; the region shrinks [-], >= 0
  int max_failed_batches = 5;         ///< stop after this many consecutive iteration batches in
                                      ///< which every evaluation failed, >= 1 (an all-failed design stops at once)
  uint64_t seed = 1;                  ///< of the LHS designs
  bool IsValid(std::string* error) const;
};

/// One trust-region iteration.
struct SurrogateIteration {
  int iteration = 0;               ///< 1, 2, ..
  UnitPoint centre;                ///< best real point at the start of the iteration
  double radius = 0.0;             ///< half-width of the region used [-]
  int points_fitted = 0;           ///< successful points the surfaces were fitted on
  std::vector<double> r_squared;   ///< of each residual's surface [-]
  std::vector<double> loo_rms;     ///< leave-one-out RMS error of each residual's surface [-]
  bool linear_fallback = false;    ///< some quadratic surface fell back to linear
  UnitPoint candidate;             ///< the surrogate optimum in the region
  double centre_predicted = 0.0;   ///< surrogate sum of squares at the centre (for reports) [-]
  double predicted_value = 0.0;    ///< surrogate sum of squares at the candidate [-]
  double centre_value = 0.0;       ///< real sum of squares at the centre [-]
  double actual_value = NAN;       ///< real sum of squares at the candidate (NaN: failed or not evaluated)
  bool candidate_evaluated = false;  ///< false when it duplicated an evaluated point
  double ratio = NAN;              ///< (centre_value - actual_value) / (centre_value - predicted_value);
                                   ///< 0 for a duplicate or no predicted reduction, -inf: candidate failed
  int batch_size = 0;              ///< points evaluated in this iteration
};

struct SurrogateSearchResult {
  bool ok = false;                  ///< a successful evaluation exists and nothing went wrong
  bool hit = false;                 ///< best point meets every target (|r_k| < hit_threshold)
  std::string message;              ///< why it stopped, or what went wrong
  UnitPoint best_unit;              ///< best real point: a hit if any, else the least sum of squares
  std::vector<double> best_residuals;
  double best_value = HUGE_VAL;     ///< sum_k r_k^2 at best_unit [-]
  std::vector<int> unmet;           ///< residuals with |r_k| >= hit_threshold at best_unit
  int evaluations = 0;              ///< real evaluations submitted (failures included)
  int failures = 0;
  int iterations = 0;               ///< trust-region iterations
  int batches = 0;                  ///< calls of the batch function
  double final_radius = 0.0;        ///< trust-region half-width at the end [-]
  /// best_value after each real evaluation, in the order the points were submitted (HUGE_VAL
  /// before a success); non-increasing, except that it may rise once, when the first hit
  /// appears (a hit ranks above any non-hit).
  std::vector<double> best_so_far;
  std::vector<SurrogateIteration> history;
  std::vector<UnitPoint> points;                          ///< every submitted point, in order
  std::vector<std::optional<std::vector<double>>> values;  ///< their residuals (nullopt: failed)
  /// One line: stop reason, best value, hit, counters.
  std::string BriefReport() const;
};

/// Minimises sum_k r_k(u)^2 over [0, 1]^n, n = start.size(), with `residual_count` residuals
/// per evaluation, from `start` (clamped into the cube; NaN -> 0.5). Stops when the best point
/// meets every target, the evaluations reach max_evaluations, the region falls below
/// min_radius, the design (or max_failed_batches batches in a row) failed entirely, or the
/// surfaces cannot be fitted. Never throws: a batch function that throws stops the search
/// with that message (its points counted as failures).
SurrogateSearchResult surrogate_search(const UnitBatch& residuals, int residual_count, UnitPoint start,
                                       const SurrogateSearchOptions& options);

/// One fitted surface per residual.
struct SurrogateModel {
  bool ok = false;
  std::string message;
  int points = 0;  ///< successful points fitted
  std::vector<std::unique_ptr<ResponseSurface>> surfaces;
  std::vector<SurfaceQuality> quality;
};

/// Fits options.surface to each of the `residual_count` residuals on the successful entries of
/// `values` (as in SurrogateSearchResult::points / values; failures and wrong lengths skipped),
/// with `weights` per entry of `points` (empty: all 1; see trust_region_weights).
SurrogateModel fit_surrogate(const std::vector<UnitPoint>& points,
                             const std::vector<std::optional<std::vector<double>>>& values, int residual_count,
                             const SurrogateSearchOptions& options, const std::vector<double>& weights = {});

/// The weights surrogate_search fits with in a region of half-width `radius` around `centre`
/// (see SurrogateSearchOptions::locality; all 1 when locality is 0).
std::vector<double> trust_region_weights(const std::vector<UnitPoint>& points, const UnitPoint& centre,
                                         double radius, double locality);

/// The predicted residuals at `u`, and their sum of squares.
std::vector<double> surrogate_residuals(const SurrogateModel& model, const UnitPoint& u);
double surrogate_value(const SurrogateModel& model, const UnitPoint& u);

}  // namespace demcal::calibration
