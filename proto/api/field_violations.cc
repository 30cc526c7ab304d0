#include "proto/api/field_violations.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/memory_budget.h"
#include "google/rpc/error_details.pb.h"
#include "proto/status_details.h"

namespace relayplan::api {

std::string FieldPath(std::string_view parent, std::string_view child) {
  if (parent.empty()) return std::string(child);
  std::string path(parent);
  path.push_back('.');
  path.append(child);
  return path;
}

std::string FieldPath(std::string_view parent, size_t index) {
  std::string path(parent);
  path.append(absl::StrCat("[", index, "]"));
  return path;
}

void ViolationCollector::Add(std::string field, std::string description) {
  ++total_;
  if (violations_.size() < kMaxViolations) {
    violations_.push_back(FieldViolation{std::move(field), std::move(description)});
  }
}

absl::Status ViolationCollector::ToStatus() const {
  if (empty()) return absl::OkStatus();
  const FieldViolation& first = violations_.front();
  std::string message = first.field.empty() ? first.description : absl::StrCat(first.field, ": ", first.description);
  if (total_ > 1) {
    absl::StrAppend(&message, " (and ", total_ - 1, total_ == 2 ? " more problem)" : " more problems)");
  }
  absl::Status status = ErrorWithInfo(absl::StatusCode::kInvalidArgument, message, error_reason::kInvalidArgument,
                                      {{"violations", absl::StrCat(total_)}});
  google::rpc::BadRequest bad_request;
  for (const FieldViolation& violation : violations_) {
    auto* entry = bad_request.add_field_violations();
    entry->set_field(violation.field);
    entry->set_description(violation.description);
  }
  if (total_ > violations_.size()) {
    auto* entry = bad_request.add_field_violations();
    entry->set_description(absl::StrCat(total_ - violations_.size(), " more problems not listed"));
  }
  AttachDetail(status, bad_request);
  return status;
}

namespace {

struct Rename {
  std::string_view entity;  // the last part of core's entity ("" for none)
  std::string_view core;    // the field's name in core
  std::string_view wire;    // its name in the proto
};

// Fields whose proto name differs from core's.
constexpr Rename kRenames[] = {
    {"robots", "start", "start_position"},
    {"", "range_m", "comm_range_m"},
    {"tree", "range_m", "comm_range_m"},
    {"tree", "blocking_rule", "unknown_is_free"},
    {"tree", "goal_cells", "goal_cell_indices"},
    {"clusters", "goals", "goal_indices"},
    {"unserved", "goal", "goal_index"},
};

// `field` ("goals[3]", "start", "chain[1]") with its leading name renamed.
std::string WireField(std::string_view entity, std::string_view field) {
  const size_t end = std::min(field.find_first_of("[."), field.size());
  const std::string_view name = field.substr(0, end);
  for (const Rename& rename : kRenames) {
    if (rename.entity == entity && rename.core == name) return std::string(rename.wire).append(field.substr(end));
  }
  return std::string(field);
}

}  // namespace

std::string ProtoFieldPath(const InputField& where, std::string_view prefix) {
  const std::string_view entity = where.entity;
  const size_t dot = entity.rfind('.');
  const std::string_view last = dot == std::string_view::npos ? entity : entity.substr(dot + 1);
  std::string path = entity.empty() ? std::string(prefix) : FieldPath(prefix, entity);
  if (where.index >= 0) path = FieldPath(path, static_cast<size_t>(where.index));
  if (!where.field.empty()) path = FieldPath(path, WireField(last, where.field));
  return path;
}

absl::Status WithFieldViolation(const absl::Status& status, std::string_view prefix) {
  if (status.code() != absl::StatusCode::kInvalidArgument) return status;
  if (const std::optional<MemoryBudgetExcess> excess = MemoryBudgetOf(status)) {
    return ErrorWithInfo(absl::StatusCode::kInvalidArgument, std::string(status.message()),
                         error_reason::kLimitExceeded,
                         {{"limit", std::string(kMemoryBudgetName)},
                          {"maximum", absl::StrCat(excess->budget)},
                          {"requested", absl::StrCat(excess->needed)}});
  }
  const std::optional<InputField> where = GetBadInput(status);
  if (!where.has_value()) return status;
  if (GetDetail<google::rpc::BadRequest>(status).has_value()) return status;
  std::string_view message(status.message().data(), status.message().size());
  const std::string core_name = InputFieldName(*where);
  if (!core_name.empty() && message.rfind(core_name + ": ", 0) == 0) message.remove_prefix(core_name.size() + 2);
  ViolationCollector violations;
  violations.Add(ProtoFieldPath(*where, prefix), std::string(message));
  return violations.ToStatus();
}

}  // namespace relayplan::api
