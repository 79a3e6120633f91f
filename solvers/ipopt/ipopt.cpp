// ipopt: the same trajectory problems through IPOPT (Debian's coinor-libipopt), so every aula
// result can be cross-checked and the benchmark has a peer. The Hessian of the Lagrangian is
// exact (each term's second derivatives by central differences of its analytic gradient: terms
// span at most three steps, so that is cheap), or the Gauss-Newton approximation 2 J^T J of the
// costs, or IPOPT's own limited-memory quasi-Newton approximation.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <cmath>
#include <limits>
#include <map>

#include "mops/trajectory_problem.hpp"
#include "mops/trajectory_solver.hpp"

namespace mops::solvers {
namespace {

using Ipopt::Index;
using Ipopt::Number;

enum class HessianChoice { kExact, kGaussNewton, kLimitedMemory };

struct IpoptOptions {
  double tolerance = 1e-4;
  int max_iterations = 500;
  HessianChoice hessian = HessianChoice::kExact;
  std::string linear_solver = "mumps";

  static void Declare(OptionsDeclaration<IpoptOptions>& d) {
    d.Add("tolerance", &IpoptOptions::tolerance, "Constraint violation tolerance (IPOPT's constr_viol_tol).").Above(0);
    d.Add("max_iterations", &IpoptOptions::max_iterations, "IPOPT iterations at most.").InRange(1, 100000);
    d.Add("hessian", &IpoptOptions::hessian, {{"exact", HessianChoice::kExact}, {"gauss_newton", HessianChoice::kGaussNewton}, {"limited_memory", HessianChoice::kLimitedMemory}},
          "exact: the Lagrangian's Hessian (second derivatives by central differences of the analytic "
          "gradients); gauss_newton: 2 J^T J of the cost terms only; limited_memory: IPOPT's L-BFGS.");
    d.Add("linear_solver", &IpoptOptions::linear_solver, "IPOPT's linear solver (Debian's build has MUMPS).")
        .OneOf({"mumps"});
  }
};

class TrajectoryNlp final : public Ipopt::TNLP {
 public:
  enum class Hessian { kExact, kGaussNewton, kNone };
  TrajectoryNlp(const TrajectoryProblem& p, Hessian hessian)
      : p_(p), n_(p.dofs()), hessian_(hessian), gauss_newton_(hessian != Hessian::kNone) {
    for (std::size_t o = 0; o < p.objectives().size(); ++o) {
      const Objective& obj = p.objectives()[o];
      for (int t = obj.first_step; t <= obj.last_step; ++t) {
        TermEvaluator term(p, static_cast<int>(o), t);
        if (term.steps().empty()) continue;
        (obj.type == ObjectiveType::kCost ? costs_ : constraints_).push_back(std::move(term));
      }
    }
    for (const TermEvaluator& c : constraints_) {
      rows_ += c.rows();
      jac_nnz_ += static_cast<Index>(c.rows() * c.steps().size() * n_);
    }
    // Gauss-Newton Hessian structure: blocks (s, s') with 0 <= s - s' <= 2, lower triangle.
    for (int s = 0; s < p.steps(); ++s) {
      for (int r = std::max(0, s - 2); r <= s; ++r) {
        block_offset_[{s, r}] = hess_nnz_;
        hess_nnz_ += s == r ? n_ * (n_ + 1) / 2 : n_ * n_;
      }
    }
    result_ = p.initial_guess();
  }

