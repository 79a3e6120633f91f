// The base-class halves of the plugin interfaces: argument checks, timing, result initialisation.
#include <algorithm>
#include <filesystem>
#include <chrono>
#include <cmath>
#include <limits>

#include "mops/environment.hpp"
#include "mops/error.hpp"
#include "mops/llm_backend.hpp"
#include "mops/simulator.hpp"
#include "mops/task.hpp"
#include "mops/stop.hpp"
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

std::string ToValidUtf8(std::string_view text, bool* replaced) {
  std::string out;
  out.reserve(text.size());
  *replaced = false;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (s[i + k] & 0xC0) == 0x80;
    if (ok && len > 1) {  // no overlong forms, surrogates or code points above U+10FFFF
      std::uint32_t cp = c & (0x7F >> len);
      for (std::size_t k = 1; k < len; ++k) cp = (cp << 6) | (s[i + k] & 0x3F);
      ok = !(len == 2 && cp < 0x80) && !(len == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) &&
           !(len == 4 && (cp < 0x10000 || cp > 0x10FFFF));
    }
    if (ok) {
      out.append(text.substr(i, len));
      i += len;
    } else {
      out += "\xEF\xBF\xBD";
      *replaced = true;
      ++i;
    }
  }
  return out;
}

LlmReply LlmBackend::Complete(const Conversation& conversation, const StopCondition& stop) {
  if (conversation.empty()) throw UsageError("LlmBackend::Complete: the conversation is empty");
  for (const ChatMessage& m : conversation) {
    if (m.role != "system" && m.role != "user" && m.role != "assistant") {
      throw UsageError("LlmBackend::Complete: unknown message role '" + m.role +
                       "' (use system, user or assistant)");
    }
  }
  LlmReply reply;
  const auto start = std::chrono::steady_clock::now();
  if (stop.StopRequested()) {
    reply.status = LlmStatus::kTimeout;
    reply.error = stop.Cancelled() ? "the run was stopped before the request" : "the run's time limit was reached";
    return reply;
  }
  DoComplete(conversation, stop, &reply);
  reply.latency_s = SecondsSince(start);
  if (reply.status == LlmStatus::kNotSet && reply.error.empty()) {
    reply.error = "the backend returned without setting a status";
  }
  // Whatever a backend got from its server, what the host keeps is valid UTF-8.
  bool replaced = false;
  reply.text = ToValidUtf8(reply.text, &replaced);
  reply.invalid_utf8_replaced |= replaced;
  reply.error = ToValidUtf8(reply.error, &replaced);
  reply.model = ToValidUtf8(reply.model, &replaced);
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

SolveResult TrajectorySolver::Solve(const TrajectoryProblem& problem, const WarmStart* warm_start,
                                   const StopCondition& stop) const {
  SolveResult result;
  const auto start = std::chrono::steady_clock::now();
  DoSolve(problem, warm_start, stop, &result);
  result.seconds = SecondsSince(start);
  if (result.status == SolveStatus::kNotSet && result.message.empty()) {
    result.message = "the solver returned without setting a status";
  }
  return result;
}

Eigen::VectorXd ServoReference::Waypoint(int k) const {
  if (k < 0) return start_;
  return Eigen::Map<const Eigen::VectorXd>(path_.row(std::min(k, path_.steps - 1)), path_.dofs);
}

Eigen::VectorXd ServoReference::Tangent(int k) const {
  if (k < 0 || k >= path_.steps - 1) return Eigen::VectorXd::Zero(start_.size());
  return (Waypoint(k + 1) - Waypoint(k - 1)) / (2 * path_.dt);
}

void ServoReference::At(double time, Eigen::VectorXd* q, Eigen::VectorXd* v) const {
  const int T = path_.steps;
  const double dt = path_.dt;
  if (time >= T * dt) {
    *q = Waypoint(T - 1);
    v->setZero(start_.size());
    return;
  }
  const int k = std::clamp(static_cast<int>(std::floor(time / dt)), 0, T - 1) - 1;  // segment [k, k+1]
  const double s = std::clamp((time - (k + 1) * dt) / dt, 0.0, 1.0);
  const Eigen::VectorXd p0 = Waypoint(k), p1 = Waypoint(k + 1), m0 = Tangent(k) * dt, m1 = Tangent(k + 1) * dt;
  const double s2 = s * s, s3 = s2 * s;
  *q = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  *v = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) / dt;
}

std::string_view ToString(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kNotSet: return "not_set";
    case SimulationStatus::kOk: return "ok";
    case SimulationStatus::kDiverged: return "diverged";
    case SimulationStatus::kFailed: return "failed";
    case SimulationStatus::kStopped: return "stopped";
  }
  return "unknown";
}

const FrameTrace* Rollout::Trace(std::string_view frame) const {
  for (const FrameTrace& t : traces) {
    if (t.frame == frame) return &t;
  }
  return nullptr;
}

