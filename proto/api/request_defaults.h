// The defaults of relayplan.v1 requests: what a field left at 0 (proto3's
// default) means. The request conversion (request_conversion.h) is
// the one place that applies them; relayctl --local goes through the same
// service, so it applies the same.
#ifndef RELAYPLAN_PROTO_API_REQUEST_DEFAULTS_H_
#define RELAYPLAN_PROTO_API_REQUEST_DEFAULTS_H_

namespace relayplan::api {

// comm_range_m = 0: metres (DESIGN.md "The default scenario").
inline constexpr double kDefaultCommRangeM = 10.0;
// speed_mps = 0: metres per second.
inline constexpr double kDefaultSpeedMps = 0.2;
// service_time_s = 0 means 0 seconds (a visitor serves on arrival).
inline constexpr double kDefaultServiceTimeS = 0.0;

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_REQUEST_DEFAULTS_H_
