#include "core/allocate/relay_priority.h"

#include <algorithm>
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
using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

Eigen::MatrixXd Uniform(std::mt19937& rng, int rows, int cols, double low, double high) {
  std::uniform_real_distribution<double> dist(low, high);
  Eigen::MatrixXd m(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) m(r, c) = dist(rng);
  }
  return m;
}

// A robot holds at most one task, the four maps agree, costs add up.
void ExpectConsistent(const Eigen::MatrixXd& relay, const Eigen::MatrixXd& primary,
                      const RelayPriorityAssignment& a) {
  ASSERT_EQ(a.robot_to_relay.size(), static_cast<size_t>(relay.rows()));
  ASSERT_EQ(a.robot_to_primary.size(), static_cast<size_t>(relay.rows()));
  ASSERT_EQ(a.relay_to_robot.size(), static_cast<size_t>(relay.cols()));
  ASSERT_EQ(a.primary_to_robot.size(), static_cast<size_t>(primary.cols()));
  double relay_cost = 0.0;
  double primary_cost = 0.0;
  int relay_pairs = 0;
  int primary_pairs = 0;
  for (int r = 0; r < relay.rows(); ++r) {
    const int t = a.robot_to_relay[r];
    const int p = a.robot_to_primary[r];
    EXPECT_FALSE(t != kUnassigned && p != kUnassigned) << "robot " << r << " holds two tasks";
    if (t != kUnassigned) {
      EXPECT_EQ(a.relay_to_robot[t], r);
      EXPECT_TRUE(std::isfinite(relay(r, t)));
      relay_cost += relay(r, t);
      ++relay_pairs;
    }
    if (p != kUnassigned) {
      EXPECT_EQ(a.primary_to_robot[p], r);
      EXPECT_TRUE(std::isfinite(primary(r, p)));
      primary_cost += primary(r, p);
      ++primary_pairs;
    }
  }
  EXPECT_EQ(a.relay_pairs, relay_pairs);
  EXPECT_EQ(a.primary_pairs, primary_pairs);
  EXPECT_NEAR(a.relay_cost, relay_cost, 1e-9);
  EXPECT_NEAR(a.primary_cost, primary_cost, 1e-9);
}

TEST(RelayPriorityTest, RelaysGetRobotsFirstEvenWhenAPrimaryIsCheaper) {
  // Three robots, two far relays, two primary goals right next to the robots.
  Eigen::MatrixXd relay(3, 2);
  relay << 100, 120, 110, 100, 130, 140;
  Eigen::MatrixXd primary(3, 2);
  primary << 1, 2, 1, 2, 1, 2;
  for (const bool eq1 : {false, true}) {
    ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment a, eq1 ? AssignWithRelayPriorityEq1(relay, primary)
                                                              : AssignWithRelayPriority(relay, primary));
    ExpectConsistent(relay, primary, a);
    EXPECT_THAT(a.relay_to_robot, ElementsAre(0, 1)) << "eq1 " << eq1;
    EXPECT_THAT(a.primary_to_robot, ElementsAre(2, kUnassigned)) << "eq1 " << eq1;
    EXPECT_EQ(a.relay_cost, 200.0);
    EXPECT_EQ(a.primary_cost, 1.0);
  }
}

TEST(RelayPriorityTest, FewerRobotsThanRelaysAllGoToRelays) {
  std::mt19937 rng(2);
  const Eigen::MatrixXd relay = Uniform(rng, 3, 5, 10, 20);
  const Eigen::MatrixXd primary = Uniform(rng, 3, 4, 0.5, 1);
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment a, AssignWithRelayPriority(relay, primary));
  ExpectConsistent(relay, primary, a);
  EXPECT_EQ(a.relay_pairs, 3);
  EXPECT_EQ(a.primary_pairs, 0);
  EXPECT_NEAR(a.relay_cost, BruteForce(relay).cost, 1e-9);
}

