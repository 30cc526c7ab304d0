// Pictures of maps, fields, relay trees and plans for people to check by eye
// (relayctl's --svg and --png): the map in greys (free light, unknown mid,
// blocked dark), then
//   - a field as a heat map over the free cells (paper Fig. 3b–d),
//   - a relay tree: the BS, goals coloured by cluster, each x_mc, the chains
//     BS -> relays -> x_mc and their links (paper Fig. 1b),
//   - a plan: every robot's legs coloured per robot, relay positions, served
//     and unserved goals (paper Fig. 2).
//
// A Scene holds the map raster and vector marks in metres (map frame); it is
// rendered either as hand-written SVG text (the map as run-length rectangles,
// marks as SVG elements) or as an 8-bit RGB PNG through libpng (marks
// rasterised with alpha blending, text in a 5 x 7 bitmap font,
// client/picture_font.h). Both use the same scale: `pixels_per_cell` (chosen
// so that the longer side is about 1000 px), and the same layout, top to
// bottom: a header band of kHeaderPx with the title, the map (map row 0 is
// the top of the map, grid row height - 1, as in map files), then, when there
// is a legend, kLegendGapPx and one row of kLegendRowPx per entry: its symbol
// in a 12 x 12 px box at x = 4, y = row top + 1, then its text from x = 22.
// (The PNG leaves the header out when the title is empty; its title is one
// line at font scale 2 when that fits in the width less 8 px, else one line
// at scale 1, else two lines at scale 1 from y = 4 and y = 15, broken after a
// comma; always from x = 4.) A non-zero origin
// yaw is undone, so the picture shows the grid frame.
//
// Depends on the wire messages only (no core, no gRPC).
// Thread safety: plain values and free functions.
#ifndef RELAYPLAN_CLIENT_PICTURE_H_
#define RELAYPLAN_CLIENT_PICTURE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "relayplan/v1/grid.pb.h"
#include "relayplan/v1/plan.pb.h"
#include "relayplan/v1/relay_tree.pb.h"

namespace relayplan::client {

struct Rgb {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

enum class MarkerShape : uint8_t { kCircle, kSquare, kDiamond, kCross, kStar };

struct Marker {
  double x = 0.0;  // metres, map frame
  double y = 0.0;
  MarkerShape shape = MarkerShape::kCircle;
  double radius_px = 3.0;
  Rgb fill;
  Rgb stroke;
  double opacity = 1.0;
  std::string label;  // SVG only (a <title>)
};

struct Polyline {
  std::vector<relayplan::v1::Point2> points;  // metres, map frame
  Rgb colour;
  double width_px = 1.0;
  double opacity = 1.0;
  bool dashed = false;  // SVG only
};

// How a legend entry shows what it names: a filled box (the default), a
// marker's shape, or a line (a path).
enum class LegendSymbol : uint8_t { kBox, kCircle, kSquare, kDiamond, kCross, kStar, kLine };

struct LegendEntry {
  Rgb colour;
  std::string text;
  LegendSymbol symbol = LegendSymbol::kBox;
};

inline constexpr int kHeaderPx = 26;
inline constexpr int kLegendGapPx = 8;
inline constexpr int kLegendRowPx = 18;
inline constexpr int kLegendSymbolPx = 12;

struct Scene {
  int width = 0;   // cells
  int height = 0;  // cells
  double resolution = 0.0;  // metres per cell
  double origin_x = 0.0;
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  int pixels_per_cell = 1;
  // width * height colours, row-major, row 0 at the origin.
  std::vector<Rgb> cells;
  std::vector<Polyline> lines;     // drawn first
  std::vector<Marker> markers;     // drawn over the lines, in order
  std::string map_name;            // e.g. the map file; in the plan's title
  std::string title;
  std::vector<LegendEntry> legend;
};

inline constexpr Rgb kFreeColour{245, 245, 245};
inline constexpr Rgb kUnknownColour{170, 170, 170};
inline constexpr Rgb kBlockedColour{55, 55, 55};

// The colour of cluster (or robot) `index` from a 12-colour qualitative
// palette; the base-station cluster gets index 0's colour too.
[[nodiscard]] Rgb PaletteColour(int index);
// A perceptual blue -> green -> yellow -> red ramp, t in [0, 1] (clamped).
[[nodiscard]] Rgb HeatColour(double t);

// The map in greys. A cell is blocked when its value is >= 65, or -1 unless
// `unknown_is_free`; unknown cells get their own grey. InvalidArgument when
// the grid's data size is not width * height or a dimension is 0.
[[nodiscard]] absl::StatusOr<Scene> MapScene(const relayplan::v1::OccupancyGrid& grid, bool unknown_is_free = false);

// Colours every cell with a finite value by HeatColour(value / max finite
// value) (unreached cells keep their grey) and marks `source`.
// InvalidArgument when values.size() != width * height.
[[nodiscard]] absl::Status AddFieldHeat(Scene& scene, absl::Span<const float> values,
                                        const relayplan::v1::Point2& source);

// The relay tree of paper Fig. 1b.
void AddRelayTree(Scene& scene, const relayplan::v1::RelayTree& tree);

// The plan of paper Fig. 2: every robot's path in its colour and the relay
// posts; `tree`, when not null, adds the BS, the goals in their cluster's
// colour and the unserved goals' positions. The title is the mission summary
// ("plan on MAP: strategy S3 pipelined, 10 robots, 30 goals (30 served, 0
// unserved), 55 relay posts, mission 1391.1 s (lower bound 161.3 s)"); the
// legend names the BS, the goals of each cluster, the relay posts, the
// unserved goals and each robot's path (at most kMaxLegendGroup clusters and
// robots each; one line says how many more).
inline constexpr int kMaxLegendGroup = 8;
void AddPlan(Scene& scene, const relayplan::v1::Plan& plan, const relayplan::v1::RelayTree* tree);

// The picture as SVG text, starting with "<svg".
[[nodiscard]] std::string RenderSvg(const Scene& scene);
// The PNG's pixels, RGB, row 0 at the top: ImageWidth() * ImageHeight() * 3
// bytes, laid out as above.
[[nodiscard]] std::vector<uint8_t> RenderRgb(const Scene& scene);
[[nodiscard]] int ImageWidth(const Scene& scene);
[[nodiscard]] int ImageHeight(const Scene& scene);
// The PNG's first map row (kHeaderPx, or 0 without a title) and the top of
// legend row `entry`.
[[nodiscard]] int MapTopPx(const Scene& scene);
[[nodiscard]] int LegendRowTopPx(const Scene& scene, int entry);

// Writes the files. InvalidArgument naming the path when it cannot be
// written (or libpng fails).
[[nodiscard]] absl::Status WriteSvg(const Scene& scene, const std::string& path);
[[nodiscard]] absl::Status WritePng(const Scene& scene, const std::string& path);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_PICTURE_H_
