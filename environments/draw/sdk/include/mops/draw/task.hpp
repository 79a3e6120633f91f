// The base of a drawing task: a goal, a success target and a cost over the strokes the camera saw.
// A task out of tree derives from it and writes one function (see examples/triangle).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mops/draw/geometry.hpp"
#include "mops/draw/outcome.hpp"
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

/// A task of the drawing domain. DoCost hands the strokes to ScoreStrokes; a plugin registers with
/// MOPS_TASK_PLUGIN("draw", …).
class StrokeTask : public Task {
 protected:
  /// The cost of `strokes` (pixel start and vector, in drawing order).
  virtual void ScoreStrokes(const std::vector<Stroke>& strokes, CostReport* report) const = 0;

  /// The outcome of the draw environment; throws Error for another environment's outcome.
  static const DrawOutcome& Drawing(const Outcome& outcome);

 private:
  void DoCost(const Outcome& outcome, CostReport* report) const final;
};

/// A drawing task whose cost is a function of the strokes and its options (the shipped tasks).
template <class Options>
class DrawTask : public StrokeTask {
 public:
  using CostFunction = CostReport (*)(const std::vector<Stroke>&, const Options&);
  DrawTask(const Options& options, std::string goal, CostFunction cost)
      : options_(options), goal_(std::move(goal)), cost_(cost) {}
  std::string Goal() const override { return goal_; }
  double SuccessTarget() const override { return options_.target; }
  /// kFigureMaxError (1500; geometry.hpp says why): success >= 0.905, an untuned guess ~0.4-0.5.
  double MaxError() const override { return kFigureMaxError; }

 protected:
  void ScoreStrokes(const std::vector<Stroke>& strokes, CostReport* report) const override {
    *report = cost_(strokes, options_);
  }

 private:
  Options options_;
  std::string goal_;
  CostFunction cost_;
};

}  // namespace mops::draw
