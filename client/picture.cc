#include "client/picture.h"

#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_format.h"
#include "client/picture_font.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

constexpr size_t kMaxLegendEntries = 14;
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kBaseStationColour{220, 30, 30};
constexpr Rgb kRelayLegendColour{200, 200, 200};

// "S3", "C1", "AUTO" from the enum's name (STRATEGY_S3_...); no api needed.
std::string StrategyShortText(v1::Strategy strategy) {
  std::string name = v1::Strategy_Name(strategy);
  if (name.rfind("STRATEGY_", 0) != 0) return "unspecified";
  name = name.substr(9);
  return name.substr(0, name.find('_'));
}

std::string ExecutionText(v1::ExecutionMode mode) {
  std::string name = v1::ExecutionMode_Name(mode);
  if (name.rfind("EXECUTION_MODE_", 0) != 0) return "unspecified";
  return absl::AsciiStrToLower(name.substr(15));
}

// World metres -> image pixels (x right, y down), undoing the origin yaw.
struct Projection {
  explicit Projection(const Scene& scene)
      : ox(scene.origin_x),
        oy(scene.origin_y),
        c(std::cos(scene.origin_yaw)),
        s(std::sin(scene.origin_yaw)),
        scale(static_cast<double>(scene.pixels_per_cell) / scene.resolution),
        height_px(static_cast<double>(scene.height) * scene.pixels_per_cell) {}
  std::pair<double, double> operator()(double x, double y) const {
    const double dx = x - ox;
    const double dy = y - oy;
    const double gx = c * dx + s * dy;
    const double gy = -s * dx + c * dy;
    return {gx * scale, height_px - gy * scale};
  }
  double ox, oy, c, s, scale, height_px;
};

// True when (dx, dy), pixels from the centre, lies inside the shape of
// radius r.
bool InsideShape(MarkerShape shape, double dx, double dy, double r) {
  if (r <= 0) return false;
  const double ax = std::abs(dx);
  const double ay = std::abs(dy);
  switch (shape) {
    case MarkerShape::kCircle:
      return dx * dx + dy * dy <= r * r;
    case MarkerShape::kSquare:
      return std::max(ax, ay) <= r;
    case MarkerShape::kDiamond:
      return ax + ay <= r * 1.3;
    case MarkerShape::kCross:
      return std::max(ax, ay) <= r && std::abs(ax - ay) <= 1.6;
    case MarkerShape::kStar:
      return ax + ay <= r * 1.35 || std::max(ax, ay) <= r * 0.75;
  }
  return false;
}

std::string SvgColour(const Rgb& c) { return absl::StrFormat("#%02x%02x%02x", c.r, c.g, c.b); }

