#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "core/order/auto_tour_solver.h"
#include "core/order/branch_and_bound_tour_solver.h"
#include "core/order/held_karp_tour_solver.h"
#include "core/order/local_search_tour_solver.h"
#include "core/order/tour_solver.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::HasSubstr;

enum class Shape { kEuclidean, kRandomAsymmetric, kProduct };

Eigen::MatrixXd MakeCosts(int n, Shape shape, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd costs = Eigen::MatrixXd::Zero(n, n);
  if (shape == Shape::kRandomAsymmetric) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j) costs(i, j) = std::floor(100.0 * unit(rng));
    return costs;
  }
  std::vector<double> x(n), y(n), weight(n);
  for (int i = 0; i < n; ++i) {
    x[i] = unit(rng);
    y[i] = unit(rng);
    weight[i] = 0.1 + unit(rng);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      costs(i, j) = std::hypot(x[i] - x[j], y[i] - y[j]);
      if (shape == Shape::kProduct) costs(i, j) *= weight[j];  // CD(i,j) · X(j)
    }
  return costs;
}

double BruteForceOptimum(const TourProblem& problem) {
  const int n = static_cast<int>(problem.costs.rows());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, TourCost(problem.costs, order, problem.kind));
  } while (std::next_permutation(order.begin() + 1, order.end()));
  return best;
}

void ExpectPermutationFromZero(const TourResult& result, int n) {
  ASSERT_EQ(static_cast<int>(result.order.size()), n);
  EXPECT_EQ(result.order[0], 0);
  std::vector<int> sorted = result.order;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < n; ++k) EXPECT_EQ(sorted[k], k);
}

TourOptions EffortOnly(int64_t effort = kUnlimitedEffort) {
  TourOptions options;
  options.time_budget = kNoTimeLimit;
  options.max_effort = effort;
  return options;
}

std::vector<std::unique_ptr<TourSolver>> AllSolvers() {
  std::vector<std::unique_ptr<TourSolver>> solvers;
  solvers.push_back(std::make_unique<HeldKarpTourSolver>());
  solvers.push_back(std::make_unique<BranchAndBoundTourSolver>());
  solvers.push_back(std::make_unique<IteratedLocalSearchTourSolver>());
  solvers.push_back(std::make_unique<AutoTourSolver>());
  return solvers;
}

TEST(TourSolverTest, ExactSolversEqualBruteForce) {
  const HeldKarpTourSolver held_karp;
  const BranchAndBoundTourSolver branch_and_bound;
  for (Shape shape : {Shape::kEuclidean, Shape::kRandomAsymmetric, Shape::kProduct}) {
    for (TourKind kind : {TourKind::kClosed, TourKind::kOpenPath}) {
      for (int n = 1; n <= 9; ++n) {
        for (uint64_t seed = 1; seed <= 3; ++seed) {
          const TourProblem problem{MakeCosts(n, shape, seed * 100 + n), kind};
          const double optimum = BruteForceOptimum(problem);
          for (const TourSolver* solver : {static_cast<const TourSolver*>(&held_karp),
                                           static_cast<const TourSolver*>(&branch_and_bound)}) {
            SCOPED_TRACE(::testing::Message() << solver->name() << " n=" << n << " shape="
                                              << static_cast<int>(shape) << " kind=" << static_cast<int>(kind));
            ASSERT_OK_AND_ASSIGN(TourResult result, solver->Solve(problem, EffortOnly()));
            ExpectPermutationFromZero(result, n);
            EXPECT_NEAR(result.cost, optimum, 1e-9 * std::max(1.0, optimum));
            EXPECT_TRUE(result.proven_optimal);
            EXPECT_EQ(result.stop, TourStop::kCompleted);
            EXPECT_EQ(result.solver, solver->name());
          }
        }
      }
    }
  }
}

TEST(TourSolverTest, BranchAndBoundEqualsHeldKarpUpTo14) {
  const HeldKarpTourSolver held_karp;
  const BranchAndBoundTourSolver branch_and_bound;
  for (Shape shape : {Shape::kEuclidean, Shape::kProduct, Shape::kRandomAsymmetric}) {
    for (TourKind kind : {TourKind::kClosed, TourKind::kOpenPath}) {
      for (int n : {10, 12, 14}) {
        SCOPED_TRACE(::testing::Message() << "n=" << n << " shape=" << static_cast<int>(shape));
        const TourProblem problem{MakeCosts(n, shape, 7 + n), kind};
        ASSERT_OK_AND_ASSIGN(TourResult dp, held_karp.Solve(problem, EffortOnly()));
        ASSERT_OK_AND_ASSIGN(TourResult bb, branch_and_bound.Solve(problem, EffortOnly()));
        EXPECT_TRUE(dp.proven_optimal);
        EXPECT_TRUE(bb.proven_optimal);
        EXPECT_NEAR(dp.cost, bb.cost, 1e-9 * std::max(1.0, dp.cost));
      }
    }
  }
}

