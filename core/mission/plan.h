// The value types of a mission plan (DESIGN.md "Mission semantics", "Plans
// are task graphs"): a task graph, its time-stamped schedule per robot
// (derived from the graph) and the services of the primary goals.
//
// Units: seconds from the mission start (time 0), metres in the map frame.
// Ids: robots and goals are referenced by their index in the request (the
// robot and goal lists); their caller ids are kept alongside.
#ifndef RELAYPLAN_CORE_MISSION_PLAN_H_
#define RELAYPLAN_CORE_MISSION_PLAN_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

// A robot of the team and where it starts.
struct Robot {
  std::string id;
  Point2 start;  // metres
};

enum class RobotRole : uint8_t {
  kIdle = 0,     // waiting with nothing to do
  kRelay = 1,    // going to or standing on a relay position
  kPrimary = 2,  // going to, waiting at or serving a primary goal
};

const char* RobotRoleName(RobotRole role);

// One piece of a robot's schedule. A leg moves along `path` (at least two
// points, consecutive points in the same or 8-adjacent free cells, no corner
// cutting; after KeepPathCorners also straight runs of such steps, see
// there) during [start_s, end_s]; a stay holds `path[0]` during
// [start_s, end_s]. Segments of a robot are contiguous in time and space.
struct Segment {
  bool is_leg = false;
  std::vector<Point2> path;
  double start_s = 0.0;
  double end_s = 0.0;
  RobotRole role = RobotRole::kIdle;
  int cluster = -1;  // the tree cluster it works for, -1 when idle
};

// Why a robot takes no part in a plan (DESIGN.md "Motion"); kNone when it
// does.
enum class RobotExclusion : uint8_t {
  kNone = 0,
  kOutsideMap = 1,   // the start position is not inside the grid
  kBlockedCell = 2,  // the start cell is blocked
  kUnreachable = 3,  // the start cell is not connected to the BS by free cells
};

struct RobotPlan {
  std::string id;
  Point2 start;
  // False when its start cell is not connected to the BS by free cells: it
  // is reported and takes no part (no segments).
  bool reaches_base_station = true;
  std::vector<Segment> segments;  // from time 0 until its last action
  double distance_m = 0.0;        // total leg length
  // kNone for a robot that reaches the BS; otherwise why it takes no part
  // (reaches_base_station is then false).
  RobotExclusion exclusion = RobotExclusion::kNone;
};

// A robot standing still on a chain position.
struct ChainLink {
  int robot = 0;  // index into Plan::robots
  Point2 position;
};

// A served primary goal: robot `robot` stands on the goal's cell during
// [start_s, end_s] while `chain` (BS outward, the visitor excluded) links it
// to the BS through robots that stand still throughout.
struct Service {
  int goal = 0;     // index into RelayTree::goals
  int cluster = 0;  // the tree cluster it belongs to
  int robot = 0;    // the visitor
  double start_s = 0.0;
  double end_s = 0.0;
  std::vector<ChainLink> chain;
  int task = -1;  // its SERVE task in Plan::tasks
};

enum class TaskKind : uint8_t {
  kGo = 0,     // move along `path`
  kHold = 1,   // stand on a relay post (`position`)
  kServe = 2,  // stand on goal `goal` (`position`, its cell centre) for service_time_s
};

const char* TaskKindName(TaskKind kind);

// One task of a robot. Every task starts where its robot's previous task
// ended, and no earlier than that task's end (a robot stands still between
// tasks). `depends_on` (ids, ascending, each a task of the same plan):
// - GO and SERVE: tasks that must have ended before this one starts (a
//   SERVE: the task before each chain robot's HOLD at its post, normally the
//   GO that brings it there, and its visitor's arrival);
// - HOLD: tasks that must have ended before the robot may leave the post
//   (every SERVE whose chain names the robot at that post); a HOLD starts as
//   soon as its robot's previous task ends.
// start_s/end_s are the graph's earliest-start schedule with nominal
// durations: start = max(end of the robot's previous task, 0, ends of
// depends_on for GO/SERVE); end = start + path length / speed (GO), start +
// service_time_s (SERVE), max(start, ends of depends_on) (HOLD).
struct Task {
  int id = 0;     // its index in Plan::tasks
  int robot = 0;  // index into Plan::robots
  TaskKind kind = TaskKind::kGo;
  double start_s = 0.0;
  double end_s = 0.0;
  std::vector<int> depends_on;
  std::vector<Point2> path;  // GO: at least two points
  Point2 position;           // HOLD, SERVE: where it stands (GO: path.back())
  int goal = -1;             // SERVE: index into RelayTree::goals
  RobotRole role = RobotRole::kIdle;  // GO: what it goes for (relay / primary)
  int cluster = -1;                   // the tree cluster it works for
};

// How the executor runs a cluster order (DESIGN.md "Execution modes").
enum class ExecutionMode : uint8_t {
  kPipelined = 0,  // no barriers: each robot goes on as soon as its own tasks allow
  kPaper = 1,      // the paper's: a cluster's robots are freed together when it is done
};

const char* ExecutionModeName(ExecutionMode mode);

struct Plan {
  std::string map_digest;
  ExecutionMode execution = ExecutionMode::kPipelined;
  // The task graph, by id; each robot's tasks appear in its order.
  std::vector<Task> tasks;
  std::vector<RobotPlan> robots;  // in request order; segments derived from `tasks`
  std::vector<Service> services;  // by start time, then goal
  // Goals without a service, with the reason (those of the relay tree plus
  // "team too small").
  std::vector<UnservedGoal> unserved;
  double mission_time_s = 0.0;   // end of the last service (0 when none)
  double lower_bound_s = 0.0;    // see lower_bound.h
  // Robots with at least one HOLD task: those that stood as relays (derived
  // from `tasks`, DeriveScheduleFromTasks).
  int relays_used = 0;
  // Relay posts filled over the mission: for each cluster, when it opens,
  // the posts of its chains not already held by a robot standing there (a
  // robot taking posts for several clusters in turn counts once per post).
  int relay_posts_filled = 0;
  double total_distance_m = 0.0;
};

struct MissionOptions {
  double speed_mps = 0.2;       // > 0
  double service_time_s = 0.0;  // >= 0, how long a visitor stands on a goal
  ExecutionMode execution = ExecutionMode::kPipelined;
  // > 0: only the first `robots_used` robots (in request order) that reach
  // the BS take part; the others stay at their start, idle (AUTO's smaller
  // teams, pipeline.h). 0: all of them.
  int robots_used = 0;
};

// How much of each path a plan carries (the request option path_detail).
enum class PathDetail : uint8_t {
  kFull = 0,     // every cell centre the robot passes (the executor's paths)
  kCorners = 1,  // only where the direction changes (KeepPathCorners)
};

// Thins a path to its corners: the first and last points and every point
// where the direction changes (collinear points going on in the same
// direction are dropped, so the polyline and its length are the same). Points
// closer than 1e-9 m to the previous kept one are dropped.
[[nodiscard]] std::vector<Point2> ThinToCorners(absl::Span<const Point2> path);

// Every GO task's path and every leg's path thinned to its corners (a path
// that goes nowhere keeps two equal points). The executor's paths step
// between 8-adjacent cell centres, so each step left is a straight run of
// such steps along a row, a column or a diagonal; ValidatePlan accepts those
// (plan_validator.h). Times, lengths and everything else are unchanged.
void KeepPathCorners(Plan& plan);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_PLAN_H_
