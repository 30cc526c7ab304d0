// The relayplan.v1.DeploymentPlanner service: thin handlers (admit -> validate
// -> FromProto -> Pipeline -> ToProto -> size check -> ToGrpcStatus), per-call
// budget, solve slots, metrics and one log line per call.
//
// Every call, validate_only included, first takes a solve slot
// (RESOURCE_EXHAUSTED + RetryInfo when none is free), so no grid is decoded,
// hashed or cached for a refused request. Request bytes that do not parse are
// INVALID_ARGUMENT; a response larger than max_response_bytes is
// INVALID_ARGUMENT with ErrorInfo RESPONSE_TOO_LARGE (the transport would
// otherwise fail it as a bare RESOURCE_EXHAUSTED, which reads as "retry"),
// naming path_detail=PATH_DETAIL_CORNERS (metadata "smaller_with") for a plan
// sent with full paths. Allocate and PlanDeployment with path_detail CORNERS
// thin the validated plan's paths to their corners (KeepPathCorners).
//
// Each call gets a request id: the client's `x-request-id` metadata when it is
// 1..128 printable ASCII characters, a fresh one otherwise; it is sent back in
// the initial metadata `x-request-id` and appears in the log line.
//
// Thread safety: the service is called from gRPC's thread pool; every
// dependency is thread-safe and must outlive it.
#ifndef RELAYPLAN_SERVER_DEPLOYMENT_PLANNER_SERVICE_H_
#define RELAYPLAN_SERVER_DEPLOYMENT_PLANNER_SERVICE_H_

#include <cstdint>
#include <memory>

#include "server/concurrency_limiter.h"
#include "server/map_cache.h"
#include "core/planner/pipeline.h"
#include "server/request_limits.h"
#include "server/server_metrics.h"

namespace grpc {
class Service;
}  // namespace grpc

namespace relayplan::server {

inline constexpr char kServiceName[] = "relayplan.v1.DeploymentPlanner";

struct ServiceDependencies {
  RequestLimits limits;
  MapCache* map_cache = nullptr;
  ConcurrencyLimiter* limiter = nullptr;
  const Pipeline* pipeline = nullptr;
  ServerMetrics* metrics = nullptr;
  // Responses above this many serialized bytes are refused before sending
  // (--max_message_bytes; see CheckResponseSize in request_limits.h).
  int64_t max_response_bytes = int64_t{64} << 20;
};

[[nodiscard]] std::unique_ptr<grpc::Service> MakeDeploymentPlannerService(ServiceDependencies dependencies);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_DEPLOYMENT_PLANNER_SERVICE_H_
