// Reference solutions for the assignment tests: enumerate every injection.
#ifndef RELAYPLAN_TESTS_UNIT_ALLOCATE_BRUTE_FORCE_H_
#define RELAYPLAN_TESTS_UNIT_ALLOCATE_BRUTE_FORCE_H_

#include <cmath>
#include <random>
#include <vector>

#include "Eigen/Core"

namespace relayplan::testing {

// The best (pair count, then cost) over all injective pairings of rows and
// columns that use finite entries only.
struct BruteForceOptimum {
  int pairs = 0;
  double cost = 0.0;
};

class BruteForceSolver {
 public:
  explicit BruteForceSolver(const Eigen::MatrixXd& costs)
      : costs_(costs.rows() <= costs.cols() ? costs : Eigen::MatrixXd(costs.transpose())),
        used_(costs_.cols(), false) {}

  BruteForceOptimum Solve() {
    best_ = {-1, 0.0};
    Recurse(0, 0, 0.0);
    return best_;
  }

 private:
  bool Better(int pairs, double cost) const {
    if (pairs != best_.pairs) return pairs > best_.pairs;
    return cost < best_.cost - 1e-9 * (1.0 + std::abs(best_.cost));
  }

  void Recurse(int row, int pairs, double cost) {
    const int rows = static_cast<int>(costs_.rows());
    if (pairs + (rows - row) < best_.pairs) return;  // cannot reach the best count
    if (row == rows) {
      if (Better(pairs, cost)) best_ = {pairs, cost};
      return;
    }
    for (int c = 0; c < costs_.cols(); ++c) {
      if (used_[c] || std::isinf(costs_(row, c))) continue;
      used_[c] = true;
      Recurse(row + 1, pairs + 1, cost + costs_(row, c));
      used_[c] = false;
    }
    Recurse(row + 1, pairs, cost);  // this row takes nothing
  }

  Eigen::MatrixXd costs_;
  std::vector<bool> used_;
  BruteForceOptimum best_;
};

inline BruteForceOptimum BruteForce(const Eigen::MatrixXd& costs) { return BruteForceSolver(costs).Solve(); }

// How the random test matrices are drawn.
enum class CostKind { kUniform, kSmallIntegers, kNegativeIntegers };

inline Eigen::MatrixXd RandomCosts(std::mt19937& rng, int rows, int cols, CostKind kind,
                                   double infinite_fraction) {
  std::uniform_real_distribution<double> uniform(0.0, 10.0);
  std::uniform_int_distribution<int> small(0, 3);
  std::uniform_int_distribution<int> signed_small(-4, 4);
  std::bernoulli_distribution infinite(infinite_fraction);
  Eigen::MatrixXd m(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) {
      switch (kind) {
        case CostKind::kUniform:
          m(r, c) = uniform(rng);
          break;
        case CostKind::kSmallIntegers:
          m(r, c) = small(rng);
          break;
        case CostKind::kNegativeIntegers:
          m(r, c) = signed_small(rng);
          break;
      }
      if (infinite(rng)) m(r, c) = INFINITY;
    }
  }
  return m;
}

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_UNIT_ALLOCATE_BRUTE_FORCE_H_
