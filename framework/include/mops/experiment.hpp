// Experiments: Hydra-style composition (config groups + experiment deltas + command-line
// overrides), strict validation against the plugins' schemas, and sweeps.
//
//   configs/<group>/<preset>.yaml   plugin: cmaes            (group = method, llm, optimizer,
//                                   options: {sigma0: 0.01}   solver, simulator, environment, task)
//   configs/experiments/x.yaml      defaults: {optimizer: cmaes}
//                                   seed: 1
//                                   optimizer: {options: {sigma0: 0.05}}
//   command line                    optimizer=hill_climbing optimizer.options.step=0.1 seed=3
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mops/config_node.hpp"
#include "mops/options.hpp"
#include "mops/plugin.hpp"
#include "mops/registry.hpp"

namespace mops {

class PluginRegistry;

/// The config groups; each is also the experiment key of one plugin kind.
const std::vector<std::string>& ConfigGroups();
std::optional<PluginKind> KindOfGroup(std::string_view group);

/// One `key.path=value` override, from the command line or from a sweep axis.
struct Override {
  std::vector<std::string> path;  ///< {"optimizer", "options", "sigma0"}
  ConfigNode value;
  std::string text;               ///< as the user wrote it, e.g. "optimizer.options.sigma0=0.05"
  SourceLocation where;
};

/// Parses "key.path=value" (the value is YAML: 3, 0.5, true, text, [1, 2], {a: 1}).
/// Throws ConfigError naming the override and what is wrong with it.
Override ParseOverride(std::string_view text);
std::vector<Override> ParseOverrides(const std::vector<std::string>& texts);
/// "key.path=value" for an override built from a path and a value.
std::string OverrideText(const std::vector<std::string>& path, const ConfigNode& value);

/// Where presets are looked up for a config file: the nearest ancestor directory of the file that
/// holds a group folder, then $MOPS_CONFIG_PATH entries, then the installed share/mops/configs.
std::vector<std::filesystem::path> ConfigRoots(const std::filesystem::path& config_file);

struct PresetChoice {
  std::string group;
  std::string name;
  std::filesystem::path file;
};

/// An experiment after composition, before validation.
struct ComposedConfig {
  std::filesystem::path file;
  ConfigNode root;
  std::vector<PresetChoice> presets;
  std::vector<Override> overrides;
};

/// Loads `file`, applies its `defaults` (preset choices, possibly changed by `group=name`
/// overrides), merges the experiment on top, then the overrides. Throws ConfigError.
ComposedConfig ComposeExperiment(const std::filesystem::path& file,
                                 const std::vector<Override>& overrides);

/// How the host runs an experiment, whatever the method: threads, the penalty of a failed
/// evaluation, and the limits of the untrusted program and of each long call.
/// The validation stage: the best candidates of each attempt re-evaluated in a second simulator
/// (usually a more faithful one), whose verdict decides success and the feedback.
struct ValidateSettings {
  std::string simulator;  ///< a preset of configs/simulator; "" = no validation
  int top_k = 3;          ///< distinct best candidates (by the screening cost) validated per attempt
  int every = 0;          ///< also after every this many batches (0: at the end of each attempt only)
  /// The fallback: once this many validation rounds (periodic, or at the screen's target) left the
  /// target unmet and the screen ranks the validated candidates no better than
  /// `fallback_correlation` (Spearman), the attempt's remaining budget is spent in the validation
  /// simulator. 0: never.
  int fallback_after = 3;
  double fallback_correlation = 0.5;
  static void Declare(OptionsDeclaration<ValidateSettings>& d);
};

struct ScreenSettings {
  std::string simulator;  ///< a preset of configs/simulator replacing the experiment's; "" = its own
  static void Declare(OptionsDeclaration<ScreenSettings>& d);
};

struct RunSettings {
  int workers = 0;             ///< evaluation threads; 0 = one per core
  double penalty = 1e10;       ///< cost given to an evaluation that fails (exception, NaN)
  double program_cpu_s = 2.0;  ///< CPU limit of one program call
  std::int64_t program_memory_mb = 1024;
  std::int64_t program_output_bytes = 65536;       ///< print() output kept per program call
  std::int64_t program_max_parameters = 1000;      ///< dimensions of a program's parameters
  std::int64_t program_max_actions = 10000;        ///< actions of one plan
  std::int64_t program_max_reply_bytes = 16 << 20;  ///< one reply of the program's worker
  double solve_time_s = 10;    ///< wall-time limit of one trajectory solve
  std::optional<double> simulate_time_s;  ///< wall-time limit of one simulation (null: none)
  std::optional<double> time_limit_s;     ///< wall-time limit of the whole run (null: none)
  bool warm_start = true;  ///< segment solves start from the nearest segment of the previous batch
  ScreenSettings screen;
  ValidateSettings validate;
  static void Declare(OptionsDeclaration<RunSettings>& d);
};

/// The experiment keys that are not plugin sections.
struct ExperimentSettings {
  std::string name;
  std::string description;
  std::int64_t seed = 0;
  RunSettings run;
  static void Declare(OptionsDeclaration<ExperimentSettings>& d);
};

/// A composed and fully validated experiment.
struct Experiment {
  ComposedConfig composed;
  ExperimentSettings settings;
  std::map<PluginKind, PluginSelection> plugins;  ///< the method and every kind it needs
  ConfigNode resolved;  ///< the composed config with every plugin's options complete
  /// The validation stage's simulator (run.validate.simulator's preset, options parsed); none
  /// when the run does not validate.
  std::optional<PluginSelection> validation_simulator;

