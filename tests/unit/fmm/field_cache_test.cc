#include "core/fmm/field_cache.h"

#include <atomic>
#include <cmath>
#include <numeric>
#include <thread>
#include <vector>

#include "core/fmm/fast_marching.h"
#include "core/fmm/obstacle_distance.h"
#include "core/grid/scenarios.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/unit/fmm/fmm_test_maps.h"

namespace relayplan {
namespace {

using ::relayplan::testing::ObeysPathRule;
using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

CellIndex FreeNear(const OccupancyGrid& grid, int x, int y) {
  CellIndex c = grid.Index(x, y);
  while (grid.IsBlocked(c)) c = (c + 1) % grid.cell_count();
  return c;
}

// The uniform field of `grid` from the free cell near (x, y), from `cache`,
// and the bytes the cache holds besides it (the domain).
struct CachedField {
  std::shared_ptr<Field> field;
  int64_t domain_bytes = 0;
};
absl::StatusOr<CachedField> UniformFieldNear(FieldCache& cache, const OccupancyGrid& grid, int x, int y) {
  absl::StatusOr<std::shared_ptr<Field>> field = cache.GetField(grid, FreeNear(grid, x, y), SpeedKind::kUniform);
  if (!field.ok()) return field.status();
  return CachedField{*field, cache.stats().bytes - (*field)->bytes_held()};
}

TEST(FieldCacheTest, SameKeyGivesTheSameFieldAndCountsHits) {
  const OccupancyGrid grid = testing::OfficeGrid();
  FieldCache cache;
  const CellIndex s = FreeNear(grid, 75, 50);
  ASSERT_OK_AND_ASSIGN(auto a, cache.GetField(grid, s, SpeedKind::kUniform));
  ASSERT_OK_AND_ASSIGN(auto b, cache.GetField(grid, s, SpeedKind::kUniform));
  ASSERT_OK_AND_ASSIGN(auto c, cache.GetField(grid, s, SpeedKind::kClearance));
  ASSERT_OK_AND_ASSIGN(auto d, cache.GetField(grid.WithBlockingRule(BlockingRule::kUnknownIsFree), s,
                                              SpeedKind::kUniform));
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  EXPECT_NE(a.get(), d.get());
  EXPECT_EQ(a->key().source, s);
  EXPECT_EQ(a->key().map_digest, grid.digest());
  const FieldCacheStats stats = cache.stats();
  EXPECT_EQ(stats.misses, 3);
  EXPECT_EQ(stats.hits, 1);
  EXPECT_EQ(stats.domain_misses, 3);  // uniform, clearance, uniform of the other rule
  EXPECT_GT(stats.bytes, 0);
  EXPECT_EQ(stats.entries, 6);
}

TEST(FieldCacheTest, FieldValuesEqualTheSolver) {
  const OccupancyGrid grid = testing::OfficeGrid();
  FieldCache cache;
  const CellIndex s = FreeNear(grid, 20, 50);
  ASSERT_OK_AND_ASSIGN(auto field, cache.GetField(grid, s, SpeedKind::kUniform));
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {s}));
  // Partial reads first, in a scattered order, then the whole field.
  for (CellIndex i = 0; i < grid.cell_count(); i += 101) {
    ASSERT_OK_AND_ASSIGN(const float v, field->Distance(i));
    ASSERT_EQ(v, full[i]) << i;
  }
  ASSERT_OK_AND_ASSIGN(const std::vector<float> values, field->Values());
  EXPECT_TRUE(field->complete());
  EXPECT_EQ(values, full);
  EXPECT_EQ(field->CompleteDistance(s), 0.0f);
  EXPECT_THAT(field->Distance(-3), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
}

TEST(FieldCacheTest, FrozenDistanceNeverMarches) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(200, 200, 0.1, 8, 0.2, 8);
  const CellIndex s = FreeNear(grid, 100, 100);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {s}));
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(auto field, cache.GetField(grid, s, SpeedKind::kUniform));
  const CellIndex near = FreeNear(grid, 103, 100);
  const CellIndex far = FreeNear(grid, 190, 190);
  EXPECT_FALSE(field->FrozenDistance(far).has_value());
  ASSERT_OK(field->EnsureFrozen({near}));
  ASSERT_TRUE(field->FrozenDistance(near).has_value());
  EXPECT_EQ(*field->FrozenDistance(near), full[near]);
  EXPECT_FALSE(field->FrozenDistance(far).has_value());
  EXPECT_FALSE(field->FrozenDistance(-1).has_value());
  EXPECT_FALSE(field->complete());
  ASSERT_OK(field->Complete());
  EXPECT_EQ(*field->FrozenDistance(far), full[far]);
}

