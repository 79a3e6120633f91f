// Running a validated experiment: the run directory, the record, and the method's work.
#pragma once

#include <filesystem>
#include <string>

#include "mops/experiment.hpp"
#include "mops/registry.hpp"

namespace mops {

struct RunRequest {
  std::filesystem::path out;  ///< empty: runs/<name>/<time>_seed<seed>
  std::string command_line;   ///< recorded in run.json
  bool handle_signals = true;  ///< SIGINT/SIGTERM stop the run cleanly (the CLI); off for library callers
};

struct RunOutcome {
  std::filesystem::path directory;
  bool success = false;  ///< the method's success criterion (target reached), if it has one
  double best_cost = 0;
  std::string status = "completed";  ///< or "failed" (run.json's status)
  std::string message;
  bool interrupted = false;  ///< stopped by SIGINT/SIGTERM (the record holds what was evaluated)
};

/// Runs `experiment`'s method plugin and leaves its record in a new run directory. Throws Error (or
/// ConfigError/PluginError) when the run cannot start; once the directory exists, failures are
/// recorded in run.json (status "failed") before the exception propagates. A run the method
/// reports as failed (e.g. the LLM never answered) returns with status "failed".
RunOutcome RunExperiment(const Experiment& experiment, const PluginRegistry& registry, const RunRequest& request);

}  // namespace mops
