// Task 'hash' of the drawing domain: cost terms, weights and constants of
// shared/reference/mops-reference.md §2, over the strokes the camera sees.
#include "draw_geometry.hpp"
#include "mops/simulator.hpp"
#include "mops/task.hpp"

namespace mops::draw {
namespace {

struct Options {
  double target = 1.0;
  bool reference_compat = false;
  static void Declare(OptionsDeclaration<Options>& d) {
    d.Add("target", &Options::target,
          "Success when the cost is at most this (the reference's MOPS uses 0.02 with commanded strokes; "
          "PRoC3S's 1.0 suits executed strokes).")
        .AtLeast(0);
    d.Add("reference_compat", &Options::reference_compat, "Reproduce the reference's unwrapped parallelism angle difference (its bug, §2.3).");
  }
};

class HashTask final : public Task {
 public:
  explicit HashTask(const Options& options) : options_(options) {}
  std::string Goal() const override {
    return "Draw a hash symbol (#) on the whiteboard like a tic-tac-toe grid: two parallel horizontal and two parallel vertical straight lines of equal length, evenly spaced.";
  }
  double SuccessTarget() const override { return options_.target; }

 protected:
  void DoCost(const Rollout& rollout, CostReport* report) const override {
    std::vector<Stroke> strokes;
    for (const InkStroke& s : rollout.strokes) strokes.push_back(Stroke{s.pixel_start, s.pixel_vector});
    *report = HashCost(strokes, options_.reference_compat);
  }

 private:
  Options options_;
};

}  // namespace
}  // namespace mops::draw

MOPS_TASK_PLUGIN("draw", "hash", "A # grid, 4 lines (cost terms of the reference, §2.3, parallelism wrapped)", mops::draw::HashTask, mops::draw::Options)