  Trajectory result_;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = p_.steps() * n_;
    m = rows_;
    nnz_jac_g = jac_nnz_;
    nnz_h_lag = gauss_newton_ ? hess_nnz_ : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    std::fill(x_l, x_l + n, -1e19);
    std::fill(x_u, x_u + n, 1e19);
    Index row = 0;
    for (const TermEvaluator& c : constraints_) {
      for (int i = 0; i < c.rows(); ++i, ++row) {
        g_l[row] = c.objective().type == ObjectiveType::kEq ? 0.0 : -1e19;
        g_u[row] = 0.0;
      }
    }
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    std::copy(p_.initial_guess().q.begin(), p_.initial_guess().q.begin() + n, x);
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = 0;
    Eigen::VectorXd r;
    for (const TermEvaluator& c : costs_) {
      r.resize(c.rows());
      if (!c.Evaluate(Configs(c, x).data(), r.data(), nullptr)) return false;
      f += r.squaredNorm();
    }
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    std::fill(grad, grad + n, 0.0);
    Eigen::VectorXd r;
    std::vector<RowMatrix> J;
    for (const TermEvaluator& c : costs_) {
      if (!EvaluateWithJacobians(c, x, &r, &J)) return false;
      for (std::size_t b = 0; b < J.size(); ++b) {
        Eigen::Map<Eigen::VectorXd>(grad + c.steps()[b] * n_, n_) += 2.0 * J[b].transpose() * r;
      }
    }
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    Index row = 0;
    for (const TermEvaluator& c : constraints_) {
      if (!c.Evaluate(Configs(c, x).data(), g + row, nullptr)) return false;
      row += c.rows();
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* iRow, Index* jCol, Number* values) override {
    Index k = 0, row = 0;
    if (values == nullptr) {
      for (const TermEvaluator& c : constraints_) {
        for (int i = 0; i < c.rows(); ++i) {
          for (int s : c.steps()) {
            for (int j = 0; j < n_; ++j, ++k) {
              iRow[k] = row + i;
              jCol[k] = s * n_ + j;
            }
          }
        }
        row += c.rows();
      }
      return true;
    }
    Eigen::VectorXd r;
    std::vector<RowMatrix> J;
    for (const TermEvaluator& c : constraints_) {
      if (!EvaluateWithJacobians(c, x, &r, &J)) return false;
      for (int i = 0; i < c.rows(); ++i) {
        for (std::size_t b = 0; b < J.size(); ++b) {
          for (int j = 0; j < n_; ++j) values[k++] = J[b](i, j);
        }
      }
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (const auto& [key, offset] : block_offset_) {
        const auto [s, r] = key;
        Index k = offset;
        for (int i = 0; i < n_; ++i) {
          for (int j = 0; j < (s == r ? i + 1 : n_); ++j, ++k) {
            iRow[k] = s * n_ + i;
            jCol[k] = r * n_ + j;
          }
        }
      }
      return true;
    }
    std::fill(values, values + hess_nnz_, 0.0);
    Index row = 0;
    for (const TermEvaluator& c : costs_) {
      if (!AddTermHessian(c, x, obj_factor, nullptr, values)) return false;
    }
    if (hessian_ == Hessian::kExact) {
      for (const TermEvaluator& c : constraints_) {
        if (!AddTermHessian(c, x, 1.0, lambda + row, values)) return false;
        row += c.rows();
      }
    }
    return true;
  }

