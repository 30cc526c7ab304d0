#include "client/deployment_planner_client.h"

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/rpc/error_details.pb.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.grpc.pb.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

absl::StatusOr<std::string> ReadPemFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(what, ": cannot read '", path, "'"));
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty()) return absl::InvalidArgumentError(absl::StrCat(what, ": '", path, "' is empty"));
  return text.str();
}

std::string DurationJson(std::chrono::milliseconds duration) {
  return absl::StrFormat("%.3fs", static_cast<double>(duration.count()) / 1000.0);
}

// grpc::Status -> absl::Status, with the google.rpc.Status details of the
// grpc-status-details-bin trailer restored as payloads.
absl::Status FromGrpcStatus(const grpc::Status& status) {
  if (status.ok()) return absl::OkStatus();
  if (!status.error_details().empty()) {
    if (std::optional<google::rpc::Status> rpc = ParseRpcStatus(status.error_details()); rpc.has_value()) {
      if (rpc->code() == static_cast<int>(status.error_code())) return FromRpcStatus(*rpc);
    }
  }
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

bool IsMapNotCached(const absl::Status& status) {
  if (status.code() != absl::StatusCode::kFailedPrecondition) return false;
  const std::optional<google::rpc::ErrorInfo> info = GetDetail<google::rpc::ErrorInfo>(status);
  return info.has_value() && info->reason() == error_reason::kMapNotCached;
}

}  // namespace

const char* ServingStatusName(ServingStatus status) {
  switch (status) {
    case ServingStatus::kServing:
      return "SERVING";
    case ServingStatus::kNotServing:
      return "NOT_SERVING";
    case ServingStatus::kServiceUnknown:
      return "SERVICE_UNKNOWN";
    case ServingStatus::kUnknown:
      break;
  }
  return "UNKNOWN";
}

struct DeploymentPlannerClient::Impl {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::DeploymentPlanner::Stub> stub;
  std::unique_ptr<grpc::health::v1::Health::Stub> health;
};

std::string DeploymentPlannerClient::RetryServiceConfigJson(const RetryOptions& retry) {
  std::string method_config =
      R"({"name":[{"service":"relayplan.v1.DeploymentPlanner"},{"service":"grpc.health.v1.Health"}])";
  if (retry.max_attempts >= 2) {
    absl::StrAppend(&method_config, R"(,"retryPolicy":{"maxAttempts":)", std::min(retry.max_attempts, 5),
                    R"(,"initialBackoff":")", DurationJson(retry.initial_backoff), R"(","maxBackoff":")",
                    DurationJson(retry.max_backoff), R"(","backoffMultiplier":)",
                    absl::StrFormat("%.3f", retry.backoff_multiplier),
                    R"(,"retryableStatusCodes":["UNAVAILABLE"]})");
  }
  method_config += "}";
  return absl::StrCat(R"({"methodConfig":[)", method_config, "]}");
}

absl::StatusOr<std::unique_ptr<DeploymentPlannerClient>> DeploymentPlannerClient::Create(ClientOptions options) {
  if (options.target.empty()) return absl::InvalidArgumentError("target: must be HOST:PORT");
  if (options.default_deadline <= std::chrono::milliseconds::zero()) {
    return absl::InvalidArgumentError("default_deadline: must be positive");
  }
  if (options.retry.max_attempts < 1) return absl::InvalidArgumentError("retry.max_attempts: must be at least 1");
  if (options.retry.initial_backoff <= std::chrono::milliseconds::zero() ||
      options.retry.max_backoff < options.retry.initial_backoff || !(options.retry.backoff_multiplier >= 1.0)) {
    return absl::InvalidArgumentError(
        "retry: backoffs must be positive with max_backoff >= initial_backoff and multiplier >= 1");
  }

  std::shared_ptr<grpc::ChannelCredentials> credentials;
  grpc::ChannelArguments arguments;
  if (options.use_tls) {
    grpc::SslCredentialsOptions ssl;
    if (!options.tls.root_ca_file.empty()) {
      auto pem = ReadPemFile(options.tls.root_ca_file, "tls.root_ca_file");
      if (!pem.ok()) return pem.status();
      ssl.pem_root_certs = *std::move(pem);
    }
    if (options.tls.client_cert_file.empty() != options.tls.client_key_file.empty()) {
      return absl::InvalidArgumentError("tls: give both a client certificate and its key, or neither");
    }
    if (!options.tls.client_cert_file.empty()) {
      auto cert = ReadPemFile(options.tls.client_cert_file, "tls.client_cert_file");
      if (!cert.ok()) return cert.status();
      auto key = ReadPemFile(options.tls.client_key_file, "tls.client_key_file");
      if (!key.ok()) return key.status();
      ssl.pem_cert_chain = *std::move(cert);
      ssl.pem_private_key = *std::move(key);
    }
    credentials = grpc::SslCredentials(ssl);
    if (!options.tls.server_name_override.empty()) {
      arguments.SetSslTargetNameOverride(options.tls.server_name_override);
    }
  } else {
    credentials = grpc::InsecureChannelCredentials();
  }
  arguments.SetMaxReceiveMessageSize(options.max_receive_message_bytes);
  arguments.SetMaxSendMessageSize(options.max_send_message_bytes);
  arguments.SetInt(GRPC_ARG_ENABLE_RETRIES, options.retry.max_attempts >= 2 ? 1 : 0);
  arguments.SetServiceConfigJSON(RetryServiceConfigJson(options.retry));

  auto impl = std::make_unique<Impl>();
  impl->channel = grpc::CreateCustomChannel(options.target, credentials, arguments);
  impl->stub = v1::DeploymentPlanner::NewStub(impl->channel);
  impl->health = grpc::health::v1::Health::NewStub(impl->channel);
  return std::unique_ptr<DeploymentPlannerClient>(new DeploymentPlannerClient(std::move(options), std::move(impl)));
}

