// The pushing domain through the real plugins: the push environment, aula, the mujoco simulator
// and the three tasks. Costs against hand computations, the state text against the reference's
// printed values, and the physical facts the simulator must get right.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>

#include "mops/plan_evaluation.hpp"
#include "mops/prompt.hpp"
#include "mops/push/costs.hpp"
#include "mops/push/outcome.hpp"
#include "mops/push/scene.hpp"
#include "mops/push/skill.hpp"
#include "mops/push/task.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

template <class I>
PluginPtr<I> Make(const std::string& name, const std::string& yaml = "{}") {
  const ConfigNode options = ParseYaml(yaml, "test");
  return BuiltinRegistry().Create<I>(name, &options, OptionsContext{});
}

std::vector<Eigen::Vector2d> ReferenceBlocks() {
  return {{0.026043, 0.117022}, {-0.045289, 0.456866}, {-0.297169, 0.022941},
          {0.102449, 0.445512}, {-0.217976, 0.295056}, {0.234793, 0.075521}};
}

double Yaw(const Pose& p) { return std::atan2(p.R(1, 0), p.R(0, 0)); }

TEST(PushCosts, UntouchedScenesCostWhatTheReferenceSays) {
  // §3.2: circle 39.45, line 298.96 (the reference's y = m x + b fit); recomputed with numpy:
  // 39.453637993690734, 298.9599746897465, and 278.8415289432796 for the principal-direction fit.
  EXPECT_NEAR(push::CircleCost(ReferenceBlocks()).total, 39.453637993690734, 1e-9);
  EXPECT_NEAR(push::LineCost(ReferenceBlocks(), push::LineFit::kOls).total, 298.9599746897465, 1e-9);
  EXPECT_NEAR(push::LineCost(ReferenceBlocks()).total, 278.8415289432796, 1e-9);
}

TEST(PushCosts, PerfectArrangementsCostNothingAndAVerticalLineIsALine) {
  std::vector<Eigen::Vector2d> hexagon, vertical, horizontal;
  for (int k = 0; k < 6; ++k) {
    const double a = k * std::numbers::pi / 3;
    hexagon.emplace_back(0.1 + 0.2 * std::cos(a), 0.3 + 0.2 * std::sin(a));
    vertical.emplace_back(0.05, 0.1 * k);
    horizontal.emplace_back(0.07 * k, 0.2);
  }
  EXPECT_NEAR(push::CircleCost(hexagon).total, 0, 1e-12);
  EXPECT_NEAR(push::LineCost(horizontal).total, 0, 1e-12);
  EXPECT_NEAR(push::LineCost(horizontal, push::LineFit::kOls).total, 0, 1e-12);
  EXPECT_NEAR(push::LineCost(vertical).total, 0, 1e-12);
  EXPECT_THROW(push::LineCost(vertical, push::LineFit::kOls), Error);
  // One block 1 cm off a line of six (numpy: 0.07936574547665305 with y = m x + b, 0.0793326866242703
  // with the principal direction).
  std::vector<Eigen::Vector2d> bent = horizontal;
  bent[0].y() += 0.01;
  EXPECT_NEAR(push::LineCost(bent, push::LineFit::kOls).total, 0.07936574547665305, 1e-12);
  EXPECT_NEAR(push::LineCost(bent).total, 0.0793326866242703, 1e-12);
}

TEST(PushCosts, WallCostByHandAndTheReferencesMisplacedFour) {
  push::WallState s;
  s.block = {0.35, 0.12, 0.7};
  s.target = {0.4, 0.1, 0.7};
  s.gripper = {0.28, 0.11, 0.685};
  s.wall = {0, 0.4, 0.8};
  s.initial = {-0.3, 0.3, 0.7};
  // numpy: 2 (4 |pb - pt|)^2 + 0.01 (-ln |pw - pb|_xy) + 0.01 (-ln |pb - p0|) + 0.7 (4 |pb - pg|)^2 - 0.2 |pw - pg|
  EXPECT_NEAR(push::WallCost(s).total, 0.07944399668294441, 1e-12);
  EXPECT_NEAR(push::WallCost(s, /*reference_compat=*/true).total, 3.4207539966829454, 1e-12);
}

