#include "mops/benchmark_problems.hpp"

#include <boost/dll/runtime_symbol_info.hpp>

#include <cmath>
#include <cstdlib>

#include "mops/error.hpp"
#include "mops/suggest.hpp"

namespace mops {
namespace fs = std::filesystem;

fs::path AssetPath(const std::string& relative) {
  if (const char* env = std::getenv("MOPS_ASSETS_DIR"); env != nullptr && *env) return fs::path(env) / relative;
  std::error_code ec;
  const fs::path library = boost::dll::this_line_location(ec);
  const fs::path installed = library.parent_path().parent_path() / "share" / "mops" / "assets" / relative;
  if (fs::exists(installed)) return installed;
  return fs::path(MOPS_SOURCE_ASSETS_DIR) / relative;
}

std::shared_ptr<const RobotModel> LoadPanda() {
  auto model = std::make_shared<RobotModel>(RobotModel::FromUrdfFile(AssetPath("robots/panda/panda.urdf")));
  model->Freeze("panda_finger_joint1", 0.01);
  return model;
}

Pose PandaBase() { return PoseFromXyzRpy({0, -0.2, 0.65}, {0, 0, M_PI / 2}); }

Eigen::VectorXd PandaHome() {
  Eigen::VectorXd q(7);
  q << 0, -0.5, 0, -2, 0, 2, -0.5;
  return q;
}

const std::vector<std::string>& BenchmarkProblemNames() {
  static const std::vector<std::string> names = {"keyframes", "push", "stroke"};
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

TrajectoryProblem Stroke(int steps) {
  auto robot = LoadPanda();
  TrajectoryProblem p(robot, PandaBase(), PandaHome(), steps, 0.1);
  const int tcp = robot->LinkIndex("panda_tcp");
  const int touch = steps / 4 - 1, last = steps - 1;
  // The board of the drawing domain: centre (0, 0.4, 0.9575), tilted 40° about x.
  const Pose board = PoseFromXyzRpy({0, 0.4, 0.957476}, {40 * M_PI / 180, 0, 0});
  const Eigen::Vector3d normal = board.R.col(2);
  const Eigen::Vector3d surface = board.p + 0.0025 * normal;
  const Eigen::Vector3d a = board * Eigen::Vector3d(-0.1, -0.05, 0.0025), b = board * Eigen::Vector3d(0.1, 0.05, 0.0025);
  const Eigen::Vector3d delta = (b - a).normalized();
  const Eigen::Vector3d pen(0, 0, 0.10);  // the pen tip, 10 cm along the tool axis
  const auto tip = features::Position(robot, PandaBase(), tcp, pen);
  p.AddCost("smooth", features::Acceleration(7), 0, last, 0.1);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, last);
  p.AddEq("touch_down", tip, touch, touch, 1, a);
  p.AddEq("on_board", features::PointPlaneDistance(robot, PandaBase(), tcp, pen, surface, normal), touch, last);
  p.Add(Objective{"line", tip, ObjectiveType::kEq, touch, last, 1, a, Eigen::Matrix3d::Identity() - delta * delta.transpose()});
  p.AddEq("end", tip, last, last, 1, b);
  return p;
}

}  // namespace

TrajectoryProblem MakeBenchmarkProblem(const std::string& name, int steps) {
  if (name == "keyframes") return Keyframes(steps > 0 ? steps : 40);
  if (name == "push") return Push(steps > 0 ? steps : 64);
  if (name == "stroke") return Stroke(steps > 0 ? steps : 32);
  throw UsageError("unknown benchmark problem '" + name + "'; problems: " + JoinNames(BenchmarkProblemNames()) + "." +
                   DidYouMean(name, BenchmarkProblemNames()));
}

}  // namespace mops
