#include "core/common/stop_condition.h"

#include <atomic>
#include <chrono>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;
using Clock = StopCondition::Clock;

TEST(StopConditionTest, NeverStopsByDefault) {
  const StopCondition stop;
  EXPECT_FALSE(stop.ShouldStop());
  EXPECT_EQ(stop.deadline(), Clock::time_point::max());
}

TEST(StopConditionTest, CancellationBeforeTheDeadlineIsCancelled) {
  const StopCondition stop(Clock::now() + std::chrono::hours(1), [] { return true; });
  EXPECT_TRUE(stop.ShouldStop());
  EXPECT_THAT(stop.Status(), StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancelled")));
}

TEST(StopConditionTest, DeadlineIsCheckedBeforeCancellation) {
  // A transport cancels a call when its deadline passes: both are true, and
  // the cause is the deadline (issue 15, fault 6).
  const StopCondition stop(Clock::now() - std::chrono::milliseconds(1), [] { return true; });
  EXPECT_TRUE(stop.ShouldStop());
  EXPECT_THAT(stop.Status(), StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("time budget")));
}

TEST(StopConditionTest, DeadlineWithoutCancellation) {
  std::atomic<int> calls{0};
  const StopCondition stop(Clock::now() - std::chrono::milliseconds(1), [&] {
    ++calls;
    return false;
  });
  EXPECT_TRUE(stop.ShouldStop());
  EXPECT_THAT(stop.Status(), StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("time budget")));
}

TEST(StopConditionTest, NarrowedKeepsTheEarlierDeadlineAndTheCallback) {
  const Clock::time_point far = Clock::now() + std::chrono::hours(1);
  const StopCondition stop(far, [] { return true; });
  const StopCondition narrowed = stop.Narrowed(std::chrono::hours(2));
  EXPECT_EQ(narrowed.deadline(), far);
  EXPECT_THAT(narrowed.Status(), StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancelled")));
  EXPECT_LT(stop.Narrowed(std::chrono::seconds(1)).deadline(), far);
}

}  // namespace
}  // namespace relayplan
