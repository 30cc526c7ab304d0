// FleetRelease: the release logic of a VDA 5050 master control running a
// plan's task graph by events (issue 14), without any transport. It holds one
// order per robot (orders.h) and learns from the vehicles' states which tasks
// have ended:
// - a GO ends when its vehicle reports standing on the GO's last node
//   (lastNodeId / lastNodeSequenceId, NodeReached);
// - a SERVE ends when its action is reported FINISHED (ActionFinished);
// - a HOLD ends as soon as its robot stands on the post and every SERVE that
//   names it in its chain has ended (computed, at the latest of those times).
// Advance() then releases each robot's next tasks by ReleasableTasks and says
// which orders need an update (orderUpdateId + 1, stitched on the last node of
// the previous base). A SERVE is therefore released only when every chain
// vehicle has reported standing on its post, and a relay moves on only when
// the services it carries are done.
//
// The realised timeline (Realised) has, per task: a GO or SERVE starts at the
// later of its release and its robot's previous task end, and ends when
// reported; a HOLD starts when its robot's previous task ended. Times are
// seconds since the mission start on the caller's clock.
//
// Thread safety: none (one dispatcher thread owns it).
#ifndef RELAYPLAN_CORE_VDA5050_FLEET_RELEASE_H_
#define RELAYPLAN_CORE_VDA5050_FLEET_RELEASE_H_

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/mission/plan.h"
#include "core/vda5050/orders.h"

namespace relayplan::vda5050 {

class FleetRelease {
 public:
  // The orders of `plan` (BuildOrders) with the base each may start with.
  // Fails as BuildOrders does.
  [[nodiscard]] static absl::StatusOr<FleetRelease> Create(const Plan& plan, const OrderOptions& options);

  const std::vector<Order>& orders() const { return orders_; }
  // Nodes released so far in orders()[order] (a prefix).
  int released_nodes(int order) const { return released_nodes_[order]; }
  // Order updates sent after the first order (= its orderUpdateId).
  int updates(int order) const { return orders_[order].order_update_id; }

  // The vehicle of orders()[order] reports standing on (node_id,
  // sequence_id) at time t. Every GO of that order up to that node has ended
  // (at t, unless reported before). InvalidArgument for an order out of
  // range or a node that is not a released node of the order.
  absl::Status NodeReached(int order, std::string_view node_id, int sequence_id, double t);

  // The vehicle reports the action FINISHED at time t; its SERVE has ended.
  // InvalidArgument for an order out of range or an action id the order's
  // released nodes do not carry. A second report of one action is ignored.
  absl::Status ActionFinished(int order, std::string_view action_id, double t);

  struct Update {
    int order = 0;
    size_t first_node = 0;  // the stitching node: the previous base's last node
  };
  // Ends the HOLDs whose conditions are met, releases what may be released
  // at time t (nothing new unless a task ended since the last call; O(tasks
  // + dependencies) when one did), and returns one update per order whose base grew (its
  // order_update_id already incremented; send OrderJson(orders()[u.order],
  // header, u.first_node)).
  std::vector<Update> Advance(double t);

  // True when every task has ended.
  bool Done() const;
  int ended_tasks() const;
  // For logs: the ids of the tasks released by the last Advance().
  const std::vector<int>& last_released() const { return last_released_; }

  // The plan with the realised task times (rule above) and its schedule
  // derived from them (DeriveScheduleFromTasks). FailedPrecondition when
  // not Done().
  [[nodiscard]] absl::StatusOr<Plan> Realised() const;

 private:
  FleetRelease(Plan plan, std::vector<Order> orders);

  Plan plan_;
  std::vector<Order> orders_;
  std::vector<int> released_nodes_;
  std::vector<bool> ended_;
  std::vector<double> end_s_;
  std::vector<bool> released_;
  std::vector<double> release_s_;
  std::vector<int> previous_task_;  // the robot's task before each task, -1 for its first
  std::vector<int> last_released_;
  bool changed_ = true;  // a task ended since the last Advance (true: the first one)
};

}  // namespace relayplan::vda5050

#endif  // RELAYPLAN_CORE_VDA5050_FLEET_RELEASE_H_
