#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/status_macros.h"
#include "core/fmm/field_cache.h"
#include "core/grid/map_loader.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"
#include "core/relay/fewest_hop_clusters.h"
#include "core/relay/relay_tree_builder.h"
#include "core/relay/relay_tree_validator.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/paths.h"
#include "tests/testing/random_maps.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::_;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A map drawn as text, top row first ('#' blocked, '.' free), 1 m cells.
OccupancyGrid Draw(const std::vector<std::string>& rows, double resolution = 1.0) {
  OccupancyMessage message;
  message.height = static_cast<int>(rows.size());
  message.width = static_cast<int>(rows[0].size());
  message.resolution = resolution;
  message.data.resize(static_cast<size_t>(message.width) * message.height);
  for (int r = 0; r < message.height; ++r) {
    for (int x = 0; x < message.width; ++x) {
      const int y = message.height - 1 - r;
      message.data[static_cast<size_t>(y) * message.width + x] = rows[r][x] == '#' ? 100 : 0;
    }
  }
  return OccupancyGrid::Create(std::move(message)).value();
}

Point2 Centre(const OccupancyGrid& grid, int x, int y) { return grid.CellCentre(Cell{x, y}); }

std::vector<Goal> Goals(const std::vector<Point2>& positions) {
  std::vector<Goal> goals;
  for (size_t i = 0; i < positions.size(); ++i) goals.push_back({absl::StrCat("g", i), positions[i]});
  return goals;
}

LineOfSightModel Model(double range) { return LineOfSightModel::Create(range).value(); }

// The Voronoi paths of `tree`'s BS, from `cache`.
VoronoiPathFunction PathsOf(FieldCache& cache, const OccupancyGrid& grid, const RelayTree& tree) {
  const CellIndex bs = tree.base_station_cell.index;
  return [&cache, &grid, bs](CellIndex from) -> absl::StatusOr<std::vector<CellIndex>> {
    RELAYPLAN_ASSIGN_OR_RETURN(GridPath path, VoronoiPath(cache, grid, bs, from));
    return std::move(path.cells);
  };
}

absl::StatusOr<RelayTree> Build(const OccupancyGrid& grid, Point2 bs, std::vector<Point2> goals,
                                const CommunicationModel& model) {
  FieldCache cache;
  auto tree = BuildRelayTree(grid, RelayTreeRequest{bs, Goals(goals)}, model, cache);
  if (tree.ok()) {
    EXPECT_OK(ValidateRelayTree(grid, *tree, model));
    EXPECT_OK(ValidateChainPlacement(grid, *tree, model, PathsOf(cache, grid, *tree)));
  }
  return tree;
}


std::vector<Cell> ChainCells(const Cluster& cluster) {
  std::vector<Cell> cells;
  for (const GridPosition& p : cluster.chain) cells.push_back(p.cell);
  return cells;
}

TEST(RelayTreeTest, GoalInBaseStationRangeNeedsNoRelays) {
  const OccupancyGrid grid = Draw({
      "..........",
      "..........",
      "..........",
  });
  const LineOfSightModel model = Model(5.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree, Build(grid, Centre(grid, 0, 1), {Centre(grid, 4, 1), Centre(grid, 2, 2)}, model));
  ASSERT_EQ(tree.clusters.size(), 1u);
  EXPECT_TRUE(tree.clusters[0].at_base_station);
  EXPECT_EQ(tree.clusters[0].relays_required(), 0);
  EXPECT_THAT(tree.clusters[0].goals, ElementsAre(0, 1));
  EXPECT_TRUE(tree.unserved.empty());
}

TEST(RelayTreeTest, StraightCorridorNeedsExactlyThreeRelaysAndTheXmc) {
  // A one-cell corridor 50 m long; BS at x = 0, goal at x = 45, range 10 m.
  const std::string wall(50, '#');
  const OccupancyGrid grid = Draw({wall, std::string(50, '.'), wall});
  const LineOfSightModel model = Model(10.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree, Build(grid, Centre(grid, 0, 1), {Centre(grid, 45, 1)}, model));
  ASSERT_EQ(tree.clusters.size(), 1u);
  const Cluster& cluster = tree.clusters[0];
  EXPECT_FALSE(cluster.at_base_station);
  // Nearest covering cell to the BS is 10 m short of the goal; relays every
  // 10 m outward from the BS until x_mc (5 m on) is linked.
  EXPECT_EQ(cluster.x_mc.cell, (Cell{35, 1}));
  EXPECT_THAT(ChainCells(cluster), ElementsAre(Cell{10, 1}, Cell{20, 1}, Cell{30, 1}));
  EXPECT_EQ(cluster.relays_required(), 4);
  EXPECT_THAT(cluster.goals, ElementsAre(0));
}

TEST(RelayTreeTest, TwoRoomsShareOneXmcInTheCorridor) {
  // Rooms above and below a corridor, doors at column 10 facing each other.
  const OccupancyGrid grid = Draw({
      "#####################",  // y = 10
      "#...................#",  // y = 9: goal A at x = 10
      "#...................#",
      "##########.##########",  // y = 7: door
      "#...................#",
      "#...................#",  // y = 5: corridor, BS at x = 1
      "#...................#",
      "##########.##########",  // y = 3: door
      "#...................#",
      "#...................#",  // y = 1: goal B at x = 10
      "#####################",
  });
  const LineOfSightModel model = Model(4.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree,
                       Build(grid, Centre(grid, 1, 5), {Centre(grid, 10, 9), Centre(grid, 10, 1)}, model));
  ASSERT_EQ(tree.clusters.size(), 1u);
  EXPECT_EQ(tree.clusters[0].x_mc.cell, (Cell{10, 5}));  // the only cell within 4 m of both
  EXPECT_THAT(tree.clusters[0].goals, ElementsAre(0, 1));
  EXPECT_EQ(tree.clusters[0].relays_required(), static_cast<int>(tree.clusters[0].chain.size()) + 1);
  // Along the corridor's middle row outward from the BS, 4 m per hop, until
  // x_mc (1 m past the second relay) is linked.
  EXPECT_THAT(ChainCells(tree.clusters[0]), ElementsAre(Cell{5, 5}, Cell{9, 5}));
}

