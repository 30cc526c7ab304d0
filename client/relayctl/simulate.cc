// relayctl simulate: runs a plan's task graph under random delays
// (core/mission/delay_simulator.h) and compares it with executing the time
// stamps (local only).
#include <iostream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli_inputs.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "client/relayctl/request_flags.h"
#include "core/comm/line_of_sight_model.h"
#include "core/mission/delay_simulator.h"
#include "core/mission/plan_validator.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"

namespace relayplan::client {
namespace {

absl::Status RunSimulate(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  const std::optional<std::string> plan_path = flags.String("plan");
  if (!plan_path.has_value()) return absl::InvalidArgumentError("--plan: required (relayctl plan --json output)");
  auto response = ReadPlanJson(*plan_path);
  if (!response.ok()) return response.status();
  auto delay = flags.Double("delay");
  if (!delay.ok()) return delay.status();
  auto seed = flags.Int("seed");
  if (!seed.ok()) return seed.status();
  if (seed->value_or(1) < 0) return absl::InvalidArgumentError("--seed: must be >= 0");
  auto speed = OptionalNonNegative(flags, "speed-mps", /*strictly_positive=*/true);
  if (!speed.ok()) return speed.status();
  auto service = OptionalNonNegative(flags, "service-time-s", /*strictly_positive=*/false);
  if (!service.ok()) return service.status();
  auto stop_robot = flags.Int("stop-robot");
  if (!stop_robot.ok()) return stop_robot.status();
  auto stop_at = OptionalNonNegative(flags, "stop-at-s", /*strictly_positive=*/false);
  if (!stop_at.ok()) return stop_at.status();
  auto stop_for = OptionalNonNegative(flags, "stop-for-s", /*strictly_positive=*/false);
  if (!stop_for.ok()) return stop_for.status();

  auto tree = api::FromProto(response->tree());
  if (!tree.ok()) return absl::InvalidArgumentError(absl::StrCat("--plan: its tree: ", tree.status().message()));
  auto plan = api::FromProto(response->plan());
  if (!plan.ok()) return absl::InvalidArgumentError(absl::StrCat("--plan: ", plan.status().message()));
  if (plan->map_digest != map->grid().digest()) {
    return absl::InvalidArgumentError("--plan: it was made for another map than the map flags give");
  }
  std::vector<Robot> robots;
  for (const RobotPlan& robot : plan->robots) robots.push_back(Robot{robot.id, robot.start});
  MissionOptions mission;
  if (*speed > 0.0) mission.speed_mps = *speed;
  mission.service_time_s = *service;
  mission.execution = plan->execution;
  DelayOptions options;
  options.delay = delay->value_or(0.5);
  options.seed = static_cast<uint64_t>(seed->value_or(1));
  if (stop_robot->has_value()) {
    options.stop_robot = static_cast<int>(**stop_robot);
    options.stop_at_s = *stop_at;
    options.stop_for_s = *stop_for;
  }
  auto model = LineOfSightModel::Create(tree->range_m);
  if (!model.ok()) return model.status();
  // The plan as given must be valid before it is delayed.
  if (absl::Status valid = ValidatePlan(map->grid(), *model, *tree, robots, mission, *plan); !valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--plan: the plan fails validation: ", valid.message()));
  }
  auto outcome = SimulateDelays(map->grid(), *model, *tree, robots, mission, *plan, options);
  if (!outcome.ok()) return outcome.status();
  const std::string verdict = outcome->graph_validation.ok() ? "valid" : std::string(outcome->graph_validation.message());
  if (flags.Bool("json")) {
    std::cout << absl::StrFormat(
        "{\n  \"delay\": %.17g,\n  \"seed\": %d,\n  \"services\": %d,\n  \"nominal_mission_s\": %.17g,\n"
        "  \"graph_mission_s\": %.17g,\n  \"graph_broken_services\": %d,\n  \"graph_validation\": %s,\n"
        "  \"timestamp_mission_s\": %.17g,\n  \"timestamp_broken_services\": %d\n}\n",
        options.delay, static_cast<int64_t>(options.seed), outcome->services, outcome->nominal_mission_s,
        outcome->graph_mission_s, outcome->broken_by_graph, JsonString(verdict), outcome->timestamp_mission_s,
        outcome->broken_by_timestamps);
  } else {
    std::cout << absl::StrFormat(
        "simulate: %s plan, %d services, delay %.2f, seed %d\n"
        "  by the task graph: mission %.1f s (nominal %.1f s), %d services without their chain; timeline %s\n"
        "  by the time stamps: mission %.1f s, %d services without their chain\n",
        ExecutionModeName(plan->execution), outcome->services, options.delay, static_cast<int64_t>(options.seed),
        outcome->graph_mission_s, outcome->nominal_mission_s, outcome->broken_by_graph, verdict,
        outcome->timestamp_mission_s, outcome->broken_by_timestamps);
  }
  if (!outcome->graph_validation.ok() || outcome->broken_by_graph > 0) {
    return absl::InternalError("the task graph lost a chain under delays (a bug)");
  }
  return absl::OkStatus();
}

}  // namespace

Command SimulateCommand() {
  return {
      {"simulate"},
      Union({kMapFlags},
            {"plan", "delay", "seed", "speed-mps", "service-time-s", "stop-robot", "stop-at-s", "stop-for-s"}),
      "relayctl simulate (map flags) --plan PLAN.json [--delay D] [--seed K] [--speed-mps V] [--service-time-s T]\n"
      "  [--stop-robot I --stop-at-s T --stop-for-s S] [--json]\n"
      "  executes the plan's task graph with each GO stretched by a random factor in [1, 1 + D] (default 0.5;\n"
      "  robot I stops for S s at T s) and counts services without their chain, against executing the time\n"
      "  stamps; PLAN.json is plan --json output; speed and service time must be the plan's (local only)\n",
      RunSimulate};
}

}  // namespace relayplan::client
