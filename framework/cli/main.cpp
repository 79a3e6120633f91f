// The mops command line: plugins, describe, validate, run, bench.
#include <malloc.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>

#include "commands.hpp"
#include "mops/conformance.hpp"
#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/log.hpp"
#include "mops/registry.hpp"
#include "mops/run_record.hpp"
#include "mops/runner.hpp"
#include "mops/suggest.hpp"

namespace mops::cli {
namespace fs = std::filesystem;

std::vector<std::string> SearchPath(const GlobalFlags& flags) {
  std::vector<std::string> dirs = flags.plugin_dirs;
  for (const fs::path& p : PluginRegistry::DefaultSearchPath()) dirs.push_back(p.string());
  return dirs;
}

namespace {

PluginRegistry LoadRegistry(const GlobalFlags& flags) {
  std::vector<fs::path> dirs;
  for (const std::string& d : SearchPath(flags)) dirs.emplace_back(d);
  return PluginRegistry::Scan(dirs);
}

std::string Pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

int Plugins(const GlobalFlags& flags, const std::string& kind_filter) {
  std::optional<PluginKind> only;
  if (!kind_filter.empty()) {
    only = ParsePluginKind(kind_filter);
    if (!only) {
      std::vector<std::string> kinds;
      for (PluginKind k : AllPluginKinds()) kinds.emplace_back(PluginKindName(k));
      std::cerr << "error: unknown plugin kind '" << kind_filter << "'; kinds: " << JoinNames(kinds) << "."
                << DidYouMean(kind_filter, kinds) << "\n";
      return 2;
    }
  }
  const PluginRegistry registry = LoadRegistry(flags);
  for (PluginKind kind : AllPluginKinds()) {
    if (only && kind != *only) continue;
    std::cout << PluginKindName(kind) << "\n";
    bool any = false;
    for (const PluginEntry& e : registry.plugins()) {
      if (e.info->kind != kind) continue;
      any = true;
      std::string name = e.info->name;
      if (!e.info->environment.empty()) name += " (" + e.info->environment + ")";
      if (!registry.Has(kind, e.info->name)) name += " [DUPLICATE]";
      std::cout << "  " << Pad(name, 22) << Pad(e.info->description, 58) << e.library_path.string() << "\n";
    }
    if (!any) std::cout << "  (none)\n";
  }
  bool header = false;
  for (const LoadProblem& p : registry.problems()) {
    if (p.severity == LoadProblem::Severity::kDebug && !flags.verbose) continue;
    if (only && !p.kind.empty() && p.kind != PluginKindName(*only)) continue;
    if (!header) std::cout << "problems\n";
    header = true;
    const char* level = p.severity == LoadProblem::Severity::kError     ? "error"
                        : p.severity == LoadProblem::Severity::kWarning ? "warning"
                                                                        : "debug";
    std::cout << "  [" << level << "] " << p.library_path.string() << ": " << p.message << "\n";
  }
  std::cout << "searched: ";
  for (std::size_t i = 0; i < registry.directories().size(); ++i) {
    std::cout << (i ? ":" : "") << registry.directories()[i].string();
  }
  std::cout << "\n";
  return 0;
}

std::string DefaultText(const OptionSpec& f) {
  if (f.type == OptionType::kSection) return "";
  return f.required ? "(required)" : f.default_text;
}

// Column widths of the options table: the longest entry of each column (nested names indented)
// up to a cap, plus two spaces; a longer entry (a long list of allowed values) pushes its row only.
struct Columns {
  std::size_t name = 4, type = 4, def = 7, range = 7;
  void Cap() {
    name = std::min<std::size_t>(name, 28);
    type = std::min<std::size_t>(type, 12);
    def = std::min<std::size_t>(def, 14);
    range = std::min<std::size_t>(range, 20);
  }
};

void MeasureSchema(const OptionsSchema& schema, std::size_t indent, Columns* c) {
  for (const OptionSpec& f : schema.fields) {
    c->name = std::max(c->name, indent + f.name.size());
    c->type = std::max(c->type, f.TypeText().size());
    c->def = std::max(c->def, DefaultText(f).size());
    c->range = std::max(c->range, f.RangeText().size());
    if (f.type == OptionType::kSection && f.section) MeasureSchema(*f.section, indent + 2, c);
  }
}

void PrintSchema(const OptionsSchema& schema, std::size_t indent, const Columns& c) {
  const std::string pad(indent, ' ');
  for (const OptionSpec& f : schema.fields) {
    std::cout << "  " << pad << Pad(f.name, c.name + 2 - indent) << Pad(f.TypeText(), c.type + 2)
              << Pad(DefaultText(f), c.def + 2) << Pad(f.RangeText(), c.range + 2) << f.description << "\n";
    if (f.type == OptionType::kSection && f.section) PrintSchema(*f.section, indent + 2, c);
  }
}

int Describe(const GlobalFlags& flags, const std::string& id) {
  const std::size_t slash = id.find('/');
  if (slash == std::string::npos) {
    std::cerr << "error: name the plugin as <kind>/<name>, e.g. optimizer/cmaes\n";
    return 2;
  }
  const std::optional<PluginKind> kind = ParsePluginKind(id.substr(0, slash));
  if (!kind) {
    std::cerr << "error: unknown plugin kind '" << id.substr(0, slash) << "'\n";
    return 2;
  }
  const PluginRegistry registry = LoadRegistry(flags);
  const PluginEntry& e = registry.Find(*kind, id.substr(slash + 1));
  std::cout << PluginKindName(*kind) << "/" << e.info->name << ": " << e.info->description << "\n";
  if (!e.info->environment.empty()) std::cout << "environment: " << e.info->environment << "\n";
  std::cout << "library: " << e.library_path.string() << "\n";
  std::cout << "fingerprint: " << e.fingerprint << "\n";
  if (e.info->schema->fields.empty()) {
    std::cout << "options: (none)\n";
    return 0;
  }
  std::cout << "options:\n";
  Columns columns;
  MeasureSchema(*e.info->schema, 0, &columns);
  columns.Cap();
  std::cout << "  " << Pad("name", columns.name + 2) << Pad("type", columns.type + 2) << Pad("default", columns.def + 2)
            << Pad("allowed", columns.range + 2) << "description\n";
  PrintSchema(*e.info->schema, 0, columns);
  return 0;
}

// The conformance checks on one found plugin; exit 1 when any fails.
int Check(const GlobalFlags& flags, const std::string& id) {
  const std::size_t slash = id.find('/');
  const std::optional<PluginKind> kind =
      slash == std::string::npos ? std::nullopt : ParsePluginKind(id.substr(0, slash));
  if (!kind) {
    std::cerr << "error: name the plugin as <kind>/<name>, e.g. task/star\n";
    return 2;
  }
  const PluginRegistry registry = LoadRegistry(flags);
  const PluginEntry& e = registry.Find(*kind, id.substr(slash + 1));
  std::cout << "checking " << id << " (" << e.library_path.string() << ")\n";
  int failed = 0;
  for (const ConformanceCheck& c : CheckConformance(registry, *kind, id.substr(slash + 1))) {
    const char* mark = c.outcome == ConformanceCheck::Outcome::kPass   ? "pass"
                       : c.outcome == ConformanceCheck::Outcome::kSkip ? "skip"
                                                                       : "FAIL";
    failed += c.outcome == ConformanceCheck::Outcome::kFail;
    std::cout << "  " << mark << "  " << Pad(c.name, 26) << c.what << "\n";
    if (!c.detail.empty()) std::cout << "        " << c.detail << "\n";
  }
  std::cout << (failed ? std::to_string(failed) + " check(s) failed" : std::string("all checks passed")) << "\n";
  return failed ? 1 : 0;
}

int Validate(const GlobalFlags& flags, const std::string& file, const std::vector<std::string>& override_texts) {
  const PluginRegistry registry = LoadRegistry(flags);
  const std::vector<Override> overrides = ParseOverrides(override_texts);
  const ConfigNode root = LoadYamlFile(file);
  if (IsSweepFile(root)) {
    const Sweep sweep = LoadSweep(file);
    const std::vector<Experiment> runs = ValidateSweep(sweep, overrides, registry);
    std::cout << "ok: sweep '" << sweep.name << "' (" << runs.size() << " runs of " << sweep.base.string()
              << ") is valid\n";
    return 0;
  }
  const Experiment e = ValidateExperiment(ComposeExperiment(file, overrides), registry);
  std::cout << "ok: experiment '" << e.settings.name << "' (";
  bool first = true;
  for (const auto& [kind, sel] : e.plugins) {
    std::cout << (first ? "" : ", ") << PluginKindName(kind) << " " << sel.name;
    first = false;
  }
  std::cout << ") is valid\n";
  if (flags.verbose) std::cout << ToYaml(e.resolved);
  return 0;
}

int Run(const GlobalFlags& flags, const std::string& file, const std::vector<std::string>& override_texts,
        const std::string& out, int sweep_index, const std::string& command_line) {
  const PluginRegistry registry = LoadRegistry(flags);
  std::vector<Override> overrides = ParseOverrides(override_texts);
  fs::path experiment_file = file;
  if (sweep_index >= 0) {  // run `sweep_index` of a sweep file (what a Slurm array task runs)
    const Sweep sweep = LoadSweep(file);
    if (static_cast<std::size_t>(sweep_index) >= sweep.runs.size()) {
      throw Error("--sweep-index " + std::to_string(sweep_index) + " is out of range: sweep '" + sweep.name +
                  "' (" + file + ") has " + std::to_string(sweep.runs.size()) + " runs, 0 to " +
                  std::to_string(sweep.runs.size() - 1));
    }
    std::vector<Override> all = sweep.runs[static_cast<std::size_t>(sweep_index)].overrides;
    all.insert(all.end(), overrides.begin(), overrides.end());
    // A run of a prepared sweep (`mops sweep` wrote sweep.json beside its run directory) must be
    // the run the sweep planned: the sweep file is read again here, and it may have been edited.
    const fs::path manifest_file = fs::path(out).parent_path() / "sweep.json";
    if (!out.empty() && fs::exists(manifest_file)) {
      const nlohmann::json manifest = nlohmann::json::parse(ReadFile(manifest_file));
      const auto& runs = manifest.at("runs");
      std::vector<std::string> planned, now;
      if (static_cast<std::size_t>(sweep_index) < runs.size()) {
        for (const auto& o : runs[static_cast<std::size_t>(sweep_index)].at("overrides")) planned.push_back(o.get<std::string>());
      }
      for (const Override& o : all) now.push_back(o.text);
      if (planned != now) {
        throw Error("run " + std::to_string(sweep_index) + " of " + file + " is no longer the run " +
                    manifest_file.string() + " planned (the sweep file or the overrides changed since `mops sweep` "
                    "started); run `mops sweep` again");
      }
    }
    overrides = std::move(all);
    experiment_file = sweep.base;
  }
  const Experiment e = ValidateExperiment(ComposeExperiment(experiment_file, overrides), registry);
  const RunOutcome outcome = RunExperiment(e, registry, RunRequest{out, command_line});
  std::cout << outcome.directory.string() << std::endl;
  if (fs::exists(outcome.directory / "run.html")) std::cout << (outcome.directory / "run.html").string() << std::endl;
  if (outcome.status != "completed") {
    std::cerr << "error: the run failed: " << outcome.message << " (its record: " << outcome.directory.string() << ")\n";
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace mops::cli

int main(int argc, char** argv) {
  using namespace mops;
  using namespace mops::cli;
  // Freed memory stays with the process (up to 256 MB at the top of a heap) instead of going back
  // to the kernel after every solve: with two or more evaluation threads each give-back
  // (madvise/munmap of a thread's heap) interrupts the other cores to flush their TLBs, which
  // made every solve ~6 % slower with 2 workers here (benchmarks/evaluations.py; README there).
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // A run of a local sweep ends with its sweep: SIGTERM when the parent dies (the run's handler
  // then stops it between evaluations and records it as failed).
  if (const char* parent = std::getenv("MOPS_SWEEP_PARENT"); parent != nullptr && *parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != static_cast<pid_t>(std::atol(parent))) raise(SIGTERM);  // it died already
  }
  CLI::App app{"mops: meta-optimisation and program search for task and motion planning"};
  app.require_subcommand(1);
  GlobalFlags flags;
  app.add_option("--plugin-path", flags.plugin_dirs, "Extra plugin directory (searched first; repeatable)");
  app.add_flag("-v,--verbose", flags.verbose, "Debug messages (e.g. files skipped by the plugin loader)");
  app.add_flag("-q,--quiet", flags.quiet, "Errors only, no progress line");
  int exit_code = 0;
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);

  auto guarded = [&](auto&& body) {
    return [&, body] {
      SetLogLevel(flags.quiet ? LogLevel::kError : flags.verbose ? LogLevel::kDebug : LogLevel::kInfo);
      try {
        exit_code = body();
      } catch (const ConfigError& e) {
        std::cerr << "error: invalid configuration\n" << e.what() << "\n";
        exit_code = 2;
      } catch (const PluginError& e) {
        std::cerr << "error: " << e.what() << "\n";
        exit_code = 2;
      } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        exit_code = 1;
      }
    };
  };

