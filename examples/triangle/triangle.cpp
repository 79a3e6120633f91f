// An out-of-tree task plugin for the drawing domain: an equilateral triangle. It is built against
// an installed mops only (find_package(mops)), dropped on MOPS_PLUGIN_PATH and named in YAML; the
// host is not rebuilt. See docs/authoring-plugins.md.
#include <cmath>
#include <numbers>

#include <mops/simulator.hpp>  // Rollout and the ink strokes the camera saw
#include <mops/task.hpp>       // Task, CostReport, MOPS_TASK_PLUGIN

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

class Triangle final : public mops::Task {
 public:
  explicit Triangle(const Options& options) : options_(options) {}

  std::string Goal() const override {
    return "Draw an equilateral triangle on the whiteboard: three straight sides of equal length whose ends meet.";
  }
  double SuccessTarget() const override { return options_.target; }
  // Optional: where the normalised performance of reports reaches 0 (the wrong-count constant).
  double MaxError() const override { return 123456789; }

 protected:
  void DoCost(const mops::Rollout& rollout, mops::CostReport* report) const override {
    const auto& s = rollout.strokes;
    if (s.size() != 3) {  // the drawing domain's early exits
      report->total = 123456789;
      report->note = "expected 3 lines, got " + std::to_string(s.size());
      return;
    }
    for (const mops::InkStroke& st : s) {
      if (!st.pixel_start.allFinite() || !st.pixel_vector.allFinite()) {
        report->total = 1e10;
        report->note = "a line is infeasible or outside the board";
        return;
      }
    }
    double connectivity = 0, lengths[3], mean = 0, angles = 0;
    for (int i = 0; i < 3; ++i) {
      const mops::InkStroke& a = s[i];
      const mops::InkStroke& b = s[(i + 1) % 3];
      connectivity += (a.pixel_start + a.pixel_vector - b.pixel_start).squaredNorm();
      lengths[i] = a.pixel_vector.norm();
      mean += lengths[i] / 3;
      const double interior = Angle(-s[(i + 2) % 3].pixel_vector, a.pixel_vector);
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
    add("size", mean < options_.min_side_px ? 700 : 0);
  }

 private:
  Options options_;
};

}  // namespace
}  // namespace triangle

// One registration per shared object: environment, name, description, class, options.
MOPS_TASK_PLUGIN("draw", "triangle", "An equilateral triangle, 3 lines (an out-of-tree example)", triangle::Triangle,
                 triangle::Options)
