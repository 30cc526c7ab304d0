// The field cache (DESIGN.md "Fields and the cache") and the Voronoi path
// (DESIGN.md "Relay tree").
//
// A Field is one Fast Marching field (fast_marching.h) from one source cell,
// keyed by (map digest, blocking rule, source cell, speed kind). It may be
// partial: frozen out to some distance with its marching front kept; asking it
// for a cell that is not frozen yet resumes the march under the field's own
// mutex, and the values it returns are the same as a full solve's.
//
// The FieldCache holds fields and, per (digest, blocking rule), the marching
// domains: the padded uniform-speed grid, and the obstacle-distance field with
// the clearance speed grid (F = distance to obstacles, unsaturated). It is LRU
// bounded in bytes: every entry counts the heap bytes it holds (a partial
// field counts the rows and queue it holds, re-counted whenever it grows), and
// after every insertion or growth the least recently used entries are evicted
// until the total is within the bound — the entry just used included, so one
// field larger than the whole bound is handed out but not kept. The bound can
// be exceeded transiently only while a march is growing a field. Evicted
// entries stay valid for whoever still holds them (shared ownership).
// Each key is computed once even when several threads ask at once: the first
// asker computes it under the entry's lock, the others wait for it.
//
// Thread safety: every public member of Field and FieldCache is thread-safe.
// A Field is never observed while it is being changed: reads of a partial
// field take its mutex (and may march); once complete() is true its values
// never change and Distance()/CompleteDistance() read without locking. Lock
// order (no cycles): field entry -> cache -> domain entry; the cache never
// holds its own mutex while taking an entry's or a field's.
#ifndef RELAYPLAN_CORE_FMM_FIELD_CACHE_H_
#define RELAYPLAN_CORE_FMM_FIELD_CACHE_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/common/stop_condition.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/path_descent.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

enum class SpeedKind : uint8_t {
  kUniform = 0,    // F = 1: values are geodesic distances in metres
  kClearance = 1,  // F = distance to obstacles (metres): the Voronoi-path field, dimensionless values
};

const char* SpeedKindName(SpeedKind kind);

struct FieldKey {
  std::string map_digest;  // OccupancyGrid::digest()
  BlockingRule blocking_rule = BlockingRule::kUnknownIsBlocked;
  CellIndex source = 0;  // row-major cell index
  SpeedKind speed = SpeedKind::kUniform;

  friend bool operator==(const FieldKey&, const FieldKey&) = default;
  template <typename H>
  friend H AbslHashValue(H h, const FieldKey& key) {
    return H::combine(std::move(h), key.map_digest, static_cast<uint8_t>(key.blocking_rule), key.source,
                      static_cast<uint8_t>(key.speed));
  }
};

namespace fmm_internal {
class CacheCore;
}

// One (possibly partial) field. Obtain it from a FieldCache. Thread-safe.
class Field {
 public:
  Field(const Field&) = delete;
  Field& operator=(const Field&) = delete;

