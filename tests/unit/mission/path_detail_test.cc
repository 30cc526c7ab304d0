// Paths thinned to their corners (plan.h ThinToCorners, KeepPathCorners; the
// request option path_detail CORNERS): exact point counts on a hand-made L
// corridor, the plan validator accepting the thinned plan, and refusing
// straight runs that leave the free cells.
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/comm/line_of_sight_model.h"
#include "core/fmm/field_cache.h"
#include "core/grid/occupancy_grid.h"
#include "core/mission/plan.h"
#include "core/mission/plan_validator.h"
#include "core/planner/planner.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace relayplan {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr int kCornerX = 20;
constexpr int kTopY = 15;

// An L of one-cell corridors, 1 m cells: row 1 from x = 0 (the BS) to
// x = 20, then column 20 from y = 1 up to y = 15. `blocked`: one more cell
// blocked (for a grid the plan no longer fits).
OccupancyGrid Ell(std::optional<Cell> blocked = std::nullopt) {
  OccupancyMessage message;
  message.width = kCornerX + 2;
  message.height = kTopY + 2;
  message.resolution = 1.0;
  message.data.assign(static_cast<size_t>(message.width) * message.height, 100);
  for (int x = 0; x <= kCornerX; ++x) message.data[1 * message.width + x] = 0;
  for (int y = 1; y <= kTopY; ++y) message.data[y * message.width + kCornerX] = 0;
  if (blocked) message.data[blocked->y * message.width + blocked->x] = 100;
  return OccupancyGrid::Create(std::move(message)).value();
}

struct EllPlan {
  OccupancyGrid grid = Ell();
  PlanRequest request;
  PlanResult result;
};

// Four robots from the BS serve a goal at the top of the L (the chain turns
// the corner).
EllPlan PlanOnTheEll() {
  EllPlan out;
  FieldCache cache;
  out.request.base_station = out.grid.CellCentre(Cell{0, 1});
  out.request.goals = {{"top", out.grid.CellCentre(Cell{kCornerX, kTopY})}};
  for (int r = 0; r < 4; ++r) out.request.robots.push_back({absl::StrCat("r", r), out.request.base_station});
  out.request.strategy = Strategy::kS1ClusterDistance;
  out.result = PlanDeployment(out.grid, out.request, cache).value();
  return out;
}

// Cells of the L from `a` to `b` (both on it), and whether the way turns
// the corner (one end on the row before it, the other on the column above).
int CellsAlongTheEll(const Cell& a, const Cell& b, bool& turns) {
  const auto on_row = [](const Cell& c) { return c.y == 1 && c.x < kCornerX; };
  const auto on_column = [](const Cell& c) { return c.x == kCornerX && c.y > 1; };
  turns = (on_row(a) && on_column(b)) || (on_column(a) && on_row(b));
  // Cells of the row and of the column, the corner counted once.
  return std::abs(a.x - b.x) + std::abs(a.y - b.y) + 1;
}

TEST(ThinToCornersTest, KeepsTheEndsAndEveryChangeOfDirection) {
  // Along a row, up a column, then a diagonal.
  EXPECT_THAT(ThinToCorners({{0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}, {2.5, 1.5}, {2.5, 2.5}, {3.5, 3.5}, {4.5, 4.5}}),
              ElementsAre(Point2{0.5, 0.5}, Point2{2.5, 0.5}, Point2{2.5, 2.5}, Point2{4.5, 4.5}));
  // A start off its cell's centre, then centres in a line with it.
  EXPECT_THAT(ThinToCorners({{0.2, 0.5}, {0.5, 0.5}, {1.5, 0.5}, {2.5, 0.5}}),
              ElementsAre(Point2{0.2, 0.5}, Point2{2.5, 0.5}));
  EXPECT_THAT(ThinToCorners({{0.5, 0.5}, {1.5, 1.5}}), ElementsAre(Point2{0.5, 0.5}, Point2{1.5, 1.5}));
}

