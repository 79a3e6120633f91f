// `mops bench optimizer`: an optimiser plugin on the built-in test functions, over seeds.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "mops/error.hpp"
#include "mops/evaluation.hpp"
#include "mops/experiment.hpp"
#include "mops/log.hpp"
#include "mops/optimizer.hpp"
#include "mops/registry.hpp"
#include "mops/benchmark_problems.hpp"
#include "mops/test_functions.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops::cli {
namespace {

struct OptimizerBench {
  std::string optimizer = "cmaes";
  std::string function = "sphere";
  int dim = 10;
  int seeds = 5;
  int first_seed = 1;
  double target = 1e-8;
  double x0 = 3.0;
  double sigma0 = 1.0;
  std::int64_t budget = 1000000;
  std::vector<std::string> sets;  // extra optimizer options, key=value
};

int RunOptimizerBench(const GlobalFlags& flags, const OptimizerBench& b) {
  std::vector<std::filesystem::path> dirs;
  for (const std::string& d : SearchPath(flags)) dirs.emplace_back(d);
  const PluginRegistry registry = PluginRegistry::Scan(dirs);
  const PluginEntry& entry = registry.Find(PluginKind::kOptimizer, b.optimizer);
  EvaluateTestFunction(b.function, nullptr, 0);  // rejects an unknown name up front

  ConfigNode options = ConfigNode::Map(SourceLocation{"command line", 0, 0});
  if (entry.info->schema->Find("sigma0") != nullptr) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", b.sigma0);
    options.Set("sigma0", ConfigNode::Scalar(text, SourceLocation{"--sigma0", 0, 0}));
  }
  for (const std::string& s : b.sets) {
    const Override o = ParseOverride(s);
    ConfigNode* node = &options;
    for (std::size_t i = 0; i + 1 < o.path.size(); ++i) {
      ConfigNode* child = node->FindMutable(o.path[i]);
      node = child ? child : &node->Set(o.path[i], ConfigNode::Map(o.where), o.where);
    }
    node->Set(o.path.back(), o.value, o.where);
  }
  const OptionsContext ctx{"optimizer.options", "optimizer/" + b.optimizer, SourceLocation{"command line", 0, 0}};

  std::vector<double> evals_to_target, all_evals, finals;
  double optimizer_seconds = 0;
  std::int64_t total_evaluations = 0;
  int successes = 0;
  ParallelEvaluator evaluator(1);
  const std::string function = b.function;
  const ObjectiveFunction objective = [&function](const std::vector<double>& x, std::int64_t) {
    return EvaluateTestFunction(function, x.data(), static_cast<int>(x.size()));
  };
  nlohmann::json runs = nlohmann::json::array();
  for (int s = 0; s < b.seeds; ++s) {
    PluginPtr<Optimizer> optimizer = registry.Create<Optimizer>(b.optimizer, &options, ctx);
    OptimizerProblem problem;
    problem.x0.assign(static_cast<std::size_t>(b.dim), b.x0);
    problem.budget = b.budget;
    problem.target = b.target;
    const int seed = b.first_seed + s;
    const MinimizeResult r =
        Minimize(*optimizer, problem, Rng(static_cast<std::uint64_t>(seed)).Derive("optimizer"), objective, evaluator, 1e300);
    const bool ok = r.best.value <= b.target;
    successes += ok;
    if (ok) evals_to_target.push_back(static_cast<double>(r.evaluations));
    all_evals.push_back(static_cast<double>(r.evaluations));
    finals.push_back(r.best.value);
    optimizer_seconds += r.optimizer_seconds;
    total_evaluations += r.evaluations;
    nlohmann::json stops = nlohmann::json::array();
    for (const StopReason& sr : r.stop_reasons) stops.push_back(sr.name);
    runs.push_back({{"seed", seed}, {"evaluations", r.evaluations}, {"best", r.best.value}, {"success", ok},
                    {"stop", stops}});
  }
  nlohmann::json j;
  j["optimizer"] = b.optimizer;
  j["function"] = b.function;
  j["dim"] = b.dim;
  j["seeds"] = b.seeds;
  j["target"] = b.target;
  j["x0"] = b.x0;
  j["sigma0"] = b.sigma0;
  j["budget"] = b.budget;
  j["success_rate"] = static_cast<double>(successes) / b.seeds;
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  j["median_evals"] = num(Quantile(evals_to_target, 0.5));
  j["q1_evals"] = num(Quantile(evals_to_target, 0.25));
  j["q3_evals"] = num(Quantile(evals_to_target, 0.75));
  j["median_final"] = num(Quantile(finals, 0.5));
  j["overhead_us_per_eval"] = total_evaluations ? 1e6 * optimizer_seconds / static_cast<double>(total_evaluations) : 0.0;
  j["runs"] = runs;
  std::cout << j.dump(2) << std::endl;
  return 0;
}

struct SolverBench {
  std::string problem = "keyframes";
  std::string solver = "aula";
  int steps = 0;
  int repeats = 11;
  std::vector<std::string> sets;
};

