// The VDA 5050 orders of a PlanDeployment response (issue 14): when the
// request asks for them (PlanDeploymentRequest.vda5050.include_orders), one
// order per robot with tasks, built by core/vda5050 from the response's plan
// and tree.
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_PROTO_API_VDA5050_ORDERS_H_
#define RELAYPLAN_PROTO_API_VDA5050_ORDERS_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/vda5050/orders.h"
#include "proto/api/field_violations.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan::api {

// Adds a violation ("vda5050.map_id", ...) for each text option over 256
// bytes or with a control character. FromProto(PlanDeploymentRequest) runs it
// before planning, so validate_only checks the options too.
void CheckVda5050Options(const relayplan::v1::Vda5050Options& options, ViolationCollector& violations);

// The order options of `options` for a plan made on a map with `map_digest`
// (empty fields take the defaults the proto states; goal ids from `tree`).
// InvalidArgument naming the field ("vda5050.map_id", ...) for a field over
// 256 bytes or with a control character.
[[nodiscard]] absl::StatusOr<vda5050::OrderOptions> OrderOptionsFromProto(const relayplan::v1::Vda5050Options& options,
                                                                          const std::string& map_digest,
                                                                          const relayplan::v1::RelayTree& tree);

// Fills response.vda5050_orders when request.vda5050().include_orders()
// (nothing otherwise). `timestamp` (ISO 8601) goes into every header.
// InvalidArgument as OrderOptionsFromProto; FailedPrecondition when the
// response's plan cannot be turned into orders (a bug).
[[nodiscard]] absl::Status AddVda5050Orders(const relayplan::v1::PlanDeploymentRequest& request,
                                            const std::string& timestamp,
                                            relayplan::v1::PlanDeploymentResponse& response);

// Now, as VDA 5050 headers write it: "2026-12-17T10:00:00.123Z" (UTC).
[[nodiscard]] std::string Vda5050Timestamp();

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_VDA5050_ORDERS_H_
