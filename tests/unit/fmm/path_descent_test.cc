#include "core/fmm/path_descent.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/obstacle_distance.h"
#include "core/grid/scenarios.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/random_maps.h"
#include "tests/testing/status_matchers.h"
#include "tests/unit/fmm/fmm_test_maps.h"

namespace relayplan {
namespace {

using ::relayplan::testing::ObeysPathRule;
using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

FastMarcher Solved(const OccupancyGrid& grid, CellIndex source) {
  absl::StatusOr<FastMarcher> m = FastMarcher::Create(SpeedGrid::Uniform(grid), {source});
  EXPECT_OK(m);
  EXPECT_OK(m->Complete());
  return *std::move(m);
}

TEST(PathDescentTest, StraightLineOnEmptyGrid) {
  const OccupancyGrid grid = testing::EmptyGrid(40, 20, 0.2);
  const CellIndex source = grid.Index(5, 10);
  const FastMarcher m = Solved(grid, source);
  ASSERT_OK_AND_ASSIGN(const GridPath path, DescendPath(grid, m, grid.Index(30, 10)));
  EXPECT_TRUE(ObeysPathRule(grid, path, grid.Index(30, 10), source));
  EXPECT_EQ(path.cells.size(), 26u);
  EXPECT_NEAR(path.length_m, 5.0, 1e-9);
  // The source itself: a one-point path of length 0.
  ASSERT_OK_AND_ASSIGN(const GridPath here, DescendPath(grid, m, source));
  EXPECT_EQ(here.cells, std::vector<CellIndex>{source});
  EXPECT_EQ(here.length_m, 0.0);
}

TEST(PathDescentTest, DiagonalOnEmptyGridIsNearlyStraight) {
  const OccupancyGrid grid = testing::EmptyGrid(40, 40, 0.1);
  const CellIndex source = grid.Index(2, 2);
  const FastMarcher m = Solved(grid, source);
  ASSERT_OK_AND_ASSIGN(const GridPath path, DescendPath(grid, m, grid.Index(37, 37)));
  EXPECT_TRUE(ObeysPathRule(grid, path, grid.Index(37, 37), source));
  EXPECT_NEAR(path.length_m, 35 * std::sqrt(2.0) * 0.1, 1e-6);
}

TEST(PathDescentTest, PathsObeyTheRuleOnRandomMaps) {
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    const OccupancyGrid grid = testing::RandomObstacleGrid(120, 90, 0.2, seed, 0.3, 5);
    CellIndex source = 5000;
    while (grid.IsBlocked(source)) ++source;
    const FastMarcher m = Solved(grid, source);
    int checked = 0;
    for (CellIndex start = 0; start < grid.cell_count(); start += 37) {
      absl::StatusOr<GridPath> path = DescendPath(grid, m, start);
      if (std::isinf(m.Value(start))) {
        EXPECT_THAT(path, StatusIs(absl::StatusCode::kNotFound, HasSubstr("not connected")));
        continue;
      }
      ASSERT_OK(path);
      ASSERT_TRUE(ObeysPathRule(grid, *path, start, source)) << "seed " << seed << " start " << start;
      for (size_t i = 1; i < path->cells.size(); ++i) ASSERT_LT(m.Value(path->cells[i]), m.Value(path->cells[i - 1]));
      // Never shorter than the straight line, not much longer than the field value.
      EXPECT_GE(path->length_m, Distance(grid.CellCentre(start), grid.CellCentre(source)) - 1e-9);
      EXPECT_LE(path->length_m, m.Value(start) * 1.1 + 2 * grid.resolution());
      ++checked;
    }
    EXPECT_GT(checked, 100);
  }
}

TEST(DescentMapTest, GivesDescendPathsPathsOnCompleteAndPartialFields) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const OccupancyGrid grid = testing::RandomObstacleGrid(150, 110, 0.1, seed, 0.25, 6);
    CellIndex source = 7000 + static_cast<CellIndex>(seed) * 900;
    while (grid.IsBlocked(source)) ++source;
    const FastMarcher complete = Solved(grid, source);
    ASSERT_OK_AND_ASSIGN(FastMarcher partial, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
    // Part of the way out: a target at the 20th percentile of finite distances.
    std::vector<std::pair<float, CellIndex>> reached;
    for (CellIndex c = 0; c < grid.cell_count(); ++c) {
      if (std::isfinite(complete.Value(c))) reached.push_back({complete.Value(c), c});
    }
    std::nth_element(reached.begin(), reached.begin() + reached.size() / 5, reached.end());
    ASSERT_OK(partial.EnsureFrozen({reached[reached.size() / 5].second}));
    ASSERT_FALSE(partial.complete());
    EXPECT_LT(partial.allocated_columns(), grid.width() + 2);  // a window, not whole rows
    for (const FastMarcher* field : {&complete, static_cast<const FastMarcher*>(&partial)}) {
      const DescentMap map = DescentMap::Build(*field);
      EXPECT_EQ(map.bytes(), (grid.cell_count() + 1) / 2);
      int covered = 0;
      for (CellIndex start = 0; start < grid.cell_count(); start += 13) {
        absl::StatusOr<GridPath> from_map = map.DescendFrom(grid, start);
        if (grid.IsBlocked(start) || !field->IsFrozen(start) || std::isinf(field->Value(start))) {
          EXPECT_THAT(from_map, StatusIs(absl::StatusCode::kNotFound, HasSubstr("not covered")));
          continue;
        }
        ASSERT_OK_AND_ASSIGN(const GridPath expected, DescendPath(grid, *field, start));
        ASSERT_OK(from_map);
        ASSERT_EQ(from_map->cells, expected.cells) << "seed " << seed << " start " << start;
        EXPECT_EQ(from_map->length_m, expected.length_m);
        ++covered;
      }
      EXPECT_GT(covered, 50);
    }
  }
  const OccupancyGrid grid = testing::EmptyGrid(10, 10, 0.2);
  const DescentMap map = DescentMap::Build(Solved(grid, 0));
  EXPECT_THAT(map.DescendFrom(grid, 100), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  EXPECT_THAT(map.DescendFrom(testing::EmptyGrid(11, 10, 0.2), 5),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("10 x 10")));
}

