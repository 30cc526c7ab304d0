#include "proto/api/fleet_conversion.h"

#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "proto/api/grid_conversion.h"

namespace relayplan::api {

std::optional<std::vector<Robot>> FromProto(const google::protobuf::RepeatedPtrField<relayplan::v1::Robot>& robots,
                                                 std::string_view path, ViolationCollector& violations) {
  const size_t before = violations.total();
  std::vector<Robot> out;
  out.reserve(robots.size());
  absl::flat_hash_set<std::string> ids;
  for (int i = 0; i < robots.size(); ++i) {
    const relayplan::v1::Robot& robot = robots[i];
    const std::string robot_path = FieldPath(path, static_cast<size_t>(i));
    Robot value;
    value.id = robot.id().empty() ? absl::StrCat(i) : robot.id();
    if (!ids.insert(value.id).second) {
      violations.Add(FieldPath(robot_path, "id"),
                     absl::StrCat("duplicates the id \"", value.id, "\" of an earlier robot; ids must be unique"));
    }
    if (auto start = FromProto(robot.start_position(), robot.has_start_position(),
                               FieldPath(robot_path, "start_position"), violations)) {
      value.start = *start;
    }
    out.push_back(std::move(value));
  }
  if (violations.total() != before) return std::nullopt;
  return out;
}

relayplan::v1::Robot ToProto(const Robot& robot) {
  relayplan::v1::Robot out;
  out.set_id(robot.id);
  *out.mutable_start_position() = ToProto(robot.start);
  return out;
}

}  // namespace relayplan::api
