#include "core/grid/map_loader.h"

#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/paths.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr absl::StatusCode kInvalid = absl::StatusCode::kInvalidArgument;

// A fresh folder per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("relayplan_grid_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string Write(const std::string& name, const std::string& contents) const {
    const std::string path = File(name);
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    std::ofstream out(path, std::ios::binary);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    return path;
  }

 private:
  std::filesystem::path path_;
};

std::string Pgm(int width, int height, const std::vector<int>& pixels, int maxval = 255) {
  std::string out = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n" + std::to_string(maxval) + "\n";
  for (const int p : pixels) {
    if (maxval > 255) out.push_back(static_cast<char>(p >> 8));
    out.push_back(static_cast<char>(p & 0xff));
  }
  return out;
}

std::string Yaml(const std::string& image, const std::string& extra = "", double free_thresh = 0.196) {
  return "image: " + image + "\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n" +
         "free_thresh: " + std::to_string(free_thresh) + "\n" + extra;
}

RosMapMetadata Params(MapMode mode = MapMode::kTrinary, bool negate = false) {
  RosMapMetadata metadata;
  metadata.resolution = 0.1;
  metadata.mode = mode;
  metadata.negate = negate;
  return metadata;
}

std::vector<int> Values(const OccupancyMessage& message) { return {message.data.begin(), message.data.end()}; }

// Writes a PNG with libpng; rows are top first, samples as given (16-bit
// samples big-endian in `bytes`).
struct PngSpec {
  int width = 0;
  int height = 0;
  int color_type = PNG_COLOR_TYPE_GRAY;
  int bit_depth = 8;
  std::vector<unsigned char> bytes;  // packed rows
  std::vector<png_color> palette;
  std::vector<png_byte> transparency;
};

bool WritePngRows(png_structp png, png_infop info, const PngSpec& spec, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, spec.width, spec.height, spec.bit_depth, spec.color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!spec.palette.empty()) png_set_PLTE(png, info, spec.palette.data(), static_cast<int>(spec.palette.size()));
  if (!spec.transparency.empty()) {
    png_set_tRNS(png, info, spec.transparency.data(), static_cast<int>(spec.transparency.size()), nullptr);
  }
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

void WritePng(const std::string& path, const PngSpec& spec) {
  FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, file);
  const size_t row_bytes = spec.bytes.size() / spec.height;
  std::vector<png_bytep> rows;
  std::vector<unsigned char> copy = spec.bytes;
  for (int r = 0; r < spec.height; ++r) rows.push_back(copy.data() + r * row_bytes);
  const bool ok = WritePngRows(png, info, spec, rows.data());
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
  ASSERT_TRUE(ok);
}

absl::StatusOr<OccupancyMessage> LoadPng(const TempDir& dir, const PngSpec& spec, const RosMapMetadata& params) {
  const std::string path = dir.File("image.png");
  WritePng(path, spec);
  return LoadRosMapImage(path, params);
}

// ---------------------------------------------------------------------------
// The shared maps (MAPS.md).

struct SharedMap {
  std::string file;
  int width;
  int height;
  double resolution;
  MapOrigin origin;
  double occupied_percent;
  double free_percent;
  double unknown_percent;
};

class SharedMapTest : public ::testing::TestWithParam<SharedMap> {};

TEST_P(SharedMapTest, LoadsWithTheStatedSizeOriginAndShares) {
  const SharedMap& expected = GetParam();
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message,
                       LoadMapFile(relayplan::testing::SharedMapsDir() + "/" + expected.file));
  EXPECT_EQ(message.width, expected.width);
  EXPECT_EQ(message.height, expected.height);
  EXPECT_DOUBLE_EQ(message.resolution, expected.resolution);
  EXPECT_EQ(message.origin, expected.origin);
  int64_t occupied = 0, free = 0, unknown = 0;
  for (const int8_t v : message.data) {
    if (v == 100) ++occupied;
    if (v == 0) ++free;
    if (v == -1) ++unknown;
  }
  const double cells = static_cast<double>(message.data.size());
  EXPECT_EQ(occupied + free + unknown, static_cast<int64_t>(message.data.size())) << "trinary values only";
  EXPECT_NEAR(100.0 * occupied / cells, expected.occupied_percent, 0.1);
  EXPECT_NEAR(100.0 * free / cells, expected.free_percent, 0.1);
  EXPECT_NEAR(100.0 * unknown / cells, expected.unknown_percent, 0.1);
  ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
  EXPECT_EQ(grid.unknown_cells(), unknown);
  EXPECT_EQ(grid.blocked_cells(), occupied);
}

