// Plans a request (protobuf JSON, e.g. examples/curl/office_plan_request.json)
// through relayplan-server with the C++ client library: the digest
// handshake, deadline and retries are the library's.
// usage: plan_office HOST:PORT REQUEST.json
#include <fstream>
#include <iostream>
#include <sstream>

#include "client/deployment_planner_client.h"
#include "client/status_text.h"
#include "google/protobuf/util/json_util.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: plan_office HOST:PORT REQUEST.json\n";
    return 2;
  }
  std::ifstream in(argv[2]);
  std::stringstream json;
  json << in.rdbuf();
  relayplan::v1::PlanDeploymentRequest request;
  if (!in || !google::protobuf::util::JsonStringToMessage(json.str(), &request).ok()) {
    std::cerr << argv[2] << ": not a PlanDeploymentRequest in JSON\n";
    return 2;
  }
  relayplan::client::ClientOptions options;
  options.target = argv[1];
  options.default_deadline = std::chrono::seconds(60);
  auto client = relayplan::client::DeploymentPlannerClient::Create(options);
  if (!client.ok()) {
    std::cerr << client.status() << "\n";
    return 2;
  }
  auto response = (*client)->PlanDeployment(request);
  if (!response.ok()) {
    std::cerr << relayplan::client::DescribeStatus(response.status()) << "\n";
    return response.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  const relayplan::v1::Plan& plan = response->plan();
  std::cout << "mission " << plan.mission_time_s() << " s, " << plan.services_size() << " goals served, "
            << plan.unserved_size() << " unserved, " << plan.relays_used() << " robots stood as relays on "
            << plan.relay_posts_filled() << " relay posts\n";
  return 0;
}
