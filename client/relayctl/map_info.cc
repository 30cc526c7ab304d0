// relayctl map info: size, resolution, origin, cell counts and digest of a map
// (local only).
#include <iostream>
#include <string_view>

#include "absl/strings/str_format.h"
#include "client/cli_inputs.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "core/grid/scenarios.h"
#include "relayplan/v1/map_info.pb.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

v1::MapInfo MapInfoMessage(const LoadedMap& map) {
  const OccupancyGrid& grid = map.grid();
  v1::MapInfo info;
  info.set_source(map.source);
  info.set_width(grid.width());
  info.set_height(grid.height());
  info.set_resolution(grid.resolution());
  info.mutable_origin()->set_x(grid.origin().x);
  info.mutable_origin()->set_y(grid.origin().y);
  info.mutable_origin()->set_yaw(grid.origin().yaw);
  info.set_width_m(grid.width() * grid.resolution());
  info.set_height_m(grid.height() * grid.resolution());
  info.set_free_cells(grid.free_cells());
  info.set_blocked_cells(grid.blocked_cells());
  info.set_unknown_cells(grid.unknown_cells());
  info.set_unknown_is_free(map.unknown_is_free);
  if (map.is_default) {
    for (const char* name : {"centre", "extreme"}) {
      auto bs = DefaultBaseStation(name);
      if (!bs.ok()) continue;
      v1::Point2* point = std::string_view(name) == "centre" ? info.mutable_base_stations()->mutable_centre()
                                                              : info.mutable_base_stations()->mutable_extreme();
      point->set_x(bs->x);
      point->set_y(bs->y);
    }
  }
  info.set_digest(grid.digest());
  return info;
}

absl::Status RunMapInfo(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  const OccupancyGrid& grid = map->grid();
  if (flags.Bool("json")) return PrintJson(MapInfoMessage(*map));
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