TEST(RelayTreeTest, ChainsAlongOneCorridorShareTheirPostsFromTheBaseStation) {
  // A one-cell corridor 80 m long, BS at x = 0, range 10 m, goals at 45 and
  // 78: two clusters (their covering cells 35-55 and 68-79 do not meet), x_mc
  // at 35 and 68. Placed outward, both chains start 10, 20, 30; placed from
  // x_mc (until 2026-12) they were 5, 15, 25 and 8, 18, ..., 58: no post shared.
  const std::string wall(80, '#');
  const OccupancyGrid grid = Draw({wall, std::string(80, '.'), wall});
  const LineOfSightModel model = Model(10.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree,
                       Build(grid, Centre(grid, 0, 1), {Centre(grid, 45, 1), Centre(grid, 78, 1)}, model));
  ASSERT_EQ(tree.clusters.size(), 2u);
  EXPECT_EQ(tree.clusters[0].x_mc.cell, (Cell{35, 1}));
  EXPECT_THAT(tree.clusters[0].goals, ElementsAre(0));
  EXPECT_THAT(ChainCells(tree.clusters[0]), ElementsAre(Cell{10, 1}, Cell{20, 1}, Cell{30, 1}));
  EXPECT_EQ(tree.clusters[1].x_mc.cell, (Cell{68, 1}));
  EXPECT_THAT(tree.clusters[1].goals, ElementsAre(1));
  EXPECT_THAT(ChainCells(tree.clusters[1]), ElementsAre(Cell{10, 1}, Cell{20, 1}, Cell{30, 1}, Cell{40, 1},
                                                        Cell{50, 1}, Cell{60, 1}));
  EXPECT_EQ(tree.clusters[1].relays_required(), 7);
}

// A trunk (row 25, x = 0..36) from the BS to a T junction with a corridor
// (x = 36, y = 1..49) running both ways; a goal at each end.
OccupancyGrid TJunction() {
  std::vector<std::string> rows;
  for (int y = 50; y >= 0; --y) {
    std::string row(38, '#');
    if (y >= 1 && y <= 49) row[36] = '.';
    if (y == 25) std::fill(row.begin(), row.begin() + 37, '.');
    rows.push_back(row);
  }
  return Draw(rows);
}

TEST(RelayTreeTest, ClustersBeyondAJunctionShareTheTrunkPosts) {
  const OccupancyGrid grid = TJunction();
  const LineOfSightModel model = Model(10.0);
  // Goals at (36, 1) and (36, 49): x_mc 10 m short of each, at (36, 11) and
  // (36, 39), both 36 + 14 m from the BS; the tie goes to the smaller index.
  ASSERT_OK_AND_ASSIGN(RelayTree tree,
                       Build(grid, Centre(grid, 0, 25), {Centre(grid, 36, 49), Centre(grid, 36, 1)}, model));
  ASSERT_EQ(tree.clusters.size(), 2u);
  EXPECT_EQ(tree.clusters[0].x_mc.cell, (Cell{36, 11}));
  EXPECT_THAT(tree.clusters[0].goals, ElementsAre(1));
  EXPECT_EQ(tree.clusters[1].x_mc.cell, (Cell{36, 39}));
  EXPECT_THAT(tree.clusters[1].goals, ElementsAre(0));
  // Outward: every 10 m along the trunk, then the junction (6 m on; nothing
  // past it is in line of sight from (30, 25)), then 10 m into each branch,
  // from where x_mc (4 m on) is linked.
  EXPECT_THAT(ChainCells(tree.clusters[0]),
              ElementsAre(Cell{10, 25}, Cell{20, 25}, Cell{30, 25}, Cell{36, 25}, Cell{36, 15}));
  EXPECT_THAT(ChainCells(tree.clusters[1]),
              ElementsAre(Cell{10, 25}, Cell{20, 25}, Cell{30, 25}, Cell{36, 25}, Cell{36, 35}));
}

TEST(RelayTreeTest, ValidatorRefusesAChainWithARelayToSpare) {
  const std::string wall(50, '#');
  const OccupancyGrid grid = Draw({wall, std::string(50, '.'), wall});
  const LineOfSightModel model = Model(10.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree, Build(grid, Centre(grid, 0, 1), {Centre(grid, 45, 1)}, model));
  ASSERT_EQ(ChainCells(tree.clusters[0]).size(), 3u);
  RelayTree spare = tree;  // 10, 15, 20, 30: 10 sees 20
  std::vector<GridPosition>& chain = spare.clusters[0].chain;
  chain.insert(chain.begin() + 1, GridPosition{grid.Index(15, 1), Cell{15, 1}, Centre(grid, 15, 1)});
  EXPECT_THAT(ValidateRelayTree(grid, spare, model),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("cluster 0 relay 0 is linked to relay 2")));
  RelayTree bs_sees_second = tree;  // 5, 10, 20, 30: the BS sees 10
  bs_sees_second.clusters[0].chain.insert(bs_sees_second.clusters[0].chain.begin(),
                                          GridPosition{grid.Index(5, 1), Cell{5, 1}, Centre(grid, 5, 1)});
  EXPECT_THAT(ValidateRelayTree(grid, bs_sees_second, model),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("the BS is linked to relay 1")));
}

TEST(RelayTreeTest, ChainPlacementRefusesChainsPlacedFromTheXmc) {
  const std::string wall(50, '#');
  const OccupancyGrid grid = Draw({wall, std::string(50, '.'), wall});
  const LineOfSightModel model = Model(10.0);
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(RelayTree tree,
                       BuildRelayTree(grid, RelayTreeRequest{Centre(grid, 0, 1), Goals({Centre(grid, 45, 1)})},
                                      model, cache));
  ASSERT_OK(ValidateChainPlacement(grid, tree, model, PathsOf(cache, grid, tree)));
  // The chain placed from x_mc (35) toward the BS: 5, 15, 25. Its links hold
  // and it skips nothing, but 5 is not the farthest cell the BS sees.
  RelayTree inward = tree;
  inward.clusters[0].chain.clear();
  for (int x : {5, 15, 25}) inward.clusters[0].chain.push_back({grid.Index(x, 1), Cell{x, 1}, Centre(grid, x, 1)});
  ASSERT_OK(ValidateRelayTree(grid, inward, model));
  EXPECT_THAT(ValidateChainPlacement(grid, inward, model, PathsOf(cache, grid, inward)),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("cluster 0 relay 0 is not the farthest path point linked to the BS")));
  RelayTree off_path = tree;
  off_path.clusters[0].chain[1].index = grid.Index(20, 0);  // a wall cell, not on the path
  EXPECT_THAT(ValidateChainPlacement(grid, off_path, model, PathsOf(cache, grid, off_path)),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("relay 1 is not on its Voronoi path")));
  const VoronoiPathFunction broken = [](CellIndex) -> absl::StatusOr<std::vector<CellIndex>> {
    return std::vector<CellIndex>{5, 7};
  };
  EXPECT_THAT(ValidateChainPlacement(grid, tree, model, broken),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("does not join x_mc to the BS")));
}

