#include "core/fmm/field_cache.h"

#include <list>
#include <optional>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "core/fmm/obstacle_distance.h"

namespace relayplan {

const char* SpeedKindName(SpeedKind kind) {
  switch (kind) {
    case SpeedKind::kUniform:
      return "uniform";
    case SpeedKind::kClearance:
      return "clearance";
  }
  return "unknown";
}

namespace fmm_internal {
namespace {

// Domain entries use this source in their key.
constexpr CellIndex kDomainSource = -1;

absl::Status ValidateCell(const OccupancyGrid& grid, CellIndex cell, const char* what) {
  if (cell < 0 || cell >= grid.cell_count()) {
    return absl::InvalidArgumentError(absl::StrCat(what, " cell index ", cell, " is outside the ", grid.width(),
                                                   " x ", grid.height(), " map"));
  }
  return absl::OkStatus();
}

}  // namespace

struct Entry {
  std::mutex mutex;
  bool ready = false;  // guarded by mutex; the fields below are set once before ready
  absl::Status status;
  std::shared_ptr<Field> field;
  std::shared_ptr<const SpeedGrid> domain;
  std::shared_ptr<const std::vector<float>> obstacle_distance;
};

class CacheCore : public std::enable_shared_from_this<CacheCore> {
 public:
  explicit CacheCore(FieldCacheOptions options) : options_(options) {}

  absl::StatusOr<std::shared_ptr<Field>> GetField(const OccupancyGrid& grid, CellIndex source, SpeedKind speed) {
    if (absl::Status status = ValidateCell(grid, source, "source"); !status.ok()) return status;
    if (grid.IsBlocked(source)) {
      const Cell c = grid.CellOf(source);
      return absl::InvalidArgumentError(absl::StrCat("source cell (", c.x, ", ", c.y, ") is blocked"));
    }
    const FieldKey key{grid.digest(), grid.blocking_rule(), source, speed};
    const std::shared_ptr<Entry> entry = Lookup(key);
    bool computed = false;
    absl::Status status;
    std::shared_ptr<Field> field;
    {
      std::lock_guard<std::mutex> lock(entry->mutex);
      if (!entry->ready) {
        computed = true;
        absl::StatusOr<FastMarcher> marcher = FastMarcher::Create(Domain(grid, speed, nullptr), {source});
        if (marcher.ok()) {
          entry->field = std::shared_ptr<Field>(new Field(key, *std::move(marcher), weak_from_this()));
        } else {
          entry->status = marcher.status();
        }
        entry->ready = true;
      }
      status = entry->status;
      field = entry->field;
    }
    if (!status.ok()) {
      Erase(key, entry.get());
      return status;
    }
    if (computed) Account(key, entry.get(), field.get(), field->bytes_held());
    return field;
  }

  // The domain of `speed` for `grid`; also its obstacle distance when asked.
  std::shared_ptr<const SpeedGrid> Domain(const OccupancyGrid& grid, SpeedKind speed,
                                          std::shared_ptr<const std::vector<float>>* obstacle_distance) {
    const FieldKey key{grid.digest(), grid.blocking_rule(), kDomainSource, speed};
    const std::shared_ptr<Entry> entry = Lookup(key);
    bool computed = false;
    std::shared_ptr<const SpeedGrid> domain;
    std::shared_ptr<const std::vector<float>> distance;
    {
      std::lock_guard<std::mutex> lock(entry->mutex);
      if (!entry->ready) {
        computed = true;
        if (speed == SpeedKind::kUniform) {
          entry->domain = SpeedGrid::Uniform(grid);
        } else {
          auto edt = std::make_shared<const std::vector<float>>(ObstacleDistance(grid));
          // The unsaturated clearance speed is the obstacle distance itself
          // (ClearanceSpeed would copy it unchanged); its values are finite
          // and non-negative, so this cannot fail.
          absl::StatusOr<std::shared_ptr<const SpeedGrid>> d = SpeedGrid::WithSpeed(grid, *edt);
          entry->domain = *std::move(d);
          entry->obstacle_distance = std::move(edt);
        }
        entry->ready = true;
      }
      domain = entry->domain;
      distance = entry->obstacle_distance;
    }
    if (computed) {
      const int64_t bytes =
          domain->bytes() + (distance ? static_cast<int64_t>(distance->capacity() * sizeof(float)) : 0);
      Account(key, entry.get(), entry.get(), bytes);
    }
    if (obstacle_distance != nullptr) *obstacle_distance = std::move(distance);
    return domain;
  }

