// Team admission (DESIGN.md "Motion", "Relay tree"): which robots of a
// request take part in a plan, and which clusters the team can serve.
//
// A robot is excluded, with its reason, when its start position is outside
// the map, on a blocked cell, or on a free cell not 4-connected to the BS by
// free cells (reasons checked in that order); the rest are "usable". A
// cluster needing more robots than usable ones (relays + 1 visitor) is
// removed: its goals become unserved "team too small".
//
// Bad input (InvalidArgument with a BadInput value, core/common/bad_input.h):
// no robots; an empty or repeated robot id; a start that is not finite;
// speed_mps not finite or <= 0; service_time_s not finite or < 0. A robot
// outside the map or on a blocked cell is not bad input: it is excluded.
//
// Cost: AdmitTeam is one breadth-first search from the BS that stops once
// every robot's cell is met (RobotsReachingBaseStation).
// Thread safety: free functions on values.
#ifndef RELAYPLAN_CORE_TEAM_TEAM_ADMISSION_H_
#define RELAYPLAN_CORE_TEAM_TEAM_ADMISSION_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/types/span.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// Checks the robots and mission options that do not depend on the map.
[[nodiscard]] absl::Status ValidateTeamInput(absl::Span<const Robot> robots, const MissionOptions& options);

struct TeamAdmission {
  // Per robot of the request.
  std::vector<RobotExclusion> exclusion;
  // Indices of the robots standing on free cells of the map (excluded ones
  // that are "unreachable" included: the executor reports those itself).
  std::vector<int> placed;
  // Robots that reach the BS.
  int usable = 0;
};

// Preconditions: ValidateTeamInput is OK; `tree` was made for `grid`.
[[nodiscard]] TeamAdmission AdmitTeam(const OccupancyGrid& grid, const RelayTree& tree,
                                      absl::Span<const Robot> robots);

// OK when every robot of the admission stands on a free cell of the map;
// else InvalidArgument naming {"robots", r, "start"} of the first that does
// not (for callers that take an admitted team, such as the executor).
[[nodiscard]] absl::Status CheckTeamPlaced(const TeamAdmission& admission);

// Per robot: whether its start cell is 4-connected by free cells to the BS
// cell of `tree` (false outside the map or on a blocked cell). One
// breadth-first search from the BS that stops once every robot's cell is met.
[[nodiscard]] std::vector<bool> RobotsReachingBaseStation(const OccupancyGrid& grid, const RelayTree& tree,
                                                          absl::Span<const Robot> robots);

struct PrunedTree {
  // The tree without the removed clusters; their goals unserved "team too
  // small" (sorted by goal), the remaining clusters renumbered in order (ids
  // stay their indices).
  RelayTree tree;
  // Ids in the input tree of the clusters whose relays + 1 exceed the usable
  // robots, ascending.
  std::vector<int> removed_clusters;
};

// The clusters a team of `usable_robots` (>= 0) can serve.
[[nodiscard]] PrunedTree PruneClustersForTeam(const RelayTree& tree, int usable_robots);

// `plan`, made for the robots admission.placed (in that order), restated for
// the whole team of the request: one schedule per robot in request order,
// robot indices in services and chains renumbered, the excluded robots
// without segments and with their reason.
[[nodiscard]] Plan PlanForWholeTeam(Plan plan, absl::Span<const Robot> robots,
                                    const TeamAdmission& admission);

// The robots admission.placed names, in that order.
[[nodiscard]] std::vector<Robot> PlacedRobots(absl::Span<const Robot> robots, const TeamAdmission& admission);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_TEAM_TEAM_ADMISSION_H_