TEST(RelayTreeTest, ClassifiesUnservableGoals) {
  const OccupancyGrid grid = Draw({
      "############",
      "#.....#....#",
      "#.....#.##.#",
      "#.....#.#..#",  // (9, 2) free but sealed by walls: unreachable
      "#.....#.####",
      "############",
  });
  // Indices: BS (1, 3); goal 0 outside; goal 1 on a wall; goal 2 sealed.
  const LineOfSightModel model = Model(3.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree, Build(grid, Centre(grid, 1, 3),
                                             {Point2{-1.0, 2.0}, Centre(grid, 6, 3), Centre(grid, 9, 2),
                                              Centre(grid, 2, 2)},
                                             model));
  ASSERT_EQ(tree.unserved.size(), 3u);
  EXPECT_EQ(tree.unserved[0].goal, 0);
  EXPECT_EQ(tree.unserved[0].reason, UnservedReason::kOutsideMap);
  EXPECT_EQ(tree.unserved[1].reason, UnservedReason::kBlockedCell);
  EXPECT_EQ(tree.unserved[2].reason, UnservedReason::kUnreachable);
  EXPECT_EQ(tree.goal_cells[0], -1);
  ASSERT_EQ(tree.clusters.size(), 1u);
  EXPECT_THAT(tree.clusters[0].goals, ElementsAre(3));
}

// A model under which some cells are jammed: nothing links to them, not even
// themselves. Line of sight alone never leaves a reachable goal uncoverable
// (a free cell sees itself), so "not coverable" needs a model like this.
class JammedModel final : public CommunicationModel {
 public:
  JammedModel(LineOfSightModel inner, std::vector<CellIndex> jammed) : inner_(inner), jammed_(std::move(jammed)) {}
  std::string_view name() const override { return "jammed"; }
  double range_m() const override { return inner_.range_m(); }
  bool Linked(const OccupancyGrid& grid, CellIndex a, CellIndex b) const override {
    if (IsJammed(a) || IsJammed(b)) return false;
    return inner_.Linked(grid, a, b);
  }
  void LinkedCells(const OccupancyGrid& grid, CellIndex centre, std::vector<CellIndex>* out) const override {
    LinkedCellsByPairs(*this, grid, centre, out);
  }

 private:
  bool IsJammed(CellIndex c) const { return std::find(jammed_.begin(), jammed_.end(), c) != jammed_.end(); }
  LineOfSightModel inner_;
  std::vector<CellIndex> jammed_;
};

TEST(RelayTreeTest, GoalWithNoLinkedReachableCellIsNotCoverable) {
  const OccupancyGrid grid = Draw({
      "..............",
      "..............",
  });
  const JammedModel model(Model(3.0), {grid.Index(12, 0)});
  ASSERT_OK_AND_ASSIGN(RelayTree tree,
                       Build(grid, Centre(grid, 0, 0), {Centre(grid, 12, 0), Centre(grid, 8, 1)}, model));
  ASSERT_EQ(tree.unserved.size(), 1u);
  EXPECT_EQ(tree.unserved[0].goal, 0);
  EXPECT_EQ(tree.unserved[0].reason, UnservedReason::kNotCoverable);
  ASSERT_EQ(tree.clusters.size(), 1u);
  EXPECT_THAT(tree.clusters[0].goals, ElementsAre(1));
}

TEST(RelayTreeTest, TiesGoToTheCellNearerTheBaseStationThenTheSmallerIndex) {
  // Open 9 x 3 field, range 2: goal at (8, 1); covering cells nearest the BS
  // at (0, 1) are (6, 1) at 6 m; (6, 0) and (6, 2) are farther (sqrt 37).
  const OccupancyGrid grid = Draw({".........", ".........", "........."});
  const LineOfSightModel model = Model(2.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree, Build(grid, Centre(grid, 0, 1), {Centre(grid, 8, 1)}, model));
  ASSERT_EQ(tree.clusters.size(), 1u);
  EXPECT_EQ(tree.clusters[0].x_mc.cell, (Cell{6, 1}));
}

TEST(RelayTreeTest, RefusesBadInputNamingTheField) {
  const OccupancyGrid grid = Draw({"....#", "....."});
  const LineOfSightModel model = Model(3.0);
  FieldCache cache;
  auto build = [&](Point2 bs, std::vector<Goal> goals, const CommunicationModel& m) {
    return BuildRelayTree(grid, RelayTreeRequest{bs, std::move(goals)}, m, cache);
  };
  const Point2 bs = Centre(grid, 0, 0);
  const Goal goal{"a", Centre(grid, 3, 0)};
  EXPECT_THAT(build(bs, {}, model), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goals:")));
  EXPECT_THAT(build(bs, {goal, Goal{"b", {NAN, 1.0}}}, model),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goals[1].position")));
  EXPECT_THAT(build(bs, {goal, Goal{"b", {INFINITY, 1.0}}}, model),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goals[1].position")));
  EXPECT_THAT(build(bs, {goal, goal}, model), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goals[1].id")));
  EXPECT_THAT(build(bs, {Goal{"", goal.position}}, model),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("goals[0].id")));
  EXPECT_THAT(build({NAN, 0.0}, {goal}, model), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("base_station")));
  EXPECT_THAT(build({-3.0, 0.0}, {goal}, model),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("base_station: (-3, 0) is outside")));
  EXPECT_THAT(build(Centre(grid, 4, 1), {goal}, model),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("blocked")));
  EXPECT_THAT(build(bs, {goal}, Model(0.0)), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("range_m: ")));
  EXPECT_THAT(LineOfSightModel::Create(-1.0), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("range_m")));
}

