// Plain value types shared by every stage: positions in metres and cell
// coordinates on a grid.
#ifndef RELAYPLAN_CORE_COMMON_GEOMETRY_H_
#define RELAYPLAN_CORE_COMMON_GEOMETRY_H_

#include <cmath>
#include <cstdint>

namespace relayplan {

// A position in the map frame, metres.
struct Point2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Point2&, const Point2&) = default;
};

inline double Distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// A cell of a grid: column `x` (0 … width-1) and row `y` (0 … height-1).
// Row 0 is at the map origin (the bottom of an image file).
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

// Row-major linear index of a cell: y * width + x.
using CellIndex = int32_t;

inline bool IsFinite(const Point2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_GEOMETRY_H_
