// The HTML building blocks (escaping, inlined images, Python highlighting, line diffs, SVG charts)
// and the run page, built from a run directory's record alone.
#include "mops/html.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "mops/error.hpp"
#include "mops/run_record.hpp"
#include "mops/version.hpp"

namespace mops {
namespace html {
namespace fs = std::filesystem;

std::string Escape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      case '\0': out += "&#xFFFD;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string DataUri(const fs::path& file, std::size_t max_bytes) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const char* mime = ext == ".png" ? "image/png" : ext == ".svg" ? "image/svg+xml" : (ext == ".jpg" || ext == ".jpeg") ? "image/jpeg" : nullptr;
  std::error_code ec;
  if (mime == nullptr || !fs::is_regular_file(file, ec)) return "";
  const auto size = fs::file_size(file, ec);
  if (ec || size == 0 || size > max_bytes) return "";
  try {
    return std::string("data:") + mime + ";base64," + Base64(ReadFile(file));
  } catch (const std::exception&) {
    return "";
  }
}

namespace {

const std::set<std::string_view>& PythonKeywords() {
  static const std::set<std::string_view> k = {
      "False", "None",   "True",    "and",      "as",       "assert", "async", "await",  "break",
      "class", "continue", "def",   "del",      "elif",     "else",   "except", "finally", "for",
      "from",  "global", "if",      "import",   "in",       "is",     "lambda", "nonlocal", "not",
      "or",    "pass",   "raise",   "return",   "try",      "while",  "with",   "yield"};
  return k;
}

const std::set<std::string_view>& PythonBuiltins() {
  static const std::set<std::string_view> b = {"abs",   "all",   "any",   "dict",  "enumerate", "float", "int",
                                               "len",   "list",  "max",   "min",   "print",     "range", "round",
                                               "set",   "sorted", "str",  "sum",   "tuple",     "zip",   "self"};
  return b;
}

bool IdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Writes `text` in class `cls` ("" = plain) into lines: a token that spans lines is closed at
// each line's end and reopened on the next, so every line is one balanced span.
struct LineWriter {
  std::string out;
  bool open_line = false;
  void Begin() {
    if (!open_line) {
      out += "<span class=\"line\">";
      open_line = true;
    }
  }
  void Emit(std::string_view text, std::string_view cls) {
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t nl = text.find('\n', start);
      const std::string_view piece = text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start);
      if (!piece.empty()) {
        Begin();
        if (!cls.empty()) out += "<span class=\"" + std::string(cls) + "\">";
        out += Escape(piece);
        if (!cls.empty()) out += "</span>";
      }
      if (nl == std::string_view::npos) break;
      Begin();
      out += "</span>\n";
      open_line = false;
      start = nl + 1;
    }
  }
  std::string Finish() {
    if (open_line) out += "</span>";
    open_line = false;
    return std::move(out);
  }
};

}  // namespace

std::string HighlightPython(std::string_view code) {
  LineWriter w;
  std::size_t i = 0;
  const std::size_t n = code.size();
  while (i < n) {
    const char c = code[i];
    if (c == '#') {
      std::size_t end = code.find('\n', i);
      if (end == std::string_view::npos) end = n;
      w.Emit(code.substr(i, end - i), "com");
      i = end;
      continue;
    }
    // A string, with its prefix (r, b, f, u and their pairs).
    std::size_t q = i;
    while (q < n && q - i < 2 && std::strchr("rRbBfFuU", code[q]) != nullptr && code[q] != '\0') ++q;
    if (q < n && (code[q] == '\'' || code[q] == '"') && (q == i || !IdentChar(i > 0 ? code[i - 1] : ' '))) {
      const char quote = code[q];
      const bool triple = q + 2 < n && code[q + 1] == quote && code[q + 2] == quote;
      std::size_t j = q + (triple ? 3 : 1);
      while (j < n) {
        if (code[j] == '\\') {
          j += 2;
          continue;
        }
        if (triple) {
          if (j + 2 < n && code[j] == quote && code[j + 1] == quote && code[j + 2] == quote) {
            j += 3;
            break;
          }
        } else if (code[j] == quote) {
          ++j;
          break;
        } else if (code[j] == '\n') {
          break;  // an unterminated string ends at its line
        }
        ++j;
      }
      j = std::min(j, n);
      w.Emit(code.substr(i, j - i), "str");
      i = j;
      continue;
    }
    if (IdentStart(c)) {
      std::size_t j = i;
      while (j < n && IdentChar(code[j])) ++j;
      const std::string_view word = code.substr(i, j - i);
      w.Emit(word, PythonKeywords().count(word) ? "kw" : PythonBuiltins().count(word) ? "bi" : "");
      i = j;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '.' && i + 1 < n && std::isdigit(static_cast<unsigned char>(code[i + 1])))) {
      std::size_t j = i;
      while (j < n && (IdentChar(code[j]) || code[j] == '.' ||
                       ((code[j] == '-' || code[j] == '+') && (code[j - 1] == 'e' || code[j - 1] == 'E'))))
        ++j;
      w.Emit(code.substr(i, j - i), "num");
      i = j;
      continue;
    }
    std::size_t j = i + 1;
    while (j < n && code[j] != '#' && code[j] != '\'' && code[j] != '"' && !IdentChar(code[j]) && code[j] != '.') ++j;
    w.Emit(code.substr(i, j - i), "");
    i = j;
  }
  return w.Finish();
}

