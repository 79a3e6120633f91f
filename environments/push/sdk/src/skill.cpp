#include "mops/push/skill.hpp"

#include <Eigen/Dense>

#include <cmath>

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
  const int hand = robot->LinkIndex("panda_hand");
  const auto tip = features::Position(robot, base, tcp, Eigen::Vector3d::Zero());
  const auto height = features::PointPlaneDistance(robot, base, tcp, Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d(0, 0, kTableTop), Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d S(start.x(), start.y(), kTableTop + o.push_height);
  const Eigen::Vector3d E(end.x(), end.y(), kTableTop + o.push_height);
  const Eigen::Vector3d delta = (E - S).normalized();
  p.AddCost("smooth", features::Acceleration(p.dofs()), 0, steps - 1, o.smooth_weight);
  p.AddCost("velocity", features::Velocity(p.dofs()), 0, steps - 1, o.velocity_weight);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, steps - 1);
  // Joint speeds within the robot's limits, so that the servoed arm can follow the plan.
  Eigen::VectorXd vmax(p.dofs());
  for (int k = 0; k < p.dofs(); ++k) vmax[k] = o.velocity_fraction * robot->DofJoint(k).max_velocity;
  if (o.velocity_fraction > 0) {
    p.AddIneq("max_velocity", features::Velocity(p.dofs()), 0, steps - 1, 1.0, vmax);
    p.AddIneq("min_velocity", features::Velocity(p.dofs()), 0, steps - 1, -1.0, -vmax);
  }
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
  p.AddIneq("table_clearance", height, 0, steps - 1, -1.0, Eigen::VectorXd::Constant(1, o.table_clearance));
  // Static obstacles (the wall): every collision shape of the hand and fingers keeps clear.
  for (const Body& obstacle : obstacles) {
    for (int link = 0; link < static_cast<int>(robot->links().size()); ++link) {
      const std::string& name = robot->links()[link].name;
      const bool hand_part = link == hand || name.find("finger") != std::string::npos;
      if (!hand_part) continue;
      for (std::size_t s = 0; s < robot->links()[link].collisions.size(); ++s) {
        if (robot->links()[link].collisions[s].type == CollisionShape::Type::kBox) continue;
        p.AddIneq(obstacle.name + "_clearance", features::ShapeBodyDistance(robot, base, link, static_cast<int>(s), obstacle), 0,
                  steps - 1, -1.0, Eigen::VectorXd::Constant(1, o.obstacle_clearance));
      }
    }
  }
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

}  // namespace mops::push
