#include "proto/api/relay_tree_conversion.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "proto/api/grid_conversion.h"
#include "proto/grid_digest.h"

namespace relayplan::api {

relayplan::v1::UnservedReason ToProto(UnservedReason reason) {
  switch (reason) {
    case UnservedReason::kOutsideMap: return relayplan::v1::UNSERVED_REASON_OUTSIDE_MAP;
    case UnservedReason::kBlockedCell: return relayplan::v1::UNSERVED_REASON_BLOCKED_CELL;
    case UnservedReason::kUnreachable: return relayplan::v1::UNSERVED_REASON_UNREACHABLE;
    case UnservedReason::kNotCoverable: return relayplan::v1::UNSERVED_REASON_NOT_COVERABLE;
    case UnservedReason::kTeamTooSmall: return relayplan::v1::UNSERVED_REASON_TEAM_TOO_SMALL;
  }
  return relayplan::v1::UNSERVED_REASON_UNSPECIFIED;
}

std::optional<UnservedReason> FromProto(relayplan::v1::UnservedReason reason) {
  switch (reason) {
    case relayplan::v1::UNSERVED_REASON_OUTSIDE_MAP: return UnservedReason::kOutsideMap;
    case relayplan::v1::UNSERVED_REASON_BLOCKED_CELL: return UnservedReason::kBlockedCell;
    case relayplan::v1::UNSERVED_REASON_UNREACHABLE: return UnservedReason::kUnreachable;
    case relayplan::v1::UNSERVED_REASON_NOT_COVERABLE: return UnservedReason::kNotCoverable;
    case relayplan::v1::UNSERVED_REASON_TEAM_TOO_SMALL: return UnservedReason::kTeamTooSmall;
    default: return std::nullopt;
  }
}

relayplan::v1::GridPosition ToProto(const GridPosition& position) {
  relayplan::v1::GridPosition out;
  out.set_cell_index(position.index);
  *out.mutable_cell() = ToProto(position.cell);
  *out.mutable_position() = ToProto(position.position);
  return out;
}

GridPosition FromProto(const relayplan::v1::GridPosition& position) {
  return GridPosition{position.cell_index(), FromProto(position.cell()), FromProto(position.position())};
}

relayplan::v1::RelayTree ToProto(const RelayTree& tree) {
  relayplan::v1::RelayTree out;
  out.set_map_digest(tree.map_digest);
  out.set_unknown_is_free(tree.blocking_rule == BlockingRule::kUnknownIsFree);
  *out.mutable_base_station() = ToProto(tree.base_station);
  *out.mutable_base_station_cell() = ToProto(tree.base_station_cell);
  out.set_comm_range_m(tree.range_m);
  for (const Goal& goal : tree.goals) *out.add_goals() = ToProto(goal);
  for (const CellIndex cell : tree.goal_cells) out.add_goal_cell_indices(cell);
  for (const Cluster& cluster : tree.clusters) {
    relayplan::v1::Cluster* wire = out.add_clusters();
    wire->set_id(cluster.id);
    wire->set_at_base_station(cluster.at_base_station);
    *wire->mutable_x_mc() = ToProto(cluster.x_mc);
    for (const GridPosition& relay : cluster.chain) *wire->add_chain() = ToProto(relay);
    for (const int goal : cluster.goals) wire->add_goal_indices(goal);
    wire->set_relays_required(cluster.relays_required());
  }
  for (const UnservedGoal& unserved : tree.unserved) {
    relayplan::v1::UnservedGoal* wire = out.add_unserved();
    wire->set_goal_index(unserved.goal);
    if (unserved.goal >= 0 && unserved.goal < static_cast<int>(tree.goals.size())) {
      wire->set_goal_id(tree.goals[unserved.goal].id);
    }
    wire->set_reason(ToProto(unserved.reason));
  }
  return out;
}

std::optional<RelayTree> FromProto(const relayplan::v1::RelayTree& tree, std::string_view path,
                                   ViolationCollector& violations) {
  const size_t before = violations.total();
  RelayTree out;
  if (!IsWellFormedDigest(tree.map_digest())) {
    violations.Add(FieldPath(path, "map_digest"), "must be 64 lowercase hex digits");
  }
  out.map_digest = tree.map_digest();
  out.blocking_rule = tree.unknown_is_free() ? BlockingRule::kUnknownIsFree : BlockingRule::kUnknownIsBlocked;
  if (auto bs = FromProto(tree.base_station(), tree.has_base_station(), FieldPath(path, "base_station"), violations)) {
    out.base_station = *bs;
  }
  out.base_station_cell = FromProto(tree.base_station_cell());
  if (!std::isfinite(tree.comm_range_m()) || tree.comm_range_m() <= 0.0) {
    violations.Add(FieldPath(path, "comm_range_m"),
                   absl::StrCat("must be a finite number of metres > 0, got ", tree.comm_range_m()));
  }
  out.range_m = tree.comm_range_m();
  if (auto goals = FromProto(tree.goals(), FieldPath(path, "goals"), violations)) out.goals = std::move(*goals);
  const int goal_count = tree.goals_size();

  if (tree.goal_cell_indices_size() != goal_count) {
    violations.Add(FieldPath(path, "goal_cell_indices"),
                   absl::StrCat("has ", tree.goal_cell_indices_size(), " entries for ", goal_count, " goals"));
  }
  for (int i = 0; i < tree.goal_cell_indices_size(); ++i) {
    const int32_t cell = tree.goal_cell_indices(i);
    if (cell < -1) {
      violations.Add(FieldPath(FieldPath(path, "goal_cell_indices"), static_cast<size_t>(i)),
                     absl::StrCat("is ", cell, "; a cell index or -1 (outside the map)"));
    }
    out.goal_cells.push_back(cell);
  }

  // 0 = not seen, 1 = in a cluster, 2 = unserved.
  std::vector<int> seen(static_cast<size_t>(goal_count), 0);
  for (int k = 0; k < tree.clusters_size(); ++k) {
    const relayplan::v1::Cluster& wire = tree.clusters(k);
    const std::string cluster_path = FieldPath(FieldPath(path, "clusters"), static_cast<size_t>(k));
    if (wire.id() != k) {
      violations.Add(FieldPath(cluster_path, "id"), absl::StrCat("is ", wire.id(), "; must equal its index ", k));
    }
    if (wire.at_base_station() && k != 0) {
      violations.Add(FieldPath(cluster_path, "at_base_station"), "only cluster 0 can be the base-station cluster");
    }
    if (wire.at_base_station() && wire.chain_size() != 0) {
      violations.Add(FieldPath(cluster_path, "chain"), "the base-station cluster has no chain");
    }
    if (wire.goal_indices_size() == 0) {
      violations.Add(FieldPath(cluster_path, "goal_indices"), "a cluster serves at least one goal");
    }
    Cluster cluster;
    cluster.id = k;
    cluster.at_base_station = wire.at_base_station();
    cluster.x_mc = FromProto(wire.x_mc());
    for (const auto& relay : wire.chain()) cluster.chain.push_back(FromProto(relay));
    int previous = -1;
    for (int j = 0; j < wire.goal_indices_size(); ++j) {
      const int goal = wire.goal_indices(j);
      const std::string goal_path = FieldPath(FieldPath(cluster_path, "goal_indices"), static_cast<size_t>(j));
      if (goal < 0 || goal >= goal_count) {
        violations.Add(goal_path, absl::StrCat("is ", goal, "; the tree has ", goal_count, " goals"));
        continue;
      }
      if (goal <= previous) violations.Add(goal_path, "goal indices must be ascending and distinct");
      previous = goal;
      if (seen[goal] != 0) violations.Add(goal_path, absl::StrCat("goal ", goal, " is already in another cluster"));
      seen[goal] = 1;
      cluster.goals.push_back(goal);
    }
    out.clusters.push_back(std::move(cluster));
  }
  int previous = -1;
  for (int u = 0; u < tree.unserved_size(); ++u) {
    const relayplan::v1::UnservedGoal& wire = tree.unserved(u);
    const std::string unserved_path = FieldPath(FieldPath(path, "unserved"), static_cast<size_t>(u));
    const int goal = wire.goal_index();
    std::optional<UnservedReason> reason = FromProto(wire.reason());
    if (!reason.has_value()) violations.Add(FieldPath(unserved_path, "reason"), "must be a known reason");
    if (goal < 0 || goal >= goal_count) {
      violations.Add(FieldPath(unserved_path, "goal_index"),
                     absl::StrCat("is ", goal, "; the tree has ", goal_count, " goals"));
      continue;
    }
    if (goal <= previous) {
      violations.Add(FieldPath(unserved_path, "goal_index"), "unserved goals must be ascending and distinct");
    }
    previous = goal;
    if (seen[goal] != 0) {
      violations.Add(FieldPath(unserved_path, "goal_index"),
                     absl::StrCat("goal ", goal, " is also in a cluster or listed twice"));
    }
    seen[goal] = 2;
    out.unserved.push_back(UnservedGoal{goal, reason.value_or(UnservedReason::kNotCoverable)});
  }
  for (int goal = 0; goal < goal_count; ++goal) {
    if (seen[goal] == 0) {
      violations.Add(FieldPath(FieldPath(path, "goals"), static_cast<size_t>(goal)),
                     "is in no cluster and not listed unserved");
    }
  }
  if (violations.total() != before) return std::nullopt;
  return out;
}

absl::StatusOr<RelayTree> FromProto(const relayplan::v1::RelayTree& tree) {
  ViolationCollector violations;
  std::optional<RelayTree> out = FromProto(tree, "", violations);
  if (!out.has_value()) return violations.ToStatus();
  return std::move(*out);
}

namespace {

void CheckPosition(const GridPosition& position, const OccupancyGrid& grid, const std::string& path,
                   ViolationCollector& violations) {
  if (!grid.InBounds(position.cell.x, position.cell.y)) {
    violations.Add(FieldPath(path, "cell"), absl::StrCat("(", position.cell.x, ", ", position.cell.y,
                                                         ") is outside the ", grid.width(), " x ", grid.height(),
                                                         " grid"));
    return;
  }
  if (position.index != grid.Index(position.cell)) {
    violations.Add(FieldPath(path, "cell_index"),
                   absl::StrCat("is ", position.index, " but cell (", position.cell.x, ", ", position.cell.y,
                                ") has index ", grid.Index(position.cell)));
  }
}

}  // namespace

void CheckTreeFitsGrid(const RelayTree& tree, const OccupancyGrid& grid, std::string_view path,
                       ViolationCollector& violations) {
  if (tree.map_digest != grid.digest()) {
    violations.Add(FieldPath(path, "map_digest"), absl::StrCat("the tree was made for map ", tree.map_digest,
                                                               ", not for the request's map ", grid.digest()));
    return;
  }
  if (tree.blocking_rule != grid.blocking_rule()) {
    violations.Add(FieldPath(path, "unknown_is_free"), "differs from the request's map.unknown_is_free");
  }
  CheckPosition(tree.base_station_cell, grid, FieldPath(path, "base_station_cell"), violations);
  for (size_t i = 0; i < tree.goal_cells.size(); ++i) {
    if (tree.goal_cells[i] >= grid.cell_count()) {
      violations.Add(FieldPath(FieldPath(path, "goal_cell_indices"), i),
                     absl::StrCat("is ", tree.goal_cells[i], "; the grid has ", grid.cell_count(), " cells"));
    }
  }
  for (size_t k = 0; k < tree.clusters.size(); ++k) {
    const std::string cluster_path = FieldPath(FieldPath(path, "clusters"), k);
    CheckPosition(tree.clusters[k].x_mc, grid, FieldPath(cluster_path, "x_mc"), violations);
    for (size_t r = 0; r < tree.clusters[k].chain.size(); ++r) {
      CheckPosition(tree.clusters[k].chain[r], grid, FieldPath(FieldPath(cluster_path, "chain"), r), violations);
    }
  }
}

}  // namespace relayplan::api
