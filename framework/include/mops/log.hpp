// Messages for people, on standard error. Standard output is kept for results (a run directory,
// JSON), so scripts can read it.
#pragma once

#include <string_view>

namespace mops {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kSilent = 4 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
/// Writes "[level] message" to stderr when `level` is at or above the current level. Thread-safe.
void Log(LogLevel level, std::string_view message);

inline void LogDebug(std::string_view m) { Log(LogLevel::kDebug, m); }
inline void LogInfo(std::string_view m) { Log(LogLevel::kInfo, m); }
inline void LogWarning(std::string_view m) { Log(LogLevel::kWarning, m); }
inline void LogError(std::string_view m) { Log(LogLevel::kError, m); }

/// A live status line on a terminal ("\r…"), silent when stderr is not a TTY or the log level is
/// above info. Updates are throttled to ~10 per second. Thread-safe.
class ProgressLine {
 public:
  ProgressLine();
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }
  void Update(std::string_view text, bool force = false);
  /// Clears the line.
  void Finish();

 private:
  bool enabled_ = false;
  double last_update_ = -1;
  std::size_t last_width_ = 0;
};

}  // namespace mops
