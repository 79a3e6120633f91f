// aula's speed-ups must not change what it solves: each is compared with the solve without it.
#include <cmath>

#include "../plugin_conformance.hpp"
#include "mops/benchmark_problems.hpp"
#include "mops/config_node.hpp"
#include "mops/trajectory_problem.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops {
namespace {

SolveResult SolveWith(const TrajectoryProblem& p, const std::string& options_yaml) {
  const ConfigNode options = ParseYaml(options_yaml, "aula_test.yaml");
  return testing::BuiltinRegistry().Create<TrajectorySolver>("aula", &options, OptionsContext{})->Solve(p);
}

double MaxDifference(const Trajectory& a, const Trajectory& b) {
  double d = 0;
  for (int t = 0; t < a.steps; ++t) {
    for (int i = 0; i < a.dofs; ++i) d = std::max(d, std::abs(a.row(t)[i] - b.row(t)[i]));
  }
  return d;
}

// Solved with and without condensing its linear costs: both converge, in the same iterations, to
// the same cost and trajectory.
void ExpectCondensingTakesTheSameSteps(const TrajectoryProblem& p) {
  const SolveResult plain = SolveWith(p, "{condense_linear_costs: false}");
  const SolveResult condensed = SolveWith(p, "{condense_linear_costs: true}");
  ASSERT_EQ(plain.status, SolveStatus::kConverged) << plain.message;
  ASSERT_EQ(condensed.status, SolveStatus::kConverged) << condensed.message;
  EXPECT_EQ(condensed.iterations, plain.iterations);
  EXPECT_NEAR(condensed.cost, plain.cost, 1e-8 * plain.cost);
  EXPECT_LT(MaxDifference(condensed.trajectory, plain.trajectory), 1e-7);
}

// The push problem has a velocity and an acceleration cost: condensed into one term of 7 rows per
// step with the same J'J and gradient, Levenberg-Marquardt takes the same steps.
TEST(Aula, CondensedLinearCostsTakeTheSameSteps) {
  const TrajectoryProblem p = MakeBenchmarkProblem("push");
  ExpectCondensingTakesTheSameSteps(p);
}

// Condensing handles targets, projections and windows: a homing cost on three joints towards a
// pose away from the start, over the second half, with the velocity and acceleration costs.
TEST(Aula, CondensedCostsWithTargetsAndProjections) {
  TrajectoryProblem p = MakeBenchmarkProblem("keyframes", 30);
  p.AddCost("velocity", features::Velocity(7), 0, 29, 0.1);
  Eigen::MatrixXd three = Eigen::MatrixXd::Zero(3, 7);
  three(0, 0) = three(1, 2) = three(2, 4) = 1;
  Eigen::VectorXd home = PandaHome();
  home[0] += 0.3;
  home[4] -= 0.2;
  p.Add(Objective{"homing", features::JointPosition(7), ObjectiveType::kCost, 15, 29, 0.5, home, three});
  ExpectCondensingTakesTheSameSteps(p);
}

// Linear costs that leave steps out make their Hessian singular: aula keeps the terms as they are.
TEST(Aula, LinearCostsThatLeaveStepsOutAreKept) {
  // Steps 0-5 have a velocity and an acceleration cost (84 rows, more than 7 x 10), steps 6-9 only a
  // position cost.
  const auto robot = LoadPanda();
  TrajectoryProblem p(robot, PandaBase(), PandaHome(), 10, 0.1);
  const int tcp = robot->LinkIndex("panda_tcp");
  p.AddCost("early_velocity", features::Velocity(7), 0, 5, 0.1);
  p.AddCost("early_acceleration", features::Acceleration(7), 0, 5, 0.1);
  p.AddCost("late_position", features::Position(robot, PandaBase(), tcp, Eigen::Vector3d::Zero()), 6, 9, 1,
            Eigen::Vector3d(0.1, 0.35, 1.0));
  p.AddIneq("limits", features::JointLimits(robot->LowerLimits(), robot->UpperLimits()), 0, 9);
  const SolveResult plain = SolveWith(p, "{condense_linear_costs: false}");
  const SolveResult asked = SolveWith(p, "{condense_linear_costs: true}");
  ASSERT_EQ(asked.status, SolveStatus::kConverged) << asked.message;
  EXPECT_EQ(asked.iterations, plain.iterations);
  EXPECT_EQ(asked.cost, plain.cost);
}

// Jacobians computed with a candidate's cost are the ones computed after the step is taken.
TEST(Aula, SpeculativeJacobiansChangeNothing) {
  for (const std::string& name : BenchmarkProblemNames()) {
    const TrajectoryProblem p = MakeBenchmarkProblem(name);
    const SolveResult later = SolveWith(p, "{speculative_jacobians: false}");
    const SolveResult early = SolveWith(p, "{speculative_jacobians: true}");
    ASSERT_EQ(early.status, SolveStatus::kConverged) << name << ": " << early.message;
    EXPECT_EQ(early.iterations, later.iterations) << name;
    EXPECT_NEAR(early.cost, later.cost, 1e-12 * later.cost) << name;
    EXPECT_LT(MaxDifference(early.trajectory, later.trajectory), 1e-12) << name;
  }
}

// Stopping an inner solve after a small undamped step costs no accuracy and saves iterations.
TEST(Aula, SmallDecreaseStopKeepsTheSolution) {
  int with_stop = 0, without = 0;
  for (const std::string& name : BenchmarkProblemNames()) {
    const TrajectoryProblem p = MakeBenchmarkProblem(name);
    const SolveResult full = SolveWith(p, "{inner_stop_decrease: 0}");
    const SolveResult stopped = SolveWith(p, "{inner_stop_decrease: 0.01}");
    ASSERT_EQ(stopped.status, SolveStatus::kConverged) << name << ": " << stopped.message;
    EXPECT_LE(stopped.max_eq_violation, 1e-4) << name;
    EXPECT_LE(stopped.max_ineq_violation, 1e-4) << name;
    EXPECT_NEAR(stopped.cost, full.cost, 1e-3 * full.cost) << name;
    EXPECT_LE(stopped.iterations, full.iterations) << name;
    with_stop += stopped.iterations;
    without += full.iterations;
  }
  EXPECT_LT(with_stop, without);
}

// A warm start from the solution of a nearby problem (the start moved a little, as the next
// candidate's segment is) converges in fewer iterations to about the cold solution; one of
// another shape is ignored: the solve is the cold one, iteration for iteration.
TEST(Aula, WarmStartFromANearbySolution) {
  TrajectoryProblem p = MakeBenchmarkProblem("push");
  const auto aula = testing::BuiltinRegistry().Create<TrajectorySolver>("aula", nullptr, OptionsContext{});
  const SolveResult base = aula->Solve(p);
  ASSERT_EQ(base.status, SolveStatus::kConverged) << base.message;
  EXPECT_FALSE(base.multipliers.empty());
  EXPECT_GT(base.penalty, 0);

  Eigen::VectorXd q = p.q_start();
  q.array() += 0.02;
  p.set_q_start(q);
  const SolveResult cold = aula->Solve(p);
  const WarmStart from_base = WarmStart::From(base);
  const SolveResult warm = aula->Solve(p, &from_base);
  ASSERT_EQ(cold.status, SolveStatus::kConverged) << cold.message;
  ASSERT_EQ(warm.status, SolveStatus::kConverged) << warm.message;
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.cost, cold.cost, 0.02 * cold.cost);

