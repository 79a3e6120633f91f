// Hill climbing in two flavours:
//  - "probabilistic" (the paper's): Gaussian perturbations of the current point whose step size
//    follows the 1/5th success rule, and worse moves accepted with probability
//    exp(-(f' - f) / T), where the temperature T = temperature * |f| cools geometrically; with
//    adapt_step: false the proposal stays N(x, sigma0^2) (a fixed generation distribution, the form
//    of Romeo & Sangiovanni-Vincentelli's probabilistic hill climbing);
//  - "pattern" (the reference release's): deterministic coordinate pattern search — for each
//    dimension in order try +step then -step, restart from dimension 0 on the first improvement,
//    halve the step after a full sweep without one.
#include <cmath>

#include "mops/optimizer.hpp"

namespace mops::optimizers {
namespace {

enum class Mode { kProbabilistic, kPattern };

struct HillClimbingOptions {
  Mode mode = Mode::kProbabilistic;
  double sigma0 = 0.05;
  double temperature = 0.01;
  double cooling = 0.995;
  int batch = 1;
  double min_step = 1e-12;
  bool adapt_step = true;

  static void Declare(OptionsDeclaration<HillClimbingOptions>& d) {
    d.Add("mode", &HillClimbingOptions::mode, {{"probabilistic", Mode::kProbabilistic}, {"pattern", Mode::kPattern}},
          "probabilistic: random perturbations with step adaptation and annealed acceptance; "
          "pattern: the reference's coordinate pattern search.");
    d.Add("sigma0", &HillClimbingOptions::sigma0, "Initial step size (the reference's pattern search uses 0.05).")
        .Above(0);
    d.Add("temperature", &HillClimbingOptions::temperature,
          "probabilistic: initial temperature relative to |f| of the current point; 0 = greedy.")
        .AtLeast(0);
    d.Add("cooling", &HillClimbingOptions::cooling, "probabilistic: temperature factor per evaluation.")
        .InRange(0, 1);
    d.Add("batch", &HillClimbingOptions::batch,
          "probabilistic: perturbations proposed per step (evaluated in parallel; the best is the proposal).")
        .InRange(1, 100000);
    d.Add("min_step", &HillClimbingOptions::min_step, "Stop when the step size falls below this.").AtLeast(0);
    d.Add("adapt_step", &HillClimbingOptions::adapt_step,
          "probabilistic: adapt the step size by the 1/5th success rule; false keeps sigma0 (a fixed proposal).");
  }
};

class HillClimbing final : public Optimizer {
 public:
  explicit HillClimbing(const HillClimbingOptions& options) : options_(options) {}

 protected:
  void DoInitialize(const OptimizerProblem& problem, Rng&) override {
    n_ = static_cast<int>(problem.x0.size());
    current_ = problem.x0;
    current_value_ = INFINITY;
    have_current_ = false;
    step_ = options_.sigma0;
    temperature_scale_ = options_.temperature;
    dim_ = 0;
    sign_ = +1;
    improved_in_sweep_ = false;
  }

  std::vector<std::vector<double>> DoAsk(std::int64_t max_count) override {
    if (!have_current_) return {current_};  // evaluate the start point first
    if (step_ < options_.min_step) {
      AddStopReason("tolx", "step size below min_step");
      return {};
    }
    if (options_.mode == Mode::kPattern) {
      std::vector<double> x = current_;
      x[dim_] += sign_ * step_;
      ClipToBounds(x);
      return {x};
    }
    const int count = static_cast<int>(std::min<std::int64_t>(options_.batch, max_count));
    std::vector<std::vector<double>> xs(static_cast<std::size_t>(count), current_);
    for (std::vector<double>& x : xs) {
      for (double& xi : x) xi += step_ * rng().Normal();
      ClipToBounds(x);
    }
    return xs;
  }

  void DoTell(const std::vector<std::vector<double>>& xs, const std::vector<double>& values) override {
    if (!have_current_) {
      have_current_ = true;
      current_value_ = values.front();
      return;
    }
    if (options_.mode == Mode::kPattern) {
      TellPattern(xs.front(), values.front());
      return;
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < values.size(); ++i) {
      if (values[i] < values[best]) best = i;
    }
    const double f = values[best];
    // 1/5th success rule (Rechenberg; damping 1 + n/2 as in the (1+1)-ES).
    const double damping = 1.0 + n_ / 2.0;
    bool accept = f < current_value_;
    if (accept) {
      if (options_.adapt_step) step_ *= std::exp(1.0 / damping);
    } else {
      if (options_.adapt_step) step_ *= std::exp(-0.25 / damping);
      if (std::isfinite(f) && temperature_scale_ > 0) {
        const double temperature = temperature_scale_ * std::max(std::abs(current_value_), 1e-12);
        accept = std::isfinite(current_value_) && rng().Uniform() < std::exp(-(f - current_value_) / temperature);
      }
    }
    temperature_scale_ *= std::pow(options_.cooling, static_cast<double>(values.size()));
    if (accept || !std::isfinite(current_value_)) {
      current_ = xs[best];
      current_value_ = f;
    }
  }

 private:
  void TellPattern(const std::vector<double>& x, double f) {
    if (f < current_value_) {
      current_ = x;
      current_value_ = f;
      dim_ = 0;
      sign_ = +1;
      improved_in_sweep_ = true;
      return;
    }
    if (sign_ > 0) {
      sign_ = -1;
      return;
    }
    sign_ = +1;
    if (++dim_ < n_) return;
    dim_ = 0;
    if (!improved_in_sweep_) step_ *= 0.5;
    improved_in_sweep_ = false;
  }

  HillClimbingOptions options_;
  int n_ = 0;
  std::vector<double> current_;
  double current_value_ = INFINITY;
  bool have_current_ = false;
  double step_ = 0;
  double temperature_scale_ = 0;
  int dim_ = 0;
  int sign_ = +1;
  bool improved_in_sweep_ = false;
};

}  // namespace
}  // namespace mops::optimizers

MOPS_PLUGIN(mops::Optimizer, "hill_climbing",
            "Probabilistic hill climbing (step adaptation, annealed acceptance) or the reference's pattern search",
            mops::optimizers::HillClimbing, mops::optimizers::HillClimbingOptions)