TEST(FieldCacheTest, EightThreadsSameKeyComputeOnce) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(400, 300, 0.05, 5, 0.2, 10);
  const CellIndex s = FreeNear(grid, 200, 150);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {s}));
  FieldCache cache;
  std::vector<std::shared_ptr<Field>> got(8);
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k) {
    threads.emplace_back([&, k] {
      ++ready;
      while (ready.load() < 8) std::this_thread::yield();
      absl::StatusOr<std::shared_ptr<Field>> f = cache.GetCompleteField(grid, s, SpeedKind::kUniform);
      if (f.ok()) got[k] = *f;
    });
  }
  for (auto& t : threads) t.join();
  for (int k = 0; k < 8; ++k) {
    ASSERT_NE(got[k], nullptr);
    EXPECT_EQ(got[k].get(), got[0].get());
  }
  const FieldCacheStats stats = cache.stats();
  EXPECT_EQ(stats.misses, 1);
  EXPECT_EQ(stats.hits, 7);
  EXPECT_EQ(stats.domain_misses, 1);
  EXPECT_EQ(got[0]->marches(), 1);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> values, got[0]->Values());
  EXPECT_EQ(values, full);
}

TEST(FieldCacheTest, ConcurrentPartialReadsMatchTheFullSolve) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(300, 300, 0.05, 9, 0.2, 10);
  const CellIndex s = FreeNear(grid, 150, 150);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {s}));
  FieldCache cache;
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 6; ++k) {
    threads.emplace_back([&, k] {
      absl::StatusOr<std::shared_ptr<Field>> f = cache.GetField(grid, s, SpeedKind::kUniform);
      if (!f.ok()) {
        ++mismatches;
        return;
      }
      for (CellIndex i = k * 13; i < grid.cell_count(); i += 97 + 31 * k) {
        absl::StatusOr<float> v = (*f)->Distance(i);
        if (!v.ok() || *v != full[i]) ++mismatches;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST(FieldCacheTest, PartialFieldsCountOnlyWhatTheyHoldAndGrowthIsAccounted) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(500, 800, 0.05, 3, 0.2, 10);
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(const CachedField cached, UniformFieldNear(cache, grid, 250, 400));
  const std::shared_ptr<Field>& field = cached.field;
  const int64_t domain_bytes = cached.domain_bytes;
  ASSERT_OK(field->EnsureFrozen({FreeNear(grid, 260, 405)}));
  const int64_t small = field->bytes_held();
  EXPECT_EQ(cache.stats().bytes, domain_bytes + small);
  ASSERT_OK(field->EnsureFrozen({FreeNear(grid, 250, 700)}));
  const int64_t medium = field->bytes_held();
  EXPECT_GT(medium, small);
  EXPECT_EQ(cache.stats().bytes, domain_bytes + medium);
  ASSERT_OK(field->Complete());
  const int64_t complete = field->bytes_held();
  EXPECT_GE(complete, int64_t{grid.cell_count()} * 4);
  EXPECT_LT(small, complete / 4);
  EXPECT_EQ(cache.stats().bytes, domain_bytes + complete);
}

TEST(FieldCacheTest, DescentMapIsBuiltOncePerMarchStateAndCounted) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(300, 400, 0.05, 3, 0.2, 11);
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(const CachedField cached, UniformFieldNear(cache, grid, 150, 200));
  const std::shared_ptr<Field>& field = cached.field;
  const int64_t domain_bytes = cached.domain_bytes;
  const CellIndex near = FreeNear(grid, 160, 205);
  const CellIndex far = FreeNear(grid, 20, 380);
  ASSERT_OK(field->EnsureFrozen({near}));
  const int64_t march_bytes = field->bytes_held();
  const std::shared_ptr<const DescentMap> first = field->MakeDescentMap();
  EXPECT_EQ(field->MakeDescentMap().get(), first.get());
  EXPECT_EQ(field->bytes_held(), march_bytes + first->bytes());
  EXPECT_EQ(cache.stats().bytes, domain_bytes + field->bytes_held());
  EXPECT_THAT(first->DescendFrom(grid, far), StatusIs(absl::StatusCode::kNotFound, ::testing::_));

  ASSERT_OK(field->EnsureFrozen({far}));
  const std::shared_ptr<const DescentMap> second = field->MakeDescentMap();
  EXPECT_NE(second.get(), first.get());
  ASSERT_OK_AND_ASSIGN(const GridPath from_map, second->DescendFrom(grid, far));
  ASSERT_OK_AND_ASSIGN(const GridPath from_field, field->DescendFrom(grid, far));
  EXPECT_EQ(from_map.cells, from_field.cells);
  EXPECT_EQ(cache.stats().bytes, domain_bytes + field->bytes_held());
  ASSERT_OK(field->Complete());
  const std::shared_ptr<const DescentMap> last = field->MakeDescentMap();
  EXPECT_EQ(field->MakeDescentMap().get(), last.get());
}

TEST(FieldCacheTest, LastDescentTreeIsKeptPerMarchStateAndStartsAndCounted) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(300, 400, 0.05, 3, 0.2, 11);
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(const CachedField cached, UniformFieldNear(cache, grid, 150, 200));
  Field* const field = cached.field.get();
  const std::vector<CellIndex> starts{FreeNear(grid, 160, 205), FreeNear(grid, 140, 190), FreeNear(grid, 150, 230)};
  const std::vector<CellIndex> fewer{starts[0], starts[2]};
  ASSERT_OK(field->EnsureFrozen(starts));
  const int64_t march_bytes = field->bytes_held();
  ASSERT_OK_AND_ASSIGN(const DescentTree first, field->MakeDescentTree(starts));
  const int64_t kept = field->bytes_held() - march_bytes;
  EXPECT_EQ(cache.stats().bytes, cached.domain_bytes + field->bytes_held());
  ASSERT_OK_AND_ASSIGN(const DescentTree again, field->MakeDescentTree(starts));  // a copy of the kept one
  EXPECT_EQ(kept, again.bytes() + static_cast<int64_t>(starts.size() * sizeof(CellIndex)));
  EXPECT_EQ(field->bytes_held(), march_bytes + kept);
  ASSERT_OK_AND_ASSIGN(const DescentTree other, field->MakeDescentTree(fewer));  // other starts: built
  for (const DescentTree* tree : {&first, &again, &other}) {
    for (const CellIndex start : fewer) {
      ASSERT_OK_AND_ASSIGN(const GridPath from_tree, tree->DescendFrom(grid, start));
      ASSERT_OK_AND_ASSIGN(const GridPath from_field, field->DescendFrom(grid, start));
      EXPECT_EQ(from_tree.cells, from_field.cells);
    }
  }
  EXPECT_EQ(again.tree_cells(), first.tree_cells());
  EXPECT_LT(other.tree_cells(), first.tree_cells());
  // The march advances: the kept tree is dropped.
  ASSERT_OK(field->EnsureFrozen({FreeNear(grid, 20, 380)}));
  EXPECT_EQ(cache.stats().bytes, cached.domain_bytes + field->bytes_held());
  const int64_t advanced = field->bytes_held();
  ASSERT_OK_AND_ASSIGN(const DescentTree after, field->MakeDescentTree(starts));
  EXPECT_EQ(after.tree_cells(), first.tree_cells());
  EXPECT_EQ(field->bytes_held(), advanced + kept);
}

// A march stopped on the last entry of a bucket resumes by freezing that
// bucket without a pop: the kept descent map must not survive it.
TEST(FieldCacheTest, DescentMapIsRebuiltWhenABucketFreezesWithoutAPop) {
  constexpr int kWidth = 6000;
  OccupancyMessage message;
  message.width = kWidth;
  message.height = 3;
  message.resolution = 1.0;
  message.data.assign(static_cast<size_t>(kWidth) * 3, 100);
  for (int x = 0; x < kWidth; ++x) message.data[kWidth + x] = 0;  // a corridor one cell wide
  ASSERT_OK_AND_ASSIGN(const OccupancyGrid grid, OccupancyGrid::Create(std::move(message)));
  FieldCache cache;
  ASSERT_OK_AND_ASSIGN(auto field, cache.GetField(grid, grid.Index(0, 1), SpeedKind::kUniform));
  const int64_t domain_bytes = cache.stats().bytes - field->bytes_held();
  const StopCondition expired(StopCondition::Clock::now());
  EXPECT_THAT(field->EnsureFrozen({grid.Index(kWidth - 1, 1)}, expired),
              StatusIs(absl::StatusCode::kDeadlineExceeded, ::testing::_));
  const CellIndex last_popped = grid.Index(4093, 1);  // the stop came at pop 4096
  ASSERT_FALSE(field->FrozenDistance(last_popped).has_value());
  const std::shared_ptr<const DescentMap> before = field->MakeDescentMap();
  ASSERT_OK(field->EnsureFrozen({last_popped}));
  ASSERT_TRUE(field->FrozenDistance(last_popped).has_value());
  const std::shared_ptr<const DescentMap> after = field->MakeDescentMap();
  EXPECT_NE(after.get(), before.get());
  ASSERT_OK_AND_ASSIGN(const GridPath from_map, after->DescendFrom(grid, last_popped));
  ASSERT_OK_AND_ASSIGN(const GridPath from_field, field->DescendFrom(grid, last_popped));
  EXPECT_EQ(from_map.cells, from_field.cells);
  EXPECT_EQ(cache.stats().bytes, domain_bytes + field->bytes_held());
}

TEST(FieldCacheTest, ByteBoundHoldsUnderManyKeys) {
  const OccupancyGrid grid = testing::RandomObstacleGrid(200, 200, 0.1, 4, 0.2, 8);
  const int64_t field_bytes = int64_t{202} * 202 * 4;
  FieldCacheOptions options;
  options.max_bytes = 5 * field_bytes;
  FieldCache cache(options);
  int created = 0;
  for (CellIndex s = 0; s < grid.cell_count() && created < 40; s += 613) {
    if (grid.IsBlocked(s)) continue;
    ++created;
    ASSERT_OK_AND_ASSIGN(auto field, cache.GetField(grid, s, created % 3 == 0 ? SpeedKind::kClearance
                                                                              : SpeedKind::kUniform));
    EXPECT_LE(cache.stats().bytes, options.max_bytes);
    ASSERT_OK(field->EnsureFrozen({FreeNear(grid, 100, 100)}));
    EXPECT_LE(cache.stats().bytes, options.max_bytes);
    ASSERT_OK(field->Complete());
    EXPECT_LE(cache.stats().bytes, options.max_bytes);
  }
  const FieldCacheStats stats = cache.stats();
  EXPECT_EQ(created, 40);
  EXPECT_GT(stats.evictions, 20);
  EXPECT_LE(stats.entries, 7);
}

TEST(FieldCacheTest, EvictsLeastRecentlyUsed) {
  const OccupancyGrid grid = testing::EmptyGrid(100, 100, 0.1);
  FieldCache probe;
  ASSERT_OK_AND_ASSIGN(auto sample, probe.GetCompleteField(grid, 0, SpeedKind::kUniform));
  const int64_t one = sample->bytes_held();
  const int64_t domain = probe.stats().bytes - one;
  FieldCacheOptions options;
  options.max_bytes = domain + 3 * one + one / 2;  // room for three complete fields
  FieldCache cache(options);
  const auto complete = [&](CellIndex s) {
    absl::StatusOr<std::shared_ptr<Field>> f = cache.GetCompleteField(grid, s, SpeedKind::kUniform);
    EXPECT_OK(f);
  };
  complete(1);  // A
  complete(2);  // B
  complete(3);  // C
  EXPECT_EQ(cache.stats().evictions, 0);
  complete(1);  // touch A: B is now the least recently used field
  complete(4);  // D evicts B (the domain was touched by D's creation)
  EXPECT_EQ(cache.stats().evictions, 1);
  const int64_t misses = cache.stats().misses;
  complete(1);
  complete(3);
  complete(4);
  EXPECT_EQ(cache.stats().misses, misses);  // A, C, D still cached
  complete(2);
  EXPECT_EQ(cache.stats().misses, misses + 1);  // B was evicted
}

TEST(FieldCacheTest, FieldLargerThanTheBoundIsHandedOutButNotKept) {
  const OccupancyGrid grid = testing::EmptyGrid(100, 100, 0.1);
  FieldCacheOptions options;
  options.max_bytes = 1000;
  FieldCache cache(options);
  ASSERT_OK_AND_ASSIGN(auto field, cache.GetCompleteField(grid, 0, SpeedKind::kUniform));
  ASSERT_OK_AND_ASSIGN(const float v, field->Distance(grid.Index(10, 0)));
  EXPECT_NEAR(v, 1.0, 1e-5);
  EXPECT_LE(cache.stats().bytes, 1000);
  EXPECT_EQ(cache.stats().entries, 0);
}

TEST(FieldCacheTest, StopConditionLeavesAResumableCachedField) {
  const OccupancyGrid grid = testing::EmptyGrid(300, 300, 0.1);
  FieldCache cache;
  const StopCondition past(StopCondition::Clock::now() - std::chrono::seconds(1));
  EXPECT_THAT(cache.GetCompleteField(grid, 0, SpeedKind::kUniform, past),
              StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("time budget")));
  ASSERT_OK_AND_ASSIGN(auto field, cache.GetCompleteField(grid, 0, SpeedKind::kUniform));
  EXPECT_EQ(cache.stats().misses, 1);
  ASSERT_OK_AND_ASSIGN(const std::vector<float> full, SolveFastMarching(grid, {0}));
  ASSERT_OK_AND_ASSIGN(const std::vector<float> values, field->Values());
  EXPECT_EQ(values, full);
}

