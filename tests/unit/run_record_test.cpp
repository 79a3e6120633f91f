#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>

#include "mops/error.hpp"
#include "mops/run_record.hpp"
#include "mops/runner.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
using testing::BuiltinRegistry;
using testing::TempDir;

TEST(RunRecord, AtomicWriteReplacesAndLeavesNoTemporaryFile) {
  TempDir dir;
  const fs::path p = dir.path() / "run.json";
  WriteFileAtomic(p, "first");
  WriteFileAtomic(p, "second");
  EXPECT_EQ(ReadFile(p), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteFileAtomic(dir.path() / "missing" / "x", "y"), Error);
}

TEST(RunRecord, RefusesToReuseANonEmptyDirectory) {
  TempDir dir;
  dir.Write("out/existing.txt", "keep me");
  EXPECT_THROW(CreateRunDirectory(dir.path() / "out", "x", 1), Error);
  EXPECT_EQ(ReadFile(dir.path() / "out" / "existing.txt"), "keep me");
  EXPECT_EQ(CreateRunDirectory(dir.path() / "fresh", "x", 1), dir.path() / "fresh");
}

TEST(RunRecord, BboRunLeavesACompleteRecord) {
  TempDir dir;
  dir.Write("configs/optimizer/cmaes.yaml", "plugin: cmaes\n");
  const fs::path file = dir.Write("configs/experiments/e.yaml",
                                  "defaults: {optimizer: cmaes}\nseed: 5\nrun: {workers: 2}\n"
                                  "method: {plugin: bbo, options: {function: sphere, dimension: 4, x0: 1, target: 1e-30, budget: 300}}\n"
                                  "optimizer: {options: {sigma0: 0.5}}\n");
  const Experiment e = ValidateExperiment(ComposeExperiment(file, ParseOverrides({"seed=6"})), BuiltinRegistry());
  const RunOutcome out = RunExperiment(e, BuiltinRegistry(), RunRequest{dir.path() / "run", "mops run e.yaml seed=6"});
  EXPECT_FALSE(out.success);  // the target is out of reach within 300 evaluations
  for (const char* f : {"config.yaml", "overrides.yaml", "run.json", "result.json", "evaluations.csv"}) {
    EXPECT_TRUE(fs::exists(out.directory / f)) << f;
  }
  const auto run = nlohmann::json::parse(ReadFile(out.directory / "run.json"));
  EXPECT_EQ(run["status"], "completed");
  EXPECT_EQ(run["seed"], 6);
  EXPECT_EQ(run["overrides"][0], "seed=6");
  EXPECT_EQ(run["plugins"][0]["kind"], "method");
  EXPECT_EQ(run["plugins"][0]["name"], "bbo");
  EXPECT_EQ(run["plugins"][1]["name"], "cmaes");
  EXPECT_FALSE(run["plugins"][1]["fingerprint"].get<std::string>().empty());
  EXPECT_EQ(run["summary"]["evaluations"], 300);
  EXPECT_GT(run["duration_s"].get<double>(), 0.0);
  EXPECT_FALSE(run["machine"]["cpu"].get<std::string>().empty());
  const auto result = nlohmann::json::parse(ReadFile(out.directory / "result.json"));
  EXPECT_EQ(result["evaluations"], 300);
  std::ifstream csv(out.directory / "evaluations.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 301);
  const ConfigNode config = LoadYamlFile(out.directory / "config.yaml");
  EXPECT_EQ(config.Find("seed")->scalar(), "6");
  EXPECT_EQ(config.Find("optimizer")->Find("options")->Find("sigma0")->scalar(), "0.5");

  // Same config and seed: identical evaluations, whatever the workers.
  const Experiment e1 = ValidateExperiment(ComposeExperiment(file, ParseOverrides({"seed=6", "run.workers=1"})),
                                           BuiltinRegistry());
  const RunOutcome again = RunExperiment(e1, BuiltinRegistry(), RunRequest{dir.path() / "run1", ""});
  auto values_of = [](const fs::path& csv_path) {
    std::ifstream in(csv_path);
    std::vector<std::string> rows;
    for (std::string line; std::getline(in, line);) {
      // drop the timing columns (seconds … cost_s, indices 7 to 12), keep everything else
      std::vector<std::string> cells;
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = line.find(',', start);
        cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      cells.erase(cells.begin() + 7, cells.begin() + 13);
      std::string joined;
      for (const auto& c : cells) joined += c + ",";
      rows.push_back(joined);
    }
    return rows;
  };
  EXPECT_EQ(values_of(out.directory / "evaluations.csv"), values_of(again.directory / "evaluations.csv"));
}

}  // namespace
}  // namespace mops

namespace mops {
namespace {

TEST(Base64, Rfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

}  // namespace
}  // namespace mops
