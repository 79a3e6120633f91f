// Task 'push_line' of the pushing domain (shared/reference/mops-reference.md §4.2): the six blocks
// on a straight line, equally spaced.
#include "mops/push/costs.hpp"
#include "mops/push/task.hpp"

namespace mops::push {
namespace {

struct LineOptions {
  double target = 1.0;
  LineFit fit = LineFit::kPrincipal;
  double infeasibility_penalty = 1000;
  static void Declare(OptionsDeclaration<LineOptions>& d) {
    d.Add("target", &LineOptions::target,
          "Success when the cost is at most this: 1 is an RMS distance of 1 cm from the fitted line.")
        .AtLeast(0);
    d.Add("fit", &LineOptions::fit, {{"principal", LineFit::kPrincipal}, {"ols", LineFit::kOls}},
          "principal: residuals perpendicular to the points' principal direction (any line); ols: the reference's "
          "y = m x + b (vertical residuals, degenerate for a vertical line).");
    d.Add("infeasibility_penalty", &LineOptions::infeasibility_penalty,
          "Added when an action has no feasible motion (the reference's +1000).")
        .Above(0);
  }
};

class LineTask final : public OutcomeTask {
 public:
  explicit LineTask(const LineOptions& o) : OutcomeTask(o.infeasibility_penalty), o_(o) {
    SetMaxError(UntouchedCost(SceneKind::kBlocks));  // the figures' scale: untouched = 0
  }
  std::string Goal() const override { return "Push the blocks so that they form a straight line, evenly spaced."; }
  double SuccessTarget() const override { return o_.target; }

 protected:
  void ScoreOutcome(const PushOutcome& outcome, CostReport* report) const override {
    *report = LineCost(outcome.MovableXy(), o_.fit);
  }

 private:
  LineOptions o_;
};

}  // namespace
}  // namespace mops::push

MOPS_TASK_PLUGIN("push", "push_line", "Six blocks on an evenly spaced line (cost of the reference, §4.2)",
                 mops::push::LineTask, mops::push::LineOptions)
