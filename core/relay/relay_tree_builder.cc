#include "core/relay/relay_tree_builder.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <deque>
#include <numbers>
#include <string>
#include <thread>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/common/bad_input.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/fmm/field_cache.h"

namespace relayplan {
namespace {

constexpr int kStopCheckInterval = 32;
// Grids from this many cells on build the clearance field on a helper of
// the pool (BuildRelayTree); below, the hand-off is not worth it.
constexpr int64_t kClearanceHelperCells = int64_t{1} << 20;

// A helper's clearance march pauses for the coverage (BuildRelayTree) when
// the goals' areas, at most goals · π · range² cells, exceed this many times
// the grid's cells: the greedy that follows then lasts long enough to hide
// the rest of the march. On the large scenario (2000 x 2000 cells, 200 cells'
// range) that is from about 3200 goals: 5000 goals gain ~65 ms of 760, 1000
// and 2000 goals would lose (the march outlasts their greedy).
constexpr double kPauseClearanceAreaRatio = 100.0;

// Threads that sweep and count coverage areas: the caller and up to three
// workers of the pool.
constexpr int kMaxCoverageThreads = 4;

// Runs `on_caller` on the calling thread and, on a worker of `pool` that is
// free meanwhile, `on_helper` (which may then run twice, so a second run must
// be harmless); returns when both are done.
void RunWithHelper(ThreadPool* pool, const std::function<void()>& on_caller,
                   const std::function<void()>& on_helper) {
  const std::thread::id caller = std::this_thread::get_id();
  bool caller_ran = false;  // the calling thread's only
  (void)ParallelFor(pool, 2, 2, [&](int) -> absl::Status {
    if (std::this_thread::get_id() != caller) {
      on_helper();
    } else if (!caller_ran) {
      caller_ran = true;
      on_caller();
    }
    return absl::OkStatus();
  });
  if (!caller_ran) on_caller();  // a worker took both items
}

// A cell holding goals that still need an x_mc.
struct GoalCell {
  CellIndex cell = 0;
  std::vector<int> goals;  // request indices, ascending
  // The linked cells (CommunicationModel::LinkedRuns), when `stored`.
  std::vector<CellRun> runs;
  bool stored = false;
  bool coverable = false;  // some linked cell is reachable
  bool connected = false;
};

// Adds `delta` to count[c] for every cell c of every run.
void AddOverRuns(const OccupancyGrid& grid, absl::Span<const CellRun> runs, int32_t delta, int32_t* count) {
  const CellIndex width = grid.width();
  for (const CellRun& run : runs) {
    int32_t* cell = count + run.first;
    if (run.vertical) {
      for (int32_t i = 0; i < run.length; ++i) cell[int64_t{i} * width] += delta;
    } else {
      for (int32_t i = 0; i < run.length; ++i) cell[i] += delta;
    }
  }
}

// The row of a cell index by one multiplication and a correction instead of
// a division (exact for any index of a grid: below 2^28).
class RowOf {
 public:
  explicit RowOf(CellIndex width) : width_(width), inverse_(1.0 / width) {}
  int operator()(CellIndex cell) const {
    int row = static_cast<int>(cell * inverse_);
    if (int64_t{row} * width_ > cell) {
      --row;
    } else if (int64_t{row + 1} * width_ <= cell) {
      ++row;
    }
    return row;
  }

