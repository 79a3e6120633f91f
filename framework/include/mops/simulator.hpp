// Plays a solved trajectory in a scene and reports what happened (strokes drawn, blocks moved).
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mops/action.hpp"
#include "mops/plugin.hpp"
#include "mops/scene.hpp"
#include "mops/trajectory.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {

/// What the host executed: the plan, and for each action the steps of the trajectory that carry it
/// out and how its solve ended (an action whose solve failed was not carried out).
struct PlanExecution {
  std::vector<Action> actions;
  std::vector<std::pair<int, int>> steps;   ///< per action: first and last step in the trajectory
  std::vector<SolveStatus> statuses;        ///< per action
  bool Feasible(std::size_t action) const {
    return action < statuses.size() && statuses[action] == SolveStatus::kConverged;
  }
};

enum class SimulationStatus { kNotSet, kOk, kDiverged, kFailed };
std::string_view ToString(SimulationStatus status);

/// A stroke of ink: where it starts and ends on the board, in the world and in the camera image.
struct InkStroke {
  int action = -1;  ///< the action that drew it (-1: unknown)
  Eigen::Vector2d board_start = Eigen::Vector2d::Zero(), board_end = Eigen::Vector2d::Zero();
  Eigen::Vector3d world_start = Eigen::Vector3d::Zero(), world_end = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel_start = Eigen::Vector2d::Zero();   ///< NaN when infeasible (commanded mode)
  Eigen::Vector2d pixel_vector = Eigen::Vector2d::Zero();
};

/// What a simulation produced.
struct Rollout {
  SimulationStatus status = SimulationStatus::kNotSet;
  Trajectory executed;
  Eigen::VectorXd final_q;
  std::vector<Body> bodies;          ///< final poses of the scene's bodies
  std::vector<InkStroke> strokes;    ///< drawing: the strokes, in drawing order
  double seconds = 0;
  std::string message;
};

/// Simulate is const and thread-safe (parallel evaluation). The base checks the trajectory's shape,
/// times the call and checks a status was set.
class Simulator : public PluginObject {
 public:
  Rollout Simulate(const Scene& scene, const Trajectory& trajectory, const PlanExecution& plan) const;

  /// Writes a picture of the outcome as PNG (for people and for vision-model feedback). Returns
  /// false when this simulator draws no pictures; throws Error when the file cannot be written.
  virtual bool Render(const Scene& scene, const Rollout& rollout, const std::filesystem::path& png) const {
    (void)scene;
    (void)rollout;
    (void)png;
    return false;
  }

 protected:
  virtual void DoSimulate(const Scene& scene, const Trajectory& trajectory, const PlanExecution& plan,
                          Rollout* rollout) const = 0;
};

template <>
struct PluginKindOf<Simulator> {
  static constexpr PluginKind value = PluginKind::kSimulator;
};

}  // namespace mops
