// `mops sweep` (local process pool, resumable) and `mops report` (a table over a sweep's runs).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <boost/dll/runtime_symbol_info.hpp>
#include <fcntl.h>

#include <cstring>
#include <sstream>

#include "commands.hpp"
#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/log.hpp"
#include "mops/registry.hpp"
#include "mops/run_record.hpp"

extern char** environ;

namespace mops::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct SweepArgs {
  std::string file;
  std::vector<std::string> overrides;
  std::string out;
  int jobs = 0;
};

std::string RunStatus(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / "run.json", ec)) return "missing";
  try {
    return json::parse(ReadFile(dir / "run.json")).value("status", "unknown");
  } catch (const std::exception&) {
    return "unreadable";
  }
}

int RunSweep(const GlobalFlags& flags, const SweepArgs& a) {
  std::vector<fs::path> dirs;
  for (const std::string& d : SearchPath(flags)) dirs.emplace_back(d);
  const PluginRegistry registry = PluginRegistry::Scan(dirs);
  const Sweep sweep = LoadSweep(a.file);
  const std::vector<Override> extra = ParseOverrides(a.overrides);
  ValidateSweep(sweep, extra, registry);  // every run is checked before any runs
  const fs::path out = a.out.empty() ? fs::path("sweeps") / sweep.name : fs::path(a.out);
  fs::create_directories(out);
  json manifest;
  manifest["sweep"] = fs::absolute(a.file).string();
  manifest["base"] = fs::absolute(sweep.base).string();
  manifest["name"] = sweep.name;
  manifest["runs"] = json::array();
  for (const SweepRun& run : sweep.runs) {
    json overrides = json::array();
    for (const Override& o : run.overrides) overrides.push_back(o.text);
    for (const std::string& o : a.overrides) overrides.push_back(o);
    manifest["runs"].push_back({{"index", run.index}, {"label", run.label}, {"dir", "run_" + std::to_string(run.index)},
                                {"overrides", overrides}});
  }
  WriteFileAtomic(out / "sweep.json", manifest.dump(2) + "\n");

  const std::string self = boost::dll::program_location().string();
  const int jobs = a.jobs > 0 ? a.jobs : 1;
  std::vector<std::size_t> todo;
  int skipped = 0;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const fs::path dir = out / ("run_" + std::to_string(i));
    if (RunStatus(dir) == "completed") {
      ++skipped;
      continue;
    }
    std::error_code ec;
    fs::remove_all(dir, ec);  // a failed or interrupted run starts again from nothing
    todo.push_back(i);
  }
  if (skipped) LogInfo(std::to_string(skipped) + " runs already completed; " + std::to_string(todo.size()) + " to run");
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int done = 0, failed = 0;
  ProgressLine progress;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = todo[next++];
      std::vector<std::string> args = {self, "--quiet"};
      for (const std::string& d : flags.plugin_dirs) {
        args.push_back("--plugin-path");
        args.push_back(d);
      }
      args.push_back("run");
      args.push_back(sweep.base.string());
      for (const auto& o : manifest["runs"][i]["overrides"]) args.push_back(o.get<std::string>());
      args.push_back("--out");
      args.push_back((out / ("run_" + std::to_string(i))).string());
      std::vector<char*> argv;
      for (std::string& s : args) argv.push_back(s.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t fa;
      posix_spawn_file_actions_init(&fa);
      const std::string log = (out / ("run_" + std::to_string(i) + ".log")).string();
      posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&fa, 1, 2);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, self.c_str(), &fa, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&fa);
      if (rc != 0) throw Error("cannot start " + self + ": " + std::strerror(rc));
      running[pid] = i;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (ok) {
      ++done;
    } else {
      ++failed;
      LogWarning("run " + std::to_string(it->second) + " (" + sweep.runs[it->second].label + ") failed; see " +
                 (out / ("run_" + std::to_string(it->second) + ".log")).string());
    }
    running.erase(it);
    progress.Update("sweep " + sweep.name + ": " + std::to_string(done + skipped) + " done, " + std::to_string(failed) +
                        " failed, " + std::to_string(running.size()) + " running, " +
                        std::to_string(todo.size() - next) + " waiting",
                    true);
  }
  progress.Finish();
  std::cout << out.string() << std::endl;
  LogInfo(std::to_string(done + skipped) + " of " + std::to_string(sweep.runs.size()) + " runs completed, " +
          std::to_string(failed) + " failed");
  return failed == 0 ? 0 : 1;
}

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

