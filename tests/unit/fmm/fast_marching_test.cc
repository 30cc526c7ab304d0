#include "core/fmm/fast_marching.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "core/fmm/obstacle_distance.h"
#include "core/grid/scenarios.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/random_maps.h"
#include "tests/unit/fmm/fmm_test_maps.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

double Euclid(const OccupancyGrid& g, CellIndex a, CellIndex b) {
  return Distance(g.CellCentre(a), g.CellCentre(b));
}

// Checks the stated bound of the header against the double-precision reference.
void ExpectMatchesReference(absl::Span<const float> values, absl::Span<const double> reference) {
  ASSERT_EQ(values.size(), reference.size());
  double worst = 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::isinf(reference[i])) {
      ASSERT_TRUE(std::isinf(values[i])) << "cell " << i;
      continue;
    }
    ASSERT_TRUE(std::isfinite(values[i])) << "cell " << i;
    const double diff = std::abs(values[i] - reference[i]);
    worst = std::max(worst, diff / (reference[i] + 1e-3));
    ASSERT_LE(diff, kFastMarchingRelativeErrorBound * reference[i] + kFastMarchingAbsoluteErrorBound)
        << "cell " << i << ": " << values[i] << " vs " << reference[i];
  }
  ::testing::Test::RecordProperty("worst_relative_difference", std::to_string(worst));
}

TEST(FastMarchingTest, EmptyGridWithinFirstOrderBoundOfEuclidean) {
  double worst = 0.0;
  for (const int size : {161, 601}) {
  const OccupancyGrid grid = testing::EmptyGrid(size, size * 3 / 4, 0.2);
  const CellIndex source = grid.Index(size / 2 - 10, size / 3);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {source}));
  for (CellIndex i = 0; i < grid.cell_count(); ++i) {
    const double d = Euclid(grid, source, i);
    const double r = grid.resolution();
    const double bound = kFirstOrderErrorCoefficient * r * (1.0 + std::log(1.0 + d / r));
    ASSERT_GE(t[i], d - 1e-4) << "cell " << i;
    ASSERT_LE(t[i] - d, bound) << "cell " << i << " at " << d << " m";
    worst = std::max(worst, (t[i] - d) / (r * (1.0 + std::log(1.0 + d / r))));
  }
  }
  ::testing::Test::RecordProperty("worst_first_order_coefficient", std::to_string(worst));
}

TEST(FastMarchingTest, AxisDistancesAreExact) {
  const OccupancyGrid grid = testing::EmptyGrid(50, 40, 0.25);
  const CellIndex source = grid.Index(10, 20);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {source}));
  for (int x = 0; x < 50; ++x) EXPECT_NEAR(t[grid.Index(x, 20)], 0.25 * std::abs(x - 10), 1e-5);
  for (int y = 0; y < 40; ++y) EXPECT_NEAR(t[grid.Index(10, y)], 0.25 * std::abs(y - 20), 1e-5);
  EXPECT_EQ(t[source], 0.0f);
}

TEST(FastMarchingTest, MatchesHeapReferenceOnRandomMaps) {
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    const OccupancyGrid grid = testing::RandomObstacleGrid(90 + seed * 7, 70 + seed * 5, 0.05 * seed, seed);
    CellIndex source = (grid.cell_count() / 2 + static_cast<CellIndex>(seed) * 97) % grid.cell_count();
    while (grid.IsBlocked(source)) source = (source + 1) % grid.cell_count();
    ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {source}));
    ASSERT_OK_AND_ASSIGN(const std::vector<double> ref, ReferenceFastMarching(grid, {source}));
    ExpectMatchesReference(t, ref);
  }
}

// The uniform speed's four-at-a-time neighbour updates against the scalar
// ones they replace: the same values bit for bit and the same pops, on
// random maps (tests/testing/random_maps.h, several sources, partial marches
// resumed), an obstacle-heavy grid and the default map.
void ExpectVectorUpdatesEqualScalar(const OccupancyGrid& grid, std::vector<CellIndex> sources) {
  const auto domain = SpeedGrid::Uniform(grid);
  ASSERT_OK_AND_ASSIGN(FastMarcher scalar, FastMarcher::Create(domain, sources));
  ASSERT_OK(fmm_internal::CompleteWithScalarUpdates(scalar));
  ASSERT_OK_AND_ASSIGN(FastMarcher vector, FastMarcher::Create(domain, sources));
  // Partly, then to the end: also exercises the window's growth.
  CellIndex target = grid.cell_count() - 1;
  while (target > 0 && grid.IsBlocked(target)) --target;
  ASSERT_OK(vector.EnsureAnyFrozen({target, sources[0]}));
  ASSERT_OK(vector.EnsureFrozen({target}));
  ASSERT_OK(vector.Complete());
  const std::vector<float> a = scalar.FrozenValues();
  const std::vector<float> b = vector.FrozenValues();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::bit_cast<uint32_t>(a[i]), std::bit_cast<uint32_t>(b[i])) << "cell " << i;
  }
  EXPECT_EQ(scalar.pops(), vector.pops());
}