  // Re-counts a field's bytes after it grew (called by the field, outside its lock).
  // Reads the field's count under this lock, so that of concurrent callers
  // the last one publishes the newest count.
  void AccountField(const FieldKey& key, const Field* field) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = slots_.find(key);
    if (it == slots_.end() || it->second.identity != field) return;  // evicted (or replaced)
    SetBytes(it->second, field->bytes_held());
    EvictLocked();
  }

  FieldCacheStats stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    FieldCacheStats s = stats_;
    s.bytes = total_bytes_;
    s.entries = static_cast<int64_t>(slots_.size());
    s.max_bytes = options_.max_bytes;
    return s;
  }

  void Clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_.clear();
    lru_.clear();
    total_bytes_ = 0;
  }

 private:
  struct Slot {
    std::shared_ptr<Entry> entry;
    std::list<FieldKey>::iterator lru;
    int64_t bytes = 0;
    const void* identity = nullptr;  // the Field (or Entry) whose bytes this slot counts
  };

  // Finds the key (a hit, moved to the front) or inserts an empty entry (a miss).
  std::shared_ptr<Entry> Lookup(const FieldKey& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = slots_.find(key);
    const bool is_domain = key.source == kDomainSource;
    if (it != slots_.end()) {
      ++(is_domain ? stats_.domain_hits : stats_.hits);
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return it->second.entry;
    }
    ++(is_domain ? stats_.domain_misses : stats_.misses);
    lru_.push_front(key);
    Slot slot;
    slot.entry = std::make_shared<Entry>();
    slot.lru = lru_.begin();
    std::shared_ptr<Entry> entry = slot.entry;
    slots_.emplace(key, std::move(slot));
    return entry;
  }

  void Account(const FieldKey& key, const Entry* entry, const void* identity, int64_t bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = slots_.find(key);
    if (it == slots_.end() || it->second.entry.get() != entry) return;
    it->second.identity = identity;
    SetBytes(it->second, bytes);
    EvictLocked();
  }

  void Erase(const FieldKey& key, const Entry* entry) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = slots_.find(key);
    if (it == slots_.end() || it->second.entry.get() != entry) return;
    total_bytes_ -= it->second.bytes;
    lru_.erase(it->second.lru);
    slots_.erase(it);
  }

  void SetBytes(Slot& slot, int64_t bytes) {
    total_bytes_ += bytes - slot.bytes;
    slot.bytes = bytes;
  }

  void EvictLocked() {
    while (total_bytes_ > options_.max_bytes && !lru_.empty()) {
      auto it = slots_.find(lru_.back());
      total_bytes_ -= it->second.bytes;
      slots_.erase(it);
      lru_.pop_back();
      ++stats_.evictions;
    }
  }

  const FieldCacheOptions options_;
  mutable std::mutex mutex_;
  absl::flat_hash_map<FieldKey, Slot> slots_;  // guarded by mutex_
  std::list<FieldKey> lru_;                    // most recent first; guarded by mutex_
  int64_t total_bytes_ = 0;                    // guarded by mutex_
  FieldCacheStats stats_;                      // hits, misses, evictions; guarded by mutex_
};

}  // namespace fmm_internal

// ---------------------------------------------------------------------------
// Field