INSTANTIATE_TEST_SUITE_P(
    Maps, SharedMapTest,
    ::testing::Values(SharedMap{"willow_garage/willow-2010-02-18-0.10.yaml", 566, 608, 0.10, {0, 0, 0}, 0.2, 31.7, 68.1},
                      SharedMap{"uos_avz/avz.yaml", 975, 477, 0.05, {0, 0, 0}, 2.3, 32.4, 65.4},
                      SharedMap{"nav2_warehouse/warehouse.yaml", 1006, 1674, 0.03, {-15.1, -25, 0}, 1.8, 84.5, 13.7},
                      SharedMap{"movingai/room-64-64-16.map", 64, 64, 0.2, {0, 0, 0}, 448 * 100.0 / 4096,
                                3648 * 100.0 / 4096, 0.0}));

TEST(SharedMapTest, MovingAiRoomHasTheExactCounts) {
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message,
                       LoadMovingAiMap(relayplan::testing::SharedMapsDir() + "/movingai/room-64-64-16.map", 0.5));
  EXPECT_DOUBLE_EQ(message.resolution, 0.5);
  ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
  EXPECT_EQ(grid.free_cells(), 3648);
  EXPECT_EQ(grid.blocked_cells(), 448);
}

TEST(SharedMapTest, ReportsTheThresholdsUsed) {
  RosMapMetadata metadata;
  ASSERT_OK(LoadRosMap(relayplan::testing::SharedMapsDir() + "/nav2_warehouse/warehouse.yaml", &metadata));
  EXPECT_DOUBLE_EQ(metadata.free_thresh, 0.1);
  EXPECT_DOUBLE_EQ(metadata.occupied_thresh, 0.65);
  EXPECT_EQ(metadata.mode, MapMode::kTrinary);
  EXPECT_FALSE(metadata.negate);
  EXPECT_THAT(metadata.image, HasSubstr("nav2_warehouse/warehouse.pgm"));
}

// ---------------------------------------------------------------------------
// map_server's occupancy rules.

TEST(RosImageTest, TrinaryComparesThresholdsAsDoubles) {
  const TempDir dir;
  const std::string image = dir.Write("m.pgm", Pgm(7, 1, {0, 89, 90, 205, 206, 254, 255}));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMapImage(image, Params()));
  // 205 gives occ = 50/255 = 0.19608, just above free_thresh 0.196: unknown.
  EXPECT_THAT(Values(message), ElementsAre(100, 100, -1, -1, 0, 0, 0));
}

TEST(RosImageTest, NegateSwapsBlackAndWhite) {
  const TempDir dir;
  const std::string image = dir.Write("m.pgm", Pgm(6, 1, {0, 49, 50, 165, 166, 255}));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMapImage(image, Params(MapMode::kTrinary, true)));
  EXPECT_THAT(Values(message), ElementsAre(0, 0, -1, -1, 100, 100));
}

TEST(RosImageTest, ThresholdsComeFromTheYaml) {
  const TempDir dir;
  dir.Write("m.pgm", Pgm(3, 1, {205, 230, 240}));
  // free_thresh 0.1: occ(230) = 0.098 is free, occ(205) = 0.196 unknown.
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMap(dir.Write("m.yaml", Yaml("m.pgm", "", 0.1))));
  EXPECT_THAT(Values(message), ElementsAre(-1, 0, 0));
}

TEST(RosImageTest, ScaleModeInterpolatesAndTruncates) {
  const TempDir dir;
  const std::string image = dir.Write("m.pgm", Pgm(7, 1, {0, 60, 100, 128, 150, 200, 254}));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMapImage(image, Params(MapMode::kScale)));
  // 99 * (occ - 0.196) / (0.65 - 0.196), truncated, between the thresholds.
  EXPECT_THAT(Values(message), ElementsAre(100, 100, 89, 65, 47, 4, 0));
}

TEST(RosImageTest, RawModeCopiesValuesAndMakesLargeOnesUnknown) {
  const TempDir dir;
  const std::string image = dir.Write("m.pgm", Pgm(5, 1, {0, 37, 100, 101, 255}));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMapImage(image, Params(MapMode::kRaw)));
  EXPECT_THAT(Values(message), ElementsAre(0, 37, 100, -1, -1));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage negated, LoadRosMapImage(image, Params(MapMode::kRaw, true)));
  EXPECT_THAT(Values(negated), ElementsAre(-1, -1, -1, -1, 0));
}

TEST(RosImageTest, FileRowZeroIsTheTopRow) {
  const TempDir dir;
  // Top row: black, white; bottom row: white, white.
  const std::string image = dir.Write("m.pgm", Pgm(2, 2, {0, 255, 255, 255}));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMapImage(image, Params()));
  // Grid row 0 (the bottom) first.
  EXPECT_THAT(Values(message), ElementsAre(0, 0, 100, 0));
}

