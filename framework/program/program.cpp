// Host side of the program sandbox: starts mops-program-worker processes, talks to them over a
// socket (4-byte length + JSON), enforces the wall-clock limit and turns every outcome into a
// ProgramError. See framework/program/ for the worker.
#include "mops/program.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <regex>

#include "mops/error.hpp"
#include "protocol.hpp"

extern char** environ;

namespace mops {
namespace {

using json = nlohmann::ordered_json;  // keeps the program's key order
using Clock = std::chrono::steady_clock;

std::string SignalText(int sig) {
  const char* name = sigabbrev_np(sig);
  std::string text = "signal " + std::to_string(sig) + (name ? std::string(" (SIG") + name + ")" : "");
  if (sig == SIGXCPU) text += ": its total CPU budget is used up";
  if (sig == SIGKILL) text += ": killed";
  if (sig == SIGSYS) text += ": a forbidden system call";
  if (sig == SIGSEGV) text += ": a memory fault";
  return text;
}

// One worker process. Used by one thread at a time (the pool hands it out).
class Worker {
 public:
  explicit Worker(const ProgramLimits& limits) : limits_(limits) {}
  ~Worker() { Stop(); }

  bool alive() const { return pid_ > 0; }
  int template_version = -1;
  bool loaded = false;  // the program is loaded (Start clears it)
  /// The last binary reply (a plan), moved out.
  std::string TakeRaw() { return std::move(raw_); }

  ProgramError Start() {
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
      return {ProgramErrorKind::kCrashed, std::string("cannot create a socket: ") + std::strerror(errno), 0};
    }
    int err[2];
    if (pipe2(err, O_CLOEXEC) != 0) {
      close(sv[0]);
      close(sv[1]);
      return {ProgramErrorKind::kCrashed, std::string("cannot create a pipe: ") + std::strerror(errno), 0};
    }
    // Keep the child's ends away from fds 2 and 3, so dup2 really copies (and drops CLOEXEC).
    const int child_sock = fcntl(sv[1], F_DUPFD_CLOEXEC, 10);
    const int child_err = fcntl(err[1], F_DUPFD_CLOEXEC, 10);
    close(sv[1]);
    close(err[1]);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, child_err, 2);
    posix_spawn_file_actions_adddup2(&actions, child_sock, 3);
    const std::string path = ProgramWorkerPath();
    const std::string memory = std::to_string(limits_.memory_mb);
    const std::string parent = std::to_string(getpid());
    std::vector<char*> argv = {const_cast<char*>(path.c_str()),    const_cast<char*>("--memory-mb"),
                               const_cast<char*>(memory.c_str()),  const_cast<char*>("--parent-pid"),
                               const_cast<char*>(parent.c_str()), nullptr};
    // A fixed, small environment: no host secrets (API keys) reach the program.
    std::vector<char*> envp = {const_cast<char*>("OPENBLAS_NUM_THREADS=1"), const_cast<char*>("OMP_NUM_THREADS=1"),
                               const_cast<char*>("MKL_NUM_THREADS=1"), const_cast<char*>("LANG=C.UTF-8"), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, path.c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    close(child_sock);
    close(child_err);
    if (rc != 0) {
      close(sv[0]);
      close(err[0]);
      return {ProgramErrorKind::kCrashed,
              "cannot start the program sandbox " + path + ": " + std::strerror(rc) +
                  " (set MOPS_PROGRAM_WORKER or rebuild)",
              0};
    }
    pid_ = pid;
    sock_ = sv[0];
    err_ = err[0];
    fcntl(err_, F_SETFL, O_NONBLOCK);
    stderr_tail_.clear();
    template_version = -1;
    loaded = false;
    return {};
  }

  void Stop() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
    if (sock_ >= 0) close(sock_);
    if (err_ >= 0) close(err_);
    sock_ = err_ = -1;
  }

