#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "mops/evaluation.hpp"
#include "mops/simulator.hpp"
#include "mops/test_functions.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

std::vector<Evaluation> RunWith(int workers, const std::string& optimizer) {
  PluginPtr<Optimizer> opt = BuiltinRegistry().Create<Optimizer>(optimizer, nullptr, OptionsContext{});
  ParallelEvaluator evaluator(workers);
  OptimizerProblem problem;
  problem.x0.assign(6, 2.0);
  problem.budget = 600;
  std::vector<Evaluation> all;
  const ObjectiveFunction f = [](const std::vector<double>& x, std::int64_t index) {
    if (index % 17 == 5) throw std::runtime_error("evaluation " + std::to_string(index) + " failed");
    if (index % 23 == 7) return std::nan("");
    return EvaluateTestFunction("rastrigin", x.data(), static_cast<int>(x.size()));
  };
  Minimize(*opt, problem, Rng(11), f, evaluator, 1e6,
           [&](const std::vector<Evaluation>& batch, const Optimizer&) {
             all.insert(all.end(), batch.begin(), batch.end());
           });
  return all;
}

TEST(Evaluation, ResultsDoNotDependOnTheNumberOfWorkers) {
  for (const std::string name : {"cmaes", "hill_climbing", "random_search"}) {
    const auto one = RunWith(1, name), two = RunWith(2, name), four = RunWith(4, name);
    ASSERT_EQ(one.size(), 600u) << name;
    ASSERT_EQ(one.size(), two.size());
    ASSERT_EQ(one.size(), four.size());
    for (std::size_t i = 0; i < one.size(); ++i) {
      EXPECT_EQ(one[i].index, static_cast<std::int64_t>(i));
      EXPECT_EQ(one[i].x, two[i].x) << name << " evaluation " << i;
      EXPECT_EQ(one[i].x, four[i].x) << name << " evaluation " << i;
      EXPECT_EQ(one[i].value, four[i].value);
    }
  }
}

TEST(Evaluation, FailuresGetThePenaltyAndKeepTheirError) {
  const auto records = RunWith(2, "cmaes");
  int thrown = 0, nans = 0;
  for (const Evaluation& r : records) {
    if (r.index % 17 == 5) {
      EXPECT_FALSE(r.ok);
      EXPECT_EQ(r.value, 1e6);
      EXPECT_EQ(r.error, "evaluation " + std::to_string(r.index) + " failed");
      ++thrown;
    } else if (r.index % 23 == 7) {
      EXPECT_FALSE(r.ok);
      EXPECT_EQ(r.error, "the objective returned NaN");
      ++nans;
    } else {
      EXPECT_TRUE(r.ok) << r.error;
    }
  }
  EXPECT_GT(thrown, 10);
  EXPECT_GT(nans, 10);
}

// A 4-D problem from x0 = 1 with `budget` evaluations.
OptimizerProblem FourD(std::int64_t budget) {
  OptimizerProblem problem;
  problem.x0.assign(4, 1.0);
  problem.budget = budget;
  return problem;
}

TEST(Evaluation, TheBestEvaluationIsKeptAsTheOptimiserSawIt) {
  PluginPtr<Optimizer> opt = BuiltinRegistry().Create<Optimizer>("cmaes", nullptr, OptionsContext{});
  ParallelEvaluator evaluator(2);
  const OptimizerProblem problem = FourD(200);
  const EvaluationFunction f = [](const std::vector<double>& x, std::int64_t index) {
    Evaluation e;
    e.value = EvaluateTestFunction("sphere", x.data(), static_cast<int>(x.size()));
    e.note = "evaluation " + std::to_string(index);
    return e;
  };
  const MinimizeResult r = Minimize(*opt, problem, Rng(3), f, evaluator, 1e6);
  ASSERT_TRUE(r.has_best);
  EXPECT_EQ(r.best_evaluation.x, r.best.x);
  EXPECT_EQ(r.best_evaluation.value, r.best.value);
  EXPECT_EQ(r.best_evaluation.note, "evaluation " + std::to_string(r.best_evaluation.index));
}

TEST(Evaluation, AStopConditionEndsMinimizeBetweenBatches) {
  PluginPtr<Optimizer> opt = BuiltinRegistry().Create<Optimizer>("cmaes", nullptr, OptionsContext{});
  ParallelEvaluator evaluator(1);
  const OptimizerProblem problem = FourD(100000);
  const StopCondition stop = StopCondition::Cancellable();
  std::int64_t seen = 0;
  const MinimizeResult r = Minimize(
      *opt, problem, Rng(3), [](const std::vector<double>& x, std::int64_t) { return x[0] * x[0]; }, evaluator, 1e6,
      [&](const std::vector<Evaluation>& batch, const Optimizer&) {
        seen += static_cast<std::int64_t>(batch.size());
        if (seen >= 50) stop.RequestStop();
      },
      stop);
  EXPECT_LT(r.evaluations, 100);
  ASSERT_FALSE(r.stop_reasons.empty());
  EXPECT_EQ(r.stop_reasons.back().name, "stopped");
  EXPECT_TRUE(StopCondition::After(0).StopRequested());
  EXPECT_FALSE(StopCondition().StopRequested());
  EXPECT_GT(StopCondition::After(100).SecondsLeft(), 99);
  EXPECT_LE(StopCondition::After(100).Within(1).SecondsLeft(), 1.0);
}

TEST(Rollout, AppendJoinsAContactThatLastsOverTheBoundary) {
  Rollout a, b;
  a.status = b.status = SimulationStatus::kOk;
  a.executed.steps = 3;
  a.executed.dofs = 1;
  a.executed.q = {0, 1, 2};
  b.executed.steps = 2;
  b.executed.dofs = 1;
  b.executed.q = {3, 4};
  a.traces = {FrameTrace{"p", std::vector<Pose>(3)}};
  b.traces = {FrameTrace{"p", std::vector<Pose>(2)}};
  a.contacts = {ContactInterval{"p", "s", 0, 0, {}}, ContactInterval{"p", "s", 2, 2, {}}};
  b.contacts = {ContactInterval{"p", "s", 0, 0, {}}};
  a.Append(b);
  EXPECT_EQ(a.executed.steps, 5);
  EXPECT_EQ(a.traces[0].poses.size(), 5u);
  ASSERT_EQ(a.contacts.size(), 2u);
  EXPECT_EQ(a.contacts[1].first_step, 2);
  EXPECT_EQ(a.contacts[1].last_step, 3);
  Rollout c;
  c.status = SimulationStatus::kDiverged;
  c.message = "boom";
  a.Append(c);
  EXPECT_EQ(a.status, SimulationStatus::kDiverged);
}

TEST(TestFunctions, KnownValues) {
  const std::vector<double> zero(5, 0.0), one(5, 1.0);
  EXPECT_EQ(EvaluateTestFunction("sphere", one.data(), 5), 5.0);
  EXPECT_EQ(EvaluateTestFunction("rosenbrock", one.data(), 5), 0.0);
  EXPECT_EQ(EvaluateTestFunction("rosenbrock", zero.data(), 5), 4.0);
  EXPECT_NEAR(EvaluateTestFunction("rastrigin", zero.data(), 5), 0.0, 1e-12);
  const std::vector<double> x = {1, 1};
  EXPECT_DOUBLE_EQ(EvaluateTestFunction("ellipsoid", x.data(), 2), 1.0 + 1e6);
  EXPECT_THROW(EvaluateTestFunction("sphear", x.data(), 2), UsageError);
}

}  // namespace
}  // namespace mops