TEST(RelayTreeTest, ValidatorRejectsABrokenTree) {
  const std::string wall(30, '#');
  const OccupancyGrid grid = Draw({wall, std::string(30, '.'), wall});
  const LineOfSightModel model = Model(5.0);
  ASSERT_OK_AND_ASSIGN(RelayTree tree, Build(grid, Centre(grid, 0, 1), {Centre(grid, 25, 1)}, model));
  RelayTree dropped_relay = tree;
  dropped_relay.clusters[0].chain.erase(dropped_relay.clusters[0].chain.begin());
  EXPECT_THAT(ValidateRelayTree(grid, dropped_relay, model),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("not linked")));
  RelayTree lost_goal = tree;
  lost_goal.clusters[0].goals.clear();
  EXPECT_THAT(ValidateRelayTree(grid, lost_goal, model), StatusIs(absl::StatusCode::kFailedPrecondition, _));
  RelayTree other_map = tree;
  other_map.map_digest = "00";
  EXPECT_THAT(ValidateRelayTree(grid, other_map, model),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("another map")));
}

// Where each relay of `cluster` lies on `path` (BS first).
std::vector<size_t> PlacesOnPath(const Cluster& cluster, const std::vector<CellIndex>& path) {
  std::vector<size_t> places;
  for (const GridPosition& relay : cluster.chain) {
    places.push_back(static_cast<size_t>(std::find(path.begin(), path.end(), relay.index) - path.begin()));
  }
  return places;
}

// For every two clusters, their chains are equal up to the first relay that
// either places beyond the common prefix (from the BS) of their Voronoi
// paths. Returns how many relays of those pairs were shared.
int ExpectChainsShareTheirCommonPrefix(FieldCache& cache, const OccupancyGrid& grid, const RelayTree& tree) {
  const VoronoiPathFunction paths = PathsOf(cache, grid, tree);
  std::vector<std::vector<CellIndex>> from_bs(tree.clusters.size());
  for (size_t k = 0; k < tree.clusters.size(); ++k) {
    if (tree.clusters[k].at_base_station) continue;
    absl::StatusOr<std::vector<CellIndex>> path = paths(tree.clusters[k].x_mc.index);
    EXPECT_OK(path.status());
    if (path.ok()) from_bs[k].assign(path->rbegin(), path->rend());
  }
  int shared = 0;
  for (size_t a = 0; a < tree.clusters.size(); ++a) {
    if (from_bs[a].empty()) continue;
    const std::vector<size_t> places_a = PlacesOnPath(tree.clusters[a], from_bs[a]);
    for (size_t b = a + 1; b < tree.clusters.size(); ++b) {
      if (from_bs[b].empty()) continue;
      const auto [end_a, end_b] = std::mismatch(from_bs[a].begin(), from_bs[a].end(), from_bs[b].begin(),
                                                from_bs[b].end());
      const auto prefix = static_cast<size_t>(end_a - from_bs[a].begin());
      const std::vector<size_t> places_b = PlacesOnPath(tree.clusters[b], from_bs[b]);
      for (size_t j = 0; j < std::min(places_a.size(), places_b.size()); ++j) {
        if (places_a[j] >= prefix || places_b[j] >= prefix) break;
        EXPECT_EQ(tree.clusters[a].chain[j], tree.clusters[b].chain[j]) << "clusters " << a << ", " << b << " relay " << j;
        ++shared;
      }
    }
  }
  return shared;
}

// Independent brute force for the unserved reasons: BFS reachability and
// pairwise links; the chain rule on the Voronoi paths of `cache`.
int ExpectPropertiesHold(FieldCache& cache, const OccupancyGrid& grid, const RelayTree& tree,
                         const CommunicationModel& model) {
  EXPECT_OK(ValidateRelayTree(grid, tree, model));
  EXPECT_OK(ValidateChainPlacement(grid, tree, model, PathsOf(cache, grid, tree)));
  for (size_t k = 1; k < tree.clusters.size(); ++k) {
    if (tree.clusters[k - 1].at_base_station) continue;
    EXPECT_GE(tree.clusters[k - 1].goals.size(), tree.clusters[k].goals.size()) << "cluster " << k;
  }
  return ExpectChainsShareTheirCommonPrefix(cache, grid, tree);
}

TEST(RelayTreePropertyTest, RandomMaps) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const OccupancyMessage message = testing::RandomBlockMap(rng, 30);
    ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
    std::vector<CellIndex> free;
    for (CellIndex c = 0; c < grid.cell_count(); ++c)
      if (grid.IsFree(c)) free.push_back(c);
    if (free.empty()) continue;
    const Point2 bs = grid.CellCentre(free[rng() % free.size()]);
    std::vector<Point2> goals;
    for (int g = 0; g < 40; ++g) {
      goals.push_back(Point2{message.width * 0.5 * (rng() % 1000) / 1000.0 - 0.3,
                             message.height * 0.5 * (rng() % 1000) / 1000.0});
    }
    const LineOfSightModel model = Model(1.0 + (rng() % 80) / 10.0);
    FieldCache cache;
    ASSERT_OK_AND_ASSIGN(RelayTree tree, BuildRelayTree(grid, RelayTreeRequest{bs, Goals(goals)}, model, cache));
    ExpectPropertiesHold(cache, grid, tree, model);
  }
}

// DESIGN.md's greedy written the slow, obvious way: per pick, count for every
// reachable cell the unconnected goals linked to it (Linked() per pair), take
// the largest count, then the smaller BS distance, then the smaller index.
// Returns the x_mc cells and their goal lists, in pick order.
std::vector<std::pair<CellIndex, std::vector<int>>> ReferenceGreedy(const OccupancyGrid& grid,
                                                                    const RelayTree& tree,
                                                                    const CommunicationModel& model,
                                                                    const std::vector<float>& distance) {
  std::vector<int> open;  // goals that need an x_mc
  for (const Cluster& c : tree.clusters) {
    if (!c.at_base_station) open.insert(open.end(), c.goals.begin(), c.goals.end());
  }
  std::sort(open.begin(), open.end());
  std::vector<std::pair<CellIndex, std::vector<int>>> picks;
  while (!open.empty()) {
    CellIndex best = -1;
    size_t best_count = 0;
    std::vector<int> best_goals;
    for (CellIndex c = 0; c < grid.cell_count(); ++c) {
      if (!std::isfinite(distance[c])) continue;
      std::vector<int> covered;
      for (int g : open) {
        if (model.Linked(grid, tree.goal_cells[g], c)) covered.push_back(g);
      }
      const bool better = covered.size() > best_count ||
                          (covered.size() == best_count && best >= 0 && distance[c] < distance[best]);
      if (!covered.empty() && better) {
        best = c;
        best_count = covered.size();
        best_goals = covered;
      }
    }
    if (best < 0) break;
    for (int g : best_goals) open.erase(std::find(open.begin(), open.end(), g));
    picks.emplace_back(best, best_goals);
  }
  return picks;
}

