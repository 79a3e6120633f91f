// An out-of-tree task plugin for the drawing domain: an equilateral triangle. It is built against
// an installed mops only (find_package(mops): mops::sdk and the drawing domain's SDK mops::draw),
// dropped on MOPS_PLUGIN_PATH and named in YAML; the host is not rebuilt. See
// docs/authoring-plugins.md.
#include <cmath>
#include <numbers>

#include <mops/draw/geometry.hpp>  // the drawing domain's constants (kWrongCount, kInfeasible, kSizePenalty, kFigureMaxError)
#include <mops/draw/task.hpp>      // mops::draw::StrokeTask: a task over the strokes the camera saw

namespace triangle {
namespace {

// Options: every field has a default, a description and a range; unknown keys are errors.
struct Options {
  double target = 1.0;
  double min_side_px = 40;
  static void Declare(mops::OptionsDeclaration<Options>& d) {
    d.Add("target", &Options::target, "Success when the cost is at most this.").AtLeast(0);
    d.Add("min_side_px", &Options::min_side_px, "Sides shorter than this (on average, in pixels) cost 700.").Above(0);
  }
};

double Angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm() + 1e-12), -1.0, 1.0));
}

class Triangle final : public mops::draw::StrokeTask {
 public:
  explicit Triangle(const Options& options) : options_(options) {}

  std::string Goal() const override {
    return "Draw an equilateral triangle on the whiteboard: three straight sides of equal length whose ends meet.";
  }
  double SuccessTarget() const override { return options_.target; }
  // Optional: where the normalised performance of reports reaches 0 (the drawing tasks' scale).
  double MaxError() const override { return mops::draw::kFigureMaxError; }

 protected:
  // The strokes as the top camera saw them: start point and vector in pixels, in drawing order.
  void ScoreStrokes(const std::vector<mops::draw::Stroke>& s, mops::CostReport* report) const override {
    if (s.size() != 3) {  // the drawing domain's early exits
      report->total = mops::draw::kWrongCount;
      report->note = "expected 3 lines, got " + std::to_string(s.size());
      return;
    }
    for (const mops::draw::Stroke& st : s) {
      if (!st.start.allFinite() || !st.vector.allFinite()) {
        report->total = mops::draw::kInfeasible;
        report->note = "a line is infeasible or outside the board";
        return;
      }
    }
    double connectivity = 0, lengths[3], mean = 0, angles = 0;
    for (int i = 0; i < 3; ++i) {
      const mops::draw::Stroke& a = s[i];
      const mops::draw::Stroke& b = s[(i + 1) % 3];
      connectivity += (a.start + a.vector - b.start).squaredNorm();
      lengths[i] = a.vector.norm();
      mean += lengths[i] / 3;
      const double interior = Angle(-s[(i + 2) % 3].vector, a.vector);
      angles += std::pow(interior - std::numbers::pi / 3, 2);
    }
    double variance = 0;
    for (double l : lengths) variance += (l - mean) * (l - mean) / 3;
    auto add = [&](const char* name, double value) {
      report->terms.emplace_back(name, value);
      report->total += value;
    };
    add("connectivity", 100 * connectivity);
    add("side_length", 500 * variance / (mean * mean + 1e-12));
    add("interior_angle", 100 * angles);
    add("size", mean < options_.min_side_px ? mops::draw::kSizePenalty : 0);
  }

 private:
  Options options_;
};

}  // namespace
}  // namespace triangle

// One registration per shared object: environment, name, description, class, options.
MOPS_TASK_PLUGIN("draw", "triangle", "An equilateral triangle, 3 lines (an out-of-tree example)", triangle::Triangle,
                 triangle::Options)
