// The simbody simulator: the arm as a torque-limited multibody tracking a plan (gravity
// compensation, impedance servo, Franka's torque limits) and a robot frame's sphere in Hertz /
// Hunt-Crossley contact with a static surface.
#include <gtest/gtest.h>

#include <cmath>

#include "mops/draw/outcome.hpp"
#include "mops/draw/skill.hpp"
#include "mops/panda.hpp"
#include "mops/plan_evaluation.hpp"
#include "mops/simulator.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

template <class I>
PluginPtr<I> Make(const std::string& name, const std::string& yaml = "{}") {
  const ConfigNode options = ParseYaml(yaml, "test");
  return testing::BuiltinRegistry().Create<I>(name, &options, OptionsContext{});
}

Trajectory Hold(const Eigen::VectorXd& q, int steps, double dt) {
  Trajectory path;
  path.steps = steps;
  path.dofs = static_cast<int>(q.size());
  path.dt = dt;
  for (int t = 0; t < steps; ++t) path.q.insert(path.q.end(), q.data(), q.data() + q.size());
  return path;
}

// Gravity compensation and the servo hold the home pose: no drift, no torque limit, and the
// shoulder carries the arm's weight.
TEST(Simbody, GravityCompensationHoldsTheHomePose) {
  const auto sim = Make<Simulator>("simbody");
  const Scene scene(LoadPanda(), PandaBase(), PandaHome());
  const Rollout r = sim->Simulate(scene, Hold(PandaHome(), 20, 0.05), Observation{});
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  EXPECT_LT(r.max_tracking_error, 1e-3);
  EXPECT_TRUE(r.message.empty()) << r.message;
  ASSERT_EQ(r.joint_torques.size(), 20u * 7u);
  EXPECT_GT(std::abs(r.joint_torques[1]), 1.0) << "joint 2 holds the arm up";
}

// In free motion the computed-torque servo follows its reference (its model is the arm's), the
// per-joint impedance servo lags: joints 1 and 4 swing 0.4 rad in 1 s.
TEST(Simbody, ComputedTorqueFollowsAFreeMotionThatTheImpedanceServoLags) {
  const Scene scene(LoadPanda(), PandaBase(), PandaHome());
  Trajectory path;
  path.steps = 20;
  path.dofs = 7;
  path.dt = 0.05;
  for (int t = 0; t < path.steps; ++t) {
    Eigen::VectorXd q = PandaHome();
    const double s = 0.5 - 0.5 * std::cos(M_PI * (t + 1) / path.steps);  // smooth from rest to rest
    q[0] += 0.4 * s;
    q[3] += 0.4 * s;
    path.q.insert(path.q.end(), q.data(), q.data() + 7);
  }
  const Rollout computed = Make<Simulator>("simbody")->Simulate(scene, path, Observation{});
  const Rollout impedance = Make<Simulator>("simbody", "{servo: impedance}")->Simulate(scene, path, Observation{});
  ASSERT_EQ(computed.status, SimulationStatus::kOk) << computed.message;
  ASSERT_EQ(impedance.status, SimulationStatus::kOk) << impedance.message;
  std::printf("tracking error: computed torque %.3g rad, impedance %.3g rad\n", computed.max_tracking_error,
              impedance.max_tracking_error);
  EXPECT_LT(computed.max_tracking_error, 1e-4);
  EXPECT_GT(impedance.max_tracking_error, 10 * computed.max_tracking_error);
}

// A link let go: a point mass 1 m out on a horizontal pin whose torque limit is ~0 (the servo and
// the gravity compensation are clamped away) falls freely at first: its drop is g t^2 / 2 (the
// pendulum's correction is O(theta^2), 1e-4 here).
TEST(Simbody, AFreeFallingLinkDropsAsGravitySays) {
  constexpr const char* kPendulum = R"(<robot name="pendulum">
    <link name="base"/>
    <link name="arm"><inertial><origin xyz="0 1 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="1e-9" iyy="1e-9" izz="1e-9" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="pin" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 1" rpy="0 0 0"/>
      <axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="10" effort="1e-9"/></joint>
  </robot>)";
  auto robot = std::make_shared<RobotModel>(RobotModel::FromUrdf(kPendulum, "pendulum"));
  Scene scene(robot, Pose{}, Eigen::VectorXd::Zero(1));
  scene.AddFrame(SceneFrame{"mass", "arm", PoseFromXyzRpy({0, 1, 0}, {0, 0, 0})});
  Observation observe;
  observe.frames = {"mass"};
  const Rollout r = Make<Simulator>("simbody", "{accuracy: 1.0e-8, max_step: 1.0e-3}")
                        ->Simulate(scene, Hold(Eigen::VectorXd::Zero(1), 5, 0.01), observe);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  ASSERT_EQ(r.traces.size(), 1u);
  for (int k = 0; k < 5; ++k) {
    const double t = 0.01 * (k + 1);
    const double drop = 1.0 - r.traces[0].poses[static_cast<std::size_t>(k)].p.z();
    EXPECT_NEAR(drop, 9.81 * t * t / 2, 2e-3 * 9.81 * t * t / 2) << "t = " << t;
  }
}

