// FromProto/ToProto between relayplan.v1.Plan and core's Plan
// (core/mission/plan.h), and the planner facade's by-products: AUTO's
// runners-up and the stage timings (core/planner/requests.h).
//
// Thread safety: free functions on values.
#ifndef RELAYPLAN_PROTO_API_PLAN_CONVERSION_H_
#define RELAYPLAN_PROTO_API_PLAN_CONVERSION_H_

#include <optional>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/mission/plan.h"
#include "core/planner/requests.h"
#include "core/relay/relay_tree.h"
#include "relayplan/v1/common.pb.h"
#include "relayplan/v1/plan.pb.h"

namespace relayplan::api {

[[nodiscard]] relayplan::v1::ExecutionMode ToProto(ExecutionMode mode);
// UNSPECIFIED is PIPELINED; nullopt for unknown values.
[[nodiscard]] std::optional<ExecutionMode> FromProto(relayplan::v1::ExecutionMode mode);

[[nodiscard]] relayplan::v1::TaskKind ToProto(TaskKind kind);
// nullopt for TASK_KIND_UNSPECIFIED and unknown values.
[[nodiscard]] std::optional<TaskKind> FromProto(relayplan::v1::TaskKind kind);

[[nodiscard]] relayplan::v1::Role ToProto(RobotRole role);
// nullopt for ROLE_UNSPECIFIED and unknown values.
[[nodiscard]] std::optional<RobotRole> FromProto(relayplan::v1::Role role);

// UNSPECIFIED for kNone.
[[nodiscard]] relayplan::v1::RobotExclusionReason ToProto(RobotExclusion exclusion);

// The wire plan. Goal ids come from `tree.goals` (the plan's goal indices
// index it); `strategy` is the one whose order the plan executes. Fills the
// derived fields: idle_robot_ids (robots that reach the BS but never work)
// and excluded_robots (those that take no part, with their reason; a robot
// not reaching the BS without one is UNREACHABLE).
[[nodiscard]] relayplan::v1::Plan ToProto(const Plan& plan, const RelayTree& tree, Strategy strategy);
// The same written into `out` (cleared first), so that a message on an arena
// (the server's responses) is filled in place instead of copied into.
void ToProto(const Plan& plan, const RelayTree& tree, Strategy strategy, relayplan::v1::Plan& out);

// The core plan of a wire plan (robot and goal references by index; derived
// fields ignored). InvalidArgument naming the field ("plan.robots[2]
// .segments[0]", ...) for a segment without a leg or stay, an unknown role,
// a robot index out of range, an unknown unserved reason, a task whose id is
// not its index, of unknown kind, a GO with fewer than two points, a
// dependency that is no other task of the plan, or an unknown execution
// mode (a service's task_index is ValidatePlan's question). Whether the
// plan is valid is core's ValidatePlan's question.
[[nodiscard]] absl::StatusOr<Plan> FromProto(const relayplan::v1::Plan& plan);

[[nodiscard]] relayplan::v1::StrategyOutcome ToProto(const StrategyOutcome& outcome);

// Appends `timings` to metrics.stages and adds their cache traffic to
// metrics.cache_hits / cache_misses (saturating at int32).
void AppendTimings(absl::Span<const StageTiming> timings, relayplan::v1::Metrics& metrics);

}  // namespace relayplan::api

#endif  // RELAYPLAN_PROTO_API_PLAN_CONVERSION_H_
