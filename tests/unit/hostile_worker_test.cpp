// A compromised worker: the LLM's program reaches the prelude's internals (its functions' globals)
// and speaks the worker protocol itself. Whatever it sends, the host does not crash, hang or run out
// of memory: each case ends in a ProgramError naming what was wrong, and the next call gets a fresh
// worker.
#include <gtest/gtest.h>

#include <string>

#include "../../framework/program/protocol.hpp"
#include "mops/program.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

// Program text that grabs the prelude's globals (g) and its socket writer (send, send_bytes).
const char* kGrab = R"(
g = Action.__init__.__globals__
send = g["_send"]
send_bytes = g["_send_bytes"]
os = g["_os"]
st = g["_struct"]
)";

std::unique_ptr<Program> Load(const std::string& code, ProgramLimits limits = {}) {
  ProgramSpec spec;
  spec.code = std::string(kGrab) + code;
  spec.state.class_name = "DrawState";
  spec.limits = limits;
  Program::LoadResult r = Program::Load(spec);
  EXPECT_FALSE(r.error) << r.error.message;
  return std::move(r.program);
}

const char* kPlainGuess = R"(
def gen_plan(state, x):
    return [Action("draw_line", [x, 0.1, 0.2, 0.2])]
)";

// After a hostile call, a well-behaved one on the same program still works (a fresh worker).
void ExpectRecovers(Program& program) {
  const PlanResult ok = program.Plan({0.25}, ParamPassing::kPositional);
  EXPECT_FALSE(ok.error) << ok.error.message;
}

struct ForgedGuess {
  const char* name;
  const char* guess_body;  // Python: the body of gen_initial_guess (sends a forged reply first)
  const char* expected;    // in the error message
};

class HostileWorker : public ::testing::TestWithParam<ForgedGuess> {};

TEST_P(HostileWorker, ForgedParameterRepliesAreRejected) {
  const ForgedGuess& c = GetParam();
  auto program = Load(std::string(kPlainGuess) + "\ndef gen_initial_guess(initial):\n" + c.guess_body +
                      "\n    return {\"x\": 0.25}\n");
  ASSERT_NE(program, nullptr);
  const ProgramParameters p = program->InitialGuess();
  ASSERT_TRUE(p.error) << c.name;
  // The forged frame and the prelude's real reply may arrive in one read: then the host refuses the
  // second frame before looking at the first. Either way the worker's reply is rejected.
  const bool specific = p.error.message.find(c.expected) != std::string::npos;
  const bool doubled = p.error.message.find("more than one reply") != std::string::npos;
  EXPECT_TRUE(specific || doubled) << c.name << ": " << p.error.message.substr(0, 300);
  EXPECT_LT(p.error.message.size(), 5000u);
  // The next call of the same program starts a fresh worker and works.
  const ProgramParameters again = program->InitialGuess();
  EXPECT_TRUE(again.error || again.x0.size() == 1);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, HostileWorker,
    ::testing::Values(
        ForgedGuess{"x0_longer_than_names",
                    "    send({'ok': True, 'tree': {'t': 'dict', 'keys': ['x'], 'items': [{'t': 'num'}]}, "
                    "'x0': [1.0, 2.0, 3.0], 'names': ['x']})",
                    "x0 has 3 values for 1 names"},
        ForgedGuess{"deep_tree",
                    "    send_bytes(b'{\"ok\":true,\"names\":[],\"x0\":[],\"tree\":' + b'[' * 200000 + b']' * 200000 + b'}')",
                    "nested deeper than 64"},
        ForgedGuess{"negative_shape",
                    "    send({'ok': True, 'tree': {'t': 'array', 'shape': [-5, 1000000]}, 'x0': [], 'names': []})",
                    "negative or non-integer size"},
        ForgedGuess{"huge_shape",
                    "    send({'ok': True, 'tree': {'t': 'array', 'shape': [100000, 100000]}, 'x0': [], 'names': []})",
                    "more than 1000 values"},
        ForgedGuess{"leaves_do_not_match_names",
                    "    send({'ok': True, 'tree': {'t': 'list', 'items': [{'t': 'num'}, {'t': 'num'}]}, 'x0': [1.0], "
                    "'names': ['a']})",
                    "the parameter tree has 2 values for 1 names"},
        ForgedGuess{"unknown_node",
                    "    send({'ok': True, 'tree': {'t': 'pickle'}, 'x0': [], 'names': []})",
                    "unknown tree node type"},
        ForgedGuess{"two_frames_in_one_write",
                    "    msg = g['_json'].dumps({'ok': True}).encode()\n"
                    "    os.write(g['_REPLY_FD'], (st.pack('<I', len(msg)) + msg) * 2)",
                    "more than one reply"},
        ForgedGuess{"a_3_gb_reply",
                    "    os.write(g['_REPLY_FD'], st.pack('<I', 3000000000))",
                    "exceeds the limit"},
        ForgedGuess{"not_json",
                    "    send_bytes(b'\\xff\\xfe not json')",
                    "not valid JSON"},
        ForgedGuess{"too_many_parameters",
                    "    send({'ok': True, 'tree': {'t': 'array', 'shape': [100000]}, 'x0': [0.0] * 100000, "
                    "'names': ['p'] * 100000})",
                    "at most 1000 are allowed"}),
    [](const ::testing::TestParamInfo<ForgedGuess>& info) { return info.param.name; });

