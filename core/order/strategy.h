// The cluster-visit strategies of the paper's Table 1 (Sect. 5.2) as named
// values, their short names (S1…S8, C1…C9) and their parts: a sequential
// cost, or a concurrent cluster graph (RL, DL, RDL) with a chain-extension
// policy (LC, MC, MP).
//
//   S1 CD          S5 CD̄×CMD̄          C1 RL-LC  C4 DL-LC  C7 RDL-LC
//   S2 RA          S6 CD̄×CWD̄          C2 RL-MC  C5 DL-MC  C8 RDL-MC
//   S3 CD̄×RA̅       S7 CD̄×PA̅×CMD̄       C3 RL-MP  C6 DL-MP  C9 RDL-MP
//   S4 CD̄×PA̅       S8 CD̄×PA̅×CWD̄
//
// LS (local search, not in the paper) is a sequential order found by
// simulating: the best executed of S1-S8 improved by relocate / swap moves
// with the executor's mission time as the cost (core/order/sequence_search.h,
// core/planner/pipeline.h). It needs the executor, so only PlanDeployment
// runs it; OrderClusters refuses it. AllStrategies() is the paper's 17.
//
// AUTO (pick the best by simulating) is not an ordering: it needs the
// executor, so ParseStrategy refuses it with InvalidArgument.
//
// Thread safety: pure functions.
#ifndef RELAYPLAN_CORE_ORDER_STRATEGY_H_
#define RELAYPLAN_CORE_ORDER_STRATEGY_H_

#include <cstdint>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace relayplan {

enum class Strategy : uint8_t {
  kS1ClusterDistance = 1,
  kS2RequiredRelays = 2,
  kS3DistanceXRelays = 3,
  kS4DistanceXPrimaries = 4,
  kS5DistanceXMeanCost = 5,
  kS6DistanceXWorstCost = 6,
  kS7DistanceXPrimariesXMeanCost = 7,
  kS8DistanceXPrimariesXWorstCost = 8,
  kC1RelayLevelLowestChains = 9,
  kC2RelayLevelMostChains = 10,
  kC3RelayLevelMostPrimaries = 11,
  kC4DistanceLevelLowestChains = 12,
  kC5DistanceLevelMostChains = 13,
  kC6DistanceLevelMostPrimaries = 14,
  kC7RelayDistanceLevelLowestChains = 15,
  kC8RelayDistanceLevelMostChains = 16,
  kC9RelayDistanceLevelMostPrimaries = 17,
  kLSLocalSearch = 18,
};

// How the concurrent cluster graph is built (DESIGN.md "Concurrent strategies").
enum class ClusterGraphKind : uint8_t {
  kRelayLevel = 0,          // RL
  kDistanceLevel = 1,       // DL
  kRelayDistanceLevel = 2,  // RDL
};

// Which chains the execution opens when robots become free.
enum class ChainPolicy : uint8_t {
  kLowestLevelChains = 0,  // LC: eligible clusters of the lowest unfinished level
  kMostChains = 1,         // MC: eligible clusters of any level, as many as fit
  kMostPrimaries = 2,      // MP: one open cluster, the one with most unserved goals
};

// The paper's strategies, S1…S8 then C1…C9 (not LS).
[[nodiscard]] const std::vector<Strategy>& AllStrategies();

// "S1" … "C9", "LS".
[[nodiscard]] std::string_view StrategyShortName(Strategy strategy);
// "S1_CLUSTER_DISTANCE" … "C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES", "LS_LOCAL_SEARCH".
[[nodiscard]] std::string_view StrategyName(Strategy strategy);
[[nodiscard]] std::string_view ClusterGraphKindName(ClusterGraphKind kind);  // "RL", "DL", "RDL"
[[nodiscard]] std::string_view ChainPolicyName(ChainPolicy policy);          // "LC", "MC", "MP"

// Case-insensitive: the short name ("s3"), the long name
// ("S3_DISTANCE_X_RELAYS"), or the API's ("STRATEGY_S3_DISTANCE_X_RELAYS").
// InvalidArgument naming "strategy" for anything else, including AUTO.
[[nodiscard]] absl::StatusOr<Strategy> ParseStrategy(std::string_view text);

// S1…S8 and LS.
[[nodiscard]] bool IsSequential(Strategy strategy);
// LS: the order needs the executor (PlanDeployment only).
[[nodiscard]] bool NeedsExecutor(Strategy strategy);
[[nodiscard]] bool IsValidStrategy(Strategy strategy);
// For concurrent strategies (C1…C9); unspecified for sequential ones.
[[nodiscard]] ClusterGraphKind GraphKindOf(Strategy strategy);
[[nodiscard]] ChainPolicy PolicyOf(Strategy strategy);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_STRATEGY_H_