TEST(RelayPriorityTest, PhasesAreOptimalOnRandomInstances) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    std::uniform_int_distribution<int> size(0, 6);
    const int robots = 1 + size(rng);
    Eigen::MatrixXd relay =
        testing::RandomCosts(rng, robots, size(rng), testing::CostKind::kSmallIntegers, 0.2);
    Eigen::MatrixXd primary = testing::RandomCosts(rng, robots, size(rng), testing::CostKind::kUniform, 0.2);
    ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment a, AssignWithRelayPriority(relay, primary));
    ExpectConsistent(relay, primary, a);
    const testing::BruteForceOptimum relay_best = BruteForce(relay);
    EXPECT_EQ(a.relay_pairs, relay_best.pairs);
    EXPECT_NEAR(a.relay_cost, relay_best.cost, 1e-9);
    std::vector<int> left;
    for (int r = 0; r < robots; ++r) {
      if (a.robot_to_relay[r] == kUnassigned) left.push_back(r);
    }
    Eigen::MatrixXd rest(static_cast<Eigen::Index>(left.size()), primary.cols());
    for (size_t k = 0; k < left.size(); ++k) rest.row(static_cast<Eigen::Index>(k)) = primary.row(left[k]);
    const testing::BruteForceOptimum primary_best = BruteForce(rest);
    EXPECT_EQ(a.primary_pairs, primary_best.pairs);
    EXPECT_NEAR(a.primary_cost, primary_best.cost, 1e-9);
  }
}

TEST(RelayPriorityTest, UnreachableRelayAndRobotAreHandled) {
  // Relay 1 is unreachable; robot 2 reaches no relay and takes a primary goal.
  Eigen::MatrixXd relay(3, 2);
  relay << 5, INFINITY, 4, INFINITY, INFINITY, INFINITY;
  Eigen::MatrixXd primary(3, 2);
  primary << 1, 1, 2, 3, 9, 8;
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment a, AssignWithRelayPriority(relay, primary));
  ExpectConsistent(relay, primary, a);
  EXPECT_THAT(a.relay_to_robot, ElementsAre(1, kUnassigned));
  EXPECT_THAT(a.robot_to_primary, ElementsAre(0, kUnassigned, 1));
  EXPECT_EQ(a.primary_cost, 9.0);
}

TEST(RelayPriorityTest, TwoPhaseWorksWhereEq1IsUndefined) {
  Eigen::MatrixXd relay(2, 1);
  relay << 0.0, 3.0;  // robot 0 stands on the relay: min(D) = 0
  Eigen::MatrixXd primary(2, 1);
  primary << 1.0, 2.0;
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment a, AssignWithRelayPriority(relay, primary));
  EXPECT_THAT(a.relay_to_robot, ElementsAre(0));
  EXPECT_THAT(a.primary_to_robot, ElementsAre(1));
  EXPECT_THAT(AssignWithRelayPriorityEq1(relay, primary),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("needs min(D) > 0")));
  relay(0, 0) = INFINITY;
  EXPECT_THAT(AssignWithRelayPriorityEq1(relay, primary),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("relay_costs(0, 0) is inf")));
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment b, AssignWithRelayPriority(relay, primary));
  EXPECT_THAT(b.relay_to_robot, ElementsAre(1));
  EXPECT_THAT(b.primary_to_robot, ElementsAre(0));
}

TEST(RelayPriorityTest, Eq1AndTwoPhaseCanPickDifferentRelayRobots) {
  // Two robots, one relay, one primary goal. Two-phase: the relay goes to the
  // robot nearest to it (robot 0, 1 < 2). Eq. (1) scales the relay column by
  // min(D)/max(D_relay) = 1/2 and minimises 0.5·1 + 100 vs 0.5·2 + 10: robot 1.
  Eigen::MatrixXd relay(2, 1);
  relay << 1.0, 2.0;
  Eigen::MatrixXd primary(2, 1);
  primary << 10.0, 100.0;
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment two_phase, AssignWithRelayPriority(relay, primary));
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment eq1, AssignWithRelayPriorityEq1(relay, primary));
  EXPECT_THAT(two_phase.relay_to_robot, ElementsAre(0));
  EXPECT_THAT(eq1.relay_to_robot, ElementsAre(1));
  EXPECT_EQ(two_phase.relay_pairs, eq1.relay_pairs);
  EXPECT_EQ(two_phase.primary_pairs, eq1.primary_pairs);
}

