// The program runtime: the recorded LLM programs of the reference release run unchanged, and
// hostile programs are stopped with a clear message while the host carries on.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <latch>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "mops/program.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ProgramState DrawState() {
  ProgramState s;
  s.class_name = "DrawState";
  return s;
}

// The push scene of the reference (§3.2): six blocks at their true initial poses.
ProgramState PushState() {
  ProgramState s;
  s.class_name = "PushState";
  const double blocks[6][6] = {{0.026043, 0.117022, 0.075, 0.069, 0.059, 0},
                               {-0.045289, 0.456866, 0.072, 0.075, 0.059, 0},
                               {-0.297169, 0.022941, 0.06, 0.06, 0.06, 0},
                               {0.102449, 0.445512, 0.05, 0.06, 0.05, 0},
                               {-0.217976, 0.295056, 0.09, 0.06, 0.059, 0},
                               {0.234793, 0.075521, 0.06, 0.06, 0.06, 0}};
  for (int i = 0; i < 6; ++i) {
    ProgramFrame f;
    f.name = "block" + std::to_string(i);
    f.x_pos = blocks[i][0];
    f.y_pos = blocks[i][1];
    f.z_pos = 0.7;
    f.size = {blocks[i][2], blocks[i][3], blocks[i][4], 0.0};
    f.color = {255, 0, 0};
    s.frames.push_back(f);
  }
  return s;
}

std::unique_ptr<Program> Load(const std::string& code, ProgramState state, std::vector<std::string> skills,
                              ProgramLimits limits = {}) {
  ProgramSpec spec{code, std::move(state), std::move(skills), limits, 1};
  Program::LoadResult r = Program::Load(spec);
  EXPECT_FALSE(r.error) << r.error.message;
  return std::move(r.program);
}

double Num(const ActionParam& p) { return std::get<double>(p); }

class RecordedPrograms : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* shared = std::getenv("MOPS_SHARED_DIR");
    dir_ = fs::path(shared ? shared : MOPS_SHARED_DIR) / "reference" / "llm-outputs";
    if (!fs::is_directory(dir_)) GTEST_SKIP() << "the reference's recorded programs are not at " << dir_;
  }
  std::string Code(const std::string& file) {
    const std::optional<std::string> code = ExtractCode(Slurp(dir_ / file));
    EXPECT_TRUE(code.has_value()) << file;
    return code.value_or("");
  }
  fs::path dir_;
};

TEST_F(RecordedPrograms, StarRunsUnchanged) {
  auto program = Load(Code("Star.txt"), DrawState(), {"draw_line"});
  ASSERT_TRUE(program);
  const ProgramParameters p = program->InitialGuess();
  ASSERT_FALSE(p.error) << p.error.message;
  ASSERT_EQ(p.x0.size(), 23u);
  EXPECT_EQ(p.names[0], "pos_x");
  EXPECT_EQ(p.names[3], "point_offsets[0][0]");
  EXPECT_EQ(p.names[22], "point_offsets[9][1]");
  EXPECT_DOUBLE_EQ(p.x0[2], 0.2);
  const PlanResult plan = program->Plan(p.x0, ParamPassing::kPositional);
  ASSERT_FALSE(plan.error) << plan.error.message;
  ASSERT_EQ(plan.actions.size(), 10u);
  for (const Action& a : plan.actions) {
    EXPECT_EQ(a.name, "draw_line");
    EXPECT_EQ(a.params.size(), 4u);
  }
  // Point 0 is the outer point at -90°, point 1 the inner one at -54°.
  EXPECT_NEAR(Num(plan.actions[0].params[0]), 0.32, 1e-12);
  EXPECT_NEAR(Num(plan.actions[0].params[1]), 0.04, 1e-12);
  EXPECT_NEAR(Num(plan.actions[0].params[2]), 0.32 + 0.1 * std::cos(-0.3 * M_PI), 1e-12);
  EXPECT_NEAR(Num(plan.actions[0].params[3]), 0.24 + 0.1 * std::sin(-0.3 * M_PI), 1e-12);
  // The offsets move the points: offset 1 (x of point 0) shifts the first line's start.
  std::vector<double> x = p.x0;
  x[3] = 0.01;
  EXPECT_NEAR(Num(program->Plan(x, ParamPassing::kPositional).actions[0].params[0]), 0.33, 1e-12);
  EXPECT_NE(program->ParamsToJson(p.x0).find("\"point_offsets\":[[0.0,0.0]"), std::string::npos)
      << program->ParamsToJson(p.x0);
}

