// Request limits (the server's flags --max_cells, --max_goals, --max_robots):
// a request beyond one is INVALID_ARGUMENT with ErrorInfo LIMIT_EXCEEDED,
// metadata "limit" (the flag name), "maximum" and "requested", and a
// BadRequest field violation on the field (DESIGN.md "Service").
//
// Thread safety: plain values and free functions.
#ifndef RELAYPLAN_PROTO_API_REQUEST_LIMITS_H_
#define RELAYPLAN_PROTO_API_REQUEST_LIMITS_H_

#include <cstdint>
#include <string_view>

#include "absl/status/status.h"

namespace relayplan::api {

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

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_REQUEST_LIMITS_H_
