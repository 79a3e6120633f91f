#include "mops/meta_loop.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <mutex>

#include "mops/error.hpp"
#include "mops/evaluation.hpp"
#include "mops/llm_backend.hpp"
#include "mops/log.hpp"
#include "mops/optimizer.hpp"
#include "mops/plan_evaluation.hpp"
#include "mops/program.hpp"
#include "mops/prompt.hpp"
#include "mops/transcript.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string Csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

template <class I>
PluginPtr<I> Make(const Experiment& e, const PluginRegistry& registry, PluginKind kind) {
  const PluginSelection& s = *e.Plugin(kind);
  const std::string group(PluginKindName(kind));
  return registry.Create<I>(s.name, &s.given, OptionsContext{group + ".options", group + "/" + s.name, s.where});
}

// What one evaluation left for the record (filled by the evaluating thread, by index).
struct EvaluationDetail {
  std::vector<std::pair<std::string, double>> terms;
  std::string solve_status = "-";
  double violation = 0;
  double program_s = 0, solve_s = 0, simulate_s = 0, cost_s = 0;
  std::string error;
};

struct AttemptSummary {
  int number = 0;
  std::vector<double> costs;  // per evaluation, in order
  double wall_s = 0, program_s = 0, solve_s = 0, simulate_s = 0, cost_s = 0;
  std::string status = "not_run";  // ok, llm_error, no_code, program_error
  std::string error;
  double best_cost = INFINITY;
  std::vector<double> best_x;
  std::string best_params = "null";
  std::int64_t evaluations = 0;
  std::int64_t failures = 0;
  std::vector<std::string> stop_reasons;
  std::map<std::string, int> failure_kinds;
  PlanEvaluation best;
  bool has_best = false;
};

}  // namespace

