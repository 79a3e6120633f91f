// The paper's loop (design §2): prompt -> program -> optimiser over its parameters (each evaluation:
// plan, compile, solve, simulate, cost) -> feedback -> next attempt, for the methods mops (CMA-ES or
// any optimiser over gen_initial_guess), proc3s (sampling over gen_domain) and cap (the program's
// plan as written).
#pragma once

#include "mops/experiment.hpp"
#include "mops/registry.hpp"
#include "mops/run_record.hpp"
#include "mops/runner.hpp"

namespace mops {

/// Runs method mops, proc3s or cap and leaves transcript.jsonl, evaluations.csv and result.json in
/// the run directory. LLM failures, program errors and infeasible candidates are recorded and fed
/// back, never thrown; the best attempt (not the last) is the result.
RunOutcome RunMetaLoop(const Experiment& experiment, const PluginRegistry& registry, RunRecord& record);

}  // namespace mops
