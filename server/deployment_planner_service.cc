#include "server/deployment_planner_service.h"

#include <atomic>
#include <chrono>
#include <random>
#include <string>
#include <type_traits>
#include <utility>

#include "absl/strings/str_format.h"
#include "core/common/allocator_tuning.h"
#include "core/common/status_macros.h"
#include "google/protobuf/arena.h"
#include "grpcpp/grpcpp.h"
#include "proto/api/field_violations.h"
#include "proto/api/order_conversion.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/strategy.h"
#include "proto/api/vda5050_orders.h"
#include "relayplan/v1/planner_service.grpc.pb.h"
#include "server/call_budget.h"
#include "server/json_log.h"
#include "proto/api/request_conversion.h"
#include "server/status_conversion.h"

namespace relayplan::server {
namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

std::string NewRequestId() {
  static std::atomic<uint64_t> counter{0};
  static const uint64_t prefix = std::random_device{}();
  return absl::StrFormat("%08x-%08x", static_cast<uint32_t>(prefix), counter.fetch_add(1) + 1);
}

std::string RequestId(const grpc::ServerContext& context) {
  const auto& metadata = context.client_metadata();
  auto it = metadata.find("x-request-id");
  if (it != metadata.end()) {
    const std::string value(it->second.data(), it->second.size());
    bool printable = !value.empty() && value.size() <= 128;
    for (const char c : value) printable = printable && c >= 0x21 && c <= 0x7e;
    if (printable) return value;
  }
  return NewRequestId();
}

void AddStage(relayplan::v1::Metrics& metrics, std::string_view stage, double duration_ms, int hits = 0,
              int misses = 0) {
  relayplan::v1::StageTiming* timing = metrics.add_stages();
  timing->set_stage(std::string(stage));
  timing->set_duration_ms(duration_ms);
  timing->set_cache_hits(hits);
  timing->set_cache_misses(misses);
}

// Bookkeeping common to every call: request id, metrics, log line.
class CallScope {
 public:
  CallScope(std::string_view method, grpc::ServerContext& context, ServerMetrics& metrics)
      : method_(method),
        context_(context),
        metrics_(metrics),
        start_(Clock::now()),
        request_id_(RequestId(context)) {
    context_.AddInitialMetadata("x-request-id", request_id_);
  }

  // Records the outcome and converts it; gives a large request's freed
  // memory back to the system (allocator_tuning.h).
  grpc::Status Finish(const absl::Status& status) {
    constexpr int64_t kFreedBytesKept = int64_t{64} << 20;
    ReturnFreedMemoryAbove(kFreedBytesKept);
    const double ms = MillisecondsSince(start_);
    const std::string code = StatusCodeName(status.code());
    metrics_.RecordRpc(method_, code, ms / 1000.0);
    LogEvent event("rpc");
    event.Add("method", method_)
        .Add("request_id", request_id_)
        .Add("peer", context_.peer())
        .Add("code", code)
        .Add("ms", ms);
    if (!digest_.empty()) event.Add("map_digest", digest_);
    if (!status.ok()) event.Add("message", std::string(status.message().substr(0, 300)));
    if (status.code() == absl::StatusCode::kInternal || status.code() == absl::StatusCode::kUnknown) {
      event.Error();
    } else {
      event.Info();
    }
    return ToGrpcStatus(status);
  }

  void set_digest(std::string digest) { digest_ = std::move(digest); }
  Clock::time_point start() const { return start_; }

 private:
  std::string_view method_;
  grpc::ServerContext& context_;
  ServerMetrics& metrics_;
  Clock::time_point start_;
  std::string request_id_;
  std::string digest_;
};

// Every method is served as "streamed unary" so that the handler reads the
// request itself: bytes that do not parse are answered INVALID_ARGUMENT,
// logged and counted like any other call (gRPC's own unary handler would
// answer INTERNAL with an empty message and never call the service).
class DeploymentPlannerService final : public relayplan::v1::DeploymentPlanner::StreamedUnaryService {
 public:
  explicit DeploymentPlannerService(ServiceDependencies deps) : deps_(std::move(deps)) {}

  grpc::Status StreamedComputeRelayTree(
      grpc::ServerContext* context,
      grpc::ServerUnaryStreamer<relayplan::v1::ComputeRelayTreeRequest, relayplan::v1::ComputeRelayTreeResponse>*
          stream) override {
    return Serve("ComputeRelayTree", *context, *stream, &DeploymentPlannerService::DoComputeRelayTree);
  }

