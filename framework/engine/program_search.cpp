#include "mops/program_search.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <set>

#include "mops/environment.hpp"
#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/llm_backend.hpp"
#include "mops/log.hpp"
#include "mops/optimizer.hpp"
#include "mops/plan_evaluation.hpp"
#include "mops/run_record.hpp"
#include "mops/transcript.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A candidate of the validation stage: its screening cost, index, parameters and solutions.
struct ValidationCandidate {
  double value;
  std::int64_t index;
  std::vector<double> x;
  std::shared_ptr<const SegmentSolutions> solutions;
};

// An evaluated candidate whose segment solutions later candidates may start from.
struct WarmAnchor {
  std::vector<double> x;
  std::shared_ptr<const SegmentSolutions> solutions;
};

// The anchors' solutions by the distance of their candidate to `x` (squared Euclidean, ties by
// order): deterministic, so the warm starts do not depend on threads or timing.
std::vector<const SegmentSolutions*> NearestFirst(const std::vector<WarmAnchor>& anchors, const std::vector<double>& x) {
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    if (anchors[i].x.size() != x.size()) continue;
    double d = 0;
    for (std::size_t j = 0; j < x.size(); ++j) d += (x[j] - anchors[i].x[j]) * (x[j] - anchors[i].x[j]);
    order.emplace_back(d, i);
  }
  std::sort(order.begin(), order.end());
  std::vector<const SegmentSolutions*> nearest;
  for (const auto& [d, i] : order) nearest.push_back(anchors[i].solutions.get());
  return nearest;
}

}  // namespace

