// push_motion(sx, sy, ex, ey) as trajectory objectives (shared/reference/mops-reference.md §3.4):
// an approach phase that brings the point between the fingertips to the start S at the push height,
// then a push phase along the straight segment S -> E at that height, the hand pointing down, clear
// of the table and of static obstacles (the wall), within the joint limits.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "mops/scene.hpp"
#include "mops/trajectory_problem.hpp"

namespace mops::push {

enum class Approach {
  kLifted,  ///< rise above the blocks, then come down onto S (the default: it does not sweep through blocks)
  kDirect,  ///< straight to S at any height (the reference: the approach can sweep through blocks)
};

struct PushSkillOptions {
  int approach_steps = 16;      ///< steps of the approach phase
  int push_steps = 16;          ///< steps of the push phase
  double dt = 0.0625;           ///< seconds between steps
  double push_height = 0.035;   ///< the fingertips' centre above the table top during the push (m)
  double lift_height = 0.15;    ///< kLifted: the fingertips' centre above the table top mid-approach (m)
  double table_clearance = 0.015;  ///< the fingertips' centre stays this far above the table top (m)
  double obstacle_clearance = 0.01;  ///< the hand's shapes stay this far from static obstacles (m)
  Approach approach = Approach::kLifted;
  double smooth_weight = 0.1;   ///< acceleration cost
  double velocity_weight = 0.1; ///< velocity cost
  double down_weight = 1.0;     ///< cost of the hand's axis leaning away from straight down
  double down_tolerance = 0;     ///< cos of the hand's tilt from straight down, at least, from the descent on (0: off)
  double broadside_weight = 0;    ///< cost of the hand's finger axis not lying across the push (from the descent on)
  double precision = 10;        ///< scale of the position equalities
  bool ik_guess = false;        ///< start the solver from an inverse-kinematics guess (hand down over S, along S -> E)
  double velocity_fraction = 0.8;  ///< joint speeds stay below this share of the robot's limits (0: no limit)
};

/// The problem of one push from S to E (world xy) from `q_start`. `obstacles` are static bodies to
/// keep clear of (the table is handled by the clearance). Throws UsageError when S and E coincide.
TrajectoryProblem CompilePush(const Eigen::Vector2d& start, const Eigen::Vector2d& end,
                              std::shared_ptr<const RobotModel> robot, const Pose& base, const Eigen::VectorXd& q_start,
                              const std::vector<Body>& obstacles, const PushSkillOptions& options);

}  // namespace mops::push
