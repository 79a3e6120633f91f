// The LLM transcript of a run: one JSON line per exchange, appended (and flushed) as it happens,
// so a crash loses nothing. The replay backend answers from such a file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "mops/llm_backend.hpp"

namespace mops {

/// One recorded exchange.
struct TranscriptEntry {
  int index = 0;
  std::string backend;
  Conversation messages;  ///< image data is not kept, only how many bytes each image had
  LlmReply reply;
};

class TranscriptWriter {
 public:
  /// Opens `path` for appending (created if missing). Throws Error naming the path.
  explicit TranscriptWriter(const std::filesystem::path& path);
  ~TranscriptWriter();
  TranscriptWriter(const TranscriptWriter&) = delete;
  TranscriptWriter& operator=(const TranscriptWriter&) = delete;

  /// Appends one line and flushes it to disk. Thread-safe. Returns the entry's index.
  int Append(const Conversation& messages, const LlmReply& reply, const std::string& backend);

 private:
  std::mutex mutex_;
  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  int next_index_ = 0;
};

/// Reads a transcript written by TranscriptWriter. Throws Error naming the file and line of a
/// malformed entry.
std::vector<TranscriptEntry> ReadTranscript(const std::filesystem::path& path);

}  // namespace mops