namespace {

absl::Status CheckCells(absl::Span<const CellIndex> cells, int width, int height) {
  for (const CellIndex cell : cells) {
    if (cell < 0 || cell >= width * height) {
      return absl::InvalidArgumentError(
          absl::StrCat("cell index ", cell, " is outside the ", width, " x ", height, " map"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

Field::Field(FieldKey key, FastMarcher marcher, std::weak_ptr<fmm_internal::CacheCore> owner)
    : key_(std::move(key)),
      width_(marcher.domain().width()),
      height_(marcher.domain().height()),
      marcher_(std::move(marcher)),
      owner_(std::move(owner)) {
  bytes_.store(marcher_.bytes_held(), std::memory_order_relaxed);
  complete_.store(marcher_.complete(), std::memory_order_release);
}

template <typename MarchFn>
absl::Status Field::Advance(MarchFn&& march) {
  if (complete()) return absl::OkStatus();
  int64_t before = 0;
  int64_t after = 0;
  absl::Status status;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (marcher_.complete()) return absl::OkStatus();
    before = bytes_.load(std::memory_order_relaxed);
    const int64_t progress = marcher_.progress();
    status = march(marcher_);
    std::lock_guard<std::mutex> descent_lock(descent_mutex_);
    if (marcher_.progress() != progress) {
      marches_.fetch_add(1, std::memory_order_relaxed);
      descent_.reset();  // out of date
      tree_.reset();
      std::vector<CellIndex>().swap(tree_starts_);
    }
    after = marcher_.bytes_held() + KeptDescentBytes();
    bytes_.store(after, std::memory_order_relaxed);
    if (marcher_.complete()) complete_.store(true, std::memory_order_release);
  }
  if (after != before) {
    if (std::shared_ptr<fmm_internal::CacheCore> owner = owner_.lock()) owner->AccountField(key_, this);
  }
  return status;
}

absl::StatusOr<float> Field::Distance(CellIndex cell, const StopCondition& stop) {
  if (cell < 0 || cell >= width_ * height_) {
    return absl::InvalidArgumentError(
        absl::StrCat("cell index ", cell, " is outside the ", width_, " x ", height_, " map"));
  }
  if (complete()) return marcher_.Value(cell);
  std::optional<float> value;
  absl::Status status = Advance([&](FastMarcher& m) {
    absl::Status s = m.EnsureFrozen({cell}, stop);
    if (s.ok()) value = m.Value(cell);
    return s;
  });
  if (!status.ok()) return status;
  if (!value.has_value()) value = marcher_.Value(cell);  // another thread completed it
  return *value;
}

std::optional<float> Field::FrozenDistance(CellIndex cell) const {
  if (cell < 0 || cell >= width_ * height_) return std::nullopt;
  if (complete()) return marcher_.Value(cell);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!marcher_.IsFrozen(cell)) return std::nullopt;
  return marcher_.Value(cell);
}

absl::Status Field::EnsureFrozen(absl::Span<const CellIndex> cells, const StopCondition& stop) {
  if (absl::Status status = CheckCells(cells, width_, height_); !status.ok()) return status;
  return Advance([&](FastMarcher& m) { return m.EnsureFrozen(cells, stop); });
}

absl::Status Field::EnsureAnyFrozen(absl::Span<const CellIndex> cells, const StopCondition& stop) {
  if (absl::Status status = CheckCells(cells, width_, height_); !status.ok()) return status;
  return Advance([&](FastMarcher& m) { return m.EnsureAnyFrozen(cells, stop); });
}

absl::Status Field::Complete(const StopCondition& stop) {
  return Advance([&](FastMarcher& m) { return m.Complete(stop); });
}

absl::StatusOr<std::vector<float>> Field::Values(const StopCondition& stop) {
  if (absl::Status status = Complete(stop); !status.ok()) return status;
  return marcher_.FrozenValues();
}

std::shared_ptr<const DescentMap> Field::MakeDescentMap() const {
  std::unique_lock<std::mutex> march_lock(mutex_, std::defer_lock);
  if (!complete()) march_lock.lock();  // the march may not advance while the map is built
  std::shared_ptr<const DescentMap> map;
  {
    std::lock_guard<std::mutex> lock(descent_mutex_);
    if (descent_ != nullptr && descent_progress_ == marcher_.progress()) return descent_;
    descent_ = std::make_shared<const DescentMap>(DescentMap::Build(marcher_));
    descent_progress_ = marcher_.progress();
    map = descent_;
    bytes_.store(marcher_.bytes_held() + KeptDescentBytes(), std::memory_order_relaxed);
  }
  if (march_lock.owns_lock()) march_lock.unlock();
  if (std::shared_ptr<fmm_internal::CacheCore> owner = owner_.lock()) owner->AccountField(key_, this);
  return map;
}

int64_t Field::KeptDescentBytes() const {
  return (descent_ != nullptr ? descent_->bytes() : 0) + (tree_ != nullptr ? tree_->bytes() : 0) +
         static_cast<int64_t>(tree_starts_.capacity() * sizeof(CellIndex));
}

absl::StatusOr<DescentTree> Field::MakeDescentTree(absl::Span<const CellIndex> starts,
                                                  std::vector<int32_t>* scratch) const {
  std::unique_lock<std::mutex> march_lock(mutex_, std::defer_lock);
  if (!complete()) march_lock.lock();  // the march may not advance while the tree is built
  {
    std::lock_guard<std::mutex> lock(descent_mutex_);
    if (tree_ != nullptr && tree_progress_ == marcher_.progress() && absl::MakeConstSpan(tree_starts_) == starts) {
      return *tree_;
    }
  }
  absl::StatusOr<DescentTree> tree = DescentTree::Build(marcher_, starts, scratch);
  if (!tree.ok()) return tree;
  {
    std::lock_guard<std::mutex> lock(descent_mutex_);
    tree_ = std::make_shared<const DescentTree>(*tree);
    tree_starts_.assign(starts.begin(), starts.end());
    tree_progress_ = marcher_.progress();
    bytes_.store(marcher_.bytes_held() + KeptDescentBytes(), std::memory_order_relaxed);
  }
  if (march_lock.owns_lock()) march_lock.unlock();
  if (std::shared_ptr<fmm_internal::CacheCore> owner = owner_.lock()) owner->AccountField(key_, this);
  return tree;
}

absl::StatusOr<GridPath> Field::DescendFrom(const OccupancyGrid& grid, CellIndex start, const StopCondition& stop) {
  if (grid.digest() != key_.map_digest || grid.blocking_rule() != key_.blocking_rule) {
    return absl::InvalidArgumentError("the grid is not the map this field was computed on (digest or blocking rule)");
  }
  if (start < 0 || start >= width_ * height_) {
    return absl::InvalidArgumentError(
        absl::StrCat("start cell index ", start, " is outside the ", width_, " x ", height_, " map"));
  }
  if (complete()) return DescendPath(grid, marcher_, start);
  std::optional<absl::StatusOr<GridPath>> path;
  absl::Status status = Advance([&](FastMarcher& m) {
    absl::Status s = m.EnsureFrozen({start}, stop);
    if (s.ok()) path = DescendPath(grid, m, start);
    return s;
  });
  if (!status.ok()) return status;
  if (!path.has_value()) return DescendPath(grid, marcher_, start);
  return *std::move(path);
}

// ---------------------------------------------------------------------------
// FieldCache

FieldCache::FieldCache(FieldCacheOptions options) : core_(std::make_shared<fmm_internal::CacheCore>(options)) {}
FieldCache::~FieldCache() = default;

absl::StatusOr<std::shared_ptr<Field>> FieldCache::GetField(const OccupancyGrid& grid, CellIndex source,
                                                            SpeedKind speed) {
  return core_->GetField(grid, source, speed);
}

absl::StatusOr<std::shared_ptr<Field>> FieldCache::GetCompleteField(const OccupancyGrid& grid, CellIndex source,
                                                                    SpeedKind speed, const StopCondition& stop) {
  absl::StatusOr<std::shared_ptr<Field>> field = core_->GetField(grid, source, speed);
  if (!field.ok()) return field.status();
  if (absl::Status status = (*field)->Complete(stop); !status.ok()) return status;
  return field;
}

std::shared_ptr<const std::vector<float>> FieldCache::GetObstacleDistance(const OccupancyGrid& grid) {
  std::shared_ptr<const std::vector<float>> distance;
  (void)core_->Domain(grid, SpeedKind::kClearance, &distance);
  return distance;
}

std::shared_ptr<const SpeedGrid> FieldCache::GetSpeedGrid(const OccupancyGrid& grid, SpeedKind speed) {
  return core_->Domain(grid, speed, nullptr);
}

FieldCacheStats FieldCache::stats() const { return core_->stats(); }

void FieldCache::Clear() {
  core_->Clear();
  std::lock_guard<std::mutex> lock(companions_mutex_);
  companions_.clear();
}

// ---------------------------------------------------------------------------
// Paths

namespace {

absl::StatusOr<GridPath> DescendCached(FieldCache& cache, const OccupancyGrid& grid, CellIndex source,
                                       CellIndex target, SpeedKind speed, const StopCondition& stop) {
  if (target < 0 || target >= grid.cell_count()) {
    return absl::InvalidArgumentError(absl::StrCat("target cell index ", target, " is outside the ",
                                                   grid.width(), " x ", grid.height(), " map"));
  }
  absl::StatusOr<std::shared_ptr<Field>> field = cache.GetField(grid, source, speed);
  if (!field.ok()) return field.status();
  return (*field)->DescendFrom(grid, target, stop);
}

}  // namespace

absl::StatusOr<GridPath> VoronoiPath(FieldCache& cache, const OccupancyGrid& grid, CellIndex base_station,
                                     CellIndex target, const StopCondition& stop) {
  return DescendCached(cache, grid, base_station, target, SpeedKind::kClearance, stop);
}

absl::StatusOr<GridPath> ShortestPath(FieldCache& cache, const OccupancyGrid& grid, CellIndex source,
                                      CellIndex target, const StopCondition& stop) {
  return DescendCached(cache, grid, source, target, SpeedKind::kUniform, stop);
}

}  // namespace relayplan