  std::string kind;
  CLI::App* plugins = app.add_subcommand("plugins", "List every plugin found, by kind, with its library");
  plugins->add_option("--kind", kind, "Only this kind (method, llm, optimizer, solver, simulator, environment, task)");
  plugins->callback(guarded([&] { return Plugins(flags, kind); }));

  std::string id;
  CLI::App* describe = app.add_subcommand("describe", "Show a plugin's options: type, default, range, description");
  describe->add_option("plugin", id, "<kind>/<name>, e.g. optimizer/cmaes")->required();
  describe->callback(guarded([&] { return Describe(flags, id); }));

  CLI::App* check = app.add_subcommand("check", "Run the plugin conformance checks on one plugin");
  check->add_option("plugin", id, "<kind>/<name>, e.g. task/triangle")->required();
  check->callback(guarded([&] { return Check(flags, id); }));

  std::string file;
  std::vector<std::string> overrides;
  CLI::App* validate = app.add_subcommand("validate", "Compose and validate an experiment or a whole sweep");
  validate->add_option("config", file, "Experiment or sweep YAML file")->required();
  validate->add_option("overrides", overrides, "key.path=value overrides");
  validate->callback(guarded([&] { return Validate(flags, file, overrides); }));

  std::string out;
  CLI::App* run = app.add_subcommand("run", "Run an experiment; prints its run directory");
  run->add_option("config", file, "Experiment YAML file")->required();
  run->add_option("overrides", overrides, "key.path=value overrides");
  run->add_option("--out", out, "Run directory (default: runs/<name>/<time>_seed<seed>)");
  int sweep_index = -1;
  run->add_option("--sweep-index", sweep_index, "Run this run (from 0) of the sweep file given as config")
      ->check(CLI::NonNegativeNumber);
  run->callback(guarded([&] { return Run(flags, file, overrides, out, sweep_index, command_line); }));

  AddBenchCommand(app, flags, &exit_code);
  AddProgramCommand(app, flags, &exit_code);
  AddSweepCommands(app, flags, &exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return exit_code;
}