double ScreenRankCorrelation(const std::vector<ValidationRecord>& records) {
  auto ranks = [&](double ValidationRecord::*field) {
    std::vector<std::size_t> order(records.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t p, std::size_t q) { return records[p].*field < records[q].*field; });
    std::vector<double> r(records.size());
    for (std::size_t i = 0; i < order.size();) {
      std::size_t j = i;
      while (j + 1 < order.size() && records[order[j + 1]].*field == records[order[i]].*field) ++j;
      for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * static_cast<double>(i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> a = ranks(&ValidationRecord::screened), b = ranks(&ValidationRecord::validated);
  const double n = static_cast<double>(records.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double cov = 0, va = 0, vb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    cov += (a[i] - ma) * (b[i] - mb);
    va += (a[i] - ma) * (a[i] - ma);
    vb += (b[i] - mb) * (b[i] - mb);
  }
  return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : NAN;
}

void ProgramSearchOptions::Declare(OptionsDeclaration<ProgramSearchOptions>& d) {
  d.Add("budget", &ProgramSearchOptions::budget, "Evaluations per optimisation (per attempt).").InRange(1, 1e12);
  d.Add("max_feedbacks", &ProgramSearchOptions::max_feedbacks,
        "LLM attempts after the first (the paper: 2, i.e. 3 prompts).")
      .InRange(0, 100);
  d.Add("target", &ProgramSearchOptions::target, "Success threshold (null: the task's own target).");
  d.Add("stop_at_target", &ProgramSearchOptions::stop_at_target,
        "Stop an optimisation once it reaches the target; false spends the whole budget (optimiser ablations). "
        "With a validation stage the target must be met by a validated cost: once the screened best reaches it, "
        "the top candidates are validated after every batch until one meets it. The feedback loop stops at "
        "success either way.");
}

ProgramSearchSettings ProgramSearchOptions::Settings(std::string style, ParameterSource source) const {
  ProgramSearchSettings s;
  s.prompt_style = std::move(style);
  s.parameters = source;
  s.attempts = max_feedbacks + 1;
  s.budget = budget;
  s.target = target;
  s.stop_at_target = stop_at_target;
  return s;
}

std::vector<PluginKind> ProgramSearchNeeds(ParameterSource source) {
  std::vector<PluginKind> kinds = {PluginKind::kLlm, PluginKind::kSolver, PluginKind::kSimulator,
                                   PluginKind::kEnvironment, PluginKind::kTask};
  if (source != ParameterSource::kNone) kinds.push_back(PluginKind::kOptimizer);
  return kinds;
}

ProgramSearchMethod::ProgramSearchMethod(const ProgramSearchOptions& options, std::string style, ParameterSource source)
    : options_(options), style_(std::move(style)), source_(source) {}

std::vector<PluginKind> ProgramSearchMethod::Needs() const { return ProgramSearchNeeds(source_); }

void ProgramSearchMethod::DoRun(MethodContext& context, MethodResult* result) {
  *result = RunProgramSearch(context, options_.Settings(style_, source_));
}

FeedbackInfo BuildFeedback(const AttemptSummary& attempt, double target, const Environment& environment,
                           const fs::path& picture) {
  FeedbackInfo info;
  info.attempt = attempt.number;
  info.best_params = attempt.best_params;
  info.cost = attempt.best_cost;
  info.target = target;
  if (attempt.has_best) {
    for (const auto& [name, value] : attempt.best.terms) {
      info.cost_terms += (info.cost_terms.empty() ? "" : ", ") + name + " " + ShortNumberText(value);
    }
    if (!attempt.best.note.empty()) info.cost_terms += (info.cost_terms.empty() ? "" : "; ") + attempt.best.note;
    if (!attempt.best.error.empty()) info.errors = attempt.best.error;
  }
  for (const auto& [kind, count] : attempt.failure_kinds) {
    info.errors += (info.errors.empty() ? "" : "; ") + std::to_string(count) + " evaluations: " + kind;
  }
  const Scene& initial = environment.InitialScene();
  info.final_state = environment.StateText(attempt.has_best && attempt.best.final_scene ? *attempt.best.final_scene : initial);
  if (!picture.empty() && attempt.has_best && attempt.best.outcome &&
      environment.Render(initial, *attempt.best.outcome, picture)) {
    info.images.push_back(ImageContent{"image/png", Base64(ReadFile(picture))});
  }
  return info;
}

MethodResult RunProgramSearch(MethodContext& context, const ProgramSearchSettings& settings) {
  const Experiment& experiment = context.experiment;
  const RunSettings& run = experiment.settings.run;
  RunRecord& record = context.record;
  const bool optimise = settings.parameters != ParameterSource::kNone;
  auto llm = context.Create<LlmBackend>();
  auto environment = context.Create<Environment>();
  auto solver = context.Create<TrajectorySolver>();
  auto simulator = context.Create<Simulator>();
  auto task = context.Create<Task>();
  PluginPtr<Optimizer> optimizer;
  if (optimise) optimizer = context.Create<Optimizer>();
  PlanPipeline pipeline{*environment, *solver, *simulator, *task, run.solve_time_s,
                        run.simulate_time_s ? *run.simulate_time_s : INFINITY};
  if (!run.warm_start) pipeline.max_kept_solution_values = 0;
  // The validation stage's pipeline: the same plugins with the validation simulator. A validation
  // starts its solves from the screened candidate's own solutions (cold when run.warm_start is off).
  PluginPtr<Simulator> validator;
  if (experiment.validation_simulator) validator = context.registry.Create<Simulator>(*experiment.validation_simulator);
  const PlanPipeline validation_pipeline{*environment,          *solver,           validator ? *validator : *simulator,
                                         *task,                 pipeline.solve_time_s, pipeline.simulate_time_s,
                                         pipeline.max_kept_solution_values};

  const Scene& scene = environment->InitialScene();
  const PromptTemplates prompts = PromptTemplates::Load(environment->PromptDirectory());
  const Conversation first_prompt =
      prompts.Initial(settings.prompt_style, environment->StateText(scene), task->Goal());
  Conversation conversation = first_prompt;
  TranscriptWriter transcript(record.directory() / "transcript.jsonl");
  const double target = settings.target ? *settings.target : task->SuccessTarget();
  ParallelEvaluator& evaluator = context.evaluator;
  const Rng& root = context.rng;
  const ParamPassing passing = settings.parameters == ParameterSource::kInitialGuess ? ParamPassing::kPositional
                               : settings.parameters == ParameterSource::kDomain     ? ParamPassing::kKeyword
                                                                                     : ParamPassing::kNone;
  const StopCondition& stop = context.stop;

  ProgressLine progress;
  std::vector<AttemptSummary> attempts;
  std::int64_t total_evaluations = 0;
  int best_attempt = -1;
  int answered = 0;
  const auto start = Clock::now();

  for (int a = 1; a <= settings.attempts; ++a) {
    AttemptSummary attempt;
    attempt.number = a;
    const auto attempt_start = Clock::now();
    if (stop.StopRequested()) {
      LogWarning("attempt " + std::to_string(a) + " not started: the run was stopped");
      break;
    }
    const LlmReply reply = llm->Complete(conversation, stop);
    transcript.Append(conversation, reply, experiment.Plugin(PluginKind::kLlm)->name);
    if (!reply) {
      attempt.status = "llm_error";
      attempt.error = std::string(ToString(reply.status)) + ": " + reply.error;
      LogError("attempt " + std::to_string(a) + ": the LLM did not answer: " + attempt.error);
      attempts.push_back(attempt);
      break;
    }
    ++answered;
    conversation.push_back({"assistant", reply.text, {}});
    auto fail = [&](const std::string& status, const std::string& error) {
      attempt.status = status;
      attempt.error = error;
      LogWarning("attempt " + std::to_string(a) + ": " + error);
      if (!settings.feedback) {
        conversation = first_prompt;
      } else if (a < settings.attempts) {
        conversation.push_back(prompts.ErrorFeedback(a, error));
        attempt.feedback = conversation.back().content;
      }
      attempts.push_back(attempt);
    };
    const std::optional<std::string> code = ExtractCode(reply.text);
    if (!code) {
      fail("no_code", "the reply has no ```python block; reply with the complete program in one");
      continue;
    }
    attempt.program = *code;
    ProgramSpec spec;
    spec.code = *code;
    spec.state = environment->ProgramStateOf(scene);
    spec.skills = environment->SkillNames();
    spec.limits.cpu_seconds = run.program_cpu_s;
    spec.limits.memory_mb = run.program_memory_mb;
    spec.limits.output_bytes = run.program_output_bytes;
    spec.limits.max_parameters = run.program_max_parameters;
    spec.limits.max_actions = run.program_max_actions;
    spec.limits.max_reply_bytes = run.program_max_reply_bytes;
    spec.max_workers = evaluator.workers();
    Program::LoadResult loaded = Program::Load(spec);
    if (loaded.error) {
      fail("program_error", loaded.error.message);
      continue;
    }
    Program& program = *loaded.program;
    ProgramParameters params;
    if (settings.parameters == ParameterSource::kInitialGuess) params = program.InitialGuess(stop);
    if (settings.parameters == ParameterSource::kDomain) params = program.Domain(stop);
    if (params.error) {
      fail("program_error", params.error.message);
      continue;
    }

    // Warm starts: the previous batch's solved evaluations and the best one so far (a hill
    // climber's next candidate is near its best, not near its last rejected one). Only `keep`
    // (between batches) changes them, so every candidate of a batch sees the same ones, whatever
    // the number of workers.
    std::vector<WarmAnchor> anchors;
    WarmAnchor best_anchor;
    double best_anchor_value = INFINITY;

    // One evaluation: plan -> compile -> solve and simulate per segment -> outcome -> cost.
    auto evaluate_in = [&](const PlanPipeline& through, const std::vector<double>& x,
                           const std::vector<const SegmentSolutions*>& warm) {
      const auto t0 = Clock::now();
      const PlanResult plan = program.Plan(x, passing, stop);
      const double program_s = Since(t0);
      Evaluation e;
      if (plan.error) {
        e.ok = false;
        e.program_failed = true;
        e.error = std::string(ToString(plan.error.kind)) + ": " + plan.error.message;
      } else {
        e = ToEvaluation(EvaluatePlan(through, plan.actions, scene, run.penalty, stop, warm));
      }
      e.program_s = program_s;
      return e;
    };
    const EvaluationFunction evaluate = [&](const std::vector<double>& x, std::int64_t) {
      return evaluate_in(pipeline, x, NearestFirst(anchors, x));
    };
    // The validation stage: the K best distinct candidates so far (by the screening cost, ties by
    // index), each re-evaluated once in the validation simulator.
    std::vector<ValidationCandidate> top;
    std::set<std::int64_t> validated;
    std::vector<Evaluation> validated_evaluations;
    std::int64_t batches = 0;
    auto rank = [&](const std::vector<Evaluation>& batch) {
      for (const Evaluation& r : batch) {
        if (!r.ok) continue;
        if (std::any_of(top.begin(), top.end(), [&r](const ValidationCandidate& c) { return c.x == r.x; })) continue;
        top.push_back({r.value, r.index, r.x, r.solutions});
      }
      std::sort(top.begin(), top.end(), [](const ValidationCandidate& p, const ValidationCandidate& q) {
        return p.value != q.value ? p.value < q.value : p.index < q.index;
      });
      if (top.size() > static_cast<std::size_t>(run.validate.top_k)) top.resize(static_cast<std::size_t>(run.validate.top_k));
    };
    auto validate = [&]() {
      const auto t0 = Clock::now();
      std::vector<ValidationCandidate> pending;
      for (const ValidationCandidate& c : top) {
        if (validated.insert(c.index).second) pending.push_back(c);
      }
      if (pending.empty()) return;
      std::vector<std::vector<double>> xs;
      for (const ValidationCandidate& c : pending) xs.push_back(c.x);
      const EvaluationFunction again = [&](const std::vector<double>& x, std::int64_t i) {
        const ValidationCandidate& c = pending[static_cast<std::size_t>(i)];
        std::vector<const SegmentSolutions*> warm;
        if (c.solutions) warm.push_back(c.solutions.get());
        return evaluate_in(validation_pipeline, x, warm);
      };
      std::vector<Evaluation> records = evaluator.Evaluate(xs, 0, again, run.penalty);
      for (std::size_t i = 0; i < records.size(); ++i) {
        records[i].index = pending[i].index;
        attempt.validations.push_back({pending[i].index, pending[i].value, records[i].value});
      }
      record.AppendEvaluations(a, records, "validate");
      validated_evaluations.insert(validated_evaluations.end(), std::make_move_iterator(records.begin()),
                                   std::make_move_iterator(records.end()));
      attempt.validate_s += Since(t0);
    };
    // `stage` "screen": the optimiser's evaluations in the screening simulator; "fallback": its
    // evaluations in the validation simulator after the screen was refuted (not ranked again).
    auto keep = [&](const std::vector<Evaluation>& batch, std::string_view stage = "screen") {
      if (validator && stage == "screen") rank(batch);
      if (run.warm_start) {
        anchors.clear();
        bool best_in_batch = false;
        for (const Evaluation& r : batch) {
          if (!r.solutions || r.solutions->empty()) continue;
          anchors.push_back({r.x, r.solutions});
          if (r.value < best_anchor_value) {
            best_anchor_value = r.value;
            best_anchor = anchors.back();
            best_in_batch = true;
          }
        }
        if (best_anchor.solutions && !best_in_batch) anchors.push_back(best_anchor);
      }
      record.AppendEvaluations(a, batch, stage);
      for (const Evaluation& r : batch) {
        attempt.costs.push_back(r.value);
        attempt.program_s += r.program_s;
        attempt.solve_s += r.solve_s;
        attempt.simulate_s += r.simulate_s;
        attempt.cost_s += r.cost_s;
        if (r.program_failed) ++attempt.program_failures;
        if (!r.ok || !r.error.empty()) {
          ++attempt.failures;
          ++attempt.failure_kinds[r.error.substr(0, 120)];
        }
      }
    };

    Evaluation best;
    bool evaluated = false;
    if (!optimise) {
      const std::vector<Evaluation> batch = evaluator.Evaluate({std::vector<double>{}}, 0, evaluate, run.penalty);
      keep(batch);
      attempt.evaluations = 1;
      best = batch[0];
      evaluated = true;
    } else {
      OptimizerProblem problem;
      problem.x0 = params.x0;
      problem.lower = params.lower;
      problem.upper = params.upper;
      problem.budget = settings.budget;
      // Validated, the verdict is the validation's: the screen's target alone does not stop it.
      if (settings.stop_at_target && !validator) problem.target = target;
      bool validated_target = false;
      int unmet = 0;  // validation rounds after which no validated candidate met the target
      bool fall_back = false;
      const BatchStop until = [&]() -> std::optional<StopReason> {
        if (validated_target) {
          return StopReason{"validated_target", "a validated candidate met the target " + ShortNumberText(target)};
        }
        if (fall_back) {
          return StopReason{"screen_refuted", std::to_string(unmet) +
                                                  " validation rounds met no target and the screen misranks the "
                                                  "validated candidates"};
        }
        return std::nullopt;
      };
      // One validation round after a batch (the periodic one, or the screen's best at the target):
      // from the `fallback_after`-th that leaves the target unmet, the fallback is decided by how the
      // screen ranks the validated candidates.
      auto validate_round = [&]() {
        const std::size_t before = attempt.validations.size();
        validate();
        if (attempt.validations.size() == before) return;
        for (const ValidationRecord& v : attempt.validations) validated_target |= v.validated <= target;
        if (validated_target) return;
        ++unmet;
        if (run.validate.fallback_after == 0 || unmet < run.validate.fallback_after) return;
        const double rho = ScreenRankCorrelation(attempt.validations);
        fall_back = !(rho >= run.validate.fallback_correlation);
        if (fall_back || unmet == run.validate.fallback_after) {  // the decision's first verdict, and a change
          LogInfo("attempt " + std::to_string(a) + ": validation round " + std::to_string(unmet) +
                  " met no target; rank correlation of the validated candidates " + ShortNumberText(rho) +
                  (fall_back ? ": falling back to the validation simulator" : ": the screen goes on"));
        }
        attempt.screen_correlation = rho;
      };
      const MinimizeResult r =
          Minimize(*optimizer, problem, root.Derive(static_cast<std::uint64_t>(a)), evaluate, evaluator, run.penalty,
                   [&](const std::vector<Evaluation>& batch, const Optimizer& o) {
                     keep(batch);
                     if (validator && run.validate.every > 0 && ++batches % run.validate.every == 0) validate_round();
                     // Only the top candidates not validated yet.
                     if (validator && settings.stop_at_target && o.best().value <= target) validate_round();
                     progress.Update("attempt " + std::to_string(a) + ": " + std::to_string(o.evaluations()) + "/" +
                                     std::to_string(problem.budget) + " evaluations, best " +
                                     ShortNumberText(o.best().value));
                   },
                   stop, until);
      progress.Finish();
      attempt.evaluations = r.evaluations;
      for (const StopReason& sr : r.stop_reasons) attempt.stop_reasons.push_back(sr.name);
      best = r.best_evaluation;
      evaluated = r.has_best;
      const bool refuted_screen = std::any_of(r.stop_reasons.begin(), r.stop_reasons.end(),
                                              [](const StopReason& sr) { return sr.name == "screen_refuted"; });
      if (refuted_screen && r.evaluations < problem.budget) {
        // The fallback: the screen's verdict was refuted, so the rest of the budget is spent where the
        // verdict is made. A fresh optimiser starts at the best validated candidate; its evaluations
        // keep their global numbers after the screen's and start from the screen's solutions.
        const ValidationRecord* start_at = nullptr;
        for (const ValidationRecord& v : attempt.validations) {
          if (start_at == nullptr || v.validated < start_at->validated) start_at = &v;
        }
        for (const Evaluation& v : validated_evaluations) {
          if (start_at != nullptr && v.index == start_at->index) problem.x0 = v.x;
        }
        LogInfo("attempt " + std::to_string(a) + ": the screen is no guide (" + std::to_string(unmet) +
                " validation rounds); the remaining " + std::to_string(problem.budget - r.evaluations) +
                " evaluations are spent in the validation simulator, from the best validated candidate (" +
                ShortNumberText(start_at != nullptr ? start_at->validated : NAN) + ")");
        attempt.fallback_at = r.evaluations;
        const std::int64_t offset = r.evaluations;
        problem.budget -= r.evaluations;
        problem.target = settings.stop_at_target ? std::optional<double>(target) : std::nullopt;
        PluginPtr<Optimizer> second = context.Create<Optimizer>();
        const EvaluationFunction evaluate_validated = [&](const std::vector<double>& x, std::int64_t) {
          return evaluate_in(validation_pipeline, x, NearestFirst(anchors, x));
        };
        const MinimizeResult f = Minimize(
            *second, problem, root.Derive(static_cast<std::uint64_t>(a)).Derive("fallback"), evaluate_validated,
            evaluator, run.penalty,
            [&](const std::vector<Evaluation>& batch, const Optimizer& o) {
              std::vector<Evaluation> numbered = batch;
              for (Evaluation& e : numbered) e.index += offset;
              keep(numbered, "fallback");
              progress.Update("attempt " + std::to_string(a) + ", in the validation simulator: " +
                              std::to_string(o.evaluations()) + "/" + std::to_string(problem.budget) +
                              " evaluations, best " + ShortNumberText(o.best().value));
            },
            stop);
        progress.Finish();
        attempt.fallback_evaluations = f.evaluations;
        attempt.evaluations += f.evaluations;
        for (const StopReason& sr : f.stop_reasons) attempt.stop_reasons.push_back(sr.name);
        if (f.has_best) {
          Evaluation found = f.best_evaluation;
          found.index += offset;
          validated_evaluations.push_back(std::move(found));
        }
      }
    }
    if (validator && evaluated) {
      // The validated verdict replaces the screened one: the best validated candidate is the
      // attempt's best (its cost, outcome and picture). After a fallback the screen's ranking is stale.
      if (attempt.fallback_at < 0) validate();
      const Evaluation* chosen = nullptr;
      for (const Evaluation& v : validated_evaluations) {
        if (chosen == nullptr || v.value < chosen->value) chosen = &v;
      }
      if (chosen != nullptr) {
        for (const ValidationRecord& v : attempt.validations) {
          if (v.index == chosen->index) attempt.screened_best_cost = v.screened;
        }
        best = *chosen;
      }
    }
    total_evaluations += attempt.evaluations;
    attempt.wall_s = Since(attempt_start);
    attempt.status = "ok";
    attempt.best_cost = evaluated ? best.value : INFINITY;
    attempt.best_params = optimise && evaluated ? program.ParamsToJson(best.x) : std::string("null");
    attempt.has_best = evaluated && best.ok;
    attempt.best = std::move(best);
    if (optimise && !attempt.costs.empty() &&
        !PlotCosts(record.directory() / ("cost_attempt_" + std::to_string(a) + ".png"),
                   "cost over evaluations, attempt " + std::to_string(a), attempt.costs)) {
      LogWarning("gnuplot is not available: no cost plot for attempt " + std::to_string(a));
    }
    LogInfo("attempt " + std::to_string(a) + ": best cost " + ShortNumberText(attempt.best_cost) + " after " +
            std::to_string(attempt.evaluations) + " evaluations (target " + ShortNumberText(target) + ")");
    attempts.push_back(std::move(attempt));
    const AttemptSummary& stored = attempts.back();
    if (best_attempt < 0 || stored.best_cost < attempts[static_cast<std::size_t>(best_attempt)].best_cost) {
      best_attempt = static_cast<int>(attempts.size()) - 1;
    }
    if (stored.best_cost <= target) break;
    if (!settings.feedback) {
      conversation = first_prompt;
    } else if (a < settings.attempts) {
      const std::string name = "camera_attempt_" + std::to_string(a) + ".png";
      const fs::path picture = record.directory() / name;
      conversation.push_back(prompts.Feedback(BuildFeedback(stored, target, *environment, picture)));
      attempts.back().feedback = conversation.back().content;
      if (fs::exists(picture)) attempts.back().picture = name;
    }
  }

  RunResult result;
  result.method = experiment.method();
  result.seed = experiment.settings.seed;
  result.task = experiment.Plugin(PluginKind::kTask)->name;
  result.target = target;
  const AttemptSummary* best = best_attempt >= 0 ? &attempts[static_cast<std::size_t>(best_attempt)] : nullptr;
  MethodResult outcome;
  outcome.best_cost = best ? best->best_cost : INFINITY;
  outcome.success = best && best->best_cost <= target;
  result.success = outcome.success;
  if (best) result.best_cost = best->best_cost;
  result.max_error = task->MaxError();
  if (best) result.best_attempt = best->number;
  result.attempts = static_cast<int>(attempts.size());
  result.evaluations = total_evaluations;
  result.wall_s = Since(start);
  result.best_params_json = best ? best->best_params : "null";
  if (best && best->has_best) {
    result.cost_terms = best->best.terms;
    if (best->best.outcome) {
      result.outcome_json = best->best.outcome->ToJson();
      if (environment->Render(scene, *best->best.outcome, record.directory() / "camera.png")) result.image = "camera.png";
    }
  }
  json per_attempt = json::array();
  for (const AttemptSummary& at : attempts) {
    json o = {{"attempt", at.number}, {"status", at.status}, {"evaluations", at.evaluations}, {"failures", at.failures},
              {"program_failures", at.program_failures}};
    o["best_cost"] = std::isfinite(at.best_cost) ? json(at.best_cost) : json(nullptr);
    if (!at.error.empty()) o["error"] = at.error;
    o["stop_reasons"] = at.stop_reasons;
    o["failure_kinds"] = json::object();
    for (const auto& [message, count] : at.failure_kinds) o["failure_kinds"][message] = count;
    o["program"] = at.program.empty() ? json(nullptr) : json(at.program);
    o["feedback"] = at.feedback.empty() ? json(nullptr) : json(at.feedback);
    o["image"] = at.picture.empty() ? json(nullptr) : json(at.picture);
    o["best_params"] = json::parse(at.best_params.empty() ? "null" : at.best_params, nullptr, false);
    if (o["best_params"].is_discarded()) o["best_params"] = nullptr;
    o["wall_s"] = at.wall_s;
    o["seconds_in"] = {{"program", at.program_s}, {"solver", at.solve_s}, {"simulator", at.simulate_s}, {"cost", at.cost_s}};
    if (validator) {
      json candidates = json::array();
      for (const ValidationRecord& v : at.validations) {
        candidates.push_back({{"index", v.index},
                              {"screened_cost", std::isfinite(v.screened) ? json(v.screened) : json(nullptr)},
                              {"validated_cost", std::isfinite(v.validated) ? json(v.validated) : json(nullptr)}});
      }
      o["validation"] = {{"screened_best_cost", std::isfinite(at.screened_best_cost) ? json(at.screened_best_cost) : json(nullptr)},
                         {"wall_s", at.validate_s},
                         {"candidates", candidates}};
      o["validation"]["screen_rank_correlation"] =
          std::isfinite(at.screen_correlation) ? json(at.screen_correlation) : json(nullptr);
      o["validation"]["fallback"] = at.fallback_at < 0 ? json(nullptr)
                                                       : json{{"after_evaluations", at.fallback_at},
                                                              {"evaluations", at.fallback_evaluations}};
    }
    per_attempt.push_back(o);
  }
  result.per_attempt_json = per_attempt.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (validator) {
    // best_cost and success are the validated verdict; the screening cost of the same candidate
    // is here, beside the validation simulator that gave the verdict.
    const double screened = best ? best->screened_best_cost : NAN;
    const json validation = {
        {"validation",
         {{"simulator", run.validate.simulator},
          {"plugin", experiment.validation_simulator->name},
          {"top_k", run.validate.top_k},
          {"every", run.validate.every},
          {"fallback_after", run.validate.fallback_after},
          {"fallback_correlation", run.validate.fallback_correlation},
          {"screened_cost", std::isfinite(screened) ? json(screened) : json(nullptr)},
          {"validated_cost", best && std::isfinite(best->best_cost) ? json(best->best_cost) : json(nullptr)}}}};
    result.extra_json = validation.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  record.WriteResult(result);
  if (answered == 0) {
    outcome.status = "failed";
    outcome.message = attempts.empty() ? "the run was stopped before the LLM was asked"
                                       : "the LLM never answered: " + attempts.front().error;
  }
  return outcome;
}

}  // namespace mops
