#include "mops/runner.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "mops/error.hpp"
#include "mops/evaluation.hpp"
#include "mops/log.hpp"
#include "mops/meta_loop.hpp"
#include "mops/optimizer.hpp"
#include "mops/run_record.hpp"
#include "mops/test_functions.hpp"

namespace mops {
namespace {

std::string CsvEscape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Method `bbo`: the optimiser on a built-in test function.
RunOutcome RunBbo(const Experiment& experiment, const PluginRegistry& registry, RunRecord& record) {
  const ExperimentSettings& s = experiment.settings;
  const PluginSelection& opt = *experiment.Plugin(PluginKind::kOptimizer);
  PluginPtr<Optimizer> optimizer = registry.Create<Optimizer>(
      opt.name, &opt.given, OptionsContext{"optimizer.options", "optimizer/" + opt.name, opt.where});

  OptimizerProblem problem;
  problem.x0.assign(static_cast<std::size_t>(s.benchmark.dimension), s.benchmark.x0);
  problem.budget = s.run.budget;
  problem.target = s.benchmark.target;
  const std::string function = s.benchmark.function;
  const ObjectiveFunction objective = [&function](const std::vector<double>& x, std::int64_t) {
    return EvaluateTestFunction(function, x.data(), static_cast<int>(x.size()));
  };

  std::ostringstream csv;
  csv << "index,value,ok,error,seconds";
  for (int i = 0; i < s.benchmark.dimension; ++i) csv << ",x" << i;
  csv << "\n";
  ProgressLine progress;
  ParallelEvaluator evaluator(s.run.workers);
  const Rng root(static_cast<std::uint64_t>(s.seed));
  const MinimizeResult result = Minimize(
      *optimizer, problem, root.Derive("optimizer"), objective, evaluator, s.run.penalty,
      [&](const std::vector<EvaluationRecord>& batch, const Optimizer& o) {
        for (const EvaluationRecord& r : batch) {
          csv << r.index << "," << Number(r.value) << "," << (r.ok ? 1 : 0) << "," << CsvEscape(r.error) << ","
              << Number(r.seconds);
          for (double xi : r.x) csv << "," << Number(xi);
          csv << "\n";
        }
        char line[160];
        std::snprintf(line, sizeof line, "bbo %s/%s: %lld/%lld evaluations, best %.6g", opt.name.c_str(),
                      function.c_str(), static_cast<long long>(o.evaluations()),
                      static_cast<long long>(problem.budget), o.best().value);
        progress.Update(line);
      });
  progress.Finish();
  WriteFileAtomic(record.directory() / "evaluations.csv", csv.str());

  RunOutcome outcome;
  outcome.directory = record.directory();
  outcome.best_cost = result.best.value;
  outcome.success = s.benchmark.target ? result.best.value <= *s.benchmark.target : true;
  nlohmann::json j;
  j["method"] = s.method;
  j["seed"] = s.seed;
  j["function"] = function;
  j["dimension"] = s.benchmark.dimension;
  j["optimizer"] = opt.name;
  j["best_cost"] = result.best.value;
  j["best_params"] = result.best.x;
  j["evaluations"] = result.evaluations;
  j["failed_evaluations"] = result.failures;
  if (s.benchmark.target) j["target"] = *s.benchmark.target;
  j["success"] = outcome.success;
  j["stop_reasons"] = nlohmann::json::array();
  for (const StopReason& r : result.stop_reasons) j["stop_reasons"].push_back({{"name", r.name}, {"detail", r.detail}});
  j["wall_s"] = result.wall_seconds;
  j["optimizer_overhead_us_per_eval"] =
      result.evaluations > 0 ? 1e6 * result.optimizer_seconds / static_cast<double>(result.evaluations) : 0.0;
  j["workers"] = evaluator.workers();
  WriteFileAtomic(record.directory() / "result.json", j.dump(2) + "\n");
  record.Finish("completed", "", j.dump());
  LogInfo("best cost " + Number(result.best.value) + " after " + std::to_string(result.evaluations) +
          " evaluations (" + (result.stop_reasons.empty() ? std::string("?") : result.stop_reasons.front().name) + ")");
  return outcome;
}

}  // namespace

RunOutcome RunExperiment(const Experiment& experiment, const PluginRegistry& registry, const RunRequest& request) {
  const std::filesystem::path dir =
      CreateRunDirectory(request.out, experiment.settings.name, experiment.settings.seed);
  RunRecord record(dir, experiment, request.command_line);
  try {
    if (experiment.settings.method == "bbo") return RunBbo(experiment, registry, record);
    if (experiment.settings.method == "mops" || experiment.settings.method == "proc3s" ||
        experiment.settings.method == "cap") {
      return RunMetaLoop(experiment, registry, record);
    }
    throw Error("method '" + experiment.settings.method + "' cannot be run by this build");
  } catch (const std::exception& e) {
    record.Finish("failed", e.what(), "");
    throw;
  }
}

}  // namespace mops
