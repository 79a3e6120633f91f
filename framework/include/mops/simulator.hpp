// Plays a solved trajectory in a scene and reports what happened (strokes drawn, blocks moved).
#pragma once

#include <string>
#include <string_view>

#include "mops/plugin.hpp"
#include "mops/trajectory.hpp"

namespace mops {

class Scene;  // mops/scene.hpp

enum class SimulationStatus { kNotSet, kOk, kDiverged, kFailed };
std::string_view ToString(SimulationStatus status);

/// What a simulation produced. Domain results (strokes, body poses) are added by the domains.
struct Rollout {
  SimulationStatus status = SimulationStatus::kNotSet;
  Trajectory executed;
  double seconds = 0;
  std::string message;
};

/// Simulate is const and thread-safe (parallel evaluation). The base times it and checks a
/// status was set.
class Simulator : public PluginObject {
 public:
  Rollout Simulate(const Scene& scene, const Trajectory& trajectory) const;

 protected:
  virtual void DoSimulate(const Scene& scene, const Trajectory& trajectory, Rollout* rollout) const = 0;
};

template <>
struct PluginKindOf<Simulator> {
  static constexpr PluginKind value = PluginKind::kSimulator;
};

}  // namespace mops
