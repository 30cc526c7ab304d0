#include "server/request_limits.h"

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "proto/status_details.h"

namespace relayplan::server {

absl::Status CheckResponseSize(size_t response_bytes, int64_t max_message_bytes, std::string_view smaller_with) {
  if (static_cast<int64_t>(response_bytes) <= max_message_bytes) return absl::OkStatus();
  std::vector<std::pair<std::string, std::string>> metadata = {{"limit", "max_message_bytes"},
                                                               {"maximum", absl::StrCat(max_message_bytes)},
                                                               {"response_bytes", absl::StrCat(response_bytes)}};
  if (!smaller_with.empty()) metadata.emplace_back("smaller_with", std::string(smaller_with));
  return ErrorWithInfo(
      absl::StatusCode::kInvalidArgument,
      absl::StrCat("the response would be ", response_bytes, " bytes, above this server's limit of ",
                   max_message_bytes, " (--max_message_bytes): ask for less in one call (",
                   smaller_with.empty() ? "" : absl::StrCat(std::string(smaller_with), " (fewer path points), "),
                   "fewer goals or robots, or ComputeRelayTree, OrderClusters and Allocate one after the other), "
                   "or use a server with a larger --max_message_bytes"),
      error_reason::kResponseTooLarge, metadata);
}

}  // namespace relayplan::server
