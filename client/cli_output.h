// relayctl's human summaries of the response messages: a few lines each,
// with the stage timings of Metrics, for people; scripts use --json.
//
// Thread safety: free functions.
#ifndef RELAYPLAN_CLIENT_CLI_OUTPUT_H_
#define RELAYPLAN_CLIENT_CLI_OUTPUT_H_

#include <string>

#include "relayplan/v1/planner_service.pb.h"

namespace relayplan::client {

[[nodiscard]] std::string SummariseMetrics(const relayplan::v1::Metrics& metrics);
[[nodiscard]] std::string SummariseTree(const relayplan::v1::RelayTree& tree);
[[nodiscard]] std::string SummariseOrder(const relayplan::v1::ClusterOrder& order);
[[nodiscard]] std::string SummarisePlan(const relayplan::v1::Plan& plan, int goals);

[[nodiscard]] std::string Summarise(const relayplan::v1::ComputeRelayTreeResponse& response);
[[nodiscard]] std::string Summarise(const relayplan::v1::OrderClustersResponse& response);
[[nodiscard]] std::string Summarise(const relayplan::v1::AllocateResponse& response, int goals);
[[nodiscard]] std::string Summarise(const relayplan::v1::PlanDeploymentResponse& response);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_CLI_OUTPUT_H_
