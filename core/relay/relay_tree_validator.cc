#include "core/relay/relay_tree_validator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/bad_input.h"
#include "core/grid/scenarios.h"

namespace relayplan {
namespace {

// `where`: the offending field of the tree (core names), for callers that
// report it (a client-supplied tree is bad input naming that field).
absl::Status Violation(const std::string& what, const InputField& where = {}) {
  return WithInputField(absl::FailedPreconditionError(what), where);
}

// Free cells 4-connected to `start` (1) or not (0), from the grid's own
// breadth-first search, which the construction code does not use.
std::vector<uint8_t> ConnectedTo(const OccupancyGrid& grid, CellIndex start) {
  std::vector<uint8_t> reachable(grid.cell_count(), 0);
  for (CellIndex c : ReachableFreeCells(grid, grid.CellCentre(start))) reachable[c] = 1;
  return reachable;
}

absl::Status CheckPosition(const OccupancyGrid& grid, const GridPosition& p, const std::string& name,
                           const InputField& where) {
  if (p.index < 0 || p.index >= grid.cell_count()) {
    return Violation(absl::StrCat(name, " index is outside the map"), where);
  }
  if (!(grid.CellOf(p.index) == p.cell)) return Violation(absl::StrCat(name, " cell does not match its index"), where);
  const Point2 centre = grid.CellCentre(p.cell);
  if (std::abs(centre.x - p.position.x) > 1e-9 || std::abs(centre.y - p.position.y) > 1e-9) {
    return Violation(absl::StrCat(name, " position is not its cell centre"), where);
  }
  return absl::OkStatus();
}

// Position i of a cluster's BS -> chain -> x_mc sequence: the BS at 0, x_mc last.
CellIndex ChainPosition(CellIndex bs, const Cluster& cluster, size_t i) {
  if (i == 0) return bs;
  return i <= cluster.chain.size() ? cluster.chain[i - 1].index : cluster.x_mc.index;
}

std::string PositionName(const Cluster& cluster, size_t i) {
  if (i == 0) return "the BS";
  return i <= cluster.chain.size() ? absl::StrCat("relay ", i - 1) : std::string("x_mc");
}

// Each position is the farthest linked one from the position before it, so
// no position is linked to one two or more places further on.
absl::Status CheckNoShortcut(const OccupancyGrid& grid, const CommunicationModel& model, CellIndex bs,
                             const Cluster& cluster, const std::string& name) {
  const size_t positions = cluster.chain.size() + 2;
  for (size_t i = 0; i + 2 < positions; ++i) {
    for (size_t j = i + 2; j < positions; ++j) {
      if (model.Linked(grid, ChainPosition(bs, cluster, i), ChainPosition(bs, cluster, j))) {
        return Violation(absl::StrCat(name, " ", PositionName(cluster, i), " is linked to ",
                                      PositionName(cluster, j), ": the chain skips no position when placed outward"));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateChainPlacement(const OccupancyGrid& grid, const RelayTree& tree, const CommunicationModel& model,
                                    const VoronoiPathFunction& voronoi_path) {
  const CellIndex bs = tree.base_station_cell.index;
  for (const Cluster& cluster : tree.clusters) {
    if (cluster.at_base_station) continue;
    const std::string name = absl::StrCat("cluster ", cluster.id);
    absl::StatusOr<std::vector<CellIndex>> found = voronoi_path(cluster.x_mc.index);
    if (!found.ok()) return found.status();
    // BS first, x_mc last.
    std::vector<CellIndex> path(found->rbegin(), found->rend());
    if (path.empty() || path.front() != bs || path.back() != cluster.x_mc.index) {
      return Violation(absl::StrCat(name, " Voronoi path does not join x_mc to the BS"));
    }
    for (size_t i = 0; i < path.size(); ++i) {
      if (path[i] < 0 || path[i] >= grid.cell_count() || grid.IsBlocked(path[i])) {
        return Violation(absl::StrCat(name, " Voronoi path point ", i, " is not a free cell"));
      }
      if (i == 0) continue;
      const Cell a = grid.CellOf(path[i - 1]);
      const Cell b = grid.CellOf(path[i]);
      if (std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)) != 1) {
        return Violation(absl::StrCat(name, " Voronoi path points ", i - 1, " and ", i, " are not 8-adjacent"));
      }
    }
    // Place of each position on the path, the BS at 0 and x_mc last.
    std::vector<size_t> place = {0};
    for (size_t r = 0; r < cluster.chain.size(); ++r) {
      const auto at = std::find(path.begin() + static_cast<std::ptrdiff_t>(place.back()) + 1, path.end() - 1,
                                cluster.chain[r].index);
      if (at == path.end() - 1) {
        return Violation(absl::StrCat(name, " relay ", r, " is not on its Voronoi path beyond the position before it"));
      }
      place.push_back(static_cast<size_t>(at - path.begin()));
    }
    place.push_back(path.size() - 1);
    for (size_t i = 1; i < place.size(); ++i) {
      const CellIndex previous = path[place[i - 1]];
      if (!model.Linked(grid, previous, path[place[i]])) {
        return Violation(absl::StrCat(name, " ", PositionName(cluster, i), " is not linked to ",
                                      PositionName(cluster, i - 1)));
      }
      if (i + 1 == place.size()) break;  // x_mc: nothing lies beyond it
      for (size_t q = place[i] + 1; q < path.size(); ++q) {
        if (model.Linked(grid, previous, path[q])) {
          return Violation(absl::StrCat(name, " ", PositionName(cluster, i), " is not the farthest path point linked to ",
                                        PositionName(cluster, i - 1), " (path point ", q, " of ", path.size(),
                                        " is linked to it)"));
        }
      }
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateRelayTree(const OccupancyGrid& grid, const RelayTree& tree, const CommunicationModel& model) {
  if (tree.map_digest != grid.digest()) return Violation("the tree was made for another map (digest differs)", {"", -1, "map_digest"});
  if (tree.blocking_rule != grid.blocking_rule()) return Violation("the tree was made with another blocking rule", {"", -1, "blocking_rule"});
  if (tree.range_m != model.range_m()) return Violation("the tree was made for another communication range", {"", -1, "range_m"});
  const std::optional<Cell> bs_cell = grid.WorldToCell(tree.base_station);
  if (!bs_cell || grid.Index(*bs_cell) != tree.base_station_cell.index) {
    return Violation("the BS position does not snap to the recorded BS cell", {"", -1, "base_station"});
  }
  if (auto s = CheckPosition(grid, tree.base_station_cell, "the BS cell", {"", -1, "base_station_cell"}); !s.ok()) return s;
  const CellIndex bs = tree.base_station_cell.index;
  if (grid.IsBlocked(bs)) return Violation("the BS cell is blocked", {"", -1, "base_station_cell"});
  if (tree.goal_cells.size() != tree.goals.size()) return Violation("goal_cells and goals differ in size", {"", -1, "goal_cells"});

  const std::vector<uint8_t> reachable = ConnectedTo(grid, bs);
  auto reachable_free = [&](CellIndex c) { return c >= 0 && c < grid.cell_count() && reachable[c] != 0; };

  std::vector<int> placed(tree.goals.size(), 0);
  for (size_t k = 0; k < tree.clusters.size(); ++k) {
    const Cluster& cluster = tree.clusters[k];
    const std::string name = absl::StrCat("cluster ", k);
    const auto field = [k](std::string what) { return InputField{"clusters", static_cast<int>(k), std::move(what)}; };
    if (cluster.id != static_cast<int>(k)) return Violation(absl::StrCat(name, " has id ", cluster.id), field("id"));
    if (cluster.goals.empty()) return Violation(absl::StrCat(name, " has no goals"), field("goals"));
    if (auto s = CheckPosition(grid, cluster.x_mc, name + " x_mc", field("x_mc")); !s.ok()) return s;
    if (cluster.at_base_station) {
      if (k != 0) return Violation(absl::StrCat(name, " stands at the BS but is not the first cluster"), field("at_base_station"));
      if (cluster.x_mc.index != bs || !cluster.chain.empty()) {
        return Violation(absl::StrCat(name, " stands at the BS but has a chain or another x_mc"), field("chain"));
      }
    } else {
      if (!reachable_free(cluster.x_mc.index)) {
        return Violation(absl::StrCat(name, " x_mc is not a free cell reachable from the BS"), field("x_mc"));
      }
      CellIndex previous = bs;
      for (size_t r = 0; r < cluster.chain.size(); ++r) {
        const std::string relay = absl::StrCat(name, " relay ", r);
        const InputField relay_field = field(absl::StrCat("chain[", r, "]"));
        if (auto s = CheckPosition(grid, cluster.chain[r], relay, relay_field); !s.ok()) return s;
        if (!reachable_free(cluster.chain[r].index)) {
          return Violation(absl::StrCat(relay, " is not a free cell reachable from the BS"), relay_field);
        }
        if (!model.Linked(grid, previous, cluster.chain[r].index)) {
          return Violation(absl::StrCat(relay, " is not linked to the position before it"), relay_field);
        }
        previous = cluster.chain[r].index;
      }
      if (!model.Linked(grid, previous, cluster.x_mc.index)) {
        return Violation(absl::StrCat(name, " x_mc is not linked to its last relay (or the BS)"), field("x_mc"));
      }
      if (auto s = CheckNoShortcut(grid, model, bs, cluster, name); !s.ok()) return s;
    }
    for (size_t g = 0; g < cluster.goals.size(); ++g) {
      const int goal = cluster.goals[g];
      if (goal < 0 || goal >= static_cast<int>(tree.goals.size())) {
        return Violation(absl::StrCat(name, " names goal ", goal, ", which does not exist"),
                         field(absl::StrCat("goals[", g, "]")));
      }
      ++placed[goal];
      const std::optional<Cell> cell = grid.WorldToCell(tree.goals[goal].position);
      if (!cell || grid.Index(*cell) != tree.goal_cells[goal]) {
        return Violation(absl::StrCat("goal ", goal, " does not snap to its recorded cell"), {"goals", goal, "position"});
      }
      if (!reachable_free(tree.goal_cells[goal])) {
        return Violation(absl::StrCat("served goal ", goal, " is not on a free cell reachable from the BS"),
                         {"goals", goal, "position"});
      }
      if (!model.Linked(grid, tree.goal_cells[goal], cluster.x_mc.index)) {
        return Violation(absl::StrCat("goal ", goal, " is not linked to the x_mc of ", name),
                         field(absl::StrCat("goals[", g, "]")));
      }
    }
  }

  const double range_cells = model.range_m() / grid.resolution();
  const int reach = static_cast<int>(std::ceil(range_cells)) + 1;
  for (size_t u = 0; u < tree.unserved.size(); ++u) {
    const UnservedGoal& unserved = tree.unserved[u];
    const int goal = unserved.goal;
    const InputField reason_field{"unserved", static_cast<int>(u), "reason"};
    if (goal < 0 || goal >= static_cast<int>(tree.goals.size())) {
      return Violation(absl::StrCat("unserved goal ", goal, " does not exist"), {"unserved", static_cast<int>(u), "goal"});
    }
    ++placed[goal];
    const std::optional<Cell> cell = grid.WorldToCell(tree.goals[goal].position);
    const std::string name = absl::StrCat("unserved goal ", goal, " (", UnservedReasonName(unserved.reason), ")");
    switch (unserved.reason) {
      case UnservedReason::kOutsideMap:
        if (cell) return Violation(name + " is inside the map", reason_field);
        break;
      case UnservedReason::kBlockedCell:
        if (!cell || !grid.IsBlocked(cell->x, cell->y)) return Violation(name + " is not on a blocked cell", reason_field);
        break;
      case UnservedReason::kUnreachable:
        if (!cell || grid.IsBlocked(cell->x, cell->y) || reachable[grid.Index(*cell)]) {
          return Violation(name + " is not a free unreachable cell", reason_field);
        }
        break;
      case UnservedReason::kNotCoverable: {
        if (!cell || !reachable[grid.Index(*cell)]) return Violation(name + " is not a reachable free cell", reason_field);
        const CellIndex g = grid.Index(*cell);
        for (int y = cell->y - reach; y <= cell->y + reach; ++y) {
          for (int x = cell->x - reach; x <= cell->x + reach; ++x) {
            if (!grid.InBounds(x, y)) continue;
            const CellIndex c = grid.Index(x, y);
            if (reachable[c] && model.Linked(grid, g, c)) {
              return Violation(absl::StrCat(name, " is linked to reachable cell ", c), reason_field);
            }
          }
        }
        break;
      }
      case UnservedReason::kTeamTooSmall:
        break;
    }
  }
  for (size_t g = 0; g < placed.size(); ++g) {
    if (placed[g] != 1) {
      return Violation(absl::StrCat("goal ", g, " appears ", placed[g], " times among clusters and unserved"),
                       {"goals", static_cast<int>(g), ""});
    }
  }
  return absl::OkStatus();
}

}  // namespace relayplan
