// What relayplan-dispatch spends per vehicle state (issue 14 target: 50
// vehicles with <= 5 % of one core at the virtual AGVs' rate).
//
//   BM_ParseVehicleState        one VDA 5050 state of a vehicle of the default
//                               scenario (500 goals / 50 robots, S1) that
//                               still holds its whole order (every node and
//                               edge state listed: the largest state a
//                               vehicle sends), parsed as the dispatcher does.
//   BM_FleetReleaseWholeMission the release logic over the whole mission of
//                               that plan: every node reached and every
//                               service finished as a perfect fleet would
//                               report them, Advance after each round, and
//                               every order update written as JSON; counters
//                               per event.
// The dispatcher's CPU share is about states per second x the parse time
// plus events per second x the time per event; the e2e harness's 50 vehicles
// at timeLapse 20 send ~96 states/s.
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "core/fmm/field_cache.h"
#include "core/grid/scenarios.h"
#include "core/planner/planner.h"
#include "core/vda5050/fleet_release.h"
#include "core/vda5050/orders.h"
#include "dispatch/vehicle_state.h"

namespace relayplan {
namespace {

const Plan& DefaultScenarioPlan() {
  static const Plan plan = [] {
    const Point2 bs = DefaultBaseStation("centre").value();
    PlanRequest request;
    request.base_station = bs;
    const std::vector<Point2> positions = RandomReachableGoals(DefaultMap(), bs, 500, 1);
    for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
    for (int r = 0; r < 50; ++r) request.robots.push_back({absl::StrCat("r", r), bs});
    request.strategy = Strategy::kS1ClusterDistance;
    FieldCache cache;
    return PlanDeployment(DefaultMap(), request, cache).value().plan;
  }();
  return plan;
}

vda5050::OrderOptions Options() {
  vda5050::OrderOptions options;
  options.map_id = "office";
  return options;
}

// The state of a vehicle that stands at the start of `order` with all of it
// still to drive, in the shape vda-5050-lib's virtual AGV reports.
std::string StateJson(const vda5050::Order& order) {
  std::string json = absl::StrCat(R"({"headerId":17,"timestamp":"2026-12-17T10:00:00.000Z","version":"2.0.0",)",
                                  R"("manufacturer":"relayplan","serialNumber":")", order.robot_id, R"(","orderId":")",
                                  order.order_id, R"(","orderUpdateId":0,"lastNodeId":")", order.nodes[0].node_id,
                                  R"(","lastNodeSequenceId":0,"driving":true,"operatingMode":"AUTOMATIC",)",
                                  R"("agvPosition":{"x":1.5,"y":2.5,"theta":0.5,"mapId":"office","positionInitialized":true},)",
                                  R"("batteryState":{"batteryCharge":80,"charging":false},"errors":[],"loads":[],)",
                                  R"("safetyState":{"eStop":"NONE","fieldViolation":false},"paused":false,)",
                                  R"("newBaseRequest":false,"nodeStates":[)");
  for (size_t i = 1; i < order.nodes.size(); ++i) {
    const vda5050::Node& node = order.nodes[i];
    absl::StrAppend(&json, i > 1 ? "," : "", R"({"nodeId":")", node.node_id, R"(","sequenceId":)", node.sequence_id,
                    R"(,"released":)", node.released ? "true" : "false",
                    R"(,"nodePosition":{"x":3.25,"y":4.75,"theta":0.0,"mapId":"office"}})");
  }
  absl::StrAppend(&json, R"(],"edgeStates":[)");
  for (size_t i = 0; i < order.edges.size(); ++i) {
    const vda5050::Edge& edge = order.edges[i];
    absl::StrAppend(&json, i > 0 ? "," : "", R"({"edgeId":")", edge.edge_id, R"(","sequenceId":)", edge.sequence_id,
                    R"(,"released":)", edge.released ? "true" : "false", "}");
  }
  absl::StrAppend(&json, R"(],"actionStates":[)");
  bool first = true;
  for (const vda5050::Node& node : order.nodes) {
    for (const vda5050::Action& action : node.actions) {
      absl::StrAppend(&json, first ? "" : ",", R"({"actionId":")", action.action_id, R"(","actionType":")",
                      action.action_type, R"(","actionStatus":"WAITING"})");
      first = false;
    }
  }
  absl::StrAppend(&json, "]}");
  return json;
}

