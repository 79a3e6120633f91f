// bbo: the optimiser alone on a built-in test function (no LLM, no robot): the optimiser level of
// the framework, and what the peer comparison in benchmarks/ runs.
#include <nlohmann/json.hpp>

#include "mops/evaluation.hpp"
#include "mops/experiment.hpp"
#include "mops/log.hpp"
#include "mops/method.hpp"
#include "mops/optimizer.hpp"
#include "mops/run_record.hpp"
#include "mops/test_functions.hpp"

namespace mops::methods {
namespace {

struct BboOptions {
  std::string function = "sphere";
  int dimension = 10;
  double x0 = 3.0;
  std::optional<double> target;
  std::int64_t budget = 1000;
  static void Declare(OptionsDeclaration<BboOptions>& d) {
    d.Add("function", &BboOptions::function, "Built-in test objective to minimise.").OneOf(TestFunctionNames());
    d.Add("dimension", &BboOptions::dimension, "Number of variables.").InRange(1, 100000);
    d.Add("x0", &BboOptions::x0, "Every coordinate of the start point.");
    d.Add("target", &BboOptions::target, "Stop once f <= target (null: run the whole budget).");
    d.Add("budget", &BboOptions::budget, "Evaluations.").InRange(1, 1e12);
  }
};

class Bbo final : public Method {
 public:
  explicit Bbo(const BboOptions& o) : o_(o) {}
  std::vector<PluginKind> Needs() const override { return {PluginKind::kOptimizer}; }

 protected:
  void DoRun(MethodContext& context, MethodResult* out) override {
    const Experiment& experiment = context.experiment;
    PluginPtr<Optimizer> optimizer = context.Create<Optimizer>();
    const std::string& optimizer_name = context.Selection(PluginKind::kOptimizer).name;
    OptimizerProblem problem;
    problem.x0.assign(static_cast<std::size_t>(o_.dimension), o_.x0);
    problem.budget = o_.budget;
    problem.target = o_.target;
    const std::string function = o_.function;
    const ObjectiveFunction objective = [&function](const std::vector<double>& x, std::int64_t) {
      return EvaluateTestFunction(function, x.data(), static_cast<int>(x.size()));
    };
    ProgressLine progress;
    const MinimizeResult result = Minimize(
        *optimizer, problem, context.rng.Derive("optimizer"), objective, context.evaluator,
        experiment.settings.run.penalty,
        [&](const std::vector<Evaluation>& batch, const Optimizer& o) {
          context.record.AppendEvaluations(1, batch);
          progress.Update("bbo " + optimizer_name + "/" + function + ": " + std::to_string(o.evaluations()) + "/" +
                          std::to_string(problem.budget) + " evaluations, best " + ShortNumberText(o.best().value));
        },
        context.stop);
    progress.Finish();

    out->best_cost = result.best.value;
    out->success = o_.target ? result.best.value <= *o_.target : true;
    RunResult r;
    r.method = experiment.method();
    r.seed = experiment.settings.seed;
    r.target = o_.target;
    r.success = out->success;
    r.best_cost = result.best.value;
    r.best_attempt = 1;
    r.attempts = 1;
    r.evaluations = result.evaluations;
    r.wall_s = result.wall_seconds;
    r.best_params_json = nlohmann::json(result.best.x).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    nlohmann::ordered_json extra;
    extra["function"] = function;
    extra["dimension"] = o_.dimension;
    extra["optimizer"] = optimizer_name;
    extra["failed_evaluations"] = result.failures;
    extra["stop_reasons"] = nlohmann::json::array();
    for (const StopReason& s : result.stop_reasons) extra["stop_reasons"].push_back({{"name", s.name}, {"detail", s.detail}});
    extra["optimizer_overhead_us_per_eval"] =
        result.evaluations > 0 ? 1e6 * result.optimizer_seconds / static_cast<double>(result.evaluations) : 0.0;
    extra["workers"] = context.evaluator.workers();
    r.extra_json = extra.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    context.record.WriteResult(r);
    LogInfo("best cost " + NumberText(result.best.value) + " after " + std::to_string(result.evaluations) +
            " evaluations (" + (result.stop_reasons.empty() ? std::string("?") : result.stop_reasons.front().name) +
            ")");
  }

 private:
  BboOptions o_;
};

}  // namespace
}  // namespace mops::methods

MOPS_PLUGIN(mops::Method, "bbo", "An optimiser alone on a built-in test function (no LLM, no robot)",
            mops::methods::Bbo, mops::methods::BboOptions)
