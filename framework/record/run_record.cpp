#include "mops/run_record.hpp"

#include <fcntl.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "mops/error.hpp"
#include "mops/evaluation.hpp"
#include "mops/task.hpp"
#include "mops/experiment.hpp"
#include "mops/plugin.hpp"

namespace mops {
namespace fs = std::filesystem;

void WriteFileAtomic(const fs::path& path, std::string_view content) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp." + std::to_string(getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot write " + path.string() + ": " + std::strerror(errno));
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw Error("cannot write " + path.string() + ": " + reason);
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw Error("cannot write " + path.string() + ": " + reason);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw Error("cannot write " + path.string() + ": " + reason);
  }
}

std::string Base64(std::string_view bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool PlotCosts(const fs::path& png, const std::string& title, const std::vector<double>& values) {
  const fs::path data = png.parent_path() / ("." + png.stem().string() + ".dat");
  const fs::path script = png.parent_path() / ("." + png.stem().string() + ".gp");
  double best = INFINITY, lo = INFINITY, hi = 0;
  std::ostringstream d;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (!std::isfinite(v) || v <= 0) continue;
    best = std::min(best, v);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    d << i << " " << v << " " << best << "\n";
  }
  WriteFileAtomic(data, d.str());
  std::ostringstream g;
  g << "set terminal pngcairo size 800,480\nset output '" << png.string() << "'\n";
  g << "set title '" << title << "'\nset xlabel 'evaluation'\nset ylabel 'cost'\nset grid\n";
  if (hi > 0 && lo > 0 && hi / lo > 100) g << "set logscale y\n";
  g << "plot '" << data.string() << "' using 1:2 with points pt 7 ps 0.3 title 'cost', '' using 1:3 with lines lw 2 title 'best so far'\n";
  WriteFileAtomic(script, g.str());
  const std::string command = "gnuplot '" + script.string() + "' 2>/dev/null";
  const int rc = std::system(command.c_str());
  fs::remove(data);
  fs::remove(script);
  return rc == 0;
}

MachineInfo DescribeMachine() {
  MachineInfo info;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) info.host = host;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) info.cpu = line.substr(colon + 2);
      break;
    }
  }
  info.cores = static_cast<int>(std::thread::hardware_concurrency());
  struct utsname u{};
  if (uname(&u) == 0) info.os = std::string(u.sysname) + " " + u.release + " " + u.machine;
  return info;
}

std::string IsoTimeUtc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

fs::path CreateRunDirectory(const fs::path& out, const std::string& name, std::int64_t seed) {
  std::error_code ec;
  if (!out.empty()) {
    if (fs::exists(out) && !fs::is_empty(out, ec)) {
      throw Error("run directory " + out.string() + " already exists and is not empty; choose another --out " +
                  "or remove it (nothing was overwritten)");
    }
    fs::create_directories(out, ec);
    if (ec) throw Error("cannot create run directory " + out.string() + ": " + ec.message());
    return out;
  }
  const std::time_t tt = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  const fs::path parent = fs::path("runs") / name;
  fs::create_directories(parent, ec);
  if (ec) throw Error("cannot create " + parent.string() + ": " + ec.message());
  const std::string base = std::string(stamp) + "_seed" + std::to_string(seed);
  for (int i = 0; i < 10000; ++i) {
    const fs::path candidate = parent / (i == 0 ? base : base + "_" + std::to_string(i));
    // create_directory is atomic: two runs started in the same second get different directories.
    if (fs::create_directory(candidate, ec)) return candidate;
    if (ec) throw Error("cannot create run directory " + candidate.string() + ": " + ec.message());
  }
  throw Error("cannot find a free run directory name under " + parent.string());
}

RunRecord::RunRecord(fs::path directory, const Experiment& experiment, std::string command_line)
    : directory_(std::move(directory)),
      start_wall_(std::chrono::system_clock::now()),
      start_steady_(std::chrono::steady_clock::now()) {
  WriteFileAtomic(directory_ / "config.yaml", ToYaml(experiment.resolved));
  ConfigNode overrides = ConfigNode::Sequence();
  for (const Override& o : experiment.composed.overrides) overrides.Append(ConfigNode::Scalar(o.text, {}, true));
  WriteFileAtomic(directory_ / "overrides.yaml", ToYaml(overrides));

  const MachineInfo machine = DescribeMachine();
  nlohmann::json j;
  j["name"] = experiment.settings.name;
  j["method"] = experiment.method();
  j["seed"] = experiment.settings.seed;
  j["config_file"] = fs::absolute(experiment.composed.file).string();
  j["command_line"] = command_line;
  j["overrides"] = nlohmann::json::array();
  for (const Override& o : experiment.composed.overrides) j["overrides"].push_back(o.text);
  j["presets"] = nlohmann::json::object();
  for (const PresetChoice& p : experiment.composed.presets) {
    j["presets"][p.group] = {{"name", p.name}, {"file", p.file.string()}};
  }
  j["plugins"] = nlohmann::json::array();
  for (const auto& [kind, selection] : experiment.plugins) {
    j["plugins"].push_back({{"kind", PluginKindName(kind)},
                            {"name", selection.name},
                            {"path", selection.library_path.string()},
                            {"fingerprint", selection.fingerprint}});
  }
  j["mops_version"] = MOPS_VERSION_STRING;
  j["host_fingerprint"] = std::string(HostFingerprint());
  j["machine"] = {{"host", machine.host}, {"cpu", machine.cpu}, {"cores", machine.cores}, {"os", machine.os}};
  j["start_time"] = IsoTimeUtc(start_wall_);
  j["pid"] = static_cast<long long>(getpid());
  base_json_ = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  Write("running", "", "", false);
  csv_ = std::fopen((directory_ / "evaluations.csv").c_str(), "w");
  if (csv_ == nullptr) throw Error("cannot write " + (directory_ / "evaluations.csv").string() + ": " + std::strerror(errno));
  std::fputs(kEvaluationsHeader, csv_);
  std::fflush(csv_);
}