// The builder (coverage runs, stored or swept again, bucketed greedy) picks
// exactly the reference's x_mc and goals, under line of sight (long runs) and
// under a model with the base class's one-cell runs.
TEST(RelayTreePropertyTest, GreedyMatchesTheReferenceOnRandomMaps) {
  std::mt19937 rng(11);
  int compared = 0;
  for (int trial = 0; trial < 24; ++trial) {
    OccupancyMessage message;
    message.width = 12 + static_cast<int>(rng() % 20);
    message.height = 12 + static_cast<int>(rng() % 20);
    message.resolution = 0.5;
    message.data.assign(static_cast<size_t>(message.width) * message.height, 0);
    for (int8_t& v : message.data) v = static_cast<int>(rng() % 100) < 12 + trial % 3 * 8 ? 100 : 0;
    ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
    std::vector<CellIndex> free;
    for (CellIndex c = 0; c < grid.cell_count(); ++c)
      if (grid.IsFree(c)) free.push_back(c);
    if (free.size() < 2) continue;
    const Point2 bs = grid.CellCentre(free[rng() % free.size()]);
    std::vector<Point2> goals;
    for (int g = 0; g < 30; ++g) goals.push_back(grid.CellCentre(free[rng() % free.size()]));
    const LineOfSightModel los = Model(1.0 + (rng() % 50) / 10.0);
    // Jams one goal's cell: that goal is not coverable.
    const JammedModel jammed(los, {grid.Index(*grid.WorldToCell(goals[rng() % goals.size()]))});
    for (const CommunicationModel* model : {static_cast<const CommunicationModel*>(&los),
                                            static_cast<const CommunicationModel*>(&jammed)}) {
      FieldCache cache;
      SCOPED_TRACE(absl::StrCat("trial ", trial, " model ", std::string(model->name())));
      absl::StatusOr<RelayTree> built_tree = BuildRelayTree(grid, RelayTreeRequest{bs, Goals(goals)}, *model, cache);
      // A jammed cell in a one-cell-wide stretch of a Voronoi path blocks
      // every chain through it; that is the model's doing, not the greedy's.
      if (model == &jammed && absl::IsInternal(built_tree.status())) continue;
      ASSERT_OK_AND_ASSIGN(RelayTree tree, std::move(built_tree));
      ExpectPropertiesHold(cache, grid, tree, *model);
      ASSERT_OK_AND_ASSIGN(std::shared_ptr<Field> field,
                           cache.GetCompleteField(grid, grid.Index(*grid.WorldToCell(bs)), SpeedKind::kUniform));
      ASSERT_OK_AND_ASSIGN(const std::vector<float> distance, field->Values());
      const auto expected = ReferenceGreedy(grid, tree, *model, distance);
      std::vector<std::pair<CellIndex, std::vector<int>>> built;
      for (const Cluster& c : tree.clusters) {
        if (!c.at_base_station) built.emplace_back(c.x_mc.index, c.goals);
      }
      ASSERT_EQ(built, expected);
      ++compared;
    }
  }
  EXPECT_GE(compared, 40);
}

// The fields BuildRelayTree reads, from `cache`: the BS's complete uniform
// field (its values in *distance, which must outlive the fields) and Voronoi
// paths marched as far as each needs.
RelayTreeFields FieldsFromCache(FieldCache& cache, const OccupancyGrid& grid, const Point2& bs,
                                std::vector<float>* distance) {
  const CellIndex bs_cell = grid.Index(*grid.WorldToCell(bs));
  *distance = cache.GetCompleteField(grid, bs_cell, SpeedKind::kUniform).value()->Values().value();
  RelayTreeFields fields;
  fields.base_station_distance = *distance;
  fields.voronoi_path = [&cache, &grid, bs_cell](CellIndex from) -> absl::StatusOr<std::vector<CellIndex>> {
    RELAYPLAN_ASSIGN_OR_RETURN(GridPath path, VoronoiPath(cache, grid, bs_cell, from));
    return std::move(path.cells);
  };
  return fields;
}

// Areas swept again (a run budget of 0, or one that runs out part way) give
// the same tree as stored ones.
TEST(RelayTreePropertyTest, StoredRunBudgetDoesNotChangeTheTree) {
  const OccupancyGrid& grid = DefaultMap();
  const LineOfSightModel model = Model(10.0);
  ASSERT_OK_AND_ASSIGN(const Point2 bs, DefaultBaseStation("extreme"));
  const RelayTreeRequest request{bs, Goals(RandomReachableGoals(grid, bs, 300, 2))};
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(const RelayTree expected, BuildRelayTree(grid, request, model, cache));
  std::vector<float> distance;
  RelayTreeFields fields = FieldsFromCache(cache, grid, bs, &distance);
  for (const int64_t budget : {int64_t{0}, int64_t{3000}, int64_t{60000}}) {
    fields.stored_run_budget = budget;
    ASSERT_OK_AND_ASSIGN(const RelayTree tree, BuildRelayTreeFromFields(grid, request, model, fields));
    ASSERT_EQ(tree.clusters.size(), expected.clusters.size()) << budget;
    for (size_t k = 0; k < tree.clusters.size(); ++k) {
      EXPECT_EQ(tree.clusters[k].x_mc, expected.clusters[k].x_mc) << budget << " cluster " << k;
      EXPECT_EQ(tree.clusters[k].chain, expected.clusters[k].chain) << budget << " cluster " << k;
      EXPECT_EQ(tree.clusters[k].goals, expected.clusters[k].goals) << budget << " cluster " << k;
    }
  }
}

