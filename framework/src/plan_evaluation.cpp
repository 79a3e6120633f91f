#include "mops/plan_evaluation.hpp"

#include <chrono>

namespace mops {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

PlanEvaluation EvaluatePlan(const Environment& environment, const TrajectorySolver& solver, const Simulator& simulator,
                            const Task& task, const std::vector<Action>& actions, const Scene& scene,
                            double compile_failure_cost) {
  PlanEvaluation e;
  auto t = Clock::now();
  e.compile = environment.Compile(actions, scene);
  e.compile_s = Since(t);
  if (!e.compile.ok) {
    e.error = e.compile.error;
    e.cost.total = compile_failure_cost;
    e.cost.note = e.compile.error;
    return e;
  }
  const int n = scene.robot().dofs();
  e.execution.actions = actions;
  e.execution.steps.assign(actions.size(), {-1, -1});
  e.execution.statuses.assign(actions.size(), SolveStatus::kNotSet);
  e.trajectory.dofs = n;
  Eigen::VectorXd q = scene.q();
  t = Clock::now();
  for (const CompiledSegment& segment : e.compile.segments) {
    const TrajectoryProblem problem = segment.make(q);
    e.trajectory.dt = problem.dt();
    const SolveResult r = solver.Solve(problem);
    e.max_violation = std::max({e.max_violation, r.max_eq_violation, r.max_ineq_violation});
    const std::size_t a = static_cast<std::size_t>(segment.action);
    e.execution.statuses[a] = r.status;
    if (r.status != SolveStatus::kConverged) {
      e.worst_status = r.status;
      if (e.error.empty()) {
        e.error = "action " + std::to_string(segment.action) + " ('" + actions[a].name + "'): the solver returned " +
                  std::string(ToString(r.status)) + (r.message.empty() ? "" : " (" + r.message + ")");
      }
      break;  // later actions are not attempted
    }
    const int first = e.trajectory.steps;
    e.trajectory.q.insert(e.trajectory.q.end(), r.trajectory.q.begin(), r.trajectory.q.end());
    e.trajectory.steps += r.trajectory.steps;
    if (e.execution.steps[a].first < 0) e.execution.steps[a].first = first;
    e.execution.steps[a].second = e.trajectory.steps - 1;
    q = Eigen::Map<const Eigen::VectorXd>(r.trajectory.row(r.trajectory.steps - 1), n);
  }
  e.solve_s = Since(t);
  t = Clock::now();
  e.rollout = simulator.Simulate(scene, e.trajectory, e.execution);
  e.simulate_s = Since(t);
  t = Clock::now();
  e.cost = task.Cost(e.rollout);
  e.cost_s = Since(t);
  return e;
}

}  // namespace mops
