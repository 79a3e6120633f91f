// Drawing a plan: one trajectory problem for the whole plan (a travel and a stroke phase per line)
// against one problem per line, each starting where the previous one ended (issue 6 asks which is
// better). The plan is the recorded star program's initial guess: 10 lines.
//
//   build/benchmarks/mops_bench_draw_plan [repeats] [key=value ...]   (aula options, e.g. condense_linear_costs=false)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mops/draw/skill.hpp"
#include "mops/benchmark_problems.hpp"
#include "mops/config_node.hpp"
#include "mops/registry.hpp"
#include "mops/trajectory_solver.hpp"

using namespace mops;
using namespace mops::draw;

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  std::string yaml = "{";
  for (int i = 2; i < argc; ++i) {
    const std::string kv = argv[i];
    const auto eq = kv.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "expected key=value, got '%s'\n", argv[i]);
      return 2;
    }
    yaml += (i > 2 ? ", " : "") + kv.substr(0, eq) + ": " + kv.substr(eq + 1);
  }
  const ConfigNode solver_options = ParseYaml(yaml + "}", "command line");
  const PluginRegistry registry = PluginRegistry::Scan(PluginRegistry::DefaultSearchPath());
  PluginPtr<TrajectorySolver> aula = registry.Create<TrajectorySolver>("aula", &solver_options, OptionsContext{});
  const auto robot = LoadPanda();
  const Board board;
  const std::vector<DrawLine> lines = StarOutline(0.32, 0.24, 0.2, 0.1);
  for (int steps : {8, 12, 16}) {
    DrawSkillOptions options;
    options.travel_steps = options.stroke_steps = steps;
    double whole_ms = 0, chained_ms = 0;
    std::string whole_status, chained_status = "converged";
    for (int r = 0; r < repeats; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      const SolveResult whole = aula->Solve(CompileDrawPlan(lines, robot, PandaBase(), PandaHome(), board, options));
      whole_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      whole_status = std::string(ToString(whole.status));
      t0 = std::chrono::steady_clock::now();
      Eigen::VectorXd q = PandaHome();
      for (const DrawLine& l : lines) {
        const SolveResult one = aula->Solve(CompileDrawPlan({l}, robot, PandaBase(), q, board, options));
        if (one.status != SolveStatus::kConverged) chained_status = std::string(ToString(one.status));
        q = Eigen::Map<const Eigen::VectorXd>(one.trajectory.row(one.trajectory.steps - 1), q.size());
      }
      chained_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    std::printf("steps per phase %2d: one problem (T = %3d) %8.1f ms (%s) | 10 chained problems (T = %2d) %8.1f ms (%s)\n",
                steps, 20 * steps, whole_ms / repeats, whole_status.c_str(), 2 * steps, chained_ms / repeats,
                chained_status.c_str());
  }
  return 0;
}
