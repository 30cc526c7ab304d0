// The parts of a VDA 5050 2.0 `state` message the dispatcher acts on, parsed
// from its JSON text (nlohmann::json, Debian nlohmann-json3-dev).
//
// Status codes: InvalidArgument naming the field for text that is not a JSON
// object, or a present field of the wrong type (a missing optional field
// keeps its default). Thread safety: free function.
#ifndef RELAYPLAN_DISPATCH_VEHICLE_STATE_H_
#define RELAYPLAN_DISPATCH_VEHICLE_STATE_H_

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace relayplan::dispatch {

struct ActionState {
  std::string action_id;
  std::string action_status;  // WAITING, INITIALIZING, RUNNING, PAUSED, FINISHED, FAILED
};

struct VehicleError {
  std::string error_type;
  std::string error_level;  // WARNING or FATAL
  std::string error_description;
};

struct VehicleState {
  std::string serial_number;
  std::string order_id;
  int order_update_id = 0;
  std::string last_node_id;
  int last_node_sequence_id = 0;
  bool driving = false;
  bool has_position = false;  // agvPosition present
  double x = 0.0;             // metres
  double y = 0.0;
  double theta = 0.0;         // radians
  std::string map_id;
  std::vector<ActionState> action_states;
  std::vector<VehicleError> errors;
};

[[nodiscard]] absl::StatusOr<VehicleState> ParseVehicleState(std::string_view json);

}  // namespace relayplan::dispatch

#endif  // RELAYPLAN_DISPATCH_VEHICLE_STATE_H_
