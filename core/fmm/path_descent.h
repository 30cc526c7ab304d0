// Descent of a Fast Marching field to its source: the paths robots drive
// (DESIGN.md "Motion").
//
// Algorithm: discrete steepest descent over the 8 neighbours. From the start
// cell, step to the neighbour with the largest slope (T(c) − T(n)) / |c − n|
// among those with a strictly smaller value, where a diagonal step is allowed
// only when both cells beside it are passable (no corner cutting). Ties go to
// the first neighbour in the order W, E, S, N, SW, SE, NW, NE. The
// 4-neighbour upwind scheme gives every reached cell other than a source a
// 4-neighbour with a strictly smaller value, so the descent always moves,
// strictly decreases T, and ends at a source cell (T = 0) in at most
// (reached cells) steps.
//
// The result obeys DESIGN.md's path rule: consecutive points are cell centres
// (metres, map frame) of the same or 8-adjacent free cells, a diagonal step has
// both side cells free, and the last point is the source cell's centre.
//
// Complexity: O(path cells). Thread safety: pure given a FastMarcher not being
// marched concurrently.
#ifndef RELAYPLAN_CORE_FMM_PATH_DESCENT_H_
#define RELAYPLAN_CORE_FMM_PATH_DESCENT_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/fmm/fast_marching.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

namespace descent_internal {
// The descent's steps in tie order (see the file comment).
struct Step {
  int dx, dy;
  float length;  // cells
};
inline constexpr float kDiagonal = 1.41421356f;
inline constexpr Step kSteps[8] = {{-1, 0, 1.0f},      {1, 0, 1.0f},       {0, -1, 1.0f},
                                   {0, 1, 1.0f},       {-1, -1, kDiagonal}, {1, -1, kDiagonal},
                                   {-1, 1, kDiagonal}, {1, 1, kDiagonal}};
// DescentMap codes: 1 + the step's index, or these.
inline constexpr uint8_t kSourceCode = 0;      // value 0: the descent ends here
inline constexpr uint8_t kStuckCode = 14;      // no lower neighbour (a broken invariant)
inline constexpr uint8_t kUncoveredCode = 15;  // blocked, unreachable or not frozen
}  // namespace descent_internal

struct GridPath {
  std::vector<CellIndex> cells;  // start first, the source last
  std::vector<Point2> points;    // the cells' centres, metres
  double length_m = 0.0;         // polyline length, metres
};

// Descends `field` from `start` to the field's source (see the file comment).
// Status codes:
// - InvalidArgument: `start` is outside the map, or the field was made for a
//   grid of another size;
// - FailedPrecondition: `start` is not frozen yet in a partial field (call
//   field.EnsureFrozen({start}) first);
// - NotFound: `start` is blocked or not connected to the source (its value is
//   +infinity);
// - Internal: the descent did not reach the source (a broken invariant).
[[nodiscard]] absl::StatusOr<GridPath> DescendPath(const OccupancyGrid& grid, const FastMarcher& field,
                                                   CellIndex start);

// The descent of one field, precomputed: per cell, the step DescendPath takes
// from it (4 bits a cell: width * height / 2 bytes, an eighth of the field's
// values). Descending it gives exactly DescendPath's path, so a caller can
// keep this instead of the field once the field is marched (the travel table
// keeps one per anchor). Cells not frozen when it was made are not covered;
// a descent from a covered cell only visits covered cells (values decrease).
// Immutable and thread-safe.
class DescentMap {
 public:
  // The steps of every frozen cell of `field`. Thread safety: as DescendPath.
  [[nodiscard]] static DescentMap Build(const FastMarcher& field);

  int width() const { return width_; }
  int height() const { return height_; }
  int64_t bytes() const { return static_cast<int64_t>(codes_.capacity()); }

