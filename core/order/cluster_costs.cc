#include "core/order/cluster_costs.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace relayplan {
namespace {

Eigen::VectorXd NormaliseToMax(const Eigen::VectorXd& values) {
  const double max = values.size() > 0 ? values.maxCoeff() : 0.0;
  if (max <= 0.0) return Eigen::VectorXd::Ones(values.size());
  return values / max;
}

}  // namespace

absl::Status ValidateClusterCosts(const ClusterCosts& costs, int clusters) {
  const Eigen::Index vertices = clusters + 1;
  if (costs.distance.rows() != vertices || costs.distance.cols() != vertices) {
    return absl::InvalidArgumentError(absl::StrCat("costs.distance must be ", vertices, "x", vertices,
                                                   " (the BS and ", clusters, " clusters), got ",
                                                   costs.distance.rows(), "x", costs.distance.cols()));
  }
  for (Eigen::Index i = 0; i < vertices; ++i) {
    for (Eigen::Index j = 0; j < vertices; ++j) {
      const double d = costs.distance(i, j);
      if (i != j && (!std::isfinite(d) || d < 0.0)) {
        return absl::InvalidArgumentError(
            absl::StrCat("costs.distance(", i, ", ", j, ") = ", d, ": distances must be finite and >= 0"));
      }
    }
  }
  for (const auto& [vector, name] : {std::pair{&costs.mean_goal_distance, "costs.mean_goal_distance"},
                                     std::pair{&costs.worst_goal_distance, "costs.worst_goal_distance"}}) {
    if (vector->size() != clusters) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, " must have one value per cluster (", clusters, "), got ", vector->size()));
    }
    for (Eigen::Index k = 0; k < clusters; ++k) {
      if (!std::isfinite((*vector)(k)) || (*vector)(k) < 0.0) {
        return absl::InvalidArgumentError(absl::StrCat(name, "(", k, ") = ", (*vector)(k), " must be finite and >= 0"));
      }
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<ClusterCosts> MakeClusterCosts(Eigen::MatrixXd distance,
                                              absl::Span<const std::vector<double>> goal_distances) {
  const int clusters = static_cast<int>(goal_distances.size());
  ClusterCosts costs;
  costs.distance = std::move(distance);
  costs.mean_goal_distance = Eigen::VectorXd::Zero(clusters);
  costs.worst_goal_distance = Eigen::VectorXd::Zero(clusters);
  for (int k = 0; k < clusters; ++k) {
    double sum = 0.0, worst = 0.0;
    for (double d : goal_distances[k]) {
      if (!std::isfinite(d) || d < 0.0) {
        return absl::InvalidArgumentError(
            absl::StrCat("goal_distances[", k, "] holds ", d, ": distances must be finite and >= 0"));
      }
      sum += d;
      worst = std::max(worst, d);
    }
    if (!goal_distances[k].empty()) costs.mean_goal_distance(k) = sum / static_cast<double>(goal_distances[k].size());
    costs.worst_goal_distance(k) = worst;
  }
  if (absl::Status status = ValidateClusterCosts(costs, clusters); !status.ok()) return status;
  return costs;
}

Eigen::VectorXd RequiredRelaysCost(const RelayTree& tree, int robots) {
  const int clusters = static_cast<int>(tree.clusters.size());
  Eigen::VectorXd ra(clusters);
  for (int k = 0; k < clusters; ++k) {
    ra(k) = static_cast<double>(tree.clusters[k].relays_required() + 1) / static_cast<double>(robots);
  }
  return ra;
}

NormalisedClusterCosts NormaliseClusterCosts(const RelayTree& tree, const ClusterCosts& costs, int robots) {
  const int clusters = static_cast<int>(tree.clusters.size());
  NormalisedClusterCosts out;
  Eigen::MatrixXd off_diagonal = costs.distance;
  off_diagonal.diagonal().setZero();
  const double max_distance = off_diagonal.size() > 0 ? off_diagonal.maxCoeff() : 0.0;
  out.distance = max_distance > 0.0 ? Eigen::MatrixXd(off_diagonal / max_distance)
                                    : Eigen::MatrixXd::Ones(off_diagonal.rows(), off_diagonal.cols());
  out.distance.diagonal().setZero();
  out.required_relays = NormaliseToMax(RequiredRelaysCost(tree, robots));
  Eigen::VectorXd primaries(clusters);
  for (int k = 0; k < clusters; ++k) primaries(k) = static_cast<double>(tree.clusters[k].goals.size());
  out.primaries = NormaliseToMax(primaries);
  out.mean_cost = NormaliseToMax(costs.mean_goal_distance);
  out.worst_cost = NormaliseToMax(costs.worst_goal_distance);
  return out;
}

}  // namespace relayplan
