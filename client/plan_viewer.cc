#include "client/plan_viewer.h"

#include <cmath>
#include <fstream>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "relayplan/v1/common.pb.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

// The page template (client/plan_viewer.html), generated into a raw string.
constexpr char kPage[] =
#include "client/plan_viewer_page.inc"
    ;
constexpr std::string_view kPlaceholder = "/*RELAYPLAN_PLAN_DATA*/";

// A small JSON writer: numbers with a fixed precision, strings escaped
// (including '<', so the data cannot close its <script> block).
class Json {
 public:
  Json& Raw(std::string_view text) {
    out_.append(text.data(), text.size());
    return *this;
  }
  Json& String(std::string_view text) {
    out_.push_back('"');
    for (const char c : text) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        out_.push_back('\\');
        out_.push_back(c);
      } else if (u < 0x20 || c == '<' || c == '>' || c == '&') {
        out_ += absl::StrFormat("\\u%04x", u);
      } else {
        out_.push_back(c);
      }
    }
    out_.push_back('"');
    return *this;
  }
  Json& Number(double value) {
    if (!std::isfinite(value)) return Raw("0");
    std::string text = absl::StrFormat("%.3f", value);
    while (!text.empty() && text.back() == '0') text.pop_back();
    if (!text.empty() && text.back() == '.') text.pop_back();
    if (text == "-0") text = "0";
    return Raw(text);
  }
  Json& Seconds(double value) {
    if (!std::isfinite(value)) return Raw("0");
    return Raw(absl::StrFormat("%.6f", value));
  }
  Json& Int(int64_t value) { return Raw(absl::StrCat(value)); }
  Json& Point(const v1::Point2& p) {
    Raw("[");
    Number(p.x());
    Raw(",");
    Number(p.y());
    return Raw("]");
  }
  Json& Key(std::string_view key) {
    String(key);
    return Raw(":");
  }
  std::string& text() { return out_; }

 private:
  std::string out_;
};

const char* RoleName(v1::Role role) {
  switch (role) {
    case v1::ROLE_RELAY:
      return "relay";
    case v1::ROLE_PRIMARY:
      return "primary";
    case v1::ROLE_IDLE:
      return "idle";
    default:
      return "unspecified";
  }
}

std::string StrategyName(v1::Strategy strategy) {
  const int value = static_cast<int>(strategy);
  if (value >= v1::STRATEGY_S1_CLUSTER_DISTANCE && value <= v1::STRATEGY_S8_DISTANCE_X_PRIMARIES_X_WORST_COST) {
    return absl::StrCat("S", value - v1::STRATEGY_S1_CLUSTER_DISTANCE + 1);
  }
  if (value >= v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS &&
      value <= v1::STRATEGY_C9_RELAY_DISTANCE_LEVEL_MOST_PRIMARIES) {
    return absl::StrCat("C", value - v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS + 1);
  }
  return value == v1::STRATEGY_AUTO ? "AUTO" : "unspecified";
}

std::string UnservedName(v1::UnservedReason reason) {
  std::string name = v1::UnservedReason_Name(reason);
  const std::string_view prefix = "UNSERVED_REASON_";
  if (name.rfind(prefix, 0) == 0) name = name.substr(prefix.size());
  for (char& c : name) c = c == '_' ? ' ' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

std::string Seconds(double seconds) { return absl::StrFormat("%.1f s", seconds); }

}  // namespace