std::string XmlEscape(std::string_view text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

Rgb Darker(const Rgb& c) {
  return Rgb{static_cast<uint8_t>(c.r * 0.55), static_cast<uint8_t>(c.g * 0.55), static_cast<uint8_t>(c.b * 0.55)};
}

const char* ReasonText(v1::UnservedReason reason) {
  switch (reason) {
    case v1::UNSERVED_REASON_OUTSIDE_MAP:
      return "outside map";
    case v1::UNSERVED_REASON_BLOCKED_CELL:
      return "blocked cell";
    case v1::UNSERVED_REASON_UNREACHABLE:
      return "unreachable";
    case v1::UNSERVED_REASON_NOT_COVERABLE:
      return "not coverable";
    case v1::UNSERVED_REASON_TEAM_TOO_SMALL:
      return "team too small";
    default:
      return "unserved";
  }
}

void AddBaseStation(Scene& scene, const v1::Point2& bs) {
  scene.markers.push_back(Marker{bs.x(), bs.y(), MarkerShape::kStar, 7.0, kBaseStationColour, kBlack, 1.0, "BS"});
}

void AddUnserved(Scene& scene, const v1::RelayTree& tree,
                 const google::protobuf::RepeatedPtrField<v1::UnservedGoal>& unserved) {
  for (const v1::UnservedGoal& goal : unserved) {
    if (goal.goal_index() < 0 || goal.goal_index() >= tree.goals_size()) continue;
    const v1::Point2& p = tree.goals(goal.goal_index()).position();
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    scene.markers.push_back(Marker{p.x(), p.y(), MarkerShape::kCross, 4.0, kBlack, kBlack, 1.0,
                                   absl::StrCat("goal ", tree.goals(goal.goal_index()).id(), ": ",
                                                ReasonText(goal.reason()))});
  }
}

int LegendHeightPx(const Scene& scene) {
  return scene.legend.empty() ? 0 : kLegendGapPx + static_cast<int>(scene.legend.size()) * kLegendRowPx;
}

// The marker a legend entry shows, centred in its 12 x 12 px box.
Marker LegendMarker(const LegendEntry& entry) {
  Marker m;
  m.fill = entry.colour;
  m.stroke = kBlack;
  m.radius_px = 5.0;
  switch (entry.symbol) {
    case LegendSymbol::kCircle:
      m.shape = MarkerShape::kCircle;
      break;
    case LegendSymbol::kSquare:
      m.shape = MarkerShape::kSquare;
      break;
    case LegendSymbol::kDiamond:
      m.shape = MarkerShape::kDiamond;
      m.radius_px = 4.5;
      break;
    case LegendSymbol::kCross:
      m.shape = MarkerShape::kCross;
      m.stroke = entry.colour;
      break;
    case LegendSymbol::kStar:
      m.shape = MarkerShape::kStar;
      m.radius_px = 4.2;
      break;
    case LegendSymbol::kBox:
    case LegendSymbol::kLine:
      break;
  }
  return m;
}

// One marker centred at (cx, cy) pixels.
std::string SvgMarker(const Marker& m, double cx, double cy) {
  std::string out;
  const double r = m.radius_px;
  const std::string paint = absl::StrFormat("fill=\"%s\" stroke=\"%s\"%s", SvgColour(m.fill), SvgColour(m.stroke),
                                            m.opacity < 1.0 ? absl::StrFormat(" opacity=\"%.2f\"", m.opacity) : "");
  const std::string title = m.label.empty() ? "" : absl::StrCat("<title>", XmlEscape(m.label), "</title>");
  switch (m.shape) {
    case MarkerShape::kCircle:
      absl::StrAppendFormat(&out, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" %s>%s</circle>\n", cx, cy, r, paint,
                            title);
      break;
    case MarkerShape::kSquare:
      absl::StrAppendFormat(&out, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" %s>%s</rect>\n",
                            cx - r, cy - r, 2 * r, 2 * r, paint, title);
      break;
    case MarkerShape::kDiamond: {
      const double d = r * 1.3;
      absl::StrAppendFormat(&out, "<polygon points=\"%.1f,%.1f %.1f,%.1f %.1f,%.1f %.1f,%.1f\" %s>%s</polygon>\n",
                            cx, cy - d, cx + d, cy, cx, cy + d, cx - d, cy, paint, title);
      break;
    }
    case MarkerShape::kCross:
      absl::StrAppendFormat(&out,
                            "<path d=\"M%.1f %.1fL%.1f %.1fM%.1f %.1fL%.1f %.1f\" stroke=\"%s\" "
                            "stroke-width=\"2\">%s</path>\n",
                            cx - r, cy - r, cx + r, cy + r, cx - r, cy + r, cx + r, cy - r, SvgColour(m.stroke),
                            title);
      break;
    case MarkerShape::kStar: {
      std::string points;
      for (int k = 0; k < 10; ++k) {
        const double angle = -M_PI / 2 + k * M_PI / 5;
        const double radius = (k % 2 == 0) ? r * 1.4 : r * 0.6;
        absl::StrAppendFormat(&points, "%s%.1f,%.1f", k == 0 ? "" : " ", cx + radius * std::cos(angle),
                              cy + radius * std::sin(angle));
      }
      absl::StrAppendFormat(&out, "<polygon points=\"%s\" %s>%s</polygon>\n", points, paint, title);
      break;
    }
  }
  return out;
}

// The PNG's pixels with clipping and alpha blending.
struct Canvas {
  std::vector<uint8_t>& pixels;
  int width;
  int height;
  void Set(int x, int y, const Rgb& c) { Blend(x, y, c, 1.0); }
  void Blend(int x, int y, const Rgb& c, double alpha) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    uint8_t* p = &pixels[(static_cast<size_t>(y) * width + x) * 3];
    auto mix = [alpha](uint8_t under, uint8_t over) {
      return static_cast<uint8_t>(std::lround(under + (over - under) * alpha));
    };
    p[0] = mix(p[0], c.r);
    p[1] = mix(p[1], c.g);
    p[2] = mix(p[2], c.b);
  }
};

