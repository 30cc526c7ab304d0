// Tour solvers on a cost matrix (paper Sect. 5.2.1, DESIGN.md "Ordering"):
// the travelling-salesman core of the sequential cluster orders S1–S8.
//
// A `TourProblem` is an n×n cost matrix, vertex 0 being the start (the base
// station); costs may be asymmetric (S3–S8 weight the cluster distances by the
// target's cost). A tour either returns to vertex 0 (`kClosed`) or is an open
// path from vertex 0 that visits every vertex once and ends anywhere
// (`kOpenPath`). Every solver of the family derives from `TourSolver` (the
// Drake solver-family pattern): the public non-virtual `Solve` validates the
// input, derives the stop condition, calls the protected virtual `DoSolve`,
// checks the answer and re-costs it.
//
//   solver                         guarantee          limit      time
//   HeldKarpTourSolver             exact (DP)         n <= 16    O(2^n n^2)
//   BranchAndBoundTourSolver       exact (B&B)        n <= 24    exponential
//   IteratedLocalSearchTourSolver  heuristic          any n      budget-bound
//   AutoTourSolver                 picks one of the above by n
//
// Costs. Every off-diagonal entry must be finite and >= 0 (a forbidden move
// is a large finite cost, which the caller chooses; infinities would make
// the local searches' deltas meaningless). The diagonal is ignored.
// Units are the caller's (metres for CD, dimensionless for products).
//
// Budgets. `TourOptions::time_budget` (default 50 ms, must be > 0; use
// `kNoTimeLimit` for none) and the optional caller's `StopCondition` bound
// the wall-clock time; `max_effort` (must be > 0) bounds the work in
// solver-specific deterministic units (see each solver). With the time budget
// disabled and no stop condition, every solver is deterministic: the same
// input gives the same answer. When a budget or the effort limit runs out, a
// solver returns the best tour it has (at worst nearest neighbour) with
// `proven_optimal = false` and an OK status: running out of budget is an
// outcome, not an error.
//
// Status codes of `Solve`:
//   InvalidArgument  non-square or empty matrix, a negative / NaN / infinite
//                    off-diagonal cost, time_budget <= 0, max_effort <= 0,
//                    n above the solver's limit; the message names the field.
//   Cancelled        the caller's stop condition reported cancellation.
//   Internal         a solver produced something that is not a permutation
//                    starting at 0 (a bug).
//
// Thread safety: solvers hold only their immutable parameters; `Solve` is
// const and may be called from several threads at once.
#ifndef RELAYPLAN_CORE_ORDER_TOUR_SOLVER_H_
#define RELAYPLAN_CORE_ORDER_TOUR_SOLVER_H_

#include <chrono>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/stop_condition.h"

namespace relayplan {

enum class TourKind : uint8_t {
  kClosed = 0,    // 0 -> ... -> 0, the return edge counts
  kOpenPath = 1,  // 0 -> ..., ending at any vertex, no return edge
};

struct TourProblem {
  // costs(i, j): the cost of going from vertex i to vertex j. n×n, n >= 1.
  Eigen::MatrixXd costs;
  TourKind kind = TourKind::kClosed;
};

// No wall-clock limit (only max_effort and the caller's stop condition).
inline constexpr std::chrono::nanoseconds kNoTimeLimit = std::chrono::nanoseconds::max();
inline constexpr int64_t kUnlimitedEffort = std::numeric_limits<int64_t>::max();

struct TourOptions {
  // Wall-clock budget of this solve, > 0; kNoTimeLimit disables it.
  std::chrono::nanoseconds time_budget = std::chrono::milliseconds(50);
  // Deterministic work limit, > 0, in the solver's units (DP: states
  // expanded; B&B: nodes; ILS: perturbation kicks).
  int64_t max_effort = kUnlimitedEffort;
  // The caller's deadline and cancellation (e.g. the request's); the solve
  // stops at the earlier of it and time_budget. Not owned; may be null.
  const StopCondition* stop = nullptr;
  // Seed of the randomised heuristics (deterministic for a fixed seed).
  uint64_t seed = 1;
};

// Why a solver stopped.
enum class TourStop : uint8_t {
  kCompleted = 0,    // the algorithm finished (exact: optimum proven)
  kEffortLimit = 1,  // max_effort reached
  kTimeBudget = 2,   // time_budget or the caller's deadline reached
};

struct TourResult {
  std::vector<int> order;  // a permutation of 0..n-1 with order[0] == 0
  double cost = 0.0;       // of `order` under the problem's kind
  bool proven_optimal = false;
  TourStop stop = TourStop::kCompleted;
  int64_t effort = 0;                 // work spent, in the solver's units
  std::chrono::nanoseconds elapsed{0};  // wall-clock time of Solve
  std::string_view solver;            // the name of the solver that answered
};

// The cost of visiting `order` (a permutation starting at 0) under `kind`.
[[nodiscard]] double TourCost(const Eigen::MatrixXd& costs, absl::Span<const int> order, TourKind kind);

// Checks a problem and options as `Solve` does (InvalidArgument naming the
// field), without the solver-specific size limit.
[[nodiscard]] absl::Status ValidateTourInput(const TourProblem& problem, const TourOptions& options);

// The nearest-neighbour order from vertex 0 (ties: smaller index). O(n^2).
[[nodiscard]] std::vector<int> NearestNeighbourOrder(const Eigen::MatrixXd& costs);

class TourSolver {
 public:
  virtual ~TourSolver() = default;

  // Validates, solves within the options' budgets, and re-costs the answer.
  [[nodiscard]] absl::StatusOr<TourResult> Solve(const TourProblem& problem,
                                                 const TourOptions& options = {}) const;

  // A short stable name, e.g. "held_karp".
  [[nodiscard]] virtual std::string_view name() const = 0;
  // The largest n this solver accepts.
  [[nodiscard]] virtual int max_vertices() const { return std::numeric_limits<int>::max(); }

 protected:
  TourSolver() = default;

  // Called with validated input and n <= max_vertices(). `stop` combines the
  // time budget and the caller's condition. Fills order, proven_optimal,
  // stop and effort; `Solve` fills cost, elapsed and solver.
  [[nodiscard]] virtual absl::StatusOr<TourResult> DoSolve(const TourProblem& problem,
                                                           const TourOptions& options,
                                                           const StopCondition& stop) const = 0;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_TOUR_SOLVER_H_
