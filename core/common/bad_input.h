// BadInput: core's structured report of a bad request value.
//
// Core functions that check caller input return InvalidArgument whose
// message reads "<where>: <reason>" for people, and carry the place as a
// value (a status payload) for programs: which entity ("robots", "goals",
// "order.graph", or "" for a top-level option), which element (-1 when not
// a list element) and which of its fields ("start", "position", "range_m").
// The wire layer (proto/api) maps that value to a proto field path; nobody
// parses the message text.
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_CORE_COMMON_BAD_INPUT_H_
#define RELAYPLAN_CORE_COMMON_BAD_INPUT_H_

#include <optional>
#include <string>
#include <string_view>

#include "absl/status/status.h"

namespace relayplan {

struct InputField {
  std::string entity;  // "robots", "goals", "order.graph", "" (a top-level option)
  int index = -1;      // the element of `entity`, -1 when it is not a list
  std::string field;   // "start", "position", "speed_mps"; may be empty (the whole entity)
  friend bool operator==(const InputField&, const InputField&) = default;
};

// "robots[3].start", "speed_mps", "goals".
[[nodiscard]] std::string InputFieldName(const InputField& where);

// InvalidArgument "<InputFieldName(where)>: <reason>" carrying `where`.
[[nodiscard]] absl::Status BadInput(InputField where, std::string_view reason);

// The place a BadInput status names; nullopt for any other status.
[[nodiscard]] std::optional<InputField> GetBadInput(const absl::Status& status);

// `status` (any code) with `where` attached, for checks whose verdict is not
// InvalidArgument by itself (a validator's FailedPrecondition); read back with
// GetInputField. OK stays OK.
[[nodiscard]] absl::Status WithInputField(absl::Status status, const InputField& where);
[[nodiscard]] std::optional<InputField> GetInputField(const absl::Status& status);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_BAD_INPUT_H_
