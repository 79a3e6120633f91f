// `mops program run`: runs an LLM program outside any optimisation, for people checking an LLM's
// output by hand.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "commands.hpp"
#include "mops/config_node.hpp"
#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/log.hpp"
#include "mops/plan_evaluation.hpp"
#include "mops/program_search.hpp"
#include "mops/program.hpp"
#include "mops/registry.hpp"
#include "mops/run_record.hpp"

namespace mops::cli {
namespace {

struct ProgramRun {
  std::string environment;
  std::string task;
  std::string solver = "aula";
  std::string simulator = "kinematic";
  // Each plugin's options, as an inline YAML map (e.g. --environment-options "{scene: wall}").
  std::string environment_options, task_options, solver_options, simulator_options;
  std::string program;
  ParameterSource parameters = ParameterSource::kInitialGuess;
  std::string state_file;
  std::vector<std::string> skills;
  std::string params;
  double cpu_seconds = 2.0;
  std::string json;  // --json: where to write the evaluation as JSON
  std::string config;                  // --config: take the plugins from this experiment
  std::vector<std::string> overrides;  // ... with these key.path=value overrides (as mops run)
};

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string ParamText(const ActionParam& p) {
  if (std::holds_alternative<std::monostate>(p)) return "None";
  if (const bool* b = std::get_if<bool>(&p)) return *b ? "True" : "False";
  if (const double* d = std::get_if<double>(&p)) return Num(*d);
  return "'" + std::get<std::string>(p) + "'";
}

double NumberOf(const ConfigNode& n, const char* what) {
  if (!n.IsScalar()) throw ConfigError(n.location(), std::string(what) + " must be a number");
  try {
    return std::stod(n.scalar());
  } catch (...) {
    throw ConfigError(n.location(), std::string(what) + " must be a number, got '" + n.scalar() + "'");
  }
}

ProgramState ReadState(const std::string& file) {
  ProgramState state;
  if (file.empty()) return state;
  const ConfigNode root = LoadYamlFile(file);
  if (const ConfigNode* c = root.Find("class")) state.class_name = c->scalar();
  if (const ConfigNode* frames = root.Find("frames")) {
    for (const ConfigNode& f : frames->items()) {
      ProgramFrame frame;
      for (const ConfigNode::Entry& e : f.entries()) {
        double* fields[] = {&frame.x_pos, &frame.y_pos, &frame.z_pos, &frame.x_rot, &frame.y_rot, &frame.z_rot};
        const char* names[] = {"x_pos", "y_pos", "z_pos", "x_rot", "y_rot", "z_rot"};
        bool known = false;
        for (int i = 0; i < 6; ++i) {
          if (e.key == names[i]) {
            *fields[i] = NumberOf(e.value, names[i]);
            known = true;
          }
        }
        if (e.key == "name") {
          frame.name = e.value.scalar();
        } else if (e.key == "size" || e.key == "color") {
          for (const ConfigNode& v : e.value.items()) (e.key == "size" ? frame.size : frame.color).push_back(NumberOf(v, e.key.c_str()));
        } else if (!known) {
          throw ConfigError(e.key_location, "unknown frame field '" + e.key +
                                                "'; fields: name, x_pos, y_pos, z_pos, x_rot, y_rot, z_rot, size, color");
        }
      }
      state.frames.push_back(frame);
    }
  }
  return state;
}

// --params: a JSON list of numbers (the flat vector), or the program's own structure.
void FlattenJson(const nlohmann::ordered_json& j, std::vector<double>* out) {
  if (j.is_number()) {
    out->push_back(j.get<double>());
  } else if (j.is_array() || j.is_object()) {
    for (const auto& item : j) FlattenJson(item, out);
  }
}

// An --<kind>-options value as a node (null when not given). Throws ConfigError naming the flag.
std::optional<ConfigNode> InlineOptions(const std::string& text, const std::string& flag) {
  if (text.empty()) return std::nullopt;
  ConfigNode node = ParseYaml(text, flag);
  if (!node.IsMap()) throw ConfigError(SourceLocation{flag, 1, 1}, "options must be a map, e.g. \"{key: value}\"");
  return node;
}

int Run(const GlobalFlags& flags, const ProgramRun& r) {
  const std::optional<ConfigNode> environment_options = InlineOptions(r.environment_options, "--environment-options");
  const std::optional<ConfigNode> task_options = InlineOptions(r.task_options, "--task-options");
  const std::optional<ConfigNode> solver_options = InlineOptions(r.solver_options, "--solver-options");
  const std::optional<ConfigNode> simulator_options = InlineOptions(r.simulator_options, "--simulator-options");
  auto pointer = [](const std::optional<ConfigNode>& n) { return n ? &*n : nullptr; };
  const std::string text = ReadFile(r.program);
  std::optional<std::string> code = ExtractCode(text);
  if (!code) {
    if (r.program.size() > 3 && r.program.substr(r.program.size() - 3) == ".py") {
      code = text;
    } else {
      std::cerr << "error: " << r.program << " has no ```python block (name a .py file to run plain code)\n";
      return 1;
    }
  }
  ProgramSpec spec;
  spec.code = *code;
  spec.state = ReadState(r.state_file);
  if (r.state_file.empty()) spec.state.class_name = "DrawState";
  spec.skills = r.skills;
  // With an environment, the program sees its state and skills, and the plan is scored.
  std::optional<PluginRegistry> registry;
  PluginPtr<Environment> environment;
  PluginPtr<Task> task;
  PluginPtr<TrajectorySolver> solver;
  PluginPtr<Simulator> simulator;
  if (!r.config.empty()) {
    // The experiment's environment, task, solver and simulator, composed and validated as `mops run`
    // does (presets, group=name and key.path=value overrides), e.g. environment=draw_commanded.
    if (!r.environment.empty() || !r.task.empty() || !r.environment_options.empty() || !r.task_options.empty() ||
        !r.solver_options.empty() || !r.simulator_options.empty()) {
      std::cerr << "error: give either --config (with overrides) or --environment/--task and their options\n";
      return 2;
    }
    std::vector<std::filesystem::path> dirs;
    for (const std::string& d : SearchPath(flags)) dirs.emplace_back(d);
    registry = PluginRegistry::Scan(dirs);
    const Experiment e = ValidateExperiment(ComposeExperiment(r.config, ParseOverrides(r.overrides)), *registry);
    const PluginSelection* env = e.Plugin(PluginKind::kEnvironment);
    if (env == nullptr) {
      std::cerr << "error: " << r.config << " has no environment (method '" << e.method() << "')\n";
      return 2;
    }
    environment = registry->Create<Environment>(*env);
    spec.state = environment->ProgramStateOf(environment->InitialScene());
    spec.skills = environment->SkillNames();
    const PluginSelection* t = e.Plugin(PluginKind::kTask);
    const PluginSelection* so = e.Plugin(PluginKind::kSolver);
    const PluginSelection* si = e.Plugin(PluginKind::kSimulator);
    if (t != nullptr && so != nullptr && si != nullptr) {
      task = registry->Create<Task>(*t);
      solver = registry->Create<TrajectorySolver>(*so);
      simulator = registry->Create<Simulator>(*si);
      std::cout << "experiment: " << r.config << " (environment " << env->name << ", task " << t->name << ", solver "
                << so->name << ", simulator " << si->name << ")\n";
    }
  } else if (!r.overrides.empty()) {
    std::cerr << "error: overrides (" << r.overrides.front() << ") need --config\n";
    return 2;
  } else if (!r.environment.empty()) {
    std::vector<std::filesystem::path> dirs;
    for (const std::string& d : SearchPath(flags)) dirs.emplace_back(d);
    registry = PluginRegistry::Scan(dirs);
    environment = registry->Create<Environment>(r.environment, pointer(environment_options), OptionsContext{});
    spec.state = environment->ProgramStateOf(environment->InitialScene());
    spec.skills = environment->SkillNames();
    if (!r.task.empty()) {
      const PluginEntry& entry = registry->Find(PluginKind::kTask, r.task);
      if (entry.info->environment == kAnyEnvironment) {
        const ConfigNode* given = pointer(task_options);
        const ConfigNode* named = given != nullptr && given->IsMap() ? given->Find("environment") : nullptr;
        if (named == nullptr || !named->IsScalar() || named->scalar() != r.environment) {
          std::cerr << "error: task '" << r.task << "' serves any environment: give --task-options "
                    << "'{environment: " << r.environment << ", ...}'\n";
          return 2;
        }
      } else if (entry.info->environment != r.environment) {
        std::cerr << "error: task '" << r.task << "' belongs to environment '" << entry.info->environment << "'\n";
        return 2;
      }
      task = registry->Create<Task>(r.task, pointer(task_options), OptionsContext{});
    }
  }
  spec.limits.cpu_seconds = r.cpu_seconds;
  Program::LoadResult loaded = Program::Load(spec);
  if (loaded.error) {
    std::cerr << "error (" << ToString(loaded.error.kind) << "): " << loaded.error.message << "\n";
    return 1;
  }
  Program& program = *loaded.program;
  std::cout << "program: " << r.program << " (defines: ";
  for (std::size_t i = 0; i < program.functions().size(); ++i) std::cout << (i ? ", " : "") << program.functions()[i];
  const bool guess = r.parameters == ParameterSource::kInitialGuess;
  std::cout << ")\nparameters: "
            << (guess ? "initial_guess" : r.parameters == ParameterSource::kDomain ? "domain" : "none") << "\n";
  std::vector<double> x;
  ParamPassing passing = ParamPassing::kNone;
  if (r.parameters != ParameterSource::kNone) {
    const ProgramParameters p = guess ? program.InitialGuess() : program.Domain();
    if (p.error) {
      std::cerr << "error (" << ToString(p.error.kind) << "): " << p.error.message << "\n";
      return 1;
    }
    passing = guess ? ParamPassing::kPositional : ParamPassing::kKeyword;
    x = p.x0;
    if (!r.params.empty()) {
      std::vector<double> given;
      try {
        FlattenJson(nlohmann::ordered_json::parse(r.params), &given);
      } catch (const std::exception& e) {
        std::cerr << "error: --params is not JSON: " << e.what() << "\n";
        return 2;
      }
      if (given.size() != x.size()) {
        std::cerr << "error: --params has " << given.size() << " numbers; the program has " << x.size()
                  << " parameters\n";
        return 2;
      }
      x = given;
    }
    std::cout << (guess ? "initial guess" : "domain (box centre)") << ": " << program.ParamsToJson(x)
              << "\ndimension: " << x.size() << "\n";
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::cout << "  " << p.names[i] << " = " << Num(x[i]);
      if (!p.lower.empty()) std::cout << "  in [" << Num(p.lower[i]) << ", " << Num(p.upper[i]) << "]";
      std::cout << "\n";
    }
  }
  const PlanResult plan = program.Plan(x, passing);
  if (!plan.output.empty()) std::cout << "output:\n" << plan.output << (plan.output_truncated ? "\n[truncated]\n" : "\n");
  if (plan.error) {
    std::cerr << "error (" << ToString(plan.error.kind) << "): " << plan.error.message << "\n";
    return 1;
  }
  std::cout << "plan: " << plan.actions.size() << " actions\n";
  for (std::size_t i = 0; i < plan.actions.size(); ++i) {
    const Action& a = plan.actions[i];
    std::cout << "  " << i << " " << a.name << "(";
    for (std::size_t k = 0; k < a.params.size(); ++k) std::cout << (k ? ", " : "") << ParamText(a.params[k]);
    std::cout << ")\n";
  }
  if (environment && task) {
    if (!solver) solver = registry->Create<TrajectorySolver>(r.solver, pointer(solver_options), OptionsContext{});
    if (!simulator) simulator = registry->Create<Simulator>(r.simulator, pointer(simulator_options), OptionsContext{});
    const PlanEvaluation e = EvaluatePlan(PlanPipeline{*environment, *solver, *simulator, *task}, plan.actions,
                                          environment->InitialScene(), 1e10);
    std::cout << "cost: " << Num(e.cost.total) << " (target " << Num(task->SuccessTarget()) << ")";
    if (!e.cost.note.empty()) std::cout << " — " << e.cost.note;
    std::cout << "\n";
    for (const auto& [name, value] : e.cost.terms) std::cout << "  " << name << " " << Num(value) << "\n";
    if (!e.error.empty()) std::cout << "problem: " << e.error << "\n";
    if (!r.json.empty()) {
      // For scripts (benchmarks/fidelity_draw.py): the cost, the outcome, and what the rollout says
      // of the arm — its largest torque as a fraction of the joint's effort, its tracking error,
      // the largest contact force.
      using json = nlohmann::ordered_json;
      auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
      const RobotModel& robot = environment->InitialScene().robot();
      double torque_ratio = 0, peak_force = 0;
      const int n = robot.dofs();
      for (std::size_t i = 0; n > 0 && i < e.rollout.joint_torques.size(); ++i) {
        const double effort = robot.DofJoint(static_cast<int>(i % static_cast<std::size_t>(n))).effort;
        if (std::isfinite(effort) && effort > 0) torque_ratio = std::max(torque_ratio, std::abs(e.rollout.joint_torques[i]) / effort);
      }
      for (const ContactInterval& c : e.rollout.contacts) {
        for (double f : c.normal_force) peak_force = std::max(peak_force, f);
      }
      json out = {{"cost", number(e.cost.total)}, {"terms", json::object()}, {"error", e.error},
                  {"outcome", e.outcome ? json::parse(e.outcome->ToJson()) : json(nullptr)},
                  {"max_tracking_error", e.rollout.max_tracking_error}, {"peak_torque_ratio", torque_ratio},
                  {"peak_contact_force", peak_force}, {"solve_s", e.solve_s}, {"simulate_s", e.simulate_s},
                  {"simulator_message", e.rollout.message}};
      for (const auto& [name, value] : e.cost.terms) out["terms"][name] = number(value);
      try {
        WriteFileAtomic(r.json, out.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
      } catch (const std::exception& ex) {
        std::cerr << "error: cannot write " << r.json << ": " << ex.what() << "\n";
        return 1;
      }
    }
  }
  return 0;
}

}  // namespace

void AddProgramCommand(CLI::App& app, const GlobalFlags& flags, int* exit_code) {
  CLI::App* program = app.add_subcommand("program", "Work with LLM programs outside an experiment");
  program->require_subcommand(1);
  static ProgramRun options;
  CLI::App* run = program->add_subcommand(
      "run", "Run a program (an LLM reply with ```python blocks, or a .py file): its parameters and its plan");
  run->add_option("--program", options.program, "The reply or .py file")->required()->check(CLI::ExistingFile);
  run->add_option("--environment", options.environment,
                  "Environment plugin: the program gets its state and skills (instead of --state/--skills)");
  run->add_option("--task", options.task, "Task plugin of that environment: the plan is executed and scored");
  run->add_option("--solver", options.solver, "Solver plugin used with --task")->capture_default_str();
  run->add_option("--simulator", options.simulator, "Simulator plugin used with --task (pushing: mujoco)")
      ->capture_default_str();
  run->add_option("--environment-options", options.environment_options,
                  "The environment's options as an inline YAML map, e.g. \"{scene: wall}\"");
  run->add_option("--task-options", options.task_options, "The task's options as an inline YAML map");
  run->add_option("--solver-options", options.solver_options, "The solver's options as an inline YAML map");
  run->add_option("--simulator-options", options.simulator_options, "The simulator's options as an inline YAML map");
  // The program's parameters, as each method reads them (by the method's name, or by what it reads).
  const std::map<std::string, ParameterSource> sources = {
      {"initial_guess", ParameterSource::kInitialGuess}, {"domain", ParameterSource::kDomain},
      {"none", ParameterSource::kNone},  {"mops", ParameterSource::kInitialGuess},
      {"proc3s", ParameterSource::kDomain}, {"cap", ParameterSource::kNone}};
  run->add_option("--parameters,--method", options.parameters,
                  "initial_guess (as mops: gen_initial_guess), domain (as proc3s: gen_domain) or none (as cap: "
                  "gen_plan only)")
      ->transform(CLI::CheckedTransformer(sources));
  run->add_option("--state", options.state_file,
                  "YAML state: class (DrawState, PushState) and frames [{name, x_pos, y_pos, z_pos, size, color}]")
      ->check(CLI::ExistingFile);
  run->add_option("--skills", options.skills, "Allowed action names (default: any)")->delimiter(',');
  run->add_option("--params", options.params, "JSON: the flat parameter vector, or the program's own structure");
  run->add_option("--cpu-seconds", options.cpu_seconds, "CPU limit per call")->capture_default_str();
  run->add_option("--config", options.config,
                  "An experiment: its environment, task, solver and simulator (with their presets and options) "
                  "instead of --environment/--task/--solver/--simulator")
      ->check(CLI::ExistingFile);
  run->add_option("overrides", options.overrides,
                  "With --config: key.path=value and group=preset overrides, as mops run takes them");
  run->add_option("--json", options.json,
                  "With --task: also write the evaluation as JSON (cost, terms, outcome, peak torque ratio, tracking "
                  "error, peak contact force) to this file");
  run->callback([&flags, exit_code] {
    SetLogLevel(flags.quiet ? LogLevel::kError : flags.verbose ? LogLevel::kDebug : LogLevel::kInfo);
    try {
      *exit_code = Run(flags, options);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      *exit_code = 2;
    }
  });
}

}  // namespace mops::cli
