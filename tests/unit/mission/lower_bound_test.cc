#include "core/mission/lower_bound.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/fmm/field_cache.h"
#include "core/grid/map_loader.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/scenarios.h"
#include "core/mission/plan_validator.h"
#include "core/planner/planner.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/paths.h"
#include "tests/testing/random_maps.h"
#include "tests/testing/sanitizers.h"
#include "tests/testing/small_maps.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::At;
using ::relayplan::testing::OpenField;

MissionOptions Options(double service_time_s) {
  MissionOptions options;
  options.speed_mps = 0.2;
  options.service_time_s = service_time_s;
  return options;
}

TEST(LowerBoundTest, CellDistancesAreBetweenClosedSquares) {
  const OccupancyGrid grid = OpenField(10, 10, 0.5);
  EXPECT_DOUBLE_EQ(DistanceBetweenCells(grid, grid.Index(2, 2), grid.Index(2, 2)), 0.0);
  EXPECT_DOUBLE_EQ(DistanceBetweenCells(grid, grid.Index(2, 2), grid.Index(3, 3)), 0.0);  // corners touch
  EXPECT_DOUBLE_EQ(DistanceBetweenCells(grid, grid.Index(2, 2), grid.Index(6, 2)), 1.5);
  EXPECT_DOUBLE_EQ(DistanceBetweenCells(grid, grid.Index(0, 0), grid.Index(4, 5)), 0.5 * 5.0);  // gaps 3, 4
  EXPECT_DOUBLE_EQ(DistanceToCell(grid, Point2{0.25, 0.25}, grid.Index(4, 0)), 1.75);
}

// One robot in the middle of a 21-cell row, goals in the end cells (0 and
// 20): 9.5 m from the start to either square, 19 m between the squares.
TEST(LowerBoundTest, ExactTermsOnARow) {
  const OccupancyGrid grid = OpenField(21, 1);
  const std::vector<Point2> one = {At(grid, 10, 0)};
  const std::vector<CellIndex> ends = {grid.Index(0, 0), grid.Index(20, 0)};
  LowerBoundTerms terms = ComputeLowerBoundTerms(grid, one, ends, Options(0.0));
  // The tree: root-0 and root-20 (9.5 each) beat 0-20 (19).
  EXPECT_DOUBLE_EQ(terms.spanning_tree_m, 19.0);
  EXPECT_DOUBLE_EQ(terms.reach_s, 9.5 / 0.2);
  EXPECT_DOUBLE_EQ(terms.serving_s, 0.0);
  EXPECT_DOUBLE_EQ(terms.span_s, 19.0 / 0.2);
  EXPECT_DOUBLE_EQ(terms.bound_s(), 95.0);

  // Two robots share the walk: the span halves, the reach stays.
  const std::vector<Point2> two = {At(grid, 10, 0), At(grid, 10, 0)};
  terms = ComputeLowerBoundTerms(grid, two, ends, Options(0.0));
  EXPECT_DOUBLE_EQ(terms.span_s, 47.5);
  EXPECT_DOUBLE_EQ(terms.bound_s(), 47.5);

  // With 10 s services: span (95 + 2 · 10) / 1, serving 2 · 10.
  terms = ComputeLowerBoundTerms(grid, one, ends, Options(10.0));
  EXPECT_DOUBLE_EQ(terms.reach_s, 57.5);
  EXPECT_DOUBLE_EQ(terms.serving_s, 20.0);
  EXPECT_DOUBLE_EQ(terms.span_s, 115.0);
  EXPECT_DOUBLE_EQ(terms.bound_s(), 115.0);
  // Three robots: serving ceil(2 / 3) · 10, span 115 / 3, reach 57.5.
  const std::vector<Point2> three(3, At(grid, 10, 0));
  terms = ComputeLowerBoundTerms(grid, three, ends, Options(10.0));
  EXPECT_DOUBLE_EQ(terms.serving_s, 10.0);
  EXPECT_DOUBLE_EQ(terms.span_s, 115.0 / 3.0);
  EXPECT_DOUBLE_EQ(terms.bound_s(), 57.5);
}

