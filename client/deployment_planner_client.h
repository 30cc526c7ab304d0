// DeploymentPlannerClient: the C++ client of relayplan.v1.DeploymentPlanner
// (DESIGN.md "Service"), for fleet managers and for relayctl.
//
// What it adds to the generated stub:
// - The digest handshake. Each request names its map by the grid it carries
//   (`map.grid`); the client computes the grid's digest (ComputeGridDigest,
//   DESIGN.md "Digest", no core needed) and sends only MapRef{digest}. When the
//   replica answers FAILED_PRECONDITION with ErrorInfo reason MAP_NOT_CACHED,
//   it resends the same request once with the full grid and goes on using
//   the digest afterwards. A request that already names its map by digest
//   (no grid) is sent as it is: MAP_NOT_CACHED then reaches the caller.
// - The `x-map-digest` request metadata (64 lowercase hex digits) on every
//   planning call, which a load balancer hashes to keep a map on one replica.
// - Per-call deadlines (ClientOptions::default_deadline, or CallOptions).
// - Retries of UNAVAILABLE with exponential backoff, done by gRPC itself from
//   a service config (methodConfig.retryPolicy; see RetryServiceConfigJson).
//   Planning calls are pure functions of their request, so a retry is safe.
// - A receive limit of 64 MiB (plans of large teams are big).
// - Insecure or TLS channels (root CA, optional client certificate and key
//   for mutual TLS, optional server-name override).
// - Errors as absl::Status with the server's google.rpc.Status details
//   (BadRequest, ErrorInfo, RetryInfo) restored as payloads, so
//   relayplan::GetDetail<google::rpc::BadRequest>(status) works and
//   DescribeStatus (status_text.h) prints them.
//
// Failure codes returned (the server's codes pass through unchanged):
//   INVALID_ARGUMENT      bad request; BadRequest names each field path
//   FAILED_PRECONDITION   MAP_NOT_CACHED when the request carries only a digest
//                         (or the replica lost the grid between the two sends)
//   RESOURCE_EXHAUSTED    the server is saturated (RetryInfo says when to retry)
//   DEADLINE_EXCEEDED     the call's deadline passed (client or server side)
//   UNAVAILABLE           no server after the retries
//   CANCELLED, INTERNAL, UNIMPLEMENTED, UNKNOWN as the server says
// Create() returns INVALID_ARGUMENT for an empty target, a TLS file that
// cannot be read, or a client key without a certificate (or the reverse).
//
// Thread safety: a DeploymentPlannerClient is thread-safe; share one across
// threads (gRPC channels multiplex calls). Calls block the calling thread.
// gRPC headers stay in the .cc file.
#ifndef RELAYPLAN_CLIENT_DEPLOYMENT_PLANNER_CLIENT_H_
#define RELAYPLAN_CLIENT_DEPLOYMENT_PLANNER_CLIENT_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "relayplan/v1/planner_service.pb.h"

namespace grpc {
class Channel;
}  // namespace grpc

