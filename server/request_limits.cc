#include "server/request_limits.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "google/rpc/error_details.pb.h"
#include "proto/status_details.h"

namespace relayplan::server {

absl::Status CheckLimit(std::string_view field, std::string_view limit, int64_t requested, int64_t maximum) {
  if (requested <= maximum) return absl::OkStatus();
  const absl::string_view field_view(field.data(), field.size());
  const absl::string_view limit_view(limit.data(), limit.size());
  const std::string description =
      absl::StrCat("has ", requested, ", above this server's limit of ", maximum, " (--", limit_view, ")");
  absl::Status status = ErrorWithInfo(absl::StatusCode::kInvalidArgument, absl::StrCat(field_view, ": ", description),
                                      error_reason::kLimitExceeded,
                                      {{"limit", std::string(limit_view)},
                                       {"maximum", absl::StrCat(maximum)},
                                       {"requested", absl::StrCat(requested)}});
  google::rpc::BadRequest bad_request;
  auto* violation = bad_request.add_field_violations();
  violation->set_field(std::string(field_view));
  violation->set_description(description);
  AttachDetail(status, bad_request);
  return status;
}

absl::Status CheckResponseSize(size_t response_bytes, int64_t max_message_bytes) {
  if (static_cast<int64_t>(response_bytes) <= max_message_bytes) return absl::OkStatus();
  return ErrorWithInfo(
      absl::StatusCode::kInvalidArgument,
      absl::StrCat("the response would be ", response_bytes, " bytes, above this server's limit of ",
                   max_message_bytes, " (--max_message_bytes): ask for less in one call (fewer goals or robots, or "
                   "ComputeRelayTree, OrderClusters and Allocate one after the other), or use a server with a "
                   "larger --max_message_bytes"),
      error_reason::kResponseTooLarge,
      {{"limit", "max_message_bytes"},
       {"maximum", absl::StrCat(max_message_bytes)},
       {"response_bytes", absl::StrCat(response_bytes)}});
}

}  // namespace relayplan::server
