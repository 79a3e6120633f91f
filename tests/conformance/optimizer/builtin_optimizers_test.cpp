// What is particular to each built-in optimizer, beyond the conformance suite.
#include <gtest/gtest.h>

#include <cmath>

#include "mops/evaluation.hpp"
#include "mops/optimizer.hpp"
#include "mops/test_functions.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;

PluginPtr<Optimizer> Make(const std::string& name, const std::string& options_yaml) {
  const ConfigNode options = ParseYaml(options_yaml, "test");
  return BuiltinRegistry().Create<Optimizer>(name, &options, OptionsContext{});
}

MinimizeResult Solve(Optimizer& opt, const std::string& function, int n, double x0, std::int64_t budget,
                   std::optional<double> target, std::uint64_t seed = 1) {
  OptimizerProblem p;
  p.x0.assign(static_cast<std::size_t>(n), x0);
  p.budget = budget;
  p.target = target;
  ParallelEvaluator evaluator(1);
  return Minimize(opt, p, Rng(seed), [&](const std::vector<double>& x, std::int64_t) {
    return EvaluateTestFunction(function, x.data(), static_cast<int>(x.size()));
  }, evaluator, 1e300);
}

TEST(Cmaes, DefaultPopulationIsPycmas) {
  for (int n : {2, 10, 23}) {
    PluginPtr<Optimizer> opt = Make("cmaes", "{}");
    OptimizerProblem p;
    p.x0.assign(static_cast<std::size_t>(n), 0.0);
    opt->Initialize(p, Rng(1));
    EXPECT_EQ(static_cast<int>(opt->Ask().size()), 4 + static_cast<int>(std::floor(3 * std::log(n))));
  }
}

TEST(Cmaes, SolvesTheIllConditionedEllipsoid) {
  PluginPtr<Optimizer> opt = Make("cmaes", "{sigma0: 1}");
  const MinimizeResult r = Solve(*opt, "ellipsoid", 10, 3.0, 20000, 1e-8);
  EXPECT_LE(r.best.value, 1e-8);
  EXPECT_LT(r.evaluations, 6000);  // python3-cmaes needs ~4150 here; see benchmarks/
}

TEST(Cmaes, ActiveUpdateHelpsOnTheEllipsoid) {
  double active = 0, passive = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    PluginPtr<Optimizer> a = Make("cmaes", "{sigma0: 1}");
    PluginPtr<Optimizer> p = Make("cmaes", "{sigma0: 1, active: false}");
    active += static_cast<double>(Solve(*a, "ellipsoid", 10, 3.0, 50000, 1e-8, seed).evaluations);
    passive += static_cast<double>(Solve(*p, "ellipsoid", 10, 3.0, 50000, 1e-8, seed).evaluations);
  }
  EXPECT_LT(active, passive);
}

TEST(Cmaes, FlatFitnessStopsByName) {
  PluginPtr<Optimizer> opt = Make("cmaes", "{}");
  OptimizerProblem p;
  p.x0 = {0, 0, 0};
  p.budget = 10000;
  opt->Initialize(p, Rng(1));
  while (!opt->Stopped()) {
    const auto xs = opt->Ask();
    opt->Tell(std::vector<double>(xs.size(), 1e10));  // every candidate infeasible
  }
  EXPECT_EQ(opt->stop_reasons().front().name, "flat_fitness");
  EXPECT_LT(opt->evaluations(), 100);
}

TEST(Cmaes, ConvergedRunStopsOnTolerances) {
  PluginPtr<Optimizer> opt = Make("cmaes", "{sigma0: 1}");
  const MinimizeResult r = Solve(*opt, "sphere", 4, 1.0, 1000000, std::nullopt);
  ASSERT_FALSE(r.stop_reasons.empty());
  const std::string name = r.stop_reasons.front().name;
  EXPECT_TRUE(name == "tolfun" || name == "tolx") << name;
  EXPECT_LT(r.evaluations, 1000000);
  EXPECT_LT(r.best.value, 1e-12);
}

TEST(Cmaes, IpopRestartsImproveOnRastrigin) {
  PluginPtr<Optimizer> plain = Make("cmaes", "{sigma0: 2}");
  PluginPtr<Optimizer> ipop = Make("cmaes", "{sigma0: 2, restarts: ipop}");
  const MinimizeResult a = Solve(*plain, "rastrigin", 5, 3.0, 60000, 1e-8, 4);
  const MinimizeResult b = Solve(*ipop, "rastrigin", 5, 3.0, 60000, 1e-8, 4);
  EXPECT_GT(a.best.value, 1e-8);  // a single run ends in a local minimum
  EXPECT_LT(b.best.value, a.best.value);
  EXPECT_GT(b.evaluations, a.evaluations);
}

