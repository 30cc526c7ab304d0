#include "core/common/bad_input.h"

#include <cstdlib>
#include <vector>

#include "absl/strings/cord.h"
#include "absl/types/optional.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace relayplan {
namespace {

// The payload: entity, index and field separated by US (0x1f), none of which
// appear in core's names.
constexpr char kPayloadUrl[] = "type.relayplan.dev/relayplan.core.BadInput";
constexpr char kSeparator = '\x1f';

}  // namespace

std::string InputFieldName(const InputField& where) {
  std::string name = where.entity;
  if (where.index >= 0) absl::StrAppend(&name, "[", where.index, "]");
  if (!where.field.empty()) absl::StrAppend(&name, name.empty() ? "" : ".", where.field);
  return name;
}

absl::Status BadInput(InputField where, std::string_view reason) {
  const std::string name = InputFieldName(where);
  return WithInputField(
      absl::InvalidArgumentError(name.empty() ? std::string(reason)
                                              : absl::StrCat(name, ": ", absl::string_view(reason.data(), reason.size()))),
      where);
}

absl::Status WithInputField(absl::Status status, const InputField& where) {
  if (status.ok()) return status;
  status.SetPayload(kPayloadUrl, absl::Cord(absl::StrCat(where.entity, std::string(1, kSeparator), where.index,
                                                         std::string(1, kSeparator), where.field)));
  return status;
}

std::optional<InputField> GetBadInput(const absl::Status& status) {
  if (status.code() != absl::StatusCode::kInvalidArgument) return std::nullopt;
  return GetInputField(status);
}

std::optional<InputField> GetInputField(const absl::Status& status) {
  const absl::optional<absl::Cord> payload = status.GetPayload(kPayloadUrl);
  if (!payload.has_value()) return std::nullopt;
  const std::vector<std::string> parts = absl::StrSplit(std::string(*payload), kSeparator);
  InputField where;
  if (parts.size() != 3 || !absl::SimpleAtoi(parts[1], &where.index)) return std::nullopt;
  where.entity = parts[0];
  where.field = parts[2];
  return where;
}

}  // namespace relayplan