TEST(PushCosts, EachTasksScaleIsItsSceneUntouched) {
  // MaxError (the normalised performance's scale) is what an empty plan scores: the scene as it was.
  for (const auto& [task_name, env_name] : {std::pair<std::string, std::string>{"push_circle", "push"},
                                            {"push_line", "push"}, {"push_wall", "push_wall"}}) {
    auto task = Make<Task>(task_name);
    auto env = Make<Environment>(env_name);
    auto aula = Make<TrajectorySolver>("aula");
    auto sim = Make<Simulator>("kinematic");
    const PlanEvaluation e = EvaluatePlan(PlanPipeline{*env, *aula, *sim, *task}, {}, env->InitialScene(), 1e10);
    EXPECT_EQ(task->MaxError(), e.cost.total) << task_name;
    EXPECT_EQ(NormalisedPerformance(e.cost.total, task->MaxError()), 0) << task_name;
    EXPECT_GT(NormalisedPerformance(task->SuccessTarget(), task->MaxError()), 0.8) << task_name;
  }
  EXPECT_NEAR(Make<Task>("push_circle")->MaxError(), 39.453637993690734, 1e-9);
  EXPECT_NEAR(Make<Task>("push_line")->MaxError(), 278.8415289432796, 1e-9);
}

TEST(PushScene, TheStateTextIsTheReferencesFacts) {
  const push::PushScene blocks = push::BuildScene(push::SceneKind::kBlocks, /*reference_compat=*/true);
  const std::string text = push::StateText(push::ProgramFrames(blocks.frames, blocks.scene.bodies()));
  // §3.2's printed positions, sizes [sx, sy, sz, r] and colour bytes (numpy rounding: 0.075 -> 0.08).
  for (const char* part :
       {"PushState(frames=[Frame(name='block0', x_pos=0.03, y_pos=0.12, z_pos=0.7, x_rot=0.0, y_rot=0.0, z_rot=0.0, "
        "size=[0.08, 0.07, 0.06, 0.0], color=[229, 229, 0])",
        "Frame(name='block1', x_pos=-0.05, y_pos=0.46, z_pos=0.7", "size=[0.07, 0.08, 0.06, 0.0], color=[242, 229, 0]",
        "Frame(name='block2', x_pos=-0.3, y_pos=0.02", "color=[255, 0, 0]", "Frame(name='block3', x_pos=0.1, y_pos=0.45",
        "size=[0.05, 0.06, 0.05, 0.0], color=[0, 178, 51]", "Frame(name='block4', x_pos=-0.22, y_pos=0.3",
        "size=[0.09, 0.06, 0.06, 0.0], color=[255, 204, 0]", "Frame(name='block5', x_pos=0.23, y_pos=0.08"}) {
    EXPECT_NE(text.find(part), std::string::npos) << part << "\n" << text;
  }
  EXPECT_EQ(text.find("table"), std::string::npos) << "only the blocks are listed";
  // Resting on the table (not compat): z is the table top plus half the height.
  const push::PushScene resting = push::BuildScene(push::SceneKind::kBlocks, false);
  EXPECT_DOUBLE_EQ(resting.scene.body("block3").pose.p.z(), 0.675);
  // §3.3: the red block turned +90 degrees (1.57), the transparent target at 1.2 pi (-2.51), the wall.
  const push::PushScene wall = push::BuildScene(push::SceneKind::kWall, false);
  std::vector<Body> all = wall.scene.bodies();
  all.insert(all.end(), wall.markers.begin(), wall.markers.end());
  const std::string w = push::StateText(push::ProgramFrames(wall.frames, all));
  for (const char* part : {"Frame(name='big_red_block', x_pos=-0.3, y_pos=0.3, z_pos=0.7, x_rot=0.0, y_rot=0.0, z_rot=1.57",
                           "Frame(name='target_pose', x_pos=0.4, y_pos=0.1, z_pos=0.7, x_rot=0.0, y_rot=0.0, z_rot=-2.51",
                           "color=[0, 255, 0, 25]", "Frame(name='wall', x_pos=0.0, y_pos=0.4, z_pos=0.8"}) {
    EXPECT_NE(w.find(part), std::string::npos) << part << "\n" << w;
  }
}

