// relayctl map info: size, resolution, origin, cell counts and digest of a map
// (local only).
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli_inputs.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "core/grid/scenarios.h"

namespace relayplan::client {
namespace {

absl::Status RunMapInfo(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  const OccupancyGrid& grid = map->grid();
  if (flags.Bool("json")) {
    std::string json = "{\n";
    absl::StrAppend(&json, "  \"source\": ", JsonString(map->source), ",\n");
    absl::StrAppend(&json, "  \"width\": ", grid.width(), ",\n  \"height\": ", grid.height(), ",\n");
    absl::StrAppend(&json, "  \"resolution\": ", JsonNumber(grid.resolution()), ",\n");
    absl::StrAppend(&json, "  \"origin\": {\"x\": ", JsonNumber(grid.origin().x), ", \"y\": ",
                    JsonNumber(grid.origin().y), ", \"yaw\": ", JsonNumber(grid.origin().yaw), "},\n");
    absl::StrAppend(&json, "  \"width_m\": ", JsonNumber(grid.width() * grid.resolution()), ",\n");
    absl::StrAppend(&json, "  \"height_m\": ", JsonNumber(grid.height() * grid.resolution()), ",\n");
    absl::StrAppend(&json, "  \"free_cells\": ", grid.free_cells(), ",\n");
    absl::StrAppend(&json, "  \"blocked_cells\": ", grid.blocked_cells(), ",\n");
    absl::StrAppend(&json, "  \"unknown_cells\": ", grid.unknown_cells(), ",\n");
    absl::StrAppend(&json, "  \"unknown_is_free\": ", map->unknown_is_free ? "true" : "false", ",\n");
    if (map->is_default) {
      absl::StrAppend(&json, "  \"base_stations\": {");
      bool first = true;
      for (const char* name : {"centre", "extreme"}) {
        auto bs = DefaultBaseStation(name);
        if (!bs.ok()) continue;
        absl::StrAppend(&json, first ? "" : ", ", "\"", name, "\": {\"x\": ", JsonNumber(bs->x),
                        ", \"y\": ", JsonNumber(bs->y), "}");
        first = false;
      }
      absl::StrAppend(&json, "},\n");
    }
    absl::StrAppend(&json, "  \"digest\": ", JsonString(grid.digest()), "\n}\n");
    std::cout << json;
    return absl::OkStatus();
  }
  std::cout << absl::StrFormat("map: %s\n", map->source)
            << absl::StrFormat("size: %d x %d cells, %.2f x %.2f m at %.3f m/cell\n", grid.width(), grid.height(),
                               grid.width() * grid.resolution(), grid.height() * grid.resolution(),
                               grid.resolution())
            << absl::StrFormat("origin: (%.3f, %.3f) m, yaw %.4f rad\n", grid.origin().x, grid.origin().y,
                               grid.origin().yaw)
            << absl::StrFormat("cells: %d free, %d blocked, %d unknown (%.1f %% blocked or unknown)%s\n",
                               grid.free_cells(), grid.blocked_cells(), grid.unknown_cells(),
                               100.0 * (grid.cell_count() - grid.free_cells()) / grid.cell_count(),
                               map->unknown_is_free ? ", unknown planned as free" : "")
            << "digest: " << grid.digest() << "\n";
  if (map->is_default) {
    for (const char* name : {"centre", "extreme"}) {
      if (auto bs = DefaultBaseStation(name); bs.ok()) {
        std::cout << absl::StrFormat("base station %s: (%.2f, %.2f) m\n", name, bs->x, bs->y);
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

Command MapInfoCommand() {
  return {{"map", "info"},
          Union({kMapFlags}, {}),
          "relayctl map info (--map FILE [--resolution M] | --default-map) [--unknown-is-free] [--json]\n"
          "  size, resolution, origin, free/blocked/unknown cell counts and the digest of a map (local only)\n",
          RunMapInfo};
}

}  // namespace relayplan::client
