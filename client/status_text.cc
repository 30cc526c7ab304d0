#include "client/status_text.h"

#include <optional>
#include <string_view>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "google/rpc/error_details.pb.h"
#include "proto/status_details.h"

namespace relayplan::client {
namespace {

std::string OneLine(const std::string& text) {
  return absl::StrReplaceAll(text, {{"\r\n", " "}, {"\n", " "}, {"\r", " "}});
}

}  // namespace

std::string DescribeStatus(const absl::Status& status) {
  if (status.ok()) return "OK";
  std::string text = absl::StrCat(absl::StatusCodeToString(status.code()), ": ", status.message());
  const std::string message(status.message());
  if (const std::optional<google::rpc::BadRequest> bad = GetDetail<google::rpc::BadRequest>(status); bad) {
    std::string listed;
    for (const google::rpc::BadRequest::FieldViolation& violation : bad->field_violations()) {
      const std::string item = absl::StrCat(violation.field(), ": ", violation.description());
      if (bad->field_violations_size() == 1 && message.find(item) != std::string::npos) continue;
      absl::StrAppend(&listed, listed.empty() ? "" : "; ", item);
    }
    if (!listed.empty()) absl::StrAppend(&text, " [", listed, "]");
  }
  if (const std::optional<google::rpc::ErrorInfo> info = GetDetail<google::rpc::ErrorInfo>(status); info) {
    const bool generic = info->reason() == absl::StatusCodeToString(status.code()) ||
                         info->reason() == error_reason::kInvalidArgument;
    if (!generic && !info->reason().empty()) {
      absl::StrAppend(&text, " (reason ", info->reason());
      for (const auto& [key, value] : info->metadata()) absl::StrAppend(&text, ", ", key, "=", value);
      absl::StrAppend(&text, ")");
    }
  }
  if (const std::optional<google::rpc::RetryInfo> retry = GetDetail<google::rpc::RetryInfo>(status); retry) {
    const double ms = static_cast<double>(retry->retry_delay().seconds()) * 1000.0 +
                      static_cast<double>(retry->retry_delay().nanos()) / 1e6;
    absl::StrAppend(&text, " (retry after ", ms, " ms)");
  }
  return OneLine(text);
}

bool IsBadInput(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kOutOfRange:
      return true;
    default:
      return false;
  }
}

}  // namespace relayplan::client
