// The objective of a calibration: a vector of micro-parameters (parameter_space.h, physical
// values) -> the material with those values -> a biaxial suite (biaxial_suite.h, the same
// specimen seeds at every evaluation: common random numbers) -> the observables of the
// targets (targets.h) -> weighted residuals and their sum of squares. Every evaluation is
// appended to the evaluation log (evaluation_log.h) as it completes; a point already in the
// log is taken from it and not run again.
//
// A failed evaluation (a material the parameters make invalid, a suite that did not converge,
// a non-finite observable) is a record with status != "ok", NaN objective and a message; it
// never throws. The optimisers decide what to do with it (Ceres: return false; NLopt: a
// penalty).
#pragma once

#include <vector>

#include "calibration/biaxial_suite.h"
#include "calibration/evaluation_log.h"
#include "calibration/parameter_space.h"
#include "calibration/targets.h"

namespace demcal::calibration {

struct Evaluation {
  EvaluationRecord record;
  bool from_log = false;  ///< taken from the log, not simulated
  bool ok() const { return record.status == "ok"; }
};

class SuiteObjective {
 public:
  /// `log` may be null (nothing logged, nothing reused). The objects must outlive this one.
  SuiteObjective(biaxial::DemMaterial base, ParameterSpace space, TargetSet targets,
                 BiaxialSuiteOptions suite, EvaluationLog* log);

  /// Evaluates at physical parameter values (space order).
  Evaluation evaluate(const std::vector<double>& values);

  /// The material of a parameter vector.
  biaxial::DemMaterial material(const std::vector<double>& values) const;
  int simulations_run() const { return simulations_; }
  const ParameterSpace& space() const { return space_; }
  const TargetSet& targets() const { return targets_; }

  /// The log columns of these parameters and targets.
  std::vector<LogColumn> parameter_columns() const;
  std::vector<LogColumn> observable_columns() const;

 private:
  biaxial::DemMaterial base_;
  ParameterSpace space_;
  TargetSet targets_;
  BiaxialSuiteOptions suite_;
  EvaluationLog* log_;
  int simulations_ = 0;
};

}  // namespace demcal::calibration
