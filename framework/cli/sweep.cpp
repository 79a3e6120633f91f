// `mops sweep`: every run of a sweep, on local processes or as a Slurm job array, resumable.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include <boost/dll/runtime_symbol_info.hpp>

#include "commands.hpp"
#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/log.hpp"
#include "mops/registry.hpp"
#include "mops/run_record.hpp"

extern char** environ;

namespace mops::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

struct SweepArgs {
  std::string file;
  std::vector<std::string> overrides;
  std::string out;
  int jobs = 0;
  std::string backend = "local";
  int throttle = 0;
  std::string partition, time, mem;
  int cpus_per_task = 0;
  bool wait = false;
  bool dry_run = false;
};

std::string RunStatus(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / "run.json", ec)) return "missing";
  try {
    return json::parse(ReadFile(dir / "run.json")).value("status", "unknown");
  } catch (const std::exception&) {
    return "unreadable";
  }
}

std::string RunDir(std::size_t i) { return "run_" + std::to_string(i); }

// A sweep validated, its manifest written, and the runs still to do (their old directories gone).
struct PreparedSweep {
  Sweep sweep;
  fs::path file;  // absolute
  fs::path out;   // absolute
  std::vector<std::size_t> pending;
  int skipped = 0;
};

PreparedSweep Prepare(const GlobalFlags& flags, const SweepArgs& a) {
  std::vector<fs::path> dirs;
  for (const std::string& d : SearchPath(flags)) dirs.emplace_back(d);
  const PluginRegistry registry = PluginRegistry::Scan(dirs);
  PreparedSweep p;
  p.file = fs::absolute(a.file);
  p.sweep = LoadSweep(p.file);
  const std::vector<Override> extra = ParseOverrides(a.overrides);
  ValidateSweep(p.sweep, extra, registry);  // every run is checked before any runs
  p.out = fs::absolute(a.out.empty() ? fs::path("sweeps") / p.sweep.name : fs::path(a.out));
  fs::create_directories(p.out);
  json manifest;
  manifest["sweep"] = p.file.string();
  manifest["base"] = fs::absolute(p.sweep.base).string();
  manifest["name"] = p.sweep.name;
  manifest["overrides"] = a.overrides;
  manifest["legends"] = json::object();
  for (const auto& [setting, legend] : p.sweep.legends) manifest["legends"][setting] = legend;
  manifest["runs"] = json::array();
  for (const SweepRun& run : p.sweep.runs) {
    json overrides = json::array();
    for (const Override& o : run.overrides) overrides.push_back(o.text);
    for (const Override& o : extra) overrides.push_back(o.text);
    manifest["runs"].push_back(
        {{"index", run.index}, {"label", run.label}, {"dir", RunDir(run.index)}, {"overrides", overrides}});
  }
  // What an earlier `mops sweep` into this directory planned: a completed run is kept only when it
  // is still the same run (the sweep file or the overrides may have changed since).
  json previous;
  if (fs::exists(p.out / "sweep.json")) {
    try {
      previous = json::parse(ReadFile(p.out / "sweep.json")).at("runs");
    } catch (const std::exception&) {
      previous = json::array();
    }
  }
  WriteFileAtomic(p.out / "sweep.json", manifest.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  int changed = 0;
  for (std::size_t i = 0; i < p.sweep.runs.size(); ++i) {
    const fs::path dir = p.out / RunDir(i);
    const bool same = previous.is_array() && i < previous.size() && previous[i].is_object() &&
                      previous[i].value("overrides", json::array()) == manifest["runs"][i]["overrides"];
    if (RunStatus(dir) == "completed") {
      if (same) {
        ++p.skipped;
        continue;
      }
      ++changed;
    }
    std::error_code ec;
    fs::remove_all(dir, ec);  // a failed or interrupted run starts again from nothing
    fs::remove(p.out / (RunDir(i) + ".log"), ec);
    p.pending.push_back(i);
  }
  if (changed) {
    LogWarning(std::to_string(changed) + " completed runs are not the runs this sweep now plans (its file or "
               "overrides changed); they run again");
  }
  if (p.skipped) {
    LogInfo(std::to_string(p.skipped) + " runs already completed; " + std::to_string(p.pending.size()) +
            " to run");
  }
  return p;
}

// The command one run of the sweep is: `mops run <sweep> --sweep-index i [overrides] --out <dir>`.
// This mops. When it was rebuilt during the sweep, /proc/self/exe reads "<path> (deleted)": the runs
// still to start use the new binary at that path (run.json records which plugins each run used).
std::string Self() {
  std::string self = boost::dll::program_location().string();
  const std::string deleted = " (deleted)";
  if (self.size() > deleted.size() &&
      self.compare(self.size() - deleted.size(), deleted.size(), deleted) == 0) {
    self.resize(self.size() - deleted.size());
  }
  return self;
}

std::vector<std::string> RunCommand(const GlobalFlags& flags, const SweepArgs& a, const PreparedSweep& p,
                                    const std::string& index, const std::string& dir) {
  std::vector<std::string> args = {Self(), "--quiet"};
  for (const std::string& d : flags.plugin_dirs) {
    args.push_back("--plugin-path");
    args.push_back(fs::absolute(d).string());
  }
  args.insert(args.end(), {"run", p.file.string(), "--sweep-index", index});
  args.insert(args.end(), a.overrides.begin(), a.overrides.end());
  args.insert(args.end(), {"--out", dir});
  return args;
}

std::string Duration(double s) {
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  if (t >= 3600) {
    std::snprintf(b, sizeof b, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  } else {
    std::snprintf(b, sizeof b, "%ldm%02lds", t / 60, t % 60);
  }
  return b;
}

// "12 done, 1 failed, 2 running, 30 waiting, ETA 4m10s": the ETA assumes the remaining runs go as
// fast as the finished ones did.
std::string ProgressText(const std::string& name, int done, int failed, std::size_t running,
                         std::size_t waiting, double elapsed_s, int finished_here) {
  std::string text = "sweep " + name + ": " + std::to_string(done) + " done, " + std::to_string(failed) +
                     " failed, " + std::to_string(running) + " running, " + std::to_string(waiting) +
                     " waiting";
  if (finished_here > 0 && running + waiting > 0) {
    // Wall time per finished run (parallel runs included) times the runs left.
    text += ", ETA " + Duration(elapsed_s / finished_here * static_cast<double>(running + waiting));
  }
  return text;
}

// Starts args[0] (looked up on PATH) after `redirect` has added its file actions.
template <class Redirect>
pid_t Start(const std::vector<std::string>& args, Redirect redirect, bool child_run = false) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& s : copy) argv.push_back(s.data());
  argv.push_back(nullptr);
  // The children know their sweep: a run started by it ends (recording itself as failed) when the
  // sweep process dies, instead of running on orphaned (see main.cpp, MOPS_SWEEP_PARENT).
  std::vector<std::string> env_copy;
  // Only a local run is tied to this process: sbatch passes its environment on to the Slurm job.
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "MOPS_SWEEP_PARENT=", 18) != 0) env_copy.emplace_back(*e);
  }
  if (child_run) env_copy.push_back("MOPS_SWEEP_PARENT=" + std::to_string(getpid()));
  std::vector<char*> envp;
  for (std::string& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  redirect(&fa);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    const bool slurm = args[0] == "sbatch" || args[0] == "squeue";
    throw Error("cannot start '" + args[0] + "': " + std::strerror(rc) +
                (slurm ? " (is Slurm's client, Debian's slurm-client, installed and on PATH?)" : ""));
  }
  return pid;
}

