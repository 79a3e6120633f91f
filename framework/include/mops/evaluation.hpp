// The evaluation engine: runs an optimiser's batches on a thread pool, turns failures into a
// penalty, and keeps a record of every evaluation.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mops/optimizer.hpp"
#include "mops/stop.hpp"

namespace mops {

class Outcome;  // mops/environment.hpp
class Scene;    // mops/scene.hpp
struct SegmentSolution;  // mops/plan_evaluation.hpp

/// Everything one evaluation produced, as one value (the best one is kept, never recomputed).
/// A plain objective fills index, x, value, ok, error and seconds; a plan evaluation the rest.
struct Evaluation {
  std::int64_t index = 0;  ///< the candidate's global evaluation number (0-based)
  std::vector<double> x;
  double value = 0;        ///< what the optimiser was told (the penalty when !ok)
  bool ok = true;          ///< false: the objective failed (exception, NaN, program error)
  std::string error;       ///< why it failed, or why the plan could not be scored normally
  double seconds = 0;      ///< wall time of the whole evaluation
  bool program_failed = false;  ///< the LLM's program gave no plan (it raised, returned garbage, hit a limit)

  std::vector<std::pair<std::string, double>> terms;  ///< the task's cost terms
  std::string note;                                   ///< the task's note (an early-exit constant)
  std::string solve_status;                           ///< worst solve status of the segments ("" none)
  double violation = 0;                               ///< max constraint violation of the solves
  int solve_iterations = 0;                           ///< the solver's iterations, all segments
  double program_s = 0, compile_s = 0, solve_s = 0, simulate_s = 0, cost_s = 0;
  std::shared_ptr<const Outcome> outcome;   ///< the environment's outcome; null when nothing ran
  std::shared_ptr<const Scene> final_scene; ///< the scene after the rollout; null when nothing ran
  /// Each solved segment's result (a later evaluation's warm start); null when nothing was solved.
  std::shared_ptr<const std::vector<SegmentSolution>> solutions;
};

/// One candidate's evaluation. `index` is the candidate's global evaluation number, so an
/// objective that needs randomness can derive it from the index and stay independent of threads.
/// It may throw: the engine records the error and uses the penalty. The engine sets index, x and
/// seconds itself.
using EvaluationFunction = std::function<Evaluation(const std::vector<double>& x, std::int64_t index)>;
/// A plain objective: the cost only.
using ObjectiveFunction = std::function<double(const std::vector<double>& x, std::int64_t index)>;
/// The evaluation function of a plain objective.
EvaluationFunction FromObjective(ObjectiveFunction objective);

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
  std::vector<Evaluation> Evaluate(const std::vector<std::vector<double>>& xs, std::int64_t first_index,
                                   const EvaluationFunction& evaluate, double penalty);

 private:
  struct Pool;
  int workers_;
  std::unique_ptr<Pool> pool_;
};

struct MinimizeResult {
  Optimizer::Candidate best;
  Evaluation best_evaluation;  ///< the first evaluation with the lowest value (what `best` is)
  bool has_best = false;       ///< false only when nothing was evaluated
  std::vector<StopReason> stop_reasons;
  std::int64_t evaluations = 0;
  std::int64_t failures = 0;
  double optimizer_seconds = 0;  ///< time spent in Ask and Tell (the optimiser's own overhead)
  double wall_seconds = 0;
};

/// Called after every batch with its records (for progress, logs and evaluations.csv).
using BatchCallback = std::function<void(const std::vector<Evaluation>& batch, const Optimizer& optimizer)>;

/// Asked after every batch's callback: a reason to end the search there (the caller's own
/// criterion, e.g. a validated candidate met the target), or nothing to go on.
using BatchStop = std::function<std::optional<StopReason>()>;

/// Initialize, then ask/evaluate/tell until the optimiser stops, `stop` fires (checked between
/// batches; the stop reason is then "stopped") or `until` gives a reason.
MinimizeResult Minimize(Optimizer& optimizer, const OptimizerProblem& problem, Rng rng, const EvaluationFunction& evaluate,
                        ParallelEvaluator& evaluator, double penalty, const BatchCallback& on_batch = {},
                        const StopCondition& stop = {}, const BatchStop& until = {});
/// The same for a plain objective.
MinimizeResult Minimize(Optimizer& optimizer, const OptimizerProblem& problem, Rng rng, const ObjectiveFunction& objective,
                        ParallelEvaluator& evaluator, double penalty, const BatchCallback& on_batch = {},
                        const StopCondition& stop = {});

}  // namespace mops
