#include "mops/runner.hpp"

#include <csignal>

#include "mops/error.hpp"
#include "mops/evaluation.hpp"
#include "mops/html.hpp"
#include "mops/log.hpp"
#include "mops/method.hpp"
#include "mops/run_record.hpp"

namespace mops {

namespace {

// Ctrl-C (SIGINT) and SIGTERM cancel the running experiment: the method stops between evaluations
// and records what it has. A second signal ends the process the default way.
StopCondition* g_active_stop = nullptr;

extern "C" void OnStopSignal(int signal) {
  if (g_active_stop != nullptr) g_active_stop->RequestStop();
  std::signal(signal, SIG_DFL);
}

struct SignalScope {
  explicit SignalScope(StopCondition* stop) {
    g_active_stop = stop;
    previous_int = std::signal(SIGINT, OnStopSignal);
    previous_term = std::signal(SIGTERM, OnStopSignal);
  }
  ~SignalScope() {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
    g_active_stop = nullptr;
  }
  void (*previous_int)(int) = SIG_DFL;
  void (*previous_term)(int) = SIG_DFL;
};

// The run page, written last; a page that cannot be written never fails or hides the run.
void WritePage(const std::filesystem::path& dir) {
  try {
    WriteRunPage(dir);
  } catch (const std::exception& e) {
    LogWarning(std::string("no run.html: ") + e.what());
  }
}

}  // namespace

RunOutcome RunExperiment(const Experiment& experiment, const PluginRegistry& registry, const RunRequest& request) {
  const std::filesystem::path dir =
      CreateRunDirectory(request.out, experiment.settings.name, experiment.settings.seed);
  RunRecord record(dir, experiment, request.command_line);
  try {
    const PluginSelection* selection = experiment.Plugin(PluginKind::kMethod);
    if (selection == nullptr) throw UsageError("RunExperiment: the experiment was not validated (it has no method)");
    PluginPtr<Method> method = registry.Create<Method>(*selection);
    ParallelEvaluator evaluator(experiment.settings.run.workers);
    StopCondition stop = StopCondition::Cancellable();
    if (experiment.settings.run.time_limit_s) stop = stop.Within(*experiment.settings.run.time_limit_s);
    SignalScope signals(request.handle_signals ? &stop : nullptr);
    MethodContext context{experiment, registry, record, Rng(static_cast<std::uint64_t>(experiment.settings.seed)),
                          evaluator, stop};
    const MethodResult result = method->Run(context);
    std::string status = result.status, message = result.message;
    const bool interrupted = stop.Cancelled();
    if (status == "completed" && interrupted) {
      status = "failed";
      message = "stopped by a signal; the record holds what was evaluated";
    }
    record.Finish(status, message, record.result_json());
    WritePage(dir);
    RunOutcome outcome;
    outcome.directory = dir;
    outcome.success = result.success;
    outcome.best_cost = result.best_cost;
    outcome.status = status;
    outcome.message = message;
    outcome.interrupted = interrupted;
    return outcome;
  } catch (const std::exception& e) {
    record.Finish("failed", e.what(), record.result_json());
    WritePage(dir);
    throw;
  }
}

}  // namespace mops
