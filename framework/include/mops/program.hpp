// Level 1: the LLM's program. Code is extracted from a reply and run, untrusted, in sandboxed
// worker processes (framework/program/): every call has a CPU-time, wall-time and memory limit,
// and every failure — syntax error, exception, missing function, wrong return type or arity,
// unknown action, limit hit, crash — comes back as a ProgramError whose message says what and
// where (program line), ready to be sent to the LLM as feedback. The host never crashes or hangs
// because of a program.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mops/action.hpp"
#include "mops/stop.hpp"

namespace mops {

/// The code of every ```python fenced block of `reply`, concatenated in order; nullopt when the
/// reply has none.
std::optional<std::string> ExtractCode(std::string_view reply);

struct ProgramLimits {
  double cpu_seconds = 2.0;    ///< per call (top level, gen_initial_guess, gen_plan, …)
  double wall_seconds = 10.0;  ///< per call, the backstop: the worker is killed
  std::int64_t memory_mb = 1024;
  std::int64_t output_bytes = 65536;  ///< print() output kept per call (enforced by the host too)
  // What the host accepts from a worker (a program can write to the worker's socket itself); the
  // run.program_* options of an experiment set them:
  std::int64_t max_reply_bytes = 16 << 20;  ///< one reply frame
  int max_depth = 64;                       ///< nesting of a reply's JSON and of the parameter tree
  std::int64_t max_parameters = 1000;       ///< dimensions of gen_initial_guess / gen_domain
  std::int64_t max_actions = 10000;         ///< actions of one plan
  std::int64_t max_message_bytes = 4096;    ///< an error message (e.g. a syntax error's line)
};

/// A body as programs see it (the reference's Frame fields).
struct ProgramFrame {
  std::string name;
  double x_pos = 0, y_pos = 0, z_pos = 0;
  double x_rot = 0, y_rot = 0, z_rot = 0;
  std::vector<double> size;
  std::vector<double> color;
};

/// The state passed to the program's functions: DrawState(frames=[]), PushState(frames=[…]).
struct ProgramState {
  std::string class_name = "State";
  std::vector<ProgramFrame> frames;
};

enum class ProgramErrorKind {
  kNone,
  kNoCode,           ///< the reply has no ```python block
  kSyntax,
  kException,        ///< the program raised (message names the program line)
  kMissingFunction,  ///< e.g. no gen_plan
  kBadReturn,        ///< wrong return type, non-finite number, bad action parameter
  kBadArity,         ///< gen_plan cannot take the initial guess's values
  kUnknownAction,    ///< a plan action that is not a skill of the environment
  kCpuLimit,
  kWallLimit,
  kMemoryLimit,
  kCrashed,          ///< the worker process died (e.g. the program ended it)
  kProtocol,         ///< the worker answered something unreadable (a bug, or a forged reply)
};
std::string_view ToString(ProgramErrorKind kind);

struct ProgramError {
  ProgramErrorKind kind = ProgramErrorKind::kNone;
  std::string message;  ///< for people and for the LLM
  int line = 0;         ///< program line, when known
  explicit operator bool() const { return kind != ProgramErrorKind::kNone; }
};

/// How the optimiser's vector reaches gen_plan.
enum class ParamPassing {
  kPositional,  ///< MOPS: gen_plan(state, *values of gen_initial_guess's dict)
  kKeyword,     ///< PRoC3S: gen_plan(state, **samples of gen_domain)
  kNone,        ///< CaP: gen_plan(state)
};

/// The program's parameters: gen_initial_guess's dict flattened (MOPS), or gen_domain's box.
struct ProgramParameters {
  ProgramError error;
  std::vector<double> x0;     ///< MOPS: the initial guess; PRoC3S: the box centre
  std::vector<double> lower;  ///< PRoC3S: the domain (discrete samplers are index ranges)
  std::vector<double> upper;
  std::vector<std::string> names;  ///< one per dimension, e.g. "point_offsets[3][1]"
  std::string tree_json;           ///< how the vector maps back to the program's structure
};

struct PlanResult {
  ProgramError error;
  std::vector<Action> actions;
  std::string output;  ///< what the program printed (capped)
  bool output_truncated = false;
};

/// What to load: the code, the environment's state and skills, the limits.
struct ProgramSpec {
  std::string code;
  ProgramState state;
  std::vector<std::string> skills;  ///< empty: any action name is accepted
  ProgramLimits limits;
  int max_workers = 1;  ///< worker processes, i.e. calls that may run at once
};

/// A loaded program. Every method is thread-safe: concurrent calls run in separate workers (up to
/// max_workers). A worker that died or was killed is replaced transparently on the next call.
class Program {
 public:
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  /// Loads `spec.code` (compiles it and runs its top level). On failure `error` is set and the
  /// program is null.
  struct LoadResult;
  static LoadResult Load(const ProgramSpec& spec);

  /// Functions the program defines.
  const std::vector<std::string>& functions() const;
  const ProgramSpec& spec() const;

  /// MOPS: calls gen_initial_guess(state), flattens its dict and checks gen_plan can take it.
  /// Every call ends at its CPU and wall limits or when `stop` fires, whichever comes first.
  ProgramParameters InitialGuess(const StopCondition& stop = {});
  /// PRoC3S: calls gen_domain(state) and turns its samplers into a box.
  ProgramParameters Domain(const StopCondition& stop = {});
  /// Calls gen_plan with x mapped back through the last InitialGuess/Domain (ignored for kNone).
  PlanResult Plan(const std::vector<double>& x, ParamPassing passing, const StopCondition& stop = {});

  /// The program's structure of `x`, as JSON (e.g. {"pos_x": 0.32, "point_offsets": [[0, 0], …]}).
  std::string ParamsToJson(const std::vector<double>& x) const;

 private:
  struct Impl;
  explicit Program(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

struct Program::LoadResult {
  ProgramError error;
  std::unique_ptr<Program> program;
};

/// Path of the sandbox worker executable ($MOPS_PROGRAM_WORKER, else next to the framework library:
/// <prefix>/libexec/mops/mops-program-worker).
std::string ProgramWorkerPath();

}  // namespace mops
