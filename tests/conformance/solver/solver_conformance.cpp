// Conformance suite of the solver plugins: problems with known answers that every solver must pass.
#include <cmath>
#include <limits>

#include "../plugin_conformance.hpp"
#include "mops/panda.hpp"
#include "mops/trajectory_problem.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

MOPS_GENERIC_CONFORMANCE(SolverGeneric, TrajectorySolver);

// The Panda where both domains put it (mops/panda.hpp), loaded once.
std::shared_ptr<const RobotModel> Panda() {
  static const std::shared_ptr<const RobotModel> robot = LoadPanda();
  return robot;
}

Pose Base() { return PandaBase(); }
Eigen::VectorXd Home() { return PandaHome(); }

// A point-to-point motion of the tool to `target`, smooth, within the joint limits.
TrajectoryProblem Reach(const Eigen::Vector3d& target, int steps = 20) {
  auto robot = Panda();
  TrajectoryProblem p(robot, Base(), Home(), steps, 0.1);
  const int tcp = robot->LinkIndex("panda_tcp");
  p.AddCost("smooth", features::Acceleration(7), 0, steps - 1, 0.1);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, steps - 1);
  p.AddEq("reach", features::Position(robot, Base(), tcp, Eigen::Vector3d::Zero()), steps - 1, steps - 1, 1, target);
  p.AddEq("stop", features::Velocity(7), steps - 1, steps - 1, 0.1);
  return p;
}

class SolverConformance : public ::testing::TestWithParam<std::string> {
 protected:
  PluginPtr<TrajectorySolver> Make() const {
    return BuiltinRegistry().Create<TrajectorySolver>(GetParam(), nullptr, OptionsContext{});
  }
  static Eigen::Vector3d Tool(const TrajectoryProblem& p, const Trajectory& x, int t) {
    return p.base() * p.robot().LinkPose(x.row(t), p.robot().LinkIndex("panda_tcp")).p;
  }
};