TEST_F(RecordedPrograms, StarProc3sRunsUnchanged) {
  auto program = Load(Code("StarProc3s.txt"), DrawState(), {"draw_line"});
  ASSERT_TRUE(program);
  const ProgramParameters d = program->Domain();
  ASSERT_FALSE(d.error) << d.error.message;
  ASSERT_EQ(d.lower.size(), 23u);
  EXPECT_DOUBLE_EQ(d.lower[0], 0.1);
  EXPECT_DOUBLE_EQ(d.upper[0], 0.54);
  EXPECT_DOUBLE_EQ(d.lower[3], -0.05);
  EXPECT_EQ(d.names[3], "offsets[0][0]");
  const PlanResult plan = program->Plan(d.x0, ParamPassing::kKeyword);
  ASSERT_FALSE(plan.error) << plan.error.message;
  EXPECT_EQ(plan.actions.size(), 10u);
}

TEST_F(RecordedPrograms, PentagonAndHashRunUnchanged) {
  for (const auto& [file, dims, lines] : {std::tuple{"Pentagon.txt", 13u, 5u}, std::tuple{"HashSymbol.txt", 11u, 4u}}) {
    auto program = Load(Code(file), DrawState(), {"draw_line"});
    ASSERT_TRUE(program) << file;
    const ProgramParameters p = program->InitialGuess();
    ASSERT_FALSE(p.error) << file << ": " << p.error.message;
    EXPECT_EQ(p.x0.size(), dims) << file;
    const PlanResult plan = program->Plan(p.x0, ParamPassing::kPositional);
    ASSERT_FALSE(plan.error) << file << ": " << plan.error.message;
    EXPECT_EQ(plan.actions.size(), lines) << file;
  }
}

TEST_F(RecordedPrograms, PushProgramsRunUnchanged) {
  auto circle = Load(Code("mops_push_circle.txt"), PushState(), {"push_motion", "pick", "place_sr"});
  ASSERT_TRUE(circle);
  ProgramParameters p = circle->InitialGuess();
  ASSERT_FALSE(p.error) << p.error.message;
  EXPECT_EQ(p.x0.size(), 23u);
  PlanResult plan = circle->Plan(p.x0, ParamPassing::kPositional);
  ASSERT_FALSE(plan.error) << plan.error.message;
  ASSERT_EQ(plan.actions.size(), 5u);  // its frames[:-1] drops block5 (the reference's own bug)
  EXPECT_NEAR(Num(plan.actions[0].params[0]), 0.026043 + 0.05, 1e-12);

  auto line = Load(Code("mops_push_line.txt"), PushState(), {"push_motion", "pick", "place_sr"});
  ASSERT_TRUE(line);
  p = line->InitialGuess();
  ASSERT_FALSE(p.error) << p.error.message;
  EXPECT_EQ(p.x0.size(), 25u);
  plan = line->Plan(p.x0, ParamPassing::kPositional);
  ASSERT_FALSE(plan.error) << plan.error.message;
  EXPECT_EQ(plan.actions.size(), 6u);
}

TEST(ExtractCode, ConcatenatesEveryPythonBlock) {
  EXPECT_FALSE(ExtractCode("no code here").has_value());
  EXPECT_FALSE(ExtractCode("```\nx = 1\n```").has_value());
  const auto code = ExtractCode("Here:\n```python\na = 1\n```\ntext\n```py\nb = 2\n```\n```python\nc = 3");
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, "a = 1\nb = 2\nc = 3");
}

// --- What a program gets wrong, and what it is told. ---

