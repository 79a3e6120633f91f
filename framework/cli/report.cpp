// `mops report`: a sweep's runs as a table (report.md, report.csv) and the paper's figures
// (figures/: normalised performance per task, cost over evaluations per task), drawn by gnuplot.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "mops/error.hpp"
#include "mops/experiment.hpp"
#include "mops/html.hpp"
#include "mops/log.hpp"
#include "mops/run_record.hpp"

namespace mops::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::vector<std::string> SplitLabel(const std::string& label) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(label);
  while (std::getline(in, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

std::string Join(const std::vector<std::string>& parts) {
  std::string s;
  for (const std::string& p : parts) s += (s.empty() ? "" : ",") + p;
  return s;
}

// Best cost so far after each evaluation of a run (every attempt, in order), from evaluations.csv.
std::vector<double> BestSoFar(const fs::path& csv) {
  std::ifstream in(csv, std::ios::binary);
  std::vector<std::string> header, f;
  if (!ReadCsvRecord(in, &header)) return {};
  std::size_t column = header.size(), stage = header.size();
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "cost" || header[i] == "value") column = i;
    if (header[i] == "stage") stage = i;
  }
  if (column == header.size()) return {};
  std::vector<double> best;
  double b = INFINITY;
  while (ReadCsvRecord(in, &f)) {
    if (f.size() <= column) continue;
    if (stage < f.size() && f[stage] == "validate") continue;  // re-evaluations, not the optimiser's
    const double v = std::strtod(f[column].c_str(), nullptr);
    if (std::isfinite(v)) b = std::min(b, v);
    best.push_back(b);
  }
  return best;
}

struct Stats {
  double mean = NAN, std = 0;
};

Stats MeanStd(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double q = 0;
  for (double x : v) q += (x - m) * (x - m);
  s.mean = m;
  s.std = v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0;
  // Equal values (a deterministic method over seeds) have no spread, not a rounding residue.
  if (std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); })) s.std = 0;
  return s;
}

struct Group {
  std::string task;    // the runs' task ("" for a task-less run, e.g. method bbo)
  std::string series;  // the label without the seed and the task: what the group compares
  std::vector<double> costs, evaluations, walls, performances;
  std::vector<std::vector<double>> curves;  // best so far per run
  std::set<double> max_errors;
  int successes = 0, runs = 0;
  int programs_ran = 0;  // runs whose first program gave plans (the paper's Table 1 measure)
  int with_programs = 0;  // runs that record attempts (a bbo run has no program)
  // Per run that records attempts: after attempt k (feedback round k), whether its best so far
  // met the target. A run that succeeded stops there; later rounds count it as a success.
  std::vector<std::vector<bool>> rounds;
};

// The fraction of `g`'s runs that met the target within feedback round k, for k < `rounds`; NaN
// where some run has no round k (it failed its last attempt before: its method allowed no more).
std::vector<double> SuccessByRound(const Group& g, std::size_t rounds) {
  std::vector<double> rate(g.rounds.empty() ? 0 : rounds, NAN);
  for (std::size_t k = 0; k < rate.size(); ++k) {
    int met = 0;
    bool all_have_it = true;
    for (const auto& r : g.rounds) {
      all_have_it = all_have_it && (k < r.size() || (!r.empty() && r.back()));
      met += !r.empty() && r[std::min(k, r.size() - 1)];
    }
    if (all_have_it) rate[k] = static_cast<double>(met) / static_cast<double>(g.rounds.size());
  }
  return rate;
}

// The most attempts any run of any group made.
std::size_t MostRounds(const std::map<std::string, Group>& groups) {
  std::size_t most = 0;
  for (const auto& [key, g] : groups) {
    for (const auto& r : g.rounds) most = std::max(most, r.size());
  }
  return most;
}

// What the figures and tables call a compared setting: the sweep's `legends:` entry, else the
// setting itself ("(all)" when the sweep compares nothing).
std::map<std::string, std::string> g_legends;
std::string Legend(const std::string& series) {
  const auto it = g_legends.find(series);
  if (it != g_legends.end()) return it->second;
  return series.empty() ? "(all)" : series;
}