  grpc::Status StreamedOrderClusters(
      grpc::ServerContext* context,
      grpc::ServerUnaryStreamer<relayplan::v1::OrderClustersRequest, relayplan::v1::OrderClustersResponse>* stream)
      override {
    return Serve("OrderClusters", *context, *stream, &DeploymentPlannerService::DoOrderClusters);
  }

  grpc::Status StreamedAllocate(
      grpc::ServerContext* context,
      grpc::ServerUnaryStreamer<relayplan::v1::AllocateRequest, relayplan::v1::AllocateResponse>* stream) override {
    return Serve("Allocate", *context, *stream, &DeploymentPlannerService::DoAllocate);
  }

  grpc::Status StreamedPlanDeployment(
      grpc::ServerContext* context,
      grpc::ServerUnaryStreamer<relayplan::v1::PlanDeploymentRequest, relayplan::v1::PlanDeploymentResponse>* stream)
      override {
    return Serve("PlanDeployment", *context, *stream, &DeploymentPlannerService::DoPlanDeployment);
  }

 private:
  // The steps every RPC shares: validate the request (limits, fields, map),
  // record the validate stage, then unless validate_only take a solve slot,
  // build the call's stop condition and run `solve(call, stop, metrics)`;
  // total_ms last.
  // Reads the request, runs `work` on it, and writes the response: one log
  // line and one count per call with the code the caller gets.
  template <typename Request, typename Response>
  grpc::Status Serve(std::string_view method, grpc::ServerContext& context,
                     grpc::ServerUnaryStreamer<Request, Response>& stream,
                     absl::Status (DeploymentPlannerService::*work)(grpc::ServerContext&, const Request&, Response&,
                                                                    CallScope&)) {
    CallScope scope(method, context, *deps_.metrics);
    Request request;
    if (!stream.Read(&request)) {
      if (context.IsCancelled()) return scope.Finish(absl::CancelledError("the call ended before its request arrived"));
      return scope.Finish(absl::InvalidArgumentError("the request bytes do not parse as a " +
                                                     Request::descriptor()->full_name() + " message"));
    }
    // On an arena: a plan's ~10^5 path points are allocated and freed at once.
    google::protobuf::Arena arena;
    Response& response = *google::protobuf::Arena::CreateMessage<Response>(&arena);
    const grpc::Status status = scope.Finish((this->*work)(context, request, response, scope));
    if (status.ok()) stream.Write(response);  // false only when the caller has gone
    return status;
  }

  // The steps every RPC shares: take a solve slot (validate_only too, before
  // any grid is decoded, hashed or cached: a refused request touches no
  // cache), validate the request (limits, fields, map), record the validate
  // stage, then unless validate_only build the call's stop condition and run
  // `solve(call, stop, metrics)`; total_ms last, and the response's size
  // checked against --max_message_bytes before it is sent.
  template <typename Request, typename Response, typename Solve>
  absl::Status Handle(grpc::ServerContext& context, const Request& request, Response& response,
                      CallScope& scope, Solve solve) {
    RELAYPLAN_ASSIGN_OR_RETURN(ConcurrencyLimiter::Permit permit, deps_.limiter->TryAcquire());
    RELAYPLAN_ASSIGN_OR_RETURN(auto call, api::FromProto(request, *deps_.map_cache, deps_.limits));
    scope.set_digest(call.map.grid->digest());
    relayplan::v1::Metrics& metrics = *response.mutable_metrics();
    AddStage(metrics, "validate", MillisecondsSince(scope.start()), call.map.cache_hit ? 1 : 0,
             call.map.cache_hit ? 0 : 1);
    if (!call.validate_only) {
      const StopCondition stop = MakeStopCondition(context, call.timeout);
      RELAYPLAN_RETURN_IF_ERROR(solve(call, stop, metrics));
    }
    metrics.set_total_ms(MillisecondsSince(scope.start()));
    // A plan with full paths is often small enough with only their corners.
    constexpr bool kHasPlan = std::is_same_v<Response, relayplan::v1::AllocateResponse> ||
                              std::is_same_v<Response, relayplan::v1::PlanDeploymentResponse>;
    const bool corners_would_help = kHasPlan && call.path_detail == PathDetail::kFull;
    return CheckResponseSize(response.ByteSizeLong(), deps_.max_response_bytes,
                             corners_would_help ? "path_detail=PATH_DETAIL_CORNERS" : "");
  }