TEST(LowerBoundTest, SpanningTreeUsesCellToCellEdgesAndCountsACellOnce) {
  const OccupancyGrid grid = OpenField(30, 1);
  const std::vector<Point2> start = {At(grid, 0, 0)};
  // Goals in cells 10, 20, 29 and 29 again: root-10 9.5, 10-20 9, 20-29 8
  // (the root's 19.5 and 28.5 are longer); three distinct cells.
  const std::vector<CellIndex> cells = {grid.Index(10, 0), grid.Index(20, 0), grid.Index(29, 0), grid.Index(29, 0)};
  const LowerBoundTerms terms = ComputeLowerBoundTerms(grid, start, cells, Options(2.0));
  EXPECT_DOUBLE_EQ(terms.spanning_tree_m, 26.5);
  EXPECT_DOUBLE_EQ(terms.span_s, 26.5 / 0.2 + 3 * 2.0);
  EXPECT_DOUBLE_EQ(terms.serving_s, 6.0);
  EXPECT_DOUBLE_EQ(terms.reach_s, 28.5 / 0.2 + 2.0);
  EXPECT_DOUBLE_EQ(terms.bound_s(), 144.5);
}

TEST(LowerBoundTest, RobotsStartingApartShareTheVirtualRoot) {
  const OccupancyGrid grid = OpenField(30, 1);
  // Robots at cells 0 and 29, goals at 3 and 26: each goal 2.5 m from its
  // nearer start; the two squares are 22 m apart.
  const std::vector<Point2> starts = {At(grid, 0, 0), At(grid, 29, 0)};
  const std::vector<CellIndex> cells = {grid.Index(3, 0), grid.Index(26, 0)};
  const LowerBoundTerms terms = ComputeLowerBoundTerms(grid, starts, cells, Options(0.0));
  EXPECT_DOUBLE_EQ(terms.spanning_tree_m, 5.0);
  EXPECT_DOUBLE_EQ(terms.span_s, 5.0 / 0.2 / 2.0);
  EXPECT_DOUBLE_EQ(terms.reach_s, 2.5 / 0.2);
  EXPECT_DOUBLE_EQ(terms.bound_s(), 12.5);
}

TEST(LowerBoundTest, NothingServedOrNoRobotGivesZero) {
  const OccupancyGrid grid = OpenField(5, 5);
  const std::vector<Point2> start = {At(grid, 0, 0)};
  const std::vector<CellIndex> cells = {grid.Index(4, 4)};
  EXPECT_DOUBLE_EQ(ComputeLowerBoundTerms(grid, start, {}, Options(1.0)).bound_s(), 0.0);
  EXPECT_DOUBLE_EQ(ComputeLowerBoundTerms(grid, {}, cells, Options(1.0)).bound_s(), 0.0);
}

// One robot at the BS in the middle of an 11 x 3 field, a goal 4 m to each
// side (both in BS range): the plan walks 4 m, then 8 m (60 s); the bound is
// the spanning tree, 3.5 + 3.5 m (35 s), where the reach alone gave 17.5 s.
TEST(LowerBoundTest, PlanOnBothSidesOfTheBaseStation) {
  const OccupancyGrid grid = OpenField(11, 3);
  FieldCache cache;
  PlanRequest request;
  request.base_station = At(grid, 5, 1);
  request.goals = {{"west", At(grid, 1, 1)}, {"east", At(grid, 9, 1)}};
  request.robots = {{"r0", request.base_station}};
  request.strategy = Strategy::kS1ClusterDistance;
  request.mission.service_time_s = 5.0;
  ASSERT_OK_AND_ASSIGN(PlanResult result, PlanDeployment(grid, request, cache));
  EXPECT_DOUBLE_EQ(result.plan.mission_time_s, 4.0 / 0.2 + 5.0 + 8.0 / 0.2 + 5.0);
  const LowerBoundTerms terms = PlanLowerBoundTerms(grid, result.tree, result.plan, request.mission);
  EXPECT_DOUBLE_EQ(terms.spanning_tree_m, 7.0);
  EXPECT_DOUBLE_EQ(terms.reach_s, 3.5 / 0.2 + 5.0);
  EXPECT_DOUBLE_EQ(terms.span_s, 7.0 / 0.2 + 2 * 5.0);
  EXPECT_DOUBLE_EQ(result.plan.lower_bound_s, 45.0);
}

