// The meta loop end to end through `mops run`, on small budgets: feedback after a broken reply,
// the run directory's record, and CaP's single evaluation.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "mops/run_record.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;
using testing::TempDir;

const std::string kStar = R"(    ```python
    def gen_plan(state, center, outer_radius, offsets):
        import math
        cx, cy = center
        pts = []
        for k in range(10):
            r = outer_radius if k % 2 == 0 else outer_radius / 2
            a = math.pi / 2 + k * math.pi / 5
            pts.append((cx + r * math.cos(a) + offsets[k][0], cy + r * math.sin(a) + offsets[k][1]))
        return [Action("draw_line", [*pts[k], *pts[(k + 1) % 10]]) for k in range(10)]

    def gen_initial_guess(initial):
        return {"center": [0.32, 0.24], "outer_radius": 0.18, "offsets": [[0.0, 0.0] for _ in range(10)]}
    ```
)";

std::string Experiment(const std::string& method, const std::string& replies, int budget) {
  return "seed: 3\ndefaults: {optimizer: cmaes, solver: aula, simulator: kinematic}\n"
         "llm: {plugin: replay, options: {transcript: " + replies + "}}\nenvironment: {plugin: draw}\n"
         "task: {plugin: star}\nrun: {workers: 2}\n"
         "method: {plugin: " + method + ", options: {budget: " + std::to_string(budget) + ", max_feedbacks: 1}}\n";
}

// evaluations.csv as cells per row, without the timing columns (seconds … cost_s).
std::vector<std::vector<std::string>> Rows(const fs::path& csv) {
  std::ifstream in(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    bool quoted = false;
    std::string cell;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += ch;
      }
    }
    cells.push_back(cell);
    if (cells.size() > 13) cells.erase(cells.begin() + 7, cells.begin() + 13);
    rows.push_back(cells);
  }
  return rows;
}

class MetaLoop : public ::testing::Test {
 protected:
  // The shipped optimizer, solver and simulator presets, for experiments that pick them.
  void CopyPresets() {
    for (const char* group : {"optimizer", "solver", "simulator"}) {
      fs::create_directories(dir_.path() / "configs" / group);
      for (const auto& e : fs::directory_iterator(fs::path(MOPS_SOURCE_DIR) / "configs" / group)) {
        fs::copy_file(e.path(), dir_.path() / "configs" / group / e.path().filename(),
                      fs::copy_options::overwrite_existing);
      }
    }
  }
  TempDir dir_;
};

TEST_F(MetaLoop, ABrokenReplyIsFedBackAndTheRunIsRecorded) {
  CopyPresets();
  dir_.Write("t/replies.yaml", "replies:\n  - |\n    ```python\n    def gen_plan(state, x):\n        return [Action(\"draw_line\", [x]]\n    ```\n  - |\n" + kStar);
  const fs::path config = dir_.Write("configs/experiments/e.yaml", Experiment("mops", "../../t/replies.yaml", 40));
  const fs::path out = dir_.path() / "run";
  const auto r = RunCli({"--quiet", "run", config.string(), "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"config.yaml", "run.json", "transcript.jsonl", "evaluations.csv", "result.json", "camera.png",
                        "cost_attempt_2.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto result = nlohmann::json::parse(ReadFile(out / "result.json"));
  EXPECT_EQ(result["method"], "mops");
  EXPECT_EQ(result["attempts"], 2);
  EXPECT_EQ(result["per_attempt"][0]["status"], "program_error");
  EXPECT_NE(result["per_attempt"][0]["error"].get<std::string>().find("SyntaxError at program line 2"), std::string::npos);
  EXPECT_EQ(result["best_attempt"], 2);
  EXPECT_EQ(result["evaluations"], 40);
  EXPECT_EQ(result["outcome"]["strokes"].size(), 10u);
  EXPECT_EQ(result["best_params"]["offsets"].size(), 10u);
  EXPECT_LT(result["best_cost"].get<double>(), 100.0);
  // The second request carried the error back to the LLM.
  std::ifstream transcript(out / "transcript.jsonl");
  std::string first, second;
  std::getline(transcript, first);
  std::getline(transcript, second);
  const auto request = nlohmann::json::parse(second)["messages"];
  EXPECT_NE(request.back()["content"].get<std::string>().find("SyntaxError at program line 2"), std::string::npos);
  // One CSV row per evaluation, plus the header.
  std::ifstream csv(out / "evaluations.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 41);
}

TEST_F(MetaLoop, SameSeedSameResultWhateverTheWorkers) {
  CopyPresets();
  dir_.Write("t/replies.yaml", "replies:\n  - |\n" + kStar);
  const fs::path config = dir_.Write("configs/experiments/e.yaml", Experiment("mops", "../../t/replies.yaml", 30));
  const auto a = RunCli({"--quiet", "run", config.string(), "run.workers=1", "--out", (dir_.path() / "a").string()});
  const auto b = RunCli({"--quiet", "run", config.string(), "run.workers=2", "--out", (dir_.path() / "b").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ra = nlohmann::json::parse(ReadFile(dir_.path() / "a/result.json"));
  const auto rb = nlohmann::json::parse(ReadFile(dir_.path() / "b/result.json"));
  EXPECT_EQ(ra["best_cost"], rb["best_cost"]);
  EXPECT_EQ(ra["best_params"], rb["best_params"]);
  // Every evaluation alike (warm starts included: they only see complete batches), timings aside.
  EXPECT_EQ(Rows(dir_.path() / "a/evaluations.csv"), Rows(dir_.path() / "b/evaluations.csv"));
}

// Warm starts (run.warm_start, on by default): the first batch has nothing to start from and is
// solved as cold runs solve it; later batches start from their nearest earlier candidates and need
// far fewer solver iterations.
TEST_F(MetaLoop, WarmStartsSaveSolverIterationsAfterTheFirstBatch) {
  CopyPresets();
  dir_.Write("t/replies.yaml", "replies:\n  - |\n" + kStar);
  const fs::path config = dir_.Write("configs/experiments/e.yaml", Experiment("mops", "../../t/replies.yaml", 40));
  const auto warm = RunCli({"--quiet", "run", config.string(), "--out", (dir_.path() / "warm").string()});
  const auto cold =
      RunCli({"--quiet", "run", config.string(), "run.warm_start=false", "--out", (dir_.path() / "cold").string()});
  ASSERT_EQ(warm.exit_code, 0) << warm.err;
  ASSERT_EQ(cold.exit_code, 0) << cold.err;
  const auto w = Rows(dir_.path() / "warm/evaluations.csv"), c = Rows(dir_.path() / "cold/evaluations.csv");
  ASSERT_EQ(w.size(), 41u);
  ASSERT_EQ(c.size(), 41u);
  EXPECT_EQ(w[1], c[1]);  // evaluation 0 is in the first batch
  long warm_iterations = 0, cold_iterations = 0;
  for (std::size_t i = 21; i < w.size(); ++i) {  // past CMA-ES's first batch (13 candidates here)
    warm_iterations += std::stol(w[i][6]);
    cold_iterations += std::stol(c[i][6]);
  }
  EXPECT_GT(cold_iterations, 0);
  EXPECT_LT(warm_iterations, 0.8 * cold_iterations);
}

// The validation stage: the best distinct candidates are evaluated again in the validation
// simulator (a preset of the experiment's configs); the attempt's verdict is the best validated
// cost, beside its screening cost, and evaluations.csv holds the re-evaluations as stage
// "validate" rows with the index of the candidate they validate.
TEST_F(MetaLoop, TheValidationStageDecidesTheVerdict) {
  CopyPresets();
  dir_.Write("configs/simulator/strict.yaml", "plugin: kinematic\noptions: {contact_tolerance: 1.0e-5}\n");
  dir_.Write("t/replies.yaml", "replies:\n  - |\n" + kStar);
  const fs::path config = dir_.Write("configs/experiments/e.yaml", Experiment("mops", "../../t/replies.yaml", 30));
  const fs::path out = dir_.path() / "run";
  const auto r = RunCli({"--quiet", "run", config.string(), "run.validate.simulator=strict", "run.validate.top_k=3",
                         "method.options.max_feedbacks=0", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = nlohmann::json::parse(ReadFile(out / "result.json"));
  ASSERT_TRUE(result.contains("validation")) << result.dump();
  EXPECT_EQ(result["validation"]["simulator"], "strict");
  EXPECT_EQ(result["validation"]["plugin"], "kinematic");
  const auto& candidates = result["per_attempt"][0]["validation"]["candidates"];
  ASSERT_EQ(candidates.size(), 3u);
  double best_validated = INFINITY, screened_of_best = NAN;
  for (const auto& c : candidates) {
    if (c["validated_cost"].get<double>() < best_validated) {
      best_validated = c["validated_cost"].get<double>();
      screened_of_best = c["screened_cost"].get<double>();
    }
  }
  EXPECT_EQ(result["best_cost"].get<double>(), best_validated);
  EXPECT_EQ(result["validation"]["validated_cost"].get<double>(), best_validated);
  EXPECT_EQ(result["validation"]["screened_cost"].get<double>(), screened_of_best);
  EXPECT_EQ(result["evaluations"], 30);  // the optimiser's; validations are not counted

  // Rows: 30 screened, then 3 validations of screened candidates (same index, same parameters).
  std::ifstream csv(out / "evaluations.csv");
  std::vector<std::vector<std::string>> screen, again;
  std::string header;
  std::getline(csv, header);
  EXPECT_TRUE(header.size() > 6 && header.substr(header.size() - 6) == ",stage") << header;
  for (const auto& row : Rows(out / "evaluations.csv")) {
    if (row.back() == "screen") screen.push_back(row);
    if (row.back() == "validate") again.push_back(row);
  }
  ASSERT_EQ(screen.size(), 30u);
  ASSERT_EQ(again.size(), 3u);
  for (const auto& v : again) {
    const auto it = std::find_if(screen.begin(), screen.end(), [&v](const auto& s) { return s[1] == v[1]; });
    ASSERT_NE(it, screen.end()) << "validated index " << v[1];
    EXPECT_EQ((*it)[it->size() - 2], v[v.size() - 2]) << "the same parameters";
  }
}

// With a validation stage, stopping at the target is the validation's verdict too: the screen
// reaching the target only starts validating its best candidates (after every batch), and the
// attempt stops once one of them meets it — at once when the validator agrees with the screen,
// never when it does not (the whole budget is spent, as without stop_at_target).
TEST_F(MetaLoop, WithAValidationStageTheTargetIsMetByAValidatedCost) {
  CopyPresets();
  dir_.Write("configs/simulator/same.yaml", "plugin: kinematic\n");
  dir_.Write("configs/simulator/never.yaml", "plugin: kinematic\noptions: {contact_tolerance: 1.0e-9}\n");
  dir_.Write("t/replies.yaml", "replies:\n  - |\n" + kStar);
  const fs::path config = dir_.Write("configs/experiments/e.yaml", Experiment("mops", "../../t/replies.yaml", 80));
  auto run = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {"--quiet", "run", config.string(), "method.options.max_feedbacks=0",
                                     "method.options.target=40", "--out", (dir_.path() / name).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = RunCli(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(ReadFile(dir_.path() / name / "result.json"));
  };
  const auto plain = run("plain", {});
  const auto same = run("same", {"run.validate.simulator=same", "run.validate.top_k=2"});
  const auto never = run("never", {"run.validate.simulator=never", "run.validate.top_k=2"});
  const std::int64_t stopped = plain["evaluations"].get<std::int64_t>();
  ASSERT_LT(stopped, 80) << "the screen alone reaches the target early";
  EXPECT_TRUE(plain["success"].get<bool>());
  // The same simulator validates: the first batch at the target stops it, as the screen would.
  EXPECT_EQ(same["evaluations"].get<std::int64_t>(), stopped);
  EXPECT_TRUE(same["success"].get<bool>());
  EXPECT_NE(same.dump().find("validated_target"), std::string::npos) << same.dump();
  // A validator whose pen never touches the board: validated costs never meet it, the budget is spent.
  // Screening to the end (no fallback), the top candidates are validated after every batch.
  const auto kept = run("kept", {"run.validate.simulator=never", "run.validate.top_k=2", "run.validate.fallback_after=0"});
  EXPECT_EQ(kept["evaluations"].get<std::int64_t>(), 80);
  EXPECT_FALSE(kept["success"].get<bool>());
  EXPECT_GT(kept["per_attempt"][0]["validation"]["candidates"].size(), 2u) << "validated after every batch";
  EXPECT_TRUE(kept["per_attempt"][0]["validation"]["fallback"].is_null());
  // With the default fallback, three refuting rounds hand the rest of the budget to the validator:
  // a fresh optimiser whose evaluations are numbered after the screen's, rows of stage "fallback".
  EXPECT_EQ(never["evaluations"].get<std::int64_t>(), 80);
  EXPECT_FALSE(never["success"].get<bool>());
  const auto& attempt = never["per_attempt"][0];
  ASSERT_FALSE(attempt["validation"]["fallback"].is_null()) << attempt.dump();
  const std::int64_t at = attempt["validation"]["fallback"]["after_evaluations"].get<std::int64_t>();
  EXPECT_LT(at, 80);
  EXPECT_EQ(attempt["validation"]["fallback"]["evaluations"].get<std::int64_t>(), 80 - at);
  EXPECT_NE(attempt["stop_reasons"].dump().find("screen_refuted"), std::string::npos) << attempt.dump();
  EXPECT_LT(attempt["validation"]["candidates"].size(), kept["per_attempt"][0]["validation"]["candidates"].size());
  std::set<std::int64_t> screened, fallback;
  std::ifstream csv(dir_.path() / "never" / "evaluations.csv", std::ios::binary);
  std::vector<std::string> f;
  ASSERT_TRUE(ReadCsvRecord(csv, &f));
  ASSERT_TRUE(f.size() > 2 && f[1] == "index" && f.back() == "stage");
  while (ReadCsvRecord(csv, &f)) {
    if (f.back() == "screen") screened.insert(std::stoll(f[1]));
    if (f.back() == "fallback") fallback.insert(std::stoll(f[1]));
  }
  EXPECT_EQ(static_cast<std::int64_t>(screened.size()), at);
  EXPECT_EQ(static_cast<std::int64_t>(fallback.size()), 80 - at);
  ASSERT_FALSE(fallback.empty());
  EXPECT_EQ(*fallback.begin(), at) << "numbered after the screen's";
  EXPECT_EQ(*fallback.rbegin(), 79);
}

// A run whose LLM never answered did not run the method: it ends "failed", with a non-zero exit,
// and its record says why.
TEST_F(MetaLoop, ARunWhoseLlmNeverAnsweredFails) {
  CopyPresets();
  const fs::path config = dir_.Write(
      "configs/experiments/e.yaml",
      "seed: 3\ndefaults: {method: mops, optimizer: cmaes, solver: aula, simulator: kinematic}\n"
      "llm: {plugin: openai, options: {base_url: 'http://127.0.0.1:9', max_retries: 0, connect_timeout_s: 2}}\n"
      "environment: {plugin: draw}\ntask: {plugin: star}\n");
  fs::create_directories(dir_.path() / "configs/method");
  fs::copy_file(fs::path(MOPS_SOURCE_DIR) / "configs/method/mops.yaml", dir_.path() / "configs/method/mops.yaml");
  const auto r = RunCli({"--quiet", "run", config.string(), "--out", (dir_.path() / "out").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("the LLM never answered"), std::string::npos) << r.err;
  const auto run = nlohmann::json::parse(ReadFile(dir_.path() / "out/run.json"));
  EXPECT_EQ(run["status"], "failed");
  const auto result = nlohmann::json::parse(ReadFile(dir_.path() / "out/result.json"));
  EXPECT_EQ(result["per_attempt"][0]["status"], "llm_error");
  EXPECT_EQ(result["evaluations"], 0);
}

// The run's stop condition: a time limit, and Ctrl-C, end the run between evaluations with its
// record written (what was evaluated, the best so far); a signal makes the run "failed".
TEST_F(MetaLoop, ATimeLimitOrASignalStopsTheRunWithItsRecord) {
  CopyPresets();
  dir_.Write("t/replies.yaml", "replies:\n  - |\n" + kStar);
  const fs::path config = dir_.Write("configs/experiments/e.yaml", Experiment("mops", "../../t/replies.yaml", 100000));
  // 2 s: time for the worker to start and a first batch even on a loaded machine (with 1 s a busy CI
  // host once ran none), far below what 100000 evaluations need; the target does not stop the run
  // (with 3 s a quiet host reached it first).
  const auto limited = RunCli({"--quiet", "run", config.string(), "run.time_limit_s=2", "method.options.max_feedbacks=0",
                               "method.options.stop_at_target=false", "--out", (dir_.path() / "limited").string()});
  ASSERT_EQ(limited.exit_code, 0) << limited.err;
  const auto result = nlohmann::json::parse(ReadFile(dir_.path() / "limited/result.json"));
  EXPECT_LT(result["evaluations"].get<int>(), 100000);
  EXPECT_GT(result["evaluations"].get<int>(), 0);
  const auto& reasons = result["per_attempt"][0]["stop_reasons"];
  ASSERT_TRUE(reasons.is_array() && !reasons.empty()) << result.dump();
  EXPECT_EQ(reasons.back(), "stopped");

  const fs::path out = dir_.path() / "interrupted";
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) _exit(127);
    execl(MOPS_CLI, MOPS_CLI, "--quiet", "run", config.c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for a few evaluations, then Ctrl-C.
  for (int i = 0; i < 600; ++i) {
    std::ifstream csv(out / "evaluations.csv");
    int rows = 0;
    for (std::string line; std::getline(csv, line);) ++rows;
    if (rows > 3) break;
    usleep(50000);
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const auto run = nlohmann::json::parse(ReadFile(out / "run.json"));
  EXPECT_EQ(run["status"], "failed");
  EXPECT_NE(run["message"].get<std::string>().find("stopped by a signal"), std::string::npos);
  const auto stopped = nlohmann::json::parse(ReadFile(out / "result.json"));
  EXPECT_LT(stopped["evaluations"].get<int>(), 100000);
}

}  // namespace
}  // namespace mops
