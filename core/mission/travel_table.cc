#include "core/mission/travel_table.h"

#include <algorithm>
#include <memory>

#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"

namespace relayplan {
namespace {

std::vector<CellIndex> SortedUnique(std::vector<CellIndex> cells) {
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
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
  const auto map_bytes = [](const absl::flat_hash_map<CellIndex, int>& m) {
    return static_cast<int64_t>(m.capacity() * (sizeof(CellIndex) + sizeof(int) + 1));
  };
  int64_t descent_bytes = 0;
  for (const auto& descent : descents_) descent_bytes += descent->bytes();
  return static_cast<int64_t>((anchors_.capacity() + points_.capacity()) * sizeof(CellIndex) +
                              distance_.capacity() * sizeof(float)) +
         map_bytes(anchor_row_) + map_bytes(point_column_) + descent_bytes;
}

absl::StatusOr<TravelTable> ComputeTravelTable(const OccupancyGrid& grid, const RelayTree& tree, FieldCache& cache,
                                               int threads, const StopCondition& stop) {
  if (tree.map_digest != grid.digest()) return absl::InvalidArgumentError("tree: it was made for another map");
  TravelTable table;
  table.map_digest_ = tree.map_digest;
  table.anchors_ = TravelTable::AnchorsOf(tree);
  table.points_ = TravelTable::PointsOf(tree);
  table.anchor_row_ = IndexOf(table.anchors_);
  table.point_column_ = IndexOf(table.points_);
  const size_t columns = table.points_.size();
  table.distance_.resize(table.anchors_.size() * columns);
  table.descents_.resize(table.anchors_.size());
  RELAYPLAN_RETURN_IF_ERROR(
      ParallelFor(static_cast<int>(table.anchors_.size()), threads, [&](int row) -> absl::Status {
        RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<Field> field,
                                   cache.GetField(grid, table.anchors_[row], SpeedKind::kUniform));
        RELAYPLAN_RETURN_IF_ERROR(field->EnsureFrozen(table.points_, stop));
        float* out = table.distance_.data() + static_cast<size_t>(row) * columns;
        for (size_t j = 0; j < columns; ++j) {
          const std::optional<float> d = field->FrozenDistance(table.points_[j]);
          if (!d) return absl::InternalError("a travel-table point is not frozen after its march");
          out[j] = *d;
        }
        table.descents_[row] = field->MakeDescentMap();
        return absl::OkStatus();
      }));
  return table;
}

}  // namespace relayplan
