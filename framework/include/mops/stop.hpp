// Termination conditions passed into every long call: a deadline, a cancel flag shared by copies,
// or both (OMPL's PlannerTerminationCondition). Nothing in mops kills a thread; long calls look at
// their condition and return a status that says they were stopped.
#pragma once

#include <atomic>
#include <chrono>
#include <limits>
#include <memory>

namespace mops {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops (no deadline, no cancel flag).
  StopCondition() = default;
  /// Stops `seconds` from now (inf: never).
  static StopCondition After(double seconds);
  /// A condition that can be cancelled with RequestStop (on this object or any copy of it).
  static StopCondition Cancellable();

  /// This condition with a deadline no later than `seconds` from now (the earlier of the two); the
  /// cancel flag, if any, is shared.
  StopCondition Within(double seconds) const;

  /// Cancels this condition and every copy (and every Within of it). No effect without a flag.
  void RequestStop() const;
  /// True once cancelled or past the deadline. Cheap: call it in inner loops.
  bool StopRequested() const;
  /// Whether a stop was requested (not the deadline).
  bool Cancelled() const { return flag_ && flag_->load(std::memory_order_relaxed); }
  /// Seconds until the deadline (inf without one, 0 once passed or cancelled).
  double SecondsLeft() const;
  bool HasDeadline() const { return deadline_ != Clock::time_point::max(); }

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
  Clock::time_point deadline_ = Clock::time_point::max();
};

}  // namespace mops