TEST(PushEnvironment, MalformedPushesAreNamed) {
  auto env = Make<Environment>("push");
  const Scene& scene = env->InitialScene();
  CompileResult r = env->Compile({{"push_motion", {0.1, 0.2, 0.1, 0.2}}}, scene);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "action 0 ('push_motion'): the start and the end of a push are the same point: a push needs a direction");
  r = env->Compile({{"push_motion", {0.1, 0.2, 0.3, 0.2}}, {"push_motion", {0.1, 0.2, 0.3}}}, scene);
  EXPECT_EQ(r.error, "action 1 ('push_motion') needs 4 numbers [start_x, start_y, end_x, end_y], got 3");
  r = env->Compile({{"push_motion", {0.1, std::string("x"), 0.3, 0.2}}}, scene);
  EXPECT_EQ(r.error, "action 0 ('push_motion'): start_y is not a number");
  r = env->Compile({{"push_and_pray", {0.1, 0.2}}}, scene);
  EXPECT_NE(r.error.find("action 0 ('push_and_pray') is not a skill"), std::string::npos) << r.error;
}

TEST(PushEnvironment, MalformedPicksAndPlacementsAreNamed) {
  auto env = Make<Environment>("push");
  const Scene& scene = env->InitialScene();
  const ActionParam none;
  const std::string b0 = "block0";
  auto error = [&](const std::vector<Action>& plan) { return env->Compile(plan, scene).error; };
  EXPECT_EQ(error({{"place_sr", {0.1, 0.2, none, none, none}}}),
            "action 0 ('place_sr'): nothing is picked; call Action(\"pick\", [frame_name, pick_axis]) first");
  EXPECT_EQ(error({{"pick", {b0, none}}, {"push_motion", {0.1, 0.2, 0.3, 0.2}}}),
            "action 1 ('push_motion'): the pick of 'block0' (action 0) is pending; place it with place_sr before pushing");
  EXPECT_EQ(error({{"pick", {b0, none}}, {"pick", {std::string("block1"), none}}}),
            "action 1 ('pick'): the pick of 'block0' (action 0) is pending; place it with place_sr before the next pick");
  EXPECT_EQ(error({{"pick", {std::string("table"), none}}}),
            "action 0 ('pick'): 'table' is not a body that can be picked; bodies: block0, block1, block2, block3, block4, block5");
  EXPECT_EQ(error({{"pick", {std::string("blok0"), none}}}).substr(0, 40), "action 0 ('pick'): 'blok0' is not a body");
  EXPECT_NE(error({{"pick", {b0, std::string("z")}}}).find("pick axis 'z' is not offered"), std::string::npos);
  EXPECT_EQ(error({{"pick", {b0, 1.0}}}), "action 0 ('pick'): pick_axis must be None, 'x' or 'y'");
  EXPECT_EQ(error({{"pick", {0.5, none}}}), "action 0 ('pick'): frame_name must be a string (a block's name, e.g. 'block0')");
  EXPECT_EQ(error({{"pick", {b0, none}}, {"place_sr", {0.1, 0.2}}}),
            "action 1 ('place_sr') needs 5 parameters [x, y, z, rotated, yaw] (z, rotated and yaw may be None), got 2");
  EXPECT_EQ(error({{"pick", {b0, none}}, {"place_sr", {0.1, none, none, none, none}}}),
            "action 1 ('place_sr'): y must be a number within 5 m");
  EXPECT_EQ(error({{"pick", {b0, none}}, {"place_sr", {0.1, 0.2, none, 1.0, none}}}),
            "action 1 ('place_sr'): rotated must be True, False or None");
  EXPECT_EQ(error({{"pick", {b0, none}}, {"place_sr", {0.1, 0.2, none, true, std::string("north")}}}),
            "action 1 ('place_sr'): yaw must be a number (radians) or None");
  const CompileResult ok = env->Compile({{"pick", {b0, none}}, {"place_sr", {0.1, 0.2, none, false, 0.3}}}, scene);
  ASSERT_TRUE(ok.ok) << ok.error;
  ASSERT_EQ(ok.segments.size(), 3u) << "reach, carry, release";
  EXPECT_FALSE(ok.segments[0].grasps.at(0).carried);
  EXPECT_TRUE(ok.segments[1].grasps.at(0).carried);
  EXPECT_FALSE(ok.segments[2].grasps.at(0).carried);
}

