// Random test maps: an open grid with rectangular blocks, drawn from a
// caller's generator so that a seed fixes the map.
#ifndef RELAYPLAN_TESTS_TESTING_RANDOM_MAPS_H_
#define RELAYPLAN_TESTS_TESTING_RANDOM_MAPS_H_

#include <algorithm>
#include <random>

#include "core/grid/occupancy_grid.h"

namespace relayplan::testing {

// Width and height 20 + [0, 40) cells of 0.5 m; [0, block_limit) blocks of
// 1-8 x 1-8 cells at random corners (clipped at the edges), value 100.
inline OccupancyMessage RandomBlockMap(std::mt19937& rng, int block_limit) {
  OccupancyMessage message;
  message.width = 20 + static_cast<int>(rng() % 40);
  message.height = 20 + static_cast<int>(rng() % 40);
  message.resolution = 0.5;
  message.data.assign(static_cast<size_t>(message.width) * message.height, 0);
  const int blocks = static_cast<int>(rng() % block_limit);
  for (int b = 0; b < blocks; ++b) {
    const int x0 = static_cast<int>(rng() % message.width), y0 = static_cast<int>(rng() % message.height);
    const int w = 1 + static_cast<int>(rng() % 8), h = 1 + static_cast<int>(rng() % 8);
    for (int y = y0; y < std::min(message.height, y0 + h); ++y)
      for (int x = x0; x < std::min(message.width, x0 + w); ++x) message.data[y * message.width + x] = 100;
  }
  return message;
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_TESTING_RANDOM_MAPS_H_