TEST(RosImageTest, PlainPgmWithCommentsEverywhere) {
  const TempDir dir;
  const std::string image =
      dir.Write("m.pgm", "P2\n# creator\n3 # width\n# height next\n2\n255 # maxval\n0 254 205\n255\t0\n\n254\n");
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMapImage(image, Params()));
  EXPECT_EQ(message.width, 3);
  EXPECT_EQ(message.height, 2);
  EXPECT_THAT(Values(message), ElementsAre(0, 100, 0, 100, 0, -1));
}

TEST(RosImageTest, BinaryPgmCommentBetweenMagicAndSize) {
  const TempDir dir;
  const std::string image =
      dir.Write("m.pgm", std::string("P5\n# CREATOR: GIMP PNM Filter Version 1.1\n2 1\n255\n\x00\xfe", 52));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMapImage(image, Params()));
  EXPECT_THAT(Values(message), ElementsAre(100, 0));
}

TEST(RosImageTest, SixteenBitAndOtherMaxvalPgmsAreScaled) {
  const TempDir dir;
  ASSERT_OK_AND_ASSIGN(OccupancyMessage wide,
                       LoadRosMapImage(dir.Write("a.pgm", Pgm(3, 1, {0, 205 * 257, 65535}, 65535)), Params()));
  EXPECT_THAT(Values(wide), ElementsAre(100, -1, 0));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage odd,
                       LoadRosMapImage(dir.Write("b.pgm", Pgm(3, 1, {0, 500, 1000}, 1000)), Params()));
  EXPECT_THAT(Values(odd), ElementsAre(100, -1, 0));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage small,
                       LoadRosMapImage(dir.Write("c.pgm", Pgm(2, 1, {0, 15}, 15)), Params()));
  EXPECT_THAT(Values(small), ElementsAre(100, 0));
}

TEST(RosPngTest, GreyEightAndSixteenBitAndOneBit) {
  const TempDir dir;
  PngSpec grey{3, 1, PNG_COLOR_TYPE_GRAY, 8, {0, 205, 254}, {}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage eight, LoadPng(dir, grey, Params()));
  EXPECT_THAT(Values(eight), ElementsAre(100, -1, 0));

  PngSpec wide{3, 1, PNG_COLOR_TYPE_GRAY, 16, {0x00, 0x00, 0xcd, 0xcd, 0xff, 0xff}, {}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage sixteen, LoadPng(dir, wide, Params()));
  EXPECT_THAT(Values(sixteen), ElementsAre(100, -1, 0));

  PngSpec bits{2, 2, PNG_COLOR_TYPE_GRAY, 1, {0x40, 0x80}, {}, {}};  // rows: 0 1 / 1 0
  ASSERT_OK_AND_ASSIGN(OccupancyMessage one_bit, LoadPng(dir, bits, Params()));
  EXPECT_THAT(Values(one_bit), ElementsAre(0, 100, 100, 0));
}

TEST(RosPngTest, RgbAveragesTheChannels) {
  const TempDir dir;
  PngSpec rgb{4, 1, PNG_COLOR_TYPE_RGB, 8, {255, 0, 0, 254, 254, 254, 205, 205, 205, 255, 255, 0}, {}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadPng(dir, rgb, Params()));
  // Means 85, 254, 205, 170.
  EXPECT_THAT(Values(message), ElementsAre(100, 0, -1, -1));
}

TEST(RosPngTest, RgbaAveragesAlphaInTrinaryModeAsMapServerDoes) {
  const TempDir dir;
  PngSpec rgba{3, 1, PNG_COLOR_TYPE_RGBA, 8, {205, 205, 205, 255, 0, 0, 0, 255, 255, 255, 255, 0}, {}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadPng(dir, rgba, Params()));
  // Means over four channels: 217.5 (free), 63.75 (occupied), 191.25 (unknown).
  EXPECT_THAT(Values(message), ElementsAre(0, 100, -1));
}

TEST(RosPngTest, ScaleModeIgnoresAlphaInTheMeanAndMakesTransparentUnknown) {
  const TempDir dir;
  PngSpec rgba{3, 1, PNG_COLOR_TYPE_RGBA, 8, {128, 128, 128, 255, 128, 128, 128, 0, 0, 0, 0, 0}, {}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadPng(dir, rgba, Params(MapMode::kScale)));
  // A transparent pixel is unknown only in the band between the thresholds.
  EXPECT_THAT(Values(message), ElementsAre(65, -1, 100));
}

TEST(RosPngTest, GreyAlphaCountsAsThreeGreysAndAlpha) {
  const TempDir dir;
  PngSpec grey_alpha{3, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {205, 255, 0, 0, 128, 255}, {}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage trinary, LoadPng(dir, grey_alpha, Params()));
  // (3 * 205 + 255) / 4 = 217.5 free; 0 occupied; (3 * 128 + 255) / 4 = 159.75 unknown.
  EXPECT_THAT(Values(trinary), ElementsAre(0, 100, -1));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage scale, LoadPng(dir, grey_alpha, Params(MapMode::kScale)));
  // 205 opaque lies just inside the band: trunc(99 * 0.00002) = 0.
  EXPECT_THAT(Values(scale), ElementsAre(0, 100, 65));
}

