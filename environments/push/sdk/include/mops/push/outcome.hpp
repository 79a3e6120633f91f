// What a push plan did, for the pushing domain's tasks: where every body ended, where the gripper
// ended, the markers (the wall task's target), and which actions could not be carried out.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "mops/environment.hpp"

namespace mops::push {

struct BodyState {
  std::string name;
  Pose pose;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Vector3d color = Eigen::Vector3d::Zero();
  bool movable = false;  ///< a body with mass (a block), not the table or the wall
};

class PushOutcome final : public Outcome {
 public:
  std::vector<BodyState> bodies;   ///< final poses, in scene order
  std::vector<BodyState> markers;  ///< fixed markers (not simulated)
  Eigen::Vector3d gripper = Eigen::Vector3d::Zero();  ///< final position of the point between the fingertips
  std::vector<int> infeasible_actions;                ///< actions that were not carried out
  std::string infeasible;                             ///< why the first of them was not

  /// A body or marker by name, or nullptr.
  const BodyState* Find(const std::string& name) const;
  /// The xy positions of the movable bodies, in scene order.
  std::vector<Eigen::Vector2d> MovableXy() const;
  /// {"bodies": [{"name", "position", "yaw"}…], "markers": […], "gripper": [x, y, z], "infeasible_actions": […]}
  std::string ToJson() const override;
};

}  // namespace mops::push
