#include "mops/experiment.hpp"

#include <boost/dll/runtime_symbol_info.hpp>

#include <algorithm>
#include <sstream>
#include <cctype>
#include <cstdlib>
#include <map>
#include <set>

#include "mops/error.hpp"
#include "mops/log.hpp"
#include "mops/method.hpp"
#include "mops/registry.hpp"
#include "mops/suggest.hpp"

namespace mops {
namespace fs = std::filesystem;

const std::vector<std::string>& ConfigGroups() {
  static const std::vector<std::string> groups = {"method", "llm", "optimizer", "solver", "simulator", "environment", "task"};
  return groups;
}

std::optional<PluginKind> KindOfGroup(std::string_view group) { return ParsePluginKind(group); }

namespace {

bool IsGroup(std::string_view key) {
  const auto& g = ConfigGroups();
  return std::find(g.begin(), g.end(), key) != g.end();
}

bool ValidKeySegment(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::string Trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

void Relocate(ConfigNode& node, const SourceLocation& where) {
  // An override's value has no file of its own: every node points at the override.
  ConfigNode copy = node;
  switch (copy.type()) {
    case ConfigNode::Type::kNull:
      node = ConfigNode::Null(where);
      break;
    case ConfigNode::Type::kScalar:
      node = ConfigNode::Scalar(copy.scalar(), where, copy.quoted());
      break;
    case ConfigNode::Type::kSequence:
      node = ConfigNode::Sequence(where);
      for (ConfigNode item : copy.items()) {
        Relocate(item, where);
        node.Append(std::move(item));
      }
      break;
    case ConfigNode::Type::kMap:
      node = ConfigNode::Map(where);
      for (ConfigNode::Entry e : copy.entries()) {
        Relocate(e.value, where);
        node.Set(e.key, std::move(e.value), where);
      }
      break;
  }
}

std::vector<std::string> SplitPath(std::string_view key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.emplace_back(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string JoinPath(const std::vector<std::string>& path) {
  std::string out;
  for (const std::string& p : path) out += (out.empty() ? "" : ".") + p;
  return out;
}

void SetPath(ConfigNode& root, const Override& o) {
  ConfigNode* node = &root;
  for (std::size_t i = 0; i + 1 < o.path.size(); ++i) {
    ConfigNode* child = node->FindMutable(o.path[i]);
    if (child == nullptr) {
      child = &node->Set(o.path[i], ConfigNode::Map(o.where), o.where);
    } else if (child->IsNull()) {
      *child = ConfigNode::Map(o.where);
    } else if (!child->IsMap()) {
      std::vector<std::string> prefix(o.path.begin(), o.path.begin() + static_cast<long>(i) + 1);
      throw ConfigError(o.where, "cannot set '" + JoinPath(o.path) + "': '" + JoinPath(prefix) + "' is a " +
                                     std::string(child->TypeName()) + " (set at " +
                                     child->location().ToString() + "), not a map");
    }
    node = child;
  }
  node->Set(o.path.back(), o.value, o.where);
}

std::vector<std::string> PresetNames(const std::vector<fs::path>& roots, const std::string& group) {
  std::set<std::string> names;
  for (const fs::path& root : roots) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(root / group, ec)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".yaml" || ext == ".yml") names.insert(e.path().stem().string());
    }
  }
  return {names.begin(), names.end()};
}

std::optional<fs::path> FindPreset(const std::vector<fs::path>& roots, const std::string& group,
                                   const std::string& name) {
  for (const fs::path& root : roots) {
    for (const char* ext : {".yaml", ".yml"}) {
      const fs::path p = root / group / (name + ext);
      if (fs::is_regular_file(p)) return p;
    }
  }
  return std::nullopt;
}

std::string RootsText(const std::vector<fs::path>& roots) {
  std::string out;
  for (const fs::path& r : roots) out += (out.empty() ? "" : ", ") + r.string();
  return out.empty() ? std::string("no config directory found") : out;
}

}  // namespace

Override ParseOverride(std::string_view text) {
  const std::string original(text);
  const SourceLocation where{"command-line override '" + original + "'", 0, 0};
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos) {
    throw ConfigError(where, "an override must have the form key.path=value (no '=' found)");
  }
  const std::string key = Trim(text.substr(0, eq));
  if (key.empty()) throw ConfigError(where, "an override needs a key before '=' (key.path=value)");
  Override o;
  o.text = original;
  o.where = where;
  o.path = SplitPath(key);
  for (const std::string& segment : o.path) {
    if (!ValidKeySegment(segment)) {
      throw ConfigError(where, "'" + key + "' is not a valid key path: segment '" + segment +
                                   "' must start with a letter and hold only letters, digits, '_' or '-'");
    }
  }
  const std::string value_text = Trim(text.substr(eq + 1));
  try {
    o.value = ParseYaml(value_text, where.file);
  } catch (const ConfigError& e) {
    throw ConfigError(where, "the value '" + value_text + "' is not valid YAML: " + e.diagnostics().front().message);
  }
  Relocate(o.value, where);
  return o;
}

