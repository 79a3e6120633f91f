// The evaluation engine: runs an optimiser's batches on a thread pool, turns failures into a
// penalty, and keeps a record of every evaluation.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mops/optimizer.hpp"

namespace mops {

/// One candidate's cost. `index` is the candidate's global evaluation number (0-based), so an
/// objective that needs randomness can derive it from the index and stay independent of threads.
/// It may throw: the engine records the error and uses the penalty.
using ObjectiveFunction = std::function<double(const std::vector<double>& x, std::int64_t index)>;

struct EvaluationRecord {
  std::int64_t index = 0;
  std::vector<double> x;
  double value = 0;    ///< what the optimiser was told (the penalty when !ok)
  bool ok = true;
  std::string error;   ///< why it failed (exception message, "NaN")
  double seconds = 0;
};

/// A fixed pool of evaluation threads. Results never depend on the number of workers.
class ParallelEvaluator {
 public:
  /// `workers` = 0 means one per CPU this process has ($SLURM_CPUS_PER_TASK under Slurm, else its
  /// CPU affinity); 1 evaluates on the calling thread.
  explicit ParallelEvaluator(int workers = 0);
  ~ParallelEvaluator();
  ParallelEvaluator(const ParallelEvaluator&) = delete;
  ParallelEvaluator& operator=(const ParallelEvaluator&) = delete;

  int workers() const { return workers_; }

  /// Evaluates xs[i] as evaluation `first_index + i`, in parallel; returns the records in order.
  /// An exception or a NaN becomes `penalty` with the error recorded.
  std::vector<EvaluationRecord> Evaluate(const std::vector<std::vector<double>>& xs, std::int64_t first_index,
                                         const ObjectiveFunction& objective, double penalty);

 private:
  struct Pool;
  int workers_;
  std::unique_ptr<Pool> pool_;
};

struct MinimizeResult {
  Optimizer::Candidate best;
  std::vector<StopReason> stop_reasons;
  std::int64_t evaluations = 0;
  std::int64_t failures = 0;
  double optimizer_seconds = 0;  ///< time spent in Ask and Tell (the optimiser's own overhead)
  double wall_seconds = 0;
};

/// Called after every batch with its records (for progress, logs and evaluations.csv).
using BatchCallback = std::function<void(const std::vector<EvaluationRecord>& batch, const Optimizer& optimizer)>;

/// Initialize, then ask/evaluate/tell until the optimiser stops.
MinimizeResult Minimize(Optimizer& optimizer, const OptimizerProblem& problem, Rng rng, const ObjectiveFunction& objective,
                        ParallelEvaluator& evaluator, double penalty, const BatchCallback& on_batch = {});

}  // namespace mops
