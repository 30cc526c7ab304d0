// OccupancyGrid: the map the planner works on.
//
// It holds exactly what ROS's map_server would publish (nav_msgs/OccupancyGrid:
// int8 values, -1 unknown, 0–100 occupancy, with width, height, resolution and
// origin x, y, yaw) and the planner's free/blocked view derived from it by
// DESIGN.md's single rule: a cell is blocked if its value is unknown (-1) or
// >= 65, free otherwise; with `BlockingRule::kUnknownIsFree` unknown cells are
// free instead.
//
// Coordinates (DESIGN.md "Coordinates"): cell (i, j) covers
// [ox + i·r, ox + (i+1)·r) × [oy + j·r, oy + (j+1)·r) in the grid frame; a
// non-zero origin yaw rotates the grid frame about the origin, and world↔cell
// conversions apply that rotation. Row 0 is at the origin.
//
// The digest is DESIGN.md's (core/grid/grid_digest.h, the one
// implementation): SHA-256 over "relayplan-grid-v1", width and height (uint32
// LE), resolution, origin x, y, yaw (float64 LE), then the int8 values row by
// row, written as 64 lowercase hex digits. It does not include the blocking
// rule (caches key on both).
//
// Thread safety: immutable after construction; all const members are safe.
#ifndef RELAYPLAN_CORE_GRID_OCCUPANCY_GRID_H_
#define RELAYPLAN_CORE_GRID_OCCUPANCY_GRID_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/geometry.h"

namespace relayplan {

// The origin of the map: the world pose of the corner of cell (0, 0),
// metres and radians.
struct MapOrigin {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  friend bool operator==(const MapOrigin&, const MapOrigin&) = default;
};

// What map_server publishes: row-major int8 values, row 0 at the origin.
struct OccupancyMessage {
  int width = 0;
  int height = 0;
  double resolution = 0.0;  // metres per cell
  MapOrigin origin;
  std::vector<int8_t> data;  // width * height values, -1 or 0..100
};

enum class BlockingRule : uint8_t {
  kUnknownIsBlocked = 0,  // the default: -1 and >= 65 are blocked
  kUnknownIsFree = 1,     // only >= 65 is blocked
};

// Occupancy value at or above which a cell is blocked.
inline constexpr int kOccupiedThreshold = 65;
// Upper bound on width * height accepted by Create (2^28 cells, 256 MiB of
// int8); callers (the server) apply their own, smaller limits.
inline constexpr int64_t kMaxGridCells = int64_t{1} << 28;

class OccupancyGrid {
 public:
  // Validates and builds a grid. InvalidArgument (naming the field) when:
  // width or height < 1, width*height > kMaxGridCells, data size !=
  // width*height, resolution not finite or <= 0, origin not finite, or a value
  // outside {-1, 0..100}.
  [[nodiscard]] static absl::StatusOr<OccupancyGrid> Create(
      OccupancyMessage message, BlockingRule rule = BlockingRule::kUnknownIsBlocked);
  // The same checks, with the digest the caller has already computed over the
  // same content (e.g. ComputeGridDigest on the wire message the grid came
  // from, for the map cache lookup), so a grid is hashed once. Precondition:
  // digest == GridDigest(message); it is not recomputed.
  [[nodiscard]] static absl::StatusOr<OccupancyGrid> CreateWithDigest(
      OccupancyMessage message, std::string digest, BlockingRule rule = BlockingRule::kUnknownIsBlocked);

  int width() const { return message_->width; }
  int height() const { return message_->height; }
  int cell_count() const { return message_->width * message_->height; }
  double resolution() const { return message_->resolution; }
  const MapOrigin& origin() const { return message_->origin; }
  BlockingRule blocking_rule() const { return rule_; }
  const OccupancyMessage& message() const { return *message_; }
  // 64 lowercase hex digits (see the file comment).
  const std::string& digest() const { return *digest_; }

  bool InBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width() && y < height(); }
  CellIndex Index(int x, int y) const { return y * width() + x; }
  CellIndex Index(const Cell& c) const { return Index(c.x, c.y); }
  Cell CellOf(CellIndex index) const { return Cell{index % width(), index / width()}; }

  // Precondition: the cell is in bounds.
  bool IsBlocked(CellIndex index) const { return blocked_[index] != 0; }
  bool IsBlocked(int x, int y) const { return blocked_[Index(x, y)] != 0; }
  bool IsFree(CellIndex index) const { return blocked_[index] == 0; }
  bool IsFree(int x, int y) const { return blocked_[Index(x, y)] == 0; }
  // One byte per cell, 1 = blocked, row-major.
  const std::vector<uint8_t>& blocked_mask() const { return blocked_; }

  int free_cells() const { return free_cells_; }
  int blocked_cells() const { return blocked_cells_; }  // blocked and not unknown
  int unknown_cells() const { return unknown_cells_; }

  // The cell containing a world position (metres), or nullopt when outside
  // the map or not finite.
  std::optional<Cell> WorldToCell(const Point2& world) const;
  // The world position (metres) of a cell's centre.
  Point2 CellCentre(const Cell& cell) const;
  Point2 CellCentre(CellIndex index) const { return CellCentre(CellOf(index)); }

  // The same map with the other blocking rule (shares the message).
  OccupancyGrid WithBlockingRule(BlockingRule rule) const;

 private:
  // Create's checks (InvalidArgument naming the field).
  static absl::Status Check(const OccupancyMessage& message);
  OccupancyGrid(std::shared_ptr<const OccupancyMessage> message, BlockingRule rule,
                std::shared_ptr<const std::string> digest);

  std::shared_ptr<const OccupancyMessage> message_;
  BlockingRule rule_;
  std::shared_ptr<const std::string> digest_;
  std::vector<uint8_t> blocked_;
  int free_cells_ = 0;
  int blocked_cells_ = 0;
  int unknown_cells_ = 0;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
};

// The digest of DESIGN.md over a message's fields (no validation; GridDigestOf
// in core/grid/grid_digest.h).
[[nodiscard]] std::string GridDigest(const OccupancyMessage& message);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_GRID_OCCUPANCY_GRID_H_