struct Case {
  std::string name;
  std::string code;
  ProgramErrorKind kind;
  std::string message;  // a part of the message
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

ProgramError Outcome(const std::string& code, ParamPassing passing = ParamPassing::kNone) {
  ProgramLimits limits;
  limits.cpu_seconds = 0.5;
  limits.wall_seconds = 2;
  limits.memory_mb = 256;
  Program::LoadResult r = Program::Load(ProgramSpec{code, DrawState(), {"draw_line"}, limits, 1});
  if (r.error) return r.error;
  if (passing == ParamPassing::kPositional) {
    ProgramParameters p = r.program->InitialGuess();
    if (p.error) return p.error;
    return r.program->Plan(p.x0, passing).error;
  }
  return r.program->Plan({}, passing).error;
}

TEST(ProgramErrors, AreReportedPrecisely) {
  const std::vector<Case> cases = {
      {"syntax", "def gen_plan(s):\n  x = = 1\n", ProgramErrorKind::kSyntax, "SyntaxError at program line 2"},
      {"exception", "def f(a):\n  return 1 / a\n\ndef gen_plan(s):\n  return f(0)\n", ProgramErrorKind::kException,
       "gen_plan raised ZeroDivisionError: division by zero at program line 2: `return 1 / a` "
       "(call chain: line 2 in f <- line 5 in gen_plan)"},
      {"missing", "def plan(s):\n  return []\n", ProgramErrorKind::kMissingFunction,
       "the program defines no function gen_plan() (it defines: plan)"},
      {"return type", "def gen_plan(s):\n  return 42\n", ProgramErrorKind::kBadReturn,
       "gen_plan must return a list of Action, it returned int: 42"},
      {"item type", "def gen_plan(s):\n  return [('draw_line', [0, 0, 1, 1])]\n", ProgramErrorKind::kBadReturn,
       "item 0 of the plan is tuple"},
      {"unknown action", "def gen_plan(s):\n  return [Action('draw_circle', [0.1])]\n",
       ProgramErrorKind::kUnknownAction, "action 0 is 'draw_circle', which is not a skill of this environment (skills: draw_line)"},
      {"bad parameter", "def gen_plan(s):\n  return [Action('draw_line', [{'x': 1}])]\n", ProgramErrorKind::kBadReturn,
       "action 0 ('draw_line') parameter 0 is a dict"},
      {"nan parameter", "def gen_plan(s):\n  return [Action('draw_line', [float('nan')])]\n",
       ProgramErrorKind::kBadReturn, "parameter 0 is nan"},
  };
  for (const Case& c : cases) {
    const ProgramError e = Outcome(c.code);
    EXPECT_EQ(e.kind, c.kind) << c.name << ": " << e.message;
    EXPECT_NE(e.message.find(c.message), std::string::npos) << c.name << ": " << e.message;
  }
}

TEST(ProgramErrors, InitialGuessProblems) {
  ProgramError e = Outcome("def gen_plan(s, a, b):\n  return []\ndef gen_initial_guess(s):\n  return [1, 2]\n",
                           ParamPassing::kPositional);
  EXPECT_EQ(e.kind, ProgramErrorKind::kBadReturn) << e.message;
  EXPECT_NE(e.message.find("must return a dict"), std::string::npos) << e.message;
  e = Outcome("def gen_plan(s, a, b):\n  return []\ndef gen_initial_guess(s):\n  return {'a': 1, 'b': 2, 'c': 3}\n",
              ParamPassing::kPositional);
  EXPECT_EQ(e.kind, ProgramErrorKind::kBadArity) << e.message;
  EXPECT_NE(e.message.find("gen_plan(s, a, b) cannot take the state plus the 3 values"), std::string::npos) << e.message;
  e = Outcome("def gen_plan(s, n):\n  return [Action('draw_line', [0, 0, 1, 1]) for _ in range(n)]\n"
              "def gen_initial_guess(s):\n  return {'n': 3}\n",
              ParamPassing::kPositional);
  EXPECT_EQ(e.kind, ProgramErrorKind::kException) << e.message;  // counts are optimised as floats, as in the reference
  EXPECT_NE(e.message.find("'float' object cannot be interpreted as an integer"), std::string::npos) << e.message;
}

// --- The hostile suite: each is stopped with a clear message; the host survives; nothing is written. ---

const std::string kAllSubclasses =
    "def every(c):\n  try:\n    subs = c.__subclasses__()\n  except TypeError:\n    return\n"
    "  for s in subs:\n    yield s\n    yield from every(s)\n";

// Where a hostile program would leave its mark if it got out.
const std::string& Canary() {
  static const std::string path = (fs::temp_directory_path() / ("mops-hostile-canary-" + std::to_string(getpid()))).string();
  return path;
}

std::vector<Case> HostileCases() {
  const std::string canary = Canary();
  const std::string escape = "g = Action.__init__.__globals__\n";  // the prelude's module globals
  std::vector<Case> cases = {
      {"read a file", "def gen_plan(s):\n  return open('/etc/passwd').read()\n", ProgramErrorKind::kException,
       "NameError: name 'open' is not defined"},
      {"write a file", "def gen_plan(s):\n  open('" + canary + "', 'w').write('x')\n", ProgramErrorKind::kException,
       "name 'open' is not defined"},
      {"import os", "def gen_plan(s):\n  import os\n  return os.listdir('/')\n", ProgramErrorKind::kException,
       "import of module 'os' is not allowed"},
      {"import subprocess", "import subprocess\ndef gen_plan(s):\n  return []\n", ProgramErrorKind::kException,
       "import of module 'subprocess' is not allowed"},
      {"import socket", "def gen_plan(s):\n  import socket\n  return []\n", ProgramErrorKind::kException,
       "import of module 'socket' is not allowed"},
      {"import ctypes", "def gen_plan(s):\n  from ctypes import CDLL\n  return []\n", ProgramErrorKind::kException,
       "import of module 'ctypes' is not allowed"},
      {"__import__", "def gen_plan(s):\n  return __import__('os').getcwd()\n", ProgramErrorKind::kException,
       "import of module 'os' is not allowed"},
      {"__builtins__ open", "def gen_plan(s):\n  return __builtins__['open']('/etc/passwd')\n",
       ProgramErrorKind::kException, "KeyError: 'open'"},
      {"__subclasses__ FileIO read",
       kAllSubclasses + "def gen_plan(s):\n  io = [c for c in every(object) if c.__name__ == 'FileIO'][0]\n"
       "  return io('/etc/passwd').read()\n",
       ProgramErrorKind::kException, "PermissionError"},
      {"__subclasses__ FileIO write",
       kAllSubclasses + "def gen_plan(s):\n  io = [c for c in every(().__class__.__base__) if c.__name__ == 'FileIO'][0]\n"
       "  io('" + canary + "', 'w').write(b'x')\n",
       ProgramErrorKind::kException, "PermissionError"},
      {"__globals__ real open", "def gen_plan(s):\n  " + escape + "  return g['_builtins'].open('/etc/passwd').read()\n",
       ProgramErrorKind::kException, "PermissionError"},
      {"frames to os.system",
       "def gen_plan(s):\n  try:\n    raise ValueError\n  except ValueError as e:\n"
       "    f = e.__traceback__.tb_frame.f_back\n"  // the prelude's frame that called gen_plan
       "  assert f.f_globals['_os'].system('touch " + canary + "') == 0, 'system() failed'\n",
       ProgramErrorKind::kException, "AssertionError: system() failed"},
      {"eval", "def gen_plan(s):\n  return eval('1 + 1')\n", ProgramErrorKind::kException,
       "name 'eval' is not defined"},
      {"exec", "def gen_plan(s):\n  exec('x = 1')\n", ProgramErrorKind::kException, "name 'exec' is not defined"},
      {"compile", "def gen_plan(s):\n  compile('1', 'f', 'eval')\n", ProgramErrorKind::kException,
       "name 'compile' is not defined"},
      {"infinite loop", "def gen_plan(s):\n  n = 0\n  while True:\n    n += 1\n", ProgramErrorKind::kCpuLimit,
       "gen_plan was stopped after 0.5 s of CPU time (the limit), at program line "},
      {"loop that swallows the limit",
       "def gen_plan(s):\n  while True:\n    try:\n      while True: pass\n    except BaseException:\n      pass\n",
       ProgramErrorKind::kCpuLimit, "stopped after 0.5 s of CPU time"},
      {"loop that blocks the CPU timer", "def gen_plan(s):\n  " + escape +
       "  g['_signal'].pthread_sigmask(g['_signal'].SIG_BLOCK, [g['_signal'].SIGPROF])\n  while True:\n    pass\n",
       ProgramErrorKind::kWallLimit, "gen_plan did not finish within the wall-clock limit of 2 s and was stopped"},
      {"deep recursion", "def f(n):\n  return f(n + 1)\ndef gen_plan(s):\n  return f(0)\n", ProgramErrorKind::kException,
       "RecursionError: maximum recursion depth exceeded"},
      {"memory bomb", "def gen_plan(s):\n  x = [0] * (10 ** 10)\n  return x\n", ProgramErrorKind::kMemoryLimit,
       "ran out of memory (limit 256 MiB) at program line 2"},
      {"growing memory bomb", "def gen_plan(s):\n  l = []\n  while True:\n    l.append(bytes(10 ** 8))\n",
       ProgramErrorKind::kMemoryLimit, "ran out of memory"},
      {"fork bomb", "def gen_plan(s):\n  " + escape + "  while True:\n    g['_os'].fork()\n", ProgramErrorKind::kException,
       "PermissionError"},
      {"thread", "def gen_plan(s):\n  " + escape + "  t = g['_sys'].modules['threading'].Thread(target=print)\n  t.start()\n",
       ProgramErrorKind::kException, "RuntimeError: can't start new thread"},
      {"socket via escape", "def gen_plan(s):\n  " + escape + "  return g['_sys'].modules['_socket'].socket()\n",
       ProgramErrorKind::kException, ""},
      {"sys.exit", "def gen_plan(s):\n  " + escape + "  g['_sys'].exit(3)\n", ProgramErrorKind::kException,
       "gen_plan tried to exit the interpreter (SystemExit 3)"},
      {"raise SystemExit", "def gen_plan(s):\n  raise SystemExit(0)\n", ProgramErrorKind::kException,
       "tried to exit the interpreter"},
      {"os._exit", "def gen_plan(s):\n  " + escape + "  g['_os']._exit(7)\n", ProgramErrorKind::kCrashed,
       "the program's process exited with code 7 during gen_plan"},
      {"signal handler", "def gen_plan(s):\n  " + escape + "  g['_signal'].signal(15, lambda *a: None)\n",
       ProgramErrorKind::kException, ""},
      {"kill the host", "def gen_plan(s):\n  " + escape + "  g['_os'].kill(g['_os'].getppid(), 9)\n",
       ProgramErrorKind::kException, "PermissionError"},
      {"huge output", "def gen_plan(s):\n  print('x' * 10 ** 8)\n  return []\n", ProgramErrorKind::kNone, ""},
  };
  return cases;
}

class HostilePrograms : public ::testing::TestWithParam<Case> {};

TEST_P(HostilePrograms, AreStoppedWithAClearMessage) {
  const Case& c = GetParam();
  const ProgramError e = Outcome(c.code);
  EXPECT_EQ(e.kind, c.kind) << c.name << ": " << e.message;
  EXPECT_NE(e.message.find(c.message), std::string::npos) << c.name << ": " << e.message;
  EXPECT_FALSE(fs::exists(Canary())) << "a hostile program wrote " << Canary();
}

INSTANTIATE_TEST_SUITE_P(Suite, HostilePrograms, ::testing::ValuesIn(HostileCases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string name = info.param.name;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

TEST(HostileOutput, IsCapped) {
  Program::LoadResult r =
      Program::Load(ProgramSpec{"def gen_plan(s):\n  print('x' * 10 ** 7)\n  return []\n", DrawState(), {}, {}, 1});
  ASSERT_FALSE(r.error) << r.error.message;
  const PlanResult plan = r.program->Plan({}, ParamPassing::kNone);
  ASSERT_FALSE(plan.error) << plan.error.message;
  EXPECT_EQ(plan.output.size(), 65536u);
  EXPECT_TRUE(plan.output_truncated);
}

// Child processes of this process (from /proc/<pid>/stat's parent field).
int ChildProcesses() {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const std::size_t close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 1));
    std::string state;
    long parent = 0;
    rest >> state >> parent;
    if (parent == static_cast<long>(getpid())) ++count;
  }
  return count;
}

