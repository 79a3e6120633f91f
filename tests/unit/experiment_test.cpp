#include <gtest/gtest.h>

#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;
using testing::TempDir;

class ExperimentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.Write("configs/optimizer/cmaes.yaml", "plugin: cmaes\noptions:\n  sigma0: 0.5\n");
    dir_.Write("configs/optimizer/hc.yaml", "description: hill climbing\nplugin: hill_climbing\n");
    experiment_ = dir_.Write("configs/experiments/e.yaml",
                             "defaults:\n  optimizer: cmaes\nname: e\nseed: 3\n"
                             "method: {plugin: bbo, options: {function: sphere, dimension: 3}}\n"
                             "optimizer:\n  options:\n    popsize: 6\n");
  }

  std::string ErrorOf(const std::string& file_text, const std::vector<std::string>& overrides = {}) {
    const auto file = dir_.Write("configs/experiments/bad.yaml", file_text);
    try {
      ValidateExperiment(ComposeExperiment(file, ParseOverrides(overrides)), BuiltinRegistry());
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  }

  TempDir dir_;
  std::filesystem::path experiment_;
};

TEST_F(ExperimentTest, ComposesPresetThenExperimentThenOverrides) {
  const ComposedConfig c = ComposeExperiment(experiment_, ParseOverrides({"optimizer.options.sigma0=0.25"}));
  const ConfigNode* opt = c.root.Find("optimizer");
  ASSERT_NE(opt, nullptr);
  EXPECT_EQ(opt->Find("plugin")->scalar(), "cmaes");
  EXPECT_EQ(opt->Find("options")->Find("popsize")->scalar(), "6");
  EXPECT_EQ(opt->Find("options")->Find("sigma0")->scalar(), "0.25");
  EXPECT_EQ(opt->Find("options")->Find("sigma0")->location().file, "command-line override 'optimizer.options.sigma0=0.25'");
  ASSERT_EQ(c.presets.size(), 1u);
  EXPECT_EQ(c.presets[0].name, "cmaes");
  EXPECT_EQ(c.root.Find("defaults"), nullptr);
}

TEST_F(ExperimentTest, GroupOverrideSwitchesPreset) {
  const ComposedConfig c = ComposeExperiment(experiment_, ParseOverrides({"optimizer=hc"}));
  EXPECT_EQ(c.root.Find("optimizer")->Find("plugin")->scalar(), "hill_climbing");
  EXPECT_EQ(c.root.Find("optimizer")->Find("description"), nullptr);
}

// The newcomer's path: an experiment written with one plugin's options (replay's transcript), run
// with another preset of that group on the command line (llm=openai): the experiment's section for
// the group is replaced, not merged into options the other plugin does not have.
TEST_F(ExperimentTest, SwitchingAGroupToAnotherPluginReplacesTheExperimentsSection) {
  dir_.Write("configs/optimizer/rs.yaml", "plugin: random_search\noptions: {sigma0: 0.2}\n");
  const auto file = dir_.Write("configs/experiments/switch.yaml",
                               "optimizer: {plugin: cmaes, options: {popsize: 6}}\n");
  const Experiment e = ValidateExperiment(ComposeExperiment(file, ParseOverrides({"optimizer=rs"})), BuiltinRegistry());
  EXPECT_EQ(e.Plugin(PluginKind::kOptimizer)->name, "random_search");
  EXPECT_EQ(e.resolved.Find("optimizer")->Find("options")->Find("sigma0")->scalar(), "0.2");
  // A preset of the same plugin keeps the experiment's options on top of it.
  const Experiment same = ValidateExperiment(ComposeExperiment(file, ParseOverrides({"optimizer=cmaes"})), BuiltinRegistry());
  EXPECT_EQ(same.resolved.Find("optimizer")->Find("options")->Find("popsize")->scalar(), "6");
}

TEST_F(ExperimentTest, ValidatesAndResolvesEveryOption) {
  const Experiment e = ValidateExperiment(ComposeExperiment(experiment_, {}), BuiltinRegistry());
  EXPECT_EQ(e.settings.name, "e");
  EXPECT_EQ(e.settings.seed, 3);
  EXPECT_EQ(e.Plugin(PluginKind::kMethod)->options().Find("dimension")->scalar(), "3");
  const PluginSelection* opt = e.Plugin(PluginKind::kOptimizer);
  ASSERT_NE(opt, nullptr);
  EXPECT_EQ(opt->name, "cmaes");
  EXPECT_NE(opt->library_path.string().find("mops_optimizer_cmaes.so"), std::string::npos);
  const ConfigNode* resolved = e.resolved.Find("optimizer")->Find("options");
  ASSERT_NE(resolved->Find("tolfun"), nullptr);  // a default, made explicit
  EXPECT_EQ(resolved->Find("popsize")->scalar(), "6");
  EXPECT_NE(e.resolved.Find("method")->Find("options")->Find("budget"), nullptr);
  EXPECT_NE(e.resolved.Find("run")->Find("solve_time_s"), nullptr);
}

