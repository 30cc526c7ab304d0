#include "core/fmm/obstacle_distance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "absl/strings/str_cat.h"

namespace relayplan {

namespace {

// Column values are whole cell counts (at most height + 1); float holds them
// exactly up to 2^24, so the vertical pass can use the output buffer itself.
constexpr int64_t kExactFloatIntegers = int64_t{1} << 24;

// Vertical pass: per cell, the cells to the nearest blocked cell in the same
// column, the rows y = -1 and y = h being blocked. `column` is w * h values.
template <typename T>
void ColumnDistances(const uint8_t* blocked, int w, int h, T* column) {
  for (int x = 0; x < w; ++x) column[x] = blocked[x] ? T{0} : T{1};
  for (int y = 1; y < h; ++y) {
    const uint8_t* b = blocked + static_cast<size_t>(y) * w;
    const T* above = column + static_cast<size_t>(y - 1) * w;
    T* out = column + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) out[x] = b[x] ? T{0} : above[x] + T{1};
  }
  T* last = column + static_cast<size_t>(h - 1) * w;
  for (int x = 0; x < w; ++x) last[x] = std::min(last[x], T{1});
  for (int y = h - 2; y >= 0; --y) {
    const T* below = column + static_cast<size_t>(y + 1) * w;
    T* out = column + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) out[x] = std::min(out[x], below[x] + T{1});
  }
}

// Horizontal pass over one row: the lower envelope of the parabolas
// (x - q)^2 + g(q)^2 over q = -1 .. w (the sites at -1 and w are the blocked
// outside, value 0); writes sqrt(min) * r. `g` and `row` may be the same
// buffer: `g` is read in full before `row` is written. Scratch arrays hold
// w + 2 entries.
template <typename T>
void RowDistances(const T* g, int w, float r, int64_t* f, int* site, double* boundary, float* row) {
  const int n = w + 2;
  // Positions are shifted by one: index q stands for x = q - 1; f[q] holds
  // g(q)^2 + q^2, the parabola's value at 0 plus its vertex term.
  f[0] = 0;
  for (int x = 0; x < w; ++x) {
    const int64_t v = static_cast<int64_t>(g[x]);
    f[x + 1] = v * v + int64_t{x + 1} * (x + 1);
  }
  f[n - 1] = int64_t{n - 1} * (n - 1);
  int k = 0;
  site[0] = 0;
  boundary[0] = -std::numeric_limits<double>::infinity();
  boundary[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = 0.0;
    while (true) {
      const int v = site[k];
      s = static_cast<double>(f[q] - f[v]) / (2.0 * (q - v));
      if (s <= boundary[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    ++k;
    site[k] = q;
    boundary[k] = s;
    boundary[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 1; q < n - 1; ++q) {
    while (boundary[k + 1] < q) ++k;
    const int64_t v = site[k];
    const int64_t dx = q - v;
    row[q - 1] = std::sqrt(static_cast<float>(dx * dx + (f[v] - v * v))) * r;
  }
}

}  // namespace

std::vector<float> ObstacleDistance(const OccupancyGrid& grid) {
  const int w = grid.width();
  const int h = grid.height();
  const uint8_t* blocked = grid.blocked_mask().data();
  const float r = static_cast<float>(grid.resolution());
  std::vector<float> out(static_cast<size_t>(w) * h);
  std::vector<int64_t> f(w + 2);
  std::vector<int> site(w + 2);
  std::vector<double> boundary(w + 3);
  if (h + 1 <= kExactFloatIntegers) {
    // Column distances in the output buffer, each row replaced in place.
    ColumnDistances(blocked, w, h, out.data());
    for (int y = 0; y < h; ++y) {
      float* row = out.data() + static_cast<size_t>(y) * w;
      RowDistances(row, w, r, f.data(), site.data(), boundary.data(), row);
    }
  } else {
    std::vector<int32_t> column(static_cast<size_t>(w) * h);
    ColumnDistances(blocked, w, h, column.data());
    for (int y = 0; y < h; ++y) {
      const size_t offset = static_cast<size_t>(y) * w;
      RowDistances(column.data() + offset, w, r, f.data(), site.data(), boundary.data(), out.data() + offset);
    }
  }
  return out;
}

absl::StatusOr<std::vector<float>> ClearanceSpeed(absl::Span<const float> obstacle_distance_m,
                                                  double saturate_at_m) {
  if (std::isnan(saturate_at_m) || saturate_at_m <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("the clearance saturation must be a positive distance in metres, got ", saturate_at_m));
  }
  const float cap = saturate_at_m >= static_cast<double>(std::numeric_limits<float>::max())
                        ? std::numeric_limits<float>::infinity()
                        : static_cast<float>(saturate_at_m);
  // One branch-free pass finds whether any value is bad (so it vectorises);
  // only then is the first bad index looked for.
  int bad = 0;
  for (const float d : obstacle_distance_m) bad |= static_cast<int>(!(d >= 0.0f));
  if (bad != 0) {
    for (size_t i = 0; i < obstacle_distance_m.size(); ++i) {
      const float d = obstacle_distance_m[i];
      if (!(d >= 0.0f)) {
        return absl::InvalidArgumentError(absl::StrCat("obstacle distance[", i, "] = ", d, " is negative or NaN"));
      }
    }
  }
  std::vector<float> speed(obstacle_distance_m.begin(), obstacle_distance_m.end());
  if (cap < std::numeric_limits<float>::infinity()) {
    for (float& v : speed) v = std::min(v, cap);
  }
  return speed;
}

absl::StatusOr<std::vector<float>> ClearanceSpeed(const OccupancyGrid& grid, double saturate_at_m) {
  return ClearanceSpeed(ObstacleDistance(grid), saturate_at_m);
}

}  // namespace relayplan