  const FieldKey& key() const { return key_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // True once every cell is frozen; from then on reads take no lock.
  bool complete() const { return complete_.load(std::memory_order_acquire); }

  // The field's value at `cell` (metres for SpeedKind::kUniform), +infinity
  // when the cell is blocked or unreachable; marches further first when the
  // cell is not frozen yet (an unreachable cell completes the field).
  // InvalidArgument for a cell outside the map; DeadlineExceeded/Cancelled
  // from `stop` (the field stays valid and resumable).
  [[nodiscard]] absl::StatusOr<float> Distance(CellIndex cell, const StopCondition& stop = StopCondition());
  // The cell's value when it is frozen already, nullopt otherwise (or when
  // the cell is outside the map); never marches.
  [[nodiscard]] std::optional<float> FrozenDistance(CellIndex cell) const;
  // Marches until every cell in `cells` is frozen. Same codes as Distance.
  [[nodiscard]] absl::Status EnsureFrozen(absl::Span<const CellIndex> cells,
                                          const StopCondition& stop = StopCondition());
  // Marches until at least one of `cells` is frozen: then the nearest of
  // them (every one at the smallest final value) are frozen and read with
  // FrozenDistance; the others are farther (FastMarcher::EnsureAnyFrozen).
  // Same codes as Distance.
  [[nodiscard]] absl::Status EnsureAnyFrozen(absl::Span<const CellIndex> cells,
                                             const StopCondition& stop = StopCondition());
  // Marches to the end. DeadlineExceeded/Cancelled from `stop`.
  [[nodiscard]] absl::Status Complete(const StopCondition& stop = StopCondition());
  // Lock-free read. Precondition: complete() and 0 <= cell < width*height.
  float CompleteDistance(CellIndex cell) const { return marcher_.Value(cell); }
  // All values (row-major width*height), completing the field first.
  [[nodiscard]] absl::StatusOr<std::vector<float>> Values(const StopCondition& stop = StopCondition());

  // Descends this field from `start` to its source (path_descent.h), marching
  // until `start` is frozen first. InvalidArgument when `grid` is not the map
  // of this field's key or `start` is outside it; NotFound when `start` is
  // blocked or unreachable; DeadlineExceeded/Cancelled from `stop`.
  [[nodiscard]] absl::StatusOr<GridPath> DescendFrom(const OccupancyGrid& grid, CellIndex start,
                                                     const StopCondition& stop = StopCondition());

  // The steps of DescendFrom from every cell frozen now (DescentMap,
  // path_descent.h), for callers that keep the descent but not the field.
  // Built once per state of the march: calls between two advances share one
  // map (the field keeps it, and counts its bytes as its own).
  [[nodiscard]] std::shared_ptr<const DescentMap> MakeDescentMap() const;

  // The descent tree of this field from `starts` (DescentTree::Build,
  // path_descent.h). FailedPrecondition when a start is not frozen yet
  // (EnsureFrozen first); InvalidArgument as DescentTree::Build. The last
  // tree is kept, as the descent map is, until the march advances: a call
  // with the same starts in the same state gets a copy of it instead of a
  // new build (a warm request's travel table asks each anchor's field for
  // the same tree again); the field counts its bytes as its own.
  [[nodiscard]] absl::StatusOr<DescentTree> MakeDescentTree(absl::Span<const CellIndex> starts,
                                                            std::vector<int32_t>* scratch = nullptr) const;

  // Heap bytes held now (values, front, queue and the kept descent map and
  // tree; not the shared domain).
  int64_t bytes_held() const { return bytes_.load(std::memory_order_relaxed); }
  // Number of calls that advanced the march (for tests and metrics).
  int64_t marches() const { return marches_.load(std::memory_order_relaxed); }

 private:
  friend class fmm_internal::CacheCore;
  Field(FieldKey key, FastMarcher marcher, std::weak_ptr<fmm_internal::CacheCore> owner);
  // Runs `march` on the marcher under the lock unless complete, then updates
  // the byte count and tells the owning cache.
  template <typename MarchFn>
  absl::Status Advance(MarchFn&& march);

  const FieldKey key_;
  const int width_;
  const int height_;
  mutable std::mutex mutex_;
  FastMarcher marcher_;  // guarded by mutex_ until complete_ is true, then immutable
  std::atomic<bool> complete_{false};
  // The last MakeDescentMap and the marcher's progress() it was built at;
  // dropped when the march advances. Guarded by descent_mutex_ (taken after
  // mutex_ when both are held).
  mutable std::mutex descent_mutex_;
  mutable std::shared_ptr<const DescentMap> descent_;
  mutable int64_t descent_progress_ = -1;
  // The last MakeDescentTree, its starts and the progress() it was built at
  // (the same rules as descent_).
  mutable std::shared_ptr<const DescentTree> tree_;
  mutable std::vector<CellIndex> tree_starts_;
  mutable int64_t tree_progress_ = -1;
  // Bytes of what the field keeps besides the march. Requires descent_mutex_.
  int64_t KeptDescentBytes() const;
  mutable std::atomic<int64_t> bytes_{0};
  std::atomic<int64_t> marches_{0};
  const std::weak_ptr<fmm_internal::CacheCore> owner_;
};

struct FieldCacheOptions {
  // Upper bound on the bytes of all cached entries.
  int64_t max_bytes = int64_t{512} << 20;
};

struct FieldCacheStats {
  int64_t hits = 0;          // field lookups that found the key
  int64_t misses = 0;        // field lookups that had to create it
  int64_t domain_hits = 0;   // the same for domains (speed grids, obstacle distance)
  int64_t domain_misses = 0;
  int64_t evictions = 0;  // entries dropped to honour the byte bound
  int64_t bytes = 0;      // bytes held by cached entries now
  int64_t entries = 0;    // cached entries now
  int64_t max_bytes = 0;  // the configured bound
};

// The LRU byte-bounded cache of fields and domains. Thread-safe.
class FieldCache {
 public:
  explicit FieldCache(FieldCacheOptions options = FieldCacheOptions());
  ~FieldCache();
  FieldCache(const FieldCache&) = delete;
  FieldCache& operator=(const FieldCache&) = delete;