absl::StatusOr<std::unique_ptr<DeploymentPlannerClient>> DeploymentPlannerClient::CreateWithChannel(
    std::shared_ptr<grpc::Channel> channel, ClientOptions options) {
  if (channel == nullptr) return absl::InvalidArgumentError("channel: must not be null");
  if (options.default_deadline <= std::chrono::milliseconds::zero()) {
    return absl::InvalidArgumentError("default_deadline: must be positive");
  }
  auto impl = std::make_unique<Impl>();
  impl->channel = std::move(channel);
  impl->stub = v1::DeploymentPlanner::NewStub(impl->channel);
  impl->health = grpc::health::v1::Health::NewStub(impl->channel);
  return std::unique_ptr<DeploymentPlannerClient>(new DeploymentPlannerClient(std::move(options), std::move(impl)));
}

DeploymentPlannerClient::DeploymentPlannerClient(ClientOptions options, std::unique_ptr<Impl> impl)
    : options_(std::move(options)), impl_(std::move(impl)) {}

DeploymentPlannerClient::~DeploymentPlannerClient() = default;

namespace {

// One unary call with the digest handshake. `rpc` is a pointer to the stub's
// blocking method.
template <typename Request, typename Response, typename Stub, typename Rpc>
absl::StatusOr<Response> CallWithHandshake(Stub& stub, Rpc rpc, const Request& request,
                                           std::chrono::milliseconds deadline, HandshakeInfo* info) {
  HandshakeInfo local_info;
  HandshakeInfo& handshake = info != nullptr ? *info : local_info;
  handshake = HandshakeInfo{};
  const bool has_grid = request.map().has_grid();
  handshake.digest = has_grid ? ComputeGridDigest(request.map().grid()) : request.map().digest();

  auto send = [&](const Request& message) -> absl::StatusOr<Response> {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + deadline);
    if (!handshake.digest.empty()) context.AddMetadata("x-map-digest", handshake.digest);
    Response response;
    ++handshake.attempts;
    const grpc::Status status = (stub.*rpc)(&context, message, &response);
    if (!status.ok()) return FromGrpcStatus(status);
    return response;
  };

  if (!has_grid) return send(request);
  Request by_digest = request;
  by_digest.mutable_map()->set_digest(handshake.digest);  // clears the grid (oneof)
  absl::StatusOr<Response> first = send(by_digest);
  if (first.ok() || !IsMapNotCached(first.status())) return first;
  handshake.sent_grid = true;
  return send(request);
}

}  // namespace

namespace {
std::chrono::milliseconds EffectiveDeadline(const CallOptions& call, const ClientOptions& options) {
  return call.deadline > std::chrono::milliseconds::zero() ? call.deadline : options.default_deadline;
}
}  // namespace

absl::StatusOr<v1::ComputeRelayTreeResponse> DeploymentPlannerClient::ComputeRelayTree(
    const v1::ComputeRelayTreeRequest& request, const CallOptions& call, HandshakeInfo* info) const {
  return CallWithHandshake<v1::ComputeRelayTreeRequest, v1::ComputeRelayTreeResponse>(
      *impl_->stub, &v1::DeploymentPlanner::Stub::ComputeRelayTree, request, EffectiveDeadline(call, options_), info);
}

absl::StatusOr<v1::OrderClustersResponse> DeploymentPlannerClient::OrderClusters(
    const v1::OrderClustersRequest& request, const CallOptions& call, HandshakeInfo* info) const {
  return CallWithHandshake<v1::OrderClustersRequest, v1::OrderClustersResponse>(
      *impl_->stub, &v1::DeploymentPlanner::Stub::OrderClusters, request, EffectiveDeadline(call, options_), info);
}

absl::StatusOr<v1::AllocateResponse> DeploymentPlannerClient::Allocate(const v1::AllocateRequest& request,
                                                                       const CallOptions& call,
                                                                       HandshakeInfo* info) const {
  return CallWithHandshake<v1::AllocateRequest, v1::AllocateResponse>(
      *impl_->stub, &v1::DeploymentPlanner::Stub::Allocate, request, EffectiveDeadline(call, options_), info);
}

absl::StatusOr<v1::PlanDeploymentResponse> DeploymentPlannerClient::PlanDeployment(
    const v1::PlanDeploymentRequest& request, const CallOptions& call, HandshakeInfo* info) const {
  return CallWithHandshake<v1::PlanDeploymentRequest, v1::PlanDeploymentResponse>(
      *impl_->stub, &v1::DeploymentPlanner::Stub::PlanDeployment, request, EffectiveDeadline(call, options_), info);
}

absl::StatusOr<ServingStatus> DeploymentPlannerClient::CheckHealth(const std::string& service,
                                                                   const CallOptions& call) const {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + EffectiveDeadline(call, options_));
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  const grpc::Status status = impl_->health->Check(&context, request, &response);
  if (status.error_code() == grpc::StatusCode::NOT_FOUND) return ServingStatus::kServiceUnknown;
  if (!status.ok()) return FromGrpcStatus(status);
  switch (response.status()) {
    case grpc::health::v1::HealthCheckResponse::SERVING:
      return ServingStatus::kServing;
    case grpc::health::v1::HealthCheckResponse::NOT_SERVING:
      return ServingStatus::kNotServing;
    case grpc::health::v1::HealthCheckResponse::SERVICE_UNKNOWN:
      return ServingStatus::kServiceUnknown;
    default:
      return ServingStatus::kUnknown;
  }
}

}  // namespace relayplan::client
