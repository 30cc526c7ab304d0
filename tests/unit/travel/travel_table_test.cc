#include "core/travel/travel_table.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/field_cache.h"
#include "core/fmm/path_descent.h"
#include "core/grid/scenarios.h"
#include "core/relay/relay_tree_builder.h"
#include "core/travel/travel_costs.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/random_maps.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

RelayTree DefaultTree(int goals, FieldCache& cache) {
  const OccupancyGrid& grid = DefaultMap();
  const Point2 bs = DefaultBaseStation("centre").value();
  RelayTreeRequest request{bs, {}};
  const std::vector<Point2> positions = RandomReachableGoals(grid, bs, goals, 3);
  for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
  return BuildRelayTree(grid, request, LineOfSightModel::Create(10.0).value(), cache).value();
}

TEST(TravelTableTest, EntriesAreTheAnchorsCompleteFieldsAtThePoints) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const RelayTree tree = DefaultTree(200, cache);
  FieldCache fresh;  // the table must not depend on what a cache held before
  ASSERT_OK_AND_ASSIGN(const TravelTable table, ComputeTravelTable(grid, tree, fresh, 2));
  EXPECT_TRUE(table.Fits(tree));
  EXPECT_EQ(table.map_digest(), grid.digest());
  ASSERT_EQ(table.anchors().size(), TravelTable::AnchorsOf(tree).size());
  EXPECT_TRUE(table.IsAnchor(tree.base_station_cell.index));
  EXPECT_TRUE(table.IsPoint(tree.base_station_cell.index));
  size_t expected_points = 0;
  for (const Cluster& cluster : tree.clusters) {
    EXPECT_TRUE(table.IsAnchor(cluster.x_mc.index));
    for (const GridPosition& relay : cluster.chain) EXPECT_TRUE(table.IsPoint(relay.index));
    for (const int g : cluster.goals) EXPECT_TRUE(table.IsPoint(tree.goal_cells[g]));
    expected_points += cluster.chain.size() + cluster.goals.size() + 1;
  }
  EXPECT_LE(table.points().size(), expected_points + 1);
  EXPECT_TRUE(std::is_sorted(table.points().begin(), table.points().end()));
  for (const CellIndex anchor : table.anchors()) {
    ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {anchor}));
    for (const CellIndex point : table.points()) ASSERT_EQ(table.Distance(anchor, point), full[point]);
  }
  EXPECT_GT(table.bytes(), static_cast<int64_t>(table.anchors().size() * table.points().size() * sizeof(float)));
}

TEST(TravelTableTest, ClusterCostsReadFromTheTable) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const RelayTree tree = DefaultTree(150, cache);
  ASSERT_OK_AND_ASSIGN(const TravelTable table, ComputeTravelTable(grid, tree, cache, 1));
  ASSERT_OK_AND_ASSIGN(const ClusterCosts costs, ClusterCostsFromTravelTable(tree, table));
  const int k = static_cast<int>(tree.clusters.size());
  ASSERT_EQ(costs.distance.rows(), k + 1);
  for (int c = 0; c < k; ++c) {
    const Cluster& cluster = tree.clusters[c];
    ASSERT_OK_AND_ASSIGN(const std::vector<float> from_x_mc, SolveFastMarching(grid, {cluster.x_mc.index}));
    double worst = 0.0;
    double sum = 0.0;
    for (const int g : cluster.goals) {
      worst = std::max(worst, static_cast<double>(from_x_mc[tree.goal_cells[g]]));
      sum += from_x_mc[tree.goal_cells[g]];
    }
    EXPECT_DOUBLE_EQ(costs.worst_goal_distance[c], worst);
    EXPECT_NEAR(costs.mean_goal_distance[c], sum / static_cast<double>(cluster.goals.size()), 1e-9);
    for (int w = c + 2; w <= k; ++w) {
      EXPECT_EQ(costs.distance(c + 1, w), from_x_mc[tree.clusters[w - 1].x_mc.index]);
      EXPECT_EQ(costs.distance(w, c + 1), costs.distance(c + 1, w));
    }
  }
  // ComputeClusterCosts is the same computation.
  ASSERT_OK_AND_ASSIGN(const ClusterCosts again, ComputeClusterCosts(grid, tree, cache, 2));
  EXPECT_EQ(again.distance, costs.distance);
}