TEST(RosPngTest, SixteenBitRgba) {
  const TempDir dir;
  PngSpec rgba{1, 2, PNG_COLOR_TYPE_RGBA, 16,
               {0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0xff, 0xff,   // grey 128.5, opaque
                0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0xff}, {}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadPng(dir, rgba, Params(MapMode::kScale)));
  // Bottom row (black) first; 0x8080 / 257 = 128 on the 0..255 scale.
  EXPECT_THAT(Values(message), ElementsAre(100, 65));
}

TEST(RosPngTest, PaletteIsExpandedToItsColours) {
  const TempDir dir;
  PngSpec palette{4, 1, PNG_COLOR_TYPE_PALETTE, 8, {0, 1, 2, 3}, {{0, 0, 0}, {255, 255, 255}, {205, 205, 205}, {128, 128, 128}}, {}};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadPng(dir, palette, Params()));
  EXPECT_THAT(Values(message), ElementsAre(100, 0, -1, -1));
  // With tRNS, entry 3 is transparent: unknown in scale mode.
  palette.transparency = {255, 255, 255, 0};
  ASSERT_OK_AND_ASSIGN(OccupancyMessage scale, LoadPng(dir, palette, Params(MapMode::kScale)));
  EXPECT_THAT(Values(scale), ElementsAre(100, 0, 0, -1));
}

// ---------------------------------------------------------------------------
// YAML.

TEST(RosYamlTest, QuotedStringsAnyKeyOrderYawAndRelativeImage) {
  const TempDir dir;
  dir.Write("images/m.pgm", Pgm(2, 1, {0, 254}));
  const std::string yaml = dir.Write("m.yaml",
                                     "free_thresh: '0.196'\n"
                                     "origin: [\"1.5\", -2, 0.5]\n"
                                     "negate: \"0\"\n"
                                     "occupied_thresh: 0.65  # a comment\n"
                                     "image: \"images/m.pgm\"\n"
                                     "resolution: '0.25'\n");
  RosMapMetadata metadata;
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMap(yaml, &metadata));
  EXPECT_EQ(metadata.mode, MapMode::kTrinary);
  EXPECT_DOUBLE_EQ(message.resolution, 0.25);
  EXPECT_EQ(message.origin, (MapOrigin{1.5, -2.0, 0.5}));
  EXPECT_THAT(Values(message), ElementsAre(100, 0));
  EXPECT_EQ(metadata.image, dir.File("images/m.pgm"));
}

TEST(RosYamlTest, YawIsAppliedByTheGrid) {
  const TempDir dir;
  dir.Write("m.pgm", Pgm(2, 2, {0, 0, 0, 0}));
  const std::string yaml = dir.Write(
      "m.yaml", "image: m.pgm\nresolution: 1.0\norigin: [1.0, 2.0, 1.5707963267948966]\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMap(yaml));
  EXPECT_DOUBLE_EQ(message.origin.yaw, std::numbers::pi / 2);
  ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
  const Point2 centre = grid.CellCentre(Cell{1, 0});
  // Grid +x is world +y after the quarter turn.
  EXPECT_NEAR(centre.x, 1.0 - 0.5, 1e-12);
  EXPECT_NEAR(centre.y, 2.0 + 1.5, 1e-12);
}

TEST(RosYamlTest, NegateTrueAndModesByName) {
  const TempDir dir;
  dir.Write("m.pgm", Pgm(2, 1, {0, 128}));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage negated,
                       LoadRosMap(dir.Write("a.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\n"
                                                      "negate: true\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")));
  EXPECT_THAT(Values(negated), ElementsAre(0, -1));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage scale, LoadRosMap(dir.Write("b.yaml", Yaml("m.pgm", "mode: Scale\n"))));
  EXPECT_THAT(Values(scale), ElementsAre(100, 65));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage raw, LoadRosMap(dir.Write("c.yaml", Yaml("m.pgm", "mode: raw\n"))));
  EXPECT_THAT(Values(raw), ElementsAre(0, -1));
}

TEST(RosYamlTest, AbsoluteImagePath) {
  const TempDir dir;
  const std::string image = dir.Write("elsewhere/m.pgm", Pgm(1, 1, {0}));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadRosMap(dir.Write("maps/m.yaml", Yaml(image))));
  EXPECT_THAT(Values(message), ElementsAre(100));
}

struct BadYaml {
  std::string name;
  std::string text;
  std::string fragment;
};

class BadYamlTest : public ::testing::TestWithParam<BadYaml> {};

