#include "mops/push/outcome.hpp"
#include "mops/push/scene.hpp"
#include "mops/push/task.hpp"

#include <cmath>

#include "mops/error.hpp"
#include "mops/run_record.hpp"

namespace mops::push {
namespace {

std::string Vec(const Eigen::Vector3d& v) { return "[" + JsonNumberText(v.x()) + ", " + JsonNumberText(v.y()) + ", " + JsonNumberText(v.z()) + "]"; }
std::string Name(const std::string& s) {  // names are identifiers of the environment's scenes
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}
std::string Bodies(const std::vector<BodyState>& bodies) {
  std::string s = "[";
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const BodyState& b = bodies[i];
    s += (i ? ", " : "") + std::string("{\"name\": ") + Name(b.name) + ", \"position\": " + Vec(b.pose.p) +
         ", \"yaw\": " + JsonNumberText(std::atan2(b.pose.R(1, 0), b.pose.R(0, 0))) + ", \"up\": " + Vec(b.pose.R.col(2)) + "}";
  }
  return s + "]";
}

}  // namespace

const BodyState* PushOutcome::Find(const std::string& name) const {
  for (const BodyState& b : bodies) {
    if (b.name == name) return &b;
  }
  for (const BodyState& b : markers) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

std::vector<Eigen::Vector2d> PushOutcome::MovableXy() const {
  std::vector<Eigen::Vector2d> p;
  for (const BodyState& b : bodies) {
    if (b.movable) p.emplace_back(b.pose.p.x(), b.pose.p.y());
  }
  return p;
}

std::string PushOutcome::ToJson() const {
  std::string s = "{\"bodies\": " + Bodies(bodies) + ", \"markers\": " + Bodies(markers) + ", \"gripper\": " + Vec(gripper) +
                  ", \"infeasible_actions\": [";
  for (std::size_t i = 0; i < infeasible_actions.size(); ++i) s += (i ? ", " : "") + std::to_string(infeasible_actions[i]);
  return s + "]}";
}

const PushOutcome& OutcomeTask::Pushed(const Outcome& outcome) {
  const auto* pushed = dynamic_cast<const PushOutcome*>(&outcome);
  if (pushed == nullptr) throw Error("a pushing task was given the outcome of another environment");
  return *pushed;
}

double OutcomeTask::UntouchedCost(SceneKind kind) const {
  const PushScene built = BuildScene(kind, /*reference_compat=*/false);
  PushOutcome untouched;
  for (const Body& b : built.scene.bodies()) {
    untouched.bodies.push_back(BodyState{b.name, b.pose, b.size, b.color, b.mass > 0 && b.shape != Body::Shape::kPlane});
  }
  for (const Body& m : built.markers) untouched.markers.push_back(BodyState{m.name, m.pose, m.size, m.color, false});
  untouched.gripper = built.scene.WorldPose(kGripper).p;
  CostReport report;
  ScoreOutcome(untouched, &report);
  return report.total;
}

void OutcomeTask::DoCost(const Outcome& outcome, CostReport* report) const {
  const PushOutcome& pushed = Pushed(outcome);
  ScoreOutcome(pushed, report);
  if (!pushed.infeasible_actions.empty()) {
    report->total += penalty_;
    report->terms.emplace_back("infeasible", penalty_);
    if (report->note.empty()) report->note = pushed.infeasible;
  }
}

}  // namespace mops::push
