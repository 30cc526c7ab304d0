// The grid digest of DESIGN.md ("Digest") computed on the wire message, so a
// client can name a map without linking the core.
//
// SHA-256 over the ASCII bytes "relayplan-grid-v1", width and height (uint32
// little-endian), resolution and origin x, y, yaw (IEEE-754 float64
// little-endian), then the data bytes (width x height int8 values, row by
// row), as 64 lowercase hex digits. Equal to core's GridDigest() on the same
// content (tests/unit/api checks it on random grids).
#ifndef RELAYPLAN_PROTO_GRID_DIGEST_H_
#define RELAYPLAN_PROTO_GRID_DIGEST_H_

#include <string>
#include <string_view>

#include "relayplan/v1/grid.pb.h"

namespace relayplan {

// The digest of `grid` as it is (no validation: a grid whose data size does
// not match width x height still gets a digest, of what it holds). A missing
// origin counts as (0, 0, 0).
[[nodiscard]] std::string ComputeGridDigest(const relayplan::v1::OccupancyGrid& grid);

// True when `digest` is 64 lowercase hex digits.
[[nodiscard]] bool IsWellFormedDigest(std::string_view digest);

}  // namespace relayplan

#endif  // RELAYPLAN_PROTO_GRID_DIGEST_H_
