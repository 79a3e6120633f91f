#pragma once
/// Self-contained HTML pages of runs and sweeps: one file each, images inlined, figures drawn as
/// inline SVG, no network and no external scripts, so a page reads offline and can be attached to
/// a message. Every text that reaches a page (programs, LLM replies, error messages, labels) is
/// escaped: a page shows hostile bytes, it never runs them.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mops {

namespace html {

/// `text` with & < > " ' escaped, for element content and quoted attribute values.
std::string Escape(std::string_view text);

/// The file as a data: URI (PNG, SVG, JPEG, by extension); "" when it is missing, unreadable,
/// not one of those kinds or larger than `max_bytes`.
std::string DataUri(const std::filesystem::path& file, std::size_t max_bytes = 8u << 20);

/// Python source as escaped HTML with its tokens (keywords, strings, comments, numbers) in
/// spans and one `<span class="line">` per line (numbered by the page's CSS).
std::string HighlightPython(std::string_view code);

/// A line diff of `after` against `before` as HTML lines marked `add`/`del`, with counts in
/// `added`/`removed`. Inputs whose line counts multiply beyond `max_cells` get a note instead.
std::string LineDiff(std::string_view before, std::string_view after, int* added = nullptr, int* removed = nullptr,
                     std::size_t max_cells = 4'000'000);

/// One series of a chart: points (scatter) or a line through them, in its CSS colour.
struct Series {
  std::string label;
  std::string color = "#1f77b4";
  bool line = false;  ///< draw a line through the points instead of dots
  std::vector<double> x, y;
};

/// An x-y chart; y is drawn on a log axis when every value is positive and they span more than
/// two decades. Non-finite points are left out.
struct Chart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::optional<double> target;  ///< a dashed horizontal line, labelled "target"
  int width = 720, height = 300;
  std::size_t max_points = 2500;  ///< per scatter series; more are thinned evenly (lines keep all)
};

/// The chart as an inline `<svg>` element.
std::string Svg(const Chart& chart);

/// A whole page: doctype, UTF-8, the shared stylesheet, `body`, and `script` inlined at the end.
std::string Page(std::string_view title, std::string_view body, std::string_view script = "");

}  // namespace html

/// Writes `run.html` into a run directory from the run's record alone (run.json, result.json,
/// config.yaml, transcript.jsonl, evaluations.csv and the pictures), so it works for every method
/// and environment and can be written again later. Returns its path; throws mops::Error when the
/// directory has no readable run.json.
std::filesystem::path WriteRunPage(const std::filesystem::path& run_dir);

}  // namespace mops