TEST(DescentTreeTest, StoresEachCellOfTheUnionOnceOnALine) {
  // A 6 x 1 corridor, source at x = 0: the descents from x = 5 and x = 2
  // share cells 2..0, so the tree holds the six cells once.
  const OccupancyGrid grid = testing::EmptyGrid(6, 1, 0.5);
  const FastMarcher m = Solved(grid, 0);
  ASSERT_OK_AND_ASSIGN(const DescentTree tree, DescentTree::Build(m, {2, 5, 2}));
  EXPECT_EQ(tree.tree_cells(), 6);
  ASSERT_OK_AND_ASSIGN(const GridPath far, tree.DescendFrom(grid, 5));
  EXPECT_EQ(far.cells, (std::vector<CellIndex>{5, 4, 3, 2, 1, 0}));
  EXPECT_DOUBLE_EQ(far.length_m, 2.5);
  ASSERT_OK_AND_ASSIGN(const GridPath near, tree.DescendFrom(grid, 2));
  EXPECT_EQ(near.cells, (std::vector<CellIndex>{2, 1, 0}));
  // Starting on the source, and a cell that was not a start.
  ASSERT_OK_AND_ASSIGN(const DescentTree at_source, DescentTree::Build(m, {0}));
  ASSERT_OK_AND_ASSIGN(const GridPath here, at_source.DescendFrom(grid, 0));
  EXPECT_EQ(here.cells, std::vector<CellIndex>{0});
  EXPECT_THAT(tree.DescendFrom(grid, 3), StatusIs(absl::StatusCode::kNotFound, HasSubstr("not a start")));
  EXPECT_THAT(tree.DescendFrom(grid, 6), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  EXPECT_THAT(tree.DescendFrom(testing::EmptyGrid(7, 1, 0.5), 2),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("6 x 1")));
  EXPECT_THAT(DescentTree::Build(m, {6}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  std::vector<int32_t> wrong(5, 0);
  EXPECT_THAT(DescentTree::Build(m, {1}, &wrong), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("scratch")));
  EXPECT_THAT(DescentTree().DescendFrom(grid, 1), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("0 x 0")));
}

