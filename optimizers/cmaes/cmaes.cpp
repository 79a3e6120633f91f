// CMA-ES (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016) with weighted recombination,
// cumulative step-size adaptation, rank-one and rank-mu updates, the active (negative-weight)
// covariance update that pycma runs with CMA_active, pycma's default parameters and stop criteria,
// optional box bounds and optional IPOP restarts.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <sstream>

#include "mops/optimizer.hpp"

namespace mops::optimizers {
namespace {

enum class Restarts { kNone, kIpop };

struct CmaesOptions {
  double sigma0 = 0.01;
  int popsize = 0;
  bool active = true;
  double tolfun = 1e-11;
  double tolx = 1e-11;
  int tolflatfitness = 1;
  int tolstagnation = 0;
  int maxiter = 0;
  double tolconditioncov = 1e14;
  Restarts restarts = Restarts::kNone;
  int max_restarts = 9;
  double incpopsize = 2.0;

  static void Declare(OptionsDeclaration<CmaesOptions>& d) {
    d.Add("sigma0", &CmaesOptions::sigma0, "Initial step size (the paper: 0.01 drawing, 0.05 pushing).").Above(0);
    d.Add("popsize", &CmaesOptions::popsize, "Population size lambda; 0 = 4 + floor(3 ln n) (pycma's default).")
        .AtLeast(0);
    d.Add("active", &CmaesOptions::active, "Active covariance update with negative weights (pycma CMA_active).");
    d.Add("tolfun", &CmaesOptions::tolfun, "Stop when the recent best values and this generation span < tolfun.")
        .AtLeast(0);
    d.Add("tolx", &CmaesOptions::tolx, "Stop when every coordinate's sigma*sqrt(C_ii) and sigma*p_c < tolx.")
        .AtLeast(0);
    d.Add("tolflatfitness", &CmaesOptions::tolflatfitness,
          "Stop after this many generations in a row whose best and k-th best values are equal; 0 = never.")
        .AtLeast(0);
    d.Add("tolstagnation", &CmaesOptions::tolstagnation,
          "Generations without progress of the best and median values before stopping; 0 = 100 + 100 n^1.5/lambda.")
        .AtLeast(0);
    d.Add("maxiter", &CmaesOptions::maxiter, "Generation limit; 0 = 100 + 150 (n+3)^2/sqrt(lambda).").AtLeast(0);
    d.Add("tolconditioncov", &CmaesOptions::tolconditioncov, "Stop when the condition number of C exceeds this.")
        .Above(1);
    d.Add("restarts", &CmaesOptions::restarts, {{"none", Restarts::kNone}, {"ipop", Restarts::kIpop}},
          "Restart strategy after a stop criterion fires.");
    d.Add("max_restarts", &CmaesOptions::max_restarts, "IPOP: restarts at most.").AtLeast(0);
    d.Add("incpopsize", &CmaesOptions::incpopsize, "IPOP: population factor per restart.").AtLeast(1);
  }
};

class Cmaes final : public Optimizer {
 public:
  explicit Cmaes(const CmaesOptions& options) : options_(options) {}

 protected:
  void DoInitialize(const OptimizerProblem& problem, Rng&) override {
    n_ = static_cast<int>(problem.x0.size());
    restarts_done_ = 0;
    lambda_ = options_.popsize > 0 ? options_.popsize : 4 + static_cast<int>(std::floor(3.0 * std::log(n_)));
    x0_ = Eigen::Map<const Eigen::VectorXd>(problem.x0.data(), n_);
    Start();
  }

  std::vector<std::vector<double>> DoAsk(std::int64_t max_count) override {
    const int count = static_cast<int>(std::min<std::int64_t>(lambda_, max_count));
    Rng& r = rng();
    const bool bounded = !problem().lower.empty() || !problem().upper.empty();
    std::vector<std::vector<double>> xs(static_cast<std::size_t>(count), std::vector<double>(n_));
    for (int k = 0; k < count; ++k) {
      // Out-of-bounds samples are drawn again (a few times), then clipped: the update then uses
      // the step that was actually taken.
      for (int attempt = 0;; ++attempt) {
        for (int i = 0; i < n_; ++i) Z_(i, k) = r.Normal();
        Y_.col(k).noalias() = BD_ * Z_.col(k);
        Eigen::Map<Eigen::VectorXd> x(xs[k].data(), n_);
        x = mean_ + sigma_ * Y_.col(k);
        if (!bounded || InBounds(xs[k]) || attempt >= 10) break;
      }
      if (bounded && !InBounds(xs[k])) {
        ClipToBounds(xs[k]);
        Eigen::Map<const Eigen::VectorXd> x(xs[k].data(), n_);
        Y_.col(k) = (x - mean_) / sigma_;
        // z with y = B D z, so that ||z|| = ||C^-1/2 y|| still holds for the repaired step.
        Z_.col(k) = (B_.transpose() * Y_.col(k)).cwiseQuotient(D_);
      }
    }
    return xs;
  }

