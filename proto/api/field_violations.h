// Collecting every problem of a request as (field path, description), the
// google.rpc.BadRequest way (AIP-193): validation never stops at the first
// problem, and the caller gets one INVALID_ARGUMENT listing them all.
//
// Field paths use proto field names joined by '.', with "[i]" for repeated
// elements: "map.grid.data", "goals[3].position.x".
//
// Thread safety: a collector is a plain value; use one per request.
#ifndef RELAYPLAN_PROTO_API_FIELD_VIOLATIONS_H_
#define RELAYPLAN_PROTO_API_FIELD_VIOLATIONS_H_

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/common/bad_input.h"

namespace relayplan::api {

struct FieldViolation {
  std::string field;
  std::string description;
  friend bool operator==(const FieldViolation&, const FieldViolation&) = default;
};

// "parent.child", or "child" when parent is empty.
[[nodiscard]] std::string FieldPath(std::string_view parent, std::string_view child);
// "parent[index]".
[[nodiscard]] std::string FieldPath(std::string_view parent, size_t index);

class ViolationCollector {
 public:
  // At most this many violations are kept; the rest are counted.
  static constexpr size_t kMaxViolations = 100;

  void Add(std::string field, std::string description);

  [[nodiscard]] bool empty() const { return total_ == 0; }
  // Every violation added, kept or not.
  [[nodiscard]] size_t total() const { return total_; }
  [[nodiscard]] const std::vector<FieldViolation>& violations() const { return violations_; }

  // OK when empty. Otherwise InvalidArgument whose message names the first
  // problem ("goals[3].position.x: must be finite (and 2 more problems)"),
  // carrying a google.rpc.BadRequest with every kept violation and an
  // ErrorInfo with reason INVALID_ARGUMENT.
  [[nodiscard]] absl::Status ToStatus() const;

 private:
  std::vector<FieldViolation> violations_;
  size_t total_ = 0;
};

// The proto field path of a field core named (core/common/bad_input.h):
// core's names become the wire's ("robots[i].start" ->
// "robots[i].start_position", "range_m" -> "comm_range_m", a tree's
// "clusters[k].goals[g]" -> "tree.clusters[k].goal_indices[g]", ...), with
// `prefix` joined in front.
[[nodiscard]] std::string ProtoFieldPath(const InputField& where, std::string_view prefix = "");

// The wire form of a core status: InvalidArgument carrying a BadInput value
// becomes one BadRequest field violation at ProtoFieldPath (the description
// is the message after core's own field name). A per-request memory budget
// refusal (core/common/memory_budget.h) becomes INVALID_ARGUMENT with
// ErrorInfo LIMIT_EXCEEDED, metadata limit "request_memory_bytes", "maximum"
// and "requested" (bytes). Any other status, or one that already carries a
// BadRequest, comes back unchanged.
[[nodiscard]] absl::Status WithFieldViolation(const absl::Status& status, std::string_view prefix = "");
template <typename T>
[[nodiscard]] absl::StatusOr<T> WithFieldViolation(absl::StatusOr<T> result, std::string_view prefix = "") {
  if (result.ok()) return result;
  return WithFieldViolation(result.status(), prefix);
}

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_FIELD_VIOLATIONS_H_
