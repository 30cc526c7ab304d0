#include "server/server_runner.h"

#include <fstream>
#include <sstream>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/planner/pipeline.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/impl/service_type.h"
#include "server/concurrency_limiter.h"
#include "server/deployment_planner_service.h"
#include "server/http_gateway.h"
#include "server/json_log.h"
#include "server/map_cache.h"
#include "server/server_metrics.h"
#include "server/tls_files.h"

namespace relayplan::server {
namespace {

absl::StatusOr<std::string> ReadFile(const std::string& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", absl::string_view(what.data(), what.size()), " ", path));
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeCredentials(const ServerOptions& options) {
  if (options.tls_cert.empty() && options.tls_key.empty()) {
    if (!options.tls_client_ca.empty()) {
      return absl::InvalidArgumentError("--tls_client_ca needs --tls_cert and --tls_key");
    }
    return grpc::InsecureServerCredentials();
  }
  if (options.tls_cert.empty() || options.tls_key.empty()) {
    return absl::InvalidArgumentError("TLS needs both --tls_cert and --tls_key");
  }
  grpc::SslServerCredentialsOptions ssl;
  grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
  RELAYPLAN_ASSIGN_OR_RETURN(pair.cert_chain, ReadFile(options.tls_cert, "--tls_cert"));
  RELAYPLAN_ASSIGN_OR_RETURN(pair.private_key, ReadFile(options.tls_key, "--tls_key"));
  RELAYPLAN_RETURN_IF_ERROR(CheckTlsKeyPair(pair.cert_chain, pair.private_key));
  ssl.pem_key_cert_pairs.push_back(std::move(pair));
  if (!options.tls_client_ca.empty()) {
    RELAYPLAN_ASSIGN_OR_RETURN(ssl.pem_root_certs, ReadFile(options.tls_client_ca, "--tls_client_ca"));
    RELAYPLAN_RETURN_IF_ERROR(CheckTlsClientCa(ssl.pem_root_certs));
    ssl.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

absl::StatusOr<std::unique_ptr<PlannerServer>> PlannerServer::Start(const ServerOptions& options) {
  if (options.max_message_bytes < 1024 || options.max_message_bytes > (int64_t{1} << 31) - 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("--max_message_bytes must be within 1024 .. 2^31-1, got ", options.max_message_bytes));
  }
  RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<grpc::ServerCredentials> credentials, MakeCredentials(options));

  std::unique_ptr<PlannerServer> server(new PlannerServer());
  server->options_ = options;
  server->map_cache_ = std::make_unique<MapCache>(options.map_cache_bytes);
  int solves = options.max_concurrent_solves;
  if (solves <= 0) solves = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  server->limiter_ = std::make_unique<ConcurrencyLimiter>(solves, options.retry_delay);
  // One pool for every solve: a call uses its handler thread and borrows
  // helpers from the Pipeline's hardware_threads - 1 workers, so the solves
  // never run more than solves + hardware_threads - 1 threads (they started
  // two threads each before).
  PipelineOptions pipeline;
  pipeline.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  pipeline.field_cache_bytes = options.cache_bytes;
  pipeline.request_memory_bytes = options.request_memory_bytes;
  pipeline.auto_local_search = options.auto_local_search;
  server->pipeline_ = std::make_unique<Pipeline>(pipeline);
  server->metrics_ = std::make_unique<ServerMetrics>();
  {
    ConcurrencyLimiter* limiter = server->limiter_.get();
    MapCache* cache = server->map_cache_.get();
    const Pipeline* pipeline = server->pipeline_.get();
    server->metrics_->SetSolveStatsSource([limiter] { return SolveStats{limiter->in_flight(), limiter->rejected()}; });
    server->metrics_->SetMapCacheStatsSource([cache] { return cache->stats(); });
    server->metrics_->SetFieldCacheStatsSource([pipeline] {
      const relayplan::FieldCacheStats stats = pipeline->cache().stats();
      return FieldCacheStats{stats.hits, stats.misses, stats.bytes};
    });
  }
  server->service_ = MakeDeploymentPlannerService(ServiceDependencies{
      options.limits, server->map_cache_.get(), server->limiter_.get(), server->pipeline_.get(), server->metrics_.get(),
      options.max_message_bytes});

  grpc::EnableDefaultHealthCheckService(true);
  if (options.reflection) grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  grpc::ServerBuilder builder;
  if (!options.listen.empty()) builder.AddListeningPort(options.listen, credentials, &server->port_);
  builder.RegisterService(server->service_.get());
  builder.SetMaxReceiveMessageSize(static_cast<int>(options.max_message_bytes));
  builder.SetMaxSendMessageSize(static_cast<int>(options.max_message_bytes));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 30000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 10000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 10000);
  server->server_ = builder.BuildAndStart();
  if (server->server_ == nullptr || (!options.listen.empty() && server->port_ == 0)) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", options.listen));
  }
  grpc::HealthCheckServiceInterface* health = server->server_->GetHealthCheckService();
  if (health != nullptr) {
    health->SetServingStatus(true);
    health->SetServingStatus(kServiceName, true);
  }

  if (!options.metrics_listen.empty()) {
    absl::StatusOr<int> metrics_port = server->metrics_->Start(options.metrics_listen);
    if (!metrics_port.ok()) {
      server->server_->Shutdown();
      return metrics_port.status();
    }
    server->metrics_port_ = *metrics_port;
  }

  if (!options.http_listen.empty()) {
    grpc::ChannelArguments arguments;
    arguments.SetMaxReceiveMessageSize(static_cast<int>(options.max_message_bytes));
    arguments.SetMaxSendMessageSize(static_cast<int>(options.max_message_bytes));
    HttpGatewayOptions http;
    http.listen = options.http_listen;
    http.max_message_bytes = options.max_message_bytes;
    http.threads = options.http_threads;
    absl::StatusOr<std::unique_ptr<HttpGateway>> gateway =
        HttpGateway::Start(http, server->server_->InProcessChannel(arguments));
    if (!gateway.ok()) {
      server->server_->Shutdown();
      return gateway.status();
    }
    server->http_ = *std::move(gateway);
    server->http_port_ = server->http_->port();
  }
  return server;
}

PlannerServer::~PlannerServer() {
  if (http_ != nullptr) http_->Stop();  // its handlers finish their in-process calls first
  if (server_ != nullptr) {
    server_->Shutdown(std::chrono::system_clock::now());
    server_->Wait();
  }
}

void PlannerServer::Drain() {
  LogEvent("drain_begin")
      .Add("delay_ms", static_cast<int64_t>(options_.drain_delay.count()))
      .Add("grace_ms", static_cast<int64_t>(options_.drain_grace.count()))
      .Info();
  if (grpc::HealthCheckServiceInterface* health = server_->GetHealthCheckService()) {
    health->SetServingStatus(false);
    health->SetServingStatus(kServiceName, false);
  }
  std::this_thread::sleep_for(options_.drain_delay);
  const auto start = std::chrono::steady_clock::now();
  server_->Shutdown(std::chrono::system_clock::now() + options_.drain_grace);
  if (http_ != nullptr) http_->Stop();
  LogEvent("drain_end")
      .Add("shutdown_ms",
           std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count())
      .Info();
}

void PlannerServer::Wait() { server_->Wait(); }

std::shared_ptr<grpc::Channel> PlannerServer::InProcessChannel() const {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(static_cast<int>(options_.max_message_bytes));
  arguments.SetMaxSendMessageSize(static_cast<int>(options_.max_message_bytes));
  return server_->InProcessChannel(arguments);
}

}  // namespace relayplan::server
