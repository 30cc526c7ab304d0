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
};

}  // namespace

absl::StatusOr<relayplan::v1::Strategy> ParseStrategy(std::string_view text) {
  std::string upper = absl::AsciiStrToUpper(absl::string_view(text.data(), text.size()));
  for (const Entry& entry : kEntries) {
    const std::string enum_name = relayplan::v1::Strategy_Name(entry.strategy);
    if (upper == absl::AsciiStrToUpper(absl::string_view(entry.short_name.data(), entry.short_name.size())) ||
        upper == enum_name || absl::StrCat("STRATEGY_", upper) == enum_name) {
      return entry.strategy;
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown strategy \"", absl::string_view(text.data(), text.size()),
                   "\"; use S1..S8, C1..C9, auto, or an enum name such as STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS"));
}

std::string_view StrategyShortName(relayplan::v1::Strategy strategy) {
  for (const Entry& entry : kEntries) {
    if (entry.strategy == strategy) return entry.short_name;
  }
  return "";
}

bool IsSequentialStrategy(relayplan::v1::Strategy strategy) {
  return strategy >= relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE &&
         strategy <= relayplan::v1::STRATEGY_S8_DISTANCE_X_PRIMARIES_X_WORST_COST;
}

bool IsConcurrentStrategy(relayplan::v1::Strategy strategy) {
  return strategy >= relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS &&
         strategy <= relayplan::v1::STRATEGY_C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES;
}

}  // namespace relayplan::api