absl::StatusOr<std::string> RenderPlanViewer(const v1::OccupancyGrid& grid, const v1::RelayTree& tree,
                                             const v1::Plan& plan, const PlanViewerOptions& options) {
  const uint64_t cells = static_cast<uint64_t>(grid.width()) * grid.height();
  if (grid.width() == 0 || grid.height() == 0 || grid.data().size() != cells) {
    return absl::InvalidArgumentError("grid: data must hold width x height bytes");
  }
  if (!(grid.resolution_m() > 0)) return absl::InvalidArgumentError("grid.resolution_m: must be > 0");
  const int goals = tree.goals_size();
  const int robots = plan.robots_size();
  const int clusters = tree.clusters_size();
  std::vector<int> goal_service(goals, -1);
  std::vector<int> goal_cluster(goals, -1);
  std::vector<std::string> goal_unserved(goals);
  std::vector<int> robot_services(robots, 0);
  for (int c = 0; c < clusters; ++c) {
    for (const int g : tree.clusters(c).goal_indices()) {
      if (g < 0 || g >= goals) return absl::InvalidArgumentError(absl::StrCat("tree.clusters[", c, "].goal_indices"));
      goal_cluster[g] = c;
    }
  }
  for (int s = 0; s < plan.services_size(); ++s) {
    const v1::GoalService& service = plan.services(s);
    if (service.goal_index() < 0 || service.goal_index() >= goals) {
      return absl::InvalidArgumentError(absl::StrCat("plan.services[", s, "].goal_index: not a goal of the tree"));
    }
    if (service.robot_index() < 0 || service.robot_index() >= robots) {
      return absl::InvalidArgumentError(absl::StrCat("plan.services[", s, "].robot_index: not a robot of the plan"));
    }
    for (int k = 0; k < service.chain_size(); ++k) {
      const int r = service.chain(k).robot_index();
      if (r < 0 || r >= robots) {
        return absl::InvalidArgumentError(
            absl::StrCat("plan.services[", s, "].chain[", k, "].robot_index: not a robot of the plan"));
      }
    }
    goal_service[service.goal_index()] = s;
    ++robot_services[service.robot_index()];
  }
  for (const v1::UnservedGoal& unserved : plan.unserved()) {
    if (unserved.goal_index() >= 0 && unserved.goal_index() < goals) {
      goal_unserved[unserved.goal_index()] = UnservedName(unserved.reason());
    }
  }

  std::string classes(cells, '\0');
  for (uint64_t i = 0; i < cells; ++i) {
    const int8_t value = static_cast<int8_t>(grid.data()[i]);
    classes[i] = value < 0 ? '\1' : (value >= 65 ? '\2' : '\0');
  }

  const std::string strategy = StrategyName(plan.strategy());
  const std::string title =
      options.title.empty() ? absl::StrCat("relayplan plan: ", strategy, ", ", goals, " goals, ", robots, " robots")
                            : options.title;
  Json json;
  json.Raw("{").Key("title").String(title).Raw(",");
  json.Key("map").Raw("{").Key("width").Int(grid.width()).Raw(",").Key("height").Int(grid.height()).Raw(",");
  json.Key("resolution").Number(grid.resolution_m()).Raw(",").Key("origin").Raw("{");
  json.Key("x").Number(grid.origin().x()).Raw(",").Key("y").Number(grid.origin().y()).Raw(",");
  json.Key("yaw").Raw(absl::StrFormat("%.9g", grid.origin().yaw())).Raw("},");
  json.Key("cells").String(absl::Base64Escape(classes)).Raw("},");
  json.Key("base_station").Point(tree.base_station()).Raw(",");

  json.Key("clusters").Raw("[");
  for (int c = 0; c < clusters; ++c) {
    const v1::Cluster& cluster = tree.clusters(c);
    if (c > 0) json.Raw(",");
    json.Raw("{").Key("id").Int(c).Raw(",").Key("at_base_station").Raw(cluster.at_base_station() ? "true" : "false");
    json.Raw(",").Key("x_mc").Point(cluster.x_mc().position()).Raw(",").Key("chain").Raw("[");
    for (int k = 0; k < cluster.chain_size(); ++k) {
      if (k > 0) json.Raw(",");
      json.Point(cluster.chain(k).position());
    }
    json.Raw("]}");
  }
  json.Raw("],");

  json.Key("goals").Raw("[");
  for (int g = 0; g < goals; ++g) {
    if (g > 0) json.Raw(",");
    json.Raw("{").Key("id").String(tree.goals(g).id()).Raw(",").Key("p").Point(tree.goals(g).position());
    json.Raw(",").Key("cluster").Int(goal_cluster[g]).Raw(",").Key("service").Int(goal_service[g]);
    json.Raw(",").Key("unserved").String(goal_unserved[g].empty() ? "unknown" : goal_unserved[g]).Raw("}");
  }
  json.Raw("],");

  json.Key("robots").Raw("[");
  for (int r = 0; r < robots; ++r) {
    const v1::RobotSchedule& robot = plan.robots(r);
    if (r > 0) json.Raw(",");
    json.Raw("{").Key("id").String(robot.robot_id()).Raw(",").Key("start").Point(robot.start_position());
    json.Raw(",").Key("services").Int(robot_services[r]).Raw(",").Key("distance_m").Number(robot.distance_m());
    json.Raw(",").Key("segments").Raw("[");
    for (int s = 0; s < robot.segments_size(); ++s) {
      const v1::Segment& segment = robot.segments(s);
      if (s > 0) json.Raw(",");
      json.Raw("{").Key("role").String(RoleName(segment.role())).Raw(",");
      json.Key("cluster").Int(segment.role() == v1::ROLE_IDLE ? -1 : segment.cluster()).Raw(",");
      if (segment.has_leg()) {
        json.Key("t0").Seconds(segment.leg().start_s()).Raw(",").Key("t1").Seconds(segment.leg().end_s()).Raw(",");
        json.Key("path").Raw("[");
        for (int k = 0; k < segment.leg().path_size(); ++k) {
          if (k > 0) json.Raw(",");
          json.Point(segment.leg().path(k));
        }
        if (segment.leg().path_size() == 0) json.Point(robot.start_position());
        json.Raw("]");
      } else {
        json.Key("t0").Seconds(segment.stay().from_s()).Raw(",").Key("t1").Seconds(segment.stay().to_s()).Raw(",");
        json.Key("stay").Point(segment.stay().position());
      }
      json.Raw("}");
    }
    json.Raw("]}");
  }
  json.Raw("],");

  json.Key("services").Raw("[");
  for (int s = 0; s < plan.services_size(); ++s) {
    const v1::GoalService& service = plan.services(s);
    if (s > 0) json.Raw(",");
    json.Raw("{").Key("goal").Int(service.goal_index()).Raw(",").Key("robot").Int(service.robot_index()).Raw(",");
    json.Key("t0").Seconds(service.start_s()).Raw(",").Key("t1").Seconds(service.end_s()).Raw(",");
    json.Key("chain").Raw("[");
    for (int k = 0; k < service.chain_size(); ++k) {
      if (k > 0) json.Raw(",");
      json.Raw("{").Key("robot").Int(service.chain(k).robot_index()).Raw(",").Key("p").Point(
          service.chain(k).position());
      json.Raw("}");
    }
    json.Raw("]}");
  }
  json.Raw("],");

  json.Key("summary").Raw("{").Key("mission_time_s").Seconds(plan.mission_time_s()).Raw("},");
  std::vector<std::pair<std::string, std::string>> rows = {
      {"strategy", strategy},
      {"mission time", Seconds(plan.mission_time_s())},
      {"lower bound", Seconds(plan.lower_bound_s())},
      {"goals served", absl::StrCat(plan.services_size(), " of ", goals)},
      {"goals unserved", absl::StrCat(plan.unserved_size())},
      {"clusters", absl::StrCat(clusters)},
      {"robots", absl::StrCat(robots)},
      {"robots used as relays", absl::StrCat(plan.relays_used())},
      {"relay posts filled", absl::StrCat(plan.relay_posts_filled())},
      {"idle robots", absl::StrCat(plan.idle_robot_ids_size())},
      {"excluded robots", absl::StrCat(plan.excluded_robots_size())},
      {"distance travelled", absl::StrFormat("%.1f m", plan.total_distance_m())},
      {"comm range", absl::StrFormat("%.1f m", tree.comm_range_m())},
      {"map", absl::StrFormat("%u x %u cells at %.3g m", grid.width(), grid.height(), grid.resolution_m())},
  };
  rows.insert(rows.end(), options.extra_summary.begin(), options.extra_summary.end());
  json.Key("summary_rows").Raw("[");
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) json.Raw(",");
    json.Raw("[").String(rows[i].first).Raw(",").String(rows[i].second).Raw("]");
  }
  json.Raw("]}");

  std::string page(kPage);
  const size_t at = page.find(kPlaceholder);
  if (at == std::string::npos) return absl::InternalError("plan viewer template lacks its data placeholder");
  page.replace(at, kPlaceholder.size(), json.text());
  return page;
}

absl::Status WritePlanViewer(const v1::OccupancyGrid& grid, const v1::RelayTree& tree, const v1::Plan& plan,
                             const std::string& path, const PlanViewerOptions& options) {
  absl::StatusOr<std::string> page = RenderPlanViewer(grid, tree, plan, options);
  if (!page.ok()) return page.status();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return absl::InvalidArgumentError(absl::StrCat("--html: cannot write '", path, "'"));
  out << *page;
  out.close();
  if (!out) return absl::InvalidArgumentError(absl::StrCat("--html: cannot write '", path, "'"));
  return absl::OkStatus();
}

}  // namespace relayplan::client