// A marker centred at (cx, cy) pixels, drawn only on rows [row_begin, row_end).
void RasterMarker(Canvas& canvas, const Marker& m, double cx, double cy, int row_begin, int row_end) {
  const double r = m.radius_px;
  const double extent = r * 1.5 + 1;
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - extent)));
  const int x1 = std::min(canvas.width - 1, static_cast<int>(std::ceil(cx + extent)));
  const int y0 = std::max(row_begin, static_cast<int>(std::floor(cy - extent)));
  const int y1 = std::min(row_end - 1, static_cast<int>(std::ceil(cy + extent)));
  for (int py = y0; py <= y1; ++py) {
    for (int px = x0; px <= x1; ++px) {
      const double dx = px + 0.5 - cx;
      const double dy = py + 0.5 - cy;
      if (!InsideShape(m.shape, dx, dy, r)) continue;
      const bool edge = m.shape == MarkerShape::kCross || !InsideShape(m.shape, dx, dy, r - 1.2);
      canvas.Blend(px, py, edge ? m.stroke : m.fill, m.opacity);
    }
  }
}

bool TextFits(std::string_view text, int scale, int width_px) {
  return static_cast<int>(text.size()) * kGlyphAdvance * scale <= width_px;
}

// `text` in the bitmap font, each font pixel a scale x scale block, from
// (x, y) (top left); clipped at the canvas.
void DrawText(Canvas& canvas, int x, int y, std::string_view text, int scale, const Rgb& colour) {
  for (size_t i = 0; i < text.size(); ++i) {
    const std::array<uint8_t, kGlyphHeight> glyph = Glyph(text[i]);
    const int left = x + static_cast<int>(i) * kGlyphAdvance * scale;
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if ((glyph[row] >> (kGlyphWidth - 1 - col) & 1) == 0) continue;
        for (int dy = 0; dy < scale; ++dy) {
          for (int dx = 0; dx < scale; ++dx) canvas.Set(left + col * scale + dx, y + row * scale + dy, colour);
        }
      }
    }
  }
}

// The title in the header: one line, large when it fits; otherwise two small
// lines, broken after the last ", " that lets the first line fit.
void DrawTitle(Canvas& canvas, std::string_view title) {
  const int width = canvas.width - 8;
  for (const int scale : {2, 1}) {
    if (TextFits(title, scale, width)) {
      DrawText(canvas, 4, (kHeaderPx - kGlyphHeight * scale) / 2, title, scale, kBlack);
      return;
    }
  }
  size_t split = title.rfind(", ", static_cast<size_t>(width / kGlyphAdvance));
  if (split == std::string_view::npos) split = static_cast<size_t>(width / kGlyphAdvance);
  DrawText(canvas, 4, 4, title.substr(0, split + 1), 1, kBlack);
  DrawText(canvas, 4, 4 + kGlyphHeight + 4, title.substr(std::min(title.size(), split + 2)), 1, kBlack);
}

}  // namespace

Rgb PaletteColour(int index) {
  static constexpr std::array<Rgb, 12> kPalette = {{{31, 119, 180},
                                                    {255, 127, 14},
                                                    {44, 160, 44},
                                                    {214, 39, 40},
                                                    {148, 103, 189},
                                                    {140, 86, 75},
                                                    {227, 119, 194},
                                                    {127, 127, 127},
                                                    {188, 189, 34},
                                                    {23, 190, 207},
                                                    {0, 90, 50},
                                                    {100, 20, 120}}};
  const int n = static_cast<int>(kPalette.size());
  return kPalette[((index % n) + n) % n];
}

Rgb HeatColour(double t) {
  if (!(t >= 0.0)) t = 0.0;
  t = std::min(t, 1.0);
  static constexpr std::array<Rgb, 5> kStops = {
      {{48, 18, 160}, {30, 140, 230}, {40, 200, 120}, {250, 220, 40}, {220, 40, 30}}};
  const double position = t * (kStops.size() - 1);
  const size_t i = std::min(static_cast<size_t>(position), kStops.size() - 2);
  const double f = position - static_cast<double>(i);
  auto mix = [f](uint8_t a, uint8_t b) { return static_cast<uint8_t>(std::lround(a + (b - a) * f)); };
  return Rgb{mix(kStops[i].r, kStops[i + 1].r), mix(kStops[i].g, kStops[i + 1].g), mix(kStops[i].b, kStops[i + 1].b)};
}

