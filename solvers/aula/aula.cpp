// aula: an augmented Lagrangian method over Ceres. The outer loop keeps multipliers for the
// equalities (lambda) and inequalities (kappa) and a penalty mu; each inner problem is a nonlinear
// least squares solved by Levenberg-Marquardt with a sparse linear solver:
//   cost residuals             s P (f - y)
//   equality h                 sqrt(mu) (h + lambda / mu)
//   inequality g               sqrt(mu) max(0, g + kappa / mu)
// after which lambda += mu h, kappa = max(0, kappa + mu g), and mu grows (by default after every
// outer iteration that has not converged, as in KOMO). The Ceres problem is built once and reused by
// every outer iteration; its residuals read the multipliers from the solve's own state, so Solve is
// thread-safe. What makes it fast, each an option measured in `mops describe solver/aula`: costs on
// linear features condensed (CondenseLinearCosts), inner solves that end before the step Ceres would
// compute and discard (SmallDecreaseStop), evaluations cached per residual block with speculative
// Jacobians (ObjectiveBlock), and once-active inequalities kept in the Gauss-Newton model near
// activation (inequality_margin).
#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <chrono>
#include <cmath>
#include <memory>

#include "mops/log.hpp"
#include "mops/trajectory_problem.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops::solvers {
namespace {

enum class MuSchedule { kAlways, kAdaptive };

enum class LinearSolver { kSparseNormalCholesky, kDenseNormalCholesky, kDenseQr };

enum class SparseLibrary { kSuiteSparse, kEigenSparse };

enum class WarmPenalty { kInitial, kFinal };

struct AulaOptions {
  double tolerance = 1e-4;
  int max_outer = 40;
  int max_inner = 10;
  double mu0 = 1000;
  double mu_factor = 10;
  double mu_max = 1e9;
  double mu_ratio = 0.25;
  MuSchedule mu_schedule = MuSchedule::kAlways;
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;
  SparseLibrary sparse_library = SparseLibrary::kSuiteSparse;
  bool warm_start = true;
  WarmPenalty warm_penalty = WarmPenalty::kInitial;
  bool warm_multipliers = true;
  int warm_restart_after = 3;
  bool limits_as_bounds = true;
  bool bounds_line_search = false;
  double trust_region_radius = 1e6;
  double inner_function_tolerance = 1e-4;
  bool jacobi_scaling = false;
  double inner_stop_decrease = 1e-2;
  double inequality_margin = 1e-3;
  bool speculative_jacobians = true;
  bool condense_linear_costs = true;
  bool reuse_problems = true;

