// The ordering strategies of relayplan.v1.Strategy by name (DESIGN.md
// "Service": the CLI takes S1..S8, C1..C9 and auto).
//
// Core has no strategy type yet (core/order is being written); when it
// lands, its FromProto/ToProto pair goes here.
//
// Thread safety: free functions.
#ifndef RELAYPLAN_PROTO_API_STRATEGY_H_
#define RELAYPLAN_PROTO_API_STRATEGY_H_

#include <string_view>

#include "absl/status/statusor.h"
#include "relayplan/v1/common.pb.h"

namespace relayplan::api {

// Accepts, case-insensitively, the short names "S1".."S8", "C1".."C9" and
// "auto", and the enum names with or without the "STRATEGY_" prefix
// ("STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS", "c1_relay_level_lowest_chains").
// InvalidArgument naming the accepted forms otherwise (and for UNSPECIFIED).
[[nodiscard]] absl::StatusOr<relayplan::v1::Strategy> ParseStrategy(std::string_view text);

// "S1".."S8", "C1".."C9", "auto"; "" for UNSPECIFIED and unknown values.
[[nodiscard]] std::string_view StrategyShortName(relayplan::v1::Strategy strategy);

// S1..S8.
[[nodiscard]] bool IsSequentialStrategy(relayplan::v1::Strategy strategy);
// C1..C9.
[[nodiscard]] bool IsConcurrentStrategy(relayplan::v1::Strategy strategy);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_STRATEGY_H_
