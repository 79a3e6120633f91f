// Task 'pentagon' of the drawing domain: cost terms, weights and constants of
// shared/reference/mops-reference.md §2, over the strokes the camera sees.
#include "draw_geometry.hpp"
#include "mops/simulator.hpp"
#include "mops/task.hpp"

namespace mops::draw {
namespace {

struct Options {
  double target = 1.0;

  static void Declare(OptionsDeclaration<Options>& d) {
    d.Add("target", &Options::target,
          "Success when the cost is at most this (the reference's MOPS uses 0.02 with commanded strokes; "
          "PRoC3S's 1.0 suits executed strokes).")
        .AtLeast(0);

  }
};

class PentagonTask final : public Task {
 public:
  explicit PentagonTask(const Options& options) : options_(options) {}
  std::string Goal() const override {
    return "Draw an equilateral pentagon on the whiteboard: five straight sides of equal length whose ends meet.";
  }
  double SuccessTarget() const override { return options_.target; }

 protected:
  void DoCost(const Rollout& rollout, CostReport* report) const override {
    std::vector<Stroke> strokes;
    for (const InkStroke& s : rollout.strokes) strokes.push_back(Stroke{s.pixel_start, s.pixel_vector});
    *report = PentagonCost(strokes);
  }

 private:
  Options options_;
};

}  // namespace
}  // namespace mops::draw

MOPS_TASK_PLUGIN("draw", "pentagon", "An equilateral pentagon, 5 lines (cost terms of the reference, §2.2)", mops::draw::PentagonTask, mops::draw::Options)