namespace {

std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) {
      lines.push_back(text.substr(start));
      break;
    }
    lines.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

}  // namespace

std::string LineDiff(std::string_view before, std::string_view after, int* added, int* removed,
                     std::size_t max_cells) {
  const std::vector<std::string_view> a = Lines(before), b = Lines(after);
  if (added) *added = 0;
  if (removed) *removed = 0;
  const std::size_t n = a.size(), m = b.size();
  if ((n + 1) * (m + 1) > max_cells) {
    return "<span class=\"note\">(" + std::to_string(n) + " and " + std::to_string(m) +
           " lines: too long to diff here)</span>";
  }
  // Longest common subsequence of lines, from the end, so the walk below goes forwards.
  std::vector<int> lcs((n + 1) * (m + 1), 0);
  auto at = [&](std::size_t i, std::size_t j) -> int& { return lcs[i * (m + 1) + j]; };
  for (std::size_t i = n; i-- > 0;) {
    for (std::size_t j = m; j-- > 0;) {
      at(i, j) = a[i] == b[j] ? at(i + 1, j + 1) + 1 : std::max(at(i + 1, j), at(i, j + 1));
    }
  }
  std::string out;
  auto line = [&](const char* cls, char mark, std::string_view text) {
    out += std::string("<span class=\"") + cls + "\">" + mark + " " + Escape(text) + "</span>\n";
  };
  std::size_t i = 0, j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && a[i] == b[j]) {
      line("same", ' ', a[i]);
      ++i;
      ++j;
    } else if (i < n && (j == m || at(i + 1, j) >= at(i, j + 1))) {
      line("del", '-', a[i++]);
      if (removed) ++*removed;
    } else {
      line("add", '+', b[j++]);
      if (added) ++*added;
    }
  }
  return out;
}

namespace {

std::string Num(double v, int digits = 4) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string Coord(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// "Nice" linear ticks (1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> LinearTicks(double lo, double hi, int wanted = 6) {
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / wanted;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    step = f * magnitude;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) ticks.push_back(std::abs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}

}  // namespace

