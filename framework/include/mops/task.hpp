// A task of an environment: its goal, its cost over the environment's outcome and its success
// target.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mops/plugin.hpp"

namespace mops {

class Outcome;  // mops/environment.hpp

/// A cost and the named terms it is the sum of (plus early-exit constants such as "wrong count").
struct CostReport {
  double total = 0;
  std::vector<std::pair<std::string, double>> terms;
  std::string note;  ///< why an early-exit constant was used, if one was
};

/// A task plugin names its environment in its registration (MOPS_TASK_PLUGIN); the host refuses a
/// task/environment mismatch and hands the task only outcomes of that environment, whose SDK
/// defines their type (e.g. mops/draw/outcome.hpp). Cost is const and thread-safe.
class Task : public PluginObject {
 public:
  /// The goal given to the LLM.
  virtual std::string Goal() const = 0;
  /// Costs at or below this count as success.
  virtual double SuccessTarget() const = 0;
  /// The error at which the normalised performance 1 - log(1+e)/log(1+max) reaches 0 (the paper's
  /// figures; the paper never defines it). NaN (the default) = not defined: reports leave the
  /// column empty. Must exceed SuccessTarget().
  virtual double MaxError() const;
  /// The base throws Error for a NaN total (the evaluation engine records it as a failed evaluation).
  CostReport Cost(const Outcome& outcome) const;

 protected:
  virtual void DoCost(const Outcome& outcome, CostReport* report) const = 0;
};

/// 1 - log(1+error)/log(1+max_error), clamped to [0, 1]; NaN when max_error is NaN or error is not
/// a number (a run without a result).
double NormalisedPerformance(double error, double max_error);

template <>
struct PluginKindOf<Task> {
  static constexpr PluginKind value = PluginKind::kTask;
};

}  // namespace mops