int RunSolverBench(const GlobalFlags& flags, const SolverBench& b) {
  std::vector<std::filesystem::path> dirs;
  for (const std::string& d : SearchPath(flags)) dirs.emplace_back(d);
  const PluginRegistry registry = PluginRegistry::Scan(dirs);
  ConfigNode options = ConfigNode::Map(SourceLocation{"command line", 0, 0});
  for (const std::string& s : b.sets) {
    const Override o = ParseOverride(s);
    options.Set(o.path.back(), o.value, o.where);
  }
  PluginPtr<TrajectorySolver> solver = registry.Create<TrajectorySolver>(
      b.solver, &options, OptionsContext{"solver.options", "solver/" + b.solver, SourceLocation{"command line", 0, 0}});
  const TrajectoryProblem problem = MakeBenchmarkProblem(b.problem, b.steps);
  std::vector<double> ms;
  SolveResult last;
  for (int r = 0; r < b.repeats; ++r) {
    last = solver->Solve(problem);  // cold: every solve starts from the problem's initial guess
    ms.push_back(1e3 * last.seconds);
  }
  nlohmann::json j;
  j["problem"] = b.problem;
  j["solver"] = b.solver;
  j["steps"] = problem.steps();
  j["dofs"] = problem.dofs();
  j["repeats"] = b.repeats;
  j["median_ms"] = Quantile(ms, 0.5);
  j["min_ms"] = Quantile(ms, 0.0);
  j["max_ms"] = Quantile(ms, 1.0);
  j["iterations"] = last.iterations;
  j["cost"] = last.cost;
  j["max_eq_violation"] = last.max_eq_violation;
  j["max_ineq_violation"] = last.max_ineq_violation;
  j["status"] = std::string(ToString(last.status));
  if (!last.message.empty()) j["message"] = last.message;
  std::cout << j.dump(2) << std::endl;
  return last.status == SolveStatus::kConverged ? 0 : 1;
}

// Runs a bench with the flags' log level; bad options and failures become exit code 2.
template <class F>
int Guarded(const GlobalFlags& flags, F&& body) {
  SetLogLevel(flags.quiet ? LogLevel::kError : flags.verbose ? LogLevel::kDebug : LogLevel::kInfo);
  try {
    return body();
  } catch (const ConfigError& e) {
    std::cerr << "error: invalid option\n" << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void AddBenchCommand(CLI::App& app, const GlobalFlags& flags, int* exit_code) {
  CLI::App* bench = app.add_subcommand("bench", "Measure a plugin on its benchmark problems (prints JSON)");
  bench->require_subcommand(1);
  static OptimizerBench bench_options;  // the callback runs after this function returns
  OptimizerBench* b = &bench_options;
  CLI::App* opt = bench->add_subcommand("optimizer", "An optimiser on a built-in test function, over seeds");
  opt->add_option("--optimizer", b->optimizer, "Optimizer plugin")->capture_default_str();
  opt->add_option("--function", b->function, "sphere, ellipsoid, rosenbrock or rastrigin")->capture_default_str();
  opt->add_option("--dim", b->dim, "Dimension")->capture_default_str()->check(CLI::Range(1, 100000));
  opt->add_option("--seeds", b->seeds, "Number of seeds")->capture_default_str()->check(CLI::Range(1, 100000));
  opt->add_option("--first-seed", b->first_seed, "First seed")->capture_default_str();
  opt->add_option("--target", b->target, "Success when f <= target")->capture_default_str();
  opt->add_option("--x0", b->x0, "Every coordinate of the start point")->capture_default_str();
  opt->add_option("--sigma0", b->sigma0, "The optimiser's sigma0 option")->capture_default_str();
  opt->add_option("--budget", b->budget, "Evaluations per seed")->capture_default_str()->check(CLI::PositiveNumber);
  opt->add_option("--set", b->sets, "Optimizer option key=value (repeatable)");
  static SolverBench solver_options;
  SolverBench* sb = &solver_options;
  CLI::App* sol = bench->add_subcommand("solver", "A trajectory solver on a benchmark problem (cold solves)");
  sol->add_option("--problem", sb->problem, "keyframes, push or surface_line")->capture_default_str();
  sol->add_option("--solver", sb->solver, "Solver plugin")->capture_default_str();
  sol->add_option("--steps", sb->steps, "Time steps (0: the problem's default)")->capture_default_str();
  sol->add_option("--repeats", sb->repeats, "Solves; the median time is reported")->capture_default_str()->check(CLI::PositiveNumber);
  sol->add_option("--set", sb->sets, "Solver option key=value (repeatable)");
  sol->callback([&flags, sb, exit_code] { *exit_code = Guarded(flags, [&] { return RunSolverBench(flags, *sb); }); });
  opt->callback([&flags, b, exit_code] { *exit_code = Guarded(flags, [&] { return RunOptimizerBench(flags, *b); }); });
}

}  // namespace mops::cli