RunRecord::~RunRecord() {
  if (csv_ != nullptr) std::fclose(csv_);
}

bool MarkFailedIfRunning(const fs::path& directory, const std::string& message) {
  try {
    const fs::path file = directory / "run.json";
    nlohmann::json j = nlohmann::json::parse(ReadFile(file));
    if (!j.is_object() || j.value("status", "") != "running") return false;
    j["status"] = "failed";
    j["message"] = message;
    j["end_time"] = IsoTimeUtc(std::chrono::system_clock::now());
    WriteFileAtomic(file, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::string NumberText(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string JsonNumberText(double v) { return std::isfinite(v) ? NumberText(v) : "null"; }

std::string ShortNumberText(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string CsvField(std::string_view s) {
  if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

bool ReadCsvRecord(std::istream& in, std::vector<std::string>* fields, std::size_t max_bytes) {
  fields->assign(1, std::string());
  bool quoted = false, any = false;
  std::size_t bytes = 0;
  for (int ch; (ch = in.get()) != std::char_traits<char>::eof();) {
    any = true;
    const char c = static_cast<char>(ch);
    if (++bytes > max_bytes) {  // cut: skip to the end of the physical line
      while ((ch = in.get()) != std::char_traits<char>::eof() && ch != '\n') {
      }
      return true;
    }
    if (quoted) {
      if (c == '"') {
        if (in.peek() == '"') {
          in.get();
          fields->back() += '"';
        } else {
          quoted = false;
        }
      } else {
        fields->back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields->emplace_back();
    } else if (c == '\n') {
      if (!fields->back().empty() && fields->back().back() == '\r') fields->back().pop_back();
      return true;
    } else {
      fields->back() += c;
    }
  }
  return any;
}

void RunRecord::AppendEvaluations(int attempt, const std::vector<Evaluation>& batch, std::string_view stage) {
  std::string rows;
  for (const Evaluation& r : batch) {
    std::string terms, px;
    for (const auto& [name, value] : r.terms) terms += (terms.empty() ? "" : ";") + name + "=" + NumberText(value);
    for (double v : r.x) px += (px.empty() ? "" : ";") + NumberText(v);
    char timing[160];
    std::snprintf(timing, sizeof timing, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", r.seconds, r.program_s, r.compile_s, r.solve_s,
                  r.simulate_s, r.cost_s);
    char violation[32];
    std::snprintf(violation, sizeof violation, "%.3g", r.violation);
    rows += std::to_string(attempt) + "," + std::to_string(r.index) + "," + NumberText(r.value) + "," +
            (r.ok ? "1" : "0") + "," + (r.solve_status.empty() ? std::string("-") : r.solve_status) + "," + violation +
            "," + std::to_string(r.solve_iterations) + "," + timing + "," + CsvField(terms) + "," + CsvField(r.error) + "," + CsvField(px) + "," +
            CsvField(stage) + "\n";
  }
  std::fputs(rows.c_str(), csv_);
  std::fflush(csv_);
}

void RunRecord::WriteResult(const RunResult& r) {
  using json = nlohmann::ordered_json;
  auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["method"] = r.method;
  j["seed"] = r.seed;
  j["task"] = r.task.empty() ? json(nullptr) : json(r.task);
  j["target"] = r.target ? number(*r.target) : json(nullptr);
  j["success"] = r.success;
  j["best_cost"] = r.best_cost ? number(*r.best_cost) : json(nullptr);
  j["max_error"] = number(r.max_error);
  const double performance = r.best_cost ? NormalisedPerformance(*r.best_cost, r.max_error) : NAN;
  j["normalised_performance"] = number(performance);
  j["best_attempt"] = r.best_attempt ? json(*r.best_attempt) : json(nullptr);
  j["attempts"] = r.attempts;
  j["evaluations"] = r.evaluations;
  j["wall_s"] = r.wall_s;
  j["best_params"] = json::parse(r.best_params_json.empty() ? "null" : r.best_params_json);
  j["outcome"] = json::parse(r.outcome_json.empty() ? "null" : r.outcome_json);
  if (!r.image.empty()) j["image"] = r.image;
  j["cost_terms"] = json::object();
  for (const auto& [name, value] : r.cost_terms) j["cost_terms"][name] = number(value);
  j["per_attempt"] = json::parse(r.per_attempt_json.empty() ? "[]" : r.per_attempt_json);
  if (!r.extra_json.empty()) {
    const json extra = json::parse(r.extra_json);
    for (const auto& [key, value] : extra.items()) j[key] = value;
  }
  const std::string text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  WriteFileAtomic(directory_ / "result.json", text);
  result_json_ = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void RunRecord::Finish(std::string_view status, std::string_view message, std::string_view summary_json) {
  Write(status, message, summary_json, true);
}

void RunRecord::Write(std::string_view status, std::string_view message, std::string_view summary_json,
                      bool finished) {
  nlohmann::json j = nlohmann::json::parse(base_json_);
  j["status"] = std::string(status);
  if (!message.empty()) j["message"] = std::string(message);
  if (finished) {
    j["end_time"] = IsoTimeUtc(std::chrono::system_clock::now());
    j["duration_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_steady_).count();
  }
  if (!summary_json.empty()) j["summary"] = nlohmann::json::parse(summary_json);
  WriteFileAtomic(directory_ / "run.json", j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace mops