 private:
  int64_t width_;
  double inverse_;
};

// Per-cell flags of the construction.
constexpr uint8_t kReachableCell = 1;  // free and connected to the BS
constexpr uint8_t kGoalCell = 2;       // holds goals that need an x_mc

// The initial coverage counts, added up by several threads: each thread
// (`slot`) adds its areas to its own arrays, and Finish() sums them, so the
// counts do not depend on which thread took which area. When the areas hold
// far more cells than the grid (long range, many goals: the large scenario),
// each run adds its weight at its two ends in a difference array -
// row-major for horizontal runs, transposed (x * height + y) for vertical
// ones, so neither strides through memory - and one prefix-sum pass per
// array plus a transposing add make the counts. Otherwise runs are added
// cell by cell. Slot 0 writes into the counts themselves; the other slots'
// arrays (4 bytes a cell, 8 by run ends) are made when they first add.
class InitialCounts {
 public:
  // `count`: grid.cell_count() zeros, filled by Finish(). `first_area`, the
  // cells of one area, and `areas`, how many there are, choose the method.
  InitialCounts(const OccupancyGrid& grid, std::vector<int32_t>* count, int slots, int64_t first_area,
                size_t areas)
      : grid_(grid),
        count_(*count),
        by_run_ends_(first_area * static_cast<int64_t>(areas) > 4 * static_cast<int64_t>(count->size())),
        slots_(slots) {}

  // Adds `weight` over the runs. Calls with different slots may run at once.
  void Add(int slot, absl::Span<const CellRun> runs, int32_t weight) {
    Slot& own = slots_[slot];
    int32_t* count = slot == 0 ? count_.data() : own.count.data();
    if (slot != 0 && own.count.empty()) {
      own.count.assign(count_.size(), 0);
      count = own.count.data();
    }
    if (!by_run_ends_) {
      AddOverRuns(grid_, runs, weight, count);
      return;
    }
    if (own.transposed.empty()) own.transposed.assign(count_.size(), 0);
    const int64_t n = static_cast<int64_t>(count_.size());
    const int64_t width = grid_.width();
    const int64_t height = grid_.height();
    const RowOf row_of(grid_.width());
    for (const CellRun& run : runs) {
      int32_t* diff = count;
      int64_t start = run.first;
      if (run.vertical) {
        diff = own.transposed.data();
        const int64_t row = row_of(run.first);
        start = (run.first - row * width) * height + row;
      }
      diff[start] += weight;
      if (start + run.length < n) diff[start + run.length] -= weight;
    }
  }

  void Finish() {
    std::vector<int32_t> transposed;
    for (size_t s = 0; s < slots_.size(); ++s) {
      Slot& slot = slots_[s];
      if (!slot.count.empty()) {
        for (size_t c = 0; c < count_.size(); ++c) count_[c] += slot.count[c];
        std::vector<int32_t>().swap(slot.count);
      }
      if (transposed.empty()) {
        transposed.swap(slot.transposed);
      } else if (!slot.transposed.empty()) {
        for (size_t c = 0; c < transposed.size(); ++c) transposed[c] += slot.transposed[c];
        std::vector<int32_t>().swap(slot.transposed);
      }
    }
    if (!by_run_ends_) return;
    PrefixSum(count_);
    if (transposed.empty()) return;
    PrefixSum(transposed);
    const int w = grid_.width();
    const int h = grid_.height();
    constexpr int kTile = 64;
    for (int y0 = 0; y0 < h; y0 += kTile) {
      for (int x0 = 0; x0 < w; x0 += kTile) {
        for (int y = y0; y < std::min(h, y0 + kTile); ++y) {
          for (int x = x0; x < std::min(w, x0 + kTile); ++x) {
            count_[static_cast<size_t>(y) * w + x] += transposed[static_cast<size_t>(x) * h + y];
          }
        }
      }
    }
  }

 private:
  struct Slot {
    std::vector<int32_t> count;       // slots other than 0: counts or row-major differences
    std::vector<int32_t> transposed;  // vertical runs' differences, x * height + y (by run ends)
  };

  static void PrefixSum(std::vector<int32_t>& values) {
    int32_t sum = 0;
    for (int32_t& v : values) v = sum += v;
  }