TEST(PushSkill, PlacementsFollowTheReferencesAxisRules) {
  Body b;
  b.name = "b";
  b.size = {0.06, 0.05, 0.04};
  b.pose.p = {0.1, 0.3, 0.67};
  b.pose.R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  push::Placement on_table{0.2, 0.25, std::nullopt, false, std::nullopt};
  Pose p = push::PlacePose(b, 0, on_table);
  EXPECT_NEAR((p.p - Eigen::Vector3d(0.2, 0.25, 0.65 + 0.02 + 0.001)).norm(), 0, 1e-12) << "on the table";
  EXPECT_NEAR((p.R - b.pose.R).norm(), 0, 1e-12) << "no yaw: the heading is kept";
  // A yaw sets the body's y axis to (cos psi, -sin psi, 0), psi = yaw + pi/2.
  push::Placement turned = on_table;
  turned.yaw = 0.3;
  p = push::PlacePose(b, 0, turned);
  const double psi = 0.3 + std::numbers::pi / 2;
  EXPECT_NEAR((p.R.col(1) - Eigen::Vector3d(std::cos(psi), -std::sin(psi), 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(p.R.determinant(), 1, 1e-12);
  // rotated: pick axis x puts the y axis up (resting on its 5 cm side), pick axis y the x axis.
  push::Placement rotated = on_table;
  rotated.rotated = true;
  p = push::PlacePose(b, 0, rotated);
  EXPECT_NEAR(p.R(2, 1), 1, 1e-12);
  EXPECT_NEAR(p.p.z(), 0.65 + 0.025 + 0.001, 1e-12);
  p = push::PlacePose(b, 1, rotated);
  EXPECT_NEAR(p.R(2, 0), 1, 1e-12);
  EXPECT_NEAR(p.R.determinant(), 1, 1e-12);
  push::Placement high = on_table;
  high.z = 0.1;  // below the table top: above it
  EXPECT_NEAR(push::PlacePose(b, 0, high).p.z(), 0.75, 1e-12);
  high.z = 0.8;
  EXPECT_NEAR(push::PlacePose(b, 0, high).p.z(), 0.8, 1e-12);
  // The grasp: fingertips at the centre, the hand down, the finger axis along the pick axis.
  const Pose g = push::GraspPose(b, 1, Eigen::Vector3d::UnitX());
  EXPECT_NEAR((g.p - b.pose.p).norm(), 0, 1e-12);
  EXPECT_NEAR(g.R(2, 2), -1, 1e-12);
  EXPECT_NEAR(std::abs(g.R.col(1).dot(b.pose.R.col(1))), 1, 1e-12);
  Body wide = b;
  wide.size.x() = 0.1;
  EXPECT_THROW(push::GraspPose(wide, 0, Eigen::Vector3d::UnitX()), UsageError);
}

// A scene with the robot, the table and one block of the six (the others removed).
Scene OneBlock(const std::string& name, Eigen::Vector2d xy = Eigen::Vector2d::Constant(NAN)) {
  auto env = Make<Environment>("push");
  Scene scene = env->InitialScene();
  auto& bodies = scene.mutable_bodies();
  bodies.erase(std::remove_if(bodies.begin(), bodies.end(), [&](const Body& b) { return b.name != "table" && b.name != name; }),
               bodies.end());
  if (xy.allFinite()) bodies.back().pose.p.head<2>() = xy;
  return scene;
}

struct Pushed {
  PlanEvaluation e;
  const push::PushOutcome& outcome() const { return dynamic_cast<const push::PushOutcome&>(*e.outcome); }
  const push::BodyState& body(const std::string& name) const { return *outcome().Find(name); }
};

// A task that scores where the first movable body ended (the physical tests read the outcome).
class WhereItWent final : public push::OutcomeTask {
 public:
  WhereItWent() : OutcomeTask(1000) {}
  std::string Goal() const override { return ""; }
  double SuccessTarget() const override { return 0; }

 protected:
  void ScoreOutcome(const push::PushOutcome& outcome, CostReport* report) const override {
    const std::vector<Eigen::Vector2d> p = outcome.MovableXy();
    report->total = p.empty() ? 0 : p[0].x() + 10 * p[0].y();
  }
};

Pushed Push(const Scene& scene, const std::vector<Action>& plan, const std::string& env_options = "{}",
            const std::string& sim_options = "{}") {
  auto env = Make<Environment>("push", env_options);
  auto aula = Make<TrajectorySolver>("aula");
  auto sim = Make<Simulator>("mujoco", sim_options);
  WhereItWent task;
  Pushed p;
  p.e = EvaluatePlan(PlanPipeline{*env, *aula, *sim, task}, plan, scene, 1e10);
  return p;
}

TEST(MujocoPush, ACentredPushCarriesTheBlockAlongTheLine) {
  // What holds: the block goes with the hand, stays upright, ends near the line, and the servoed arm
  // follows the plan. What does not (yet): it turns on the way (a point pusher is unstable, and the
  // tilted hand's palm touches the block during the descent; see environments/push/README.md).
  const Scene scene = OneBlock("block5", {0.1, 0.15});  // 6 x 6 cm, 40 g
  const Pushed p = Push(scene, {{"push_motion", {0.1, 0.05, 0.1, 0.3}}});
  ASSERT_TRUE(p.e.error.empty()) << p.e.error;
  const push::BodyState& b = p.body("block5");
  EXPECT_GT(b.pose.p.y() - 0.15, 0.08) << "the block went with the hand";
  EXPECT_NEAR(b.pose.p.x(), 0.1, 0.06) << "near the line";
  EXPECT_GT(b.pose.R(2, 2), 0.99) << "upright";
  EXPECT_LT(p.e.rollout.max_tracking_error, 0.05) << "the servoed arm follows the plan";
  const FrameTrace* tip = p.e.rollout.Trace("panda_tcp");
  ASSERT_NE(tip, nullptr);
  double deviation = 0;  // of the executed fingertips from the push line
  for (std::size_t t = 16; t < tip->poses.size(); ++t) deviation = std::max(deviation, std::abs(tip->poses[t].p.x() - 0.1));
  EXPECT_LT(deviation, 0.002);
}

TEST(PushEnvironment, AnInverseKinematicsGuessLetsTheHandBeHeldDown) {
  // With `ik_guess` the solve starts from the hand pointing down over the start: the hard 20-degree
  // limit on the hand's tilt (`down_tolerance`), which stalls aula from the repeated start, converges.
  const Scene scene = OneBlock("block5", {0.1, 0.15});
  auto env = Make<Environment>("push", "{ik_guess: true, down_tolerance: 0.94}");
  auto aula = Make<TrajectorySolver>("aula");
  CompileResult c = env->Compile({{"push_motion", {0.1, 0.05, 0.1, 0.3}}}, scene);
  ASSERT_TRUE(c.ok) << c.error;
  TrajectoryProblem& problem = c.segments[0].problem;
  problem.set_q_start(scene.q());
  const SolveResult r = aula->Solve(problem);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  const int tcp = scene.robot().LinkIndex("panda_tcp");
  for (int t = 12; t < r.trajectory.steps; ++t) {  // from the descent on
    const Pose hand = scene.base() * scene.robot().LinkPose(r.trajectory.row(t), tcp);
    EXPECT_GT(-hand.R(2, 2), 0.94 - 1e-3) << "step " << t;
  }
}

TEST(MujocoPush, AnOffCentrePushTurnsTheBlockAwayFromTheContactSide) {
  // Pushing along +y 12 mm right of the centre turns the block counter-clockwise (positive yaw), and
  // the mirror push turns it the other way by about as much.
  const Scene scene = OneBlock("block5", {0.1, 0.15});
  const Pushed right = Push(scene, {{"push_motion", {0.112, 0.05, 0.112, 0.3}}});
  const Pushed left = Push(scene, {{"push_motion", {0.088, 0.05, 0.088, 0.3}}});
  ASSERT_TRUE(right.e.error.empty() && left.e.error.empty()) << right.e.error << left.e.error;
  const double yr = Yaw(right.body("block5").pose) * 180 / std::numbers::pi;
  const double yl = Yaw(left.body("block5").pose) * 180 / std::numbers::pi;
  EXPECT_GT(yr, 10) << yr;
  EXPECT_LT(yl, -10) << yl;
}

TEST(MujocoPush, APushThatMissesLeavesTheBlockExactlyWhereItWas) {
  const Scene scene = OneBlock("block5", {0.1, 0.15});
  const Pushed p = Push(scene, {{"push_motion", {-0.15, 0.05, -0.15, 0.3}}});
  ASSERT_TRUE(p.e.error.empty()) << p.e.error;
  const Pose& start = scene.body("block5").pose;
  const Pose& end = p.body("block5").pose;
  EXPECT_EQ(start.p, end.p) << "unreachable bodies are frozen, not simulated";
  EXPECT_EQ(start.R, end.R);
}

TEST(MujocoPush, PickAndPlaceCarriesABlockWhereTheProgramSays) {
  // Reached from above, welded to the fingertips during the carry, let go: block0 ends on the table
  // at (0, 0.35), upright, with the yaw's heading; block1 is put on block3 (a stack that stands);
  // the blocks nothing touched stay where they were.
  const Scene scene = Make<Environment>("push")->InitialScene();  // a copy: the environment is a temporary
  const ActionParam none;
  const double b3x = scene.body("block3").pose.p.x(), b3y = scene.body("block3").pose.p.y();
  const Pushed p = Push(scene, {{"pick", {std::string("block0"), none}},
                                {"place_sr", {0.0, 0.35, none, false, 0.5}},
                                {"pick", {std::string("block1"), std::string("x")}},
                                {"place_sr", {b3x, b3y, 0.675 + 0.05, none, none}}});
  ASSERT_TRUE(p.e.error.empty()) << p.e.error;
  const push::BodyState& b0 = p.body("block0");
  EXPECT_NEAR(b0.pose.p.x(), 0.0, 0.01);
  EXPECT_NEAR(b0.pose.p.y(), 0.35, 0.01);
  EXPECT_NEAR(b0.pose.p.z(), 0.65 + 0.059 / 2, 0.003) << "on the table";
  EXPECT_GT(b0.pose.R(2, 2), 0.999) << "upright";
  const double psi = 0.5 + std::numbers::pi / 2;  // its y axis along (cos psi, -sin psi, 0), up to the sign
  EXPECT_GT(std::abs(b0.pose.R.col(1).dot(Eigen::Vector3d(std::cos(psi), -std::sin(psi), 0))), 0.995);
  const push::BodyState& b1 = p.body("block1");
  EXPECT_NEAR(b1.pose.p.x(), b3x, 0.01);
  EXPECT_NEAR(b1.pose.p.y(), b3y, 0.01);
  EXPECT_NEAR(b1.pose.p.z(), 0.65 + 0.05 + 0.059 / 2, 0.004) << "resting on block3";
  for (const char* still : {"block2", "block4", "block5"}) {
    EXPECT_LT((p.body(still).pose.p - scene.body(still).pose.p).norm(), 1e-3) << still;
  }
}

TEST(PushPipeline, GraspsRunKinematicallyAndASimulatorWithoutThemSaysSo) {
  // The kinematic simulator carries the block exactly; quasistatic does not model grasps and fails
  // the plan with a message naming the body; a block too wide for the gripper is infeasible.
  auto env = Make<Environment>("push");
  auto aula = Make<TrajectorySolver>("aula");
  WhereItWent task;
  const Scene& scene = env->InitialScene();
  const ActionParam none;
  const std::vector<Action> plan = {{"pick", {std::string("block5"), none}}, {"place_sr", {0.2, 0.3, none, none, none}}};
  auto kinematic = Make<Simulator>("kinematic");
  const PlanEvaluation k = EvaluatePlan(PlanPipeline{*env, *aula, *kinematic, task}, plan, scene, 1e10);
  ASSERT_TRUE(k.error.empty()) << k.error;
  const push::BodyState* b5 = dynamic_cast<const push::PushOutcome&>(*k.outcome).Find("block5");
  EXPECT_NEAR((b5->pose.p.head<2>() - Eigen::Vector2d(0.2, 0.3)).norm(), 0, 2e-3);
  auto quasistatic = Make<Simulator>("quasistatic");
  const PlanEvaluation q = EvaluatePlan(PlanPipeline{*env, *aula, *quasistatic, task}, plan, scene, 1e10);
  EXPECT_EQ(q.error, "action 1 ('place_sr'), motion 1 of 3: the simulator returned failed (this simulator does not "
                     "simulate grasps (body 'block5' is held by 'panda_tcp'))");
  auto wall = Make<Environment>("push_wall");
  const PlanEvaluation w = EvaluatePlan(PlanPipeline{*wall, *aula, *kinematic, task},
                                        {{"pick", {std::string("big_red_block"), none}}, {"place_sr", {0.2, 0.3, none, none, none}}},
                                        wall->InitialScene(), 1e10);
  EXPECT_NE(w.error.find("action 1 ('place_sr'), motion 1 of 3: cannot grasp 'big_red_block' along its y axis: it is 0.2 m"),
            std::string::npos) << w.error;
  EXPECT_GE(w.cost.total, 1000) << "infeasible: the task's penalty";
}

// Largest depth of one box's corners inside another (0 when apart).
double Penetration(const push::BodyState& a, const push::BodyState& b) {
  double depth = 0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1 ? 0.5 : -0.5) * a.size.x(), (k & 2 ? 0.5 : -0.5) * a.size.y(),
                                 (k & 4 ? 0.5 : -0.5) * a.size.z());
    const Eigen::Vector3d in_b = b.pose.Inverse() * (a.pose * corner);
    depth = std::max(depth, -PointBoxSignedDistance(in_b, b.size / 2, nullptr));
  }
  return depth;
}

