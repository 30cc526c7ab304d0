// Fixtures of tests at the wire boundary: uniform grids (small_maps.h), a minimal request,
// and the rich error details (proto/status_details.h) of a status.
// Header-only: the tests that include it link relayplan::api.
#ifndef RELAYPLAN_TESTS_TESTING_WIRE_FIXTURES_H_
#define RELAYPLAN_TESTS_TESTING_WIRE_FIXTURES_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "core/grid/occupancy_grid.h"
#include "google/rpc/error_details.pb.h"
#include "proto/api/grid_conversion.h"
#include "proto/status_details.h"
#include "relayplan/v1/planner_service.pb.h"
#include "tests/testing/small_maps.h"

namespace relayplan::testing {

// A ComputeRelayTree request on `grid` (sent in full): the BS at (0.5, 0.5)
// m, one goal at (3.5, 3.5) m, everything else left at its default.
inline relayplan::v1::ComputeRelayTreeRequest OneGoalTreeRequest(const OccupancyGrid& grid) {
  relayplan::v1::ComputeRelayTreeRequest request;
  *request.mutable_map()->mutable_grid() = api::ToProto(grid.message());
  request.mutable_base_station()->set_x(0.5);
  request.mutable_base_station()->set_y(0.5);
  auto* goal = request.add_goals();
  goal->mutable_position()->set_x(3.5);
  goal->mutable_position()->set_y(3.5);
  return request;
}

// The field paths of the status's BadRequest, in order (none without one).
inline std::vector<std::string> ViolatedFields(const absl::Status& status) {
  std::vector<std::string> fields;
  if (auto bad = GetDetail<google::rpc::BadRequest>(status)) {
    for (const auto& violation : bad->field_violations()) fields.push_back(violation.field());
  }
  return fields;
}

// The status's ErrorInfo reason, or "" without one.
inline std::string ErrorReason(const absl::Status& status) {
  auto info = GetDetail<google::rpc::ErrorInfo>(status);
  return info.has_value() ? info->reason() : "";
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_TESTING_WIRE_FIXTURES_H_
