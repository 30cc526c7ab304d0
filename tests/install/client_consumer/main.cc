// The digest of a small grid message (relayplan::proto, the same grid as
// core_consumer's) and a health check of HOST:PORT with a 2 s deadline,
// through the installed client library.
// usage: client_consumer HOST:PORT
#include <chrono>
#include <iostream>
#include <string>

#include "absl/status/status.h"
#include "client/deployment_planner_client.h"
#include "proto/grid_digest.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: client_consumer HOST:PORT\n";
    return 2;
  }
  relayplan::v1::OccupancyGrid grid;
  grid.set_width(3);
  grid.set_height(2);
  grid.set_resolution_m(0.5);
  grid.mutable_origin()->set_x(1.0);
  grid.mutable_origin()->set_y(2.0);
  grid.set_data(std::string{0, 100, -1, 0, 0, 100});
  std::cout << "small digest " << relayplan::ComputeGridDigest(grid) << "\n";

  relayplan::client::ClientOptions options;
  options.target = argv[1];
  options.default_deadline = std::chrono::seconds(2);
  auto client = relayplan::client::DeploymentPlannerClient::Create(options);
  if (!client.ok()) {
    std::cerr << client.status() << "\n";
    return 1;
  }
  auto health = (*client)->CheckHealth();
  std::cout << "health " << (health.ok() ? relayplan::client::ServingStatusName(*health)
                                         : absl::StatusCodeToString(health.status().code()))
            << "\n";
  return 0;
}
