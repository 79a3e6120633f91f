// aula: an augmented Lagrangian method over Ceres. The outer loop keeps multipliers for the
// equalities (lambda) and inequalities (kappa) and a penalty mu; each inner problem is a nonlinear
// least squares solved by Levenberg-Marquardt with a sparse linear solver:
//   cost residuals             s P (f - y)
//   equality h                 sqrt(mu) (h + lambda / mu)
//   inequality g               sqrt(mu) max(0, g + kappa / mu)
// after which lambda += mu h, kappa = max(0, kappa + mu g), and mu grows (by default after every
// outer iteration that has not converged, as in KOMO). The Ceres problem is built once and reused by every outer iteration; its
// residuals read the multipliers from the solve's own state, so Solve is thread-safe.
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "mops/log.hpp"
#include "mops/trajectory_problem.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops::solvers {
namespace {

struct AulaOptions {
  double tolerance = 1e-4;
  int max_outer = 40;
  int max_inner = 10;
  double mu0 = 1000;
  double mu_factor = 10;
  double mu_max = 1e9;
  double mu_ratio = 0.25;
  std::string mu_schedule = "always";
  double time_limit_s = 10;
  std::string linear_solver = "sparse_normal_cholesky";
  std::string sparse_library = "suite_sparse";
  bool warm_start = false;
  bool limits_as_bounds = true;
  bool bounds_line_search = false;
  double trust_region_radius = 1e6;
  double inner_function_tolerance = 1e-4;
  bool jacobi_scaling = false;

  static void Declare(OptionsDeclaration<AulaOptions>& d) {
    d.Add("tolerance", &AulaOptions::tolerance, "Largest equality |h| and inequality g allowed at convergence.")
        .Above(0);
    d.Add("max_outer", &AulaOptions::max_outer, "Augmented Lagrangian (multiplier) iterations at most.").InRange(1, 1000);
    d.Add("max_inner", &AulaOptions::max_inner, "Levenberg-Marquardt iterations per outer iteration.").InRange(1, 10000);
    d.Add("mu0", &AulaOptions::mu0, "Initial penalty.").Above(0);
    d.Add("mu_factor", &AulaOptions::mu_factor, "Penalty growth factor (when it grows: mu_schedule).").AtLeast(1);
    d.Add("mu_max", &AulaOptions::mu_max, "Largest penalty.").Above(0);
    d.Add("mu_schedule", &AulaOptions::mu_schedule,
          "always: the penalty grows by mu_factor after every outer iteration that has not converged (as KOMO's "
          "augmented Lagrangian; measured fewest iterations on the benchmark problems); adaptive: only when the "
          "violation fell by less than mu_ratio.")
        .OneOf({"always", "adaptive"});
    d.Add("mu_ratio", &AulaOptions::mu_ratio,
          "adaptive: the penalty grows unless the violation fell below this fraction of the previous one.")
        .InRange(0, 1);
    d.Add("time_limit_s", &AulaOptions::time_limit_s, "Wall-time limit of one solve.").Above(0);
    d.Add("linear_solver", &AulaOptions::linear_solver, "Ceres linear solver of the inner problems.")
        .OneOf({"sparse_normal_cholesky", "dense_normal_cholesky", "dense_qr"});
    d.Add("sparse_library", &AulaOptions::sparse_library, "Sparse Cholesky of sparse_normal_cholesky.")
        .OneOf({"suite_sparse", "eigen_sparse"});
    d.Add("limits_as_bounds", &AulaOptions::limits_as_bounds,
          "Treat joint-limit inequalities as bounds of the variables instead of constraint rows.");
    d.Add("bounds_line_search", &AulaOptions::bounds_line_search,
          "After a successful step that bounds cut, search along the projected step (Ceres' projected line "
          "search); off (measured 8-25% fewer instructions on the benchmark problems, same cost): keep the "
          "projected step.");
    d.Add("trust_region_radius", &AulaOptions::trust_region_radius,
          "Initial trust-region radius of Levenberg-Marquardt (1/lambda: large starts near Gauss-Newton; 1e6 measured "
          "fewest iterations on the benchmark problems).")
        .Above(0);
    d.Add("inner_function_tolerance", &AulaOptions::inner_function_tolerance,
          "An inner solve stops when an iteration lowers its cost by less than this fraction.")
        .Above(0);
    d.Add("jacobi_scaling", &AulaOptions::jacobi_scaling, "Scale the columns of the Jacobian (Ceres' jacobi_scaling); the joint-space columns are alike, so off "
          "is measured a little faster.");
    d.Add("warm_start", &AulaOptions::warm_start,
          "Start from the given trajectory instead of the problem's initial guess (off: a measured prototype found "
          "warm starts inside CMA-ES change which optimum it reaches).");
  }
};

// What the residual blocks of one solve share.
struct SolveState {
  double mu = 10;
  const TrajectoryProblem* problem = nullptr;
};

// One objective at one step with the augmented Lagrangian transform of its rows.
class ObjectiveBlock final : public ceres::CostFunction {
 public:
  ObjectiveBlock(const TrajectoryProblem& p, int objective, int step, SolveState* state, double* multipliers)
      : term_(p, objective, step), state_(state), multipliers_(multipliers) {
    set_num_residuals(term_.rows());
    for (std::size_t i = 0; i < term_.steps().size(); ++i) mutable_parameter_block_sizes()->push_back(p.dofs());
    rows_.resize(term_.rows());
  }

