// One evaluation of a drawing plan through the real plugins: draw environment, aula, kinematic
// simulator, star task.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mops/plan_evaluation.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

std::vector<Action> StarPlan() {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 5; ++i) {
    const double outer = i * 2 * std::numbers::pi / 5 - std::numbers::pi / 2;
    p.emplace_back(0.32 + 0.2 * std::cos(outer), 0.24 + 0.2 * std::sin(outer));
    p.emplace_back(0.32 + 0.1 * std::cos(outer + std::numbers::pi / 5), 0.24 + 0.1 * std::sin(outer + std::numbers::pi / 5));
  }
  std::vector<Action> plan;
  for (int i = 0; i < 10; ++i) {
    plan.push_back(Action{"draw_line", {p[i].x(), p[i].y(), p[(i + 1) % 10].x(), p[(i + 1) % 10].y()}});
  }
  return plan;
}

template <class I>
PluginPtr<I> Make(const std::string& name, const std::string& yaml = "{}") {
  const ConfigNode options = ParseYaml(yaml, "test");
  return BuiltinRegistry().Create<I>(name, &options, OptionsContext{});
}

TEST(DrawPipeline, TheRecordedStarScoresAsTheReferenceSaysAndIsReallyDrawn) {
  auto env = Make<Environment>("draw");
  auto aula = Make<TrajectorySolver>("aula");
  auto commanded = Make<Simulator>("kinematic", "{stroke_source: commanded}");
  auto executed = Make<Simulator>("kinematic");
  auto star = Make<Task>("star");
  const std::vector<Action> plan = StarPlan();
  const PlanEvaluation c = EvaluatePlan(*env, *aula, *commanded, *star, plan, env->InitialScene(), 1e10);
  ASSERT_TRUE(c.error.empty()) << c.error;
  EXPECT_NEAR(c.cost.total, 41.58, 0.01);  // the reference's figure (§2.4), commanded mode
  const PlanEvaluation e = EvaluatePlan(*env, *aula, *executed, *star, plan, env->InitialScene(), 1e10);
  ASSERT_TRUE(e.error.empty()) << e.error;
  ASSERT_EQ(e.rollout.strokes.size(), 10u) << "the pen must touch the board once per line";
  double gap = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(e.rollout.strokes[i].action, static_cast<int>(i));
    gap = std::max(gap, (e.rollout.strokes[i].pixel_start - c.rollout.strokes[i].pixel_start).norm());
    gap = std::max(gap, (e.rollout.strokes[i].pixel_vector - c.rollout.strokes[i].pixel_vector).norm());
  }
  EXPECT_LT(gap, 0.01) << "executed strokes lie within 0.01 px of the commanded ones";
  EXPECT_LT(std::abs(e.cost.total - c.cost.total), 0.01);  // so a perfect plan scores below its target
}

TEST(DrawPipeline, OutOfBoardAndMalformedActionsAreNamed) {
  auto env = Make<Environment>("draw");
  std::vector<Action> plan = StarPlan();
  plan[3].params[2] = 0.71;
  CompileResult r = env->Compile(plan, env->InitialScene());
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "action 3 ('draw_line'): x1 = 0.71 is outside the board (0 < x < 0.64)");
  plan = StarPlan();
  plan[1].params.pop_back();
  EXPECT_EQ(env->Compile(plan, env->InitialScene()).error, "action 1 ('draw_line') needs 4 numbers [x0, y0, x1, y1], got 3");
  plan = StarPlan();
  plan[0].name = "draw_circle";
  EXPECT_NE(env->Compile(plan, env->InitialScene()).error.find("action 0 ('draw_circle') is not a skill"), std::string::npos);
}

TEST(DrawPipeline, TasksBelongToTheDrawEnvironment) {
  for (const char* task : {"star", "pentagon", "hash"}) {
    EXPECT_EQ(BuiltinRegistry().Find(PluginKind::kTask, task).info->environment, "draw");
  }
}

}  // namespace
}  // namespace mops
