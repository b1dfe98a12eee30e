// Confidence region of calibrated micro-parameters, from the local Jacobian of the targets'
// observables and the specimen noise of those observables.
//
// Model: around the calibrated point u* (unit cube, parameter_space.h) the observables are
// linear, y = y* + J (u - u*) + e, with e the specimen noise of what the search judged: the
// mean over its K seeds, std sigma_i / sqrt(K) per target i (sigma_i: the search seeds' std
// when K > 1, else the std over the validation seeds, i.e. the noise of one specimen). J is
// the least-squares slope of the observables over the 3 n + 3 successful evaluations nearest
// to u* (the same local model as the campaign's diagnosis). Gauss-Newton propagation gives
//   Cov(u) = (J^T S^-1 J)^-1,   S = diag(sigma_i^2 / K),
// which needs at least as many targets as parameters and J of full column rank (otherwise a
// combination of parameters is not identifiable from these targets and the region is
// unbounded: ok = false, naming it). The 95 % interval of parameter j is
// u*_j -+ 1.96 sqrt(Cov_jj), mapped to physical values through the parameter's scaling (so a
// log-scaled parameter gets an asymmetric interval), not clamped to the bounds (beyond_bounds
// says when it leaves them); the correlation matrix is that of Cov(u).
//
// This is a first-order region: it assumes the local linear model holds over the interval
// and that the noise is Gaussian and independent between targets (the seeds' common random
// numbers correlate them; a Bayesian posterior on the surrogate is the check, issue 12).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibration/parameter_space.h"
#include "calibration/targets.h"

namespace demcal::calibration {

struct ParameterInterval {
  std::string name;
  double value = 0.0;          ///< calibrated [unit of the key]
  double lower95 = 0.0;        ///< [unit of the key]
  double upper95 = 0.0;        ///< [unit of the key]
  double unit_std = 0.0;       ///< std of u_j [-] (unit cube)
  bool beyond_bounds = false;  ///< the interval leaves [lower, upper]
};

struct ConfidenceRegion {
  bool ok = false;
  std::string message;      ///< why not, or the noise used
  std::string noise;        ///< "search seeds" or "validation seeds"
  int points_used = 0;      ///< evaluations in the local model
  int seeds = 0;            ///< K of the judged mean
  std::vector<double> observable_noise;  ///< sigma_i / sqrt(K) per target [unit of the observable]
  std::vector<ParameterInterval> parameters;
  std::vector<std::vector<double>> correlation;  ///< n x n
};

/// The local linear model shared with the campaign's diagnosis: the least-squares slopes
/// d value_i / d u_j (n rows, m columns) of the `values` of the min(3 n + 3, N) points nearest
/// to `u0` (unit cube, with an intercept); `used` gets that number of points.
std::vector<std::vector<double>> local_slopes(
    const std::vector<std::pair<std::vector<double>, std::vector<double>>>& points,
    const std::vector<double>& u0, int n, int m, int* used);

/// The region from `points`: (unit coordinates, observables) of successful evaluations,
/// `best_unit` the calibrated point, `noise` sigma_i / sqrt(K) per target (finite, > 0).
ConfidenceRegion confidence_region(const ParameterSpace& space, const std::vector<double>& best_unit,
                                   const std::vector<std::pair<std::vector<double>, std::vector<double>>>& points,
                                   const std::vector<double>& noise);

/// The physical value of unit coordinate u of `p`, not clamped (linear or log scaling).
double unit_to_value(const Parameter& p, double u);

nlohmann::ordered_json confidence_json(const ConfidenceRegion& region);

}  // namespace demcal::calibration