TEST(MujocoPush, APushedBlockStopsAgainstAnotherWithoutPenetration) {
  auto env = Make<Environment>("push");
  Scene scene = env->InitialScene();
  auto& bodies = scene.mutable_bodies();
  bodies.erase(std::remove_if(bodies.begin(), bodies.end(),
                              [](const Body& b) { return b.name != "table" && b.name != "block2" && b.name != "block5"; }),
               bodies.end());
  scene.mutable_bodies()[1].pose.p.head<2>() = Eigen::Vector2d(0.1, 0.15);  // block2 (20 g)
  scene.mutable_bodies()[2].pose.p.head<2>() = Eigen::Vector2d(0.1, 0.28);  // block5 (40 g), 7 cm gap
  // A fast push (0.45 m in 0.5 s: 0.9 m/s) drives block2 into block5: no tunnelling, no overlap.
  const Pushed p = Push(scene, {{"push_motion", {0.1, 0.05, 0.1, 0.5}}}, "{push_steps: 8}");
  ASSERT_TRUE(p.e.error.empty()) << p.e.error;
  const push::BodyState& a = p.body("block2");
  const push::BodyState& b = p.body("block5");
  EXPECT_GT(b.pose.p.y(), 0.3) << "block5 was pushed on by block2";
  EXPECT_LT(a.pose.p.y(), b.pose.p.y()) << "block2 did not pass through block5";
  EXPECT_LT(Penetration(a, b), 0.001);
  EXPECT_LT(Penetration(b, a), 0.001);
}