// Starts a run with its stdout and stderr in `log`.
pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  return Start(
      args,
      [&](posix_spawn_file_actions_t* fa) {
        posix_spawn_file_actions_addopen(fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(fa, 1, 2);
      },
      true);
}

// Runs a command and returns its exit code and what it printed (stdout and stderr together).
std::pair<int, std::string> Capture(const std::vector<std::string>& args) {
  int fds[2];
  if (pipe(fds) != 0) throw Error(std::string("pipe: ") + std::strerror(errno));
  pid_t pid = 0;
  try {
    pid = Start(args, [&](posix_spawn_file_actions_t* fa) {
      posix_spawn_file_actions_adddup2(fa, fds[1], 1);
      posix_spawn_file_actions_adddup2(fa, fds[1], 2);
      posix_spawn_file_actions_addclose(fa, fds[0]);
    });
  } catch (...) {
    close(fds[0]);
    close(fds[1]);
    throw;
  }
  close(fds[1]);
  std::string output;
  char buffer[4096];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    output.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

int RunLocal(const GlobalFlags& flags, const SweepArgs& a, const PreparedSweep& p) {
  const int jobs = a.jobs > 0 ? a.jobs : 1;
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int done = 0, failed = 0;
  ProgressLine progress;
  const Clock::time_point start = Clock::now();
  std::string spawn_error;  // once a run cannot start, none does; the running ones are waited for
  while (next < p.pending.size() || !running.empty()) {
    while (spawn_error.empty() && next < p.pending.size() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = p.pending[next];
      try {
        running[Spawn(RunCommand(flags, a, p, std::to_string(i), (p.out / RunDir(i)).string()),
                      (p.out / (RunDir(i) + ".log")).string())] = i;
        ++next;
      } catch (const std::exception& e) {
        spawn_error = "run " + std::to_string(i) + " could not start: " + e.what();
        LogError(spawn_error + "; waiting for the " + std::to_string(running.size()) + " running runs");
      }
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (ok) {
      ++done;
    } else {
      ++failed;
      // A run killed before it could record its end (SIGKILL, a crash) is recorded as failed here.
      MarkFailedIfRunning(p.out / RunDir(it->second),
                          WIFSIGNALED(status) ? "the run's process was killed by signal " + std::to_string(WTERMSIG(status))
                                              : "the run's process exited with code " + std::to_string(WEXITSTATUS(status)) +
                                                    " without recording its end");
      LogWarning("run " + std::to_string(it->second) + " (" + p.sweep.runs[it->second].label +
                 ") failed; see " + (p.out / (RunDir(it->second) + ".log")).string());
    }
    running.erase(it);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    progress.Update(ProgressText(p.sweep.name, done + p.skipped, failed, running.size(),
                                 p.pending.size() - next, elapsed, done + failed),
                    true);
  }
  progress.Finish();
  std::cout << p.out.string() << std::endl;
  LogInfo(std::to_string(done + p.skipped) + " of " + std::to_string(p.sweep.runs.size()) +
          " runs completed, " + std::to_string(failed) + " failed" +
          (spawn_error.empty() ? std::string()
                               : ", " + std::to_string(p.pending.size() - next) + " not started"));
  if (!spawn_error.empty())
    throw Error(spawn_error + " (completed runs are kept; run the sweep again to resume)");
  return failed == 0 ? 0 : 1;
}

// ---------------------------------------------------------------------------------------- Slurm

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string ShellLine(const std::vector<std::string>& args) {
  std::string line;
  for (const std::string& s : args) line += (line.empty() ? "" : " ") + ShellQuote(s);
  return line;
}

// "0-3,7,9-10": Slurm's array index list for the runs still to do.
std::string IndexRanges(const std::vector<std::size_t>& runs) {
  std::string s;
  for (std::size_t i = 0; i < runs.size();) {
    std::size_t j = i;
    while (j + 1 < runs.size() && runs[j + 1] == runs[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(runs[i]) + (j > i ? "-" + std::to_string(runs[j]) : "");
    i = j + 1;
  }
  return s;
}

std::string SbatchHeader(const SweepArgs& a, const std::string& job_name, const std::string& output) {
  std::ostringstream s;
  s << "#!/bin/bash\n#SBATCH --job-name=" << job_name << "\n#SBATCH --output=" << output << "\n";
  if (!a.partition.empty()) s << "#SBATCH --partition=" << a.partition << "\n";
  if (!a.time.empty()) s << "#SBATCH --time=" << a.time << "\n";
  if (!a.mem.empty()) s << "#SBATCH --mem=" << a.mem << "\n";
  if (a.cpus_per_task > 0) s << "#SBATCH --cpus-per-task=" << a.cpus_per_task << "\n";
  return s.str();
}

// Submits one script; returns the job id `sbatch --parsable` printed ("123" or "123;cluster"), on
// the last line that holds one (warnings may come first).
std::string Submit(const std::vector<std::string>& args) {
  const auto [rc, output] = Capture(args);
  std::string id, line;
  std::istringstream lines(output);
  while (std::getline(lines, line)) {
    const std::string first = line.substr(0, line.find(';'));
    if (!first.empty() && first.find_first_not_of("0123456789") == std::string::npos) id = first;
  }
  if (rc != 0 || id.empty()) {
    throw Error("submitting failed (exit " + std::to_string(rc) + " of " + ShellLine(args) + "): " + output);
  }
  return id;
}

// True while any of the jobs is pending or running.
bool JobsQueued(const std::string& ids) {
  const auto [rc, output] = Capture({"squeue", "--noheader", "--format=%i", "--jobs=" + ids});
  if (rc != 0) {
    // Jobs that finished long ago are purged and make squeue fail with "Invalid job id".
    if (output.find("Invalid job id") != std::string::npos) return false;
    throw Error("squeue failed (exit " + std::to_string(rc) + "): " + output);
  }
  return output.find_first_not_of(" \n") != std::string::npos;
}

int SubmitSlurm(const GlobalFlags& flags, const SweepArgs& a, const PreparedSweep& p) {
  const fs::path slurm = p.out / "slurm";
  fs::create_directories(slurm);
  const std::string self = Self();
  if (p.pending.empty()) {
    LogInfo("every run is completed; nothing to submit");
    std::cout << p.out.string() << std::endl;
    return 0;
  }
  std::string array = IndexRanges(p.pending);
  if (a.throttle > 0) array += "%" + std::to_string(a.throttle);
  std::ostringstream s;
  s << SbatchHeader(a, "mops-" + p.sweep.name, (p.out / "run_%a.log").string());
  s << "#SBATCH --array=" << array << "\n";
  s << "# Written by `mops sweep " << a.file << " --backend slurm`: task i runs run i of the sweep into\n"
    << "# run_i/ of this shared folder. Resubmit with the same command to redo failed or missing runs.\n";
  s << "set -euo pipefail\n";
  // The index comes from Slurm: a marker in the quoted command becomes the shell's expansion.
  const std::string marker = "@MOPS_TASK@";
  std::string command = ShellLine(RunCommand(flags, a, p, marker, (p.out / ("run_" + marker)).string()));
  for (std::size_t at; (at = command.find(marker)) != std::string::npos;) {
    command.replace(at, marker.size(), "'\"${SLURM_ARRAY_TASK_ID}\"'");
  }
  s << "exec " << command << "\n";
  const std::string array_script = s.str();
  WriteFileAtomic(slurm / "array.sbatch", array_script);
  std::ostringstream r;
  r << SbatchHeader(a, "mops-" + p.sweep.name + "-report", (p.out / "report.log").string());
  r << "# Runs after every task of the array has ended, whatever its state (afterany).\n";
  r << "exec " << ShellLine({self, "report", p.out.string()}) << "\n";
  WriteFileAtomic(slurm / "report.sbatch", r.str());
  if (a.dry_run) {
    std::cout << (slurm / "array.sbatch").string() << "\n" << (slurm / "report.sbatch").string() << std::endl;
    return 0;
  }
  const std::string array_id = Submit({"sbatch", "--parsable", (slurm / "array.sbatch").string()});
  const std::string report_id = Submit(
      {"sbatch", "--parsable", "--dependency=afterany:" + array_id, (slurm / "report.sbatch").string()});
  json jobs;
  if (fs::exists(slurm / "jobs.json")) {
    try {
      jobs = json::parse(ReadFile(slurm / "jobs.json"));
    } catch (const std::exception&) {
      jobs = json::object();
    }
  }
  jobs["submissions"].push_back({{"array_job", array_id},
                                 {"report_job", report_id},
                                 {"array", array},
                                 {"submitted", IsoTimeUtc(std::chrono::system_clock::now())}});
  WriteFileAtomic(slurm / "jobs.json", jobs.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  LogInfo("submitted " + std::to_string(p.pending.size()) + " runs as job array " + array_id + " (" + array +
          "), report job " + report_id + " (afterany)");
  if (!a.wait) {
    std::cout << p.out.string() << std::endl;
    return 0;
  }
  // Poll squeue ourselves: `sbatch --wait` polls slowly.
  ProgressLine progress;
  const Clock::time_point start = Clock::now();
  const std::string ids = array_id + "," + report_id;
  int done = 0, failed = 0;
  while (true) {
    const bool queued = JobsQueued(ids);
    done = failed = 0;
    for (std::size_t i : p.pending) {
      const std::string status = RunStatus(p.out / RunDir(i));
      done += status == "completed";
      failed += status == "failed";
    }
    const std::size_t left = p.pending.size() - static_cast<std::size_t>(done + failed);
    progress.Update(ProgressText(p.sweep.name, done + p.skipped, failed, 0, left,
                                 std::chrono::duration<double>(Clock::now() - start).count(), done + failed));
    if (!queued) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  progress.Finish();
  const int not_completed = static_cast<int>(p.pending.size()) - done;
  std::cout << p.out.string() << std::endl;
  LogInfo(std::to_string(done + p.skipped) + " of " + std::to_string(p.sweep.runs.size()) +
          " runs completed, " + std::to_string(not_completed) + " not; logs in " + p.out.string());
  return not_completed == 0 ? 0 : 1;
}

}  // namespace

void AddSweepCommands(CLI::App& app, const GlobalFlags& flags, int* exit_code) {
  static SweepArgs args;
  CLI::App* sweep =
      app.add_subcommand("sweep", "Run every run of a sweep on local processes or Slurm (resumable)");
  sweep->add_option("config", args.file, "Sweep YAML file")->required();
  sweep->add_option("overrides", args.overrides, "key.path=value overrides for every run");
  sweep->add_option("--out", args.out,
                    "Sweep directory (default: sweeps/<name>); shared by every node for Slurm");
  sweep->add_option("--backend", args.backend, "local: a process pool here; slurm: an sbatch job array")
      ->check(CLI::IsMember({"local", "slurm"}));
  sweep->add_option("--jobs", args.jobs, "local: runs at once (default 1)")->check(CLI::PositiveNumber);
  sweep->add_option("--throttle", args.throttle, "slurm: at most K array tasks at once (%K)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--partition", args.partition, "slurm: partition");
  sweep->add_option("--time", args.time, "slurm: time limit per run (e.g. 00:30:00)");
  sweep->add_option("--mem", args.mem, "slurm: memory per run (e.g. 4G)");
  sweep->add_option("--cpus-per-task", args.cpus_per_task, "slurm: CPUs per run (its evaluation threads)")
      ->check(CLI::PositiveNumber);
  sweep->add_flag("--wait", args.wait, "slurm: wait for the jobs to end, showing progress");
  sweep->add_flag("--dry-run", args.dry_run, "slurm: write the sbatch scripts, do not submit");
  sweep->callback([&flags, exit_code] {
    SetLogLevel(flags.quiet ? LogLevel::kError : flags.verbose ? LogLevel::kDebug : LogLevel::kInfo);
    try {
      if (args.backend == "local" && (args.throttle || args.wait || args.dry_run || !args.partition.empty() ||
                                      !args.time.empty() || !args.mem.empty() || args.cpus_per_task)) {
        throw Error(
            "--throttle, --partition, --time, --mem, --cpus-per-task, --wait and --dry-run need --backend "
            "slurm");
      }
      if (args.backend == "slurm" && args.jobs)
        throw Error("--jobs is for --backend local; use --throttle for slurm");
      const PreparedSweep prepared = Prepare(flags, args);
      *exit_code =
          args.backend == "slurm" ? SubmitSlurm(flags, args, prepared) : RunLocal(flags, args, prepared);
    } catch (const ConfigError& e) {
      std::cerr << "error: invalid configuration\n" << e.what() << "\n";
      *exit_code = 2;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      *exit_code = 1;
    }
  });
  static std::string report_dir;
  CLI::App* report =
      app.add_subcommand("report", "Aggregate a sweep's runs into report.md, report.csv and figures/");
  report->add_option("sweep_dir", report_dir, "The directory `mops sweep` printed")
      ->required()
      ->check(CLI::ExistingDirectory);
  report->callback([exit_code] {
    try {
      *exit_code = RunReport(report_dir);
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      *exit_code = 1;
    }
  });
}

}  // namespace mops::cli
