// relayctl field: one Fast Marching field from a point of the map (local only).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli_inputs.h"
#include "client/picture.h"
#include "client/progress.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/obstacle_distance.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;
using Clock = std::chrono::steady_clock;

constexpr int64_t kMaxRepeat = 1000;

absl::Status RunField(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  auto from = flags.Point("from");
  if (!from.ok()) return from.status();
  if (!from->has_value()) return absl::InvalidArgumentError("--from: required (X,Y in metres)");
  auto repeat = flags.Int("repeat");
  if (!repeat.ok()) return repeat.status();
  const int64_t repeats = repeat->value_or(1);
  if (repeats < 1 || repeats > kMaxRepeat) {
    return absl::InvalidArgumentError(absl::StrCat("--repeat: must be 1 .. ", kMaxRepeat));
  }
  const OccupancyGrid& grid = map->grid();
  const Point2 point{(*from)->x(), (*from)->y()};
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
  std::shared_ptr<const SpeedGrid> domain;
  if (clearance) {
    auto speed = ClearanceSpeed(grid);
    if (!speed.ok()) return speed.status();
    auto with_speed = SpeedGrid::WithSpeed(grid, *speed);
    if (!with_speed.ok()) return with_speed.status();
    domain = *std::move(with_speed);
  } else {
    domain = SpeedGrid::Uniform(grid);
  }
  const double domain_ms = std::chrono::duration<double, std::milli>(Clock::now() - domain_start).count();
  std::vector<double> solve_ms;
  std::vector<float> values;
  for (int64_t k = 0; k < repeats; ++k) {
    progress.SetStage(absl::StrCat("solve ", k + 1, " of ", repeats));
    const Clock::time_point start = Clock::now();
    auto marcher = FastMarcher::Create(domain, {&source, 1});
    if (!marcher.ok()) return marcher.status();
    if (absl::Status status = marcher->Complete(); !status.ok()) return status;
    solve_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (k + 1 == repeats) values = marcher->FrozenValues();
  }
  progress.Stop();
  std::vector<double> sorted = solve_ms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.size() % 2 == 1 ? sorted[sorted.size() / 2]
                                                : (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]) / 2.0;
  int64_t reached = 0;
  double max_value = 0.0;
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    ++reached;
    max_value = std::max(max_value, static_cast<double>(v));
  }
  const Point2 centre = grid.CellCentre(*cell);

  if (flags.Has("png") || flags.Has("svg")) {
    v1::Point2 source_point;
    source_point.set_x(centre.x);
    source_point.set_y(centre.y);
    absl::Status heat = absl::OkStatus();
    if (absl::Status status = WritePictures(flags, *map,
                                            [&](Scene& scene) {
                                              heat = AddFieldHeat(scene, values, source_point);
                                              scene.title = absl::StrFormat(
                                                  "%s field from (%.2f, %.2f): %lld cells reached, max %.2f%s",
                                                  clearance ? "clearance" : "distance", centre.x, centre.y,
                                                  static_cast<long long>(reached), max_value, clearance ? "" : " m");
                                            });
        !status.ok()) {
      return status;
    }
    if (!heat.ok()) return heat;
  }

  if (flags.Bool("json")) {
    std::cout << "{\n"
              << "  \"source\": {\"x\": " << JsonNumber(centre.x) << ", \"y\": " << JsonNumber(centre.y) << "},\n"
              << "  \"requested\": {\"x\": " << JsonNumber(point.x) << ", \"y\": " << JsonNumber(point.y) << "},\n"
              << "  \"source_cell\": {\"x\": " << cell->x << ", \"y\": " << cell->y << "},\n"
              << "  \"speed\": " << JsonString(clearance ? "clearance" : "uniform") << ",\n"
              << "  \"units\": " << JsonString(clearance ? "dimensionless (metres per metre of clearance)" : "m")
              << ",\n"
              << "  \"reached_cells\": " << reached << ",\n"
              << "  \"free_cells\": " << grid.free_cells() << ",\n"
              << "  \"max_distance_m\": " << JsonNumber(max_value) << ",\n"
              << "  \"repeat\": " << repeats << ",\n"
              << "  \"solve_ms_median\": " << JsonNumber(median) << ",\n"
              << "  \"solve_ms_min\": " << JsonNumber(sorted.front()) << ",\n"
              << "  \"domain_ms\": " << JsonNumber(domain_ms) << ",\n"
              << "  \"digest\": " << JsonString(grid.digest()) << "\n"
              << "}\n";
  } else {
    std::cout << absl::StrFormat("field: %s speed from (%.2f, %.2f) m (cell %d, %d) on %s\n",
                                 clearance ? "clearance" : "uniform", centre.x, centre.y, cell->x, cell->y,
                                 map->source)
              << absl::StrFormat("reached %lld of %d free cells, max %s %.3f%s\n", static_cast<long long>(reached),
                                 grid.free_cells(), clearance ? "value" : "distance", max_value,
                                 clearance ? "" : " m")
              << absl::StrFormat("solve: median %.3f ms, min %.3f ms over %lld uncached solve%s (domain %.3f ms)\n",
                                 median, sorted.front(), static_cast<long long>(repeats), repeats == 1 ? "" : "s",
                                 domain_ms);
    PrintPictureNote(flags);
  }
  return absl::OkStatus();
}
}  // namespace

Command FieldCommand() {
  return {{"field"},
          Union({kMapFlags}, {"from", "clearance", "repeat", "png", "svg"}),
          "relayctl field (map flags) --from X,Y [--clearance] [--repeat K] [--png FILE] [--svg FILE] [--json]\n"
          "  one Fast Marching field from X,Y (metres); --clearance: speed = distance to obstacles (the\n"
          "  Voronoi-path field); --repeat K: median time of K uncached solves; --png: heat map (local only)\n",
          RunField};
}

}  // namespace relayplan::client