  const TrajectoryProblem longer = MakeBenchmarkProblem("push", p.steps() + 5);
  const SolveResult longer_cold = aula->Solve(longer);
  const SolveResult longer_warm = aula->Solve(longer, &from_base);
  EXPECT_EQ(longer_warm.iterations, longer_cold.iterations);
  EXPECT_EQ(longer_warm.cost, longer_cold.cost);
}

// A warm start that does not pay (here: multipliers far from the problem's, so the first outer
// iterations cannot meet the tolerance) is given up after warm_restart_after outer iterations:
// the solve starts again cold and ends exactly where the cold solve ends, with the warm
// iterations added. With warm_restart_after: 0 it keeps the warm start.
TEST(Aula, AWarmStartThatDoesNotPayRestartsCold) {
  const TrajectoryProblem p = MakeBenchmarkProblem("push");
  const SolveResult cold = SolveWith(p, "{}");
  ASSERT_EQ(cold.status, SolveStatus::kConverged) << cold.message;
  SolveResult bad = cold;
  for (double& m : bad.multipliers) m = m >= 0 ? m + 1e4 : m - 1e4;
  const WarmStart from_bad = WarmStart::From(bad);
  const ConfigNode restart = ParseYaml("{warm_restart_after: 1}", "aula_test.yaml");
  const SolveResult restarted =
      testing::BuiltinRegistry().Create<TrajectorySolver>("aula", &restart, OptionsContext{})->Solve(p, &from_bad);
  ASSERT_EQ(restarted.status, SolveStatus::kConverged) << restarted.message;
  EXPECT_GT(restarted.iterations, cold.iterations);
  EXPECT_EQ(restarted.cost, cold.cost);
  EXPECT_EQ(MaxDifference(restarted.trajectory, cold.trajectory), 0);

  const ConfigNode never = ParseYaml("{warm_restart_after: 0}", "aula_test.yaml");
  const SolveResult kept =
      testing::BuiltinRegistry().Create<TrajectorySolver>("aula", &never, OptionsContext{})->Solve(p, &from_bad);
  EXPECT_GT(MaxDifference(kept.trajectory, cold.trajectory), 0);
}

