#include "mops/benchmark_problems.hpp"

#include <cmath>
#include <cstdlib>

#include "mops/error.hpp"
#include "mops/suggest.hpp"

namespace mops {
const std::vector<std::string>& BenchmarkProblemNames() {
  static const std::vector<std::string> names = {"keyframes", "push", "surface_line"};
  return names;
}

namespace {

Body Table() {
  Body table;
  table.name = "table";
  table.shape = Body::Shape::kBox;
  table.size = {2.5, 2.5, 0.1};
  table.pose.p = {0, 0, 0.6};
  return table;
}

TrajectoryProblem Keyframes(int steps) {
  auto robot = LoadPanda();
  TrajectoryProblem p(robot, PandaBase(), PandaHome(), steps, 0.1);
  const int tcp = robot->LinkIndex("panda_tcp");
  const int mid = steps / 2 - 1, last = steps - 1;
  const auto position = features::Position(robot, PandaBase(), tcp, Eigen::Vector3d::Zero());
  // "Tool pointing down" as the x and y components of the tool's z axis: two rows with full-rank
  // Jacobians. (The dot product with -z held at 1 sits at its maximum, so its gradient vanishes at
  // the solution: IPOPT's restoration then fails and the augmented Lagrangian converges slowly.)
  const auto tool_z = features::Axis(robot, PandaBase(), tcp, Eigen::Vector3d::UnitZ());
  const Eigen::MatrixXd xy = Eigen::MatrixXd::Identity(3, 3).topRows(2);
  const Eigen::Vector3d down_axis(0, 0, -1);
  p.AddCost("smooth", features::Acceleration(7), 0, last, 0.1);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, last);
  // The tool stays 5 cm above the table top (z = 0.65): 0.70 - z <= 0.
  p.AddIneq("above_table",
            features::PointPlaneDistance(robot, PandaBase(), tcp, Eigen::Vector3d::Zero(), {0, 0, 0.70}, {0, 0, 1}), 0,
            last, -1.0);
  p.AddEq("key1_position", position, mid, mid, 1, Eigen::Vector3d(0.25, 0.35, 0.85));
  p.Add(Objective{"key1_down", tool_z, ObjectiveType::kEq, mid, mid, 1, down_axis, xy});
  p.AddEq("key1_stop", features::Velocity(7), mid, mid, 0.1);
  p.AddEq("key2_position", position, last, last, 1, Eigen::Vector3d(-0.2, 0.45, 0.90));
  p.Add(Objective{"key2_down", tool_z, ObjectiveType::kEq, last, last, 1, down_axis, xy});
  p.AddEq("key2_stop", features::Velocity(7), last, last, 0.1);
  return p;
}

TrajectoryProblem Push(int steps) {
  auto robot = LoadPanda();
  const int per_phase = steps / 2;
  TrajectoryProblem p(robot, PandaBase(), PandaHome(), 2 * per_phase, 0.1);
  const int tcp = robot->LinkIndex("panda_tcp"), hand = robot->LinkIndex("panda_hand");
  const int reach = per_phase - 1, last = 2 * per_phase - 1;
  const Eigen::Vector3d start(-0.1, 0.25, 0.70), end(0.15, 0.40, 0.70);
  const Eigen::Vector3d delta = (end - start).normalized();
  const auto position = features::Position(robot, PandaBase(), tcp, Eigen::Vector3d::Zero());
  p.AddCost("velocity", features::Velocity(7), 0, last, 0.1);
  p.AddCost("smooth", features::Acceleration(7), 0, last, 0.1);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, last);
  p.AddIneq("palm_table", features::ShapeBodyDistance(robot, PandaBase(), hand, 0, Table()), 0, last, -1.0,
            Eigen::VectorXd::Constant(1, 0.01));
  p.AddEq("start", position, reach, reach, 10, start);
  p.Add(Objective{"line", position, ObjectiveType::kEq, reach, last, 1, start,
                  Eigen::Matrix3d::Identity() - delta * delta.transpose()});
  p.AddEq("end", position, last, last, 10, end);
  return p;
}

TrajectoryProblem SurfaceLine(int steps) {
  auto robot = LoadPanda();
  TrajectoryProblem p(robot, PandaBase(), PandaHome(), steps, 0.1);
  const int tcp = robot->LinkIndex("panda_tcp");
  const int touch = steps / 4 - 1, last = steps - 1;
  // A plane tilted 40° about x through (0, 0.4, 0.9575) (e.g. the drawing domain's whiteboard).
  const Pose plane = PoseFromXyzRpy({0, 0.4, 0.957476}, {40 * M_PI / 180, 0, 0});
  const Eigen::Vector3d normal = plane.R.col(2);
  const Eigen::Vector3d surface = plane.p + 0.0025 * normal;
  const Eigen::Vector3d a = plane * Eigen::Vector3d(-0.1, -0.05, 0.0025), b = plane * Eigen::Vector3d(0.1, 0.05, 0.0025);
  const Eigen::Vector3d delta = (b - a).normalized();
  const Eigen::Vector3d point(0, 0, 0.10);  // a tool point 10 cm along the tool axis
  const auto tip = features::Position(robot, PandaBase(), tcp, point);
  p.AddCost("smooth", features::Acceleration(7), 0, last, 0.1);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, last);
  p.AddEq("touch", tip, touch, touch, 1, a);
  p.AddEq("on_plane", features::PointPlaneDistance(robot, PandaBase(), tcp, point, surface, normal), touch, last);
  p.Add(Objective{"line", tip, ObjectiveType::kEq, touch, last, 1, a, Eigen::Matrix3d::Identity() - delta * delta.transpose()});
  p.AddEq("end", tip, last, last, 1, b);
  return p;
}

}  // namespace

TrajectoryProblem MakeBenchmarkProblem(const std::string& name, int steps) {
  if (name == "keyframes") return Keyframes(steps > 0 ? steps : 40);
  if (name == "push") return Push(steps > 0 ? steps : 64);
  if (name == "surface_line") return SurfaceLine(steps > 0 ? steps : 32);
  throw UsageError("unknown benchmark problem '" + name + "'; problems: " + JoinNames(BenchmarkProblemNames()) + "." +
                   DidYouMean(name, BenchmarkProblemNames()));
}

}  // namespace mops