void Rollout::Append(const Rollout& next) {
  const int offset = executed.steps;
  if (executed.dofs == 0) executed.dofs = next.executed.dofs;
  executed.dt = next.executed.dt;
  executed.q.insert(executed.q.end(), next.executed.q.begin(), next.executed.q.end());
  executed.steps += next.executed.steps;
  if (traces.size() < next.traces.size()) traces.resize(next.traces.size());
  for (std::size_t i = 0; i < next.traces.size(); ++i) {
    if (traces[i].frame.empty()) traces[i].frame = next.traces[i].frame;
    traces[i].poses.insert(traces[i].poses.end(), next.traces[i].poses.begin(), next.traces[i].poses.end());
  }
  for (ContactInterval c : next.contacts) {
    c.first_step += offset;
    c.last_step += offset;
    // A contact that lasts over the boundary is one interval.
    auto joined = std::find_if(contacts.begin(), contacts.end(), [&](const ContactInterval& o) {
      return o.a == c.a && o.b == c.b && o.last_step == offset - 1 && c.first_step == offset;
    });
    if (joined != contacts.end()) {
      joined->last_step = c.last_step;
      if (!joined->normal_force.empty() || !c.normal_force.empty()) {
        joined->normal_force.resize(static_cast<std::size_t>(offset - joined->first_step), 0.0);
        joined->normal_force.insert(joined->normal_force.end(), c.normal_force.begin(), c.normal_force.end());
      }
    } else {
      contacts.push_back(std::move(c));
    }
  }
  joint_torques.insert(joint_torques.end(), next.joint_torques.begin(), next.joint_torques.end());
  max_tracking_error = std::max(max_tracking_error, next.max_tracking_error);
  final_q = next.final_q;
  bodies = next.bodies;
  seconds += next.seconds;
  if (status == SimulationStatus::kOk || status == SimulationStatus::kNotSet) {
    status = next.status;
    // Every piece's message is kept (a simulator's notes on an earlier push matter too), up to 4 kB.
    constexpr std::size_t kMaxMessage = 4096;
    if (!next.message.empty() && message.size() < kMaxMessage) {
      message += (message.empty() ? "" : " | ") + next.message;
      if (message.size() > kMaxMessage) message = message.substr(0, kMaxMessage) + "...";
    }
  }
}

