// The plan viewer: one self-contained HTML page (inline CSS, JavaScript and
// data; nothing fetched at view time) that shows a plan on its map for a
// person to watch (relayctl plan / allocate --html FILE):
//   - the map (free light, unknown mid grey, blocked dark), the BS, goals
//     coloured by cluster, each cluster's relay posts and x_mc;
//   - a time slider with play / pause and a speed choice that moves every
//     robot along its schedule (legs interpolated by arc length, stays held),
//     draws the live chains (BS -> relays -> visitor) of the services under
//     way (each held on screen for at least 1 % of the mission, so that
//     instantaneous services show) and marks each goal served from the
//     moment its service starts;
//   - a legend, the mission summary, and hover details for robots and goals.
// The URL fragment `#t=SECONDS` (or `#t=end`) opens the page paused at that
// time (used by the headless-browser tests for screenshots).
//
// The page template is client/plan_viewer.html, compiled in; the data is
// the plan as JSON in a <script type="application/json"> block, with '<'
// written as \u003c so no id can end the block.
//
// Depends on the wire messages only (no core, no gRPC).
// Thread safety: free functions.
#ifndef RELAYPLAN_CLIENT_PLAN_VIEWER_H_
#define RELAYPLAN_CLIENT_PLAN_VIEWER_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "relayplan/v1/grid.pb.h"
#include "relayplan/v1/plan.pb.h"
#include "relayplan/v1/relay_tree.pb.h"

namespace relayplan::client {

struct PlanViewerOptions {
  // The page title; empty: "relayplan plan: <strategy>, <goals> goals, <robots> robots".
  std::string title;
  // Extra rows of the mission summary (label, value), after the standard ones.
  std::vector<std::pair<std::string, std::string>> extra_summary;
};

// The page for `plan`, made from `tree` (the tree the plan's cluster and goal
// indices refer to: PlanDeploymentResponse.tree, or the pruned tree) on
// `grid`. InvalidArgument when the grid's data is not width * height bytes,
// or an index of the plan (goal, robot, cluster) is outside the tree or plan.
[[nodiscard]] absl::StatusOr<std::string> RenderPlanViewer(const relayplan::v1::OccupancyGrid& grid,
                                                           const relayplan::v1::RelayTree& tree,
                                                           const relayplan::v1::Plan& plan,
                                                           const PlanViewerOptions& options = {});

// RenderPlanViewer written to `path`; InvalidArgument naming the path when it
// cannot be written.
[[nodiscard]] absl::Status WritePlanViewer(const relayplan::v1::OccupancyGrid& grid,
                                           const relayplan::v1::RelayTree& tree, const relayplan::v1::Plan& plan,
                                           const std::string& path, const PlanViewerOptions& options = {});

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_PLAN_VIEWER_H_