TEST_P(SolverConformance, ReachesAReachablePoint) {
  const Eigen::Vector3d target(0.1, 0.35, 1.0);
  const TrajectoryProblem p = Reach(target);
  const SolveResult r = Make()->Solve(p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  EXPECT_LT((Tool(p, r.trajectory, 19) - target).norm(), 1e-3);
  EXPECT_LE(r.max_eq_violation, 1e-3);
  EXPECT_LE(r.max_ineq_violation, 1e-3);
}

TEST_P(SolverConformance, HoldsALine) {
  auto robot = Panda();
  const int tcp = robot->LinkIndex("panda_tcp");
  const Eigen::Vector3d start(0.0, 0.3, 0.95), end(0.15, 0.4, 0.95);
  const Eigen::Vector3d delta = (end - start).normalized();
  const Eigen::Matrix3d off_line = Eigen::Matrix3d::Identity() - delta * delta.transpose();
  TrajectoryProblem p(robot, Base(), Home(), 30, 0.1);
  p.AddCost("smooth", features::Acceleration(7), 0, 29, 0.1);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, 29);
  p.AddEq("start", features::Position(robot, Base(), tcp, Eigen::Vector3d::Zero()), 9, 9, 1, start);
  p.Add(Objective{"line", features::Position(robot, Base(), tcp, Eigen::Vector3d::Zero()), ObjectiveType::kEq, 10, 29, 1,
                  start, off_line});
  p.AddEq("end", features::Position(robot, Base(), tcp, Eigen::Vector3d::Zero()), 29, 29, 1, end);
  const SolveResult r = Make()->Solve(p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  for (int t = 10; t < 30; ++t) {
    const Eigen::Vector3d x = Tool(p, r.trajectory, t);
    EXPECT_LT((off_line * (x - start)).norm(), 1e-3) << "step " << t;
  }
  EXPECT_LT((Tool(p, r.trajectory, 29) - end).norm(), 1e-3);
}

TEST_P(SolverConformance, AvoidsASphere) {
  auto robot = Panda();
  Body ball;
  ball.name = "ball";
  ball.shape = Body::Shape::kSphere;
  ball.radius = 0.06;
  TrajectoryProblem p = Reach({0.25, 0.35, 0.95}, 30);
  // The tool's straight way to the target passes here.
  const Eigen::Vector3d from = Base() * robot->LinkPose(Home().data(), robot->LinkIndex("panda_tcp")).p;
  ball.pose.p = 0.5 * (from + Eigen::Vector3d(0.25, 0.35, 0.95));
  const int hand = robot->LinkIndex("panda_hand");
  // distance >= 0.02: -(d - 0.02) <= 0
  p.AddIneq("clear", features::ShapeBodyDistance(robot, Base(), hand, 0, ball), 0, 29, -1.0, Eigen::VectorXd::Constant(1, 0.02));
  p.AddIneq("clear_tip", features::PointBodyDistance(robot, Base(), robot->LinkIndex("panda_tcp"), Eigen::Vector3d::Zero(), ball), 0,
            29, -1.0, Eigen::VectorXd::Constant(1, 0.02));
  const SolveResult r = Make()->Solve(p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  for (int t = 0; t < 30; ++t) {
    const Eigen::Vector3d x = Tool(p, r.trajectory, t);
    EXPECT_GT((x - ball.pose.p).norm() - ball.radius, 0.0199) << "step " << t;
  }
}

TEST_P(SolverConformance, RespectsJointLimits) {
  auto robot = Panda();
  TrajectoryProblem p(robot, Base(), Home(), 10, 0.1);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, 9);
  Eigen::VectorXd beyond = Home();
  beyond[0] = 3.5;  // joint 1 ends at 2.8973
  p.AddCost("pull", features::JointPosition(7), 9, 9, 1.0, beyond);
  const SolveResult r = Make()->Solve(p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  for (int t = 0; t < 10; ++t) EXPECT_LE(r.trajectory.row(t)[0], 2.8973 + 1e-3);
  EXPECT_GT(r.trajectory.row(9)[0], 2.85);
}

TEST_P(SolverConformance, UnreachableTargetIsInfeasible) {
  const TrajectoryProblem p = Reach({0.0, 3.0, 1.0});
  const auto start = std::chrono::steady_clock::now();
  const SolveResult r = Make()->Solve(p);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible) << ToString(r.status) << ": " << r.message;
  EXPECT_GT(r.max_eq_violation, 1.0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

class NanFeature final : public Feature {
 public:
  std::string name() const override { return "nan"; }
  int dimension() const override { return 1; }
  void Evaluate(const double* const*, double, double* value, double* const* jacobian) const override {
    value[0] = std::numeric_limits<double>::quiet_NaN();
    if (jacobian && jacobian[0]) std::fill(jacobian[0], jacobian[0] + 7, 0.0);
  }
};

TEST_P(SolverConformance, NanFeatureIsANumericalFailure) {
  TrajectoryProblem p = Reach({0.1, 0.35, 1.0});
  p.AddEq("nan", std::make_shared<NanFeature>(), 5, 5);
  const SolveResult r = Make()->Solve(p);
  EXPECT_EQ(r.status, SolveStatus::kNumericalFailure) << ToString(r.status) << ": " << r.message;
}

TEST_P(SolverConformance, RepeatedSolvesAgree) {
  const TrajectoryProblem p = Reach({0.1, 0.35, 1.0});
  auto solver = Make();
  const SolveResult a = solver->Solve(p), b = solver->Solve(p);
  EXPECT_EQ(a.trajectory.q, b.trajectory.q);
}

INSTANTIATE_TEST_SUITE_P(Builtin, SolverConformance,
                         ::testing::ValuesIn(BuiltinRegistry().Names(PluginKind::kSolver)),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace mops

namespace mops {
namespace {

// Every solver agrees with aula (the reference plugin) on the shared problems.
TEST(SolverAgreement, AllSolversReachTheSameCostAndEndPoint) {
  const std::vector<std::string> names = testing::BuiltinRegistry().Names(PluginKind::kSolver);
  const TrajectoryProblem p = Reach({0.1, 0.35, 1.0});
  PluginPtr<TrajectorySolver> reference = testing::BuiltinRegistry().Create<TrajectorySolver>("aula", nullptr, OptionsContext{});
  const SolveResult expected = reference->Solve(p);
  ASSERT_EQ(expected.status, SolveStatus::kConverged);
  const int tcp = p.robot().LinkIndex("panda_tcp");
  for (const std::string& name : names) {
    const SolveResult r = testing::BuiltinRegistry().Create<TrajectorySolver>(name, nullptr, OptionsContext{})->Solve(p);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << name << ": " << r.message;
    EXPECT_NEAR(r.cost, expected.cost, 0.05 * expected.cost) << name;
    for (int t = 0; t < p.steps(); ++t) {
      const Eigen::Vector3d a = p.robot().LinkPose(r.trajectory.row(t), tcp).p;
      const Eigen::Vector3d b = p.robot().LinkPose(expected.trajectory.row(t), tcp).p;
      EXPECT_LT((a - b).norm(), 0.01) << name << " step " << t;
    }
  }
}

}  // namespace
}  // namespace mops

namespace mops {
namespace {

class SolverIk : public ::testing::TestWithParam<std::string> {};

TEST_P(SolverIk, SolvesAnIkProblem) {
  auto robot = Panda();
  TrajectoryProblem p = TrajectoryProblem::Ik(robot, Base(), Home());
  const int tcp = robot->LinkIndex("panda_tcp");
  const Eigen::Vector3d target(0.2, 0.4, 0.9);
  p.AddEq("reach", features::Position(robot, Base(), tcp, Eigen::Vector3d::Zero()), 0, 0, 1, target);
  p.AddEq("down", features::AxisAlignment(robot, Base(), tcp, Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()), 0, 0,
          1, Eigen::VectorXd::Ones(1));
  const SolveResult r = testing::BuiltinRegistry().Create<TrajectorySolver>(GetParam(), nullptr, OptionsContext{})->Solve(p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  const Pose pose = Base() * robot->LinkPose(r.trajectory.row(0), tcp);
  EXPECT_LT((pose.p - target).norm(), 1e-3);
  EXPECT_LT((pose.R.col(2) + Eigen::Vector3d::UnitZ()).norm(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Builtin, SolverIk, ::testing::ValuesIn(testing::BuiltinRegistry().Names(PluginKind::kSolver)),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace mops
