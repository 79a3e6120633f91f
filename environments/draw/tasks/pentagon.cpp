// Task 'pentagon' of the drawing domain (shared/reference/mops-reference.md §2.2).
#include "mops/draw/task.hpp"

namespace mops::draw {
namespace {

CostReport Score(const std::vector<Stroke>& strokes, const DrawTaskOptions&) { return PentagonCost(strokes); }

class PentagonTask final : public DrawTask<DrawTaskOptions> {
 public:
  explicit PentagonTask(const DrawTaskOptions& o)
      : DrawTask(o, "Draw an equilateral pentagon on the whiteboard: five straight sides of equal length whose ends meet.",
                 &Score) {}
};

}  // namespace
}  // namespace mops::draw

MOPS_TASK_PLUGIN("draw", "pentagon", "An equilateral pentagon, 5 lines (cost terms of the reference, §2.2)",
                 mops::draw::PentagonTask, mops::draw::DrawTaskOptions)