  void DoTell(const std::vector<std::vector<double>>&, const std::vector<double>& values) override {
    if (static_cast<int>(values.size()) < lambda_) return;  // the budget's last, partial batch
    ++generation_;
    std::vector<int> order(static_cast<std::size_t>(lambda_));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return values[a] < values[b]; });

    // Recombination and evolution paths.
    Eigen::VectorXd yw = Eigen::VectorXd::Zero(n_), zw = Eigen::VectorXd::Zero(n_);
    for (int i = 0; i < mu_; ++i) {
      yw.noalias() += weights_[i] * Y_.col(order[i]);
      zw.noalias() += weights_[i] * Z_.col(order[i]);
    }
    mean_.noalias() += sigma_ * yw;
    ps_ = (1 - cs_) * ps_ + std::sqrt(cs_ * (2 - cs_) * mueff_) * (B_ * zw);
    const double ps_norm = ps_.norm();
    const double hsig_threshold =
        (1.4 + 2.0 / (n_ + 1)) * chi_n_ * std::sqrt(1 - std::pow(1 - cs_, 2.0 * generation_));
    const bool hsig = ps_norm < hsig_threshold;
    pc_ = (1 - cc_) * pc_ + (hsig ? std::sqrt(cc_ * (2 - cc_) * mueff_) : 0.0) * yw;

    // Covariance: rank-one, rank-mu, and (active) negative weights scaled by n/||C^-1/2 y||^2.
    const int used = options_.active ? lambda_ : mu_;
    Ys_.resize(n_, used);
    Yw_.resize(n_, used);
    double weight_sum = 0;
    for (int i = 0; i < used; ++i) {
      double w = weights_[i];
      if (w < 0) {
        const double z2 = Z_.col(order[i]).squaredNorm();
        w *= n_ / std::max(z2, 1e-300);
      }
      weight_sum += weights_[i];
      Ys_.col(i) = Y_.col(order[i]);
      Yw_.col(i) = w * Y_.col(order[i]);
    }
    const double delta_h = hsig ? 0.0 : cc_ * (2 - cc_);
    C_ *= 1 + c1_ * delta_h - c1_ - cmu_ * weight_sum;
    C_.noalias() += c1_ * pc_ * pc_.transpose();
    C_.noalias() += cmu_ * Yw_ * Ys_.transpose();

    sigma_ *= std::exp(std::min(1.0, (cs_ / damps_) * (ps_norm / chi_n_ - 1)));

    if (generation_ - last_eigen_ >= lazy_gap_) UpdateEigen();
    CheckStop(values, order);
  }

