#include "mops/transcript.hpp"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <fstream>

#include "mops/error.hpp"
#include "mops/run_record.hpp"

namespace mops {
namespace {

using json = nlohmann::json;

LlmStatus StatusFromText(const std::string& s) {
  for (LlmStatus st : {LlmStatus::kOk, LlmStatus::kEmptyReply, LlmStatus::kRateLimited, LlmStatus::kTimeout,
                       LlmStatus::kServerError, LlmStatus::kNotRecorded}) {
    if (ToString(st) == s) return st;
  }
  return LlmStatus::kNotSet;
}

}  // namespace

TranscriptWriter::TranscriptWriter(const std::filesystem::path& path) : path_(path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) next_index_ = static_cast<int>(ReadTranscript(path).size());
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) throw Error("cannot open the transcript " + path.string() + " for appending");
}

TranscriptWriter::~TranscriptWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

int TranscriptWriter::Append(const Conversation& messages, const LlmReply& reply, const std::string& backend) {
  json m = json::array();
  for (const ChatMessage& msg : messages) {
    json entry = {{"role", msg.role}, {"content", msg.content}};
    if (!msg.images.empty()) {
      json images = json::array();
      for (const ImageContent& img : msg.images) images.push_back({{"mime", img.mime_type}, {"base64_bytes", img.data_base64.size()}});
      entry["images"] = images;
    }
    m.push_back(entry);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const int index = next_index_++;
  json line = {{"index", index},
               {"time", IsoTimeUtc(std::chrono::system_clock::now())},
               {"backend", backend},
               {"messages", m},
               {"reply", reply.text},
               {"status", std::string(ToString(reply.status))},
               {"model", reply.model},
               {"usage", {{"prompt_tokens", reply.usage.prompt_tokens}, {"completion_tokens", reply.usage.completion_tokens}}},
               {"latency_s", reply.latency_s}};
  if (!reply.error.empty()) line["error"] = reply.error;
  if (reply.invalid_utf8_replaced) line["invalid_utf8_replaced"] = true;
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0) {
    throw Error("cannot append to the transcript " + path_.string());
  }
  fsync(fileno(file_));
  return index;
}

std::vector<TranscriptEntry> ReadTranscript(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read the transcript " + path.string());
  std::vector<TranscriptEntry> entries;
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const json j = json::parse(line);
      TranscriptEntry e;
      e.index = j.value("index", static_cast<int>(entries.size()));
      e.backend = j.value("backend", "");
      for (const json& m : j.at("messages")) e.messages.push_back(ChatMessage{m.at("role"), m.at("content"), {}});
      e.reply.text = j.value("reply", "");
      e.reply.status = StatusFromText(j.value("status", "ok"));
      e.reply.model = j.value("model", "");
      e.reply.error = j.value("error", "");
      if (j.contains("usage")) {
        e.reply.usage.prompt_tokens = j["usage"].value("prompt_tokens", 0);
        e.reply.usage.completion_tokens = j["usage"].value("completion_tokens", 0);
      }
      e.reply.latency_s = j.value("latency_s", 0.0);
      entries.push_back(std::move(e));
    } catch (const std::exception& ex) {
      throw Error(path.string() + ":" + std::to_string(line_number) + ": not a transcript entry (" + ex.what() + ")");
    }
  }
  return entries;
}

}  // namespace mops
