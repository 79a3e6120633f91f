// The mops command line, run as a user runs it.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <tuple>

#include <nlohmann/json.hpp>

#include "mops/run_record.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;
using testing::TempDir;

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.Write("configs/optimizer/cmaes.yaml", "plugin: cmaes\noptions: {sigma0: 0.5}\n");
    dir_.Write("configs/optimizer/random_search.yaml", "plugin: random_search\n");
  }
  // Writes an experiment and validates it.
  testing::CommandResult Validate(const std::string& text, std::vector<std::string> overrides = {}) {
    const fs::path file = dir_.Write("configs/experiments/x.yaml", text);
    std::vector<std::string> args = {"validate", file.string()};
    args.insert(args.end(), overrides.begin(), overrides.end());
    return RunCli(args);
  }
  std::string Path() const { return (dir_.path() / "configs/experiments/x.yaml").string(); }
  TempDir dir_;
};

TEST_F(Cli, PluginsListsTheBuiltins) {
  const auto r = RunCli({"plugins"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"cmaes", "hill_climbing", "random_search", "mops_optimizer_cmaes.so"}) {
    EXPECT_TRUE(Has(r.out, name)) << name << "\n" << r.out;
  }
  const auto only = RunCli({"plugins", "--kind", "optimizer"});
  EXPECT_FALSE(Has(only.out, "solver"));
  const auto bad = RunCli({"plugins", "--kind", "optimiser"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(Has(bad.err, "Did you mean 'optimizer'?")) << bad.err;
}

TEST_F(Cli, DescribeShowsTheOptions) {
  const auto r = RunCli({"describe", "optimizer/cmaes"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "sigma0")) << r.out;
  EXPECT_TRUE(Has(r.out, "(0, inf)")) << r.out;
  EXPECT_TRUE(Has(r.out, "one of: none, ipop")) << r.out;
  const auto bad = RunCli({"describe", "optimizer/cmaez"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(Has(bad.err, "Did you mean 'cmaes'?")) << bad.err;
}

TEST_F(Cli, CheckRunsTheConformanceChecks) {
  const auto r = RunCli({"check", "task/star"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_TRUE(Has(r.out, "pass  task_behaviour")) << r.out;
  EXPECT_TRUE(Has(r.out, "all checks passed")) << r.out;
  const auto bad = RunCli({"check", "task/stra"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(Has(bad.err, "Did you mean 'star'?")) << bad.err;
  EXPECT_EQ(RunCli({"check", "star"}).exit_code, 2);
}

TEST_F(Cli, ValidateAcceptsAGoodExperiment) {
  const auto r = Validate("defaults: {optimizer: cmaes}\nseed: 2\n");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "ok: experiment 'x' (method bbo, optimizer cmaes) is valid")) << r.out;
}

TEST_F(Cli, ValidateRejectsEachKindOfBadConfigNamingThePlace) {
  struct Case {
    std::string text;
    std::vector<std::string> overrides;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"seed: [1, 2\n", {}, ":2:1: YAML syntax error"},
      {"defaults: {optimizer: cmaes}\nsede: 1\n", {}, ":2:1: unknown key 'sede' in the top level. Did you mean 'seed'?"},
      {"defaults: {optimizer: cmaes}\noptimizer: {options: {sigma00: 1}}\n", {},
       ":2:23: unknown key 'sigma00' in 'optimizer.options' (optimizer/cmaes). Did you mean 'sigma0'?"},
      {"defaults: {optimizer: cmaes}\nseed: one\n", {}, ":2:7: 'seed': expected an integer, got 'one'"},
      {"defaults: {optimizer: cmaes}\nrun: {workers: -1}\n", {}, ":2:16: 'run.workers': value -1 is out of range"},
      {"seed: 1\n", {}, ":1:1: method 'bbo' needs a 'optimizer' section"},
      {"optimizer: {options: {}}\n", {}, ":1:12: 'optimizer.plugin' must name a optimizer plugin"},
      {"defaults: {optimizer: cmaez}\n", {}, ":1:23: unknown optimizer preset 'cmaez'. Did you mean 'cmaes'? "
                                             "Available optimizer presets: cmaes, random_search"},
      {"defaults: {optimizer: cmaes}\n", {"seed"}, "command-line override 'seed': an override must have the form"},
      // The validation stage: a simulator preset that does not exist, and a method that simulates nothing.
      {"defaults: {optimizer: cmaes}\nrun: {validate: {simulator: mujocco}}\n", {},
       ":2:29: run.validate.simulator: unknown simulator preset 'mujocco'."},
      {"defaults: {optimizer: cmaes}\nrun: {validate: {simulator: kinematic}}\n", {},
       ":2:29: run.validate.simulator: method 'bbo' simulates nothing, so it has nothing to validate"},
      // The screening stage's simulator likewise.
      {"defaults: {optimizer: cmaes}\nrun: {screen: {simulator: quasistatik}}\n", {},
       ":2:27: run.screen.simulator: unknown simulator preset 'quasistatik'."},
      {"defaults: {optimizer: cmaes}\nrun: {screen: {simulator: kinematic}}\n", {},
       ":1:1: run.screen.simulator: method 'bbo' simulates nothing"},
      {"defaults: {optimizer: cmaes}\n", {"seed=x"}, "command-line override 'seed=x': 'seed': expected an integer"},
      // Hostile configs: empty or null plugin selections, infinite numbers, alias bombs.
      {"defaults: {optimizer: cmaes}\n", {"optimizer="}, "command-line override 'optimizer=': 'optimizer' is empty"},
      {"defaults: {optimizer: cmaes}\ntask: ~\n", {}, ":2:7: 'task' is empty"},
      {"defaults: {optimizer: cmaes}\noptimizer: {options: {sigma0: .inf}}\n", {},
       ":2:31: 'optimizer.options.sigma0' (optimizer/cmaes): expected a finite number, got '.inf'"},
      {"a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
       "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
       "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n",
       {}, ":1:32: the document expands to more than 200000 values (nested YAML aliases?); refused"},
  };
  for (const Case& c : cases) {
    const auto r = Validate(c.text, c.overrides);
    EXPECT_EQ(r.exit_code, 2) << c.text;
    const std::string expected = Has(c.expected, "command-line") ? c.expected : Path() + c.expected;
    EXPECT_TRUE(Has(r.err, expected)) << "expected: " << expected << "\ngot: " << r.err;
  }
}

// A config that is missing or a directory is a configuration error (exit 2) naming the path.
TEST_F(Cli, AMissingOrDirectoryConfigExitsTwoNamingIt) {
  for (const std::string command : {"validate", "run", "sweep"}) {
    auto r = testing::RunCli({command, (dir_.path() / "nope.yaml").string()});
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_TRUE(Has(r.err, "nope.yaml: no such file")) << r.err;
    r = testing::RunCli({command, dir_.path().string()});
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_TRUE(Has(r.err, "is a directory, not a YAML file")) << r.err;
  }
}

TEST_F(Cli, ValidateChecksEveryRunOfASweep) {
  dir_.Write("configs/experiments/base.yaml", "defaults: {optimizer: cmaes}\nmethod: {plugin: bbo, options: {budget: 50}}\n");
  const fs::path good = dir_.Write("configs/sweeps/s.yaml",
                                   "base: ../experiments/base.yaml\nseeds: [1, 2, 3]\naxes:\n"
                                   "  optimizer: [cmaes, random_search]\n");
  auto r = RunCli({"validate", good.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "(6 runs of")) << r.out;
  const fs::path bad = dir_.Write("configs/sweeps/b.yaml",
                                  "base: ../experiments/base.yaml\naxes:\n  optimizer: [cmaes, hill]\n");
  r = RunCli({"validate", bad.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Has(r.err, bad.string() +  ":3:22: unknown optimizer preset 'hill'")) << r.err;
}

TEST_F(Cli, RunPrintsTheRunDirectoryAndRecordsTheRun) {
  const fs::path file = dir_.Write("configs/experiments/tiny.yaml",
                                   "defaults: {optimizer: cmaes}\nmethod: {plugin: bbo, options: {budget: 40, dimension: 3}}\n");
  const fs::path out = dir_.path() / "out";
  auto r = RunCli({"run", file.string(), "seed=4", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, out.string() + "\n" + (out / "run.html").string() + "\n");
  EXPECT_TRUE(Has(ReadFile(out / "run.html"), "<h1>tiny"));
  const auto run = nlohmann::json::parse(ReadFile(out / "run.json"));
  EXPECT_EQ(run["status"], "completed");
  EXPECT_EQ(run["seed"], 4);
  EXPECT_TRUE(Has(run["command_line"].get<std::string>(), "seed=4"));
  // Nothing is overwritten.
  r = RunCli({"run", file.string(), "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(Has(r.err, "already exists and is not empty")) << r.err;
  // Default directory: runs/<name>/… under the working directory.
  r = RunCli({"run", file.string()}, dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(Has(r.out, "runs/tiny/")) << r.out;
}

TEST_F(Cli, BenchOptimizerPrintsJson) {
  const auto r = RunCli({"bench", "optimizer", "--optimizer", "cmaes", "--function", "sphere", "--dim", "4",
                         "--seeds", "3", "--target", "1e-8", "--x0", "3", "--sigma0", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["success_rate"], 1.0);
  EXPECT_GT(j["median_evals"].get<double>(), 50);
  EXPECT_GT(j["overhead_us_per_eval"].get<double>(), 0);
  EXPECT_EQ(j["runs"].size(), 3u);
}

}  // namespace
}  // namespace mops

namespace mops {
namespace {

TEST(CliProgram, RunsAProgramAndPrintsItsPlan) {
  testing::TempDir dir;
  const auto reply = dir.Write("reply.md",
                               "Here is the program.\n```python\ndef gen_plan(state, x, sizes):\n"
                               "    return [Action('draw_line', [x, 0.1, x + sizes[0], 0.1])]\n\n"
                               "def gen_initial_guess(initial):\n    return {'x': 0.2, 'sizes': [0.1]}\n```\n");
  auto r = testing::RunCli({"program", "run", "--program", reply.string(), "--skills", "draw_line"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("initial guess: {\"x\":0.2,\"sizes\":[0.1]}"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dimension: 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 draw_line(0.2, 0.1, 0.3, 0.1)"), std::string::npos) << r.out;
  r = testing::RunCli({"program", "run", "--program", reply.string(), "--params", "[0.25, 0.05]"});
  EXPECT_NE(r.out.find("0 draw_line(0.25, 0.1, 0.3, 0.1)"), std::string::npos) << r.out;
  r = testing::RunCli({"program", "run", "--program", reply.string(), "--skills", "push_motion"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error (unknown_action): action 0 is 'draw_line'"), std::string::npos) << r.err;
  const auto no_code = dir.Write("reply.txt", "I cannot help with that.");
  r = testing::RunCli({"program", "run", "--program", no_code.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("has no ```python block"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace mops

namespace mops {
namespace {

TEST(CliProgram, WithAnEnvironmentAndTaskThePlanIsScored) {
  const std::string star = std::string(MOPS_SOURCE_DIR) + "/assets/transcripts/draw_star_mops.yaml";
  testing::TempDir dir;
  // The second reply of the shipped star transcript, as a reply file.
  const ConfigNode replies = LoadYamlFile(star);
  const auto reply = dir.Write("reply.md", replies.Find("replies")->items()[1].scalar());
  const auto r = testing::RunCli({"program", "run", "--environment", "draw", "--task", "star", "--program", reply.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("plan: 10 actions"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cost: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("angular_spacing"), std::string::npos) << r.out;
  const auto wrong = testing::RunCli({"program", "run", "--environment", "draw", "--task", "circle", "--program", reply.string()});
  EXPECT_NE(wrong.exit_code, 0);
}

// --config takes the plugins of an experiment with mops run's presets and overrides.
TEST(CliProgram, AnExperimentAndItsOverridesChooseThePlugins) {
  const std::string source = MOPS_SOURCE_DIR;
  testing::TempDir dir;
  const ConfigNode replies = LoadYamlFile(source + "/assets/transcripts/draw_star_mops.yaml");
  const auto reply = dir.Write("reply.md", replies.Find("replies")->items()[1].scalar());
  const std::string config = source + "/configs/experiments/draw_star.yaml";
  const auto plain = testing::RunCli({"program", "run", "--environment", "draw", "--task", "star", "--program", reply.string()});
  auto r = testing::RunCli({"program", "run", "--program", reply.string(), "--config", config});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(environment draw, task star, solver aula, simulator kinematic)"), std::string::npos) << r.out;
  const auto cost = [](const std::string& out) { return out.substr(out.find("cost: ")); };
  EXPECT_EQ(cost(r.out), cost(plain.out));  // the same plugins and options as named by hand
  r = testing::RunCli({"program", "run", "--program", reply.string(), "--config", config, "task.options.target=50",
                       "environment=draw_commanded"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(target 50)"), std::string::npos) << r.out;
  r = testing::RunCli({"program", "run", "--program", reply.string(), "--config", config, "simulator.options.bogus=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("override 'simulator.options.bogus=1': unknown key 'bogus'"), std::string::npos) << r.err;
  r = testing::RunCli({"program", "run", "--program", reply.string(), "seed=2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("need --config"), std::string::npos) << r.err;
  r = testing::RunCli({"program", "run", "--program", reply.string(), "--config", config, "--task", "star"});
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace mops

namespace mops {
namespace {

// Runs whose task defines MaxError() get the paper's normalised performance, aggregated per group,
// and the report states the maximum error it used; a run without a result is listed as missing.
TEST(CliSweep, ReportAggregatesNormalisedPerformance) {
  testing::TempDir dir;
  dir.Write("sweep.json", R"({"runs": [{"label": "optimizer=cmaes,seed=1", "dir": "run_0"},
                                      {"label": "optimizer=cmaes,seed=2", "dir": "run_1"},
                                      {"label": "optimizer=cmaes,seed=3", "dir": "run_2"},
                                      {"label": "optimizer=cmaes,seed=4", "dir": "run_3"}]})");
  dir.Write("run_0/result.json", R"({"success": true, "best_cost": 0.5, "max_error": 100,
                                     "normalised_performance": 0.8, "evaluations": 10, "wall_s": 1})");
  dir.Write("run_1/result.json", R"({"success": false, "best_cost": 2, "max_error": 100,
                                     "normalised_performance": 0.6, "evaluations": 30, "wall_s": 3})");
  dir.Write("run_3/result.json", R"({"success": false, "best_cost": 0.5, "max_error": 100,
                                     "normalised_performance": 0.8, "evaluations": 20, "wall_s": 2})");
  const auto r = testing::RunCli({"report", dir.path().string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;  // run_2 is missing
  // costs 0.5, 2, 0.5: median 0.5, mean 1, 1.96 std 1.697; performances 0.8, 0.6, 0.8: mean 0.7333,
  // 1.96 std 0.2263
  EXPECT_NE(r.out.find("| optimizer=cmaes | 3 | 1/3 | – | 0.5 | 1 ± 1.697 | 0.7333 ± 0.2263 | 20 | 2 |"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("max error (defined by each task plugin, MaxError()): 100."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("- run_2 (optimizer=cmaes,seed=3)"), std::string::npos) << r.out;
  std::ifstream csv(dir.path() / "report.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(",1,1.697,0.7333,0.2263,100,20,2,"), std::string::npos) << text;
  EXPECT_NE(text.find(",0.5,\n"), std::string::npos) << text;  // cost_median; no attempts, no rounds
  // The bar chart of normalised performance, as PNG and SVG, with the script that redraws it.
  for (const char* f : {"performance.png", "performance.svg", "performance.gp", "performance.dat"}) {
    EXPECT_GT(fs::file_size(dir.path() / "figures" / f), 40u) << f;
  }
  EXPECT_NE(r.out.find("figures/performance.png"), std::string::npos) << r.out;
}

// A sweep's legends name its settings in the tables and figures; the raw costs get their own
// log-axis figure with each task's target; a single-evaluation setting is a marker, not a line.
// Fig. 6 from the runs' attempts: round k counts the runs whose best of attempts 1..k+1 met the
// target; a run that succeeded stops and counts later, one that failed its last attempt leaves the
// rounds it never had blank.
TEST(CliSweep, SuccessByFeedbackRoundComesFromTheAttempts) {
  testing::TempDir dir;
  dir.Write("sweep.json", R"({"runs": [{"label": "method=mops,seed=1", "dir": "a"}, {"label": "method=mops,seed=2", "dir": "b"},
                                      {"label": "method=mops,seed=3", "dir": "c"}, {"label": "method=cap,seed=1", "dir": "d"}]})");
  auto write = [&dir](const std::string& run, const std::string& costs, bool success) {
    std::string attempts;
    for (char c : costs) {
      if (c == ' ') continue;
      attempts += std::string(attempts.empty() ? "" : ", ") + "{\"status\": \"ok\", \"evaluations\": 10, \"best_cost\": " +
                  (c == 'n' ? std::string("null") : std::string(1, c)) + "}";
    }
    dir.Write(run + "/result.json", std::string("{\"success\": ") + (success ? "true" : "false") +
                                        ", \"best_cost\": 1, \"target\": 1.5, \"per_attempt\": [" + attempts + "]}");
  };
  write("a", "5 1", true);     // succeeds in round 1
  write("b", "5 n 2", false);  // fails all three rounds (the second attempt gave no cost)
  write("c", "1", true);       // succeeds at once
  write("d", "5", false);      // one attempt, failed: no round 1 or 2
  const auto r = testing::RunCli({"report", dir.path().string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| runs of | n | round 0 | round 1 | round 2 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| method=mops | 3 | 1/3 | 2/3 | 2/3 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| method=cap | 1 | 0/1 | | |"), std::string::npos) << r.out;
  std::ifstream csv(dir.path() / "report.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(",0.3333;0.6667;0.6667\n"), std::string::npos) << text;
  EXPECT_NE(text.find(",0;;\n"), std::string::npos) << text;
  // Fig. 6 as bars per round, with its data: round 1 and 2 of the cap group have no bar.
  EXPECT_GT(fs::file_size(dir.path() / "figures" / "rounds.png"), 40u);
  std::ifstream dat(dir.path() / "figures" / "rounds.dat");
  const std::string rows((std::istreambuf_iterator<char>(dat)), std::istreambuf_iterator<char>());
  EXPECT_NE(rows.find(" 0 NaN NaN\n"), std::string::npos) << rows;
  EXPECT_NE(rows.find(" 0.3333 0.6667 0.6667\n"), std::string::npos) << rows;
}

TEST(CliSweep, LegendsNameSettingsAndRawCostsHaveAFigure) {
  testing::TempDir dir;
  dir.Write("sweep.json", R"j({"legends": {"method=mops": "MOPS (CMA-ES)", "method=cap": "CaP"},
    "runs": [{"label": "task=star,method=mops,seed=1", "dir": "run_0"}, {"label": "task=star,method=cap,seed=1", "dir": "run_1"},
             {"label": "task=hash,environment=draw,method=mops,seed=1", "dir": "run_2"}]})j");
  const char* header = kEvaluationsHeader;
  const std::vector<std::tuple<std::string, std::string, double, int>> runs = {
      {"run_0", "star", 0.8, 3}, {"run_1", "star", 40, 1}, {"run_2", "hash", 0.5, 3}};
  for (const auto& [run, task, cost, n] : runs) {
    dir.Write(run + "/result.json", "{\"task\": \"" + task + "\", \"target\": 1, \"success\": " +
                                        (cost <= 1 ? "true" : "false") + ", \"best_cost\": " + std::to_string(cost) +
                                        ", \"max_error\": 1500, \"normalised_performance\": 0.5, \"evaluations\": " +
                                        std::to_string(n) + ", \"wall_s\": 1}");
    std::string csv = header;
    for (int i = 0; i < n; ++i) csv += "1," + std::to_string(i) + "," + std::to_string(cost * (n - i)) + ",1,-,0,0,0,0,0,0,0,0,,,,screen\n";
    dir.Write(run + "/evaluations.csv", csv);
    dir.Write(run + "/run.json", R"({"status": "completed", "name": "x"})");
  }
  const auto r = testing::RunCli({"report", dir.path().string()});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("| task=star,method=cap — CaP | 1 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| task=hash,environment=draw,method=mops — MOPS (CMA-ES) | 1 |"), std::string::npos) << r.out;
  const fs::path fig = dir.path() / "figures";
  EXPECT_GT(fs::file_size(fig / "raw_cost.png"), 100u);
  const std::string raw = ReadFile(fig / "raw_cost.gp");
  EXPECT_NE(raw.find("set logscale y"), std::string::npos) << raw;
  EXPECT_NE(raw.find("title \"CaP\""), std::string::npos) << raw;
  EXPECT_NE(raw.find("nohead dt 2"), std::string::npos) << raw;  // the targets
  const std::string star = ReadFile(fig / "cost_star.gp");
  EXPECT_NE(star.find("with yerrorbars pt 7 ps 1.5 lc 2 title \"CaP\""), std::string::npos) << star;
  EXPECT_NE(star.find("with lines lw 2 lc 1 title \"MOPS (CMA-ES)\""), std::string::npos) << star;
  // The hash run's setting is the star's (environment= is part of the task): one MOPS series.
  EXPECT_NE(ReadFile(fig / "performance.gp").find("title \"MOPS (CMA-ES)\", 'performance.dat' using 4:5 title \"CaP\""),
            std::string::npos)
      << ReadFile(fig / "performance.gp");
  EXPECT_NE(ReadFile(dir.path() / "report.csv").find(",CaP,"), std::string::npos);
  EXPECT_NE(ReadFile(dir.path() / "report.html").find("task=star,method=cap — CaP"), std::string::npos);
}

TEST(CliSweep, ALegendForASettingNoRunHasIsAnError) {
  testing::TempDir dir;
  dir.Write("configs/optimizer/cmaes.yaml", "plugin: cmaes\n");
  dir.Write("configs/experiments/base.yaml", "defaults: {optimizer: cmaes}\nmethod: {plugin: bbo, options: {budget: 20}}\n");
  const auto sweep = dir.Write("configs/sweeps/s.yaml", "base: ../experiments/base.yaml\nseeds: [1]\n"
                                                        "axes:\n  optimizer: [cmaes]\nlegends:\n  optimizer=cmaez: CMA-ES\n");
  const auto r = testing::RunCli({"validate", sweep.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(sweep.string() + ":6:3: legend for 'optimizer=cmaez', which no run of the sweep has; settings: "
                       "optimizer=cmaes. Did you mean 'optimizer=cmaes'?"),
            std::string::npos)
      << r.err;
}

TEST(CliSweep, RunsEveryRunResumesAndReports) {
  testing::TempDir dir;
  dir.Write("configs/optimizer/cmaes.yaml", "plugin: cmaes\n");
  dir.Write("configs/optimizer/random_search.yaml", "plugin: random_search\n");
  dir.Write("configs/experiments/base.yaml", "defaults: {optimizer: cmaes}\n"
                                             "method: {plugin: bbo, options: {budget: 60, function: sphere, dimension: 3, x0: 1}}\n");
  const auto sweep = dir.Write("configs/sweeps/s.yaml", "base: ../experiments/base.yaml\nseeds: [1, 2]\n"
                                                        "axes:\n  optimizer: [cmaes, random_search]\n");
  const std::string out = (dir.path() / "sweep").string();
  auto r = testing::RunCli({"--quiet", "sweep", sweep.string(), "--jobs", "2", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(fs::exists(dir.path() / "sweep" / ("run_" + std::to_string(i)) / "result.json")) << i;
  }
  // Resume: a run whose record is gone runs again; completed ones are skipped.
  fs::remove(dir.path() / "sweep" / "run_2" / "run.json");
  const auto before = fs::last_write_time(dir.path() / "sweep" / "run_0" / "result.json");
  r = testing::RunCli({"sweep", sweep.string(), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 runs already completed; 1 to run"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(dir.path() / "sweep" / "run_0" / "result.json"), before);
  EXPECT_TRUE(fs::exists(dir.path() / "sweep" / "run_2" / "run.json"));
  r = testing::RunCli({"report", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| optimizer=cmaes | 2 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| optimizer=random_search | 2 |"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir.path() / "sweep" / "report.csv"));
  // Cost over evaluations: median and band per optimiser, from each run's evaluations.csv.
  EXPECT_GT(fs::file_size(dir.path() / "sweep" / "figures" / "cost_all.png"), 100u);
  EXPECT_GT(fs::file_size(dir.path() / "sweep" / "figures" / "cost_all.svg"), 100u);
  std::ifstream curve(dir.path() / "sweep" / "figures" / "cost_all_0.dat");
  std::string line;
  int points = 0;
  while (std::getline(curve, line)) points += line[0] != '#';
  EXPECT_EQ(points, 60);  // the budget: one point per evaluation

  // One run of the sweep by index, as a Slurm array task runs it.
  r = testing::RunCli({"--quiet", "run", sweep.string(), "--sweep-index", "3", "--out", (dir.path() / "one").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json one = nlohmann::json::parse(ReadFile(dir.path() / "one" / "run.json"));
  EXPECT_EQ(one.dump().find("random_search") != std::string::npos, true) << one.dump();
  r = testing::RunCli({"run", sweep.string(), "--sweep-index", "4"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--sweep-index 4 is out of range: sweep 's' (" + sweep.string() + ") has 4 runs, 0 to 3"),
            std::string::npos)
      << r.err;
  // A run of the sweep directory whose sweep file was edited since is refused.
  dir.Write("configs/sweeps/s.yaml", "base: ../experiments/base.yaml\nseeds: [1, 2]\n"
                                     "axes:\n  optimizer: [random_search, cmaes]\n");
  r = testing::RunCli({"run", sweep.string(), "--sweep-index", "0", "--out", out + "/run_0_again"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is no longer the run"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "sweep" / "run_0_again"));
  // Resuming the edited sweep redoes the runs whose plan changed (0-3 swapped optimizers) only.
  r = testing::RunCli({"sweep", sweep.string(), "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("4 completed runs are not the runs this sweep now plans"), std::string::npos) << r.err;
  const nlohmann::json redone = nlohmann::json::parse(ReadFile(dir.path() / "sweep" / "run_0" / "run.json"));
  EXPECT_NE(redone.dump().find("random_search"), std::string::npos);
  r = testing::RunCli({"sweep", sweep.string(), "--out", out});
  EXPECT_NE(r.err.find("4 runs already completed; 0 to run"), std::string::npos) << r.err;
  // A bad axis value fails before any run.
  const auto bad = dir.Write("configs/sweeps/b.yaml", "base: ../experiments/base.yaml\naxes:\n  method.options.budget: [10, -1]\n");
  r = testing::RunCli({"sweep", bad.string(), "--out", (dir.path() / "bad").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir.path() / "bad" / "run_0"));
}

// Killing a sweep ends its runs too (they are not left running, reparented to init), and each
// records itself as failed; a run killed outright is recorded as failed by its sweep.
TEST(CliSweep, KilledSweepsAndRunsAreRecordedAsFailed) {
  testing::TempDir dir;
  const fs::path base = fs::path(MOPS_SOURCE_DIR) / "configs/experiments/draw_star.yaml";
  const auto sweep = dir.Write("long.yaml", "base: " + base.string() + "\nseeds: [1, 2]\n"
                                            "overrides: {method.options.budget: 1000000, method.options.max_feedbacks: 0,"
                                            " method.options.stop_at_target: false, run.workers: 1, llm.options.start: 1}\n");
  auto start = [&](const fs::path& out) {
    const pid_t pid = fork();
    if (pid == 0) {
      if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(127);
      execl(MOPS_CLI, MOPS_CLI, "--quiet", "sweep", sweep.c_str(), "--jobs", "2", "--out", out.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    return pid;
  };
  auto rows = [](const fs::path& csv) {
    std::ifstream in(csv);
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  };
  auto status = [](const fs::path& run) {
    try {
      return nlohmann::json::parse(ReadFile(run / "run.json")).value("status", "");
    } catch (...) {
      return std::string();
    }
  };
  auto wait_for = [](const std::function<bool()>& done) {
    for (int i = 0; i < 600 && !done(); ++i) usleep(50000);
    return done();
  };
  // 1. SIGKILL the sweep: both runs stop and record "failed".
  const fs::path out = dir.path() / "killed";
  const pid_t sweep_pid = start(out);
  ASSERT_TRUE(wait_for([&] { return rows(out / "run_0/evaluations.csv") > 2 && rows(out / "run_1/evaluations.csv") > 2; }));
  kill(sweep_pid, SIGKILL);
  waitpid(sweep_pid, nullptr, 0);
  EXPECT_TRUE(wait_for([&] { return status(out / "run_0") == "failed" && status(out / "run_1") == "failed"; }))
      << status(out / "run_0") << " " << status(out / "run_1");
  for (const char* r : {"run_0", "run_1"}) {
    const auto run = nlohmann::json::parse(ReadFile(out / r / "run.json"));
    EXPECT_NE(run.value("message", "").find("stopped by a signal"), std::string::npos) << run.dump();
    const long long child = run.value("pid", 0LL);
    EXPECT_TRUE(wait_for([&] { return child > 0 && kill(static_cast<pid_t>(child), 0) != 0; })) << "run " << r << " still running";
  }
  // 2. SIGKILL one run: its sweep records it as failed.
  const fs::path out2 = dir.path() / "one";
  const pid_t sweep2 = start(out2);
  ASSERT_TRUE(wait_for([&] { return rows(out2 / "run_0/evaluations.csv") > 2; }));
  const long long child = nlohmann::json::parse(ReadFile(out2 / "run_0/run.json")).value("pid", 0LL);
  ASSERT_GT(child, 0);
  kill(static_cast<pid_t>(child), SIGKILL);
  EXPECT_TRUE(wait_for([&] { return status(out2 / "run_0") == "failed"; }));
  EXPECT_NE(nlohmann::json::parse(ReadFile(out2 / "run_0/run.json")).value("message", "").find("killed by signal 9"),
            std::string::npos);
  kill(sweep2, SIGTERM);
  waitpid(sweep2, nullptr, 0);
}

}  // namespace
}  // namespace mops