  // Sends a request and waits for the reply. `what` names the call in messages.
  ProgramError Call(const std::string& request, const std::string& what, json* reply,
                    const StopCondition& stop = {}) {
    if (!alive()) return {ProgramErrorKind::kCrashed, "the program's worker is not running", 0};
    raw_.clear();
    const bool stopped_first = stop.SecondsLeft() < limits_.wall_seconds;
    const auto deadline =
        Clock::now() + std::chrono::duration<double>(std::min(limits_.wall_seconds, stop.SecondsLeft()));
    // One reply per request: bytes waiting before the request are a reply nobody asked for (a
    // program that wrote to the socket itself), and the worker cannot be trusted any more.
    {
      char probe;
      const ssize_t pending = recv(sock_, &probe, 1, MSG_DONTWAIT | MSG_PEEK);
      if (pending > 0) {
        Stop();
        return {ProgramErrorKind::kProtocol,
                what + ": the worker sent a reply nobody asked for (the program wrote to the host's socket)", 0};
      }
    }
    std::string frame(4, '\0');
    const std::uint32_t n = static_cast<std::uint32_t>(request.size());
    std::memcpy(frame.data(), &n, 4);
    frame += request;
    std::size_t sent = 0;
    while (sent < frame.size()) {
      const ssize_t k = send(sock_, frame.data() + sent, frame.size() - sent, MSG_NOSIGNAL);
      if (k < 0) {
        if (errno == EINTR) continue;
        return Died(what);
      }
      sent += static_cast<std::size_t>(k);
    }
    protocol::FrameReader reader(static_cast<std::size_t>(std::max<std::int64_t>(16, limits_.max_reply_bytes)));
    char buffer[65536];
    while (true) {
      const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
      if (left <= 0) {
        Stop();
        if (stopped_first) {
          return {ProgramErrorKind::kWallLimit, what + " was stopped: the run was stopped or reached its time limit", 0};
        }
        char limit[32];
        std::snprintf(limit, sizeof limit, "%g", limits_.wall_seconds);
        return {ProgramErrorKind::kWallLimit,
                what + " did not finish within the wall-clock limit of " + limit + " s and was stopped", 0};
      }
      pollfd fds[2] = {{sock_, POLLIN, 0}, {err_, POLLIN, 0}};
      const int ready = poll(fds, 2, static_cast<int>(std::ceil(left * 1000)));
      if (ready < 0 && errno == EINTR) continue;
      if (fds[1].revents & POLLIN) DrainStderr();
      if (!(fds[0].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t k = recv(sock_, buffer, sizeof buffer, 0);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return Died(what);
      const protocol::FrameReader::State state = reader.Feed(buffer, static_cast<std::size_t>(k));
      if (state == protocol::FrameReader::State::kTooLarge) {
        Stop();
        return {ProgramErrorKind::kProtocol,
                what + ": the worker's reply of " + std::to_string(reader.length()) + " bytes exceeds the limit of " +
                    std::to_string(limits_.max_reply_bytes) + " (run.program_max_reply_bytes)",
                0};
      }
      if (state == protocol::FrameReader::State::kExtraBytes) {
        Stop();
        return {ProgramErrorKind::kProtocol,
                what + ": the worker sent more than one reply (the program wrote to the host's socket)", 0};
      }
      if (state == protocol::FrameReader::State::kComplete) break;
    }
    std::string body = reader.TakeBody();
    if (!body.empty() && body[0] == 'A') {  // a binary plan reply
      *reply = json::object({{"ok", true}});
      raw_ = std::move(body);
      return {};
    }
    ProgramError e = protocol::ParseReply(body, what, limits_, reply);
    if (e.kind == ProgramErrorKind::kProtocol) Stop();
    return e;
  }

 private:
  void DrainStderr() {
    char buffer[4096];
    while (true) {
      const ssize_t k = read(err_, buffer, sizeof buffer);
      if (k <= 0) break;
      stderr_tail_.append(buffer, static_cast<std::size_t>(k));
      if (stderr_tail_.size() > 4096) stderr_tail_.erase(0, stderr_tail_.size() - 4096);
    }
  }

  ProgramError Died(const std::string& what) {
    DrainStderr();
    int status = 0;
    std::string how = "ended";
    if (pid_ > 0 && waitpid(pid_, &status, 0) == pid_) {
      if (WIFEXITED(status)) {
        how = "exited with code " + std::to_string(WEXITSTATUS(status));
      } else if (WIFSIGNALED(status)) {
        how = "was stopped by " + SignalText(WTERMSIG(status));
      }
      pid_ = -1;
    }
    Stop();
    std::string message = "the program's process " + how + " during " + what +
                          " (a program must return its result; it cannot end its interpreter)";
    while (!stderr_tail_.empty() && stderr_tail_.back() == '\n') stderr_tail_.pop_back();
    if (!stderr_tail_.empty()) message += "; its last words: " + stderr_tail_;
    return {ProgramErrorKind::kCrashed, message, 0};
  }

  ProgramLimits limits_;
  std::string raw_;  // the last binary reply
  pid_t pid_ = -1;
  int sock_ = -1;
  int err_ = -1;
  std::string stderr_tail_;
};

json StateJson(const ProgramState& state) {
  json frames = json::array();
  for (const ProgramFrame& f : state.frames) {
    frames.push_back({{"name", f.name}, {"x_pos", f.x_pos}, {"y_pos", f.y_pos}, {"z_pos", f.z_pos},
                      {"x_rot", f.x_rot}, {"y_rot", f.y_rot}, {"z_rot", f.z_rot}, {"size", f.size},
                      {"color", f.color}});
  }
  return {{"class", state.class_name}, {"frames", frames}};
}

}  // namespace

std::optional<std::string> ExtractCode(std::string_view reply) {
  static const std::regex fence(R"(```[ \t]*(?:python|py|Python|python3)[ \t]*\r?\n)");
  std::string text(reply);
  std::string code;
  bool found = false;
  auto begin = std::sregex_iterator(text.begin(), text.end(), fence);
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::size_t start = static_cast<std::size_t>(it->position() + it->length());
    std::size_t end = text.find("```", start);
    if (end == std::string::npos) end = text.size();  // an unclosed last fence runs to the end
    if (found && !code.empty() && code.back() != '\n') code += '\n';
    code += text.substr(start, end - start);
    found = true;
  }
  if (!found) return std::nullopt;
  return code;
}

