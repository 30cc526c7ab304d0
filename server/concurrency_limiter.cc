#include "server/concurrency_limiter.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "proto/status_details.h"

namespace relayplan::server {

ConcurrencyLimiter::Permit::~Permit() {
  if (limiter_ != nullptr) limiter_->in_flight_.fetch_sub(1, std::memory_order_acq_rel);
}

ConcurrencyLimiter::ConcurrencyLimiter(int max_in_flight, std::chrono::milliseconds retry_delay)
    : max_in_flight_(std::max(1, max_in_flight)), retry_delay_(retry_delay) {}

absl::StatusOr<ConcurrencyLimiter::Permit> ConcurrencyLimiter::TryAcquire() {
  int current = in_flight_.load(std::memory_order_relaxed);
  while (current < max_in_flight_) {
    if (in_flight_.compare_exchange_weak(current, current + 1, std::memory_order_acq_rel)) return Permit(this);
  }
  rejected_.fetch_add(1, std::memory_order_relaxed);
  absl::Status status = ErrorWithInfo(
      absl::StatusCode::kResourceExhausted,
      absl::StrCat("all ", max_in_flight_, " solve slots are busy; retry after ", retry_delay_.count(), " ms"),
      error_reason::kOverloaded, {{"max_concurrent_solves", absl::StrCat(max_in_flight_)}});
  AttachRetryInfo(status, retry_delay_);
  return status;
}

}  // namespace relayplan::server
