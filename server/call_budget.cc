#include "server/call_budget.h"

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>

#include "grpcpp/server_context.h"

namespace relayplan::server {
namespace {

// How often a call's StopCondition asks gRPC whether the caller cancelled;
// a cancel is seen at most this much later (plus a loop's check interval).
constexpr std::chrono::nanoseconds kCancelPollInterval = std::chrono::milliseconds(2);

}  // namespace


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
  // gRPC's IsCancelled on a synchronous call polls the completion queue (a
  // system call): asked on every check of the planner's loops it was 40 % of
  // the CPU of an AUTO plan through relayctl --local on the shared VM.
  std::function<bool()> cancelled = PollAtMostEvery(kCancelPollInterval, [call] { return call->IsCancelled(); });
  return StopCondition(deadline, [cancelled = std::move(cancelled), grpc_deadline] {
    return CancelledByCaller(cancelled(), grpc_deadline, std::chrono::system_clock::now());
  });
}

std::function<bool()> PollAtMostEvery(std::chrono::nanoseconds interval, std::function<bool()> is_cancelled) {
  struct Poll {
    std::function<bool()> ask;
    std::atomic<int64_t> next_ns{std::numeric_limits<int64_t>::min()};  // steady clock
    std::atomic<bool> cancelled{false};
  };
  auto poll = std::make_shared<Poll>();
  poll->ask = std::move(is_cancelled);
  return [poll, interval] {
    if (poll->cancelled.load(std::memory_order_acquire)) return true;
    const int64_t now =
        std::chrono::duration_cast<std::chrono::nanoseconds>(StopCondition::Clock::now().time_since_epoch()).count();
    int64_t next = poll->next_ns.load(std::memory_order_relaxed);
    // Asked less than `interval` ago, or another thread asks now.
    if (now < next || !poll->next_ns.compare_exchange_strong(next, now + interval.count())) return false;
    if (!poll->ask()) return false;
    poll->cancelled.store(true, std::memory_order_release);
    return true;
  };
}

bool CancelledByCaller(bool call_cancelled, std::chrono::system_clock::time_point grpc_deadline,
                       std::chrono::system_clock::time_point system_now) {
  return call_cancelled && system_now < grpc_deadline;
}

}  // namespace relayplan::server
