// Task 'push_wall' of the pushing domain (shared/reference/mops-reference.md §3.3, §4.3; the
// paper's eq. 5-9): push the red block around the wall onto the target. Needs the environment's
// `scene: wall`.
#include "mops/error.hpp"
#include "mops/push/costs.hpp"
#include "mops/push/scene.hpp"
#include "mops/push/task.hpp"

namespace mops::push {
namespace {

struct WallOptions {
  double target = 0.1;
  bool reference_compat = false;
  double infeasibility_penalty = 1000;
  static void Declare(OptionsDeclaration<WallOptions>& d) {
    d.Add("target", &WallOptions::target,
          "Success when the cost is at most this: about the cost of the block within 3 cm of the target with the "
          "gripper beside it (the untouched scene costs about 20).")
        .InRange(-10, 1000);
    d.Add("reference_compat", &WallOptions::reference_compat,
          "The reference's gripper term |p_b - 4 p_g|^2 instead of the paper's (4 |p_b - p_g|)^2.");
    d.Add("infeasibility_penalty", &WallOptions::infeasibility_penalty,
          "Added when an action has no feasible motion (the reference's +1000).")
        .Above(0);
  }
};

class WallTask final : public OutcomeTask {
 public:
  explicit WallTask(const WallOptions& o) : OutcomeTask(o.infeasibility_penalty), o_(o) {
    SetMaxError(UntouchedCost(SceneKind::kWall));  // the figures' scale: untouched = 0
  }
  std::string Goal() const override {
    return "Push the red block (big_red_block) around the wall to the target pose (target_pose).";
  }
  double SuccessTarget() const override { return o_.target; }

 protected:
  void ScoreOutcome(const PushOutcome& outcome, CostReport* report) const override {
    const BodyState* block = outcome.Find("big_red_block");
    const BodyState* target = outcome.Find(kTarget);
    const BodyState* wall = outcome.Find("wall");
    if (block == nullptr || target == nullptr || wall == nullptr) {
      throw Error("push_wall needs the wall scene (big_red_block, target_pose, wall): use the push_wall environment "
                  "(or the push environment's option scene: wall)");
    }
    WallState s;
    s.block = block->pose.p;
    s.target = target->pose.p;
    s.gripper = outcome.gripper;
    s.wall = wall->pose.p;
    s.initial = {-0.3, 0.3, 0.7};
    *report = WallCost(s, o_.reference_compat);
  }

 private:
  WallOptions o_;
};

}  // namespace
}  // namespace mops::push

MOPS_TASK_PLUGIN("push_wall", "push_wall", "The red block around the wall onto the target (the paper's eq. 5-9)",
                 mops::push::WallTask, mops::push::WallOptions)
