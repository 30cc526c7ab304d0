// Rich error details (AIP-193) carried on absl::Status, and their wire form.
//
// The core and the api library return absl::Status; anything the caller
// should see beyond code and message travels as a payload keyed by the
// detail's type URL ("type.googleapis.com/google.rpc.BadRequest", ...), holding
// the serialized message. ToRpcStatus() turns such a status into the
// google.rpc.Status that the server sends in the `grpc-status-details-bin`
// trailer; FromRpcStatus() goes back, for clients.
//
// Every non-OK google.rpc.Status made here carries exactly one ErrorInfo with
// domain kErrorDomain: the one attached, or a default whose reason is the
// code's name (e.g. "DEADLINE_EXCEEDED").
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_PROTO_STATUS_DETAILS_H_
#define RELAYPLAN_PROTO_STATUS_DETAILS_H_

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "google/protobuf/message.h"
#include "google/rpc/error_details.pb.h"
#include "google/rpc/status.pb.h"

namespace relayplan {

// The ErrorInfo domain of every error this service makes.
inline constexpr std::string_view kErrorDomain = "relayplan.dev";

// ErrorInfo reasons (UPPER_SNAKE_CASE, stable: clients switch on them).
namespace error_reason {
// The request is malformed; BadRequest lists each field.
inline constexpr std::string_view kInvalidArgument = "INVALID_ARGUMENT";
// The request is beyond a configured limit; metadata "limit" names the flag,
// "maximum" and "requested" give the numbers.
inline constexpr std::string_view kLimitExceeded = "LIMIT_EXCEEDED";
// The response would exceed the server's message limit; metadata "limit"
// names the flag, "maximum" and "response_bytes" give the numbers. Ask for
// less per call (fewer goals or robots).
inline constexpr std::string_view kResponseTooLarge = "RESPONSE_TOO_LARGE";
// The digest names a grid this replica does not hold; send the grid.
inline constexpr std::string_view kMapNotCached = "MAP_NOT_CACHED";
// The tree or order taken back does not fit the map or the request.
inline constexpr std::string_view kResultMismatch = "RESULT_DOES_NOT_MATCH";
// Every solve slot is busy; RetryInfo says when to come back.
inline constexpr std::string_view kOverloaded = "OVERLOADED";
// A pipeline stage this build does not have yet.
inline constexpr std::string_view kNotImplemented = "NOT_IMPLEMENTED";
}  // namespace error_reason

// "type.googleapis.com/<full message name>".
[[nodiscard]] std::string DetailTypeUrl(const google::protobuf::Descriptor& descriptor);

// Adds (or replaces) `detail` as a payload of `status`. No effect on OK.
void AttachDetail(absl::Status& status, const google::protobuf::Message& detail);

// The payload of type T, if present and parseable.
template <typename T>
[[nodiscard]] std::optional<T> GetDetail(const absl::Status& status) {
  const auto payload = status.GetPayload(DetailTypeUrl(*T::descriptor()));
  if (!payload.has_value()) return std::nullopt;
  std::string bytes;
  absl::CopyCordToString(*payload, &bytes);
  T detail;
  if (!detail.ParseFromString(bytes)) return std::nullopt;
  return detail;
}

// A status of `code` with an ErrorInfo {reason, domain kErrorDomain, metadata}.
[[nodiscard]] absl::Status ErrorWithInfo(absl::StatusCode code, std::string_view message,
                                         std::string_view reason,
                                         const std::vector<std::pair<std::string, std::string>>& metadata = {});

// Attaches a RetryInfo asking the caller to wait `delay` before retrying.
void AttachRetryInfo(absl::Status& status, std::chrono::milliseconds delay);

// The wire form: code, message, and every payload as a google.protobuf.Any,
// plus a default ErrorInfo when none is attached; details sorted by type URL
// (BadRequest, ErrorInfo, RetryInfo), so the order is stable.
[[nodiscard]] google::rpc::Status ToRpcStatus(const absl::Status& status);

// Back from the wire form (payloads restored, so GetDetail works).
[[nodiscard]] absl::Status FromRpcStatus(const google::rpc::Status& status);

// Parses the bytes of a `grpc-status-details-bin` trailer.
[[nodiscard]] std::optional<google::rpc::Status> ParseRpcStatus(std::string_view bytes);

// The first detail of type T in a wire status.
template <typename T>
[[nodiscard]] std::optional<T> FindDetail(const google::rpc::Status& status) {
  for (const auto& any : status.details()) {
    T detail;
    if (any.Is<T>() && any.UnpackTo(&detail)) return detail;
  }
  return std::nullopt;
}

}  // namespace relayplan

#endif  // RELAYPLAN_PROTO_STATUS_DETAILS_H_
