#include "core/vda5050/fleet_release.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/mission/task_graph.h"

namespace relayplan::vda5050 {

absl::StatusOr<FleetRelease> FleetRelease::Create(const Plan& plan, const OrderOptions& options) {
  absl::StatusOr<std::vector<Order>> orders = BuildOrders(plan, options);
  if (!orders.ok()) return orders.status();
  FleetRelease release(plan, *std::move(orders));
  release.Advance(0.0);
  for (Order& order : release.orders_) order.order_update_id = 0;
  return release;
}

FleetRelease::FleetRelease(Plan plan, std::vector<Order> orders)
    : plan_(std::move(plan)),
      orders_(std::move(orders)),
      released_nodes_(orders_.size(), 1),
      ended_(plan_.tasks.size(), false),
      end_s_(plan_.tasks.size(), 0.0),
      released_(plan_.tasks.size(), false),
      release_s_(plan_.tasks.size(), 0.0),
      previous_task_(plan_.tasks.size(), -1) {
  std::vector<int> last(plan_.robots.size(), -1);
  for (const Task& task : plan_.tasks) {
    previous_task_[task.id] = last[task.robot];
    last[task.robot] = task.id;
  }
}

absl::Status FleetRelease::NodeReached(int order, std::string_view node_id, int sequence_id, double t) {
  if (order < 0 || static_cast<size_t>(order) >= orders_.size()) {
    return absl::InvalidArgumentError(absl::StrCat("order ", order, " is out of range"));
  }
  const Order& o = orders_[order];
  const int index = sequence_id / 2;
  if (sequence_id < 0 || sequence_id % 2 != 0 || index >= released_nodes_[order] || o.nodes[index].node_id != node_id) {
    return absl::InvalidArgumentError(absl::StrCat("order ", o.order_id, ": node ", std::string(node_id), " (sequenceId ",
                                                   sequence_id, ") is not one of its released nodes"));
  }
  for (int i = 1; i <= index; ++i) {
    const int task = o.nodes[i].task;
    if (o.nodes[i].ends_task && plan_.tasks[task].kind == TaskKind::kGo && !ended_[task]) {
      ended_[task] = true;
      end_s_[task] = t;
      changed_ = true;
    }
  }
  return absl::OkStatus();
}

absl::Status FleetRelease::ActionFinished(int order, std::string_view action_id, double t) {
  if (order < 0 || static_cast<size_t>(order) >= orders_.size()) {
    return absl::InvalidArgumentError(absl::StrCat("order ", order, " is out of range"));
  }
  const Order& o = orders_[order];
  for (int i = 0; i < released_nodes_[order]; ++i) {
    for (const Action& action : o.nodes[i].actions) {
      if (action.action_id != action_id) continue;
      if (action.task >= 0 && !ended_[action.task]) {
        ended_[action.task] = true;
        end_s_[action.task] = t;
        changed_ = true;
      }
      return absl::OkStatus();
    }
  }
  return absl::InvalidArgumentError(
      absl::StrCat("order ", o.order_id, ": action ", std::string(action_id), " is on none of its released nodes"));
}

std::vector<FleetRelease::Update> FleetRelease::Advance(double t) {
  last_released_.clear();
  // Only a task that ended can end a HOLD or release anything.
  if (!changed_) return {};
  changed_ = false;
  // HOLDs end when their robot is on the post and their services are done.
  // Until nothing more ends: a HOLD may wait for a HOLD with a higher id (at
  // most one pass per HOLD).
  for (bool hold_ended = true; hold_ended;) {
    hold_ended = false;
    for (const Task& task : plan_.tasks) {
      if (task.kind != TaskKind::kHold || ended_[task.id]) continue;
      const int before = previous_task_[task.id];
      if (before >= 0 && !ended_[before]) continue;
      double end = before >= 0 ? end_s_[before] : 0.0;
      bool ready = true;
      for (int dep : task.depends_on) {
        if (!ended_[dep]) {
          ready = false;
          break;
        }
        end = std::max(end, end_s_[dep]);
      }
      if (!ready) continue;
      ended_[task.id] = true;
      end_s_[task.id] = end;
      hold_ended = true;
    }
  }
  const std::vector<bool> releasable = ReleasableTasks(plan_, ended_);
  for (size_t i = 0; i < releasable.size(); ++i) {
    if (releasable[i] && !released_[i]) {
      released_[i] = true;
      release_s_[i] = t;
      last_released_.push_back(static_cast<int>(i));
    }
  }
  std::vector<Update> updates;
  for (size_t o = 0; o < orders_.size(); ++o) {
    const int before = released_nodes_[o];
    const int now = Release(releasable, orders_[o]);
    if (now > before) {
      released_nodes_[o] = now;
      ++orders_[o].order_update_id;
      updates.push_back({static_cast<int>(o), static_cast<size_t>(before - 1)});
    }
  }
  return updates;
}

bool FleetRelease::Done() const { return std::all_of(ended_.begin(), ended_.end(), [](bool e) { return e; }); }

int FleetRelease::ended_tasks() const { return static_cast<int>(std::count(ended_.begin(), ended_.end(), true)); }

absl::StatusOr<Plan> FleetRelease::Realised() const {
  if (!Done()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the plan has not ended: ", ended_tasks(), " of ", plan_.tasks.size(), " tasks ended"));
  }
  Plan realised = plan_;
  for (Task& task : realised.tasks) {
    const int before = previous_task_[task.id];
    const double previous_end = before >= 0 ? end_s_[before] : 0.0;
    task.start_s = task.kind == TaskKind::kHold ? previous_end : std::max(release_s_[task.id], previous_end);
    task.end_s = end_s_[task.id];
  }
  if (absl::Status derived = DeriveScheduleFromTasks(realised); !derived.ok()) return derived;
  return realised;
}

}  // namespace relayplan::vda5050
