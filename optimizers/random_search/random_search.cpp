// Random sampling: uniform in the problem's box when it has one (the PRoC3S domain), otherwise in
// x0 ± sigma0 per coordinate (the reference hard-codes ±0.025 and 1000 samples; both are options
// here and the budget is honoured).
#include <cmath>

#include "mops/optimizer.hpp"

namespace mops::optimizers {
namespace {

enum class Center { kX0, kBest };

struct RandomSearchOptions {
  double sigma0 = 0.025;
  Center center = Center::kX0;
  bool include_x0 = true;
  int batch = 16;

  static void Declare(OptionsDeclaration<RandomSearchOptions>& d) {
    d.Add("sigma0", &RandomSearchOptions::sigma0,
          "Half-width of the sampling box around the centre (unbounded problems).")
        .Above(0);
    d.Add("center", &RandomSearchOptions::center, {{"x0", Center::kX0}, {"best", Center::kBest}},
          "Unbounded problems: sample around x0 (the reference) or around the best point so far.");
    d.Add("include_x0", &RandomSearchOptions::include_x0, "Evaluate x0 itself first (the reference does).");
    d.Add("batch", &RandomSearchOptions::batch, "Samples per batch (evaluated in parallel).").InRange(1, 1000000);
  }
};

class RandomSearch final : public Optimizer {
 public:
  explicit RandomSearch(const RandomSearchOptions& options) : options_(options) {}

 protected:
  void DoInitialize(const OptimizerProblem&, Rng&) override { first_ = true; }

  std::vector<std::vector<double>> DoAsk(std::int64_t max_count) override {
    const OptimizerProblem& p = problem();
    const std::size_t n = p.x0.size();
    const bool bounded = !p.lower.empty() && !p.upper.empty();
    const std::vector<double>& center = options_.center == Center::kBest && std::isfinite(best().value) ? best().x : p.x0;
    const int count = static_cast<int>(std::min<std::int64_t>(options_.batch, max_count));
    std::vector<std::vector<double>> xs;
    xs.reserve(static_cast<std::size_t>(count));
    if (first_ && options_.include_x0) xs.push_back(p.x0);
    first_ = false;
    while (static_cast<int>(xs.size()) < count) {
      std::vector<double> x(n);
      for (std::size_t i = 0; i < n; ++i) {
        const double lo = bounded ? p.lower[i] : center[i] - options_.sigma0;
        const double hi = bounded ? p.upper[i] : center[i] + options_.sigma0;
        x[i] = rng().Uniform(lo, hi);
      }
      ClipToBounds(x);  // one-sided bounds
      xs.push_back(std::move(x));
    }
    return xs;
  }

  void DoTell(const std::vector<std::vector<double>>&, const std::vector<double>&) override {}

 private:
  RandomSearchOptions options_;
  bool first_ = true;
};

}  // namespace
}  // namespace mops::optimizers

MOPS_PLUGIN(mops::Optimizer, "random_search", "Uniform random sampling in the problem's box or around x0",
            mops::optimizers::RandomSearch, mops::optimizers::RandomSearchOptions)
