// relayctl's inputs: the map flags, the base station, goals and robots
// (DESIGN.md "The CLI contract"), read into the wire messages every
// subcommand sends (or, with --local, hands to the core), and the trees and
// orders written by earlier `--json` runs.
//
//   --map FILE            .yaml/.yml ROS map_server, .map MovingAI, or a bare
//                         .pgm/.png image; --resolution M for .map and images
//   --default-map         the embedded office map (core/grid/scenarios.h)
//   --unknown-is-free     plan with unknown cells free (MapRef.unknown_is_free)
//   --bs X,Y | centre | extreme   (the names only with --default-map)
//   --goals FILE.csv      header "id,x,y", then one goal per line, metres
//   --random-goals N --seed S     uniform over the free cells reachable from
//                         the BS (seed 1 by default); ids "g0", "g1", ...
//   --robots N            N robots at the BS, ids "r0", "r1", ...
//   --robots-at FILE.csv  header "id,x,y"
//
// Every error is InvalidArgument with a one-line reason naming the flag or
// "file:line".
// Thread safety: free functions.
#ifndef RELAYPLAN_CLIENT_CLI_INPUTS_H_
#define RELAYPLAN_CLIENT_CLI_INPUTS_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "client/cli_flags.h"
#include "core/grid/occupancy_grid.h"
#include "relayplan/v1/grid.pb.h"
#include "relayplan/v1/planner_service.pb.h"

namespace relayplan::client {

struct LoadedMap {
  std::string source;  // the file, or "default map"
  bool is_default = false;
  bool unknown_is_free = false;
  std::optional<OccupancyGrid> planning_grid;  // set by LoadMapFromFlags
  relayplan::v1::MapRef map_ref;    // the full grid (the client swaps it for the digest)
  // The grid with the blocking rule of the flags.
  const OccupancyGrid& grid() const { return *planning_grid; }
};

// The map flags. Exactly one of --map and --default-map.
[[nodiscard]] absl::StatusOr<LoadedMap> LoadMapFromFlags(const CliFlags& flags);

// --bs; required.
[[nodiscard]] absl::StatusOr<relayplan::v1::Point2> BaseStationFromFlags(const CliFlags& flags,
                                                                         const LoadedMap& map);

// --goals or --random-goals (with --seed); exactly one.
[[nodiscard]] absl::StatusOr<std::vector<relayplan::v1::Goal>> GoalsFromFlags(const CliFlags& flags,
                                                                              const LoadedMap& map,
                                                                              const relayplan::v1::Point2& bs);

// --robots or --robots-at; exactly one. `bs` is where --robots start.
[[nodiscard]] absl::StatusOr<std::vector<relayplan::v1::Robot>> RobotsFromFlags(const CliFlags& flags,
                                                                                const relayplan::v1::Point2& bs);

// A CSV file of "id,x,y" rows after that header; blank lines and lines
// starting with '#' are skipped; CRLF accepted.
struct CsvPoint {
  std::string id;
  relayplan::v1::Point2 position;
};
[[nodiscard]] absl::StatusOr<std::vector<CsvPoint>> ReadPointsCsv(const std::string& path);

// A RelayTree from a JSON file written by `relay-tree --json` (a
// ComputeRelayTreeResponse), `plan --json` (a PlanDeploymentResponse) or the
// bare message.
[[nodiscard]] absl::StatusOr<relayplan::v1::RelayTree> ReadTreeJson(const std::string& path);
// A ClusterOrder from `order --json` (an OrderClustersResponse), `plan --json`
// or the bare message.
[[nodiscard]] absl::StatusOr<relayplan::v1::ClusterOrder> ReadOrderJson(const std::string& path);

// A `relayctl plan --json` output (PlanDeploymentResponse with its plan and
// tree). InvalidArgument naming --plan otherwise.
[[nodiscard]] absl::StatusOr<relayplan::v1::PlanDeploymentResponse> ReadPlanJson(const std::string& path);

// Reads a whole file; InvalidArgument naming it when it cannot.
[[nodiscard]] absl::StatusOr<std::string> ReadFileText(const std::string& path);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_CLI_INPUTS_H_