TEST(HostileWorkerPlans, APatchedFlattenIsCaught) {
  auto program = Load(std::string(kPlainGuess) + R"(
def gen_initial_guess(initial):
    g["_flatten"] = lambda value, name, flat, names: {"t": "list", "items": [{"t": "num"}] * 7}
    return {"x": 0.25}
)");
  ASSERT_NE(program, nullptr);
  const ProgramParameters p = program->InitialGuess();
  ASSERT_TRUE(p.error);
  EXPECT_EQ(p.error.kind, ProgramErrorKind::kProtocol) << p.error.message;
}

TEST(HostileWorkerPlans, APlanWrittenToTheSocketDesynchronisesNothing) {
  // The program writes a plan frame itself, then returns another plan: either the host sees both
  // frames at once (an error), or the forged one is taken as the program's plan (as if returned)
  // and the real reply, arriving unasked, makes the next call fail and the worker be replaced.
  auto program = Load(std::string(kPlainGuess) + R"(
def gen_initial_guess(initial):
    return {"x": 0.25}

def gen_plan(state, x):
    send_bytes(g["_encode_plan"]([("draw_line", [0.3, 0.3, 0.4, 0.4], True)], "", False))
    return [Action("draw_line", [x, 0.1, 0.2, 0.2])]
)");
  ASSERT_NE(program, nullptr);
  ASSERT_FALSE(program->InitialGuess().error);
  for (int k = 0; k < 4; ++k) {
    const PlanResult r = program->Plan({0.25}, ParamPassing::kPositional);
    if (r.error) {
      EXPECT_EQ(r.error.kind, ProgramErrorKind::kProtocol) << r.error.message;
    } else {
      ASSERT_EQ(r.actions.size(), 1u);
    }
  }
}

TEST(HostileWorkerPlans, SizesAreCappedByTheHost) {
  auto program = Load(R"(
def gen_plan(state):
    return [Action("draw_line", [0.1, 0.1, 0.2, 0.2])] * 10001
)");
  ASSERT_NE(program, nullptr);
  PlanResult r = program->Plan({}, ParamPassing::kNone);
  ASSERT_TRUE(r.error);
  EXPECT_NE(r.error.message.find("the plan has 10001 actions; at most 10000"), std::string::npos) << r.error.message;

  // The print cap lives in the host too: a plan reply written by the program itself with 1 MB of
  // "output" is cut to run.program_output_bytes (64 kB) by the host.
  auto loud = Load(R"(
def gen_plan(state):
    send_bytes(g["_encode_plan"]([], "x" * 1000000, False))
    return []
)");
  ASSERT_NE(loud, nullptr);
  r = loud->Plan({}, ParamPassing::kNone);
  if (!r.error) {
    EXPECT_LE(r.output.size(), 65536u + 64);
    EXPECT_TRUE(r.output_truncated);
  } else {
    EXPECT_NE(r.error.message.find("more than one reply"), std::string::npos) << r.error.message;
  }
  PlanResult direct;
  std::string why;
  const std::string big = std::string("A\0\0\0\0", 5) + std::string("\x40\x42\x0f\0\0", 5) + std::string(1000000, 'x');
  ASSERT_TRUE(protocol::DecodePlan(big, ProgramLimits{}, &direct, &why)) << why;
  EXPECT_LE(direct.output.size(), 65536u + 64);
  EXPECT_TRUE(direct.output_truncated);
}