std::string Svg(const Chart& chart) {
  const double left = 72, right = 16, top = chart.title.empty() ? 14 : 30, bottom = 44;
  const double w = chart.width, h = chart.height, pw = w - left - right, ph = h - top - bottom;
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  bool positive = true;
  for (const Series& s : chart.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      xlo = std::min(xlo, s.x[i]);
      xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]);
      yhi = std::max(yhi, s.y[i]);
      positive &= s.y[i] > 0;
    }
  }
  if (chart.target && std::isfinite(*chart.target) && std::isfinite(ylo)) {
    ylo = std::min(ylo, *chart.target);
    yhi = std::max(yhi, *chart.target);
    positive &= *chart.target > 0;
  }
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" role=\"img\" width=\"" << chart.width
    << "\" height=\"" << chart.height << "\" viewBox=\"0 0 " << chart.width << " " << chart.height << "\">";
  o << "<title>" << Escape(chart.title.empty() ? chart.y_label : chart.title) << "</title>";
  o << "<rect x=\"0\" y=\"0\" width=\"" << w << "\" height=\"" << h << "\" fill=\"#fff\"/>";
  if (!chart.title.empty())
    o << "<text x=\"" << Coord(w / 2) << "\" y=\"18\" text-anchor=\"middle\" class=\"ctitle\">" << Escape(chart.title) << "</text>";
  if (!std::isfinite(xlo)) {
    o << "<text x=\"" << Coord(w / 2) << "\" y=\"" << Coord(h / 2) << "\" text-anchor=\"middle\">no finite values</text></svg>";
    return o.str();
  }
  const bool log = positive && yhi / ylo > 100;
  auto ty = [&](double y) { return log ? std::log10(y) : y; };
  double ya = ty(ylo), yb = ty(yhi);
  if (yb - ya < 1e-12 * std::max(1.0, std::abs(ya))) {
    ya -= log ? 0.5 : std::max(0.5, std::abs(ya) * 0.1);
    yb += log ? 0.5 : std::max(0.5, std::abs(yb) * 0.1);
  } else {
    const double pad = 0.04 * (yb - ya);
    ya -= pad;
    yb += pad;
  }
  if (xhi - xlo < 1e-12) {
    xlo -= 0.5;
    xhi += 0.5;
  }
  auto px = [&](double x) { return left + (x - xlo) / (xhi - xlo) * pw; };
  auto py = [&](double y) { return top + ph - (ty(y) - ya) / (yb - ya) * ph; };
  // Axes, grid, ticks.
  o << "<g class=\"axes\">";
  std::vector<double> yticks;
  if (log) {
    const int d0 = static_cast<int>(std::ceil(ya)), d1 = static_cast<int>(std::floor(yb));
    const int stride = std::max(1, (d1 - d0 + 1 + 7) / 8);
    for (int d = d0; d <= d1; d += stride) yticks.push_back(std::pow(10.0, d));
  } else {
    yticks = LinearTicks(ya, yb);
  }
  for (double t : yticks) {
    const double y = py(t);
    if (y < top - 0.5 || y > top + ph + 0.5) continue;
    o << "<line x1=\"" << Coord(left) << "\" x2=\"" << Coord(left + pw) << "\" y1=\"" << Coord(y) << "\" y2=\"" << Coord(y)
      << "\" class=\"grid\"/><text x=\"" << Coord(left - 6) << "\" y=\"" << Coord(y + 4) << "\" text-anchor=\"end\">"
      << Num(t, 3) << "</text>";
  }
  for (double t : LinearTicks(xlo, xhi)) {
    const double x = px(t);
    if (x < left - 0.5 || x > left + pw + 0.5) continue;
    o << "<line x1=\"" << Coord(x) << "\" x2=\"" << Coord(x) << "\" y1=\"" << Coord(top) << "\" y2=\"" << Coord(top + ph)
      << "\" class=\"grid\"/><text x=\"" << Coord(x) << "\" y=\"" << Coord(top + ph + 16) << "\" text-anchor=\"middle\">"
      << Num(t, 6) << "</text>";
  }
  o << "<rect x=\"" << Coord(left) << "\" y=\"" << Coord(top) << "\" width=\"" << Coord(pw) << "\" height=\"" << Coord(ph)
    << "\" fill=\"none\" stroke=\"#444\"/>";
  o << "<text x=\"" << Coord(left + pw / 2) << "\" y=\"" << Coord(h - 8) << "\" text-anchor=\"middle\">"
    << Escape(chart.x_label) << "</text>";
  o << "<text transform=\"translate(14," << Coord(top + ph / 2) << ") rotate(-90)\" text-anchor=\"middle\">"
    << Escape(chart.y_label + (log ? " (log)" : "")) << "</text></g>";
  if (chart.target && std::isfinite(*chart.target)) {
    const double y = py(*chart.target);
    o << "<line x1=\"" << Coord(left) << "\" x2=\"" << Coord(left + pw) << "\" y1=\"" << Coord(y) << "\" y2=\"" << Coord(y)
      << "\" stroke=\"#2a2\" stroke-dasharray=\"6 4\"/><text x=\"" << Coord(left + 4) << "\" y=\"" << Coord(y - 4)
      << "\" fill=\"#2a2\">target " << Num(*chart.target) << "</text>";
  }
  // Series.
  double legend_x = left + pw - 8;
  int legend_row = 0;
  for (const Series& s : chart.series) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) idx.push_back(i);
    }
    if (idx.empty()) continue;
    if (s.line) {
      o << "<polyline fill=\"none\" stroke=\"" << Escape(s.color) << "\" stroke-width=\"2\" points=\"";
      for (std::size_t i : idx) o << Coord(px(s.x[i])) << "," << Coord(py(s.y[i])) << " ";
      o << "\"/>";
    } else {
      const std::size_t stride = std::max<std::size_t>(1, (idx.size() + chart.max_points - 1) / chart.max_points);
      o << "<path fill=\"none\" stroke=\"" << Escape(s.color) << "\" stroke-width=\"3\" stroke-linecap=\"round\" d=\"";
      for (std::size_t k = 0; k < idx.size(); k += stride) {
        const std::size_t i = idx[k];
        o << "M" << Coord(px(s.x[i])) << " " << Coord(py(s.y[i])) << "h0";
      }
      o << "\"/>";
    }
    const double ly = top + 14 + 16 * legend_row++;
    o << "<text x=\"" << Coord(legend_x) << "\" y=\"" << Coord(ly) << "\" text-anchor=\"end\" fill=\"" << Escape(s.color)
      << "\" class=\"legend\">" << Escape(s.label) << "</text>";
  }
  o << "</svg>";
  return o.str();
}