TEST(FastMarchingTest, VectorUpdatesEqualScalarUpdatesBitForBit) {
  std::mt19937 rng(16);
  for (int round = 0; round < 40; ++round) {
    const OccupancyGrid grid = *OccupancyGrid::Create(testing::RandomBlockMap(rng, 1 + round * 2));
    std::vector<CellIndex> sources;
    for (int k = 0; k < 1 + round % 3; ++k) {
      CellIndex s = static_cast<CellIndex>(rng() % grid.cell_count());
      while (grid.IsBlocked(s)) s = (s + 1) % grid.cell_count();
      sources.push_back(s);
    }
    ExpectVectorUpdatesEqualScalar(grid, sources);
  }
  const OccupancyGrid dense = testing::RandomObstacleGrid(400, 300, 0.05, 5, 0.35, 9);
  CellIndex s = dense.Index(200, 150);
  while (dense.IsBlocked(s)) ++s;
  ExpectVectorUpdatesEqualScalar(dense, {s});
  const OccupancyGrid& office = DefaultMap();
  ExpectVectorUpdatesEqualScalar(office, {office.Index(*office.WorldToCell(*DefaultBaseStation("centre")))});
}

TEST(FastMarchingTest, MatchesHeapReferenceOnOfficeMapAndLargeRandomMap) {
  for (const OccupancyGrid& grid : {testing::OfficeGrid(), testing::RandomObstacleGrid(600, 500, 0.05, 7, 0.2, 20)}) {
    CellIndex source = grid.Index(grid.width() / 2, grid.height() / 2);
    while (grid.IsBlocked(source)) ++source;
    ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {source}));
    ASSERT_OK_AND_ASSIGN(const std::vector<double> ref, ReferenceFastMarching(grid, {source}));
    ExpectMatchesReference(t, ref);
  }
}

TEST(FastMarchingTest, MatchesHeapReferenceOnTheDefaultMap) {
  const OccupancyGrid& grid = DefaultMap();
  for (const char* name : {"centre", "extreme"}) {
    ASSERT_OK_AND_ASSIGN(const Point2 bs, DefaultBaseStation(name));
    const CellIndex source = grid.Index(*grid.WorldToCell(bs));
    ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {source}));
    ASSERT_OK_AND_ASSIGN(const std::vector<double> ref, ReferenceFastMarching(grid, {source}));
    ExpectMatchesReference(t, ref);
    ASSERT_OK_AND_ASSIGN(const std::vector<float> speed, ClearanceSpeed(grid));
    ASSERT_OK_AND_ASSIGN(auto domain, SpeedGrid::WithSpeed(grid, speed));
    ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(domain, {source}));
    ASSERT_OK(m.Complete());
    ASSERT_OK_AND_ASSIGN(const std::vector<double> clearance_ref, ReferenceFastMarching(grid, {source}, speed));
    ExpectMatchesReference(m.FrozenValues(), clearance_ref);
  }
}

TEST(FastMarchingTest, ClearanceSpeedMatchesHeapReference) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const OccupancyGrid grid = seed == 1 ? testing::OfficeGrid() : testing::RandomObstacleGrid(120, 90, 0.2, seed);
    ASSERT_OK_AND_ASSIGN(const std::vector<float> speed, ClearanceSpeed(grid, seed == 3 ? 1.0 : 1e9));
    CellIndex source = grid.Index(grid.width() / 3, grid.height() / 2);
    while (grid.IsBlocked(source)) ++source;
    ASSERT_OK_AND_ASSIGN(auto domain, SpeedGrid::WithSpeed(grid, speed));
    ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(domain, {source}));
    ASSERT_OK(m.Complete());
    ASSERT_OK_AND_ASSIGN(const std::vector<double> ref, ReferenceFastMarching(grid, {source}, speed));
    ExpectMatchesReference(m.FrozenValues(), ref);
  }
}