TEST(FieldCacheTest, RejectsBadSources) {
  const OccupancyGrid grid = testing::MakeGrid(10, 10, 0.2, [](int x, int y) { return x == 1 && y == 1; });
  FieldCache cache;
  EXPECT_THAT(cache.GetField(grid, grid.Index(1, 1), SpeedKind::kUniform),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("(1, 1) is blocked")));
  EXPECT_THAT(cache.GetField(grid, 100, SpeedKind::kClearance),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("outside")));
  EXPECT_EQ(cache.stats().entries, 0);
  ASSERT_OK_AND_ASSIGN(auto field, cache.GetField(grid, 0, SpeedKind::kUniform));
  EXPECT_THAT(field->DescendFrom(testing::EmptyGrid(10, 10, 0.2), 5),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not the map")));
}

TEST(FieldCacheTest, ObstacleDistanceIsCachedOnce) {
  const OccupancyGrid grid = testing::OfficeGrid();
  FieldCache cache;
  auto a = cache.GetObstacleDistance(grid);
  auto b = cache.GetObstacleDistance(grid);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(*a, ObstacleDistance(grid));
  EXPECT_EQ(cache.stats().domain_misses, 1);
  EXPECT_EQ(cache.stats().domain_hits, 1);
}

// A companion is one object per type and cache, kept until Clear(); another
// cache has its own.
TEST(FieldCacheTest, CompanionIsOnePerTypeAndCacheUntilCleared) {
  struct Counter {
    int value = 0;
  };
  struct Other {
    int value = 7;
  };
  FieldCache cache;
  std::shared_ptr<Counter> first = cache.Companion<Counter>();
  ASSERT_NE(first, nullptr);
  first->value = 3;
  EXPECT_EQ(cache.Companion<Counter>().get(), first.get());
  EXPECT_EQ(cache.Companion<Other>()->value, 7);
  FieldCache another;
  EXPECT_EQ(another.Companion<Counter>()->value, 0);
  cache.Clear();
  EXPECT_EQ(first->value, 3);  // held pointers stay valid
  EXPECT_NE(cache.Companion<Counter>().get(), first.get());
  EXPECT_EQ(cache.Companion<Counter>()->value, 0);
}

