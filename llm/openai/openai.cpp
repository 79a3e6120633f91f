// openai: chat completions over libcurl against any OpenAI-compatible server (OpenAI, vLLM,
// Ollama, llama.cpp). The API key is read from the environment variable the config names and is
// never written anywhere: not in logs, transcripts, run directories or error messages.
#include <curl/curl.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <thread>

#include "mops/llm_backend.hpp"
#include "mops/log.hpp"
#include "response.hpp"

namespace mops::llm {
namespace {

using json = nlohmann::json;

struct OpenAiOptions {
  std::string base_url = "https://api.openai.com/v1";
  std::string base_url_env;
  std::string model = "gpt-4o-mini";
  double temperature = 0.0;
  std::optional<std::int64_t> seed;
  std::optional<std::int64_t> max_tokens;
  std::string api_key_env = "OPENAI_API_KEY";
  double connect_timeout_s = 10;
  double timeout_s = 120;
  int max_retries = 5;
  double backoff_initial_s = 2.0;
  double backoff_max_s = 60.0;
  bool send_images = true;
  std::int64_t max_reply_bytes = 4 << 20;

  static void Declare(OptionsDeclaration<OpenAiOptions>& d) {
    d.Add("base_url", &OpenAiOptions::base_url, "Server root; requests go to <base_url>/chat/completions.");
    d.Add("base_url_env", &OpenAiOptions::base_url_env,
          "Environment variable that, when set and not empty, replaces base_url (e.g. MOPS_LLM_BASE_URL; \"\": none).");
    d.Add("model", &OpenAiOptions::model, "Model name (the paper: gpt-4o-mini-2024-07-18).");
    d.Add("temperature", &OpenAiOptions::temperature, "Sampling temperature.").InRange(0, 2);
    d.Add("seed", &OpenAiOptions::seed, "Sampling seed sent to the server (null: none).");
    d.Add("max_tokens", &OpenAiOptions::max_tokens, "Reply length limit (null: the server's).");
    d.Add("api_key_env", &OpenAiOptions::api_key_env,
          "Environment variable holding the API key (unset or empty: no Authorization header).");
    d.Add("connect_timeout_s", &OpenAiOptions::connect_timeout_s, "Time to connect.").Above(0);
    d.Add("timeout_s", &OpenAiOptions::timeout_s, "Time for a whole request.").Above(0);
    d.Add("max_retries", &OpenAiOptions::max_retries, "Retries after 429, 5xx or a failed connection.").InRange(0, 100);
    d.Add("backoff_initial_s", &OpenAiOptions::backoff_initial_s,
          "First wait before a retry (doubled each time) unless the server sends Retry-After.")
        .AtLeast(0);
    d.Add("backoff_max_s", &OpenAiOptions::backoff_max_s, "Longest wait between retries.").AtLeast(0);
    d.Add("send_images", &OpenAiOptions::send_images, "Send images of feedback messages (vision models).");
    d.Add("max_reply_bytes", &OpenAiOptions::max_reply_bytes,
          "Longest HTTP reply body accepted; a longer one ends the request with an error (nothing of it is kept).")
        .InRange(1024, 1 << 30);
  }
};

// The reply body, up to a size: a larger body ends the transfer (CURLE_WRITE_ERROR).
struct Body {
  std::string text;
  std::size_t max_bytes = 0;
  bool too_large = false;
};

std::size_t OnBody(char* data, std::size_t size, std::size_t n, void* user) {
  auto* body = static_cast<Body*>(user);
  if (body->text.size() + size * n > body->max_bytes) {
    body->too_large = true;
    return 0;
  }
  body->text.append(data, size * n);
  return size * n;
}

std::size_t OnHeader(char* data, std::size_t size, std::size_t n, void* user) {
  std::string line(data, size * n);
  auto* retry_after = static_cast<std::optional<double>*>(user);
  const std::string key = "retry-after:";
  std::string lower = line.substr(0, key.size());
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == key) {
    try {
      *retry_after = std::stod(line.substr(key.size()));
    } catch (...) {
      // an HTTP date: fall back to exponential backoff
    }
  }
  return size * n;
}

class OpenAi final : public LlmBackend {
 public:
  explicit OpenAi(const OpenAiOptions& options) : options_(options) {
    static std::once_flag once;
    std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
    if (!options_.base_url_env.empty()) {
      const char* url = std::getenv(options_.base_url_env.c_str());
      if (url != nullptr && *url != '\0') options_.base_url = url;
    }
    while (!options_.base_url.empty() && options_.base_url.back() == '/') options_.base_url.pop_back();
  }

