// libFuzzer harness: the worker→host protocol, as a compromised worker could write it. The first
// byte picks the reader: frames (fed in chunks), a JSON reply read as parameters (guess or domain)
// and mapped back, or a binary plan.
#include <cstdint>
#include <string>
#include <vector>

#include "../../framework/program/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string body(reinterpret_cast<const char*>(data) + 1, size - 1);
  mops::ProgramLimits limits;
  switch (data[0] % 3) {
    case 0: {
      mops::protocol::FrameReader reader(1 << 16);
      for (std::size_t at = 0; at < body.size();) {
        const std::size_t chunk = std::min<std::size_t>(1 + (static_cast<unsigned char>(body[at]) % 7), body.size() - at);
        if (reader.Feed(body.data() + at, chunk) != mops::protocol::FrameReader::State::kNeedMore) break;
        at += chunk;
      }
      break;
    }
    case 1: {
      mops::protocol::json reply;
      if (mops::protocol::ParseReply(body, "fuzz", limits, &reply)) break;
      for (bool domain : {false, true}) {
        mops::ProgramParameters p;
        if (mops::protocol::ReadParameters(reply, domain, limits, "fuzz", &p)) continue;
        (void)mops::protocol::ParamsToJson(reply["tree"], p.x0);
      }
      break;
    }
    default: {
      mops::PlanResult plan;
      std::string why;
      (void)mops::protocol::DecodePlan(body, limits, &plan, &why);
      break;
    }
  }
  return 0;
}