  const OccupancyGrid& grid_;
  std::vector<int32_t>& count_;
  const bool by_run_ends_;
  std::vector<Slot> slots_;
};

// True when some cell of the runs is reachable (the coverage area, linked
// and reachable cells, is not empty). Under line of sight the first run is
// the goal's own reachable cell, so this returns at once.
bool AnyReachable(const OccupancyGrid& grid, absl::Span<const CellRun> runs, absl::Span<const uint8_t> flags) {
  for (const CellRun& run : runs) {
    const CellIndex step = RunStep(grid, run);
    for (int32_t i = 0; i < run.length; ++i) {
      if ((flags[run.first + static_cast<CellIndex>(i) * step] & kReachableCell) != 0) return true;
    }
  }
  return false;
}

// Sorts `keys` ascending: least-significant-digit radix sort over bytes,
// skipping the bytes every key shares (cell indices and nearby distances
// leave about 7 of 8 varying); std::sort for short inputs. `scratch` is
// reused between calls.
void SortKeys(std::vector<uint64_t>& keys, std::vector<uint64_t>& scratch) {
  const size_t n = keys.size();
  if (n < 1024) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  uint64_t all_and = ~uint64_t{0};
  uint64_t all_or = 0;
  for (const uint64_t key : keys) {
    all_and &= key;
    all_or |= key;
  }
  const uint64_t varying = all_and ^ all_or;
  scratch.resize(n);
  uint64_t* from = keys.data();
  uint64_t* to = scratch.data();
  for (int shift = 0; shift < 64; shift += 8) {
    if (((varying >> shift) & 0xff) == 0) continue;
    size_t offsets[256] = {};
    for (size_t i = 0; i < n; ++i) ++offsets[(from[i] >> shift) & 0xff];
    size_t total = 0;
    for (size_t& offset : offsets) {
      const size_t count = offset;
      offset = total;
      total += count;
    }
    for (size_t i = 0; i < n; ++i) to[offsets[(from[i] >> shift) & 0xff]++] = from[i];
    std::swap(from, to);
  }
  if (from != keys.data()) std::copy(from, from + n, keys.data());
}

// The greedy's priority structure: reachable cells bucketed by their coverage
// count. Counts only decrease, so a bucket receives entries only while the
// greedy is above it. When the greedy reaches a bucket, its entries whose
// count is still the bucket's are sorted by (distance from the BS, cell
// index) and the others (stale) are moved down to their current count's
// bucket (dropped at 0); the same happens to entries that go stale while the
// greedy walks the sorted ones. The first current entry is the greedy's pick.
//
// Buckets are lists of fixed-size chunks from one pool, and the chunks of a
// bucket the greedy has taken are reused for the entries it moves down, so
// moving does not reallocate and memory stays at the live entries.
class CoverageBuckets {
 public:
  // `count` is read at every call and may decrease between calls; cells with
  // kReachableCell in `flags` and a positive count take part.
  CoverageBuckets(const std::vector<int32_t>& count, absl::Span<const float> distance,
                  absl::Span<const uint8_t> flags)
      : count_(count), distance_(distance) {
    const int32_t* c = count.data();
    for (size_t cell = 0; cell < count.size(); ++cell) {
      if (c[cell] > 0 && (flags[cell] & kReachableCell) != 0) Append(c[cell], static_cast<CellIndex>(cell));
    }
    top_ = static_cast<int32_t>(heads_.size());
  }

  // The cell with the largest current count (ties: smaller distance, then
  // smaller index), or -1 when every count is 0.
  CellIndex Top() {
    while (true) {
      for (; cursor_ < sorted_.size(); ++cursor_) {
        const CellIndex cell = CellOf(sorted_[cursor_]);
        const int32_t c = count_[cell];
        if (c == top_) return cell;
        if (c > 0) Append(c, cell);
      }
      if (!TakeNextBucket()) return -1;
    }
  }

 private:
  static constexpr int32_t kChunkCells = 1024;
  struct Chunk {
    int32_t size = 0;
    int32_t next = -1;  // the bucket's next chunk, -1 at its end
    CellIndex cells[kChunkCells];
  };

