#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "mops/evaluation.hpp"
#include "mops/test_functions.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

std::vector<EvaluationRecord> RunWith(int workers, const std::string& optimizer) {
  PluginPtr<Optimizer> opt = BuiltinRegistry().Create<Optimizer>(optimizer, nullptr, OptionsContext{});
  ParallelEvaluator evaluator(workers);
  OptimizerProblem problem;
  problem.x0.assign(6, 2.0);
  problem.budget = 600;
  std::vector<EvaluationRecord> all;
  const ObjectiveFunction f = [](const std::vector<double>& x, std::int64_t index) {
    if (index % 17 == 5) throw std::runtime_error("evaluation " + std::to_string(index) + " failed");
    if (index % 23 == 7) return std::nan("");
    return EvaluateTestFunction("rastrigin", x.data(), static_cast<int>(x.size()));
  };
  Minimize(*opt, problem, Rng(11), f, evaluator, 1e6,
           [&](const std::vector<EvaluationRecord>& batch, const Optimizer&) {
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
  for (const EvaluationRecord& r : records) {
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
