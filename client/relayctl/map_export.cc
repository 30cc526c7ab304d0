// relayctl map export: writes the map as a ROS map_server map (local only).
#include <iostream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "client/cli_inputs.h"
#include "client/relayctl/command.h"
#include "client/relayctl/outputs.h"
#include "core/grid/map_loader.h"

namespace relayplan::client {
namespace {

absl::Status RunMapExport(const CliFlags& flags) {
  const std::optional<std::string> out = flags.String("out");
  if (!out.has_value() || out->empty()) return absl::InvalidArgumentError("--out: required (FILE.yaml)");
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  if (absl::Status status = WriteRosMap(map->grid().message(), *out); !status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--out: ", status.message()));
  }
  std::string image = *out;
  if (const size_t dot = image.find_last_of('.'); dot != std::string::npos && image.find('/', dot) == std::string::npos) {
    image.resize(dot);
  }
  image += ".pgm";
  if (flags.Bool("json")) {
    std::cout << "{\n  \"yaml\": " << JsonString(*out) << ",\n  \"image\": " << JsonString(image)
              << ",\n  \"width\": " << map->grid().width() << ",\n  \"height\": " << map->grid().height()
              << ",\n  \"digest\": " << JsonString(map->grid().digest()) << "\n}\n";
  } else {
    std::cout << absl::StrFormat("wrote %s and %s (%d x %d cells, digest %s)\n", *out, image, map->grid().width(),
                                 map->grid().height(), map->grid().digest());
  }
  return absl::OkStatus();
}

}  // namespace

Command MapExportCommand() {
  return {{"map", "export"},
          Union({kMapFlags}, {"out"}),
          "relayctl map export (--default-map | --map FILE) --out FILE.yaml [--json]\n"
          "  writes the map as a ROS map_server map: FILE.yaml and FILE.pgm beside it (local only)\n",
          RunMapExport};
}

}  // namespace relayplan::client
