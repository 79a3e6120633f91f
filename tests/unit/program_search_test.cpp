// The framework's building blocks of the LLM methods: the feedback builder and the settings the
// shared options make.
#include <gtest/gtest.h>

#include "mops/draw/outcome.hpp"
#include "mops/environment.hpp"
#include "mops/program_search.hpp"
#include "mops/run_record.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

TEST(BuildFeedback, ReportsTheBestEvaluationItsFailuresAndItsPicture) {
  const PluginPtr<Environment> env = testing::BuiltinRegistry().Create<Environment>("draw", nullptr, OptionsContext{});
  AttemptSummary a;
  a.number = 2;
  a.best_cost = 12.5;
  a.best_params = R"({"r": 0.1})";
  a.has_best = true;
  a.best.terms = {{"connectivity", 0.25}, {"size", 700}};
  a.best.note = "lines too short";
  a.best.error = "action 3 ('x'): the solver returned infeasible";
  auto drawing = std::make_shared<draw::DrawOutcome>();
  drawing->strokes.resize(1);
  drawing->strokes[0].pixel_start = {100, 100};
  drawing->strokes[0].pixel_vector = {50, 0};
  a.best.outcome = drawing;
  a.failure_kinds = {{"kBadReturn: gen_plan returned 3", 4}};
  testing::TempDir dir;
  const FeedbackInfo f = BuildFeedback(a, 1.0, *env, dir.path() / "picture.png");
  EXPECT_EQ(f.attempt, 2);
  EXPECT_EQ(f.cost, 12.5);
  EXPECT_EQ(f.target, 1.0);
  EXPECT_EQ(f.best_params, R"({"r": 0.1})");
  EXPECT_EQ(f.cost_terms, "connectivity 0.25, size 700; lines too short");
  EXPECT_EQ(f.errors, "action 3 ('x'): the solver returned infeasible; 4 evaluations: kBadReturn: gen_plan returned 3");
  EXPECT_EQ(f.final_state, "DrawState(frames=[])");
  ASSERT_EQ(f.images.size(), 1u);
  EXPECT_EQ(f.images[0].mime_type, "image/png");
  EXPECT_EQ(f.images[0].data_base64, Base64(ReadFile(dir.path() / "picture.png")));

  // No picture without an outcome, and nothing from an evaluation whose program failed.
  a.best.outcome.reset();
  a.has_best = false;
  const FeedbackInfo g = BuildFeedback(a, 1.0, *env, dir.path() / "none.png");
  EXPECT_TRUE(g.images.empty());
  EXPECT_EQ(g.cost_terms, "");
  EXPECT_EQ(g.errors, "4 evaluations: kBadReturn: gen_plan returned 3");
}

TEST(ProgramSearchOptions, MakeTheSettingsOfAMethod) {
  ProgramSearchOptions o;
  o.budget = 77;
  o.max_feedbacks = 0;
  const ProgramSearchSettings s = o.Settings("proc3s", ParameterSource::kDomain);
  EXPECT_EQ(s.prompt_style, "proc3s");
  EXPECT_EQ(s.parameters, ParameterSource::kDomain);
  EXPECT_EQ(s.attempts, 1);
  EXPECT_EQ(s.budget, 77);
  const std::vector<PluginKind> cap = ProgramSearchNeeds(ParameterSource::kNone);
  EXPECT_EQ(std::count(cap.begin(), cap.end(), PluginKind::kOptimizer), 0);
  const std::vector<PluginKind> mops = ProgramSearchNeeds(ParameterSource::kInitialGuess);
  EXPECT_EQ(std::count(mops.begin(), mops.end(), PluginKind::kOptimizer), 1);
}

}  // namespace
}  // namespace mops
