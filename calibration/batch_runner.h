// Running the simulations of a batch of evaluations at the same time: on the local cores
// (LocalRunner, here) or over MPI ranks (mpi_runner.h).
//
// A runner is given the points of a batch and a function that simulates one point with a
// given number of concurrent jobs (a biaxial suite runs its tests `jobs` at a time). It calls
// `done` on the calling thread as each simulation completes, in completion order, so that the
// caller can log each one at once (a campaign killed mid-batch keeps every finished run).
// Every simulation is deterministic, so the values never depend on the runner, the number of
// cores or the order of completion.
//
// How the cores are shared: with B points and C cores, min(B, C) points run at the same time,
// each with max(1, C / B) jobs (rounded down): a single point (a Nelder-Mead step) runs its
// suite's tests in parallel; a design of 20 points runs 2 points at a time with one job each.
#pragma once

#include <functional>
#include <vector>

#include "calibration/evaluation_log.h"

namespace demcal::calibration {

class BatchRunner {
 public:
  /// Simulates one point (physical parameter values) with `jobs` concurrent jobs. Must be safe
  /// to call from several threads at once and must not throw.
  using Simulate = std::function<EvaluationRecord(const std::vector<double>& values, int jobs)>;
  /// Receives the index (in the batch) and the record of a finished simulation.
  using Done = std::function<void(int index, EvaluationRecord record)>;

  virtual ~BatchRunner() = default;
  /// Simulates every point; returns when all are done.
  virtual void run(const std::vector<std::vector<double>>& points, const Simulate& simulate,
                   const Done& done) = 0;
  /// Cores (over all ranks) the runner uses.
  virtual int cores() const = 0;
};

/// Threads on this machine.
class LocalRunner : public BatchRunner {
 public:
  /// `cores` = 0: std::thread::hardware_concurrency().
  explicit LocalRunner(int cores = 0);
  void run(const std::vector<std::vector<double>>& points, const Simulate& simulate,
           const Done& done) override;
  /// As run(), and calls `idle` on the calling thread about every `idle_seconds` while it waits
  /// (the MPI runner polls its ranks there).
  void run(const std::vector<std::vector<double>>& points, const Simulate& simulate,
           const Done& done, const std::function<void()>& idle, double idle_seconds);
  int cores() const override { return cores_; }

 private:
  int cores_;
};

}  // namespace demcal::calibration