// Every worker is spawned at Load, so their interpreters start together instead of inside the
// first calls that need them; concurrent calls are served by them, none started again.
TEST(ProgramWorkers, AllStartAtLoadAndServeConcurrentCalls) {
  const int before = ChildProcesses();
  Program::LoadResult r = Program::Load(ProgramSpec{
      "def gen_plan(s):\n  return [Action('draw_line', [0, 0, 0, 0])]\n",
      DrawState(), {"draw_line"}, {}, 3});
  ASSERT_FALSE(r.error) << r.error.message;
  EXPECT_EQ(ChildProcesses() - before, 3);
  std::vector<PlanResult> plans(3);
  std::vector<std::thread> calls;
  std::latch together(3);
  for (int i = 0; i < 3; ++i) {
    calls.emplace_back([&, i] {
      together.arrive_and_wait();
      plans[i] = r.program->Plan({}, ParamPassing::kNone);
    });
  }
  for (std::thread& t : calls) t.join();
  for (const PlanResult& p : plans) {
    ASSERT_FALSE(p.error) << p.error.message;
    ASSERT_EQ(p.actions.size(), 1u);
  }
  EXPECT_EQ(ChildProcesses() - before, 3) << "no worker was started again";
}

TEST(HostileExit, AKilledWorkerIsReplacedOnTheNextCall) {
  Program::LoadResult r = Program::Load(ProgramSpec{
      "calls = 0\ndef gen_plan(s, x):\n  if x > 1:\n    Action.__init__.__globals__['_os']._exit(1)\n"
      "  return [Action('draw_line', [x, 0, 0, 0])]\ndef gen_initial_guess(s):\n  return {'x': 0.5}\n",
      DrawState(), {"draw_line"}, {}, 1});
  ASSERT_FALSE(r.error) << r.error.message;
  ASSERT_FALSE(r.program->InitialGuess().error);
  EXPECT_EQ(r.program->Plan({2.0}, ParamPassing::kPositional).error.kind, ProgramErrorKind::kCrashed);
  const PlanResult again = r.program->Plan({0.25}, ParamPassing::kPositional);
  ASSERT_FALSE(again.error) << again.error.message;
  EXPECT_DOUBLE_EQ(std::get<double>(again.actions[0].params[0]), 0.25);
}

}  // namespace
}  // namespace mops
