#include "mops/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mops/error.hpp"

namespace mops {
namespace {

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

}  // namespace

void Optimizer::Initialize(const OptimizerProblem& problem, Rng rng) {
  const std::size_t n = problem.x0.size();
  if (n == 0) throw UsageError("Optimizer::Initialize: x0 is empty; give at least one dimension");
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(problem.x0[i])) {
      throw UsageError("Optimizer::Initialize: x0[" + std::to_string(i) + "] is not finite");
    }
  }
  if (problem.budget < 1) throw UsageError("Optimizer::Initialize: budget must be at least 1");
  const bool has_lower = !problem.lower.empty(), has_upper = !problem.upper.empty();
  if ((has_lower && problem.lower.size() != n) || (has_upper && problem.upper.size() != n)) {
    throw UsageError("Optimizer::Initialize: bounds must be empty or have one value per dimension (" +
                     std::to_string(n) + ")");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double lo = has_lower ? problem.lower[i] : -INFINITY;
    const double hi = has_upper ? problem.upper[i] : INFINITY;
    if (std::isnan(lo) || std::isnan(hi) || lo > hi) {
      throw UsageError("Optimizer::Initialize: bounds of dimension " + std::to_string(i) + " are empty");
    }
    if (problem.x0[i] < lo || problem.x0[i] > hi) {
      throw UsageError("Optimizer::Initialize: x0[" + std::to_string(i) + "] = " + std::to_string(problem.x0[i]) +
                       " is outside its bounds");
    }
  }
  problem_ = problem;
  rng_ = rng;
  best_ = Candidate{problem.x0, std::numeric_limits<double>::infinity()};
  pending_.clear();
  stop_reasons_.clear();
  evaluations_ = 0;
  initialized_ = true;
  DoInitialize(problem_, rng_);
}

std::vector<std::vector<double>> Optimizer::Ask() {
  if (!initialized_) throw UsageError("Optimizer::Ask: call Initialize first");
  if (!pending_.empty()) throw UsageError("Optimizer::Ask: Tell the values of the previous batch first");
  if (Stopped()) return {};
  const std::int64_t left = problem_.budget - evaluations_;
  if (left <= 0) {
    AddStopReason("budget", std::to_string(problem_.budget) + " evaluations used");
    return {};
  }
  std::vector<std::vector<double>> xs = DoAsk(left);
  if (xs.size() > static_cast<std::size_t>(left)) xs.resize(static_cast<std::size_t>(left));
  for (const std::vector<double>& x : xs) {
    if (x.size() != problem_.x0.size()) {
      throw Error("optimizer produced a candidate of dimension " + std::to_string(x.size()) + ", expected " +
                  std::to_string(problem_.x0.size()));
    }
  }
  if (xs.empty() && !Stopped()) AddStopReason("exhausted", "the optimiser has no further candidates");
  pending_ = xs;
  return xs;
}

void Optimizer::Tell(const std::vector<double>& values) {
  if (!initialized_) throw UsageError("Optimizer::Tell: call Initialize first");
  if (values.size() != pending_.size()) {
    throw UsageError("Optimizer::Tell: got " + std::to_string(values.size()) + " values for " +
                     std::to_string(pending_.size()) + " candidates of the last Ask");
  }
  if (pending_.empty()) return;
  std::vector<double> sanitized(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    sanitized[i] = std::isnan(v) || v == INFINITY ? INFINITY : (v == -INFINITY ? INFINITY : v);
    if (sanitized[i] < best_.value) best_ = Candidate{pending_[i], sanitized[i]};
  }
  evaluations_ += static_cast<std::int64_t>(values.size());
  std::vector<std::vector<double>> xs = std::move(pending_);
  pending_.clear();
  DoTell(xs, sanitized);
  if (problem_.target && best_.value <= *problem_.target) {
    AddStopReason("ftarget", "best value " + Num(best_.value) + " <= target " + Num(*problem_.target));
  }
  if (evaluations_ >= problem_.budget) {
    AddStopReason("budget", std::to_string(problem_.budget) + " evaluations used");
  }
}

void Optimizer::AddStopReason(std::string name, std::string detail) {
  for (const StopReason& r : stop_reasons_) {
    if (r.name == name) return;
  }
  stop_reasons_.push_back(StopReason{std::move(name), std::move(detail)});
}

void Optimizer::ClipToBounds(std::vector<double>& x) const {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!problem_.lower.empty()) x[i] = std::max(x[i], problem_.lower[i]);
    if (!problem_.upper.empty()) x[i] = std::min(x[i], problem_.upper[i]);
  }
}

}  // namespace mops