TEST(HostileWorkerPlans, ASyntaxErrorOnAHugeLineIsCapped) {
  ProgramSpec spec;
  spec.code = "x = (" + std::string(200000, '1') + "\n";
  spec.state.class_name = "DrawState";
  const Program::LoadResult r = Program::Load(spec);
  ASSERT_TRUE(r.error);
  EXPECT_LT(r.error.message.size(), 5000u) << r.error.message.substr(0, 200);
}

TEST(Protocol, FrameReaderRefusesOversizedAndDoubleFrames) {
  protocol::FrameReader big(100);
  const char huge[4] = {'\xff', '\xff', '\xff', '\x7f'};
  EXPECT_EQ(big.Feed(huge, 4), protocol::FrameReader::State::kTooLarge);
  protocol::FrameReader two(100);
  const std::string frames = std::string("\x02\0\0\0ok", 6) + std::string("\x02\0\0\0ok", 6);
  EXPECT_EQ(two.Feed(frames.data(), frames.size()), protocol::FrameReader::State::kExtraBytes);
  protocol::FrameReader split(100);
  EXPECT_EQ(split.Feed("\x02\0", 2), protocol::FrameReader::State::kNeedMore);
  EXPECT_EQ(split.Feed("\0\0o", 3), protocol::FrameReader::State::kNeedMore);
  EXPECT_EQ(split.Feed("k", 1), protocol::FrameReader::State::kComplete);
  EXPECT_EQ(split.TakeBody(), "ok");
  EXPECT_EQ(protocol::Capped(std::string(10, 'a'), 4), "aaaa… [6 more bytes cut]");
}

TEST(Protocol, RepliesAndTreesAreCheckedWithoutRecursion) {
  ProgramLimits limits;
  protocol::json reply;
  const std::string deep = "{\"ok\":true,\"tree\":" + std::string(200000, '[') + std::string(200000, ']') + "}";
  ProgramError e = protocol::ParseReply(deep, "call", limits, &reply);
  EXPECT_NE(e.message.find("nested deeper than 64"), std::string::npos) << e.message;
  // A tree 100 000 levels deep built by hand (not parsed) is refused by depth, iteratively.
  protocol::json tree = {{"t", "num"}};
  for (int k = 0; k < 100000; ++k) tree = {{"t", "list"}, {"items", protocol::json::array({std::move(tree)})}};
  protocol::json guess = {{"names", {"a"}}, {"x0", {1.0}}, {"tree", std::move(tree)}};
  ProgramParameters p;
  e = protocol::ReadParameters(guess, false, limits, "call", &p);
  EXPECT_NE(e.message.find("nested deeper than 64"), std::string::npos) << e.message;
  guess.clear();
  // An error reply's message is capped, its kind and line are checked.
  const std::string failed = "{\"ok\":false,\"kind\":7,\"line\":\"x\",\"message\":\"" + std::string(100000, 'm') + "\"}";
  e = protocol::ParseReply(failed, "call", limits, &reply);
  EXPECT_EQ(e.kind, ProgramErrorKind::kProtocol);
  EXPECT_EQ(e.line, 0);
  EXPECT_LT(e.message.size(), 4200u);
  // A plan whose action count the bytes cannot hold is malformed, not a 4 GB reservation.
  PlanResult plan;
  std::string why;
  const std::string lie = std::string("A") + std::string("\x10\x27\0\0", 4);  // 10000 actions, no bytes
  EXPECT_FALSE(protocol::DecodePlan(lie, limits, &plan, &why));
  EXPECT_NE(why.find("malformed"), std::string::npos) << why;
}

}  // namespace
}  // namespace mops
