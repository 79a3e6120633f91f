// Level 1: a chat-completion backend (an OpenAI-compatible server, or a replayed transcript).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "mops/plugin.hpp"
#include "mops/stop.hpp"

namespace mops {

/// An image attached to a message (for vision models).
struct ImageContent {
  std::string mime_type = "image/png";
  std::string data_base64;
};

struct ChatMessage {
  std::string role;  ///< "system", "user" or "assistant"
  std::string content;
  std::vector<ImageContent> images;
};

using Conversation = std::vector<ChatMessage>;

enum class LlmStatus {
  kNotSet,           ///< the backend did not say (treated as a failure)
  kOk,               ///< `text` holds the reply
  kEmptyReply,       ///< the server answered without content
  kRateLimited,      ///< still rate limited after the configured retries
  kTimeout,          ///< no complete answer within the time limit
  kServerError,      ///< HTTP error or malformed answer; `error` has the server's message
  kNotRecorded,      ///< replay: no recorded answer for this request
};
std::string_view ToString(LlmStatus status);

struct LlmUsage {
  int prompt_tokens = 0;
  int completion_tokens = 0;
};

/// The outcome of one completion. Starts as kNotSet (a failure) until the backend fills it in.
struct LlmReply {
  LlmStatus status = LlmStatus::kNotSet;
  std::string text;
  std::string model;
  LlmUsage usage;
  double latency_s = 0;
  std::string error;  ///< why it failed, for people and for the run record
  bool invalid_utf8_replaced = false;  ///< the text held invalid UTF-8, replaced by U+FFFD (recorded)
  explicit operator bool() const { return status == LlmStatus::kOk; }
};

/// `text` with every invalid UTF-8 sequence replaced by U+FFFD; `replaced` says whether any was.
std::string ToValidUtf8(std::string_view text, bool* replaced);

/// The base checks the conversation, times the call and makes sure a status was set; the plugin
/// writes DoComplete. Complete is not required to be thread-safe.
class LlmBackend : public PluginObject {
 public:
  /// Throws UsageError for an empty conversation or a message with an unknown role. A request is
  /// not started once `stop` has fired (kTimeout), and a backend ends waits and retries when it
  /// fires.
  LlmReply Complete(const Conversation& conversation, const StopCondition& stop = {});

 protected:
  virtual void DoComplete(const Conversation& conversation, const StopCondition& stop, LlmReply* reply) = 0;
};

template <>
struct PluginKindOf<LlmBackend> {
  static constexpr PluginKind value = PluginKind::kLlm;
};

}  // namespace mops
