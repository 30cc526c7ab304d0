#include "core/allocate/linear_assignment.h"

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"
#include "tests/unit/allocate/brute_force.h"

namespace relayplan {
namespace {

using ::relayplan::testing::BruteForce;
using ::relayplan::testing::CostKind;
using ::relayplan::testing::RandomCosts;
using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Every structural promise of Assignment: an injection over finite entries,
// the two maps consistent, the count and total recomputed.
void ExpectWellFormed(const Eigen::MatrixXd& costs, const Assignment& a) {
  ASSERT_EQ(a.row_to_col.size(), static_cast<size_t>(costs.rows()));
  ASSERT_EQ(a.col_to_row.size(), static_cast<size_t>(costs.cols()));
  int pairs = 0;
  double total = 0.0;
  for (int r = 0; r < costs.rows(); ++r) {
    const int c = a.row_to_col[r];
    if (c == kUnassigned) continue;
    ASSERT_GE(c, 0);
    ASSERT_LT(c, costs.cols());
    EXPECT_EQ(a.col_to_row[c], r);
    EXPECT_TRUE(std::isfinite(costs(r, c))) << "pair (" << r << ", " << c << ") is forbidden";
    ++pairs;
    total += costs(r, c);
  }
  for (int c = 0; c < costs.cols(); ++c) {
    if (a.col_to_row[c] != kUnassigned) {
      EXPECT_EQ(a.row_to_col[a.col_to_row[c]], c);
    }
  }
  EXPECT_EQ(a.pair_count, pairs);
  EXPECT_DOUBLE_EQ(a.total_cost, total);
}

void ExpectOptimal(const Eigen::MatrixXd& costs) {
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
  ExpectWellFormed(costs, a);
  const testing::BruteForceOptimum best = BruteForce(costs);
  EXPECT_EQ(a.pair_count, best.pairs) << costs;
  EXPECT_NEAR(a.total_cost, best.cost, 1e-9 * (1.0 + std::abs(best.cost))) << costs;
}

TEST(LinearAssignmentTest, EmptyMatricesAssignNothing) {
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{0, 0}, {0, 5}, {4, 0}}) {
    ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(Eigen::MatrixXd(rows, cols)));
    EXPECT_EQ(a.row_to_col, std::vector<int>(rows, kUnassigned));
    EXPECT_EQ(a.col_to_row, std::vector<int>(cols, kUnassigned));
    EXPECT_EQ(a.pair_count, 0);
    EXPECT_EQ(a.total_cost, 0.0);
  }
}

TEST(LinearAssignmentTest, OneByOne) {
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(Eigen::MatrixXd::Constant(1, 1, 2.5)));
  EXPECT_THAT(a.row_to_col, ElementsAre(0));
  EXPECT_EQ(a.total_cost, 2.5);
  ASSERT_OK_AND_ASSIGN(const Assignment b, SolveLinearAssignment(Eigen::MatrixXd::Constant(1, 1, INFINITY)));
  EXPECT_THAT(b.row_to_col, ElementsAre(kUnassigned));
  EXPECT_EQ(b.pair_count, 0);
}

TEST(LinearAssignmentTest, OneRowTakesTheCheapestColumnTiesToTheLowerIndex) {
  Eigen::MatrixXd row(1, 5);
  row << 4.0, 1.0, 3.0, 1.0, INFINITY;
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(row));
  EXPECT_THAT(a.row_to_col, ElementsAre(1));
  EXPECT_THAT(a.col_to_row, ElementsAre(kUnassigned, 0, kUnassigned, kUnassigned, kUnassigned));
  ASSERT_OK_AND_ASSIGN(const Assignment column, SolveLinearAssignment(row.transpose()));
  EXPECT_THAT(column.col_to_row, ElementsAre(1));
  EXPECT_EQ(column.total_cost, 1.0);
}

TEST(LinearAssignmentTest, HandExample) {
  // scipy's documentation example: optimum 5 with rows 0,1,2 -> cols 1,0,2.
  Eigen::MatrixXd costs(3, 3);
  costs << 4, 1, 3, 2, 0, 5, 3, 2, 2;
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
  EXPECT_THAT(a.row_to_col, ElementsAre(1, 0, 2));
  EXPECT_EQ(a.total_cost, 5.0);
}

TEST(LinearAssignmentTest, ConstantMatrixGivesTheIdentity) {
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{4, 4}, {3, 6}, {6, 3}}) {
    ASSERT_OK_AND_ASSIGN(const Assignment a,
                         SolveLinearAssignment(Eigen::MatrixXd::Constant(rows, cols, 7.0)));
    for (int k = 0; k < std::min(rows, cols); ++k) EXPECT_EQ(a.row_to_col[k], k) << rows << "x" << cols;
  }
}

