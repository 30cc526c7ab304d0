// The server's limits: the request limits (flags --max_cells, --max_goals,
// --max_robots; checked by the request conversion, proto/api/request_limits.h)
// and the response size (--max_message_bytes).
//
// Thread safety: plain values and free functions.
#ifndef RELAYPLAN_SERVER_REQUEST_LIMITS_H_
#define RELAYPLAN_SERVER_REQUEST_LIMITS_H_

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "absl/status/status.h"
#include "proto/api/request_limits.h"

namespace relayplan::server {

// The request conversion checks these (proto/api); the server's flags set them.
using api::CheckLimit;
using api::RequestLimits;

// OK when a response of `response_bytes` (serialized) fits in
// `max_message_bytes` (--max_message_bytes); else INVALID_ARGUMENT with
// ErrorInfo RESPONSE_TOO_LARGE, metadata "limit" = "max_message_bytes",
// "maximum" and "response_bytes", and a message saying how to get a smaller
// one. Checked before sending: the transport would fail the call with a bare
// RESOURCE_EXHAUSTED, which clients read as "busy, retry".
// `smaller_with`: a request option that makes the response smaller
// ("path_detail=PATH_DETAIL_CORNERS" for a plan with full paths), named first
// in the message and in metadata "smaller_with"; empty: none applies.
[[nodiscard]] absl::Status CheckResponseSize(size_t response_bytes, int64_t max_message_bytes,
                                             std::string_view smaller_with = {});

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_REQUEST_LIMITS_H_
