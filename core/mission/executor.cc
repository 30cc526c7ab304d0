#include "core/mission/executor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <queue>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"
#include "core/allocate/linear_assignment.h"
#include "core/allocate/reassign.h"
#include "core/common/parallel_for.h"
#include "core/common/status_macros.h"
#include "core/fmm/path_descent.h"
#include "core/grid/scenarios.h"
#include "core/mission/dispatch_policy.h"
#include "core/mission/lower_bound.h"
#include "core/mission/task_graph.h"
#include "core/travel/travel_table.h"
#include "core/team/team_admission.h"

namespace relayplan {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr int kStopCheckInterval = 64;
// A mission's own field cache (Execute): used when the goals' complete
// fields would take more than kOwnFieldCacheFactor x the caller's bound, and
// bounded at min(kMissionFieldCacheBytes, the caller's bound / 4). In the
// large scenario (2000 x 2000 cells, 1000-5000 goals: 31-78 x) the goals'
// partial fields filled the caller's 512 MiB and no later request reused
// them, and 128 MiB cost no more CPU than 512; on uos_avz (1000 goals:
// 3.7 x) they stay in the caller's cache, where a warm request finds them
// (its execute stage 51 ms against 189-242 ms with an own cache).
constexpr int64_t kOwnFieldCacheFactor = 16;
constexpr int64_t kMissionFieldCacheBytes = int64_t{128} << 20;

// Travel costs and paths between cells (metres), from the travel table
// (travel_table.h) and the uniform-speed fields of the cache.
//
// A target's hub is the anchor nearest to it by the table (ties: smaller cell
// index). Each (robot, target) pair is costed and routed by the first rule
// that applies, and its leg descends the same fields as its cost:
// - nearby trips (a robot picking its next goal inside its cluster): the
//   robot's field, marched only until the nearest of the cluster's
//   unassigned goals is frozen (exact; only the cheapest is asked for);
// - the robot stands on an anchor: the table's row of that anchor (exact);
// - the robot stands where no tree point is (its start position): its own
//   field, marched until every target is frozen (exact);
// - the target is an anchor: the table's row of the target (exact);
// - otherwise the target's hub h: the cost is D_h(r) + D_h(t), an upper
//   bound of the distance, and the path follows the hub field's descent from
//   r until it enters the ball D_t < D_t(h) around t (frozen once h is), then
//   descends t's field.
// The rules depend only on the cells, never on what the cache holds, and a
// partial field's frozen values equal a complete one's, so a plan does not
// depend on the cache's history. Fields are fetched from the cache for each
// use and never held, so the cache's byte bound also bounds what a mission
// keeps (an evicted field is marched again as far as a path needs, to the
// same values).
class Travel {
 public:
  struct Target {
    CellIndex cell;
    CellIndex hub;  // the x_mc of the target's cluster (an anchor)
  };

  Travel(const OccupancyGrid& grid, FieldCache& cache, const StopCondition& stop, const TravelTable& table)
      : grid_(grid), cache_(cache), stop_(stop), table_(table) {}

  // Metres from each `from` cell (rows) to each target (columns); with
  // `nearby`, +infinity for every target farther than the cheapest ones.
  absl::StatusOr<Eigen::MatrixXd> Costs(absl::Span<const CellIndex> from, absl::Span<const Target> to, bool nearby) {
    Eigen::MatrixXd costs(from.size(), to.size());
    std::vector<CellIndex> targets;
    for (const Target& t : to) targets.push_back(t.cell);
    for (size_t i = 0; i < from.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      if (nearby || !table_.IsPoint(from[i])) {
        RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<Field> field, FieldAt(from[i]));
        RELAYPLAN_RETURN_IF_ERROR(nearby ? field->EnsureAnyFrozen(targets, stop_)
                                         : field->EnsureFrozen(targets, stop_));
        for (size_t j = 0; j < to.size(); ++j) {
          costs(row, static_cast<Eigen::Index>(j)) = field->FrozenDistance(to[j].cell).value_or(kInfinity);
        }
        continue;
      }
      for (size_t j = 0; j < to.size(); ++j) {
        RELAYPLAN_ASSIGN_OR_RETURN(costs(row, static_cast<Eigen::Index>(j)), TableCost(from[i], to[j]));
      }
    }
    return costs;
  }

  // The path from `from` to `to` (cells and centres), by the rules above.
  // Anchors' fields are descended through the table's descent maps (the same
  // paths), so no anchor field is marched again.
  absl::StatusOr<GridPath> Path(CellIndex from, const Target& to, bool nearby) {
    const PathKey key{from, to.cell, nearby};
    if (const auto it = paths_.find(key); it != paths_.end()) return it->second;
    RELAYPLAN_ASSIGN_OR_RETURN(GridPath path, ComputePath(from, to, nearby));
    paths_.emplace(key, path);
    return path;
  }

 private:
  using PathKey = std::tuple<CellIndex, CellIndex, bool>;

  absl::StatusOr<GridPath> ComputePath(CellIndex from, const Target& to, bool nearby) {
    const auto reversed = [](GridPath path) {
      std::reverse(path.cells.begin(), path.cells.end());
      std::reverse(path.points.begin(), path.points.end());
      return path;
    };
    if (nearby || !table_.IsPoint(from)) {
      RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<Field> robot, FieldAt(from));
      RELAYPLAN_ASSIGN_OR_RETURN(GridPath path, robot->DescendFrom(grid_, to.cell, stop_));
      return reversed(std::move(path));
    }
    if (table_.IsAnchor(from)) {
      RELAYPLAN_ASSIGN_OR_RETURN(GridPath path, table_.Descent(from).DescendFrom(grid_, to.cell));
      return reversed(std::move(path));
    }
    if (table_.IsAnchor(to.cell)) return table_.Descent(to.cell).DescendFrom(grid_, from);
    RELAYPLAN_ASSIGN_OR_RETURN(const CellIndex h, HubOf(to));
    RELAYPLAN_ASSIGN_OR_RETURN(GridPath approach, table_.Descent(h).DescendFrom(grid_, from));
    if (h == to.cell) return approach;
    RELAYPLAN_ASSIGN_OR_RETURN(std::shared_ptr<Field> target, FieldAt(to.cell));
    RELAYPLAN_ASSIGN_OR_RETURN(const float radius, target->Distance(h, stop_));
    size_t junction = 0;
    auto inside = [&](CellIndex c) {
      const std::optional<float> d = target->FrozenDistance(c);
      return d.has_value() && *d < radius;
    };
    while (junction + 1 < approach.cells.size() && !inside(approach.cells[junction])) ++junction;
    RELAYPLAN_ASSIGN_OR_RETURN(GridPath rest, target->DescendFrom(grid_, approach.cells[junction], stop_));
    approach.cells.resize(junction);
    approach.points.resize(junction);
    approach.cells.insert(approach.cells.end(), rest.cells.begin(), rest.cells.end());
    approach.points.insert(approach.points.end(), rest.points.begin(), rest.points.end());
    approach.length_m = PathLength(approach.points);
    return approach;
  }

  // The cost of a trip from a tree point by the table rules above.
  absl::StatusOr<double> TableCost(CellIndex from, const Target& to) {
    if (!table_.IsPoint(to.cell)) return absl::InternalError("a trip's target is not a point of the tree");
    if (table_.IsAnchor(from)) return table_.Distance(from, to.cell);
    if (table_.IsAnchor(to.cell)) return table_.Distance(to.cell, from);
    RELAYPLAN_ASSIGN_OR_RETURN(const CellIndex h, HubOf(to));
    return static_cast<double>(table_.Distance(h, from)) + table_.Distance(h, to.cell);
  }

  // The anchor nearest to the target (its own cluster's x_mc is one), so the
  // target's field is marched over the smallest ball.
  absl::StatusOr<CellIndex> HubOf(const Target& target) {
    auto it = hub_of_.find(target.cell);
    if (it != hub_of_.end()) return it->second;
    if (!table_.IsAnchor(target.hub) || !table_.IsPoint(target.cell)) {
      return absl::InternalError("a trip's hub or target is not in the travel table");
    }
    CellIndex best = target.hub;
    float best_distance = table_.Distance(target.hub, target.cell);
    for (const CellIndex anchor : table_.anchors()) {
      const float d = table_.Distance(anchor, target.cell);
      if (d < best_distance || (d == best_distance && anchor < best)) {
        best = anchor;
        best_distance = d;
      }
    }
    hub_of_.emplace(target.cell, best);
    return best;
  }

  absl::StatusOr<std::shared_ptr<Field>> FieldAt(CellIndex source) {
    return cache_.GetField(grid_, source, SpeedKind::kUniform);
  }

  const OccupancyGrid& grid_;
  FieldCache& cache_;
  const StopCondition& stop_;
  const TravelTable& table_;
  std::unordered_map<CellIndex, CellIndex> hub_of_;
  // Paths computed so far (the simulations of one order share most trips).
  absl::flat_hash_map<PathKey, GridPath> paths_;
};