TEST_P(BadYamlTest, GivesInvalidArgumentNamingFileAndReason) {
  const TempDir dir;
  dir.Write("m.pgm", Pgm(1, 1, {0}));
  const std::string yaml = dir.Write("bad.yaml", GetParam().text);
  EXPECT_THAT(LoadRosMap(yaml), StatusIs(kInvalid, AllOf(HasSubstr("bad.yaml"), HasSubstr(GetParam().fragment))));
}

const char kGood[] = "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

INSTANTIATE_TEST_SUITE_P(
    Inputs, BadYamlTest,
    ::testing::Values(
        BadYaml{"NonNumericResolution", "image: m.pgm\nresolution: fine\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                                        "free_thresh: 0.196\n", "'resolution' is not a number"},
        BadYaml{"NegativeResolution", "image: m.pgm\nresolution: -0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                                      "free_thresh: 0.196\n", "'resolution' must be positive"},
        BadYaml{"InfiniteResolution", "image: m.pgm\nresolution: .inf\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                                      "free_thresh: 0.196\n", "finite"},
        BadYaml{"MissingOrigin", "image: m.pgm\nresolution: 0.1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
                "missing key 'origin'"},
        BadYaml{"MissingImage", "resolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
                "missing key 'image'"},
        BadYaml{"MissingThreshold", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nfree_thresh: 0.196\n",
                "missing key 'occupied_thresh'"},
        BadYaml{"ShortOrigin", "image: m.pgm\nresolution: 0.1\norigin: [0, 0]\noccupied_thresh: 0.65\n"
                               "free_thresh: 0.196\n", "[x, y, yaw]"},
        BadYaml{"NonNumericOrigin", "image: m.pgm\nresolution: 0.1\norigin: [0, north, 0]\noccupied_thresh: 0.65\n"
                                    "free_thresh: 0.196\n", "'origin[1]' is not a number"},
        BadYaml{"ThresholdAboveOne", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 1.5\n"
                                     "free_thresh: 0.196\n", "'occupied_thresh' must be in [0, 1]"},
        BadYaml{"NegativeFreeThreshold", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                                         "free_thresh: -0.1\n", "'free_thresh' must be in [0, 1]"},
        BadYaml{"FreeAboveOccupied", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.3\n"
                                     "free_thresh: 0.3\n", "must be below 'occupied_thresh'"},
        BadYaml{"BadMode", std::string(kGood) + "mode: fancy\n", "'mode' must be trinary, scale or raw"},
        BadYaml{"BadNegate", std::string(kGood) + "negate: perhaps\n", "'negate' must be 0 or 1"},
        BadYaml{"SyntaxError", "image: [m.pgm\nresolution: 0.1\n", "YAML syntax error"},
        BadYaml{"NotAMapping", "- image\n- m.pgm\n", "not a mapping"},
        BadYaml{"Empty", "", "not a mapping"},
        BadYaml{"MissingImageFile", "image: absent.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
                                    "free_thresh: 0.196\n", "absent.pgm: file not found"}),
    [](const ::testing::TestParamInfo<BadYaml>& info) { return info.param.name; });

// ---------------------------------------------------------------------------
// Corrupt and hostile images.

struct BadImage {
  std::string name;
  std::string bytes;
  std::string fragment;
};

class BadImageTest : public ::testing::TestWithParam<BadImage> {};

TEST_P(BadImageTest, GivesInvalidArgumentNamingFileAndReason) {
  const TempDir dir;
  const std::string image = dir.Write("bad.pgm", GetParam().bytes);
  EXPECT_THAT(LoadRosMapImage(image, Params()),
              StatusIs(kInvalid, AllOf(HasSubstr("bad.pgm"), HasSubstr(GetParam().fragment))));
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, BadImageTest,
    ::testing::Values(BadImage{"Empty", "", "empty file"},
                      BadImage{"WrongMagic", "GIF89a....", "wrong magic number"},
                      BadImage{"ColourPpm", "P6\n1 1\n255\n\x01\x02\x03", "wrong magic number"},
                      BadImage{"MagicGlued", "P55 1 1\n255\n\x01", "wrong magic number"},
                      BadImage{"TruncatedHeader", "P5\n10", "truncated or malformed PGM header (height)"},
                      BadImage{"NonNumericWidth", "P5\nten 10\n255\n", "malformed PGM header (width)"},
                      BadImage{"TruncatedRaster", Pgm(4, 4, {0, 0, 0, 0, 0}).substr(0, 16), "truncated: pixel data"},
                      BadImage{"NoRaster", "P5 2 2 255", "truncated: no pixel data"},
                      BadImage{"HugeDimensions", "P5\n100000 100000\n255\n\x00", "absurd dimensions"},
                      BadImage{"OverflowingWidth", "P5\n99999999999999999999 1\n255\n\x00", "absurd PGM width"},
                      BadImage{"ZeroWidth", "P5\n0 1\n255\n", "at least 1 x 1"},
                      BadImage{"ZeroMaxval", "P5\n1 1\n0\n\x00", "maxval must be 1..65535"},
                      BadImage{"HugeMaxval", "P5\n1 1\n70000\n\x00\x00", "maxval must be 1..65535"},
                      BadImage{"SampleAboveMaxval", "P5\n1 1\n100\n\xc8", "exceeds maxval"},
                      BadImage{"TruncatedPlain", "P2\n3 1\n255\n0 1\n", "truncated: found 2 samples"},
                      BadImage{"GarbagePlain", "P2\n3 1\n255\n0 x 1\n", "malformed sample 1"},
                      BadImage{"PlainAboveMaxval", "P2\n2 1\n10\n0 11\n", "exceeds maxval"},
                      BadImage{"TruncatedPng", std::string("\x89PNG\r\n\x1a\n\x00\x00", 10), "bad PNG"}),
    [](const ::testing::TestParamInfo<BadImage>& info) { return info.param.name; });

std::string Chunk(const std::string& type, const std::string& payload) {
  std::string out;
  const uint32_t length = static_cast<uint32_t>(payload.size());
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((length >> shift) & 0xff));
  const std::string body = type + payload;
  out += body;
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()));
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((crc >> shift) & 0xff));
  return out;
}

