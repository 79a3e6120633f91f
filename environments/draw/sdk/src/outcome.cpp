#include "mops/draw/outcome.hpp"

#include "mops/run_record.hpp"

namespace mops::draw {
namespace {

std::string Pair(const Eigen::Vector2d& v) { return "[" + JsonNumberText(v.x()) + ", " + JsonNumberText(v.y()) + "]"; }

}  // namespace

std::string DrawOutcome::ToJson() const {
  std::string s = "{\"strokes\": [";
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const InkStroke& st = strokes[i];
    s += (i ? ", " : "") + std::string("{\"action\": ") + std::to_string(st.action) + ", \"start\": " +
         Pair(st.pixel_start) + ", \"vector\": " + Pair(st.pixel_vector) + ", \"board_start\": " + Pair(st.board_start) +
         ", \"board_end\": " + Pair(st.board_end) + "}";
  }
  return s + "]}";
}

}  // namespace mops::draw

#include "mops/draw/task.hpp"
#include "mops/error.hpp"

namespace mops::draw {

const DrawOutcome& StrokeTask::Drawing(const Outcome& outcome) {
  const auto* drawing = dynamic_cast<const DrawOutcome*>(&outcome);
  if (drawing == nullptr) throw Error("a drawing task was given the outcome of another environment");
  return *drawing;
}

void StrokeTask::DoCost(const Outcome& outcome, CostReport* report) const {
  std::vector<Stroke> strokes;
  for (const InkStroke& s : Drawing(outcome).strokes) strokes.push_back(Stroke{s.pixel_start, s.pixel_vector});
  ScoreStrokes(strokes, report);
}

}  // namespace mops::draw
