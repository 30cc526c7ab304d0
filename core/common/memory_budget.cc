#include "core/common/memory_budget.h"

#include <string>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace relayplan {
namespace {

constexpr char kPayloadUrl[] = "relayplan.dev/core/memory-budget";

}  // namespace

absl::Status MemoryBudgetExceededError(std::string_view what, int64_t needed, int64_t budget) {
  absl::Status status = absl::InvalidArgumentError(
      absl::StrCat(absl::string_view(kMemoryBudgetName.data(), kMemoryBudgetName.size()), ": ",
                   absl::string_view(what.data(), what.size()), " needs ", needed, " bytes, above the budget of ",
                   budget, " bytes"));
  status.SetPayload(kPayloadUrl, absl::Cord(absl::StrCat(needed, " ", budget)));
  return status;
}

std::optional<MemoryBudgetExcess> MemoryBudgetOf(const absl::Status& status) {
  if (status.code() != absl::StatusCode::kInvalidArgument) return std::nullopt;
  const auto payload = status.GetPayload(kPayloadUrl);
  if (!payload.has_value()) return std::nullopt;
  const std::string text(*payload);
  const std::pair<std::string, std::string> parts = absl::StrSplit(text, ' ');
  MemoryBudgetExcess excess;
  if (!absl::SimpleAtoi(parts.first, &excess.needed) || !absl::SimpleAtoi(parts.second, &excess.budget)) {
    return std::nullopt;
  }
  return excess;
}

}  // namespace relayplan
