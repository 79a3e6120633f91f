// One evaluation of a plan, the unit of work of the optimisers: compile the actions, solve their
// trajectory segments one after the other, simulate, and score.
#pragma once

#include <string>
#include <vector>

#include "mops/environment.hpp"
#include "mops/simulator.hpp"
#include "mops/task.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {

struct PlanEvaluation {
  CompileResult compile;
  PlanExecution execution;
  Trajectory trajectory;  ///< the segments that were solved, one after the other
  Rollout rollout;
  CostReport cost;
  SolveStatus worst_status = SolveStatus::kConverged;  ///< of the segments attempted
  double max_violation = 0;
  double compile_s = 0, solve_s = 0, simulate_s = 0, cost_s = 0;
  std::string error;  ///< why the plan could not be scored normally ("" when it was)
};

/// Runs the pipeline from `scene`. A segment whose solve does not converge stops the execution (the
/// later actions are not attempted, as in the reference); the simulator and the task then see what
/// was executed. A plan that does not compile gets no rollout and `error` says why; `cost.total` is
/// then `compile_failure_cost`.
PlanEvaluation EvaluatePlan(const Environment& environment, const TrajectorySolver& solver, const Simulator& simulator,
                            const Task& task, const std::vector<Action>& actions, const Scene& scene,
                            double compile_failure_cost);

}  // namespace mops
