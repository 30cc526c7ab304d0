// The ordering strategies of relayplan.v1.Strategy by name (DESIGN.md
// "Service": the CLI takes S1..S8, C1..C9 and auto), and the conversions
// with core's Strategy, ClusterGraphKind and ChainPolicy
// (core/order/strategy.h). Core has no AUTO value: AUTO is the absence of a
// strategy (std::nullopt), as in core/planner's PlanRequest.
//
// Thread safety: free functions.
#ifndef RELAYPLAN_PROTO_API_STRATEGY_H_
#define RELAYPLAN_PROTO_API_STRATEGY_H_

#include <optional>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/order/strategy.h"
#include "relayplan/v1/common.pb.h"
#include "relayplan/v1/order.pb.h"

namespace relayplan::api {

// Accepts, case-insensitively, the short names "S1".."S8", "C1".."C9" and
// "auto", and the enum names with or without the "STRATEGY_" prefix
// ("STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS", "c1_relay_level_lowest_chains"):
// core's ParseStrategy plus "auto" / "STRATEGY_AUTO".
// InvalidArgument naming the accepted forms otherwise (and for UNSPECIFIED).
[[nodiscard]] absl::StatusOr<relayplan::v1::Strategy> ParseStrategy(std::string_view text);

// "S1".."S8", "C1".."C9", "LS", "auto"; "" for UNSPECIFIED and unknown values.
[[nodiscard]] std::string_view StrategyShortName(relayplan::v1::Strategy strategy);

// S1..S8 and LS (sequential orders).
[[nodiscard]] bool IsSequentialStrategy(relayplan::v1::Strategy strategy);
// C1..C9.
[[nodiscard]] bool IsConcurrentStrategy(relayplan::v1::Strategy strategy);

// Core <-> wire. FromProto gives nullopt for AUTO, UNSPECIFIED and unknown
// values (check IsSequentialStrategy/IsConcurrentStrategy first to tell them
// apart).
[[nodiscard]] relayplan::v1::Strategy ToProto(Strategy strategy);
[[nodiscard]] std::optional<Strategy> FromProto(relayplan::v1::Strategy strategy);
[[nodiscard]] relayplan::v1::ClusterGraphKind ToProto(ClusterGraphKind kind);
[[nodiscard]] relayplan::v1::ChainPolicy ToProto(ChainPolicy policy);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_STRATEGY_H_