  static void Declare(OptionsDeclaration<AulaOptions>& d) {
    d.Add("tolerance", &AulaOptions::tolerance,
          "Largest equality |h| and inequality g allowed at convergence.")
        .Above(0);
    d.Add("max_outer", &AulaOptions::max_outer, "Augmented Lagrangian (multiplier) iterations at most.")
        .InRange(1, 1000);
    d.Add("max_inner", &AulaOptions::max_inner, "Levenberg-Marquardt iterations per outer iteration.")
        .InRange(1, 10000);
    d.Add("mu0", &AulaOptions::mu0, "Initial penalty.").Above(0);
    d.Add("mu_factor", &AulaOptions::mu_factor, "Penalty growth factor (when it grows: mu_schedule).")
        .AtLeast(1);
    d.Add("mu_max", &AulaOptions::mu_max, "Largest penalty.").Above(0);
    d.Add("mu_schedule", &AulaOptions::mu_schedule, {{"always", MuSchedule::kAlways}, {"adaptive", MuSchedule::kAdaptive}},
          "always: the penalty grows by mu_factor after every outer iteration that has not converged (as "
          "KOMO's augmented Lagrangian; measured fewest iterations on the benchmark problems); adaptive: "
          "only when the violation fell by less than mu_ratio.");
    d.Add("mu_ratio", &AulaOptions::mu_ratio,
          "adaptive: the penalty grows unless the violation fell below this fraction of the previous one.")
        .InRange(0, 1);
    d.Add("linear_solver", &AulaOptions::linear_solver, {{"sparse_normal_cholesky", LinearSolver::kSparseNormalCholesky}, {"dense_normal_cholesky", LinearSolver::kDenseNormalCholesky}, {"dense_qr", LinearSolver::kDenseQr}},
          "Ceres linear solver of the inner problems.");
    d.Add("sparse_library", &AulaOptions::sparse_library, {{"suite_sparse", SparseLibrary::kSuiteSparse}, {"eigen_sparse", SparseLibrary::kEigenSparse}},
          "Sparse Cholesky of sparse_normal_cholesky.");
    d.Add("limits_as_bounds", &AulaOptions::limits_as_bounds,
          "Treat joint-limit inequalities as bounds of the variables instead of constraint rows.");
    d.Add("bounds_line_search", &AulaOptions::bounds_line_search,
          "After a successful step that bounds cut, search along the projected step (Ceres' projected line "
          "search); off (measured 8-25% fewer instructions on the benchmark problems, same cost): keep the "
          "projected step.");
    d.Add("trust_region_radius", &AulaOptions::trust_region_radius,
          "Initial trust-region radius of Levenberg-Marquardt (1/lambda: large starts near Gauss-Newton; 1e6 "
          "measured fewest iterations on the benchmark problems).")
        .Above(0);
    d.Add("inner_function_tolerance", &AulaOptions::inner_function_tolerance,
          "An inner solve stops when an iteration lowers its cost by less than this fraction.")
        .Above(0);
    d.Add("inner_stop_decrease", &AulaOptions::inner_stop_decrease,
          "An inner solve also stops after a step taken without damping (trust region not below its initial "
          "radius) that lowered the cost by less than this fraction (near the solution Gauss-Newton's next "
          "step gains about the square of that), or after which the next step's gain, predicted from this "
          "one's and the ratio of the gradient norms, is below inner_function_tolerance. Ceres' own function "
          "tolerance only notices after computing that next step, and then discards it. 0: off (both tests). "
          "Measured 18-31% fewer instructions on the benchmark problems, same costs to 1e-4.")
        .InRange(0, 1);
    d.Add("inequality_margin", &AulaOptions::inequality_margin,
          "An inactive inequality row that has been active (positive multiplier) and is closer than this to "
          "becoming active again (in row units, like tolerance) keeps its Jacobian in the Gauss-Newton model "
          "with a zero residual: the gradient stays exact, and a step that would activate it is modelled "
          "instead of taken and rejected. 0: off. Measured on configs/experiments/draw_star.yaml (budget "
          "13): 37% fewer Levenberg-Marquardt iterations, rejected steps 1008 -> 50, trajectory costs within "
          "0.02%.")
        .AtLeast(0);
    d.Add("speculative_jacobians", &AulaOptions::speculative_jacobians,
          "Compute the Jacobians with every evaluation of a candidate step (kept for when Ceres takes the "
          "step, which it asks for next) instead of only after it is taken; measured 5-6% fewer instructions "
          "on the benchmark problems, where nearly every step is taken.");
    d.Add("condense_linear_costs", &AulaOptions::condense_linear_costs,
          "Replace the cost terms on linear features (velocities, accelerations) by one equivalent "
          "least-squares term of n rows per step (a banded Cholesky factor of their Hessian) when they have "
          "more rows than that, e.g. a velocity and an acceleration cost: same steps, less linear algebra "
          "(push benchmark: 18% fewer instructions).");
    d.Add("reuse_problems", &AulaOptions::reuse_problems,
          "Keep the Ceres problem a solve builds (its residual blocks over the trajectory) and, on the same "
          "thread, point it at the next problem of the same shape instead of building another: the same "
          "solve, bit for bit, without the construction. false: every solve builds its own.");
    d.Add("jacobi_scaling", &AulaOptions::jacobi_scaling,
          "Scale the columns of the Jacobian (Ceres' jacobi_scaling); the joint-space columns are alike, so "
          "off is measured a little faster.");
    d.Add("warm_start", &AulaOptions::warm_start,
          "Use a warm start when the caller gives one (the host does when run.warm_start is on): its "
          "trajectory instead of the problem's initial guess and, when their count matches, its multipliers. "
          "false: every solve starts cold.");
    d.Add("warm_multipliers", &AulaOptions::warm_multipliers,
          "Take a warm start's multipliers too (false: its trajectory only, multipliers from zero).");
    d.Add("warm_restart_after", &AulaOptions::warm_restart_after,
          "A warm-started solve that has not converged after this many outer iterations starts again cold (the "
          "problem's initial guess, zero multipliers, mu0) within the same solve: a warm start from a problem "
          "too far away, or from another basin, then costs at most these iterations instead of a long penalty "
          "ramp or an infeasible stall that the cold solve would not have had. 0: never.")
        .InRange(0, 1000);
    d.Add("warm_penalty", &AulaOptions::warm_penalty, {{"initial", WarmPenalty::kInitial}, {"final", WarmPenalty::kFinal}},
          "The penalty a warm-started solve begins with: initial (mu0, as a cold solve) or final (the one "
          "the warm start's solve ended at, with its multipliers: a solution of a nearby problem is then "
          "nearly feasible and needs no penalty ramp).");
  }
};

// What the residual blocks of one solve share.
struct SolveState {
  double mu = 10;
  bool speculative_jacobians = true;
  double inequality_margin = 0;
  const TrajectoryProblem* problem = nullptr;
};

// One objective at one step with the augmented Lagrangian transform of its rows. It keeps its last
// raw rows and Jacobians with the configurations they were computed at: Ceres evaluates the same
// point twice (a candidate's cost, then, once the step is taken, its Jacobian), the multiplier update
// evaluates it again, and the next outer iteration starts with it.
class ObjectiveBlock final : public ceres::CostFunction {
 public:
  ObjectiveBlock(const TrajectoryProblem& p, int objective, int step, SolveState* state, double* multipliers)
      : term_(p, objective, step), state_(state), multipliers_(multipliers), n_(p.dofs()) {
    set_num_residuals(term_.rows());
    for (std::size_t i = 0; i < term_.steps().size(); ++i) mutable_parameter_block_sizes()->push_back(n_);
    rows_.resize(term_.rows());
    cached_q_.resize(term_.steps().size() * n_);
    cached_jacobian_.resize(term_.steps().size() * term_.rows() * n_);
  }

