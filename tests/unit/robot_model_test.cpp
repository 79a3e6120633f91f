#include <gtest/gtest.h>

#include <cmath>

#include "mops/error.hpp"
#include "mops/rng.hpp"
#include "mops/robot_model.hpp"

namespace mops {
namespace {

const std::string kPanda = std::string(MOPS_SOURCE_DIR) + "/assets/robots/panda/panda.urdf";

RobotModel Panda() {
  RobotModel m = RobotModel::FromUrdfFile(kPanda);
  m.Freeze("panda_finger_joint1", 0.01);
  return m;
}

// Franka's modified DH chain, computed independently of the URDF.
Pose DhFlange(const double* q) {
  const double a[8] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[8] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double alpha[8] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, 0};
  Pose t;
  for (int i = 0; i < 8; ++i) {
    Pose step;
    const double theta = i < 7 ? q[i] : 0.0;
    step.R = (Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()))
                 .toRotationMatrix();
    step.p = Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX()) * Eigen::Vector3d(a[i], 0, 0) +
             step.R * Eigen::Vector3d(0, 0, d[i]);
    t = t * step;
  }
  return t;
}

TEST(RobotModel, ReadsThePanda) {
  RobotModel m = RobotModel::FromUrdfFile(kPanda);
  EXPECT_EQ(m.name(), "panda");
  EXPECT_EQ(m.dofs(), 8);  // 7 arm joints + finger 1 (finger 2 mimics it)
  m.Freeze("panda_finger_joint1", 0.01);
  ASSERT_EQ(m.dofs(), 7);
  EXPECT_EQ(m.DofNames().front(), "panda_joint1");
  EXPECT_DOUBLE_EQ(m.LowerLimits()[3], -3.0718);
  EXPECT_DOUBLE_EQ(m.UpperLimits()[5], 3.7525);
  EXPECT_DOUBLE_EQ(m.DofJoint(4).max_velocity, 2.61);
  const RobotLink& hand = m.links()[m.LinkIndex("panda_hand")];
  ASSERT_EQ(hand.collisions.size(), 2u);  // the housing and the closed fingers
  EXPECT_EQ(hand.collisions[0].type, CollisionShape::Type::kCapsule);
  EXPECT_EQ(hand.collisions[1].type, CollisionShape::Type::kCapsule);
  // Inertials and torque limits for the dynamic simulators.
  EXPECT_DOUBLE_EQ(m.links()[m.LinkIndex("panda_link4")].inertial.mass, 3.587895);
  EXPECT_DOUBLE_EQ(m.links()[m.LinkIndex("panda_link4")].inertial.origin.p.y(), 0.104419);
  EXPECT_DOUBLE_EQ(m.links()[m.LinkIndex("panda_link1")].inertial.inertia(0, 2), 6.772e-3);
  EXPECT_EQ(m.links()[m.LinkIndex("panda_tcp")].inertial.mass, 0);
  EXPECT_DOUBLE_EQ(m.DofJoint(0).effort, 87);
  EXPECT_DOUBLE_EQ(m.DofJoint(6).effort, 12);
  EXPECT_THROW(m.LinkIndex("panda_hnad"), ConfigError);
  // The end effector: link 7 and what is fixed to it (the frozen fingers included).
  std::vector<std::string> names;
  for (int l : m.EndEffectorLinks()) names.push_back(m.links()[l].name);
  EXPECT_EQ(names, (std::vector<std::string>{"panda_link7", "panda_link8", "panda_hand", "panda_leftfinger",
                                             "panda_rightfinger", "panda_tcp"}));
}

TEST(RobotModel, ZeroConfigurationIsFrankasPublishedPose) {
  const RobotModel m = Panda();
  const double q[7] = {0, 0, 0, 0, 0, 0, 0};
  const Pose flange = m.LinkPose(q, m.LinkIndex("panda_link8"));
  EXPECT_NEAR(flange.p.x(), 0.088, 1e-12);
  EXPECT_NEAR(flange.p.y(), 0.0, 1e-12);
  EXPECT_NEAR(flange.p.z(), 0.926, 1e-12);
  EXPECT_NEAR(flange.R.col(2).z(), -1.0, 1e-12);  // the flange points down
  const Pose tcp = m.LinkPose(q, m.LinkIndex("panda_tcp"));
  EXPECT_NEAR(tcp.p.z(), 0.926 - 0.1034, 1e-12);
}