std::string Page(std::string_view title, std::string_view body, std::string_view script) {
  std::string p = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                  "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                  "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
                  "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">"
                  "<title>";
  p += Escape(title);
  p += "</title><style>\n"
       "body{font:14px/1.45 system-ui,sans-serif;margin:0 auto;max-width:1180px;padding:16px 24px;color:#222}\n"
       "h1{font-size:22px;margin:4px 0 8px}h2{font-size:18px;margin:20px 0 6px;border-bottom:1px solid #ddd}\n"
       "h3{font-size:15px;margin:14px 0 4px}\n"
       "pre,code,.code{font:12.5px/1.4 ui-monospace,Menlo,Consolas,monospace}\n"
       "pre{background:#f6f8fa;border:1px solid #e1e4e8;padding:8px;overflow:auto;max-height:520px;"
       "white-space:pre-wrap;word-break:break-word}\n"
       ".code{counter-reset:ln;white-space:pre}\n"
       ".code .line::before{counter-increment:ln;content:counter(ln);display:inline-block;"
       "width:3em;margin-right:1em;color:#999;text-align:right}\n"
       ".kw{color:#a626a4;font-weight:600}.bi{color:#4078f2}.str{color:#50a14f}.com{color:#8a8a8a;font-style:italic}"
       ".num{color:#986801}\n"
       ".diff span{display:inline-block;width:100%}.diff .add{background:#e6ffed}.diff .del{background:#ffeef0}"
       ".diff .same{color:#666}\n"
       ".badge{display:inline-block;padding:1px 8px;border-radius:10px;font-size:12px;color:#fff;background:#888;"
       "margin-right:4px}.ok{background:#2a8a3a}.bad{background:#c0392b}.warn{background:#b9770e}\n"
       ".error{background:#fff0f0;border:1px solid #e0a0a0;padding:6px 10px;white-space:pre-wrap}\n"
       "table{border-collapse:collapse;margin:6px 0}td,th{border:1px solid #ddd;padding:3px 8px;text-align:left;"
       "vertical-align:top}th{background:#f3f3f3}\n"
       "table.sortable th{cursor:pointer;user-select:none}table.sortable th[data-dir=asc]::after{content:' \\25B2'}"
       "table.sortable th[data-dir=desc]::after{content:' \\25BC'}\n"
       "dl.facts{display:grid;grid-template-columns:max-content 1fr;gap:2px 14px;margin:6px 0}dl.facts dt{color:#666}"
       "dl.facts dd{margin:0}\n"
       "img.picture{max-width:100%;border:1px solid #ddd}img.scene{max-width:420px}figure{margin:6px 0}svg.chart{max-width:100%;height:auto}\n"
       "svg.chart text{font:11px system-ui,sans-serif;fill:#333}svg.chart .ctitle{font-size:13px}"
       "svg.chart .grid{stroke:#eee}\n"
       ".row{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}\n"
       ".cards{display:grid;grid-template-columns:repeat(auto-fill,minmax(250px,1fr));gap:12px}\n"
       ".card{border:1px solid #ddd;border-radius:6px;padding:8px;overflow-wrap:anywhere}.card img{width:100%;border:1px solid #eee}\n"
       ".note{color:#666}details>summary{cursor:pointer;margin:4px 0}\n"
       ".msg{margin:6px 0}.msg .role{font-weight:600;color:#555}\n"
       "</style></head><body>\n";
  p += body;
  if (!script.empty()) {
    p += "<script>\n";
    p += script;
    p += "\n</script>";
  }
  p += "\n<footer class=\"note\"><hr>Written by mops " MOPS_VERSION_STRING
       "; self-contained: it loads nothing from the network.</footer>\n</body></html>\n";
  return p;
}

}  // namespace html

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using html::Escape;