TEST(PathDetailTest, CornersOfTheEllHaveExactPointCountsAndTheSameTimes) {
  const EllPlan ell = PlanOnTheEll();
  const Plan& full = ell.result.plan;
  ASSERT_EQ(full.services.size(), 1u);
  Plan corners = full;
  KeepPathCorners(corners);

  int full_points = 0;
  int corner_points = 0;
  int turning = 0;
  ASSERT_EQ(corners.tasks.size(), full.tasks.size());
  for (size_t i = 0; i < full.tasks.size(); ++i) {
    const Task& before = full.tasks[i];
    const Task& after = corners.tasks[i];
    SCOPED_TRACE(absl::StrCat("task ", i));
    EXPECT_EQ(after.start_s, before.start_s);
    EXPECT_EQ(after.end_s, before.end_s);
    EXPECT_EQ(after.position, before.position);
    if (before.kind != TaskKind::kGo) {
      EXPECT_EQ(after.path, before.path);
      continue;
    }
    const Cell from = *ell.grid.WorldToCell(before.path.front());
    const Cell to = *ell.grid.WorldToCell(before.path.back());
    bool turns = false;
    const int cells = CellsAlongTheEll(from, to, turns);
    // The executor's path: one point per cell passed (a GO that stays put:
    // two equal points).
    EXPECT_EQ(static_cast<int>(before.path.size()), from == to ? 2 : cells);
    // Its corners: the two ends, and the corner cell when the way turns.
    ASSERT_EQ(after.path.size(), turns ? 3u : 2u);
    EXPECT_EQ(after.path.front(), before.path.front());
    EXPECT_EQ(after.path.back(), before.path.back());
    if (turns) {
      EXPECT_EQ(after.path[1], ell.grid.CellCentre(Cell{kCornerX, 1}));
    }
    full_points += static_cast<int>(before.path.size());
    corner_points += static_cast<int>(after.path.size());
    turning += turns ? 1 : 0;
  }
  // In all: 92 points with full paths, 10 with corners; two GOs turn the
  // corner.
  EXPECT_EQ(full_points, 92);
  EXPECT_EQ(corner_points, 10);
  EXPECT_EQ(turning, 2);
  // The schedules' legs carry the same thinned paths.
  for (const RobotPlan& robot : corners.robots) {
    for (const Segment& segment : robot.segments) {
      if (segment.is_leg) {
        EXPECT_LE(segment.path.size(), 3u);
      }
    }
  }

  const LineOfSightModel model = LineOfSightModel::Create(ell.request.range_m).value();
  EXPECT_OK(ValidatePlan(ell.grid, model, ell.result.tree, ell.request.robots, ell.request.mission, full));
  EXPECT_OK(ValidatePlan(ell.grid, model, ell.result.tree, ell.request.robots, ell.request.mission, corners));
  // Thinning twice changes nothing.
  Plan twice = corners;
  KeepPathCorners(twice);
  for (size_t i = 0; i < twice.tasks.size(); ++i) EXPECT_EQ(twice.tasks[i].path, corners.tasks[i].path);
}

// The index of a GO task that turns the corner, and of its robot's leg.
struct TurningGo {
  int task = -1;
  int robot = -1;
  int segment = -1;
};

TurningGo FindTurningGo(const Plan& plan) {
  TurningGo found;
  for (const Task& task : plan.tasks) {
    if (task.kind == TaskKind::kGo && task.path.size() == 3) {
      found.task = task.id;
      found.robot = task.robot;
      break;
    }
  }
  if (found.task < 0) return found;
  const std::vector<Segment>& segments = plan.robots[found.robot].segments;
  for (size_t s = 0; s < segments.size(); ++s) {
    if (segments[s].is_leg && segments[s].path == plan.tasks[found.task].path) found.segment = static_cast<int>(s);
  }
  return found;
}

TEST(PathDetailTest, ValidatorRefusesRunsThatLeaveTheFreeCells) {
  const EllPlan ell = PlanOnTheEll();
  Plan corners = ell.result.plan;
  KeepPathCorners(corners);
  const TurningGo go = FindTurningGo(corners);
  ASSERT_GE(go.task, 0);
  ASSERT_GE(go.segment, 0);
  const LineOfSightModel model = LineOfSightModel::Create(ell.request.range_m).value();
  const auto validate = [&](const OccupancyGrid& grid, const Plan& plan) {
    return ValidatePlan(grid, model, ell.result.tree, ell.request.robots, ell.request.mission, plan);
  };

  // Cutting across the L: not one row, column or diagonal.
  Plan cut = corners;
  std::vector<Point2>& path = cut.tasks[go.task].path;
  path.erase(path.begin() + 1);
  cut.robots[go.robot].segments[go.segment].path = path;
  EXPECT_THAT(validate(ell.grid, cut),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("not adjacent nor on one row")));

  // The same corner path on an L whose row is blocked at x = 15, beyond
  // every relay post (they stand at x <= 10 and on the column): the run along
  // the row goes through it.
  const OccupancyGrid walled = Ell(Cell{15, 1});
  Plan on_walled = corners;
  on_walled.map_digest = walled.digest();
  EXPECT_THAT(validate(walled, on_walled),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("runs through a blocked cell")));

  // The corner moved a quarter cell off the row's centre line (still in the
  // corner cell): the run along the row no longer follows its cells.
  Plan off = corners;
  off.tasks[go.task].path[1].y += 0.25;
  off.robots[go.robot].segments[go.segment].path = off.tasks[go.task].path;
  EXPECT_THAT(validate(ell.grid, off),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("off the line through their centres")));
}

}  // namespace
}  // namespace relayplan
