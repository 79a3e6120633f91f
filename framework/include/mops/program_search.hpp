// The building blocks of the LLM methods (MOPS, PRoC3S, Code-as-Policies, and new ones): the attempt
// loop — prompt, program, parameters, optimisation or a single evaluation, feedback, next attempt —
// and the feedback builder. A method plugin picks the settings and calls RunProgramSearch.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mops/evaluation.hpp"
#include "mops/method.hpp"
#include "mops/options.hpp"
#include "mops/program.hpp"
#include "mops/prompt.hpp"

namespace mops {

class Environment;

/// Where an attempt's parameters come from.
enum class ParameterSource {
  kInitialGuess,  ///< MOPS: gen_initial_guess's dict, passed positionally, tuned by the optimiser
  kDomain,        ///< PRoC3S: gen_domain's box, passed by keyword, sampled by the optimiser
  kNone,          ///< CaP: gen_plan(state) as written, evaluated once
};

struct ProgramSearchSettings {
  std::string prompt_style;   ///< the environment's role_<style>.txt, examples_<style>.yaml, …
  ParameterSource parameters = ParameterSource::kInitialGuess;
  int attempts = 3;           ///< LLM replies at most (1 + feedback rounds)
  bool feedback = true;       ///< false: every attempt starts from the first prompt (independent samples)
  std::int64_t budget = 1000; ///< evaluations per attempt (kNone: 1)
  std::optional<double> target;  ///< success threshold (null: the task's)
  bool stop_at_target = true;    ///< false: every optimisation spends its whole budget
};

/// The options of the methods that search over programs with an optimiser (mops, proc3s, and
/// methods built like them).
struct ProgramSearchOptions {
  std::int64_t budget = 1000;
  int max_feedbacks = 2;
  std::optional<double> target;
  bool stop_at_target = true;
  static void Declare(OptionsDeclaration<ProgramSearchOptions>& d);
  /// The settings for prompts of `style` with parameters from `source`.
  ProgramSearchSettings Settings(std::string style, ParameterSource source) const;
};

/// The Needs() of a method that runs RunProgramSearch (kNone: no optimiser).
std::vector<PluginKind> ProgramSearchNeeds(ParameterSource source);

/// A method that is RunProgramSearch with ProgramSearchOptions, prompts of one style and
/// parameters from one source (mops and proc3s are this with their style and source).
class ProgramSearchMethod : public Method {
 public:
  ProgramSearchMethod(const ProgramSearchOptions& options, std::string style, ParameterSource source);
  std::vector<PluginKind> Needs() const override;

 protected:
  void DoRun(MethodContext& context, MethodResult* result) override;

 private:
  ProgramSearchOptions options_;
  std::string style_;
  ParameterSource source_;
};

/// What one attempt left.
/// One candidate of the validation stage: its index, its screening cost and its validated cost.
struct ValidationRecord {
  std::int64_t index = 0;
  double screened = 0, validated = 0;
};

/// Spearman's rank correlation of the candidates' screened and validated costs (ties get their
/// average rank): how well the screen ranks what the validation sees. NaN when either has no spread
/// (fewer than two candidates, or all equal).
double ScreenRankCorrelation(const std::vector<ValidationRecord>& records);

struct AttemptSummary {
  int number = 0;
  std::string status = "not_run";  ///< ok, llm_error, no_code, program_error, stopped
  std::string error;
  std::int64_t evaluations = 0;
  std::int64_t failures = 0;
  std::int64_t program_failures = 0;  ///< evaluations whose plan the program could not give
  std::vector<double> costs;         ///< per evaluation, in order
  std::map<std::string, int> failure_kinds;  ///< message (first 120 characters) -> count
  std::vector<std::string> stop_reasons;
  double best_cost = INFINITY;
  std::string best_params = "null";  ///< JSON, in the program's structure
  Evaluation best;                   ///< the best evaluation, as it was (never recomputed)
  bool has_best = false;             ///< an evaluation whose program ran (its plan may not have compiled)
  double wall_s = 0, program_s = 0, solve_s = 0, simulate_s = 0, cost_s = 0;
  std::vector<ValidationRecord> validations;  ///< the validation stage's candidates, in order
  double screened_best_cost = NAN;            ///< with validation: the best's screening cost
  double validate_s = 0;                      ///< wall time of the validation stage
  /// With a fallback: the screened evaluations before it (-1: the screen decided to the end) and
  /// the evaluations in the validation simulator after it.
  std::int64_t fallback_at = -1, fallback_evaluations = 0;
  double screen_correlation = NAN;  ///< the rank correlation last used to decide the fallback
  std::string program;   ///< the code extracted from the reply ("" when it had none)
  std::string feedback;  ///< the message sent to the LLM after this attempt ("" when none)
  std::string picture;   ///< the picture of its best outcome in the run directory ("" when none)
};

/// The feedback message's facts about an attempt that missed its target: its best parameters,
/// cost and terms, the failures seen, the state after the best plan and its picture (`picture`
/// is where the environment's rendering is written; empty: none).
FeedbackInfo BuildFeedback(const AttemptSummary& attempt, double target, const Environment& environment,
                           const std::filesystem::path& picture);

/// Runs the attempt loop of `settings` with the experiment's llm, environment, solver, simulator,
/// task and (unless kNone) optimizer, and leaves transcript.jsonl, evaluations.csv, the pictures
/// and result.json in the run directory. LLM failures, program errors and infeasible candidates
/// are recorded and fed back, never thrown; the best attempt (not the last) is the result. A run
/// whose LLM never answered ends "failed".
MethodResult RunProgramSearch(MethodContext& context, const ProgramSearchSettings& settings);

}  // namespace mops
