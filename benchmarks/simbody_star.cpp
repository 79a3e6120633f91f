// What a star costs on the simbody simulator (issue 16: simulated time per wall second for one star
// plan): the fixed star plan (StarOutline(0.32, 0.24, 0.2, 0.1), ten lines) through the draw
// environment, aula and the task `star`, simulated by `kinematic` and by `simbody` at the servo
// frequencies given, side by side in this thread: CPU per plan split into solve and simulate,
// simulated seconds per CPU second of simulation, the star's cost, the peak pen force and the
// largest tracking error.
//
//   build/benchmarks/mops_bench_simbody_star [servo_frequency ...]   (default: 10 30)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mops/config_node.hpp"
#include "mops/draw/skill.hpp"
#include "mops/plan_evaluation.hpp"
#include "mops/registry.hpp"
#include "thread_cpu.hpp"

using namespace mops;

namespace {

double CpuSeconds() { return bench::ThreadCpuSeconds(); }

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> frequencies;
  for (int i = 1; i < argc; ++i) frequencies.push_back(argv[i]);
  if (frequencies.empty()) frequencies = {"10", "30"};
  const PluginRegistry registry = PluginRegistry::Scan(PluginRegistry::DefaultSearchPath());
  auto make_env = registry.Create<Environment>("draw", nullptr, OptionsContext{});
  auto aula = registry.Create<TrajectorySolver>("aula", nullptr, OptionsContext{});
  auto star = registry.Create<Task>("star", nullptr, OptionsContext{});
  std::vector<Action> plan;
  for (const draw::DrawLine& l : draw::StarOutline(0.32, 0.24, 0.2, 0.1)) plan.push_back(Action{"draw_line", {l.x0, l.y0, l.x1, l.y1}});
  auto run = [&](const std::string& label, const Simulator& sim) {
    const double t0 = CpuSeconds();
    const PlanEvaluation e = EvaluatePlan(PlanPipeline{*make_env, *aula, sim, *star}, plan, make_env->InitialScene(), 1e10);
    const double cpu = CpuSeconds() - t0;
    double peak = 0;
    for (const ContactInterval& c : e.rollout.contacts) {
      for (double f : c.normal_force) peak = std::max(peak, f);
    }
    const double simulated = e.trajectory.steps * e.trajectory.dt;
    std::printf("%-22s CPU %6.3f s per plan (solve %.3f, simulate %.3f s); %.3g simulated s per CPU s of simulation; "
                "cost %.4g; peak pen force %.3g N; tracking error %.3g rad%s%s\n",
                label.c_str(), cpu, e.solve_s, e.simulate_s, simulated / std::max(1e-9, e.simulate_s), e.cost.total,
                peak, e.rollout.max_tracking_error, e.error.empty() ? "" : "; ", e.error.c_str());
  };
  run("kinematic", *registry.Create<Simulator>("kinematic", nullptr, OptionsContext{}));
  for (const std::string& f : frequencies) {
    const ConfigNode options = ParseYaml("{servo_frequency: " + f + "}", "command line");
    run("simbody " + f + " Hz", *registry.Create<Simulator>("simbody", &options, OptionsContext{}));
  }
  return 0;
}
