// FromProto/ToProto for the robots of a request (relayplan.v1.Robot) and
// core's Robot (core/mission/plan.h).
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_PROTO_API_FLEET_CONVERSION_H_
#define RELAYPLAN_PROTO_API_FLEET_CONVERSION_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/geometry.h"
#include "core/mission/plan.h"
#include "google/protobuf/repeated_field.h"
#include "proto/api/field_violations.h"
#include "relayplan/v1/plan.pb.h"

namespace relayplan::api {

// Kept for callers written before core had a robot type.
using RobotStart = ::relayplan::Robot;

// Each start_position set and finite; ids unique, an empty id becoming the
// robot's index in decimal. `path` is the repeated field ("robots").
[[nodiscard]] std::optional<std::vector<Robot>> FromProto(
    const google::protobuf::RepeatedPtrField<relayplan::v1::Robot>& robots, std::string_view path,
    ViolationCollector& violations);
[[nodiscard]] relayplan::v1::Robot ToProto(const Robot& robot);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_FLEET_CONVERSION_H_
