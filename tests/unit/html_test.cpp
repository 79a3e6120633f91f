// The HTML building blocks and the run page on records written by hand, hostile text included.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "mops/error.hpp"
#include "mops/html.hpp"
#include "mops/run_record.hpp"
#include "test_support.hpp"

namespace mops {
namespace {

namespace fs = std::filesystem;

// The text a browser shows for `markup`: tags dropped, the five entities decoded.
std::string Shown(const std::string& markup) {
  std::string text = std::regex_replace(markup, std::regex("<[^>]*>"), "");
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}}) {
    for (std::size_t at; (at = text.find(entity)) != std::string::npos;) text.replace(at, entity.size(), c);
  }
  return text;
}

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(Html, EscapeLeavesNoMarkup) {
  EXPECT_EQ(html::Escape("<a href=\"x\">'&'</a>"), "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;");
  EXPECT_EQ(html::Escape(std::string("a\0b", 3)), "a&#xFFFD;b");
}

TEST(Html, HighlightedPythonShowsTheCodeExactlyOneSpanPerLine) {
  const std::string code =
      "def gen_plan(state, r=0.5e-3):\n"
      "    s = \"\"\"a </script>\n<b>two</b> lines\"\"\"  # </pre><script>alert(1)</script>\n"
      "    t = r'\\d' + f\"{r}\" + 'unterminated\n"
      "    return [Action(\"draw_line\", [.5, 1, 2, 3])] if s else None\n";
  const std::string h = html::HighlightPython(code);
  EXPECT_EQ(Shown(h), code);
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_EQ(Count(h, "<span class=\"line\">"), 5);
  EXPECT_EQ(Count(h, "<span"), Count(h, "</span>"));
  EXPECT_NE(h.find("<span class=\"kw\">def</span>"), std::string::npos);
  EXPECT_NE(h.find("<span class=\"num\">0.5e-3</span>"), std::string::npos);
  EXPECT_NE(h.find("<span class=\"com\"># &lt;/pre&gt;"), std::string::npos);
  // The triple-quoted string spans two lines: closed at the first's end, reopened on the second.
  EXPECT_NE(h.find("<span class=\"str\">&lt;b&gt;two&lt;/b&gt; lines&quot;&quot;&quot;</span>"), std::string::npos);
}

TEST(Html, LineDiffMarksWhatChanged) {
  int added = 0, removed = 0;
  const std::string d = html::LineDiff("a\nb\nc\n", "a\nB\nc\nd\n", &added, &removed);
  EXPECT_EQ(added, 2);
  EXPECT_EQ(removed, 1);
  EXPECT_EQ(Shown(d), "  a\n- b\n+ B\n  c\n+ d\n");
  EXPECT_NE(html::LineDiff("x\ny", "<z>", &added, &removed).find("+ &lt;z&gt;"), std::string::npos);
  EXPECT_NE(html::LineDiff("a\nb\nc", "a\nb\nd", nullptr, nullptr, 10).find("too long to diff"), std::string::npos);
}

TEST(Html, ChartsLeaveOutNonFiniteValuesAndChooseTheirAxis) {
  html::Chart c;
  c.title = "cost <1>";
  c.y_label = "cost";
  c.series.push_back({"cost", "#123", false, {1, 2, 3, 4}, {123456789, NAN, 0.5, INFINITY}});
  c.target = 1;
  const std::string log = html::Svg(c);
  EXPECT_NE(log.find("cost (log)"), std::string::npos);
  EXPECT_NE(log.find("cost &lt;1&gt;"), std::string::npos);
  EXPECT_EQ(log.find("nan"), std::string::npos);
  EXPECT_EQ(log.find("inf"), std::string::npos);
  EXPECT_EQ(Count(log, "h0"), 2);  // two finite points
  EXPECT_NE(log.find("target 1"), std::string::npos);
  c.series[0].y = {2, 2, 2, 2};
  c.target.reset();
  const std::string flat = html::Svg(c);
  EXPECT_EQ(flat.find("(log)"), std::string::npos);
  EXPECT_EQ(Count(flat, "h0"), 4);
  c.series[0].y = {NAN, NAN, NAN, NAN};
  EXPECT_NE(html::Svg(c).find("no finite values"), std::string::npos);
}

