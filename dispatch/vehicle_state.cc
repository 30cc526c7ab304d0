#include "dispatch/vehicle_state.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "nlohmann/json.hpp"

namespace relayplan::dispatch {
namespace {

using Json = nlohmann::json;

// The member `key` of `object`, or null when absent or JSON null.
const Json* Find(const Json& object, const std::string& key) {
  auto it = object.find(key);
  return it == object.end() || it->is_null() ? nullptr : &*it;
}

absl::Status String(const Json& object, const std::string& key, const std::string& where, std::string& out) {
  const Json* value = Find(object, key);
  if (value == nullptr) return absl::OkStatus();
  if (!value->is_string()) return absl::InvalidArgumentError(absl::StrCat(where, key, ": not a string"));
  out = value->get<std::string>();
  return absl::OkStatus();
}

absl::Status Number(const Json& object, const std::string& key, const std::string& where, double& out) {
  const Json* value = Find(object, key);
  if (value == nullptr) return absl::OkStatus();
  if (!value->is_number() || !std::isfinite(value->get<double>())) {
    return absl::InvalidArgumentError(absl::StrCat(where, key, ": not a finite number"));
  }
  out = value->get<double>();
  return absl::OkStatus();
}

absl::Status Integer(const Json& object, const std::string& key, const std::string& where, int& out) {
  double number = out;
  if (absl::Status status = Number(object, key, where, number); !status.ok()) return status;
  if (number != std::floor(number) || std::abs(number) > 2e9) {
    return absl::InvalidArgumentError(absl::StrCat(where, key, ": not a 32-bit integer"));
  }
  out = static_cast<int>(number);
  return absl::OkStatus();
}

// The objects of array `key` (absent: none).
absl::StatusOr<std::vector<const Json*>> Objects(const Json& object, const std::string& key) {
  std::vector<const Json*> objects;
  const Json* value = Find(object, key);
  if (value == nullptr) return objects;
  if (!value->is_array()) return absl::InvalidArgumentError(absl::StrCat(key, ": not an array"));
  for (size_t i = 0; i < value->size(); ++i) {
    const Json& item = (*value)[i];
    if (!item.is_object()) return absl::InvalidArgumentError(absl::StrCat(key, "[", i, "]: not an object"));
    objects.push_back(&item);
  }
  return objects;
}

}  // namespace

absl::StatusOr<VehicleState> ParseVehicleState(std::string_view json) {
  // nlohmann's parser: protobuf's JSON-to-Struct took ~9 ms for the 92 kB
  // state of a 521-node order, this ~1 ms (tests/benchmark/dispatch).
  const Json root = Json::parse(json.begin(), json.end(), /*cb=*/nullptr, /*allow_exceptions=*/false);
  if (root.is_discarded() || !root.is_object()) {
    return absl::InvalidArgumentError(root.is_discarded() ? "state: not a JSON object: unparsable JSON"
                                                          : "state: not a JSON object");
  }
  VehicleState state;
  RELAYPLAN_RETURN_IF_ERROR(String(root, "serialNumber", "", state.serial_number));
  RELAYPLAN_RETURN_IF_ERROR(String(root, "orderId", "", state.order_id));
  RELAYPLAN_RETURN_IF_ERROR(Integer(root, "orderUpdateId", "", state.order_update_id));
  RELAYPLAN_RETURN_IF_ERROR(String(root, "lastNodeId", "", state.last_node_id));
  RELAYPLAN_RETURN_IF_ERROR(Integer(root, "lastNodeSequenceId", "", state.last_node_sequence_id));
  if (const Json* driving = Find(root, "driving"); driving != nullptr) {
    if (!driving->is_boolean()) return absl::InvalidArgumentError("driving: not a boolean");
    state.driving = driving->get<bool>();
  }
  if (const Json* position = Find(root, "agvPosition"); position != nullptr) {
    if (!position->is_object()) return absl::InvalidArgumentError("agvPosition: not an object");
    state.has_position = true;
    RELAYPLAN_RETURN_IF_ERROR(Number(*position, "x", "agvPosition.", state.x));
    RELAYPLAN_RETURN_IF_ERROR(Number(*position, "y", "agvPosition.", state.y));
    RELAYPLAN_RETURN_IF_ERROR(Number(*position, "theta", "agvPosition.", state.theta));
    RELAYPLAN_RETURN_IF_ERROR(String(*position, "mapId", "agvPosition.", state.map_id));
  }
  absl::StatusOr<std::vector<const Json*>> actions = Objects(root, "actionStates");
  if (!actions.ok()) return actions.status();
  for (const Json* action : *actions) {
    ActionState out;
    RELAYPLAN_RETURN_IF_ERROR(String(*action, "actionId", "actionStates[].", out.action_id));
    RELAYPLAN_RETURN_IF_ERROR(String(*action, "actionStatus", "actionStates[].", out.action_status));
    state.action_states.push_back(std::move(out));
  }
  absl::StatusOr<std::vector<const Json*>> errors = Objects(root, "errors");
  if (!errors.ok()) return errors.status();
  for (const Json* error : *errors) {
    VehicleError out;
    RELAYPLAN_RETURN_IF_ERROR(String(*error, "errorType", "errors[].", out.error_type));
    RELAYPLAN_RETURN_IF_ERROR(String(*error, "errorLevel", "errors[].", out.error_level));
    RELAYPLAN_RETURN_IF_ERROR(String(*error, "errorDescription", "errors[].", out.error_description));
    state.errors.push_back(std::move(out));
  }
  return state;
}

}  // namespace relayplan::dispatch