TEST(TravelTableTest, AnotherTreesTableIsRefused) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const RelayTree tree = DefaultTree(100, cache);
  const RelayTree other = DefaultTree(60, cache);
  ASSERT_OK_AND_ASSIGN(const TravelTable table, ComputeTravelTable(grid, other, cache, 1));
  EXPECT_FALSE(table.Fits(tree));
  EXPECT_THAT(ClusterCostsFromTravelTable(tree, table),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("travel table")));

  RelayTree moved = tree;
  moved.map_digest = "ff";
  EXPECT_THAT(ComputeTravelTable(grid, moved, cache, 1),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("another map")));
}

TEST(TravelTableTest, DeadlineIsReported) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const RelayTree tree = DefaultTree(100, cache);
  FieldCache fresh;
  const StopCondition past(StopCondition::Clock::now() - std::chrono::seconds(1));
  EXPECT_THAT(ComputeTravelTable(grid, tree, fresh, 2, past), StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
}

TEST(TravelTableTest, PrivateMarchesGiveTheCachedMarchesTableAndPaths) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache tree_cache;
  const RelayTree tree = DefaultTree(200, tree_cache);
  FieldCache roomy;                                  // holds every anchor's field: the cache's fields
  FieldCache tight(FieldCacheOptions{1 << 20});      // cannot: private marches
  ASSERT_OK_AND_ASSIGN(const TravelTable cached, ComputeTravelTable(grid, tree, roomy, 2));
  EXPECT_GT(roomy.stats().misses, static_cast<int64_t>(cached.anchors().size()) - 1);
  ASSERT_OK_AND_ASSIGN(const TravelTable own, ComputeTravelTable(grid, tree, tight, 2));
  EXPECT_EQ(tight.stats().misses, 0);
  for (const CellIndex anchor : cached.anchors()) {
    ASSERT_OK_AND_ASSIGN(std::shared_ptr<Field> field, roomy.GetCompleteField(grid, anchor, SpeedKind::kUniform));
    for (const CellIndex point : cached.points()) {
      ASSERT_EQ(own.Distance(anchor, point), cached.Distance(anchor, point));
      ASSERT_OK_AND_ASSIGN(const GridPath expected, field->DescendFrom(grid, point));
      ASSERT_OK_AND_ASSIGN(const GridPath a, cached.Descent(anchor).DescendFrom(grid, point));
      ASSERT_OK_AND_ASSIGN(const GridPath b, own.Descent(anchor).DescendFrom(grid, point));
      ASSERT_EQ(a.cells, expected.cells);
      ASSERT_EQ(b.cells, expected.cells);
    }
  }
  // A cell that is not a point has no descent in the table.
  CellIndex other = 0;
  while (grid.IsBlocked(other) || cached.IsPoint(other)) ++other;
  EXPECT_THAT(cached.Descent(cached.anchors()[0]).DescendFrom(grid, other),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("not a start")));
}

TEST(TravelTableTest, MemoryBudgetRefusesBeforeMarchingOrOnceTheTreesPassIt) {
  const OccupancyGrid& grid = DefaultMap();
  FieldCache cache;
  const RelayTree tree = DefaultTree(200, cache);
  TravelTableOptions options;
  options.threads = 2;
  const auto anchors = static_cast<int64_t>(TravelTable::AnchorsOf(tree).size());
  const auto points = static_cast<int64_t>(TravelTable::PointsOf(tree).size());
  const int64_t fixed = TravelTableFixedBytes(grid, anchors, points, options);
  // The matrix and, per thread, a padded march and a scratch of 4 bytes a cell.
  EXPECT_GE(fixed, anchors * points * 4 + 2 * (int64_t{231} * 330 * 4 + grid.cell_count() * 4));

  FieldCache fresh;
  options.max_bytes = fixed - 1;
  absl::StatusOr<TravelTable> refused = ComputeTravelTable(grid, tree, fresh, options);
  EXPECT_THAT(refused, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("request_memory_bytes: the travel table")));
  const std::optional<MemoryBudgetExcess> excess = MemoryBudgetOf(refused.status());
  ASSERT_TRUE(excess.has_value());
  EXPECT_EQ(excess->needed, fixed);
  EXPECT_EQ(excess->budget, fixed - 1);
  EXPECT_EQ(fresh.stats().misses + fresh.stats().domain_misses, 0);  // nothing marched

  options.max_bytes = fixed + 1;  // the trees do not fit
  refused = ComputeTravelTable(grid, tree, fresh, options);
  EXPECT_THAT(refused, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("descent trees")));
  ASSERT_TRUE(MemoryBudgetOf(refused.status()).has_value());
  EXPECT_GT(MemoryBudgetOf(refused.status())->needed, fixed + 1);

  options.max_bytes = 0;  // no bound
  ASSERT_OK_AND_ASSIGN(const TravelTable table, ComputeTravelTable(grid, tree, fresh, options));
  options.max_bytes = fixed + table.bytes();
  EXPECT_OK(ComputeTravelTable(grid, tree, fresh, options));
  EXPECT_EQ(MemoryBudgetOf(absl::InvalidArgumentError("x")), std::nullopt);
}

