#include "mops/plan_evaluation.hpp"

#include <cmath>
#include <chrono>

#include "mops/error.hpp"

namespace mops {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Eigen::VectorXd LastRow(const Trajectory& t) {
  return Eigen::Map<const Eigen::VectorXd>(t.row(t.steps - 1), t.dofs);
}

// Of `warm`, the solution of segment `k` that converged on a problem of `problem`'s shape with the
// signature nearest `signature` (ties and other sizes: the first in `warm`); null: none.
const SolveResult* WarmSolution(const std::vector<const SegmentSolutions*>& warm, std::size_t k,
                                const TrajectoryProblem& problem, const std::vector<double>& signature) {
  const SolveResult* best = nullptr;
  double best_distance = INFINITY;
  for (const SegmentSolutions* solutions : warm) {
    if (solutions == nullptr || solutions->size() <= k) continue;
    const SegmentSolution& s = (*solutions)[k];
    const SolveResult& r = s.result;
    if (r.status != SolveStatus::kConverged || r.trajectory.steps != problem.steps() ||
        r.trajectory.dofs != problem.dofs()) {
      continue;
    }
    double d = INFINITY;  // another size: ranked by the order of `warm` only
    if (s.signature.size() == signature.size()) {
      d = 0;
      for (std::size_t i = 0; i < signature.size(); ++i) d += (s.signature[i] - signature[i]) * (s.signature[i] - signature[i]);
    }
    if (best == nullptr || d < best_distance) {
      best = &r;
      best_distance = d;
    }
  }
  return best;
}

}  // namespace

