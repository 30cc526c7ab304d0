#include "core/allocate/relay_priority.h"

#include <cmath>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"

namespace relayplan {
namespace {

absl::Status CheckSameRobots(const Eigen::Ref<const Eigen::MatrixXd>& relay_costs,
                             const Eigen::Ref<const Eigen::MatrixXd>& primary_costs) {
  if (relay_costs.rows() != primary_costs.rows()) {
    return absl::InvalidArgumentError(absl::StrCat("relay priority: relay_costs has ", relay_costs.rows(),
                                                   " rows (robots) but primary_costs has ",
                                                   primary_costs.rows()));
  }
  return absl::OkStatus();
}

// NaN and -inf are never costs; +inf (unreachable) is.
absl::Status CheckEntries(const Eigen::Ref<const Eigen::MatrixXd>& costs, const char* name) {
  for (Eigen::Index c = 0; c < costs.cols(); ++c) {
    for (Eigen::Index r = 0; r < costs.rows(); ++r) {
      const double x = costs(r, c);
      if (std::isnan(x) || x == -INFINITY) {
        return absl::InvalidArgumentError(absl::StrCat("relay priority: ", name, "(", r, ", ", c, ") is ",
                                                       std::isnan(x) ? "NaN" : "-inf",
                                                       "; costs must be numbers or +inf (unreachable)"));
      }
    }
  }
  return absl::OkStatus();
}

RelayPriorityAssignment Empty(int robots, int relays, int primaries) {
  RelayPriorityAssignment result;
  result.relay_to_robot.assign(relays, kUnassigned);
  result.primary_to_robot.assign(primaries, kUnassigned);
  result.robot_to_relay.assign(robots, kUnassigned);
  result.robot_to_primary.assign(robots, kUnassigned);
  return result;
}

}  // namespace

absl::StatusOr<RelayPriorityAssignment> AssignWithRelayPriority(
    const Eigen::Ref<const Eigen::MatrixXd>& relay_costs,
    const Eigen::Ref<const Eigen::MatrixXd>& primary_costs, const StopCondition& stop) {
  RELAYPLAN_RETURN_IF_ERROR(CheckSameRobots(relay_costs, primary_costs));
  RELAYPLAN_RETURN_IF_ERROR(CheckEntries(relay_costs, "relay_costs"));
  RELAYPLAN_RETURN_IF_ERROR(CheckEntries(primary_costs, "primary_costs"));
  const int robots = static_cast<int>(relay_costs.rows());
  RelayPriorityAssignment result =
      Empty(robots, static_cast<int>(relay_costs.cols()), static_cast<int>(primary_costs.cols()));

  RELAYPLAN_ASSIGN_OR_RETURN(const Assignment relays, SolveLinearAssignment(relay_costs, stop));
  result.robot_to_relay = relays.row_to_col;
  result.relay_to_robot = relays.col_to_row;
  result.relay_cost = relays.total_cost;
  result.relay_pairs = relays.pair_count;

  std::vector<int> left;  // robots without a relay, ascending
  for (int r = 0; r < robots; ++r) {
    if (relays.row_to_col[r] == kUnassigned) left.push_back(r);
  }
  Eigen::MatrixXd rest(static_cast<Eigen::Index>(left.size()), primary_costs.cols());
  for (size_t k = 0; k < left.size(); ++k)
    rest.row(static_cast<Eigen::Index>(k)) = primary_costs.row(left[k]);
  RELAYPLAN_ASSIGN_OR_RETURN(const Assignment primaries, SolveLinearAssignment(rest, stop));
  for (size_t k = 0; k < left.size(); ++k) {
    const int task = primaries.row_to_col[k];
    if (task == kUnassigned) continue;
    result.robot_to_primary[left[k]] = task;
    result.primary_to_robot[task] = left[k];
  }
  result.primary_cost = primaries.total_cost;
  result.primary_pairs = primaries.pair_count;
  return result;
}

absl::StatusOr<RelayPriorityAssignment> AssignWithRelayPriorityEq1(
    const Eigen::Ref<const Eigen::MatrixXd>& relay_costs,
    const Eigen::Ref<const Eigen::MatrixXd>& primary_costs, const StopCondition& stop) {
  RELAYPLAN_RETURN_IF_ERROR(CheckSameRobots(relay_costs, primary_costs));
  const int robots = static_cast<int>(relay_costs.rows());
  const int relays = static_cast<int>(relay_costs.cols());
  const int primaries = static_cast<int>(primary_costs.cols());
  RelayPriorityAssignment result = Empty(robots, relays, primaries);

  Eigen::MatrixXd d(robots, relays + primaries);
  d << relay_costs, primary_costs;
  for (Eigen::Index c = 0; c < d.cols(); ++c) {
    for (Eigen::Index r = 0; r < d.rows(); ++r) {
      if (!std::isfinite(d(r, c))) {
        const bool relay = c < relays;
        return absl::InvalidArgumentError(
            absl::StrCat("relay priority eq. (1): ", relay ? "relay_costs(" : "primary_costs(", r, ", ",
                         relay ? c : c - relays, ") is ", d(r, c), "; eq. (1) needs finite costs"));
      }
    }
  }
  if (d.size() == 0) return result;
  if (relays > 0) {
    const double min_d = d.minCoeff();
    if (!(min_d > 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("relay priority eq. (1): min(D) = ", min_d, "; eq. (1) needs min(D) > 0"));
    }
    const double max_relay = relay_costs.maxCoeff();
    d.leftCols(relays) = relay_costs * (min_d / max_relay);
  }

  RELAYPLAN_ASSIGN_OR_RETURN(const Assignment joint, SolveLinearAssignment(d, stop));
  for (int r = 0; r < robots; ++r) {
    const int c = joint.row_to_col[r];
    if (c == kUnassigned) continue;
    if (c < relays) {
      result.robot_to_relay[r] = c;
      result.relay_to_robot[c] = r;
      result.relay_cost += relay_costs(r, c);
      ++result.relay_pairs;
    } else {
      result.robot_to_primary[r] = c - relays;
      result.primary_to_robot[c - relays] = r;
      result.primary_cost += primary_costs(r, c - relays);
      ++result.primary_pairs;
    }
  }
  return result;
}

}  // namespace relayplan