// Every field of two trees, exactly.
void ExpectSameTree(const RelayTree& tree, const RelayTree& expected) {
  EXPECT_EQ(tree.map_digest, expected.map_digest);
  EXPECT_EQ(tree.base_station_cell, expected.base_station_cell);
  EXPECT_EQ(tree.goal_cells, expected.goal_cells);
  ASSERT_EQ(tree.clusters.size(), expected.clusters.size());
  for (size_t k = 0; k < tree.clusters.size(); ++k) {
    EXPECT_EQ(tree.clusters[k].id, expected.clusters[k].id) << "cluster " << k;
    EXPECT_EQ(tree.clusters[k].at_base_station, expected.clusters[k].at_base_station) << "cluster " << k;
    EXPECT_EQ(tree.clusters[k].x_mc, expected.clusters[k].x_mc) << "cluster " << k;
    EXPECT_EQ(tree.clusters[k].chain, expected.clusters[k].chain) << "cluster " << k;
    EXPECT_EQ(tree.clusters[k].goals, expected.clusters[k].goals) << "cluster " << k;
  }
  ASSERT_EQ(tree.unserved.size(), expected.unserved.size());
  for (size_t u = 0; u < tree.unserved.size(); ++u) {
    EXPECT_EQ(tree.unserved[u].goal, expected.unserved[u].goal) << "unserved " << u;
    EXPECT_EQ(tree.unserved[u].reason, expected.unserved[u].reason) << "unserved " << u;
  }
}

// Coverage areas swept, counted and subtracted by several threads (the
// caller and 1 or 3 pool workers; with every area stored, some or none) give
// exactly the one-thread tree, on the large grid (whose clearance field also
// takes a worker) and on the default map.
TEST(RelayTreePropertyTest, CoverageOnSeveralThreadsGivesTheOneThreadTree) {
  const LineOfSightModel model = Model(10.0);
  const OccupancyGrid large = MakeLargeScenarioGrid(1);
  struct Case {
    const OccupancyGrid* grid;
    Point2 bs;
    int goals;
  };
  ASSERT_OK_AND_ASSIGN(const Point2 extreme, DefaultBaseStation("extreme"));
  for (const Case& c : {Case{&large, NearestFreeToCentre(large), 400}, Case{&DefaultMap(), extreme, 300}}) {
    const OccupancyGrid& grid = *c.grid;
    const RelayTreeRequest request{c.bs, Goals(RandomReachableGoals(grid, c.bs, c.goals, 5))};
    FieldCache cache;
    std::vector<float> distance;
    RelayTreeFields fields = FieldsFromCache(cache, grid, c.bs, &distance);
    ASSERT_OK_AND_ASSIGN(const RelayTree expected, BuildRelayTreeFromFields(grid, request, model, fields));
    ASSERT_GT(expected.clusters.size(), 5u);
    for (const int workers : {1, 3}) {
      ThreadPool pool(workers);
      SCOPED_TRACE(absl::StrCat(grid.width(), " x ", grid.height(), ", ", workers, " workers"));
      FieldCache fresh;
      ASSERT_OK_AND_ASSIGN(const RelayTree built,
                           BuildRelayTree(grid, request, model, fresh, StopCondition(), &pool));
      ExpectSameTree(built, expected);
      for (const int64_t budget : {int64_t{0}, int64_t{20000}}) {
        SCOPED_TRACE(absl::StrCat("run budget ", budget));
        fields.stored_run_budget = budget;
        ASSERT_OK_AND_ASSIGN(const RelayTree tree,
                             BuildRelayTreeFromFields(grid, request, model, fields, StopCondition(), &pool));
        ExpectSameTree(tree, expected);
      }
      fields.stored_run_budget = kDefaultStoredRunBudget;
    }
  }
}

// 300 random goals on the default map, the BS at its extreme, and the fields
// from `cache` (which they refer to: the case does not move).
struct ExtremeCase {
  ExtremeCase()
      : bs(DefaultBaseStation("extreme").value()),
        request{bs, Goals(RandomReachableGoals(grid, bs, 300, 5))} {
    fields = FieldsFromCache(cache, grid, bs, &distance);
  }
  ExtremeCase(const ExtremeCase&) = delete;
  ExtremeCase& operator=(const ExtremeCase&) = delete;

  const OccupancyGrid& grid = DefaultMap();
  const Point2 bs;
  const RelayTreeRequest request;
  FieldCache cache;
  std::vector<float> distance;
  RelayTreeFields fields;
};

// Chains built on the threads report the failure of the first cluster in
// pick order, whichever thread met which failure first.
TEST(RelayTreePropertyTest, ChainsOnSeveralThreadsReportTheFirstClustersFailure) {
  ExtremeCase c;
  const OccupancyGrid& grid = c.grid;
  const RelayTreeRequest& request = c.request;
  RelayTreeFields& fields = c.fields;
  ASSERT_OK_AND_ASSIGN(const RelayTree expected,
                       BuildRelayTreeFromFields(grid, request, Model(10.0), fields));
  ASSERT_GT(expected.clusters.size(), 8u);
  const CellIndex earlier = expected.clusters[expected.clusters.size() - 6].x_mc.index;
  const CellIndex later = expected.clusters[expected.clusters.size() - 2].x_mc.index;
  const auto paths = fields.voronoi_path;
  fields.voronoi_path = [&](CellIndex from) -> absl::StatusOr<std::vector<CellIndex>> {
    if (from == earlier || from == later) return absl::InternalError(absl::StrCat("no path from ", from));
    return paths(from);
  };
  ThreadPool pool(3);
  for (ThreadPool* threads : {static_cast<ThreadPool*>(nullptr), &pool}) {
    EXPECT_THAT(BuildRelayTreeFromFields(grid, request, Model(10.0), fields, StopCondition(), threads),
                StatusIs(absl::StatusCode::kInternal, absl::StrCat("no path from ", earlier)));
  }
}