enum class RobotState : uint8_t { kStranded, kFree, kToRelay, kAtRelay, kToGoal, kWaiting, kServing };

struct RobotRuntime {
  RobotState state = RobotState::kFree;
  CellIndex cell = 0;
  Point2 position;
  double busy_until = 0.0;  // end of its last finished or scheduled task
  int last_task = -1;       // its latest task
  // What its latest trip to a post or goal waited for: the GO (or, with no
  // leg, its task before) and the dispatch that sent it (-1 when none).
  int arrival_task = -1;
  int arrival_barrier = -1;
  int cluster = -1;
  int goal = -1;
  int slot = -1;
  double service_start = 0.0;
  int service_task = -1;
  // On a post: its HOLD, what its arrival there waited for, and how many
  // open clusters it stands for.
  int hold = -1;
  int hold_arrival = -1;
  int hold_barrier = -1;
  int relay_for = 0;
  // The clusters whose posts it goes to or holds (one entry per post), and
  // the (cluster, slot) posts shared while it was on its way, registered
  // when it arrives.
  std::vector<int> holding_for;
  std::vector<std::pair<int, int>> pending_posts;
  // Look-ahead dispatch: the posts it goes to once its present work ends
  // (the first is its trip; the others share that cell), the trip's path
  // (none when it is already there) and its arrival there.
  std::vector<std::pair<int, int>> reserved_posts;
  std::optional<GridPath> reserved_path;
  double reserved_arrival = 0.0;
};

struct ClusterRuntime {
  bool open = false;
  bool done = false;
  bool ready = false;
  std::vector<CellIndex> slots;  // relay positions: the chain BS -> x_mc, then x_mc
  std::vector<int> slot_robot;
  int in_place = 0;
  std::vector<int> unassigned;  // goals not yet given to a visitor, ascending
  int remaining = 0;            // goals not yet served
  std::vector<int> waiting;     // visitors at their goals waiting for the chain
  std::vector<int> slot_hold;   // the HOLD task of each slot's robot
  std::vector<int> slot_arrival;  // what each slot's robot's arrival waited for
  std::vector<int> slot_barrier;
};

enum class EventKind : uint8_t { kArriveRelay, kArriveGoal, kServiceEnd };

struct Event {
  double time;
  int64_t sequence;
  int robot;
  EventKind kind;
  bool operator>(const Event& other) const {
    if (time != other.time) return time > other.time;
    return sequence > other.sequence;
  }
};

// What one simulation hands back (Mission::Finish).
struct MissionCandidates {
  std::optional<Plan> paper;  // whole but for lower_bound_s
  // Graph, schedule, services and robots; DeriveScheduleFromTasks and the
  // lower bound still to do (with pipelined_go_length, per task).
  std::optional<Plan> pipelined;
  std::vector<double> pipelined_go_length;
  double pipelined_time = 0.0;  // its mission time (the last SERVE's end)
};

// How a simulation opens clusters and fills their posts.
enum class Dispatching : uint8_t {
  // The rules of executor.h: clusters open when robots are freed, posts go
  // to the robots free at that moment (PAPER's simulation).
  kAtFreeing,
  // A cluster counts as finished for opening the next once all its goals are
  // given out; the posts of an opening cluster go to whoever reaches them
  // first: a robot whose remaining work is all decided counts from the time
  // it becomes free (the end of its last service, or of the last service its
  // posts are held for) and leaves for the post then; a robot standing on,
  // on its way to or due at a post's cell holds it for the new cluster too.
  kLookahead,
};

class Mission {
 public:
  Mission(const OccupancyGrid& grid, const RelayTree& tree, absl::Span<const Robot> robots,
          const ClusterOrder& order, const Eigen::MatrixXd& cluster_distance, const MissionOptions& options,
          const StopCondition& stop, Travel& travel, Dispatching dispatching)
      : grid_(grid),
        tree_(tree),
        robots_(robots),
        order_(order),
        options_(options),
        stop_(stop),
        travel_(travel),
        policy_(order, cluster_distance),
        lookahead_(dispatching == Dispatching::kLookahead) {}

  absl::StatusOr<MissionCandidates> Run(bool paper, bool pipelined) {
    Initialise();
    RELAYPLAN_RETURN_IF_ERROR(Dispatch(0.0));
    int64_t handled = 0;
    while (!events_.empty()) {
      const double now = events_.top().time;
      freed_ = false;
      while (!events_.empty() && events_.top().time == now) {
        const Event event = events_.top();
        events_.pop();
        if (++handled % kStopCheckInterval == 0 && stop_.ShouldStop()) return stop_.Status();
        RELAYPLAN_RETURN_IF_ERROR(Handle(event, now));
      }
      if (freed_) RELAYPLAN_RETURN_IF_ERROR(Dispatch(now));
    }
    for (size_t c = 0; c < clusters_.size(); ++c) {
      if (!clusters_[c].done) {
        return absl::InternalError(absl::StrCat("the mission stalled with cluster ", c, " unfinished"));
      }
    }
    return Finish(paper, pipelined);
  }

