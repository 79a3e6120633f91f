// Warm starts of aula on the star's ten chained line problems: a base star is solved cold, then
// candidates around it (every endpoint moved by N(0, sigma), as CMA-ES proposes them) are solved
// cold, warm from the base's solutions (trajectory and multipliers) at the initial penalty, and
// warm at the penalty the base's solve ended at. Prints time, LM iterations and the trajectory
// cost per line solve, and how far the warm costs are from the cold ones.
//
//   build/benchmarks/mops_bench_warm_start [candidates] [sigma] [key=value ...]   (aula options)
//
// only=cold|initial|final runs that variant alone (after the base), for instruction counts:
//   valgrind --tool=callgrind build/benchmarks/mops_bench_warm_start 20 0.01 only=initial
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "mops/benchmark_problems.hpp"
#include "mops/config_node.hpp"
#include "mops/draw/skill.hpp"
#include "mops/log.hpp"
#include "mops/registry.hpp"
#include "mops/trajectory_problem.hpp"
#include "mops/trajectory_solver.hpp"

using namespace mops;
using namespace mops::draw;

namespace {

struct Tally {
  double ms = 0, iterations = 0, cost = 0, violation = 0;
  int solves = 0, failures = 0;
};

PluginPtr<TrajectorySolver> MakeAula(const PluginRegistry& registry, const std::string& yaml) {
  const ConfigNode options = ParseYaml(yaml, "command line");
  return registry.Create<TrajectorySolver>("aula", &options, OptionsContext{});
}

// Solves the lines one after the other from home; `warm` (null: cold) are the base's solutions.
std::vector<SolveResult> SolvePlan(const TrajectorySolver& solver, const std::vector<DrawLine>& lines,
                                   const std::vector<SolveResult>* warm, Tally* tally) {
  const auto robot = LoadPanda();
  const Board board;
  Eigen::VectorXd q = PandaHome();
  std::vector<SolveResult> out;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const TrajectoryProblem p = CompileDrawPlan({lines[k]}, robot, PandaBase(), q, board);
    const WarmStart w = warm ? WarmStart::From((*warm)[k]) : WarmStart{};
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult r = solver.Solve(p, warm ? &w : nullptr);
    tally->ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    tally->iterations += r.iterations;
    tally->cost += r.cost;
    tally->violation = std::max({tally->violation, r.max_eq_violation, r.max_ineq_violation});
    ++tally->solves;
    if (r.status != SolveStatus::kConverged) ++tally->failures;
    q = Eigen::Map<const Eigen::VectorXd>(r.trajectory.row(r.trajectory.steps - 1), q.size());
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int candidates = argc > 1 ? std::atoi(argv[1]) : 20;
  const double sigma = argc > 2 ? std::atof(argv[2]) : 0.01;
  std::string extra, only;
  for (int i = 3; i < argc; ++i) {
    const std::string kv = argv[i];
    const auto eq = kv.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "expected key=value, got '%s'\n", argv[i]);
      return 2;
    }
    if (kv.substr(0, eq) == "only") {
      only = kv.substr(eq + 1);
      continue;
    }
    extra += ", " + kv.substr(0, eq) + ": " + kv.substr(eq + 1);
  }
  auto wanted = [&only](const char* variant) { return only.empty() || only == variant; };
  if (std::getenv("MOPS_DEBUG")) SetLogLevel(LogLevel::kDebug);  // aula's outer iterations
  const PluginRegistry registry = PluginRegistry::Scan(PluginRegistry::DefaultSearchPath());
  const auto cold = MakeAula(registry, "{warm_start: false" + extra + "}");
  const auto warm_initial = MakeAula(registry, "{warm_penalty: initial" + extra + "}");
  const auto warm_final = MakeAula(registry, "{warm_penalty: final" + extra + "}");

  const std::vector<DrawLine> base = StarOutline(0.32, 0.24, 0.2, 0.1);
  Tally base_tally;
  const std::vector<SolveResult> base_solutions = SolvePlan(*cold, base, nullptr, &base_tally);

  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0, sigma);
  Tally t_cold, t_initial, t_final;
  double max_rel_initial = 0, max_rel_final = 0, sum_rel_initial = 0, sum_rel_final = 0;
  for (int c = 0; c < candidates; ++c) {
    std::vector<DrawLine> lines = base;
    for (DrawLine& l : lines) {
      l.x0 += noise(rng), l.y0 += noise(rng), l.x1 += noise(rng), l.y1 += noise(rng);
    }
    Tally a, b, d;
    if (!only.empty()) {
      if (wanted("cold")) SolvePlan(*cold, lines, nullptr, &a);
      if (wanted("initial")) SolvePlan(*warm_initial, lines, &base_solutions, &b);
      if (wanted("final")) SolvePlan(*warm_final, lines, &base_solutions, &d);
    } else {
      const auto rc = SolvePlan(*cold, lines, nullptr, &a);
      const auto ri = SolvePlan(*warm_initial, lines, &base_solutions, &b);
      const auto rf = SolvePlan(*warm_final, lines, &base_solutions, &d);
      for (std::size_t k = 0; k < rc.size(); ++k) {
        const double ei = std::abs(ri[k].cost - rc[k].cost) / std::max(1e-12, rc[k].cost);
        const double ef = std::abs(rf[k].cost - rc[k].cost) / std::max(1e-12, rc[k].cost);
        max_rel_initial = std::max(max_rel_initial, ei), sum_rel_initial += ei;
        max_rel_final = std::max(max_rel_final, ef), sum_rel_final += ef;
      }
    }
    for (auto [to, from] : {std::pair{&t_cold, &a}, std::pair{&t_initial, &b}, std::pair{&t_final, &d}}) {
      to->ms += from->ms, to->iterations += from->iterations, to->cost += from->cost;
      to->violation = std::max(to->violation, from->violation);
      to->solves += from->solves, to->failures += from->failures;
    }
  }
  auto print = [](const char* name, const Tally& t) {
    std::printf("%-22s %7.3f ms/solve  %6.2f LM iterations/solve  cost %.6g  not converged %d/%d  max violation %.2g\n",
                name, t.ms / t.solves, t.iterations / t.solves, t.cost / t.solves, t.failures, t.solves, t.violation);
  };
  std::printf("%d candidates, every endpoint moved by N(0, %g) m around the star; 10 line solves each\n", candidates,
              sigma);
  if (!only.empty()) {
    if (wanted("cold")) print("cold", t_cold);
    if (wanted("initial")) print("warm, initial penalty", t_initial);
    if (wanted("final")) print("warm, final penalty", t_final);
    return 0;
  }
  print("cold", t_cold);
  print("warm, initial penalty", t_initial);
  print("warm, final penalty", t_final);
  const int n = t_cold.solves;
  std::printf("|warm - cold| / cold trajectory cost per solve: initial penalty mean %.2g max %.2g; final penalty "
              "mean %.2g max %.2g\n",
              sum_rel_initial / n, max_rel_initial, sum_rel_final / n, max_rel_final);
  return 0;
}
