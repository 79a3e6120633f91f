// The base-class halves of the plugin interfaces: argument checks, timing, result initialisation.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mops/environment.hpp"
#include "mops/error.hpp"
#include "mops/llm_backend.hpp"
#include "mops/simulator.hpp"
#include "mops/task.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string_view ToString(LlmStatus status) {
  switch (status) {
    case LlmStatus::kNotSet: return "not_set";
    case LlmStatus::kOk: return "ok";
    case LlmStatus::kEmptyReply: return "empty_reply";
    case LlmStatus::kRateLimited: return "rate_limited";
    case LlmStatus::kTimeout: return "timeout";
    case LlmStatus::kServerError: return "server_error";
    case LlmStatus::kNotRecorded: return "not_recorded";
  }
  return "unknown";
}

LlmReply LlmBackend::Complete(const Conversation& conversation) {
  if (conversation.empty()) throw UsageError("LlmBackend::Complete: the conversation is empty");
  for (const ChatMessage& m : conversation) {
    if (m.role != "system" && m.role != "user" && m.role != "assistant") {
      throw UsageError("LlmBackend::Complete: unknown message role '" + m.role +
                       "' (use system, user or assistant)");
    }
  }
  LlmReply reply;
  const auto start = std::chrono::steady_clock::now();
  DoComplete(conversation, &reply);
  reply.latency_s = SecondsSince(start);
  if (reply.status == LlmStatus::kNotSet && reply.error.empty()) {
    reply.error = "the backend returned without setting a status";
  }
  if (reply.status == LlmStatus::kOk && reply.text.empty()) {
    reply.status = LlmStatus::kEmptyReply;
    reply.error = "the reply has no content";
  }
  return reply;
}

std::string_view ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kNotSet: return "not_set";
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kIterationLimit: return "iteration_limit";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kNumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

SolveResult TrajectorySolver::Solve(const TrajectoryProblem& problem, const Trajectory* warm_start) const {
  SolveResult result;
  const auto start = std::chrono::steady_clock::now();
  DoSolve(problem, warm_start, &result);
  result.seconds = SecondsSince(start);
  if (result.status == SolveStatus::kNotSet && result.message.empty()) {
    result.message = "the solver returned without setting a status";
  }
  return result;
}

std::string_view ToString(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kNotSet: return "not_set";
    case SimulationStatus::kOk: return "ok";
    case SimulationStatus::kDiverged: return "diverged";
    case SimulationStatus::kFailed: return "failed";
  }
  return "unknown";
}

Rollout Simulator::Simulate(const Scene& scene, const Trajectory& trajectory, const PlanExecution& plan) const {
  if (trajectory.q.size() != static_cast<std::size_t>(trajectory.steps) * trajectory.dofs) {
    throw UsageError("Simulator::Simulate: trajectory has " + std::to_string(trajectory.q.size()) +
                     " values, expected steps × dofs = " + std::to_string(trajectory.steps * trajectory.dofs));
  }
  Rollout rollout;
  const auto start = std::chrono::steady_clock::now();
  if (plan.steps.size() != plan.actions.size() || plan.statuses.size() != plan.actions.size()) {
    throw UsageError("Simulator::Simulate: the plan execution needs steps and a status per action");
  }
  DoSimulate(scene, trajectory, plan, &rollout);
  rollout.seconds = SecondsSince(start);
  if (rollout.status == SimulationStatus::kNotSet && rollout.message.empty()) {
    rollout.message = "the simulator returned without setting a status";
  }
  return rollout;
}

std::vector<std::string> Environment::SkillNames() const {
  std::vector<std::string> names;
  for (const SkillInfo& s : Skills()) names.push_back(s.name);
  return names;
}

CompileResult Environment::Compile(const std::vector<Action>& actions, const Scene& scene) const {
  CompileResult result;
  const std::vector<SkillInfo> skills = Skills();
  for (std::size_t i = 0; i < actions.size(); ++i) {
    bool known = false;
    for (const SkillInfo& s : skills) known |= s.name == actions[i].name;
    if (!known) {
      std::string names;
      for (const SkillInfo& s : skills) names += (names.empty() ? "" : ", ") + s.name;
      result.error = "action " + std::to_string(i) + " ('" + actions[i].name +
                     "') is not a skill of this environment; skills: " + names;
      return result;
    }
  }
  DoCompile(actions, scene, &result);
  if (!result.ok && result.error.empty()) result.error = "the environment could not compile the plan";
  return result;
}

double Task::MaxError() const { return std::numeric_limits<double>::quiet_NaN(); }

double NormalisedPerformance(double error, double max_error) {
  if (std::isnan(error) || std::isnan(max_error) || max_error <= 0) return std::numeric_limits<double>::quiet_NaN();
  const double e = std::max(error, 0.0);
  return std::clamp(1 - std::log1p(e) / std::log1p(max_error), 0.0, 1.0);
}

CostReport Task::Cost(const Rollout& rollout) const {
  CostReport report;
  DoCost(rollout, &report);
  if (std::isnan(report.total)) {
    throw Error("task cost is NaN" + (report.note.empty() ? std::string() : " (" + report.note + ")"));
  }
  return report;
}

}  // namespace mops