// Kruskal over every pair of the root (all starts) and the distinct cells,
// written apart from Prim's loop.
double ReferenceSpanningTree(const OccupancyGrid& grid, const std::vector<Point2>& starts,
                             std::vector<CellIndex> cells) {
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  struct Edge {
    double w;
    size_t a, b;
  };
  std::vector<Edge> edges;
  const size_t root = cells.size();
  for (size_t i = 0; i < cells.size(); ++i) {
    double nearest = INFINITY;
    for (const Point2& s : starts) nearest = std::min(nearest, DistanceToCell(grid, s, cells[i]));
    edges.push_back({nearest, i, root});
    for (size_t j = i + 1; j < cells.size(); ++j) edges.push_back({DistanceBetweenCells(grid, cells[i], cells[j]), i, j});
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.w < y.w; });
  std::vector<size_t> parent(cells.size() + 1);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  double total = 0.0;
  for (const Edge& e : edges) {
    const size_t ra = find(e.a), rb = find(e.b);
    if (ra == rb) continue;
    parent[ra] = rb;
    total += e.w;
  }
  return total;
}

TEST(LowerBoundPropertyTest, SpanningTreeMatchesKruskal) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const OccupancyGrid grid = OpenField(5 + static_cast<int>(rng() % 60), 5 + static_cast<int>(rng() % 60), 0.2);
    std::vector<Point2> starts;
    for (int r = 0; r < 1 + static_cast<int>(rng() % 4); ++r) {
      starts.push_back(grid.CellCentre(static_cast<CellIndex>(rng() % grid.cell_count())));
    }
    std::vector<CellIndex> cells;
    for (int g = 0; g < 1 + static_cast<int>(rng() % 80); ++g) {
      cells.push_back(static_cast<CellIndex>(rng() % grid.cell_count()));
    }
    const LowerBoundTerms terms = ComputeLowerBoundTerms(grid, starts, cells, Options(0.0));
    EXPECT_NEAR(terms.spanning_tree_m, ReferenceSpanningTree(grid, starts, cells), 1e-9) << "trial " << trial;
  }
}

// Plans the request with `strategy`, validates the plan and checks its bound
// against its mission time and the terms. Returns mission / bound.
double ExpectBoundHolds(const OccupancyGrid& grid, const PlanRequest& request) {
  FieldCache cache;
  absl::StatusOr<PlanResult> result = PlanDeployment(grid, request, cache);
  EXPECT_OK(result.status());
  if (!result.ok()) return 0.0;
  const Plan& plan = result->plan;
  const LineOfSightModel model = LineOfSightModel::Create(request.range_m).value();
  EXPECT_OK(ValidatePlan(grid, model, result->tree, request.robots, request.mission, plan));
  const LowerBoundTerms terms = PlanLowerBoundTerms(grid, result->tree, plan, request.mission);
  EXPECT_DOUBLE_EQ(plan.lower_bound_s, terms.bound_s());
  EXPECT_LE(plan.lower_bound_s, plan.mission_time_s + 1e-9);
  EXPECT_GE(plan.lower_bound_s, std::max(terms.reach_s, terms.serving_s));
  return plan.lower_bound_s > 0 ? plan.mission_time_s / plan.lower_bound_s : 0.0;
}

