#include "proto/api/vda5050_orders.h"

#include <string_view>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "google/protobuf/util/json_util.h"
#include "proto/api/plan_conversion.h"

namespace relayplan::api {
namespace {

constexpr size_t kMaxFieldBytes = 256;

// The problem with a text option, or "" when it has none.
std::string TextProblem(const std::string& value) {
  if (value.size() > kMaxFieldBytes) return absl::StrCat("at most ", kMaxFieldBytes, " bytes, got ", value.size());
  for (const char c : value) {
    if (static_cast<unsigned char>(c) < 0x20) return "must not contain control characters";
  }
  return "";
}

}  // namespace

void CheckVda5050Options(const relayplan::v1::Vda5050Options& options, ViolationCollector& violations) {
  for (const auto& [field, value] : {std::pair<std::string_view, const std::string*>{"map_id", &options.map_id()},
                                     {"manufacturer", &options.manufacturer()},
                                     {"service_action_type", &options.service_action_type()}}) {
    if (std::string problem = TextProblem(*value); !problem.empty()) {
      violations.Add(absl::StrCat("vda5050.", std::string(field)), std::move(problem));
    }
  }
}

absl::StatusOr<vda5050::OrderOptions> OrderOptionsFromProto(const relayplan::v1::Vda5050Options& options,
                                                            const std::string& map_digest,
                                                            const relayplan::v1::RelayTree& tree) {
  ViolationCollector violations;
  CheckVda5050Options(options, violations);
  if (!violations.empty()) return violations.ToStatus();
  vda5050::OrderOptions result;
  result.map_id = options.map_id().empty() ? map_digest : options.map_id();
  if (!options.service_action_type().empty()) result.service_action_type = options.service_action_type();
  for (const relayplan::v1::Goal& goal : tree.goals()) result.goal_ids.push_back(goal.id());
  return result;
}

absl::Status AddVda5050Orders(const relayplan::v1::PlanDeploymentRequest& request, const std::string& timestamp,
                              relayplan::v1::PlanDeploymentResponse& response) {
  if (!request.vda5050().include_orders()) return absl::OkStatus();
  absl::StatusOr<vda5050::OrderOptions> options =
      OrderOptionsFromProto(request.vda5050(), response.plan().map_digest(), response.tree());
  if (!options.ok()) return options.status();
  absl::StatusOr<Plan> plan = FromProto(response.plan());
  if (!plan.ok()) return absl::FailedPreconditionError(absl::StrCat("vda5050: ", plan.status().message()));
  absl::StatusOr<std::vector<vda5050::Order>> orders = vda5050::BuildOrders(*plan, *options);
  if (!orders.ok()) return absl::FailedPreconditionError(absl::StrCat("vda5050: ", orders.status().message()));
  const std::vector<bool> ended(plan->tasks.size(), false);
  const std::vector<bool> releasable = vda5050::ReleasableTasks(*plan, ended);
  vda5050::MessageHeader header;
  header.timestamp = timestamp;
  header.manufacturer = request.vda5050().manufacturer().empty() ? "relayplan" : request.vda5050().manufacturer();
  for (vda5050::Order& order : *orders) {
    vda5050::Release(releasable, order);
    header.serial_number = order.robot_id;
    relayplan::v1::Vda5050Order* out = response.add_vda5050_orders();
    out->set_robot_id(order.robot_id);
    const auto parsed = google::protobuf::util::JsonStringToMessage(vda5050::OrderJson(order, header),
                                                                     out->mutable_order());
    if (!parsed.ok()) {
      return absl::FailedPreconditionError(absl::StrCat("vda5050: order of ", order.robot_id, ": ",
                                                        std::string(parsed.message())));
    }
  }
  return absl::OkStatus();
}

std::string Vda5050Timestamp() {
  return absl::FormatTime("%Y-%m-%dT%H:%M:%E3SZ", absl::Now(), absl::UTCTimeZone());
}

}  // namespace relayplan::api
