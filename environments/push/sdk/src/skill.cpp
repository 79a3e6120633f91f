#include "mops/push/skill.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mops/error.hpp"
#include "mops/push/scene.hpp"

namespace mops::push {
namespace {

// Damped least squares for the fingertips at `target` (world) with the hand pointing down, from
// `seed`, within the joint limits: the initial guess of a push (a guess, so a rough answer serves).
Eigen::VectorXd DownIk(const RobotModel& robot, const Pose& base, int tcp, const Eigen::Vector3d& target,
                       Eigen::VectorXd q) {
  const Eigen::Vector3d p_goal = base.Inverse() * target;
  const Eigen::Vector3d down = base.R.transpose() * -Eigen::Vector3d::UnitZ();
  const Eigen::VectorXd lo = robot.LowerLimits(), hi = robot.UpperLimits();
  const int n = robot.dofs();
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jp(3, n), Jw(3, n);
  for (int it = 0; it < 40; ++it) {
    Eigen::Vector3d p;
    robot.PointJacobian(q.data(), tcp, Eigen::Vector3d::Zero(), &p, &Jp, &Jw);
    const Eigen::Vector3d z = robot.LinkPose(q.data(), tcp).R.col(2);
    Eigen::VectorXd r(6);
    r << p - p_goal, 0.3 * (z - down);
    if (r.norm() < 1e-5) break;
    Eigen::MatrixXd J(6, n);
    for (int i = 0; i < n; ++i) J.col(i) << Jp.col(i), 0.3 * Eigen::Vector3d(Jw.col(i)).cross(z);
    const Eigen::MatrixXd H = J.transpose() * J + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    q -= H.ldlt().solve(J.transpose() * r);
    q = q.cwiseMax(lo).cwiseMin(hi);
  }
  return q;
}

// Damped least squares for the fingertips at `goal` (world) with the hand's z and y axes along the
// goal's (y up to its sign), from `seed`, within the joint limits: a grasp motion's initial guess.
Eigen::VectorXd PoseIk(const RobotModel& robot, const Pose& base, int tcp, const Pose& goal, Eigen::VectorXd q) {
  const Pose local = base.Inverse() * goal;
  const Eigen::VectorXd lo = robot.LowerLimits(), hi = robot.UpperLimits();
  const int n = robot.dofs();
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jp(3, n), Jw(3, n);
  const double w = 0.3;
  for (int it = 0; it < 60; ++it) {
    Eigen::Vector3d p;
    robot.PointJacobian(q.data(), tcp, Eigen::Vector3d::Zero(), &p, &Jp, &Jw);
    const Eigen::Matrix3d R = robot.LinkPose(q.data(), tcp).R;
    const Eigen::Vector3d z = R.col(2), y = R.col(1);
    const Eigen::Vector3d y_goal = y.dot(local.R.col(1)) >= 0 ? Eigen::Vector3d(local.R.col(1)) : Eigen::Vector3d(-local.R.col(1));
    Eigen::VectorXd r(9);
    r << p - local.p, w * (z - local.R.col(2)), w * (y - y_goal);
    if (r.norm() < 1e-6) break;
    Eigen::MatrixXd J(9, n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d wi = Jw.col(i);
      J.col(i) << Jp.col(i), w * wi.cross(z), w * wi.cross(y);
    }
    const Eigen::MatrixXd H = J.transpose() * J + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    q -= H.ldlt().solve(J.transpose() * r);
    q = q.cwiseMax(lo).cwiseMin(hi);
  }
  return q;
}

// What every motion of the domain costs and keeps within: smooth (acceleration and velocity
// costs), the joint limits, joint speeds within `velocity_fraction` of the robot's (so that the
// servoed arm can follow the plan).
void AddSmoothAndLimits(TrajectoryProblem& p, const RobotModel& robot, const PushSkillOptions& o) {
  const int last = p.steps() - 1;
  p.AddCost("smooth", features::Acceleration(p.dofs()), 0, last, o.smooth_weight);
  p.AddCost("velocity", features::Velocity(p.dofs()), 0, last, o.velocity_weight);
  p.AddIneq("limits", features::JointLimits(robot.LowerLimits(), robot.UpperLimits()), 0, last);
  if (o.velocity_fraction > 0) {
    Eigen::VectorXd vmax(p.dofs());
    for (int k = 0; k < p.dofs(); ++k) vmax[k] = o.velocity_fraction * robot.DofJoint(k).max_velocity;
    p.AddIneq("max_velocity", features::Velocity(p.dofs()), 0, last, 1.0, vmax);
    p.AddIneq("min_velocity", features::Velocity(p.dofs()), 0, last, -1.0, -vmax);
  }
}

// The fingertips above the table by table_clearance (`height`: their height above the table top),
// and every collision shape of the hand and fingers clear of the static obstacles (the wall).
void AddClearances(TrajectoryProblem& p, std::shared_ptr<const RobotModel> robot, const Pose& base,
                   const std::shared_ptr<Feature>& height, const std::vector<Body>& obstacles, const PushSkillOptions& o) {
  const int last = p.steps() - 1;
  const int hand = robot->LinkIndex("panda_hand");
  p.AddIneq("table_clearance", height, 0, last, -1.0, Eigen::VectorXd::Constant(1, o.table_clearance));
  for (const Body& obstacle : obstacles) {
    for (int link = 0; link < static_cast<int>(robot->links().size()); ++link) {
      const std::string& name = robot->links()[link].name;
      if (link != hand && name.find("finger") == std::string::npos) continue;
      for (std::size_t s = 0; s < robot->links()[link].collisions.size(); ++s) {
        if (robot->links()[link].collisions[s].type == CollisionShape::Type::kBox) continue;
        p.AddIneq(obstacle.name + "_clearance", features::ShapeBodyDistance(robot, base, link, static_cast<int>(s), obstacle),
                  0, last, -1.0, Eigen::VectorXd::Constant(1, o.obstacle_clearance));
      }
    }
  }
}

}  // namespace

TrajectoryProblem CompilePush(const Eigen::Vector2d& start, const Eigen::Vector2d& end,
                              std::shared_ptr<const RobotModel> robot, const Pose& base, const Eigen::VectorXd& q_start,
                              const std::vector<Body>& obstacles, const PushSkillOptions& o) {
  const Eigen::Vector2d d = end - start;
  if (!(d.norm() > 1e-6)) throw UsageError("the start and the end of a push are the same point: a push needs a direction");
  const int spp = o.approach_steps;  // the approach is steps [0, spp), the push [spp, steps)
  const int steps = o.approach_steps + o.push_steps;
  TrajectoryProblem p(robot, base, q_start, steps, o.dt);
  const int tcp = robot->LinkIndex(kGripper);
  const auto tip = features::Position(robot, base, tcp, Eigen::Vector3d::Zero());
  const auto height = features::PointPlaneDistance(robot, base, tcp, Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d(0, 0, kTableTop), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d S(start.x(), start.y(), kTableTop + o.push_height);
  const Eigen::Vector3d E(end.x(), end.y(), kTableTop + o.push_height);
  const Eigen::Vector3d delta = (E - S).normalized();
  AddSmoothAndLimits(p, *robot, o);
  p.AddCost("down", features::AxisAlignment(robot, base, tcp, Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()), 0,
            steps - 1, o.down_weight, Eigen::VectorXd::Ones(1));
  // The hand faces the push: its finger axis (y, along which the palm is widest) across the push,
  // so the palm does not reach over the block it pushes (a cost: near the edge of the workspace it
  // yields, as the hand's pointing down does).
  const int descend = o.approach == Approach::kLifted ? static_cast<int>(std::lround(0.75 * spp)) : spp - 1;
  // From the descent on the hand points down within `down_tolerance` (a cosine), so that the palm
  // stays above the blocks the fingers push; before it, the cost alone keeps it near.
  if (o.down_tolerance > 0) {
    p.AddIneq("pointing_down", features::AxisAlignment(robot, base, tcp, Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()),
              descend, steps - 1, -1.0, Eigen::VectorXd::Constant(1, o.down_tolerance));
  }
  if (o.broadside_weight > 0) {
    p.AddCost("broadside", features::AxisAlignment(robot, base, tcp, Eigen::Vector3d::UnitY(), delta), descend,
              steps - 1, o.broadside_weight);
  }
  AddClearances(p, robot, base, height, obstacles, o);
  if (o.approach == Approach::kLifted) {
    // Up over the blocks until the last quarter of the approach, then straight down onto S.
    const int descend_first = static_cast<int>(std::lround(0.75 * spp));
    const int lift_first = static_cast<int>(std::lround(0.3 * spp)), lift_last = descend_first - 1;
    if (lift_last >= lift_first) {
      p.AddIneq("lifted", height, lift_first, lift_last, -1.0, Eigen::VectorXd::Constant(1, o.lift_height));
    }
    Eigen::MatrixXd xy = Eigen::MatrixXd::Zero(2, 3);
    xy(0, 0) = xy(1, 1) = 1;
    if (descend_first < spp - 1) p.Add(Objective{"descend", tip, ObjectiveType::kEq, descend_first, spp - 2, o.precision, S, xy});
  }
  p.AddEq("push_start", tip, spp - 1, spp - 1, o.precision, S);
  p.Add(Objective{"on_line", tip, ObjectiveType::kEq, spp, steps - 1, o.precision, S,
                  Eigen::Matrix3d::Identity() - delta * delta.transpose()});
  p.AddEq("push_end", tip, steps - 1, steps - 1, o.precision, E);
  if (o.ik_guess) {  // start the solver from the hand over S, down onto S, along the line to E
    Trajectory guess;
    guess.steps = steps;
    guess.dofs = p.dofs();
    guess.dt = p.dt();
    const Eigen::Vector3d up = S + Eigen::Vector3d(0, 0, o.lift_height - o.push_height);
    const int descend_first = o.approach == Approach::kLifted ? static_cast<int>(std::lround(0.75 * spp)) : spp - 1;
    const Eigen::VectorXd q_up = DownIk(*robot, base, tcp, up, q_start);
    Eigen::VectorXd q = q_up;
    for (int t = 0; t < steps; ++t) {
      Eigen::Vector3d at = up;
      if (t >= spp) {
        at = S + (E - S) * (static_cast<double>(t - spp + 1) / o.push_steps);
      } else if (t >= descend_first) {
        at = up + (S - up) * (static_cast<double>(t - descend_first + 1) / (spp - descend_first));
      }
      q = t < descend_first ? q_up : DownIk(*robot, base, tcp, at, q);
      guess.q.insert(guess.q.end(), q.data(), q.data() + q.size());
    }
    p.set_initial_guess(std::move(guess));
  }
  return p;
}

namespace {

const char* AxisName(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

}  // namespace

Pose GraspPose(const Body& body, int axis, const Eigen::Vector3d& hand_x) {
  if (axis != 0 && axis != 1) throw UsageError("the pick axis must be x or y");
  const Eigen::Vector3d along = body.pose.R.col(axis);
  Eigen::Vector3d finger(along.x(), along.y(), 0);
  if (finger.norm() < 0.7) {
    throw UsageError("cannot grasp '" + body.name + "' from above along its " + AxisName(axis) +
                     " axis: the axis points " + (finger.norm() < 0.1 ? "up" : "steeply up") + " (the body lies tipped)");
  }
  const double width = body.shape == Body::Shape::kBox ? body.size[axis] : 2 * body.radius;
  if (width > kMaxGraspWidth + 1e-9) {
    std::ostringstream m;
    m << "cannot grasp '" << body.name << "' along its " << AxisName(axis) << " axis: it is " << width
      << " m wide there, more than the gripper opens (" << kMaxGraspWidth << " m)";
    throw UsageError(m.str());
  }
  finger.normalize();
  Pose tcp;
  tcp.p = body.pose.p;
  tcp.p.z() = std::max(tcp.p.z(), kTableTop + 0.015);
  const Eigen::Vector3d z = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d y = finger;
  if (y.cross(z).dot(hand_x) < 0) y = -y;  // the hand turns the shorter way
  tcp.R.col(0) = y.cross(z);
  tcp.R.col(1) = y;
  tcp.R.col(2) = z;
  return tcp;
}

Pose PlacePose(const Body& body, int axis, const Placement& place) {
  if (axis != 0 && axis != 1) throw UsageError("the pick axis must be x or y");
  // The body's axis that points up afterwards, and the horizontal one the yaw sets.
  const int up = place.rotated ? (axis == 0 ? 1 : 0) : 2;
  const int heading = up == 1 ? 0 : 1;
  Eigen::Vector3d h;
  if (place.yaw) {
    const double psi = *place.yaw + M_PI / 2;
    h = Eigen::Vector3d(std::cos(psi), -std::sin(psi), 0);
  } else {  // keep the heading: the axis's direction now, made horizontal
    const Eigen::Vector3d now = body.pose.R.col(heading);
    h = Eigen::Vector3d(now.x(), now.y(), 0);
    if (h.norm() < 1e-6) {  // it points up now: the one it replaces keeps the heading
      const Eigen::Vector3d other = body.pose.R.col(up);
      h = Eigen::Vector3d(other.x(), other.y(), 0);
    }
    if (h.norm() < 1e-6) h = Eigen::Vector3d::UnitX();
    h.normalize();
  }
  Pose pose;
  pose.R.col(up) = Eigen::Vector3d(0, 0, place.down ? -1.0 : 1.0);
  pose.R.col(heading) = h;
  const int third = 3 - up - heading;
  // Right-handed: col(k) = col(k + 1) x col(k + 2), indices mod 3.
  pose.R.col(third) = pose.R.col((third + 1) % 3).cross(pose.R.col((third + 2) % 3));
  const double half_height = body.shape == Body::Shape::kBox ? body.size[up] / 2 : body.radius;
  double z = kTableTop + half_height + 0.001;  // on the table, 1 mm above it
  if (place.z) z = *place.z < kTableTop ? *place.z + kTableTop : *place.z;
  pose.p = Eigen::Vector3d(place.x, place.y, z);
  return pose;
}

TrajectoryProblem CompileGraspMotion(GraspMotion kind, const Pose& goal, double lift,
                                     std::shared_ptr<const RobotModel> robot, const Pose& base,
                                     const Eigen::VectorXd& q_start, const std::vector<Body>& obstacles,
                                     const PushSkillOptions& o) {
  const int steps = kind == GraspMotion::kReach   ? (3 * o.approach_steps + 1) / 2
                    : kind == GraspMotion::kCarry ? 2 * o.approach_steps
                                                  : std::max(4, o.approach_steps / 2);
  TrajectoryProblem p(robot, base, q_start, steps, o.dt);
  const int tcp = robot->LinkIndex(kGripper);
  const auto tip = features::Position(robot, base, tcp, Eigen::Vector3d::Zero());
  const auto height = features::PointPlaneDistance(robot, base, tcp, Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d(0, 0, kTableTop), Eigen::Vector3d::UnitZ());
  AddSmoothAndLimits(p, *robot, o);
  AddClearances(p, robot, base, height, obstacles, o);
  if (kind != GraspMotion::kRelease) {
    // Up over the blocks, then down onto the goal from straight above it, the hand turned as there.
    const int descend_first = static_cast<int>(std::lround(0.75 * steps));
    const int lift_first = static_cast<int>(std::lround(0.3 * steps)), lift_last = descend_first - 1;
    if (lift_last >= lift_first) {
      p.AddIneq("lifted", height, lift_first, lift_last, -1.0, Eigen::VectorXd::Constant(1, o.lift_height + lift));
    }
    Eigen::MatrixXd xy = Eigen::MatrixXd::Zero(2, 3);
    xy(0, 0) = xy(1, 1) = 1;
    if (descend_first < steps - 1) {
      p.Add(Objective{"descend", tip, ObjectiveType::kEq, descend_first, steps - 2, o.precision, goal.p, xy});
    }
  }
  // The hand turns towards the goal's orientation (a cost), and has it at the end: its axis (z)
  // across the goal's x and y and its finger axis across the goal's x — three independent equations
  // (the two signs of the finger axis are the same grasp of a symmetric gripper).
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ(), ey = Eigen::Vector3d::UnitY();
  p.AddCost("turn", features::AxisAlignment(robot, base, tcp, ez, goal.R.col(2)), 0, steps - 1, o.down_weight,
            Eigen::VectorXd::Ones(1));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  p.AddEq("goal", tip, steps - 1, steps - 1, o.precision, goal.p);
  p.AddEq("goal_zx", features::AxisAlignment(robot, base, tcp, ez, goal.R.col(0)), steps - 1, steps - 1, o.precision, zero);
  p.AddEq("goal_zy", features::AxisAlignment(robot, base, tcp, ez, goal.R.col(1)), steps - 1, steps - 1, o.precision, zero);
  p.AddEq("goal_yx", features::AxisAlignment(robot, base, tcp, ey, goal.R.col(0)), steps - 1, steps - 1, o.precision, zero);
  // The solver starts from inverse kinematics along the intended path: from the start to the
  // goal's pose raised by the lift, there, then straight down onto the goal (the release: straight
  // from the start to the goal). With the start repeated as the guess aula often stalls short of a
  // full orientation.
  Trajectory guess;
  guess.steps = steps;
  guess.dofs = p.dofs();
  guess.dt = p.dt();
  const Pose start = robot->LinkPose(q_start.data(), tcp);
  const int descend_first = kind == GraspMotion::kRelease ? 0 : static_cast<int>(std::lround(0.75 * steps));
  Pose up = goal;
  up.p.z() = std::max(goal.p.z(), kTableTop + o.lift_height + lift);
  const Eigen::VectorXd q_up = PoseIk(*robot, base, tcp, up, q_start);
  const int rise = std::max(1, static_cast<int>(std::lround(0.3 * steps)));
  Eigen::VectorXd q = q_up;
  for (int t = 0; t < steps; ++t) {
    if (t >= descend_first) {
      Pose at = goal;
      const double f = static_cast<double>(t - descend_first + 1) / (steps - descend_first);
      const Eigen::Vector3d from = kind == GraspMotion::kRelease ? Eigen::Vector3d(base * start.p) : up.p;
      at.p = from + f * (goal.p - from);
      q = PoseIk(*robot, base, tcp, at, t == descend_first ? (kind == GraspMotion::kRelease ? q_start : q_up) : q);
    } else if (t < rise) {
      q = q_start + (q_up - q_start) * (static_cast<double>(t + 1) / rise);
    } else {
      q = q_up;
    }
    guess.q.insert(guess.q.end(), q.data(), q.data() + q.size());
  }
  p.set_initial_guess(std::move(guess));
  return p;
}

}  // namespace mops::push
