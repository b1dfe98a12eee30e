// Batches of evaluations over the unit cube: the interface between the searches that can ask
// for several points at once (designs of experiments, Morris trajectories, finite
// differences) and whatever runs them (local cores, MPI ranks; see objective.h).
//
// A batch function takes points of [0, 1]^n and returns, for each point and in the same
// order, a vector of values (the residuals or observables of that point), or std::nullopt when
// that evaluation failed (an unstable run, a suite that did not converge). Every value vector
// of one function has the same length. The points of one batch are independent: the function
// may run them in any order or at the same time, and gives the same values either way.
#pragma once

#include <functional>
#include <optional>
#include <vector>

namespace demcal::calibration {

using UnitPoint = std::vector<double>;
using UnitBatch =
    std::function<std::vector<std::optional<std::vector<double>>>(const std::vector<UnitPoint>& points)>;

}  // namespace demcal::calibration
