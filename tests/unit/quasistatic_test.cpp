// The quasistatic simulator against closed forms of planar quasi-static pushing
// (shared/reference/panda-dynamics.md section 6): a gantry robot (two prismatic joints) moves a
// vertical finger capsule over a table plane; boxes on the plane are the sliders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "mops/panda.hpp"
#include "mops/simulator.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

// A gantry robot whose last link carries `collision` (a vertical finger by default).
std::string Gantry(const std::string& collision =
                       R"(<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.01" length="0.04"/></geometry></collision>)") {
  return R"(<robot name="gantry">
  <link name="base"/>
  <link name="cart"/>
  <link name="finger">)" + collision + R"(</link>
  <joint name="x" type="prismatic"><parent link="base"/><child link="cart"/><origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-2" upper="2" velocity="1" effort="100"/></joint>
  <joint name="y" type="prismatic"><parent link="cart"/><child link="finger"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" velocity="1" effort="100"/></joint>
</robot>)";
}

PluginPtr<Simulator> Make(const std::string& yaml = "{}") {
  const ConfigNode options = ParseYaml(yaml, "test");
  return testing::BuiltinRegistry().Create<Simulator>("quasistatic", &options, OptionsContext{});
}

Body Box(const std::string& name, Eigen::Vector3d size, Eigen::Vector2d xy, double mass = 1) {
  Body b;
  b.name = name;
  b.shape = Body::Shape::kBox;
  b.size = size;
  b.pose.p = {xy.x(), xy.y(), size.z() / 2};
  b.mass = mass;
  b.friction = 0.5;
  return b;
}

// A table plane at z 0, the gantry's finger (or `urdf`'s) starting at `from`.
Scene Table(const Eigen::Vector2d& from, const std::string& urdf = Gantry()) {
  auto robot = std::make_shared<RobotModel>(RobotModel::FromUrdf(urdf, "gantry"));
  Scene scene(robot, Pose{}, Eigen::Vector2d(from));
  Body table;
  table.name = "table";
  table.shape = Body::Shape::kPlane;
  table.friction = 0.5;
  scene.AddBody(table);
  return scene;
}

// The finger from `from` along a straight line at `speed`: waypoint k at (k + 1) dt, the scene's
// q one step behind the first, so the reference is exactly linear from t = dt to (steps - 1) dt.
Trajectory Line(const Eigen::Vector2d& from, const Eigen::Vector2d& direction, double speed, int steps, double dt) {
  Trajectory path;
  path.steps = steps;
  path.dofs = 2;
  path.dt = dt;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector2d p = from + direction.normalized() * speed * dt * (k + 1);
    path.q.push_back(p.x());
    path.q.push_back(p.y());
  }
  return path;
}

double Yaw(const Body& b) { return std::atan2(b.pose.R(1, 0), b.pose.R(0, 0)); }