absl::StatusOr<Scene> MapScene(const v1::OccupancyGrid& grid, bool unknown_is_free) {
  const int64_t cells = int64_t{grid.width()} * grid.height();
  if (grid.width() == 0 || grid.height() == 0 || static_cast<int64_t>(grid.data().size()) != cells) {
    return absl::InvalidArgumentError(absl::StrCat("picture: the grid holds ", grid.data().size(), " bytes for ",
                                                   grid.width(), " x ", grid.height(), " cells"));
  }
  if (!(grid.resolution_m() > 0.0) || !std::isfinite(grid.resolution_m())) {
    return absl::InvalidArgumentError("picture: the grid's resolution must be positive");
  }
  Scene scene;
  scene.width = static_cast<int>(grid.width());
  scene.height = static_cast<int>(grid.height());
  scene.resolution = grid.resolution_m();
  scene.origin_x = grid.origin().x();
  scene.origin_y = grid.origin().y();
  scene.origin_yaw = grid.origin().yaw();
  const int longest = std::max(scene.width, scene.height);
  scene.pixels_per_cell = std::clamp(1000 / longest, 1, 24);
  scene.cells.resize(static_cast<size_t>(cells));
  for (int64_t i = 0; i < cells; ++i) {
    const int value = static_cast<int8_t>(grid.data()[static_cast<size_t>(i)]);
    if (value < 0) {
      scene.cells[i] = unknown_is_free ? Rgb{215, 215, 215} : kUnknownColour;
    } else if (value >= 65) {
      scene.cells[i] = kBlockedColour;
    } else {
      scene.cells[i] = kFreeColour;
    }
  }
  return scene;
}

absl::Status AddFieldHeat(Scene& scene, absl::Span<const float> values, const v1::Point2& source) {
  if (values.size() != scene.cells.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("picture: the field has ", values.size(), " values for ", scene.cells.size(), " cells"));
  }
  float max_value = 0.0f;
  for (float v : values) {
    if (std::isfinite(v)) max_value = std::max(max_value, v);
  }
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    scene.cells[i] = HeatColour(max_value > 0.0f ? values[i] / max_value : 0.0);
  }
  scene.markers.push_back(
      Marker{source.x(), source.y(), MarkerShape::kStar, 7.0, Rgb{255, 255, 255}, kBlack, 1.0, "source"});
  scene.legend.push_back(LegendEntry{HeatColour(0.0), "0 at the source"});
  scene.legend.push_back(LegendEntry{HeatColour(1.0), absl::StrFormat("%.2f (largest finite value)", max_value)});
  return absl::OkStatus();
}

void AddRelayTree(Scene& scene, const v1::RelayTree& tree) {
  int relays = 0;
  for (const v1::Cluster& cluster : tree.clusters()) {
    const Rgb colour = PaletteColour(cluster.id());
    const v1::Point2& x_mc = cluster.x_mc().position();
    // Goal -> x_mc links, faint.
    for (int g : cluster.goal_indices()) {
      if (g < 0 || g >= tree.goals_size()) continue;
      Polyline link;
      link.points = {tree.goals(g).position(), x_mc};
      link.colour = colour;
      link.width_px = 1.0;
      link.opacity = 0.3;
      link.dashed = true;
      scene.lines.push_back(std::move(link));
    }
    if (!cluster.at_base_station()) {
      Polyline chain;
      chain.points.push_back(tree.base_station_cell().position());
      for (const v1::GridPosition& relay : cluster.chain()) chain.points.push_back(relay.position());
      chain.points.push_back(x_mc);
      chain.colour = colour;
      chain.width_px = 2.5;
      scene.lines.push_back(std::move(chain));
    }
  }
  for (const v1::Cluster& cluster : tree.clusters()) {
    const Rgb colour = PaletteColour(cluster.id());
    for (int g : cluster.goal_indices()) {
      if (g < 0 || g >= tree.goals_size()) continue;
      const v1::Point2& p = tree.goals(g).position();
      scene.markers.push_back(Marker{p.x(), p.y(), MarkerShape::kCircle, 2.6, colour, Darker(colour), 1.0,
                                     absl::StrCat("goal ", tree.goals(g).id(), " (cluster ", cluster.id(), ")")});
    }
  }
  for (const v1::Cluster& cluster : tree.clusters()) {
    if (cluster.at_base_station()) continue;
    const Rgb colour = PaletteColour(cluster.id());
    for (const v1::GridPosition& relay : cluster.chain()) {
      ++relays;
      scene.markers.push_back(Marker{relay.position().x(), relay.position().y(), MarkerShape::kSquare, 3.2, colour,
                                     kBlack, 1.0, absl::StrCat("relay of cluster ", cluster.id())});
    }
    ++relays;
    scene.markers.push_back(Marker{cluster.x_mc().position().x(), cluster.x_mc().position().y(),
                                   MarkerShape::kDiamond, 5.0, colour, kBlack, 1.0,
                                   absl::StrCat("x_mc of cluster ", cluster.id())});
  }
  AddUnserved(scene, tree, tree.unserved());
  AddBaseStation(scene, tree.base_station());
  scene.title = absl::StrFormat("relay tree: %d goals, %d clusters, %d relays, %d unserved, range %.1f m",
                                tree.goals_size(), tree.clusters_size(), relays, tree.unserved_size(),
                                tree.comm_range_m());
  scene.legend.push_back(LegendEntry{kBaseStationColour, "base station (star); diamonds x_mc; squares relays"});
  for (const v1::Cluster& cluster : tree.clusters()) {
    if (scene.legend.size() >= kMaxLegendEntries) {
      scene.legend.push_back(LegendEntry{kBlack, absl::StrCat("… ", tree.clusters_size() - cluster.id(),
                                                              " more clusters (colours repeat)")});
      break;
    }
    scene.legend.push_back(LegendEntry{
        PaletteColour(cluster.id()),
        absl::StrCat("cluster ", cluster.id(), cluster.at_base_station() ? " (at the BS)" : "", ": ",
                     cluster.goal_indices_size(), " goals, ", cluster.relays_required(), " relay robots")});
  }
}