TEST(DescentTreeTest, GivesDescendPathsPathsAndLeavesTheScratchClean) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const OccupancyGrid grid = testing::RandomObstacleGrid(150, 110, 0.1, seed, 0.25, 6);
    CellIndex source = 7000 + static_cast<CellIndex>(seed) * 900;
    while (grid.IsBlocked(source)) ++source;
    const FastMarcher complete = Solved(grid, source);
    ASSERT_OK_AND_ASSIGN(FastMarcher partial, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
    std::vector<CellIndex> starts;
    for (CellIndex start = seed; start < grid.cell_count(); start += 29) starts.push_back(start);
    std::vector<CellIndex> near;  // frozen in the partial field
    std::vector<std::pair<float, CellIndex>> reached;  // part of the way out: the median start
    for (const CellIndex c : starts) {
      if (std::isfinite(complete.Value(c))) reached.push_back({complete.Value(c), c});
    }
    std::nth_element(reached.begin(), reached.begin() + reached.size() / 2, reached.end());
    ASSERT_OK(partial.EnsureFrozen({reached[reached.size() / 2].second}));
    for (const CellIndex s : starts) {
      if (partial.IsFrozen(s)) near.push_back(s);
    }
    std::vector<int32_t> scratch(static_cast<size_t>(grid.cell_count()), 0);
    for (const auto& [field, set] : {std::pair<const FastMarcher*, const std::vector<CellIndex>*>{&complete, &starts},
                                     {&partial, &near}}) {
      ASSERT_OK_AND_ASSIGN(const DescentTree tree, DescentTree::Build(*field, *set, &scratch));
      EXPECT_TRUE(std::all_of(scratch.begin(), scratch.end(), [](int32_t v) { return v == 0; }));
      int64_t path_cells = 0;
      std::vector<uint8_t> on_tree(static_cast<size_t>(grid.cell_count()), 0);
      for (const CellIndex start : *set) {
        absl::StatusOr<GridPath> from_tree = tree.DescendFrom(grid, start);
        if (grid.IsBlocked(start) || std::isinf(field->Value(start))) {
          EXPECT_THAT(from_tree, StatusIs(absl::StatusCode::kNotFound, HasSubstr("not connected")));
          continue;
        }
        ASSERT_OK_AND_ASSIGN(const GridPath expected, DescendPath(grid, *field, start));
        ASSERT_OK(from_tree);
        ASSERT_EQ(from_tree->cells, expected.cells) << "seed " << seed << " start " << start;
        EXPECT_EQ(from_tree->length_m, expected.length_m);
        for (const CellIndex c : expected.cells) on_tree[static_cast<size_t>(c)] = 1;
        path_cells += static_cast<int64_t>(expected.cells.size());
      }
      // Each cell of the union once.
      EXPECT_EQ(tree.tree_cells(), std::count(on_tree.begin(), on_tree.end(), 1));
      EXPECT_LT(tree.tree_cells(), path_cells);
      EXPECT_GT(set->size(), 100u);
    }
    // A start the partial march has not frozen.
    CellIndex far = 0;
    while (grid.IsBlocked(far) || partial.IsFrozen(far)) ++far;
    EXPECT_THAT(DescentTree::Build(partial, {far}), StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("not frozen")));
  }
}

