#include "client/picture.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// 20 x 10 cells at 0.5 m: free, a wall column at x = 10 (rows 0..6), one
// unknown cell at (0, 9).
v1::OccupancyGrid SmallGrid() {
  v1::OccupancyGrid grid;
  grid.set_width(20);
  grid.set_height(10);
  grid.set_resolution_m(0.5);
  std::string data(200, '\0');
  for (int y = 0; y < 7; ++y) data[y * 20 + 10] = 100;
  data[9 * 20 + 0] = static_cast<char>(-1);
  grid.set_data(data);
  return grid;
}

v1::Point2 P(double x, double y) {
  v1::Point2 p;
  p.set_x(x);
  p.set_y(y);
  return p;
}

v1::RelayTree SmallTree() {
  v1::RelayTree tree;
  *tree.mutable_base_station() = P(1.25, 1.25);
  *tree.mutable_base_station_cell()->mutable_position() = P(1.25, 1.25);
  tree.set_comm_range_m(3.0);
  for (int i = 0; i < 3; ++i) {
    v1::Goal* goal = tree.add_goals();
    goal->set_id(absl::StrCat("g", i));
    *goal->mutable_position() = P(8.0 + i, 4.0);
  }
  v1::Cluster* bs_cluster = tree.add_clusters();
  bs_cluster->set_id(0);
  bs_cluster->set_at_base_station(true);
  bs_cluster->add_goal_indices(0);
  v1::Cluster* cluster = tree.add_clusters();
  cluster->set_id(1);
  *cluster->mutable_x_mc()->mutable_position() = P(7.25, 4.25);
  *cluster->add_chain()->mutable_position() = P(4.25, 4.25);
  cluster->add_goal_indices(1);
  cluster->set_relays_required(2);
  v1::UnservedGoal* unserved = tree.add_unserved();
  unserved->set_goal_index(2);
  unserved->set_reason(v1::UNSERVED_REASON_BLOCKED_CELL);
  return tree;
}

TEST(PictureTest, MapSceneColoursCellsByOccupancy) {
  auto scene = MapScene(SmallGrid());
  ASSERT_TRUE(scene.ok()) << scene.status();
  EXPECT_EQ(scene->cells[0], kFreeColour);
  EXPECT_EQ(scene->cells[10], kBlockedColour);
  EXPECT_EQ(scene->cells[9 * 20], kUnknownColour);
  EXPECT_GE(scene->pixels_per_cell, 1);
}

TEST(PictureTest, MapSceneRefusesWrongDataSize) {
  v1::OccupancyGrid grid = SmallGrid();
  grid.set_data(std::string(199, '\0'));
  auto scene = MapScene(grid);
  EXPECT_EQ(scene.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(scene.status().message()), HasSubstr("199 bytes"));
}

TEST(PictureTest, RasterPutsGridRowZeroAtTheBottom) {
  auto scene = MapScene(SmallGrid());
  ASSERT_TRUE(scene.ok());
  const std::vector<uint8_t> rgb = RenderRgb(*scene);
  const int w = ImageWidth(*scene);
  const int h = ImageHeight(*scene);
  ASSERT_EQ(rgb.size(), static_cast<size_t>(w * h * 3));
  const int ppc = scene->pixels_per_cell;
  // Grid cell (10, 0) is blocked: the bottom image row.
  const size_t bottom = (static_cast<size_t>(h - 1) * w + 10 * ppc) * 3;
  EXPECT_EQ(rgb[bottom], kBlockedColour.r);
  // Grid cell (0, 9) is unknown: the top-left pixel.
  EXPECT_EQ(rgb[0], kUnknownColour.r);
}

TEST(PictureTest, TreeSvgHasTheExpectedElements) {
  auto scene = MapScene(SmallGrid());
  ASSERT_TRUE(scene.ok());
  AddRelayTree(*scene, SmallTree());
  const std::string svg = RenderSvg(*scene);
  EXPECT_THAT(svg, StartsWith("<svg xmlns=\"http://www.w3.org/2000/svg\""));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_THAT(svg, HasSubstr("<polyline"));   // the chain and goal links
  EXPECT_THAT(svg, HasSubstr("<polygon"));    // x_mc diamond, BS star
  EXPECT_THAT(svg, HasSubstr("<circle"));     // goals
  EXPECT_THAT(svg, HasSubstr("<path d="));    // the unserved goal's cross
  EXPECT_THAT(svg, HasSubstr("x_mc of cluster 1"));
  EXPECT_THAT(svg, HasSubstr("goal g2: blocked cell"));
  EXPECT_THAT(svg, HasSubstr("relay tree: 3 goals, 2 clusters"));
  // Every opened element is closed or self-closed: count tags.
  size_t opened = 0;
  size_t closed = 0;
  for (size_t i = 0; i + 1 < svg.size(); ++i) {
    if (svg[i] == '<' && svg[i + 1] != '/') ++opened;
    if ((svg[i] == '<' && svg[i + 1] == '/') || (svg[i] == '/' && svg[i + 1] == '>')) ++closed;
  }
  EXPECT_EQ(opened, closed);
}