  const TermEvaluator& term() const { return term_; }
  const Eigen::VectorXd& rows() const { return rows_; }
  /// The same objective and step of another problem of this one's shape; forgets the cache.
  void Rebind(const TrajectoryProblem& p) {
    term_.Rebind(p);
    cache_valid_ = false;
  }
  /// The rows at `q` (one configuration per term step), without the AL transform.
  bool Rows(double const* const* q) const { return EvaluateTerm(q, false); }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    if (!EvaluateTerm(parameters, jacobians != nullptr)) return false;
    const int m = static_cast<int>(rows_.size());

    const double mu = state_->mu, sqrt_mu = std::sqrt(mu);
    const ObjectiveType type = term_.objective().type;
    for (int i = 0; i < m; ++i) {
      double w = 1;
      if (type == ObjectiveType::kCost) {
        residuals[i] = rows_[i];
      } else {
        const double shifted = rows_[i] + multipliers_[i] / mu;
        if (type == ObjectiveType::kEq || shifted > 0) {
          residuals[i] = sqrt_mu * shifted;
          w = sqrt_mu;
        } else {
          // Inactive: no residual. A row that has been active (positive multiplier) keeps its
          // Jacobian within the margin of activation (zero residual, so the gradient is still
          // exact): a step that would activate it again is then modelled, not taken and rejected.
          residuals[i] = 0;
          w = multipliers_[i] > 0 && shifted > -state_->inequality_margin ? sqrt_mu : 0;
        }
      }
      if (jacobians == nullptr) continue;
      for (std::size_t b = 0; b < term_.steps().size(); ++b) {
        if (jacobians[b] == nullptr) continue;
        const double* from = cached_jacobian_.data() + (b * m + i) * n_;
        double* to = jacobians[b] + static_cast<std::ptrdiff_t>(i) * n_;
        for (int c = 0; c < n_; ++c) to[c] = w * from[c];
      }
    }
    return true;
  }

 private:
  // rows_ (and cached_jacobian_, when wanted or speculative) at q, unless they are cached already.
  bool EvaluateTerm(double const* const* q, bool want_jacobians) const {
    const std::size_t blocks = term_.steps().size();
    bool hit = cache_valid_ && (cache_has_jacobians_ || !want_jacobians);
    for (std::size_t b = 0; b < blocks && hit; ++b)
      hit = std::equal(q[b], q[b] + n_, cached_q_.data() + b * n_);
    if (hit) return true;
    const bool jacobians = want_jacobians || state_->speculative_jacobians;
    double* jp[3] = {nullptr, nullptr, nullptr};
    for (std::size_t b = 0; b < blocks; ++b) {
      std::copy(q[b], q[b] + n_, cached_q_.data() + b * n_);
      if (jacobians) jp[b] = cached_jacobian_.data() + b * rows_.size() * n_;
    }
    cache_valid_ = term_.Evaluate(q, rows_.data(), jacobians ? jp : nullptr);
    cache_has_jacobians_ = jacobians;
    return cache_valid_;
  }

  TermEvaluator term_;
  SolveState* state_;
  double* multipliers_;
  int n_;
  mutable Eigen::VectorXd rows_;
  mutable std::vector<double> cached_q_, cached_jacobian_;
  mutable bool cache_valid_ = false, cache_has_jacobians_ = false;
};

// The cost objectives on linear features (velocities, accelerations, ...), all steps together, are
// one quadratic f(q) = ||J q + r0||^2 = q'Hq - 2b'q + ||r0||^2 whose Hessian H = J'J is block-banded.
// With H = R'R (R upper block-banded, from a banded block Cholesky) and R'c = b,
// f(q) = ||R q - c||^2 + (||r0||^2 - ||c||^2): n rows per step instead of n per term and step, with
// the same J'J and gradient, so Levenberg-Marquardt takes the same steps for less linear algebra.
struct CondensedCosts {
  int width = 0;                   // block bandwidth of H
  std::vector<Eigen::MatrixXd> R;  // R[t * (width + 1) + k]: block (t, t + k)
  std::vector<Eigen::VectorXd> c;  // per step
  double constant = 0;             // ||r0||^2 - ||c||^2
};

// False when the linear costs do not make H positive definite (a step they do not reach), or the
// robot has more than kMaxCondensedDofs joints: the caller then keeps the terms as they are.
constexpr int kMaxCondensedDofs = 16;
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCondensedDofs,
                            kMaxCondensedDofs>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCondensedDofs, 1>;

