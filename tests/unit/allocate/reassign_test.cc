#include "core/allocate/reassign.h"

#include <cmath>
#include <random>
#include <vector>

#include "core/allocate/linear_assignment.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

TEST(ReassignTest, PicksTheCheapestRemainingTask) {
  Eigen::RowVectorXd costs(5);
  costs << 3.0, 0.5, 2.0, 1.0, 4.0;
  const std::vector<int> remaining = {0, 2, 3, 4};  // task 1 is taken
  ASSERT_OK_AND_ASSIGN(const int task, CheapestRemainingTask(costs, remaining));
  EXPECT_EQ(task, 3);
}

TEST(ReassignTest, TiesGoToTheLowerIndexWhateverTheOrder) {
  Eigen::RowVectorXd costs(4);
  costs << 2.0, 1.0, 5.0, 1.0;
  const std::vector<int> remaining = {3, 2, 1};
  ASSERT_OK_AND_ASSIGN(const int task, CheapestRemainingTask(costs, remaining));
  EXPECT_EQ(task, 1);
}

TEST(ReassignTest, NothingLeftOrNothingReachable) {
  Eigen::RowVectorXd costs(3);
  costs << INFINITY, 1.0, INFINITY;
  ASSERT_OK_AND_ASSIGN(const int none, CheapestRemainingTask(costs, {}));
  EXPECT_EQ(none, kUnassigned);
  const std::vector<int> unreachable = {2, 0};
  ASSERT_OK_AND_ASSIGN(const int task, CheapestRemainingTask(costs, unreachable));
  EXPECT_EQ(task, kUnassigned);
}

TEST(ReassignTest, BindsARowOfACostMatrix) {
  Eigen::MatrixXd costs(3, 4);
  costs << 1, 2, 3, 4, 9, 8, 7, 6, 5, 5, 5, 5;
  const std::vector<int> remaining = {0, 1, 2, 3};
  ASSERT_OK_AND_ASSIGN(const int task, CheapestRemainingTask(costs.row(1), remaining));
  EXPECT_EQ(task, 3);
}

TEST(ReassignTest, EqualsTheSingleRowAssignment) {
  std::mt19937 rng(8);
  std::uniform_int_distribution<int> cost(0, 5);
  std::bernoulli_distribution keep(0.6);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::RowVectorXd costs(10);
    for (int k = 0; k < 10; ++k) costs[k] = cost(rng) == 5 ? INFINITY : cost(rng);
    std::vector<int> remaining;
    for (int k = 0; k < 10; ++k) {
      if (keep(rng)) remaining.push_back(k);
    }
    Eigen::MatrixXd row(1, static_cast<Eigen::Index>(remaining.size()));
    for (size_t k = 0; k < remaining.size(); ++k) row(0, static_cast<Eigen::Index>(k)) = costs[remaining[k]];
    ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(row));
    ASSERT_OK_AND_ASSIGN(const int task, CheapestRemainingTask(costs, remaining));
    EXPECT_EQ(task, a.row_to_col[0] == kUnassigned ? kUnassigned : remaining[a.row_to_col[0]]);
  }
}

TEST(ReassignTest, BadInput) {
  Eigen::RowVectorXd costs(3);
  costs << 1.0, std::nan(""), -INFINITY;
  const std::vector<int> outside = {0, 3};
  EXPECT_THAT(CheapestRemainingTask(costs, outside),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("remaining task 3 is outside [0, 3)")));
  const std::vector<int> nan = {1};
  EXPECT_THAT(CheapestRemainingTask(costs, nan),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cost of task 1 is NaN")));
  const std::vector<int> minus_inf = {2};
  EXPECT_THAT(CheapestRemainingTask(costs, minus_inf),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cost of task 2 is -inf")));
}

}  // namespace
}  // namespace relayplan
