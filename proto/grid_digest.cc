#include "proto/grid_digest.h"

#include "core/grid/grid_digest.h"

namespace relayplan {

std::string ComputeGridDigest(const relayplan::v1::OccupancyGrid& grid) {
  return GridDigestOf(GridDigestInput{grid.width(), grid.height(), grid.resolution_m(), grid.origin().x(),
                                      grid.origin().y(), grid.origin().yaw(), grid.data()});
}

bool IsWellFormedDigest(std::string_view digest) {
  if (digest.size() != 64) return false;
  for (const char c : digest) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

}  // namespace relayplan
