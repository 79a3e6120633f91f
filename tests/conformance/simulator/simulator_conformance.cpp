// Conformance suite of the simulator plugins: the generic checks, and a case with a known answer
// every simulator must get right: the robot's tool point lowered through a plane is traced at every
// step and reported in contact with the plane exactly while it is below it (plus the tolerance).
#include <gtest/gtest.h>

#include "mops/panda.hpp"
#include "mops/simulator.hpp"
#include "../plugin_conformance.hpp"

namespace mops {
namespace {

MOPS_GENERIC_CONFORMANCE(SimulatorConformance, Simulator);

class SimulatorBehaviour : public ::testing::TestWithParam<std::string> {};

TEST_P(SimulatorBehaviour, TracesFramesAndReportsContactsWithAPlane) {
  const PluginPtr<Simulator> sim = testing::BuiltinRegistry().Create<Simulator>(GetParam(), nullptr, OptionsContext{});
  Scene scene(LoadPanda(), PandaBase(), PandaHome());
  scene.AddFrame(SceneFrame{"tool_point", "panda_tcp", Pose{}});
  // Joint 2 (shoulder) sweeps the tool down; the plane sits at the height the tool has at step 5.
  Trajectory path;
  path.steps = 10;
  path.dofs = 7;
  for (int t = 0; t < path.steps; ++t) {
    Eigen::VectorXd q = PandaHome();
    q[1] += 0.04 * t;
    path.q.insert(path.q.end(), q.data(), q.data() + 7);
  }
  const double z5 = scene.WorldPoseAt("tool_point", path.row(5)).p.z();
  ASSERT_LT(z5, scene.WorldPoseAt("tool_point", path.row(0)).p.z()) << "the path must go down";
  Body plane;
  plane.name = "floor";
  plane.shape = Body::Shape::kPlane;
  plane.pose.p = {0, 0, z5 + 1e-4};
  scene.AddBody(plane);
  Observation observe;
  observe.frames = {"tool_point"};
  observe.contact_pairs = {{"tool_point", "floor"}};
  const Rollout r = sim->Simulate(scene, path, observe);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  ASSERT_EQ(r.traces.size(), 1u);
  EXPECT_EQ(r.traces[0].frame, "tool_point");
  EXPECT_EQ(r.traces[0].poses.size(), 10u);
  if (r.max_tracking_error == 0) {  // the path replayed exactly: the tool reaches the plane at step 5
    ASSERT_EQ(r.contacts.size(), 1u);
    EXPECT_EQ(r.contacts[0].first_step, 5);
    EXPECT_EQ(r.contacts[0].last_step, 9);
  } else {  // a dynamic robot is stopped by the plane: its tool never sinks far into it
    for (const Pose& p : r.traces[0].poses) EXPECT_GT(p.p.z(), z5 - 0.005);
  }
  EXPECT_EQ(r.bodies.size(), 1u);
  EXPECT_EQ(r.final_q.size(), 7);
  // An unknown frame is misuse, named.
  observe.frames = {"no_such_frame"};
  EXPECT_THROW(sim->Simulate(scene, path, observe), ConfigError);
}

INSTANTIATE_TEST_SUITE_P(Builtin, SimulatorBehaviour,
                         ::testing::ValuesIn(testing::BuiltinRegistry().Names(PluginKind::kSimulator)),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace mops