void AddPlan(Scene& scene, const v1::Plan& plan, const v1::RelayTree* tree) {
  std::set<std::pair<double, double>> relay_positions;
  std::vector<Marker> relay_markers;
  for (int r = 0; r < plan.robots_size(); ++r) {
    const v1::RobotSchedule& robot = plan.robots(r);
    const Rgb colour = PaletteColour(r);
    for (const v1::Segment& segment : robot.segments()) {
      if (segment.has_leg() && segment.leg().path_size() >= 2) {
        Polyline path;
        path.points.assign(segment.leg().path().begin(), segment.leg().path().end());
        path.colour = colour;
        path.width_px = 1.6;
        path.opacity = 0.85;
        scene.lines.push_back(std::move(path));
      } else if (segment.has_stay() && segment.role() == v1::ROLE_RELAY) {
        const v1::Point2& p = segment.stay().position();
        if (relay_positions.insert({p.x(), p.y()}).second) {
          relay_markers.push_back(Marker{p.x(), p.y(), MarkerShape::kSquare, 3.5, colour, kBlack, 1.0,
                                         absl::StrCat("relay: robot ", robot.robot_id(), ", cluster ",
                                                      segment.cluster())});
        }
      }
    }
  }
  // The cluster of each goal, for its colour.
  std::vector<int> cluster_of_goal(tree != nullptr ? tree->goals_size() : 0, 0);
  if (tree != nullptr) {
    for (const v1::Cluster& cluster : tree->clusters()) {
      for (int g : cluster.goal_indices()) {
        if (g >= 0 && g < tree->goals_size()) cluster_of_goal[g] = cluster.id();
      }
    }
  }
  int served = 0;
  if (tree != nullptr) {
    for (const v1::GoalService& service : plan.services()) {
      if (service.goal_index() < 0 || service.goal_index() >= tree->goals_size()) continue;
      ++served;
      const v1::Point2& p = tree->goals(service.goal_index()).position();
      const Rgb colour = PaletteColour(cluster_of_goal[service.goal_index()]);
      scene.markers.push_back(Marker{p.x(), p.y(), MarkerShape::kCircle, 2.8, colour, kBlack, 1.0,
                                     absl::StrFormat("goal %s (cluster %d) served by %s at %.1f s",
                                                     service.goal_id(), cluster_of_goal[service.goal_index()],
                                                     service.robot_id(), service.start_s())});
    }
  } else {
    served = plan.services_size();
  }
  for (Marker& marker : relay_markers) scene.markers.push_back(std::move(marker));
  if (tree != nullptr) {
    AddUnserved(scene, *tree, plan.unserved());
    AddBaseStation(scene, tree->base_station());
  }
  const int goals = tree != nullptr ? tree->goals_size() : served + plan.unserved_size();
  scene.title = absl::StrFormat(
      "plan%s: strategy %s %s, %d robots, %d goals (%d served, %d unserved), %d relay posts, mission %.1f s "
      "(lower bound %.1f s)",
      scene.map_name.empty() ? "" : absl::StrCat(" on ", scene.map_name), StrategyShortText(plan.strategy()),
      ExecutionText(plan.execution()), plan.robots_size(), goals, served, plan.unserved_size(),
      static_cast<int>(relay_positions.size()), plan.mission_time_s(), plan.lower_bound_s());

  if (tree != nullptr) {
    scene.legend.push_back(LegendEntry{kBaseStationColour, "base station", LegendSymbol::kStar});
    int shown = 0;
    for (const v1::Cluster& cluster : tree->clusters()) {
      if (shown == kMaxLegendGroup) {
        scene.legend.push_back(LegendEntry{
            kBlack, absl::StrCat("... ", tree->clusters_size() - shown, " more clusters (colours repeat)"),
            LegendSymbol::kCircle});
        break;
      }
      ++shown;
      scene.legend.push_back(LegendEntry{
          PaletteColour(cluster.id()),
          absl::StrCat("goals of cluster ", cluster.id(), cluster.at_base_station() ? " (at the BS)" : "", " (",
                       cluster.goal_indices_size(), ")"),
          LegendSymbol::kCircle});
    }
  }
  scene.legend.push_back(LegendEntry{kRelayLegendColour,
                                     absl::StrCat("relay posts (", relay_positions.size(), ", in the robot's colour)"),
                                     LegendSymbol::kSquare});
  if (plan.unserved_size() > 0) {
    scene.legend.push_back(
        LegendEntry{kBlack, absl::StrCat("unserved goals (", plan.unserved_size(), ")"), LegendSymbol::kCross});
  }
  for (int r = 0; r < plan.robots_size(); ++r) {
    if (r == kMaxLegendGroup) {
      scene.legend.push_back(LegendEntry{
          kBlack, absl::StrCat("... ", plan.robots_size() - r, " more robot paths (colours repeat)"),
          LegendSymbol::kLine});
      break;
    }
    scene.legend.push_back(
        LegendEntry{PaletteColour(r), absl::StrCat("path of robot ", plan.robots(r).robot_id()), LegendSymbol::kLine});
  }
}

