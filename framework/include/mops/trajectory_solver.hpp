// Level 3: trajectory optimisation (KOMO-style problems, solved e.g. by an augmented Lagrangian).
#pragma once

#include <string>
#include <string_view>

#include "mops/plugin.hpp"
#include "mops/stop.hpp"
#include "mops/trajectory.hpp"

namespace mops {

class TrajectoryProblem;  // mops/trajectory_problem.hpp

enum class SolveStatus {
  kNotSet,            ///< the solver did not say (a failure)
  kConverged,         ///< constraints met within tolerance, cost stationary
  kInfeasible,        ///< no point meeting the constraints was found
  kIterationLimit,
  kTimeLimit,         ///< the stop condition fired (deadline or cancel)
  kNumericalFailure,  ///< NaN/inf in a feature or a failed linear solve
};
std::string_view ToString(SolveStatus status);

/// Outcome of one solve; starts as kNotSet (a failure).
struct SolveResult {
  SolveStatus status = SolveStatus::kNotSet;
  Trajectory trajectory;
  double cost = 0;
  double max_eq_violation = 0;
  double max_ineq_violation = 0;
  int iterations = 0;
  double seconds = 0;
  std::string message;
  bool IsSolutionUsable() const { return status == SolveStatus::kConverged; }
};

/// Solve is const and must be safe to call from several threads at once: the host evaluates
/// optimiser candidates in parallel. The base times the call and checks a status was set.
class TrajectorySolver : public PluginObject {
 public:
  /// Solves `problem` from `warm_start` (null: the problem's initial guess) until converged, a
  /// limit of the solver's, or `stop` (then kTimeLimit with the best point so far).
  SolveResult Solve(const TrajectoryProblem& problem, const Trajectory* warm_start = nullptr,
                    const StopCondition& stop = {}) const;

 protected:
  virtual void DoSolve(const TrajectoryProblem& problem, const Trajectory* warm_start, const StopCondition& stop,
                       SolveResult* result) const = 0;
};

template <>
struct PluginKindOf<TrajectorySolver> {
  static constexpr PluginKind value = PluginKind::kSolver;
};

}  // namespace mops