TEST(LinearAssignmentTest, RectangularBothWays) {
  Eigen::MatrixXd wide(2, 4);
  wide << 9, 2, 7, 8, 6, 4, 3, 7;
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(wide));
  EXPECT_THAT(a.row_to_col, ElementsAre(1, 2));
  EXPECT_EQ(a.total_cost, 5.0);
  ASSERT_OK_AND_ASSIGN(const Assignment b, SolveLinearAssignment(wide.transpose()));
  EXPECT_THAT(b.col_to_row, ElementsAre(1, 2));
  EXPECT_THAT(b.row_to_col, ElementsAre(kUnassigned, 0, 1, kUnassigned));
  EXPECT_EQ(b.total_cost, 5.0);
}

TEST(LinearAssignmentTest, EqualsBruteForceOnRandomMatrices) {
  std::mt19937 rng(20240611);
  for (int rows = 1; rows <= 8; ++rows) {
    for (int cols = 1; cols <= 8; ++cols) {
      for (const CostKind kind :
           {CostKind::kUniform, CostKind::kSmallIntegers, CostKind::kNegativeIntegers}) {
        for (const double infinite : {0.0, 0.25, 0.6}) {
          SCOPED_TRACE(::testing::Message()
                       << rows << "x" << cols << " kind " << static_cast<int>(kind) << " inf " << infinite);
          ExpectOptimal(RandomCosts(rng, rows, cols, kind, infinite));
        }
      }
    }
  }
}

TEST(LinearAssignmentTest, EqualsBruteForceOnShapesFromTheBrief) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    for (const auto& [rows, cols] :
         std::vector<std::pair<int, int>>{{3, 7}, {7, 3}, {8, 8}, {1, 8}, {8, 1}}) {
      ExpectOptimal(RandomCosts(rng, rows, cols, CostKind::kSmallIntegers, trial % 3 == 0 ? 0.3 : 0.0));
      ExpectOptimal(RandomCosts(rng, rows, cols, CostKind::kUniform, trial % 2 == 0 ? 0.1 : 0.0));
    }
  }
}

TEST(LinearAssignmentTest, RowsAndColumnsOfInfinityStayUnassigned) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::MatrixXd costs = RandomCosts(rng, 6, 7, CostKind::kSmallIntegers, 0.1);
    costs.row(trial % 6).setConstant(INFINITY);
    costs.col(trial % 7).setConstant(INFINITY);
    if (trial % 2 == 0) costs.row((trial + 3) % 6).setConstant(INFINITY);
    SCOPED_TRACE(trial);
    ExpectOptimal(costs);
    ExpectOptimal(costs.transpose());
    ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
    EXPECT_EQ(a.row_to_col[trial % 6], kUnassigned);
    EXPECT_EQ(a.col_to_row[trial % 7], kUnassigned);
  }
}

TEST(LinearAssignmentTest, AllInfiniteAssignsNothing) {
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(Eigen::MatrixXd::Constant(3, 5, INFINITY)));
  EXPECT_EQ(a.pair_count, 0);
  EXPECT_EQ(a.row_to_col, std::vector<int>(3, kUnassigned));
}

TEST(LinearAssignmentTest, MaximumCardinalityBeatsCheaperSmallerAssignments) {
  // Row 0 could take column 0 at cost 1, but then row 1 (only column 0) gets
  // nothing; two pairs at cost 100 + 50 come first.
  Eigen::MatrixXd costs(2, 2);
  costs << 1, 100, 50, INFINITY;
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
  EXPECT_THAT(a.row_to_col, ElementsAre(1, 0));
  EXPECT_EQ(a.total_cost, 150.0);
}

TEST(LinearAssignmentTest, InfeasibleCaseMinimisesCostAmongMaximumAssignments) {
  // Three rows can only use column 0 (row 3 also column 1): two pairs at most;
  // the cheapest row among 0..2 takes column 0 even though row 0 is first.
  Eigen::MatrixXd costs(4, 2);
  costs << 5, INFINITY, 1, INFINITY, 3, INFINITY, 9, 2;
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
  EXPECT_THAT(a.row_to_col, ElementsAre(kUnassigned, 0, kUnassigned, 1));
  EXPECT_EQ(a.total_cost, 3.0);
}

