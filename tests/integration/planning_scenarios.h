// Requests on DESIGN.md's default scenario (the embedded office map, BS
// "centre", range 10 m, speed 0.2 m/s, robots at the BS, random goals) for the
// integration tests and the server benchmarks, and small wire helpers.
#ifndef RELAYPLAN_TESTS_INTEGRATION_PLANNING_SCENARIOS_H_
#define RELAYPLAN_TESTS_INTEGRATION_PLANNING_SCENARIOS_H_

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/grid/scenarios.h"
#include "grpcpp/grpcpp.h"
#include "proto/api/grid_conversion.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.grpc.pb.h"

namespace relayplan::testing {

// Smaller scenarios under ASan+UBSan (RELAYPLAN_SANITIZE), which runs 3-10x
// slower.
#ifdef RELAYPLAN_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

inline const relayplan::v1::OccupancyGrid& DefaultMapMessage() {
  static const relayplan::v1::OccupancyGrid* grid = new relayplan::v1::OccupancyGrid(
      api::ToProto(DefaultMap().message()));
  return *grid;
}

inline Point2 CentreBaseStation() { return DefaultBaseStation("centre").value(); }

// A PlanDeployment request with the grid itself (send_grid) or its digest.
inline relayplan::v1::PlanDeploymentRequest DefaultScenario(int goals, int robots, uint64_t seed,
                                                            relayplan::v1::Strategy strategy, bool send_grid) {
  relayplan::v1::PlanDeploymentRequest request;
  if (send_grid) {
    *request.mutable_map()->mutable_grid() = DefaultMapMessage();
  } else {
    request.mutable_map()->set_digest(DefaultMap().digest());
  }
  const Point2 bs = CentreBaseStation();
  *request.mutable_base_station() = api::ToProto(bs);
  const std::vector<Point2> positions = RandomReachableGoals(DefaultMap(), bs, goals, seed);
  for (size_t i = 0; i < positions.size(); ++i) {
    relayplan::v1::Goal* goal = request.add_goals();
    goal->set_id(absl::StrCat("g", i));
    *goal->mutable_position() = api::ToProto(positions[i]);
  }
  for (int r = 0; r < robots; ++r) {
    relayplan::v1::Robot* robot = request.add_robots();
    robot->set_id(absl::StrCat("r", r));
    *robot->mutable_start_position() = api::ToProto(bs);
  }
  request.set_strategy(strategy);
  request.set_comm_range_m(10.0);
  request.set_speed_mps(0.2);
  return request;
}

inline std::unique_ptr<grpc::ClientContext> ContextWithDeadline(std::chrono::milliseconds timeout) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + timeout);
  return context;
}

// The BadRequest field paths of a failed call.
inline std::vector<std::string> ViolationFields(const grpc::Status& status) {
  std::vector<std::string> fields;
  const auto wire = ParseRpcStatus(status.error_details());
  if (!wire.has_value()) return fields;
  const auto bad_request = FindDetail<google::rpc::BadRequest>(*wire);
  if (!bad_request.has_value()) return fields;
  for (const auto& violation : bad_request->field_violations()) fields.push_back(violation.field());
  return fields;
}

inline std::string ErrorReason(const grpc::Status& status) {
  const auto wire = ParseRpcStatus(status.error_details());
  if (!wire.has_value()) return "";
  const auto info = FindDetail<google::rpc::ErrorInfo>(*wire);
  return info.has_value() ? info->reason() : "";
}

// VmRSS of a process in KiB (0 when unreadable).
inline int64_t ResidentKib(int pid) {
  FILE* file = std::fopen(absl::StrCat("/proc/", pid, "/status").c_str(), "r");
  if (file == nullptr) return 0;
  char line[256];
  int64_t kib = 0;
  while (std::fgets(line, sizeof(line), file) != nullptr) {
    if (std::sscanf(line, "VmRSS: %ld kB", &kib) == 1) break;
  }
  std::fclose(file);
  return kib;
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_INTEGRATION_PLANNING_SCENARIOS_H_
