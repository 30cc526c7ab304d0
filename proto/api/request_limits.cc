#include "proto/api/request_limits.h"

#include <string>

#include "absl/strings/str_cat.h"
#include "google/rpc/error_details.pb.h"
#include "proto/status_details.h"

namespace relayplan::api {

absl::Status CheckLimit(std::string_view field, std::string_view limit, int64_t requested, int64_t maximum) {
  if (requested <= maximum) return absl::OkStatus();
  const absl::string_view field_view(field.data(), field.size());
  const absl::string_view limit_view(limit.data(), limit.size());
  const std::string description =
      absl::StrCat("has ", requested, ", above this server's limit of ", maximum, " (--", limit_view, ")");
  absl::Status status =
      ErrorWithInfo(absl::StatusCode::kInvalidArgument, absl::StrCat(field_view, ": ", description),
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

}  // namespace relayplan::api