// A plan that swings joint 1 by 2 rad in 50 ms needs far more than Franka's 87 N m: the servo is
// clamped, the arm lags, and the status says which joint hit its limit.
TEST(Simbody, ATrajectoryBeyondTheTorqueLimitsShowsInTheStatus) {
  const auto sim = Make<Simulator>("simbody");
  const Scene scene(LoadPanda(), PandaBase(), PandaHome());
  Eigen::VectorXd far = PandaHome();
  far[0] += 2.0;
  const Rollout r = sim->Simulate(scene, Hold(far, 4, 0.05), Observation{});
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  EXPECT_NE(r.message.find("torque limit hit: panda_joint1"), std::string::npos) << r.message;
  EXPECT_GT(r.max_tracking_error, 0.5);
  for (int t = 0; t < 4; ++t) EXPECT_LE(std::abs(r.joint_torques[static_cast<std::size_t>(t) * 7]), 87.0 + 1e-9);
}

// The tool frame's sphere held pressed into a plane: at rest, the normal force is the Hertz law's
// at the penetration the arm settled at (f = 4/3 E sqrt(R) x^1.5, E = k / 2^1.5 for two surfaces
// of stiffness k).
TEST(Simbody, APressedSphereSettlesAtTheHertzForce) {
  const double radius = 0.002, k = 1e7;
  const auto sim = Make<Simulator>("simbody", "{tip_radius: 0.002, stiffness: 1.0e7, dissipation: 10}");
  Scene scene(LoadPanda(), PandaBase(), PandaHome());
  scene.AddFrame(SceneFrame{"tool_point", "panda_tcp", Pose{}});
  const Eigen::Vector3d tip = scene.WorldPose("tool_point").p;
  Body plane;
  plane.name = "floor";
  plane.shape = Body::Shape::kPlane;
  plane.pose.p = tip;  // the sphere's centre on the surface: pressed in by its radius
  scene.AddBody(plane);
  Observation observe;
  observe.frames = {"tool_point"};
  observe.contact_pairs = {{"tool_point", "floor"}};
  const Rollout r = sim->Simulate(scene, Hold(PandaHome(), 40, 0.05), observe);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  ASSERT_EQ(r.contacts.size(), 1u);
  const ContactInterval& c = r.contacts[0];
  EXPECT_EQ(c.first_step, 0);
  EXPECT_EQ(c.last_step, 39);
  const double x = radius - (r.traces[0].poses.back().p.z() - tip.z());
  ASSERT_GT(x, 0);
  const double E = k / std::pow(2.0, 1.5);
  const double hertz = 4.0 / 3.0 * E * std::sqrt(radius) * std::pow(x, 1.5);
  EXPECT_NEAR(c.normal_force.back(), hertz, 0.02 * hertz) << "penetration " << x;
}

// The stop condition ends a simulation between steps (Ctrl-C, the run's time limit).
TEST(Simbody, AStopConditionEndsTheSimulation) {
  const auto sim = Make<Simulator>("simbody");
  const Scene scene(LoadPanda(), PandaBase(), PandaHome());
  const StopCondition stop = StopCondition::Cancellable();
  stop.RequestStop();
  const Rollout r = sim->Simulate(scene, Hold(PandaHome(), 200, 0.05), Observation{}, stop);
  EXPECT_EQ(r.status, SimulationStatus::kStopped) << r.message;
}

// The star through the draw pipeline on simbody: the pen touches the board on every line, with a
// force, and the strokes are scored as the kinematic ones are.
TEST(Simbody, TheStarIsDrawnWithAPenInContact) {
  auto env = Make<Environment>("draw");
  auto aula = Make<TrajectorySolver>("aula");
  auto simbody = Make<Simulator>("simbody");
  auto star = Make<Task>("star");
  std::vector<Action> plan;
  for (const draw::DrawLine& l : draw::StarOutline(0.32, 0.24, 0.2, 0.1)) plan.push_back(Action{"draw_line", {l.x0, l.y0, l.x1, l.y1}});
  const PlanEvaluation e = EvaluatePlan(PlanPipeline{*env, *aula, *simbody, *star}, plan, env->InitialScene(), 1e10);
  ASSERT_TRUE(e.error.empty()) << e.error;
  double peak = 0;
  for (const ContactInterval& c : e.rollout.contacts) {
    for (double f : c.normal_force) peak = std::max(peak, f);
  }
  std::printf("contacts %zu, strokes %zu, peak force %.3g N, tracking error %.3g rad, cost %.4g, message '%s'\n",
              e.rollout.contacts.size(), dynamic_cast<const draw::DrawOutcome&>(*e.outcome).strokes.size(), peak,
              e.rollout.max_tracking_error, e.cost.total, e.rollout.message.c_str());
  EXPECT_GE(e.rollout.contacts.size(), 10u);
  EXPECT_GT(peak, 0);
  // The draw environment inks only where the pen presses harder than min_ink_force: above the peak,
  // the same rollout leaves no stroke.
  auto strict = Make<Environment>("draw", "{min_ink_force: " + std::to_string(2 * peak) + "}");
  const auto none = strict->Interpret(env->InitialScene(), e.execution, e.rollout);
  EXPECT_TRUE(dynamic_cast<const draw::DrawOutcome&>(*none).strokes.empty());
}

}  // namespace
}  // namespace mops
