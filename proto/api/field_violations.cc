#include "proto/api/field_violations.h"

#include <utility>

#include "absl/strings/str_cat.h"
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

}  // namespace relayplan::api
