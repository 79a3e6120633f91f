// The LLM backends: `openai` against a real HTTP server on 127.0.0.1 (started here), `replay`
// from transcripts, and a recorded openai run replayed to identical results.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>

#include "mops/llm_backend.hpp"
#include "mops/run_record.hpp"
#include "mops/transcript.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

using testing::BuiltinRegistry;
using testing::TempDir;

constexpr const char* kKey = "sk-test-0123456789abcdef";

class FakeServer {
 public:
  FakeServer() {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], 1);
      close(out[0]);
      execl("/usr/bin/python3", "python3", MOPS_SOURCE_DIR "/tests/fixtures/fake_openai_server.py", nullptr);
      _exit(127);
    }
    close(out[1]);
    std::string line;
    char c;
    while (read(out[0], &c, 1) == 1 && c != '\n') line += c;
    close(out[0]);
    port_ = std::atoi(line.c_str());
  }
  ~FakeServer() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/v1"; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

class OpenAi : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { server_ = new FakeServer(); }
  static void TearDownTestSuite() { delete server_; }
  void SetUp() override {
    ASSERT_GT(server_->port(), 0) << "the fake server did not start";
    setenv("MOPS_TEST_OPENAI_KEY", kKey, 1);
  }

  PluginPtr<LlmBackend> Make(const std::string& model, const std::string& extra = "") {
    const ConfigNode options = ParseYaml("base_url: " + server_->url() + "\nmodel: " + model +
                                             "\ntimeout_s: 1\nbackoff_initial_s: 0.05\nmax_retries: 2\n"
                                             "api_key_env: MOPS_TEST_OPENAI_KEY\nseed: 7\n" + extra,
                                         "test");
    return BuiltinRegistry().Create<LlmBackend>("openai", &options, OptionsContext{});
  }

  static Conversation Hello() { return {{"system", "You write programs.", {}}, {"user", "hello", {}}}; }

  static std::string LastRequest() {
    // The server answers any GET with the last request it saw.
    PluginPtr<LlmBackend> unused;
    const std::string cmd = "/usr/bin/python3 -c \"import urllib.request;print(urllib.request.urlopen('http://127.0.0.1:" +
                            std::to_string(server_->port()) + "/last').read().decode())\"";
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    char buffer[4096];
    while (std::size_t n = fread(buffer, 1, sizeof buffer, p)) out.append(buffer, n);
    pclose(p);
    return out;
  }

  static FakeServer* server_;
};
FakeServer* OpenAi::server_ = nullptr;

TEST_F(OpenAi, NormalReply) {
  const LlmReply r = Make("echo")->Complete(Hello());
  ASSERT_EQ(r.status, LlmStatus::kOk) << r.error;
  EXPECT_EQ(r.text, "echo: hello");
  EXPECT_EQ(r.model, "echo");
  EXPECT_EQ(r.usage.prompt_tokens, 5);
  EXPECT_EQ(r.usage.completion_tokens, 7);
  const std::string last = LastRequest();
  EXPECT_NE(last.find("\"path\": \"/v1/chat/completions\""), std::string::npos) << last;
  EXPECT_NE(last.find("\"temperature\": 0.0"), std::string::npos) << last;
  EXPECT_NE(last.find("\"seed\": 7"), std::string::npos) << last;
  EXPECT_NE(last.find(std::string("Bearer ") + kKey), std::string::npos) << last;
}

TEST_F(OpenAi, RetriesAfter429HonouringRetryAfter) {
  const auto start = std::chrono::steady_clock::now();
  const LlmReply r = Make("ratelimit-once")->Complete(Hello());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, LlmStatus::kOk) << r.error;
  EXPECT_GE(seconds, 0.9);  // Retry-After: 1, not the 0.05 s backoff
}

TEST_F(OpenAi, RetriesAfter5xxThenGivesUp) {
  LlmReply r = Make("error500-once")->Complete(Hello());
  EXPECT_EQ(r.status, LlmStatus::kOk) << r.error;
  r = Make("always500")->Complete(Hello());
  EXPECT_EQ(r.status, LlmStatus::kServerError);
  EXPECT_NE(r.error.find("HTTP 500 from " + server_->url() + "/chat/completions: broken (gave up after 3 attempts)"),
            std::string::npos)
      << r.error;
}

TEST_F(OpenAi, MalformedJsonEmptyReplyAndTimeout) {
  LlmReply r = Make("malformed")->Complete(Hello());
  EXPECT_EQ(r.status, LlmStatus::kServerError);
  EXPECT_NE(r.error.find("malformed JSON from"), std::string::npos) << r.error;
  r = Make("empty")->Complete(Hello());
  EXPECT_EQ(r.status, LlmStatus::kEmptyReply) << r.error;
  const auto start = std::chrono::steady_clock::now();
  r = Make("slow")->Complete(Hello());
  EXPECT_EQ(r.status, LlmStatus::kTimeout) << r.error;
  EXPECT_NE(r.error.find("within timeout_s = 1 s"), std::string::npos) << r.error;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.5);
}

