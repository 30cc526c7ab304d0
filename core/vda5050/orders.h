// VDA 5050 2.0 orders from a plan's task graph (issue 14; DESIGN.md "Plans
// are task graphs"). One order per robot that has tasks:
// - the first node is where the robot starts (sequenceId 0); nodes have even
//   sequenceIds, the edges between them odd ones;
// - a GO becomes edges along its path thinned to the corners (a node per
//   direction change, not per cell) ending in a node at the path's end;
// - a SERVE becomes a zero-length edge to a node on the goal carrying one
//   action (`service_action_type`, blocking HARD, parameters "duration" =
//   its nominal seconds and "goalId"), so that the goal's node can be reached
//   before the service itself is released;
// - a HOLD adds no node: the robot waits on the node where its GO ended (the
//   relay post, described as such) because what follows is not released
//   before the HOLD's dependencies have ended.
// Node ids: "<robot id>.start", "t<task>" for the node a task ends on,
// "t<task>.<k>" for the k-th corner of a GO (k from 1); edge ids
// "t<task>.e<k>". theta is the heading (radians, map frame) of the edge that
// arrives at the node (a GO that goes nowhere keeps the previous node's), and
// for the start node of the first edge that leaves it (0 when the robot never
// moves).
//
// Release (what is base and what is horizon): a robot's tasks are released
// in its order, each only when every dependency on another robot's task has
// ended (a GO or SERVE: its depends_on; the task after a HOLD: also the
// HOLD's depends_on). Dependencies on the robot's own earlier tasks are met
// by the vehicle doing its order in sequence. The start node is always
// released; a task's nodes and edges are released with it.
//
// Units: metres, seconds, radians. Thread safety: pure functions on values.
#ifndef RELAYPLAN_CORE_VDA5050_ORDERS_H_
#define RELAYPLAN_CORE_VDA5050_ORDERS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/mission/plan.h"

namespace relayplan::vda5050 {

struct ActionParameter {
  std::string key;
  bool is_number = false;
  double number = 0.0;  // when is_number
  std::string text;     // otherwise
};

struct Action {
  std::string action_type;
  std::string action_id;
  std::string blocking_type = "HARD";  // NONE, SOFT or HARD
  std::vector<ActionParameter> parameters;
  int task = -1;  // the SERVE task it carries out
};

struct Node {
  std::string node_id;
  int sequence_id = 0;
  bool released = false;
  Point2 position;  // metres
  double theta = 0.0;
  std::string map_id;
  std::string description;  // empty, or what the node is for (relay post, goal)
  std::vector<Action> actions;
  // The task whose nodes and edges this node belongs to (-1: the start node).
  int task = -1;
  // True on the node a task ends on (a GO's last node, a SERVE's node): a
  // vehicle standing on it has finished the GO.
  bool ends_task = false;
};

struct Edge {
  std::string edge_id;
  int sequence_id = 1;
  bool released = false;
  std::string start_node_id;
  std::string end_node_id;
  int task = -1;  // the GO or SERVE it belongs to
};

struct Order {
  int robot = 0;  // index into Plan::robots
  std::string robot_id;
  std::string order_id;
  int order_update_id = 0;
  std::vector<Node> nodes;  // nodes.size() == edges.size() + 1
  std::vector<Edge> edges;  // edges[i] joins nodes[i] and nodes[i + 1]
};

struct OrderOptions {
  std::string map_id;                          // required (e.g. the map digest)
  std::string service_action_type = "serve";   // the action a SERVE becomes
  std::string order_id_prefix = "relayplan";   // orderId = "<prefix>-<robot id>"
  // The caller's goal ids by goal index (RelayTree::goals), for the service
  // action's "goalId"; a goal beyond it is named by its index.
  std::vector<std::string> goal_ids;
};

// One order per robot with tasks (Plan::robots order), everything unreleased
// except the start node; apply Release() for the base of the first order.
// InvalidArgument naming the field for an empty map_id or
// service_action_type; FailedPrecondition naming the task for a task whose
// id is not its index, whose robot is out of range, with a dependency that is
// no other task of the plan, or a GO with fewer than two points.
[[nodiscard]] absl::StatusOr<std::vector<Order>> BuildOrders(const Plan& plan, const OrderOptions& options);

// Which tasks may be released when the tasks with ended[id] have ended
// (ended.size() == plan.tasks.size()), by the rule above. A task already
// ended counts as released.
[[nodiscard]] std::vector<bool> ReleasableTasks(const Plan& plan, const std::vector<bool>& ended);

// Marks the order's nodes and edges released whose task is releasable
// (the start node always). Returns how many nodes are released (a prefix).
int Release(const std::vector<bool>& releasable, Order& order);

// The header fields of a VDA 5050 message.
struct MessageHeader {
  int header_id = 0;
  std::string timestamp;  // ISO 8601, e.g. "2026-12-17T10:00:00.000Z"
  std::string version = "2.0.0";
  std::string manufacturer;
  std::string serial_number;
};

// The VDA 5050 2.0 order message (JSON text) of `order` from node
// `first_node` on: 0 for the first order; for an order update the index of
// the last node of the previous base (sent again to stitch, without its
// actions, which were sent before). Precondition: first_node <
// order.nodes.size().
[[nodiscard]] std::string OrderJson(const Order& order, const MessageHeader& header, size_t first_node = 0);

// `text` as a JSON string literal (quotes included, control characters
// escaped; core/common/json_string.h).
[[nodiscard]] std::string JsonQuote(std::string_view text);

// The shortest decimal text that reads back as `value` (finite).
[[nodiscard]] std::string JsonNumber(double value);

}  // namespace relayplan::vda5050

#endif  // RELAYPLAN_CORE_VDA5050_ORDERS_H_