 private:
  void Start() {
    const int n = n_;
    mu_ = lambda_ / 2;
    std::vector<double> w(static_cast<std::size_t>(lambda_));
    for (int i = 0; i < lambda_; ++i) w[i] = std::log((lambda_ + 1) / 2.0) - std::log(i + 1.0);
    double pos_sum = 0, pos_sq = 0, neg_sum = 0, neg_sq = 0;
    for (int i = 0; i < lambda_; ++i) {
      if (w[i] > 0) {
        pos_sum += w[i];
        pos_sq += w[i] * w[i];
      } else {
        neg_sum += w[i];
        neg_sq += w[i] * w[i];
      }
    }
    mueff_ = pos_sum * pos_sum / pos_sq;
    const double mueff_neg = neg_sq > 0 ? neg_sum * neg_sum / neg_sq : 0;
    cc_ = (4 + mueff_ / n) / (n + 4 + 2 * mueff_ / n);
    cs_ = (mueff_ + 2) / (n + mueff_ + 5);
    c1_ = 2 / ((n + 1.3) * (n + 1.3) + mueff_);
    cmu_ = std::min(1 - c1_, 2 * (mueff_ - 2 + 1 / mueff_) / ((n + 2) * (n + 2) + mueff_));
    damps_ = 1 + 2 * std::max(0.0, std::sqrt((mueff_ - 1) / (n + 1)) - 1) + cs_;
    chi_n_ = std::sqrt(static_cast<double>(n)) * (1 - 1.0 / (4 * n) + 1.0 / (21.0 * n * n));
    const double alpha_mu = 1 + c1_ / cmu_;
    const double alpha_mueff = 1 + 2 * mueff_neg / (mueff_ + 2);
    const double alpha_posdef = (1 - c1_ - cmu_) / (n * cmu_);
    const double neg_scale = std::min({alpha_mu, alpha_mueff, alpha_posdef});
    weights_.assign(static_cast<std::size_t>(lambda_), 0.0);
    for (int i = 0; i < lambda_; ++i) {
      weights_[i] = w[i] > 0 ? w[i] / pos_sum : (options_.active && neg_sum < 0 ? neg_scale * w[i] / -neg_sum : 0.0);
    }
    // pycma (purecma's lazy update): a new eigendecomposition once more than
    // 0.5 n lambda / ((c1 + cmu) n^2) evaluations have passed since the last one.
    lazy_gap_ = static_cast<int>(std::floor(0.5 * n * lambda_ / ((c1_ + cmu_) * n * n) / lambda_)) + 1;
    tolstagnation_ = options_.tolstagnation > 0
                         ? options_.tolstagnation
                         : static_cast<int>(100 + 100 * std::pow(static_cast<double>(n), 1.5) / lambda_);
    maxiter_ = options_.maxiter > 0 ? options_.maxiter
                                    : static_cast<int>(100 + 150 * (n + 3.0) * (n + 3.0) / std::sqrt(lambda_));
    mean_ = x0_;
    sigma_ = options_.sigma0;
    C_ = Eigen::MatrixXd::Identity(n, n);
    B_ = Eigen::MatrixXd::Identity(n, n);
    D_ = Eigen::VectorXd::Ones(n);
    BD_ = B_;
    ps_ = Eigen::VectorXd::Zero(n);
    pc_ = Eigen::VectorXd::Zero(n);
    Z_.resize(n, lambda_);
    Y_.resize(n, lambda_);
    generation_ = 0;
    last_eigen_ = 0;
    flat_count_ = 0;
    best_history_.clear();
    median_history_.clear();
  }

  bool InBounds(const std::vector<double>& x) const {
    for (int i = 0; i < n_; ++i) {
      if (!problem().lower.empty() && x[i] < problem().lower[i]) return false;
      if (!problem().upper.empty() && x[i] > problem().upper[i]) return false;
    }
    return true;
  }

  void UpdateEigen() {
    last_eigen_ = generation_;
    C_ = 0.5 * (C_ + C_.transpose()).eval();
    eigen_.compute(C_);
    if (eigen_.info() != Eigen::Success) return;
    Eigen::VectorXd ev = eigen_.eigenvalues();
    const double max_ev = std::max(ev.maxCoeff(), 1e-300);
    // A non-positive eigenvalue (round-off) is lifted to keep C positive definite.
    for (int i = 0; i < n_; ++i) ev[i] = std::max(ev[i], max_ev * 1e-20);
    condition_ = max_ev / ev.minCoeff();
    B_ = eigen_.eigenvectors();
    D_ = ev.array().sqrt();
    BD_ = B_ * D_.asDiagonal();
  }