int ImageWidth(const Scene& scene) { return scene.width * scene.pixels_per_cell; }
int ImageHeight(const Scene& scene) {
  return MapTopPx(scene) + scene.height * scene.pixels_per_cell + LegendHeightPx(scene);
}
int MapTopPx(const Scene& scene) { return scene.title.empty() ? 0 : kHeaderPx; }
int LegendRowTopPx(const Scene& scene, int entry) {
  return MapTopPx(scene) + scene.height * scene.pixels_per_cell + kLegendGapPx + entry * kLegendRowPx;
}

std::string RenderSvg(const Scene& scene) {
  const int w = ImageWidth(scene);
  const int ppc = scene.pixels_per_cell;
  const int h = scene.height * ppc;  // the map's part (ImageHeight adds the header and the legend)
  const int legend_h = LegendHeightPx(scene);
  const int total_h = kHeaderPx + h + legend_h;
  const Projection project(scene);
  std::string out;
  absl::StrAppendFormat(&out,
                        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
                        "font-family=\"sans-serif\" font-size=\"12\">\n",
                        w, total_h, w, total_h);
  absl::StrAppend(&out, "<title>", XmlEscape(scene.title.empty() ? "relayplan map" : scene.title), "</title>\n");
  absl::StrAppendFormat(&out, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"#ffffff\"/>\n", w, total_h);
  absl::StrAppendFormat(&out, "<text x=\"4\" y=\"17\" font-size=\"14\">%s</text>\n", XmlEscape(scene.title));
  absl::StrAppendFormat(&out, "<g id=\"map\" transform=\"translate(0,%d)\">\n", kHeaderPx);
  absl::StrAppendFormat(&out, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"%s\"/>\n", w, h,
                        SvgColour(kFreeColour));
  absl::StrAppend(&out, "<g id=\"cells\" shape-rendering=\"crispEdges\">\n");
  for (int row = scene.height - 1; row >= 0; --row) {
    const int y = (scene.height - 1 - row) * ppc;
    int x = 0;
    while (x < scene.width) {
      const Rgb colour = scene.cells[static_cast<size_t>(row) * scene.width + x];
      int end = x + 1;
      while (end < scene.width && scene.cells[static_cast<size_t>(row) * scene.width + end] == colour) ++end;
      if (!(colour == kFreeColour)) {
        absl::StrAppendFormat(&out, "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\"/>\n", x * ppc, y,
                              (end - x) * ppc, ppc, SvgColour(colour));
      }
      x = end;
    }
  }
  absl::StrAppend(&out, "</g>\n<g id=\"lines\" fill=\"none\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n");
  for (const Polyline& line : scene.lines) {
    if (line.points.size() < 2) continue;
    absl::StrAppend(&out, "<polyline points=\"");
    for (size_t i = 0; i < line.points.size(); ++i) {
      const auto [px, py] = project(line.points[i].x(), line.points[i].y());
      absl::StrAppendFormat(&out, "%s%.1f,%.1f", i == 0 ? "" : " ", px, py);
    }
    absl::StrAppendFormat(&out, "\" stroke=\"%s\" stroke-width=\"%.1f\"", SvgColour(line.colour), line.width_px);
    if (line.opacity < 1.0) absl::StrAppendFormat(&out, " stroke-opacity=\"%.2f\"", line.opacity);
    if (line.dashed) absl::StrAppend(&out, " stroke-dasharray=\"3,3\"");
    absl::StrAppend(&out, "/>\n");
  }
  absl::StrAppend(&out, "</g>\n<g id=\"marks\" stroke-width=\"1\">\n");
  for (const Marker& m : scene.markers) {
    const auto [cx, cy] = project(m.x, m.y);
    absl::StrAppend(&out, SvgMarker(m, cx, cy));
  }
  absl::StrAppend(&out, "</g>\n</g>\n");
  if (!scene.legend.empty()) {
    absl::StrAppendFormat(&out, "<g id=\"legend\" transform=\"translate(0,%d)\">\n", kHeaderPx + h + kLegendGapPx);
    for (size_t i = 0; i < scene.legend.size(); ++i) {
      const LegendEntry& entry = scene.legend[i];
      const int y = static_cast<int>(i) * kLegendRowPx;
      if (entry.symbol == LegendSymbol::kBox) {
        absl::StrAppendFormat(&out, "<rect x=\"4\" y=\"%d\" width=\"12\" height=\"12\" fill=\"%s\" stroke=\"#000000\"/>",
                              y + 1, SvgColour(entry.colour));
      } else if (entry.symbol == LegendSymbol::kLine) {
        absl::StrAppendFormat(&out, "<line x1=\"4\" y1=\"%d\" x2=\"16\" y2=\"%d\" stroke=\"%s\" stroke-width=\"3\"/>",
                              y + 7, y + 7, SvgColour(entry.colour));
      } else {
        absl::StrAppend(&out, SvgMarker(LegendMarker(entry), 10, y + 7));
      }
      absl::StrAppendFormat(&out, "<text x=\"22\" y=\"%d\">%s</text>\n", y + 12, XmlEscape(entry.text));
    }
    absl::StrAppend(&out, "</g>\n");
  }
  absl::StrAppend(&out, "</svg>\n");
  return out;
}

