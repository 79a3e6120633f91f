// Run directories: where an experiment leaves its record (config, provenance, results).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <utility>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace mops {

struct Experiment;
struct Evaluation;

/// Writes `content` to `path` so that readers see the old file or the new one, never half of it:
/// a temporary file in the same directory, flushed to disk, then renamed over `path`.
/// Throws Error naming the path when it cannot be written.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

/// Standard base64 (RFC 4648, with padding), e.g. for images sent to vision models.
std::string Base64(std::string_view bytes);

/// Reads a whole file. Throws Error naming the path.
std::string ReadFile(const std::filesystem::path& path);

/// Plots values over their index as PNG with gnuplot (best so far as a second line), on a log
/// scale when they span decades. Returns false (after a warning) when gnuplot is not installed.
bool PlotCosts(const std::filesystem::path& png, const std::string& title, const std::vector<double>& values);

/// The machine a run ran on.
struct MachineInfo {
  std::string host;
  std::string cpu;
  int cores = 0;
  std::string os;
};
MachineInfo DescribeMachine();

/// "2026-12-13T11:50:54Z".
std::string IsoTimeUtc(std::chrono::system_clock::time_point t);

/// Creates a fresh run directory. With `out` given it is used as is (created if missing; an
/// existing non-empty directory is refused so nothing is overwritten). Otherwise
/// runs/<name>/<UTC time>_seed<seed>[_N] under the current directory.
std::filesystem::path CreateRunDirectory(const std::filesystem::path& out, const std::string& name,
                                         std::int64_t seed);

/// When `directory`'s run.json still says "running" (its process died without recording its end),
/// rewrites it as "failed" with `message` and an end time. Returns whether it did. Never throws.
bool MarkFailedIfRunning(const std::filesystem::path& directory, const std::string& message);

/// A number with every digit (shortest round-trip is not guaranteed, but %.17g reads back exactly).
std::string NumberText(double v);
/// NumberText as a JSON value: null for NaN and infinities.
std::string JsonNumberText(double v);
/// A number for people and for the LLM (%.6g).
std::string ShortNumberText(double v);
/// A CSV field, quoted when it holds a comma, a quote or a line break.
std::string CsvField(std::string_view s);

/// Reads one CSV record (RFC 4180: quoted fields may hold commas, quotes and line breaks) into
/// `fields`; false at the end of the input. A record longer than `max_bytes` is cut there.
bool ReadCsvRecord(std::istream& in, std::vector<std::string>* fields, std::size_t max_bytes = 1u << 24);

/// What every method leaves in result.json (one schema; `extra_json` adds method-specific keys).
struct RunResult {
  std::string method;
  std::int64_t seed = 0;
  std::string task;                  ///< "" when the method has none (bbo)
  std::optional<double> target;
  bool success = false;
  std::optional<double> best_cost;   ///< null when nothing was evaluated
  double max_error = NAN;            ///< the task's (NaN: undefined)
  std::optional<int> best_attempt;
  int attempts = 0;
  std::int64_t evaluations = 0;
  double wall_s = 0;
  std::string best_params_json = "null";  ///< the best parameters in the program's structure
  std::string outcome_json = "null";      ///< the best evaluation's outcome (the environment's JSON)
  std::string image;                      ///< the picture of that outcome, relative to the run directory
  std::vector<std::pair<std::string, double>> cost_terms;
  std::string per_attempt_json = "[]";
  std::string extra_json;  ///< a JSON object whose keys are added at the end
};

/// The columns of evaluations.csv, the same for every method.
inline constexpr const char* kEvaluationsHeader =
    "attempt,index,cost,ok,solve_status,violation,solve_iterations,seconds,program_s,compile_s,solve_s,simulate_s,cost_s,terms,error,"
    "params,stage\n";

/// The record of one run: provenance in run.json (rewritten atomically at every state change),
/// one row per evaluation in evaluations.csv, the result in result.json.
class RunRecord {
 public:
  /// Writes config.yaml (the resolved config), overrides.yaml, run.json (status "running") and the
  /// header of evaluations.csv.
  RunRecord(std::filesystem::path directory, const Experiment& experiment,
            std::string command_line);
  ~RunRecord();
  RunRecord(const RunRecord&) = delete;
  RunRecord& operator=(const RunRecord&) = delete;

  const std::filesystem::path& directory() const { return directory_; }

  /// Appends one row per evaluation (every number with full precision, timings in seconds), and
  /// flushes, so a killed run keeps what it evaluated.
  /// `stage`: "screen" for the optimiser's evaluations, "validate" for the validation stage's
  /// re-evaluations (same index as the candidate they validate), "fallback" for the optimiser's
  /// evaluations in the validation simulator after the screen was refuted.
  void AppendEvaluations(int attempt, const std::vector<Evaluation>& batch, std::string_view stage = "screen");
  /// Writes result.json; its text is also run.json's summary when the run finishes.
  void WriteResult(const RunResult& result);
  const std::string& result_json() const { return result_json_; }

  /// Rewrites run.json with the final status ("completed" or "failed"), end time and duration.
  /// `summary_json` (a JSON object text, may be empty) is stored under "summary".
  void Finish(std::string_view status, std::string_view message, std::string_view summary_json);

 private:
  void Write(std::string_view status, std::string_view message, std::string_view summary_json,
             bool finished);

  std::filesystem::path directory_;
  std::string base_json_;
  std::string result_json_;
  std::FILE* csv_ = nullptr;
  std::chrono::system_clock::time_point start_wall_;
  std::chrono::steady_clock::time_point start_steady_;
};

}  // namespace mops