std::string GnuplotString(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// Runs a gnuplot script in `dir` (so that it and its data stay together and relocatable); the
// script draws `stem`.png and `stem`.svg. Returns false when gnuplot fails or is missing.
bool Gnuplot(const fs::path& dir, const std::string& stem, const std::string& plot) {
  std::ostringstream g;
  g << "# Drawn by `mops report`; rerun with: gnuplot " << stem << ".gp\n";
  g << "set termoption noenhanced\n";
  g << plot;
  g << "set terminal pngcairo size 960,540 noenhanced\nset output '" << stem << ".png'\nreplot\n";
  g << "set terminal svg size 960,540 dynamic noenhanced\nset output '" << stem
    << ".svg'\nreplot\nunset output\n";
  WriteFileAtomic(dir / (stem + ".gp"), g.str());
  const std::string command =
      "cd '" + dir.string() + "' && gnuplot '" + stem + ".gp' > '" + stem + ".log' 2>&1";
  const int rc = std::system(command.c_str());
  if (rc != 0) {
    LogWarning("gnuplot failed on " + (dir / (stem + ".gp")).string() + "; see " +
               (dir / (stem + ".log")).string());
    return false;
  }
  fs::remove(dir / (stem + ".log"));
  return true;
}

// The paper's bar chart: normalised performance per task, one bar per compared setting, ±1.96 std.
bool PerformanceFigure(const fs::path& dir, const std::vector<std::string>& tasks,
                       const std::vector<std::string>& series, const std::map<std::string, Group>& groups) {
  std::ostringstream d;
  d << "# task";
  for (const std::string& s : series) d << " \"" << s << "\" ci";
  d << "\n";
  for (const std::string& t : tasks) {
    d << GnuplotString(t.empty() ? "(no task)" : t);
    for (const std::string& s : series) {
      const auto it = std::find_if(groups.begin(), groups.end(),
                                   [&](const auto& g) { return g.second.task == t && g.second.series == s; });
      if (it == groups.end() || it->second.performances.empty()) {
        d << " NaN NaN";
      } else {
        const Stats st = MeanStd(it->second.performances);
        d << " " << st.mean << " " << 1.96 * st.std;
      }
    }
    d << "\n";
  }
  WriteFileAtomic(dir / "performance.dat", d.str());
  std::ostringstream p;
  p << "set title 'normalised performance (mean, error bars 1.96 std over seeds)'\n";
  p << "set ylabel '1 - log(1 + cost) / log(1 + max error)'\nset yrange [0:1.05]\nset grid ytics\n";
  p << "set style data histograms\nset style histogram errorbars gap 2 lw 1\n";
  p << "set style fill solid 0.8 border -1\nset boxwidth 0.9\nset key outside below center horizontal\n";
  p << "plot ";
  for (std::size_t i = 0; i < series.size(); ++i) {
    p << (i ? ", " : "") << "'performance.dat' using " << 2 + 2 * i << ":" << 3 + 2 * i
      << (i == 0 ? ":xtic(1)" : "") << " title " << GnuplotString(Legend(series[i]));
  }
  p << "\n";
  return Gnuplot(dir, "performance", p.str());
}

// The raw costs beside the normalised ones: the median best cost per task and setting on a log
// axis, error bars from the 25th to the 75th percentile over seeds, the success target drawn.
bool RawCostFigure(const fs::path& dir, const std::vector<std::string>& tasks, const std::vector<std::string>& series,
                   const std::map<std::string, Group>& groups, const std::map<std::string, double>& targets) {
  std::ostringstream d;
  d << "# task";
  for (const std::string& s : series) d << " \"" << s << "\" q25 q75";
  d << "\n";
  bool any = false;
  double lo = INFINITY, hi = 0;
  for (const std::string& t : tasks) {
    d << GnuplotString(t.empty() ? "(no task)" : t);
    for (const std::string& s : series) {
      const auto it = std::find_if(groups.begin(), groups.end(),
                                   [&](const auto& g) { return g.second.task == t && g.second.series == s; });
      std::vector<double> positive;
      if (it != groups.end()) {
        for (double c : it->second.costs) {
          if (std::isfinite(c) && c > 0) positive.push_back(c);
        }
      }
      if (positive.empty()) {
        d << " NaN NaN NaN";
      } else {
        const double q25 = Quantile(positive, 0.25), q75 = Quantile(positive, 0.75);
        d << " " << Quantile(positive, 0.5) << " " << q25 << " " << q75;
        lo = std::min(lo, q25);
        hi = std::max(hi, q75);
        any = true;
      }
    }
    d << "\n";
  }
  if (!any) return false;
  WriteFileAtomic(dir / "raw_cost.dat", d.str());
  std::ostringstream p;
  p << "set title 'best cost (median over seeds, error bars 25th-75th percentile; dashed: success target)'\n";
  p << "set ylabel 'best cost (log)'\nset logscale y\nset format y '%g'\nset grid ytics\n";
  p << "set style data histograms\nset style histogram errorbars gap 2 lw 1\n";
  p << "set style fill solid 0.8 border -1\nset boxwidth 0.9\nset key outside below center horizontal\n";
  p << "set yrange [" << std::max(lo / 3, 1e-300) << ":" << hi * 3 << "]\n";
  // Each task's target as a short dashed line over its cluster of bars.
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const auto it = targets.find(tasks[i]);
    if (it == targets.end() || !(it->second > 0)) continue;
    p << "set arrow from " << static_cast<double>(i) - 0.45 << "," << it->second << " to " << static_cast<double>(i) + 0.45
      << "," << it->second << " nohead dt 2 lw 2 lc rgb '#228822' front\n";
  }
  p << "plot ";
  for (std::size_t i = 0; i < series.size(); ++i) {
    p << (i ? ", " : "") << "'raw_cost.dat' using " << 2 + 3 * i << ":" << 3 + 3 * i << ":" << 4 + 3 * i
      << (i == 0 ? ":xtic(1)" : "") << " title " << GnuplotString(Legend(series[i]));
  }
  p << "\n";
  return Gnuplot(dir, "raw_cost", p.str());
}