  // DescendPath's path from `start`. InvalidArgument when the map has another
  // size or `start` is outside it; NotFound when `start` is blocked,
  // unreachable or was not frozen when the map was made; Internal when the
  // steps do not reach the source (a broken invariant).
  [[nodiscard]] absl::StatusOr<GridPath> DescendFrom(const OccupancyGrid& grid, CellIndex start) const;

 private:
  DescentMap() = default;
  uint8_t Code(CellIndex cell) const { return (codes_[static_cast<size_t>(cell) >> 1] >> ((cell & 1) * 4)) & 0xf; }
  int width_ = 0;
  int height_ = 0;
  std::vector<uint8_t> codes_;
};

// The descents of one field from a given set of start cells only (the
// travel table's points), precomputed: the union of their paths is a tree
// rooted at the source, stored as segments of 4-bit steps. A path that runs
// into a cell an earlier path visited continues along that path, so each
// tree cell is stored once, whatever the number of starts. Descending it gives
// exactly DescendPath's (and DescentMap's) path from each start.
//
// Size: half a byte per tree cell plus 24 bytes per segment and 12 per start
// (large scenario, 5 700 points on 2000 x 2000: about 0.2 MB a tree, against
// 2 MB for a DescentMap). Building costs 8 neighbour reads per tree cell
// instead of per reached cell; the build follows several descents at once,
// one step of each in turn, and picks each step without branching on the
// values, so that the descents' reads and steps overlap instead of waiting
// for each other. Immutable and thread-safe.
class DescentTree {
 public:
  // An empty tree (covers no start).
  DescentTree() = default;

  // The tree of the descents of `field` from `starts` (row-major cells, any
  // order, repeats allowed). `scratch`, when given, is width*height zeros on
  // entry and is left so, on failure too (it saves allocating that much per
  // build). Which segment holds which part of the union depends on how the
  // descents were interleaved; the paths and tree_cells() do not.
  // InvalidArgument when a start is outside the map or `scratch` has another
  // size; FailedPrecondition when a start is not frozen yet; Internal when a
  // descent does not reach the source (a broken invariant).
  // Thread safety: as DescendPath.
  [[nodiscard]] static absl::StatusOr<DescentTree> Build(const FastMarcher& field,
                                                         absl::Span<const CellIndex> starts,
                                                         std::vector<int32_t>* scratch = nullptr);

  int width() const { return width_; }
  int height() const { return height_; }
  // Cells on the tree (each start and every cell its descent visits, once).
  int64_t tree_cells() const { return tree_cells_; }
  // Heap bytes held.
  int64_t bytes() const;

  // DescendPath's path from `start`. InvalidArgument when the map has another
  // size or `start` is outside it; NotFound when `start` was not one of the
  // starts, or is blocked or unreachable; Internal when the steps do not
  // reach the source (a broken invariant).
  [[nodiscard]] absl::StatusOr<GridPath> DescendFrom(const OccupancyGrid& grid, CellIndex start) const;

 private:
  struct Segment {
    int64_t first_code = 0;     // index of its first step in codes_
    int32_t steps = 0;          // steps stored (cells after the first)
    int32_t next_segment = -1;  // the segment its last cell lies on; -1: the last cell is the source
    int32_t next_offset = 0;    // that cell's offset (steps from the start) on next_segment
  };
  struct Location {
    int32_t segment = -1;  // -1: not covered (blocked or unreachable)
    int32_t offset = 0;
  };
  uint8_t Code(int64_t index) const { return (codes_[static_cast<size_t>(index >> 1)] >> ((index & 1) * 4)) & 0xf; }
  int width_ = 0;
  int height_ = 0;
  int64_t tree_cells_ = 0;
  std::vector<CellIndex> starts_;     // ascending, unique
  std::vector<Location> locations_;   // per start
  std::vector<Segment> segments_;
  std::vector<uint8_t> codes_;        // 4-bit steps (descent_internal codes), two a byte
};

// Length of a polyline, metres (0 for fewer than two points).
[[nodiscard]] double PathLength(absl::Span<const Point2> points);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_FMM_PATH_DESCENT_H_
