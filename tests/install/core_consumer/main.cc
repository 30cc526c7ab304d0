// Prints the embedded office map's size and digest and the digest of a small
// hand-made grid, through the installed core libraries.
#include <iostream>

#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"

int main() {
  const relayplan::OccupancyGrid& office = relayplan::DefaultMap();
  std::cout << "office " << office.width() << " x " << office.height() << " digest " << office.digest() << "\n";
  relayplan::OccupancyMessage message;
  message.width = 3;
  message.height = 2;
  message.resolution = 0.5;
  message.origin = {1.0, 2.0, 0.0};
  message.data = {0, 100, -1, 0, 0, 100};
  auto small = relayplan::OccupancyGrid::Create(message);
  if (!small.ok()) {
    std::cerr << small.status() << "\n";
    return 1;
  }
  std::cout << "small digest " << small->digest() << "\n";
  return 0;
}