// A solver keeps the Ceres problem of its last shapes and points it at the next problem of the
// same shape: each solve is the one a new problem gives, bit for bit, cold or warm, whatever the
// problems solved before it.
TEST(Aula, ReusedProblemsSolveAsNewOnes) {
  for (const char* name : {"push", "surface_line", "keyframes"}) {
    const TrajectoryProblem a = MakeBenchmarkProblem(name);
    TrajectoryProblem b = a;
    Eigen::VectorXd q = b.q_start();
    q.array() += 0.02;
    b.set_q_start(q);
    const TrajectoryProblem other = MakeBenchmarkProblem(name, a.steps() + 3);
    const ConfigNode on = ParseYaml("{reuse_problems: true}", "aula_test.yaml");
    const ConfigNode off = ParseYaml("{reuse_problems: false}", "aula_test.yaml");
    const auto reusing = testing::BuiltinRegistry().Create<TrajectorySolver>("aula", &on, OptionsContext{});
    const auto building = testing::BuiltinRegistry().Create<TrajectorySolver>("aula", &off, OptionsContext{});
    const SolveResult first = reusing->Solve(a);
    reusing->Solve(other);
    const WarmStart from_first = WarmStart::From(first);
    for (const WarmStart* warm : {static_cast<const WarmStart*>(nullptr), &from_first}) {
      const SolveResult reused = reusing->Solve(b, warm);
      const SolveResult built = building->Solve(b, warm);
      ASSERT_EQ(built.status, SolveStatus::kConverged) << name << ": " << built.message;
      EXPECT_EQ(reused.status, built.status) << name;
      EXPECT_EQ(reused.iterations, built.iterations) << name;
      EXPECT_EQ(reused.cost, built.cost) << name;
      EXPECT_EQ(reused.multipliers, built.multipliers) << name;
      EXPECT_EQ(MaxDifference(reused.trajectory, built.trajectory), 0) << name;
    }
  }
}

}  // namespace
}  // namespace mops
