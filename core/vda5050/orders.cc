#include "core/vda5050/orders.h"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/common/json_string.h"

namespace relayplan::vda5050 {
namespace {

constexpr double kSamePointM = 1e-9;

double Heading(const Point2& from, const Point2& to) { return std::atan2(to.y - from.y, to.x - from.x); }

std::string TaskNodeId(int task) { return absl::StrCat("t", task); }

void AppendNode(Order& order, Node node) {
  node.sequence_id = static_cast<int>(order.nodes.size()) * 2;
  order.nodes.push_back(std::move(node));
}

// Joins the last node of `order` to `node` by an edge of `task`.
void AppendEdgeAndNode(Order& order, int task, int edge_number, Node node) {
  Edge edge;
  edge.edge_id = absl::StrCat("t", task, ".e", edge_number);
  edge.sequence_id = static_cast<int>(order.nodes.size()) * 2 - 1;
  edge.start_node_id = order.nodes.back().node_id;
  edge.end_node_id = node.node_id;
  edge.task = task;
  order.edges.push_back(std::move(edge));
  AppendNode(order, std::move(node));
}

void AppendActionJson(const Action& action, std::string& out) {
  absl::StrAppend(&out, "{\"actionType\":", JsonQuote(action.action_type), ",\"actionId\":",
                  JsonQuote(action.action_id), ",\"blockingType\":", JsonQuote(action.blocking_type),
                  ",\"actionParameters\":[");
  for (size_t i = 0; i < action.parameters.size(); ++i) {
    const ActionParameter& parameter = action.parameters[i];
    absl::StrAppend(&out, i > 0 ? "," : "", "{\"key\":", JsonQuote(parameter.key), ",\"value\":",
                    parameter.is_number ? JsonNumber(parameter.number) : JsonQuote(parameter.text), "}");
  }
  out += "]}";
}

}  // namespace

absl::StatusOr<std::vector<Order>> BuildOrders(const Plan& plan, const OrderOptions& options) {
  if (options.map_id.empty()) return absl::InvalidArgumentError("map_id: must not be empty");
  if (options.service_action_type.empty()) {
    return absl::InvalidArgumentError("service_action_type: must not be empty");
  }
  const int robot_count = static_cast<int>(plan.robots.size());
  std::vector<std::vector<int>> tasks_of(robot_count);
  for (size_t i = 0; i < plan.tasks.size(); ++i) {
    const Task& task = plan.tasks[i];
    if (task.id != static_cast<int>(i)) {
      return absl::FailedPreconditionError(absl::StrCat("tasks[", i, "]: its id is ", task.id));
    }
    if (task.robot < 0 || task.robot >= robot_count) {
      return absl::FailedPreconditionError(absl::StrCat("tasks[", i, "]: robot ", task.robot, " is out of range"));
    }
    for (int dep : task.depends_on) {
      if (dep < 0 || static_cast<size_t>(dep) >= plan.tasks.size() || dep == task.id) {
        return absl::FailedPreconditionError(absl::StrCat("tasks[", i, "]: dependency ", dep, " is no other task"));
      }
    }
    if (task.kind == TaskKind::kGo && task.path.size() < 2) {
      return absl::FailedPreconditionError(absl::StrCat("tasks[", i, "]: a GO needs at least two path points"));
    }
    tasks_of[task.robot].push_back(task.id);
  }
  std::vector<Order> orders;
  for (int r = 0; r < robot_count; ++r) {
    if (tasks_of[r].empty()) continue;
    const RobotPlan& robot = plan.robots[r];
    Order order;
    order.robot = r;
    order.robot_id = robot.id;
    order.order_id = absl::StrCat(options.order_id_prefix, "-", robot.id);
    Node start;
    start.node_id = absl::StrCat(robot.id, ".start");
    start.position = robot.start;
    start.map_id = options.map_id;
    start.released = true;
    AppendNode(order, std::move(start));
    for (size_t k = 0; k < tasks_of[r].size(); ++k) {
      const Task& task = plan.tasks[tasks_of[r][k]];
      const bool hold_follows =
          k + 1 < tasks_of[r].size() && plan.tasks[tasks_of[r][k + 1]].kind == TaskKind::kHold;
      switch (task.kind) {
        case TaskKind::kGo: {
          const bool first_move = order.nodes.size() == 1;
          std::vector<Point2> corners = ThinToCorners(task.path);
          // A GO that goes nowhere still ends on a node of its own.
          if (corners.size() == 1) corners.push_back(corners.front());
          for (size_t c = 1; c < corners.size(); ++c) {
            Node node;
            const bool last = c + 1 == corners.size();
            node.node_id = last ? TaskNodeId(task.id) : absl::StrCat(TaskNodeId(task.id), ".", c);
            node.position = corners[c];
            // A GO that goes nowhere keeps the heading the vehicle has (atan2(0, 0)
            // would turn it to 0 on the spot).
            node.theta = Distance(corners[c - 1], corners[c]) > kSamePointM ? Heading(corners[c - 1], corners[c])
                                                                            : order.nodes.back().theta;
            node.map_id = options.map_id;
            node.task = task.id;
            node.ends_task = last;
            if (last && hold_follows) node.description = "relay post: the vehicle holds here";
            AppendEdgeAndNode(order, task.id, static_cast<int>(c), std::move(node));
          }
          if (first_move && corners.size() >= 2) {
            order.nodes.front().theta = Heading(corners[0], corners[1]);
          }
          break;
        }
        case TaskKind::kServe: {
          Node node;
          node.node_id = TaskNodeId(task.id);
          node.position = order.nodes.back().position;
          node.theta = order.nodes.back().theta;
          node.map_id = options.map_id;
          node.task = task.id;
          node.ends_task = true;
          const std::string goal_id = task.goal >= 0 && static_cast<size_t>(task.goal) < options.goal_ids.size()
                                          ? options.goal_ids[task.goal]
                                          : absl::StrCat(task.goal);
          node.description = absl::StrCat("goal ", goal_id, ": the vehicle serves it");
          Action action;
          action.action_type = options.service_action_type;
          action.action_id = absl::StrCat("t", task.id, ".serve");
          action.task = task.id;
          ActionParameter duration{"duration", true, task.end_s - task.start_s, ""};
          ActionParameter goal{"goalId", false, 0.0, goal_id};
          action.parameters = {duration, goal};
          node.actions.push_back(std::move(action));
          AppendEdgeAndNode(order, task.id, 1, std::move(node));
          break;
        }
        case TaskKind::kHold:
          break;
      }
    }
    orders.push_back(std::move(order));
  }
  return orders;
}

std::vector<bool> ReleasableTasks(const Plan& plan, const std::vector<bool>& ended) {
  const size_t n = plan.tasks.size();
  std::vector<bool> releasable(n, false);
  auto foreign_deps_ended = [&](const Task& task) {
    for (int dep : task.depends_on) {
      if (dep < 0 || static_cast<size_t>(dep) >= n) return false;
      if (plan.tasks[dep].robot != task.robot && !ended[dep]) return false;
    }
    return true;
  };
  std::vector<bool> blocked(plan.robots.size(), false);
  std::vector<int> previous(plan.robots.size(), -1);
  for (const Task& task : plan.tasks) {
    if (task.robot < 0 || static_cast<size_t>(task.robot) >= plan.robots.size()) continue;
    std::vector<bool>::reference robot_blocked = blocked[task.robot];
    const int before = previous[task.robot];
    previous[task.robot] = task.id;
    if (robot_blocked) continue;
    bool ok = ended[task.id];
    if (!ok) {
      ok = task.kind == TaskKind::kHold || foreign_deps_ended(task);
      if (ok && before >= 0 && plan.tasks[before].kind == TaskKind::kHold) {
        ok = foreign_deps_ended(plan.tasks[before]);
      }
    }
    releasable[task.id] = ok;
    if (!ok) robot_blocked = true;
  }
  return releasable;
}

int Release(const std::vector<bool>& releasable, Order& order) {
  int released = 0;
  bool base = true;
  for (size_t i = 0; i < order.nodes.size(); ++i) {
    Node& node = order.nodes[i];
    const int task = node.task;
    base = base && (task < 0 || (static_cast<size_t>(task) < releasable.size() && releasable[task]));
    node.released = base;
    if (i > 0) order.edges[i - 1].released = base;
    if (base) ++released;
  }
  return released;
}

std::string JsonQuote(std::string_view text) { return JsonString(text); }

std::string JsonNumber(double value) {
  if (value == 0.0) return "0";  // also -0
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string OrderJson(const Order& order, const MessageHeader& header, size_t first_node) {
  std::string out;
  absl::StrAppend(&out, "{\"headerId\":", header.header_id, ",\"timestamp\":", JsonQuote(header.timestamp),
                  ",\"version\":", JsonQuote(header.version), ",\"manufacturer\":", JsonQuote(header.manufacturer),
                  ",\"serialNumber\":", JsonQuote(header.serial_number), ",\"orderId\":", JsonQuote(order.order_id),
                  ",\"orderUpdateId\":", order.order_update_id, ",\"nodes\":[");
  for (size_t i = first_node; i < order.nodes.size(); ++i) {
    const Node& node = order.nodes[i];
    absl::StrAppend(&out, i > first_node ? "," : "", "{\"nodeId\":", JsonQuote(node.node_id),
                    ",\"sequenceId\":", node.sequence_id, ",\"released\":", node.released ? "true" : "false");
    if (!node.description.empty()) absl::StrAppend(&out, ",\"nodeDescription\":", JsonQuote(node.description));
    absl::StrAppend(&out, ",\"nodePosition\":{\"x\":", JsonNumber(node.position.x), ",\"y\":",
                    JsonNumber(node.position.y), ",\"theta\":", JsonNumber(node.theta),
                    ",\"mapId\":", JsonQuote(node.map_id), "},\"actions\":[");
    // A stitching node's actions were sent with the order before.
    if (i > first_node || first_node == 0) {
      for (size_t a = 0; a < node.actions.size(); ++a) {
        if (a > 0) out += ",";
        AppendActionJson(node.actions[a], out);
      }
    }
    out += "]}";
  }
  out += "],\"edges\":[";
  for (size_t i = first_node; i < order.edges.size(); ++i) {
    const Edge& edge = order.edges[i];
    absl::StrAppend(&out, i > first_node ? "," : "", "{\"edgeId\":", JsonQuote(edge.edge_id),
                    ",\"sequenceId\":", edge.sequence_id, ",\"released\":", edge.released ? "true" : "false",
                    ",\"startNodeId\":", JsonQuote(edge.start_node_id), ",\"endNodeId\":",
                    JsonQuote(edge.end_node_id), ",\"actions\":[]}");
  }
  out += "]}";
  return out;
}

}  // namespace relayplan::vda5050
