// One evaluation of a plan, the unit of work of the optimisers: compile the actions, then per
// segment solve its trajectory problem from where the robot is and simulate the solution from the
// state the previous segment left; interpret the rollout into the environment's outcome; score it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mops/environment.hpp"
#include "mops/evaluation.hpp"
#include "mops/simulator.hpp"
#include "mops/stop.hpp"
#include "mops/task.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {

/// The plugins one plan evaluation runs through.
struct PlanPipeline {
  const Environment& environment;
  const TrajectorySolver& solver;
  const Simulator& simulator;
  const Task& task;
  /// Per-call limits (s); infinite means only the run's stop condition applies.
  double solve_time_s = INFINITY;
  double simulate_time_s = INFINITY;
  /// PlanEvaluation::solutions are kept when their trajectories hold at most this many values
  /// (warm starts of later evaluations; a plan over it keeps none, so a hostile program's huge plan
  /// cannot make the host hold its solutions batch after batch). 0: never kept.
  std::int64_t max_kept_solution_values = std::int64_t{1} << 20;
};

/// One segment's solve and the signature of the problem it solved (TrajectoryProblem::Signature).
struct SegmentSolution {
  SolveResult result;
  std::vector<double> signature;
};

/// The solves of a plan evaluation's segments, in order: what a later evaluation warm-starts from.
using SegmentSolutions = std::vector<SegmentSolution>;

struct PlanEvaluation {
  CompileResult compile;
  PlanExecution execution;
  Trajectory trajectory;  ///< the segments that were solved, one after the other
  /// Each solved segment's result, in order; null when none was solved or they were over
  /// PlanPipeline::max_kept_solution_values.
  std::shared_ptr<const SegmentSolutions> solutions;
  Rollout rollout;        ///< their simulations, appended
  std::shared_ptr<const Outcome> outcome;
  std::shared_ptr<const Scene> final_scene;
  CostReport cost;
  SolveStatus worst_status = SolveStatus::kConverged;  ///< of the segments attempted
  double max_violation = 0;
  int solve_iterations = 0;  ///< the solver's iterations, all segments
  double compile_s = 0, solve_s = 0, simulate_s = 0, cost_s = 0;
  std::string error;  ///< why the plan could not be scored normally ("" when it was)
};

/// Runs the pipeline from `scene`. A segment whose solve does not converge, or whose simulation
/// fails, stops the execution (the later actions are not attempted, as in the reference); the
/// environment and the task then see what was executed. A plan that does not compile gets no
/// rollout or outcome, `error` says why and `cost.total` is `compile_failure_cost`.
///
/// `warm`: earlier evaluations' solutions, nearest first. Segment k's solve starts from the one of
/// them whose segment k converged on a problem of the same shape (steps and joints) with the
/// signature nearest to its own (squared Euclidean; ties, and signatures of another size, by the
/// order of `warm`); none: cold.
PlanEvaluation EvaluatePlan(const PlanPipeline& pipeline, const std::vector<Action>& actions, const Scene& scene,
                            double compile_failure_cost, const StopCondition& stop = {},
                            const std::vector<const SegmentSolutions*>& warm = {});

/// The Evaluation value of a plan evaluation (its cost, terms, statuses, timings and outcome).
Evaluation ToEvaluation(const PlanEvaluation& plan);

}  // namespace mops
