#include <gtest/gtest.h>

#include <cmath>

#include "mops/error.hpp"
#include "mops/rng.hpp"
#include "mops/scene.hpp"
#include "mops/trajectory_problem.hpp"

namespace mops {
namespace {

std::shared_ptr<RobotModel> Panda() {
  auto m = std::make_shared<RobotModel>(RobotModel::FromUrdfFile(std::string(MOPS_SOURCE_DIR) + "/assets/robots/panda/panda.urdf"));
  m->Freeze("panda_finger_joint1", 0.01);
  return m;
}

// The reference's base: (0, -0.2, 0.65), rotated +90° about z.
Pose Base() { return PoseFromXyzRpy({0, -0.2, 0.65}, {0, 0, M_PI / 2}); }

void CheckJacobian(const Feature& f, Rng& rng) {
  const int n = 7, d = f.dimension(), k = f.order() + 1;
  const double dt = 0.1;
  std::vector<std::vector<double>> q(k, std::vector<double>(n));
  for (auto& qi : q) {
    for (double& v : qi) v = rng.Uniform(-1.2, 1.2);
  }
  q[0][3] = q[0][3] - 1.5;  // keep joint 4 near its bent range
  std::vector<const double*> qp;
  for (auto& qi : q) qp.push_back(qi.data());
  std::vector<double> value(d);
  std::vector<std::vector<double>> J(k, std::vector<double>(d * n));
  std::vector<double*> Jp;
  for (auto& j : J) Jp.push_back(j.data());
  f.Evaluate(qp.data(), dt, value.data(), Jp.data());
  const double h = 1e-6;
  for (int b = 0; b < k; ++b) {
    for (int i = 0; i < n; ++i) {
      auto plus = q, minus = q;
      plus[b][i] += h;
      minus[b][i] -= h;
      std::vector<const double*> pp, mp;
      for (auto& qi : plus) pp.push_back(qi.data());
      for (auto& qi : minus) mp.push_back(qi.data());
      std::vector<double> vp(d), vm(d);
      f.Evaluate(pp.data(), dt, vp.data(), nullptr);
      f.Evaluate(mp.data(), dt, vm.data(), nullptr);
      for (int r = 0; r < d; ++r) {
        const double fd = (vp[r] - vm[r]) / (2 * h);
        EXPECT_NEAR(J[b][r * n + i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << f.name() << " row " << r << " block " << b
                                                                             << " dof " << i;
      }
    }
  }
}

TEST(Features, JacobiansAgreeWithFiniteDifferences) {
  const auto robot = Panda();
  const int tcp = robot->LinkIndex("panda_tcp"), hand = robot->LinkIndex("panda_hand"), l5 = robot->LinkIndex("panda_link5");
  Body table;
  table.name = "table";
  table.shape = Body::Shape::kBox;
  table.size = {2.5, 2.5, 0.1};
  table.pose.p = {0, 0, 0.6};
  Body ball;
  ball.name = "ball";
  ball.shape = Body::Shape::kSphere;
  ball.radius = 0.05;
  ball.pose.p = {0.1, 0.4, 1.0};
  const Pose reference = PoseFromXyzRpy({0, 0.4, 0.96}, {40 * M_PI / 180, 0, 0});
  const std::vector<std::shared_ptr<Feature>> all = {
      features::Position(robot, Base(), tcp, {0, 0, 0.1}),
      features::RelativePosition(robot, Base(), tcp, {0, 0, 0.1}, reference),
      features::PositionDifference(robot, Base(), tcp, {0, 0, 0}, l5, {0.01, 0.02, 0}),
      features::Axis(robot, Base(), hand, {0, 0, 1}),
      features::AxisAlignment(robot, Base(), hand, {0, 0, 1}, {0, 0, -1}),
      features::PointPlaneDistance(robot, Base(), tcp, {0, 0, 0.1}, reference.p, reference.R.col(2)),
      features::PointBodyDistance(robot, Base(), tcp, {0, 0, 0}, table),
      features::ShapeBodyDistance(robot, Base(), hand, 0, table),
      features::ShapeBodyDistance(robot, Base(), l5, 0, ball),
      features::JointLimits(robot->LowerLimits(), robot->UpperLimits()),
      features::JointPosition(7),
      features::Velocity(7),
      features::Acceleration(7),
  };
  Rng rng(17);
  for (const auto& f : all) {
    for (int trial = 0; trial < 5; ++trial) CheckJacobian(*f, rng);
  }
  // Exactly the joint-space features say they are linear (solvers condense the costs on them).
  for (const auto& f : all) {
    const bool joint_space = f->name() == "joint_limits" || f->name() == "joint_position" || f->name() == "velocity" ||
                             f->name() == "acceleration";
    EXPECT_EQ(f->linear(), joint_space) << f->name();
  }
}

// A feature that says it is linear is affine: f(q1) = f(q0) + J (q1 - q0) with J the same at both.
TEST(Features, LinearFeaturesAreAffine) {
  const auto robot = Panda();
  const std::vector<std::shared_ptr<Feature>> linear = {
      features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), features::JointPosition(7),
      features::Velocity(7), features::Acceleration(7)};
  Rng rng(5);
  for (const auto& f : linear) {
    const int n = 7, d = f->dimension(), k = f->order() + 1;
    std::vector<std::vector<double>> q0(k, std::vector<double>(n)), q1 = q0;
    for (int b = 0; b < k; ++b) {
      for (int i = 0; i < n; ++i) {
        q0[b][i] = rng.Uniform(-2, 2);
        q1[b][i] = rng.Uniform(-2, 2);
      }
    }
    auto evaluate = [&](std::vector<std::vector<double>>& q, std::vector<double>* value, std::vector<std::vector<double>>* J) {
      std::vector<const double*> qp;
      std::vector<double*> jp;
      for (auto& qi : q) qp.push_back(qi.data());
      value->assign(d, 0);
      J->assign(k, std::vector<double>(d * n));
      for (auto& j : *J) jp.push_back(j.data());
      f->Evaluate(qp.data(), 0.1, value->data(), jp.data());
    };
    std::vector<double> v0, v1;
    std::vector<std::vector<double>> J0, J1;
    evaluate(q0, &v0, &J0);
    evaluate(q1, &v1, &J1);
    EXPECT_EQ(J0, J1) << f->name();
    for (int r = 0; r < d; ++r) {
      double predicted = v0[r];
      for (int b = 0; b < k; ++b) {
        for (int i = 0; i < n; ++i) predicted += J0[b][r * n + i] * (q1[b][i] - q0[b][i]);
      }
      EXPECT_NEAR(v1[r], predicted, 1e-9 * std::max(1.0, std::abs(v1[r]))) << f->name() << " row " << r;
    }
  }
}

// Features depend on 1 to 3 consecutive steps; a plugin's feature of another order is refused.
TEST(TrajectoryProblem, RefusesAFeatureOfOrderAboveTwo) {
  class Jerk final : public Feature {
   public:
    std::string name() const override { return "jerk"; }
    int dimension() const override { return 7; }
    int order() const override { return 3; }
    void Evaluate(const double* const*, double, double*, double* const*) const override {}
  };
  const auto robot = Panda();
  TrajectoryProblem p(robot, Base(), Eigen::VectorXd::Zero(7), 10, 0.1);
  try {
    p.AddCost("jerk", std::make_shared<Jerk>(), 0, 9);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'jerk' has order 3"), std::string::npos) << e.what();
  }
}

TEST(Geometry, SignedDistances) {
  Eigen::Vector3d g;
  EXPECT_DOUBLE_EQ(PointBoxSignedDistance({2, 0, 0}, {1, 1, 1}, &g), 1.0);
  EXPECT_EQ(g, Eigen::Vector3d(1, 0, 0));
  EXPECT_DOUBLE_EQ(PointBoxSignedDistance({0.5, 0.2, 0}, {1, 1, 1}, &g), -0.5);
  EXPECT_EQ(g, Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(PointBoxSignedDistance({2, 2, 0}, {1, 1, 1}, &g), std::sqrt(2.0), 1e-15);
  Body cyl;
  cyl.shape = Body::Shape::kCylinder;
  cyl.radius = 0.5;
  cyl.length = 2;
  EXPECT_DOUBLE_EQ(PointBodySignedDistance(cyl, {1, 0, 0}, &g), 0.5);
  EXPECT_DOUBLE_EQ(PointBodySignedDistance(cyl, {0, 0, 1.5}, &g), 0.5);
  EXPECT_DOUBLE_EQ(PointBodySignedDistance(cyl, {0, 0, 0}, &g), -0.5);
  Body capsule = cyl;
  capsule.shape = Body::Shape::kCapsule;
  EXPECT_DOUBLE_EQ(PointBodySignedDistance(capsule, {0, 0, 2.5}, &g), 1.0);
}

TEST(TrajectoryProblem, ValidatesObjectivesAndEvaluates) {
  const auto robot = Panda();
  Eigen::VectorXd home(7);
  home << 0, -0.5, 0, -2, 0, 2, -0.5;
  TrajectoryProblem p(robot, Base(), home, 10, 0.1);
  EXPECT_THROW(p.AddEq("late", features::JointPosition(7), 5, 10), UsageError);
  EXPECT_THROW(p.AddEq("bad target", features::JointPosition(7), 0, 0, 1, Eigen::VectorXd::Zero(3)), UsageError);
  p.AddCost("smooth", features::Acceleration(7), 0, 9);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, 9);
  Eigen::VectorXd target = home;
  target[0] = 0.3;
  p.AddEq("reach", features::JointPosition(7), 9, 9, 1, target);
  const ProblemEvaluation e = p.Evaluate(p.initial_guess());
  EXPECT_DOUBLE_EQ(e.cost, 0.0);  // standing still
  EXPECT_NEAR(e.max_eq_violation, 0.3, 1e-15);
  EXPECT_EQ(e.max_ineq_violation, 0.0);  // inside the limits: no violation
  EXPECT_EQ(TrajectoryProblem::StepOfPhase(1.0, 32), 31);
  EXPECT_EQ(TrajectoryProblem::StepOfPhase(0.8, 32), 25);
}

// The signature is q_start, then every target times its objective's scale (none for "smooth").
TEST(TrajectoryProblem, SignatureIsTheStartAndTheScaledTargets) {
  const auto robot = Panda();
  Eigen::VectorXd home(7);
  home << 0, -0.5, 0, -2, 0, 2, -0.5;
  TrajectoryProblem p(robot, Base(), home, 10, 0.1);
  p.AddCost("smooth", features::Acceleration(7), 0, 9);
  Eigen::VectorXd target = home;
  target[0] = 0.3;
  p.AddEq("reach", features::JointPosition(7), 9, 9, 2, target);
  const std::vector<double> s = p.Signature();
  ASSERT_EQ(s.size(), 14u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(s[i], home[i]);
    EXPECT_EQ(s[7 + i], 2 * target[i]);
  }
  Eigen::VectorXd moved = home;
  moved[3] = -1.9;
  p.set_q_start(moved);
  EXPECT_EQ(p.Signature()[3], -1.9);
}

}  // namespace
}  // namespace mops