// The events of a rollout's message: (time, body, mode).
struct Event {
  double t;
  std::string body, mode;
};
std::vector<Event> Events(const std::string& message) {
  std::vector<Event> out;
  const std::regex re("t=([0-9.]+) (\\S+) (\\S+)");
  for (auto it = std::sregex_iterator(message.begin(), message.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back(Event{std::stod((*it)[1]), (*it)[2], (*it)[3]});
  }
  return out;
}

// A centred push carries the box straight at the pusher's speed; the contact starts when the
// finger reaches the face, found to 1e-6 s.
TEST(Quasistatic, ACentredPushMovesTheBoxStraightAtThePushersSpeed) {
  const Eigen::Vector2d from(0, 0);
  Scene scene = Table(from);
  scene.AddBody(Box("box", {0.1, 0.1, 0.05}, {0.2, 0}));
  // 0.1 m/s for 2 s: the finger (radius 1 cm) meets the face x = 0.15 at t = 1.4 s and ends at 0.2.
  const Rollout r = Make("{report_events: true}")->Simulate(scene, Line(from, {1, 0}, 0.1, 40, 0.05), Observation{});
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  const Body& box = r.bodies[1];
  EXPECT_NEAR(box.pose.p.x(), 0.2 + (0.2 - 0.14), 1e-6);
  EXPECT_NEAR(box.pose.p.y(), 0, 1e-9);
  EXPECT_NEAR(Yaw(box), 0, 1e-9);
  EXPECT_NEAR(box.pose.p.z(), 0.025, 1e-12);
  const std::vector<Event> events = Events(r.message);
  ASSERT_FALSE(events.empty()) << r.message;
  EXPECT_EQ(events[0].body, "box");
  EXPECT_EQ(events[0].mode, "stick");
  EXPECT_NEAR(events[0].t, 1.4, 1e-6) << r.message;
}

// A finger passing 4 cm beside the box leaves it exactly where it was.
TEST(Quasistatic, APushThatMissesTheBoxLeavesItUntouched) {
  const Eigen::Vector2d from(0, 0.1);
  Scene scene = Table(from);
  scene.AddBody(Box("box", {0.1, 0.1, 0.05}, {0.2, 0}));
  const Rollout r = Make("{report_events: true}")->Simulate(scene, Line(from, {1, 0}, 0.2, 20, 0.1), Observation{});
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  EXPECT_EQ(r.bodies[1].pose.p, scene.bodies()[1].pose.p);
  EXPECT_EQ(r.bodies[1].pose.R, scene.bodies()[1].pose.R);
  EXPECT_TRUE(Events(r.message).empty()) << r.message;
}

// An oblique push at the face's centre sticks while the push direction is inside the motion cone,
// tan(alpha) <= gamma_t = mu (c^2 + p_x^2) / c^2, and slides outside it.
TEST(Quasistatic, StickingAndSlidingSwitchWhereTheMotionConeSays) {
  const double mu = 0.3, side = 0.1;
  const double c = (side / 6) * (std::sqrt(2.0) + std::log(1 + std::sqrt(2.0)));  // 0.382598 side
  const double px = -side / 2;
  const double gamma = mu * (c * c + px * px) / (c * c);
  for (const double ratio : {0.95, 1.05}) {
    const double alpha = std::atan(ratio * gamma);
    const Eigen::Vector2d direction(std::cos(alpha), std::sin(alpha));
    const Eigen::Vector2d contact(0.14, 0);  // the finger's centre when it meets the face's centre
    const Eigen::Vector2d from = contact - 0.05 * direction;
    Scene scene = Table(from);
    scene.AddBody(Box("box", {side, side, 0.05}, {0.2, 0}));
    const Rollout r = Make("{report_events: true, pusher_friction: 0.3}")
                          ->Simulate(scene, Line(from, direction, 0.1, 12, 0.05), Observation{});
    ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
    const std::vector<Event> events = Events(r.message);
    ASSERT_FALSE(events.empty()) << r.message;
    EXPECT_EQ(events[0].mode.substr(0, 5), ratio < 1 ? "stick" : "slide") << "ratio " << ratio << ": " << r.message;
  }
}

// A thin bar pushed near its end, sticking: the ellipsoidal limit surface's twist, v = (c^2 + p_x^2)
// u / S and omega = -p_y u / S with S = c^2 + p_x^2 + p_y^2 (the bar turns about the point c^2 / p_y
// beyond its centre), to first order in a 0.5 mm push.
TEST(Quasistatic, AnEndPushTurnsAThinBarAsTheEllipsoidalLimitSurfaceSays) {
  const double a = 0.02, b = 0.4, py = 0.15, d = 0.0005;
  const double D = std::hypot(a, b);
  const double c = D / 6 + a * a / (12 * b) * std::log((b + D) / a) + b * b / (12 * a) * std::log((a + D) / b);
  const double px = -a / 2, S = c * c + px * px + py * py;
  // The finger meets the face x = -0.01 at y = 0.15 (centre 0.19 + ...), then moves d further.
  const Eigen::Vector2d contact(0.2 - a / 2 - 0.01, py);
  const Eigen::Vector2d from = contact - Eigen::Vector2d(0.01, 0);
  Scene scene = Table(from);
  scene.AddBody(Box("bar", {a, b, 0.05}, {0.2, 0}));
  // 0.01 + d in 4 steps of 0.1 s (quasi-static motion does not depend on the speed).
  Trajectory path = Line(from, {1, 0}, (0.01 + d) / 0.4, 4, 0.1);
  const Rollout r = Make()->Simulate(scene, path, Observation{});
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  const Body& bar = r.bodies[1];
  const double theta = -py * d / S, dx = (c * c + px * px) * d / S, dy = px * py * d / S;
  EXPECT_NEAR(Yaw(bar), theta, 0.01 * std::abs(theta));
  EXPECT_NEAR(bar.pose.p.x() - 0.2, dx, 0.01 * std::abs(dx));
  EXPECT_NEAR(bar.pose.p.y(), dy, 0.03 * std::abs(dy));
}

// A bar-shaped pusher lying along the face (a capsule across the push, 6 cm of it against the face)
// is a line contact: while the push's line of action (through the box's centre, for a pure
// translation) passes between the line's ends, the two sticking ends carry the box rigidly —
// straight, without turning — however far off-centre the bar's middle is; when the line lies wholly
// to one side, the box turns (Lynch & Mason's stable pushing). With line_contacts off the bar acts
// at the middle of the overlap as a point, and the off-centre push turns the box a little.
TEST(Quasistatic, ALineContactCarriesTheBoxWhileThePushPassesBetweenItsEnds) {
  const std::string bar = Gantry(
      R"(<collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.01" length="0.06"/></geometry></collision>)");
  auto yaw_after = [&](double centre_y, const std::string& options, double* x) {
    const Eigen::Vector2d from(0.1, centre_y);
    Scene scene = Table(from, bar);
    scene.AddBody(Box("box", {0.1, 0.1, 0.05}, {0.2, 0}));
    // The bar (radius 1 cm) meets the face x = 0.15 at x = 0.14, then pushes 0.06 further.
    const Rollout r = Make(options)->Simulate(scene, Line(from, {1, 0}, 0.1, 10, 0.1), Observation{});
    EXPECT_EQ(r.status, SimulationStatus::kOk) << r.message;
    if (x) *x = r.bodies[1].pose.p.x();
    return Yaw(r.bodies[1]);
  };
  double x = 0;
  // The bar's middle 2 cm off-centre: the line runs from y = -0.01 to 0.05, across the centre line.
  EXPECT_NEAR(yaw_after(0.02, "{pusher_friction: 0.5}", &x), 0, 1e-9);
  EXPECT_NEAR(x, 0.2 + (0.2 - 0.14), 1e-4) << "carried at the bar's speed";
  // As a point 2 cm off it turns the box until the face meets the bar's end, then the point hops
  // between the ends: nearly straight, not exactly.
  const double point_yaw = yaw_after(0.02, "{pusher_friction: 0.5, line_contacts: false}", nullptr);
  EXPECT_LT(point_yaw, -1e-4);
  EXPECT_GT(point_yaw, -0.01);
  // The middle 4 cm off: the line from 0.01 to 0.05 lies beside the centre line, the box turns.
  EXPECT_LT(yaw_after(0.04, "{pusher_friction: 0.5}", nullptr), -0.01);
}

// A pushed box pushes the next one in line (as a pusher would); a box pushed against a static box
// (a wall) stops there.
TEST(Quasistatic, ABoxPushesTheNextAndAWallStopsThem) {
  const Eigen::Vector2d from(0.1, 0);
  {
    Scene scene = Table(from);
    scene.AddBody(Box("a", {0.1, 0.1, 0.05}, {0.2, 0}));
    scene.AddBody(Box("b", {0.1, 0.1, 0.05}, {0.35, 0}));
    // The finger meets a at x = 0.14 and pushes it 0.1 further: a's front reaches 0.35, b's back
    // (at 0.30) is pushed 0.05.
    const Rollout r = Make()->Simulate(scene, Line(from, {1, 0}, 0.14 / 1.4, 14, 0.1), Observation{});
    ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
    EXPECT_NEAR(r.bodies[1].pose.p.x(), 0.30, 1e-4);
    EXPECT_NEAR(r.bodies[2].pose.p.x(), 0.40, 1e-4);
    EXPECT_NEAR(r.bodies[2].pose.p.y(), 0, 1e-6);
  }
  {
    Scene scene = Table(from);
    scene.AddBody(Box("a", {0.1, 0.1, 0.05}, {0.2, 0}));
    scene.AddBody(Box("wall", {0.1, 0.4, 0.3}, {0.37, 0}, 0));
    const Rollout r = Make()->Simulate(scene, Line(from, {1, 0}, 0.1, 14, 0.1), Observation{});
    ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
    EXPECT_NEAR(r.bodies[1].pose.p.x(), 0.32 - 0.05, 1e-3) << "a stops with its front at the wall's face";
    EXPECT_EQ(r.bodies[2].pose.p, scene.bodies()[2].pose.p);
    EXPECT_NE(r.message.find("passed"), std::string::npos) << "the finger passes into the jammed box: " << r.message;
  }
}

// Contact intervals: the finger (its link) against the box, with the normal force the limit
// surface gives (f_max = mu m g for a pure translation).
TEST(Quasistatic, ReportsTheContactWithItsNormalForce) {
  const Eigen::Vector2d from(0, 0);
  Scene scene = Table(from);
  scene.AddBody(Box("box", {0.1, 0.1, 0.05}, {0.2025, 0}, 2.0));  // met at t = 1.425 s
  Observation observe;
  observe.frames = {"finger", "box"};
  observe.contact_pairs = {{"finger", "box"}};
  const Trajectory path = Line(from, {1, 0}, 0.1, 40, 0.05);
  const Rollout r = Make()->Simulate(scene, path, observe);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].first_step, 28);  // t = 1.45 s: the first step after the onset
  EXPECT_GE(r.contacts[0].last_step, 38);   // pushing until the reference stops at 2 s
  ASSERT_FALSE(r.contacts[0].normal_force.empty());
  EXPECT_NEAR(r.contacts[0].normal_force[2], 0.5 * 2.0 * 9.81, 1e-6);
  ASSERT_EQ(r.traces.size(), 2u);
  EXPECT_NEAR(r.traces[1].poses.back().p.x(), 0.2025 + 0.2 - 0.1425, 1e-6) << "a traced body moves with the slider";
}

}  // namespace
}  // namespace mops

