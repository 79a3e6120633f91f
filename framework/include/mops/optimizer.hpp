// Level 2: black-box optimisers over R^n, as ask/tell (nevergrad, pycma, libcmaes).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mops/plugin.hpp"
#include "mops/rng.hpp"

namespace mops {

/// What to minimise over: start point, optional box, budget and target.
struct OptimizerProblem {
  std::vector<double> x0;
  std::vector<double> lower;  ///< empty = unbounded; else one per dimension
  std::vector<double> upper;  ///< empty = unbounded; else one per dimension
  std::int64_t budget = 1000;  ///< evaluations; Ask never hands out more in total
  std::optional<double> target;  ///< stop once a value <= target has been told
};

/// Why an optimiser stopped, by name ("budget", "ftarget", "tolfun", "tolx", …).
struct StopReason {
  std::string name;
  std::string detail;
};

/// Ask/tell optimiser. The base class owns the bookkeeping every optimiser needs: argument checks,
/// the evaluation budget (respected exactly), the best point so far, stop reasons and non-finite
/// values. A plugin writes DoInitialize, DoAsk and DoTell.
///
/// Usage: Initialize(problem, rng); while (!Stopped()) { xs = Ask(); Tell(values_of(xs)); }
class Optimizer : public PluginObject {
 public:
  struct Candidate {
    std::vector<double> x;
    double value = std::numeric_limits<double>::infinity();
  };

  /// Starts a new run (any earlier state is discarded). Throws UsageError when x0 is empty or not
  /// finite, the bounds have the wrong size, lower > upper, x0 is outside them, or budget < 1.
  void Initialize(const OptimizerProblem& problem, Rng rng);

  /// The next batch of candidates to evaluate; empty once Stopped(). Never more than the budget
  /// left. Throws UsageError when the previous batch has not been told yet.
  std::vector<std::vector<double>> Ask();

  /// The values of the last batch, in order. NaN and ±inf are allowed and mean "as bad as it
  /// gets": the plugin sees +inf, the best point never becomes one. Throws UsageError when the
  /// size does not match the last Ask.
  void Tell(const std::vector<double>& values);

  bool Stopped() const { return !stop_reasons_.empty(); }
  const std::vector<StopReason>& stop_reasons() const { return stop_reasons_; }
  /// Best point told so far (value +inf and x = x0 before any finite value was told).
  const Candidate& best() const { return best_; }
  std::int64_t evaluations() const { return evaluations_; }
  int dimension() const { return static_cast<int>(problem_.x0.size()); }
  const OptimizerProblem& problem() const { return problem_; }

 protected:
  virtual void DoInitialize(const OptimizerProblem& problem, Rng& rng) = 0;
  /// At most `max_count` (> 0) candidates; returning none means the plugin has stopped (it should
  /// have called AddStopReason).
  virtual std::vector<std::vector<double>> DoAsk(std::int64_t max_count) = 0;
  /// `values` are finite or +inf, one per candidate of the last DoAsk (the batch may be shorter
  /// than the plugin's population only at the very end of the budget).
  virtual void DoTell(const std::vector<std::vector<double>>& xs, const std::vector<double>& values) = 0;

  /// Records a stop reason; the optimiser is stopped from then on.
  void AddStopReason(std::string name, std::string detail = {});
  /// Clips x into the problem's bounds (no-op when unbounded).
  void ClipToBounds(std::vector<double>& x) const;
  Rng& rng() { return rng_; }

 private:
  OptimizerProblem problem_;
  Rng rng_{0};
  Candidate best_;
  std::vector<std::vector<double>> pending_;
  std::vector<StopReason> stop_reasons_;
  std::int64_t evaluations_ = 0;
  bool initialized_ = false;
};

template <>
struct PluginKindOf<Optimizer> {
  static constexpr PluginKind value = PluginKind::kOptimizer;
};

}  // namespace mops
