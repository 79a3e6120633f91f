// Conformance suite every optimizer plugin must pass (style.md §9): problems with known answers,
// the exact budget, determinism, robustness to non-finite values, a success rate over seeds.
#include <cmath>

#include "../plugin_conformance.hpp"
#include "mops/evaluation.hpp"
#include "mops/optimizer.hpp"
#include "mops/test_functions.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

MOPS_GENERIC_CONFORMANCE(OptimizerGeneric, Optimizer);

class OptimizerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  PluginPtr<Optimizer> Make(double sigma0 = 0.3) const {
    const PluginEntry& e = BuiltinRegistry().Find(PluginKind::kOptimizer, GetParam());
    ConfigNode options = ConfigNode::Map();
    if (e.info->schema->Find("sigma0") != nullptr) options.Set("sigma0", ConfigNode::Scalar(std::to_string(sigma0)));
    return BuiltinRegistry().Create<Optimizer>(GetParam(), &options, OptionsContext{});
  }

  static OptimizerProblem BoxProblem(std::int64_t budget) {
    OptimizerProblem p;
    p.x0 = {0.5, 0.5};
    p.lower = {-1, -1};
    p.upper = {1, 1};
    p.budget = budget;
    return p;
  }

  static double Sphere(const std::vector<double>& x) { return EvaluateTestFunction("sphere", x.data(), static_cast<int>(x.size())); }

  // Runs to the end; returns every candidate asked, in order.
  std::vector<std::vector<double>> Drive(Optimizer& opt, const OptimizerProblem& p, std::uint64_t seed,
                                         bool poison = false) const {
    std::vector<std::vector<double>> asked;
    opt.Initialize(p, Rng(seed));
    while (!opt.Stopped()) {
      const auto xs = opt.Ask();
      if (xs.empty()) break;
      std::vector<double> values;
      for (const auto& x : xs) {
        const std::size_t i = asked.size();
        asked.push_back(x);
        double v = Sphere(x);
        if (poison && i % 5 == 3) v = std::nan("");
        if (poison && i % 7 == 4) v = INFINITY;
        if (poison && i % 11 == 6) v = -INFINITY;
        values.push_back(v);
      }
      opt.Tell(values);
    }
    return asked;
  }
};

TEST_P(OptimizerConformance, SolvesTheSphere) {
  PluginPtr<Optimizer> opt = Make();
  Drive(*opt, BoxProblem(3000), 1);
  EXPECT_LT(opt->best().value, 1e-2);
  EXPECT_EQ(Sphere(opt->best().x), opt->best().value);
}

TEST_P(OptimizerConformance, RespectsTheBudgetExactly) {
  for (std::int64_t budget : {1, 7, 37, 100}) {
    PluginPtr<Optimizer> opt = Make();
    const auto asked = Drive(*opt, BoxProblem(budget), 3);
    EXPECT_EQ(static_cast<std::int64_t>(asked.size()), budget);
    EXPECT_EQ(opt->evaluations(), budget);
    ASSERT_FALSE(opt->stop_reasons().empty());
    EXPECT_EQ(opt->stop_reasons().back().name, "budget");
    EXPECT_TRUE(opt->Ask().empty());
  }
}

TEST_P(OptimizerConformance, SameSeedSameSequence) {
  PluginPtr<Optimizer> a = Make(), b = Make();
  const auto first = Drive(*a, BoxProblem(200), 42);
  const auto second = Drive(*b, BoxProblem(200), 42);
  EXPECT_EQ(first, second);
  // Re-initialising the same object starts over.
  EXPECT_EQ(Drive(*a, BoxProblem(200), 42), first);
  EXPECT_NE(Drive(*a, BoxProblem(200), 43), first);
}

TEST_P(OptimizerConformance, NonFiniteValuesDoNotCorruptTheState) {
  PluginPtr<Optimizer> opt = Make();
  const auto asked = Drive(*opt, BoxProblem(3000), 5, /*poison=*/true);
  for (const auto& x : asked) {
    for (double xi : x) ASSERT_TRUE(std::isfinite(xi));
  }
  EXPECT_TRUE(std::isfinite(opt->best().value));
  EXPECT_LT(opt->best().value, 1e-2);
}

TEST_P(OptimizerConformance, CandidatesStayInsideTheBounds) {
  PluginPtr<Optimizer> opt = Make(5.0);  // a step far larger than the box
  OptimizerProblem p = BoxProblem(500);
  p.lower = {0.2, -1};
  p.upper = {0.9, 0.6};
  for (const auto& x : Drive(*opt, p, 9)) {
    EXPECT_GE(x[0], 0.2);
    EXPECT_LE(x[0], 0.9);
    EXPECT_GE(x[1], -1.0);
    EXPECT_LE(x[1], 0.6);
  }
}

TEST_P(OptimizerConformance, SuccessRateOverSeeds) {
  int successes = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    PluginPtr<Optimizer> opt = Make();
    Drive(*opt, BoxProblem(2000), seed);
    successes += opt->best().value < 1e-2;
  }
  EXPECT_GE(successes, 9);
}

TEST_P(OptimizerConformance, StopsAtTheTarget) {
  PluginPtr<Optimizer> opt = Make();
  OptimizerProblem p = BoxProblem(100000);
  p.target = 1e-2;
  Drive(*opt, p, 2);
  EXPECT_LE(opt->best().value, 1e-2);
  EXPECT_LT(opt->evaluations(), 100000);
  EXPECT_EQ(opt->stop_reasons().front().name, "ftarget");
}

TEST_P(OptimizerConformance, MisuseIsAUsageError) {
  PluginPtr<Optimizer> opt = Make();
  EXPECT_THROW(opt->Ask(), UsageError);
  OptimizerProblem bad = BoxProblem(10);
  bad.x0 = {};
  EXPECT_THROW(opt->Initialize(bad, Rng(1)), UsageError);
  bad = BoxProblem(10);
  bad.x0 = {2.0, 0.0};
  EXPECT_THROW(opt->Initialize(bad, Rng(1)), UsageError);
  bad = BoxProblem(0);
  EXPECT_THROW(opt->Initialize(bad, Rng(1)), UsageError);
  opt->Initialize(BoxProblem(10), Rng(1));
  const auto xs = opt->Ask();
  EXPECT_THROW(opt->Ask(), UsageError);
  EXPECT_THROW(opt->Tell(std::vector<double>(xs.size() + 1, 0.0)), UsageError);
}

INSTANTIATE_TEST_SUITE_P(Builtin, OptimizerConformance,
                         ::testing::ValuesIn(BuiltinRegistry().Names(PluginKind::kOptimizer)),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace mops