TEST(LowerBoundPropertyTest, NeverAbovePlannedMissionsOnRandomMaps) {
  std::mt19937 rng(3);
  const Strategy strategies[] = {Strategy::kS1ClusterDistance, Strategy::kS5DistanceXMeanCost,
                                 Strategy::kC1RelayLevelLowestChains, Strategy::kC5DistanceLevelMostChains,
                                 Strategy::kC9RelayDistanceLevelMostPrimaries};
  int planned = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const OccupancyMessage message = testing::RandomBlockMap(rng, 25);
    ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(message));
    std::vector<CellIndex> free;
    for (CellIndex c = 0; c < grid.cell_count(); ++c)
      if (grid.IsFree(c)) free.push_back(c);
    if (free.size() < 10) continue;
    PlanRequest request;
    request.base_station = grid.CellCentre(free[rng() % free.size()]);
    const std::vector<Point2> goals = RandomReachableGoals(grid, request.base_station, 10 + rng() % 60, trial);
    for (size_t i = 0; i < goals.size(); ++i) request.goals.push_back({absl::StrCat("g", i), goals[i]});
    // Some robots at the BS, some anywhere free (maybe cut off from it).
    const int robots = 1 + static_cast<int>(rng() % 12);
    for (int r = 0; r < robots; ++r) {
      const Point2 start = r % 2 == 0 ? request.base_station : grid.CellCentre(free[rng() % free.size()]);
      request.robots.push_back({absl::StrCat("r", r), start});
    }
    request.range_m = 2.0 + (rng() % 60) / 10.0;
    request.mission.service_time_s = trial % 3 == 0 ? 0.0 : (rng() % 200) / 10.0;
    request.strategy = strategies[trial % 5];
    SCOPED_TRACE(absl::StrCat("trial ", trial));
    ExpectBoundHolds(grid, request);
    ++planned;
  }
  EXPECT_GE(planned, 15);
}

TEST(LowerBoundPropertyTest, NeverAbovePlannedMissionsOnTheDefaultAndSharedMaps) {
  const std::string dir = testing::SharedMapsDir();
  std::vector<std::pair<std::string, OccupancyGrid>> grids;
  grids.emplace_back("default", DefaultMap());
  for (const char* map : {"/uos_avz/avz.yaml", "/movingai/room-64-64-16.map", "/nav2_warehouse/warehouse.yaml"}) {
    // Under TSan room64 only (avz and warehouse were most of 104 s).
    if (testing::kUnderTsan && !std::string_view(map).starts_with("/movingai")) continue;
    ASSERT_OK_AND_ASSIGN(OccupancyMessage message, LoadMapFile(dir + map));
    ASSERT_OK_AND_ASSIGN(OccupancyGrid grid, OccupancyGrid::Create(std::move(message)));
    grids.emplace_back(map, std::move(grid));
  }
  for (const auto& [name, grid] : grids) {
    for (const int robots : {5, 20}) {
      SCOPED_TRACE(absl::StrCat(name, ", ", robots, " robots"));
      PlanRequest request;
      request.base_station = name == "default" ? DefaultBaseStation("extreme").value() : NearestFreeToCentre(grid);
      // 150 goals; 50 under ThreadSanitizer (109 s of this suite's 115 s at
      // load 8 with 150).
      const std::vector<Point2> goals =
          RandomReachableGoals(grid, request.base_station, testing::UnlessTsan(150, 50), 2);
      for (size_t i = 0; i < goals.size(); ++i) request.goals.push_back({absl::StrCat("g", i), goals[i]});
      for (int r = 0; r < robots; ++r) request.robots.push_back({absl::StrCat("r", r), request.base_station});
      request.mission.service_time_s = robots == 5 ? 0.0 : 3.0;
      request.strategy = robots == 5 ? Strategy::kS1ClusterDistance : Strategy::kC2RelayLevelMostChains;
      ExpectBoundHolds(grid, request);
    }
  }
}

}  // namespace
}  // namespace relayplan
