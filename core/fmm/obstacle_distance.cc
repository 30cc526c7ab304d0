#include "core/fmm/obstacle_distance.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "absl/strings/str_cat.h"

namespace relayplan {

std::vector<float> ObstacleDistance(const OccupancyGrid& grid) {
  const int w = grid.width();
  const int h = grid.height();
  const std::vector<uint8_t>& blocked = grid.blocked_mask();

  // Vertical pass: cells to the nearest blocked cell in the same column, the
  // rows y = -1 and y = h being blocked.
  std::vector<int32_t> column(static_cast<size_t>(w) * h);
  for (int x = 0; x < w; ++x) column[x] = blocked[x] ? 0 : 1;
  for (int y = 1; y < h; ++y) {
    const uint8_t* b = blocked.data() + static_cast<size_t>(y) * w;
    const int32_t* above = column.data() + static_cast<size_t>(y - 1) * w;
    int32_t* out = column.data() + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) out[x] = b[x] ? 0 : above[x] + 1;
  }
  {
    int32_t* last = column.data() + static_cast<size_t>(h - 1) * w;
    for (int x = 0; x < w; ++x) last[x] = std::min(last[x], 1);
  }
  for (int y = h - 2; y >= 0; --y) {
    const int32_t* below = column.data() + static_cast<size_t>(y + 1) * w;
    int32_t* out = column.data() + static_cast<size_t>(y) * w;
    for (int x = 0; x < w; ++x) out[x] = std::min(out[x], below[x] + 1);
  }

  // Horizontal pass: lower envelope of the parabolas (x - q)^2 + column(q)^2
  // over q = -1 .. w (the sites at -1 and w are the blocked outside, value 0).
  const int n = w + 2;
  std::vector<int64_t> f(n);
  std::vector<int> site(n);
  std::vector<double> boundary(n + 1);
  std::vector<float> out(static_cast<size_t>(w) * h);
  const float r = static_cast<float>(grid.resolution());
  for (int y = 0; y < h; ++y) {
    const int32_t* g = column.data() + static_cast<size_t>(y) * w;
    f[0] = 0;
    f[n - 1] = 0;
    for (int x = 0; x < w; ++x) f[x + 1] = int64_t{g[x]} * g[x];
    // Positions are shifted by one: index q stands for x = q - 1.
    int k = 0;
    site[0] = 0;
    boundary[0] = -std::numeric_limits<double>::infinity();
    boundary[1] = std::numeric_limits<double>::infinity();
    for (int q = 1; q < n; ++q) {
      double s = 0.0;
      while (true) {
        const int v = site[k];
        s = static_cast<double>((f[q] + int64_t{q} * q) - (f[v] + int64_t{v} * v)) / (2.0 * (q - v));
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
    float* row = out.data() + static_cast<size_t>(y) * w;
    for (int q = 1; q < n - 1; ++q) {
      while (boundary[k + 1] < q) ++k;
      const int64_t dx = q - site[k];
      row[q - 1] = std::sqrt(static_cast<float>(dx * dx + f[site[k]])) * r;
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
  std::vector<float> speed(obstacle_distance_m.size());
  for (size_t i = 0; i < speed.size(); ++i) {
    const float d = obstacle_distance_m[i];
    if (std::isnan(d) || d < 0.0f) {
      return absl::InvalidArgumentError(absl::StrCat("obstacle distance[", i, "] = ", d, " is negative or NaN"));
    }
    speed[i] = std::min(d, cap);
  }
  return speed;
}

absl::StatusOr<std::vector<float>> ClearanceSpeed(const OccupancyGrid& grid, double saturate_at_m) {
  return ClearanceSpeed(ObstacleDistance(grid), saturate_at_m);
}

}  // namespace relayplan