TEST(FastMarchingTest, UniformSpeedTwoHalvesDistances) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(80, 60, 0.2, 3);
  CellIndex source = 1234;
  while (grid.IsBlocked(source)) ++source;
  const std::vector<float> two(static_cast<size_t>(grid.cell_count()), 2.0f);
  ASSERT_OK_AND_ASSIGN(auto domain, SpeedGrid::WithSpeed(grid, two));
  ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(domain, {source}));
  ASSERT_OK(m.Complete());
  ASSERT_OK_AND_ASSIGN(const std::vector<float> unit, SolveFastMarching(grid, {source}));
  for (CellIndex i = 0; i < grid.cell_count(); ++i) {
    if (std::isinf(unit[i])) {
      EXPECT_TRUE(std::isinf(m.Value(i)));
    } else {
      EXPECT_NEAR(m.Value(i), unit[i] / 2, 1e-5 * (1 + unit[i]));
    }
  }
}

// Dijkstra on the 4- or 8-neighbour graph of free cells (8: no corner cutting).
std::vector<double> Dijkstra(const OccupancyGrid& grid, CellIndex source, bool eight) {
  std::vector<double> d(static_cast<size_t>(grid.cell_count()), std::numeric_limits<double>::infinity());
  using E = std::pair<double, CellIndex>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> q;
  d[source] = 0;
  q.push({0, source});
  while (!q.empty()) {
    auto [v, c] = q.top();
    q.pop();
    if (v != d[c]) continue;
    const Cell cc = grid.CellOf(c);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0)) continue;
        const int nx = cc.x + dx, ny = cc.y + dy;
        if (!grid.InBounds(nx, ny) || grid.IsBlocked(nx, ny)) continue;
        if (dx != 0 && dy != 0 && (grid.IsBlocked(cc.x + dx, cc.y) || grid.IsBlocked(cc.x, cc.y + dy))) continue;
        const double nd = v + grid.resolution() * std::hypot(dx, dy);
        const CellIndex n = grid.Index(nx, ny);
        if (nd < d[n]) {
          d[n] = nd;
          q.push({nd, n});
        }
      }
    }
  }
  return d;
}

TEST(FastMarchingTest, ObstaclesRespectedBetweenBruteForceBounds) {
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    const OccupancyGrid grid = testing::RandomObstacleGrid(100, 80, 0.1, seed + 40, 0.25, 8);
    CellIndex source = 4000;
    while (grid.IsBlocked(source)) ++source;
    ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {source}));
    const std::vector<double> d4 = Dijkstra(grid, source, false);
    const std::vector<double> d8 = Dijkstra(grid, source, true);
    for (CellIndex i = 0; i < grid.cell_count(); ++i) {
      if (std::isinf(d4[i])) {
        ASSERT_TRUE(std::isinf(t[i]));
        continue;
      }
      // Never shorter than the free-space straight line, never longer than
      // the 4-connected path, and no shortcut through walls: not below the
      // 8-connected path shrunk by its worst-case detour factor (1.0824).
      ASSERT_GE(t[i], Euclid(grid, source, i) - 1e-4) << i;
      ASSERT_LE(t[i], d4[i] + 1e-4) << i;
      ASSERT_GE(t[i], d8[i] / 1.0824 - 1e-4) << i;
    }
  }
}

TEST(FastMarchingTest, WallForcesTheDetour) {
  // A vertical wall at x = 20 from the bottom up to y = 30; the gap is above.
  const OccupancyGrid grid = testing::MakeGrid(41, 50, 0.2, [](int x, int y) { return x == 20 && y <= 30; });
  const CellIndex source = grid.Index(10, 10);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {source}));
  const Point2 s = grid.CellCentre(source);
  for (int y = 0; y < 30; ++y) {
    const CellIndex target = grid.Index(30, y);
    const Point2 p = grid.CellCentre(target);
    // Any path crosses x = 20 through a free cell, i.e. at y >= 31.
    double lower = std::numeric_limits<double>::infinity();
    for (int gy = 31; gy < 50; ++gy) {
      const Point2 g = grid.CellCentre(grid.Index(20, gy));
      lower = std::min(lower, Distance(s, g) + Distance(g, p));
    }
    EXPECT_GE(t[target], lower - 0.5 * grid.resolution()) << "y " << y;
    EXPECT_GT(t[target], Distance(s, p) + 1.0);
  }
}

TEST(FastMarchingTest, UnreachableAndBlockedCellsAreInfinite) {
  // A closed box around (30..39, 10..19) and a blocked wall cell.
  const OccupancyGrid grid = testing::MakeGrid(50, 30, 0.2, [](int x, int y) {
    return ((x == 29 || x == 40) && y >= 9 && y <= 20) || ((y == 9 || y == 20) && x >= 29 && x <= 40);
  });
  ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {grid.Index(5, 5)}));
  EXPECT_TRUE(std::isinf(t[grid.Index(35, 15)]));
  EXPECT_TRUE(std::isinf(t[grid.Index(29, 12)]));
  EXPECT_TRUE(std::isfinite(t[grid.Index(45, 25)]));
  // From inside, the outside is unreachable.
  ASSERT_OK_AND_ASSIGN(const std::vector<float> inside, SolveFastMarching(grid, {grid.Index(35, 15)}));
  EXPECT_TRUE(std::isinf(inside[grid.Index(5, 5)]));
  EXPECT_TRUE(std::isfinite(inside[grid.Index(30, 10)]));
}