TEST(HillClimbing, PatternModeIsTheReferencesCoordinateSearch) {
  PluginPtr<Optimizer> opt = Make("hill_climbing", "{mode: pattern, sigma0: 0.05}");
  OptimizerProblem p;
  p.x0 = {1.0, 1.0};
  p.budget = 6;
  opt->Initialize(p, Rng(1));
  std::vector<std::vector<double>> asked;
  while (!opt->Stopped()) {
    const auto xs = opt->Ask();
    std::vector<double> v;
    for (const auto& x : xs) {
      asked.push_back(x);
      v.push_back(EvaluateTestFunction("sphere", x.data(), 2));
    }
    opt->Tell(v);
  }
  ASSERT_EQ(asked.size(), 6u);
  EXPECT_EQ(asked[0], (std::vector<double>{1.0, 1.0}));   // x0 first
  EXPECT_EQ(asked[1], (std::vector<double>{1.05, 1.0}));  // +step on dim 0: worse
  EXPECT_EQ(asked[2], (std::vector<double>{0.95, 1.0}));  // -step: better, accepted, restart at dim 0
  EXPECT_NEAR(asked[3][0], 1.0, 1e-12);                   // +step from 0.95
  EXPECT_NEAR(asked[4][0], 0.9, 1e-12);                   // -step: better again
}

// With adapt_step: false every proposal is N(current, sigma0^2), however many moves failed or
// succeeded; with step adaptation the same run's step has shrunk far below sigma0.
TEST(HillClimbing, AFixedProposalKeepsSigma0) {
  for (const bool adapt : {false, true}) {
    PluginPtr<Optimizer> opt = Make("hill_climbing", adapt ? "{sigma0: 0.5, temperature: 0}" : "{sigma0: 0.5, temperature: 0, adapt_step: false}");
    OptimizerProblem p;
    p.x0.assign(4, 0.0);
    p.budget = 2001;
    opt->Initialize(p, Rng(3));
    std::vector<double> current = p.x0, steps;
    double current_value = INFINITY;
    while (!opt->Stopped()) {
      const auto xs = opt->Ask();
      if (xs.empty()) break;
      const double v = EvaluateTestFunction("sphere", xs[0].data(), 4);
      if (std::isfinite(current_value)) {
        for (int i = 0; i < 4; ++i) steps.push_back(xs[0][i] - current[i]);
      }
      opt->Tell({v});
      if (v < current_value) {  // greedy (temperature 0): the point moves only on improvement
        current = xs[0];
        current_value = v;
      }
    }
    // The adaptive run may end early (its step shrinks below min_step at the optimum).
    ASSERT_GT(steps.size(), adapt ? 800u : 7000u);
    double q = 0;
    for (std::size_t i = steps.size() - 800; i < steps.size(); ++i) q += steps[i] * steps[i];
    const double late_sigma = std::sqrt(q / 800);  // the spread of the last 200 proposals
    if (adapt) {
      EXPECT_LT(late_sigma, 0.05);
    } else {
      EXPECT_NEAR(late_sigma, 0.5, 0.05);
    }
  }
}

TEST(RandomSearch, SamplesAroundX0WithinSigma0) {
  PluginPtr<Optimizer> opt = Make("random_search", "{sigma0: 0.025, batch: 50}");
  OptimizerProblem p;
  p.x0 = {0.32, 0.24};
  p.budget = 50;
  opt->Initialize(p, Rng(1));
  const auto xs = opt->Ask();
  ASSERT_EQ(xs.size(), 50u);
  EXPECT_EQ(xs[0], p.x0);
  for (const auto& x : xs) {
    EXPECT_LE(std::abs(x[0] - 0.32), 0.025);
    EXPECT_LE(std::abs(x[1] - 0.24), 0.025);
  }
}

TEST(Ordering, CmaesBeatsHillClimbingBeatsRandomSearchOnTheEllipsoid) {
  auto final_value = [](const std::string& name, const std::string& options) {
    double total = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      PluginPtr<Optimizer> opt = Make(name, options);
      total += std::log10(Solve(*opt, "ellipsoid", 10, 3.0, 3000, std::nullopt, seed).best.value);
    }
    return total / 3;
  };
  const double cma = final_value("cmaes", "{sigma0: 1}");
  const double hc = final_value("hill_climbing", "{sigma0: 1}");
  const double rs = final_value("random_search", "{sigma0: 1, center: best}");
  EXPECT_LT(cma, hc);
  EXPECT_LT(hc, rs);
}

}  // namespace
}  // namespace mops
