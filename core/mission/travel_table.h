// The travel table: geodesic distances between the places a mission's robots
// stand, read from one march per anchor instead of fields kept for the whole
// mission.
//
// A relay tree's anchors are the BS and every cluster's x_mc; its points are
// the anchors, every relay position (chain cell) and every served goal's
// cell. After their first moves robots only ever stand on points, and every
// target of a trip is a point, so the executor (executor.h) costs every trip
// from this table, and the cluster costs (CD, CMD, CWD) are entries of it.
// Each anchor's uniform-speed field (fast_marching.h; values in metres) is
// marched once until every point is frozen and may then leave the cache: the
// table keeps anchors × points floats and, per anchor, the field's descent
// map (path_descent.h, 4 bits a cell), which gives the path from any point
// to the anchor exactly as the field would. The large scenario: 165 × 5 700
// floats (4 MB) and 165 × 2 MB of descents, instead of 165 complete 16 MB
// fields.
//
// Distance(a, p) is the anchor's field at the point: the first-order FMM
// distance from a to p (+infinity when p is not reachable from a), exactly
// the value a complete field of a would hold there. It is not symmetric in
// general (FMM distances from a and from p differ by rounding and
// discretisation), so callers say which end is the field's source.
//
// Thread safety: an immutable value once built.
#ifndef RELAYPLAN_CORE_MISSION_TRAVEL_TABLE_H_
#define RELAYPLAN_CORE_MISSION_TRAVEL_TABLE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/common/stop_condition.h"
#include "core/fmm/field_cache.h"
#include "core/fmm/path_descent.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

class TravelTable {
 public:
  TravelTable() = default;

  // The tree's anchors / points as cells, ascending and unique.
  static std::vector<CellIndex> AnchorsOf(const RelayTree& tree);
  static std::vector<CellIndex> PointsOf(const RelayTree& tree);

  const std::string& map_digest() const { return map_digest_; }
  absl::Span<const CellIndex> anchors() const { return anchors_; }
  absl::Span<const CellIndex> points() const { return points_; }
  bool IsAnchor(CellIndex cell) const { return anchor_row_.contains(cell); }
  bool IsPoint(CellIndex cell) const { return point_column_.contains(cell); }
  // True when the table was made for `tree` (same map, anchors and points).
  bool Fits(const RelayTree& tree) const;

  // Metres from `anchor` to `point` along the anchor's field.
  // Preconditions: IsAnchor(anchor) and IsPoint(point).
  float Distance(CellIndex anchor, CellIndex point) const {
    return distance_[static_cast<size_t>(anchor_row_.at(anchor)) * points_.size() + point_column_.at(point)];
  }

  // The descent of `anchor`'s field: DescendFrom(grid, point) is the path
  // from a point to the anchor. Precondition: IsAnchor(anchor).
  const DescentMap& Descent(CellIndex anchor) const { return *descents_[anchor_row_.at(anchor)]; }

  // Heap bytes held (the matrix, the descents and the two indices).
  int64_t bytes() const;

 private:
  friend absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree,
                                                        FieldCache& cache, int threads, const StopCondition& stop);
  std::string map_digest_;
  std::vector<CellIndex> anchors_;
  std::vector<CellIndex> points_;
  absl::flat_hash_map<CellIndex, int> anchor_row_;
  absl::flat_hash_map<CellIndex, int> point_column_;
  std::vector<float> distance_;  // anchors × points, row-major
  std::vector<std::shared_ptr<const DescentMap>> descents_;  // per anchor row
};

// Builds the table of `tree` from the uniform fields of `cache` (each
// anchor's field marched until every point is frozen; cached fields are
// reused), on `threads` threads (at least 1).
// InvalidArgument when the tree was made for another map or a cell is
// outside it or blocked; DeadlineExceeded / Cancelled from `stop`.
[[nodiscard]] absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree,
                                                             FieldCache& cache, int threads,
                                                             const StopCondition& stop = StopCondition());

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_TRAVEL_TABLE_H_
