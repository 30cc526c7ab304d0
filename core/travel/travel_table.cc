#include "core/travel/travel_table.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

#include "core/common/parallel_for.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace relayplan {
namespace {

std::vector<CellIndex> SortedUnique(std::vector<CellIndex> cells) {
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

int64_t IndexBytes(const absl::flat_hash_map<CellIndex, int>& index) {
  return static_cast<int64_t>(index.capacity() * (sizeof(CellIndex) + sizeof(int) + 1));
}

absl::flat_hash_map<CellIndex, int> IndexOf(absl::Span<const CellIndex> cells) {
  absl::flat_hash_map<CellIndex, int> index;
  index.reserve(cells.size());
  for (size_t i = 0; i < cells.size(); ++i) index.emplace(cells[i], static_cast<int>(i));
  return index;
}

}  // namespace

std::vector<CellIndex> TravelTable::AnchorsOf(const RelayTree& tree) {
  std::vector<CellIndex> anchors{tree.base_station_cell.index};
  for (const Cluster& cluster : tree.clusters) anchors.push_back(cluster.x_mc.index);
  return SortedUnique(std::move(anchors));
}

std::vector<CellIndex> TravelTable::PointsOf(const RelayTree& tree) {
  std::vector<CellIndex> points{tree.base_station_cell.index};
  for (const Cluster& cluster : tree.clusters) {
    points.push_back(cluster.x_mc.index);
    for (const GridPosition& relay : cluster.chain) points.push_back(relay.index);
    for (const int goal : cluster.goals) points.push_back(tree.goal_cells[goal]);
  }
  return SortedUnique(std::move(points));
}

bool TravelTable::Fits(const RelayTree& tree) const {
  return map_digest_ == tree.map_digest && anchors_ == AnchorsOf(tree) && points_ == PointsOf(tree);
}

int64_t TravelTable::bytes() const {
  int64_t descent_bytes = 0;
  for (const DescentTree& descent : descents_) descent_bytes += descent.bytes();
  return static_cast<int64_t>((anchors_.capacity() + points_.capacity()) * sizeof(CellIndex) +
                              distance_.capacity() * sizeof(float) + descents_.capacity() * sizeof(DescentTree)) +
         IndexBytes(anchor_row_) + IndexBytes(point_column_) + descent_bytes;
}

int64_t TravelTableFixedBytes(const OccupancyGrid& grid, int64_t anchors, int64_t points,
                              const TravelTableOptions& options) {
  const int64_t threads = std::max<int64_t>(1, std::min<int64_t>(options.threads, anchors));
  // A march's window is at most the padded grid (4 bytes a cell) plus its
  // queue, which holds about the front: a few rows' worth.
  const int64_t padded = int64_t{grid.width() + 2} * (grid.height() + 2);
  const int64_t march = padded * static_cast<int64_t>(sizeof(float)) + 16 * int64_t{grid.width() + grid.height()};
  const int64_t scratch = grid.cell_count() * static_cast<int64_t>(sizeof(int32_t));
  const int64_t index_entry = static_cast<int64_t>(sizeof(CellIndex) + sizeof(int) + 1) * 2;
  return anchors * points * static_cast<int64_t>(sizeof(float)) +
         (anchors + points) * (static_cast<int64_t>(sizeof(CellIndex)) + index_entry) +
         anchors * static_cast<int64_t>(sizeof(DescentTree)) + threads * (march + scratch);
}

absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree, FieldCache& cache,
                                               int threads, const StopCondition& stop) {
  ThreadPool pool(std::max(0, threads - 1));
  TravelTableOptions options;
  options.threads = threads;
  options.pool = &pool;
  return ComputeTravelTable(grid, tree, cache, options, stop);
}

absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree, FieldCache& cache,
                                               const TravelTableOptions& options, const StopCondition& stop) {
  if (tree.map_digest != grid.digest()) return absl::InvalidArgumentError("tree: it was made for another map");
  TravelTable table;
  table.map_digest_ = tree.map_digest;
  table.anchors_ = TravelTable::AnchorsOf(tree);
  table.points_ = TravelTable::PointsOf(tree);
  for (const CellIndex cell : table.points_) {
    if (cell < 0 || cell >= grid.cell_count() || grid.IsBlocked(cell)) {
      return absl::InvalidArgumentError(absl::StrCat("tree: cell index ", cell, " is outside the map or blocked"));
    }
  }
  const auto anchors = static_cast<int64_t>(table.anchors_.size());
  const auto columns = static_cast<int64_t>(table.points_.size());
  const int64_t fixed = TravelTableFixedBytes(grid, anchors, columns, options);
  if (options.max_bytes > 0 && fixed > options.max_bytes) {
    return MemoryBudgetExceededError(
        absl::StrCat("the travel table (", anchors, " anchors x ", columns, " points on ", grid.width(), " x ",
                     grid.height(), " cells)"),
        fixed, options.max_bytes);
  }
  table.anchor_row_ = IndexOf(table.anchors_);
  table.point_column_ = IndexOf(table.points_);
  table.distance_.resize(static_cast<size_t>(anchors * columns));
  table.descents_.resize(static_cast<size_t>(anchors));

  // The cache's fields only when it can hold them all (the file comment).
  const int64_t field_bytes = int64_t{grid.width() + 2} * (grid.height() + 2) * static_cast<int64_t>(sizeof(float));
  const bool use_cache = anchors * field_bytes <= cache.stats().max_bytes / 2;
  const std::shared_ptr<const SpeedGrid> domain =
      use_cache ? nullptr : cache.GetSpeedGrid(grid, SpeedKind::kUniform);

  std::mutex scratch_mutex;
  std::vector<std::vector<int32_t>> scratch_pool;
  std::atomic<int64_t> tree_bytes{0};
  RELAYPLAN_RETURN_IF_ERROR(ParallelFor(options.pool, static_cast<int>(anchors), options.threads,
                                        [&](int row) -> absl::Status {
    std::vector<int32_t> scratch;
    {
      std::lock_guard<std::mutex> lock(scratch_mutex);
      if (!scratch_pool.empty()) {
        scratch = std::move(scratch_pool.back());
        scratch_pool.pop_back();
      }
    }
    if (scratch.empty()) scratch.assign(static_cast<size_t>(grid.cell_count()), 0);
    float* out = table.distance_.data() + static_cast<size_t>(row) * columns;
    absl::StatusOr<DescentTree> descent;
    if (use_cache) {
      RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<Field> field,
                                 cache.GetField(grid, table.anchors_[row], SpeedKind::kUniform));
      RELAYPLAN_RETURN_IF_ERROR(field->EnsureFrozen(table.points_, stop));
      for (int64_t j = 0; j < columns; ++j) {
        const std::optional<float> d = field->FrozenDistance(table.points_[j]);
        if (!d) return absl::InternalError("a travel-table point is not frozen after its march");
        out[j] = *d;
      }
      descent = field->MakeDescentTree(table.points_, &scratch);
    } else {
      RELAYPLAN_ASSIGN_OR_RETURN(FastMarcher march, FastMarcher::Create(domain, {table.anchors_[row]}));
      RELAYPLAN_RETURN_IF_ERROR(march.EnsureFrozen(table.points_, stop));
      for (int64_t j = 0; j < columns; ++j) out[j] = march.Value(table.points_[j]);
      descent = DescentTree::Build(march, table.points_, &scratch);
    }
    {
      std::lock_guard<std::mutex> lock(scratch_mutex);
      scratch_pool.push_back(std::move(scratch));
    }
    if (!descent.ok()) return descent.status();
    const int64_t total = tree_bytes.fetch_add(descent->bytes()) + descent->bytes();
    if (options.max_bytes > 0 && fixed + total > options.max_bytes) {
      return MemoryBudgetExceededError(
          absl::StrCat("the travel table (", anchors, " anchors x ", columns, " points on ", grid.width(), " x ",
                       grid.height(), " cells, with its descent trees)"),
          fixed + total, options.max_bytes);
    }
    table.descents_[static_cast<size_t>(row)] = *std::move(descent);
    return absl::OkStatus();
  }));
  return table;
}

}  // namespace relayplan
