// MapCache: the grids this replica holds, keyed by digest (DESIGN.md
// "Service": the digest handshake). Least recently used entries are evicted
// so that the bytes of all entries stay within a bound.
//
// Entries are shared and immutable: a request keeps its grid alive after an
// eviction. A grid larger than the whole bound is handed back uncached.
// Bytes of an entry: two bytes per cell (the int8 message and the blocked
// mask) plus a fixed overhead.
//
// Thread safety: all member functions are thread-safe (one mutex; no work but
// bookkeeping is done under it).
#ifndef RELAYPLAN_SERVER_MAP_CACHE_H_
#define RELAYPLAN_SERVER_MAP_CACHE_H_

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "absl/container/flat_hash_map.h"
#include "core/grid/occupancy_grid.h"
#include "proto/api/request_conversion.h"

namespace relayplan::server {

struct MapCacheStats {
  int64_t hits = 0;
  int64_t misses = 0;
  int64_t insertions = 0;
  int64_t evictions = 0;
  int64_t entries = 0;
  int64_t bytes = 0;
  int64_t max_bytes = 0;
};

// The server's api::MapResolver: requests resolve their maps through it.
class MapCache final : public api::MapResolver {
 public:
  explicit MapCache(int64_t max_bytes);
  MapCache(const MapCache&) = delete;
  MapCache& operator=(const MapCache&) = delete;

  // The bytes an entry for `grid` counts.
  [[nodiscard]] static int64_t EntryBytes(const OccupancyGrid& grid);

  // The grid with this digest (made most recently used), or null; counts a
  // hit or a miss.
  [[nodiscard]] std::shared_ptr<const OccupancyGrid> Find(std::string_view digest) override;

  // Adds `grid` under its digest and returns the cached entry (an equal grid
  // already cached is kept and returned). Evicts least recently used entries
  // to stay within the bound.
  std::shared_ptr<const OccupancyGrid> Insert(OccupancyGrid grid) override;

  [[nodiscard]] MapCacheStats stats() const;

 private:
  struct Entry {
    std::string digest;
    std::shared_ptr<const OccupancyGrid> grid;
    int64_t bytes = 0;
  };
  void EvictLocked();

  const int64_t max_bytes_;
  mutable std::mutex mutex_;
  std::list<Entry> lru_;  // front = most recently used
  absl::flat_hash_map<std::string, std::list<Entry>::iterator> index_;
  MapCacheStats stats_;
};

}  // namespace relayplan::server

#endif  // RELAYPLAN_SERVER_MAP_CACHE_H_
