// mops-program-worker: runs one LLM program in a locked-down process.
//
// The host (framework/src/program.cpp) starts it with a socket on fd 3 (requests and replies), a
// pipe on fd 2 (diagnostics) and /dev/null on fds 0 and 1. The worker starts Debian's CPython,
// imports the prelude (the program API) and everything a program may import, and then, before it
// reads the first request, locks itself down:
//   - resource limits: address space (memory), file size 0, no core dumps, a total CPU budget;
//   - a seccomp filter that allows only what the interpreter needs to compute and talk to the host
//     (memory management, reading and writing fd 3, writing fds 1 and 2, timers, exit). Opening
//     files, sockets, processes, threads, signals to other processes: every other system call
//     fails with EPERM.
// From then on the program can compute and answer, nothing else.
#include <fcntl.h>
#include <seccomp.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <pybind11/embed.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "prelude_source.hpp"

namespace py = pybind11;

namespace {

[[noreturn]] void Die(const std::string& what) {
  const std::string line = "mops-program-worker: " + what + "\n";
  (void)!write(2, line.data(), line.size());
  _exit(70);
}

long VmSizeBytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmSize:", 0) == 0) return std::atol(line.c_str() + 7) * 1024L;
  }
  return 0;
}

void Limit(int resource, rlim_t value) {
  const rlimit r{value, value};
  if (setrlimit(resource, &r) != 0) Die(std::string("setrlimit failed: ") + std::strerror(errno));
}

void LockDown(long memory_mb, long cpu_total_s) {
  // Only fds 0-3 stay open.
  if (syscall(SYS_close_range, 4u, ~0u, 0u) != 0) {
    for (int fd = 4; fd < 1024; ++fd) close(fd);
  }
  Limit(RLIMIT_AS, static_cast<rlim_t>(VmSizeBytes() + memory_mb * 1024L * 1024L));
  Limit(RLIMIT_FSIZE, 0);
  Limit(RLIMIT_CORE, 0);
  Limit(RLIMIT_NPROC, 0);
  Limit(RLIMIT_CPU, static_cast<rlim_t>(cpu_total_s));

  scmp_filter_ctx ctx = seccomp_init(SCMP_ACT_ERRNO(EPERM));
  if (ctx == nullptr) Die("seccomp_init failed");
  auto allow = [&](int syscall_nr) {
    if (seccomp_rule_add(ctx, SCMP_ACT_ALLOW, syscall_nr, 0) != 0) Die("seccomp_rule_add failed");
  };
  for (int nr : {SCMP_SYS(brk), SCMP_SYS(mmap), SCMP_SYS(munmap), SCMP_SYS(mremap), SCMP_SYS(madvise),
                 SCMP_SYS(mprotect), SCMP_SYS(futex), SCMP_SYS(rt_sigreturn), SCMP_SYS(rt_sigprocmask),
                 SCMP_SYS(setitimer), SCMP_SYS(getitimer), SCMP_SYS(clock_gettime), SCMP_SYS(clock_getres),
                 SCMP_SYS(gettimeofday), SCMP_SYS(getrusage), SCMP_SYS(getpid), SCMP_SYS(gettid),
                 SCMP_SYS(sched_yield), SCMP_SYS(getrandom), SCMP_SYS(exit), SCMP_SYS(exit_group)}) {
    allow(nr);
  }
  // I/O only on the request socket (3) and the diagnostics pipe (2); fd 1 is /dev/null.
  if (seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(read), 1, SCMP_A0(SCMP_CMP_EQ, 3)) != 0 ||
      seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(write), 1, SCMP_A0(SCMP_CMP_EQ, 3)) != 0 ||
      seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(write), 1, SCMP_A0(SCMP_CMP_EQ, 2)) != 0 ||
      seccomp_rule_add(ctx, SCMP_ACT_ALLOW, SCMP_SYS(write), 1, SCMP_A0(SCMP_CMP_EQ, 1)) != 0) {
    Die("seccomp_rule_add (fd rules) failed");
  }
  // clone3 cannot be filtered by its flags: report it missing, and deny clone itself.
  if (seccomp_rule_add(ctx, SCMP_ACT_ERRNO(ENOSYS), SCMP_SYS(clone3), 0) != 0) Die("seccomp clone3 rule failed");
  if (seccomp_load(ctx) != 0) Die(std::string("seccomp_load failed: ") + std::strerror(errno));
  seccomp_release(ctx);
}

}  // namespace

int main(int argc, char** argv) {
  long memory_mb = 1024, cpu_total_s = 3600, parent = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--memory-mb") memory_mb = std::atol(argv[i + 1]);
    if (key == "--cpu-total-s") cpu_total_s = std::atol(argv[i + 1]);
    if (key == "--parent-pid") parent = std::atol(argv[i + 1]);
  }
  // A worker never outlives the host.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (parent != 0 && getppid() != parent) _exit(0);
  if (fcntl(3, F_GETFD) == -1) Die("fd 3 (the request socket) is not open; this program is started by mops");

  PyConfig config;
  PyConfig_InitIsolatedConfig(&config);
  config.use_hash_seed = 1;  // same set/dict iteration order in every run
  config.hash_seed = 0;
  config.write_bytecode = 0;
  config.install_signal_handlers = 0;
  py::scoped_interpreter interpreter(&config);
  try {
    // A real module (in sys.modules), so the functions it defines say __module__ == "mops_prelude".
    py::module_ prelude = py::reinterpret_borrow<py::module_>(PyImport_AddModule("mops_prelude"));
    py::dict scope = prelude.attr("__dict__");
    scope["__builtins__"] = py::module_::import("builtins");
    py::exec(py::str(mops::kPreludeSource), scope);
    LockDown(memory_mb, cpu_total_s);
    scope["serve"]();
  } catch (const std::exception& e) {
    Die(std::string("prelude failed: ") + e.what());
  }
  return 0;
}