TEST_F(ExperimentTest, UnknownPresetListsAvailable) {
  try {
    ComposeExperiment(experiment_, ParseOverrides({"optimizer=cmaez"}));
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("command-line override 'optimizer=cmaez'"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown optimizer preset 'cmaez'. Did you mean 'cmaes'?"), std::string::npos) << m;
    EXPECT_NE(m.find("Available optimizer presets: cmaes, hc"), std::string::npos) << m;
  }
  const std::string in_file = ErrorOf("defaults:\n  optimizer: cmaess\n");
  EXPECT_NE(in_file.find("bad.yaml:2:14: unknown optimizer preset 'cmaess'"), std::string::npos) << in_file;
  EXPECT_NE(ErrorOf("defaults:\n  optimiser: cmaes\n").find("bad.yaml:2:3: unknown config group 'optimiser' in defaults. Did you mean 'optimizer'?"),
            std::string::npos);
}

TEST_F(ExperimentTest, UnknownPluginListsAvailable) {
  const std::string m = ErrorOf("optimizer:\n  plugin: cmaez\n");
  EXPECT_NE(m.find("bad.yaml:2:11: unknown optimizer plugin 'cmaez'"), std::string::npos) << m;
  EXPECT_NE(m.find("Available optimizer plugins: cmaes, hill_climbing, random_search"), std::string::npos) << m;
  EXPECT_NE(m.find("Did you mean 'cmaes'?"), std::string::npos) << m;
}

TEST_F(ExperimentTest, UnknownKeysWrongTypesAndRangesNameTheirPlace) {
  std::string m = ErrorOf("optimizer:\n  plugin: cmaes\n  options:\n    sigma: 1\n");
  EXPECT_NE(m.find("bad.yaml:4:5: unknown key 'sigma' in 'optimizer.options' (optimizer/cmaes). Did you mean 'sigma0'?"),
            std::string::npos) << m;
  m = ErrorOf("optimizer: {plugin: cmaes}\nseed: many\n");
  EXPECT_NE(m.find("bad.yaml:2:7: 'seed': expected an integer"), std::string::npos) << m;
  m = ErrorOf("optimizer: {plugin: cmaes, options: {sigma0: 0}}\n");
  EXPECT_NE(m.find("bad.yaml:1:46: 'optimizer.options.sigma0' (optimizer/cmaes): value 0 is out of range"),
            std::string::npos) << m;
  m = ErrorOf("optimizer: {plugin: cmaes}\nsed: 1\n");
  EXPECT_NE(m.find("bad.yaml:2:1: unknown key 'sed' in the top level. Did you mean 'seed'?"), std::string::npos) << m;
  m = ErrorOf("optimizer: {plugin: cmaes, option: {}}\n");
  EXPECT_NE(m.find("unknown key 'option' in 'optimizer'. Did you mean 'options'?"), std::string::npos) << m;
  m = ErrorOf("optimizer: {plugin: cmaes}\n", {"method.options.budget=-5"});
  EXPECT_NE(m.find("command-line override 'method.options.budget=-5': 'method.options.budget' (method/bbo): value -5 is out of range"), std::string::npos) << m;
  m = ErrorOf("optimizer: {plugin: cmaes}\nmethod: ~\n");
  EXPECT_NE(m.find("bad.yaml:2:9: 'method' is empty"), std::string::npos) << m;
  m = ErrorOf("optimizer: {plugin: cmaes}\n", {"optimizer="});
  EXPECT_NE(m.find("command-line override 'optimizer=': 'optimizer' is empty: pick a preset"), std::string::npos) << m;
}

TEST_F(ExperimentTest, MethodNeedsItsPlugins) {
  const std::string m = ErrorOf("seed: 1\n");
  EXPECT_NE(m.find("method 'bbo' needs a 'optimizer' section"), std::string::npos) << m;
  EXPECT_NE(m.find("presets: cmaes, hc"), std::string::npos) << m;
}

TEST(Overrides, BadSyntaxIsExplained) {
  auto error = [](const std::string& text) {
    try {
      ParseOverride(text);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("seed").find("command-line override 'seed': an override must have the form key.path=value"),
            std::string::npos);
  EXPECT_NE(error("=3").find("needs a key"), std::string::npos);
  EXPECT_NE(error("a..b=1").find("segment '' must start with a letter"), std::string::npos);
  EXPECT_NE(error("+seed=1").find("not a valid key path"), std::string::npos);
  EXPECT_NE(error("x=[1, 2").find("is not valid YAML"), std::string::npos);
  const Override o = ParseOverride("optimizer.options.sigma0 = [1, 2]");
  EXPECT_EQ(o.path, (std::vector<std::string>{"optimizer", "options", "sigma0"}));
  EXPECT_TRUE(o.value.IsSequence());
}

class SweepTest : public ExperimentTest {
 protected:
  void SetUp() override {
    ExperimentTest::SetUp();
    // A base without cmaes-only options, so that the optimizer axis can swap the preset.
    dir_.Write("configs/experiments/e.yaml",
               "defaults:\n  optimizer: cmaes\nname: e\nmethod: {plugin: bbo, options: {function: sphere, dimension: 3}}\n");
  }
};

TEST_F(SweepTest, CrossAndZipExpansion) {
  const auto sweep_file = dir_.Write("configs/sweeps/s.yaml",
                                     "base: ../experiments/e.yaml\nseeds: [1, 2]\naxes:\n"
                                     "  optimizer: [cmaes, hc]\n  method.options.dimension: [2, 4, 8]\n");
  const Sweep s = LoadSweep(sweep_file);
  ASSERT_EQ(s.runs.size(), 12u);
  EXPECT_EQ(s.runs[0].label, "optimizer=cmaes,method.options.dimension=2,seed=1");
  EXPECT_EQ(s.runs[1].label, "optimizer=cmaes,method.options.dimension=2,seed=2");
  EXPECT_EQ(s.runs[11].label, "optimizer=hc,method.options.dimension=8,seed=2");
  const std::vector<Experiment> runs = ValidateSweep(s, {}, BuiltinRegistry());
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[11].Plugin(PluginKind::kOptimizer)->name, "hill_climbing");
  EXPECT_EQ(runs[11].Plugin(PluginKind::kMethod)->options().Find("dimension")->scalar(), "8");
  EXPECT_EQ(runs[11].settings.seed, 2);

  const auto zip = dir_.Write("configs/sweeps/z.yaml",
                              "base: ../experiments/e.yaml\nmode: zip\naxes:\n  optimizer: [cmaes, hc]\n"
                              "  method.options.dimension: [2, 4]\n");
  EXPECT_EQ(LoadSweep(zip).runs.size(), 2u);
  const auto bad_zip = dir_.Write("configs/sweeps/bz.yaml",
                                  "base: ../experiments/e.yaml\nmode: zip\naxes:\n  optimizer: [cmaes, hc]\n"
                                  "  method.options.dimension: [2]\n");
  EXPECT_THROW(LoadSweep(bad_zip), ConfigError);
}

// Groups set several keys per value (crossed with the axes, named by their choices); `overrides`
// apply to every run without naming it.
TEST_F(SweepTest, GroupsAndFixedOverrides) {
  const auto sweep_file = dir_.Write("configs/sweeps/g.yaml",
                                     "base: ../experiments/e.yaml\nseeds: [7]\n"
                                     "overrides: {method.options.x0: 0.5}\n"
                                     "groups:\n  problem:\n"
                                     "    - {method.options.function: sphere, method.options.dimension: 2}\n"
                                     "    - {method.options.function: rosenbrock, method.options.dimension: 4}\n"
                                     "  pick:\n    - {optimizer: cmaes, optimizer.options.sigma0: 0.1}\n"
                                     "    - {optimizer.plugin: random_search}\n"
                                     "axes:\n  method.options.budget: [10, 20]\n");
  const Sweep s = LoadSweep(sweep_file);
  ASSERT_EQ(s.runs.size(), 8u);
  // No one-segment key or plugin pick: the value is named by all its keys.
  EXPECT_EQ(s.runs[0].label, "method.options.function=sphere,method.options.dimension=2,optimizer=cmaes,method.options.budget=10,seed=7");
  EXPECT_EQ(s.runs[3].label,
            "method.options.function=sphere,method.options.dimension=2,optimizer=random_search,method.options.budget=20,seed=7");
  const std::vector<Experiment> runs = ValidateSweep(s, {}, BuiltinRegistry());
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].Plugin(PluginKind::kMethod)->options().Find("x0")->scalar(), "0.5");
  EXPECT_EQ(runs[0].resolved.Find("optimizer")->Find("options")->Find("sigma0")->scalar(), "0.1");
  EXPECT_EQ(runs[7].Plugin(PluginKind::kMethod)->options().Find("function")->scalar(), "rosenbrock");
  EXPECT_EQ(runs[7].Plugin(PluginKind::kMethod)->options().Find("dimension")->scalar(), "4");
  EXPECT_EQ(runs[7].Plugin(PluginKind::kOptimizer)->name, "random_search");
  EXPECT_EQ(runs[7].Plugin(PluginKind::kMethod)->options().Find("budget")->scalar(), "20");

  const auto same = dir_.Write("configs/sweeps/same.yaml",
                               "base: ../experiments/e.yaml\ngroups:\n  pick:\n"
                               "    - {optimizer: cmaes, method.options.budget: 5}\n    - {optimizer: cmaes, method.options.budget: 9}\n");
  try {
    LoadSweep(same);
    FAIL() << "two values with one label were accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("same.yaml:5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("values 1 and 2 of 'pick' have the same label 'optimizer=cmaes'"),
              std::string::npos)
        << e.what();
  }
  const auto not_map = dir_.Write("configs/sweeps/nm.yaml", "base: ../experiments/e.yaml\ngroups:\n  pick: [cmaes]\n");
  EXPECT_THROW(LoadSweep(not_map), ConfigError);
}

