// `relayctl plan --vda5050-out DIR`: writes the VDA 5050 orders of a
// PlanDeployment response (filled by the server when the request's
// vda5050.include_orders is set) as DIR/<robot id>.json, one order message
// each, creating DIR when needed.
//
// Status codes: InvalidArgument naming the robot for an id that is not a
// safe file name ([A-Za-z0-9._-], not starting with '.'), or when the
// response carries no orders; Unavailable when a file cannot be written.
// Thread safety: free function.
#ifndef RELAYPLAN_CLIENT_VDA5050_OUT_H_
#define RELAYPLAN_CLIENT_VDA5050_OUT_H_

#include <string>

#include "absl/status/status.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan::client {

[[nodiscard]] absl::Status WriteVda5050Orders(const std::string& directory,
                                              const relayplan::v1::PlanDeploymentResponse& response);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_VDA5050_OUT_H_