std::string BigEndian32(uint32_t value) {
  std::string out;
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((value >> shift) & 0xff));
  return out;
}

TEST(BadPngTest, HugeDimensionsAreRefusedBeforeDecoding) {
  const TempDir dir;
  const std::string ihdr = BigEndian32(100000) + BigEndian32(100000) + std::string("\x08\x00\x00\x00\x00", 5);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + Chunk("IHDR", ihdr) + Chunk("IDAT", "") +
                          Chunk("IEND", "");
  EXPECT_THAT(LoadRosMapImage(dir.Write("huge.png", png), Params()),
              StatusIs(kInvalid, AllOf(HasSubstr("huge.png"), HasSubstr("absurd dimensions"))));
}

TEST(BadPngTest, TruncatedAndCorruptedFilesAreRefused) {
  const TempDir dir;
  std::vector<unsigned char> pixels(64 * 64);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<unsigned char>(i * 7);
  WritePng(dir.File("good.png"), PngSpec{64, 64, PNG_COLOR_TYPE_GRAY, 8, pixels, {}, {}});
  std::ifstream in(dir.File("good.png"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_OK(LoadRosMapImage(dir.File("good.png"), Params()));
  EXPECT_THAT(LoadRosMapImage(dir.Write("cut.png", bytes.substr(0, bytes.size() / 2)), Params()),
              StatusIs(kInvalid, AllOf(HasSubstr("cut.png"), HasSubstr("bad PNG"))));
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x5a;  // inside IDAT: the CRC no longer matches
  EXPECT_THAT(LoadRosMapImage(dir.Write("flipped.png", flipped), Params()),
              StatusIs(kInvalid, AllOf(HasSubstr("flipped.png"), HasSubstr("bad PNG"))));
  std::string header = bytes;
  header[16] = '\xff';  // width in IHDR
  EXPECT_THAT(LoadRosMapImage(dir.Write("header.png", header), Params()),
              StatusIs(kInvalid, AllOf(HasSubstr("header.png"), HasSubstr("bad PNG"))));
}

TEST(BadFileTest, MissingFilesAndFolders) {
  const TempDir dir;
  EXPECT_THAT(LoadRosMap(dir.File("absent.yaml")),
              StatusIs(kInvalid, AllOf(HasSubstr("absent.yaml"), HasSubstr("file not found"))));
  EXPECT_THAT(LoadMapFile(dir.File("absent.map")),
              StatusIs(kInvalid, AllOf(HasSubstr("absent.map"), HasSubstr("file not found"))));
  std::filesystem::create_directories(dir.File("folder.pgm"));
  EXPECT_THAT(LoadMapFile(dir.File("folder.pgm")), StatusIs(kInvalid, HasSubstr("is a directory")));
  EXPECT_THAT(LoadMapFile(dir.Write("notes.txt", "hello")),
              StatusIs(kInvalid, AllOf(HasSubstr("notes.txt"), HasSubstr("unknown map format '.txt'"))));
}

TEST(BadFileTest, YamlNamesTheImageThatFailed) {
  const TempDir dir;
  dir.Write("m.pgm", "P5\n4 4\n255\n\x00");
  EXPECT_THAT(LoadRosMap(dir.Write("m.yaml", Yaml("m.pgm"))),
              StatusIs(kInvalid, AllOf(HasSubstr("m.yaml"), HasSubstr("m.pgm"), HasSubstr("truncated"))));
}

// ---------------------------------------------------------------------------
// MovingAI.

TEST(MovingAiTest, ParsesCrlfAnyHeaderOrderAndAllTerrain) {
  const TempDir dir;
  const std::string path = dir.Write("m.map", "type octile\r\nwidth 4\r\nheight 2\r\nmap\r\n.GS@\r\nOTW.\r\n");
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadMovingAiMap(path, 0.5));
  EXPECT_EQ(message.width, 4);
  EXPECT_EQ(message.height, 2);
  EXPECT_DOUBLE_EQ(message.resolution, 0.5);
  EXPECT_EQ(message.origin, MapOrigin{});
  // Grid row 0 is the last file row.
  EXPECT_THAT(Values(message), ElementsAre(100, 100, 100, 0, 0, 0, 0, 100));
}

TEST(MovingAiTest, DefaultResolutionAndDispatchByExtension) {
  const TempDir dir;
  const std::string path = dir.Write("m.MAP", "type octile\nheight 1\nwidth 2\nmap\n.@\n\n");
  ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadMapFile(path));
  EXPECT_DOUBLE_EQ(message.resolution, 0.2);
  ASSERT_OK_AND_ASSIGN(OccupancyMessage coarse, LoadMapFile(path, MapLoadOptions{1.25}));
  EXPECT_DOUBLE_EQ(coarse.resolution, 1.25);
  EXPECT_THAT(Values(coarse), ElementsAre(0, 100));
}