  const TermEvaluator& term() const { return term_; }
  const Eigen::VectorXd& rows() const { return rows_; }
  /// The rows at `q` (one configuration per term step), without the AL transform.
  bool Rows(double const* const* q) const { return term_.Evaluate(q, rows_.data(), nullptr); }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    if (!term_.Evaluate(parameters, rows_.data(), jacobians)) return false;
    const int m = static_cast<int>(rows_.size());
    const double mu = state_->mu, sqrt_mu = std::sqrt(mu);
    const ObjectiveType type = term_.objective().type;
    for (int i = 0; i < m; ++i) {
      double w = 1;
      if (type == ObjectiveType::kCost) {
        residuals[i] = rows_[i];
        continue;
      }
      const double shifted = rows_[i] + multipliers_[i] / mu;
      if (type == ObjectiveType::kEq || shifted > 0) {
        residuals[i] = sqrt_mu * shifted;
        w = sqrt_mu;
      } else {
        residuals[i] = 0;
        w = 0;
      }
      if (jacobians) {
        for (std::size_t b = 0; b < term_.steps().size(); ++b) {
          if (jacobians[b] == nullptr) continue;
          double* row = jacobians[b] + static_cast<std::ptrdiff_t>(i) * parameter_block_sizes()[b];
          for (int c = 0; c < parameter_block_sizes()[b]; ++c) row[c] *= w;
        }
      }
    }
    return true;
  }

 private:
  TermEvaluator term_;
  SolveState* state_;
  double* multipliers_;
  mutable Eigen::VectorXd rows_;
};

class Aula final : public TrajectorySolver {
 public:
  explicit Aula(const AulaOptions& options) : options_(options) {}

