// FromProto/ToProto between the wire messages of relayplan/v1/grid.proto and
// relay_tree.proto's Goal, and the core values (core/grid, core/common).
//
// The validating FromProto overloads add one FieldViolation per problem under
// `path` (the field path of the message in its request, e.g. "map.grid") and
// return nullopt when there was any; the single-argument StatusOr forms use
// an empty path and return the collector's InvalidArgument.
//
// Units: metres and radians throughout; resolution in metres per cell.
// Thread safety: free functions on values.
#ifndef RELAYPLAN_PROTO_API_GRID_CONVERSION_H_
#define RELAYPLAN_PROTO_API_GRID_CONVERSION_H_

#include <optional>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/geometry.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"
#include "google/protobuf/repeated_field.h"
#include "proto/api/field_violations.h"
#include "relayplan/v1/grid.pb.h"
#include "relayplan/v1/relay_tree.pb.h"

namespace relayplan::api {

// Points and origins, unchecked.
[[nodiscard]] Point2 FromProto(const relayplan::v1::Point2& point);
[[nodiscard]] relayplan::v1::Point2 ToProto(const Point2& point);
[[nodiscard]] MapOrigin FromProto(const relayplan::v1::MapOrigin& origin);
[[nodiscard]] relayplan::v1::MapOrigin ToProto(const MapOrigin& origin);
[[nodiscard]] Cell FromProto(const relayplan::v1::GridCell& cell);
[[nodiscard]] relayplan::v1::GridCell ToProto(const Cell& cell);

// A point whose x and y must be finite; `present` says whether the field was
// set (an unset required point is a violation "is required").
[[nodiscard]] std::optional<Point2> FromProto(const relayplan::v1::Point2& point, bool present,
                                              std::string_view path, ViolationCollector& violations);

// The grid: width and height >= 1, width x height <= kMaxGridCells, data of
// exactly width x height bytes each -1 (0xff) or 0..100 (the first few bad
// bytes are named, e.g. "map.grid.data[17]"), resolution_m finite and > 0,
// origin finite (a missing origin is (0, 0, 0)).
[[nodiscard]] std::optional<OccupancyMessage> FromProto(const relayplan::v1::OccupancyGrid& grid,
                                                        std::string_view path, ViolationCollector& violations);
[[nodiscard]] absl::StatusOr<OccupancyMessage> FromProto(const relayplan::v1::OccupancyGrid& grid);
[[nodiscard]] relayplan::v1::OccupancyGrid ToProto(const OccupancyMessage& message);

// Goals: each position set and finite; ids unique, an empty id becoming the
// goal's index in decimal. `path` is the repeated field ("goals").
[[nodiscard]] std::optional<std::vector<Goal>> FromProto(
    const google::protobuf::RepeatedPtrField<relayplan::v1::Goal>& goals, std::string_view path,
    ViolationCollector& violations);
[[nodiscard]] relayplan::v1::Goal ToProto(const Goal& goal);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_GRID_CONVERSION_H_