json ReadJson(const fs::path& file) {
  try {
    return json::parse(ReadFile(file));
  } catch (const std::exception&) {
    return json();
  }
}

std::string Text(const json& j, const char* key, const std::string& fallback = "") {
  if (!j.is_object() || !j.contains(key)) return fallback;
  const json& v = j[key];
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return fallback;
  if (v.is_number_float()) return ShortNumberText(v.get<double>());
  return v.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::optional<double> Number(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

std::string Fact(const std::string& name, const std::string& value_html) {
  return "<dt>" + Escape(name) + "</dt><dd>" + value_html + "</dd>";
}

// The rows of evaluations.csv that a run page draws: per attempt, in file order.
struct EvaluationRow {
  double index = 0, cost = NAN;
  bool ok = true, validate = false, fallback = false;  // stage "validate" / "fallback"
};

std::map<int, std::vector<EvaluationRow>> ReadEvaluations(const fs::path& csv, std::size_t max_rows = 2'000'000) {
  std::map<int, std::vector<EvaluationRow>> rows;
  std::ifstream in(csv, std::ios::binary);
  if (!in) return rows;
  std::vector<std::string> fields;
  if (!ReadCsvRecord(in, &fields)) return rows;
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < fields.size(); ++i) column[fields[i]] = i;
  auto col = [&](const char* name) { return column.count(name) ? column[name] : fields.size() + 100; };
  const std::size_t attempt = col("attempt"), index = col("index"), ok = col("ok"), stage = col("stage");
  const std::size_t cost = column.count("cost") ? column["cost"] : col("value");
  std::size_t count = 0;
  while (count++ < max_rows && ReadCsvRecord(in, &fields)) {
    if (cost >= fields.size()) continue;
    EvaluationRow r;
    r.cost = std::strtod(fields[cost].c_str(), nullptr);
    if (index < fields.size()) r.index = std::strtod(fields[index].c_str(), nullptr);
    if (ok < fields.size()) r.ok = fields[ok] != "0";
    if (stage < fields.size()) r.validate = fields[stage] == "validate";
    if (stage < fields.size()) r.fallback = fields[stage] == "fallback";
    const int a = attempt < fields.size() ? std::atoi(fields[attempt].c_str()) : 0;
    rows[a].push_back(r);
  }
  return rows;
}

std::string CostChart(const std::vector<EvaluationRow>& rows, std::optional<double> target, const std::string& title) {
  html::Series ok{"cost", "#1f77b4", false, {}, {}}, failed{"failed", "#d62728", false, {}, {}},
      best{"best so far", "#ff7f0e", true, {}, {}}, validated{"validated", "#9467bd", false, {}, {}},
      fallback{"in the validation simulator", "#8c564b", false, {}, {}};
  double b = INFINITY;
  for (const EvaluationRow& r : rows) {
    const double x = r.index + 1;
    if (r.validate || r.fallback) {
      html::Series& s = r.validate ? validated : fallback;
      s.x.push_back(x);
      s.y.push_back(r.cost);
      continue;
    }
    html::Series& s = r.ok ? ok : failed;
    s.x.push_back(x);
    s.y.push_back(r.cost);
    if (std::isfinite(r.cost) && r.cost < b) {
      if (std::isfinite(b)) {  // a step: the previous best holds until this evaluation
        best.x.push_back(x);
        best.y.push_back(b);
      }
      b = r.cost;
      best.x.push_back(x);
      best.y.push_back(b);
    }
  }
  if (!best.x.empty() && !ok.x.empty()) {
    best.x.push_back(std::max(ok.x.back(), best.x.back()));
    best.y.push_back(b);
  }
  html::Chart c;
  c.title = title;
  c.x_label = "evaluation";
  c.y_label = "cost";
  c.target = target;
  for (html::Series* s : {&ok, &failed, &validated, &fallback, &best}) {
    if (!s->x.empty()) c.series.push_back(*s);
  }
  return html::Svg(c);
}

std::string Picture(const fs::path& file, const std::string& caption) {
  const std::string uri = html::DataUri(file);
  if (uri.empty()) return "";
  return "<figure><img class=\"picture scene\" alt=\"" + Escape(caption) + "\" src=\"" + uri + "\"><figcaption class=\"note\">" +
         Escape(caption) + "</figcaption></figure>";
}

std::string StatusBadge(const std::string& status) {
  const char* cls = status == "completed" || status == "ok" ? "ok" : status == "running" ? "warn" : "bad";
  return "<span class=\"badge " + std::string(cls) + "\">" + Escape(status) + "</span>";
}

std::string Pre(const std::string& text, const char* cls = "") {
  return std::string("<pre") + (*cls ? std::string(" class=\"") + cls + "\"" : std::string()) + ">" + Escape(text) + "</pre>";
}

// The conversation once: each exchange adds the messages the previous one did not have, then its reply.
std::string Conversation(const fs::path& transcript) {
  std::ifstream in(transcript, std::ios::binary);
  if (!in) return "";
  std::ostringstream o;
  std::size_t shown = 0;
  int exchanges = 0;
  std::string line;
  auto message = [&](const std::string& role, const std::string& content, const std::string& note) {
    o << "<div class=\"msg\"><span class=\"role\">" << Escape(role) << "</span> <span class=\"note\">" << Escape(note)
      << "</span>" << Pre(content) << "</div>";
  };
  while (std::getline(in, line)) {
    json e;
    try {
      e = json::parse(line);
    } catch (const std::exception&) {
      o << "<p class=\"error\">an unreadable transcript line (" << line.size() << " bytes)</p>";
      continue;
    }
    if (!e.is_object()) continue;
    ++exchanges;
    if (e.contains("messages") && e["messages"].is_array()) {
      const json& ms = e["messages"];
      if (ms.size() < shown) shown = 0;  // a fresh conversation (no feedback): show it again
      for (std::size_t i = shown; i < ms.size(); ++i) {
        std::string note;
        if (ms[i].contains("images") && ms[i]["images"].is_array())
          note = "(+" + std::to_string(ms[i]["images"].size()) + " image(s))";
        message(Text(ms[i], "role", "?"), Text(ms[i], "content"), note);
      }
      shown = ms.size() + 1;  // the reply below is the next request's assistant message
    }
    const std::string status = Text(e, "status", "?");
    message("reply", Text(e, "reply"),
            "exchange " + Text(e, "index", "?") + " · " + Text(e, "backend") + " · " + Text(e, "model") + " · " + status +
                (e.contains("error") ? " · " + Text(e, "error") : std::string()));
  }
  if (exchanges == 0) return "";
  return "<details><summary>The whole conversation (" + std::to_string(exchanges) + " exchanges)</summary>" + o.str() +
         "</details>";
}

}  // namespace

