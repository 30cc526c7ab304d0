#include "server/call_budget.h"

#include "grpcpp/server_context.h"

namespace relayplan::server {

StopCondition::Clock::time_point EffectiveDeadline(std::chrono::system_clock::time_point grpc_deadline,
                                                   std::optional<std::chrono::nanoseconds> timeout,
                                                   StopCondition::Clock::time_point steady_now,
                                                   std::chrono::system_clock::time_point system_now) {
  using Clock = StopCondition::Clock;
  Clock::time_point deadline = Clock::time_point::max();
  // Deadlines more than a century away are no deadline (and would overflow).
  constexpr auto kFarFuture = std::chrono::hours(24 * 365 * 100);
  if (grpc_deadline != std::chrono::system_clock::time_point::max() && grpc_deadline - system_now < kFarFuture) {
    const auto remaining = grpc_deadline - system_now;
    deadline = steady_now + std::chrono::duration_cast<Clock::duration>(remaining);
  }
  if (timeout.has_value() && *timeout < deadline - steady_now) {
    deadline = steady_now + std::chrono::duration_cast<Clock::duration>(*timeout);
  }
  return deadline;
}

StopCondition MakeStopCondition(grpc::ServerContext& context, std::optional<std::chrono::nanoseconds> timeout) {
  const auto deadline =
      EffectiveDeadline(context.deadline(), timeout, StopCondition::Clock::now(), std::chrono::system_clock::now());
  grpc::ServerContext* call = &context;
  const std::chrono::system_clock::time_point grpc_deadline = context.deadline();
  return StopCondition(deadline, [call, grpc_deadline] {
    return CancelledByCaller(call->IsCancelled(), grpc_deadline, std::chrono::system_clock::now());
  });
}

bool CancelledByCaller(bool call_cancelled, std::chrono::system_clock::time_point grpc_deadline,
                       std::chrono::system_clock::time_point system_now) {
  return call_cancelled && system_now < grpc_deadline;
}

}  // namespace relayplan::server
