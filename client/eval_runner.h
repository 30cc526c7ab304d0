// The evaluation runner (issue 12): the paper's Sect. 6 experiment grid run
// in-process through the planner facade (core/planner/planner.h), one CSV row
// per (map, BS, robots, goals, seed, strategy, execution mode).
//
// An instance is (map, BS, goals, seed, robots); for each one the runner
// calls PlanDeployment once per strategy (S1…C9, LS and AUTO, as configured)
// and execution mode, on one thread per call, with `threads` workers taking
// the instances of one (map, BS, goals, seed) in turn (smaller teams first;
// the workers share the goals' fields in the one FieldCache). An AUTO row is
// derived from the rows already made for it when they hold every plan AUTO
// compares (EvalConfig::derive_auto), which saves most of the grid's time. Each plan is checked again by ValidatePlan (the
// facade also does); the verdict is a column.
//
// Instances. Goals: RandomReachableGoals(grid, bs, goals, seed), ids "g0"….
// Robots: all at the BS, ids "r0"…. The embedded office map's base stations
// are "extreme" and "centre" (DefaultBaseStation); a map file's is "centre",
// the free cell nearest the grid centre within the largest 4-connected free
// component (NearestFreeToCentreOfLargestComponent).
//
// The CSV (RFC 4180: a field with a comma, quote or newline is quoted). One
// header line, then one row per run; rows are appended as runs finish, so
// their order depends on the workers' timing (sort by the key). Columns:
//   key (kKeyColumns): map, bs, robots, goals, seed, strategy (S1…C9, LS, AUTO),
//     execution (paper | pipelined)
//   bs_x, bs_y           the BS, metres in the map frame
//   chosen               the strategy that made the plan (AUTO's pick)
//   status               OK, or the absl status code name of the failure
//   mission_time_s       end of the last service, seconds (0 when none)
//   lower_bound_s        the plan's lower bound (core/mission/lower_bound.h)
//   goals_served         goals with a service; goals_served_pct their share, %
//   unserved_team_too_small  goals left out because their cluster needs more
//                        robots than the team
//   clusters             clusters of the planned (pruned) tree, cluster 0 included
//   tree_relays          relay robots the planned tree's clusters need, summed
//                        (Cluster::relays_required)
//   max_cluster_relays   the largest relays_required among those clusters
//   goals_at_bs          goals of cluster 0 (linked to the BS, no relays)
//   hop_bound_served     goals g with LineOfSightHops(g) <= robots: no plan of
//                        any planner serves more (a served goal needs a robot
//                        on it and a standing chain of hops(g) - 1 relays)
//   served_goal_hops_mean   mean LineOfSightHops over the served goals (the
//                        fewest robots each would need on its own)
//   served_goal_robots_mean mean over the served goals of their cluster's
//                        relays_required + 1 (what this plan's tree asks)
//   relay_posts_filled   relay posts filled over the mission
//                        (Plan::relay_posts_filled; named relays_used in
//                        files written before 2026-12-22, same values)
//   total_distance_m     metres driven by all robots
//   valid                yes | no (ValidatePlan's verdict on the returned plan)
//   relay_tree_ms, cluster_costs_ms, execute_ms (order + execution, or AUTO's
//     17 strategies), validate_ms (the runner's own ValidatePlan),
//     total_ms (the PlanDeployment call): wall milliseconds
//   stages               every stage timing the facade reported, "name=ms;…"
//   error                the failure's message (empty when OK)
//
// Restart. Rows already in the output file (same key) are skipped; an
// incomplete last line (a killed run) is cut off first. The file's rows
// count as made by this run for deriving AUTO rows (derive_auto): a grid
// resumed after a kill, or one whose strategy rows an earlier config wrote,
// gets the AUTO rows a run never stopped gets (the same row when the file
// holds the same compared rows; the wall-time columns are those of whichever
// run made the compared rows). A file whose header
// differs from kCsvHeader is refused (FailedPrecondition), never appended to;
// the one exception is LegacyCsvHeader (rows are appended under it as they
// are: the column holds the same values under its old name).
//
// Status codes of RunEvaluation: InvalidArgument naming the config field
// (empty lists, non-positive values, unknown strategy / execution / BS name, a
// map that does not load); FailedPrecondition for an output file with another
// header; Unimplemented for an execution mode this planner does not have;
// Cancelled / DeadlineExceeded from `stop` (rows finished so far are kept).
// Failures of single runs are rows (status column), not errors.
//
// Thread safety: RunEvaluation may be called from one thread at a time per
// output file; `on_progress` is called from the worker threads, serialised.
#ifndef RELAYPLAN_CLIENT_EVAL_RUNNER_H_
#define RELAYPLAN_CLIENT_EVAL_RUNNER_H_

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/comm/communication_model.h"
#include "core/common/stop_condition.h"
#include "core/grid/occupancy_grid.h"
#include "core/order/strategy.h"

