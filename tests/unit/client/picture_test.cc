#include "client/picture.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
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

TEST(PictureTest, PlanDrawsPathsRelaysAndServices) {
  v1::Plan plan;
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
  auto scene = MapScene(SmallGrid());
  ASSERT_TRUE(scene.ok());
  const v1::RelayTree tree = SmallTree();
  AddPlan(*scene, plan, &tree);
  const std::string svg = RenderSvg(*scene);
  EXPECT_THAT(svg, HasSubstr("mission 42.0 s"));
  EXPECT_THAT(svg, HasSubstr("relay: robot r0"));
  EXPECT_THAT(svg, HasSubstr("goal g1 served by r0"));
  EXPECT_THAT(svg, HasSubstr("<polyline"));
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