// The table against the computation it stands for, on random maps
// (tests/testing/random_maps.h): each anchor's complete field marched with
// the scalar neighbour updates (fmm_internal::CompleteWithScalarUpdates, the
// march before the four-at-a-time updates) and descended cell by cell
// (DescendPath). Distances equal bit for bit, paths cell for cell, with 1
// and 2 threads, in the cache's fields (cold and warm) and in private marches.
TEST(TravelTableTest, EqualsScalarMarchesAndDescentsOnRandomMaps) {
  std::mt19937 rng(1616);
  for (int round = 0; round < 8; ++round) {
    const OccupancyGrid grid = *OccupancyGrid::Create(testing::RandomBlockMap(rng, 12 + round * 3));
    CellIndex bs = static_cast<CellIndex>(rng() % grid.cell_count());
    while (grid.IsBlocked(bs)) bs = (bs + 1) % grid.cell_count();
    RelayTreeRequest request{grid.CellCentre(bs), {}};
    const std::vector<Point2> positions = RandomReachableGoals(grid, request.base_station, 40, 100 + round);
    for (size_t i = 0; i < positions.size(); ++i) request.goals.push_back({absl::StrCat("g", i), positions[i]});
    FieldCache tree_cache;
    ASSERT_OK_AND_ASSIGN(const RelayTree tree,
                         BuildRelayTree(grid, request, LineOfSightModel::Create(4.0).value(), tree_cache));
    FieldCache roomy;
    FieldCache tight(FieldCacheOptions{1 << 10});  // private marches
    ASSERT_OK_AND_ASSIGN(const TravelTable one, ComputeTravelTable(grid, tree, roomy, 1));
    ASSERT_OK_AND_ASSIGN(const TravelTable two, ComputeTravelTable(grid, tree, tight, 2));
    // Warm: the cache's fields again, with the descent trees they kept.
    ASSERT_OK_AND_ASSIGN(const TravelTable warm, ComputeTravelTable(grid, tree, roomy, 2));
    ASSERT_EQ(one.points().size(), TravelTable::PointsOf(tree).size());
    const auto domain = SpeedGrid::Uniform(grid);
    for (const CellIndex anchor : one.anchors()) {
      ASSERT_OK_AND_ASSIGN(FastMarcher scalar, FastMarcher::Create(domain, {anchor}));
      ASSERT_OK(fmm_internal::CompleteWithScalarUpdates(scalar));
      for (const CellIndex point : one.points()) {
        ASSERT_EQ(std::bit_cast<uint32_t>(one.Distance(anchor, point)), std::bit_cast<uint32_t>(scalar.Value(point)))
            << "round " << round << " anchor " << anchor << " point " << point;
        ASSERT_EQ(std::bit_cast<uint32_t>(two.Distance(anchor, point)), std::bit_cast<uint32_t>(scalar.Value(point)));
        ASSERT_EQ(std::bit_cast<uint32_t>(warm.Distance(anchor, point)), std::bit_cast<uint32_t>(scalar.Value(point)));
        ASSERT_OK_AND_ASSIGN(const GridPath expected, DescendPath(grid, scalar, point));
        ASSERT_OK_AND_ASSIGN(const GridPath a, one.Descent(anchor).DescendFrom(grid, point));
        ASSERT_OK_AND_ASSIGN(const GridPath b, two.Descent(anchor).DescendFrom(grid, point));
        ASSERT_EQ(a.cells, expected.cells) << "round " << round << " anchor " << anchor << " point " << point;
        ASSERT_EQ(b.cells, expected.cells);
        ASSERT_OK_AND_ASSIGN(const GridPath c, warm.Descent(anchor).DescendFrom(grid, point));
        ASSERT_EQ(c.cells, expected.cells);
      }
    }
  }
}

}  // namespace
}  // namespace relayplan