TEST(MujocoPush, ABlockOnTheTableHoldsUpToItsFrictionAngle) {
  // Block-table friction is 0.55 (the reference's effective PhysX value): on the table tilted below
  // atan(0.55) = 28.8 degrees a block stays, above it it slides.
  auto slide = [](double degrees) {
    Scene scene = OneBlock("block5");
    Body& table = scene.mutable_bodies()[0];
    Body& block = scene.mutable_bodies()[1];
    const double a = degrees * std::numbers::pi / 180;
    table.pose.R = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
    block.pose.R = table.pose.R;
    block.pose.p = table.pose.p + table.pose.R * Eigen::Vector3d(0.2, 0.3, 0.03);
    Trajectory still;
    still.steps = 20;
    still.dofs = 7;
    still.dt = 0.05;
    for (int t = 0; t < still.steps; ++t) still.q.insert(still.q.end(), scene.q().data(), scene.q().data() + 7);
    auto sim = Make<Simulator>("mujoco", "{settle_time: 0, freeze_unreachable: false}");
    const Rollout r = sim->Simulate(scene, still, Observation{});
    EXPECT_EQ(r.status, SimulationStatus::kOk) << r.message;
    return (r.bodies[1].pose.p - block.pose.p).norm();
  };
  EXPECT_LT(slide(24), 0.003);
  EXPECT_GT(slide(34), 0.05);
}

