#include "client/relayctl/backend.h"

#include <cstdint>

#include "client/relayctl/request_flags.h"
#include "server/json_log.h"
#include "spdlog/spdlog.h"

namespace relayplan::client {
namespace {

constexpr std::chrono::seconds kDefaultDeadline{300};
constexpr std::chrono::seconds kDeadlineMargin{5};

// The service in-process: no port, no request limits (the caller's own
// machine), one solve at a time, its log lines off (stdout carries the JSON).
absl::StatusOr<std::unique_ptr<server::PlannerServer>> StartInProcessServer() {
  server::ConfigureLogging(/*json=*/false);
  spdlog::set_level(spdlog::level::off);
  server::ServerOptions options;
  options.listen.clear();
  options.max_concurrent_solves = 1;
  options.limits.max_cells = INT64_MAX;
  options.limits.max_goals = INT64_MAX;
  options.limits.max_robots = INT64_MAX;
  options.drain_delay = std::chrono::milliseconds(0);
  return server::PlannerServer::Start(options);
}

std::chrono::milliseconds Deadline(std::optional<std::chrono::milliseconds> timeout,
                                   std::chrono::milliseconds fallback) {
  return timeout.has_value() ? *timeout + std::chrono::milliseconds(kDeadlineMargin) : fallback;
}

}  // namespace

absl::StatusOr<std::unique_ptr<DeploymentPlannerClient>> ClientFromFlags(
    const CliFlags& flags, std::optional<std::chrono::milliseconds> timeout, std::chrono::milliseconds fallback) {
  ClientOptions options;
  options.target = flags.String("server").value_or("127.0.0.1:50051");
  options.use_tls = flags.Bool("tls") || flags.Has("tls-ca") || flags.Has("tls-cert") || flags.Has("tls-key") ||
                    flags.Has("tls-server-name");
  options.tls.root_ca_file = flags.String("tls-ca").value_or("");
  options.tls.client_cert_file = flags.String("tls-cert").value_or("");
  options.tls.client_key_file = flags.String("tls-key").value_or("");
  options.tls.server_name_override = flags.String("tls-server-name").value_or("");
  options.default_deadline = Deadline(timeout, fallback);
  auto client = DeploymentPlannerClient::Create(options);
  if (!client.ok()) return absl::InvalidArgumentError(client.status().message());
  return client;
}

absl::StatusOr<Backend> BackendFromFlags(const CliFlags& flags, Progress* progress) {
  Backend backend;
  auto timeout = TimeoutFromFlags(flags);
  if (!timeout.ok()) return timeout.status();
  backend.timeout = *timeout;
  backend.local = flags.Bool("local");
  if (backend.local) {
    if (flags.Has("server") || flags.Has("tls") || flags.Has("tls-ca") || flags.Has("tls-cert") ||
        flags.Has("tls-key") || flags.Has("tls-server-name")) {
      return absl::InvalidArgumentError("--local runs in-process: --server and --tls* do not apply");
    }
    backend.where = "in process";
    if (progress != nullptr) progress->SetStage("starting the service in process");
    auto server = StartInProcessServer();
    if (!server.ok()) return server.status();
    backend.local_server = *std::move(server);
    ClientOptions options;
    options.target = "in-process";
    options.default_deadline = Deadline(backend.timeout, std::chrono::milliseconds(kDefaultDeadline));
    auto client = DeploymentPlannerClient::CreateWithChannel(backend.local_server->InProcessChannel(), options);
    if (!client.ok()) return client.status();
    backend.client = *std::move(client);
    return backend;
  }
  auto client = ClientFromFlags(flags, backend.timeout, std::chrono::milliseconds(kDefaultDeadline));
  if (!client.ok()) return client.status();
  backend.client = *std::move(client);
  backend.where = backend.client->options().target;
  return backend;
}

}  // namespace relayplan::client