// The clearance field (speed = distance to obstacles, impassable where it is
// 0), whose descents are the Voronoi paths: tree and map steps equal
// DescendPath's, which reads passability from the domain, on random maps
// (tests/testing/random_maps.h) with many narrow gaps.
TEST(DescentTreeTest, ClearanceFieldsGiveDescendPathsPaths) {
  std::mt19937 rng(61);
  for (int round = 0; round < 12; ++round) {
    const OccupancyGrid grid = *OccupancyGrid::Create(testing::RandomBlockMap(rng, 10 + round * 4));
    ASSERT_OK_AND_ASSIGN(const std::vector<float> speed, ClearanceSpeed(grid));
    ASSERT_OK_AND_ASSIGN(auto domain, SpeedGrid::WithSpeed(grid, speed));
    CellIndex source = static_cast<CellIndex>(rng() % grid.cell_count());
    while (!domain->IsPassable(source)) source = (source + 1) % grid.cell_count();
    ASSERT_OK_AND_ASSIGN(FastMarcher field, FastMarcher::Create(domain, {source}));
    ASSERT_OK(field.Complete());
    std::vector<CellIndex> starts;
    for (CellIndex c = round % 5; c < grid.cell_count(); c += 5) starts.push_back(c);
    ASSERT_OK_AND_ASSIGN(const DescentTree tree, DescentTree::Build(field, starts));
    const DescentMap map = DescentMap::Build(field);
    for (const CellIndex start : starts) {
      absl::StatusOr<GridPath> expected = DescendPath(grid, field, start);
      if (!expected.ok()) {
        EXPECT_FALSE(tree.DescendFrom(grid, start).ok());
        continue;
      }
      ASSERT_OK_AND_ASSIGN(const GridPath from_tree, tree.DescendFrom(grid, start));
      ASSERT_OK_AND_ASSIGN(const GridPath from_map, map.DescendFrom(grid, start));
      ASSERT_EQ(from_tree.cells, expected->cells) << "round " << round << " start " << start;
      ASSERT_EQ(from_map.cells, expected->cells) << "round " << round << " start " << start;
    }
  }
}