// Best cost over evaluations for one task: median over seeds, band from the 25th to the 75th
// percentile. A run that stopped early (it reached its target) keeps its last best.
// The paper's Fig. 6: per task and compared setting (a cluster), one bar per feedback round, the
// fraction of runs that met the target within it (read from the runs' attempts; no bar where a
// setting's runs ended before that round).
bool RoundsFigure(const fs::path& dir, const std::vector<std::string>& tasks, const std::vector<std::string>& series,
                  const std::map<std::string, Group>& groups) {
  const std::size_t most = MostRounds(groups);
  if (most < 2) return false;
  std::ostringstream d;
  d << "# setting";
  for (std::size_t k = 0; k < most; ++k) d << " round_" << k;
  d << "\n";
  bool any = false;
  for (const std::string& t : tasks) {
    for (const std::string& s : series) {
      for (const auto& [key, g] : groups) {
        if (g.task != t || g.series != s || g.rounds.empty()) continue;
        d << GnuplotString((t.empty() ? std::string("(no task)") : t) + " " + Legend(s));
        for (double v : SuccessByRound(g, most)) d << " " << (std::isfinite(v) ? Fmt(v) : std::string("NaN"));
        d << "\n";
        any = true;
      }
    }
  }
  if (!any) return false;
  WriteFileAtomic(dir / "rounds.dat", d.str());
  std::ostringstream p;
  p << "set title 'success by feedback round (best of attempts 1..k+1 met the target)'\n";
  p << "set ylabel 'success rate'\nset yrange [0:1.05]\nset grid ytics\n";
  p << "set style data histograms\nset style histogram clustered gap 1\n";
  p << "set style fill solid 0.8 border -1\nset boxwidth 0.9\nset xtics rotate by -30\n";
  p << "set key outside below center horizontal\nplot ";
  for (std::size_t k = 0; k < most; ++k) {
    p << (k ? ", " : "") << "'rounds.dat' using " << k + 2 << (k == 0 ? ":xtic(1)" : "") << " title 'round " << k << "'";
  }
  p << "\n";
  return Gnuplot(dir, "rounds", p.str());
}

