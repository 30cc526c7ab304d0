#include "dispatch/vehicle_state.h"

#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"

namespace relayplan::dispatch {
namespace {

using google::protobuf::Struct;
using google::protobuf::Value;

const Value* Find(const Struct& object, const std::string& key) {
  auto it = object.fields().find(key);
  return it == object.fields().end() ? nullptr : &it->second;
}

absl::Status String(const Struct& object, const std::string& key, const std::string& where, std::string& out) {
  const Value* value = Find(object, key);
  if (value == nullptr || value->has_null_value()) return absl::OkStatus();
  if (!value->has_string_value()) return absl::InvalidArgumentError(absl::StrCat(where, key, ": not a string"));
  out = value->string_value();
  return absl::OkStatus();
}

absl::Status Number(const Struct& object, const std::string& key, const std::string& where, double& out) {
  const Value* value = Find(object, key);
  if (value == nullptr || value->has_null_value()) return absl::OkStatus();
  if (!value->has_number_value() || !std::isfinite(value->number_value())) {
    return absl::InvalidArgumentError(absl::StrCat(where, key, ": not a finite number"));
  }
  out = value->number_value();
  return absl::OkStatus();
}

absl::Status Integer(const Struct& object, const std::string& key, const std::string& where, int& out) {
  double number = out;
  if (absl::Status status = Number(object, key, where, number); !status.ok()) return status;
  if (number != std::floor(number) || std::abs(number) > 2e9) {
    return absl::InvalidArgumentError(absl::StrCat(where, key, ": not a 32-bit integer"));
  }
  out = static_cast<int>(number);
  return absl::OkStatus();
}

// The objects of array `key` (absent: none).
absl::StatusOr<std::vector<const Struct*>> Objects(const Struct& object, const std::string& key) {
  std::vector<const Struct*> objects;
  const Value* value = Find(object, key);
  if (value == nullptr || value->has_null_value()) return objects;
  if (!value->has_list_value()) return absl::InvalidArgumentError(absl::StrCat(key, ": not an array"));
  for (int i = 0; i < value->list_value().values_size(); ++i) {
    const Value& item = value->list_value().values(i);
    if (!item.has_struct_value()) return absl::InvalidArgumentError(absl::StrCat(key, "[", i, "]: not an object"));
    objects.push_back(&item.struct_value());
  }
  return objects;
}

}  // namespace

absl::StatusOr<VehicleState> ParseVehicleState(std::string_view json) {
  Struct root;
  const auto parsed = google::protobuf::util::JsonStringToMessage(std::string(json), &root);
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("state: not a JSON object: ", std::string(parsed.message())));
  }
  VehicleState state;
  RELAYPLAN_RETURN_IF_ERROR(String(root, "serialNumber", "", state.serial_number));
  RELAYPLAN_RETURN_IF_ERROR(String(root, "orderId", "", state.order_id));
  RELAYPLAN_RETURN_IF_ERROR(Integer(root, "orderUpdateId", "", state.order_update_id));
  RELAYPLAN_RETURN_IF_ERROR(String(root, "lastNodeId", "", state.last_node_id));
  RELAYPLAN_RETURN_IF_ERROR(Integer(root, "lastNodeSequenceId", "", state.last_node_sequence_id));
  if (const Value* driving = Find(root, "driving"); driving != nullptr && !driving->has_null_value()) {
    if (!driving->has_bool_value()) return absl::InvalidArgumentError("driving: not a boolean");
    state.driving = driving->bool_value();
  }
  if (const Value* position = Find(root, "agvPosition"); position != nullptr && !position->has_null_value()) {
    if (!position->has_struct_value()) return absl::InvalidArgumentError("agvPosition: not an object");
    const Struct& p = position->struct_value();
    state.has_position = true;
    RELAYPLAN_RETURN_IF_ERROR(Number(p, "x", "agvPosition.", state.x));
    RELAYPLAN_RETURN_IF_ERROR(Number(p, "y", "agvPosition.", state.y));
    RELAYPLAN_RETURN_IF_ERROR(Number(p, "theta", "agvPosition.", state.theta));
    RELAYPLAN_RETURN_IF_ERROR(String(p, "mapId", "agvPosition.", state.map_id));
  }
  absl::StatusOr<std::vector<const Struct*>> actions = Objects(root, "actionStates");
  if (!actions.ok()) return actions.status();
  for (const Struct* action : *actions) {
    ActionState out;
    RELAYPLAN_RETURN_IF_ERROR(String(*action, "actionId", "actionStates[].", out.action_id));
    RELAYPLAN_RETURN_IF_ERROR(String(*action, "actionStatus", "actionStates[].", out.action_status));
    state.action_states.push_back(std::move(out));
  }
  absl::StatusOr<std::vector<const Struct*>> errors = Objects(root, "errors");
  if (!errors.ok()) return errors.status();
  for (const Struct* error : *errors) {
    VehicleError out;
    RELAYPLAN_RETURN_IF_ERROR(String(*error, "errorType", "errors[].", out.error_type));
    RELAYPLAN_RETURN_IF_ERROR(String(*error, "errorLevel", "errors[].", out.error_level));
    RELAYPLAN_RETURN_IF_ERROR(String(*error, "errorDescription", "errors[].", out.error_description));
    state.errors.push_back(std::move(out));
  }
  return state;
}

}  // namespace relayplan::dispatch