// Many descents followed at once (DescentTree::Build interleaves them): on
// the default map and on random maps, with repeated starts, starts on other
// starts' paths (met before or while those are followed), blocked and
// unreachable starts and the source itself, every start's path is
// DescentMap's and DescendPath's, the tree holds exactly the union of the
// paths, and the scratch is all zeros after each build.
TEST(DescentTreeTest, ManyDescentsAtOnceGiveTheMapsPathsAndTheirUnion) {
  std::vector<std::pair<OccupancyGrid, CellIndex>> maps;
  const OccupancyGrid& office = DefaultMap();
  maps.push_back({office, office.Index(*office.WorldToCell(*DefaultBaseStation("centre")))});
  for (uint32_t seed : {7u, 8u}) {
    maps.push_back({testing::RandomObstacleGrid(600, 500, 0.05, seed, 0.2, 20), 0});
  }
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    maps.push_back({testing::RandomObstacleGrid(150, 110, 0.1, seed, 0.25, 6), 0});
  }
  for (auto& [grid, source] : maps) {
    if (source == 0) source = grid.Index(grid.width() / 3, grid.height() / 2);
    while (grid.IsBlocked(source)) ++source;
    const FastMarcher complete = Solved(grid, source);
    ASSERT_OK_AND_ASSIGN(FastMarcher partial, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
    std::vector<std::pair<float, CellIndex>> reached;  // the partial march stops at the median of these
    for (CellIndex c = 0; c < grid.cell_count(); c += 101) {
      if (std::isfinite(complete.Value(c))) reached.push_back({complete.Value(c), c});
    }
    std::nth_element(reached.begin(), reached.begin() + reached.size() / 2, reached.end());
    ASSERT_OK(partial.EnsureFrozen({reached[reached.size() / 2].second}));
    std::vector<int32_t> scratch(static_cast<size_t>(grid.cell_count()), 0);
    for (const FastMarcher* field : {&complete, static_cast<const FastMarcher*>(&partial)}) {
      const DescentMap map = DescentMap::Build(*field);
      std::vector<CellIndex> starts;
      const CellIndex stride = std::max<CellIndex>(7, grid.cell_count() / 3000) | 1;
      for (CellIndex c = 3; c < grid.cell_count(); c += stride) {
        if (field == &complete || partial.IsFrozen(c)) starts.push_back(c);  // blocked ones too
      }
      const size_t spread = starts.size();
      ASSERT_GT(spread, 200u);
      std::mt19937 rng(static_cast<uint32_t>(spread));
      for (size_t k = 0; k < spread; k += 11) {
        absl::StatusOr<GridPath> path = map.DescendFrom(grid, starts[k]);
        if (!path.ok()) continue;
        starts.push_back(path->cells[path->cells.size() / 2]);  // on another start's path
        starts.push_back(path->cells[rng() % path->cells.size()]);
        starts.push_back(starts[k]);  // again
      }
      starts.push_back(source);
      std::shuffle(starts.begin(), starts.end(), rng);
      ASSERT_OK_AND_ASSIGN(const DescentTree tree, DescentTree::Build(*field, starts, &scratch));
      EXPECT_TRUE(std::all_of(scratch.begin(), scratch.end(), [](int32_t v) { return v == 0; }));
      std::vector<uint8_t> on_tree(static_cast<size_t>(grid.cell_count()), 0);
      int not_covered = 0;
      for (const CellIndex start : starts) {
        absl::StatusOr<GridPath> expected = map.DescendFrom(grid, start);
        absl::StatusOr<GridPath> from_tree = tree.DescendFrom(grid, start);
        if (!expected.ok()) {  // blocked or unreachable
          ++not_covered;
          EXPECT_TRUE(grid.IsBlocked(start) || std::isinf(field->Value(start)));
          EXPECT_THAT(from_tree, StatusIs(absl::StatusCode::kNotFound, HasSubstr("not connected")));
          continue;
        }
        ASSERT_OK(from_tree);
        ASSERT_EQ(from_tree->cells, expected->cells) << "start " << start;
        ASSERT_OK_AND_ASSIGN(const GridPath direct, DescendPath(grid, *field, start));
        ASSERT_EQ(from_tree->cells, direct.cells) << "start " << start;
        EXPECT_EQ(from_tree->length_m, direct.length_m);
        for (const CellIndex c : expected->cells) on_tree[static_cast<size_t>(c)] = 1;
      }
      EXPECT_EQ(tree.tree_cells(), std::count(on_tree.begin(), on_tree.end(), 1));
      EXPECT_TRUE(field != &complete || not_covered > 0);
      ASSERT_OK_AND_ASSIGN(const GridPath at_source, tree.DescendFrom(grid, source));
      EXPECT_EQ(at_source.cells, std::vector<CellIndex>{source});
    }
  }
}

