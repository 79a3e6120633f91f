// Task 'push_circle' of the pushing domain (shared/reference/mops-reference.md §4.1): the six
// blocks on a circle of radius 0.2 m, equally spaced.
#include "mops/push/costs.hpp"
#include "mops/push/task.hpp"

namespace mops::push {
namespace {

struct CircleOptions {
  double target = 1.0;
  double radius = 0.2;
  double infeasibility_penalty = 1000;
  static void Declare(OptionsDeclaration<CircleOptions>& d) {
    d.Add("target", &CircleOptions::target,
          "Success when the cost is at most this: 1 is a radius error of about 1.3 cm per block (the reference's "
          "PRoC3S threshold; its MOPS hard-codes 0.02).")
        .AtLeast(0);
    d.Add("radius", &CircleOptions::radius, "Radius of the circle and spacing of neighbours (m).").Above(0);
    d.Add("infeasibility_penalty", &CircleOptions::infeasibility_penalty,
          "Added when an action has no feasible motion (the reference's +1000).")
        .Above(0);
  }
};

class CircleTask final : public OutcomeTask {
 public:
  explicit CircleTask(const CircleOptions& o) : OutcomeTask(o.infeasibility_penalty), o_(o) {
    SetMaxError(UntouchedCost(SceneKind::kBlocks));  // the figures' scale: untouched = 0
  }
  std::string Goal() const override {
    return "Push the blocks so that they form a circle of radius 0.2 m, evenly spaced around its centre.";
  }
  double SuccessTarget() const override { return o_.target; }

 protected:
  void ScoreOutcome(const PushOutcome& outcome, CostReport* report) const override {
    *report = CircleCost(outcome.MovableXy(), o_.radius);
  }

 private:
  CircleOptions o_;
};

}  // namespace
}  // namespace mops::push

MOPS_TASK_PLUGIN("push", "push_circle", "Six blocks on a circle of radius 0.2 m (cost of the reference, §4.1)",
                 mops::push::CircleTask, mops::push::CircleOptions)