// c += sign a'b, skipping the zeros of a (the Jacobians of velocities and accelerations are
// multiples of the identity; Eigen's products of dynamic 7 x 7 matrices cost several times more).
template <typename A, typename B, typename C>
void AddAtB(const A& a, const B& b, double sign, C* c) {
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    for (Eigen::Index i = 0; i < a.cols(); ++i) {
      const double v = sign * a(k, i);
      if (v == 0) continue;
      for (Eigen::Index j = 0; j < b.cols(); ++j) (*c)(i, j) += v * b(k, j);
    }
  }
}

// A <- U with U'U = A (upper triangle; the strict lower one zeroed). False when A is not clearly
// positive definite.
bool UpperCholesky(Small* A) {
  const int n = static_cast<int>(A->rows());
  Small& a = *A;
  double largest = 0;
  for (int i = 0; i < n; ++i) largest = std::max(largest, a(i, i));
  for (int i = 0; i < n; ++i) {
    double d = a(i, i);
    for (int k = 0; k < i; ++k) d -= a(k, i) * a(k, i);
    if (!(d > 1e-12 * largest)) return false;
    a(i, i) = std::sqrt(d);
    for (int j = i + 1; j < n; ++j) {
      double v = a(i, j);
      for (int k = 0; k < i; ++k) v -= a(k, i) * a(k, j);
      a(i, j) = v / a(i, i);
      a(j, i) = 0;
    }
  }
  return true;
}

// X <- U'^-1 X for upper-triangular U (forward substitution; Eigen's blocked solver is slow at n = 7).
template <typename M>
void LowerSolve(const Small& U, M* X) {
  const int n = static_cast<int>(U.rows());
  for (int col = 0; col < X->cols(); ++col) {
    for (int i = 0; i < n; ++i) {
      double v = (*X)(i, col);
      for (int j = 0; j < i; ++j) {
        if (U(j, i) != 0) v -= U(j, i) * (*X)(j, col);
      }
      (*X)(i, col) = v / U(i, i);
    }
  }
}

bool CondenseLinearCosts(const TrajectoryProblem& p, const std::vector<int>& objectives,
                         CondensedCosts* out) {
  const int T = p.steps(), n = p.dofs();
  if (n > kMaxCondensedDofs) return false;
  int width = 0;
  for (int oi : objectives) width = std::max(width, p.objectives()[oi].feature->order());
  const int w1 = width + 1;
  std::vector<Small> H(static_cast<std::size_t>(T) * w1, Small::Zero(n, n));
  std::vector<SmallVector> b(T, SmallVector::Zero(n));
  double r0_norm2 = 0;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (int oi : objectives) {
    const Objective& o = p.objectives()[oi];
    const int m = o.rows();
    RowMatrix J[3] = {RowMatrix(m, n), RowMatrix(m, n), RowMatrix(m, n)};
    double* jp[3] = {J[0].data(), J[1].data(), J[2].data()};
    const double* q[3] = {zero.data(), zero.data(), zero.data()};
    Eigen::VectorXd r0(m);
    for (int t = o.first_step; t <= o.last_step; ++t) {
      const TermEvaluator term(p, oi, t);
      const std::vector<int>& steps = term.steps();
      if (steps.empty()) continue;
      if (!term.Evaluate(q, r0.data(), jp)) return false;
      r0_norm2 += r0.squaredNorm();
      for (std::size_t i = 0; i < steps.size(); ++i) {
        const int si = steps[i];
        AddAtB(J[i], r0, -1, &b[si]);
        for (std::size_t j = i; j < steps.size(); ++j) {
          AddAtB(J[i], J[j], 1, &H[static_cast<std::size_t>(si) * w1 + (steps[j] - si)]);
        }
      }
    }
  }
  // Banded block Cholesky, H = R'R, and the forward substitution R'c = b.
  std::vector<Small> R(static_cast<std::size_t>(T) * w1, Small::Zero(n, n));
  std::vector<SmallVector> c(T);
  auto block = [&](int s, int t) -> Small& { return R[static_cast<std::size_t>(s) * w1 + (t - s)]; };
  double c_norm2 = 0;
  for (int t = 0; t < T; ++t) {
    Small diag = H[static_cast<std::size_t>(t) * w1];
    for (int s = std::max(0, t - width); s < t; ++s) AddAtB(block(s, t), block(s, t), -1, &diag);
    if (!UpperCholesky(&diag)) return false;
    const Small& U = diag;
    block(t, t) = U;
    for (int k = 1; k <= width && t + k < T; ++k) {
      Small rhs = H[static_cast<std::size_t>(t) * w1 + k];
      for (int s = std::max(0, t + k - width); s < t; ++s) AddAtB(block(s, t), block(s, t + k), -1, &rhs);
      LowerSolve(U, &rhs);
      block(t, t + k) = rhs;
    }
    SmallVector rhs = b[t];
    for (int s = std::max(0, t - width); s < t; ++s) AddAtB(block(s, t), c[s], -1, &rhs);
    LowerSolve(U, &rhs);
    c[t] = rhs;
    c_norm2 += c[t].squaredNorm();
  }
  out->width = width;
  out->R.assign(R.begin(), R.end());
  out->c.assign(c.begin(), c.end());
  out->constant = std::max(0.0, r0_norm2 - c_norm2);
  return true;
}

