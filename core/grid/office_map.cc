#include "core/grid/office_map.h"

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace relayplan {
namespace {

constexpr int kWidth = 229;
constexpr int kHeight = 328;
constexpr double kResolution = 0.2;
constexpr uint64_t kSeed = 0x5eed'0ff1'ce00'2019ULL;

constexpr int kOuterWall = 2;
constexpr int kCorridorWidth = 14;   // 2.8 m
constexpr int kMiddleBandWidth = 46; // 9.2 m
constexpr int kMinRoom = 20;         // 4 m
constexpr int kMaxRoom = 50;         // 10 m
constexpr int kMinDoor = 5;          // 1 m
constexpr int kMaxDoor = 8;          // 1.6 m
constexpr int kFurnitureMargin = 3;

// Integers from std::mt19937_64's raw output (which the standard fixes),
// mapped by a 128-bit multiply so that the result is the same everywhere.
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  // Uniform in [low, high]; precondition low <= high.
  int Uniform(int low, int high) {
    const uint64_t span = static_cast<uint64_t>(high - low) + 1;
    return low + static_cast<int>((static_cast<unsigned __int128>(engine_()) * span) >> 64);
  }
  bool Percent(int percent) { return Uniform(0, 99) < percent; }

 private:
  std::mt19937_64 engine_;
};

struct Span {
  int low = 0;   // inclusive
  int high = 0;  // inclusive
  int size() const { return high - low + 1; }
};

class Canvas {
 public:
  Canvas() : data_(static_cast<size_t>(kWidth) * kHeight, 0) {}
  void Fill(Span xs, Span ys, int8_t value) {
    for (int y = std::max(0, ys.low); y <= std::min(kHeight - 1, ys.high); ++y) {
      for (int x = std::max(0, xs.low); x <= std::min(kWidth - 1, xs.high); ++x) {
        data_[static_cast<size_t>(y) * kWidth + x] = value;
      }
    }
  }
  std::vector<int8_t>& data() { return data_; }

 private:
  std::vector<int8_t> data_;
};

// Cuts `ys` into rooms of kMinRoom..kMaxRoom rows separated by walls of 1–2
// rows drawn across `xs`; returns the rooms from the bottom up.
std::vector<Span> CutRooms(Span xs, Span ys, Random& random, Canvas& canvas) {
  std::vector<Span> rooms;
  int position = ys.low;
  while (ys.high - position + 1 > kMaxRoom) {
    const int remaining = ys.high - position + 1;
    const int wall = random.Uniform(1, 2);
    const int size = random.Uniform(kMinRoom, std::min(kMaxRoom, remaining - wall - kMinRoom));
    rooms.push_back({position, position + size - 1});
    canvas.Fill(xs, {position + size, position + size + wall - 1}, 100);
    position += size + wall;
  }
  rooms.push_back({position, ys.high});
  return rooms;
}

// A door of 5–8 cells somewhere along `along`, at least 2 cells from its ends,
// through the wall cells `across`; `along` runs in x when `horizontal`.
void CutDoor(Span along, Span across, bool horizontal, Random& random, Canvas& canvas) {
  const int width = random.Uniform(kMinDoor, kMaxDoor);
  const int start = random.Uniform(along.low + 2, along.high - 2 - width + 1);
  const Span door{start, start + width - 1};
  if (horizontal) {
    canvas.Fill(door, across, 0);
  } else {
    canvas.Fill(across, door, 0);
  }
}

void PlaceFurniture(Span xs, Span ys, Random& random, Canvas& canvas) {
  const Span inner_x{xs.low + kFurnitureMargin, xs.high - kFurnitureMargin};
  const Span inner_y{ys.low + kFurnitureMargin, ys.high - kFurnitureMargin};
  const int count = random.Uniform(2, 4);
  for (int i = 0; i < count; ++i) {
    const int width = random.Uniform(3, 10);
    const int height = random.Uniform(3, 6);
    if (width > inner_x.size() || height > inner_y.size()) continue;
    const int x = random.Uniform(inner_x.low, inner_x.high - width + 1);
    const int y = random.Uniform(inner_y.low, inner_y.high - height + 1);
    canvas.Fill({x, x + width - 1}, {y, y + height - 1}, 100);
  }
}

// Blocks every free cell that is not 4-connected to `seed`.
void FillUnreachable(std::vector<int8_t>& data, Cell seed) {
  std::vector<uint8_t> seen(data.size(), 0);
  std::vector<int32_t> queue;
  queue.reserve(data.size());
  const int32_t start = seed.y * kWidth + seed.x;
  seen[start] = 1;
  queue.push_back(start);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int32_t index = queue[head];
    const int x = index % kWidth;
    const int y = index / kWidth;
    const int32_t neighbours[4] = {x > 0 ? index - 1 : -1, x + 1 < kWidth ? index + 1 : -1,
                                   y > 0 ? index - kWidth : -1, y + 1 < kHeight ? index + kWidth : -1};
    for (const int32_t next : neighbours) {
      if (next >= 0 && !seen[next] && data[next] == 0) {
        seen[next] = 1;
        queue.push_back(next);
      }
    }
  }
  for (size_t i = 0; i < data.size(); ++i) {
    if (data[i] == 0 && !seen[i]) data[i] = 100;
  }
}

}  // namespace