TEST(TourSolverTest, HeuristicsNeverBeatTheOptimum) {
  const HeldKarpTourSolver held_karp;
  const IteratedLocalSearchTourSolver local_search;
  const AutoTourSolver automatic;
  for (Shape shape : {Shape::kEuclidean, Shape::kRandomAsymmetric, Shape::kProduct}) {
    for (TourKind kind : {TourKind::kClosed, TourKind::kOpenPath}) {
      for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 13, 16}) {
        SCOPED_TRACE(::testing::Message() << "n=" << n << " shape=" << static_cast<int>(shape)
                                          << " kind=" << static_cast<int>(kind));
        const TourProblem problem{MakeCosts(n, shape, 31 * n + 5), kind};
        ASSERT_OK_AND_ASSIGN(TourResult exact, held_karp.Solve(problem, EffortOnly()));
        ASSERT_OK_AND_ASSIGN(TourResult heuristic, local_search.Solve(problem, EffortOnly()));
        ASSERT_OK_AND_ASSIGN(TourResult chosen, automatic.Solve(problem, EffortOnly()));
        ExpectPermutationFromZero(heuristic, n);
        ExpectPermutationFromZero(chosen, n);
        const double slack = 1e-9 * std::max(1.0, exact.cost);
        EXPECT_GE(heuristic.cost, exact.cost - slack);
        EXPECT_NEAR(chosen.cost, exact.cost, slack);  // Auto is exact up to 16
        // Small Euclidean instances: the local search finds the optimum.
        if (shape == Shape::kEuclidean) {
          EXPECT_NEAR(heuristic.cost, exact.cost, slack);
        }
      }
    }
  }
}

TEST(TourSolverTest, LocalSearchHandlesLargeAsymmetricOpenPaths) {
  const IteratedLocalSearchTourSolver local_search;
  for (Shape shape : {Shape::kProduct, Shape::kRandomAsymmetric, Shape::kEuclidean}) {
    for (TourKind kind : {TourKind::kClosed, TourKind::kOpenPath}) {
      const TourProblem problem{MakeCosts(120, shape, 99), kind};
      ASSERT_OK_AND_ASSIGN(TourResult result, local_search.Solve(problem, EffortOnly()));
      ExpectPermutationFromZero(result, 120);
      const double nearest = TourCost(problem.costs, NearestNeighbourOrder(problem.costs), kind);
      EXPECT_LT(result.cost, nearest);
      EXPECT_NEAR(result.cost, TourCost(problem.costs, result.order, kind), 1e-9);
      EXPECT_FALSE(result.proven_optimal);
    }
  }
}

TEST(TourSolverTest, EveryAnswerIsAPermutationStartingAtZero) {
  for (const auto& solver : AllSolvers()) {
    for (int n : {1, 2, 3, 6, 12}) {
      const TourProblem problem{MakeCosts(n, Shape::kProduct, n), TourKind::kOpenPath};
      ASSERT_OK_AND_ASSIGN(TourResult result, solver->Solve(problem));
      ExpectPermutationFromZero(result, n);
      EXPECT_GE(result.elapsed.count(), 0);
    }
  }
}

TEST(TourSolverTest, TinyBudgetReturnsBestSoFarNotOptimal) {
  TourOptions tiny;
  tiny.time_budget = std::chrono::microseconds(1);
  {
    const TourProblem problem{MakeCosts(16, Shape::kEuclidean, 3), TourKind::kClosed};
    ASSERT_OK_AND_ASSIGN(TourResult result, HeldKarpTourSolver().Solve(problem, tiny));
    ExpectPermutationFromZero(result, 16);
    EXPECT_FALSE(result.proven_optimal);
    EXPECT_EQ(result.stop, TourStop::kTimeBudget);
  }
  {
    const TourProblem problem{MakeCosts(20, Shape::kEuclidean, 3), TourKind::kClosed};
    ASSERT_OK_AND_ASSIGN(TourResult result, BranchAndBoundTourSolver().Solve(problem, tiny));
    ExpectPermutationFromZero(result, 20);
    EXPECT_FALSE(result.proven_optimal);
    EXPECT_EQ(result.stop, TourStop::kTimeBudget);
  }
  {
    const TourProblem problem{MakeCosts(300, Shape::kEuclidean, 3), TourKind::kClosed};
    ASSERT_OK_AND_ASSIGN(TourResult result, IteratedLocalSearchTourSolver().Solve(problem, tiny));
    ExpectPermutationFromZero(result, 300);
    EXPECT_FALSE(result.proven_optimal);
    EXPECT_EQ(result.stop, TourStop::kTimeBudget);
    EXPECT_EQ(result.effort, 0);
  }
}