namespace relayplan::client {

struct TlsOptions {
  // PEM file of the CA that signed the server's certificate; empty: the
  // system's roots.
  std::string root_ca_file;
  // PEM certificate chain and key for mutual TLS; both or neither.
  std::string client_cert_file;
  std::string client_key_file;
  // Overrides the name checked against the server certificate (for
  // certificates issued to a name other than the target's host).
  std::string server_name_override;
};

struct RetryOptions {
  // Attempts per call, the first included (gRPC caps it at 5). 1 disables
  // retries.
  int max_attempts = 4;
  std::chrono::milliseconds initial_backoff{200};
  std::chrono::milliseconds max_backoff{2000};
  double backoff_multiplier = 2.0;
};

struct ClientOptions {
  // HOST:PORT (or any gRPC target URI, e.g. dns:///planner:50051).
  std::string target = "127.0.0.1:50051";
  // Unset: plaintext (insecure) channel.
  bool use_tls = false;
  TlsOptions tls;
  // Deadline of each call unless CallOptions says otherwise. Must be > 0.
  std::chrono::milliseconds default_deadline{std::chrono::minutes(2)};
  RetryOptions retry;
  // Largest response accepted, bytes.
  int max_receive_message_bytes = 64 << 20;
  // Largest request sent, bytes (the server's --max_message_bytes default).
  int max_send_message_bytes = 64 << 20;
};

struct CallOptions {
  // Zero: ClientOptions::default_deadline.
  std::chrono::milliseconds deadline{0};
};

// What the last planning call did about the map (for logs and tests).
struct HandshakeInfo {
  std::string digest;         // what x-map-digest carried
  bool sent_grid = false;     // the grid travelled (after MAP_NOT_CACHED)
  int attempts = 0;           // RPCs issued by this call: 1, or 2 after a resend
};

enum class ServingStatus : uint8_t { kUnknown = 0, kServing = 1, kNotServing = 2, kServiceUnknown = 3 };
const char* ServingStatusName(ServingStatus status);

class DeploymentPlannerClient {
 public:
  // Builds the channel (it connects lazily, on the first call).
  [[nodiscard]] static absl::StatusOr<std::unique_ptr<DeploymentPlannerClient>> Create(ClientOptions options);
  // A client on a channel the caller made, e.g. grpc::Server::InProcessChannel
  // of an in-process service (relayctl --local): options.target is only a
  // label and the TLS, retry and message-size options are the channel's
  // business. InvalidArgument for a null channel or a deadline <= 0.
  [[nodiscard]] static absl::StatusOr<std::unique_ptr<DeploymentPlannerClient>> CreateWithChannel(
      std::shared_ptr<grpc::Channel> channel, ClientOptions options);
  ~DeploymentPlannerClient();
  DeploymentPlannerClient(const DeploymentPlannerClient&) = delete;
  DeploymentPlannerClient& operator=(const DeploymentPlannerClient&) = delete;

  // The four RPCs with the handshake above. `info`, when not null, receives
  // what happened to the map.
  [[nodiscard]] absl::StatusOr<relayplan::v1::ComputeRelayTreeResponse> ComputeRelayTree(
      const relayplan::v1::ComputeRelayTreeRequest& request, const CallOptions& call = {},
      HandshakeInfo* info = nullptr) const;
  [[nodiscard]] absl::StatusOr<relayplan::v1::OrderClustersResponse> OrderClusters(
      const relayplan::v1::OrderClustersRequest& request, const CallOptions& call = {},
      HandshakeInfo* info = nullptr) const;
  [[nodiscard]] absl::StatusOr<relayplan::v1::AllocateResponse> Allocate(const relayplan::v1::AllocateRequest& request,
                                                                        const CallOptions& call = {},
                                                                        HandshakeInfo* info = nullptr) const;
  [[nodiscard]] absl::StatusOr<relayplan::v1::PlanDeploymentResponse> PlanDeployment(
      const relayplan::v1::PlanDeploymentRequest& request, const CallOptions& call = {},
      HandshakeInfo* info = nullptr) const;

  // grpc.health.v1 Check of `service` ("" = the whole server). A status of
  // NOT_FOUND from the server comes back as kServiceUnknown; transport
  // failures (UNAVAILABLE, DEADLINE_EXCEEDED) as errors.
  [[nodiscard]] absl::StatusOr<ServingStatus> CheckHealth(const std::string& service = "",
                                                          const CallOptions& call = {}) const;

  const ClientOptions& options() const { return options_; }

  // The service config JSON the channel is built with (retryPolicy for
  // UNAVAILABLE on every method of relayplan.v1.DeploymentPlanner and
  // grpc.health.v1.Health).
  [[nodiscard]] static std::string RetryServiceConfigJson(const RetryOptions& retry);

 private:
  struct Impl;
  DeploymentPlannerClient(ClientOptions options, std::unique_ptr<Impl> impl);

  ClientOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_DEPLOYMENT_PLANNER_CLIENT_H_
