#include "core/grid/scenarios.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>

#include "core/grid/office_map.h"

namespace relayplan {
namespace {

constexpr int kLargeSize = 2000;
constexpr double kLargeResolution = 0.05;
constexpr int kLargeBlockedPercent = 20;
constexpr int kLargeMinObstacle = 4;   // cells (0.2 m)
constexpr int kLargeMaxObstacle = 60;  // cells (3 m)

// Uniform in [0, n) from one raw 64-bit draw (the standard fixes the raw
// output of mt19937_64; this mapping is exact integer arithmetic).
uint64_t UniformIndex(std::mt19937_64& engine, uint64_t n) {
  return static_cast<uint64_t>((static_cast<unsigned __int128>(engine()) * n) >> 64);
}

struct DefaultScenario {
  OccupancyGrid grid;
  Point2 centre;
  Point2 extreme;
};

const DefaultScenario& Default() {
  static const DefaultScenario* const scenario = [] {
    OfficeMap map = GenerateOfficeMap();
    const Cell centre = map.centre_base_station;
    const Cell extreme = map.extreme_base_station;
    OccupancyGrid grid = *OccupancyGrid::Create(std::move(map.message));
    const Point2 centre_point = grid.CellCentre(centre);
    const Point2 extreme_point = grid.CellCentre(extreme);
    return new DefaultScenario{std::move(grid), centre_point, extreme_point};
  }();
  return *scenario;
}

}  // namespace

const OccupancyGrid& DefaultMap() { return Default().grid; }

absl::StatusOr<Point2> DefaultBaseStation(const std::string& name) {
  if (name == "centre") return Default().centre;
  if (name == "extreme") return Default().extreme;
  return absl::InvalidArgumentError("unknown default-map base station '" + name +
                                    "': expected 'centre' or 'extreme'");
}

OccupancyGrid MakeLargeScenarioGrid(uint32_t seed) {
  OccupancyMessage message;
  message.width = kLargeSize;
  message.height = kLargeSize;
  message.resolution = kLargeResolution;
  message.data.assign(static_cast<size_t>(kLargeSize) * kLargeSize, 0);
  const int64_t target = static_cast<int64_t>(message.data.size()) * kLargeBlockedPercent / 100;
  std::mt19937_64 engine(seed);
  auto uniform = [&engine](int low, int high) {
    return low + static_cast<int>(UniformIndex(engine, static_cast<uint64_t>(high - low) + 1));
  };
  int64_t blocked = 0;
  while (blocked < target) {
    const int width = uniform(kLargeMinObstacle, kLargeMaxObstacle);
    const int height = uniform(kLargeMinObstacle, kLargeMaxObstacle);
    const int x0 = uniform(0, kLargeSize - width);
    const int y0 = uniform(0, kLargeSize - height);
    for (int y = y0; y < y0 + height; ++y) {
      int8_t* row = message.data.data() + static_cast<size_t>(y) * kLargeSize;
      for (int x = x0; x < x0 + width; ++x) {
        if (row[x] == 0) {
          row[x] = 100;
          ++blocked;
        }
      }
    }
  }
  return *OccupancyGrid::Create(std::move(message));
}

Point2 NearestFreeToCentre(const OccupancyGrid& grid) {
  // Doubled coordinates: the centre is (width, height), cell (i, j) is at
  // (2i + 1, 2j + 1); distances compare exactly as integers.
  int64_t best = std::numeric_limits<int64_t>::max();
  CellIndex best_index = -1;
  for (int y = 0; y < grid.height(); ++y) {
    const int64_t dy = 2 * int64_t{y} + 1 - grid.height();
    if (dy * dy >= best) continue;
    for (int x = 0; x < grid.width(); ++x) {
      const int64_t dx = 2 * int64_t{x} + 1 - grid.width();
      const int64_t d = dx * dx + dy * dy;
      if (d < best && grid.IsFree(x, y)) {
        best = d;
        best_index = grid.Index(x, y);
      }
    }
  }
  if (best_index < 0) {
    return grid.CellCentre(Cell{grid.width() / 2, grid.height() / 2});
  }
  return grid.CellCentre(best_index);
}

Point2 NearestFreeToCentreOfLargestComponent(const OccupancyGrid& grid) {
  std::vector<uint8_t> seen(static_cast<size_t>(grid.cell_count()), 0);
  std::vector<CellIndex> largest;
  for (CellIndex c = 0; c < grid.cell_count(); ++c) {
    if (grid.IsBlocked(c) || seen[static_cast<size_t>(c)] != 0) continue;
    std::vector<CellIndex> component = ReachableFreeCells(grid, grid.CellCentre(c));
    for (const CellIndex i : component) seen[static_cast<size_t>(i)] = 1;
    if (component.size() > largest.size()) largest = std::move(component);
  }
  OccupancyMessage only_largest = grid.message();  // same geometry, the rest blocked
  std::fill(only_largest.data.begin(), only_largest.data.end(), int8_t{100});
  for (const CellIndex i : largest) only_largest.data[static_cast<size_t>(i)] = 0;
  return NearestFreeToCentre(*OccupancyGrid::Create(std::move(only_largest)));
}

std::vector<CellIndex> ReachableFreeCells(const OccupancyGrid& grid, const Point2& from) {
  const std::optional<Cell> start = grid.WorldToCell(from);
  if (!start.has_value() || grid.IsBlocked(start->x, start->y)) return {};
  const int width = grid.width();
  const int height = grid.height();
  std::vector<uint8_t> seen(static_cast<size_t>(grid.cell_count()), 0);
  std::vector<CellIndex> queue;
  const CellIndex first = grid.Index(*start);
  seen[first] = 1;
  queue.push_back(first);
  for (size_t head = 0; head < queue.size(); ++head) {
    const CellIndex index = queue[head];
    const int x = index % width;
    const int y = index / width;
    auto visit = [&](CellIndex next) {
      if (!seen[next] && grid.IsFree(next)) {
        seen[next] = 1;
        queue.push_back(next);
      }
    };
    if (x > 0) visit(index - 1);
    if (x + 1 < width) visit(index + 1);
    if (y > 0) visit(index - width);
    if (y + 1 < height) visit(index + width);
  }
  std::vector<CellIndex> cells;
  cells.reserve(queue.size());
  for (CellIndex i = 0; i < grid.cell_count(); ++i) {
    if (seen[i]) cells.push_back(i);
  }
  return cells;
}

std::vector<Point2> RandomReachableGoals(const OccupancyGrid& grid, const Point2& base_station, int count,
                                         uint64_t seed) {
  if (count <= 0) return {};
  const std::vector<CellIndex> cells = ReachableFreeCells(grid, base_station);
  if (cells.empty()) return {};
  std::mt19937_64 engine(seed);
  std::vector<Point2> goals;
  goals.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    goals.push_back(grid.CellCentre(cells[UniformIndex(engine, cells.size())]));
  }
  return goals;
}

}  // namespace relayplan
