// The relayplan.v1.DeploymentPlanner service: thin handlers (validate ->
// FromProto -> Pipeline -> ToProto -> ToGrpcStatus), per-call budget, solve
// slots, metrics and one log line per call.
//
// Each call gets a request id: the client's `x-request-id` metadata when it is
// 1..128 printable ASCII characters, a fresh one otherwise; it is sent back in
// the initial metadata `x-request-id` and appears in the log line.
//
// Thread safety: the service is called from gRPC's thread pool; every
// dependency is thread-safe and must outlive it.
#ifndef RELAYPLAN_SERVER_DEPLOYMENT_PLANNER_SERVICE_H_
#define RELAYPLAN_SERVER_DEPLOYMENT_PLANNER_SERVICE_H_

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
};

[[nodiscard]] std::unique_ptr<grpc::Service> MakeDeploymentPlannerService(ServiceDependencies dependencies);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_DEPLOYMENT_PLANNER_SERVICE_H_
