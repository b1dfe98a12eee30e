// A calibration campaign: the search of a campaign configuration (campaign_config.h) run to
// its end, with every simulation logged, the best point kept, and, when the targets are not
// reached, the closest point and the targets that stand in each other's way.
//
// The search works in the unit cube of the parameter space. Whatever the method, the result
// is the best successful evaluation seen (smallest sum of squared residuals), not the
// method's last point. The search ends at the first evaluation that hits every target
// (|r| < hit_threshold for every target), when the method stops, or when max_evaluations
// distinct points have been asked for (points from the log count: a resumed campaign has the
// budget of the original one).
//
// Resuming: with resume, the evaluation log of the output folder is read back and the search
// replays; every point already in the log is taken from it (the searches are deterministic,
// so they ask for the same points again) and the campaign goes on where it stopped.
#pragma once

#include "calibration/confidence.h"
#include "calibration/posterior.h"
#include "calibration/validation.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "calibration/batch_runner.h"
#include "calibration/campaign_config.h"
#include "calibration/evaluation_log.h"

namespace demcal::calibration {

struct CampaignRunOptions {
  std::filesystem::path out_dir;     ///< evaluations.csv goes here
  bool resume = false;               ///< continue from out_dir/evaluations.csv
  BatchRunner* runner = nullptr;     ///< where batches run; nullptr = all local cores
  /// One line per finished evaluation (and a few more), for the terminal. Optional.
  std::function<void(const std::string&)> progress;
  /// Asked before each batch of evaluations and after it (and after the validation and the
  /// posterior) when set; true stops the campaign there with status kInterrupted. Every
  /// evaluation that finished is in evaluations.csv, so `resume` continues the campaign. A
  /// batch in progress runs to its end. The command never sets it (the Python module does,
  /// for Ctrl-C).
  std::function<bool()> interrupt;
};

/// The best-so-far after each distinct point of the search, in the order asked.
struct CampaignStep {
  int point = 0;            ///< 1, 2, ... distinct points asked
  int simulations = 0;      ///< simulations run by then (points from the log excluded)
  int log_index = 0;        ///< the point's row in evaluations.csv
  double objective = 0.0;   ///< of this point (NaN if it failed) [-]
  double best_objective = 0.0;          ///< best so far [-]
  std::vector<double> best_observables; ///< of the best so far [units of the observables]
  double elapsed_s = 0.0;   ///< since the campaign started [s]
};

struct CampaignResult {
  enum Status { kHit, kNotReached, kFailed, kInterrupted };
  Status status = kFailed;
  std::string message;                  ///< the method's stop reason and what it means
  std::string method;
  EvaluationRecord best;                ///< the best successful evaluation
  bool has_best = false;
  std::vector<double> best_unit;        ///< its unit-cube coordinates
  std::vector<int> unmet;               ///< targets not hit at the best point
  std::vector<std::string> diagnosis;   ///< when not hit: bounds in the way, conflicting targets
  int points = 0;                       ///< distinct points asked
  int simulations = 0;                  ///< run now (not from the log)
  int from_log = 0;                     ///< taken from the log
  int failures = 0;                     ///< failed evaluations among the points
  /// Tests rerun at a smaller dt after the time-step guard, over the points (log included),
  /// and the points that had at least one.
  int tests_rerun_dt = 0;
  int points_with_dt_reruns = 0;
  int batches = 0;                      ///< batch calls
  double wall_time_s = 0.0;
  int cores = 0;                        ///< of the runner
  std::vector<CampaignStep> history;
  /// The calibrated (best) material on the fresh seeds of [validation] (validation.h); not
  /// run when there is no best point or no seed.
  ValidationResult validation;
  /// 95 % intervals and correlations of the calibrated parameters (confidence.h), from the
  /// local Jacobian and the specimen noise (search seeds when several, else validation).
  ConfidenceRegion confidence;
  /// Posterior samples on the surrogate ([bayesian] enabled; posterior.h), with the same
  /// specimen noise as the confidence region; its simulations are not in `points`.
  PosteriorResult posterior;
  int posterior_simulations_run = 0;  ///< of the posterior's, run by this process (not from the log)
  bool hit() const { return status == kHit; }
};

const char* to_string(CampaignResult::Status status);

/// Runs the campaign. Throws std::runtime_error for a log that cannot be opened or does not
/// belong to this campaign; a failed search is a result, not an exception.
CampaignResult run_campaign(const CampaignConfig& config, const CampaignRunOptions& options);

}  // namespace demcal::calibration