 private:
  void Initialise() {
    const std::vector<bool> reaching = RobotsReachingBaseStation(grid_, tree_, robots_);
    runtime_.resize(robots_.size());
    plan_.robots.resize(robots_.size());
    int taking_part = 0;
    for (size_t r = 0; r < robots_.size(); ++r) {
      RobotRuntime& robot = runtime_[r];
      robot.position = robots_[r].start;
      robot.cell = grid_.Index(*grid_.WorldToCell(robots_[r].start));
      // A robot beyond options.robots_used stays at its start (no task).
      const bool takes_part =
          reaching[r] && (options_.robots_used <= 0 || taking_part < options_.robots_used);
      if (takes_part) ++taking_part;
      robot.state = takes_part ? RobotState::kFree : RobotState::kStranded;
      plan_.robots[r].id = robots_[r].id;
      plan_.robots[r].start = robots_[r].start;
      plan_.robots[r].reaches_base_station = reaching[r];
    }
    clusters_.resize(tree_.clusters.size());
    for (size_t c = 0; c < tree_.clusters.size(); ++c) {
      const Cluster& cluster = tree_.clusters[c];
      ClusterRuntime& runtime = clusters_[c];
      if (!cluster.at_base_station) {
        for (const GridPosition& relay : cluster.chain) runtime.slots.push_back(relay.index);
        runtime.slots.push_back(cluster.x_mc.index);
      }
      runtime.slot_robot.assign(runtime.slots.size(), -1);
      runtime.slot_hold.assign(runtime.slots.size(), -1);
      runtime.slot_arrival.assign(runtime.slots.size(), -1);
      runtime.slot_barrier.assign(runtime.slots.size(), -1);
      runtime.unassigned = cluster.goals;
      runtime.remaining = static_cast<int>(cluster.goals.size());
    }
    plan_.map_digest = tree_.map_digest;
    plan_.unserved = tree_.unserved;
  }

  int Relays(int c) const { return static_cast<int>(clusters_[c].slots.size()); }

  // With `for_opening` in look-ahead dispatch, a cluster whose goals are
  // all given to visitors counts as done: the next one may open.
  std::vector<ClusterStatus> Statuses(bool for_opening = false) const {
    std::vector<ClusterStatus> statuses(clusters_.size());
    for (size_t c = 0; c < clusters_.size(); ++c) {
      const bool done = clusters_[c].done || (for_opening && lookahead_ && clusters_[c].open &&
                                              clusters_[c].unassigned.empty());
      statuses[c] = ClusterStatus{clusters_[c].open, done, Relays(static_cast<int>(c)), clusters_[c].remaining};
    }
    return statuses;
  }

  // Overlapping dispatch: a robot holding a post of an unfinished cluster
  // that is also a post of cluster c (opening) stays there for c too. With
  // look-ahead, so does a robot on its way to that cell for another cluster,
  // or due to go there once it is free (it registers on arrival).
  int ShareStandingRelays(int c) {
    ClusterRuntime& cluster = clusters_[c];
    int shared = 0;
    for (size_t s = 0; s < cluster.slots.size(); ++s) {
      for (size_t r = 0; r < runtime_.size(); ++r) {
        RobotRuntime& robot = runtime_[r];
        const bool standing = robot.state == RobotState::kAtRelay && robot.cell == cluster.slots[s] &&
                              robot.hold >= 0 && robot.reserved_posts.empty();
        const bool on_its_way = lookahead_ && robot.state == RobotState::kToRelay &&
                                robot.cell == cluster.slots[s] && robot.reserved_posts.empty();
        const bool due = lookahead_ && !robot.reserved_posts.empty() &&
                         clusters_[robot.reserved_posts.front().first].slots[robot.reserved_posts.front().second] ==
                             cluster.slots[s];
        if (!standing && !on_its_way && !due) continue;
        if (std::find(cluster.slot_robot.begin(), cluster.slot_robot.end(), static_cast<int>(r)) !=
            cluster.slot_robot.end()) {
          continue;
        }
        cluster.slot_robot[s] = static_cast<int>(r);
        if (due) {
          robot.reserved_posts.push_back({c, static_cast<int>(s)});
        } else if (on_its_way) {
          robot.pending_posts.push_back({c, static_cast<int>(s)});
          robot.holding_for.push_back(c);
          ++robot.relay_for;
        } else {
          cluster.slot_hold[s] = robot.hold;
          cluster.slot_arrival[s] = robot.hold_arrival;
          cluster.slot_barrier[s] = robot.hold_barrier;
          robot.holding_for.push_back(c);
          ++robot.relay_for;
          ++cluster.in_place;
        }
        ++shared;
        break;
      }
    }
    return shared;
  }

  std::vector<int> FreeRobots() const {
    std::vector<int> free;
    for (size_t r = 0; r < runtime_.size(); ++r)
      if (runtime_[r].state == RobotState::kFree) free.push_back(static_cast<int>(r));
    return free;
  }

  absl::Status Dispatch(double now) {
    dispatching_ = true;
    const absl::Status status = DispatchFree(now);
    dispatching_ = false;
    return status;
  }

