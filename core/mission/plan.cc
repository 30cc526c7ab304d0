#include "core/mission/plan.h"

#include <cmath>

namespace relayplan {
namespace {

constexpr double kSamePointM = 1e-9;
// Relative tolerance of the cross product when deciding that three points
// lie on one line.
constexpr double kCollinear = 1e-9;

void ThinInPlace(std::vector<Point2>& path) {
  std::vector<Point2> corners = ThinToCorners(path);
  if (corners.size() == 1) corners.push_back(corners.front());
  path = std::move(corners);
}

}  // namespace

const char* RobotRoleName(RobotRole role) {
  switch (role) {
    case RobotRole::kIdle:
      return "idle";
    case RobotRole::kRelay:
      return "relay";
    case RobotRole::kPrimary:
      return "primary";
  }
  return "unknown";
}

const char* TaskKindName(TaskKind kind) {
  switch (kind) {
    case TaskKind::kGo:
      return "go";
    case TaskKind::kHold:
      return "hold";
    case TaskKind::kServe:
      return "serve";
  }
  return "unknown";
}

const char* ExecutionModeName(ExecutionMode mode) {
  switch (mode) {
    case ExecutionMode::kPipelined:
      return "pipelined";
    case ExecutionMode::kPaper:
      return "paper";
  }
  return "unknown";
}

std::vector<Point2> ThinToCorners(absl::Span<const Point2> path) {
  std::vector<Point2> points;
  for (const Point2& p : path) {
    if (points.empty() || Distance(points.back(), p) > kSamePointM) points.push_back(p);
  }
  if (points.size() <= 2) return points;
  std::vector<Point2> corners = {points.front()};
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    const Point2& a = corners.back();
    const Point2& b = points[i];
    const Point2& c = points[i + 1];
    const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
    const double cross = ux * vy - uy * vx;
    const double dot = ux * vx + uy * vy;
    const bool straight_on = std::abs(cross) <= kCollinear * std::hypot(ux, uy) * std::hypot(vx, vy) && dot > 0.0;
    if (!straight_on) corners.push_back(b);
  }
  corners.push_back(points.back());
  return corners;
}

void KeepPathCorners(Plan& plan) {
  for (Task& task : plan.tasks) {
    if (task.kind == TaskKind::kGo) ThinInPlace(task.path);
  }
  for (RobotPlan& robot : plan.robots) {
    for (Segment& segment : robot.segments) {
      if (segment.is_leg) ThinInPlace(segment.path);
    }
  }
}

}  // namespace relayplan