// A group value's `seeds` runs that value with only those of the sweep's seeds (a deterministic
// optimiser needs one); the other values keep all of them, and the labels do not change.
TEST_F(SweepTest, AGroupValueCanTakeSomeOfTheSeeds) {
  const auto sweep_file = dir_.Write("configs/sweeps/gs.yaml",
                                     "base: ../experiments/e.yaml\nseeds: [1, 2, 3]\n"
                                     "groups:\n  pick:\n    - {optimizer: cmaes}\n"
                                     "    - {optimizer: hc, seeds: [2]}\n"
                                     "axes:\n  method.options.dimension: [2, 4]\n");
  const Sweep s = LoadSweep(sweep_file);
  std::vector<std::string> labels;
  for (const SweepRun& r : s.runs) labels.push_back(r.label);
  EXPECT_EQ(labels, (std::vector<std::string>{
                        "optimizer=cmaes,method.options.dimension=2,seed=1", "optimizer=cmaes,method.options.dimension=2,seed=2",
                        "optimizer=cmaes,method.options.dimension=2,seed=3", "optimizer=cmaes,method.options.dimension=4,seed=1",
                        "optimizer=cmaes,method.options.dimension=4,seed=2", "optimizer=cmaes,method.options.dimension=4,seed=3",
                        "optimizer=hc,method.options.dimension=2,seed=2", "optimizer=hc,method.options.dimension=4,seed=2"}));
  for (std::size_t i = 0; i < s.runs.size(); ++i) EXPECT_EQ(s.runs[i].index, static_cast<int>(i));
  const std::vector<Experiment> runs = ValidateSweep(s, {}, BuiltinRegistry());
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[6].settings.seed, 2);
  EXPECT_EQ(runs[6].Plugin(PluginKind::kOptimizer)->name, "hill_climbing");

  auto error = [&](const std::string& name, const std::string& text) {
    try {
      LoadSweep(dir_.Write("configs/sweeps/" + name, text));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string head = "base: ../experiments/e.yaml\nseeds: [1, 2]\ngroups:\n  pick:\n";
  EXPECT_NE(error("a.yaml", head + "    - {optimizer: hc, seeds: [3]}\n").find("a.yaml:5:31: 'seeds' in a value of group 'pick': seed 3 is not one of the sweep's seeds"),
            std::string::npos);
  EXPECT_NE(error("b.yaml", head + "    - {optimizer: hc, seeds: [1, x]}\n").find("'x' is not an integer seed"), std::string::npos);
  EXPECT_NE(error("c.yaml", head + "    - {optimizer: hc, seeds: [1, 1]}\n").find("seed 1 comes twice"), std::string::npos);
  EXPECT_NE(error("d.yaml", head + "    - {optimizer: hc, seeds: 1}\n").find("must be a non-empty list"), std::string::npos);
  EXPECT_NE(error("e.yaml", head + "    - {seeds: [1]}\n").find("needs a key path: value besides 'seeds'"), std::string::npos);
  EXPECT_NE(error("f.yaml", "base: ../experiments/e.yaml\ngroups:\n  pick:\n    - {optimizer: hc, seeds: [1]}\n")
                .find("needs the sweep's top-level 'seeds'"),
            std::string::npos);
}

TEST_F(SweepTest, BadAxisValueFailsBeforeAnyRunNamingTheSweepLine) {
  const auto sweep_file = dir_.Write("configs/sweeps/s.yaml",
                                     "base: ../experiments/e.yaml\nseeds: [1, 2]\naxes:\n"
                                     "  method.options.dimension: [2, -4]\n");
  try {
    ValidateSweep(LoadSweep(sweep_file), {}, BuiltinRegistry());
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.yaml:4:33: 'method.options.dimension' (method/bbo): value -4 is out of range"), std::string::npos) << m;
    EXPECT_NE(m.find("[in run 2 (method.options.dimension=-4,seed=1) and 1 more]"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace mops
