// libFuzzer harness: transcripts (a run's transcript.jsonl read back for replay), and what the
// transcript writer does with any reply text.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "mops/error.hpp"
#include "mops/transcript.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    char pattern[] = "/tmp/mops-fuzz-transcript-XXXXXX";
    return std::string(mkdtemp(pattern));
  }();
  const std::string path = dir + "/t.jsonl";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)mops::ReadTranscript(path);
  } catch (const mops::Error&) {
  }
  // Whatever a reply holds, the writer records it and the reader reads it back.
  {
    std::remove((dir + "/w.jsonl").c_str());
    mops::TranscriptWriter writer(dir + "/w.jsonl");
    mops::LlmReply reply;
    reply.status = mops::LlmStatus::kOk;
    reply.text.assign(reinterpret_cast<const char*>(data), size);
    writer.Append({{"user", reply.text, {}}}, reply, "fuzz");
  }
  if (mops::ReadTranscript(dir + "/w.jsonl").size() != 1) __builtin_trap();
  return 0;
}
