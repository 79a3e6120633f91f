// One evaluation of a drawing plan through the real plugins: draw environment, aula, kinematic
// simulator, star task.
#include <gtest/gtest.h>

#include <cmath>

#include "mops/draw/outcome.hpp"
#include "mops/draw/skill.hpp"
#include "mops/plan_evaluation.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

std::vector<Action> StarPlan() {
  std::vector<Action> plan;
  for (const draw::DrawLine& l : draw::StarOutline(0.32, 0.24, 0.2, 0.1)) plan.push_back(Action{"draw_line", {l.x0, l.y0, l.x1, l.y1}});
  return plan;
}

template <class I>
PluginPtr<I> Make(const std::string& name, const std::string& yaml = "{}") {
  const ConfigNode options = ParseYaml(yaml, "test");
  return BuiltinRegistry().Create<I>(name, &options, OptionsContext{});
}

// The real plugins of one star evaluation: draw, aula, kinematic, star.
struct StarPipeline {
  PluginPtr<Environment> env = Make<Environment>("draw");
  PluginPtr<TrajectorySolver> aula = Make<TrajectorySolver>("aula");
  PluginPtr<Simulator> kinematic = Make<Simulator>("kinematic");
  PluginPtr<Task> star = Make<Task>("star");
  PlanPipeline pipeline{*env, *aula, *kinematic, *star};
};

TEST(DrawPipeline, TheRecordedStarScoresAsTheReferenceSaysAndIsReallyDrawn) {
  auto env = Make<Environment>("draw");
  auto env_commanded = Make<Environment>("draw", "{stroke_source: commanded}");
  auto aula = Make<TrajectorySolver>("aula");
  auto kinematic = Make<Simulator>("kinematic");
  auto star = Make<Task>("star");
  const std::vector<Action> plan = StarPlan();
  const PlanEvaluation c = EvaluatePlan(PlanPipeline{*env_commanded, *aula, *kinematic, *star}, plan,
                                        env->InitialScene(), 1e10);
  ASSERT_TRUE(c.error.empty()) << c.error;
  EXPECT_NEAR(c.cost.total, 41.58, 0.01);  // the reference's figure (§2.4), commanded mode
  const PlanEvaluation e = EvaluatePlan(PlanPipeline{*env, *aula, *kinematic, *star}, plan, env->InitialScene(), 1e10);
  ASSERT_TRUE(e.error.empty()) << e.error;
  const auto& executed = dynamic_cast<const draw::DrawOutcome&>(*e.outcome).strokes;
  const auto& commanded = dynamic_cast<const draw::DrawOutcome&>(*c.outcome).strokes;
  ASSERT_EQ(executed.size(), 10u) << "the pen must touch the board once per line";
  // The rollout is domain-free: the pen tip's trace, one per step, and its contacts with the board.
  ASSERT_NE(e.rollout.Trace("pen_tip"), nullptr);
  EXPECT_EQ(static_cast<int>(e.rollout.Trace("pen_tip")->poses.size()), e.trajectory.steps);
  EXPECT_EQ(e.rollout.contacts.size(), 10u) << "one contact interval per line, joined across segments";
  double gap = 0;
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(executed[i].action, static_cast<int>(i));
    gap = std::max(gap, (executed[i].pixel_start - commanded[i].pixel_start).norm());
    gap = std::max(gap, (executed[i].pixel_vector - commanded[i].pixel_vector).norm());
  }
  EXPECT_LT(gap, 0.01) << "executed strokes lie within 0.01 px of the commanded ones";
  EXPECT_LT(std::abs(e.cost.total - c.cost.total), 0.01);  // so a perfect plan scores below its target
}

// Warm starts through EvaluatePlan: a plan keeps one solution per segment; a nearby plan started
// from them needs fewer solver iterations and draws the same number of strokes; solutions over
// the pipeline's cap are not kept.
TEST(DrawPipeline, SegmentSolutionsWarmStartANearbyPlan) {
  const StarPipeline plugins;
  const PlanPipeline& pipeline = plugins.pipeline;
  const Environment* env = plugins.env.get();
  const PlanEvaluation base = EvaluatePlan(pipeline, StarPlan(), env->InitialScene(), 1e10);
  ASSERT_TRUE(base.error.empty()) << base.error;
  ASSERT_NE(base.solutions, nullptr);
  EXPECT_EQ(base.solutions->size(), base.compile.segments.size());

  std::vector<Action> nearby = StarPlan();
  for (Action& a : nearby) a.params[0] = std::get<double>(a.params[0]) + 0.004;
  const PlanEvaluation cold = EvaluatePlan(pipeline, nearby, env->InitialScene(), 1e10);
  const PlanEvaluation warm = EvaluatePlan(pipeline, nearby, env->InitialScene(), 1e10, {}, {base.solutions.get()});
  ASSERT_TRUE(cold.error.empty()) << cold.error;
  ASSERT_TRUE(warm.error.empty()) << warm.error;
  EXPECT_LT(warm.solve_iterations, 0.8 * cold.solve_iterations);
  EXPECT_EQ(dynamic_cast<const draw::DrawOutcome&>(*warm.outcome).strokes.size(), 10u);
  EXPECT_NEAR(warm.cost.total, cold.cost.total, 0.05 * cold.cost.total + 0.05);

  PlanPipeline capped = pipeline;
  capped.max_kept_solution_values = 100;
  EXPECT_EQ(EvaluatePlan(capped, StarPlan(), env->InitialScene(), 1e10).solutions, nullptr);
}

// Each segment starts from the warm solution whose problem is nearest its own (by signature), not
// from the first one given: a far plan's solutions listed first change nothing.
TEST(DrawPipeline, EachSegmentStartsFromTheNearestProblemsSolution) {
  const StarPipeline plugins;
  const PlanPipeline& pipeline = plugins.pipeline;
  const Environment* env = plugins.env.get();
  auto shifted = [](double dx) {
    std::vector<Action> plan = StarPlan();
    for (Action& a : plan) {
      a.params[0] = std::get<double>(a.params[0]) + dx;
      a.params[2] = std::get<double>(a.params[2]) + dx;
    }
    return plan;
  };
  const PlanEvaluation base = EvaluatePlan(pipeline, StarPlan(), env->InitialScene(), 1e10);
  const PlanEvaluation far = EvaluatePlan(pipeline, shifted(0.05), env->InitialScene(), 1e10);
  ASSERT_NE(base.solutions, nullptr);
  ASSERT_NE(far.solutions, nullptr);
  const std::vector<Action> nearby = shifted(0.003);
  const PlanEvaluation from_base = EvaluatePlan(pipeline, nearby, env->InitialScene(), 1e10, {}, {base.solutions.get()});
  const PlanEvaluation from_far = EvaluatePlan(pipeline, nearby, env->InitialScene(), 1e10, {}, {far.solutions.get()});
  const PlanEvaluation both =
      EvaluatePlan(pipeline, nearby, env->InitialScene(), 1e10, {}, {far.solutions.get(), base.solutions.get()});
  ASSERT_TRUE(both.error.empty()) << both.error;
  EXPECT_NE(from_far.solve_iterations, from_base.solve_iterations);
  EXPECT_EQ(both.solve_iterations, from_base.solve_iterations);
  EXPECT_EQ(both.cost.total, from_base.cost.total);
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