std::vector<uint8_t> RenderRgb(const Scene& scene) {
  const int w = ImageWidth(scene);
  const int total_h = ImageHeight(scene);
  const int top = MapTopPx(scene);
  const int map_h = scene.height * scene.pixels_per_cell;
  const int ppc = scene.pixels_per_cell;
  std::vector<uint8_t> pixels(static_cast<size_t>(w) * total_h * 3, 255);
  Canvas canvas{pixels, w, total_h};
  for (int py = 0; py < map_h; ++py) {
    const int row = scene.height - 1 - py / ppc;
    for (int px = 0; px < w; ++px) {
      canvas.Set(px, top + py, scene.cells[static_cast<size_t>(row) * scene.width + px / ppc]);
    }
  }
  const Projection project(scene);
  // Each polyline paints a pixel at most once (stamps), so translucent lines
  // do not darken where their segments overlap.
  std::vector<int32_t> stamp(static_cast<size_t>(w) * map_h, -1);
  int32_t line_id = 0;
  for (const Polyline& line : scene.lines) {
    ++line_id;
    const double half = std::max(0.5, line.width_px / 2.0);
    for (size_t i = 1; i < line.points.size(); ++i) {
      const auto [ax, ay] = project(line.points[i - 1].x(), line.points[i - 1].y());
      const auto [bx, by] = project(line.points[i].x(), line.points[i].y());
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min(ax, bx) - half)));
      const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max(ax, bx) + half)));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min(ay, by) - half)));
      const int y1 = std::min(map_h - 1, static_cast<int>(std::ceil(std::max(ay, by) + half)));
      const double vx = bx - ax;
      const double vy = by - ay;
      const double length2 = vx * vx + vy * vy;
      for (int py = y0; py <= y1; ++py) {
        for (int px = x0; px <= x1; ++px) {
          const double qx = px + 0.5 - ax;
          const double qy = py + 0.5 - ay;
          const double t = length2 > 0 ? std::clamp((qx * vx + qy * vy) / length2, 0.0, 1.0) : 0.0;
          const double dx = qx - t * vx;
          const double dy = qy - t * vy;
          if (dx * dx + dy * dy > half * half) continue;
          int32_t& mark = stamp[static_cast<size_t>(py) * w + px];
          if (mark == line_id) continue;
          mark = line_id;
          canvas.Blend(px, top + py, line.colour, line.opacity);
        }
      }
    }
  }
  for (const Marker& m : scene.markers) {
    const auto [cx, cy] = project(m.x, m.y);
    RasterMarker(canvas, m, cx, top + cy, top, top + map_h);
  }
  if (top > 0) DrawTitle(canvas, scene.title);
  for (size_t i = 0; i < scene.legend.size(); ++i) {
    const LegendEntry& entry = scene.legend[i];
    const int row_top = LegendRowTopPx(scene, static_cast<int>(i));
    const int box_top = row_top + 1;
    if (entry.symbol == LegendSymbol::kBox) {
      for (int y = 0; y < kLegendSymbolPx; ++y) {
        for (int x = 0; x < kLegendSymbolPx; ++x) {
          const bool edge = x == 0 || y == 0 || x == kLegendSymbolPx - 1 || y == kLegendSymbolPx - 1;
          canvas.Set(4 + x, box_top + y, edge ? kBlack : entry.colour);
        }
      }
    } else if (entry.symbol == LegendSymbol::kLine) {
      for (int y = 5; y < 8; ++y) {
        for (int x = 0; x < kLegendSymbolPx; ++x) canvas.Set(4 + x, box_top + y, entry.colour);
      }
    } else {
      RasterMarker(canvas, LegendMarker(entry), 4 + kLegendSymbolPx / 2.0, box_top + kLegendSymbolPx / 2.0, box_top,
                   box_top + kLegendSymbolPx);
    }
    const int scale = TextFits(entry.text, 2, w - 26) ? 2 : 1;
    DrawText(canvas, 22, row_top + (kLegendRowPx - kGlyphHeight * scale) / 2, entry.text, scale, kBlack);
  }
  return pixels;
}