  static CellIndex CellOf(uint64_t key) { return static_cast<CellIndex>(key & 0xffffffffu); }
  uint64_t Key(CellIndex cell) const {
    // Non-negative finite floats order like their bit patterns.
    return (uint64_t{std::bit_cast<uint32_t>(distance_[cell])} << 32) | static_cast<uint32_t>(cell);
  }

  void Append(int32_t bucket, CellIndex cell) {
    if (static_cast<size_t>(bucket) >= heads_.size()) heads_.resize(bucket + 1, -1);
    int32_t head = heads_[bucket];
    if (head < 0 || pool_[head].size == kChunkCells) {
      const int32_t chunk = NewChunk();
      pool_[chunk].next = head;
      heads_[bucket] = head = chunk;
    }
    Chunk& chunk = pool_[head];
    chunk.cells[chunk.size++] = cell;
  }

  int32_t NewChunk() {
    if (!free_.empty()) {
      const int32_t chunk = free_.back();
      free_.pop_back();
      pool_[chunk].size = 0;
      return chunk;
    }
    pool_.emplace_back();
    return static_cast<int32_t>(pool_.size()) - 1;
  }

  // Moves to the highest non-empty bucket below the current one: sorts its
  // current entries into sorted_, moves its stale ones down and frees its
  // chunks. False when no bucket is left.
  bool TakeNextBucket() {
    sorted_.clear();
    cursor_ = 0;
    do {
      if (--top_ <= 0) return false;
    } while (heads_[top_] < 0);
    for (int32_t chunk = heads_[top_]; chunk >= 0;) {
      const Chunk& entries = pool_[chunk];
      for (int32_t i = 0; i < entries.size; ++i) {
        const CellIndex cell = entries.cells[i];
        const int32_t c = count_[cell];
        if (c == top_) {
          sorted_.push_back(Key(cell));
        } else if (c > 0) {
          Append(c, cell);
        }
      }
      free_.push_back(chunk);
      chunk = entries.next;
    }
    heads_[top_] = -1;
    SortKeys(sorted_, scratch_);
    return true;
  }

