// The end-to-end test's independent check of a realised timeline: the plan
// the dispatcher ran, with the task times it observed from the vehicles'
// state reports (relayplan-dispatch --realised-out), goes through the plan
// validator (core/mission/plan_validator.h) as a realised timeline: every
// dependency respected, every leg and service at least its nominal duration,
// and every service's chain standing still on its posts throughout. Also:
// the realised plan serves exactly the goals the planned one serves, and the
// planned one leaves no goal unserved.
//
// usage: vda5050_check_realised MAP --resolution R PLANNED.json REALISED.json
//          --speed-mps V --service-time-s T
// Prints one JSON line; exit 0 when every check passes, 1 otherwise, 2 on
// bad input.
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "core/comm/line_of_sight_model.h"
#include "core/grid/map_loader.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan_validator.h"
#include "core/vda5050/orders.h"
#include "proto/api/json.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan {
namespace {

int BadInput(const std::string& why) {
  std::cerr << "vda5050_check_realised: " << why << "\n";
  return 2;
}

bool ReadResponse(const std::string& path, relayplan::v1::PlanDeploymentResponse& response) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return in && api::FromJson(text.str(), response).ok();
}

int Run(int argc, char** argv) {
  const char* kUsage = "usage: MAP --resolution R PLANNED.json REALISED.json --speed-mps V --service-time-s T";
  if (argc != 10 || std::string(argv[2]) != "--resolution" || std::string(argv[6]) != "--speed-mps" ||
      std::string(argv[8]) != "--service-time-s") {
    return BadInput(kUsage);
  }
  MapLoadOptions load;
  MissionOptions mission;
  if (!absl::SimpleAtod(argv[3], &load.resolution_m) || !absl::SimpleAtod(argv[7], &mission.speed_mps) ||
      !absl::SimpleAtod(argv[9], &mission.service_time_s)) {
    return BadInput(kUsage);
  }
  auto message = LoadMapFile(argv[1], load);
  if (!message.ok()) return BadInput(std::string(message.status().message()));
  auto grid = OccupancyGrid::Create(*std::move(message));
  if (!grid.ok()) return BadInput(std::string(grid.status().message()));
  relayplan::v1::PlanDeploymentResponse planned, realised;
  if (!ReadResponse(argv[4], planned)) return BadInput(absl::StrFormat("%s: not a plan response", argv[4]));
  if (!ReadResponse(argv[5], realised)) return BadInput(absl::StrFormat("%s: not a plan response", argv[5]));
  auto tree = api::FromProto(realised.tree());
  auto plan = api::FromProto(realised.plan());
  if (!tree.ok() || !plan.ok()) return BadInput("the realised response does not convert");
  mission.execution = plan->execution;
  std::vector<Robot> robots;
  for (const RobotPlan& robot : plan->robots) robots.push_back(Robot{robot.id, robot.start});
  auto model = LineOfSightModel::Create(tree->range_m);
  if (!model.ok()) return BadInput(std::string(model.status().message()));
  PlanValidationOptions check;
  check.nominal_schedule = false;
  const absl::Status verdict = ValidatePlan(*grid, *model, *tree, robots, mission, *plan, check);
  std::set<int> planned_goals, realised_goals;
  for (const auto& service : planned.plan().services()) planned_goals.insert(service.goal_index());
  for (const auto& service : realised.plan().services()) realised_goals.insert(service.goal_index());
  const bool same_goals = planned_goals == realised_goals;
  const int unserved = planned.plan().unserved_size();
  const bool ok = verdict.ok() && same_goals && unserved == 0 && !planned_goals.empty();
  std::cout << absl::StrFormat(
                   "{\"ok\":%s,\"validation\":%s,\"services\":%d,\"goals\":%d,\"unserved\":%d,"
                   "\"same_goals_served\":%s,\"planned_mission_s\":%.6f,\"realised_mission_s\":%.6f}",
                   ok ? "true" : "false", vda5050::JsonQuote(verdict.ok() ? std::string("valid") : std::string(verdict.message())),
                   static_cast<int>(realised_goals.size()), planned.tree().goals_size(), unserved,
                   same_goals ? "true" : "false", planned.plan().mission_time_s(), plan->mission_time_s)
            << std::endl;
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace relayplan

int main(int argc, char** argv) { return relayplan::Run(argc, argv); }
