// The budget of one call (DESIGN.md "Service"): the effective deadline is the
// earlier of the gRPC deadline and now + the request's `timeout`, and the
// call's cancellation stops the core's loops too.
//
// Thread safety: free functions; the StopCondition reads the ServerContext,
// which must outlive it (it lives for the handler).
#ifndef RELAYPLAN_SERVER_CALL_BUDGET_H_
#define RELAYPLAN_SERVER_CALL_BUDGET_H_

#include <chrono>
#include <functional>
#include <optional>

#include "core/common/stop_condition.h"

namespace grpc {
class ServerContext;
}  // namespace grpc

namespace relayplan::server {

// The earlier of `grpc_deadline` (system clock; time_point::max() for none)
// and steady_now + timeout, on the steady clock.
[[nodiscard]] StopCondition::Clock::time_point EffectiveDeadline(
    std::chrono::system_clock::time_point grpc_deadline, std::optional<std::chrono::nanoseconds> timeout,
    StopCondition::Clock::time_point steady_now, std::chrono::system_clock::time_point system_now);

// Whether a cancelled call was cancelled by its caller: gRPC also cancels a
// call when its deadline passes, and that is the deadline, not the caller
// (the StopCondition then reports DeadlineExceeded once its own deadline,
// derived from the same one, passes).
[[nodiscard]] bool CancelledByCaller(bool call_cancelled, std::chrono::system_clock::time_point grpc_deadline,
                                     std::chrono::system_clock::time_point system_now);

// A cancellation check that calls `is_cancelled` at most once per `interval`
// (over all threads that use it; the first call always asks) and answers
// false in between, and that stays true once `is_cancelled` said so (a gRPC
// cancellation is final). Thread-safe if `is_cancelled` is.
[[nodiscard]] std::function<bool()> PollAtMostEvery(std::chrono::nanoseconds interval,
                                                    std::function<bool()> is_cancelled);

// Stops at the effective deadline or when the caller cancels the call (asked
// of gRPC at most every 2 ms: PollAtMostEvery).
[[nodiscard]] StopCondition MakeStopCondition(grpc::ServerContext& context,
                                              std::optional<std::chrono::nanoseconds> timeout);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_CALL_BUDGET_H_