bool CostFigure(const fs::path& dir, const std::string& stem, const std::string& task,
                const std::vector<const Group*>& groups) {
  std::ostringstream plot;
  bool any = false, positive = true;
  double lo = INFINITY, hi = 0;
  std::ostringstream p;
  std::size_t k = 0;
  for (const Group* g : groups) {
    std::size_t length = 0;
    for (const auto& c : g->curves) length = std::max(length, c.size());
    if (length == 0) continue;
    const std::string data = stem + "_" + std::to_string(k) + ".dat";
    std::ostringstream d;
    d << "# evaluation median q25 q75 (" << g->series << ")\n";
    for (std::size_t i = 0; i < length; ++i) {
      std::vector<double> at;
      for (const auto& c : g->curves) {
        if (!c.empty()) at.push_back(c[std::min(i, c.size() - 1)]);
      }
      std::vector<double> finite;
      for (double v : at) {
        if (std::isfinite(v)) finite.push_back(v);
      }
      if (finite.empty()) continue;
      const double med = Quantile(finite, 0.5), q25 = Quantile(finite, 0.25), q75 = Quantile(finite, 0.75);
      d << i + 1 << " " << med << " " << q25 << " " << q75 << "\n";
      positive &= q25 > 0;
      lo = std::min(lo, q25);
      hi = std::max(hi, q75);
    }
    WriteFileAtomic(dir / data, d.str());
    const std::string title = Legend(g->series);
    if (length == 1) {  // a single-evaluation method (CaP): a marker with its spread, not an invisible line
      p << (any ? ", " : "") << "'" << data << "' using 1:2:3:4 with yerrorbars pt 7 ps 1.5 lc " << k + 1
        << " title " << GnuplotString(title);
    } else {
      p << (any ? ", " : "") << "'" << data << "' using 1:3:4 with filledcurves fs transparent solid 0.2 lc "
        << k + 1 << " notitle, '" << data << "' using 1:2 with lines lw 2 lc " << k + 1 << " title "
        << GnuplotString(title);
    }
    any = true;
    ++k;
  }
  if (!any) return false;
  plot << "set title "
       << GnuplotString("best cost over evaluations" + (task.empty() ? "" : ": " + task) +
                        " (median over seeds, band 25th-75th percentile)")
       << "\n";
  plot << "set xlabel 'evaluation'\nset ylabel 'best cost so far'\nset grid\nset key top right\n";
  // A single-evaluation marker clear of the axis, and the axis from the first evaluation (not the
  // tic before it: -200 on a 1000-evaluation plot).
  plot << "set offsets graph 0.02, 0, 0, 0\nset autoscale xfix\n";
  if (positive && hi / lo > 100) plot << "set logscale y\n";
  plot << "plot " << p.str() << "\n";
  return Gnuplot(dir, stem, plot.str());
}

// One run of the sweep as the HTML page lists it.
struct RunRow {
  std::string label, dir, status, message;
  bool has_result = false, success = false, has_page = false;
  double best_cost = NAN, performance = NAN, evaluations = NAN, wall = NAN;
  std::string image;  // data: URI of its picture ("" when none)
};

std::string Cell(double v) {
  return std::isfinite(v) ? "<td data-v=\"" + Fmt(v) + "\">" + Fmt(v) + "</td>" : std::string("<td data-v=\"\">–</td>");
}