TEST(TourSolverTest, EffortLimitStopsDeterministically) {
  {
    const TourProblem problem{MakeCosts(16, Shape::kProduct, 4), TourKind::kOpenPath};
    ASSERT_OK_AND_ASSIGN(TourResult result, HeldKarpTourSolver().Solve(problem, EffortOnly(10)));
    EXPECT_FALSE(result.proven_optimal);
    EXPECT_EQ(result.stop, TourStop::kEffortLimit);
  }
  {
    const TourProblem problem{MakeCosts(19, Shape::kEuclidean, 4), TourKind::kClosed};
    ASSERT_OK_AND_ASSIGN(TourResult first, BranchAndBoundTourSolver().Solve(problem, EffortOnly(5000)));
    ASSERT_OK_AND_ASSIGN(TourResult second, BranchAndBoundTourSolver().Solve(problem, EffortOnly(5000)));
    EXPECT_FALSE(first.proven_optimal);
    EXPECT_EQ(first.stop, TourStop::kEffortLimit);
    EXPECT_EQ(first.order, second.order);
  }
  for (Shape shape : {Shape::kEuclidean, Shape::kProduct}) {
    const TourProblem problem{MakeCosts(200, shape, 5), TourKind::kClosed};
    ASSERT_OK_AND_ASSIGN(TourResult first, IteratedLocalSearchTourSolver().Solve(problem, EffortOnly(300)));
    ASSERT_OK_AND_ASSIGN(TourResult second, IteratedLocalSearchTourSolver().Solve(problem, EffortOnly(300)));
    EXPECT_EQ(first.effort, 300);
    EXPECT_EQ(first.stop, TourStop::kEffortLimit);
    EXPECT_EQ(first.order, second.order);
    EXPECT_EQ(first.cost, second.cost);
  }
}

TEST(TourSolverTest, MoreKicksNeverHurt) {
  const TourProblem problem{MakeCosts(150, Shape::kEuclidean, 8), TourKind::kClosed};
  const IteratedLocalSearchTourSolver local_search(
      IteratedLocalSearchTourSolver::Parameters{.neighbours = 10, .max_kick_segment = 30, .kicks_per_vertex = 0});
  ASSERT_OK_AND_ASSIGN(TourResult descent, local_search.Solve(problem, EffortOnly()));
  EXPECT_EQ(descent.effort, 0);
  ASSERT_OK_AND_ASSIGN(TourResult iterated, IteratedLocalSearchTourSolver().Solve(problem, EffortOnly()));
  EXPECT_LE(iterated.cost, descent.cost);
  const double nearest = TourCost(problem.costs, NearestNeighbourOrder(problem.costs), problem.kind);
  EXPECT_LT(descent.cost, nearest);
}

TEST(TourSolverTest, CancellationIsAnError) {
  const StopCondition cancelled(StopCondition::Clock::time_point::max(), [] { return true; });
  TourOptions options;
  options.stop = &cancelled;
  const TourProblem problem{MakeCosts(50, Shape::kEuclidean, 1), TourKind::kClosed};
  for (const auto& solver : AllSolvers()) {
    if (solver->max_vertices() < 50) continue;
    EXPECT_THAT(solver->Solve(problem, options), StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancel")));
  }
}

TEST(TourSolverTest, BadInputIsInvalidArgumentNamingTheField) {
  for (const auto& solver : AllSolvers()) {
    SCOPED_TRACE(solver->name());
    EXPECT_THAT(solver->Solve(TourProblem{Eigen::MatrixXd(0, 0), TourKind::kClosed}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("n = 0")));
    EXPECT_THAT(solver->Solve(TourProblem{Eigen::MatrixXd::Zero(3, 4), TourKind::kClosed}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("square")));
    Eigen::MatrixXd negative = Eigen::MatrixXd::Ones(4, 4);
    negative(1, 2) = -1.0;
    EXPECT_THAT(solver->Solve(TourProblem{negative, TourKind::kClosed}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("problem.costs(1, 2)")));
    Eigen::MatrixXd not_a_number = Eigen::MatrixXd::Ones(4, 4);
    not_a_number(3, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THAT(solver->Solve(TourProblem{not_a_number, TourKind::kClosed}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("problem.costs(3, 0)")));
    Eigen::MatrixXd infinite = Eigen::MatrixXd::Ones(4, 4);
    infinite(0, 1) = std::numeric_limits<double>::infinity();
    EXPECT_THAT(solver->Solve(TourProblem{infinite, TourKind::kClosed}),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("finite")));
    // The diagonal is ignored.
    Eigen::MatrixXd diagonal = Eigen::MatrixXd::Ones(4, 4);
    diagonal(2, 2) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_OK(solver->Solve(TourProblem{diagonal, TourKind::kClosed}));

    const TourProblem good{Eigen::MatrixXd::Ones(4, 4), TourKind::kClosed};
    TourOptions zero_budget;
    zero_budget.time_budget = std::chrono::nanoseconds(0);
    EXPECT_THAT(solver->Solve(good, zero_budget),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("time_budget")));
    TourOptions negative_budget;
    negative_budget.time_budget = std::chrono::milliseconds(-5);
    EXPECT_THAT(solver->Solve(good, negative_budget),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("time_budget")));
    EXPECT_THAT(solver->Solve(good, EffortOnly(0)),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("max_effort")));
  }
  EXPECT_THAT(HeldKarpTourSolver().Solve(TourProblem{MakeCosts(17, Shape::kEuclidean, 1), TourKind::kClosed}),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("exceeds the limit of held_karp")));
  EXPECT_THAT(
      BranchAndBoundTourSolver().Solve(TourProblem{MakeCosts(25, Shape::kEuclidean, 1), TourKind::kClosed}),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("branch_and_bound")));
}

