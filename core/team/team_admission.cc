#include "core/team/team_admission.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "core/common/bad_input.h"

namespace relayplan {

absl::Status ValidateTeamInput(absl::Span<const Robot> robots, const MissionOptions& options) {
  if (!std::isfinite(options.speed_mps) || options.speed_mps <= 0.0) {
    return BadInput({"", -1, "speed_mps"},
                    absl::StrCat("must be a positive number of m/s, got ", options.speed_mps));
  }
  if (!std::isfinite(options.service_time_s) || options.service_time_s < 0.0) {
    return BadInput({"", -1, "service_time_s"},
                    absl::StrCat("must be zero or more seconds, got ", options.service_time_s));
  }
  if (robots.empty()) return BadInput({"robots", -1, ""}, "at least one robot is required");
  absl::flat_hash_map<std::string, int> seen;
  for (size_t i = 0; i < robots.size(); ++i) {
    const int index = static_cast<int>(i);
    const Robot& robot = robots[i];
    if (robot.id.empty()) return BadInput({"robots", index, "id"}, "must not be empty");
    auto [it, inserted] = seen.emplace(robot.id, index);
    if (!inserted) {
      return BadInput({"robots", index, "id"},
                      absl::StrCat("\"", robot.id, "\" repeats robots[", it->second, "].id"));
    }
    if (!IsFinite(robot.start))
      return BadInput({"robots", index, "start"}, "coordinates must be finite numbers");
  }
  return absl::OkStatus();
}

TeamAdmission AdmitTeam(const OccupancyGrid& grid, const RelayTree& tree, absl::Span<const Robot> robots) {
  TeamAdmission admission;
  admission.exclusion.assign(robots.size(), RobotExclusion::kNone);
  for (size_t r = 0; r < robots.size(); ++r) {
    const std::optional<Cell> cell = grid.WorldToCell(robots[r].start);
    if (!cell.has_value()) {
      admission.exclusion[r] = RobotExclusion::kOutsideMap;
    } else if (grid.IsBlocked(cell->x, cell->y)) {
      admission.exclusion[r] = RobotExclusion::kBlockedCell;
    } else {
      admission.placed.push_back(static_cast<int>(r));
    }
  }
  const std::vector<Robot> placed = PlacedRobots(robots, admission);
  const std::vector<bool> reaching = RobotsReachingBaseStation(grid, tree, placed);
  for (size_t p = 0; p < placed.size(); ++p) {
    if (reaching[p]) {
      ++admission.usable;
    } else {
      admission.exclusion[admission.placed[p]] = RobotExclusion::kUnreachable;
    }
  }
  return admission;
}

std::vector<bool> RobotsReachingBaseStation(const OccupancyGrid& grid, const RelayTree& tree,
                                            absl::Span<const Robot> robots) {
  // Breadth-first search from the BS that stops once every robot's cell is
  // met (robots usually start at the BS, so it rarely leaves the first cell).
  std::vector<uint8_t> state(grid.cell_count(), 0);  // 1 seen, bit 2: a robot's cell
  constexpr uint8_t kSeen = 1;
  constexpr uint8_t kWanted = 2;
  std::vector<CellIndex> robot_cells(robots.size(), -1);
  int wanted = 0;
  for (size_t r = 0; r < robots.size(); ++r) {
    const std::optional<Cell> cell = grid.WorldToCell(robots[r].start);
    if (!cell) continue;
    robot_cells[r] = grid.Index(*cell);
    if (!(state[robot_cells[r]] & kWanted)) {
      state[robot_cells[r]] |= kWanted;
      ++wanted;
    }
  }
  const CellIndex bs = tree.base_station_cell.index;
  std::vector<CellIndex> queue;
  if (bs >= 0 && bs < grid.cell_count() && grid.IsFree(bs)) {
    queue.push_back(bs);
    state[bs] |= kSeen;
  }
  for (size_t head = 0; head < queue.size() && wanted > 0; ++head) {
    const CellIndex c = queue[head];
    if (state[c] & kWanted) --wanted;
    const Cell cell = grid.CellOf(c);
    for (const Cell& n : {Cell{cell.x + 1, cell.y}, Cell{cell.x - 1, cell.y}, Cell{cell.x, cell.y + 1},
                          Cell{cell.x, cell.y - 1}}) {
      if (!grid.InBounds(n.x, n.y)) continue;
      const CellIndex index = grid.Index(n);
      if ((state[index] & kSeen) || grid.IsBlocked(index)) continue;
      state[index] |= kSeen;
      queue.push_back(index);
    }
  }
  std::vector<bool> result(robots.size(), false);
  for (size_t r = 0; r < robots.size(); ++r)
    result[r] = robot_cells[r] >= 0 && (state[robot_cells[r]] & kSeen);
  return result;
}

PrunedTree PruneClustersForTeam(const RelayTree& tree, int usable_robots) {
  PrunedTree pruned;
  pruned.tree = tree;
  pruned.tree.clusters.clear();
  for (const Cluster& cluster : tree.clusters) {
    if (cluster.relays_required() + 1 > usable_robots) {
      pruned.removed_clusters.push_back(cluster.id);
      for (int goal : cluster.goals) pruned.tree.unserved.push_back({goal, UnservedReason::kTeamTooSmall});
      continue;
    }
    Cluster kept = cluster;
    kept.id = static_cast<int>(pruned.tree.clusters.size());
    pruned.tree.clusters.push_back(std::move(kept));
  }
  std::sort(pruned.tree.unserved.begin(), pruned.tree.unserved.end(),
            [](const UnservedGoal& a, const UnservedGoal& b) { return a.goal < b.goal; });
  return pruned;
}

absl::Status CheckTeamPlaced(const TeamAdmission& admission) {
  for (size_t r = 0; r < admission.exclusion.size(); ++r) {
    if (admission.exclusion[r] == RobotExclusion::kOutsideMap) {
      return BadInput({"robots", static_cast<int>(r), "start"}, "is outside the map");
    }
    if (admission.exclusion[r] == RobotExclusion::kBlockedCell) {
      return BadInput({"robots", static_cast<int>(r), "start"}, "is on a blocked cell");
    }
  }
  return absl::OkStatus();
}

std::vector<Robot> PlacedRobots(absl::Span<const Robot> robots, const TeamAdmission& admission) {
  std::vector<Robot> placed;
  placed.reserve(admission.placed.size());
  for (const int r : admission.placed) placed.push_back(robots[r]);
  return placed;
}

Plan PlanForWholeTeam(Plan plan, absl::Span<const Robot> robots, const TeamAdmission& admission) {
  std::vector<RobotPlan> schedules(robots.size());
  for (size_t r = 0; r < robots.size(); ++r) {
    schedules[r].id = robots[r].id;
    schedules[r].start = robots[r].start;
    schedules[r].reaches_base_station = false;
  }
  for (size_t p = 0; p < admission.placed.size() && p < plan.robots.size(); ++p) {
    schedules[admission.placed[p]] = std::move(plan.robots[p]);
  }
  for (size_t r = 0; r < robots.size(); ++r) {
    schedules[r].exclusion = admission.exclusion[r];
    schedules[r].reaches_base_station = admission.exclusion[r] == RobotExclusion::kNone;
  }
  plan.robots = std::move(schedules);
  for (Service& service : plan.services) {
    service.robot = admission.placed[service.robot];
    for (ChainLink& link : service.chain) link.robot = admission.placed[link.robot];
  }
  for (Task& task : plan.tasks) task.robot = admission.placed[task.robot];
  return plan;
}

}  // namespace relayplan
