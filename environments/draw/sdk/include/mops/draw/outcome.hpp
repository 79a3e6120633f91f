// What a drawing is, for the drawing domain's tasks: the strokes of ink the pen left on the board,
// in drawing order, as the top camera sees them. The draw environment makes it from a rollout (the
// pen tip's trace and its contacts with the board); a task scores it.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "mops/environment.hpp"

namespace mops::draw {

/// A stroke of ink: where it starts and ends on the board, in the world and in the camera image.
struct InkStroke {
  int action = -1;  ///< the plan action that drew it (-1: unknown)
  Eigen::Vector2d board_start = Eigen::Vector2d::Zero(), board_end = Eigen::Vector2d::Zero();
  Eigen::Vector3d world_start = Eigen::Vector3d::Zero(), world_end = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel_start = Eigen::Vector2d::Zero();  ///< NaN when infeasible (commanded mode)
  Eigen::Vector2d pixel_vector = Eigen::Vector2d::Zero();
};

/// The drawing environment's outcome.
class DrawOutcome final : public Outcome {
 public:
  std::vector<InkStroke> strokes;

  /// {"strokes": [{"action", "start", "vector" (pixels), "board_start", "board_end" (m)}, …]}
  std::string ToJson() const override;
};

}  // namespace mops::draw
