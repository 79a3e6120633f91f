#include "mops/log.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace mops {
namespace {

std::atomic<LogLevel> g_level{LogLevel::kInfo};
std::mutex g_mutex;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void SetLogLevel(LogLevel level) { g_level = level; }
LogLevel GetLogLevel() { return g_level; }

void Log(LogLevel level, std::string_view message) {
  if (level < g_level.load()) return;
  static const char* kNames[] = {"debug", "info", "warning", "error"};
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "[%s] %.*s\n", kNames[static_cast<int>(level)], static_cast<int>(message.size()),
               message.data());
}

ProgressLine::ProgressLine() : enabled_(isatty(STDERR_FILENO) == 1 && g_level.load() <= LogLevel::kInfo) {}

ProgressLine::~ProgressLine() { Finish(); }

void ProgressLine::Update(std::string_view text, bool force) {
  if (!enabled_) return;
  const double now = Now();
  if (!force && last_update_ >= 0 && now - last_update_ < 0.1) return;
  last_update_ = now;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::string line(text);
  if (line.size() < last_width_) line.append(last_width_ - line.size(), ' ');
  last_width_ = text.size();
  std::fprintf(stderr, "\r%s", line.c_str());
  std::fflush(stderr);
}

void ProgressLine::Finish() {
  if (!enabled_ || last_width_ == 0) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "\r%s\r", std::string(last_width_, ' ').c_str());
  std::fflush(stderr);
  last_width_ = 0;
}

}  // namespace mops
