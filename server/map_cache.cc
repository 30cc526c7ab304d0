#include "server/map_cache.h"

#include <utility>

namespace relayplan::server {

namespace {
constexpr int64_t kEntryOverheadBytes = 512;
}  // namespace

MapCache::MapCache(int64_t max_bytes) : max_bytes_(max_bytes) { stats_.max_bytes = max_bytes; }

int64_t MapCache::EntryBytes(const OccupancyGrid& grid) {
  return 2 * static_cast<int64_t>(grid.cell_count()) + kEntryOverheadBytes;
}

std::shared_ptr<const OccupancyGrid> MapCache::Find(std::string_view digest) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = index_.find(absl::string_view(digest.data(), digest.size()));
  if (it == index_.end()) {
    ++stats_.misses;
    return nullptr;
  }
  ++stats_.hits;
  lru_.splice(lru_.begin(), lru_, it->second);
  return it->second->grid;
}

std::shared_ptr<const OccupancyGrid> MapCache::Insert(OccupancyGrid grid) {
  const int64_t bytes = EntryBytes(grid);
  std::string digest = grid.digest();
  auto shared = std::make_shared<const OccupancyGrid>(std::move(grid));
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = index_.find(digest); it != index_.end()) {
    lru_.splice(lru_.begin(), lru_, it->second);
    return it->second->grid;
  }
  if (bytes > max_bytes_) return shared;
  lru_.push_front(Entry{digest, shared, bytes});
  index_.emplace(std::move(digest), lru_.begin());
  ++stats_.insertions;
  ++stats_.entries;
  stats_.bytes += bytes;
  EvictLocked();
  return shared;
}

void MapCache::EvictLocked() {
  while (stats_.bytes > max_bytes_ && !lru_.empty()) {
    const Entry& victim = lru_.back();
    stats_.bytes -= victim.bytes;
    --stats_.entries;
    ++stats_.evictions;
    index_.erase(victim.digest);
    lru_.pop_back();
  }
}

MapCacheStats MapCache::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace relayplan::server