absl::Status WriteSvg(const Scene& scene, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return absl::InvalidArgumentError(absl::StrCat(path, ": cannot open for writing"));
  out << RenderSvg(scene);
  out.close();
  if (!out) return absl::InvalidArgumentError(absl::StrCat(path, ": write failed"));
  return absl::OkStatus();
}

namespace {

struct FileCloser {
  void operator()(FILE* file) const {
    if (file != nullptr) std::fclose(file);
  }
};

void PngError(png_structp png, png_const_charp) { std::longjmp(png_jmpbuf(png), 1); }
void PngWarning(png_structp, png_const_charp) {}

// Kept apart from WritePng so that no object with a destructor lives in the
// frame that setjmp returns into.
bool WritePngRows(FILE* file, int width, int height, const std::vector<uint8_t>& pixels) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, PngError, PngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = 0; row < height; ++row) {
    png_write_row(png, const_cast<png_bytep>(&pixels[static_cast<size_t>(row) * width * 3]));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

absl::Status WritePng(const Scene& scene, const std::string& path) {
  const int w = ImageWidth(scene);
  const int h = ImageHeight(scene);
  if (w <= 0 || h <= 0) return absl::InvalidArgumentError(absl::StrCat(path, ": empty picture"));
  const std::vector<uint8_t> pixels = RenderRgb(scene);
  std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (file == nullptr) return absl::InvalidArgumentError(absl::StrCat(path, ": cannot open for writing"));
  if (!WritePngRows(file.get(), w, h, pixels)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": libpng failed to write the image"));
  }
  if (std::fclose(file.release()) != 0) return absl::InvalidArgumentError(absl::StrCat(path, ": write failed"));
  return absl::OkStatus();
}

}  // namespace relayplan::client
