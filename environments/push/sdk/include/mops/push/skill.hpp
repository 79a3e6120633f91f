// push_motion(sx, sy, ex, ey) as trajectory objectives (shared/reference/mops-reference.md §3.4):
// an approach phase that brings the point between the fingertips to the start S at the push height,
// then a push phase along the straight segment S -> E at that height, the hand pointing down, clear
// of the table and of static obstacles (the wall), within the joint limits.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <optional>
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

// pick [frame, axis] and place_sr [x, y, z, rotated, yaw] (shared/reference/mops-reference.md §3.4)
// as a grasp by attachment: the hand reaches the body from above with its fingers closing along the
// body's x or y axis (the reference's pick axis), carries it welded to the point between the
// fingertips to the placement, and lets go by backing off along its own axis. The grasp and the
// placement poses follow the reference's rules; the motions are trajectory problems as a push's.

/// The widest a body may be along the pick axis (m): the Panda's fingers open 8 cm.
inline constexpr double kMaxGraspWidth = 0.08;

/// World pose of the point between the fingertips (kGripper) grasping `body` from above: at the
/// body's centre, the hand pointing down, its finger axis (y) along the body's axis `axis` (0: x,
/// 1: y) with the sign that keeps the hand's x axis nearest `hand_x`. Throws UsageError (naming the
/// body) when the axis is not near horizontal or the body is wider than kMaxGraspWidth along it.
Pose GraspPose(const Body& body, int axis, const Eigen::Vector3d& hand_x);

/// Where place_sr puts the body.
struct Placement {
  double x = 0, y = 0;         ///< world position of the body's centre
  std::optional<double> z;     ///< none: on the table; below the table top: height above it
  bool rotated = false;        ///< turned 90 degrees about the pick axis
  std::optional<double> yaw;   ///< none: the body keeps its heading
  bool down = false;           ///< the axis that points up points down instead (the reference's zNeg, yNeg, xNeg)
};

/// The body's pose after place_sr with pick axis `axis` (0: x, 1: y), by the reference's rules:
/// rotated = false keeps the body's z axis up, rotated = true puts its y axis up (pick axis x) or
/// its x axis up (pick axis y); a yaw sets the body's y axis (x axis when its y axis is up) to
/// (cos psi, -sin psi, 0) with psi = yaw + pi/2; on the table the body rests on its lowest face.
Pose PlacePose(const Body& body, int axis, const Placement& place);

enum class GraspMotion {
  kReach,    ///< up over the blocks, then straight down onto the grasp
  kCarry,    ///< up (by `lift` more than a push's lift height), over, and down onto the placement
  kRelease,  ///< straight back along the hand's axis
};

/// The problem of one grasp motion from `q_start` to the kGripper pose `goal` (position, hand axis
/// and finger axis at the last step), with a push's costs and limits (`options`: its dt, weights,
/// clearances, speed limit and lift height; 1.5 times approach_steps steps for the reach, twice as
/// many for the carry, half as many for the release: 1.5 s, 2 s and 0.5 s by default).
TrajectoryProblem CompileGraspMotion(GraspMotion kind, const Pose& goal, double lift,
                                     std::shared_ptr<const RobotModel> robot, const Pose& base,
                                     const Eigen::VectorXd& q_start, const std::vector<Body>& obstacles,
                                     const PushSkillOptions& options);

}  // namespace mops::push
