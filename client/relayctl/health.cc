// relayctl health: grpc.health.v1 Check of a server.
#include <chrono>
#include <iostream>

#include "absl/strings/str_cat.h"
#include "client/deployment_planner_client.h"
#include "client/relayctl/backend.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "client/relayctl/request_flags.h"

namespace relayplan::client {
namespace {

constexpr std::chrono::seconds kHealthDeadline{5};

// Returns NotFound-free statuses: SERVING is OK, NOT_SERVING is Unavailable.
absl::Status RunHealth(const CliFlags& flags) {
  auto timeout = TimeoutFromFlags(flags);
  if (!timeout.ok()) return timeout.status();
  auto client = ClientFromFlags(flags, std::nullopt,
                                timeout->value_or(std::chrono::milliseconds(kHealthDeadline)));
  if (!client.ok()) return client.status();
  const std::string service = flags.String("service").value_or("");
  auto status = (*client)->CheckHealth(service);
  if (!status.ok()) return status.status();
  const std::string target = (*client)->options().target;
  if (flags.Bool("json")) {
    std::cout << "{\n  \"server\": " << JsonString(target) << ",\n  \"service\": " << JsonString(service)
              << ",\n  \"status\": " << JsonString(ServingStatusName(*status)) << "\n}\n";
  } else {
    std::cout << target << (service.empty() ? "" : " " + service) << ": " << ServingStatusName(*status) << "\n";
  }
  if (*status != ServingStatus::kServing) {
    return absl::UnavailableError(absl::StrCat(target, " is ", ServingStatusName(*status)));
  }
  return absl::OkStatus();
}

}  // namespace

Command HealthCommand() {
  return {{"health"},
          Union({}, {"server", "service", "timeout-s", "tls", "tls-ca", "tls-cert", "tls-key", "tls-server-name"}),
          "relayctl health [--server HOST:PORT] [--service NAME] [--timeout-s T] [--json]\n"
          "  grpc.health.v1 Check; exit 0 when SERVING, 1 otherwise\n",
          RunHealth};
}

}  // namespace relayplan::client
