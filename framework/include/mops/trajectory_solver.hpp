// Level 3: trajectory optimisation (KOMO-style problems, solved e.g. by an augmented Lagrangian).
#pragma once

#include <string>
#include <string_view>
#include <vector>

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
  /// The solver's own dual state at the end (an augmented Lagrangian's multipliers, in its own
  /// order, and its last penalty), for warm-starting a later solve of a problem of the same shape.
  /// Empty / 0 when the solver keeps none.
  std::vector<double> multipliers;
  double penalty = 0;
  bool IsSolutionUsable() const { return status == SolveStatus::kConverged; }
};

/// Where a solve may start instead of the problem's initial guess: usually an earlier solve of a
/// nearby problem of the same shape (same steps, joints and objectives). A solver uses what it
/// can and ignores the rest: a trajectory of another shape, multipliers of another count.
struct WarmStart {
  const Trajectory* trajectory = nullptr;
  const std::vector<double>* multipliers = nullptr;  ///< as SolveResult::multipliers; null: none
  double penalty = 0;                                ///< as SolveResult::penalty; 0: none
  /// The warm start of `solution` (which must outlive it).
  static WarmStart From(const SolveResult& solution) {
    return WarmStart{&solution.trajectory, &solution.multipliers, solution.penalty};
  }
};

/// Solve is const and must be safe to call from several threads at once: the host evaluates
/// optimiser candidates in parallel. The base times the call and checks a status was set.
class TrajectorySolver : public PluginObject {
 public:
  /// Solves `problem` from `warm_start` (null: the problem's initial guess) until converged, a
  /// limit of the solver's, or `stop` (then kTimeLimit with the best point so far).
  SolveResult Solve(const TrajectoryProblem& problem, const WarmStart* warm_start = nullptr,
                    const StopCondition& stop = {}) const;

 protected:
  virtual void DoSolve(const TrajectoryProblem& problem, const WarmStart* warm_start, const StopCondition& stop,
                       SolveResult* result) const = 0;
};

template <>
struct PluginKindOf<TrajectorySolver> {
  static constexpr PluginKind value = PluginKind::kSolver;
};

}  // namespace mops