struct Clearance {
  double min = 0.0;
  double mean = 0.0;
};

Clearance ClearanceAlong(const GridPath& path, const std::vector<float>& distance) {
  Clearance c{std::numeric_limits<double>::infinity(), 0.0};
  for (const CellIndex i : path.cells) {
    c.min = std::min(c.min, static_cast<double>(distance[i]));
    c.mean += distance[i];
  }
  c.mean /= static_cast<double>(path.cells.size());
  return c;
}

// The Voronoi path keeps more clearance from walls than the shortest path,
// in the minimum along the path and on average, summed over many targets.
void ExpectVoronoiKeepsMoreClearance(const OccupancyGrid& grid, CellIndex bs, absl::Span<const CellIndex> targets) {
  FieldCache cache;
  const std::vector<float> distance = ObstacleDistance(grid);
  double voronoi_min = 0, shortest_min = 0, voronoi_mean = 0, shortest_mean = 0;
  int never_worse = 0;
  for (const CellIndex t : targets) {
    ASSERT_OK_AND_ASSIGN(const GridPath voronoi, VoronoiPath(cache, grid, bs, t));
    ASSERT_OK_AND_ASSIGN(const GridPath shortest, ShortestPath(cache, grid, bs, t));
    ASSERT_TRUE(ObeysPathRule(grid, voronoi, t, bs));
    ASSERT_TRUE(ObeysPathRule(grid, shortest, t, bs));
    // The start and end cells are shared; compare the interior.
    const Clearance v = ClearanceAlong(voronoi, distance);
    const Clearance s = ClearanceAlong(shortest, distance);
    voronoi_min += v.min;
    shortest_min += s.min;
    voronoi_mean += v.mean;
    shortest_mean += s.mean;
    if (v.mean >= s.mean) ++never_worse;
  }
  EXPECT_GT(voronoi_mean, 1.2 * shortest_mean);
  EXPECT_GE(voronoi_min, shortest_min);
  EXPECT_GE(never_worse, static_cast<int>(targets.size()) * 9 / 10);
}