  // Adds one term's part of the Hessian of the Lagrangian. Costs (multipliers == null) contribute
  // obj_factor * |r|^2, constraints sum_i lambda_i g_i. With an exact Hessian the second derivatives
  // come from central differences of the term's analytic gradient; with Gauss-Newton only 2 J^T J.
  bool AddTermHessian(const TermEvaluator& c, const Number* x, double obj_factor, const Number* multipliers,
                      Number* values) const {
    const int m = c.rows(), blocks = static_cast<int>(c.steps().size()), vars = blocks * n_;
    using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    std::vector<RowMatrix> J(blocks, RowMatrix(m, n_));
    std::vector<double*> jp;
    for (auto& j : J) jp.push_back(j.data());
    Eigen::VectorXd r(m);
    std::vector<double> local(static_cast<std::size_t>(vars));
    for (int b = 0; b < blocks; ++b) std::copy(x + c.steps()[b] * n_, x + (c.steps()[b] + 1) * n_, local.begin() + b * n_);
    auto gradient = [&](const std::vector<double>& at, Eigen::VectorXd* g) -> bool {
      std::vector<const double*> q;
      for (int b = 0; b < blocks; ++b) q.push_back(at.data() + b * n_);
      if (!c.Evaluate(q.data(), r.data(), jp.data())) return false;
      const Eigen::VectorXd w = multipliers ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(multipliers, m))
                                            : Eigen::VectorXd(2.0 * obj_factor * r);
      g->resize(vars);
      for (int b = 0; b < blocks; ++b) g->segment(b * n_, n_) = J[b].transpose() * w;
      return true;
    };
    Eigen::MatrixXd H(vars, vars);
    if (hessian_ == Hessian::kExact) {
      Eigen::VectorXd gp, gm;
      for (int v = 0; v < vars; ++v) {
        const double h = 1e-5 * std::max(1.0, std::abs(local[v]));
        std::vector<double> plus = local, minus = local;
        plus[v] += h;
        minus[v] -= h;
        if (!gradient(plus, &gp) || !gradient(minus, &gm)) return false;
        H.col(v) = (gp - gm) / (2 * h);
      }
      H = 0.5 * (H + H.transpose()).eval();
    } else {
      std::vector<const double*> q;
      for (int b = 0; b < blocks; ++b) q.push_back(local.data() + b * n_);
      if (!c.Evaluate(q.data(), r.data(), jp.data())) return false;
      RowMatrix full(m, vars);
      for (int b = 0; b < blocks; ++b) full.middleCols(b * n_, n_) = J[b];
      H = 2.0 * obj_factor * full.transpose() * full;
    }
    for (int a = 0; a < blocks; ++a) {
      for (int b = 0; b <= a; ++b) {
        const int s = c.steps()[a], t = c.steps()[b];  // steps ascending: s >= t
        Index k = block_offset_.at({s, t});
        for (int i = 0; i < n_; ++i) {
          for (int j = 0; j < (s == t ? i + 1 : n_); ++j, ++k) values[k] += H(a * n_ + i, b * n_ + j);
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    std::copy(x, x + n, result_.q.begin());
  }

 private:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  // A term's rows and its Jacobian blocks (one rows x n block per step it depends on) at x.
  bool EvaluateWithJacobians(const TermEvaluator& c, const Number* x, Eigen::VectorXd* r, std::vector<RowMatrix>* J) const {
    r->resize(c.rows());
    J->resize(c.steps().size());
    std::vector<double*> jp;
    for (RowMatrix& j : *J) {
      j.resize(c.rows(), n_);
      jp.push_back(j.data());
    }
    return c.Evaluate(Configs(c, x).data(), r->data(), jp.data());
  }

  std::vector<const double*> Configs(const TermEvaluator& c, const Number* x) const {
    std::vector<const double*> q;
    for (int s : c.steps()) q.push_back(x + s * n_);
    return q;
  }

  const TrajectoryProblem& p_;
  int n_;
  Hessian hessian_;
  bool gauss_newton_;
  std::vector<TermEvaluator> costs_, constraints_;
  Index rows_ = 0, jac_nnz_ = 0, hess_nnz_ = 0;
  std::map<std::pair<int, int>, Index> block_offset_;
};

class IpoptSolver final : public TrajectorySolver {
 public:
  explicit IpoptSolver(const IpoptOptions& options) : options_(options) {}

 protected:
  void DoSolve(const TrajectoryProblem& problem, const WarmStart*, const StopCondition& stop, SolveResult* result) const override {
    const TrajectoryNlp::Hessian hessian = options_.hessian == HessianChoice::kExact          ? TrajectoryNlp::Hessian::kExact
                                           : options_.hessian == HessianChoice::kGaussNewton ? TrajectoryNlp::Hessian::kGaussNewton
                                                                                : TrajectoryNlp::Hessian::kNone;
    Ipopt::SmartPtr<TrajectoryNlp> nlp = new TrajectoryNlp(problem, hessian);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 0);
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetNumericValue("tol", 1e-6);
    app->Options()->SetNumericValue("constr_viol_tol", options_.tolerance);
    app->Options()->SetIntegerValue("max_iter", options_.max_iterations);
    // This IPOPT (3.11) has no wall-time limit: its CPU-time limit stands in for the stop condition.
    app->Options()->SetNumericValue("max_cpu_time", std::min(1e20, std::max(1e-3, stop.SecondsLeft())));
    app->Options()->SetStringValue("linear_solver", options_.linear_solver);
    app->Options()->SetStringValue("hessian_approximation", hessian == TrajectoryNlp::Hessian::kNone ? "limited-memory" : "exact");
    if (app->Initialize() != Ipopt::Solve_Succeeded) {
      result->status = SolveStatus::kNumericalFailure;
      result->message = "IPOPT failed to initialise";
      return;
    }
    const Ipopt::ApplicationReturnStatus rc = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
    const ProblemEvaluation e = problem.Evaluate(nlp->result_);
    result->trajectory = nlp->result_;
    result->cost = e.cost;
    result->max_eq_violation = e.max_eq_violation;
    result->max_ineq_violation = e.max_ineq_violation;
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
    result->iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
    switch (rc) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
        result->status = e.max_eq_violation <= options_.tolerance && e.max_ineq_violation <= options_.tolerance
                             ? SolveStatus::kConverged
                             : SolveStatus::kIterationLimit;
        break;
      case Ipopt::Infeasible_Problem_Detected:
      case Ipopt::Restoration_Failed:
        result->status = SolveStatus::kInfeasible;
        break;
      case Ipopt::Maximum_Iterations_Exceeded:
        result->status = SolveStatus::kIterationLimit;
        break;
      case Ipopt::Maximum_CpuTime_Exceeded:
        result->status = SolveStatus::kTimeLimit;
        break;
      default:
        result->status = SolveStatus::kNumericalFailure;
        break;
    }
    if (result->status != SolveStatus::kConverged) result->message = "IPOPT returned status " + std::to_string(static_cast<int>(rc));
  }

 private:
  IpoptOptions options_;
};

}  // namespace
}  // namespace mops::solvers

MOPS_PLUGIN(mops::TrajectorySolver, "ipopt", "The same trajectory problems through IPOPT (exact, Gauss-Newton or L-BFGS Hessian)",
            mops::solvers::IpoptSolver, mops::solvers::IpoptOptions)
