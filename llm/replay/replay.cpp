// replay: answers from a recorded transcript, so every experiment runs offline and reproducibly.
// The file is either the transcript.jsonl of an earlier run, or a YAML file shipped with the
// project:   replies:
//              - |
//                ```python
//                def gen_plan(state, ...): ...
//                ```
#include <mutex>

#include "mops/error.hpp"
#include "mops/llm_backend.hpp"
#include "mops/transcript.hpp"

namespace mops::llm {
namespace {

enum class Match { kSequence, kExact };

struct ReplayOptions {
  std::filesystem::path transcript;
  Match match = Match::kSequence;
  int start = 0;
  static void Declare(OptionsDeclaration<ReplayOptions>& d) {
    d.Add("start", &ReplayOptions::start,
          "The first request gets this reply (from 0); e.g. 1 fixes the plan at a transcript's corrected program.")
        .AtLeast(0);
    d.Add("transcript", &ReplayOptions::transcript,
          "A run's transcript.jsonl or a YAML file with a 'replies' list (relative to the config file).")
        .Required()
        .MustExist();
    d.Add("match", &ReplayOptions::match, {{"sequence", Match::kSequence}, {"exact", Match::kExact}},
          "sequence: the n-th request gets the n-th reply; exact: also require the request's messages to equal "
          "the recorded ones.");
  }
};

std::string Shorten(const std::string& s, std::size_t n = 120) {
  std::string one = s;
  for (char& c : one) {
    if (c == '\n') c = ' ';
  }
  return one.size() <= n ? one : one.substr(0, n) + "…";
}

class Replay final : public LlmBackend {
 public:
  explicit Replay(const ReplayOptions& options) : options_(options) {
    const std::string ext = options.transcript.extension().string();
    if (ext == ".jsonl" || ext == ".json") {
      entries_ = ReadTranscript(options.transcript);
    } else {
      const ConfigNode root = LoadYamlFile(options.transcript);
      const ConfigNode* replies = root.IsMap() ? root.Find("replies") : nullptr;
      if (replies == nullptr || !replies->IsSequence()) {
        throw ConfigError(SourceLocation{options.transcript.string(), 1, 1},
                          "a replay file needs a 'replies' list (one reply text per request)");
      }
      for (const ConfigNode& r : replies->items()) {
        if (!r.IsScalar()) throw ConfigError(r.location(), "each reply is a text (use a YAML block scalar: |)");
        TranscriptEntry e;
        e.index = static_cast<int>(entries_.size());
        e.reply.status = LlmStatus::kOk;
        e.reply.text = r.scalar();
        e.reply.model = "replay";
        entries_.push_back(std::move(e));
      }
    }
    if (static_cast<std::size_t>(options.start) >= entries_.size()) {
      throw Error("replay: start " + std::to_string(options.start) + " is past the last reply of " +
                  options.transcript.string() + " (" + std::to_string(entries_.size()) + " replies, from 0)");
    }
    next_ = static_cast<std::size_t>(options.start);
  }

 protected:
  void DoComplete(const Conversation& conversation, const StopCondition&, LlmReply* reply) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::size_t k = next_++;
    if (k >= entries_.size()) {
      reply->status = LlmStatus::kNotRecorded;
      reply->error = "replay: " + options_.transcript.string() + " records " + std::to_string(entries_.size()) +
                     " replies, and this is request " + std::to_string(k + 1 - static_cast<std::size_t>(options_.start)) + " (its last message: '" +
                     Shorten(conversation.back().content) + "')";
      return;
    }
    const TranscriptEntry& e = entries_[k];
    if (options_.match == Match::kExact && !e.messages.empty()) {
      if (e.messages.size() != conversation.size()) {
        reply->status = LlmStatus::kNotRecorded;
        reply->error = "replay: request " + std::to_string(k + 1) + " has " + std::to_string(conversation.size()) +
                       " messages, the recorded one " + std::to_string(e.messages.size());
        return;
      }
      for (std::size_t i = 0; i < conversation.size(); ++i) {
        if (e.messages[i].role != conversation[i].role || e.messages[i].content != conversation[i].content) {
          reply->status = LlmStatus::kNotRecorded;
          reply->error = "replay: request " + std::to_string(k + 1) + " differs from the recorded one at message " +
                         std::to_string(i + 1) + " (" + conversation[i].role + "): recorded '" +
                         Shorten(e.messages[i].content) + "', now '" + Shorten(conversation[i].content) + "'";
          return;
        }
      }
    }
    *reply = e.reply;
    if (reply->model.empty()) reply->model = "replay";
  }

 private:
  ReplayOptions options_;
  std::vector<TranscriptEntry> entries_;
  std::mutex mutex_;
  std::size_t next_ = 0;
};

}  // namespace
}  // namespace mops::llm

MOPS_PLUGIN(mops::LlmBackend, "replay", "Answers from a recorded transcript (offline, reproducible)",
            mops::llm::Replay, mops::llm::ReplayOptions)