// A build cancelled while the threads sweep the areas stops there: the
// first check (before any area) passes, the next (a thread's 32nd goal cell)
// cancels.
TEST(RelayTreePropertyTest, CancelledCoverageOnSeveralThreadsStops) {
  const ExtremeCase c;
  ThreadPool pool(1);
  std::atomic<int> checks{0};
  const StopCondition cancelled(StopCondition::Clock::time_point::max(), [&checks] { return ++checks > 1; });
  EXPECT_THAT(BuildRelayTreeFromFields(c.grid, c.request, Model(10.0), c.fields, cancelled, &pool),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancelled")));
}

// On a grid of 2^20 cells or more BuildRelayTree completes the clearance
// field on a helper thread; the tree equals the one built on this thread
// from fields marched only as far as each path needs (a fresh cache). With
// few areas the helper marches it at once; with many (900 goals at 400
// cells' range: over 100 times the grid's cells) the march pauses for the
// coverage and ends during the greedy.
TEST(RelayTreePropertyTest, ClearanceFieldOnAHelperThreadGivesTheSameTree) {
  const OccupancyGrid grid = MakeLargeScenarioGrid(1);
  ASSERT_GE(grid.cell_count(), int64_t{1} << 20);
  const Point2 bs = NearestFreeToCentre(grid);
  for (const auto& [range_m, goals] : {std::pair{10.0, 150}, std::pair{20.0, 900}}) {
    SCOPED_TRACE(absl::StrCat(goals, " goals at ", range_m, " m"));
    const LineOfSightModel model = Model(range_m);
    const RelayTreeRequest request{bs, Goals(RandomReachableGoals(grid, bs, goals, 4))};
    FieldCache helped;
    ThreadPool pool(1);
    ASSERT_OK_AND_ASSIGN(const RelayTree expected,
                         BuildRelayTree(grid, request, model, helped, StopCondition(), &pool));
    FieldCache alone;
    std::vector<float> distance;
    ASSERT_OK_AND_ASSIGN(
        const RelayTree tree,
        BuildRelayTreeFromFields(grid, request, model, FieldsFromCache(alone, grid, bs, &distance)));
    ASSERT_GT(tree.clusters.size(), 2u);
    ExpectSameTree(tree, expected);
  }
}

TEST(RelayTreePropertyTest, DefaultMapBothBaseStations) {
  const OccupancyGrid& grid = DefaultMap();
  const LineOfSightModel model = Model(10.0);
  FieldCache cache;
  for (const char* name : {"centre", "extreme"}) {
    ASSERT_OK_AND_ASSIGN(Point2 bs, DefaultBaseStation(name));
    const std::vector<Point2> goals = RandomReachableGoals(grid, bs, 500, 1);
    ASSERT_OK_AND_ASSIGN(RelayTree tree, BuildRelayTree(grid, RelayTreeRequest{bs, Goals(goals)}, model, cache));
    // Clusters whose paths share a corridor from the BS share its posts.
    EXPECT_GT(ExpectPropertiesHold(cache, grid, tree, model), 0) << name;
    EXPECT_TRUE(tree.unserved.empty()) << name;
  }
}

TEST(RelayTreePropertyTest, SharedMaps) {
  const std::string dir = testing::SharedMapsDir();
  const std::vector<std::string> maps = {dir + "/willow_garage/willow-2010-02-18-0.10.yaml", dir + "/uos_avz/avz.yaml",
                                         dir + "/nav2_warehouse/warehouse.yaml", dir + "/movingai/room-64-64-16.map"};
  const LineOfSightModel model = Model(10.0);
  for (const std::string& path : maps) {
    SCOPED_TRACE(path);
    ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadMapFile(path));
    ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(std::move(message)));
    const Point2 bs = NearestFreeToCentre(grid);
    std::vector<Point2> goals = RandomReachableGoals(grid, bs, 200, 1);
    // Add one goal of each unservable kind the map allows.
    goals.push_back(Point2{grid.origin().x - 1.0, grid.origin().y - 1.0});
    FieldCache cache;
    ASSERT_OK_AND_ASSIGN(RelayTree tree, BuildRelayTree(grid, RelayTreeRequest{bs, Goals(goals)}, model, cache));
    ExpectPropertiesHold(cache, grid, tree, model);
    ASSERT_EQ(tree.unserved.size(), 1u);
    EXPECT_EQ(tree.unserved[0].reason, UnservedReason::kOutsideMap);
  }
}

// A 13 m corridor of 1 m cells, BS at x = 0, range 3 m: cell x is ceil(x / 3)
// hops from the BS. Goals at x = 4 (2 hops) and x = 10 (4 hops) share one
// cluster: x_mc 7, the only cell linked to both, chain [3, 6]: 4 robots.
TEST(FewestHopClustersTest, AGoalOfAClusterTooBigForTheTeamGetsAFewestHopChain) {
  const OccupancyGrid grid = Draw({"#############", ".............", "#############"});
  const LineOfSightModel model = Model(3.0);
  const Point2 bs = Centre(grid, 0, 1);
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(const RelayTree built,
                       BuildRelayTree(grid, RelayTreeRequest{bs, Goals({Centre(grid, 4, 1), Centre(grid, 10, 1)})},
                                      model, cache));
  ASSERT_EQ(built.clusters.size(), 1u);
  EXPECT_EQ(built.clusters[0].x_mc.cell, (Cell{7, 1}));
  ASSERT_EQ(built.clusters[0].chain.size(), 2u);
  EXPECT_EQ(built.clusters[0].relays_required(), 3);

  std::vector<float> distance(grid.cell_count(), std::numeric_limits<float>::infinity());
  for (int x = 0; x < 13; ++x) distance[grid.Index(x, 1)] = static_cast<float>(x);
  ASSERT_OK_AND_ASSIGN(const HopTree hops, ComputeHopTree(grid, model, grid.Index(0, 1), distance, 10));
  for (int x = 0; x < 13; ++x) EXPECT_EQ(hops.hops[grid.Index(x, 1)], (x + 2) / 3) << x;
  EXPECT_EQ(hops.hops[grid.Index(0, 0)], -1);
  // Parents are the linked cells of the previous layer nearest the BS.
  EXPECT_THAT(FewestHopChain(hops, grid.Index(10, 1)), ElementsAre(grid.Index(1, 1), grid.Index(4, 1), grid.Index(7, 1)));
  EXPECT_THAT(FewestHopChain(hops, grid.Index(2, 1)), ElementsAre());
  ASSERT_OK_AND_ASSIGN(const HopTree two, ComputeHopTree(grid, model, grid.Index(0, 1), distance, 2));
  EXPECT_EQ(two.hops[grid.Index(6, 1)], 2);
  EXPECT_EQ(two.hops[grid.Index(7, 1)], -1);
  EXPECT_THAT(ComputeHopTree(grid, model, grid.Index(0, 1), distance, 10, StopCondition(), /*effort=*/5),
              StatusIs(absl::StatusCode::kResourceExhausted, _));

  // The tree pruned for a team of `robots` < 4: the cluster removed.
  const auto pruned = [&] {
    RelayTree tree = built;
    tree.clusters.clear();
    tree.unserved = {{0, UnservedReason::kTeamTooSmall}, {1, UnservedReason::kTeamTooSmall}};
    return tree;
  };
  for (const int robots : {2, 3}) {
    SCOPED_TRACE(robots);
    RelayTree tree = pruned();
    ASSERT_OK_AND_ASSIGN(const int added, AddFewestHopClusters(grid, model, distance, robots, tree));
    EXPECT_EQ(added, 1);
    ASSERT_EQ(tree.clusters.size(), 1u);
    // Goal 0 alone: x_mc at 1 hop, nearest the BS (cell 1), no chain.
    EXPECT_EQ(tree.clusters[0].id, 0);
    EXPECT_EQ(tree.clusters[0].x_mc.cell, (Cell{1, 1}));
    EXPECT_TRUE(tree.clusters[0].chain.empty());
    EXPECT_THAT(tree.clusters[0].goals, ElementsAre(0));
    EXPECT_EQ(tree.clusters[0].relays_required() + 1, 2);
    // Goal 1 needs 4 robots whatever the chain.
    ASSERT_EQ(tree.unserved.size(), 1u);
    EXPECT_EQ(tree.unserved[0].goal, 1);
    EXPECT_OK(ValidateRelayTree(grid, tree, model));
  }
  RelayTree alone = pruned();
  ASSERT_OK_AND_ASSIGN(const int none, AddFewestHopClusters(grid, model, distance, 1, alone));
  EXPECT_EQ(none, 0);
  EXPECT_EQ(alone.unserved.size(), 2u);
  RelayTree limited = pruned();
  ASSERT_OK_AND_ASSIGN(const int given_up, AddFewestHopClusters(grid, model, distance, 3, limited, StopCondition(), 5));
  EXPECT_EQ(given_up, 0);
  EXPECT_EQ(limited.unserved.size(), 2u);
}

