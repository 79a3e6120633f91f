// A task of an environment: its goal, its cost over a rollout and its success target.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mops/plugin.hpp"

namespace mops {

struct Rollout;  // mops/simulator.hpp

/// A cost and the named terms it is the sum of (plus early-exit constants such as "wrong count").
struct CostReport {
  double total = 0;
  std::vector<std::pair<std::string, double>> terms;
  std::string note;  ///< why an early-exit constant was used, if one was
};

/// A task plugin names its environment in its registration (MOPS_TASK_PLUGIN); the host refuses a
/// task/environment mismatch. Cost is const and thread-safe.
class Task : public PluginObject {
 public:
  /// The goal given to the LLM.
  virtual std::string Goal() const = 0;
  /// Costs at or below this count as success.
  virtual double SuccessTarget() const = 0;
  /// The base throws Error for a NaN total (the evaluation engine records it as a failed evaluation).
  CostReport Cost(const Rollout& rollout) const;

 protected:
  virtual void DoCost(const Rollout& rollout, CostReport* report) const = 0;
};

template <>
struct PluginKindOf<Task> {
  static constexpr PluginKind value = PluginKind::kTask;
};

}  // namespace mops