std::string_view ToString(ProgramErrorKind kind) {
  switch (kind) {
    case ProgramErrorKind::kNone: return "none";
    case ProgramErrorKind::kNoCode: return "no_code";
    case ProgramErrorKind::kSyntax: return "syntax";
    case ProgramErrorKind::kException: return "exception";
    case ProgramErrorKind::kMissingFunction: return "missing_function";
    case ProgramErrorKind::kBadReturn: return "bad_return";
    case ProgramErrorKind::kBadArity: return "bad_arity";
    case ProgramErrorKind::kUnknownAction: return "unknown_action";
    case ProgramErrorKind::kCpuLimit: return "cpu_limit";
    case ProgramErrorKind::kWallLimit: return "wall_limit";
    case ProgramErrorKind::kMemoryLimit: return "memory_limit";
    case ProgramErrorKind::kCrashed: return "crashed";
    case ProgramErrorKind::kProtocol: return "protocol";
  }
  return "unknown";
}

std::string ProgramWorkerPath() {
  if (const char* env = std::getenv("MOPS_PROGRAM_WORKER"); env != nullptr && *env) return env;
  std::error_code ec;
  const std::filesystem::path library = boost::dll::this_line_location(ec);
  return (library.parent_path().parent_path() / "libexec" / "mops" / "mops-program-worker").string();
}

struct Program::Impl {
  ProgramSpec spec;
  std::string load_request;
  std::vector<std::string> functions;
  std::mutex mutex;
  std::condition_variable available;
  std::vector<std::unique_ptr<Worker>> workers;
  std::vector<bool> busy;
  std::string tree_json;  // guarded by mutex
  int tree_version = 0;
  json tree;              // parsed tree_json (for ParamsToJson)

  // Hands out a worker for one call (starting or restarting it if needed).
  std::size_t Acquire() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      for (std::size_t i = 0; i < workers.size(); ++i) {
        if (!busy[i]) {
          busy[i] = true;
          return i;
        }
      }
      if (static_cast<int>(workers.size()) < std::max(1, spec.max_workers)) {  // within the reserve (Load)
        workers.push_back(std::make_unique<Worker>(spec.limits));
        busy.push_back(true);
        return workers.size() - 1;
      }
      available.wait(lock);
    }
  }

  void Release(std::size_t i) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      busy[i] = false;
    }
    available.notify_one();
  }

  // Makes worker i ready: running, loaded, with the current parameter template.
  ProgramError Prepare(std::size_t i) {
    Worker& w = *workers[i];
    if (!w.alive()) {
      if (ProgramError e = w.Start()) return e;
    }
    if (!w.loaded) {
      json reply;
      if (ProgramError e = w.Call(load_request, "loading the program", &reply)) return e;
      w.loaded = true;
    }
    std::string tree_copy;
    int version;
    {
      std::lock_guard<std::mutex> lock(mutex);
      tree_copy = tree_json;
      version = tree_version;
    }
    if (w.template_version != version && !tree_copy.empty()) {
      json reply;
      if (ProgramError e = w.Call(R"({"op":"template","tree":)" + tree_copy + "}", "loading the parameters", &reply)) {
        return e;
      }
    }
    w.template_version = version;
    return {};
  }

  ProgramError Call(const std::string& request, const std::string& what, json* reply, std::string* raw = nullptr,
                    const StopCondition& stop = {}) {
    const std::size_t i = Acquire();
    ProgramError e = Prepare(i);
    if (!e) e = workers[i]->Call(request, what, reply, stop);
    if (!e && raw != nullptr) *raw = workers[i]->TakeRaw();
    Release(i);
    return e;
  }

  ProgramParameters Parameters(const std::string& op, const std::string& what, const StopCondition& stop) {
    ProgramParameters p;
    json reply;
    const std::size_t i = Acquire();
    p.error = Prepare(i);
    if (!p.error) p.error = workers[i]->Call(R"({"op":")" + op + R"("})", what, &reply, stop);
    if (!p.error) p.error = protocol::ReadParameters(reply, op == "domain", spec.limits, what, &p);
    if (!p.error) {
      std::lock_guard<std::mutex> lock(mutex);
      tree_json = p.tree_json;
      tree = reply.at("tree");
      workers[i]->template_version = ++tree_version;  // the worker that answered holds it already
    } else if (p.error.kind == ProgramErrorKind::kProtocol) {
      workers[i]->Stop();  // a worker that sent nonsense is not used again
    }
    Release(i);
    return p;
  }
};

