// What the drawing tasks share: the success target option, the strokes the camera saw turned into
// the cost functions' input, and the plumbing of the Task interface.
#pragma once

#include <string>
#include <utility>

#include "draw_geometry.hpp"
#include "mops/simulator.hpp"
#include "mops/task.hpp"

namespace mops::draw {

struct DrawTaskOptions {
  double target = 1.0;
  static void Declare(OptionsDeclaration<DrawTaskOptions>& d) {
    d.Add("target", &DrawTaskOptions::target,
          "Success when the cost is at most this (the reference's MOPS uses 0.02 with commanded strokes; "
          "PRoC3S's 1.0 suits executed strokes).")
        .AtLeast(0);
  }
};

/// A drawing task: a goal, a success target and a cost over the rollout's strokes.
template <class Options>
class DrawTask : public Task {
 public:
  using CostFunction = CostReport (*)(const std::vector<Stroke>&, const Options&);
  DrawTask(const Options& options, std::string goal, CostFunction cost)
      : options_(options), goal_(std::move(goal)), cost_(cost) {}
  std::string Goal() const override { return goal_; }
  double SuccessTarget() const override { return options_.target; }
  /// The wrong-line-count constant: the worst cost of a plan that draws (an infeasible plan's 1e10
  /// clamps to 0). Chosen because it is the one task-independent bound the costs share.
  double MaxError() const override { return kWrongCount; }

 protected:
  void DoCost(const Rollout& rollout, CostReport* report) const override {
    std::vector<Stroke> strokes;
    for (const InkStroke& s : rollout.strokes) strokes.push_back(Stroke{s.pixel_start, s.pixel_vector});
    *report = cost_(strokes, options_);
  }

 private:
  Options options_;
  std::string goal_;
  CostFunction cost_;
};

}  // namespace mops::draw
