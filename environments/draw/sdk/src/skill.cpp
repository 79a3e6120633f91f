#include "mops/draw/skill.hpp"

#include <cmath>
#include <numbers>

namespace mops::draw {

std::vector<DrawLine> StarOutline(double cx, double cy, double outer_radius, double inner_radius) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 5; ++i) {
    const double outer = i * 2 * std::numbers::pi / 5 - std::numbers::pi / 2, inner = outer + std::numbers::pi / 5;
    points.emplace_back(cx + outer_radius * std::cos(outer), cy + outer_radius * std::sin(outer));
    points.emplace_back(cx + inner_radius * std::cos(inner), cy + inner_radius * std::sin(inner));
  }
  std::vector<DrawLine> lines;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& a = points[i];
    const Eigen::Vector2d& b = points[(i + 1) % points.size()];
    lines.push_back({a.x(), a.y(), b.x(), b.y()});
  }
  return lines;
}

std::pair<int, int> StrokeSteps(int line, const DrawSkillOptions& o) {
  const int per_line = o.travel_steps + o.stroke_steps;
  return {line * per_line + o.travel_steps, (line + 1) * per_line - 1};
}

TrajectoryProblem CompileDrawPlan(const std::vector<DrawLine>& lines, std::shared_ptr<const RobotModel> robot,
                                  const Pose& base, const Eigen::VectorXd& q_start, const Board& board,
                                  const DrawSkillOptions& o) {
  const int per_line = o.travel_steps + o.stroke_steps;
  const int steps = std::max(1, static_cast<int>(lines.size()) * per_line);
  TrajectoryProblem p(robot, base, q_start, steps, o.dt);
  const int tcp = robot->LinkIndex("panda_tcp");
  const Eigen::Vector3d pen(0, 0, o.pen_length);
  const Eigen::Vector3d normal = board.Normal();
  const Eigen::Vector3d surface = board.SurfacePoint(board.width / 2, board.height / 2, 0.0);
  const auto tip = features::Position(robot, base, tcp, pen);
  const auto height = features::PointPlaneDistance(robot, base, tcp, pen, surface, normal);
  p.AddCost("smooth", features::Acceleration(p.dofs()), 0, steps - 1, o.smooth_weight);
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, steps - 1);
  // The pen points into the board: the tool axis against the normal.
  p.AddCost("upright", features::AxisAlignment(robot, base, tcp, Eigen::Vector3d::UnitZ(), -normal), 0, steps - 1,
            o.upright_weight, Eigen::VectorXd::Ones(1));
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const DrawLine& l = lines[k];
    const int travel_first = static_cast<int>(k) * per_line;
    const auto [stroke_first, stroke_last] = StrokeSteps(static_cast<int>(k), o);
    const Eigen::Vector3d a = board.SurfacePoint(l.x0, l.y0, 0.0), b = board.SurfacePoint(l.x1, l.y1, 0.0);
    const int clear_last = travel_first + std::max(0, static_cast<int>(o.clear_fraction * o.travel_steps) - 1);
    // Clear of the board: -(height - clearance) <= 0.
    p.AddIneq("clear", height, travel_first, clear_last, -1.0, Eigen::VectorXd::Constant(1, o.clearance));
    p.AddEq("touch_down", tip, stroke_first - 1, stroke_first - 1, o.precision, a);
    p.AddEq("on_board", height, stroke_first, stroke_last, o.precision);
    const Eigen::Vector3d delta = (b - a).norm() > 1e-9 ? Eigen::Vector3d((b - a).normalized()) : Eigen::Vector3d::UnitX();
    p.Add(Objective{"on_line", tip, ObjectiveType::kEq, stroke_first, stroke_last, o.precision, a,
                    Eigen::Matrix3d::Identity() - delta * delta.transpose()});
    p.AddEq("line_end", tip, stroke_last, stroke_last, o.precision, b);
  }
  return p;
}

}  // namespace mops::draw