  absl::Status DoComputeRelayTree(grpc::ServerContext& context,
                                  const relayplan::v1::ComputeRelayTreeRequest& request,
                                  relayplan::v1::ComputeRelayTreeResponse& response, CallScope& scope) {
    return Handle(context, request, response, scope,
                  [&](const api::ComputeRelayTreeCall& call, const StopCondition& stop,
                      relayplan::v1::Metrics& metrics) -> absl::Status {
                    RELAYPLAN_ASSIGN_OR_RETURN(TreeResult result,
                                               api::WithFieldViolation(deps_.pipeline->ComputeRelayTree(
                                                   *call.map.grid, call.request, stop)));
                    api::AppendTimings(result.timings, metrics);
                    *response.mutable_tree() = api::ToProto(result.tree);
                    return absl::OkStatus();
                  });
  }

  absl::Status DoOrderClusters(grpc::ServerContext& context,
                               const relayplan::v1::OrderClustersRequest& request,
                               relayplan::v1::OrderClustersResponse& response, CallScope& scope) {
    return Handle(context, request, response, scope,
                  [&](const api::OrderClustersCall& call, const StopCondition& stop,
                      relayplan::v1::Metrics& metrics) -> absl::Status {
                    RELAYPLAN_ASSIGN_OR_RETURN(OrderResult result,
                                               api::WithFieldViolation(deps_.pipeline->OrderClusters(
                                                   *call.map.grid, call.request, stop)));
                    api::AppendTimings(result.timings, metrics);
                    *response.mutable_order() = api::ToProto(result.order, result.team.tree,
                                                             result.team.costs.distance, result.team.removed_clusters);
                    *response.mutable_tree() = api::ToProto(result.team.tree);
                    return absl::OkStatus();
                  });
  }

  absl::Status DoAllocate(grpc::ServerContext& context, const relayplan::v1::AllocateRequest& request,
                          relayplan::v1::AllocateResponse& response, CallScope& scope) {
    return Handle(context, request, response, scope,
                  [&](const api::AllocateCall& call, const StopCondition& stop,
                      relayplan::v1::Metrics& metrics) -> absl::Status {
                    RELAYPLAN_ASSIGN_OR_RETURN(
                        AllocateResult result,
                        api::WithFieldViolation(deps_.pipeline->Allocate(*call.map.grid, call.request, stop)));
                    api::AppendTimings(result.timings, metrics);
                    if (call.path_detail == PathDetail::kCorners) KeepPathCorners(result.plan);
                    api::ToProto(result.plan, result.team.tree, call.request.order.strategy, *response.mutable_plan());
                    return absl::OkStatus();
                  });
  }

  absl::Status DoPlanDeployment(grpc::ServerContext& context,
                                const relayplan::v1::PlanDeploymentRequest& request,
                                relayplan::v1::PlanDeploymentResponse& response, CallScope& scope) {
    return Handle(context, request, response, scope,
                  [&](const api::PlanDeploymentCall& call, const StopCondition& stop,
                      relayplan::v1::Metrics& metrics) -> absl::Status {
                    RELAYPLAN_ASSIGN_OR_RETURN(PlanResult result,
                                               api::WithFieldViolation(deps_.pipeline->PlanDeployment(
                                                   *call.map.grid, call.request, stop)));
                    api::AppendTimings(result.timings, metrics);
                    if (call.path_detail == PathDetail::kCorners) KeepPathCorners(result.plan);
                    *response.mutable_tree() = api::ToProto(result.tree);
                    *response.mutable_order() =
                        api::ToProto(result.order, result.tree, result.costs.distance, result.removed_clusters);
                    api::ToProto(result.plan, result.tree, result.strategy, *response.mutable_plan());
                    response.set_chosen_strategy(api::ToProto(result.strategy));
                    response.set_chosen_execution(api::ToProto(result.execution));
                    response.set_automatic(result.automatic);
                    response.set_robots_used(result.robots_used);
                    for (const StrategyOutcome& outcome : result.runners_up)
                      *response.add_runners_up() = api::ToProto(outcome);
                    return api::WithFieldViolation(
                        api::AddVda5050Orders(request, api::Vda5050Timestamp(), response));
                  });
  }

  ServiceDependencies deps_;
};

}  // namespace

std::unique_ptr<grpc::Service> MakeDeploymentPlannerService(ServiceDependencies dependencies) {
  return std::make_unique<DeploymentPlannerService>(std::move(dependencies));
}

}  // namespace relayplan::server
