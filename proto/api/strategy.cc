#include "proto/api/strategy.h"

#include <string>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace relayplan::api {
namespace {

struct Entry {
  relayplan::v1::Strategy strategy;
  std::string_view short_name;
};

constexpr Entry kEntries[] = {
    {relayplan::v1::STRATEGY_AUTO, "auto"},
    {relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE, "S1"},
    {relayplan::v1::STRATEGY_S2_REQUIRED_RELAYS, "S2"},
    {relayplan::v1::STRATEGY_S3_DISTANCE_X_RELAYS, "S3"},
    {relayplan::v1::STRATEGY_S4_DISTANCE_X_PRIMARIES, "S4"},
    {relayplan::v1::STRATEGY_S5_DISTANCE_X_MEAN_COST, "S5"},
    {relayplan::v1::STRATEGY_S6_DISTANCE_X_WORST_COST, "S6"},
    {relayplan::v1::STRATEGY_S7_DISTANCE_X_PRIMARIES_X_MEAN_COST, "S7"},
    {relayplan::v1::STRATEGY_S8_DISTANCE_X_PRIMARIES_X_WORST_COST, "S8"},
    {relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, "C1"},
    {relayplan::v1::STRATEGY_C2_RELAY_LEVEL_MOST_CHAINS, "C2"},
    {relayplan::v1::STRATEGY_C3_RELAY_LEVEL_MOST_PRIMARIES, "C3"},
    {relayplan::v1::STRATEGY_C4_DISTANCE_LEVEL_LOWEST_CHAINS, "C4"},
    {relayplan::v1::STRATEGY_C5_DISTANCE_LEVEL_MOST_CHAINS, "C5"},
    {relayplan::v1::STRATEGY_C6_DISTANCE_LEVEL_MOST_PRIMARIES, "C6"},
    {relayplan::v1::STRATEGY_C7_RELAY_DISTANCE_LEVEL_LOWEST_CHAINS, "C7"},
    {relayplan::v1::STRATEGY_C8_RELAY_DISTANCE_LEVEL_MOST_CHAINS, "C8"},
    {relayplan::v1::STRATEGY_C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES, "C9"},
    {relayplan::v1::STRATEGY_LS_LOCAL_SEARCH, "LS"},
};

}  // namespace

absl::StatusOr<relayplan::v1::Strategy> ParseStrategy(std::string_view text) {
  const std::string upper = absl::AsciiStrToUpper(absl::string_view(text.data(), text.size()));
  if (upper == "AUTO" || upper == "STRATEGY_AUTO") return relayplan::v1::STRATEGY_AUTO;
  if (absl::StatusOr<Strategy> core = ::relayplan::ParseStrategy(text); core.ok()) return ToProto(*core);
  return absl::InvalidArgumentError(
      absl::StrCat("unknown strategy \"", absl::string_view(text.data(), text.size()),
                   "\"; use S1..S8, C1..C9, LS, auto, or an enum name such as STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS"));
}

std::string_view StrategyShortName(relayplan::v1::Strategy strategy) {
  for (const Entry& entry : kEntries) {
    if (entry.strategy == strategy) return entry.short_name;
  }
  return "";
}

bool IsSequentialStrategy(relayplan::v1::Strategy strategy) {
  return (strategy >= relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE &&
          strategy <= relayplan::v1::STRATEGY_S8_DISTANCE_X_PRIMARIES_X_WORST_COST) ||
         strategy == relayplan::v1::STRATEGY_LS_LOCAL_SEARCH;
}

bool IsConcurrentStrategy(relayplan::v1::Strategy strategy) {
  return strategy >= relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS &&
         strategy <= relayplan::v1::STRATEGY_C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES;
}

// The wire enum lists S1..C9 in core's order, one after AUTO.
static_assert(static_cast<int>(Strategy::kS1ClusterDistance) + 1 == relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE);
static_assert(static_cast<int>(Strategy::kC1RelayLevelLowestChains) + 1 ==
              relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
static_assert(static_cast<int>(Strategy::kC9RelayDistanceLevelMostPrimaries) + 1 ==
              relayplan::v1::STRATEGY_C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES);
static_assert(static_cast<int>(Strategy::kLSLocalSearch) + 1 == relayplan::v1::STRATEGY_LS_LOCAL_SEARCH);

relayplan::v1::Strategy ToProto(Strategy strategy) {
  if (!IsValidStrategy(strategy)) return relayplan::v1::STRATEGY_UNSPECIFIED;
  return static_cast<relayplan::v1::Strategy>(static_cast<int>(strategy) + 1);
}

std::optional<Strategy> FromProto(relayplan::v1::Strategy strategy) {
  if (!IsSequentialStrategy(strategy) && !IsConcurrentStrategy(strategy)) return std::nullopt;
  return static_cast<Strategy>(static_cast<int>(strategy) - 1);
}

relayplan::v1::ClusterGraphKind ToProto(ClusterGraphKind kind) {
  switch (kind) {
    case ClusterGraphKind::kRelayLevel: return relayplan::v1::CLUSTER_GRAPH_KIND_RELAY_LEVEL;
    case ClusterGraphKind::kDistanceLevel: return relayplan::v1::CLUSTER_GRAPH_KIND_DISTANCE_LEVEL;
    case ClusterGraphKind::kRelayDistanceLevel: return relayplan::v1::CLUSTER_GRAPH_KIND_RELAY_DISTANCE_LEVEL;
  }
  return relayplan::v1::CLUSTER_GRAPH_KIND_UNSPECIFIED;
}

relayplan::v1::ChainPolicy ToProto(ChainPolicy policy) {
  switch (policy) {
    case ChainPolicy::kLowestLevelChains: return relayplan::v1::CHAIN_POLICY_LOWEST_LEVEL_CHAINS;
    case ChainPolicy::kMostChains: return relayplan::v1::CHAIN_POLICY_MOST_CHAINS;
    case ChainPolicy::kMostPrimaries: return relayplan::v1::CHAIN_POLICY_MOST_PRIMARIES;
  }
  return relayplan::v1::CHAIN_POLICY_UNSPECIFIED;
}

}  // namespace relayplan::api