const char* kSortScript = R"js(
// Click a column's header to sort by it (numbers as numbers, blanks last); click again to reverse.
document.querySelectorAll('table.sortable').forEach(function (table) {
  var heads = table.tHead.rows[0].cells;
  Array.prototype.forEach.call(heads, function (th, column) {
    th.addEventListener('click', function () {
      var dir = th.dataset.dir === 'asc' ? 'desc' : 'asc';
      Array.prototype.forEach.call(heads, function (h) { delete h.dataset.dir; });
      th.dataset.dir = dir;
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      function key(row) {
        var cell = row.cells[column];
        var text = cell.dataset.v !== undefined ? cell.dataset.v : cell.textContent;
        var n = parseFloat(text);
        return text === '' ? [2, 0, ''] : isNaN(n) ? [1, 0, text] : [0, n, ''];
      }
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x[0] !== y[0]) return x[0] - y[0];
        var c = x[0] === 0 ? x[1] - y[1] : x[2].localeCompare(y[2]);
        return dir === 'asc' ? c : -c;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
)js";

// report.html: the sweep's tables (sortable), its figures, a card per run linking to its
// run.html, and the missing and failed runs with why. One file; images inlined.
void WriteReportPage(const fs::path& dir, const json& manifest, const std::string& groups_table,
                     const std::vector<std::string>& figures, const std::vector<RunRow>& runs,
                     const std::vector<std::string>& missing, const std::string& max_error_note) {
  using html::Escape;
  const std::string name = manifest.value("name", dir.filename().string());
  std::ostringstream b;
  b << "<h1>Sweep " << Escape(name) << "</h1><dl class=\"facts\"><dt>sweep file</dt><dd><code>"
    << Escape(manifest.value("sweep", "")) << "</code></dd><dt>base experiment</dt><dd><code>"
    << Escape(manifest.value("base", "")) << "</code></dd><dt>runs</dt><dd>" << runs.size() << " planned, "
    << std::count_if(runs.begin(), runs.end(), [](const RunRow& r) { return r.has_result; }) << " with a result, "
    << missing.size() << " missing or failed</dd></dl>";
  b << "<h2>Summary</h2>" << groups_table;
  if (!max_error_note.empty()) b << "<p class=\"note\">" << Escape(max_error_note) << "</p>";
  b << "<h2>Figures</h2>";
  int shown = 0;
  for (const std::string& f : figures) {
    const std::string uri = html::DataUri(dir / (f + ".png"));
    if (uri.empty()) continue;
    b << "<figure><img class=\"picture\" alt=\"" << Escape(f) << "\" src=\"" << uri
      << "\"><figcaption class=\"note\">" << Escape(f) << ".png (SVG, data and gnuplot script beside it)</figcaption></figure>";
    ++shown;
  }
  if (shown == 0) b << "<p class=\"note\">No figures (gnuplot missing or nothing to draw).</p>";
  b << "<h2>Runs</h2><table class=\"sortable\" id=\"runs\"><thead><tr><th>run</th><th>label</th><th>status</th>"
       "<th>success</th><th>best cost</th><th>normalised performance</th><th>evaluations</th><th>wall s</th></tr></thead><tbody>";
  for (const RunRow& r : runs) {
    b << "<tr><td>" << (r.has_page ? "<a href=\"" + Escape(r.dir) + "/run.html\">" + Escape(r.dir) + "</a>" : Escape(r.dir))
      << "</td><td>" << Escape(r.label) << "</td><td>" << Escape(r.status) << "</td><td>"
      << (r.has_result ? (r.success ? "yes" : "no") : "–") << "</td>" << Cell(r.best_cost) << Cell(r.performance)
      << Cell(r.evaluations) << Cell(r.wall) << "</tr>";
  }
  b << "</tbody></table><div class=\"cards\">";
  for (const RunRow& r : runs) {
    if (!r.has_result) continue;
    b << "<div class=\"card run-card\"><div><b>" << Escape(r.label) << "</b></div><div>"
      << "<span class=\"badge " << (r.status == "completed" ? "ok" : "bad") << "\">" << Escape(r.status) << "</span>"
      << (r.success ? "<span class=\"badge ok\">success</span>" : "<span class=\"badge bad\">target missed</span>")
      << "</div><div>best cost " << Escape(Fmt(r.best_cost)) << " · " << Escape(Fmt(r.evaluations)) << " evaluations</div>";
    if (!r.image.empty()) b << "<img alt=\"" << Escape(r.label) << "\" src=\"" << r.image << "\">";
    if (r.has_page) b << "<div><a href=\"" << Escape(r.dir) << "/run.html\">" << Escape(r.dir) << "/run.html</a></div>";
    b << "</div>";
  }
  b << "</div>";
  if (!missing.empty()) {
    b << "<h2>Missing or failed runs (" << missing.size() << ")</h2><ul id=\"missing\">";
    for (const std::string& m : missing) b << "<li>" << Escape(m) << "</li>";
    b << "</ul>";
  }
  WriteFileAtomic(dir / "report.html", html::Page("sweep " + name, b.str(), kSortScript));
}

std::string FileStem(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out.empty() ? "all" : out;
}

}  // namespace

int RunReport(const std::string& sweep_dir) {
  const fs::path dir(sweep_dir);
  if (!fs::exists(dir / "sweep.json")) {
    throw Error(dir.string() +
                " is not a sweep directory (no sweep.json); give the directory `mops sweep` printed");
  }
  const json manifest = json::parse(ReadFile(dir / "sweep.json"));
  g_legends.clear();
  if (manifest.contains("legends") && manifest["legends"].is_object()) {
    for (const auto& [setting, legend] : manifest["legends"].items()) {
      if (legend.is_string()) g_legends[setting] = legend.get<std::string>();
    }
  }
  std::map<std::string, double> targets;  // per task, from its runs' results
  std::map<std::string, Group> groups;
  std::vector<std::string> missing;
  std::vector<std::string> tasks, series;  // in first-seen order
  std::vector<RunRow> rows;
  std::vector<std::string> failed;  // runs with a result whose status is not "completed"
  for (const auto& run : manifest["runs"]) {
    const std::string label = run["label"].get<std::string>();
    RunRow& row = rows.emplace_back();
    row.label = label;
    row.dir = run["dir"].get<std::string>();
    std::vector<std::string> parts;
    for (const std::string& p : SplitLabel(label)) {
      if (p.rfind("seed=", 0) != 0) parts.push_back(p);
    }
    const std::string key = parts.empty() ? "(base)" : Join(parts);
    const fs::path run_dir = dir / run["dir"].get<std::string>();
    const fs::path result = run_dir / "result.json";
    if (!fs::exists(result)) {
      std::string status = "missing";
      if (fs::exists(run_dir / "run.json")) {
        try {
          const json j = json::parse(ReadFile(run_dir / "run.json"));
          status = j.value("status", "unknown");
          if (j.contains("message") && j["message"].is_string()) status += " — " + j["message"].get<std::string>();
        } catch (const std::exception&) {
          status = "unreadable run.json";
        }
      }
      row.status = status;
      missing.push_back(run["dir"].get<std::string>() + " (" + label + "): " + status);
      continue;
    }
    const json r = json::parse(ReadFile(result));
    row.has_result = true;
    row.status = "unknown";
    try {
      const json j = json::parse(ReadFile(run_dir / "run.json"));
      row.status = j.value("status", "unknown");
      if (row.status != "completed") {
        failed.push_back(row.dir + " (" + label + "): " + row.status +
                          (j.contains("message") && j["message"].is_string() ? " — " + j["message"].get<std::string>() : ""));
      }
    } catch (const std::exception&) {
    }
    row.success = r.value("success", false);
    auto number = [&r](const char* key) { return r.contains(key) && r[key].is_number() ? r[key].get<double>() : NAN; };
    row.best_cost = number("best_cost");
    row.performance = number("normalised_performance");
    row.evaluations = number("evaluations");
    row.wall = number("wall_s");
    if (r.contains("image") && r["image"].is_string()) row.image = html::DataUri(run_dir / r["image"].get<std::string>(), 1u << 20);
    row.has_page = fs::exists(run_dir / "run.html");
    if (!row.has_page) {  // a sweep from before run pages, or a run page that was removed
      try {
        WriteRunPage(run_dir);
        row.has_page = true;
      } catch (const std::exception& e) {
        LogWarning(e.what());
      }
    }
    Group& g = groups[key];
    if (g.runs == 0) {
      g.task = r.contains("task") && r["task"].is_string() ? r["task"].get<std::string>() : std::string();
      if (r.contains("target") && r["target"].is_number()) targets[g.task] = r["target"].get<double>();
      g.series = SettingOfLabel(label);
      if (std::find(tasks.begin(), tasks.end(), g.task) == tasks.end()) tasks.push_back(g.task);
      if (std::find(series.begin(), series.end(), g.series) == series.end()) series.push_back(g.series);
    }
    ++g.runs;
    if (r.value("success", false)) ++g.successes;
    // The first reply's program followed the instructions well enough to run: it loaded, gave its
    // parameters and, at least once, a plan (whether the plan was feasible or not).
    if (r.contains("per_attempt") && r["per_attempt"].is_array() && !r["per_attempt"].empty() &&
        r["per_attempt"][0].is_object()) {
      const json& first = r["per_attempt"][0];
      ++g.with_programs;
      const double evaluations = first.contains("evaluations") && first["evaluations"].is_number() ? first["evaluations"].get<double>() : 0;
      const double program_failures = first.contains("program_failures") && first["program_failures"].is_number()
                                          ? first["program_failures"].get<double>()
                                          : 0;
      if (first.value("status", "") == "ok" && program_failures < evaluations) ++g.programs_ran;
      if (r.contains("target") && r["target"].is_number()) {
        const double target = r["target"].get<double>();
        double best = INFINITY;
        std::vector<bool> within;
        for (const json& a : r["per_attempt"]) {
          if (a.is_object() && a.contains("best_cost") && a["best_cost"].is_number())
            best = std::min(best, a["best_cost"].get<double>());
          within.push_back(best <= target);
        }
        g.rounds.push_back(std::move(within));
      }
    }
    if (r.contains("best_cost") && r["best_cost"].is_number())
      g.costs.push_back(r["best_cost"].get<double>());
    if (r.contains("normalised_performance") && r["normalised_performance"].is_number()) {
      g.performances.push_back(r["normalised_performance"].get<double>());
      if (r.contains("max_error") && r["max_error"].is_number())
        g.max_errors.insert(r["max_error"].get<double>());
    }
    g.evaluations.push_back(r.value("evaluations", 0.0));
    g.walls.push_back(r.value("wall_s", 0.0));
    g.curves.push_back(BestSoFar(run_dir / "evaluations.csv"));
  }

  std::ostringstream md, csv;
  // The median best cost beside the mean: where some seeds fail, the mean is the penalty constants'.
  md << "| runs of | n | success | first program ran | best cost (median) | best cost (mean ± 1.96 std) | normalised "
        "performance (mean ± 1.96 std) | evaluations | wall s |\n|---|---|---|---|---|---|---|---|---|\n";
  csv << "group,task,compared,runs,success_rate,cost_mean,cost_ci,performance_mean,performance_ci,max_error,"
         "evaluations_mean,wall_mean,legend,first_program_ran_rate,cost_median,success_by_round\n";
  std::ostringstream table;  // the same table for report.html, sortable
  table << "<table class=\"sortable\" id=\"summary\"><thead><tr><th>runs of</th><th>n</th><th>success</th>"
           "<th>first program ran</th>"
           "<th>best cost (median)</th><th>best cost (mean)</th><th>± 1.96 std</th><th>normalised performance (mean)</th><th>± 1.96 std</th>"
           "<th>evaluations</th><th>wall s</th></tr></thead><tbody>";
  std::set<double> all_max_errors;
  for (const auto& [key, g] : groups) {
    const Stats c = MeanStd(g.costs), e = MeanStd(g.evaluations), w = MeanStd(g.walls);
    const double cost_median = Quantile(g.costs, 0.5);
    // Only runs whose task defines a maximum error have a performance (a task-less bbo run has none).
    const bool has_performance = !g.performances.empty();
    const Stats p = MeanStd(g.performances);
    all_max_errors.insert(g.max_errors.begin(), g.max_errors.end());
    const std::string max_error = g.max_errors.size() == 1 ? Fmt(*g.max_errors.begin()) : "";
    const std::string shown = g_legends.count(g.series) ? key + " — " + g_legends[g.series] : key;
    const std::string ran = g.with_programs > 0 ? std::to_string(g.programs_ran) + "/" + std::to_string(g.with_programs) : "–";
    const double ran_rate = g.with_programs > 0 ? static_cast<double>(g.programs_ran) / g.with_programs : NAN;
    md << "| " << shown << " | " << g.runs << " | " << g.successes << "/" << g.runs << " | " << ran << " | " << Fmt(cost_median) << " | " << Fmt(c.mean)
       << " ± " << Fmt(1.96 * c.std) << " | "
       << (has_performance ? Fmt(p.mean) + " ± " + Fmt(1.96 * p.std) : "–") << " | " << Fmt(e.mean) << " | "
       << Fmt(w.mean) << " |\n";
    csv << '"' << key << "\",\"" << g.task << "\",\"" << g.series << "\"," << g.runs << ","
        << Fmt(static_cast<double>(g.successes) / g.runs) << "," << Fmt(c.mean) << "," << Fmt(1.96 * c.std)
        << "," << (has_performance ? Fmt(p.mean) : "") << "," << (has_performance ? Fmt(1.96 * p.std) : "")
        << "," << max_error << "," << Fmt(e.mean) << "," << Fmt(w.mean) << "," << CsvField(Legend(g.series)) << ","
        << (g.with_programs > 0 ? Fmt(ran_rate) : "") << "," << Fmt(cost_median) << ",";
    const std::vector<double> by_round = SuccessByRound(g, MostRounds(groups));
    for (std::size_t k = 0; k < by_round.size(); ++k) csv << (k ? ";" : "") << (std::isfinite(by_round[k]) ? Fmt(by_round[k]) : "");
    csv << "\n";
    table << "<tr><td>" << html::Escape(shown) << "</td>" << Cell(g.runs) << "<td data-v=\""
          << Fmt(static_cast<double>(g.successes) / g.runs) << "\">" << g.successes << "/" << g.runs << "</td><td data-v=\""
          << (g.with_programs > 0 ? Fmt(ran_rate) : "") << "\">" << html::Escape(ran) << "</td>"
          << Cell(cost_median) << Cell(c.mean) << Cell(1.96 * c.std) << Cell(has_performance ? p.mean : NAN)
          << Cell(has_performance ? 1.96 * p.std : NAN) << Cell(e.mean) << Cell(w.mean) << "</tr>";
  }
  table << "</tbody></table>";
  // Fig. 6 from the runs' own attempts: a run allowed two feedback rounds holds what one with zero
  // or one would have done (its first attempts are theirs, the seeds and replies being the same).
  const std::size_t most_rounds = MostRounds(groups);
  std::ostringstream rounds_md;
  if (most_rounds > 1) {
    rounds_md << "\nSuccess by feedback round (round k: the best of a run's attempts 1..k+1 met the target; a run that "
          "succeeded earlier counts; blank where a run failed its last attempt before round k):\n\n| runs of | n |";
    table << "<h3>Success by feedback round</h3><table class=\"sortable\" id=\"rounds\"><thead><tr><th>runs of</th>"
             "<th>n</th>";
    for (std::size_t k = 0; k < most_rounds; ++k) {
      rounds_md << " round " << k << " |";
      table << "<th>round " << k << "</th>";
    }
    rounds_md << "\n|---|---|";
    table << "</tr></thead><tbody>";
    for (std::size_t k = 0; k < most_rounds; ++k) rounds_md << "---|";
    rounds_md << "\n";
    for (const auto& [key, g] : groups) {
      const std::vector<double> by_round = SuccessByRound(g, most_rounds);
      if (by_round.empty()) continue;
      const std::string shown = g_legends.count(g.series) ? key + " — " + g_legends[g.series] : key;
      const int n = static_cast<int>(g.rounds.size());
      rounds_md << "| " << shown << " | " << n << " |";
      table << "<tr><td>" << html::Escape(shown) << "</td>" << Cell(n);
      for (std::size_t k = 0; k < most_rounds; ++k) {
        if (std::isfinite(by_round[k])) {
          const std::string met = std::to_string(static_cast<int>(std::lround(by_round[k] * n))) + "/" + std::to_string(n);
          rounds_md << " " << met << " |";
          table << "<td data-v=\"" << Fmt(by_round[k]) << "\">" << met << "</td>";
        } else {
          rounds_md << " |";
          table << "<td data-v=\"\">–</td>";
        }
      }
      rounds_md << "\n";
      table << "</tr>";
    }
    table << "</tbody></table>";
  }
  std::string max_error_note;
  if (!all_max_errors.empty()) {
    md << "\nNormalised performance = 1 - log(1 + best cost) / log(1 + max error), clamped to [0, 1]; max "
          "error "
          "(defined by each task plugin, MaxError()):";
    max_error_note = "Normalised performance = 1 - log(1 + best cost) / log(1 + max error), clamped to [0, 1]; max error "
                     "(defined by each task plugin, MaxError()):";
    for (double m : all_max_errors) {
      md << " " << Fmt(m);
      max_error_note += " " + Fmt(m);
    }
    md << ".\n";
    max_error_note += ".";
  }
  md << rounds_md.str();

  // Figures: skipped (with a warning) where gnuplot is missing, never a reason to lose the table.
  std::vector<std::string> figures;
  if (!groups.empty()) {
    const fs::path fig = dir / "figures";
    fs::create_directories(fig);
    const bool any_performance = std::any_of(groups.begin(), groups.end(),
                                             [](const auto& g) { return !g.second.performances.empty(); });
    if (any_performance && PerformanceFigure(fig, tasks, series, groups))
      figures.push_back("figures/performance");
    if (RawCostFigure(fig, tasks, series, groups, targets)) figures.push_back("figures/raw_cost");
    if (RoundsFigure(fig, tasks, series, groups)) figures.push_back("figures/rounds");
    for (const std::string& t : tasks) {
      std::vector<const Group*> of_task;
      for (const std::string& s : series) {
        for (const auto& [key, g] : groups) {
          if (g.task == t && g.series == s) of_task.push_back(&g);
        }
      }
      const std::string stem = "cost_" + FileStem(t);
      if (CostFigure(fig, stem, t, of_task)) figures.push_back("figures/" + stem);
    }
  }
  if (!figures.empty()) {
    md << "\nFigures (PNG and SVG; the .gp scripts and .dat data beside them redraw them):";
    for (const std::string& f : figures) md << " " << f << ".png";
    md << "\n";
  }
  if (!missing.empty()) {
    md << "\nMissing or failed runs (" << missing.size() << "):\n";
    for (const std::string& m : missing) md << "- " << m << "\n";
  }
  if (!failed.empty()) {
    md << "\nRuns that did not complete (their result counts above; " << failed.size() << "):\n";
    for (const std::string& m : failed) md << "- " << m << "\n";
  }
  std::vector<std::string> not_completed = missing;
  not_completed.insert(not_completed.end(), failed.begin(), failed.end());
  WriteReportPage(dir, manifest, table.str(), figures, rows, not_completed, max_error_note);
  WriteFileAtomic(dir / "report.md", md.str());
  WriteFileAtomic(dir / "report.csv", csv.str());
  md << "\n" << (dir / "report.html").string() << "\n";
  std::cout << md.str();
  return missing.empty() ? 0 : 1;
}

}  // namespace mops::cli