  const PluginSelection* Plugin(PluginKind kind) const;
  /// The method plugin's name.
  const std::string& method() const;
};

/// The method an experiment without a `method` section runs (an optimiser on a test function).
inline constexpr const char* kDefaultMethod = "bbo";

/// Checks every key of the composed config: settings against their schema, each plugin section
/// (`plugin` + `options`) against the registry and the plugin's schema (parsing the options once,
/// for good), the sections the method needs (Method::Needs), and that a task belongs to the chosen
/// environment. Throws ConfigError with every problem found.
Experiment ValidateExperiment(ComposedConfig composed, const PluginRegistry& registry);

/// A sweep: a base experiment, axes of overrides (crossed or zipped) and seeds.
///
///   base: ../experiments/bbo_rosenbrock.yaml   # relative to the sweep file
///   mode: cross                                # or zip
///   seeds: [1, 2, 3]
///   overrides: {method.options.budget: 500}   # every run (not part of the labels)
///   groups:                                    # axes whose values set several keys together
///     task:
///       - {task.plugin: star, llm.options.transcript: ../../assets/transcripts/draw_star_mops.yaml}
///       - {task.plugin: hash, llm.options.transcript: ../../assets/transcripts/draw_hash_mops.yaml}
///     optimizer:
///       - {optimizer: cmaes}
///       - {optimizer: hill_climbing_reference, seeds: [1]}   # deterministic: one seed is all its seeds
///   axes:
///     optimizer: [cmaes, hill_climbing]
///     method.options.dimension: [10, 20]
///
/// Groups come first, then axes, each in file order. A group value is labelled by its choices: its
/// one-segment keys ("method=mops") and plugin picks ("task.plugin: star" gives "task=star"), or by
/// all its keys when it has none; labels must differ within an axis. A group value's `seeds` (some of
/// the sweep's seeds) limits the runs taking that value to those seeds.
struct SweepRun {
  int index = 0;
  std::vector<Override> overrides;  ///< the sweep's fixed overrides, axis values, then seed
  std::string label;                ///< "optimizer=cmaes,method.options.dimension=10,seed=1"
};

/// How a sweep's axes combine: every combination, or position by position.
enum class SweepMode { kCross, kZip };

struct Sweep {
  std::filesystem::path file;
  std::filesystem::path base;
  std::string name;
  SweepMode mode = SweepMode::kCross;
  std::vector<SweepRun> runs;
  /// `legends:` what reports call a compared setting (SettingOfLabel of the runs' labels),
  /// e.g. "method=proc3s,optimizer=random_search" -> "PRoC3S"; in file order.
  std::vector<std::pair<std::string, std::string>> legends;
};

/// A run label without its seed=, task= and environment= parts: the setting a report compares
/// (the task, with the environment it needs, is the other axis of every figure).
std::string SettingOfLabel(const std::string& label);

/// True when the YAML file is a sweep (it has a top-level `base` key).
bool IsSweepFile(const ConfigNode& root);
/// Reads and expands a sweep (does not validate the runs). Throws ConfigError.
Sweep LoadSweep(const std::filesystem::path& file);
/// Composes and validates every run of a sweep, collecting every run's problems.
std::vector<Experiment> ValidateSweep(const Sweep& sweep, const std::vector<Override>& extra,
                                      const PluginRegistry& registry);

}  // namespace mops
