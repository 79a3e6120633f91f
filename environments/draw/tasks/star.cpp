// Task 'star' of the drawing domain (shared/reference/mops-reference.md §2.1).
#include "mops/draw/task.hpp"

namespace mops::draw {
namespace {

CostReport Score(const std::vector<Stroke>& strokes, const DrawTaskOptions&) { return StarCost(strokes); }

class StarTask final : public DrawTask<DrawTaskOptions> {
 public:
  explicit StarTask(const DrawTaskOptions& o)
      : DrawTask(o,
                 "Draw a five-pointed star on the whiteboard: ten straight lines whose ends meet, alternating "
                 "between five outer and five inner points, with no lines crossing (not a pentagram).",
                 &Score) {}
};

}  // namespace
}  // namespace mops::draw

MOPS_TASK_PLUGIN("draw", "star", "A five-pointed star, 10 lines (cost terms of the reference, §2.1)",
                 mops::draw::StarTask, mops::draw::DrawTaskOptions)