TEST(VoronoiPathTest, KeepsMoreClearanceOnTheOfficeMap) {
  const OccupancyGrid grid = testing::OfficeGrid();
  const CellIndex bs = FreeNear(grid, 75, 50);
  std::vector<CellIndex> targets;
  for (int y = 8; y < 95; y += 17) {
    for (int x = 8; x < 145; x += 23) targets.push_back(FreeNear(grid, x, y));
  }
  ExpectVoronoiKeepsMoreClearance(grid, bs, targets);
}

TEST(VoronoiPathTest, KeepsMoreClearanceOnTheDefaultMap) {
  const OccupancyGrid& grid = DefaultMap();
  ASSERT_OK_AND_ASSIGN(const Point2 centre, DefaultBaseStation("centre"));
  const CellIndex bs = grid.Index(*grid.WorldToCell(centre));
  const std::vector<Point2> goals = RandomReachableGoals(grid, centre, 40, 1);
  std::vector<CellIndex> targets;
  for (const Point2& g : goals) targets.push_back(grid.Index(*grid.WorldToCell(g)));
  ExpectVoronoiKeepsMoreClearance(grid, bs, targets);
}

TEST(VoronoiPathTest, MarchesOnlyUntilTheTargetAndReportsUnreachable) {
  const OccupancyGrid grid = testing::MakeGrid(200, 200, 0.1, [](int x, int y) {
    return (x == 100) || (x == 50 && y > 20 && y < 180);
  });
  FieldCache cache;
  const CellIndex bs = grid.Index(10, 100);
  ASSERT_OK_AND_ASSIGN(const GridPath path, VoronoiPath(cache, grid, bs, grid.Index(30, 100)));
  EXPECT_TRUE(ObeysPathRule(grid, path, grid.Index(30, 100), bs));
  ASSERT_OK_AND_ASSIGN(auto field, cache.GetField(grid, bs, SpeedKind::kClearance));
  EXPECT_FALSE(field->complete());
  EXPECT_THAT(VoronoiPath(cache, grid, bs, grid.Index(150, 100)),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("not connected")));
  EXPECT_TRUE(field->complete());
  EXPECT_THAT(VoronoiPath(cache, grid, grid.Index(100, 3), grid.Index(150, 100)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("blocked")));
  EXPECT_THAT(VoronoiPath(cache, grid, bs, -1), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("target")));
}

}  // namespace
}  // namespace relayplan