RunOutcome RunMetaLoop(const Experiment& experiment, const PluginRegistry& registry, RunRecord& record) {
  const ExperimentSettings& s = experiment.settings;
  const std::string method = s.method;
  auto llm = Make<LlmBackend>(experiment, registry, PluginKind::kLlm);
  auto environment = Make<Environment>(experiment, registry, PluginKind::kEnvironment);
  auto solver = Make<TrajectorySolver>(experiment, registry, PluginKind::kSolver);
  auto simulator = Make<Simulator>(experiment, registry, PluginKind::kSimulator);
  auto task = Make<Task>(experiment, registry, PluginKind::kTask);
  PluginPtr<Optimizer> optimizer;
  if (method != "cap") optimizer = Make<Optimizer>(experiment, registry, PluginKind::kOptimizer);

  const Scene& scene = environment->InitialScene();
  const PromptTemplates prompts = PromptTemplates::Load(environment->PromptDirectory());
  Conversation conversation = prompts.Initial(method, environment->StateText(scene), task->Goal());
  TranscriptWriter transcript(record.directory() / "transcript.jsonl");
  const double target = s.run.target ? *s.run.target : task->SuccessTarget();
  ParallelEvaluator evaluator(s.run.workers);
  const Rng root(static_cast<std::uint64_t>(s.seed));
  const ParamPassing passing = method == "mops" ? ParamPassing::kPositional
                               : method == "proc3s" ? ParamPassing::kKeyword
                                                    : ParamPassing::kNone;

  std::FILE* csv = std::fopen((record.directory() / "evaluations.csv").c_str(), "w");
  if (csv == nullptr) throw Error("cannot write " + (record.directory() / "evaluations.csv").string());
  std::fprintf(csv, "attempt,index,cost,ok,solve_status,violation,program_s,solve_s,simulate_s,cost_s,terms,error,params\n");

  ProgressLine progress;
  const int attempts_allowed = method == "cap" ? 1 : s.run.max_feedbacks + 1;
  std::vector<AttemptSummary> attempts;
  std::int64_t total_evaluations = 0;
  int best_attempt = -1;
  const auto start = std::chrono::steady_clock::now();

  for (int a = 1; a <= attempts_allowed; ++a) {
    AttemptSummary attempt;
    attempt.number = a;
    const auto attempt_start = std::chrono::steady_clock::now();
    const LlmReply reply = llm->Complete(conversation);
    transcript.Append(conversation, reply, experiment.Plugin(PluginKind::kLlm)->name);
    if (!reply) {
      attempt.status = "llm_error";
      attempt.error = std::string(ToString(reply.status)) + ": " + reply.error;
      LogError("attempt " + std::to_string(a) + ": the LLM did not answer: " + attempt.error);
      attempts.push_back(attempt);
      break;
    }
    conversation.push_back({"assistant", reply.text, {}});
    auto fail = [&](const std::string& status, const std::string& error) {
      attempt.status = status;
      attempt.error = error;
      LogWarning("attempt " + std::to_string(a) + ": " + error);
      attempts.push_back(attempt);
      if (a < attempts_allowed) conversation.push_back(prompts.ErrorFeedback(a, error));
    };
    const std::optional<std::string> code = ExtractCode(reply.text);
    if (!code) {
      fail("no_code", "the reply has no ```python block; reply with the complete program in one");
      continue;
    }
    ProgramSpec spec;
    spec.code = *code;
    spec.state = environment->ProgramStateOf(scene);
    spec.skills = environment->SkillNames();
    spec.limits.cpu_seconds = s.run.program_cpu_s;
    spec.limits.memory_mb = s.run.program_memory_mb;
    spec.max_workers = evaluator.workers();
    Program::LoadResult loaded = Program::Load(spec);
    if (loaded.error) {
      fail("program_error", loaded.error.message);
      continue;
    }
    Program& program = *loaded.program;
    ProgramParameters params;
    if (method == "mops") params = program.InitialGuess();
    if (method == "proc3s") params = program.Domain();
    if (params.error) {
      fail("program_error", params.error.message);
      continue;
    }

    // The objective: plan -> compile -> solve -> simulate -> cost. Details by evaluation index.
    std::mutex details_mutex;
    std::map<std::int64_t, EvaluationDetail> details;
    const ObjectiveFunction objective = [&](const std::vector<double>& x, std::int64_t index) {
      EvaluationDetail d;
      const auto t0 = std::chrono::steady_clock::now();
      const PlanResult plan = program.Plan(x, passing);
      d.program_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      double cost = s.run.penalty;
      if (plan.error) {
        d.error = std::string(ToString(plan.error.kind)) + ": " + plan.error.message;
      } else {
        const PlanEvaluation e = EvaluatePlan(*environment, *solver, *simulator, *task, plan.actions, scene, s.run.penalty);
        d.terms = e.cost.terms;
        d.solve_status = std::string(ToString(e.worst_status));
        d.violation = e.max_violation;
        d.solve_s = e.solve_s;
        d.simulate_s = e.simulate_s;
        d.cost_s = e.cost_s;
        d.error = e.error;
        cost = e.cost.total;
      }
      {
        std::lock_guard<std::mutex> lock(details_mutex);
        details[index] = d;
      }
      if (plan.error) throw Error(d.error);
      return cost;
    };
    auto write_rows = [&](const std::vector<EvaluationRecord>& batch) {
      std::lock_guard<std::mutex> lock(details_mutex);
      for (const EvaluationRecord& r : batch) {
        const EvaluationDetail& d = details[r.index];
        std::string terms, px;
        for (const auto& [name, value] : d.terms) terms += (terms.empty() ? "" : ";") + name + "=" + Num(value);
        for (double v : r.x) px += (px.empty() ? "" : ";") + Num(v);
        attempt.costs.push_back(r.value);
        attempt.program_s += d.program_s;
        attempt.solve_s += d.solve_s;
        attempt.simulate_s += d.simulate_s;
        attempt.cost_s += d.cost_s;
        std::fprintf(csv, "%d,%lld,%.17g,%d,%s,%.3g,%.6f,%.6f,%.6f,%.6f,%s,%s,%s\n", a, static_cast<long long>(r.index),
                     r.value, r.ok ? 1 : 0, d.solve_status.c_str(), d.violation, d.program_s, d.solve_s, d.simulate_s,
                     d.cost_s, Csv(terms).c_str(), Csv(r.ok ? d.error : r.error).c_str(), Csv(px).c_str());
        if (!r.ok || !d.error.empty()) {
          ++attempt.failures;
          const std::string kind = (r.ok ? d.error : r.error).substr(0, 120);
          ++attempt.failure_kinds[kind];
        }
      }
      std::fflush(csv);
      details.clear();
    };

    if (method == "cap") {
      const std::vector<EvaluationRecord> batch = evaluator.Evaluate({std::vector<double>{}}, 0, objective, s.run.penalty);
      write_rows(batch);
      attempt.evaluations = 1;
      attempt.best_cost = batch[0].value;
      attempt.best_x = {};
    } else {
      OptimizerProblem problem;
      problem.x0 = params.x0;
      problem.lower = params.lower;
      problem.upper = params.upper;
      problem.budget = s.run.budget;
      if (s.run.stop_at_target) problem.target = target;
      const MinimizeResult r = Minimize(*optimizer, problem, root.Derive(static_cast<std::uint64_t>(a)), objective, evaluator,
                                        s.run.penalty, [&](const std::vector<EvaluationRecord>& batch, const Optimizer& o) {
                                          write_rows(batch);
                                          progress.Update("attempt " + std::to_string(a) + ": " +
                                                          std::to_string(o.evaluations()) + "/" +
                                                          std::to_string(problem.budget) + " evaluations, best " +
                                                          Num(o.best().value));
                                        });
      progress.Finish();
      attempt.evaluations = r.evaluations;
      attempt.best_cost = r.best.value;
      attempt.best_x = r.best.x;
      for (const StopReason& sr : r.stop_reasons) attempt.stop_reasons.push_back(sr.name);
    }
    total_evaluations += attempt.evaluations;
    attempt.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - attempt_start).count();
    attempt.status = "ok";
    attempt.best_params = method == "cap" ? std::string("null") : program.ParamsToJson(attempt.best_x);
    // The best plan once more, for its strokes and terms (evaluation is deterministic).
    const PlanResult best_plan = program.Plan(attempt.best_x, passing);
    if (!best_plan.error) {
      attempt.best = EvaluatePlan(*environment, *solver, *simulator, *task, best_plan.actions, scene, s.run.penalty);
      attempt.has_best = true;
    }
    if (method != "cap" && !attempt.costs.empty() &&
        !PlotCosts(record.directory() / ("cost_attempt_" + std::to_string(a) + ".png"),
                   "cost over evaluations, attempt " + std::to_string(a), attempt.costs)) {
      LogWarning("gnuplot is not available: no cost plot for attempt " + std::to_string(a));
    }
    LogInfo("attempt " + std::to_string(a) + ": best cost " + Num(attempt.best_cost) + " after " +
            std::to_string(attempt.evaluations) + " evaluations (target " + Num(target) + ")");
    attempts.push_back(attempt);
    const AttemptSummary& stored = attempts.back();
    if (best_attempt < 0 || stored.best_cost < attempts[static_cast<std::size_t>(best_attempt)].best_cost) {
      best_attempt = static_cast<int>(attempts.size()) - 1;
    }
    if (stored.best_cost <= target) break;
    if (a < attempts_allowed) {
      FeedbackInfo info;
      info.attempt = a;
      info.best_params = stored.best_params;
      info.cost = stored.best_cost;
      info.target = target;
      if (stored.has_best) {
        for (const auto& [name, value] : stored.best.cost.terms) info.cost_terms += (info.cost_terms.empty() ? "" : ", ") + name + " " + Num(value);
        if (!stored.best.cost.note.empty()) info.cost_terms += (info.cost_terms.empty() ? "" : "; ") + stored.best.cost.note;
        if (!stored.best.error.empty()) info.errors = stored.best.error;
      }
      for (const auto& [kind, count] : stored.failure_kinds) {
        info.errors += (info.errors.empty() ? "" : "; ") + std::to_string(count) + " evaluations: " + kind;
      }
      info.final_state = environment->StateText(scene);
      // The picture of the attempt's best outcome, for vision models (and for people).
      const fs::path picture = record.directory() / ("camera_attempt_" + std::to_string(a) + ".png");
      if (stored.has_best && simulator->Render(scene, stored.best.rollout, picture)) {
        info.images.push_back(ImageContent{"image/png", Base64(ReadFile(picture))});
      }
      conversation.push_back(prompts.Feedback(info));
    }
  }
  std::fclose(csv);

  RunOutcome outcome;
  outcome.directory = record.directory();
  json j;
  j["method"] = method;
  j["seed"] = s.seed;
  j["task"] = experiment.Plugin(PluginKind::kTask)->name;
  j["target"] = target;
  const AttemptSummary* best = best_attempt >= 0 ? &attempts[static_cast<std::size_t>(best_attempt)] : nullptr;
  outcome.best_cost = best ? best->best_cost : INFINITY;
  outcome.success = best && best->best_cost <= target;
  j["success"] = outcome.success;
  j["best_cost"] = best ? json(best->best_cost) : json(nullptr);
  const double max_error = task->MaxError();
  const double performance = NormalisedPerformance(outcome.best_cost, max_error);
  j["max_error"] = std::isnan(max_error) ? json(nullptr) : json(max_error);
  j["normalised_performance"] = std::isnan(performance) ? json(nullptr) : json(performance);
  j["best_attempt"] = best ? json(best->number) : json(nullptr);
  j["attempts"] = static_cast<int>(attempts.size());
  j["evaluations"] = total_evaluations;
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  j["best_params"] = best ? json::parse(best->best_params) : json(nullptr);
  json strokes = json::array(), terms = json::object();
  if (best && best->has_best) {
    for (const InkStroke& st : best->best.rollout.strokes) {
      strokes.push_back({{"start", {st.pixel_start.x(), st.pixel_start.y()}}, {"vector", {st.pixel_vector.x(), st.pixel_vector.y()}}});
    }
    for (const auto& [name, value] : best->best.cost.terms) terms[name] = value;
  }
  j["strokes"] = strokes;
  if (best && best->has_best && simulator->Render(scene, best->best.rollout, record.directory() / "camera.png")) {
    j["image"] = "camera.png";
  }
  j["cost_terms"] = terms;
  json per_attempt = json::array();
  for (const AttemptSummary& at : attempts) {
    json o = {{"attempt", at.number}, {"status", at.status}, {"evaluations", at.evaluations}, {"failures", at.failures}};
    o["best_cost"] = std::isfinite(at.best_cost) ? json(at.best_cost) : json(nullptr);
    if (!at.error.empty()) o["error"] = at.error;
    o["stop_reasons"] = at.stop_reasons;
    o["wall_s"] = at.wall_s;
    o["seconds_in"] = {{"program", at.program_s}, {"solver", at.solve_s}, {"simulator", at.simulate_s}, {"cost", at.cost_s}};
    per_attempt.push_back(o);
  }
  j["per_attempt"] = per_attempt;
  WriteFileAtomic(record.directory() / "result.json", j.dump(2) + "\n");
  record.Finish("completed", "", j.dump());
  return outcome;
}

}  // namespace mops