  absl::Status DispatchFree(double now) {
    if (lookahead_) return DispatchLookahead(now);
    std::vector<int> free = FreeRobots();
    if (free.empty()) return absl::OkStatus();
    const std::vector<int> opening = policy_.ClustersToOpen(Statuses(/*for_opening=*/true), static_cast<int>(free.size()));
    for (int c : opening) clusters_[c].open = true;

    // Relay positions of the clusters being opened, in one assignment.
    std::vector<std::pair<int, int>> slot_refs;  // (cluster, slot)
    std::vector<Travel::Target> slot_cells;
    for (int c : opening) {
      const int shared = lookahead_ ? ShareStandingRelays(c) : 0;
      plan_.relay_posts_filled += Relays(c) - shared;
      for (int s = 0; s < Relays(c); ++s) {
        if (clusters_[c].slot_robot[s] >= 0) continue;
        slot_refs.push_back({c, s});
        slot_cells.push_back({clusters_[c].slots[s], tree_.clusters[c].x_mc.index});
      }
      if (clusters_[c].in_place == Relays(c)) clusters_[c].ready = true;
    }
    if (!slot_cells.empty()) {
      RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<int> robot_of_slot, AssignCells(free, slot_cells, now,
                                                                                    RobotRole::kRelay, &slot_refs));
      std::vector<int> still_free;
      std::unordered_set<int> used(robot_of_slot.begin(), robot_of_slot.end());
      for (int r : free)
        if (!used.count(r)) still_free.push_back(r);
      free.swap(still_free);
    }
    return ShareVisitors(free, now);
  }

  // A robot that can take a post, and from when (seconds).
  struct AvailableRobot {
    int robot;
    double free_at;
  };

  // Look-ahead dispatch (Dispatching::kLookahead): clusters open for the
  // robots free now and those whose remaining work is all decided, posts go
  // by arrival time (PostByArrival), the robots free now and left over
  // visit. Repeats while clusters open, since goals given out in one round
  // may let the next cluster open.
  absl::Status DispatchLookahead(double now) {
    for (size_t round = 0; round <= clusters_.size(); ++round) {
      const std::vector<AvailableRobot> available = AvailableRobots(now);
      if (available.empty()) return absl::OkStatus();
      const std::vector<int> opening =
          policy_.ClustersToOpen(Statuses(/*for_opening=*/true), static_cast<int>(available.size()));
      std::vector<std::pair<int, int>> slot_refs;  // (cluster, slot)
      std::vector<Travel::Target> slot_cells;
      for (int c : opening) {
        clusters_[c].open = true;
        plan_.relay_posts_filled += Relays(c) - ShareStandingRelays(c);
        for (int s = 0; s < Relays(c); ++s) {
          if (clusters_[c].slot_robot[s] >= 0) continue;
          slot_refs.push_back({c, s});
          slot_cells.push_back({clusters_[c].slots[s], tree_.clusters[c].x_mc.index});
        }
        if (clusters_[c].in_place == Relays(c)) clusters_[c].ready = true;
      }
      // Robots that now hold a post of an opening cluster for it too are no
      // longer free when they were.
      if (!slot_cells.empty()) RELAYPLAN_RETURN_IF_ERROR(PostByArrival(AvailableRobots(now), slot_cells, slot_refs, now));
      RELAYPLAN_RETURN_IF_ERROR(ShareVisitors(FreeRobots(), now));
      if (opening.empty()) break;
    }
    return absl::OkStatus();
  }

  // The robots free now (from now), and those neither free nor due at a post
  // whose remaining work is all decided: a visitor on the last goal of a
  // cluster with none left to give out (from the end of that service), a
  // relay whose clusters have none left to give out (from the last end of
  // their services). Times follow the executor's rules: a service starts at
  // max(visitor's arrival, chain ready), a cluster's chain is ready when its
  // last post is reached.
  std::vector<AvailableRobot> AvailableRobots(double now) const {
    const size_t k = clusters_.size();
    std::vector<double> ready(k, -kInfinity);
    for (size_t c = 0; c < k; ++c) {
      const ClusterRuntime& cluster = clusters_[c];
      if (!cluster.open || cluster.done || cluster.ready) continue;
      for (size_t s = 0; s < cluster.slots.size(); ++s) {
        const int r = cluster.slot_robot[s];
        if (r < 0) {
          ready[c] = kInfinity;
          break;
        }
        const RobotRuntime& robot = runtime_[r];
        const std::pair<int, int> post(static_cast<int>(c), static_cast<int>(s));
        if (std::find(robot.reserved_posts.begin(), robot.reserved_posts.end(), post) != robot.reserved_posts.end()) {
          ready[c] = std::max(ready[c], robot.reserved_arrival);
        } else if (robot.state == RobotState::kToRelay) {
          ready[c] = std::max(ready[c], robot.busy_until);
        }
      }
    }
    const auto visiting = [](RobotState state) {
      return state == RobotState::kToGoal || state == RobotState::kWaiting || state == RobotState::kServing;
    };
    const auto service_end = [&](const RobotRuntime& robot) {
      if (robot.state == RobotState::kServing) return robot.service_start + options_.service_time_s;
      const double arrival = robot.state == RobotState::kToGoal ? robot.busy_until : now;
      return std::max(arrival, ready[robot.cluster]) + options_.service_time_s;
    };
    std::vector<double> finish(k, now);
    for (const RobotRuntime& robot : runtime_) {
      if (visiting(robot.state)) finish[robot.cluster] = std::max(finish[robot.cluster], service_end(robot));
    }
    std::vector<AvailableRobot> available;
    for (size_t r = 0; r < runtime_.size(); ++r) {
      const RobotRuntime& robot = runtime_[r];
      const int id = static_cast<int>(r);
      if (robot.state == RobotState::kFree) {
        available.push_back({id, now});
        continue;
      }
      if (!robot.reserved_posts.empty()) continue;
      if (visiting(robot.state)) {
        if (clusters_[robot.cluster].unassigned.empty()) available.push_back({id, service_end(robot)});
        continue;
      }
      if ((robot.state != RobotState::kToRelay && robot.state != RobotState::kAtRelay) || robot.holding_for.empty()) {
        continue;
      }
      double free_at = robot.busy_until;
      bool decided = true;
      for (int c : robot.holding_for) {
        decided = decided && clusters_[c].unassigned.empty();
        free_at = std::max(free_at, finish[c]);
      }
      if (decided && std::isfinite(free_at)) available.push_back({id, free_at});
    }
    return available;
  }

  // Fills the posts `cells` ((cluster, slot) in `slot_refs`) from
  // `available`: first the smallest latest arrival any complete assignment
  // allows (arrival: free time + travel), then the least total arrival among
  // the assignments within it. A robot free now leaves at once; one free
  // later is due there (reserved_posts) and leaves when it is freed.
  absl::Status PostByArrival(absl::Span<const AvailableRobot> available, absl::Span<const Travel::Target> cells,
                             const std::vector<std::pair<int, int>>& slot_refs, double now) {
    std::vector<CellIndex> robot_cells;
    for (const AvailableRobot& a : available) robot_cells.push_back(runtime_[a.robot].cell);
    RELAYPLAN_ASSIGN_OR_RETURN(Eigen::MatrixXd costs, travel_.Costs(robot_cells, cells, /*nearby=*/false));
    for (size_t i = 0; i < available.size(); ++i) {
      costs.row(static_cast<Eigen::Index>(i)).array() += (available[i].free_at - now) * options_.speed_mps;
    }
    std::vector<double> levels;
    for (Eigen::Index i = 0; i < costs.size(); ++i)
      if (std::isfinite(costs.data()[i])) levels.push_back(costs.data()[i]);
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    const auto capped = [&](double level) {
      Eigen::MatrixXd within = costs;
      for (Eigen::Index i = 0; i < within.size(); ++i)
        if (within.data()[i] > level) within.data()[i] = kInfinity;
      return within;
    };
    // The smallest level with a complete assignment (the largest always has one).
    size_t low = 0;
    size_t high = levels.empty() ? 0 : levels.size() - 1;
    while (low < high) {
      const size_t middle = (low + high) / 2;
      RELAYPLAN_ASSIGN_OR_RETURN(const Assignment trial, SolveLinearAssignment(capped(levels[middle]), stop_));
      if (trial.pair_count == static_cast<int>(cells.size())) {
        high = middle;
      } else {
        low = middle + 1;
      }
    }
    RELAYPLAN_ASSIGN_OR_RETURN(const Assignment assignment,
                               SolveLinearAssignment(levels.empty() ? costs : capped(levels[low]), stop_));
    for (size_t j = 0; j < cells.size(); ++j) {
      const int row = assignment.col_to_row[j];
      if (row == kUnassigned) return absl::InternalError("a relay position was left without a robot");
      const int r = available[row].robot;
      const auto [c, s] = slot_refs[j];
      clusters_[c].slot_robot[s] = r;
      RobotRuntime& robot = runtime_[r];
      if (robot.state == RobotState::kFree) {
        RELAYPLAN_RETURN_IF_ERROR(SendToPost(r, c, s, cells[j], now));
        continue;
      }
      robot.reserved_posts.assign(1, {c, s});
      robot.reserved_path.reset();
      robot.reserved_arrival = available[row].free_at;
      if (cells[j].cell != robot.cell) {
        RELAYPLAN_ASSIGN_OR_RETURN(GridPath path, travel_.Path(robot.cell, cells[j], /*nearby=*/false));
        if (!(path.points.front() == robot.position)) path.points.insert(path.points.begin(), robot.position);
        robot.reserved_arrival += PathLength(path.points) / options_.speed_mps;
        robot.reserved_path = std::move(path);
      }
    }
    return absl::OkStatus();
  }

  // Sends robot r to post s of cluster c (at `cell`) now, for c alone.
  absl::Status SendToPost(int r, int c, int s, const Travel::Target& cell, double now) {
    RobotRuntime& robot = runtime_[r];
    robot.relay_for = 1;
    robot.holding_for.assign(1, c);
    robot.pending_posts.clear();
    robot.state = RobotState::kToRelay;
    robot.cluster = c;
    robot.slot = s;
    return Depart(r, cell, now, RobotRole::kRelay, c, /*nearby=*/false, EventKind::kArriveRelay);
  }

  // A robot due at posts (reserved_posts) leaves for them when it is freed.
  absl::Status Launch(int r, double now) {
    RobotRuntime& robot = runtime_[r];
    std::vector<std::pair<int, int>> posts;
    posts.swap(robot.reserved_posts);
    const auto [c, s] = posts.front();
    robot.state = RobotState::kToRelay;
    robot.cluster = c;
    robot.slot = s;
    robot.goal = -1;
    robot.relay_for = static_cast<int>(posts.size());
    robot.holding_for.clear();
    for (const auto& post : posts) robot.holding_for.push_back(post.first);
    robot.pending_posts.assign(posts.begin() + 1, posts.end());
    std::optional<GridPath> path = std::move(robot.reserved_path);
    robot.reserved_path.reset();
    return Depart(r, {clusters_[c].slots[s], tree_.clusters[c].x_mc.index}, now, RobotRole::kRelay, c,
                  /*nearby=*/false, EventKind::kArriveRelay, std::move(path));
  }

  // Assigns robots to target cells by Hungarian on travel distance and sends
  // them. For relay slots `slot_refs` names each cell's (cluster, slot); for
  // visitors the caller sends them itself (the returned robot per cell).
  absl::StatusOr<std::vector<int>> AssignCells(absl::Span<const int> robots, absl::Span<const Travel::Target> cells,
                                               double now, RobotRole role,
                                               const std::vector<std::pair<int, int>>* slot_refs) {
    std::vector<CellIndex> robot_cells;
    for (int r : robots) robot_cells.push_back(runtime_[r].cell);
    RELAYPLAN_ASSIGN_OR_RETURN(const Eigen::MatrixXd costs, travel_.Costs(robot_cells, cells, /*nearby=*/false));
    RELAYPLAN_ASSIGN_OR_RETURN(const Assignment assignment, SolveLinearAssignment(costs, stop_));
    std::vector<int> robot_of_cell(cells.size(), -1);
    for (size_t j = 0; j < cells.size(); ++j) {
      const int row = assignment.col_to_row[j];
      if (row == kUnassigned) {
        if (role == RobotRole::kRelay) return absl::InternalError("a relay position was left without a robot");
        continue;
      }
      robot_of_cell[j] = robots[row];
      if (role == RobotRole::kRelay) {
        const auto [c, s] = (*slot_refs)[j];
        clusters_[c].slot_robot[s] = robots[row];
        RELAYPLAN_RETURN_IF_ERROR(SendToPost(robots[row], c, s, cells[j], now));
      }
    }
    return robot_of_cell;
  }

  absl::Status ShareVisitors(const std::vector<int>& free, double now) {
    if (free.empty()) return absl::OkStatus();
    std::vector<int> wanting;
    std::vector<int> unassigned;
    for (int c : policy_.OpenUnfinished(Statuses())) {
      if (clusters_[c].unassigned.empty()) continue;
      wanting.push_back(c);
      unassigned.push_back(static_cast<int>(clusters_[c].unassigned.size()));
    }
    if (wanting.empty()) return absl::OkStatus();
    const std::vector<int> share = ProportionalShares(static_cast<int>(free.size()), unassigned);
    std::vector<Travel::Target> share_cells;
    std::vector<int> share_cluster;
    for (size_t i = 0; i < wanting.size(); ++i) {
      const CellIndex x_mc = tree_.clusters[wanting[i]].x_mc.index;
      for (int k = 0; k < share[i]; ++k) {
        share_cells.push_back({x_mc, x_mc});
        share_cluster.push_back(wanting[i]);
      }
    }
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<int> robot_of_share,
                               AssignCells(free, share_cells, now, RobotRole::kPrimary, nullptr));
    for (int c : wanting) {
      std::vector<int> members;
      for (size_t k = 0; k < share_cluster.size(); ++k)
        if (share_cluster[k] == c && robot_of_share[k] >= 0) members.push_back(robot_of_share[k]);
      if (members.empty()) continue;
      std::sort(members.begin(), members.end());
      ClusterRuntime& cluster = clusters_[c];
      std::vector<Travel::Target> goal_cells;
      for (int g : cluster.unassigned) goal_cells.push_back({tree_.goal_cells[g], tree_.clusters[c].x_mc.index});
      RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<int> robot_of_goal,
                                 AssignCells(members, goal_cells, now, RobotRole::kPrimary, nullptr));
      std::vector<int> still_unassigned;
      for (size_t j = 0; j < cluster.unassigned.size(); ++j) {
        const int r = robot_of_goal[j];
        if (r < 0) {
          still_unassigned.push_back(cluster.unassigned[j]);
          continue;
        }
        RELAYPLAN_RETURN_IF_ERROR(SendToGoal(r, c, cluster.unassigned[j], now, /*nearby=*/false));
      }
      cluster.unassigned.swap(still_unassigned);
    }
    return absl::OkStatus();
  }

  absl::Status SendToGoal(int r, int c, int goal, double now, bool nearby) {
    RobotRuntime& robot = runtime_[r];
    robot.state = RobotState::kToGoal;
    robot.cluster = c;
    robot.goal = goal;
    return Depart(r, {tree_.goal_cells[goal], tree_.clusters[c].x_mc.index}, now, RobotRole::kPrimary, c, nearby,
                  EventKind::kArriveGoal);
  }

  int NewTask(int r, TaskKind kind, double now, RobotRole role, int cluster) {
    Task task;
    task.id = static_cast<int>(tasks_.size());
    task.robot = r;
    task.kind = kind;
    task.start_s = now;
    task.end_s = now;
    task.role = role;
    task.cluster = cluster;
    task.position = runtime_[r].position;
    tasks_.push_back(std::move(task));
    barriers_.emplace_back();
    go_length_.push_back(0.0);
    runtime_[r].last_task = tasks_.back().id;
    return tasks_.back().id;
  }

  // `given`: the path already computed for this trip (look-ahead posts).
  absl::Status Depart(int r, Travel::Target to, double now, RobotRole role, int cluster, bool nearby,
                      EventKind arrival, std::optional<GridPath> given = std::nullopt) {
    const CellIndex target = to.cell;
    RobotRuntime& robot = runtime_[r];
    // A trip decided by a dispatch after the robot's own work ended waits for
    // the event that triggered the dispatch (PAPER's barrier).
    const int barrier = dispatching_ && trigger_ >= 0 && robot.busy_until < now ? trigger_ : -1;
    double arrival_time = now;
    if (target != robot.cell || !(robot.position == grid_.CellCentre(target))) {
      GridPath path;
      if (given) {
        path = *std::move(given);
      } else {
        RELAYPLAN_ASSIGN_OR_RETURN(path, travel_.Path(robot.cell, to, nearby));
      }
      if (!(path.points.front() == robot.position)) path.points.insert(path.points.begin(), robot.position);
      const double length = PathLength(path.points);
      arrival_time = now + length / options_.speed_mps;
      const int go = NewTask(r, TaskKind::kGo, now, role, cluster);
      go_length_[go] = length;
      tasks_[go].end_s = arrival_time;
      tasks_[go].position = path.points.back();
      tasks_[go].path = std::move(path.points);
      if (barrier >= 0) barriers_[go].push_back(barrier);
      robot.arrival_task = go;
      robot.arrival_barrier = -1;
      robot.busy_until = arrival_time;
    } else {
      robot.arrival_task = robot.last_task;
      robot.arrival_barrier = barrier;
    }
    robot.cell = target;
    robot.position = grid_.CellCentre(target);
    events_.push(Event{arrival_time, next_event_++, r, arrival});
    return absl::OkStatus();
  }

  void StartService(int r, double now) {
    RobotRuntime& robot = runtime_[r];
    robot.state = RobotState::kServing;
    robot.service_start = now;
    const int c = robot.cluster;
    const ClusterRuntime& cluster = clusters_[c];
    const int serve = NewTask(r, TaskKind::kServe, now, RobotRole::kPrimary, c);
    robot.service_task = serve;
    tasks_[serve].goal = robot.goal;
    std::vector<int>& depends = tasks_[serve].depends_on;
    if (robot.arrival_task >= 0) depends.push_back(robot.arrival_task);
    if (robot.arrival_barrier >= 0) barriers_[serve].push_back(robot.arrival_barrier);
    for (size_t s = 0; s < cluster.slots.size(); ++s) {
      if (cluster.slot_arrival[s] >= 0) depends.push_back(cluster.slot_arrival[s]);
      if (cluster.slot_barrier[s] >= 0) barriers_[serve].push_back(cluster.slot_barrier[s]);
    }
    events_.push(Event{now + options_.service_time_s, next_event_++, r, EventKind::kServiceEnd});
  }

  absl::Status Free(int r, double now) {
    RobotRuntime& robot = runtime_[r];
    robot.busy_until = now;
    if (!robot.reserved_posts.empty()) return Launch(r, now);
    robot.state = RobotState::kFree;
    robot.cluster = -1;
    robot.goal = -1;
    robot.slot = -1;
    freed_ = true;
    return absl::OkStatus();
  }

  absl::Status Handle(const Event& event, double now) {
    const int r = event.robot;
    RobotRuntime& robot = runtime_[r];
    ClusterRuntime& cluster = clusters_[robot.cluster];
    switch (event.kind) {
      case EventKind::kArriveRelay: {
        robot.state = RobotState::kAtRelay;
        const int hold = NewTask(r, TaskKind::kHold, now, RobotRole::kRelay, robot.cluster);
        robot.hold = hold;
        robot.hold_arrival = robot.arrival_task;
        robot.hold_barrier = robot.arrival_barrier;
        std::vector<std::pair<int, int>> posts = {{robot.cluster, robot.slot}};
        posts.insert(posts.end(), robot.pending_posts.begin(), robot.pending_posts.end());
        robot.pending_posts.clear();
        for (const auto& [c, s] : posts) {
          ClusterRuntime& held = clusters_[c];
          held.slot_hold[s] = hold;
          held.slot_arrival[s] = robot.arrival_task;
          held.slot_barrier[s] = robot.arrival_barrier;
          if (++held.in_place == static_cast<int>(held.slots.size())) {
            held.ready = true;
            for (int w : held.waiting) StartService(w, now);
            held.waiting.clear();
          }
        }
        return absl::OkStatus();
      }
      case EventKind::kArriveGoal:
        robot.state = RobotState::kWaiting;
        if (cluster.ready) {
          StartService(r, now);
        } else {
          cluster.waiting.push_back(r);
        }
        return absl::OkStatus();
      case EventKind::kServiceEnd:
        return EndService(r, now);
    }
    return absl::OkStatus();
  }

  absl::Status EndService(int r, double now) {
    RobotRuntime& robot = runtime_[r];
    const int c = robot.cluster;
    ClusterRuntime& cluster = clusters_[c];
    Service service;
    service.goal = robot.goal;
    service.cluster = c;
    service.robot = r;
    service.start_s = robot.service_start;
    service.end_s = now;
    service.task = robot.service_task;
    tasks_[service.task].end_s = now;
    robot.busy_until = now;
    for (size_t s = 0; s < cluster.slots.size(); ++s) {
      service.chain.push_back(ChainLink{cluster.slot_robot[s], grid_.CellCentre(cluster.slots[s])});
      tasks_[cluster.slot_hold[s]].depends_on.push_back(service.task);
    }
    plan_.services.push_back(std::move(service));
    --cluster.remaining;

    if (!cluster.unassigned.empty()) {
      std::vector<Travel::Target> goal_cells;
      for (int g : cluster.unassigned) goal_cells.push_back({tree_.goal_cells[g], tree_.clusters[c].x_mc.index});
      const CellIndex here[1] = {robot.cell};
      RELAYPLAN_ASSIGN_OR_RETURN(const Eigen::MatrixXd costs, travel_.Costs(here, goal_cells, /*nearby=*/true));
      std::vector<int> all(cluster.unassigned.size());
      for (size_t j = 0; j < all.size(); ++j) all[j] = static_cast<int>(j);
      RELAYPLAN_ASSIGN_OR_RETURN(const int pick, CheapestRemainingTask(costs.row(0), all));
      const int goal = cluster.unassigned[pick];
      cluster.unassigned.erase(cluster.unassigned.begin() + pick);
      if (lookahead_ && cluster.unassigned.empty()) {
        // Its robots' remaining work is now decided: they may take posts.
        trigger_ = service.task;
        freed_ = true;
      }
      return SendToGoal(r, c, goal, now, /*nearby=*/true);
    }
    trigger_ = service.task;
    RELAYPLAN_RETURN_IF_ERROR(Free(r, now));
    if (cluster.remaining == 0) {
      cluster.done = true;
      for (size_t s = 0; s < cluster.slots.size(); ++s) {
        const int relay = cluster.slot_robot[s];
        RobotRuntime& holder = runtime_[relay];
        const auto held = std::find(holder.holding_for.begin(), holder.holding_for.end(), c);
        if (held != holder.holding_for.end()) holder.holding_for.erase(held);
        if (--holder.relay_for > 0) continue;  // it stays for another cluster
        tasks_[cluster.slot_hold[s]].end_s = now;
        holder.hold = -1;
        RELAYPLAN_RETURN_IF_ERROR(Free(relay, now));
      }
    }
    return absl::OkStatus();
  }

  // The task graph with PAPER's barriers: its earliest-start schedule must
  // reproduce the simulated times. PIPELINED then drops the barriers and
  // merges a robot's consecutive HOLDs on one post (a relay that stays).
  // The PAPER plan comes back whole except its lower bound; the PIPELINED
  // one with its graph and schedule, services and robots, but not yet what
  // DeriveScheduleFromTasks adds (only the winner of the candidates is
  // derived, see Execute).
  absl::StatusOr<MissionCandidates> Finish(bool want_paper, bool want_pipelined) {
    for (size_t i = 0; i < tasks_.size(); ++i) {
      std::vector<int>& depends = tasks_[i].depends_on;
      std::sort(depends.begin(), depends.end());
      depends.erase(std::unique(depends.begin(), depends.end()), depends.end());
    }
    // PAPER's dependencies (the essential ones and the barriers), swapped
    // into tasks_ for its schedule and swapped back when PIPELINED is wanted
    // too (no task, with its path, is copied for the check).
    std::vector<std::vector<int>> paper_depends(tasks_.size());
    for (size_t i = 0; i < tasks_.size(); ++i) {
      std::vector<int>& depends = paper_depends[i];
      depends.reserve(tasks_[i].depends_on.size() + barriers_[i].size());
      depends = tasks_[i].depends_on;
      depends.insert(depends.end(), barriers_[i].begin(), barriers_[i].end());
      std::sort(depends.begin(), depends.end());
      depends.erase(std::unique(depends.begin(), depends.end()), depends.end());
      tasks_[i].depends_on.swap(depends);
    }
    const int robot_count = static_cast<int>(robots_.size());
    RELAYPLAN_ASSIGN_OR_RETURN(
        const std::vector<TaskTimes> times,
        EarliestStartSchedule(tasks_, robot_count, NominalDurations(tasks_, options_, go_length_)));
    for (size_t i = 0; i < tasks_.size(); ++i) {
      const Task& task = tasks_[i];
      if (task.kind != TaskKind::kHold &&
          (std::abs(times[i].start_s - task.start_s) > 1e-6 || std::abs(times[i].end_s - task.end_s) > 1e-6)) {
        return absl::InternalError(absl::StrCat("task ", i, "'s schedule (", times[i].start_s, " s) differs from the execution's (",
                                                task.start_s, " s)"));
      }
    }
    MissionCandidates plans;
    if (want_paper) {
      std::vector<Task> paper;
      if (want_pipelined) {
        paper = tasks_;
      } else {
        paper = std::move(tasks_);
      }
      for (size_t i = 0; i < paper.size(); ++i) {
        paper[i].start_s = times[i].start_s;
        paper[i].end_s = times[i].end_s;
      }
      plans.paper = want_pipelined ? plan_ : std::move(plan_);
      plans.paper->execution = ExecutionMode::kPaper;
      plans.paper->tasks = std::move(paper);
      RELAYPLAN_RETURN_IF_ERROR(DeriveScheduleFromTasks(*plans.paper, go_length_));
    }
    if (want_pipelined) {
      for (size_t i = 0; i < tasks_.size(); ++i) tasks_[i].depends_on.swap(paper_depends[i]);
      plans.pipelined = std::move(plan_);
      plans.pipelined->execution = ExecutionMode::kPipelined;
      RELAYPLAN_RETURN_IF_ERROR(WithoutBarriers(*plans.pipelined, plans.pipelined_go_length));
      plans.pipelined_time = 0.0;
      for (const Service& service : plans.pipelined->services) {
        plans.pipelined_time = std::max(plans.pipelined_time, plans.pipelined->tasks[service.task].end_s);
      }
    }
    return plans;
  }

  // PIPELINED's graph into plan.tasks: tasks_ with the essential
  // dependencies only, a robot's consecutive HOLDs on one position merged
  // (what depended on the first HOLD, as the task before the second, now
  // depends on the task before the first), ids renumbered (also the
  // services'); then its earliest-start schedule. `go_length`: per task of
  // the result, as go_length_.
  absl::Status WithoutBarriers(Plan& plan, std::vector<double>& go_length) {
    std::vector<Task>& tasks = tasks_;
    const int n = static_cast<int>(tasks.size());
    std::vector<int> previous(n, -1);
    std::vector<int> last(robots_.size(), -1);
    for (int i = 0; i < n; ++i) {
      previous[i] = last[tasks[i].robot];
      last[tasks[i].robot] = i;
    }
    std::vector<int> merged_into(n, -1);  // a HOLD merged into an earlier one
    // A dependency on a HOLD that a later one was merged into (as the task
    // before it) moves to the task before that HOLD.
    std::vector<bool> redirect(n, false);
    std::vector<int> next(n, -1);
    for (int i = 0; i < n; ++i)
      if (previous[i] >= 0) next[previous[i]] = i;
    for (int i = 0; i < n; ++i) {
      if (tasks[i].kind != TaskKind::kHold || merged_into[i] >= 0) continue;
      for (int j = next[i]; j >= 0 && tasks[j].kind == TaskKind::kHold && tasks[j].position == tasks[i].position;
           j = next[j]) {
        merged_into[j] = i;
        tasks[i].depends_on.insert(tasks[i].depends_on.end(), tasks[j].depends_on.begin(), tasks[j].depends_on.end());
      }
      if (next[i] >= 0 && merged_into[next[i]] == i) redirect[i] = true;
    }
    std::vector<int> new_id(n, -1);
    int count = 0;
    for (int i = 0; i < n; ++i)
      if (merged_into[i] < 0) new_id[i] = count++;
    std::vector<Task>& result = plan.tasks;
    result.clear();
    result.reserve(count);
    go_length.clear();
    go_length.reserve(count);
    std::vector<int> depends;
    for (int i = 0; i < n; ++i) {
      if (merged_into[i] >= 0) continue;
      Task task = std::move(tasks[i]);
      depends.clear();
      for (int d : task.depends_on) {
        if (merged_into[d] >= 0) d = merged_into[d];
        if (redirect[d]) d = previous[d];
        if (d >= 0) depends.push_back(new_id[d]);
      }
      std::sort(depends.begin(), depends.end());
      depends.erase(std::unique(depends.begin(), depends.end()), depends.end());
      task.depends_on.assign(depends.begin(), depends.end());
      task.id = new_id[i];
      result.push_back(std::move(task));
      go_length.push_back(go_length_[i]);
    }
    for (Service& service : plan.services) service.task = new_id[service.task];
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<TaskTimes> times,
                               EarliestStartSchedule(result, static_cast<int>(robots_.size()),
                                                     NominalDurations(result, options_, go_length)));
    for (size_t i = 0; i < result.size(); ++i) {
      result[i].start_s = times[i].start_s;
      result[i].end_s = times[i].end_s;
    }
    return absl::OkStatus();
  }

  const OccupancyGrid& grid_;
  const RelayTree& tree_;
  absl::Span<const Robot> robots_;
  const ClusterOrder& order_;
  const MissionOptions& options_;
  const StopCondition& stop_;
  Travel& travel_;
  DispatchPolicy policy_;
  std::vector<RobotRuntime> runtime_;
  std::vector<ClusterRuntime> clusters_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> events_;
  int64_t next_event_ = 0;
  bool freed_ = false;
  bool dispatching_ = false;
  bool lookahead_ = false;  // Dispatching::kLookahead
  int trigger_ = -1;  // the SERVE whose end freed robots for the next dispatch
  std::vector<Task> tasks_;
  std::vector<std::vector<int>> barriers_;  // PAPER-only dependencies per task
  std::vector<double> go_length_;           // per task: a GO's PathLength (metres), else 0
  Plan plan_;
};

