// Reading an OpenAI-compatible chat-completions reply, as hostile input: any body a server (or
// something in between) sends becomes an LlmReply status with a message, the API key never appears
// in what is kept, and invalid UTF-8 is replaced. Separate from the HTTP code so tests/fuzz/ can
// drive it directly.
#pragma once

#include <string>

#include "mops/llm_backend.hpp"

namespace mops::llm {

/// `text` with every occurrence of `key` (4 characters or more) replaced by "[redacted]".
std::string Redact(std::string text, const std::string& key);

/// The server's error message of an error body (its error.message, or the start of the body),
/// redacted and at most 300 bytes.
std::string ServerMessage(const std::string& body, const std::string& key);

/// Fills `reply` from a 200 reply's body: kOk with choices[0].message.content, kEmptyReply, or
/// kServerError naming what is missing; the text is redacted and valid UTF-8.
void ParseChatCompletion(const std::string& body, const std::string& key, const std::string& base_url,
                         const std::string& default_model, LlmReply* reply);

}  // namespace mops::llm
