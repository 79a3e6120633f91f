// The host's side of the worker protocol, parsed as hostile input: the LLM's program runs in the
// worker's interpreter and can write to the socket itself, so every byte of a reply is the
// program's. Frames, JSON, parameter trees and plans are checked against hard limits here, and every
// violation is a ProgramError naming the limit; nothing a worker sends can crash, hang or exhaust
// the host. Internal (not installed); tests/fuzz/ drives it directly.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "mops/program.hpp"

namespace mops::protocol {

using json = nlohmann::ordered_json;

/// One reply frame: a 4-byte little-endian length, then that many bytes. Feed() what recv() gave;
/// a frame longer than `max_bytes`, or bytes after the frame (a second frame in one read: the
/// protocol is one reply per request), is an error.
class FrameReader {
 public:
  enum class State { kNeedMore, kComplete, kTooLarge, kExtraBytes };
  explicit FrameReader(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  State Feed(const char* data, std::size_t size);
  /// The frame's body once kComplete (moved out).
  std::string TakeBody() { return std::move(body_); }
  std::uint32_t length() const { return length_; }

 private:
  std::size_t max_bytes_;
  std::string header_, body_;
  std::uint32_t length_ = 0;
  bool have_length_ = false;
  State state_ = State::kNeedMore;
};

/// `text` cut to `max_bytes` (at a UTF-8 boundary) with the number of bytes cut said at the end.
std::string Capped(std::string_view text, std::size_t max_bytes);

/// Parses a JSON reply (objects nested at most `limits.max_depth`) and checks its status; a failed
/// call's error comes back as the ProgramError it describes (message capped at
/// limits.max_message_bytes). `what` names the call in messages.
ProgramError ParseReply(const std::string& body, const std::string& what, const ProgramLimits& limits, json* reply);

/// Reads a gen_initial_guess (`domain` false) or gen_domain reply into `p`: names, x0 or the box,
/// and the parameter tree, each checked — sizes agree, at most limits.max_parameters, finite, the
/// tree well formed (known node types, depth at most limits.max_depth, shapes non-negative, one
/// leaf per name).
ProgramError ReadParameters(const json& reply, bool domain, const ProgramLimits& limits, const std::string& what,
                            ProgramParameters* p);

/// Decodes a binary plan reply (written by the prelude's _encode_plan) into `result`: at most
/// limits.max_actions actions and 64 parameters each, output capped at limits.output_bytes. False
/// with `why` set when the bytes are not a plan within those limits.
bool DecodePlan(const std::string& raw, const ProgramLimits& limits, PlanResult* result, std::string* why);

/// The program's structure of `x` for a tree ReadParameters accepted, as JSON text.
std::string ParamsToJson(const json& tree, const std::vector<double>& x);

}  // namespace mops::protocol
