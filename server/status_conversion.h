// The one point where absl::Status becomes grpc::Status (STYLE.md "Errors").
//
// The code and message carry over; the google.rpc.Status of
// proto/status_details.h (every payload as a detail, plus a default ErrorInfo
// when none is attached) travels serialized as the binary error details,
// which gRPC sends in the `grpc-status-details-bin` trailer.
//
// Thread safety: free functions.
#ifndef RELAYPLAN_SERVER_STATUS_CONVERSION_H_
#define RELAYPLAN_SERVER_STATUS_CONVERSION_H_

#include <string>

#include "absl/status/status.h"
#include "grpcpp/support/status.h"

namespace relayplan::server {

[[nodiscard]] grpc::Status ToGrpcStatus(const absl::Status& status);

// "OK", "INVALID_ARGUMENT", ... (metrics labels, logs).
[[nodiscard]] std::string StatusCodeName(absl::StatusCode code);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_STATUS_CONVERSION_H_
