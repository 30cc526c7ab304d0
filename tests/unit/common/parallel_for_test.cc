#include "core/common/parallel_for.h"

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;

std::vector<int> Squares(ThreadPool* pool, int count, int threads) {
  std::vector<int> out(count, -1);
  EXPECT_OK(ParallelFor(pool, count, threads, [&](int i) -> absl::Status {
    out[i] = i * i;
    return absl::OkStatus();
  }));
  return out;
}

TEST(ParallelForTest, EveryIndexOnceWithAnyPool) {
  ThreadPool none(0);
  ThreadPool three(3);
  const std::vector<int> alone = Squares(nullptr, 100, 4);
  EXPECT_EQ(alone[99], 9801);
  EXPECT_EQ(Squares(&none, 100, 4), alone);
  EXPECT_EQ(Squares(&three, 100, 1), alone);
  EXPECT_EQ(Squares(&three, 100, 4), alone);
  EXPECT_TRUE(Squares(&three, 0, 4).empty());
}

TEST(ParallelForTest, HelpersComeFromThePoolAndTheCallerWorksToo) {
  ThreadPool pool(2);
  std::mutex mutex;
  std::set<std::thread::id> ids;
  std::atomic<int> inside{0};
  std::atomic<int> most{0};
  ASSERT_OK(ParallelFor(&pool, 64, 8, [&](int) -> absl::Status {
    const int now = ++inside;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      ids.insert(std::this_thread::get_id());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    --inside;
    return absl::OkStatus();
  }));
  EXPECT_LE(most.load(), 3);  // the caller and at most the pool's 2 workers
  EXPECT_LE(ids.size(), 3u);
  EXPECT_GE(ids.size(), 1u);
}

TEST(ParallelForTest, FirstErrorStopsNewIndices) {
  ThreadPool pool(1);
  std::atomic<int> runs{0};
  const absl::Status status = ParallelFor(&pool, 1000, 2, [&](int i) -> absl::Status {
    ++runs;
    return i == 3 ? absl::InvalidArgumentError("three") : absl::OkStatus();
  });
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, ::testing::HasSubstr("three")));
  EXPECT_LT(runs.load(), 1000);
}

TEST(ParallelForTest, NestedCallsOnASaturatedPoolFinish) {
  ThreadPool pool(1);
  std::atomic<int> total{0};
  ASSERT_OK(ParallelFor(&pool, 4, 2, [&](int) -> absl::Status {
    return ParallelFor(&pool, 10, 2, [&](int j) -> absl::Status {
      total += j;
      return absl::OkStatus();
    });
  }));
  EXPECT_EQ(total.load(), 4 * 45);
}

}  // namespace
}  // namespace relayplan