  // The field of (grid.digest(), grid.blocking_rule(), source, speed), created
  // on a miss with nothing marched beyond its source (cheap); use the Field's
  // methods to march. InvalidArgument when `source` is outside the map or
  // blocked.
  [[nodiscard]] absl::StatusOr<std::shared_ptr<Field>> GetField(const OccupancyGrid& grid, CellIndex source,
                                                                SpeedKind speed);
  // The same, completed. DeadlineExceeded/Cancelled from `stop` (the field
  // stays cached, partial).
  [[nodiscard]] absl::StatusOr<std::shared_ptr<Field>> GetCompleteField(const OccupancyGrid& grid,
                                                                        CellIndex source, SpeedKind speed,
                                                                        const StopCondition& stop = StopCondition());
  // The obstacle-distance field of the grid (obstacle_distance.h; metres,
  // row-major), computed once per (digest, blocking rule).
  [[nodiscard]] std::shared_ptr<const std::vector<float>> GetObstacleDistance(const OccupancyGrid& grid);
  // The marching domain of a speed kind for the grid, computed once per
  // (digest, blocking rule, kind).
  [[nodiscard]] std::shared_ptr<const SpeedGrid> GetSpeedGrid(const OccupancyGrid& grid, SpeedKind speed);

  // The cache's one object of type T, made by T's default constructor on
  // first use: state derived from the maps whose fields the cache holds and
  // meant to live as long as they do, such as a memo of searches on them
  // (core/relay's HopTreeMemo). T must be thread-safe and bound its own size;
  // it is not counted in stats(). Clear() drops it too.
  template <typename T>
  [[nodiscard]] std::shared_ptr<T> Companion() {
    std::lock_guard<std::mutex> lock(companions_mutex_);
    std::shared_ptr<void>& companion = companions_[std::type_index(typeid(T))];
    if (companion == nullptr) companion = std::make_shared<T>();
    return std::static_pointer_cast<T>(companion);
  }

  [[nodiscard]] FieldCacheStats stats() const;
  // Drops every entry and companion (held shared pointers stay valid).
  void Clear();

 private:
  std::shared_ptr<fmm_internal::CacheCore> core_;
  std::mutex companions_mutex_;
  absl::flat_hash_map<std::type_index, std::shared_ptr<void>> companions_;
};

// The Voronoi path of DESIGN.md "Relay tree": the descent, from `target` to
// `base_station`, of the field computed from the BS with the clearance speed
// (F = distance to obstacles), taken from `cache` and marched only until
// `target` is frozen. Path rule and status codes as Field::DescendFrom; also
// InvalidArgument when `base_station` is outside the map or blocked.
[[nodiscard]] absl::StatusOr<GridPath> VoronoiPath(FieldCache& cache, const OccupancyGrid& grid,
                                                   CellIndex base_station, CellIndex target,
                                                   const StopCondition& stop = StopCondition());

// The shortest (speed-1) path from `target` to `source`: the descent of the
// uniform field from `source`. Same status codes as VoronoiPath.
[[nodiscard]] absl::StatusOr<GridPath> ShortestPath(FieldCache& cache, const OccupancyGrid& grid, CellIndex source,
                                                    CellIndex target, const StopCondition& stop = StopCondition());

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_FMM_FIELD_CACHE_H_
