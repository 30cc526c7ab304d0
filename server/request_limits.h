// Request limits (flags --max_cells, --max_goals, --max_robots): a request
// beyond one is INVALID_ARGUMENT with ErrorInfo LIMIT_EXCEEDED, metadata
// "limit" (the flag name), "maximum" and "requested", and a BadRequest field
// violation on the field (DESIGN.md "Service").
//
// Thread safety: plain values and free functions.
#ifndef RELAYPLAN_SERVER_REQUEST_LIMITS_H_
#define RELAYPLAN_SERVER_REQUEST_LIMITS_H_

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "absl/status/status.h"

namespace relayplan::server {

struct RequestLimits {
  int64_t max_cells = int64_t{16} << 20;  // width x height of a grid
  int64_t max_goals = 10000;
  int64_t max_robots = 1000;
};

// OK when requested <= maximum; else the LIMIT_EXCEEDED error for `field`
// (a request field path such as "goals") and `limit` (the flag name without
// dashes, e.g. "max_goals").
[[nodiscard]] absl::Status CheckLimit(std::string_view field, std::string_view limit, int64_t requested,
                                      int64_t maximum);

// OK when a response of `response_bytes` (serialized) fits in
// `max_message_bytes` (--max_message_bytes); else INVALID_ARGUMENT with
// ErrorInfo RESPONSE_TOO_LARGE, metadata "limit" = "max_message_bytes",
// "maximum" and "response_bytes", and a message saying how to get a smaller
// one. Checked before sending: the transport would fail the call with a bare
// RESOURCE_EXHAUSTED, which clients read as "busy, retry".
[[nodiscard]] absl::Status CheckResponseSize(size_t response_bytes, int64_t max_message_bytes);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_REQUEST_LIMITS_H_
