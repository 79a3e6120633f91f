// Run directories: where an experiment leaves its record (config, provenance, results).
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace mops {

struct Experiment;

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

/// The provenance of one run, kept in run.json and rewritten atomically at every state change.
class RunRecord {
 public:
  /// Writes config.yaml (the resolved config), overrides.yaml and run.json (status "running").
  RunRecord(std::filesystem::path directory, const Experiment& experiment,
            std::string command_line);

  const std::filesystem::path& directory() const { return directory_; }

  /// Rewrites run.json with the final status ("completed" or "failed"), end time and duration.
  /// `summary_json` (a JSON object text, may be empty) is stored under "summary".
  void Finish(std::string_view status, std::string_view message, std::string_view summary_json);

 private:
  void Write(std::string_view status, std::string_view message, std::string_view summary_json,
             bool finished);

  std::filesystem::path directory_;
  std::string base_json_;
  std::chrono::system_clock::time_point start_wall_;
  std::chrono::steady_clock::time_point start_steady_;
};

}  // namespace mops
