// Small status helpers that Debian's abseil 20220623 does not ship.
//
//   RELAYPLAN_RETURN_IF_ERROR(expr);          returns the status if it is not OK
//   RELAYPLAN_ASSIGN_OR_RETURN(lhs, expr);    unwraps a StatusOr or returns its status
//
// Both evaluate `expr` exactly once. They work in any function returning
// absl::Status or absl::StatusOr<T>.
#ifndef RELAYPLAN_CORE_COMMON_STATUS_MACROS_H_
#define RELAYPLAN_CORE_COMMON_STATUS_MACROS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define RELAYPLAN_STATUS_CONCAT_INNER(a, b) a##b
#define RELAYPLAN_STATUS_CONCAT(a, b) RELAYPLAN_STATUS_CONCAT_INNER(a, b)

#define RELAYPLAN_RETURN_IF_ERROR(expr)                 \
  do {                                                  \
    ::absl::Status relayplan_status_ = (expr);          \
    if (!relayplan_status_.ok()) return relayplan_status_; \
  } while (false)

#define RELAYPLAN_ASSIGN_OR_RETURN_IMPL(statusor, lhs, expr) \
  auto statusor = (expr);                                     \
  if (!statusor.ok()) return std::move(statusor).status();    \
  lhs = std::move(statusor).value()

#define RELAYPLAN_ASSIGN_OR_RETURN(lhs, expr) \
  RELAYPLAN_ASSIGN_OR_RETURN_IMPL(            \
      RELAYPLAN_STATUS_CONCAT(relayplan_statusor_, __LINE__), lhs, expr)

#endif  // RELAYPLAN_CORE_COMMON_STATUS_MACROS_H_
