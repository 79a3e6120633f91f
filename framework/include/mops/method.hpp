// The seventh plugin kind: a method runs one experiment — the paper's MOPS, PRoC3S and
// Code-as-Policies, an optimiser alone on a test function, or a new baseline — from plugins the
// host builds for it, and leaves its record through RunRecord. The framework's building blocks
// (mops/program_search.hpp: the attempt loop and the feedback builder; mops/evaluation.hpp: the
// parallel evaluator) do the work, so a method is a small .so.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "mops/evaluation.hpp"
#include "mops/plugin.hpp"
#include "mops/registry.hpp"
#include "mops/rng.hpp"
#include "mops/stop.hpp"

namespace mops {

struct Experiment;
class RunRecord;

/// What a method runs with. Owned by the host for the duration of Method::Run.
struct MethodContext {
  const Experiment& experiment;
  const PluginRegistry& registry;
  RunRecord& record;
  Rng rng;                       ///< the run's root generator (derive named streams from it)
  ParallelEvaluator& evaluator;  ///< the run's evaluation threads
  StopCondition stop;            ///< the run's time limit and Ctrl-C

  /// Makes the experiment's plugin of the interface's kind from its parsed options. Throws
  /// PluginError when the experiment has none (a method asked for a kind it did not declare).
  template <class Interface>
  PluginPtr<Interface> Create() const {
    return registry.Create<Interface>(Selection(PluginKindOf<Interface>::value));
  }
  const PluginSelection& Selection(PluginKind kind) const;
};

/// How a run ended, as the method saw it.
struct MethodResult {
  bool success = false;   ///< the method's success criterion (a target reached)
  double best_cost = INFINITY;
  std::string status = "completed";  ///< or "failed" (e.g. the LLM never answered)
  std::string message;               ///< why it failed
};

class Method : public PluginObject {
 public:
  /// The plugin kinds a run of this method needs besides itself; validation requires exactly
  /// these sections.
  virtual std::vector<PluginKind> Needs() const = 0;
  /// Runs the experiment. Domain failures are results; throws only for misuse or broken config.
  MethodResult Run(MethodContext& context);

 protected:
  virtual void DoRun(MethodContext& context, MethodResult* result) = 0;
};

template <>
struct PluginKindOf<Method> {
  static constexpr PluginKind value = PluginKind::kMethod;
};

}  // namespace mops