TEST(RobotModel, MatchesTheDhChainEverywhere) {
  const RobotModel m = Panda();
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    double q[7];
    for (int i = 0; i < 7; ++i) q[i] = rng.Uniform(m.LowerLimits()[i], m.UpperLimits()[i]);
    const Pose urdf = m.LinkPose(q, m.LinkIndex("panda_link8"));
    const Pose dh = DhFlange(q);
    // The URDF writes angles with 10 decimals.
    EXPECT_LT((urdf.p - dh.p).norm(), 1e-9);
    EXPECT_LT((urdf.R - dh.R).norm(), 1e-9);
  }
}

TEST(RobotModel, JacobiansAgreeWithFiniteDifferences) {
  const RobotModel m = Panda();
  Rng rng(9);
  for (const char* link : {"panda_link3", "panda_link7", "panda_tcp", "panda_leftfinger"}) {
    const int l = m.LinkIndex(link);
    for (int trial = 0; trial < 10; ++trial) {
      double q[7];
      for (int i = 0; i < 7; ++i) q[i] = rng.Uniform(-1.5, 1.5);
      const Eigen::Vector3d point(rng.Uniform(-0.1, 0.1), rng.Uniform(-0.1, 0.1), rng.Uniform(0, 0.15));
      Eigen::Vector3d p;
      Eigen::Matrix<double, 3, Eigen::Dynamic> J, Jw;
      m.PointJacobian(q, l, point, &p, &J, &Jw);
      EXPECT_LT((p - m.LinkPose(q, l) * point).norm(), 1e-14);
      const double h = 1e-6;
      for (int i = 0; i < 7; ++i) {
        double qp[7], qm[7];
        std::copy(q, q + 7, qp);
        std::copy(q, q + 7, qm);
        qp[i] += h;
        qm[i] -= h;
        const Pose a = m.LinkPose(qp, l), b = m.LinkPose(qm, l);
        const Eigen::Vector3d fd = (a * point - b * point) / (2 * h);
        EXPECT_LT((fd - J.col(i)).norm(), 1e-6) << link << " dof " << i;
        // Angular velocity: the skew part of dR R^T.
        const Eigen::Matrix3d W = (a.R - b.R) / (2 * h) * m.LinkPose(q, l).R.transpose();
        const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
        EXPECT_LT((w - Jw.col(i)).norm(), 1e-6) << link << " dof " << i;
      }
    }
  }
}

std::string UrdfError(const std::string& xml) {
  try {
    RobotModel::FromUrdf(xml, "bad.urdf");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, MalformedUrdfNamesElementAndLine) {
  EXPECT_NE(UrdfError("<robot name='r'>\n<link name='a'>\n</robot>\n").find("bad.urdf:"), std::string::npos);
  EXPECT_NE(UrdfError("<robot name='r'>\n<link name='a'/>\n<joint name='j' type='fixed'>\n<parent link='a'/>\n"
                      "<child link='b'/>\n</joint>\n</robot>\n")
                .find("bad.urdf:5: <child>: joint 'j' names link 'b', which is not defined"),
            std::string::npos);
  EXPECT_NE(UrdfError("<robot name='r'>\n<link name='a'>\n<collision><geometry>\n<mesh filename='x.stl'/>\n"
                      "</geometry></collision>\n</link>\n</robot>\n")
                .find("bad.urdf:4: <mesh>: collision geometry 'mesh' is not supported"),
            std::string::npos);
  EXPECT_NE(UrdfError("<robot name='r'>\n<link name='a'/><link name='b'/>\n<joint name='j' type='floating'>\n"
                      "<parent link='a'/><child link='b'/></joint>\n</robot>\n")
                .find("bad.urdf:3: <joint>: joint 'j' has type 'floating'"),
            std::string::npos);
  EXPECT_NE(UrdfError("<robot name='r'>\n<link name='a'/><link name='b'/>\n<joint name='j' type='revolute'>\n"
                      "<parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint>\n</robot>\n")
                .find("needs <limit lower upper velocity>"),
            std::string::npos);
  EXPECT_NE(UrdfError("<robot name='r'>\n<link name='a'/>\n<link name='b'>\n<collision><origin xyz='1 2'/>"
                      "<geometry><sphere radius='1'/></geometry></collision></link>\n</robot>\n")
                .find("bad.urdf:4: <origin>: xyz=\"1 2\" is not three numbers"),
            std::string::npos);
}

}  // namespace
}  // namespace mops