TEST(Html, CsvRecordsHoldQuotedCommasQuotesAndLineBreaks) {
  std::istringstream in("a,\"b,\"\"c\"\"\nd\",e\r\n,\n\"unterminated");
  std::vector<std::string> f;
  ASSERT_TRUE(ReadCsvRecord(in, &f));
  EXPECT_EQ(f, (std::vector<std::string>{"a", "b,\"c\"\nd", "e"}));
  ASSERT_TRUE(ReadCsvRecord(in, &f));
  EXPECT_EQ(f, (std::vector<std::string>{"", ""}));
  ASSERT_TRUE(ReadCsvRecord(in, &f));
  EXPECT_EQ(f, (std::vector<std::string>{"unterminated"}));
  EXPECT_FALSE(ReadCsvRecord(in, &f));
}

TEST(Html, DataUrisOnlyForImagesOfABoundedSize) {
  testing::TempDir dir;
  EXPECT_EQ(html::DataUri(dir.path() / "none.png"), "");
  WriteFileAtomic(dir.path() / "a.png", "\x89PNG....");
  EXPECT_EQ(html::DataUri(dir.path() / "a.png").rfind("data:image/png;base64,iVBOR", 0), 0u)
      << html::DataUri(dir.path() / "a.png");
  EXPECT_EQ(html::DataUri(dir.path() / "a.png", 4), "");
  WriteFileAtomic(dir.path() / "a.txt", "text");
  EXPECT_EQ(html::DataUri(dir.path() / "a.txt"), "");
}

TEST(Html, TheRunPageShowsHostileRecordsAsText) {
  testing::TempDir dir;
  const fs::path run = dir.path();
  WriteFileAtomic(run / "run.json", R"({"name": "x<script>", "status": "failed", "message": "<img src=x onerror=alert(1)>",
    "seed": 1, "method": "mops", "plugins": [{"kind": "llm", "name": "<b>", "fingerprint": "f", "path": "/p"}]})");
  WriteFileAtomic(run / "result.json", R"({"task": "star", "target": 1, "success": false, "best_cost": 3,
    "per_attempt": [{"attempt": 1, "status": "program_error", "error": "line 2: </pre><script>x()</script>",
                     "program": "def gen_plan(state):\n    return '</details><script>'\n", "feedback": "<b>fix it</b>",
                     "failure_kinds": {"<i>boom</i>": 3}},
                    {"attempt": 2, "status": "ok", "program": "def gen_plan(state):\n    return []\n"}]})");
  WriteFileAtomic(run / "evaluations.csv", std::string(kEvaluationsHeader) +
                                               "2,0,5,1,converged,0,1,0,0,0,0,0,0,,\"an \"\"error\"\"\n<b>\",,screen\n"
                                               "2,1,3,1,converged,0,1,0,0,0,0,0,0,,,,screen\n"
                                               "2,1,4,1,converged,0,1,0,0,0,0,0,0,,,,validate\n");
  WriteFileAtomic(run / "transcript.jsonl",
                  "{\"index\":0,\"messages\":[{\"role\":\"user\",\"content\":\"<u>draw</u>\"}],\"reply\":\"<s>\",\"status\":\"ok\"}\n"
                  "not json <script>\n");
  const fs::path page = WriteRunPage(run);
  EXPECT_EQ(page, run / "run.html");
  const std::string h = ReadFile(page);
  EXPECT_EQ(Count(h, "<script"), 0) << "a run page has no script of its own, and hostile ones are text";
  EXPECT_EQ(Count(h, "<img"), 0);
  EXPECT_EQ(Count(h, "<b>"), 0);
  for (const char* shown : {"x&lt;script&gt;", "&lt;img src=x onerror=alert(1)&gt;", "&lt;/pre&gt;&lt;script&gt;x()",
                            "&lt;b&gt;fix it&lt;/b&gt;", "&lt;i&gt;boom&lt;/i&gt;", "&lt;u&gt;draw&lt;/u&gt;",
                            "an unreadable transcript line", "Diff to attempt 1 (+1 −1 lines)", "attempt-2"}) {
    EXPECT_NE(h.find(shown), std::string::npos) << shown;
  }
  EXPECT_EQ(Count(h, "<svg"), 1);  // attempt 2's evaluations, screened and validated
  EXPECT_EQ(Count(h, "<section class=\"attempt\""), 2);
}

TEST(Html, ARunPageNeedsARunRecord) {
  testing::TempDir dir;
  try {
    WriteRunPage(dir.path());
    FAIL() << "no run.json";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mops
