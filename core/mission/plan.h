// The value types of a mission plan (DESIGN.md "Mission semantics"): a
// time-stamped schedule per robot and the services of the primary goals.
//
// Units: seconds from the mission start (time 0), metres in the map frame.
// Ids: robots and goals are referenced by their index in the request (the
// robot and goal lists); their caller ids are kept alongside.
#ifndef RELAYPLAN_CORE_MISSION_PLAN_H_
#define RELAYPLAN_CORE_MISSION_PLAN_H_

#include <cstdint>
#include <string>
#include <vector>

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
// cutting) during [start_s, end_s]; a stay holds `path[0]` during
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
};

struct Plan {
  std::string map_digest;
  std::vector<RobotPlan> robots;  // in request order
  std::vector<Service> services;  // by start time, then goal
  // Goals without a service, with the reason (those of the relay tree plus
  // "team too small").
  std::vector<UnservedGoal> unserved;
  double mission_time_s = 0.0;   // end of the last service (0 when none)
  double lower_bound_s = 0.0;    // see lower_bound.h
  int relays_used = 0;           // relay positions filled over the mission
  double total_distance_m = 0.0;
};

struct MissionOptions {
  double speed_mps = 0.2;       // > 0
  double service_time_s = 0.0;  // >= 0, how long a visitor stands on a goal
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_MISSION_PLAN_H_