TEST(MujocoPush, ResultsAreIdenticalWhateverRunsAlongside) {
  const Scene scene = OneBlock("block5", {0.1, 0.15});
  const std::vector<Action> plan = {{"push_motion", {0.11, 0.05, 0.09, 0.3}}, {"push_motion", {0.3, 0.2, 0.05, 0.2}}};
  const double alone = Push(scene, plan).e.cost.total;
  double parallel[2] = {0, 0};
  std::thread other([&] { parallel[1] = Push(scene, plan).e.cost.total; });
  parallel[0] = Push(scene, plan).e.cost.total;
  other.join();
  EXPECT_EQ(alone, parallel[0]);
  EXPECT_EQ(alone, parallel[1]);
}

// The authors' recorded programs (shared/reference/llm-outputs) run unchanged.
std::string Recorded(const std::string& file) {
  std::ifstream in(std::string(MOPS_SHARED_DIR) + "/reference/llm-outputs/" + file);
  std::stringstream s;
  s << in.rdbuf();
  return *ExtractCode(s.str());
}

TEST(PushPipeline, TheRecordedProgramsRunUnchanged) {
  for (const auto& [file, task, actions] : std::vector<std::tuple<std::string, std::string, std::size_t>>{
           {"mops_push_line.txt", "push_line", 6}, {"mops_push_circle.txt", "push_circle", 5}}) {
    auto env = Make<Environment>("push");
    ProgramSpec spec;
    spec.code = Recorded(file);
    spec.state = env->ProgramStateOf(env->InitialScene());
    spec.skills = env->SkillNames();
    Program::LoadResult loaded = Program::Load(spec);
    ASSERT_FALSE(loaded.error) << file << ": " << loaded.error.message;
    const ProgramParameters p = loaded.program->InitialGuess();
    ASSERT_FALSE(p.error) << file << ": " << p.error.message;
    const PlanResult plan = loaded.program->Plan(p.x0, ParamPassing::kPositional);
    ASSERT_FALSE(plan.error) << file << ": " << plan.error.message;
    // The circle program leaves out the last frame (it takes it for the table): block5 is never pushed.
    EXPECT_EQ(plan.actions.size(), actions) << file;
    auto aula = Make<TrajectorySolver>("aula");
    auto sim = Make<Simulator>("mujoco");
    auto t = Make<Task>(task);
    const PlanEvaluation e = EvaluatePlan(PlanPipeline{*env, *aula, *sim, *t}, plan.actions, env->InitialScene(), 1e10);
    EXPECT_TRUE(e.compile.ok) << e.compile.error;
    EXPECT_TRUE(std::isfinite(e.cost.total));
  }
}

