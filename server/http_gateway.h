// HttpGateway: the four RPCs of relayplan.v1.DeploymentPlanner over HTTP/1.1
// and JSON (`relayplan-server --http_listen`), on the routes the protos
// declare with google.api.http:
//
//   POST /v1/computeRelayTree   ComputeRelayTreeRequest -> ComputeRelayTreeResponse
//   POST /v1/orderClusters      OrderClustersRequest    -> OrderClustersResponse
//   POST /v1/allocate           AllocateRequest         -> AllocateResponse
//   POST /v1/planDeployment     PlanDeploymentRequest   -> PlanDeploymentResponse
//
// Bodies use protobuf's JSON mapping (proto or lowerCamel names accepted;
// responses keep proto names and print default values, as relayctl --json).
// Each request is forwarded to the gRPC service through an in-process
// channel of the same grpc::Server, so validation, limits, the concurrency
// limiter, the budget, logs and metrics are exactly those of a gRPC call.
//
// Deadlines: header `grpc-timeout` (gRPC's form: "250m", "10S", units
// H M S m u n) or query parameter `timeout` (a JSON Duration, "2.5s");
// the smaller wins; neither: HttpGatewayOptions::default_deadline.
// Headers `x-request-id` and `x-map-digest` are passed on as metadata;
// the response carries `x-request-id`.
//
// Errors: the JSON form of google.rpc.Status ({"code": 3, "message": ...,
// "details": [{"@type": "type.googleapis.com/google.rpc.BadRequest", ...}]})
// with the details the service attached; the HTTP status follows
// google.rpc.Code's mapping (INVALID_ARGUMENT and FAILED_PRECONDITION 400,
// NOT_FOUND 404, RESOURCE_EXHAUSTED 429 with Retry-After from RetryInfo,
// CANCELLED 499, UNIMPLEMENTED 501, UNAVAILABLE 503, DEADLINE_EXCEEDED 504,
// INTERNAL / UNKNOWN / DATA_LOSS 500). The gateway's own refusals: a body
// that is not JSON of the request type is INVALID_ARGUMENT (BadRequest field
// "body"); a body beyond max_body_bytes, or a request whose binary form
// exceeds max_message_bytes, is RESOURCE_EXHAUSTED with HTTP 413 (what gRPC
// answers for a message beyond its limit); another verb is 405, another path
// 404 (NOT_FOUND).
//
// Each HTTP request also logs one line (event "http": path, HTTP status,
// code, ms with its parse_ms / call_ms / print_ms split, response bytes,
// peer, request id).
//
// Thread safety: Start and the destructor from one thread; requests are
// accepted on civetweb's worker threads and each served on a thread of its
// own (civetweb's small stacks do not fit protobuf's JSON converter),
// blocking in its own call.
#ifndef RELAYPLAN_SERVER_HTTP_GATEWAY_H_
#define RELAYPLAN_SERVER_HTTP_GATEWAY_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"

namespace grpc {
class Channel;
}  // namespace grpc

namespace relayplan::server {

struct HttpGatewayOptions {
  // HOST:PORT; port 0 picks a free one.
  std::string listen;
  // The binary request limit of the gRPC server (--max_message_bytes).
  int64_t max_message_bytes = int64_t{64} << 20;
  // Largest JSON body read, bytes. 0: 4 x max_message_bytes (base64 grids
  // and JSON numbers take more room than the binary form).
  int64_t max_body_bytes = 0;
  // Deadline of a request that names none.
  std::chrono::milliseconds default_deadline{std::chrono::minutes(2)};
  // civetweb worker threads (requests served at once).
  int threads = 8;
};

class HttpGateway {
 public:
  // Listens and serves; `channel` reaches the DeploymentPlanner service
  // (grpc::Server::InProcessChannel). InvalidArgument for a bad option,
  // Unavailable when the address cannot be bound.
  [[nodiscard]] static absl::StatusOr<std::unique_ptr<HttpGateway>> Start(const HttpGatewayOptions& options,
                                                                         std::shared_ptr<grpc::Channel> channel);
  // Stops listening and waits for the requests being served.
  ~HttpGateway();
  HttpGateway(const HttpGateway&) = delete;
  HttpGateway& operator=(const HttpGateway&) = delete;

  // The bound port.
  [[nodiscard]] int port() const { return port_; }

  // Stops (as the destructor); idempotent.
  void Stop();

  struct Impl;

 private:
  HttpGateway() = default;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
};

// Parses a grpc-timeout header value ("100m", "5S", "1H"): milliseconds,
// rounded up; nullopt when malformed.
[[nodiscard]] std::optional<std::chrono::milliseconds> ParseGrpcTimeout(std::string_view value);

// The HTTP status google.rpc.Code `code` maps to.
[[nodiscard]] int HttpStatusForCode(int code);

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_HTTP_GATEWAY_H_