v1::Plan SmallPlan() {
  v1::Plan plan;
  plan.set_strategy(v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  plan.set_execution(v1::EXECUTION_MODE_PIPELINED);
  plan.set_mission_time_s(42.0);
  v1::RobotSchedule* robot = plan.add_robots();
  robot->set_robot_id("r0");
  v1::Segment* leg = robot->add_segments();
  *leg->mutable_leg()->add_path() = P(1.25, 1.25);
  *leg->mutable_leg()->add_path() = P(4.25, 4.25);
  leg->set_role(v1::ROLE_RELAY);
  v1::Segment* stay = robot->add_segments();
  *stay->mutable_stay()->mutable_position() = P(4.25, 4.25);
  stay->set_role(v1::ROLE_RELAY);
  v1::GoalService* service = plan.add_services();
  service->set_goal_index(1);
  service->set_goal_id("g1");
  service->set_robot_id("r0");
  v1::UnservedGoal* unserved = plan.add_unserved();
  unserved->set_goal_index(2);
  unserved->set_reason(v1::UNSERVED_REASON_BLOCKED_CELL);
  return plan;
}

// The plan's title (the mission summary) and legend, as the SVG's text.
constexpr char kPlanTitle[] =
    "plan on small.yaml: strategy C1 pipelined, 1 robots, 3 goals (1 served, 1 unserved), 1 relay posts, "
    "mission 42.0 s (lower bound 0.0 s)";
const std::vector<std::string> kPlanLegend = {
    "base station",
    "goals of cluster 0 (at the BS) (1)",
    "goals of cluster 1 (1)",
    "relay posts (1, in the robot's colour)",
    "unserved goals (1)",
    "path of robot r0",
};

absl::StatusOr<Scene> SmallPlanScene() {
  auto scene = MapScene(SmallGrid());
  if (!scene.ok()) return scene.status();
  scene->map_name = "small.yaml";
  const v1::RelayTree tree = SmallTree();
  AddPlan(*scene, SmallPlan(), &tree);
  return scene;
}

TEST(PictureTest, PlanDrawsPathsRelaysAndServices) {
  auto scene = SmallPlanScene();
  ASSERT_TRUE(scene.ok());
  const std::string svg = RenderSvg(*scene);
  EXPECT_THAT(svg, HasSubstr("relay: robot r0"));
  // Served goals in their cluster's colour.
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("fill=\"#%02x%02x%02x\" stroke=\"#000000\"><title>goal g1 (cluster 1) "
                                             "served by r0 at 0.0 s</title>",
                                             PaletteColour(1).r, PaletteColour(1).g, PaletteColour(1).b)));
  EXPECT_THAT(svg, HasSubstr("<polyline"));
}

TEST(PictureTest, PlanSvgHasTitleAndLegendText) {
  auto scene = SmallPlanScene();
  ASSERT_TRUE(scene.ok());
  EXPECT_EQ(scene->title, kPlanTitle);
  const std::string svg = RenderSvg(*scene);
  EXPECT_THAT(svg, HasSubstr(absl::StrCat("<text x=\"4\" y=\"17\" font-size=\"14\">", kPlanTitle, "</text>")));
  ASSERT_EQ(scene->legend.size(), kPlanLegend.size());
  for (size_t i = 0; i < kPlanLegend.size(); ++i) {
    EXPECT_EQ(scene->legend[i].text, kPlanLegend[i]);
    EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<text x=\"22\" y=\"%d\">%s</text>", i * kLegendRowPx + 12,
                                               kPlanLegend[i])));
  }
  EXPECT_THAT(svg, HasSubstr("<g id=\"legend\""));
}

// The SVG has the PNG's layout: header, map, legend; nothing else.
TEST(PictureTest, PlanSvgHasThePngsSize) {
  auto scene = SmallPlanScene();
  ASSERT_TRUE(scene.ok());
  const std::string svg = RenderSvg(*scene);
  const int w = ImageWidth(*scene);
  const int h = ImageHeight(*scene);
  const int map_h = scene->height * scene->pixels_per_cell;
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\"", w, h, w, h)));
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<g id=\"map\" transform=\"translate(0,26)\">\n"
                                             "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\"",
                                             w, map_h)));
  EXPECT_THAT(svg, HasSubstr(absl::StrFormat("<g id=\"legend\" transform=\"translate(0,%d)\">",
                                             LegendRowTopPx(*scene, 0))));
}

