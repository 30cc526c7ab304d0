#include "core/allocate/reassign.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace relayplan {

absl::StatusOr<int> CheapestRemainingTask(
    const Eigen::Ref<const Eigen::RowVectorXd, 0, Eigen::InnerStride<>>& task_costs,
    absl::Span<const int> remaining_tasks) {
  int best = kUnassigned;
  double best_cost = INFINITY;
  for (const int task : remaining_tasks) {
    if (task < 0 || task >= task_costs.size()) {
      return absl::InvalidArgumentError(
          absl::StrCat("reassign: remaining task ", task, " is outside [0, ", task_costs.size(), ")"));
    }
    const double c = task_costs[task];
    if (std::isnan(c) || c == -INFINITY) {
      return absl::InvalidArgumentError(absl::StrCat("reassign: cost of task ", task, " is ",
                                                     std::isnan(c) ? "NaN" : "-inf",
                                                     "; costs must be numbers or +inf (forbidden)"));
    }
    if (c < best_cost || (c == best_cost && c != INFINITY && task < best)) {
      best = task;
      best_cost = c;
    }
  }
  return best;
}

}  // namespace relayplan