// Build reports the first start, in cell order, that is outside the map or
// not frozen, whatever the others and wherever it lies among them, and leaves
// the scratch all zeros.
TEST(DescentTreeTest, TheFirstBadStartInOrderDecidesTheError) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(150, 110, 0.1, 2, 0.25, 6);
  CellIndex source = grid.Index(75, 55);
  while (grid.IsBlocked(source)) ++source;
  const FastMarcher complete = Solved(grid, source);
  ASSERT_OK_AND_ASSIGN(FastMarcher partial, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
  ASSERT_OK(partial.EnsureFrozen({grid.Index(20, 55)}));
  std::vector<CellIndex> frozen;
  std::vector<CellIndex> not_frozen;  // ascending
  for (CellIndex c = 0; c < grid.cell_count(); c += 37)
    (partial.IsFrozen(c) ? frozen : not_frozen).push_back(c);
  ASSERT_GT(frozen.size(), 100u);
  ASSERT_GT(not_frozen.size(), 100u);
  const CellIndex middle = not_frozen[not_frozen.size() / 2];  // frozen starts before and after it
  const CellIndex later = not_frozen.back();
  const CellIndex beyond = grid.cell_count() + 3;
  const auto message_of = [&](CellIndex c) {
    return absl::StrCat("start cell (", c % grid.width(), ", ", c / grid.width(), ") is not frozen yet");
  };
  std::vector<int32_t> scratch(static_cast<size_t>(grid.cell_count()), 0);
  const auto build = [&](std::vector<CellIndex> extra) {
    std::vector<CellIndex> starts = frozen;
    starts.insert(starts.end(), extra.begin(), extra.end());
    std::reverse(starts.begin(), starts.end());
    absl::StatusOr<DescentTree> tree = DescentTree::Build(partial, starts, &scratch);
    EXPECT_TRUE(std::all_of(scratch.begin(), scratch.end(), [](int32_t v) { return v == 0; }));
    return tree.status();
  };
  EXPECT_THAT(build({later, middle}), StatusIs(absl::StatusCode::kFailedPrecondition, message_of(middle)));
  EXPECT_THAT(build({beyond, later}), StatusIs(absl::StatusCode::kFailedPrecondition, message_of(later)));
  EXPECT_THAT(build({beyond}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       absl::StrCat("start cell index ", beyond, " is outside the 150 x 110 map")));
  EXPECT_THAT(build({middle, -4}), StatusIs(absl::StatusCode::kInvalidArgument,
                                            "start cell index -4 is outside the 150 x 110 map"));
  EXPECT_OK(build({}));
  // The complete field: the same starts are all frozen.
  ASSERT_OK(DescentTree::Build(complete, not_frozen, &scratch));
  EXPECT_TRUE(std::all_of(scratch.begin(), scratch.end(), [](int32_t v) { return v == 0; }));
}

TEST(PathDescentTest, NoCornerCuttingPastADiagonalGap) {
  // Two blocked cells touching at a corner: the descent may not squeeze between them.
  const OccupancyGrid grid = testing::MakeGrid(20, 20, 0.2, [](int x, int y) {
    return (x == 10 && y <= 9) || (x == 11 && y >= 10 && y <= 18);
  });
  const CellIndex source = grid.Index(5, 5);
  const FastMarcher m = Solved(grid, source);
  for (int y = 0; y < 20; ++y) {
    const CellIndex start = grid.Index(15, y);
    ASSERT_OK_AND_ASSIGN(const GridPath path, DescendPath(grid, m, start));
    EXPECT_TRUE(ObeysPathRule(grid, path, start, source));
  }
}

TEST(PathDescentTest, ErrorCodes) {
  const OccupancyGrid grid = testing::MakeGrid(30, 10, 0.2, [](int x, int) { return x == 15; });
  const CellIndex source = grid.Index(2, 2);
  const FastMarcher m = Solved(grid, source);
  EXPECT_THAT(DescendPath(grid, m, grid.Index(20, 5)), StatusIs(absl::StatusCode::kNotFound, HasSubstr("(20, 5)")));
  EXPECT_THAT(DescendPath(grid, m, grid.Index(15, 5)), StatusIs(absl::StatusCode::kNotFound, HasSubstr("blocked")));
  EXPECT_THAT(DescendPath(grid, m, -1), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  EXPECT_THAT(DescendPath(grid, m, 300), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  const OccupancyGrid other = testing::EmptyGrid(10, 10, 0.2);
  EXPECT_THAT(DescendPath(other, m, 0), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("the field is 30 x 10")));
  // A partial field: the start must be frozen first.
  ASSERT_OK_AND_ASSIGN(FastMarcher partial, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
  ASSERT_OK(partial.EnsureFrozen({grid.Index(3, 2)}));
  EXPECT_THAT(DescendPath(grid, partial, grid.Index(13, 8)),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("not frozen")));
  ASSERT_OK(partial.EnsureFrozen({grid.Index(13, 8)}));
  ASSERT_OK_AND_ASSIGN(const GridPath p1, DescendPath(grid, partial, grid.Index(13, 8)));
  ASSERT_OK_AND_ASSIGN(const GridPath p2, DescendPath(grid, m, grid.Index(13, 8)));
  EXPECT_EQ(p1.cells, p2.cells);
}

}  // namespace
}  // namespace relayplan