TEST(PictureTest, PlanPngHasTitleTextAndLegendSwatches) {
  auto scene = SmallPlanScene();
  ASSERT_TRUE(scene.ok());
  const std::vector<uint8_t> rgb = RenderRgb(*scene);
  const int w = ImageWidth(*scene);
  const int map_h = scene->height * scene->pixels_per_cell;
  // Header, map, gap, one row per legend entry.
  EXPECT_EQ(ImageHeight(*scene), 26 + map_h + 8 + 18 * static_cast<int>(kPlanLegend.size()));
  ASSERT_EQ(rgb.size(), static_cast<size_t>(w) * ImageHeight(*scene) * 3);
  auto pixel = [&](int x, int y) {
    const size_t at = (static_cast<size_t>(y) * w + x) * 3;
    return Rgb{rgb[at], rgb[at + 1], rgb[at + 2]};
  };
  // The legend symbols: the centre of each 12 x 12 box (x = 4, y = row top + 1)
  // has the entry's colour.
  const std::vector<Rgb> colours = {Rgb{220, 30, 30}, PaletteColour(0), PaletteColour(1), Rgb{200, 200, 200},
                                    Rgb{0, 0, 0}, PaletteColour(0)};
  for (size_t i = 0; i < colours.size(); ++i) {
    const int row_top = 26 + map_h + 8 + 18 * static_cast<int>(i);
    EXPECT_EQ(LegendRowTopPx(*scene, static_cast<int>(i)), row_top);
    EXPECT_EQ(scene->legend[i].colour, colours[i]) << i;
    EXPECT_EQ(pixel(4 + 6, row_top + 1 + 6), colours[i]) << "legend entry " << i;
    // Left of the box is background.
    EXPECT_EQ(pixel(1, row_top + 7), (Rgb{255, 255, 255})) << i;
  }
  // The title's first letter, "P", in the 5 x 7 font: one line at scale 2 or
  // 1 when it fits in the width less 8 px (centred in the header), else two
  // lines at scale 1 from y = 4.
  const int title_px = static_cast<int>(std::string(kPlanTitle).size()) * 6;
  const int scale = title_px * 2 <= w - 8 ? 2 : 1;
  const int top = title_px <= w - 8 ? (26 - 7 * scale) / 2 : 4;
  const char* kP[7] = {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."};
  for (int row = 0; row < 7; ++row) {
    for (int col = 0; col < 5; ++col) {
      const Rgb expected = kP[row][col] == '#' ? Rgb{0, 0, 0} : Rgb{255, 255, 255};
      EXPECT_EQ(pixel(4 + col * scale, top + row * scale), expected) << row << "," << col;
    }
  }
  // The map starts below the header: its top-left cell is grid cell (0, 9), unknown.
  EXPECT_EQ(pixel(0, 26), kUnknownColour);
}

TEST(PictureTest, PngFileHasSignatureAndSize) {
  auto scene = MapScene(SmallGrid());
  ASSERT_TRUE(scene.ok());
  AddRelayTree(*scene, SmallTree());
  const std::string path = ::testing::TempDir() + "/picture_test.png";
  ASSERT_TRUE(WritePng(*scene, path).ok());
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 33u);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_TRUE(std::equal(signature, signature + 8, bytes.begin()));
  EXPECT_EQ(std::string(bytes.begin() + 12, bytes.begin() + 16), "IHDR");
  auto be32 = [&](size_t at) {
    return (uint32_t{bytes[at]} << 24) | (uint32_t{bytes[at + 1]} << 16) | (uint32_t{bytes[at + 2]} << 8) |
           uint32_t{bytes[at + 3]};
  };
  EXPECT_EQ(be32(16), static_cast<uint32_t>(ImageWidth(*scene)));
  EXPECT_EQ(be32(20), static_cast<uint32_t>(ImageHeight(*scene)));
  EXPECT_EQ(bytes[24], 8);  // bit depth
  EXPECT_EQ(bytes[25], 2);  // colour type RGB
  std::filesystem::remove(path);
}

TEST(PictureTest, UnwritablePathIsInvalidArgumentNamingIt) {
  auto scene = MapScene(SmallGrid());
  ASSERT_TRUE(scene.ok());
  const absl::Status png = WritePng(*scene, "/nonexistent-dir/x.png");
  EXPECT_EQ(png.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(png.message()), HasSubstr("/nonexistent-dir/x.png"));
  EXPECT_EQ(WriteSvg(*scene, "/nonexistent-dir/x.svg").code(), absl::StatusCode::kInvalidArgument);
}

TEST(PictureTest, FieldHeatColoursReachedCells) {
  auto scene = MapScene(SmallGrid());
  ASSERT_TRUE(scene.ok());
  std::vector<float> values(200, std::numeric_limits<float>::infinity());
  values[0] = 0.0f;
  values[1] = 2.0f;
  ASSERT_TRUE(AddFieldHeat(*scene, values, P(0.25, 0.25)).ok());
  EXPECT_EQ(scene->cells[0], HeatColour(0.0));
  EXPECT_EQ(scene->cells[1], HeatColour(1.0));
  EXPECT_EQ(scene->cells[2], kFreeColour);
  EXPECT_EQ(AddFieldHeat(*scene, std::vector<float>(3), P(0, 0)).code(), absl::StatusCode::kInvalidArgument);
}

TEST(PictureTest, HeatColourRampIsClamped) {
  EXPECT_EQ(HeatColour(-1.0), HeatColour(0.0));
  EXPECT_EQ(HeatColour(7.0), HeatColour(1.0));
  EXPECT_FALSE(HeatColour(0.0) == HeatColour(1.0));
}

}  // namespace
}  // namespace relayplan::client