int RunReport(const std::string& sweep_dir) {
  const fs::path dir(sweep_dir);
  const json manifest = json::parse(ReadFile(dir / "sweep.json"));
  struct Group {
    std::vector<double> costs, evaluations, walls, performances;
    std::set<double> max_errors;
    int successes = 0, runs = 0;
  };
  std::map<std::string, Group> groups;
  std::vector<std::string> missing;
  for (const auto& run : manifest["runs"]) {
    std::string label = run["label"].get<std::string>();
    const std::size_t seed = label.find("seed=");
    std::string key = seed == std::string::npos ? label : label.substr(0, seed);
    while (!key.empty() && key.back() == ',') key.pop_back();
    if (key.empty()) key = "(base)";
    const fs::path result = dir / run["dir"].get<std::string>() / "result.json";
    if (!fs::exists(result)) {
      missing.push_back(run["dir"].get<std::string>() + " (" + label + ")");
      continue;
    }
    const json r = json::parse(ReadFile(result));
    Group& g = groups[key];
    ++g.runs;
    if (r.value("success", false)) ++g.successes;
    if (r.contains("best_cost") && r["best_cost"].is_number()) g.costs.push_back(r["best_cost"].get<double>());
    if (r.contains("normalised_performance") && r["normalised_performance"].is_number()) {
      g.performances.push_back(r["normalised_performance"].get<double>());
      if (r.contains("max_error") && r["max_error"].is_number()) g.max_errors.insert(r["max_error"].get<double>());
    }
    g.evaluations.push_back(r.value("evaluations", 0.0));
    g.walls.push_back(r.value("wall_s", 0.0));
  }
  auto stats = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x;
    m = v.empty() ? NAN : m / static_cast<double>(v.size());
    for (double x : v) s += (x - m) * (x - m);
    s = v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0;
    return std::pair<double, double>{m, s};
  };
  std::ostringstream md, csv;
  md << "| runs of | n | success | best cost (mean ± 1.96 std) | normalised performance (mean ± 1.96 std) | "
        "evaluations | wall s |\n|---|---|---|---|---|---|---|\n";
  csv << "group,runs,success_rate,cost_mean,cost_ci,performance_mean,performance_ci,max_error,evaluations_mean,"
         "wall_mean\n";
  std::set<double> all_max_errors;
  for (const auto& [key, g] : groups) {
    const auto [cm, cs] = stats(g.costs);
    const auto [em, es] = stats(g.evaluations);
    const auto [wm, ws] = stats(g.walls);
    (void)es;
    (void)ws;
    // Only runs whose task defines a maximum error have a performance (a task-less bbo run has none).
    const bool has_performance = !g.performances.empty();
    const auto [pm, ps] = stats(g.performances);
    all_max_errors.insert(g.max_errors.begin(), g.max_errors.end());
    const std::string max_error = g.max_errors.size() == 1 ? Fmt(*g.max_errors.begin()) : "";
    md << "| " << key << " | " << g.runs << " | " << g.successes << "/" << g.runs << " | " << Fmt(cm) << " ± "
       << Fmt(1.96 * cs) << " | " << (has_performance ? Fmt(pm) + " ± " + Fmt(1.96 * ps) : "–") << " | " << Fmt(em)
       << " | " << Fmt(wm) << " |\n";
    csv << '"' << key << "\"," << g.runs << "," << Fmt(static_cast<double>(g.successes) / g.runs) << "," << Fmt(cm) << ","
        << Fmt(1.96 * cs) << "," << (has_performance ? Fmt(pm) : "") << "," << (has_performance ? Fmt(1.96 * ps) : "")
        << "," << max_error << "," << Fmt(em) << "," << Fmt(wm) << "\n";
  }
  if (!all_max_errors.empty()) {
    md << "\nNormalised performance = 1 - log(1 + best cost) / log(1 + max error), clamped to [0, 1]; max error "
          "(defined by each task plugin, MaxError()):";
    for (double m : all_max_errors) md << " " << Fmt(m);
    md << ".\n";
  }
  if (!missing.empty()) {
    md << "\nMissing or failed runs:\n";
    for (const std::string& m : missing) md << "- " << m << "\n";
  }
  WriteFileAtomic(dir / "report.md", md.str());
  WriteFileAtomic(dir / "report.csv", csv.str());
  std::cout << md.str();
  return missing.empty() ? 0 : 1;
}

}  // namespace

void AddSweepCommands(CLI::App& app, const GlobalFlags& flags, int* exit_code) {
  static SweepArgs args;
  CLI::App* sweep = app.add_subcommand("sweep", "Run every run of a sweep on local processes (resumable)");
  sweep->add_option("config", args.file, "Sweep YAML file")->required()->check(CLI::ExistingFile);
  sweep->add_option("overrides", args.overrides, "key.path=value overrides for every run");
  sweep->add_option("--jobs", args.jobs, "Runs at once (default 1)");
  sweep->add_option("--out", args.out, "Sweep directory (default: sweeps/<name>)");
  sweep->callback([&flags, exit_code] {
    SetLogLevel(flags.quiet ? LogLevel::kError : flags.verbose ? LogLevel::kDebug : LogLevel::kInfo);
    try {
      *exit_code = RunSweep(flags, args);
    } catch (const ConfigError& e) {
      std::cerr << "error: invalid configuration\n" << e.what() << "\n";
      *exit_code = 2;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      *exit_code = 1;
    }
  });
  static std::string report_dir;
  CLI::App* report = app.add_subcommand("report", "Aggregate a sweep's runs into report.md and report.csv");
  report->add_option("sweep_dir", report_dir, "The directory `mops sweep` printed")->required()->check(CLI::ExistingDirectory);
  report->callback([exit_code] {
    try {
      *exit_code = RunReport(report_dir);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      *exit_code = 1;
    }
  });
}

}  // namespace mops::cli
