#include "response.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

namespace mops::llm {
namespace {

using json = nlohmann::json;

// A parse that refuses nesting deeper than a chat reply ever has (no recursion blow-ups).
json ParseShallow(const std::string& body) {
  return json::parse(body, [](int depth, json::parse_event_t, json&) {
    if (depth > 32) throw std::runtime_error("nested deeper than 32");
    return true;
  });
}

int Tokens(const json& usage, const char* key) {
  if (!usage.contains(key) || !usage[key].is_number_integer()) return 0;
  const std::int64_t v = usage[key].get<std::int64_t>();
  return static_cast<int>(std::clamp<std::int64_t>(v, 0, std::numeric_limits<int>::max()));
}

std::string Clean(std::string text, const std::string& key, std::size_t max = std::string::npos) {
  bool replaced = false;
  text = ToValidUtf8(Redact(std::move(text), key), &replaced);
  if (text.size() > max) text = ToValidUtf8(text.substr(0, max), &replaced);
  return text;
}

}  // namespace

std::string Redact(std::string text, const std::string& key) {
  if (key.size() >= 4) {
    for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
      text.replace(at, key.size(), "[redacted]");
    }
  }
  return text;
}

std::string ServerMessage(const std::string& body, const std::string& key) {
  try {
    bool replaced = false;
    const json j = ParseShallow(ToValidUtf8(body, &replaced));
    if (j.is_object() && j.contains("error")) {
      const json& e = j["error"];
      if (e.is_object() && e.contains("message") && e["message"].is_string()) {
        return Clean(e["message"].get<std::string>(), key, 300);
      }
      if (e.is_string()) return Clean(e.get<std::string>(), key, 300);
    }
  } catch (...) {
  }
  // Redact before cutting, so that a key split by the cut cannot survive.
  const std::string text = Clean(body, key, 300);
  return text.empty() ? std::string("(empty body)") : text;
}

void ParseChatCompletion(const std::string& body, const std::string& key, const std::string& base_url,
                         const std::string& default_model, LlmReply* reply) {
  // Invalid UTF-8 would make the whole reply unreadable: replace it first, and record that.
  bool replaced_in_body = false;
  const std::string text = ToValidUtf8(body, &replaced_in_body);
  json j;
  try {
    j = ParseShallow(text);
  } catch (const std::exception&) {
    reply->status = LlmStatus::kServerError;
    reply->error = "malformed JSON from " + base_url + ": '" + Clean(body, key, 200) + "'";
    return;
  }
  try {
    const json& message = j.at("choices").at(0).at("message");
    reply->model = j.contains("model") && j["model"].is_string() ? Clean(j["model"].get<std::string>(), key, 200)
                                                                  : default_model;
    if (j.contains("usage") && j["usage"].is_object()) {
      reply->usage.prompt_tokens = Tokens(j["usage"], "prompt_tokens");
      reply->usage.completion_tokens = Tokens(j["usage"], "completion_tokens");
    }
    const json& content = message.at("content");
    if (content.is_null() || (content.is_string() && content.get<std::string>().empty())) {
      reply->status = LlmStatus::kEmptyReply;
      reply->error = "the server answered without content" +
                     (message.contains("refusal") && message["refusal"].is_string()
                          ? " (refusal: " + Clean(message["refusal"].get<std::string>(), key, 500) + ")"
                          : std::string());
      return;
    }
    if (!content.is_string()) {
      reply->status = LlmStatus::kServerError;
      reply->error = "the server's choices[0].message.content is not a text";
      return;
    }
    bool replaced = false;
    reply->text = ToValidUtf8(Redact(content.get<std::string>(), key), &replaced);
    reply->invalid_utf8_replaced = replaced || replaced_in_body;
    reply->status = LlmStatus::kOk;
  } catch (const std::exception& e) {
    reply->status = LlmStatus::kServerError;
    reply->error = std::string("the server's reply has no choices[0].message.content (") + e.what() + ")";
  }
}

}  // namespace mops::llm
