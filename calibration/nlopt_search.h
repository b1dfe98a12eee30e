// NLopt searches of the unit cube (parameter_space.h maps it to micro-parameters): local
// derivative-free (BOBYQA, Nelder-Mead, COBYLA) and global (DIRECT-L, CRS2, ISRES) methods,
// selectable by name, with failed evaluations replaced by a penalty.
//
// The objective returns the value at a point of [0, 1]^n, or std::nullopt when the evaluation
// failed (an unstable run, a suite that did not converge); the search then sees
// options.failure_penalty and goes on. The result keeps the best successful point and the
// best-so-far value after every evaluation (the convergence history).
//
// Determinism: the stochastic methods (CRS2, ISRES) are seeded with options.seed
// (nlopt::srand), so a search repeats exactly.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace demcal::calibration {

using UnitObjective = std::function<std::optional<double>(const std::vector<double>& unit)>;

struct NloptSearchOptions {
  /// "bobyqa", "neldermead", "cobyla" (local) or "direct_l", "crs2", "isres" (global).
  std::string method = "bobyqa";
  int max_evaluations = 60;       ///< > 0
  double xtol_rel = 1e-4;         ///< stop when the step is below this (unit cube) [-]
  double ftol_abs = 0.0;          ///< stop when the value changes by less [-]; 0 = off
  double stop_value = -HUGE_VAL;  ///< stop once the value is at or below this [-]
  double initial_step = 0.1;      ///< initial step of the local methods (unit cube) [-]
  double failure_penalty = 1e6;   ///< value seen by NLopt for a failed evaluation [-]
  uint64_t seed = 1;              ///< of the stochastic methods
  /// Asked after every evaluation; true ends the search (e.g. every target hit). Optional.
  std::function<bool()> should_stop;
  bool IsValid(std::string* error) const;
};

/// The method names nlopt_search accepts.
const std::vector<std::string>& nlopt_method_names();

struct SearchResult {
  bool ok = false;                 ///< a successful point was found and NLopt did not fail
  std::string message;             ///< NLopt's stop reason, or what went wrong
  std::vector<double> best_unit;   ///< best successful point
  double best_value = HUGE_VAL;
  int evaluations = 0;
  int failures = 0;
  std::vector<double> best_so_far;  ///< after each evaluation (HUGE_VAL before a success)
  bool stopped = false;             ///< options.should_stop ended the search
};

/// Minimises `f` over [0, 1]^n from `start` (clamped into the cube). Never throws for a bad
/// method or options: the result says so.
SearchResult nlopt_search(const UnitObjective& f, std::vector<double> start, const NloptSearchOptions& options);

}  // namespace demcal::calibration
