// Map files: loaders that turn a file into exactly the occupancy message
// ROS's map_server would publish (DESIGN.md "Maps and occupancy"), and a
// writer of ROS maps.
//
// Formats:
// - ROS map_server YAML (`image`, `resolution`, `origin: [x, y, yaw]`,
//   `occupied_thresh`, `free_thresh`, optional `negate` (0/1, default 0) and
//   `mode` (trinary | scale | raw, default trinary)), any key order, quoted or
//   plain scalars. The image path is relative to the YAML's folder. The image
//   is a PGM (P5 binary or P2 ASCII, maxval 1..65535, comments anywhere in the
//   header) or a PNG (grey, grey+alpha, RGB, RGBA, palette, 1–16 bits); the
//   kind is told by the file's magic bytes, not its name.
// - MovingAI `.map` (header `type`, `height H`, `width W`, `map`, then H rows of
//   W characters): `.` `G` `S` give 0, `@` `O` `T` `W` give 100. The format has
//   no resolution, so the caller gives one. LF or CRLF line ends.
//
// Occupancy (ROS1 map_server, image_loader.cpp): per pixel the channels are
// averaged (a grey+alpha pixel counts as g, g, g, a, as SDL_image expands it;
// in trinary mode alpha is averaged in, in scale and raw mode it is not);
// samples deeper than 8 bits are scaled to 0..255. With `negate` the average
// becomes 255 − average. occ = (255 − average) / 255, compared as doubles:
//   trinary: occ > occupied_thresh → 100, occ < free_thresh → 0, else −1;
//   scale:   the same, except that the middle band gives −1 for a fully
//            transparent pixel and trunc(99 · (occ − free) / (occupied − free))
//            otherwise;
//   raw:     trunc(average), and −1 when that exceeds 100 (map_server would
//            wrap it into int8; 255 becomes −1 either way).
// Two deliberate departures from map_server, where it reads memory that is
// not what the image means: a palette image is expanded to its colours
// (map_server would average palette indices), and an RGB image without
// alpha is fully opaque (map_server takes its blue channel for alpha).
//
// File row 0 is the top of the map: it becomes grid row height − 1. A non-zero
// yaw is stored in MapOrigin::yaw, which OccupancyGrid applies.
//
// Errors: every loader returns InvalidArgument with a message
// "<file>: <reason>" for a missing or unreadable file, a wrong magic number,
// a truncated or malformed file, dimensions whose product exceeds
// kMaxGridCells, sizes that do not match, and YAML keys that are missing, not
// numbers, or out of range. No exception escapes (yaml-cpp's are caught;
// libpng's errors are turned into statuses).
//
// Thread safety: all functions are reentrant.
#ifndef RELAYPLAN_CORE_GRID_MAP_LOADER_H_
#define RELAYPLAN_CORE_GRID_MAP_LOADER_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

// map_server's `mode:` key.
enum class MapMode : uint8_t { kTrinary = 0, kScale = 1, kRaw = 2 };

// The parameters of a ROS map YAML file.
struct RosMapMetadata {
  // The image path: as written in the YAML after ParseRosMapYamlText, joined
  // to the YAML's folder (unless absolute) after ParseRosMapYaml.
  std::string image;
  double resolution = 0.0;  // metres per cell, > 0
  MapOrigin origin;         // metres, radians
  bool negate = false;
  double occupied_thresh = 0.65;  // in [0, 1], > free_thresh
  double free_thresh = 0.196;     // in [0, 1]
  MapMode mode = MapMode::kTrinary;
};

// The thresholds map_saver writes and WriteRosMap uses.
inline constexpr double kDefaultOccupiedThresh = 0.65;
inline constexpr double kDefaultFreeThresh = 0.196;
// The MovingAI resolution when the caller gives none (DESIGN.md), metres.
inline constexpr double kDefaultMovingAiResolution = 0.2;

// Parses and validates ROS map YAML text; `name` is used in messages only.
[[nodiscard]] absl::StatusOr<RosMapMetadata> ParseRosMapYamlText(std::string_view text,
                                                                 const std::string& name);
// Reads and parses a YAML file; `image` comes back resolved against the
// YAML's folder.
[[nodiscard]] absl::StatusOr<RosMapMetadata> ParseRosMapYaml(const std::string& yaml_path);

// Decodes PGM or PNG bytes and applies map_server's rules with `metadata`
// (its `image` is ignored); `name` is used in messages only.
[[nodiscard]] absl::StatusOr<OccupancyMessage> OccupancyFromImageBytes(std::string_view bytes,
                                                                       const RosMapMetadata& metadata,
                                                                       const std::string& name);
// Reads the image file and applies map_server's rules with `metadata`.
[[nodiscard]] absl::StatusOr<OccupancyMessage> LoadRosMapImage(const std::string& image_path,
                                                               const RosMapMetadata& metadata);

// Loads a ROS map (YAML + image). When `metadata` is not null it receives the
// parameters used (thresholds, mode, resolved image path).
[[nodiscard]] absl::StatusOr<OccupancyMessage> LoadRosMap(const std::string& yaml_path,
                                                          RosMapMetadata* metadata = nullptr);

// Parses MovingAI map text at `resolution_m` metres per cell, origin (0, 0, 0).
[[nodiscard]] absl::StatusOr<OccupancyMessage> ParseMovingAiMapText(std::string_view text,
                                                                    const std::string& name,
                                                                    double resolution_m);
// Loads a MovingAI `.map` file at `resolution_m` metres per cell.
[[nodiscard]] absl::StatusOr<OccupancyMessage> LoadMovingAiMap(
    const std::string& path, double resolution_m = kDefaultMovingAiResolution);

struct MapLoadOptions {
  // Metres per cell for the formats that carry none: MovingAI `.map` and bare
  // `.pgm` / `.png` images.
  double resolution_m = kDefaultMovingAiResolution;
};

// Loads a map by its extension (case-insensitive): `.yaml` / `.yml` (ROS),
// `.map` (MovingAI), or a bare `.pgm` / `.png` image read with map_saver's
// defaults (trinary, thresholds 0.65 / 0.196, no negate, origin 0) at
// `options.resolution_m`. InvalidArgument for any other extension.
[[nodiscard]] absl::StatusOr<OccupancyMessage> LoadMapFile(const std::string& path,
                                                           const MapLoadOptions& options = {});

// Writes `message` as a ROS map: `yaml_path` and, beside it, a binary 8-bit
// PGM named after the YAML's stem (`office.yaml` → `office.pgm`). A message
// holding only −1, 0 and 100 is written as map_saver does (0 → 254, 100 → 0,
// −1 → 205; trinary, thresholds 0.65 / 0.196); any other message is written in
// `mode: raw` (value v → pixel v, −1 → 255). Either way LoadRosMap(yaml_path)
// gives back an identical message (same digest). InvalidArgument for an
// invalid message or a file that cannot be written (naming it).
[[nodiscard]] absl::Status WriteRosMap(const OccupancyMessage& message, const std::string& yaml_path);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_GRID_MAP_LOADER_H_
