#include "client/relayctl/request_flags.h"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string_view>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "proto/api/strategy.h"

namespace relayplan::client {

namespace v1 = relayplan::v1;

absl::StatusOr<std::optional<std::chrono::milliseconds>> TimeoutFromFlags(const CliFlags& flags) {
  auto seconds = flags.Double("timeout-s");
  if (!seconds.ok()) return seconds.status();
  if (!seconds->has_value()) return std::optional<std::chrono::milliseconds>();
  if (**seconds <= 0.0 || **seconds > 86400.0) {
    return absl::InvalidArgumentError("--timeout-s: must be > 0 and at most 86400 seconds");
  }
  return std::optional<std::chrono::milliseconds>(
      std::chrono::milliseconds(static_cast<int64_t>(std::ceil(**seconds * 1000.0))));
}

absl::StatusOr<v1::RelayTree> TreeFromFlags(const CliFlags& flags) {
  const std::optional<std::string> path = flags.String("tree");
  if (!path.has_value()) return absl::InvalidArgumentError("--tree: required (the JSON of relay-tree --json)");
  return ReadTreeJson(*path);
}

void SetTimeout(std::optional<std::chrono::milliseconds> timeout, google::protobuf::Duration* duration) {
  if (!timeout.has_value()) return;
  duration->set_seconds(timeout->count() / 1000);
  duration->set_nanos(static_cast<int32_t>((timeout->count() % 1000) * 1000000));
}

absl::StatusOr<double> OptionalNonNegative(const CliFlags& flags, const std::string& name, bool strictly_positive) {
  auto value = flags.Double(name);
  if (!value.ok()) return value.status();
  if (!value->has_value()) return 0.0;
  if (strictly_positive ? !(**value > 0.0) : !(**value >= 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, ": must be ", strictly_positive ? "> 0" : ">= 0", ", got ", **value));
  }
  return **value;
}

namespace {

// --`name` as one of `choices` (the first is the default when the flag is
// absent); otherwise InvalidArgument "--name: unknown <what> '<text>' (use
// a or b)".
template <typename Value>
absl::StatusOr<Value> ChoiceFromFlags(const CliFlags& flags, std::string_view name, std::string_view what,
                                      std::initializer_list<std::pair<std::string_view, Value>> choices) {
  const std::optional<std::string> text = flags.String(std::string(name));
  if (!text.has_value()) return choices.begin()->second;
  std::string names;
  for (const auto& [choice, value] : choices) {
    if (*text == choice) return value;
    absl::StrAppend(&names, names.empty() ? "" : " or ", std::string(choice));
  }
  return absl::InvalidArgumentError(absl::StrCat("--", std::string(name), ": unknown ", std::string(what), " '", *text, "' (use ", names, ")"));
}

}  // namespace

absl::StatusOr<v1::ExecutionMode> ExecutionFromFlags(const CliFlags& flags) {
  return ChoiceFromFlags<v1::ExecutionMode>(
      flags, "execution", "mode", {{"pipelined", v1::EXECUTION_MODE_PIPELINED}, {"paper", v1::EXECUTION_MODE_PAPER}});
}

absl::StatusOr<v1::PathDetail> PathDetailFromFlags(const CliFlags& flags) {
  return ChoiceFromFlags<v1::PathDetail>(flags, "path-detail", "detail",
                                         {{"full", v1::PATH_DETAIL_FULL}, {"corners", v1::PATH_DETAIL_CORNERS}});
}

absl::StatusOr<v1::AutoTeamSizes> AutoTeamSizesFromFlags(const CliFlags& flags) {
  return ChoiceFromFlags<v1::AutoTeamSizes>(
      flags, "auto-team-sizes", "sizes", {{"ladder", v1::AUTO_TEAM_SIZES_LADDER}, {"every", v1::AUTO_TEAM_SIZES_EVERY}});
}

absl::StatusOr<ExecutionFields> ExecutionFieldsFromFlags(const CliFlags& flags) {
  ExecutionFields fields;
  RELAYPLAN_ASSIGN_OR_RETURN(fields.speed_mps, OptionalNonNegative(flags, "speed-mps", /*strictly_positive=*/true));
  RELAYPLAN_ASSIGN_OR_RETURN(fields.service_time_s,
                             OptionalNonNegative(flags, "service-time-s", /*strictly_positive=*/false));
  RELAYPLAN_ASSIGN_OR_RETURN(fields.execution, ExecutionFromFlags(flags));
  RELAYPLAN_ASSIGN_OR_RETURN(fields.path_detail, PathDetailFromFlags(flags));
  return fields;
}

absl::StatusOr<v1::Strategy> StrategyFromFlags(const CliFlags& flags, bool allow_auto) {
  const std::optional<std::string> text = flags.String("strategy");
  if (!text.has_value()) {
    if (allow_auto) return v1::STRATEGY_AUTO;
    return absl::InvalidArgumentError("--strategy: required (S1..S8 or C1..C9)");
  }
  auto strategy = api::ParseStrategy(*text);
  if (!strategy.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--strategy: unknown strategy '", *text, "' (use S1..S8, C1..C9",
                                                   allow_auto ? ", LS or auto)" : ")"));
  }
  if (*strategy == v1::STRATEGY_AUTO && !allow_auto) {
    return absl::InvalidArgumentError(
        "--strategy: auto needs the executor, so only `relayctl plan` takes it (use S1..S8 or C1..C9)");
  }
  if (*strategy == v1::STRATEGY_LS_LOCAL_SEARCH && !allow_auto) {
    return absl::InvalidArgumentError(
        "--strategy: LS needs the executor, so only `relayctl plan` takes it (use S1..S8 or C1..C9)");
  }
  return *strategy;
}

}  // namespace relayplan::client