// Step t's rows of the condensed costs: sum_k R(t, t+k) q_{t+k} - c_t.
class CondensedBlock final : public ceres::CostFunction {
 public:
  CondensedBlock(const CondensedCosts& costs, int t, int steps) : n_(static_cast<int>(costs.c[t].size())) {
    set_num_residuals(n_);
    for (int k = 0; k <= costs.width && t + k < steps; ++k) mutable_parameter_block_sizes()->push_back(n_);
    Set(costs, t);
  }
  /// Step t's rows of other condensed costs of the same shape.
  void Set(const CondensedCosts& costs, int t) {
    c_.assign(costs.c[t].data(), costs.c[t].data() + n_);
    nonzeros_.clear();
    blocks_.resize(parameter_block_sizes().size());
    for (std::size_t k = 0; k < blocks_.size(); ++k) {
      const Eigen::MatrixXd& R = costs.R[static_cast<std::size_t>(t) * (costs.width + 1) + k];
      std::vector<double>& dense = blocks_[k];
      dense.resize(static_cast<std::size_t>(n_) * n_);
      for (int i = 0; i < n_; ++i) {
        for (int j = 0; j < n_; ++j) {
          dense[static_cast<std::size_t>(i) * n_ + j] = R(i, j);
          if (R(i, j) != 0) nonzeros_.push_back({static_cast<int>(k), i, j, R(i, j)});
        }
      }
    }
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    for (int i = 0; i < n_; ++i) residuals[i] = -c_[i];
    // R blocks are mostly diagonal (the costs treat every joint alike): only their nonzeros count.
    for (const Entry& e : nonzeros_) residuals[e.row] += e.value * parameters[e.block][e.col];
    if (jacobians) {
      for (std::size_t k = 0; k < blocks_.size(); ++k) {
        if (jacobians[k]) std::copy(blocks_[k].begin(), blocks_[k].end(), jacobians[k]);
      }
    }
    return true;
  }

 private:
  struct Entry {
    int block, row, col;
    double value;
  };
  int n_;
  std::vector<double> c_;
  std::vector<std::vector<double>> blocks_;  // row-major n x n
  std::vector<Entry> nonzeros_;
};

// A constant residual (the condensed costs' constant), so Ceres' cost, and its relative tolerances,
// stay those of the problem.
class ConstantBlock final : public ceres::CostFunction {
 public:
  ConstantBlock(double value, int n) : value_(value) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(n);
  }
  void set_value(double value) { value_ = value; }
  bool Evaluate(double const* const*, double* residuals, double** jacobians) const override {
    residuals[0] = value_;
    if (jacobians && jacobians[0]) std::fill(jacobians[0], jacobians[0] + parameter_block_sizes()[0], 0.0);
    return true;
  }

 private:
  double value_;
};

// Ends an inner solve after an undamped step (trust region not below its initial radius) once the
// next step cannot gain much: when this one lowered the cost by less than `fraction` of it (near the
// solution Gauss-Newton's next step gains about the square of that), or when the next one's gain,
// predicted from this one's and the ratio of the gradient norms (a Gauss-Newton step's gain grows
// with the squared gradient), is below `tolerance` of the cost. Ceres' function tolerance tests the
// next step only after computing it, and then throws it away.
class SmallDecreaseStop final : public ceres::IterationCallback {
 public:
  SmallDecreaseStop(double fraction, double tolerance, double initial_radius)
      : fraction_(fraction), tolerance_(tolerance), initial_radius_(initial_radius) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    const double previous_gradient = gradient_;
    gradient_ = it.gradient_norm;
    if (it.iteration == 0 || !it.step_is_successful || it.trust_region_radius < initial_radius_ ||
        it.cost_change < 0) {
      return ceres::SOLVER_CONTINUE;
    }
    const double before = it.cost + it.cost_change;
    const bool small = it.cost_change < fraction_ * before;
    const double ratio = previous_gradient > 0 ? it.gradient_norm / previous_gradient : 1;
    const bool next_small = it.cost_change * ratio * ratio < tolerance_ * it.cost;
    return small || next_small ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  double fraction_, tolerance_, initial_radius_;
  double gradient_ = 0;
};

// What a solve builds from its problem's shape: the Ceres problem over the trajectory's steps,
// its residual blocks and the storage they point at. A thread keeps its last few (Aula::DoSolve)
// and rebinds one to the next problem of the same shape instead of building it again: the blocks
// are the same, only the problem they read (targets, start, scales) changes.
struct Workspace {
  std::uint64_t owner = 0;   // the Aula instance: its options decide what is built
  std::vector<long> shape;   // ShapeOf
  bool in_use = false;
  Trajectory x;              // the parameter blocks' storage
  std::vector<double> multipliers;
  SolveState state;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<ObjectiveBlock*> blocks;  // owned by problem
  std::vector<const ObjectiveBlock*> constrained;
  std::vector<double*> constrained_multipliers;
  std::vector<CondensedBlock*> condensed;  // one per step when the linear costs are condensed
  ConstantBlock* constant = nullptr;
};

