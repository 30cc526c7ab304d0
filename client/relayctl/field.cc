// relayctl field: one Fast Marching field from a point of the map (local only).
// Its repeated timing is a Google Benchmark now: tests/benchmark/fmm
// (BM_FastMarching_DefaultMap, BM_FastMarching_DefaultMapClearance,
// BM_ClearanceDomain_DefaultMap).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/cli_inputs.h"
#include "client/picture.h"
#include "client/progress.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "core/common/status_macros.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/obstacle_distance.h"
#include "relayplan/v1/map_info.pb.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;
using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The speed domain of the field: uniform, or (clearance) the distance to the
// obstacles.
absl::StatusOr<std::shared_ptr<const SpeedGrid>> FieldDomain(const OccupancyGrid& grid, bool clearance) {
  if (!clearance) return std::shared_ptr<const SpeedGrid>(SpeedGrid::Uniform(grid));
  RELAYPLAN_ASSIGN_OR_RETURN(auto speed, ClearanceSpeed(grid));
  RELAYPLAN_ASSIGN_OR_RETURN(auto domain, SpeedGrid::WithSpeed(grid, speed));
  return std::shared_ptr<const SpeedGrid>(std::move(domain));
}

absl::Status RunField(const CliFlags& flags) {
  RELAYPLAN_ASSIGN_OR_RETURN(const LoadedMap map, LoadMapFromFlags(flags));
  RELAYPLAN_ASSIGN_OR_RETURN(const std::optional<v1::Point2> from, flags.Point("from"));
  if (!from.has_value()) return absl::InvalidArgumentError("--from: required (X,Y in metres)");
  const OccupancyGrid& grid = map.grid();
  const Point2 point{from->x(), from->y()};
  const std::optional<Cell> cell = grid.WorldToCell(point);
  if (!cell.has_value()) {
    return absl::InvalidArgumentError(absl::StrFormat("--from: (%g, %g) is outside the map", point.x, point.y));
  }
  if (grid.IsBlocked(cell->x, cell->y)) {
    return absl::InvalidArgumentError(absl::StrFormat("--from: (%g, %g) is on a blocked cell", point.x, point.y));
  }
  const CellIndex source = grid.Index(*cell);
  const bool clearance = flags.Bool("clearance");

  Progress progress("field", !flags.Bool("quiet"));
  progress.SetStage(clearance ? "obstacle distance and clearance speed" : "uniform speed");
  const Clock::time_point domain_start = Clock::now();
  RELAYPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<const SpeedGrid> domain, FieldDomain(grid, clearance));
  const double domain_ms = MillisecondsSince(domain_start);
  progress.SetStage("solve");
  const Clock::time_point solve_start = Clock::now();
  RELAYPLAN_ASSIGN_OR_RETURN(FastMarcher marcher, FastMarcher::Create(domain, {&source, 1}));
  RELAYPLAN_RETURN_IF_ERROR(marcher.Complete());
  const double solve_ms = MillisecondsSince(solve_start);
  const std::vector<float> values = marcher.FrozenValues();
  progress.Stop();

  int reached = 0;
  double max_value = 0.0;
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    ++reached;
    max_value = std::max(max_value, static_cast<double>(v));
  }
  const Point2 centre = grid.CellCentre(*cell);

  v1::FieldInfo info;
  info.mutable_source()->set_x(centre.x);
  info.mutable_source()->set_y(centre.y);
  *info.mutable_requested() = *from;
  info.mutable_source_cell()->set_x(cell->x);
  info.mutable_source_cell()->set_y(cell->y);
  info.set_speed(clearance ? "clearance" : "uniform");
  info.set_units(clearance ? "dimensionless (metres per metre of clearance)" : "m");
  info.set_reached_cells(reached);
  info.set_free_cells(grid.free_cells());
  info.set_max_distance_m(max_value);
  info.set_solve_ms_median(solve_ms);
  info.set_domain_ms(domain_ms);
  info.set_digest(grid.digest());

  absl::Status heat = absl::OkStatus();
  RELAYPLAN_RETURN_IF_ERROR(WritePictures(flags, map, [&](Scene& scene) {
    heat = AddFieldHeat(scene, values, info.source());
    scene.title = absl::StrFormat("%s field from (%.2f, %.2f): %d cells reached, max %.2f%s",
                                  clearance ? "clearance" : "distance", centre.x, centre.y, reached, max_value,
                                  clearance ? "" : " m");
  }));
  RELAYPLAN_RETURN_IF_ERROR(heat);

  const std::string summary =
      absl::StrFormat("field: %s speed from (%.2f, %.2f) m (cell %d, %d) on %s\n", info.speed(), centre.x, centre.y,
                      cell->x, cell->y, map.source) +
      absl::StrFormat("reached %d of %d free cells, max %s %.3f%s\n", reached, grid.free_cells(),
                      clearance ? "value" : "distance", max_value, clearance ? "" : " m") +
      absl::StrFormat("solve: %.3f ms, uncached (domain %.3f ms)\n", solve_ms, domain_ms);
  return PrintResponse(flags, info, summary);
}

}  // namespace

Command FieldCommand() {
  return {{"field"},
          Union({kMapFlags}, {"from", "clearance", "png", "svg"}),
          "relayctl field (map flags) --from X,Y [--clearance] [--png FILE] [--svg FILE] [--json]\n"
          "  one Fast Marching field from X,Y (metres); --clearance: speed = distance to obstacles (the\n"
          "  Voronoi-path field); --png: heat map (local only)\n",
          RunField};
}

}  // namespace relayplan::client