TEST(PushPrompts, EveryExampleRunsAndEveryStyleAssembles) {
  auto env = Make<Environment>("push");
  const PromptTemplates t = PromptTemplates::Load(env->PromptDirectory());
  EXPECT_EQ(t.Styles(), (std::vector<std::string>{"cap", "mops", "proc3s"}));
  ProgramState state;  // the examples' scene: one green block
  state.class_name = "PushState";
  ProgramFrame f;
  f.name = "green_block";
  f.x_pos = 0.1;
  f.y_pos = 0.25;
  f.z_pos = 0.68;
  f.size = {0.06, 0.06, 0.06, 0.0};
  f.color = {0, 178, 51};
  state.frames = {f};
  for (const std::string& style : t.Styles()) {
    const Conversation c = t.Initial(style, env->StateText(env->InitialScene()), "push the blocks");
    EXPECT_NE(c[0].content.find("Action(\"push_motion\", [start_x, start_y, end_x, end_y])"), std::string::npos);
    EXPECT_NE(c[0].content.find("z = 0.65"), std::string::npos) << "the table top as it is";
    for (const auto& example : t.Examples(style)) {
      ProgramSpec spec;
      spec.code = *ExtractCode(example.assistant);
      spec.state = state;
      spec.skills = env->SkillNames();
      Program::LoadResult r = Program::Load(spec);
      ASSERT_FALSE(r.error) << style << ": " << r.error.message;
      ProgramParameters p;
      ParamPassing passing = ParamPassing::kNone;
      if (style == "mops") {
        p = r.program->InitialGuess();
        passing = ParamPassing::kPositional;
      } else if (style == "proc3s") {
        p = r.program->Domain();
        passing = ParamPassing::kKeyword;
      }
      ASSERT_FALSE(p.error) << style << ": " << p.error.message;
      const PlanResult plan = r.program->Plan(p.x0, passing);
      ASSERT_FALSE(plan.error) << style << ": " << plan.error.message;
      ASSERT_EQ(plan.actions.size(), 1u) << style;
      // The push runs from behind the block (0.1, 0.25) towards the goal (-0.1, 0.35).
      const double sx = std::get<double>(plan.actions[0].params[0]), ex = std::get<double>(plan.actions[0].params[2]);
      EXPECT_GT(sx, 0.1) << style;
      EXPECT_LT(ex, -0.05) << style;
      EXPECT_TRUE(env->Compile(plan.actions, env->InitialScene()).ok) << style;
    }
  }
}

TEST(PushPipeline, TasksBelongToThePushEnvironment) {
  for (const char* task : {"push_circle", "push_line"}) {
    EXPECT_EQ(BuiltinRegistry().Find(PluginKind::kTask, task).info->environment, "push");
  }
  EXPECT_EQ(BuiltinRegistry().Find(PluginKind::kTask, "push_wall").info->environment, "push_wall");
  // The wall task names the scene it needs when given another.
  auto env = Make<Environment>("push");
  auto wall = Make<Task>("push_wall");
  const auto outcome = env->Interpret(env->InitialScene(), PlanExecution{}, Rollout{});
  try {
    wall->Cost(*outcome);
    FAIL() << "push_wall scored the blocks scene";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("push_wall environment"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mops
