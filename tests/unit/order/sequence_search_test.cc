#include "core/order/sequence_search.h"

#include <numeric>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::_;
using ::testing::ElementsAre;

// Pairs out of ascending order: 0 exactly for 0, 1, ..., K-1.
absl::StatusOr<double> Inversions(const std::vector<int>& s) {
  double count = 0;
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j) count += s[i] > s[j] ? 1 : 0;
  return count;
}

// Three clusters: moves swap(0,1), swap(1,2), swap(0,2), 0->2, 2->0.
// From 2,0,1 (2 inversions): swap(0,1) gives 0,2,1 (1), swap(1,2) gives
// 0,1,2 (0); the next five moves (2,1,0 / 1,2,0 / 2,0,1 / 1,0,2 / 0,2,1) do
// not improve: a local optimum after 1 + 7 evaluations.
TEST(ImproveSequenceTest, FirstImprovementInTheFixedMoveOrder) {
  ASSERT_OK_AND_ASSIGN(const SequenceSearchResult result, ImproveSequence({2, 0, 1}, Inversions));
  EXPECT_THAT(result.sequence, ElementsAre(0, 1, 2));
  EXPECT_EQ(result.cost, 0.0);
  EXPECT_EQ(result.start_cost, 2.0);
  EXPECT_EQ(result.evaluations, 8);
  EXPECT_EQ(result.improvements, 2);
  EXPECT_TRUE(result.local_optimum);

  // The effort limit alone decides where it stops.
  ASSERT_OK_AND_ASSIGN(const SequenceSearchResult two, ImproveSequence({2, 0, 1}, Inversions, {2, nullptr}));
  EXPECT_THAT(two.sequence, ElementsAre(0, 2, 1));
  EXPECT_EQ(two.cost, 1.0);
  EXPECT_EQ(two.evaluations, 2);
  EXPECT_FALSE(two.local_optimum);

  // Relocation: 1,2,3,0 -> 0,1,2,3 needs the last cluster moved to the front.
  ASSERT_OK_AND_ASSIGN(const SequenceSearchResult moved, ImproveSequence({1, 2, 3, 0}, Inversions));
  EXPECT_THAT(moved.sequence, ElementsAre(0, 1, 2, 3));

  ASSERT_OK_AND_ASSIGN(const SequenceSearchResult one, ImproveSequence({0}, Inversions));
  EXPECT_EQ(one.evaluations, 1);
  EXPECT_TRUE(one.local_optimum);
}

TEST(ImproveSequenceTest, NeverWorseThanTheStartAndDeterministic) {
  std::mt19937 rng(7);
  std::vector<double> weight(9);
  for (double& w : weight) w = static_cast<double>(rng() % 100);
  // A position-weighted cost with many local optima.
  const SequenceCost cost = [&](const std::vector<int>& s) -> absl::StatusOr<double> {
    double total = 0;
    for (size_t i = 0; i < s.size(); ++i) total += static_cast<double>(i + 1) * weight[s[i]] * ((s[i] + i) % 3 + 1);
    return total;
  };
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<int> start(9);
    std::iota(start.begin(), start.end(), 0);
    std::shuffle(start.begin(), start.end(), rng);
    ASSERT_OK_AND_ASSIGN(const SequenceSearchResult a, ImproveSequence(start, cost, {30, nullptr}));
    ASSERT_OK_AND_ASSIGN(const SequenceSearchResult b, ImproveSequence(start, cost, {30, nullptr}));
    EXPECT_LE(a.cost, *cost(start));
    EXPECT_EQ(a.cost, *cost(a.sequence));
    EXPECT_EQ(a.sequence, b.sequence);
    EXPECT_LE(a.evaluations, 30);
  }
}

TEST(ImproveSequenceTest, BadInputAndCostErrors) {
  EXPECT_THAT(ImproveSequence({}, Inversions), StatusIs(absl::StatusCode::kInvalidArgument, _));
  EXPECT_THAT(ImproveSequence({0, 0}, Inversions), StatusIs(absl::StatusCode::kInvalidArgument, _));
  EXPECT_THAT(ImproveSequence({0, 2}, Inversions), StatusIs(absl::StatusCode::kInvalidArgument, _));
  EXPECT_THAT(ImproveSequence({0, 1}, Inversions, {0, nullptr}), StatusIs(absl::StatusCode::kInvalidArgument, _));
  const SequenceCost failing = [](const std::vector<int>&) -> absl::StatusOr<double> {
    return absl::CancelledError("stop");
  };
  EXPECT_THAT(ImproveSequence({1, 0}, failing), StatusIs(absl::StatusCode::kCancelled, _));
}

}  // namespace
}  // namespace relayplan