TEST(LinearAssignmentTest, InfeasibleLargeMatrixEqualsTheProblemWithoutItsDeadRows) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::MatrixXd costs = RandomCosts(rng, 40, 40, CostKind::kUniform, 0.0);
    costs.row(5).setConstant(INFINITY);
    costs.row(17).setConstant(INFINITY);
    costs(17, 3) = 0.5;                  // row 17 only reaches column 3
    costs.col(3).setConstant(INFINITY);  // ... and then not even that
    Eigen::MatrixXd live(38, 39);
    for (int r = 0, k = 0; r < 40; ++r) {
      if (r == 5 || r == 17) continue;
      int j = 0;
      for (int c = 0; c < 40; ++c) {
        if (c != 3) live(k, j++) = costs(r, c);
      }
      ++k;
    }
    ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
    ASSERT_OK_AND_ASSIGN(const Assignment b, SolveLinearAssignment(live));
    ExpectWellFormed(costs, a);
    EXPECT_EQ(a.pair_count, 38);
    EXPECT_NEAR(a.total_cost, b.total_cost, 1e-9);
  }
}

TEST(LinearAssignmentTest, RowShiftsChangeOnlyTheTotal) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> shift(-50.0, 50.0);
  for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{60, 60}, {30, 90}, {90, 30}}) {
    const Eigen::MatrixXd costs = RandomCosts(rng, rows, cols, CostKind::kUniform, 0.0);
    Eigen::MatrixXd shifted = costs;
    double total_shift = 0.0;
    const bool by_row = rows <= cols;  // every row (or column) of the short side is assigned
    for (int k = 0; k < (by_row ? rows : cols); ++k) {
      const double s = shift(rng);
      total_shift += s;
      if (by_row) {
        shifted.row(k).array() += s;
      } else {
        shifted.col(k).array() += s;
      }
    }
    ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
    ASSERT_OK_AND_ASSIGN(const Assignment b, SolveLinearAssignment(shifted));
    EXPECT_EQ(a.pair_count, std::min(rows, cols));
    EXPECT_NEAR(b.total_cost, a.total_cost + total_shift, 1e-8);
  }
}

TEST(LinearAssignmentTest, IsDeterministic) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::MatrixXd costs = RandomCosts(rng, 30, 45, CostKind::kSmallIntegers, trial % 2 ? 0.2 : 0.0);
    ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
    ASSERT_OK_AND_ASSIGN(const Assignment b, SolveLinearAssignment(costs));
    EXPECT_EQ(a, b);
  }
}

TEST(LinearAssignmentTest, AcceptsBlocksOfALargerMatrix) {
  Eigen::MatrixXd big(5, 6);
  big << 9, 9, 9, 9, 9, 9,  //
      9, 4, 1, 3, 9, 9,     //
      9, 2, 0, 5, 9, 9,     //
      9, 3, 2, 2, 9, 9,     //
      9, 9, 9, 9, 9, 9;
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(big.block(1, 1, 3, 3)));
  EXPECT_THAT(a.row_to_col, ElementsAre(1, 0, 2));
  EXPECT_EQ(a.total_cost, 5.0);
}

TEST(LinearAssignmentTest, NegativeCostsAreAllowed) {
  Eigen::MatrixXd costs(2, 3);
  costs << -1, -5, 0, -2, -6, -3;
  ASSERT_OK_AND_ASSIGN(const Assignment a, SolveLinearAssignment(costs));
  EXPECT_EQ(a.total_cost, -8.0);  // (0, 1) + (1, 2); the next best is -7
  ExpectOptimal(costs);
}

TEST(LinearAssignmentTest, NanIsInvalid) {
  Eigen::MatrixXd costs = Eigen::MatrixXd::Ones(3, 4);
  costs(1, 2) = std::nan("");
  EXPECT_THAT(SolveLinearAssignment(costs),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cost (1, 2) is NaN")));
  // The transposed copy reports the caller's indices too.
  Eigen::MatrixXd tall = costs.transpose();
  EXPECT_THAT(SolveLinearAssignment(tall),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cost (2, 1) is NaN")));
}

TEST(LinearAssignmentTest, NegativeInfinityIsInvalid) {
  Eigen::MatrixXd costs = Eigen::MatrixXd::Ones(2, 2);
  costs(0, 1) = -INFINITY;
  EXPECT_THAT(SolveLinearAssignment(costs),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cost (0, 1) is -inf")));
}

TEST(LinearAssignmentTest, HonoursCancellation) {
  std::mt19937 rng(1);
  const Eigen::MatrixXd costs = RandomCosts(rng, 50, 50, CostKind::kUniform, 0.0);
  const StopCondition cancelled(StopCondition::Clock::time_point::max(), [] { return true; });
  EXPECT_THAT(SolveLinearAssignment(costs, cancelled),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancel")));
  const StopCondition expired(StopCondition::Clock::now() - std::chrono::seconds(1));
  EXPECT_THAT(SolveLinearAssignment(costs, expired),
              StatusIs(absl::StatusCode::kDeadlineExceeded, HasSubstr("budget")));
}

}  // namespace
}  // namespace relayplan