// The memo answers a shallower search from a finished deeper one of the same
// key by cutting it: the same hops and parents as the search itself.
TEST(FewestHopClustersTest, HopTreeMemoCutFromADeeperSearchIsTheShallowSearch) {
  const LineOfSightModel model = Model(4.0);
  std::mt19937 rng(7);
  ASSERT_OK_AND_ASSIGN(const OccupancyGrid grid, OccupancyGrid::Create(testing::RandomBlockMap(rng, 60)));
  const Point2 bs = NearestFreeToCentre(grid);
  FieldCache cache;
  const CellIndex bs_cell = grid.Index(*grid.WorldToCell(bs));
  ASSERT_OK_AND_ASSIGN(std::shared_ptr<Field> field, cache.GetCompleteField(grid, bs_cell, SpeedKind::kUniform));
  ASSERT_OK_AND_ASSIGN(const std::vector<float> distance, field->Values());
  HopTreeMemo memo;
  ASSERT_OK_AND_ASSIGN(const std::shared_ptr<const HopTree> deep, memo.Search(grid, model, bs_cell, distance, 9));
  int reached_beyond = 0;
  for (const int32_t h : deep->hops) reached_beyond += h > 3 ? 1 : 0;
  EXPECT_GT(reached_beyond, 0);  // the cut removes something
  for (const int max_hops : {3, 1, 0}) {
    SCOPED_TRACE(max_hops);
    ASSERT_OK_AND_ASSIGN(const std::shared_ptr<const HopTree> cut,
                         memo.Search(grid, model, bs_cell, distance, max_hops));
    ASSERT_OK_AND_ASSIGN(const HopTree searched, ComputeHopTree(grid, model, bs_cell, distance, max_hops));
    EXPECT_EQ(cut->hops, searched.hops);
    EXPECT_EQ(cut->parent, searched.parent);
  }
}

// Goals a Voronoi chain cannot reach with the team but a fewest-hop chain
// can: on random maps, every goal left "team too small" after
// AddFewestHopClusters needs more robots than the team (hops > robots), every
// other one is served, and the tree stays valid.
TEST(FewestHopClustersTest, ServesExactlyTheGoalsWithinTheHopBoundOnRandomMaps) {
  const LineOfSightModel model = Model(4.0);
  int added = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(static_cast<uint32_t>(seed));
    ASSERT_OK_AND_ASSIGN(const OccupancyGrid grid, OccupancyGrid::Create(testing::RandomBlockMap(rng, 60)));
    const Point2 bs = NearestFreeToCentre(grid);
    FieldCache cache;
    ASSERT_OK_AND_ASSIGN(const RelayTree built,
                         BuildRelayTree(grid, RelayTreeRequest{bs, Goals(RandomReachableGoals(grid, bs, 60, seed))},
                                        model, cache));
    const CellIndex bs_cell = built.base_station_cell.index;
    ASSERT_OK_AND_ASSIGN(std::shared_ptr<Field> field, cache.GetCompleteField(grid, bs_cell, SpeedKind::kUniform));
    ASSERT_OK_AND_ASSIGN(const std::vector<float> distance, field->Values());
    ASSERT_OK_AND_ASSIGN(const HopTree all, ComputeHopTree(grid, model, bs_cell, distance, 1000));
    for (const int robots : {2, 3, 4}) {
      SCOPED_TRACE(robots);
      RelayTree tree = built;
      std::vector<Cluster> kept;
      for (const Cluster& cluster : built.clusters) {
        if (cluster.relays_required() + 1 <= robots) {
          kept.push_back(cluster);
          kept.back().id = static_cast<int>(kept.size()) - 1;
        } else {
          for (const int g : cluster.goals) tree.unserved.push_back({g, UnservedReason::kTeamTooSmall});
        }
      }
      tree.clusters = kept;
      std::sort(tree.unserved.begin(), tree.unserved.end(),
                [](const UnservedGoal& a, const UnservedGoal& b) { return a.goal < b.goal; });
      ASSERT_OK_AND_ASSIGN(const int clusters, AddFewestHopClusters(grid, model, distance, robots, tree));
      added += clusters;
      EXPECT_OK(ValidateRelayTree(grid, tree, model));
      for (const Cluster& cluster : tree.clusters) EXPECT_LE(cluster.relays_required() + 1, robots);
      for (const UnservedGoal& u : tree.unserved) EXPECT_GT(all.hops[tree.goal_cells[u.goal]], robots) << u.goal;
      size_t within = 0;
      for (const CellIndex c : tree.goal_cells) within += all.hops[c] >= 0 && all.hops[c] <= robots ? 1 : 0;
      EXPECT_EQ(tree.unserved.size(), tree.goals.size() - within);
    }
  }
  EXPECT_GT(added, 0);  // the case arises
}

}  // namespace
}  // namespace relayplan
