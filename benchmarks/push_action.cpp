// What one push costs (issue 21: one push action, its NLP and its simulation with settling, <= 25 ms
// of CPU on one core here). Evaluates a fixed six-push plan (the push_line transcript's second reply
// at its initial guess) through the real plugins (push environment, aula, mujoco, push_line) `repeats`
// times in this thread, and reports per push: CPU time split into solve and simulate, simulated seconds
// per CPU second, and, side by side in the same run, the same with every body simulated
// (freeze_unreachable: false) and a fixed CPU loop, so the figures can be compared across runs as
// ratios. Instruction counts: run it under callgrind with repeats 1 (see README.md).
//
//   build/benchmarks/mops_bench_push_action [repeats]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mops/config_node.hpp"
#include "mops/plan_evaluation.hpp"
#include "mops/registry.hpp"
#include "thread_cpu.hpp"

using namespace mops;

namespace {

double CpuSeconds() { return bench::ThreadCpuSeconds(); }

// A fixed amount of integer work: 2e8 steps of a xorshift generator.
double FixedLoopSeconds() {
  const double t0 = CpuSeconds();
  unsigned long long x = 88172645463325252ull;
  for (long i = 0; i < 200000000; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
  }
  if (x == 42) std::puts("");
  return CpuSeconds() - t0;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 10;
  const PluginRegistry registry = PluginRegistry::Scan(PluginRegistry::DefaultSearchPath());
  const ConfigNode none = ParseYaml("{}", "defaults");
  const ConfigNode all_bodies = ParseYaml("{freeze_unreachable: false}", "all bodies moving");
  auto env = registry.Create<Environment>("push", &none, OptionsContext{});
  auto aula = registry.Create<TrajectorySolver>("aula", &none, OptionsContext{});
  auto task = registry.Create<Task>("push_line", &none, OptionsContext{});
  const std::vector<Action> plan = {
      {"push_motion", {-0.301872, -0.0469009, -0.285881, 0.190588}}, {"push_motion", {-0.261143, 0.368279, -0.213329, 0.287173}},
      {"push_motion", {-0.0323223, 0.533274, -0.0740743, 0.287246}}, {"push_motion", {0.0318498, 0.0397398, 0.0210755, 0.183134}},
      {"push_motion", {0.0975639, 0.515341, 0.114001, 0.280377}},    {"push_motion", {0.24247, 0.0059433, 0.222077, 0.190758}}};
  const double loop = FixedLoopSeconds();
  std::printf("fixed CPU loop (2e8 xorshift steps): %.3f s\n", loop);
  for (const ConfigNode* sim_options : {&none, &all_bodies}) {
    auto sim = registry.Create<Simulator>("mujoco", sim_options, OptionsContext{});
    EvaluatePlan(PlanPipeline{*env, *aula, *sim, *task}, plan, env->InitialScene(), 1e10);  // models compiled once
    double solve = 0, simulate = 0, simulated = 0, cost = 0;
    int pushes = 0;
    const double t0 = CpuSeconds();
    for (int r = 0; r < repeats; ++r) {
      const PlanEvaluation e = EvaluatePlan(PlanPipeline{*env, *aula, *sim, *task}, plan, env->InitialScene(), 1e10);
      solve += e.solve_s;
      simulate += e.simulate_s;
      simulated += e.trajectory.steps * e.trajectory.dt;
      pushes += static_cast<int>(plan.size());
      cost = e.cost.total;
      if (!e.error.empty()) std::printf("  error: %s\n", e.error.c_str());
    }
    const double cpu = CpuSeconds() - t0;
    std::printf("%-28s per push: %.2f ms CPU (wall: solve %.2f, simulate %.2f ms) = %.4f fixed loops; "
                "%.1f simulated s per CPU s (settling not counted); plan cost %.6g\n",
                sim_options == &none ? "mujoco (defaults)" : "mujoco (all bodies moving)", 1e3 * cpu / pushes,
                1e3 * solve / pushes, 1e3 * simulate / pushes, cpu / pushes / loop, simulated / cpu, cost);
  }
  return 0;
}