TEST_F(OpenAi, UnauthorizedShowsTheServersMessageWithoutTheKey) {
  const LlmReply r = Make("unauthorized")->Complete(Hello());
  EXPECT_EQ(r.status, LlmStatus::kServerError);
  EXPECT_NE(r.error.find("HTTP 401"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("Incorrect API key provided: [redacted]"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("$MOPS_TEST_OPENAI_KEY"), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find(kKey), std::string::npos) << r.error;
}

// Hostile servers: an absurd Retry-After is capped by backoff_max_s, invalid UTF-8 is replaced (and
// recorded), a reply that echoes the key is redacted before anything keeps it, an oversized reply
// is refused without being stored.
TEST_F(OpenAi, HostileRepliesAreBounded) {
  const auto start = std::chrono::steady_clock::now();
  LlmReply r = Make("ratelimit-forever", "backoff_max_s: 0.2\n")->Complete({{"user", "hi", {}}});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, LlmStatus::kRateLimited);
  EXPECT_LT(seconds, 5.0) << "Retry-After: 100000 must be capped by backoff_max_s";

  r = Make("bad-utf8")->Complete({{"user", "hi", {}}});
  ASSERT_EQ(r.status, LlmStatus::kOk) << r.error;
  EXPECT_TRUE(r.invalid_utf8_replaced);
  EXPECT_EQ(r.text, "caf\xEF\xBF\xBD \xEF\xBF\xBD\xEF\xBF\xBD ok");
  bool replaced = true;
  EXPECT_EQ(ToValidUtf8(r.text, &replaced), r.text);
  EXPECT_FALSE(replaced);
  testing::TempDir dir;
  {
    TranscriptWriter w(dir.path() / "t.jsonl");
    w.Append({{"user", "hi \xff", {}}}, r, "openai");
  }
  const std::vector<TranscriptEntry> back = ReadTranscript(dir.path() / "t.jsonl");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].reply.text, r.text);

  r = Make("echo-key")->Complete({{"user", "hi", {}}});
  ASSERT_EQ(r.status, LlmStatus::kOk) << r.error;
  EXPECT_EQ(r.text.find(kKey), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("[redacted]"), std::string::npos) << r.text;

  r = Make("huge")->Complete({{"user", "hi", {}}});
  EXPECT_EQ(r.status, LlmStatus::kServerError);
  EXPECT_NE(r.error.find("exceeds max_reply_bytes"), std::string::npos) << r.error;
  EXPECT_TRUE(r.text.empty());
}

TEST_F(OpenAi, UnreachableServer) {
  const ConfigNode options =
      ParseYaml("base_url: http://127.0.0.1:1/v1\nmax_retries: 1\nbackoff_initial_s: 0.01\n", "test");
  const LlmReply r = BuiltinRegistry().Create<LlmBackend>("openai", &options, OptionsContext{})->Complete(Hello());
  EXPECT_EQ(r.status, LlmStatus::kServerError);
  EXPECT_NE(r.error.find("cannot reach http://127.0.0.1:1/v1/chat/completions"), std::string::npos) << r.error;
}

TEST_F(OpenAi, SendsImagesToVisionModels) {
  Conversation c = Hello();
  c.back().images.push_back(ImageContent{"image/png", "iVBORw0KGgo="});
  ASSERT_EQ(Make("echo")->Complete(c).status, LlmStatus::kOk);
  const std::string last = LastRequest();
  EXPECT_NE(last.find("data:image/png;base64,iVBORw0KGgo="), std::string::npos) << last;
  ASSERT_EQ(Make("echo", "send_images: false\n")->Complete(c).status, LlmStatus::kOk);
  EXPECT_EQ(LastRequest().find("image_url"), std::string::npos);
}

TEST_F(OpenAi, ARecordedRunReplaysIdentically) {
  TempDir dir;
  const auto transcript = dir.path() / "transcript.jsonl";
  std::vector<std::string> live;
  {
    TranscriptWriter writer(transcript);
    PluginPtr<LlmBackend> backend = Make("echo");
    Conversation c = Hello();
    for (int round = 0; round < 3; ++round) {
      const LlmReply r = backend->Complete(c);
      ASSERT_EQ(r.status, LlmStatus::kOk) << r.error;
      writer.Append(c, r, "openai");
      live.push_back(r.text);
      c.push_back({"assistant", r.text, {}});
      c.push_back({"user", "feedback " + std::to_string(round), {}});
    }
  }
  EXPECT_EQ(ReadFile(transcript).find(kKey), std::string::npos) << "the API key leaked into the transcript";
  const ConfigNode options = ParseYaml("transcript: " + transcript.string() + "\nmatch: exact\n", "test");
  PluginPtr<LlmBackend> replay = BuiltinRegistry().Create<LlmBackend>("replay", &options, OptionsContext{});
  Conversation c = Hello();
  for (int round = 0; round < 3; ++round) {
    const LlmReply r = replay->Complete(c);
    ASSERT_EQ(r.status, LlmStatus::kOk) << r.error;
    EXPECT_EQ(r.text, live[round]);
    c.push_back({"assistant", r.text, {}});
    c.push_back({"user", "feedback " + std::to_string(round), {}});
  }
  const LlmReply extra = replay->Complete(c);
  EXPECT_EQ(extra.status, LlmStatus::kNotRecorded);
  EXPECT_NE(extra.error.find("records 3 replies, and this is request 4"), std::string::npos) << extra.error;
}