  const std::vector<int32_t>& count_;
  absl::Span<const float> distance_;
  std::deque<Chunk> pool_;      // chunks never move
  std::vector<int32_t> free_;   // pool chunks no bucket holds
  std::vector<int32_t> heads_;  // by count: the bucket's newest chunk, -1 when empty
  int32_t top_ = 0;             // the bucket sorted_ came from
  std::vector<uint64_t> sorted_;
  std::vector<uint64_t> scratch_;  // for SortKeys
  size_t cursor_ = 0;
};

// The chain outward from the BS along `path` (x_mc first, the BS last): from
// the BS, each next relay is the path point farthest toward x_mc that is
// linked to the previous relay, until x_mc is linked to the last one.
absl::StatusOr<std::vector<GridPosition>> BuildChain(const OccupancyGrid& grid, const CommunicationModel& model,
                                                     CellIndex x_mc, CellIndex base_station,
                                                     const std::vector<CellIndex>& path) {
  if (path.empty() || path.front() != x_mc || path.back() != base_station) {
    return absl::InternalError(absl::StrCat("the Voronoi path from cell ", x_mc, " does not run to the BS"));
  }
  const double range_cells = model.range_m() / grid.resolution();
  const double max_squared = range_cells * range_cells * (1.0 + 1e-9);
  std::vector<GridPosition> chain;
  size_t last = path.size() - 1;  // the previous relay's place on the path
  CellIndex current = base_station;
  while (!model.Linked(grid, current, x_mc)) {
    const Cell c = grid.CellOf(current);
    size_t next = last;
    // path[0] is x_mc, not linked; the first linked point from there on is
    // the farthest along.
    for (size_t j = 1; j < last; ++j) {
      const Cell p = grid.CellOf(path[j]);
      const double dx = p.x - c.x;
      const double dy = p.y - c.y;
      if (dx * dx + dy * dy > max_squared) continue;
      if (model.Linked(grid, current, path[j])) {
        next = j;
        break;
      }
    }
    if (next == last) {
      return absl::InternalError(absl::StrCat("the relay chain to cell ", x_mc, " cannot advance past cell ",
                                              current, " along its Voronoi path"));
    }
    last = next;
    current = path[next];
    chain.push_back(GridPositionOf(grid, current));
  }
  return chain;
}

}  // namespace

const char* UnservedReasonName(UnservedReason reason) {
  switch (reason) {
    case UnservedReason::kOutsideMap:
      return "outside the map";
    case UnservedReason::kBlockedCell:
      return "on a blocked cell";
    case UnservedReason::kUnreachable:
      return "unreachable from the base station";
    case UnservedReason::kNotCoverable:
      return "not coverable";
    case UnservedReason::kTeamTooSmall:
      return "team too small";
  }
  return "unknown";
}

absl::Status ValidateRelayTreeRequest(const OccupancyGrid& grid, const RelayTreeRequest& request,
                                      const CommunicationModel& model) {
  const Point2& bs = request.base_station;
  if (!IsFinite(bs)) return BadInput({"", -1, "base_station"}, "coordinates must be finite numbers");
  const std::optional<Cell> bs_cell = grid.WorldToCell(bs);
  if (!bs_cell) {
    return BadInput({"", -1, "base_station"}, absl::StrFormat("(%g, %g) is outside the map", bs.x, bs.y));
  }
  if (grid.IsBlocked(bs_cell->x, bs_cell->y)) {
    return BadInput({"", -1, "base_station"}, absl::StrFormat("(%g, %g) is on a blocked cell", bs.x, bs.y));
  }
  const double min_range = grid.resolution() * std::sqrt(2.0);
  if (!std::isfinite(model.range_m()) || model.range_m() < min_range) {
    return BadInput({"", -1, "range_m"}, absl::StrFormat("%g m is shorter than one cell diagonal (%g m) of this map",
                                                  model.range_m(), min_range));
  }
  if (request.goals.empty()) return BadInput({"goals", -1, ""}, "at least one goal is required");
  std::unordered_map<std::string, size_t> seen;
  seen.reserve(request.goals.size());
  for (size_t i = 0; i < request.goals.size(); ++i) {
    const Goal& goal = request.goals[i];
    if (goal.id.empty()) return BadInput({"goals", static_cast<int>(i), "id"}, "must not be empty");
    auto [it, inserted] = seen.emplace(goal.id, i);
    if (!inserted) {
      return BadInput({"goals", static_cast<int>(i), "id"},
                      absl::StrCat("\"", goal.id, "\" repeats goals[", it->second, "].id"));
    }
    if (!IsFinite(goal.position)) {
      return BadInput({"goals", static_cast<int>(i), "position"}, "coordinates must be finite numbers");
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<RelayTree> BuildRelayTreeFromFields(const OccupancyGrid& grid, const RelayTreeRequest& request,
                                                   const CommunicationModel& model,
                                                   const RelayTreeFields& fields, const StopCondition& stop,
                                                   ThreadPool* pool) {
  RELAYPLAN_RETURN_IF_ERROR(ValidateRelayTreeRequest(grid, request, model));
  if (static_cast<int>(fields.base_station_distance.size()) != grid.cell_count()) {
    return absl::InternalError("the BS distance field does not match the grid");
  }
  const absl::Span<const float> distance = fields.base_station_distance;
  const CellIndex bs = grid.Index(*grid.WorldToCell(request.base_station));

  RelayTree tree;
  tree.map_digest = grid.digest();
  tree.blocking_rule = grid.blocking_rule();
  tree.base_station = request.base_station;
  tree.base_station_cell = GridPositionOf(grid, bs);
  tree.range_m = model.range_m();
  tree.goals = request.goals;
  tree.goal_cells.assign(request.goals.size(), -1);

  Cluster base_cluster;
  base_cluster.id = 0;
  base_cluster.at_base_station = true;
  base_cluster.x_mc = tree.base_station_cell;

  // Goals needing relays, grouped by cell (random goals repeat cells).
  std::vector<GoalCell> goal_cells;
  std::vector<uint8_t> flags(grid.cell_count());
  for (int c = 0; c < grid.cell_count(); ++c) flags[c] = std::isfinite(distance[c]) ? kReachableCell : 0;
  absl::flat_hash_map<CellIndex, int32_t> goal_cell_of;  // cells with kGoalCell -> index into goal_cells
  for (size_t i = 0; i < request.goals.size(); ++i) {
    const std::optional<Cell> cell = grid.WorldToCell(request.goals[i].position);
    const int goal = static_cast<int>(i);
    if (!cell) {
      tree.unserved.push_back({goal, UnservedReason::kOutsideMap});
      continue;
    }
    const CellIndex index = grid.Index(*cell);
    tree.goal_cells[i] = index;
    if (grid.IsBlocked(index)) {
      tree.unserved.push_back({goal, UnservedReason::kBlockedCell});
    } else if (!std::isfinite(distance[index])) {
      tree.unserved.push_back({goal, UnservedReason::kUnreachable});
    } else if (model.Linked(grid, index, bs)) {
      base_cluster.goals.push_back(goal);
    } else {
      auto [it, inserted] = goal_cell_of.try_emplace(index, static_cast<int32_t>(goal_cells.size()));
      if (inserted) {
        goal_cells.emplace_back().cell = index;
        flags[index] |= kGoalCell;
      }
      goal_cells[it->second].goals.push_back(goal);
    }
  }

  // Coverage counts: the number of not-yet-connected goals linked to a cell
  // (meaningful on reachable cells; the runs also hold linked unreachable
  // cells, whose counts the greedy never reads). The areas are swept by up to
  // `threads` threads taking goal cells in turn; counts are sums, so they do
  // not depend on the order. Which areas are stored within the budget may
  // (the tree does not).
  const int threads = pool == nullptr ? 1 : std::min(kMaxCoverageThreads, pool->workers() + 1);
  std::vector<int32_t> count(grid.cell_count(), 0);
  std::vector<CellRun> runs;
  if (!goal_cells.empty()) {
    if (stop.ShouldStop()) return stop.Status();
    model.LinkedRuns(grid, goal_cells[0].cell, &runs);
  }
  int64_t first_area = 0;
  for (const CellRun& run : runs) first_area += run.length;
  InitialCounts initial_counts(grid, &count, threads, first_area, goal_cells.size());
  std::atomic<int64_t> stored_run_count{0};
  const auto cover = [&](size_t g, int slot, const std::vector<CellRun>& area) {
    GoalCell& goal_cell = goal_cells[g];
    goal_cell.coverable = AnyReachable(grid, area, flags);
    if (!goal_cell.coverable) return;
    initial_counts.Add(slot, area, static_cast<int32_t>(goal_cell.goals.size()));
    const auto size = static_cast<int64_t>(area.size());
    if (stored_run_count.fetch_add(size) + size <= fields.stored_run_budget) {
      goal_cell.runs.assign(area.begin(), area.end());
      goal_cell.stored = true;
    } else {
      stored_run_count.fetch_sub(size);
    }
  };
  if (!goal_cells.empty()) cover(0, 0, runs);
  std::atomic<size_t> next_goal_cell{1};
  RELAYPLAN_RETURN_IF_ERROR(ParallelFor(pool, threads, threads, [&](int slot) -> absl::Status {
    std::vector<CellRun> area;
    for (int taken = 1;; ++taken) {
      const size_t g = next_goal_cell++;
      if (g >= goal_cells.size()) return absl::OkStatus();
      if (taken % kStopCheckInterval == 0 && stop.ShouldStop()) return stop.Status();
      model.LinkedRuns(grid, goal_cells[g].cell, &area);
      cover(g, slot, area);
    }
  }));
  initial_counts.Finish();
  size_t unconnected = 0;
  for (GoalCell& goal_cell : goal_cells) {
    if (goal_cell.coverable) {
      ++unconnected;
      continue;
    }
    for (int goal : goal_cell.goals) tree.unserved.push_back({goal, UnservedReason::kNotCoverable});
    goal_cell.connected = true;
  }
  CoverageBuckets buckets(count, distance, flags);

  if (!base_cluster.goals.empty()) tree.clusters.push_back(std::move(base_cluster));
  std::vector<CellRun> linked;
  // The greedy's first failure, if any: reported after the chains of the
  // clusters picked before it (their order on one thread).
  absl::Status greedy = absl::OkStatus();
  const auto run_greedy = [&] {
    int picks = 0;
    while (unconnected > 0) {
      const CellIndex pick = buckets.Top();
      if (pick < 0) break;
      const int32_t current = count[pick];
      if (++picks % kStopCheckInterval == 0 && stop.ShouldStop()) {
        greedy = stop.Status();
        break;
      }

      // The goals x_mc covers are those linked to it (links are symmetric).
      Cluster cluster;
      cluster.id = static_cast<int>(tree.clusters.size());
      cluster.x_mc = GridPositionOf(grid, pick);
      model.LinkedRuns(grid, pick, &linked);
      int32_t taken = 0;
      for (const CellRun& run : linked) {
        const CellIndex step = RunStep(grid, run);
        for (int32_t i = 0; i < run.length; ++i) {
          const CellIndex c = run.first + static_cast<CellIndex>(i) * step;
          if ((flags[c] & kGoalCell) == 0) continue;
          GoalCell& goal_cell = goal_cells[goal_cell_of.find(c)->second];
          if (goal_cell.connected) continue;
          goal_cell.connected = true;
          --unconnected;
          cluster.goals.insert(cluster.goals.end(), goal_cell.goals.begin(), goal_cell.goals.end());
          const int32_t weight = static_cast<int32_t>(goal_cell.goals.size());
          taken += weight;
          if (!goal_cell.stored) model.LinkedRuns(grid, goal_cell.cell, &runs);
          AddOverRuns(grid, goal_cell.stored ? goal_cell.runs : runs, -weight, count.data());
        }
      }
      if (taken != current || count[pick] != 0) {
        greedy = absl::InternalError(absl::StrCat("coverage count of cell ", pick, " was ", current, " but ",
                                                  taken, " goals are linked to it"));
        break;
      }
      std::sort(cluster.goals.begin(), cluster.goals.end());
      tree.clusters.push_back(std::move(cluster));
    }
  };
  if (fields.prepare_paths && threads > 1) {
    // A worker that is free prepares the paths while the caller runs the greedy.
    RunWithHelper(pool, run_greedy, fields.prepare_paths);
  } else {
    run_greedy();
  }
  // The chains (step 4) depend only on their x_mc: built on the threads,
  // each into its cluster.
  const size_t first_chain = tree.clusters.empty() || !tree.clusters[0].at_base_station ? 0 : 1;
  std::vector<absl::Status> chains(tree.clusters.size() - first_chain);
  (void)ParallelFor(pool, static_cast<int>(chains.size()), threads, [&](int k) -> absl::Status {
    if (stop.ShouldStop()) {
      chains[k] = stop.Status();
      return absl::OkStatus();
    }
    Cluster& cluster = tree.clusters[first_chain + k];
    const CellIndex x_mc = cluster.x_mc.index;
    absl::StatusOr<std::vector<CellIndex>> path = fields.voronoi_path(x_mc);
    absl::StatusOr<std::vector<GridPosition>> chain =
        path.ok() ? BuildChain(grid, model, x_mc, bs, *path) : path.status();
    if (chain.ok()) {
      cluster.chain = *std::move(chain);
    } else {
      chains[k] = chain.status();
    }
    return absl::OkStatus();
  });
  for (const absl::Status& chain : chains) RELAYPLAN_RETURN_IF_ERROR(chain);
  RELAYPLAN_RETURN_IF_ERROR(greedy);
  for (const GoalCell& goal_cell : goal_cells) {
    if (!goal_cell.connected) return absl::InternalError("a coverable goal was left without a cluster");
  }
  std::sort(tree.unserved.begin(), tree.unserved.end(),
            [](const UnservedGoal& a, const UnservedGoal& b) { return a.goal < b.goal; });
  return tree;
}

absl::StatusOr<RelayTree> BuildRelayTree(const OccupancyGrid& grid, const RelayTreeRequest& request,
                                         const CommunicationModel& model, FieldCache& cache,
                                         const StopCondition& stop, ThreadPool* pool) {
  RELAYPLAN_RETURN_IF_ERROR(ValidateRelayTreeRequest(grid, request, model));
  const CellIndex bs = grid.Index(*grid.WorldToCell(request.base_station));
  const bool clearance_helper =
      grid.cell_count() >= kClearanceHelperCells && pool != nullptr && pool->workers() > 0;
  // Set when the coverage starts: a helper's clearance march pauses there
  // when the areas are many (kPauseClearanceAreaRatio).
  std::atomic<bool> coverage_started{false};
  const double range_cells = model.range_m() / grid.resolution();
  const bool pause_clearance =
      static_cast<double>(request.goals.size()) * std::numbers::pi * range_cells * range_cells >
      kPauseClearanceAreaRatio * grid.cell_count();
  auto build = [&]() -> absl::StatusOr<RelayTree> {
    RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<Field> bs_field,
                               cache.GetCompleteField(grid, bs, SpeedKind::kUniform, stop));
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<float> bs_distance, bs_field->Values(stop));
    RelayTreeFields fields;
    fields.base_station_distance = bs_distance;
    fields.voronoi_path = [&](CellIndex from) -> absl::StatusOr<std::vector<CellIndex>> {
      RELAYPLAN_ASSIGN_OR_RETURN(GridPath path, VoronoiPath(cache, grid, bs, from, stop));
      return std::move(path.cells);
    };
    if (clearance_helper) {
      fields.prepare_paths = [&] { (void)cache.GetCompleteField(grid, bs, SpeedKind::kClearance, stop); };
    }
    coverage_started = true;
    return BuildRelayTreeFromFields(grid, request, model, fields, stop, pool);
  };
  if (!clearance_helper) return build();
  // On a large grid the Voronoi paths' clearance field (its domain, the
  // obstacle distance, and its march: ~40 % of the relay tree on the
  // 2000 x 2000 grid) is marched by a helper of `pool` while the calling
  // thread builds the BS field. With many areas (kPauseClearanceAreaRatio)
  // the march pauses when the coverage starts (the helper joins it) and a
  // worker completes it during the greedy (RelayTreeFields::prepare_paths);
  // otherwise the helper joins the coverage once the field is complete. The paths then only descend it, or
  // wait for it in the field's lock. The tree is the same: a partial
  // field's frozen values, and so its descents, equal the complete one's. A
  // failure there (the stop) comes back from the build's own paths. With no
  // helper free, the calling thread builds alone (the clearance item finds
  // the tree built and does nothing). The calling thread is the one that
  // builds, whichever item it takes: the coverage's own helpers come from the
  // pool.
  const StopCondition until_coverage(StopCondition::Clock::time_point::max(), [&] {
    return (pause_clearance && coverage_started.load()) || stop.ShouldStop();
  });
  absl::StatusOr<RelayTree> tree = absl::UnknownError("the relay tree was not built");
  std::atomic<bool> built{false};
  RunWithHelper(
      pool,
      [&] {
        tree = build();
        built = true;
      },
      [&] {
        if (!built) (void)cache.GetCompleteField(grid, bs, SpeedKind::kClearance, until_coverage);
      });
  return tree;
}

}  // namespace relayplan