constexpr std::size_t kKeptWorkspaces = 4;
constexpr long kMaxKeptValues = 1 << 16;  // larger problems (a hostile plan's) are not kept

std::vector<std::unique_ptr<Workspace>>& ThreadWorkspaces() {
  thread_local std::vector<std::unique_ptr<Workspace>> workspaces;
  return workspaces;
}

std::uint64_t NextAulaId() {
  static std::atomic<std::uint64_t> next{1};
  return next++;
}

// How a problem's objectives become blocks, decided once per solve.
struct Layout {
  std::vector<bool> as_bounds, skip;
  std::vector<Eigen::VectorXd> lower, upper;  // per objective kept as bounds
  std::vector<int> linear_costs;
  bool condense = false;
  CondensedCosts condensed;
  std::size_t total_rows = 0;  // multipliers
};

std::vector<long> ShapeOf(const TrajectoryProblem& problem, const Layout& layout) {
  std::vector<long> shape = {problem.steps(), problem.dofs(), layout.condense ? 1 : 0,
                             layout.condense && layout.condensed.constant > 0 ? 1 : 0, layout.condensed.width};
  for (std::size_t oi = 0; oi < problem.objectives().size(); ++oi) {
    const Objective& o = problem.objectives()[oi];
    shape.insert(shape.end(), {static_cast<long>(o.type), o.first_step, o.last_step, o.rows(), o.feature->order(),
                               o.feature->dimension(), layout.as_bounds[oi] ? 1 : 0, layout.skip[oi] ? 1 : 0});
  }
  return shape;
}

class Aula final : public TrajectorySolver {
 public:
  explicit Aula(const AulaOptions& options) : options_(options), id_(NextAulaId()) {}

