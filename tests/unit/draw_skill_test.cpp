#include <gtest/gtest.h>

#include "mops/draw/skill.hpp"
#include "mops/benchmark_problems.hpp"
#include "mops/config_node.hpp"
#include "mops/trajectory_solver.hpp"
#include "test_support.hpp"

namespace mops::draw {
namespace {

TEST(DrawSkill, ALineIsDrawnOnTheBoard) {
  const auto robot = LoadPanda();
  const Board board;
  DrawSkillOptions options;
  const std::vector<DrawLine> lines = {{0.2, 0.2, 0.4, 0.3}, {0.4, 0.3, 0.3, 0.1}};
  const TrajectoryProblem p = CompileDrawPlan(lines, robot, PandaBase(), PandaHome(), board, options);
  PluginPtr<TrajectorySolver> aula = testing::BuiltinRegistry().Create<TrajectorySolver>("aula", nullptr, OptionsContext{});
  const SolveResult r = aula->Solve(p);
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.message;
  const int tcp = robot->LinkIndex("panda_tcp");
  auto tip = [&](int t) { return PandaBase() * (robot->LinkPose(r.trajectory.row(t), tcp) * Eigen::Vector3d(0, 0, 0.1)); };
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const auto [first, last] = StrokeSteps(static_cast<int>(k), options);
    const Eigen::Vector2d a(lines[k].x0, lines[k].y0), b(lines[k].x1, lines[k].y1);
    for (int t = first; t <= last; ++t) {
      const Eigen::Vector3d w = tip(t);
      const Eigen::Vector3d local = board.pose.Inverse() * w;
      EXPECT_NEAR(local.z(), board.thickness / 2, 1e-3) << "line " << k << " step " << t;  // on the surface
      const Eigen::Vector2d uv = board.BoardCoordinates(w);
      const Eigen::Vector2d d = (b - a).normalized();
      const Eigen::Vector2d off = (uv - a) - d * d.dot(uv - a);
      EXPECT_LT(off.norm(), 1e-3) << "line " << k << " step " << t;  // on the line
    }
    EXPECT_LT((board.BoardCoordinates(tip(last)) - b).norm(), 1e-3);
    // Clear of the board for most of the travel.
    const int travel_first = static_cast<int>(k) * (options.travel_steps + options.stroke_steps);
    for (int t = travel_first; t < travel_first + 11; ++t) {
      const Eigen::Vector3d local = board.pose.Inverse() * tip(t);
      EXPECT_GT(local.z() - board.thickness / 2, 0.03 - 1e-3) << "line " << k << " step " << t;
    }
  }
}

}  // namespace
}  // namespace mops::draw

namespace mops::draw {
namespace {

// The pen's clearance during travel is an inequality that becomes active: aula's inequality margin
// keeps it in the Gauss-Newton model once it has been active, so steps that would activate it again
// are not taken and rejected. Same solutions, fewer iterations than without the margin.
TEST(DrawSkill, InequalityMarginSavesIterationsNotAccuracy) {
  const auto robot = LoadPanda();
  const Board board;
  DrawSkillOptions options;
  options.travel_steps = options.stroke_steps = 10;  // the draw environment's default
  int with = 0, without = 0;
  Eigen::VectorXd q = PandaHome();
  // A star's outline, line after line from where the last one ended (as the draw environment does).
  const std::vector<DrawLine> star = StarOutline(0.32, 0.24, 0.2, 0.1);
  for (std::size_t i = 0; i < star.size(); ++i) {
    const DrawLine& line = star[i];
    const TrajectoryProblem p = CompileDrawPlan({line}, robot, PandaBase(), q, board, options);
    const ConfigNode off = ParseYaml("{inequality_margin: 0}", "test");
    const SolveResult plain = testing::BuiltinRegistry().Create<TrajectorySolver>("aula", &off, OptionsContext{})->Solve(p);
    const SolveResult margin = testing::BuiltinRegistry().Create<TrajectorySolver>("aula", nullptr, OptionsContext{})->Solve(p);
    ASSERT_EQ(plain.status, SolveStatus::kConverged) << plain.message;
    ASSERT_EQ(margin.status, SolveStatus::kConverged) << margin.message;
    EXPECT_LE(margin.max_ineq_violation, 1e-4);
    EXPECT_NEAR(margin.cost, plain.cost, 1e-3 * plain.cost) << "line " << i;
    with += margin.iterations;
    without += plain.iterations;
    q = Eigen::Map<const Eigen::VectorXd>(margin.trajectory.row(margin.trajectory.steps - 1), q.size());
  }
  EXPECT_LT(with, 0.8 * without);  // measured 97 against 179
}

}  // namespace
}  // namespace mops::draw
