// ConcurrencyLimiter: at most N solves at once (flag --max_concurrent_solves).
// A request that finds every slot busy is refused at once with
// RESOURCE_EXHAUSTED, ErrorInfo OVERLOADED and a RetryInfo, rather than
// queueing behind slow solves (DESIGN.md "Service").
//
// Thread safety: all member functions are thread-safe.
#ifndef RELAYPLAN_SERVER_CONCURRENCY_LIMITER_H_
#define RELAYPLAN_SERVER_CONCURRENCY_LIMITER_H_

#include <atomic>
#include <chrono>

#include "absl/status/statusor.h"

namespace relayplan::server {

class ConcurrencyLimiter {
 public:
  // Holds one slot until destroyed.
  class Permit {
   public:
    Permit(Permit&& other) noexcept : limiter_(other.limiter_) { other.limiter_ = nullptr; }
    Permit& operator=(Permit&&) = delete;
    Permit(const Permit&) = delete;
    ~Permit();

   private:
    friend class ConcurrencyLimiter;
    explicit Permit(ConcurrencyLimiter* limiter) : limiter_(limiter) {}
    ConcurrencyLimiter* limiter_;
  };

  // `max_in_flight` >= 1; `retry_delay` is what RetryInfo suggests.
  ConcurrencyLimiter(int max_in_flight, std::chrono::milliseconds retry_delay);

  // A slot, or ResourceExhausted with OVERLOADED + RetryInfo when all are busy.
  [[nodiscard]] absl::StatusOr<Permit> TryAcquire();

  [[nodiscard]] int in_flight() const { return in_flight_.load(std::memory_order_relaxed); }
  [[nodiscard]] int max_in_flight() const { return max_in_flight_; }
  // Requests refused so far.
  [[nodiscard]] int64_t rejected() const { return rejected_.load(std::memory_order_relaxed); }

 private:
  const int max_in_flight_;
  const std::chrono::milliseconds retry_delay_;
  std::atomic<int> in_flight_{0};
  std::atomic<int64_t> rejected_{0};
};

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_CONCURRENCY_LIMITER_H_