struct BadMovingAi {
  std::string name;
  std::string text;
  std::string fragment;
};

class BadMovingAiTest : public ::testing::TestWithParam<BadMovingAi> {};

TEST_P(BadMovingAiTest, GivesInvalidArgumentNamingFileAndReason) {
  const TempDir dir;
  EXPECT_THAT(LoadMovingAiMap(dir.Write("bad.map", GetParam().text)),
              StatusIs(kInvalid, AllOf(HasSubstr("bad.map"), HasSubstr(GetParam().fragment))));
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, BadMovingAiTest,
    ::testing::Values(
        BadMovingAi{"WrongFirstLine", "P5\n1 1\n", "first line must be 'type"},
        BadMovingAi{"MissingMapLine", "type octile\nheight 1\nwidth 1\n", "missing the 'map' line"},
        BadMovingAi{"MissingWidth", "type octile\nheight 1\nmap\n.\n", "missing 'width'"},
        BadMovingAi{"NonNumericHeight", "type octile\nheight tall\nwidth 1\nmap\n.\n", "'height' is not a number"},
        BadMovingAi{"ZeroWidth", "type octile\nheight 1\nwidth 0\nmap\n\n", "'width' must be between 1"},
        BadMovingAi{"HugeDimensions", "type octile\nheight 100000\nwidth 100000\nmap\n.\n", "absurd dimensions"},
        BadMovingAi{"TooFewRows", "type octile\nheight 3\nwidth 5\nmap\n.....\n", "5 x 3 cells do not fit"},
        BadMovingAi{"EmptyRow", "type octile\nheight 3\nwidth 1\nmap\n.\n.\n\n\n", "map row 2 (line 7) has 0"},
        BadMovingAi{"ShortRow", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n\n\n", "map row 1 (line 6) has 2"},
        BadMovingAi{"UnknownTerrain", "type octile\nheight 1\nwidth 2\nmap\n.x\n", "unexpected character 'x'"},
        BadMovingAi{"ExtraRows", "type octile\nheight 1\nwidth 1\nmap\n.\n.\n", "more map rows than height"},
        BadMovingAi{"UnknownHeader", "type octile\ndepth 3\nmap\n", "unexpected header 'depth 3'"}),
    [](const ::testing::TestParamInfo<BadMovingAi>& info) { return info.param.name; });

TEST(MovingAiTest, RefusesANonPositiveResolution) {
  EXPECT_THAT(ParseMovingAiMapText("type octile\nheight 1\nwidth 1\nmap\n.\n", "inline.map", -1.0),
              StatusIs(kInvalid, AllOf(HasSubstr("inline.map"), HasSubstr("resolution"))));
}

// ---------------------------------------------------------------------------
// Bare images and the writer.

TEST(LoadMapFileTest, BareImagesUseMapSaverDefaults) {
  const TempDir dir;
  ASSERT_OK_AND_ASSIGN(OccupancyMessage pgm, LoadMapFile(dir.Write("m.pgm", Pgm(3, 1, {0, 205, 254})),
                                                         MapLoadOptions{0.05}));
  EXPECT_DOUBLE_EQ(pgm.resolution, 0.05);
  EXPECT_THAT(Values(pgm), ElementsAre(100, -1, 0));
  WritePng(dir.File("m.png"), PngSpec{3, 1, PNG_COLOR_TYPE_GRAY, 8, {0, 205, 254}, {}, {}});
  ASSERT_OK_AND_ASSIGN(OccupancyMessage png, LoadMapFile(dir.File("m.png")));
  EXPECT_THAT(Values(png), ElementsAre(100, -1, 0));
}

TEST(WriteRosMapTest, DefaultMapRoundTripsWithTheSameDigest) {
  const TempDir dir;
  const OccupancyGrid& grid = DefaultMap();
  ASSERT_OK(WriteRosMap(grid.message(), dir.File("office.yaml")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("office.pgm")));
  RosMapMetadata metadata;
  ASSERT_OK_AND_ASSIGN(OccupancyMessage loaded, LoadRosMap(dir.File("office.yaml"), &metadata));
  EXPECT_EQ(metadata.mode, MapMode::kTrinary);
  EXPECT_DOUBLE_EQ(metadata.occupied_thresh, 0.65);
  EXPECT_DOUBLE_EQ(metadata.free_thresh, 0.196);
  EXPECT_EQ(GridDigest(loaded), grid.digest());
}

TEST(WriteRosMapTest, TrinaryMessageUsesMapSaverGreys) {
  const TempDir dir;
  OccupancyMessage message;
  message.width = 3;
  message.height = 2;
  message.resolution = 0.03;
  message.origin = {-15.1, -25.0, 0.3};
  message.data = {0, 100, -1, 100, 100, 0};
  ASSERT_OK(WriteRosMap(message, dir.File("t.yaml")));
  std::ifstream in(dir.File("t.pgm"), std::ios::binary);
  const std::string pgm((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GE(pgm.size(), 6u);
  // Top row (grid row 1) first: 100 100 0 -> 0 0 254; then 0 100 -1 -> 254 0 205.
  EXPECT_EQ(pgm.substr(pgm.size() - 6), std::string("\x00\x00\xfe\xfe\x00\xcd", 6));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage loaded, LoadMapFile(dir.File("t.yaml")));
  EXPECT_EQ(loaded.origin, message.origin);
  EXPECT_EQ(loaded.resolution, message.resolution);
  EXPECT_EQ(GridDigest(loaded), GridDigest(message));
}

TEST(WriteRosMapTest, IntermediateValuesRoundTripInRawMode) {
  const TempDir dir;
  OccupancyMessage message;
  message.width = 5;
  message.height = 1;
  message.resolution = 0.1 + 0.2;  // not the shortest decimal of 0.3
  message.data = {-1, 0, 37, 99, 100};
  ASSERT_OK(WriteRosMap(message, dir.File("raw.yaml")));
  RosMapMetadata metadata;
  ASSERT_OK_AND_ASSIGN(OccupancyMessage loaded, LoadRosMap(dir.File("raw.yaml"), &metadata));
  EXPECT_EQ(metadata.mode, MapMode::kRaw);
  EXPECT_EQ(loaded.resolution, message.resolution);
  EXPECT_THAT(Values(loaded), ElementsAre(-1, 0, 37, 99, 100));
  EXPECT_EQ(GridDigest(loaded), GridDigest(message));
}

TEST(WriteRosMapTest, QuotesAnAwkwardImageName) {
  const TempDir dir;
  OccupancyMessage message;
  message.width = 2;
  message.height = 1;
  message.resolution = 0.2;
  message.data = {0, 100};
  const std::string yaml = dir.File("my map: \"#1\".yaml");
  ASSERT_OK(WriteRosMap(message, yaml));
  EXPECT_TRUE(std::filesystem::exists(dir.File("my map: \"#1\".pgm")));
  ASSERT_OK_AND_ASSIGN(OccupancyMessage loaded, LoadRosMap(yaml));
  EXPECT_EQ(GridDigest(loaded), GridDigest(message));
}

TEST(WriteRosMapTest, RefusesBadMessagesAndUnwritablePaths) {
  const TempDir dir;
  OccupancyMessage message;
  message.width = 2;
  message.height = 2;
  message.resolution = 0.1;
  message.data = {0, 0, 0};
  EXPECT_THAT(WriteRosMap(message, dir.File("a.yaml")), StatusIs(kInvalid, HasSubstr("3 values")));
  message.data = {0, 0, 0, 101};
  EXPECT_THAT(WriteRosMap(message, dir.File("a.yaml")), StatusIs(kInvalid, HasSubstr("value 101")));
  message.data = {0, 0, 0, 0};
  message.resolution = 0.0;
  EXPECT_THAT(WriteRosMap(message, dir.File("a.yaml")), StatusIs(kInvalid, HasSubstr("resolution")));
  message.resolution = 0.1;
  EXPECT_THAT(WriteRosMap(message, dir.File("out/")), StatusIs(kInvalid, HasSubstr("not a file name")));
  EXPECT_THAT(WriteRosMap(message, dir.File("no/such/folder/a.yaml")),
              StatusIs(kInvalid, AllOf(HasSubstr("a.pgm"), HasSubstr("cannot open for writing"))));
}

}  // namespace
}  // namespace relayplan