TEST(TourSolverTest, AutoPicksBySize) {
  const AutoTourSolver automatic;
  EXPECT_EQ(automatic.SolverFor(13).name(), "held_karp");
  EXPECT_EQ(automatic.SolverFor(16).name(), "held_karp");
  EXPECT_EQ(automatic.SolverFor(17).name(), "branch_and_bound");
  EXPECT_EQ(automatic.SolverFor(20).name(), "branch_and_bound");
  EXPECT_EQ(automatic.SolverFor(21).name(), "iterated_local_search");
  const TourProblem problem{MakeCosts(30, Shape::kEuclidean, 2), TourKind::kClosed};
  ASSERT_OK_AND_ASSIGN(TourResult result, automatic.Solve(problem));
  EXPECT_EQ(result.solver, "iterated_local_search");
}

TEST(TourSolverTest, TrivialSizes) {
  Eigen::MatrixXd two(2, 2);
  two << 0, 3, 5, 0;
  for (const auto& solver : AllSolvers()) {
    ASSERT_OK_AND_ASSIGN(TourResult closed, solver->Solve(TourProblem{two, TourKind::kClosed}));
    EXPECT_EQ(closed.order, (std::vector<int>{0, 1}));
    EXPECT_DOUBLE_EQ(closed.cost, 8.0);
    ASSERT_OK_AND_ASSIGN(TourResult open, solver->Solve(TourProblem{two, TourKind::kOpenPath}));
    EXPECT_DOUBLE_EQ(open.cost, 3.0);
    ASSERT_OK_AND_ASSIGN(TourResult one, solver->Solve(TourProblem{Eigen::MatrixXd::Zero(1, 1), TourKind::kClosed}));
    EXPECT_EQ(one.order, std::vector<int>{0});
    EXPECT_DOUBLE_EQ(one.cost, 0.0);
    EXPECT_TRUE(one.proven_optimal);
  }
}

TEST(TourSolverTest, AutoStopsBranchAndBoundAtItsNodeLimitSoTheAnswerIsAFunctionOfTheProblem) {
  // A random Euclidean 20-vertex instance needs far more than the node limit to be proven.
  const TourProblem problem{MakeCosts(20, Shape::kEuclidean, 2027), TourKind::kClosed};
  const AutoTourSolver automatic;
  ASSERT_OK_AND_ASSIGN(TourResult first, automatic.Solve(problem, EffortOnly()));
  EXPECT_EQ(first.solver, "branch_and_bound");
  EXPECT_EQ(first.stop, TourStop::kEffortLimit);
  EXPECT_FALSE(first.proven_optimal);
  EXPECT_GE(first.effort, AutoTourSolver::kBranchAndBoundNodes);
  EXPECT_LT(first.effort, AutoTourSolver::kBranchAndBoundNodes + 1024);  // the limit is checked every 1024 nodes
  ExpectPermutationFromZero(first, 20);
  ASSERT_OK_AND_ASSIGN(TourResult again, automatic.Solve(problem, EffortOnly()));
  EXPECT_EQ(again.order, first.order);
  EXPECT_EQ(again.effort, first.effort);
  // A smaller caller's effort still wins.
  ASSERT_OK_AND_ASSIGN(TourResult small, automatic.Solve(problem, EffortOnly(2048)));
  EXPECT_LT(small.effort, 4096);
}

}  // namespace
}  // namespace relayplan