std::vector<Override> ParseOverrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  std::vector<Diagnostic> problems;
  for (const std::string& t : texts) {
    try {
      out.push_back(ParseOverride(t));
    } catch (const ConfigError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
  return out;
}

std::string OverrideText(const std::vector<std::string>& path, const ConfigNode& value) {
  return JoinPath(path) + "=" + ToFlowYaml(value);
}

std::vector<fs::path> ConfigRoots(const fs::path& config_file) {
  std::vector<fs::path> roots;
  auto add = [&](const fs::path& p) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(p, ec);
    if (std::find(roots.begin(), roots.end(), canonical) == roots.end()) roots.push_back(canonical);
  };
  std::error_code ec;
  fs::path dir = fs::absolute(config_file, ec).parent_path();
  // A config root holds a group folder with at least one preset (the source tree's llm/ folder of
  // plugin sources does not count).
  auto holds_presets = [](const fs::path& group_dir) {
    std::error_code e;
    for (const fs::directory_entry& entry : fs::directory_iterator(group_dir, e)) {
      if (entry.path().extension() == ".yaml" || entry.path().extension() == ".yml") return true;
    }
    return false;
  };
  // The nearest folder up from the file that holds presets, itself or its configs/ (a file in
  // examples/ of the source tree finds configs/).
  while (!dir.empty()) {
    bool found = false;
    for (const fs::path& candidate : {dir, dir / "configs"}) {
      bool has_group = false;
      for (const std::string& g : ConfigGroups()) has_group |= holds_presets(candidate / g);
      if (has_group) {
        add(candidate);
        found = true;
        break;
      }
    }
    if (found) break;
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  if (const char* env = std::getenv("MOPS_CONFIG_PATH"); env != nullptr) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      if (colon != 0) add(fs::path(std::string(rest.substr(0, colon))));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  // The installed presets: beside the program (<prefix>/bin/mops) and beside the framework library
  // (<prefix>/lib/libmops_framework.so, for a program that is not mops, e.g. Python).
  for (const fs::path& anchor : {boost::dll::program_location(ec).parent_path(), boost::dll::this_line_location(ec).parent_path()}) {
    const fs::path installed = anchor.parent_path() / "share" / "mops" / "configs";
    if (!anchor.empty() && fs::is_directory(installed, ec)) add(installed);
  }
  // A build tree (nothing installed beside it) has the source tree's presets, as it has its assets.
  const fs::path source(MOPS_SOURCE_CONFIGS_DIR);
  if (roots.empty() && fs::is_directory(source, ec)) add(source);
  return roots;
}

bool IsSweepFile(const ConfigNode& root) { return root.IsMap() && root.Find("base") != nullptr; }

ComposedConfig ComposeExperiment(const fs::path& file, const std::vector<Override>& overrides) {
  ComposedConfig composed;
  composed.file = file;
  composed.overrides = overrides;
  ConfigNode experiment = LoadYamlFile(file);
  if (!experiment.IsMap()) {
    throw ConfigError(SourceLocation{file.string(), 1, 1}, "an experiment file must be a map of keys (name, seed, "
                                                         "defaults, optimizer, …)");
  }
  if (IsSweepFile(experiment)) {
    throw ConfigError(experiment.FindEntry("base")->key_location,
                      "this is a sweep file (it has 'base'); run it with 'mops sweep', one of its runs with 'mops run <file> --sweep-index N', or validate it with 'mops validate'");
  }
  const std::vector<fs::path> roots = ConfigRoots(file);
  std::vector<Diagnostic> problems;

  // Preset choices: the experiment's defaults, then group=name overrides.
  struct Choice {
    std::string name;
    SourceLocation where;
    bool none = false;
    bool from_override = false;  // group=name on the command line or in a sweep
  };
  std::vector<std::pair<std::string, Choice>> choices;
  auto choose = [&](const std::string& group, Choice c) {
    for (auto& [g, existing] : choices) {
      if (g == group) {
        existing = c;
        return;
      }
    }
    choices.emplace_back(group, c);
  };
  if (const ConfigNode::Entry* defaults = experiment.FindEntry("defaults")) {
    if (defaults->value.IsMap()) {
      for (const ConfigNode::Entry& e : defaults->value.entries()) {
        if (!IsGroup(e.key)) {
          problems.push_back(Diagnostic{e.key_location, "unknown config group '" + e.key + "' in defaults." +
                                                            DidYouMean(e.key, ConfigGroups()) +
                                                            " Groups: " + JoinNames(ConfigGroups()) + "."});
        } else if (e.value.IsScalar()) {
          choose(e.key, Choice{e.value.scalar(), e.value.location()});
        } else if (e.value.IsNull()) {
          choose(e.key, Choice{"", e.value.location(), true});
        } else {
          problems.push_back(Diagnostic{e.value.location(), "defaults." + e.key + " must name a preset of configs/" +
                                                                e.key + "/, got a " + std::string(e.value.TypeName())});
        }
      }
    } else if (!defaults->value.IsNull()) {
      problems.push_back(Diagnostic{defaults->value.location(),
                                    "'defaults' must be a map from config group to preset name, e.g. "
                                    "{optimizer: cmaes}"});
    }
    experiment.Erase("defaults");
  }
  // A group key of the experiment with a name for its value picks that preset, like defaults:
  // `method: mops` is `defaults: {method: mops}` (command-line group=name overrides still win).
  for (const std::string& group : ConfigGroups()) {
    const ConfigNode::Entry* e = experiment.FindEntry(group);
    if (e != nullptr && e->value.IsScalar()) {
      if (e->value.scalar().empty()) {
        problems.push_back(Diagnostic{e->value.location(), "'" + group + "' is empty: name a preset of configs/" + group +
                                                               "/ or give '" + group + ": {plugin: <name>}'"});
      } else {
        choose(group, Choice{e->value.scalar(), e->value.location()});
      }
      experiment.Erase(group);
    }
  }
  std::vector<Override> remaining;
  for (const Override& o : overrides) {
    const bool group_choice = (o.path.size() == 1 && IsGroup(o.path[0]) && o.value.IsScalar()) ||
                              (o.path.size() == 2 && o.path[0] == "defaults");
    if (!group_choice) {
      remaining.push_back(o);
      continue;
    }
    const std::string group = o.path.back();
    if (!IsGroup(group)) {
      problems.push_back(Diagnostic{o.where, "unknown config group '" + group + "'." + DidYouMean(group, ConfigGroups()) +
                                                 " Groups: " + JoinNames(ConfigGroups()) + "."});
      continue;
    }
    if (o.value.IsNull()) {
      choose(group, Choice{"", o.where, true});
    } else if (o.value.IsScalar()) {
      choose(group, Choice{o.value.scalar(), o.where, false, true});
    } else {
      problems.push_back(Diagnostic{o.where, "a preset choice must be a name, e.g. " + group + "=<preset>"});
    }
  }

  ConfigNode root = ConfigNode::Map(SourceLocation{file.string(), 1, 1});
  for (const auto& [group, choice] : choices) {
    if (choice.none) continue;
    const std::optional<fs::path> preset = FindPreset(roots, group, choice.name);
    if (!preset) {
      const std::vector<std::string> available = PresetNames(roots, group);
      problems.push_back(Diagnostic{choice.where, "unknown " + group + " preset '" + choice.name + "'." +
                                                      DidYouMean(choice.name, available) + " Available " + group +
                                                      " presets: " + JoinNames(available) + " (looked in " +
                                                      RootsText(roots) + ")."});
      continue;
    }
    try {
      ConfigNode node = LoadYamlFile(*preset);
      if (!node.IsMap()) {
        throw ConfigError(SourceLocation{preset->string(), 1, 1},
                          "a preset must be a map with 'plugin' and optional 'options'");
      }
      node.Erase("description");
      // Switching a group to a preset of another plugin (llm=openai on an experiment written for
      // replay) replaces the experiment's own section for that group: its options were written for
      // the other plugin.
      const ConfigNode* body = experiment.Find(group);
      const ConfigNode* body_plugin = body != nullptr && body->IsMap() ? body->Find("plugin") : nullptr;
      const ConfigNode* preset_plugin = node.Find("plugin");
      if (choice.from_override && body_plugin != nullptr && body_plugin->IsScalar() && preset_plugin != nullptr &&
          preset_plugin->IsScalar() && body_plugin->scalar() != preset_plugin->scalar()) {
        LogInfo(group + "=" + choice.name + " replaces the experiment's '" + group + "' section (plugin " +
                body_plugin->scalar() + ", " + body->location().ToString() + ")");
        experiment.Erase(group);
      }
      root.Set(group, node, choice.where);
      composed.presets.push_back(PresetChoice{group, choice.name, *preset});
    } catch (const ConfigError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
  }
  root.MergeFrom(experiment);
  for (const Override& o : remaining) {
    try {
      SetPath(root, o);
    } catch (const ConfigError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
  composed.root = std::move(root);
  return composed;
}

void ValidateSettings::Declare(OptionsDeclaration<ValidateSettings>& d) {
  d.Add("simulator", &ValidateSettings::simulator,
        "A preset of configs/simulator in which the best candidates of each attempt are evaluated again "
        "(the screening simulator is the experiment's 'simulator', or run.screen.simulator); its verdict decides "
        "success and the feedback, and both costs are recorded. Empty: no validation.");
  d.Add("top_k", &ValidateSettings::top_k, "Distinct best candidates (by the screening cost) validated per attempt.")
      .InRange(1, 1000);
  d.Add("every", &ValidateSettings::every,
        "Also validate the best candidates after every this many batches (optimiser generations); 0: only at "
        "the end of each attempt. A candidate is validated once.")
      .InRange(0, 1000000);
  d.Add("fallback_after", &ValidateSettings::fallback_after,
        "When this many validation rounds (every 'every' batches, and each batch once the screen's best meets the "
        "target) have left the target unmet and the screen misranks the validated candidates (fallback_correlation), "
        "the optimiser starts again at the best validated candidate and spends the rest of the attempt's budget in the "
        "validation simulator. 0: never (the screen decides every candidate to the end).")
      .InRange(0, 1000000);
  d.Add("fallback_correlation", &ValidateSettings::fallback_correlation,
        "The fallback happens only while Spearman's rank correlation between the screened and the validated costs of "
        "the attempt's validated candidates is below this (validated costs that do not vary count as uncorrelated): a "
        "screen that ranks the candidates right but is offset from the validation keeps the search.")
      .InRange(-1, 1);
}

void ScreenSettings::Declare(OptionsDeclaration<ScreenSettings>& d) {
  d.Add("simulator", &ScreenSettings::simulator,
        "A preset of configs/simulator that replaces the experiment's 'simulator' section: the simulator every "
        "candidate is scored in, the one the optimiser sees (e.g. quasistatic, with run.validate.simulator mujoco). "
        "Empty: the experiment's own.");
}

void RunSettings::Declare(OptionsDeclaration<RunSettings>& d) {
  d.Add("workers", &RunSettings::workers, "Evaluation threads (0: one per CPU of this process or Slurm task).").InRange(0, 4096);
  d.Add("penalty", &RunSettings::penalty, "Cost given to an evaluation that fails (exception or NaN).");
  d.Add("program_cpu_s", &RunSettings::program_cpu_s, "CPU-time limit of one call into the LLM's program.").Above(0);
  d.Add("program_memory_mb", &RunSettings::program_memory_mb, "Memory limit of the LLM's program.").InRange(64, 1 << 20);
  d.Add("program_output_bytes", &RunSettings::program_output_bytes,
        "print() output of one program call that is kept (the host cuts the rest, whatever the program does).")
      .InRange(0, 1 << 30);
  d.Add("program_max_parameters", &RunSettings::program_max_parameters,
        "Most parameters a program's gen_initial_guess or gen_domain may return.")
      .InRange(1, 1000000);
  d.Add("program_max_actions", &RunSettings::program_max_actions, "Most actions of one plan.").InRange(1, 1000000);
  d.Add("program_max_reply_bytes", &RunSettings::program_max_reply_bytes,
        "Largest reply the program's worker may send (a larger one ends the worker).")
      .InRange(1024, 1LL << 32);
  d.Add("solve_time_s", &RunSettings::solve_time_s, "Wall-time limit of one trajectory solve (its stop condition).")
      .Above(0);
  d.Add("simulate_time_s", &RunSettings::simulate_time_s, "Wall-time limit of one simulation (null: none).").Above(0);
  d.Add("warm_start", &RunSettings::warm_start,
        "Start every segment's trajectory solve from the solution (and multipliers) of the same segment of a "
        "candidate of the previous batch (or the best so far): the one whose segment problem is nearest "
        "(TrajectoryProblem::Signature: start configuration and scaled targets), instead of the problem's "
        "initial guess. Deterministic for any number of workers: a batch only sees batches that are complete. "
        "The solver decides what it uses (aula: warm_start, warm_penalty, warm_restart_after). false: every "
        "solve cold.");
  d.Add("screen", &RunSettings::screen, "The screening stage: the simulator every candidate is scored in.");
  d.Add("validate", &RunSettings::validate, "The validation stage (off unless validate.simulator names a preset).");
  d.Add("time_limit_s", &RunSettings::time_limit_s,
        "Wall-time limit of the whole run (null: none); the method stops between evaluations and records what it has.")
      .Above(0);
}

void ExperimentSettings::Declare(OptionsDeclaration<ExperimentSettings>& d) {
  d.Add("name", &ExperimentSettings::name, "Experiment name (default: the file name); names the run directory.");
  d.Add("description", &ExperimentSettings::description, "One line for people.");
  d.Add("seed", &ExperimentSettings::seed, "Seed of the host's random number generator.").InRange(0, 9.0e18);
  d.Add("run", &ExperimentSettings::run, "How the host runs the experiment.");
}

const std::string& Experiment::method() const {
  static const std::string none;
  const PluginSelection* m = Plugin(PluginKind::kMethod);
  return m ? m->name : none;
}

const PluginSelection* Experiment::Plugin(PluginKind kind) const {
  auto it = plugins.find(kind);
  return it == plugins.end() ? nullptr : &it->second;
}

namespace {

// The plugin `plugin` names, with its options (the `options` entry of `section`, which `path`
// names in messages) parsed against its schema. Throws PluginError or ConfigError.
PluginSelection Select(const PluginRegistry& registry, PluginKind kind, const ConfigNode& plugin,
                       const ConfigNode& section, const std::string& path) {
  PluginSelection selection;
  selection.kind = kind;
  selection.name = plugin.scalar();
  selection.where = plugin.location();
  const ConfigNode* options = section.Find("options");
  selection.given = options ? *options : ConfigNode::Null(section.location());
  const PluginEntry& found = registry.Find(kind, selection.name);
  selection.library = found.library;
  selection.library_path = found.library_path;
  selection.fingerprint = found.fingerprint;
  const OptionsContext ctx{path, std::string(PluginKindName(kind)) + "/" + selection.name,
                           options ? options->location() : section.location()};
  selection.parsed = found.info->parse(options, ctx);
  return selection;
}

}  // namespace

Experiment ValidateExperiment(ComposedConfig composed, const PluginRegistry& registry) {
  std::vector<Diagnostic> problems;
  const ConfigNode& root = composed.root;
  Experiment experiment;
  try {
    experiment.settings = ParseOptions<ExperimentSettings>(
        &root, OptionsContext{"", "", SourceLocation{composed.file.string(), 1, 1}}, ConfigGroups());
  } catch (const ConfigError& e) {
    problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
  }
  if (experiment.settings.name.empty()) experiment.settings.name = composed.file.stem().string();

  ConfigNode resolved = OptionsToNode(experiment.settings);
  for (const std::string& group : ConfigGroups()) {
    const ConfigNode::Entry* entry = root.FindEntry(group);
    const PluginKind kind = *KindOfGroup(group);
    // No method section: the default method (an optimiser on a test function), as an empty section
    // (a method section without `plugin` names it below).
    const ConfigNode no_section = ConfigNode::Map(SourceLocation{composed.file.string(), 1, 1});
    if (entry != nullptr && entry->value.IsNull()) {
      problems.push_back(Diagnostic{entry->value.location(),
                                    "'" + group + "' is empty: pick a preset (defaults: {" + group +
                                        ": <preset>}) or give '" + group + ": {plugin: <name>}' (plugins: " +
                                        JoinNames(registry.Names(kind)) + ")"});
      continue;
    }
    if (entry == nullptr && kind != PluginKind::kMethod) continue;
    const ConfigNode& section = entry ? entry->value : no_section;
    if (!section.IsMap()) {
      problems.push_back(Diagnostic{section.location(), "'" + group + "' must be a map with 'plugin' and 'options' "
                                                        "(or pick a preset: defaults: {" + group + ": <preset>})"});
      continue;
    }
    for (const ConfigNode::Entry& e : section.entries()) {
      if (e.key != "plugin" && e.key != "options") {
        problems.push_back(Diagnostic{e.key_location, "unknown key '" + e.key + "' in '" + group + "'." +
                                                          DidYouMean(e.key, {"plugin", "options"}) +
                                                          " Valid keys: plugin, options."});
      }
    }
    const ConfigNode* plugin = section.Find("plugin");
    ConfigNode default_method;
    if (kind == PluginKind::kMethod && plugin == nullptr) {  // options for the default method
      default_method = ConfigNode::Scalar(kDefaultMethod, section.location());
      plugin = &default_method;
    }
    if (plugin == nullptr || !plugin->IsScalar() || plugin->scalar().empty()) {
      problems.push_back(Diagnostic{plugin ? plugin->location() : section.location(),
                                    "'" + group + ".plugin' must name a " + group + " plugin; available: " +
                                        JoinNames(registry.Names(kind))});
      continue;
    }
    try {
      PluginSelection selection = Select(registry, kind, *plugin, section, group + ".options");
      ConfigNode out = ConfigNode::Map();
      out.Set("plugin", ConfigNode::Scalar(selection.name));
      out.Set("options", selection.parsed.resolved);
      resolved.Set(group, out);
      experiment.plugins[kind] = std::move(selection);
    } catch (const PluginError& e) {
      problems.push_back(Diagnostic{plugin->location(), e.what()});
    } catch (const ConfigError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
  }
  // The screening and validation simulators: presets, parsed like a simulator section.
  const ConfigNode* run_node = root.Find("run");
  auto preset_simulator = [&](const std::string& stage, const std::string& name) -> std::optional<PluginSelection> {
    const ConfigNode* stage_node = run_node && run_node->IsMap() ? run_node->Find(stage) : nullptr;
    const ConfigNode* key = stage_node && stage_node->IsMap() ? stage_node->Find("simulator") : nullptr;
    const SourceLocation where = key ? key->location() : SourceLocation{composed.file.string(), 1, 1};
    const std::vector<fs::path> roots = ConfigRoots(composed.file);
    const std::optional<fs::path> preset = FindPreset(roots, "simulator", name);
    if (!preset) {
      problems.push_back(Diagnostic{where, "run." + stage + ".simulator: unknown simulator preset '" + name + "'." +
                                               DidYouMean(name, PresetNames(roots, "simulator")) +
                                               " presets: " + JoinNames(PresetNames(roots, "simulator"))});
      return std::nullopt;
    }
    try {
      const ConfigNode node = LoadYamlFile(*preset);
      const ConfigNode* plugin = node.IsMap() ? node.Find("plugin") : nullptr;
      if (plugin == nullptr || !plugin->IsScalar() || plugin->scalar().empty()) {
        throw ConfigError(SourceLocation{preset->string(), 1, 1},
                          "a preset must be a map with 'plugin' and optional 'options'");
      }
      return Select(registry, PluginKind::kSimulator, *plugin, node, "options");
    } catch (const PluginError& e) {
      problems.push_back(Diagnostic{SourceLocation{preset->string(), 1, 1}, e.what()});
    } catch (const ConfigError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
    return std::nullopt;
  };
  // run.screen.simulator replaces the experiment's simulator: the one the optimiser sees.
  const std::string& screen = experiment.settings.run.screen.simulator;
  if (!screen.empty()) {
    if (std::optional<PluginSelection> selection = preset_simulator("screen", screen)) {
      ConfigNode out = ConfigNode::Map();
      out.Set("plugin", ConfigNode::Scalar(selection->name));
      out.Set("options", selection->parsed.resolved);
      resolved.Set("simulator", out);
      experiment.plugins[PluginKind::kSimulator] = std::move(*selection);
    }
  }
  const ValidateSettings& validate = experiment.settings.run.validate;
  const ConfigNode* validate_node = run_node && run_node->IsMap() ? run_node->Find("validate") : nullptr;
  const ConfigNode* validate_simulator =
      validate_node && validate_node->IsMap() ? validate_node->Find("simulator") : nullptr;
  const SourceLocation validate_where =
      validate_simulator ? validate_simulator->location() : SourceLocation{composed.file.string(), 1, 1};
  if (!validate.simulator.empty()) experiment.validation_simulator = preset_simulator("validate", validate.simulator);
  // The sections the method needs.
  if (const PluginSelection* method = experiment.Plugin(PluginKind::kMethod)) {
    std::vector<PluginKind> needs;
    try {
      needs = registry.Create<Method>(*method)->Needs();
    } catch (const std::exception& e) {
      problems.push_back(Diagnostic{method->where, e.what()});
    }
    if (!validate.simulator.empty() && std::find(needs.begin(), needs.end(), PluginKind::kSimulator) == needs.end()) {
      problems.push_back(Diagnostic{validate_where, "run.validate.simulator: method '" + method->name +
                                                        "' simulates nothing, so it has nothing to validate"});
    }
    if (!screen.empty() && std::find(needs.begin(), needs.end(), PluginKind::kSimulator) == needs.end()) {
      problems.push_back(Diagnostic{SourceLocation{composed.file.string(), 1, 1},
                                    "run.screen.simulator: method '" + method->name + "' simulates nothing"});
    }
    for (PluginKind kind : needs) {
      const std::string group(PluginKindName(kind));
      if (kind == PluginKind::kSimulator && !screen.empty()) continue;  // run.screen.simulator gives it
      if (root.Find(group) == nullptr) {
        const std::vector<std::string> presets = PresetNames(ConfigRoots(composed.file), group);
        problems.push_back(Diagnostic{SourceLocation{composed.file.string(), 1, 1},
                                      "method '" + method->name + "' needs a '" + group +
                                          "' section: pick a preset with 'defaults: {" + group + ": <name>}' (presets: " +
                                          JoinNames(presets) + ") or give '" + group + ": {plugin: <name>}' (plugins: " +
                                          JoinNames(registry.Names(kind)) + ")"});
      }
    }
  }
  const PluginSelection* task = experiment.Plugin(PluginKind::kTask);
  const PluginSelection* env = experiment.Plugin(PluginKind::kEnvironment);
  if (task != nullptr && env != nullptr) {
    const PluginEntry& task_entry = registry.Find(PluginKind::kTask, task->name);
    if (task_entry.info->environment == kAnyEnvironment) {
      // A task for any environment (e.g. one written in Python) names the one it is for in its
      // options, so the mismatch is caught here, not at its first cost.
      const ConfigNode* named = task->options().Find("environment");
      if (named == nullptr || !named->IsScalar() || named->scalar() != env->name) {
        problems.push_back(Diagnostic{named != nullptr && !named->location().file.empty() ? named->location() : task->where,
                                      "task '" + task->name + "' is for " +
                                          (named != nullptr && named->IsScalar() ? "environment '" + named->scalar() + "'"
                                                                                 : std::string("no environment")) +
                                          " (its option 'environment'), but the experiment uses '" + env->name + "'"});
      }
    } else if (task_entry.info->environment != env->name) {
      problems.push_back(Diagnostic{task->where, "task '" + task->name + "' belongs to environment '" +
                                                     task_entry.info->environment + "', but the experiment uses '" +
                                                     env->name + "'"});
    }
  }
  if (!problems.empty()) throw ConfigError(problems);
  experiment.resolved = std::move(resolved);
  experiment.composed = std::move(composed);
  return experiment;
}

namespace {

struct SweepSpec {
  std::string base;
  std::string name;
  std::string description;
  SweepMode mode = SweepMode::kCross;
  std::vector<int> seeds;
  static void Declare(OptionsDeclaration<SweepSpec>& d) {
    d.Add("base", &SweepSpec::base, "The experiment every run starts from, relative to the sweep file.").Required();
    d.Add("name", &SweepSpec::name, "Sweep name (default: the file name).");
    d.Add("description", &SweepSpec::description, "One line for people.");
    d.Add("mode", &SweepSpec::mode, {{"cross", SweepMode::kCross}, {"zip", SweepMode::kZip}},
          "How axes combine: every combination, or position by position.");
    d.Add("seeds", &SweepSpec::seeds, "Seeds; every axis combination runs once per seed.").AtLeast(0);
  }
};

// A group value's `seeds: [..]`: distinct seeds, each one of the sweep's `seeds`.
std::vector<int> GroupSeeds(const ConfigNode::Entry& e, const std::vector<int>& sweep_seeds, const std::string& group,
                            std::vector<Diagnostic>& problems) {
  std::vector<int> out;
  const std::string what = "'seeds' in a value of group '" + group + "'";
  if (sweep_seeds.empty()) {
    problems.push_back(Diagnostic{e.key_location, what + " needs the sweep's top-level 'seeds' (it picks some of them)"});
    return out;
  }
  if (!e.value.IsSequence() || e.value.items().empty()) {
    problems.push_back(Diagnostic{e.value.location(), what + " must be a non-empty list of the sweep's seeds"});
    return out;
  }
  for (const ConfigNode& item : e.value.items()) {
    int seed = 0;
    std::size_t used = 0;
    bool ok = item.IsScalar() && !item.scalar().empty();
    if (ok) {
      try {
        seed = std::stoi(item.scalar(), &used);
      } catch (const std::exception&) {
        ok = false;
      }
      ok = ok && used == item.scalar().size();
    }
    if (!ok) {
      problems.push_back(Diagnostic{item.location(), what + ": '" + (item.IsScalar() ? item.scalar() : "a non-scalar") +
                                                         "' is not an integer seed"});
    } else if (std::find(sweep_seeds.begin(), sweep_seeds.end(), seed) == sweep_seeds.end()) {
      problems.push_back(Diagnostic{item.location(), what + ": seed " + std::to_string(seed) +
                                                         " is not one of the sweep's seeds"});
    } else if (std::find(out.begin(), out.end(), seed) != out.end()) {
      problems.push_back(Diagnostic{item.location(), what + ": seed " + std::to_string(seed) + " comes twice"});
    } else {
      out.push_back(seed);
    }
  }
  return out;
}

}  // namespace

Sweep LoadSweep(const fs::path& file) {
  const ConfigNode root = LoadYamlFile(file);
  if (!root.IsMap()) throw ConfigError(SourceLocation{file.string(), 1, 1}, "a sweep file must be a map");
  std::vector<Diagnostic> problems;
  const SweepSpec spec =
      ParseOptions<SweepSpec>(&root, OptionsContext{"", "sweep", SourceLocation{file.string(), 1, 1}},
                              {"axes", "groups", "overrides", "legends"});
  Sweep sweep;
  sweep.file = file;
  sweep.name = spec.name.empty() ? file.stem().string() : spec.name;
  sweep.mode = spec.mode;
  sweep.base = fs::path(spec.base).is_absolute() ? fs::path(spec.base) : file.parent_path() / spec.base;
  if (!fs::is_regular_file(sweep.base)) {
    throw ConfigError(root.Find("base")->location(), "base experiment '" + spec.base + "' not found (resolved to " +
                                                         sweep.base.string() + ")");
  }
  // One axis: a list of values, each a list of overrides applied together. A plain axis sets one
  // key per value; a group (under `groups:`) sets several keys per value.
  struct Axis {
    std::string name;
    std::vector<std::vector<Override>> values;
    std::vector<std::string> labels;
    // A group value's `seeds:` (a subset of the sweep's): the only seeds its runs take, e.g. one
    // for a deterministic optimiser whose seeds would all give the same run. Empty: all of them.
    std::vector<std::vector<int>> seeds;
    SourceLocation where;
  };
  std::vector<Axis> axes;
  auto key_path = [&](const std::string& key, const SourceLocation& where, const std::string& what) {
    std::vector<std::string> path = SplitPath(key);
    bool ok = true;
    for (const std::string& s : path) ok &= ValidKeySegment(s);
    if (!ok) {
      problems.push_back(Diagnostic{where, what + " '" + key + "' is not a valid key path (a.b.c)"});
      path.clear();
    }
    return path;
  };
  std::vector<Override> fixed;  // `overrides:` applies to every run and is not part of the labels
  if (const ConfigNode::Entry* fixed_entry = root.FindEntry("overrides")) {
    if (!fixed_entry->value.IsMap()) {
      throw ConfigError(fixed_entry->value.location(), "'overrides' must be a map of key path: value for every run");
    }
    for (const ConfigNode::Entry& e : fixed_entry->value.entries()) {
      std::vector<std::string> path = key_path(e.key, e.key_location, "override");
      if (!path.empty()) fixed.push_back(Override{path, e.value, OverrideText(path, e.value), e.value.location()});
    }
  }
  if (const ConfigNode::Entry* groups_entry = root.FindEntry("groups")) {
    if (!groups_entry->value.IsMap()) {
      throw ConfigError(groups_entry->value.location(),
                        "'groups' must be a map from a group name to a list of maps of key path: value");
    }
    for (const ConfigNode::Entry& g : groups_entry->value.entries()) {
      Axis axis;
      axis.name = g.key;
      axis.where = g.key_location;
      if (!g.value.IsSequence() || g.value.items().empty()) {
        problems.push_back(Diagnostic{g.value.location(), "group '" + g.key + "' must be a non-empty list of maps"});
        continue;
      }
      for (const ConfigNode& item : g.value.items()) {
        if (!item.IsMap() || item.entries().empty()) {
          problems.push_back(Diagnostic{item.location(), "each value of group '" + g.key +
                                                             "' must be a non-empty map of key path: value"});
          continue;
        }
        std::vector<Override> set;
        std::vector<int> only_seeds;
        std::string choices, all;
        for (const ConfigNode::Entry& e : item.entries()) {
          if (e.key == "seeds") {
            only_seeds = GroupSeeds(e, spec.seeds, g.key, problems);
            continue;
          }
          std::vector<std::string> path = key_path(e.key, e.key_location, "key");
          if (path.empty()) continue;
          Override o{path, e.value, OverrideText(path, e.value), e.value.location()};
          // A run is named by the group's choices: its one-segment keys (method=mops, optimizer=cmaes)
          // and plugin picks (task.plugin: star names it task=star); other nested keys
          // (llm.options.transcript=...) ride along unnamed.
          if (path.size() == 1) {
            choices += (choices.empty() ? "" : ",") + o.text;
          } else if (path.size() == 2 && path[1] == "plugin" && e.value.IsScalar()) {
            choices += (choices.empty() ? "" : ",") + path[0] + "=" + e.value.scalar();
          }
          all += (all.empty() ? "" : ",") + o.text;
          set.push_back(std::move(o));
        }
        if (set.empty() && !only_seeds.empty()) {
          problems.push_back(Diagnostic{item.location(), "a value of group '" + g.key +
                                                             "' needs a key path: value besides 'seeds'"});
        }
        axis.values.push_back(std::move(set));
        axis.seeds.push_back(std::move(only_seeds));
        axis.labels.push_back(choices.empty() ? all : choices);
      }
      axes.push_back(std::move(axis));
    }
  }
  if (const ConfigNode::Entry* axes_entry = root.FindEntry("axes")) {
    if (!axes_entry->value.IsMap()) {
      throw ConfigError(axes_entry->value.location(), "'axes' must be a map from key path to a list of values");
    }
    for (const ConfigNode::Entry& e : axes_entry->value.entries()) {
      Axis axis;
      axis.name = e.key;
      axis.where = e.key_location;
      const std::vector<std::string> path = key_path(e.key, e.key_location, "axis");
      if (path.empty()) continue;
      if (!e.value.IsSequence() || e.value.items().empty()) {
        problems.push_back(Diagnostic{e.value.location(), "axis '" + e.key + "' must be a non-empty list of values"});
        continue;
      }
      for (const ConfigNode& value : e.value.items()) {
        Override o{path, value, OverrideText(path, value), value.location()};
        axis.labels.push_back(o.text);
        axis.values.push_back({std::move(o)});
        axis.seeds.emplace_back();
      }
      axes.push_back(std::move(axis));
    }
  }
  for (const Axis& a : axes) {  // runs are grouped by label in reports: two values must not share one
    for (std::size_t i = 0; i < a.labels.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (a.labels[i] == a.labels[j]) {
          problems.push_back(Diagnostic{a.values[i].empty() ? a.where : a.values[i].front().where,
                                        "values " + std::to_string(j + 1) + " and " + std::to_string(i + 1) + " of '" +
                                            a.name + "' have the same label '" + a.labels[i] +
                                            "'; give each a different one-segment key (e.g. task: star)"});
        }
      }
    }
  }
  if (sweep.mode == SweepMode::kZip && !axes.empty()) {
    for (const Axis& a : axes) {
      if (a.values.size() != axes.front().values.size()) {
        problems.push_back(Diagnostic{a.where, "mode zip needs axes of equal length: '" + a.name + "' has " +
                                                   std::to_string(a.values.size()) + " values, '" +
                                                   axes.front().name + "' has " +
                                                   std::to_string(axes.front().values.size())});
      }
    }
  }
  if (!problems.empty()) throw ConfigError(problems);

  std::vector<std::vector<std::size_t>> combos;
  if (axes.empty()) {
    combos.push_back({});
  } else if (sweep.mode == SweepMode::kZip) {
    for (std::size_t i = 0; i < axes.front().values.size(); ++i) combos.push_back(std::vector<std::size_t>(axes.size(), i));
  } else {
    std::vector<std::size_t> index(axes.size(), 0);
    while (true) {
      combos.push_back(index);
      std::size_t k = axes.size();
      while (k > 0) {
        --k;
        if (++index[k] < axes[k].values.size()) break;
        index[k] = 0;
        if (k == 0) {
          k = axes.size() + 1;
          break;
        }
      }
      if (k == axes.size() + 1) break;
    }
  }
  const ConfigNode* seeds_node = root.Find("seeds");
  std::vector<std::optional<int>> seeds;
  if (spec.seeds.empty()) {
    seeds.push_back(std::nullopt);
  } else {
    for (int s : spec.seeds) seeds.push_back(s);
  }
  int index = 0;
  for (const std::vector<std::size_t>& combo : combos) {
    for (std::size_t s = 0; s < seeds.size(); ++s) {
      bool taken = true;  // a group value that names its seeds skips the others
      for (std::size_t a = 0; a < axes.size(); ++a) {
        const std::vector<int>& only = axes[a].seeds[combo[a]];
        taken &= only.empty() || std::find(only.begin(), only.end(), seeds[s].value_or(0)) != only.end();
      }
      if (!taken) continue;
      SweepRun run;
      run.index = index++;
      run.overrides = fixed;
      for (std::size_t a = 0; a < axes.size(); ++a) {
        run.label += (run.label.empty() ? "" : ",") + axes[a].labels[combo[a]];
        for (const Override& o : axes[a].values[combo[a]]) run.overrides.push_back(o);
      }
      if (seeds[s]) {
        const ConfigNode& seed_node = seeds_node->items()[s];
        Override o{{"seed"}, seed_node, "seed=" + std::to_string(*seeds[s]), seed_node.location()};
        run.label += (run.label.empty() ? "" : ",") + o.text;
        run.overrides.push_back(std::move(o));
      }
      sweep.runs.push_back(std::move(run));
    }
  }
  // Legends: a map from a compared setting to its name in reports; every key must be a setting.
  if (const ConfigNode::Entry* entry = root.FindEntry("legends")) {
    const ConfigNode& legends = entry->value;
    if (!legends.IsMap()) {
      problems.push_back(Diagnostic{legends.location(), "legends must be a map: setting (a run label without seed= and "
                                                        "task=, e.g. \"method=cap\") -> the name reports give it"});
    } else {
      std::vector<std::string> settings;
      for (const SweepRun& run : sweep.runs) {
        const std::string setting = SettingOfLabel(run.label);
        if (std::find(settings.begin(), settings.end(), setting) == settings.end()) settings.push_back(setting);
      }
      for (const ConfigNode::Entry& e : legends.entries()) {
        if (!e.value.IsScalar()) {
          problems.push_back(Diagnostic{e.value.location(), "the legend of '" + e.key + "' must be a string"});
        } else if (std::find(settings.begin(), settings.end(), e.key) == settings.end()) {
          problems.push_back(Diagnostic{e.key_location, "legend for '" + e.key + "', which no run of the sweep has; settings: " +
                                                            JoinNames(settings) + "." + DidYouMean(e.key, settings)});
        } else {
          sweep.legends.emplace_back(e.key, e.value.scalar());
        }
      }
    }
    if (!problems.empty()) throw ConfigError(problems);
  }
  return sweep;
}

std::string SettingOfLabel(const std::string& label) {
  std::string setting, part;
  std::istringstream in(label);
  while (std::getline(in, part, ',')) {
    if (part.empty() || part.rfind("seed=", 0) == 0 || part.rfind("task=", 0) == 0 || part.rfind("environment=", 0) == 0)
      continue;
    setting += (setting.empty() ? "" : ",") + part;
  }
  return setting;
}

std::vector<Experiment> ValidateSweep(const Sweep& sweep, const std::vector<Override>& extra,
                                      const PluginRegistry& registry) {
  std::vector<Experiment> experiments;
  // The same problem usually shows in many runs: report it once, with the runs it affects.
  std::vector<std::pair<std::string, std::vector<std::string>>> seen;
  std::vector<Diagnostic> unique;
  for (const SweepRun& run : sweep.runs) {
    std::vector<Override> overrides = run.overrides;
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    try {
      experiments.push_back(ValidateExperiment(ComposeExperiment(sweep.base, overrides), registry));
    } catch (const ConfigError& e) {
      for (const Diagnostic& d : e.diagnostics()) {
        const std::string key = d.ToString();
        auto it = std::find_if(seen.begin(), seen.end(), [&](const auto& p) { return p.first == key; });
        const std::string label = "run " + std::to_string(run.index) + (run.label.empty() ? "" : " (" + run.label + ")");
        if (it == seen.end()) {
          seen.emplace_back(key, std::vector<std::string>{label});
          unique.push_back(d);
        } else {
          it->second.push_back(label);
        }
      }
    }
  }
  if (!unique.empty()) {
    for (std::size_t i = 0; i < unique.size(); ++i) {
      const auto& runs = seen[i].second;
      unique[i].message += " [in " + runs.front() +
                           (runs.size() > 1 ? " and " + std::to_string(runs.size() - 1) + " more" : "") + "]";
    }
    throw ConfigError(unique);
  }
  return experiments;
}

}  // namespace mops
