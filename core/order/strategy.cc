#include "core/order/strategy.h"

#include <array>
#include <cctype>
#include <string>

#include "absl/strings/str_cat.h"

namespace relayplan {
namespace {

struct Entry {
  Strategy strategy;
  std::string_view short_name;
  std::string_view name;
};

constexpr std::array<Entry, 18> kEntries = {{
    {Strategy::kS1ClusterDistance, "S1", "S1_CLUSTER_DISTANCE"},
    {Strategy::kS2RequiredRelays, "S2", "S2_REQUIRED_RELAYS"},
    {Strategy::kS3DistanceXRelays, "S3", "S3_DISTANCE_X_RELAYS"},
    {Strategy::kS4DistanceXPrimaries, "S4", "S4_DISTANCE_X_PRIMARIES"},
    {Strategy::kS5DistanceXMeanCost, "S5", "S5_DISTANCE_X_MEAN_COST"},
    {Strategy::kS6DistanceXWorstCost, "S6", "S6_DISTANCE_X_WORST_COST"},
    {Strategy::kS7DistanceXPrimariesXMeanCost, "S7", "S7_DISTANCE_X_PRIMARIES_X_MEAN_COST"},
    {Strategy::kS8DistanceXPrimariesXWorstCost, "S8", "S8_DISTANCE_X_PRIMARIES_X_WORST_COST"},
    {Strategy::kC1RelayLevelLowestChains, "C1", "C1_RELAY_LEVEL_LOWEST_CHAINS"},
    {Strategy::kC2RelayLevelMostChains, "C2", "C2_RELAY_LEVEL_MOST_CHAINS"},
    {Strategy::kC3RelayLevelMostPrimaries, "C3", "C3_RELAY_LEVEL_MOST_PRIMARIES"},
    {Strategy::kC4DistanceLevelLowestChains, "C4", "C4_DISTANCE_LEVEL_LOWEST_CHAINS"},
    {Strategy::kC5DistanceLevelMostChains, "C5", "C5_DISTANCE_LEVEL_MOST_CHAINS"},
    {Strategy::kC6DistanceLevelMostPrimaries, "C6", "C6_DISTANCE_LEVEL_MOST_PRIMARIES"},
    {Strategy::kC7RelayDistanceLevelLowestChains, "C7", "C7_RELAY_DISTANCE_LEVEL_LOWEST_CHAINS"},
    {Strategy::kC8RelayDistanceLevelMostChains, "C8", "C8_RELAY_DISTANCE_LEVEL_MOST_CHAINS"},
    {Strategy::kC9RelayDistanceLevelMostPrimaries, "C9", "C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES"},
    {Strategy::kLSLocalSearch, "LS", "LS_LOCAL_SEARCH"},
}};

const Entry* Find(Strategy strategy) {
  for (const Entry& entry : kEntries)
    if (entry.strategy == strategy) return &entry;
  return nullptr;
}

std::string Upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

const std::vector<Strategy>& AllStrategies() {
  static const std::vector<Strategy> all = [] {
    std::vector<Strategy> v;
    for (const Entry& entry : kEntries) {
      if (!NeedsExecutor(entry.strategy)) v.push_back(entry.strategy);
    }
    return v;
  }();
  return all;
}

bool IsValidStrategy(Strategy strategy) { return Find(strategy) != nullptr; }

std::string_view StrategyShortName(Strategy strategy) {
  const Entry* entry = Find(strategy);
  return entry != nullptr ? entry->short_name : "UNKNOWN";
}

std::string_view StrategyName(Strategy strategy) {
  const Entry* entry = Find(strategy);
  return entry != nullptr ? entry->name : "UNKNOWN";
}

std::string_view ClusterGraphKindName(ClusterGraphKind kind) {
  switch (kind) {
    case ClusterGraphKind::kRelayLevel: return "RL";
    case ClusterGraphKind::kDistanceLevel: return "DL";
    case ClusterGraphKind::kRelayDistanceLevel: return "RDL";
  }
  return "UNKNOWN";
}

std::string_view ChainPolicyName(ChainPolicy policy) {
  switch (policy) {
    case ChainPolicy::kLowestLevelChains: return "LC";
    case ChainPolicy::kMostChains: return "MC";
    case ChainPolicy::kMostPrimaries: return "MP";
  }
  return "UNKNOWN";
}

absl::StatusOr<Strategy> ParseStrategy(std::string_view text) {
  std::string upper = Upper(text);
  if (upper == "AUTO" || upper == "STRATEGY_AUTO") {
    return absl::InvalidArgumentError(
        "strategy: AUTO is not an ordering (it simulates every strategy with the executor); use "
        "PlanDeployment for AUTO, or one of S1..S8, C1..C9");
  }
  constexpr std::string_view kPrefix = "STRATEGY_";
  if (upper.size() > kPrefix.size() && upper.compare(0, kPrefix.size(), kPrefix) == 0) {
    upper = upper.substr(kPrefix.size());
  }
  for (const Entry& entry : kEntries) {
    if (upper == entry.short_name || upper == entry.name) return entry.strategy;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("strategy: unknown strategy '", std::string(text), "'; expected S1..S8, C1..C9, LS or a long name "
                   "such as S1_CLUSTER_DISTANCE"));
}

bool IsSequential(Strategy strategy) {
  return (static_cast<int>(strategy) >= 1 && static_cast<int>(strategy) <= 8) || strategy == Strategy::kLSLocalSearch;
}

bool NeedsExecutor(Strategy strategy) { return strategy == Strategy::kLSLocalSearch; }

ClusterGraphKind GraphKindOf(Strategy strategy) {
  const int c = static_cast<int>(strategy) - static_cast<int>(Strategy::kC1RelayLevelLowestChains);
  if (c < 3) return ClusterGraphKind::kRelayLevel;
  if (c < 6) return ClusterGraphKind::kDistanceLevel;
  return ClusterGraphKind::kRelayDistanceLevel;
}

ChainPolicy PolicyOf(Strategy strategy) {
  const int c = static_cast<int>(strategy) - static_cast<int>(Strategy::kC1RelayLevelLowestChains);
  switch (((c % 3) + 3) % 3) {
    case 0: return ChainPolicy::kLowestLevelChains;
    case 1: return ChainPolicy::kMostChains;
    default: return ChainPolicy::kMostPrimaries;
  }
}

}  // namespace relayplan