OfficeMap GenerateOfficeMap() {
  Random random(kSeed);
  Canvas canvas;
  const Span all_x{0, kWidth - 1};
  const Span all_y{0, kHeight - 1};
  canvas.Fill(all_x, {0, kOuterWall - 1}, 100);
  canvas.Fill(all_x, {kHeight - kOuterWall, kHeight - 1}, 100);
  canvas.Fill({0, kOuterWall - 1}, all_y, 100);
  canvas.Fill({kWidth - kOuterWall, kWidth - 1}, all_y, 100);

  // Columns, left to right.
  int wall_thickness[5];
  int wall_sum = 0;
  for (int& t : wall_thickness) {
    t = random.Uniform(1, 2);
    wall_sum += t;
  }
  const int interior = kWidth - 2 * kOuterWall;
  const int outer_bands = interior - 2 * kCorridorWidth - 2 * kMiddleBandWidth - wall_sum;
  const int left_width = outer_bands / 2;
  int x = kOuterWall;
  auto take = [&x](int width) {
    const Span span{x, x + width - 1};
    x += width;
    return span;
  };
  const Span left_band = take(left_width);
  const Span wall_left_a = take(wall_thickness[0]);
  const Span corridor_a = take(kCorridorWidth);
  const Span wall_a_middle = take(wall_thickness[1]);
  const Span middle_left_band = take(kMiddleBandWidth);
  const Span spine = take(wall_thickness[2]);
  const Span middle_right_band = take(kMiddleBandWidth);
  const Span wall_middle_b = take(wall_thickness[3]);
  take(kCorridorWidth);  // corridor B
  const Span wall_b_right = take(wall_thickness[4]);
  const Span right_band{x, kWidth - kOuterWall - 1};

  // Rows: corridor C across the middle, its walls over the bands.
  const Span corridor_c{kHeight / 2 - kCorridorWidth / 2, kHeight / 2 + kCorridorWidth / 2 - 1};
  const int below_thickness = random.Uniform(1, 2);
  const int above_thickness = random.Uniform(1, 2);
  const Span wall_below_c{corridor_c.low - below_thickness, corridor_c.low - 1};
  const Span wall_above_c{corridor_c.high + 1, corridor_c.high + above_thickness};
  const Span bottom_half{kOuterWall, wall_below_c.low - 1};
  const Span top_half{wall_above_c.high + 1, kHeight - kOuterWall - 1};

  for (const Span& wall : {wall_left_a, wall_a_middle, spine, wall_middle_b, wall_b_right}) {
    canvas.Fill(wall, {kOuterWall, corridor_c.low - 1}, 100);
    canvas.Fill(wall, {corridor_c.high + 1, kHeight - kOuterWall - 1}, 100);
  }
  struct Band {
    Span xs;
    Span door_wall;  // the vertical wall onto the band's corridor
  };
  const Band bands[4] = {{left_band, wall_left_a},
                         {middle_left_band, wall_a_middle},
                         {middle_right_band, wall_middle_b},
                         {right_band, wall_b_right}};
  for (const Band& band : bands) {
    canvas.Fill(band.xs, wall_below_c, 100);
    canvas.Fill(band.xs, wall_above_c, 100);
  }

  for (const Band& band : bands) {
    for (const bool bottom : {true, false}) {
      const std::vector<Span> rooms = CutRooms(band.xs, bottom ? bottom_half : top_half, random, canvas);
      for (size_t i = 0; i < rooms.size(); ++i) {
        CutDoor(rooms[i], band.door_wall, /*horizontal=*/false, random, canvas);
        const bool next_to_c = bottom ? i + 1 == rooms.size() : i == 0;
        if (next_to_c) CutDoor(band.xs, bottom ? wall_below_c : wall_above_c, /*horizontal=*/true, random, canvas);
        if (i + 1 < rooms.size() && random.Percent(30)) {
          CutDoor(band.xs, {rooms[i].high + 1, rooms[i + 1].low - 1}, /*horizontal=*/true, random, canvas);
        }
        PlaceFurniture(band.xs, rooms[i], random, canvas);
      }
    }
  }

  OfficeMap map;
  map.centre_base_station = Cell{kWidth / 2, kHeight / 2};
  map.extreme_base_station = Cell{(corridor_a.low + corridor_a.high) / 2, kOuterWall + 1};
  FillUnreachable(canvas.data(), map.centre_base_station);
  map.message.width = kWidth;
  map.message.height = kHeight;
  map.message.resolution = kResolution;
  map.message.data = std::move(canvas.data());
  return map;
}

}  // namespace relayplan