// The order covers the tree (core/order) and `cluster_distance` is its CD.
absl::Status ValidateOrderForTree(const RelayTree& tree, const ClusterOrder& order,
                                  const Eigen::MatrixXd& cluster_distance) {
  const int k = static_cast<int>(tree.clusters.size());
  if (cluster_distance.rows() != k + 1 || cluster_distance.cols() != k + 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("cluster_distance: must be ", k + 1, " x ", k + 1, " for a tree of ", k, " clusters"));
  }
  return CheckOrderCoversTree(order, tree);
}

}  // namespace

namespace {

absl::StatusOr<MissionPlans> Execute(const OccupancyGrid& grid, const RelayTree& tree, absl::Span<const Robot> robots,
                                     const ClusterOrder& order, const Eigen::MatrixXd& cluster_distance,
                                     const MissionOptions& options, FieldCache& cache, const StopCondition& stop,
                                     const TravelTable* table, ThreadPool* pool, bool paper, bool pipelined) {
  RELAYPLAN_RETURN_IF_ERROR(ValidateTeamInput(robots, options));
  if (tree.map_digest != grid.digest()) return absl::InvalidArgumentError("tree: it was made for another map");
  RELAYPLAN_RETURN_IF_ERROR(ValidateOrderForTree(tree, order, cluster_distance));
  const TeamAdmission admission = AdmitTeam(grid, tree, robots);
  RELAYPLAN_RETURN_IF_ERROR(CheckTeamPlaced(admission));
  if (options.robots_used < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("robots_used: must be 0 (all robots) or a number of robots, got ", options.robots_used));
  }
  const int usable = options.robots_used > 0 ? std::min(admission.usable, options.robots_used) : admission.usable;
  for (const int c : PruneClustersForTeam(tree, usable).removed_clusters) {
    return absl::InvalidArgumentError(absl::StrCat("tree.clusters[", c, "]: needs ",
                                                   tree.clusters[c].relays_required() + 1, " robots, only ",
                                                   usable, " reach the BS (prune it first)"));
  }
  std::optional<TravelTable> own_table;
  if (table == nullptr) {
    RELAYPLAN_ASSIGN_OR_RETURN(own_table, ComputeTravelTable(grid, tree, cache, /*threads=*/1, stop));
    table = &*own_table;
  } else if (!table->Fits(tree)) {
    return absl::InvalidArgumentError("travel table: it was made for another tree");
  }
  // PIPELINED's second candidate: the look-ahead dispatch (a cluster may
  // open once the previous one's goals are all given out; its posts go to
  // whoever reaches them first, counted from when each robot is free;
  // standing relays stay for the next chain), without barriers too. The
  // shorter wins (ties: the look-ahead one); either is never longer than
  // PAPER. Only the winner's schedule is derived. Without a pool the
  // simulations run one after the other on one Travel (they share paths);
  // with one they may run side by side, each on its own Travel (a Travel
  // is not thread-safe; its answers do not depend on what it holds).
  const bool side_by_side = pipelined && pool != nullptr && pool->workers() > 0;
  // The simulations' fields (robots' and goals', marched only as far as a
  // pick or a path needs) come from the caller's cache, where a warm request
  // finds them, unless the goals' fields are far too many for it (see
  // kOwnFieldCacheFactor): then from a smaller cache of this call, so that
  // the mission neither fills the caller's cache with fields no later
  // request reuses nor adds its bound to the process's peak (the large
  // scenario: ~0.3 GiB less, the same plan). The plan does not depend on
  // which cache (a partial field's frozen values equal a complete one's).
  std::optional<FieldCache> own_cache;
  FieldCache* fields = &cache;
  const int64_t field_bytes = int64_t{grid.width() + 2} * (grid.height() + 2) * static_cast<int64_t>(sizeof(float));
  const int64_t shared_bound = cache.stats().max_bytes;
  if (static_cast<int64_t>(tree.goal_cells.size()) * field_bytes > kOwnFieldCacheFactor * shared_bound) {
    own_cache.emplace(FieldCacheOptions{std::min(kMissionFieldCacheBytes, shared_bound / 4)});
    fields = &*own_cache;
  }
  std::optional<Travel> travels[2];
  travels[0].emplace(grid, *fields, stop, *table);
  if (side_by_side) travels[1].emplace(grid, *fields, stop, *table);
  MissionCandidates candidates[2];
  RELAYPLAN_RETURN_IF_ERROR(
      ParallelFor(side_by_side ? pool : nullptr, pipelined ? 2 : 1, /*threads=*/2, [&](int k) -> absl::Status {
        Travel& travel = travels[k].has_value() ? *travels[k] : *travels[0];
        Mission mission(grid, tree, robots, order, cluster_distance, options, stop, travel,
                        k == 0 ? Dispatching::kAtFreeing : Dispatching::kLookahead);
        RELAYPLAN_ASSIGN_OR_RETURN(candidates[k], mission.Run(k == 0 && paper, pipelined));
        return absl::OkStatus();
      }));
  MissionCandidates& first = candidates[0];
  MissionPlans plans;
  plans.paper = std::move(first.paper);
  if (pipelined) {
    MissionCandidates& other = candidates[1];
    MissionCandidates& winner = other.pipelined_time <= first.pipelined_time ? other : first;
    plans.pipelined = std::move(winner.pipelined);
    RELAYPLAN_RETURN_IF_ERROR(DeriveScheduleFromTasks(*plans.pipelined, winner.pipelined_go_length));
  }
  // Every candidate serves every goal of the tree with the same robots, so
  // they share one lower bound (it depends on nothing else).
  Plan& any = plans.pipelined ? *plans.pipelined : *plans.paper;
  any.lower_bound_s = MissionLowerBound(grid, tree, any, options);
  if (plans.paper) plans.paper->lower_bound_s = any.lower_bound_s;
  return plans;
}

}  // namespace