void BM_ParseVehicleState(benchmark::State& state) {
  auto release = vda5050::FleetRelease::Create(DefaultScenarioPlan(), Options());
  if (!release.ok()) {
    state.SkipWithError(std::string(release.status().message()).c_str());
    return;
  }
  const vda5050::Order* largest = &release->orders().front();
  for (const vda5050::Order& order : release->orders()) {
    if (order.nodes.size() > largest->nodes.size()) largest = &order;
  }
  const std::string json = StateJson(*largest);
  for (auto _ : state) {
    auto parsed = dispatch::ParseVehicleState(json);
    benchmark::DoNotOptimize(parsed);
    if (!parsed.ok()) {
      state.SkipWithError(std::string(parsed.status().message()).c_str());
      break;
    }
  }
  state.counters["state_bytes"] = static_cast<double>(json.size());
  state.counters["order_nodes"] = static_cast<double>(largest->nodes.size());
}
BENCHMARK(BM_ParseVehicleState)->Unit(benchmark::kMicrosecond);

void BM_FleetReleaseWholeMission(benchmark::State& state) {
  const Plan& plan = DefaultScenarioPlan();
  int64_t events = 0;
  int64_t updates = 0;
  int rounds = 0;
  for (auto _ : state) {
    auto release = vda5050::FleetRelease::Create(plan, Options());
    if (!release.ok()) {
      state.SkipWithError(std::string(release.status().message()).c_str());
      return;
    }
    events = 0;
    updates = 0;
    rounds = 0;
    std::vector<int> reached(release->orders().size(), 0);
    vda5050::MessageHeader header;
    header.timestamp = "2026-12-17T10:00:00.000Z";
    header.manufacturer = "relayplan";
    release->Advance(0.0);
    while (!release->Done()) {
      const double t = ++rounds;
      bool progressed = false;
      for (size_t o = 0; o < release->orders().size(); ++o) {
        const vda5050::Order& order = release->orders()[o];
        for (int n = reached[o]; n < release->released_nodes(static_cast<int>(o)); ++n) {
          const vda5050::Node& node = order.nodes[static_cast<size_t>(n)];
          if (!release->NodeReached(static_cast<int>(o), node.node_id, node.sequence_id, t).ok()) {
            state.SkipWithError("NodeReached refused a released node");
            return;
          }
          for (const vda5050::Action& action : node.actions) {
            if (!release->ActionFinished(static_cast<int>(o), action.action_id, t).ok()) {
              state.SkipWithError("ActionFinished refused a released action");
              return;
            }
            ++events;
          }
          ++events;
          progressed = true;
        }
        reached[o] = release->released_nodes(static_cast<int>(o));
      }
      for (const vda5050::FleetRelease::Update& update : release->Advance(t)) {
        header.serial_number = release->orders()[static_cast<size_t>(update.order)].robot_id;
        benchmark::DoNotOptimize(vda5050::OrderJson(release->orders()[static_cast<size_t>(update.order)], header,
                                                    update.first_node));
        ++updates;
        progressed = true;
      }
      if (!progressed && !release->Done()) {
        state.SkipWithError("the release stalled before every task ended");
        return;
      }
    }
  }
  state.counters["events"] = static_cast<double>(events);
  state.counters["order_updates"] = static_cast<double>(updates);
  state.counters["rounds"] = rounds;
  state.counters["ns_per_event"] = benchmark::Counter(static_cast<double>(events) * 1e-9,
                                                      benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}
BENCHMARK(BM_FleetReleaseWholeMission)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace relayplan
