// Ceres nonlinear least squares on the residuals of a calibration (Levenberg-Marquardt or
// dogleg), over the unit cube of the parameter space with bounds.
//
// Derivatives: central differences in the unit cube with an absolute step h
// (options.difference_step, default 0.05 = 5 % of each parameter's range). The objective of a
// DEM calibration is noisy at small scales (a micro-parameter change reorders bond failures),
// so an infinitesimal step measures noise, not slope; a step of a few percent of the range
// averages over it. Near a bound the difference is one-sided, and so it is when one side's
// evaluation failed. Each Jacobian costs 2n evaluations; a failed value (or both sides of a
// difference failed) makes the cost function return false, which Ceres treats as an
// infeasible step (it shrinks the trust region and goes on; at the start point it stops).
#pragma once

#include <functional>

#include "calibration/batch.h"
#include <optional>
#include <string>
#include <vector>

namespace demcal::calibration {

/// Residuals at a point of [0, 1]^n, or std::nullopt when the evaluation failed.
using UnitResiduals = std::function<std::optional<std::vector<double>>(const std::vector<double>& unit)>;

struct CeresSearchOptions {
  std::string method = "levenberg_marquardt";  ///< or "dogleg"
  int max_iterations = 20;      ///< Ceres iterations (each: 1 + 2n evaluations at most)
  double difference_step = 0.05;  ///< h in the unit cube, in (0, 0.5]
  double function_tolerance = 1e-6;  ///< relative decrease of the cost to stop [-]
  /// Asked after every iteration; true ends the solve (e.g. every target hit). Optional.
  std::function<bool()> should_stop;
  bool IsValid(std::string* error) const;
};

struct CeresSearchResult {
  bool ok = false;
  std::string message;            ///< Ceres' brief report or what went wrong
  std::vector<double> best_unit;  ///< the final point
  double best_cost = 0.0;         ///< 0.5 sum r^2 at the final point [-]
  int evaluations = 0;            ///< residual evaluations (values and differences)
  int failures = 0;
  int iterations = 0;
  int batches = 0;                ///< calls of the batch function (a value and its differences
                                  ///< go together: 1 + 2n points)
  bool stopped = false;           ///< options.should_stop ended the solve
  std::vector<double> cost_history;  ///< 0.5 sum r^2 of each successful value evaluation
};

/// Minimises 0.5 |r(u)|^2 over [0, 1]^n from `start`. `residual_count` is the size of r.
/// Never throws for bad options or failed evaluations: the result says so.
CeresSearchResult ceres_search(const UnitResiduals& r, int residual_count, std::vector<double> start,
                               const CeresSearchOptions& options);
/// The same with a batch function: the value at a point and its 2n difference points are
/// asked for in one batch, so they can run at the same time.
CeresSearchResult ceres_search(const UnitBatch& r, int residual_count, std::vector<double> start,
                               const CeresSearchOptions& options);

}  // namespace demcal::calibration
