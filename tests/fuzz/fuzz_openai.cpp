// libFuzzer harness: an OpenAI-compatible server's reply body (and error body), as any server, proxy
// or attacker could send it. The key must never survive into what is kept, and the text must be
// valid UTF-8.
#include <cstdint>
#include <string>

#include "../../llm/openai/response.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  const std::string key = "sk-fuzz-0123456789";
  mops::LlmReply reply;
  mops::llm::ParseChatCompletion(body, key, "http://fuzz", "model", &reply);
  const std::string message = mops::llm::ServerMessage(body, key);
  const std::string* kept_all[] = {&reply.text, &reply.error, &reply.model, &message};
  for (const std::string* kept : kept_all) {
    if (kept->find(key) != std::string::npos) __builtin_trap();
    bool replaced = false;
    if (mops::ToValidUtf8(*kept, &replaced) != *kept || replaced) __builtin_trap();
  }
  return 0;
}