 protected:
  void DoSolve(const TrajectoryProblem& problem, const Trajectory* warm_start, SolveResult* result) const override {
    const auto start = std::chrono::steady_clock::now();
    Trajectory x = options_.warm_start && warm_start && warm_start->steps == problem.steps() &&
                           warm_start->dofs == problem.dofs()
                       ? *warm_start
                       : problem.initial_guess();
    SolveState state;
    state.mu = options_.mu0;
    state.problem = &problem;

    // Multipliers: one per row of every constrained (objective, step).
    std::size_t total_rows = 0;
    for (const Objective& o : problem.objectives()) {
      if (o.type != ObjectiveType::kCost) total_rows += static_cast<std::size_t>(o.rows() * (o.last_step - o.first_step + 1));
    }
    std::vector<double> multipliers(total_rows, 0.0);

    ceres::Problem::Options problem_options;
    problem_options.enable_fast_removal = false;
    ceres::Problem ceres_problem(problem_options);
    for (int t = 0; t < problem.steps(); ++t) ceres_problem.AddParameterBlock(x.row(t), problem.dofs());
    std::vector<const ObjectiveBlock*> constrained;
    std::vector<double*> constrained_multipliers;
    std::vector<bool> as_bounds(problem.objectives().size(), false);
    for (std::size_t oi = 0; oi < problem.objectives().size(); ++oi) {
      const Objective& o = problem.objectives()[oi];
      Eigen::VectorXd lower, upper;
      if (options_.limits_as_bounds && o.type == ObjectiveType::kIneq && o.scale > 0 && o.target.size() == 0 &&
          o.projection.size() == 0 && o.feature->JointBounds(&lower, &upper)) {
        // Joint limits become bounds of the variables (Ceres projects its steps onto them): exact, and
        // no rows in the linear systems.
        as_bounds[oi] = true;
        for (int t = o.first_step; t <= o.last_step; ++t) {
          for (int i = 0; i < problem.dofs(); ++i) {
            double& v = x.row(t)[i];
            v = std::clamp(v, lower[i], upper[i]);
            ceres_problem.SetParameterLowerBound(x.row(t), i, lower[i]);
            ceres_problem.SetParameterUpperBound(x.row(t), i, upper[i]);
          }
        }
      }
    }
    // Step-major order: Ceres evaluates blocks in the order they were added, so the features of
    // one step run one after another and share its forward kinematics (RobotModel::Chain's cache).
    std::size_t used = 0;
    for (int t = 0; t < problem.steps(); ++t) {
      for (std::size_t oi = 0; oi < problem.objectives().size(); ++oi) {
        const Objective& o = problem.objectives()[oi];
        if (as_bounds[oi] || t < o.first_step || t > o.last_step) continue;
        double* mult = nullptr;
        if (o.type != ObjectiveType::kCost) {
          mult = multipliers.data() + used;
          used += static_cast<std::size_t>(o.rows());
        }
        auto* block = new ObjectiveBlock(problem, static_cast<int>(oi), t, &state, mult);
        std::vector<double*> params;
        for (int s : block->term().steps()) params.push_back(x.row(s));
        if (params.empty()) {
          delete block;  // depends on the fixed prefix only
          continue;
        }
        ceres_problem.AddResidualBlock(block, nullptr, params);
        if (mult) {
          constrained.push_back(block);
          constrained_multipliers.push_back(mult);
        }
      }
    }

    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = options_.linear_solver == "dense_qr"                ? ceres::DENSE_QR
                            : options_.linear_solver == "dense_normal_cholesky" ? ceres::DENSE_NORMAL_CHOLESKY
                                                                                : ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type =
        options_.sparse_library == "suite_sparse" ? ceres::SUITE_SPARSE : ceres::EIGEN_SPARSE;
    so.max_num_iterations = options_.max_inner;
    so.function_tolerance = options_.inner_function_tolerance;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-10;
    so.num_threads = 1;
    if (!options_.bounds_line_search) so.max_num_line_search_step_size_iterations = 0;
    so.initial_trust_region_radius = options_.trust_region_radius;
    so.jacobi_scaling = options_.jacobi_scaling;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;

    double previous_violation = INFINITY;
    const bool always = options_.mu_schedule == "always";
    double best_violation = INFINITY;
    int stalled = 0;
    int iterations = 0;
    for (int outer = 0; outer < options_.max_outer; ++outer) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (elapsed > options_.time_limit_s) {
        Finish(problem, x, SolveStatus::kTimeLimit, "time limit reached", iterations, result);
        return;
      }
      so.max_solver_time_in_seconds = options_.time_limit_s - elapsed;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &ceres_problem, &summary);
      iterations += static_cast<int>(summary.iterations.size());
      if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) {
        Finish(problem, x, SolveStatus::kNumericalFailure, "inner solve failed: " + summary.message, iterations, result);
        return;
      }
      // Multiplier update and violation.
      double violation = 0;
      for (std::size_t b = 0; b < constrained.size(); ++b) {
        const ObjectiveBlock& block = *constrained[b];
        std::vector<const double*> params;
        for (int s : block.term().steps()) params.push_back(x.row(s));
        if (!block.Rows(params.data())) {
          Finish(problem, x, SolveStatus::kNumericalFailure, "a constraint is not finite at the solution", iterations, result);
          return;
        }
        double* mult = constrained_multipliers[b];
        const Eigen::VectorXd& rows = block.rows();
        for (int i = 0; i < rows.size(); ++i) {
          if (block.term().objective().type == ObjectiveType::kEq) {
            violation = std::max(violation, std::abs(rows[i]));
            mult[i] += state.mu * rows[i];
          } else {
            violation = std::max(violation, rows[i]);
            mult[i] = std::max(0.0, mult[i] + state.mu * rows[i]);
          }
        }
      }
      if (GetLogLevel() == LogLevel::kDebug) {
        LogDebug("aula outer " + std::to_string(outer) + ": " + std::to_string(summary.iterations.size()) +
                 " LM iterations (" + std::to_string(summary.num_successful_steps) + " successful), cost " +
                 std::to_string(summary.final_cost) + ", violation " + std::to_string(violation) + ", mu " +
                 std::to_string(state.mu));
      }
      if (violation <= options_.tolerance) {
        Finish(problem, x, SolveStatus::kConverged, "", iterations, result);
        return;
      }
      // Infeasible: the violation stopped falling although the penalty is at its largest.
      if (violation > 0.99 * best_violation && state.mu >= options_.mu_max) {
        if (++stalled >= 3) {
          Finish(problem, x, SolveStatus::kInfeasible,
                 "constraint violation stalled at " + std::to_string(violation) + " with the largest penalty", iterations,
                 result);
          return;
        }
      } else {
        stalled = 0;
      }
      best_violation = std::min(best_violation, violation);
      if (always || violation > options_.mu_ratio * previous_violation) state.mu = std::min(state.mu * options_.mu_factor, options_.mu_max);
      previous_violation = violation;
    }
    Finish(problem, x, SolveStatus::kIterationLimit, "outer iteration limit reached", iterations, result);
  }

 private:
  void Finish(const TrajectoryProblem& problem, Trajectory x, SolveStatus status, std::string message, int iterations,
              SolveResult* result) const {
    const ProblemEvaluation e = problem.Evaluate(x);
    result->status = status;
    if (status == SolveStatus::kConverged && (e.max_eq_violation > options_.tolerance || e.max_ineq_violation > options_.tolerance)) {
      result->status = SolveStatus::kIterationLimit;
    }
    result->message = std::move(message);
    result->cost = e.cost;
    result->max_eq_violation = e.max_eq_violation;
    result->max_ineq_violation = e.max_ineq_violation;
    result->iterations = iterations;
    result->trajectory = std::move(x);
  }

  AulaOptions options_;
};

}  // namespace
}  // namespace mops::solvers

MOPS_PLUGIN(mops::TrajectorySolver, "aula", "Augmented Lagrangian over Ceres (Levenberg-Marquardt, sparse Cholesky)",
            mops::solvers::Aula, mops::solvers::AulaOptions)
