#include "core/order/tour_solver.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace relayplan {

double TourCost(const Eigen::MatrixXd& costs, absl::Span<const int> order, TourKind kind) {
  double total = 0.0;
  for (size_t k = 1; k < order.size(); ++k) total += costs(order[k - 1], order[k]);
  if (kind == TourKind::kClosed && order.size() > 1) total += costs(order.back(), order.front());
  return total;
}

absl::Status ValidateTourInput(const TourProblem& problem, const TourOptions& options) {
  const Eigen::MatrixXd& costs = problem.costs;
  if (costs.rows() == 0 || costs.cols() == 0) {
    return absl::InvalidArgumentError("problem.costs: n = 0, a tour needs at least one vertex");
  }
  if (costs.rows() != costs.cols()) {
    return absl::InvalidArgumentError(absl::StrCat("problem.costs: the matrix must be square, got ",
                                                   costs.rows(), "x", costs.cols()));
  }
  if (problem.kind != TourKind::kClosed && problem.kind != TourKind::kOpenPath) {
    return absl::InvalidArgumentError("problem.kind: unknown tour kind");
  }
  const Eigen::Index n = costs.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if (i == j) continue;
      const double c = costs(i, j);
      if (!std::isfinite(c) || c < 0.0) {
        return absl::InvalidArgumentError(absl::StrCat("problem.costs(", i, ", ", j, ") = ", c,
                                                       ": costs must be finite and >= 0"));
      }
    }
  }
  if (options.time_budget <= std::chrono::nanoseconds::zero()) {
    return absl::InvalidArgumentError(absl::StrCat("options.time_budget must be > 0, got ",
                                                   options.time_budget.count(), " ns"));
  }
  if (options.max_effort <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.max_effort must be > 0, got ", options.max_effort));
  }
  return absl::OkStatus();
}

std::vector<int> NearestNeighbourOrder(const Eigen::MatrixXd& costs) {
  const int n = static_cast<int>(costs.rows());
  std::vector<int> order;
  order.reserve(n);
  std::vector<char> used(n, 0);
  int current = 0;
  used[0] = 1;
  order.push_back(0);
  for (int step = 1; step < n; ++step) {
    int best = -1;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (used[j]) continue;
      const double c = costs(current, j);
      if (best < 0 || c < best_cost) {
        best = j;
        best_cost = c;
      }
    }
    used[best] = 1;
    order.push_back(best);
    current = best;
  }
  return order;
}

absl::StatusOr<TourResult> TourSolver::Solve(const TourProblem& problem,
                                             const TourOptions& options) const {
  const auto start = StopCondition::Clock::now();
  RELAYPLAN_RETURN_IF_ERROR(ValidateTourInput(problem, options));
  const int n = static_cast<int>(problem.costs.rows());
  if (n > max_vertices()) {
    return absl::InvalidArgumentError(absl::StrCat("problem.costs: n = ", n, " exceeds the limit of ",
                                                   std::string(name()), " (", max_vertices(), " vertices)"));
  }
  StopCondition stop;
  if (options.time_budget == kNoTimeLimit) {
    if (options.stop != nullptr) stop = *options.stop;
  } else {
    stop = options.stop != nullptr ? options.stop->Narrowed(options.time_budget)
                                   : StopCondition::WithTimeout(options.time_budget);
  }

  RELAYPLAN_ASSIGN_OR_RETURN(TourResult result, DoSolve(problem, options, stop));

  if (options.stop != nullptr && options.stop->ShouldStop() &&
      options.stop->Status().code() == absl::StatusCode::kCancelled) {
    return options.stop->Status();
  }
  if (static_cast<int>(result.order.size()) != n || result.order.empty() || result.order[0] != 0) {
    return absl::InternalError(absl::StrCat(std::string(name()), " returned an order that does not start at 0"));
  }
  std::vector<char> seen(n, 0);
  for (int v : result.order) {
    if (v < 0 || v >= n || seen[v]) {
      return absl::InternalError(absl::StrCat(std::string(name()), " returned an order that is not a permutation"));
    }
    seen[v] = 1;
  }
  result.cost = TourCost(problem.costs, result.order, problem.kind);
  if (result.solver.empty()) result.solver = name();
  result.elapsed = std::chrono::duration_cast<std::chrono::nanoseconds>(StopCondition::Clock::now() - start);
  return result;
}

}  // namespace relayplan
