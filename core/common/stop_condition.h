// StopCondition: a deadline plus an optional cancellation callback, passed by
// const reference into every long loop of the planner (the OMPL
// PlannerTerminationCondition idea). Loops call `ShouldStop()` every few
// thousand steps and return `Status()` when it is true.
//
// Thread safety: const member functions are thread-safe if the callback is.
#ifndef RELAYPLAN_CORE_COMMON_STOP_CONDITION_H_
#define RELAYPLAN_CORE_COMMON_STOP_CONDITION_H_

#include <chrono>
#include <functional>
#include <utility>

#include "absl/status/status.h"

namespace relayplan {

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  // Never stops.
  StopCondition() = default;
  // Stops at `deadline`, or as soon as `cancelled()` returns true.
  explicit StopCondition(Clock::time_point deadline, std::function<bool()> cancelled = {})
      : deadline_(deadline), cancelled_(std::move(cancelled)) {}

  static StopCondition WithTimeout(std::chrono::nanoseconds timeout,
                                   std::function<bool()> cancelled = {}) {
    return StopCondition(Clock::now() + timeout, std::move(cancelled));
  }

  // True once the deadline has passed or the caller cancelled.
  [[nodiscard]] bool ShouldStop() const { return DeadlinePassed() || (cancelled_ && cancelled_()); }

  // The status a loop returns when it stops: DeadlineExceeded once the
  // deadline has passed (checked first: a transport that cancels the call at
  // its deadline makes both true, and the deadline is the cause), Cancelled
  // if the callback says so, DeadlineExceeded otherwise.
  [[nodiscard]] absl::Status Status() const {
    if (!DeadlinePassed() && cancelled_ && cancelled_()) {
      return absl::CancelledError("the caller cancelled the request");
    }
    return absl::DeadlineExceededError("the time budget ran out");
  }

  [[nodiscard]] Clock::time_point deadline() const { return deadline_; }

  // A condition that stops at the earlier of this deadline and now + budget,
  // keeping the same cancellation callback (stage budgets come out of the
  // request's).
  [[nodiscard]] StopCondition Narrowed(std::chrono::nanoseconds budget) const {
    const Clock::time_point candidate = Clock::now() + budget;
    return StopCondition(candidate < deadline_ ? candidate : deadline_, cancelled_);
  }

 private:
  bool DeadlinePassed() const { return deadline_ != Clock::time_point::max() && Clock::now() >= deadline_; }

  Clock::time_point deadline_ = Clock::time_point::max();
  std::function<bool()> cancelled_;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_STOP_CONDITION_H_