 protected:
  void DoComplete(const Conversation& conversation, const StopCondition& stop, LlmReply* reply) override {
    const char* key_env = std::getenv(options_.api_key_env.c_str());
    const std::string key = key_env ? key_env : "";
    const std::string url = options_.base_url + "/chat/completions";
    const std::string body = RequestBody(conversation);
    double wait = options_.backoff_initial_s;
    for (int attempt = 0;; ++attempt) {
      std::string response;
      std::optional<double> retry_after;
      long code = 0;
      bool body_too_large = false;
      const CURLcode rc = Post(url, key, body, std::min(options_.timeout_s, stop.SecondsLeft()), &response, &retry_after,
                               &code, &body_too_large);
      if (body_too_large) {
        reply->status = LlmStatus::kServerError;
        reply->error = "the reply from " + url + " exceeds max_reply_bytes = " + std::to_string(options_.max_reply_bytes) +
                       " bytes; nothing of it was kept";
        return;
      }
      const bool retries_left = attempt < options_.max_retries;
      if (rc == CURLE_OPERATION_TIMEDOUT) {
        reply->status = LlmStatus::kTimeout;
        reply->error = stop.StopRequested()
                           ? "no complete reply from " + url + " before the run's time limit"
                           : "no complete reply from " + url + " within timeout_s = " + Num(options_.timeout_s) + " s";
        return;
      }
      if (rc != CURLE_OK) {
        reply->status = LlmStatus::kServerError;
        reply->error = "cannot reach " + url + ": " + curl_easy_strerror(rc);
        if (!retries_left) return;
        if (!Sleep(wait, std::nullopt, reply->error, attempt, stop)) return;
        wait = std::min(wait * 2, options_.backoff_max_s);
        continue;
      }
      if (code == 429 || code >= 500) {
        reply->status = code == 429 ? LlmStatus::kRateLimited : LlmStatus::kServerError;
        reply->error = "HTTP " + std::to_string(code) + " from " + url + ": " + ServerMessage(response, key);
        if (!retries_left) {
          reply->error += " (gave up after " + std::to_string(attempt + 1) + " attempts)";
          return;
        }
        if (!Sleep(wait, retry_after, reply->error, attempt, stop)) return;
        wait = std::min(wait * 2, options_.backoff_max_s);
        continue;
      }
      if (code != 200) {
        reply->status = LlmStatus::kServerError;
        reply->error = "HTTP " + std::to_string(code) + " from " + url + ": " + ServerMessage(response, key);
        if (code == 401 || code == 403) reply->error += " (is $" + options_.api_key_env + " set to a valid key?)";
        return;
      }
      ParseChatCompletion(response, key, options_.base_url, options_.model, reply);
      return;
    }
  }

 private:
  static std::string Num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }

  std::string RequestBody(const Conversation& conversation) const {
    json messages = json::array();
    for (const ChatMessage& m : conversation) {
      if (m.images.empty() || !options_.send_images) {
        messages.push_back({{"role", m.role}, {"content", m.content}});
        continue;
      }
      json parts = json::array({{{"type", "text"}, {"text", m.content}}});
      for (const ImageContent& img : m.images) {
        parts.push_back({{"type", "image_url"},
                         {"image_url", {{"url", "data:" + img.mime_type + ";base64," + img.data_base64}}}});
      }
      messages.push_back({{"role", m.role}, {"content", parts}});
    }
    json body = {{"model", options_.model}, {"messages", messages}, {"temperature", options_.temperature}};
    if (options_.seed) body["seed"] = *options_.seed;
    if (options_.max_tokens) body["max_tokens"] = *options_.max_tokens;
    return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }

  CURLcode Post(const std::string& url, const std::string& key, const std::string& body, double timeout_s,
                std::string* response, std::optional<double>* retry_after, long* code, bool* too_large) const {
    CURL* curl = curl_easy_init();
    if (curl == nullptr) return CURLE_FAILED_INIT;
    curl_slist* headers = curl_slist_append(nullptr, "Content-Type: application/json");
    std::string auth;
    if (!key.empty()) {
      auth = "Authorization: Bearer " + key;
      headers = curl_slist_append(headers, auth.c_str());
    }
    curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
    curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body.c_str());
    curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE, static_cast<long>(body.size()));
    curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, OnBody);
    Body reply_body;
    reply_body.max_bytes = static_cast<std::size_t>(options_.max_reply_bytes);
    curl_easy_setopt(curl, CURLOPT_WRITEDATA, &reply_body);
    curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, OnHeader);
    curl_easy_setopt(curl, CURLOPT_HEADERDATA, retry_after);
    curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, static_cast<long>(options_.connect_timeout_s * 1000));
    curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, std::max(1L, static_cast<long>(timeout_s * 1000)));
    curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);  // thread-safe timeouts
    const CURLcode rc = curl_easy_perform(curl);
    *response = std::move(reply_body.text);
    *too_large = reply_body.too_large;
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, code);
    curl_slist_free_all(headers);
    curl_easy_cleanup(curl);
    auth.assign(auth.size(), '\0');
    return rc;
  }

  // Waits before a retry: the server's Retry-After, never more than backoff_max_s; false (and no
  // retry) when the stop condition fires first.
  bool Sleep(double wait, std::optional<double> retry_after, const std::string& why, int attempt,
             const StopCondition& stop) const {
    const double seconds = std::min(retry_after ? std::max(0.0, *retry_after) : wait, options_.backoff_max_s);
    if (seconds >= stop.SecondsLeft()) return false;
    LogWarning("openai: " + why + "; retry " + std::to_string(attempt + 1) + "/" +
               std::to_string(options_.max_retries) + " in " + Num(seconds) + " s");
    using Clock = std::chrono::steady_clock;
    const Clock::time_point until =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    while (Clock::now() < until) {
      if (stop.StopRequested()) return false;
      const Clock::duration left = until - Clock::now();
      std::this_thread::sleep_for(std::min<Clock::duration>(std::chrono::milliseconds(50), left));
    }
    return true;
  }

  OpenAiOptions options_;
};

}  // namespace
}  // namespace mops::llm

MOPS_PLUGIN(mops::LlmBackend, "openai", "Chat completions over libcurl (any OpenAI-compatible server)",
            mops::llm::OpenAi, mops::llm::OpenAiOptions)