TEST(FastMarchingTest, EarlyStopThenResumeEqualsFullSolveExactly) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(300, 400, 0.05, 11, 0.2, 12);
  CellIndex source = grid.Index(150, 200);
  while (grid.IsBlocked(source)) ++source;
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {source}));
  ASSERT_OK_AND_ASSIGN(const std::vector<double> ref, ReferenceFastMarching(grid, {source}));

  ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
  const int full_rows = grid.height() + 2;
  std::vector<CellIndex> targets;
  for (int k = 1; k <= 4; ++k) {
    CellIndex t = grid.Index(150 + 8 * k, 200 - 6 * k);
    while (grid.IsBlocked(t)) ++t;
    targets.push_back(t);
  }
  ASSERT_OK(m.EnsureFrozen(targets));
  EXPECT_FALSE(m.complete());
  EXPECT_LT(m.allocated_rows(), full_rows);
  for (const CellIndex t : targets) {
    ASSERT_TRUE(m.IsFrozen(t));
    EXPECT_EQ(m.Value(t), full[t]);
  }
  // Every frozen cell already has its final value.
  const std::vector<float> partial = m.FrozenValues();
  int64_t frozen = 0;
  for (CellIndex i = 0; i < grid.cell_count(); ++i) {
    if (std::isfinite(partial[i])) {
      ++frozen;
      ASSERT_EQ(partial[i], full[i]);
      ASSERT_LT(partial[i], m.frozen_below() + 1e-3f);
    }
  }
  EXPECT_GT(frozen, 0);
  EXPECT_LT(frozen, grid.free_cells());
  const int64_t partial_bytes = m.bytes_held();

  // Interrupted by a cancellation, then further, then to the end.
  std::atomic<int> calls{0};
  const StopCondition cancel_soon(StopCondition::Clock::time_point::max(), [&] { return ++calls > 3; });
  EXPECT_THAT(m.Complete(cancel_soon), StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancelled")));
  EXPECT_FALSE(m.complete());
  CellIndex far = grid.Index(290, 390);
  while (grid.IsBlocked(far)) --far;
  ASSERT_OK(m.EnsureFrozen({far}));
  EXPECT_EQ(m.Value(far), full[far]);
  ASSERT_OK(m.Complete());
  EXPECT_TRUE(m.complete());
  EXPECT_EQ(m.FrozenValues(), full);
  EXPECT_GT(m.bytes_held(), partial_bytes / 4);
  ExpectMatchesReference(m.FrozenValues(), ref);
  // Stopping, growing the window around the front and resuming leave the
  // pops as they were: the same pops as one march over the whole window.
  ASSERT_OK_AND_ASSIGN(FastMarcher straight, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
  ASSERT_OK(straight.Complete());
  EXPECT_EQ(m.pops(), straight.pops());
}

TEST(FastMarchingTest, EnsureAnyFrozenKnowsTheNearestTargetsAndMarchesLess) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(300, 400, 0.05, 11, 0.2, 12);
  CellIndex source = grid.Index(150, 200);
  while (grid.IsBlocked(source)) ++source;
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {source}));
  std::mt19937 rng(5);
  std::uniform_int_distribution<CellIndex> any_cell(0, grid.cell_count() - 1);
  for (int round = 0; round < 20; ++round) {
    std::vector<CellIndex> targets;
    while (targets.size() < 12) {
      const CellIndex t = any_cell(rng);
      if (!grid.IsBlocked(t) && std::isfinite(full[t])) targets.push_back(t);
    }
    // Two targets at the same final value: both must come out frozen.
    targets.push_back(targets[round % targets.size()]);
    float nearest = kInfiniteDistance;
    for (const CellIndex t : targets) nearest = std::min(nearest, full[t]);
    ASSERT_OK_AND_ASSIGN(FastMarcher any, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
    ASSERT_OK(any.EnsureAnyFrozen(targets));
    ASSERT_OK_AND_ASSIGN(FastMarcher all, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
    ASSERT_OK(all.EnsureFrozen(targets));
    EXPECT_LE(any.pops(), all.pops());
    for (const CellIndex t : targets) {
      if (full[t] == nearest) {
        ASSERT_TRUE(any.IsFrozen(t)) << "a nearest target is not frozen";
        EXPECT_EQ(any.Value(t), full[t]);
      } else if (!any.IsFrozen(t)) {
        EXPECT_GT(full[t], nearest);
      } else {
        EXPECT_EQ(any.Value(t), full[t]);
      }
    }
  }
  // Resuming to the end after an any-stop gives the full solve exactly.
  ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(SpeedGrid::Uniform(grid), {source}));
  ASSERT_OK(m.EnsureAnyFrozen({grid.Index(10, 10), source}));
  EXPECT_LT(m.pops(), 200);  // the source freezes with the first bucket
  ASSERT_OK(m.Complete());
  EXPECT_EQ(m.FrozenValues(), full);
  EXPECT_THAT(m.EnsureAnyFrozen({grid.cell_count()}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
}

TEST(FastMarchingTest, UnreachableTargetCompletesTheField) {
  const OccupancyGrid grid = testing::MakeGrid(30, 30, 0.2, [](int x, int) { return x == 15; });
  ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(SpeedGrid::Uniform(grid), {grid.Index(2, 2)}));
  ASSERT_OK(m.EnsureFrozen({grid.Index(25, 25)}));
  EXPECT_TRUE(m.complete());
  EXPECT_TRUE(std::isinf(m.Value(grid.Index(25, 25))));
  // A blocked target is frozen (infinite) at once.
  ASSERT_OK_AND_ASSIGN(FastMarcher m2, FastMarcher::Create(SpeedGrid::Uniform(grid), {grid.Index(2, 2)}));
  ASSERT_OK(m2.EnsureFrozen({grid.Index(15, 3)}));
  EXPECT_FALSE(m2.complete());
}

TEST(FastMarchingTest, DeadlineInThePastStopsWithDeadlineExceeded) {
  const OccupancyGrid grid = testing::EmptyGrid(200, 200, 0.1);
  ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(SpeedGrid::Uniform(grid), {grid.Index(100, 100)}));
  const StopCondition past(StopCondition::Clock::now() - std::chrono::seconds(1));
  EXPECT_THAT(m.Complete(past), StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("time budget")));
  EXPECT_GE(m.pops(), 4096);
  ASSERT_OK(m.Complete());
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {grid.Index(100, 100)}));
  EXPECT_EQ(m.FrozenValues(), full);
}

