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
// marched once until every point is frozen and then dropped: the table keeps
// anchors × points floats and, per anchor, the field's descent tree from the
// points (path_descent.h: the union of their paths, 4 bits a tree cell),
// which gives the path from any point to the anchor exactly as the field
// would. The large scenario: 165 × 5 700 floats (4 MB) and 165 trees of
// about 0.2 MB, instead of 165 complete 16 MB fields.
//
// The marches use the cache's fields when the cache can hold every anchor's
// field at once (a small map: a warm request reuses them); otherwise each
// march is private to the build and freed as soon as its row and tree are
// read, since a least-recently-used cache that cannot hold them all would
// only evict everything else to keep none of them. Either way the values are
// the same (a partial field's frozen values equal a complete one's).
//
// Memory: what the build holds at once — the matrix, the trees, the marches
// in flight (one per thread) and a scratch of 4 bytes a cell per thread — is
// counted against TravelTableOptions::max_bytes; a table that cannot fit is
// refused before any march (the matrix, marches and scratch are known up
// front) or as soon as the trees built so far pass the bound.
//
// Distance(a, p) is the anchor's field at the point: the first-order FMM
// distance from a to p (+infinity when p is not reachable from a), exactly
// the value a complete field of a would hold there. It is not symmetric in
// general (FMM distances from a and from p differ by rounding and
// discretisation), so callers say which end is the field's source.
//
// Thread safety: an immutable value once built.
#ifndef RELAYPLAN_CORE_TRAVEL_TRAVEL_TABLE_H_
#define RELAYPLAN_CORE_TRAVEL_TRAVEL_TABLE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/common/memory_budget.h"
#include "core/common/stop_condition.h"
#include "core/common/thread_pool.h"
#include "core/fmm/field_cache.h"
#include "core/fmm/path_descent.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

struct TravelTableOptions {
  // Marches run on up to this many threads (at least 1): the caller's and
  // helpers from `pool`; with no pool, on the caller's only.
  int threads = 1;
  ThreadPool* pool = nullptr;  // not owned; outlives the call
  // Upper bound, in bytes, on what the build holds at once (see the file
  // comment); 0: no bound.
  int64_t max_bytes = 0;
};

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

  // The descent of `anchor`'s field from the points: DescendFrom(grid,
  // point) is the path from a point to the anchor (NotFound for a cell that
  // is not a point). Precondition: IsAnchor(anchor).
  const DescentTree& Descent(CellIndex anchor) const { return descents_[anchor_row_.at(anchor)]; }

  // Heap bytes held (the matrix, the descents and the two indices).
  int64_t bytes() const;

 private:
  friend absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree,
                                                        FieldCache& cache, const TravelTableOptions& options,
                                                        const StopCondition& stop);
  std::string map_digest_;
  std::vector<CellIndex> anchors_;
  std::vector<CellIndex> points_;
  absl::flat_hash_map<CellIndex, int> anchor_row_;
  absl::flat_hash_map<CellIndex, int> point_column_;
  std::vector<float> distance_;  // anchors × points, row-major
  std::vector<DescentTree> descents_;  // per anchor row
};

// The bytes a table of `anchors` × `points` on `grid` holds before its trees
// (the matrix and indices, and per thread a march and the scratch): the part
// ComputeTravelTable checks against the bound before it marches.
[[nodiscard]] int64_t TravelTableFixedBytes(const OccupancyGrid& grid, int64_t anchors, int64_t points,
                                            const TravelTableOptions& options);

// Builds the table of `tree` (each anchor's uniform field marched until
// every point is frozen; the cache's fields when it can hold them all, see
// the file comment).
// InvalidArgument when the tree was made for another map or a cell is
// outside it or blocked, and also (message "request_memory_bytes: …",
// MemoryBudgetOf of memory_budget.h gives the numbers) when the table does
// not fit options.max_bytes; DeadlineExceeded / Cancelled from `stop`.
[[nodiscard]] absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree,
                                                             FieldCache& cache, const TravelTableOptions& options,
                                                             const StopCondition& stop = StopCondition());
// The same with no memory bound, on `threads` threads (a pool of threads - 1
// workers for this call; callers planning repeatedly pass their pool instead).
[[nodiscard]] absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree,
                                                             FieldCache& cache, int threads,
                                                             const StopCondition& stop = StopCondition());

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_TRAVEL_TRAVEL_TABLE_H_
