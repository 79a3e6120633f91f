// Cost of one gen_plan call of the recorded star program (it runs once per optimiser evaluation):
// the round trip host -> sandboxed worker -> host, with the plan parsed into Actions.
//
//   build/benchmarks/mops_bench_program_call [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mops/program.hpp"

namespace {

std::unique_ptr<mops::Program> LoadStar(std::vector<double>* x0) {
  const std::filesystem::path file = std::filesystem::path(MOPS_SHARED_DIR) / "reference/llm-outputs/Star.txt";
  std::ifstream in(file);
  if (!in) return nullptr;
  std::ostringstream text;
  text << in.rdbuf();
  mops::ProgramSpec spec;
  spec.code = mops::ExtractCode(text.str()).value_or("");
  spec.state.class_name = "DrawState";
  spec.skills = {"draw_line"};
  auto loaded = mops::Program::Load(spec);
  if (loaded.error) return nullptr;
  const mops::ProgramParameters p = loaded.program->InitialGuess();
  if (p.error) return nullptr;
  *x0 = p.x0;
  return std::move(loaded.program);
}

void BM_StarGenPlan(benchmark::State& state) {
  std::vector<double> x0;
  auto program = LoadStar(&x0);
  if (!program) {
    state.SkipWithError("Star.txt not found under ../shared/reference/llm-outputs (or it failed to load)");
    return;
  }
  std::size_t actions = 0;
  for (auto _ : state) {
    x0[3] += 1e-9;  // a new point every call, as inside the optimiser
    const mops::PlanResult plan = program->Plan(x0, mops::ParamPassing::kPositional);
    if (plan.error) {
      state.SkipWithError(plan.error.message.c_str());
      return;
    }
    actions += plan.actions.size();
  }
  state.counters["actions_per_call"] = static_cast<double>(actions) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StarGenPlan)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_ProgramLoad(benchmark::State& state) {
  std::vector<double> x0;
  for (auto _ : state) benchmark::DoNotOptimize(LoadStar(&x0));
}
BENCHMARK(BM_ProgramLoad)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace

BENCHMARK_MAIN();