namespace mops {
namespace {

// Simbody carries CVODE-era vector functions under SUNDIALS' names; both plugins load RTLD_LOCAL,
// so one process can simulate with both, in either order.
TEST(Quasistatic, RunsBesideSimbodyInOneProcess) {
  const auto simbody = testing::BuiltinRegistry().Create<Simulator>("simbody", nullptr, OptionsContext{});
  const auto quasistatic = Make();
  auto arm = [&] {
    const Scene scene(LoadPanda(), PandaBase(), PandaHome());
    Trajectory hold;
    hold.steps = 4;
    hold.dofs = 7;
    hold.dt = 0.05;
    const Eigen::VectorXd home = PandaHome();
    for (int t = 0; t < 4; ++t) hold.q.insert(hold.q.end(), home.data(), home.data() + 7);
    const Rollout r = simbody->Simulate(scene, hold, Observation{});
    EXPECT_EQ(r.status, SimulationStatus::kOk) << r.message;
  };
  auto push = [&] {
    Scene scene = Table({0, 0});
    scene.AddBody(Box("box", {0.1, 0.1, 0.05}, {0.2, 0}));
    const Rollout r = quasistatic->Simulate(scene, Line({0, 0}, {1, 0}, 0.1, 40, 0.05), Observation{});
    ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
    EXPECT_NEAR(r.bodies[1].pose.p.x(), 0.26, 1e-6);
  };
  arm();
  push();
  arm();
  push();
}

}  // namespace
}  // namespace mops
