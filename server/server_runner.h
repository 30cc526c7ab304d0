// PlannerServer: the gRPC server with everything around the service —
// listening port(s), TLS or mutual TLS, message-size limits, keepalive,
// health (grpc.health.v1, NOT_SERVING while draining), reflection
// (grpc.reflection.v1alpha, behind a flag), the Prometheus exposer — and the
// drain sequence of DESIGN.md "Service":
//
//   Drain(): health NOT_SERVING (watchers see it at once) -> wait
//   drain_delay (load balancers and probes notice) -> Shutdown(now + grace):
//   no new calls, in-flight calls get until the deadline, then everything
//   still open (e.g. health Watch streams) is cancelled -> the HTTP gateway
//   stops -> Wait() returns.
//
// Thread safety: Drain may be called from any thread, once; Wait from one.
#ifndef RELAYPLAN_SERVER_SERVER_RUNNER_H_
#define RELAYPLAN_SERVER_SERVER_RUNNER_H_

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/request_limits.h"

namespace grpc {
class Channel;
class Server;
class Service;
}  // namespace grpc

namespace relayplan {
class Pipeline;
}  // namespace relayplan

namespace relayplan::server {

class ConcurrencyLimiter;
class HttpGateway;
class MapCache;
class ServerMetrics;

struct ServerOptions {
  // HOST:PORT; empty: no port at all (only InProcessChannel reaches it).
  std::string listen = "0.0.0.0:50051";
  std::string metrics_listen;  // empty: no metrics endpoint
  RequestLimits limits;
  int64_t max_message_bytes = int64_t{64} << 20;
  int max_concurrent_solves = 0;  // 0: one per hardware thread
  std::chrono::milliseconds retry_delay{250};
  int64_t cache_bytes = int64_t{512} << 20;      // the core's field cache
  int64_t map_cache_bytes = int64_t{256} << 20;  // grids by digest
  // One request's buffers outside the caches (PipelineOptions); 0: no bound.
  int64_t request_memory_bytes = int64_t{256} << 20;
  // AUTO also runs LS, the local search (PipelineOptions::auto_local_search):
  // about 2x AUTO's time for a better plan (README "Beyond the paper").
  bool auto_local_search = true;
  std::chrono::milliseconds drain_delay{1000};
  std::chrono::milliseconds drain_grace{10000};
  std::string tls_cert;       // PEM file; with tls_key enables TLS
  std::string tls_key;        // PEM file
  std::string tls_client_ca;  // PEM file; enables mutual TLS
  bool reflection = false;
  // HTTP/JSON gateway (server/http_gateway.h) HOST:PORT; empty: off.
  std::string http_listen;
  int http_threads = 8;
};

class PlannerServer {
 public:
  // Builds and starts everything. InvalidArgument for inconsistent options
  // (e.g. a TLS key without a certificate, a key that is not the
  // certificate's, a file with no PEM block), NotFound for unreadable files,
  // Unavailable when a port cannot be bound.
  [[nodiscard]] static absl::StatusOr<std::unique_ptr<PlannerServer>> Start(const ServerOptions& options);
  ~PlannerServer();

  // The bound gRPC port (the chosen one for port 0).
  [[nodiscard]] int port() const { return port_; }
  // The bound metrics port, or 0 when metrics are off.
  [[nodiscard]] int metrics_port() const { return metrics_port_; }
  // The bound HTTP/JSON port, or 0 when the gateway is off.
  [[nodiscard]] int http_port() const { return http_port_; }

  // The drain sequence above; returns when Shutdown has finished.
  void Drain();
  // Blocks until the server has shut down.
  void Wait();

  // A channel to this server that never leaves the process (relayctl
  // --local), with the server's message-size limits. Thread-safe.
  [[nodiscard]] std::shared_ptr<grpc::Channel> InProcessChannel() const;

 private:
  PlannerServer() = default;

  ServerOptions options_;
  std::unique_ptr<MapCache> map_cache_;
  std::unique_ptr<ConcurrencyLimiter> limiter_;
  std::unique_ptr<Pipeline> pipeline_;
  std::unique_ptr<ServerMetrics> metrics_;
  std::unique_ptr<grpc::Service> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<HttpGateway> http_;  // forwards to server_ in-process
  int port_ = 0;
  int metrics_port_ = 0;
  int http_port_ = 0;
};

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_SERVER_RUNNER_H_