namespace relayplan::eval {

// The execution modes (DESIGN.md "Execution modes").
enum class ExecutionMode : uint8_t { kPaper = 0, kPipelined = 1 };
[[nodiscard]] std::string_view ExecutionModeName(ExecutionMode mode);  // "paper", "pipelined"
// Case-insensitive "paper" / "pipelined"; InvalidArgument naming `field`.
[[nodiscard]] absl::StatusOr<ExecutionMode> ParseExecutionMode(std::string_view text, std::string_view field);
// Whether this build's planner can run `mode` (both modes since the
// task-graph executor).
[[nodiscard]] bool ExecutionModeAvailable(ExecutionMode mode);

// One map of the grid.
struct EvalMap {
  std::string name;  // the CSV's map column
  // "default" (the embedded office map) or a map file (core/grid/map_loader.h).
  std::string file = "default";
  double resolution_m = 0.2;  // MovingAI .map files only
  // BS names: "extreme" / "centre" on the embedded map, "centre" on files.
  // Empty: both on the embedded map, "centre" on a file.
  std::vector<std::string> base_stations;
};

// A strategy column value: nullopt is AUTO.
using EvalStrategy = std::optional<Strategy>;
// "S1"…"C9" or "AUTO".
[[nodiscard]] std::string EvalStrategyName(const EvalStrategy& strategy);

struct EvalConfig {
  std::vector<EvalMap> maps;
  std::vector<int> robots{5, 10, 20, 50};
  std::vector<int> goals{100, 200, 500};
  std::vector<uint64_t> seeds{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::vector<EvalStrategy> strategies;  // empty: S1…C9, LS, then AUTO
  std::vector<ExecutionMode> executions{ExecutionMode::kPaper};
  double speed_mps = 0.2;
  double range_m = 10.0;
  double service_time_s = 0.0;
  // The tour solvers' wall-clock budget per strategy. Larger than the
  // planner's 50 ms so that the solvers stop on their deterministic effort
  // limits and the figures do not depend on the machine's load.
  std::chrono::milliseconds tour_budget{1000};
  // Per PlanDeployment call; a run over it is a DEADLINE_EXCEEDED row.
  std::chrono::seconds run_timeout{600};
  // Fill the hop_bound_served / served_goal_hops_mean columns (LineOfSightHops
  // per BS: O(reachable cells x coverage area), ~1 s on the embedded map but
  // minutes on 0.05 m maps, where these columns stay empty when false).
  bool hop_bound = true;
  // PipelineOptions::fewest_hop_clusters (YAML fewest_hop_clusters, CLI
  // --paper-tree for false): the goals of clusters too big for the team
  // served by fewest-hop chains where the team can reach them.
  bool fewest_hop_clusters = true;
  // PipelineOptions::auto_local_search (YAML auto_local_search, CLI
  // --no-auto-ls for false): whether the AUTO rows also run LS.
  bool auto_local_search = true;
  // AUTO rows derived from the rows of the same (map, BS, goals, seed) made
  // by this run (or already in the file) when they hold every plan AUTO
  // compares (the 17 strategies and LS, when auto_local_search, in the
  // modes AUTO tries, and AUTO of the next smaller ladder team; see
  // RunEvaluation), instead of planning AUTO again: the
  // same mission time and plan columns, execute_ms / total_ms the sums of
  // the rows compared, stages "derived=<rows>". YAML derive_auto, CLI
  // --replan-auto for false.
  bool derive_auto = true;
  int threads = 2;          // workers, one instance each at a time
  int64_t cache_mib = 512;  // the shared FieldCache's byte bound
};

// The paper's grid on the embedded map: BS extreme and centre, robots
// 5/10/20/50, goals 100/200/500, seeds 1…10, 0.2 m/s, 10 m, all strategies
// and AUTO, paper execution.
[[nodiscard]] EvalConfig PaperGrid();

// Reads a config from YAML (JSON too: yaml-cpp reads it). Keys, all optional
// except maps: maps (list of {name, file, resolution, base_stations}), robots,
// goals, seeds (a list, or {first, count}), strategies (names, "all" for the
// 17, "AUTO"), executions, speed_mps, range_m, service_time_s,
// tour_budget_ms, run_timeout_s, hop_bound, threads, cache_mib. Unknown keys are
// InvalidArgument naming them; values are checked by ValidateConfig.
[[nodiscard]] absl::StatusOr<EvalConfig> ParseConfigYaml(std::string_view text);
[[nodiscard]] absl::StatusOr<EvalConfig> LoadConfigFile(const std::string& path);

// "S1,c2,auto,all" -> strategies; InvalidArgument naming `field`.
[[nodiscard]] absl::StatusOr<std::vector<EvalStrategy>> ParseStrategyList(std::string_view text,
                                                                          std::string_view field);

// InvalidArgument naming the first bad field ("robots[2]: must be positive").
[[nodiscard]] absl::Status ValidateConfig(const EvalConfig& config);

// Per cell of `grid` (row-major): the fewest line-of-sight hops from the BS's
// cell to it under `model`, every hop between free cells 4-connected to the
// BS (0 the BS's cell, 1 linked to it, ...; -1 for cells not reached). A
// goal g needs at least hops(g) robots: hops(g) - 1 standing relays and its
// visitor. ComputeHopTree (core/relay/fewest_hop_clusters.h) without a limit,
// breadth-first over LinkedRuns: O(reachable cells x coverage
// area). Empty when the BS is outside the map or blocked.
[[nodiscard]] std::vector<int32_t> LineOfSightHops(const OccupancyGrid& grid, const CommunicationModel& model,
                                                   const Point2& base_station);

// The key columns, then the rest; kCsvHeader is them joined with commas.
inline constexpr int kKeyColumns = 7;
[[nodiscard]] const std::vector<std::string>& CsvColumns();
[[nodiscard]] std::string CsvHeader();
// The header of files written before 2026-12-22: relay_posts_filled was
// named relays_used (the wire's relays_used counts robots, not posts).
[[nodiscard]] std::string LegacyCsvHeader();

// One CSV line split into fields (RFC 4180 quoting); InvalidArgument for an
// unterminated quote.
[[nodiscard]] absl::StatusOr<std::vector<std::string>> SplitCsvLine(std::string_view line);

struct EvalProgress {
  int64_t rows_done = 0;     // this run, skipped rows excluded
  int64_t rows_total = 0;    // to run this time (skipped excluded)
  int64_t rows_skipped = 0;  // already in the file
  int64_t rows_failed = 0;   // status != OK or valid == no
  // Work is counted in goals (a row's goals), a better proxy for run time
  // than rows; the ETA extrapolates it.
  int64_t work_done = 0;
  int64_t work_total = 0;
  std::chrono::steady_clock::duration elapsed{};
};
// "[#####...............] 1234/4320 rows, 28.6 %, 3 failed, elapsed 4m05s,
// ETA 10m12s" (the bar and the share count work, not rows).
[[nodiscard]] std::string ProgressText(const EvalProgress& progress);

struct EvalSummary {
  EvalProgress progress;
  std::string out_path;
};

// Runs every row of `config` not yet in `out_path` (created with the header
// when missing), appending rows as they finish.
[[nodiscard]] absl::StatusOr<EvalSummary> RunEvaluation(
    const EvalConfig& config, const std::string& out_path,
    const std::function<void(const EvalProgress&)>& on_progress = {},
    const StopCondition& stop = StopCondition());

}  // namespace relayplan::eval

#endif  // RELAYPLAN_CLIENT_EVAL_RUNNER_H_
