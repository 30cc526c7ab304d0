// What the map loaders allocate for hostile files (issue 15, fault 7): a tiny
// PNG must not make the loader ask for memory of the size it declares. The
// binary replaces malloc / calloc / realloc (ELF interposition, so libpng's
// and operator new's requests are seen too) to record the largest single
// request; it is therefore not built under the sanitizers, which own malloc.
#include <png.h>
#include <zlib.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/grid/map_loader.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
}

namespace {
std::atomic<size_t> largest_request{0};

void Record(size_t size) {
  size_t seen = largest_request.load(std::memory_order_relaxed);
  while (size > seen && !largest_request.compare_exchange_weak(seen, size, std::memory_order_relaxed)) {
  }
}
}  // namespace

extern "C" void* malloc(size_t size) {
  Record(size);
  return __libc_malloc(size);
}
extern "C" void* calloc(size_t count, size_t size) {
  Record(count * size);
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, size_t size) {
  Record(size);
  return __libc_realloc(pointer, size);
}

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

// The largest single allocation `load` asks for.
template <typename Load>
size_t LargestRequestOf(Load load) {
  largest_request.store(0);
  load();
  return largest_request.load();
}

std::string BigEndian32(uint32_t value) {
  std::string out;
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((value >> shift) & 0xff));
  return out;
}

// A chunk with `declared_length` in its header (normally payload.size()).
std::string Chunk(const std::string& type, const std::string& payload, uint32_t declared_length) {
  const std::string body = type + payload;
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()));
  return BigEndian32(declared_length) + body + BigEndian32(static_cast<uint32_t>(crc));
}
std::string Chunk(const std::string& type, const std::string& payload) {
  return Chunk(type, payload, static_cast<uint32_t>(payload.size()));
}

const std::string kSignature("\x89PNG\r\n\x1a\n", 8);

std::string Ihdr(uint32_t width, uint32_t height, int bit_depth, int color_type, int interlace) {
  std::string payload = BigEndian32(width) + BigEndian32(height);
  payload.push_back(static_cast<char>(bit_depth));
  payload.push_back(static_cast<char>(color_type));
  payload.push_back(0);  // compression
  payload.push_back(0);  // filter
  payload.push_back(static_cast<char>(interlace));
  return Chunk("IHDR", payload);
}

RosMapMetadata Params() {
  RosMapMetadata metadata;
  metadata.resolution = 0.05;
  return metadata;
}

constexpr size_t kMiB = size_t{1} << 20;

TEST(PngBombTest, TextChunkClaimingTwoGigabytesIsSkippedUnread) {
  // 1 x 1 grey, then a tEXt chunk whose header claims 2^31 - 1 bytes.
  const std::string png = kSignature + Ihdr(1, 1, 8, PNG_COLOR_TYPE_GRAY, 0) +
                          Chunk("tEXt", "Comment\0x", 0x7fffffffu);
  ASSERT_LT(png.size(), 200u);
  absl::StatusOr<OccupancyMessage> result;
  const size_t largest = LargestRequestOf([&] { result = OccupancyFromImageBytes(png, Params(), "text.png"); });
  EXPECT_THAT(result, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("text.png: bad PNG")));
  EXPECT_LT(largest, kMiB);
}

TEST(PngBombTest, DeclaredSizeBeyondWhatTheDataCanHoldIsRefusedBeforeAllocating) {
  for (const int interlace : {0, 1}) {
    SCOPED_TRACE(interlace);
    // 8192 x 8192 RGBA16 (512 MiB of samples) with one empty IDAT: 69 bytes.
    const std::string png = kSignature + Ihdr(8192, 8192, 16, PNG_COLOR_TYPE_RGBA, interlace) +
                            Chunk("IDAT", "") + Chunk("IEND", "");
    ASSERT_LE(png.size(), 70u);
    absl::StatusOr<OccupancyMessage> result;
    const size_t largest = LargestRequestOf([&] { result = OccupancyFromImageBytes(png, Params(), "bomb.png"); });
    EXPECT_THAT(result, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("bytes left in the file can hold")));
    EXPECT_LT(largest, kMiB);
  }
}

void AppendToString(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), length);
}
void NoFlush(png_structp) {}

bool WriteRows(png_structp png, png_infop info, int side, int interlace, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, side, side, 16, PNG_COLOR_TYPE_RGBA, interlace, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

// A side x side RGBA16 image: white and opaque, with a black top-left pixel.
std::string SixteenBitRgba(int side, int interlace) {
  std::vector<unsigned char> pixels(static_cast<size_t>(side) * side * 8, 0xff);
  std::memset(pixels.data(), 0, 6);
  std::vector<png_bytep> rows;
  for (int r = 0; r < side; ++r) rows.push_back(pixels.data() + static_cast<size_t>(r) * side * 8);
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(png, &out, AppendToString, NoFlush);
  const bool ok = WriteRows(png, info, side, interlace, rows.data());
  png_destroy_write_struct(&png, &info);
  return ok ? out : std::string();
}

TEST(PngRowByRowTest, SixteenBitRgbaNeedsNoBufferLargerThanTheGrid) {
  constexpr int kSide = 1024;
  const std::string png = SixteenBitRgba(kSide, PNG_INTERLACE_NONE);
  ASSERT_FALSE(png.empty());
  absl::StatusOr<OccupancyMessage> result;
  const size_t largest = LargestRequestOf([&] { result = OccupancyFromImageBytes(png, Params(), "big.png"); });
  ASSERT_OK(result);
  EXPECT_EQ(result->width, kSide);
  EXPECT_EQ(result->data[static_cast<size_t>(kSide - 1) * kSide], 100);  // the top-left pixel, black
  EXPECT_EQ(result->data[0], 0);
  // The occupancy itself (1 byte per cell), not 8 bytes of samples per cell.
  EXPECT_LE(largest, static_cast<size_t>(kSide) * kSide);
}

TEST(PngRowByRowTest, InterlacedImagesGiveTheSameOccupancy) {
  constexpr int kSide = 64;
  const absl::StatusOr<OccupancyMessage> plain =
      OccupancyFromImageBytes(SixteenBitRgba(kSide, PNG_INTERLACE_NONE), Params(), "plain.png");
  const absl::StatusOr<OccupancyMessage> interlaced =
      OccupancyFromImageBytes(SixteenBitRgba(kSide, PNG_INTERLACE_ADAM7), Params(), "adam7.png");
  ASSERT_OK(plain);
  ASSERT_OK(interlaced);
  EXPECT_EQ(plain->data, interlaced->data);
}

TEST(PgmBombTest, DeclaredSizesBeyondTheFileAreRefusedBeforeAllocating) {
  absl::StatusOr<OccupancyMessage> result;
  size_t largest =
      LargestRequestOf([&] { result = OccupancyFromImageBytes("P5\n16384 16384\n65535\n\x00", Params(), "a.pgm"); });
  EXPECT_THAT(result, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("truncated")));
  EXPECT_LT(largest, kMiB);
  largest = LargestRequestOf([&] { result = OccupancyFromImageBytes("P2\n16384 16384\n255\n0 0", Params(), "b.pgm"); });
  EXPECT_THAT(result, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("truncated")));
  EXPECT_LT(largest, kMiB);
  largest = LargestRequestOf(
      [&] { result = ParseMovingAiMapText("type octile\nheight 16384\nwidth 16384\nmap\n..\n", "c.map", 0.2); });
  EXPECT_THAT(result, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("truncated")));
  EXPECT_LT(largest, kMiB);
}

}  // namespace
}  // namespace relayplan
