// What a star costs on the simbody simulator (issue 16: simulated time per wall second for one star
// plan): the fixed star plan (StarOutline(0.32, 0.24, 0.2, 0.1), ten lines) through the draw
// environment, aula and the task `star`, simulated by `kinematic` and by `simbody` at the servo
// frequencies given, side by side in this thread: CPU per plan split into solve and simulate,
// simulated seconds per CPU second of simulation, the star's cost, the peak pen force and the
// largest tracking error.
//
//   build/benchmarks/mops_bench_simbody_star [[servo:]servo_frequency ...]   (default: 10 30)
//
// servo: the simbody option (computed_torque, the default, or impedance), e.g. `impedance:10 10`.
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
    // solve_s and simulate_s are wall clock (a busy machine inflates them); the ratio uses this
    // thread's CPU time for the whole plan (the solve and the scoring are ~0.015 s of it).
    std::printf("%-34s CPU %6.3f s per plan (wall: solve %.3f, simulate %.3f s); %.3g simulated s per CPU s; "
                "cost %.4g; peak pen force %.3g N; tracking error %.3g rad%s%s\n",
                label.c_str(), cpu, e.solve_s, e.simulate_s, simulated / std::max(1e-9, cpu), e.cost.total,
                peak, e.rollout.max_tracking_error, e.error.empty() ? "" : "; ", e.error.c_str());
  };
  run("kinematic", *registry.Create<Simulator>("kinematic", nullptr, OptionsContext{}));
  for (const std::string& arg : frequencies) {
    const std::size_t colon = arg.find(':');
    const std::string servo = colon == std::string::npos ? "computed_torque" : arg.substr(0, colon);
    const std::string f = colon == std::string::npos ? arg : arg.substr(colon + 1);
    const ConfigNode options = ParseYaml("{servo: " + servo + ", servo_frequency: " + f + "}", "command line");
    run("simbody " + servo + " " + f + " Hz", *registry.Create<Simulator>("simbody", &options, OptionsContext{}));
  }
  return 0;
}
