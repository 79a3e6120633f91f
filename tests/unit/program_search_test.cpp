// The framework's building blocks of the LLM methods: the feedback builder and the settings the
// shared options make.
#include <gtest/gtest.h>

#include <cmath>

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


// The fallback's measure of the screen: Spearman's rank correlation of screened and validated
// costs — 1 when the screen ranks as the validation does, whatever the offset, -1 reversed, ties at
// their average rank, NaN without spread.
TEST(ScreenRankCorrelation, MeasuresHowTheScreenRanksTheValidatedCandidates) {
  auto records = [](std::vector<std::pair<double, double>> costs) {
    std::vector<ValidationRecord> r;
    for (std::size_t i = 0; i < costs.size(); ++i) r.push_back({static_cast<std::int64_t>(i), costs[i].first, costs[i].second});
    return r;
  };
  EXPECT_DOUBLE_EQ(ScreenRankCorrelation(records({{0.9, 1.26}, {1.9, 2.29}, {1.1, 1.5}, {1.4, 1.8}})), 1.0);
  EXPECT_DOUBLE_EQ(ScreenRankCorrelation(records({{0.1, 40}, {0.2, 30}, {0.3, 20}})), -1.0);
  // Ranks (0, 1, 2, 3) against (1.5, 0, 3, 1.5): covariance 1.5, variances 5 and 4.5.
  EXPECT_NEAR(ScreenRankCorrelation(records({{1, 7}, {2, 5}, {3, 9}, {4, 7}})), 1.5 / std::sqrt(5 * 4.5), 1e-12);
  EXPECT_TRUE(std::isnan(ScreenRankCorrelation(records({{0.1, 1e8}, {0.2, 1e8}, {0.3, 1e8}}))));
  EXPECT_TRUE(std::isnan(ScreenRankCorrelation(records({{0.1, 3}}))));
  EXPECT_TRUE(std::isnan(ScreenRankCorrelation({})));
}

}  // namespace
}  // namespace mops
