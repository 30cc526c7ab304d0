// libFuzzer target: the request path of every RPC without the transport. The
// first byte picks the RPC (0 ComputeRelayTree, 1 OrderClusters, 2 Allocate,
// 3 PlanDeployment); the rest is the serialized request, parsed as the server
// would, then validated and converted to core values (FromProto). Bytes that
// do not parse, and every refused request, must come back as the service's
// codes (INVALID_ARGUMENT, FAILED_PRECONDITION for MAP_NOT_CACHED), never a
// crash, a hang or INTERNAL.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "relayplan/v1/planner_service.pb.h"
#include "server/map_cache.h"
#include "server/request_limits.h"
#include "proto/api/request_conversion.h"

namespace {

using relayplan::server::MapCache;
using relayplan::server::RequestLimits;

void CheckCode(const absl::Status& status) {
  switch (status.code()) {
    case absl::StatusCode::kOk:
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kFailedPrecondition:
      return;
    default:
      std::abort();
  }
}

template <typename Request>
void Validate(const uint8_t* data, size_t size, MapCache& cache) {
  Request request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return;  // the transport refuses these (see server)
  RequestLimits limits;
  limits.max_cells = int64_t{1} << 20;  // keep each input quick
  CheckCode(relayplan::api::FromProto(request, cache, limits).status());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static MapCache* cache = new MapCache(int64_t{8} << 20);  // warm across inputs, as on a server
  switch (data[0] % 4) {
    case 0:
      Validate<relayplan::v1::ComputeRelayTreeRequest>(data + 1, size - 1, *cache);
      break;
    case 1:
      Validate<relayplan::v1::OrderClustersRequest>(data + 1, size - 1, *cache);
      break;
    case 2:
      Validate<relayplan::v1::AllocateRequest>(data + 1, size - 1, *cache);
      break;
    default:
      Validate<relayplan::v1::PlanDeploymentRequest>(data + 1, size - 1, *cache);
      break;
  }
  return 0;
}
