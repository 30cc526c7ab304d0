#include "server/request_limits.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "proto/status_details.h"

namespace relayplan::server {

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
