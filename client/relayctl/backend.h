// Where relayctl's planning subcommands send their requests: a server
// (--server HOST:PORT, default 127.0.0.1:50051, with --tls*), or (--local) the
// real service running in this process behind an in-process gRPC channel,
// reached through the same client library, so local and remote output are
// equal by construction.
//
// Thread safety: a Backend is used from one thread.
#ifndef RELAYPLAN_CLIENT_RELAYCTL_BACKEND_H_
#define RELAYPLAN_CLIENT_RELAYCTL_BACKEND_H_

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "client/cli_flags.h"
#include "client/cli_inputs.h"
#include "client/deployment_planner_client.h"
#include "client/progress.h"
#include "client/relayctl/request_flags.h"
#include "server/server_runner.h"

namespace relayplan::client {

struct Backend {
  bool local = false;
  std::optional<std::chrono::milliseconds> timeout;     // --timeout-s
  std::unique_ptr<server::PlannerServer> local_server;  // --local only; outlives the client
  std::unique_ptr<DeploymentPlannerClient> client;
  std::string where;  // for progress lines

  // The progress stage while a request is on its way.
  [[nodiscard]] std::string WaitingStage() const { return local ? "in process" : "waiting for " + where; }
};

// --local or the server flags. InvalidArgument for --local with --server or
// --tls*, a bad --timeout-s or TLS files that cannot be read.
[[nodiscard]] absl::StatusOr<Backend> BackendFromFlags(const CliFlags& flags, Progress* progress);

// A client of --server with the --tls* flags; its deadline is `timeout` plus
// a margin (the server's own DEADLINE_EXCEEDED arrives first), or `fallback`.
[[nodiscard]] absl::StatusOr<std::unique_ptr<DeploymentPlannerClient>> ClientFromFlags(
    const CliFlags& flags, std::optional<std::chrono::milliseconds> timeout, std::chrono::milliseconds fallback);

// One of the client's four RPCs, e.g. &DeploymentPlannerClient::Allocate.
template <typename Request, typename Response>
using Rpc = absl::StatusOr<Response> (DeploymentPlannerClient::*)(const Request&, const CallOptions&,
                                                                  HandshakeInfo*) const;

// What every planning subcommand does around its one call, once the request
// is built from the flags: a progress line labelled `command` (unless
// --quiet), the backend of the flags, `map` and --timeout-s into `request`,
// then `rpc` through the backend's client.
template <typename Request, typename Response>
absl::StatusOr<Response> CallBackend(const CliFlags& flags, const std::string& command, const LoadedMap& map,
                                     Request& request, Rpc<Request, Response> rpc) {
  Progress progress(command, !flags.Bool("quiet"));
  absl::StatusOr<Backend> backend = BackendFromFlags(flags, &progress);
  if (!backend.ok()) return backend.status();
  SetMap(map, request);
  SetTimeout(backend->timeout, request.mutable_timeout());
  progress.SetStage(backend->WaitingStage());
  absl::StatusOr<Response> response = ((*backend->client).*rpc)(request, CallOptions{}, nullptr);
  progress.Stop();
  return response;
}

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_RELAYCTL_BACKEND_H_