  void CheckStop(const std::vector<double>& values, const std::vector<int>& order) {
    std::vector<std::pair<std::string, std::string>> fired;
    const double best = values[order.front()], worst = values[order.back()];
    best_history_.push_back(best);
    median_history_.push_back(values[order[order.size() / 2]]);
    const std::size_t tolfun_window = 10 + static_cast<std::size_t>(std::ceil(30.0 * n_ / lambda_));
    if (best_history_.size() >= tolfun_window && std::isfinite(worst)) {
      const auto first = best_history_.end() - static_cast<long>(tolfun_window);
      const auto [lo, hi] = std::minmax_element(first, best_history_.end());
      if (*hi - *lo < options_.tolfun && worst - best < options_.tolfun) {
        fired.emplace_back("tolfun", "function values span < " + Num(options_.tolfun));
      }
    }
    bool small = true;
    for (int i = 0; i < n_; ++i) {
      small &= sigma_ * std::sqrt(C_(i, i)) < options_.tolx && sigma_ * std::abs(pc_[i]) < options_.tolx;
    }
    if (small) fired.emplace_back("tolx", "step sizes < " + Num(options_.tolx));
    const std::size_t k = std::min<std::size_t>(order.size() - 1, static_cast<std::size_t>(std::ceil(0.1 + lambda_ / 4.0)));
    if (values[order[k]] == best) {
      ++flat_count_;
    } else {
      flat_count_ = 0;
    }
    if (options_.tolflatfitness > 0 && flat_count_ >= options_.tolflatfitness) {
      fired.emplace_back("flat_fitness", "best and " + std::to_string(k + 1) + "-th best values equal (" + Num(best) +
                                             ") for " + std::to_string(flat_count_) + " generation(s)");
    }
    if (generation_ > tolstagnation_ && static_cast<int>(best_history_.size()) > tolstagnation_) {
      const std::size_t window = static_cast<std::size_t>(tolstagnation_);
      const std::size_t part = std::max<std::size_t>(20, window / 5);
      if (best_history_.size() >= window && 2 * part <= window) {
        auto med = [](std::vector<double> v) {
          std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
          return v[v.size() / 2];
        };
        const auto start = best_history_.end() - static_cast<long>(window);
        const auto mstart = median_history_.end() - static_cast<long>(window);
        const double best_old = med({start, start + static_cast<long>(part)});
        const double best_new = med({best_history_.end() - static_cast<long>(part), best_history_.end()});
        const double med_old = med({mstart, mstart + static_cast<long>(part)});
        const double med_new = med({median_history_.end() - static_cast<long>(part), median_history_.end()});
        if (best_new >= best_old && med_new >= med_old) {
          fired.emplace_back("stagnation", "no progress of best or median values over " + std::to_string(window) +
                                               " generations");
        }
      }
    }
    if (condition_ > options_.tolconditioncov) {
      fired.emplace_back("condition_number", "condition of C " + Num(condition_) + " > " + Num(options_.tolconditioncov));
    }
    if (generation_ >= maxiter_) fired.emplace_back("maxiter", std::to_string(maxiter_) + " generations");
    if (!std::isfinite(sigma_) || sigma_ <= 0 || !mean_.allFinite()) {
      fired.emplace_back("numerical", "step size or mean is no longer finite");
    }
    if (fired.empty()) return;
    if (options_.restarts == Restarts::kIpop && restarts_done_ < options_.max_restarts) {
      ++restarts_done_;
      lambda_ = static_cast<int>(std::ceil(lambda_ * options_.incpopsize));
      restart_log_ += (restart_log_.empty() ? "" : "; ") + std::string("restart ") + std::to_string(restarts_done_) +
                      " after " + fired.front().first + " (popsize " + std::to_string(lambda_) + ")";
      Start();
      return;
    }
    for (auto& [name, detail] : fired) {
      AddStopReason(name, restart_log_.empty() ? detail : detail + " [" + restart_log_ + "]");
    }
  }

  static std::string Num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  CmaesOptions options_;
  int n_ = 0, lambda_ = 0, mu_ = 0;
  double mueff_ = 0, cc_ = 0, cs_ = 0, c1_ = 0, cmu_ = 0, damps_ = 0, chi_n_ = 0;
  std::vector<double> weights_;
  int lazy_gap_ = 1, tolstagnation_ = 0, maxiter_ = 0;
  Eigen::VectorXd x0_, mean_, D_, ps_, pc_;
  double sigma_ = 0;
  Eigen::MatrixXd C_, B_, BD_, Z_, Y_, Ys_, Yw_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen_;
  double condition_ = 1;
  int generation_ = 0, last_eigen_ = 0, flat_count_ = 0, restarts_done_ = 0;
  std::deque<double> best_history_, median_history_;
  std::string restart_log_;
};

}  // namespace
}  // namespace mops::optimizers

MOPS_PLUGIN(mops::Optimizer, "cmaes", "CMA-ES with active covariance update, pycma defaults, optional IPOP",
            mops::optimizers::Cmaes, mops::optimizers::CmaesOptions)