 protected:
  void DoSolve(const TrajectoryProblem& problem, const WarmStart* warm, const StopCondition& stop_condition,
               SolveResult* result) const override {
    const bool warm_x = options_.warm_start && warm && warm->trajectory &&
                        warm->trajectory->steps == problem.steps() && warm->trajectory->dofs == problem.dofs();
    const Layout layout = LayOut(problem);
    const std::vector<long> shape = ShapeOf(problem, layout);

    // This thread's workspace of this shape, else a new one (kept unless the cache is off).
    std::vector<std::unique_ptr<Workspace>>& kept = ThreadWorkspaces();
    std::unique_ptr<Workspace> fresh;
    Workspace* found = nullptr;
    if (options_.reuse_problems) {
      for (std::size_t i = 0; i < kept.size(); ++i) {
        if (kept[i]->owner == id_ && !kept[i]->in_use && kept[i]->shape == shape) {
          std::rotate(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(i),
                      kept.begin() + static_cast<std::ptrdiff_t>(i) + 1);
          found = kept.front().get();
          break;
        }
      }
    }
    const Trajectory& start = warm_x ? *warm->trajectory : problem.initial_guess();
    if (found) {
      std::copy(start.q.begin(), start.q.end(), found->x.q.begin());
      found->x.dt = start.dt;
      Rebind(problem, layout, found);
    } else {
      fresh = std::make_unique<Workspace>();
      fresh->owner = id_;
      fresh->shape = shape;
      fresh->x = start;
      Build(problem, layout, fresh.get());
      found = fresh.get();
      if (options_.reuse_problems && static_cast<long>(problem.steps()) * problem.dofs() <= kMaxKeptValues) {
        bool any_in_use = false;
        for (const auto& w : kept) any_in_use = any_in_use || w->in_use;
        if (!any_in_use) {  // a solve inside a solve (not done today) keeps its own
          kept.insert(kept.begin(), std::move(fresh));
          if (kept.size() > kKeptWorkspaces) kept.pop_back();
        }
      }
    }
    Workspace& ws = *found;
    ws.in_use = true;
    struct Release {
      Workspace* w;
      ~Release() { w->in_use = false; }
    } release{&ws};

    Trajectory& x = ws.x;
    ceres::Problem& ceres_problem = *ws.problem;
    SolveState& state = ws.state;
    state.mu = options_.mu0;
    state.speculative_jacobians = options_.speculative_jacobians;
    state.inequality_margin = options_.inequality_margin;
    state.problem = &problem;
    std::vector<double>& multipliers = ws.multipliers;
    std::fill(multipliers.begin(), multipliers.end(), 0.0);
    if (warm_x && options_.warm_multipliers && warm->multipliers && warm->multipliers->size() == multipliers.size()) {
      std::copy(warm->multipliers->begin(), warm->multipliers->end(), multipliers.begin());
      if (options_.warm_penalty == WarmPenalty::kFinal && warm->penalty > 0)
        state.mu = std::min(warm->penalty, options_.mu_max);
    }
    // Joint limits become bounds of the variables (Ceres projects its steps onto them): exact, and
    // no rows in the linear systems.
    for (std::size_t oi = 0; oi < problem.objectives().size(); ++oi) {
      if (!layout.as_bounds[oi]) continue;
      const Objective& o = problem.objectives()[oi];
      for (int t = o.first_step; t <= o.last_step; ++t) {
        for (int i = 0; i < problem.dofs(); ++i) {
          double& v = x.row(t)[i];
          v = std::clamp(v, layout.lower[oi][i], layout.upper[oi][i]);
          ceres_problem.SetParameterLowerBound(x.row(t), i, layout.lower[oi][i]);
          ceres_problem.SetParameterUpperBound(x.row(t), i, layout.upper[oi][i]);
        }
      }
    }
    const std::vector<const ObjectiveBlock*>& constrained = ws.constrained;
    const std::vector<double*>& constrained_multipliers = ws.constrained_multipliers;

    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = options_.linear_solver == LinearSolver::kDenseQr ? ceres::DENSE_QR
                            : options_.linear_solver == LinearSolver::kDenseNormalCholesky
                                ? ceres::DENSE_NORMAL_CHOLESKY
                                : ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type =
        options_.sparse_library == SparseLibrary::kSuiteSparse ? ceres::SUITE_SPARSE : ceres::EIGEN_SPARSE;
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

    SmallDecreaseStop stop(options_.inner_stop_decrease, options_.inner_function_tolerance,
                           options_.trust_region_radius);
    if (options_.inner_stop_decrease > 0) so.callbacks.push_back(&stop);
    double previous_violation = INFINITY;
    const bool always = options_.mu_schedule == MuSchedule::kAlways;
    double best_violation = INFINITY;
    int stalled = 0;
    int iterations = 0;
    bool warm_now = warm_x;  // a warm start that has not been given up
    for (int outer = 0, since_start = 0; since_start < options_.max_outer; ++outer, ++since_start) {
      if (warm_now && options_.warm_restart_after > 0 && since_start == options_.warm_restart_after) {
        // The warm start did not pay: start again from the problem's own initial guess, cold.
        warm_now = false;
        since_start = 0;
        const Trajectory& guess = problem.initial_guess();
        std::copy(guess.q.begin(), guess.q.end(), x.q.begin());
        for (int t = 0; t < problem.steps(); ++t) {
          for (int i = 0; i < problem.dofs(); ++i) {
            const double lo = ceres_problem.GetParameterLowerBound(x.row(t), i);
            const double hi = ceres_problem.GetParameterUpperBound(x.row(t), i);
            x.row(t)[i] = std::clamp(x.row(t)[i], lo, hi);
          }
        }
        std::fill(multipliers.begin(), multipliers.end(), 0.0);
        state.mu = options_.mu0;
        previous_violation = INFINITY;
        best_violation = INFINITY;
        stalled = 0;
      }
      if (stop_condition.StopRequested()) {
        Finish(problem, x, SolveStatus::kTimeLimit,
               stop_condition.Cancelled() ? "stopped" : "time limit reached", iterations, result);
        result->multipliers = multipliers;
        result->penalty = state.mu;
        return;
      }
      so.max_solver_time_in_seconds = std::min(1e9, stop_condition.SecondsLeft());
      ceres::Solver::Summary summary;
      ceres::Solve(so, &ceres_problem, &summary);
      iterations += static_cast<int>(summary.iterations.size());
      if (summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost)) {
        Finish(problem, x, SolveStatus::kNumericalFailure, "inner solve failed: " + summary.message,
               iterations, result);
        return;
      }
      // Multiplier update and violation.
      double violation = 0;
      for (std::size_t b = 0; b < constrained.size(); ++b) {
        const ObjectiveBlock& block = *constrained[b];
        std::vector<const double*> params;
        for (int s : block.term().steps()) params.push_back(x.row(s));
        if (!block.Rows(params.data())) {
          Finish(problem, x, SolveStatus::kNumericalFailure, "a constraint is not finite at the solution",
                 iterations, result);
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
                 std::to_string(state.mu) + " (" + summary.message + ")");
      }
      if (violation <= options_.tolerance) {
        Finish(problem, x, SolveStatus::kConverged, "", iterations, result);
        result->multipliers = multipliers;
        result->penalty = state.mu;
        return;
      }
      // Infeasible: the violation stopped falling although the penalty is at its largest.
      if (violation > 0.99 * best_violation && state.mu >= options_.mu_max) {
        if (++stalled >= 3) {
          Finish(problem, x, SolveStatus::kInfeasible,
                 "constraint violation stalled at " + std::to_string(violation) + " with the largest penalty",
                 iterations, result);
          return;
        }
      } else {
        stalled = 0;
      }
      best_violation = std::min(best_violation, violation);
      if (always || violation > options_.mu_ratio * previous_violation)
        state.mu = std::min(state.mu * options_.mu_factor, options_.mu_max);
      previous_violation = violation;
    }
    Finish(problem, x, SolveStatus::kIterationLimit, "outer iteration limit reached", iterations, result);
  }

 private:
  // Which objectives become bounds, which linear costs are condensed, and into what.
  Layout LayOut(const TrajectoryProblem& problem) const {
    Layout l;
    const std::size_t count = problem.objectives().size();
    l.as_bounds.assign(count, false);
    l.lower.resize(count);
    l.upper.resize(count);
    long linear_rows = 0;
    for (std::size_t oi = 0; oi < count; ++oi) {
      const Objective& o = problem.objectives()[oi];
      if (o.type != ObjectiveType::kCost)
        l.total_rows += static_cast<std::size_t>(o.rows() * (o.last_step - o.first_step + 1));
      if (options_.limits_as_bounds && o.type == ObjectiveType::kIneq && o.scale > 0 && o.target.size() == 0 &&
          o.projection.size() == 0 && o.feature->JointBounds(&l.lower[oi], &l.upper[oi])) {
        l.as_bounds[oi] = true;
      }
      // Linear cost terms with more rows than the n per step of their condensed form are condensed.
      if (o.type == ObjectiveType::kCost && o.feature->linear()) {
        l.linear_costs.push_back(static_cast<int>(oi));
        linear_rows += static_cast<long>(o.rows()) * (o.last_step - o.first_step + 1);
      }
    }
    l.condense = options_.condense_linear_costs && linear_rows > static_cast<long>(problem.dofs()) * problem.steps() &&
                 CondenseLinearCosts(problem, l.linear_costs, &l.condensed);
    l.skip = l.as_bounds;
    if (l.condense) {
      for (int oi : l.linear_costs) l.skip[oi] = true;
    }
    return l;
  }

  // The Ceres problem of `problem` over ws->x, which holds the start trajectory.
  void Build(const TrajectoryProblem& problem, const Layout& layout, Workspace* ws) const {
    ceres::Problem::Options problem_options;
    problem_options.enable_fast_removal = false;
    ws->problem = std::make_unique<ceres::Problem>(problem_options);
    ceres::Problem& ceres_problem = *ws->problem;
    Trajectory& x = ws->x;
    ws->multipliers.assign(layout.total_rows, 0.0);
    for (int t = 0; t < problem.steps(); ++t) ceres_problem.AddParameterBlock(x.row(t), problem.dofs());
    if (layout.condense && layout.condensed.constant > 0) {
      ws->constant = new ConstantBlock(std::sqrt(layout.condensed.constant), problem.dofs());
      ceres_problem.AddResidualBlock(ws->constant, nullptr, x.row(0));
    }
    // Step-major order: Ceres evaluates blocks in the order they were added, so the features of
    // one step run one after another and share its forward kinematics (RobotModel::Chain's cache).
    std::size_t used = 0;
    for (int t = 0; t < problem.steps(); ++t) {
      if (layout.condense) {
        auto* block = new CondensedBlock(layout.condensed, t, problem.steps());
        std::vector<double*> params;
        for (int k = 0; k < static_cast<int>(block->parameter_block_sizes().size()); ++k)
          params.push_back(x.row(t + k));
        ceres_problem.AddResidualBlock(block, nullptr, params);
        ws->condensed.push_back(block);
      }
      for (std::size_t oi = 0; oi < problem.objectives().size(); ++oi) {
        const Objective& o = problem.objectives()[oi];
        if (layout.skip[oi] || t < o.first_step || t > o.last_step) continue;
        double* mult = nullptr;
        if (o.type != ObjectiveType::kCost) {
          mult = ws->multipliers.data() + used;
          used += static_cast<std::size_t>(o.rows());
        }
        auto* block = new ObjectiveBlock(problem, static_cast<int>(oi), t, &ws->state, mult);
        std::vector<double*> params;
        for (int s : block->term().steps()) params.push_back(x.row(s));
        if (params.empty()) {
          delete block;  // depends on the fixed prefix only
          continue;
        }
        ceres_problem.AddResidualBlock(block, nullptr, params);
        ws->blocks.push_back(block);
        if (mult) {
          ws->constrained.push_back(block);
          ws->constrained_multipliers.push_back(mult);
        }
      }
    }
  }

  // Points a workspace built for a problem of this shape at `problem`.
  static void Rebind(const TrajectoryProblem& problem, const Layout& layout, Workspace* ws) {
    for (ObjectiveBlock* block : ws->blocks) block->Rebind(problem);
    for (std::size_t t = 0; t < ws->condensed.size(); ++t) ws->condensed[t]->Set(layout.condensed, static_cast<int>(t));
    if (ws->constant) ws->constant->set_value(std::sqrt(layout.condensed.constant));
  }

  void Finish(const TrajectoryProblem& problem, Trajectory x, SolveStatus status, std::string message,
              int iterations, SolveResult* result) const {
    const ProblemEvaluation e = problem.Evaluate(x);
    result->status = status;
    if (status == SolveStatus::kConverged &&
        (e.max_eq_violation > options_.tolerance || e.max_ineq_violation > options_.tolerance)) {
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
  std::uint64_t id_;
};

}  // namespace
}  // namespace mops::solvers

MOPS_PLUGIN(mops::TrajectorySolver, "aula",
            "Augmented Lagrangian over Ceres (Levenberg-Marquardt, sparse Cholesky)", mops::solvers::Aula,
            mops::solvers::AulaOptions)