PlanEvaluation EvaluatePlan(const PlanPipeline& p, const std::vector<Action>& actions, const Scene& scene,
                            double compile_failure_cost, const StopCondition& stop,
                            const std::vector<const SegmentSolutions*>& warm) {
  PlanEvaluation e;
  auto t = Clock::now();
  e.compile = p.environment.Compile(actions, scene);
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
  auto state = std::make_shared<Scene>(scene);  // where the simulation has left the world
  Eigen::VectorXd planned_end = scene.q();
  bool first = true;
  auto solutions = std::make_shared<SegmentSolutions>();
  std::int64_t solution_values = 0;
  for (Segment& segment : e.compile.segments) {
    const std::size_t a = static_cast<std::size_t>(segment.action);
    // "action 1 ('place_sr')", and "motion 2 of 3" when the action has several segments.
    auto which = [&] {
      int index = 0, count = 0;
      for (const Segment& s : e.compile.segments) {
        if (s.action != segment.action) continue;
        ++count;
        if (&s <= &segment) ++index;
      }
      std::string w = "action " + std::to_string(segment.action) + " ('" + actions[a].name + "')";
      if (count > 1) w += ", motion " + std::to_string(index) + " of " + std::to_string(count);
      return w;
    };
    if (segment.problem_at) {  // a motion towards the world as the earlier segments left it
      try {
        segment.problem = segment.problem_at(*state);
      } catch (const UsageError& error) {
        e.execution.statuses[a] = SolveStatus::kInfeasible;
        e.worst_status = SolveStatus::kInfeasible;
        if (e.error.empty()) e.error = which() + ": " + error.what();
        break;  // later actions are not attempted
      }
    }
    segment.problem.set_q_start(segment.start == SegmentStart::kPlanned ? planned_end : state->q());
    e.trajectory.dt = segment.problem.dt();
    t = Clock::now();
    std::vector<double> signature = segment.problem.Signature();
    const SolveResult* from = WarmSolution(warm, solutions->size(), segment.problem, signature);
    const WarmStart warm_start = from ? WarmStart::From(*from) : WarmStart{};
    solutions->push_back({p.solver.Solve(segment.problem, from ? &warm_start : nullptr, stop.Within(p.solve_time_s)),
                          std::move(signature)});
    const SolveResult& r = solutions->back().result;
    solution_values += static_cast<std::int64_t>(r.trajectory.q.size() + r.multipliers.size() +
                                                  solutions->back().signature.size());
    e.solve_s += Since(t);
    e.solve_iterations += r.iterations;
    e.max_violation = std::max({e.max_violation, r.max_eq_violation, r.max_ineq_violation});
    e.execution.statuses[a] = r.status;
    if (r.status != SolveStatus::kConverged) {
      e.worst_status = r.status;
      if (e.error.empty()) {
        e.error = which() + ": the solver returned " +
                  std::string(ToString(r.status)) + (r.message.empty() ? "" : " (" + r.message + ")");
      }
      break;  // later actions are not attempted
    }
    for (Body& body : state->mutable_bodies()) {
      body.held_by.clear();
      body.carried = false;
      for (const Grasp& g : segment.grasps) {
        if (g.body != body.name) continue;
        body.held_by = g.link;
        body.carried = g.carried;
      }
    }
    t = Clock::now();
    Rollout piece = p.simulator.Simulate(*state, r.trajectory, e.compile.observe, stop.Within(p.simulate_time_s));
    e.simulate_s += Since(t);
    const int first_step = e.trajectory.steps;
    e.trajectory.q.insert(e.trajectory.q.end(), r.trajectory.q.begin(), r.trajectory.q.end());
    e.trajectory.steps += r.trajectory.steps;
    if (e.execution.steps[a].first < 0) e.execution.steps[a].first = first_step;
    e.execution.steps[a].second = e.trajectory.steps - 1;
    planned_end = LastRow(r.trajectory);
    if (first) {
      e.rollout = std::move(piece);
      first = false;
    } else {
      e.rollout.Append(piece);
    }
    if (e.rollout.status == SimulationStatus::kOk) {
      state->set_q(e.rollout.final_q);
      if (e.rollout.bodies.size() == state->bodies().size()) state->mutable_bodies() = e.rollout.bodies;
    } else {
      if (e.error.empty()) {
        e.error = which() + ": the simulator returned " +
                  std::string(ToString(e.rollout.status)) +
                  (e.rollout.message.empty() ? "" : " (" + e.rollout.message + ")");
      }
      break;
    }
  }
  if (first) {  // nothing was executed: the world as it was
    e.rollout.status = SimulationStatus::kOk;
    e.rollout.final_q = scene.q();
    e.rollout.bodies = scene.bodies();
    e.rollout.executed.dofs = n;
    e.rollout.traces.resize(e.compile.observe.frames.size());
    for (std::size_t i = 0; i < e.rollout.traces.size(); ++i) e.rollout.traces[i].frame = e.compile.observe.frames[i];
  }
  for (std::vector<Body>* bodies : {&state->mutable_bodies(), &e.rollout.bodies}) {  // grasps last one segment
    for (Body& body : *bodies) {
      body.held_by.clear();
      body.carried = false;
    }
  }
  e.final_scene = state;
  if (!solutions->empty() && solution_values <= p.max_kept_solution_values) e.solutions = std::move(solutions);
  t = Clock::now();
  e.outcome = p.environment.Interpret(scene, e.execution, e.rollout);
  e.cost = p.task.Cost(*e.outcome);
  e.cost_s = Since(t);
  return e;
}

Evaluation ToEvaluation(const PlanEvaluation& plan) {
  Evaluation v;
  v.value = plan.cost.total;
  v.terms = plan.cost.terms;
  v.note = plan.cost.note;
  v.error = plan.error;
  if (plan.compile.ok) v.solve_status = std::string(ToString(plan.worst_status));
  v.violation = plan.max_violation;
  v.solve_iterations = plan.solve_iterations;
  v.compile_s = plan.compile_s;
  v.solve_s = plan.solve_s;
  v.simulate_s = plan.simulate_s;
  v.cost_s = plan.cost_s;
  v.outcome = plan.outcome;
  v.final_scene = plan.final_scene;
  v.solutions = plan.solutions;
  return v;
}

}  // namespace mops