Rollout Simulator::Simulate(const Scene& scene, const Trajectory& trajectory, const Observation& observe,
                            const StopCondition& stop) const {
  if (trajectory.q.size() != static_cast<std::size_t>(trajectory.steps) * trajectory.dofs) {
    throw UsageError("Simulator::Simulate: trajectory has " + std::to_string(trajectory.q.size()) +
                     " values, expected steps × dofs = " + std::to_string(trajectory.steps * trajectory.dofs));
  }
  if (trajectory.steps > 0 && trajectory.dofs != scene.robot().dofs()) {
    throw UsageError("Simulator::Simulate: trajectory has " + std::to_string(trajectory.dofs) + " joints, the robot " +
                     std::to_string(scene.robot().dofs()));
  }
  for (const std::string& f : observe.frames) (void)scene.WorldPose(f);  // throws ConfigError naming it
  for (const auto& [a, b] : observe.contact_pairs) {
    (void)scene.WorldPose(a);
    (void)scene.BodyIndex(b);
  }
  Rollout rollout;
  for (const Body& b : scene.bodies()) {
    if (b.held_by.empty()) continue;
    (void)scene.robot().LinkIndex(b.held_by);  // throws naming it
    if (!SupportsGrasps()) {
      rollout.status = SimulationStatus::kFailed;
      rollout.message = "this simulator does not simulate grasps (body '" + b.name + "' is held by '" + b.held_by + "')";
      return rollout;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  DoSimulate(scene, trajectory, observe, stop, &rollout);
  rollout.seconds = SecondsSince(start);
  if (rollout.status == SimulationStatus::kNotSet && rollout.message.empty()) {
    rollout.message = "the simulator returned without setting a status";
  }
  if (rollout.status == SimulationStatus::kOk && rollout.traces.size() != observe.frames.size()) {
    rollout.status = SimulationStatus::kFailed;
    rollout.message = "the simulator returned " + std::to_string(rollout.traces.size()) + " traces for " +
                      std::to_string(observe.frames.size()) + " observed frames";
  }
  return rollout;
}

Outcome::~Outcome() = default;

bool Environment::Render(const Scene&, const Outcome&, const std::filesystem::path&) const { return false; }

std::shared_ptr<const Outcome> Environment::Interpret(const Scene& scene, const PlanExecution& plan,
                                                      const Rollout& rollout) const {
  if (plan.steps.size() != plan.actions.size() || plan.statuses.size() != plan.actions.size()) {
    throw UsageError("Environment::Interpret: the plan execution needs steps and a status per action");
  }
  std::shared_ptr<const Outcome> outcome = DoInterpret(scene, plan, rollout);
  if (!outcome) throw Error("the environment returned no outcome");
  return outcome;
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
  for (const Segment& s : result.segments) {
    if (result.ok && (s.action < 0 || static_cast<std::size_t>(s.action) >= actions.size())) {
      result.ok = false;
      result.error = "the environment compiled a segment for action " + std::to_string(s.action) + " of a plan of " +
                     std::to_string(actions.size());
    }
    for (const Grasp& g : s.grasps) {
      if (!result.ok) break;
      (void)scene.BodyIndex(g.body);          // throws ConfigError naming it: the plugin's bug
      (void)scene.robot().LinkIndex(g.link);
    }
  }
  return result;
}

double Task::MaxError() const { return std::numeric_limits<double>::quiet_NaN(); }

double NormalisedPerformance(double error, double max_error) {
  if (std::isnan(error) || std::isnan(max_error) || max_error <= 0) return std::numeric_limits<double>::quiet_NaN();
  const double e = std::max(error, 0.0);
  return std::clamp(1 - std::log1p(e) / std::log1p(max_error), 0.0, 1.0);
}

CostReport Task::Cost(const Outcome& outcome) const {
  CostReport report;
  DoCost(outcome, &report);
  if (std::isnan(report.total)) {
    throw Error("task cost is NaN" + (report.note.empty() ? std::string() : " (" + report.note + ")"));
  }
  return report;
}

}  // namespace mops

namespace mops {

StopCondition StopCondition::After(double seconds) { return StopCondition().Within(seconds); }

StopCondition StopCondition::Cancellable() {
  StopCondition c;
  c.flag_ = std::make_shared<std::atomic<bool>>(false);
  return c;
}

StopCondition StopCondition::Within(double seconds) const {
  StopCondition c = *this;
  if (std::isfinite(seconds)) {
    const auto now = Clock::now();
    const double capped = std::clamp(seconds, 0.0, 1e9);  // ~30 years: no overflow of the clock
    const auto d = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(capped));
    c.deadline_ = std::min(c.deadline_, d);
  }
  return c;
}

void StopCondition::RequestStop() const {
  if (flag_) flag_->store(true, std::memory_order_relaxed);
}

bool StopCondition::StopRequested() const {
  if (Cancelled()) return true;
  return HasDeadline() && Clock::now() >= deadline_;
}

double StopCondition::SecondsLeft() const {
  if (Cancelled()) return 0;
  if (!HasDeadline()) return std::numeric_limits<double>::infinity();
  return std::max(0.0, std::chrono::duration<double>(deadline_ - Clock::now()).count());
}

}  // namespace mops

#include "mops/experiment.hpp"
#include "mops/method.hpp"

namespace mops {

const PluginSelection& MethodContext::Selection(PluginKind kind) const {
  const PluginSelection* s = experiment.Plugin(kind);
  if (s == nullptr) {
    throw PluginError("method '" + experiment.method() + "' asked for a " + std::string(PluginKindName(kind)) +
                      " plugin, but the experiment has no '" + std::string(PluginKindName(kind)) +
                      "' section (the method should list it in Needs())");
  }
  return *s;
}

MethodResult Method::Run(MethodContext& context) {
  MethodResult result;
  DoRun(context, &result);
  if (result.status != "completed" && result.status != "failed") {
    result.message = "the method returned status '" + result.status + "'";
    result.status = "failed";
  }
  return result;
}

std::filesystem::path PluginDataDirectory(const std::filesystem::path& plugin, const std::string& relative,
                                          const std::filesystem::path& fallback) {
  const std::filesystem::path installed =
      plugin.parent_path().parent_path().parent_path().parent_path() / "share" / "mops" / relative;
  std::error_code ec;
  return !plugin.empty() && std::filesystem::is_directory(installed, ec) ? installed : fallback;
}

bool ReadNumbers(const Action& action, std::size_t index, const char* const* names, std::size_t count, double* values,
                 std::string* error) {
  const std::string which = "action " + std::to_string(index) + " ('" + action.name + "')";
  if (action.params.size() != count) {
    std::string list;
    for (std::size_t k = 0; k < count; ++k) list += (k ? ", " : "") + std::string(names[k]);
    *error = which + " needs " + std::to_string(count) + " numbers [" + list + "], got " +
             std::to_string(action.params.size());
    return false;
  }
  for (std::size_t k = 0; k < count; ++k) {
    const double* number = std::get_if<double>(&action.params[k]);
    if (number == nullptr) {
      *error = which + ": " + names[k] + " is not a number";
      return false;
    }
    values[k] = *number;
  }
  return true;
}

}  // namespace mops