// Hostile transcripts: a directory, a YAML file without a list of texts, invalid UTF-8 in a JSONL
// line: each a ConfigError or PluginError naming the file, never a crash.
TEST(Replay, BrokenTranscriptsAreNamedErrors) {
  testing::TempDir dir;
  dir.Write("d.yaml/inner", "x");
  dir.Write("map.yaml", "replies: {a: 1}\n");
  dir.Write("none.yaml", "other: 1\n");
  dir.Write("texts.yaml", "replies: [[1, 2]]\n");
  dir.Write("bad.jsonl", "{\"index\": 0, \"reply\": \"\xff\xfe\"}\n");
  for (const char* f : {"d.yaml", "map.yaml", "none.yaml", "texts.yaml", "bad.jsonl"}) {
    const ConfigNode options = ParseYaml("transcript: " + (dir.path() / f).string() + "\n", "t.yaml");
    try {
      BuiltinRegistry().Create<LlmBackend>("replay", &options, OptionsContext{"llm.options", "llm/replay", {}});
      ADD_FAILURE() << f << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
  }
}

TEST(Replay, YamlRepliesAndMismatches) {
  TempDir dir;
  dir.Write("configs/llm/r.yaml", "plugin: replay\noptions:\n  transcript: ../../t/replies.yaml\n");
  dir.Write("t/replies.yaml", "replies:\n  - |\n    first\n  - second\n");
  const ConfigNode preset = LoadYamlFile(dir.path() / "configs/llm/r.yaml");
  PluginPtr<LlmBackend> replay =
      BuiltinRegistry().Create<LlmBackend>("replay", preset.Find("options"), OptionsContext{});
  const Conversation c = {{"user", "x", {}}};
  EXPECT_EQ(replay->Complete(c).text, "first\n");  // the path was taken relative to the preset file
  EXPECT_EQ(replay->Complete(c).text, "second");
  EXPECT_EQ(replay->Complete(c).status, LlmStatus::kNotRecorded);

  // start: the first request gets a later reply (an ablation that fixes the plan at it).
  const std::string replies = (dir.path() / "t/replies.yaml").string();
  const ConfigNode from_second = ParseYaml("transcript: " + replies + "\nstart: 1\n", "test");
  PluginPtr<LlmBackend> later = BuiltinRegistry().Create<LlmBackend>("replay", &from_second, OptionsContext{});
  EXPECT_EQ(later->Complete(c).text, "second");
  EXPECT_EQ(later->Complete(c).status, LlmStatus::kNotRecorded);
  const ConfigNode past = ParseYaml("transcript: " + replies + "\nstart: 2\n", "test");
  try {
    BuiltinRegistry().Create<LlmBackend>("replay", &past, OptionsContext{});
    ADD_FAILURE() << "start past the last reply was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("start 2 is past the last reply"), std::string::npos) << e.what();
  }

  dir.Write("t/bad.yaml", "answers: []\n");
  const ConfigNode bad = ParseYaml("transcript: " + (dir.path() / "t/bad.yaml").string() + "\n", "test");
  EXPECT_THROW(BuiltinRegistry().Create<LlmBackend>("replay", &bad, OptionsContext{}), ConfigError);

  TranscriptWriter(dir.path() / "t.jsonl").Append({{"user", "recorded question", {}}}, LlmReply{LlmStatus::kOk, "a", "m", {}, 0, ""},
                                                  "openai");
  const ConfigNode exact = ParseYaml("transcript: " + (dir.path() / "t.jsonl").string() + "\nmatch: exact\n", "test");
  const LlmReply r = BuiltinRegistry().Create<LlmBackend>("replay", &exact, OptionsContext{})->Complete({{"user", "another question", {}}});
  EXPECT_EQ(r.status, LlmStatus::kNotRecorded);
  EXPECT_NE(r.error.find("differs from the recorded one at message 1 (user): recorded 'recorded question', now "
                         "'another question'"),
            std::string::npos)
      << r.error;
}

}  // namespace
}  // namespace mops
