// Per-request memory budgets: a stage that holds buffers for the length of
// one request (the travel table's descent trees and marches, …) counts them
// against a bound the caller sets, and refuses a request that cannot fit
// instead of growing without limit (issue 15, fault 2).
//
// The refusal is InvalidArgument (the request is too large for this
// configuration; retrying does not help) whose message starts with
// "request_memory_bytes:" and names what needed how many bytes; the numbers
// travel as a payload so that the service can add its LIMIT_EXCEEDED detail
// without parsing the message.
//
// Thread safety: free functions.
#ifndef RELAYPLAN_CORE_COMMON_MEMORY_BUDGET_H_
#define RELAYPLAN_CORE_COMMON_MEMORY_BUDGET_H_

#include <cstdint>
#include <optional>
#include <string_view>

#include "absl/status/status.h"

namespace relayplan {

// The name of the budget in messages and in the service's flag.
inline constexpr std::string_view kMemoryBudgetName = "request_memory_bytes";

struct MemoryBudgetExcess {
  int64_t needed = 0;  // bytes the request would hold at least
  int64_t budget = 0;  // the bound, bytes
};

// InvalidArgument "request_memory_bytes: <what> needs <needed> bytes, above the
// budget of <budget> bytes", carrying the numbers for MemoryBudgetOf.
[[nodiscard]] absl::Status MemoryBudgetExceededError(std::string_view what, int64_t needed, int64_t budget);

// The numbers of a MemoryBudgetExceededError, nullopt for any other status.
[[nodiscard]] std::optional<MemoryBudgetExcess> MemoryBudgetOf(const absl::Status& status);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_MEMORY_BUDGET_H_