// Where eq. (1) is defined (finite, min(D) > 0, generic costs), the two agree
// on what the priority promises; see relay_priority.h.
TEST(RelayPriorityTest, Eq1AndTwoPhaseAgreeOnThePriorityWhereEq1IsDefined) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> size(0, 7);
  int identical = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const int robots = 1 + size(rng);
    const int relays = size(rng);
    const int primaries = size(rng);
    const Eigen::MatrixXd relay = Uniform(rng, robots, relays, 0.1, 30.0);
    const Eigen::MatrixXd primary = Uniform(rng, robots, primaries, 0.1, 30.0);
    ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment two_phase, AssignWithRelayPriority(relay, primary));
    ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment eq1, AssignWithRelayPriorityEq1(relay, primary));
    ExpectConsistent(relay, primary, eq1);
    SCOPED_TRACE(::testing::Message()
                 << robots << " robots, " << relays << " relays, " << primaries << " primaries");
    // The priority: every relay covered, or every robot a relay.
    EXPECT_EQ(two_phase.relay_pairs, std::min(robots, relays));
    EXPECT_EQ(eq1.relay_pairs, std::min(robots, relays));
    // The same number of primary goals.
    const int primary_pairs = std::min(std::max(robots - relays, 0), primaries);
    EXPECT_EQ(two_phase.primary_pairs, primary_pairs);
    EXPECT_EQ(eq1.primary_pairs, primary_pairs);
    // Each is optimal for its own objective.
    EXPECT_LE(two_phase.relay_cost, eq1.relay_cost + 1e-9);
    if (relays > 0) {
      Eigen::MatrixXd d(robots, relays + primaries);
      d << relay, primary;
      const double scale = d.minCoeff() / relay.maxCoeff();
      EXPECT_LE(scale * eq1.relay_cost + eq1.primary_cost,
                scale * two_phase.relay_cost + two_phase.primary_cost + 1e-9);
    }
    // No robot left for primaries, or no primaries: the very same pairs.
    if (robots <= relays || primaries == 0 || relays == 0) {
      EXPECT_EQ(two_phase, eq1);
    }
    identical += two_phase == eq1 ? 1 : 0;
  }
  EXPECT_GT(identical, 250);  // most random instances agree pair for pair
}

TEST(RelayPriorityTest, EmptyInputs) {
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment a,
                       AssignWithRelayPriority(Eigen::MatrixXd(0, 2), Eigen::MatrixXd(0, 3)));
  EXPECT_THAT(a.relay_to_robot, ElementsAre(kUnassigned, kUnassigned));
  EXPECT_EQ(a.robot_to_relay.size(), 0u);
  ASSERT_OK_AND_ASSIGN(const RelayPriorityAssignment b,
                       AssignWithRelayPriorityEq1(Eigen::MatrixXd(2, 0), Eigen::MatrixXd(2, 0)));
  EXPECT_THAT(b.robot_to_primary, ElementsAre(kUnassigned, kUnassigned));
}

TEST(RelayPriorityTest, BadInput) {
  EXPECT_THAT(AssignWithRelayPriority(Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(3, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("relay_costs has 2 rows (robots)")));
  EXPECT_THAT(AssignWithRelayPriorityEq1(Eigen::MatrixXd::Ones(2, 1), Eigen::MatrixXd::Ones(3, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("primary_costs has 3")));
  Eigen::MatrixXd primary = Eigen::MatrixXd::Ones(2, 2);
  primary(1, 0) = std::nan("");
  EXPECT_THAT(AssignWithRelayPriority(Eigen::MatrixXd::Ones(2, 1), primary),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("primary_costs(1, 0) is NaN")));
  // Caught even when every robot goes to a relay and no primary phase runs.
  EXPECT_THAT(AssignWithRelayPriority(Eigen::MatrixXd::Ones(2, 2), primary),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("primary_costs(1, 0) is NaN")));
  Eigen::MatrixXd relay = Eigen::MatrixXd::Ones(2, 1);
  relay(0, 0) = -INFINITY;
  EXPECT_THAT(AssignWithRelayPriority(relay, Eigen::MatrixXd::Ones(2, 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("relay_costs(0, 0) is -inf")));
  EXPECT_THAT(AssignWithRelayPriorityEq1(Eigen::MatrixXd::Ones(2, 1), primary),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("primary_costs(1, 0) is nan")));
}

}  // namespace
}  // namespace relayplan