absl::StatusOr<Plan> ExecuteMission(const OccupancyGrid& grid, const RelayTree& tree,
                                    absl::Span<const Robot> robots, const ClusterOrder& order,
                                    const Eigen::MatrixXd& cluster_distance, const MissionOptions& options,
                                    FieldCache& cache, const StopCondition& stop, const TravelTable* table,
                                    ThreadPool* pool) {
  const bool paper = options.execution == ExecutionMode::kPaper;
  RELAYPLAN_ASSIGN_OR_RETURN(MissionPlans plans, Execute(grid, tree, robots, order, cluster_distance, options, cache,
                                                         stop, table, pool, paper, !paper));
  return paper ? *std::move(plans.paper) : *std::move(plans.pipelined);
}

absl::StatusOr<MissionPlans> ExecuteMissionBothModes(const OccupancyGrid& grid, const RelayTree& tree,
                                                     absl::Span<const Robot> robots, const ClusterOrder& order,
                                                     const Eigen::MatrixXd& cluster_distance,
                                                     const MissionOptions& options, FieldCache& cache,
                                                     const StopCondition& stop, const TravelTable* table,
                                                     ThreadPool* pool) {
  return Execute(grid, tree, robots, order, cluster_distance, options, cache, stop, table, pool, true, true);
}

}  // namespace relayplan
