// The grid digest of DESIGN.md ("Digest"), the one implementation: core's
// OccupancyGrid (core/grid/occupancy_grid.h, GridDigest) and the wire
// message's ComputeGridDigest (proto/grid_digest.h, which the client library
// uses without the rest of core) both call GridDigestOf.
//
// SHA-256 (OpenSSL libcrypto) over the ASCII bytes "relayplan-grid-v1",
// width and height (uint32 little-endian), resolution and origin x, y, yaw
// (IEEE-754 float64 little-endian), then the width x height int8 values row
// by row; written as 64 lowercase hex digits.
//
// The library relayplan::grid_digest depends on OpenSSL only (no abseil, no
// protobuf); it is installed in its own export set, loaded by both the core
// and the client component (cmake/RelayplanInstall.cmake).
//
// Thread safety: pure functions (the count is atomic).
#ifndef RELAYPLAN_CORE_GRID_GRID_DIGEST_H_
#define RELAYPLAN_CORE_GRID_GRID_DIGEST_H_

#include <cstdint>
#include <string>
#include <string_view>

namespace relayplan {

// What the digest covers, as the caller holds it (no validation: a data size
// unlike width x height still gets a digest, of what it holds).
struct GridDigestInput {
  uint32_t width = 0;
  uint32_t height = 0;
  double resolution_m = 0.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  double origin_yaw = 0.0;
  std::string_view data;  // the int8 cell values as bytes
};

// 64 lowercase hex digits.
[[nodiscard]] std::string GridDigestOf(const GridDigestInput& input);

// How many digests GridDigestOf has computed in this process: tests count the
// hashes a request costs (a grid sent in full is hashed once).
[[nodiscard]] uint64_t GridDigestsComputed();

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_GRID_GRID_DIGEST_H_
