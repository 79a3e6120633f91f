#include "mops/conformance.hpp"

#include <cmath>
#include <functional>

#include "mops/config_node.hpp"
#include "mops/environment.hpp"
#include "mops/error.hpp"
#include "mops/llm_backend.hpp"
#include "mops/method.hpp"
#include "mops/optimizer.hpp"
#include "mops/registry.hpp"
#include "mops/simulator.hpp"
#include "mops/task.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {
namespace {

using CheckOutcome = ConformanceCheck::Outcome;

// A check body returns normally to pass, throws Skip to skip, anything else to fail.
struct Skip {
  std::string why;
};

bool HasRequired(const OptionsSchema& schema) {
  for (const OptionSpec& f : schema.fields) {
    if (f.required) return true;
  }
  return false;
}

void Require(bool ok, const std::string& why) {
  if (!ok) throw Error(why);
}

// Makes and destroys one object (Create checks it is of the interface's type).
template <class Interface>
void CreateTyped(const PluginRegistry& registry, std::string_view name) {
  const PluginPtr<Interface> typed = registry.Create<Interface>(name, nullptr, OptionsContext{});
  Require(typed != nullptr, "the factory returned no object");
}

void CreateFromDefaults(const PluginRegistry& registry, PluginKind kind, std::string_view name) {
  switch (kind) {
    case PluginKind::kMethod: return CreateTyped<Method>(registry, name);
    case PluginKind::kLlm: return CreateTyped<LlmBackend>(registry, name);
    case PluginKind::kOptimizer: return CreateTyped<Optimizer>(registry, name);
    case PluginKind::kSolver: return CreateTyped<TrajectorySolver>(registry, name);
    case PluginKind::kSimulator: return CreateTyped<Simulator>(registry, name);
    case PluginKind::kEnvironment: return CreateTyped<Environment>(registry, name);
    case PluginKind::kTask: return CreateTyped<Task>(registry, name);
  }
  throw Error("unknown plugin kind");
}

}  // namespace

std::vector<ConformanceCheck> CheckConformance(const PluginRegistry& registry, PluginKind kind,
                                               std::string_view name) {
  const PluginEntry& e = registry.Find(kind, name);
  const std::string id = std::string(PluginKindName(kind)) + "/" + std::string(name);
  const OptionsContext ctx{"options", id, {}};
  std::vector<ConformanceCheck> results;
  auto run = [&](std::string check, std::string what, const std::function<void()>& body) {
    ConformanceCheck c{std::move(check), std::move(what), CheckOutcome::kPass, {}};
    try {
      body();
    } catch (const Skip& s) {
      c.outcome = CheckOutcome::kSkip;
      c.detail = s.why;
    } catch (const std::exception& ex) {
      c.outcome = CheckOutcome::kFail;
      c.detail = ex.what();
    } catch (...) {
      c.outcome = CheckOutcome::kFail;
      c.detail = "a non-standard exception";
    }
    results.push_back(std::move(c));
  };
  const bool required = HasRequired(*e.info->schema);

  run("schema_documented", "the plugin and every option have a description; optional options have defaults", [&] {
    Require(!e.info->description.empty(), "the plugin has no description");
    for (const OptionSpec& f : e.info->schema->fields) {
      Require(!f.description.empty(), "option '" + f.name + "' has no description");
      Require(f.required || f.type == OptionType::kSection || !f.default_text.empty(),
              "option '" + f.name + "' is optional but shows no default");
    }
  });
  run("defaults_valid", "the defaults resolve, name every option, and read back unchanged", [&] {
    if (required) throw Skip{"the plugin has required options"};
    const ConfigNode resolved = e.info->parse(nullptr, ctx).resolved;
    for (const OptionSpec& f : e.info->schema->fields) {
      Require(resolved.Find(f.name) != nullptr, "the resolved defaults lack option '" + f.name + "'");
    }
    const std::string again = ToYaml(e.info->parse(&resolved, ctx).resolved);
    Require(again == ToYaml(resolved), "the defaults, written out and read back, changed:\n" + ToYaml(resolved) +
                                           "became\n" + again);
  });
  run("rejects_unknown_option", "an unknown option is a ConfigError naming file:line:column and key", [&] {
    const ConfigNode options = ParseYaml("definitely_not_an_option: 1\n", "conformance.yaml");
    try {
      e.info->parse(&options, ctx);
    } catch (const ConfigError& error) {
      const std::string expected = "conformance.yaml:1:1: unknown key 'definitely_not_an_option'";
      Require(std::string(error.what()).find(expected) != std::string::npos,
              std::string("the error does not say '") + expected + "': " + error.what());
      return;
    }
    throw Error("an unknown option was accepted");
  });
  run("constructs_from_defaults", "the factory makes an object of the plugin's interface from its defaults", [&] {
    if (required) throw Skip{"the plugin has required options"};
    CreateFromDefaults(registry, kind, name);
  });

  if (kind == PluginKind::kTask) {
    run("task_environment", "the task names its environment and that environment plugin is loaded", [&] {
      Require(!e.info->environment.empty(), "the task names no environment (MOPS_TASK_PLUGIN's first argument)");
      if (e.info->environment == kAnyEnvironment) {  // it serves any: its options name one
        Require(e.info->schema->Find("environment") != nullptr,
                "a task for any environment ('*') needs an option 'environment' naming the one it is for");
        return;
      }
      Require(registry.Has(PluginKind::kEnvironment, e.info->environment),
              "its environment '" + e.info->environment + "' is not a loaded environment plugin");
    });
    run("task_behaviour", "goal text, a finite target >= 0 below MaxError(), a finite cost above it when nothing ran", [&] {
      if (required) throw Skip{"the plugin has required options"};
      PluginPtr<Task> task = registry.Create<Task>(name, nullptr, OptionsContext{});
      // What the task's environment makes of a rollout in which nothing moved.
      PluginPtr<Environment> environment = registry.Create<Environment>(e.info->environment, nullptr, OptionsContext{});
      const Scene& scene = environment->InitialScene();
      Rollout nothing;
      nothing.status = SimulationStatus::kOk;
      nothing.final_q = scene.q();
      nothing.bodies = scene.bodies();
      const std::shared_ptr<const Outcome> outcome = environment->Interpret(scene, PlanExecution{}, nothing);
      Require(!task->Goal().empty(), "Goal() is empty");
      const double target = task->SuccessTarget();
      Require(std::isfinite(target) && target >= 0, "SuccessTarget() is " + std::to_string(target));
      const CostReport report = task->Cost(*outcome);  // nothing drawn, nothing moved: an early exit
      Require(std::isfinite(report.total), "the cost when nothing ran is not finite");
      Require(report.total > target, "a rollout in which nothing ran counts as success (cost " + std::to_string(report.total) +
                                         " <= target " + std::to_string(target) + ")");
      const double max_error = task->MaxError();
      Require(std::isnan(max_error) || max_error > target,
              "MaxError() " + std::to_string(max_error) + " does not exceed the success target");
    });
  }
  return results;
}

}  // namespace mops
