// The base of a pushing task: a goal, a success target, the infeasibility penalty and a cost over
// the push environment's outcome. A task out of tree derives from it and writes one function.
#pragma once

#include <string>
#include <utility>

#include "mops/push/outcome.hpp"
#include "mops/task.hpp"

namespace mops::push {

/// A task of the pushing domain. The cost is ScoreOutcome's plus `penalty` when an action could not
/// be carried out (the reference's +1000); a plugin registers with MOPS_TASK_PLUGIN("push", …).
class OutcomeTask : public Task {
 public:
  explicit OutcomeTask(double penalty) : penalty_(penalty) {}
  /// The penalty: every feasible plan scores below it, an infeasible one above (normalised 0).
  double MaxError() const override { return penalty_; }

 protected:
  virtual void ScoreOutcome(const PushOutcome& outcome, CostReport* report) const = 0;
  /// The outcome of the push environment; throws Error for another environment's outcome.
  static const PushOutcome& Pushed(const Outcome& outcome);

 private:
  void DoCost(const Outcome& outcome, CostReport* report) const final;
  double penalty_;
};

}  // namespace mops::push
