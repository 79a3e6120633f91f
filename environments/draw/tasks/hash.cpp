// Task 'hash' of the drawing domain (shared/reference/mops-reference.md §2.3), with the parallelism
// angle difference wrapped modulo pi; reference_compat reproduces the reference's unwrapped one.
#include "mops/draw/task.hpp"

namespace mops::draw {
namespace {

struct HashOptions {
  double target = 1.0;
  bool reference_compat = false;
  static void Declare(OptionsDeclaration<HashOptions>& d) {
    d.Add("target", &HashOptions::target,
          "Success when the cost is at most this (the reference's MOPS uses 0.02 with commanded strokes; "
          "PRoC3S's 1.0 suits executed strokes).")
        .AtLeast(0);
    d.Add("reference_compat", &HashOptions::reference_compat,
          "Reproduce the reference's unwrapped parallelism angle difference (its bug, §2.3).");
  }
};

CostReport Score(const std::vector<Stroke>& strokes, const HashOptions& o) { return HashCost(strokes, o.reference_compat); }

class HashTask final : public DrawTask<HashOptions> {
 public:
  explicit HashTask(const HashOptions& o)
      : DrawTask(o,
                 "Draw a hash symbol (#) on the whiteboard like a tic-tac-toe grid: two parallel horizontal and two "
                 "parallel vertical straight lines of equal length, evenly spaced.",
                 &Score) {}
};

}  // namespace
}  // namespace mops::draw

MOPS_TASK_PLUGIN("draw", "hash", "A # grid, 4 lines (cost terms of the reference, §2.3, parallelism wrapped)",
                 mops::draw::HashTask, mops::draw::HashOptions)
