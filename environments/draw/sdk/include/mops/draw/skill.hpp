// draw_line(x0, y0, x1, y1) as trajectory objectives: travel with the pen clear of the board, touch
// down at the start, stroke along the line with the pen tip on the board surface.
#pragma once

#include <memory>
#include <vector>

#include "mops/draw/geometry.hpp"
#include "mops/trajectory_problem.hpp"

namespace mops::draw {

struct DrawLine {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< board coordinates (m)
};

/// The outline of a five-pointed star as 10 lines, outer and inner points alternating, starting at
/// the top point (the shape of the recorded star program; tests and benchmarks draw it).
std::vector<DrawLine> StarOutline(double cx, double cy, double outer_radius, double inner_radius);

struct DrawSkillOptions {
  int travel_steps = 16;         ///< steps to reach the start of a line
  int stroke_steps = 16;         ///< steps along the line
  double dt = 0.1;
  double pen_length = 0.10;      ///< pen tip along the tool axis from panda_tcp
  double clearance = 0.03;       ///< the tip stays this far above the board while travelling…
  double clear_fraction = 0.7;   ///< …for this share of the travel phase
  double smooth_weight = 0.1;    ///< acceleration cost
  double upright_weight = 0.3;   ///< cost of the pen leaning away from the board normal
  double precision = 10;         ///< scale of the on-board equalities: the solver's tolerance / this, in m
};

/// The objectives of drawing `lines` one after the other, from `q_start`, as one problem with a
/// travel and a stroke phase per line.
TrajectoryProblem CompileDrawPlan(const std::vector<DrawLine>& lines, std::shared_ptr<const RobotModel> robot,
                                  const Pose& base, const Eigen::VectorXd& q_start, const Board& board,
                                  const DrawSkillOptions& options = {});

/// The steps of line k's stroke phase in a plan compiled by CompileDrawPlan: [first, last].
std::pair<int, int> StrokeSteps(int line, const DrawSkillOptions& options);

}  // namespace mops::draw