TEST(FastMarchingTest, SeveralSourcesTakeTheNearest) {
  const OccupancyGrid grid = testing::EmptyGrid(60, 10, 0.5);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> t, SolveFastMarching(grid, {grid.Index(0, 5), grid.Index(59, 5)}));
  EXPECT_NEAR(t[grid.Index(10, 5)], 5.0, 1e-5);
  EXPECT_NEAR(t[grid.Index(50, 5)], 4.5, 1e-5);
}

TEST(FastMarchingTest, RejectsBadInput) {
  const OccupancyGrid grid = testing::MakeGrid(10, 10, 0.2, [](int x, int y) { return x == 3 && y == 3; });
  EXPECT_THAT(SolveFastMarching(grid, {}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("source")));
  EXPECT_THAT(SolveFastMarching(grid, {grid.Index(3, 3)}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("(3, 3) is blocked")));
  EXPECT_THAT(SolveFastMarching(grid, {100}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  EXPECT_THAT(SolveFastMarching(grid, {-1}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  EXPECT_THAT(SpeedGrid::WithSpeed(grid, std::vector<float>(5, 1.0f)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed field has 5 values")));
  std::vector<float> bad(100, 1.0f);
  bad[7] = -1.0f;
  EXPECT_THAT(SpeedGrid::WithSpeed(grid, bad), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed[7]")));
  EXPECT_THAT(ReferenceFastMarching(grid, {grid.Index(3, 3)}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("blocked")));
  ASSERT_OK_AND_ASSIGN(FastMarcher m, FastMarcher::Create(SpeedGrid::Uniform(grid), {0}));
  EXPECT_THAT(m.EnsureFrozen({100}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("target cell")));
  // A zero speed makes a free cell impassable.
  std::vector<float> speed(100, 1.0f);
  speed[grid.Index(5, 5)] = 0.0f;
  ASSERT_OK_AND_ASSIGN(auto domain, SpeedGrid::WithSpeed(grid, speed));
  EXPECT_THAT(FastMarcher::Create(domain, {grid.Index(5, 5)}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed 0")));
  EXPECT_THAT(FastMarcher::Create(nullptr, {0}), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("domain")));
}

}  // namespace
}  // namespace relayplan