fs::path WriteRunPage(const fs::path& run_dir) {
  const fs::path run_file = run_dir / "run.json";
  json run;
  try {
    run = json::parse(ReadFile(run_file));
  } catch (const std::exception& e) {
    throw Error("cannot write a run page for " + run_dir.string() + ": run.json is missing or unreadable (" + e.what() + ")");
  }
  if (!run.is_object()) throw Error("cannot write a run page for " + run_dir.string() + ": run.json is not an object");
  const json result = ReadJson(run_dir / "result.json");
  const std::string name = Text(run, "name", run_dir.filename().string());
  const std::string status = Text(run, "status", "unknown");
  const std::optional<double> target = Number(result, "target");
  std::ostringstream b;

  // Header: what ran and how it ended.
  b << "<h1>" << Escape(name) << " <span class=\"note\">seed " << Escape(Text(run, "seed")) << "</span></h1><p>"
    << StatusBadge(status);
  if (result.is_object() && result.contains("success") && result["success"].is_boolean())
    b << (result["success"].get<bool>() ? "<span class=\"badge ok\">success</span>"
                                        : "<span class=\"badge bad\">target missed</span>");
  b << "</p>";
  if (run.contains("message")) b << "<div class=\"error\">" << Escape(Text(run, "message")) << "</div>";
  b << "<dl class=\"facts\">";
  b << Fact("method", Escape(Text(run, "method")));
  if (result.is_object()) {
    b << Fact("task", Escape(Text(result, "task", "–")));
    b << Fact("best cost", Escape(Text(result, "best_cost", "–")) + (target ? " (target " + Escape(ShortNumberText(*target)) + ")" : ""));
    b << Fact("normalised performance", Escape(Text(result, "normalised_performance", "–")));
    b << Fact("attempts", Escape(Text(result, "attempts", "–")) + ", best: " + Escape(Text(result, "best_attempt", "–")));
    b << Fact("evaluations", Escape(Text(result, "evaluations", "–")));
    b << Fact("wall time", Escape(Text(result, "wall_s", "–")) + " s");
  }
  b << Fact("started", Escape(Text(run, "start_time")) + (run.contains("end_time") ? ", ended " + Escape(Text(run, "end_time")) : ""));
  if (run.contains("machine"))
    b << Fact("machine", Escape(Text(run["machine"], "host") + " · " + Text(run["machine"], "cpu") + " · " +
                                Text(run["machine"], "cores") + " cores · " + Text(run["machine"], "os")));
  b << Fact("command", "<code>" + Escape(Text(run, "command_line")) + "</code>");
  b << "</dl>";

  // The outcome: the picture, the cost terms, the best parameters, the validation.
  if (result.is_object()) {
    b << "<h2>Outcome</h2><div class=\"row\">";
    if (result.contains("image") && result["image"].is_string())
      b << Picture(run_dir / result["image"].get<std::string>(), "the best outcome (" + result["image"].get<std::string>() + ")");
    b << "<div>";
    if (result.contains("cost_terms") && result["cost_terms"].is_object() && !result["cost_terms"].empty()) {
      b << "<h3>Cost terms</h3><table><tr><th>term</th><th>value</th></tr>";
      for (const auto& [term, value] : result["cost_terms"].items())
        b << "<tr><td>" << Escape(term) << "</td><td>" << Escape(value.is_number() ? ShortNumberText(value.get<double>()) : value.dump()) << "</td></tr>";
      b << "</table>";
    }
    if (result.contains("validation") && result["validation"].is_object()) {
      const json& v = result["validation"];
      b << "<h3>Validation</h3><dl class=\"facts\">" << Fact("simulator", Escape(Text(v, "simulator") + " (" + Text(v, "plugin") + ")"))
        << Fact("top_k / every", Escape(Text(v, "top_k") + " / " + Text(v, "every")))
        << Fact("screened cost", Escape(Text(v, "screened_cost", "–")))
        << Fact("validated cost", Escape(Text(v, "validated_cost", "–"))) << "</dl>";
    }
    if (result.contains("best_params") && !result["best_params"].is_null())
      b << "<h3>Best parameters</h3>" << Pre(result["best_params"].dump(-1, ' ', false, json::error_handler_t::replace));
    b << "</div></div>";
  }

  // Per attempt: the program, its diff to the previous one, the cost curve, the picture, the feedback.
  const std::map<int, std::vector<EvaluationRow>> evaluations = ReadEvaluations(run_dir / "evaluations.csv");
  std::map<int, json> attempts;
  if (result.is_object() && result.contains("per_attempt") && result["per_attempt"].is_array()) {
    for (const json& a : result["per_attempt"]) {
      if (a.is_object() && a.contains("attempt") && a["attempt"].is_number_integer()) attempts[a["attempt"].get<int>()] = a;
    }
  }
  std::set<int> numbers;
  for (const auto& [n, a] : attempts) numbers.insert(n);
  for (const auto& [n, rows] : evaluations) numbers.insert(n);
  std::string previous_program;
  int previous_number = 0;
  for (int n : numbers) {
    const json a = attempts.count(n) ? attempts[n] : json::object();
    const bool listed = attempts.count(n) > 0;
    b << "<section class=\"attempt\" id=\"attempt-" << n << "\"><h2>"
      << (listed || numbers.size() > 1 ? "Attempt " + std::to_string(n) : std::string("Evaluations")) << " ";
    if (listed) b << StatusBadge(Text(a, "status", "?"));
    b << "</h2>";
    if (listed) {
      b << "<dl class=\"facts\">" << Fact("best cost", Escape(Text(a, "best_cost", "–")))
        << Fact("evaluations", Escape(Text(a, "evaluations", "0") + " (" + Text(a, "failures", "0") + " failed)"))
        << Fact("stopped by", Escape(Text(a, "stop_reasons", "[]"))) << Fact("wall time", Escape(Text(a, "wall_s", "–")) + " s")
        << "</dl>";
      if (a.contains("error")) b << "<div class=\"error\">" << Escape(Text(a, "error")) << "</div>";
      if (a.contains("failure_kinds") && a["failure_kinds"].is_object() && !a["failure_kinds"].empty()) {
        b << "<h3>Failed evaluations</h3><table><tr><th>count</th><th>message</th></tr>";
        for (const auto& [message, count] : a["failure_kinds"].items())
          b << "<tr><td>" << Escape(count.dump()) << "</td><td>" << Escape(message) << "</td></tr>";
        b << "</table>";
      }
    }
    b << "<div class=\"row\">";
    if (evaluations.count(n) && !evaluations.at(n).empty())
      b << CostChart(evaluations.at(n), target, listed || numbers.size() > 1 ? "cost over evaluations, attempt " + std::to_string(n)
                                                                             : "cost over evaluations");
    if (a.contains("image") && a["image"].is_string())
      b << Picture(run_dir / a["image"].get<std::string>(), "attempt " + std::to_string(n) + "'s best, as fed back");
    b << "</div>";
    if (a.contains("program") && a["program"].is_string()) {
      const std::string program = a["program"].get<std::string>();
      b << "<details open><summary>Program</summary><pre class=\"code\">" << html::HighlightPython(program) << "</pre></details>";
      if (!previous_program.empty()) {
        int added = 0, removed = 0;
        const std::string diff = html::LineDiff(previous_program, program, &added, &removed);
        b << "<details><summary>Diff to attempt " << previous_number << " (+" << added << " −" << removed
          << " lines)</summary><pre class=\"diff\">" << diff << "</pre></details>";
      }
      previous_program = program;
      previous_number = n;
    }
    if (a.contains("best_params") && !a["best_params"].is_null())
      b << "<details><summary>Best parameters of this attempt</summary>"
        << Pre(a["best_params"].dump(-1, ' ', false, json::error_handler_t::replace)) << "</details>";
    if (a.contains("feedback") && a["feedback"].is_string())
      b << "<details><summary>Feedback sent to the LLM after this attempt</summary>" << Pre(a["feedback"].get<std::string>())
        << "</details>";
    b << "</section>";
  }

  const std::string conversation = Conversation(run_dir / "transcript.jsonl");
  if (!conversation.empty()) b << "<h2>Transcript</h2>" << conversation;

  // The configuration: plugins with fingerprints, presets, overrides, the resolved YAML.
  b << "<h2>Configuration</h2>";
  if (run.contains("plugins") && run["plugins"].is_array()) {
    b << "<table><tr><th>kind</th><th>plugin</th><th>fingerprint</th><th>library</th></tr>";
    for (const json& p : run["plugins"])
      b << "<tr><td>" << Escape(Text(p, "kind")) << "</td><td>" << Escape(Text(p, "name")) << "</td><td>"
        << Escape(Text(p, "fingerprint")) << "</td><td><code>" << Escape(Text(p, "path")) << "</code></td></tr>";
    b << "</table>";
  }
  b << "<dl class=\"facts\">" << Fact("config file", "<code>" + Escape(Text(run, "config_file")) + "</code>")
    << Fact("overrides", Escape(Text(run, "overrides", "[]"))) << Fact("presets", Escape(Text(run, "presets", "{}")))
    << Fact("mops", Escape(Text(run, "mops_version") + " (" + Text(run, "host_fingerprint") + ")")) << "</dl>";
  try {
    b << "<details><summary>Resolved config (config.yaml)</summary>" << Pre(ReadFile(run_dir / "config.yaml")) << "</details>";
  } catch (const std::exception&) {
    b << "<p class=\"note\">no config.yaml</p>";
  }

  const fs::path page = run_dir / "run.html";
  WriteFileAtomic(page, html::Page(name + " · " + status, b.str()));
  return page;
}

}  // namespace mops