Program::Program(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Program::~Program() = default;

Program::LoadResult Program::Load(const ProgramSpec& spec) {
  LoadResult result;
  auto impl = std::make_unique<Impl>();
  impl->spec = spec;
  const json limits = {{"cpu_seconds", spec.limits.cpu_seconds},
                       {"memory_mb", spec.limits.memory_mb},
                       {"output_bytes", spec.limits.output_bytes}};
  impl->load_request =
      json{{"op", "load"}, {"code", spec.code}, {"skills", spec.skills}, {"state", StateJson(spec.state)}, {"limits", limits}}
          .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // Room for every worker Acquire may add: a call reads workers[i] without the lock while another
  // thread's Acquire appends, so the vector must never reallocate (it did, under ASan: a SEGV).
  impl->workers.reserve(static_cast<std::size_t>(std::max(1, spec.max_workers)));
  impl->busy.reserve(static_cast<std::size_t>(std::max(1, spec.max_workers)));
  impl->workers.push_back(std::make_unique<Worker>(spec.limits));
  impl->busy.push_back(false);
  Worker& first = *impl->workers.front();
  if (ProgramError e = first.Start()) {
    result.error = e;
    return result;
  }
  // The other workers start now too, so their interpreters start while the first loads the
  // program (a start-up is ~0.2 s, a call ~0.2 ms), not inside the first calls that need them;
  // the first call to each loads it. On this thread: a worker dies with the thread that spawned
  // it (the sandbox's parent-death signal). One that fails to start is started again by its first
  // call, which reports why.
  for (int i = 1; i < spec.max_workers; ++i) {
    impl->workers.push_back(std::make_unique<Worker>(spec.limits));
    impl->busy.push_back(false);
    impl->workers.back()->Start();
  }
  json reply;
  if (ProgramError e = first.Call(impl->load_request, "loading the program", &reply)) {
    result.error = e;
    return result;
  }
  if (reply.contains("functions") && reply["functions"].is_array()) {
    for (const json& f : reply["functions"]) {
      if (f.is_string() && impl->functions.size() < 1000) impl->functions.push_back(protocol::Capped(f.get<std::string>(), 200));
    }
  }
  first.loaded = true;
  first.template_version = 0;
  result.program.reset(new Program(std::move(impl)));
  return result;
}

const std::vector<std::string>& Program::functions() const { return impl_->functions; }
const ProgramSpec& Program::spec() const { return impl_->spec; }

ProgramParameters Program::InitialGuess(const StopCondition& stop) {
  return impl_->Parameters("initial_guess", "gen_initial_guess", stop);
}

ProgramParameters Program::Domain(const StopCondition& stop) { return impl_->Parameters("domain", "gen_domain", stop); }

PlanResult Program::Plan(const std::vector<double>& x, ParamPassing passing, const StopCondition& stop) {
  PlanResult result;
  // A binary request (the hot path): 'P', the passing mode, then the doubles, little-endian.
  std::string request(2 + 8 * x.size(), '\0');
  request[0] = 'P';
  request[1] = passing == ParamPassing::kPositional ? 'p' : passing == ParamPassing::kKeyword ? 'k' : 'n';
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      result.error = {ProgramErrorKind::kBadReturn, "parameter " + std::to_string(i) + " is not finite", 0};
      return result;
    }
    std::memcpy(request.data() + 2 + 8 * i, &x[i], 8);
  }
  json reply;
  std::string raw;
  result.error = impl_->Call(request, "gen_plan", &reply, &raw, stop);
  if (result.error) return result;
  std::string why;
  if (raw.empty()) {
    result.error = {ProgramErrorKind::kProtocol, "gen_plan: the worker's reply is not a plan", 0};
  } else if (!protocol::DecodePlan(raw, impl_->spec.limits, &result, &why)) {
    result.error = {why.find("at most") != std::string::npos ? ProgramErrorKind::kBadReturn : ProgramErrorKind::kProtocol,
                    "gen_plan: " + why, 0};
  }
  return result;
}

std::string Program::ParamsToJson(const std::vector<double>& x) const {
  json tree;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    tree = impl_->tree;
  }
  return protocol::ParamsToJson(tree, x);
}

}  // namespace mops
