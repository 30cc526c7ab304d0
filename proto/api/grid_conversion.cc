#include "proto/api/grid_conversion.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"

namespace relayplan::api {
namespace {

constexpr int kMaxNamedBadBytes = 3;

void CheckFinite(double value, std::string_view path, std::string_view child, ViolationCollector& violations) {
  if (!std::isfinite(value)) {
    violations.Add(FieldPath(path, child), absl::StrCat("must be a finite number, got ", value));
  }
}

}  // namespace

Point2 FromProto(const relayplan::v1::Point2& point) { return Point2{point.x(), point.y()}; }

relayplan::v1::Point2 ToProto(const Point2& point) {
  relayplan::v1::Point2 out;
  out.set_x(point.x);
  out.set_y(point.y);
  return out;
}

MapOrigin FromProto(const relayplan::v1::MapOrigin& origin) {
  return MapOrigin{origin.x(), origin.y(), origin.yaw()};
}

relayplan::v1::MapOrigin ToProto(const MapOrigin& origin) {
  relayplan::v1::MapOrigin out;
  out.set_x(origin.x);
  out.set_y(origin.y);
  out.set_yaw(origin.yaw);
  return out;
}

Cell FromProto(const relayplan::v1::GridCell& cell) { return Cell{cell.x(), cell.y()}; }

relayplan::v1::GridCell ToProto(const Cell& cell) {
  relayplan::v1::GridCell out;
  out.set_x(cell.x);
  out.set_y(cell.y);
  return out;
}

std::optional<Point2> FromProto(const relayplan::v1::Point2& point, bool present, std::string_view path,
                                ViolationCollector& violations) {
  if (!present) {
    violations.Add(std::string(path), "is required");
    return std::nullopt;
  }
  const size_t before = violations.total();
  CheckFinite(point.x(), path, "x", violations);
  CheckFinite(point.y(), path, "y", violations);
  if (violations.total() != before) return std::nullopt;
  return FromProto(point);
}

std::optional<OccupancyMessage> FromProto(const relayplan::v1::OccupancyGrid& grid, std::string_view path,
                                          ViolationCollector& violations) {
  const size_t before = violations.total();
  if (grid.width() < 1) violations.Add(FieldPath(path, "width"), "must be at least 1");
  if (grid.height() < 1) violations.Add(FieldPath(path, "height"), "must be at least 1");
  const uint64_t cells = uint64_t{grid.width()} * grid.height();
  const bool size_ok = cells >= 1 && cells <= static_cast<uint64_t>(kMaxGridCells);
  if (cells > static_cast<uint64_t>(kMaxGridCells)) {
    violations.Add(FieldPath(path, "width"),
                   absl::StrCat("width x height = ", grid.width(), " x ", grid.height(), " = ", cells,
                                " cells exceeds the largest grid of ", kMaxGridCells, " cells"));
  }
  if (!std::isfinite(grid.resolution_m()) || grid.resolution_m() <= 0.0) {
    violations.Add(FieldPath(path, "resolution_m"),
                   absl::StrCat("must be a finite number of metres > 0, got ", grid.resolution_m()));
  }
  const std::string origin_path = FieldPath(path, "origin");
  CheckFinite(grid.origin().x(), origin_path, "x", violations);
  CheckFinite(grid.origin().y(), origin_path, "y", violations);
  CheckFinite(grid.origin().yaw(), origin_path, "yaw", violations);

  const std::string& data = grid.data();
  const std::string data_path = FieldPath(path, "data");
  if (size_ok && data.size() != cells) {
    violations.Add(data_path, absl::StrCat("has ", data.size(), " bytes but width x height = ", grid.width(), " x ",
                                           grid.height(), " = ", cells));
  }
  int bad_bytes = 0;
  for (size_t i = 0; i < data.size(); ++i) {
    const int8_t value = static_cast<int8_t>(data[i]);
    if (value >= -1 && value <= 100) continue;
    if (bad_bytes < kMaxNamedBadBytes) {
      violations.Add(FieldPath(data_path, i),
                     absl::StrCat("is ", static_cast<int>(value), "; values are -1 (unknown) or 0..100"));
    }
    ++bad_bytes;
  }
  if (bad_bytes > kMaxNamedBadBytes) {
    violations.Add(data_path, absl::StrCat(bad_bytes - kMaxNamedBadBytes,
                                           " more bytes outside -1 (unknown) and 0..100"));
  }
  if (violations.total() != before) return std::nullopt;

  OccupancyMessage message;
  message.width = static_cast<int>(grid.width());
  message.height = static_cast<int>(grid.height());
  message.resolution = grid.resolution_m();
  message.origin = FromProto(grid.origin());
  message.data.resize(data.size());
  for (size_t i = 0; i < data.size(); ++i) message.data[i] = static_cast<int8_t>(data[i]);
  return message;
}

absl::StatusOr<OccupancyMessage> FromProto(const relayplan::v1::OccupancyGrid& grid) {
  ViolationCollector violations;
  std::optional<OccupancyMessage> message = FromProto(grid, "", violations);
  if (!message.has_value()) return violations.ToStatus();
  return std::move(*message);
}

relayplan::v1::OccupancyGrid ToProto(const OccupancyMessage& message) {
  relayplan::v1::OccupancyGrid out;
  out.set_width(static_cast<uint32_t>(message.width));
  out.set_height(static_cast<uint32_t>(message.height));
  out.set_resolution_m(message.resolution);
  *out.mutable_origin() = ToProto(message.origin);
  std::string* data = out.mutable_data();
  data->resize(message.data.size());
  for (size_t i = 0; i < message.data.size(); ++i) (*data)[i] = static_cast<char>(message.data[i]);
  return out;
}

std::optional<std::vector<Goal>> FromProto(const google::protobuf::RepeatedPtrField<relayplan::v1::Goal>& goals,
                                           std::string_view path, ViolationCollector& violations) {
  const size_t before = violations.total();
  std::vector<Goal> out;
  out.reserve(goals.size());
  absl::flat_hash_set<std::string> ids;
  for (int i = 0; i < goals.size(); ++i) {
    const relayplan::v1::Goal& goal = goals[i];
    const std::string goal_path = FieldPath(path, static_cast<size_t>(i));
    Goal value;
    value.id = goal.id().empty() ? absl::StrCat(i) : goal.id();
    if (!ids.insert(value.id).second) {
      violations.Add(FieldPath(goal_path, "id"), absl::StrCat("duplicates the id \"", value.id,
                                                              "\" of an earlier goal; ids must be unique"));
    }
    std::optional<Point2> position =
        FromProto(goal.position(), goal.has_position(), FieldPath(goal_path, "position"), violations);
    if (position.has_value()) value.position = *position;
    out.push_back(std::move(value));
  }
  if (violations.total() != before) return std::nullopt;
  return out;
}

relayplan::v1::Goal ToProto(const Goal& goal) {
  relayplan::v1::Goal out;
  out.set_id(goal.id);
  *out.mutable_position() = ToProto(goal.position);
  return out;
}

}  // namespace relayplan::api
