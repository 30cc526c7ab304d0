#include "proto/api/field_violations.h"

#include <cctype>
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

// The length of a field path at the start of `text` ("a_b[3].c"), 0 if none.
size_t LeadingFieldPath(std::string_view text) {
  size_t i = 0;
  while (true) {
    const size_t name_start = i;
    while (i < text.size() && (std::islower(static_cast<unsigned char>(text[i])) || text[i] == '_' ||
                               (i > name_start && std::isdigit(static_cast<unsigned char>(text[i]))))) {
      ++i;
    }
    if (i == name_start) return 0;
    while (i < text.size() && text[i] == '[') {
      size_t j = i + 1;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
      if (j == i + 1 || j >= text.size() || text[j] != ']') return 0;
      i = j + 1;
    }
    if (i < text.size() && text[i] == '.') {
      ++i;
      continue;
    }
    return i;
  }
}

// Core's names for fields whose proto name differs.
std::string ProtoFieldPath(std::string path) {
  if (path.rfind("robots[", 0) == 0) {
    const size_t dot = path.find("].start");
    if (dot != std::string::npos && (dot + 7 == path.size() || path[dot + 7] == '.')) {
      path.replace(dot, 7, "].start_position");
    }
  }
  constexpr std::string_view kGraphParent = "order.graph.parent[";
  if (path.rfind(kGraphParent, 0) == 0 && path.back() == ']') {
    const std::string index = path.substr(kGraphParent.size(), path.size() - kGraphParent.size() - 1);
    path = absl::StrCat("order.graph[", index, "].parent");
  }
  if (path == "range_m") path = "comm_range_m";
  return path;
}

}  // namespace

absl::Status WithFieldViolation(const absl::Status& status, std::string_view prefix) {
  if (status.code() != absl::StatusCode::kInvalidArgument) return status;
  if (const std::optional<MemoryBudgetExcess> excess = MemoryBudgetOf(status)) {
    return ErrorWithInfo(absl::StatusCode::kInvalidArgument, std::string(status.message()),
                         error_reason::kLimitExceeded,
                         {{"limit", std::string(kMemoryBudgetName)},
                          {"maximum", absl::StrCat(excess->budget)},
                          {"requested", absl::StrCat(excess->needed)}});
  }
  if (GetDetail<google::rpc::BadRequest>(status).has_value()) return status;
  const std::string_view message(status.message().data(), status.message().size());
  const size_t length = LeadingFieldPath(message);
  if (length == 0 || message.substr(length, 2) != ": ") return status;
  ViolationCollector violations;
  violations.Add(FieldPath(prefix, ProtoFieldPath(std::string(message.substr(0, length)))),
                 std::string(message.substr(length + 2)));
  return violations.ToStatus();
}

}  // namespace relayplan::api
