// Writes the seed corpus of request_fuzzer: one valid request of each RPC on
// a small hand-built map (a room with a wall and a door), plus the same by
// digest, validate-only, and a PlanDeployment under AUTO. Usage:
//   fuzz_request_seeds OUT_DIR
// (the files in tests/fuzz/corpus/request were made with it).
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/fmm/field_cache.h"
#include "core/grid/occupancy_grid.h"
#include "core/planner/planner.h"
#include "proto/api/fleet_conversion.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/order_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/strategy.h"
#include "relayplan/v1/planner_service.pb.h"

namespace {

using namespace relayplan;

bool Write(const std::string& dir, const std::string& name, char rpc, const google::protobuf::Message& request) {
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.put(rpc);
  return request.SerializeToOstream(&out) && out.good();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  OccupancyMessage message;
  message.width = 24;
  message.height = 16;
  message.resolution = 0.5;
  message.data.assign(24 * 16, 0);
  for (int y = 0; y < 16; ++y) {
    if (y != 7 && y != 8) message.data[y * 24 + 12] = 100;  // a wall with a two-cell door
  }
  message.data[3 * 24 + 20] = -1;
  const relayplan::v1::OccupancyGrid grid_proto = api::ToProto(message);
  const OccupancyGrid grid = OccupancyGrid::Create(message).value();

  PlanRequest plan;
  plan.base_station = grid.CellCentre(Cell{2, 2});
  plan.goals = {{"g0", grid.CellCentre(Cell{20, 12})}, {"g1", grid.CellCentre(Cell{22, 2})},
                {"g2", grid.CellCentre(Cell{5, 14})}};
  for (int i = 0; i < 4; ++i) plan.robots.push_back({"r" + std::to_string(i), plan.base_station});
  plan.strategy = Strategy::kC1RelayLevelLowestChains;
  plan.range_m = 4.0;
  FieldCache cache;
  const absl::StatusOr<PlanResult> result = PlanDeployment(grid, plan, cache);
  if (!result.ok()) {
    std::fprintf(stderr, "planning failed: %s\n", result.status().ToString().c_str());
    return 1;
  }

  relayplan::v1::ComputeRelayTreeRequest tree_request;
  *tree_request.mutable_map()->mutable_grid() = grid_proto;
  *tree_request.mutable_base_station() = api::ToProto(plan.base_station);
  for (const Goal& goal : plan.goals) *tree_request.add_goals() = api::ToProto(goal);
  tree_request.set_comm_range_m(plan.range_m);
  tree_request.mutable_timeout()->set_seconds(5);

  relayplan::v1::OrderClustersRequest order_request;
  *order_request.mutable_map()->mutable_grid() = grid_proto;
  *order_request.mutable_tree() = api::ToProto(result->tree);
  for (const Robot& robot : plan.robots) *order_request.add_robots() = api::ToProto(robot);
  order_request.set_strategy(api::ToProto(*plan.strategy));

  relayplan::v1::AllocateRequest allocate_request;
  *allocate_request.mutable_map()->mutable_grid() = grid_proto;
  *allocate_request.mutable_tree() = api::ToProto(result->tree);
  *allocate_request.mutable_order() = api::ToProto(result->order, result->tree, result->costs.distance);
  for (const Robot& robot : plan.robots) *allocate_request.add_robots() = api::ToProto(robot);
  allocate_request.set_speed_mps(0.5);
  allocate_request.set_service_time_s(3.0);

  relayplan::v1::PlanDeploymentRequest plan_request;
  *plan_request.mutable_map()->mutable_grid() = grid_proto;
  *plan_request.mutable_base_station() = api::ToProto(plan.base_station);
  for (const Goal& goal : plan.goals) *plan_request.add_goals() = api::ToProto(goal);
  for (const Robot& robot : plan.robots) *plan_request.add_robots() = api::ToProto(robot);
  plan_request.set_comm_range_m(plan.range_m);
  plan_request.set_strategy(relayplan::v1::STRATEGY_AUTO);

  bool ok = Write(dir, "relay_tree", 0, tree_request) && Write(dir, "order", 1, order_request) &&
            Write(dir, "allocate", 2, allocate_request) && Write(dir, "plan_auto", 3, plan_request);
  // By digest (the fuzzer's map cache holds it once a grid seed has run).
  relayplan::v1::PlanDeploymentRequest by_digest = plan_request;
  by_digest.mutable_map()->set_digest(grid.digest());
  by_digest.set_strategy(relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE);
  by_digest.set_validate_only(true);
  ok = ok && Write(dir, "plan_by_digest", 3, by_digest);
  relayplan::v1::AllocateRequest unknown_free = allocate_request;
  unknown_free.mutable_map()->set_unknown_is_free(true);
  ok = ok && Write(dir, "allocate_unknown_free", 2, unknown_free);
  return ok ? 0 : 1;
}
