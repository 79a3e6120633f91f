// The base of a pushing task: a goal, a success target, the infeasibility penalty and a cost over
// the push environment's outcome. A task out of tree derives from it and writes one function.
#pragma once

#include <string>
#include <utility>

#include "mops/push/outcome.hpp"
#include "mops/push/scene.hpp"
#include "mops/task.hpp"

namespace mops::push {

/// A task of the pushing domain. The cost is ScoreOutcome's plus `penalty` when an action could not
/// be carried out (the reference's +1000); a plugin registers with MOPS_TASK_PLUGIN("push", …).
class OutcomeTask : public Task {
 public:
  explicit OutcomeTask(double penalty) : penalty_(penalty) {}
  /// What SetMaxError set (the built-in tasks: the cost of their scene untouched, so that a plan that
  /// leaves the blocks as they were, or worse, normalises to 0), else the penalty.
  double MaxError() const override { return max_error_ > 0 ? max_error_ : penalty_; }

 protected:
  virtual void ScoreOutcome(const PushOutcome& outcome, CostReport* report) const = 0;
  /// The outcome of the push environment; throws Error for another environment's outcome.
  static const PushOutcome& Pushed(const Outcome& outcome);
  /// What ScoreOutcome gives the scene of `kind` as it starts: nothing pushed, the gripper at the
  /// robot's start. Call it from the derived constructor (ScoreOutcome is virtual).
  double UntouchedCost(SceneKind kind) const;
  void SetMaxError(double max_error) { max_error_ = max_error; }

 private:
  void DoCost(const Outcome& outcome, CostReport* report) const final;
  double penalty_;
  double max_error_ = 0;
};

}  // namespace mops::push
