#include "client/eval_runner.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/status_macros.h"
#include "core/fmm/field_cache.h"
#include "core/grid/map_loader.h"
#include "core/grid/scenarios.h"
#include "core/mission/plan_validator.h"
#include "core/planner/planner.h"
#include "core/relay/fewest_hop_clusters.h"
#include "yaml-cpp/yaml.h"

namespace relayplan::eval {
namespace {

using Clock = std::chrono::steady_clock;

std::string Lower(std::string_view text) { return absl::AsciiStrToLower(std::string(text)); }

// --- config ----------------------------------------------------------------

template <typename T>
absl::StatusOr<T> Scalar(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) return absl::InvalidArgumentError(field + ": expected a single value");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": cannot read '", node.Scalar(), "'"));
  }
}

template <typename T>
absl::StatusOr<std::vector<T>> ScalarList(const YAML::Node& node, const std::string& field) {
  if (!node.IsSequence()) return absl::InvalidArgumentError(field + ": expected a list");
  std::vector<T> values;
  for (size_t i = 0; i < node.size(); ++i) {
    RELAYPLAN_ASSIGN_OR_RETURN(T value, Scalar<T>(node[i], absl::StrCat(field, "[", i, "]")));
    values.push_back(std::move(value));
  }
  return values;
}

absl::Status CheckKeys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& where) {
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (allowed.count(key) == 0) {
      return absl::InvalidArgumentError(absl::StrCat(where.empty() ? "" : where + ".", key, ": unknown key"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<EvalMap> ParseMap(const YAML::Node& node, const std::string& field) {
  if (!node.IsMap()) return absl::InvalidArgumentError(field + ": expected {name, file, ...}");
  RELAYPLAN_RETURN_IF_ERROR(CheckKeys(node, {"name", "file", "resolution", "base_stations"}, field));
  EvalMap map;
  if (node["file"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(map.file, Scalar<std::string>(node["file"], field + ".file"));
  }
  if (node["name"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(map.name, Scalar<std::string>(node["name"], field + ".name"));
  } else {
    map.name = map.file == "default" ? "office" : std::filesystem::path(map.file).stem().string();
  }
  if (node["resolution"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(map.resolution_m, Scalar<double>(node["resolution"], field + ".resolution"));
  }
  if (node["base_stations"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(map.base_stations,
                               ScalarList<std::string>(node["base_stations"], field + ".base_stations"));
  }
  return map;
}

std::vector<std::string> BaseStationNames(const EvalMap& map) {
  if (!map.base_stations.empty()) return map.base_stations;
  if (map.file == "default") return {"extreme", "centre"};
  return {"centre"};
}

// --- CSV ---------------------------------------------------------------------

std::string CsvField(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

size_t ColumnIndex(std::string_view name) {
  const std::vector<std::string>& columns = CsvColumns();
  return static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
}

std::string KeyOf(const std::vector<std::string>& fields) {
  return absl::StrJoin(fields.begin(), fields.begin() + kKeyColumns, "\x1f");
}

// The rows already in an output file: their keys (KeyOf), and the rows
// themselves (every column as text) in file order.
struct ExistingRows {
  std::set<std::string> keys;
  std::vector<std::vector<std::string>> rows;
};

// The rows already in `path`; creates the file with the header when it does
// not exist, and cuts off an incomplete last line.
absl::StatusOr<ExistingRows> PrepareOutput(const std::string& path) {
  ExistingRows existing;
  std::error_code error;
  if (!std::filesystem::exists(path, error) || std::filesystem::file_size(path, error) == 0) {
    std::ofstream out(path, std::ios::trunc);
    if (!out) return absl::InvalidArgumentError(absl::StrCat("out: cannot write '", path, "'"));
    out << CsvHeader() << '\n';
    if (!out.flush()) return absl::InvalidArgumentError(absl::StrCat("out: cannot write '", path, "'"));
    return existing;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("out: cannot read '", path, "'"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const size_t last_newline = text.rfind('\n');
  if (last_newline == std::string::npos) {
    return absl::FailedPreconditionError(absl::StrCat("out: '", path, "' has no complete header line"));
  }
  if (last_newline + 1 != text.size()) {
    text.resize(last_newline + 1);
    in.close();
    std::filesystem::resize_file(path, text.size(), error);
    if (error) return absl::InvalidArgumentError(absl::StrCat("out: cannot truncate '", path, "'"));
  }
  std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
  std::string_view header = lines.front();
  if (!header.empty() && header.back() == '\r') header.remove_suffix(1);
  if (header != CsvHeader() && header != LegacyCsvHeader()) {
    return absl::FailedPreconditionError(
        absl::StrCat("out: '", path, "' has another header (an older runner's?); write to a new file"));
  }
  for (size_t i = 1; i < lines.size(); ++i) {
    auto fields = SplitCsvLine(lines[i]);
    if (!fields.ok() || fields->size() != CsvColumns().size()) {
      return absl::FailedPreconditionError(absl::StrCat("out: '", path, "' line ", i + 1, " is not a row"));
    }
    existing.keys.insert(KeyOf(*fields));
    existing.rows.push_back(*std::move(fields));
  }
  return existing;
}

// --- runs --------------------------------------------------------------------

struct LoadedEvalMap {
  std::string name;
  const OccupancyGrid* grid = nullptr;
  std::optional<OccupancyGrid> owned;
  std::vector<std::pair<std::string, Point2>> base_stations;
  // Per base station, LineOfSightHops (shared with later runs of the process).
  std::vector<std::shared_ptr<const std::vector<int32_t>>> hops;
};

// LineOfSightHops memoised per (map digest, BS, range) for the process: the
// breadth-first search costs about as much as a relay tree, and tests and
// restarts ask for the same maps again.
std::shared_ptr<const std::vector<int32_t>> CachedHops(const OccupancyGrid& grid, const Point2& bs, double range_m) {
  static std::mutex mutex;
  static auto* cache = new std::map<std::string, std::shared_ptr<const std::vector<int32_t>>>();
  const std::string key = absl::StrCat(grid.digest(), "/", static_cast<int>(grid.blocking_rule()), "/",
                                       absl::StrFormat("%.17g,%.17g,%.17g", bs.x, bs.y, range_m));
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (const auto found = cache->find(key); found != cache->end()) return found->second;
  }
  const LineOfSightModel model = *LineOfSightModel::Create(range_m);
  auto hops = std::make_shared<const std::vector<int32_t>>(LineOfSightHops(grid, model, bs));
  std::lock_guard<std::mutex> lock(mutex);
  return cache->emplace(key, std::move(hops)).first->second;
}

absl::StatusOr<std::unique_ptr<LoadedEvalMap>> LoadEvalMap(const EvalMap& map, const std::string& field,
                                                           double range_m, bool hop_bound) {
  auto loaded = std::make_unique<LoadedEvalMap>();
  loaded->name = map.name;
  if (map.file == "default") {
    loaded->grid = &DefaultMap();
  } else {
    MapLoadOptions options;
    options.resolution_m = map.resolution_m;
    auto message = LoadMapFile(map.file, options);
    if (!message.ok()) return absl::InvalidArgumentError(absl::StrCat(field, ".file: ", message.status().message()));
    auto grid = OccupancyGrid::Create(*std::move(message));
    if (!grid.ok()) return absl::InvalidArgumentError(absl::StrCat(field, ".file: ", grid.status().message()));
    loaded->owned = *std::move(grid);
    loaded->grid = &*loaded->owned;
  }
  const std::vector<std::string> names = BaseStationNames(map);
  for (size_t b = 0; b < names.size(); ++b) {
    const std::string& name = names[b];
    if (map.file == "default") {
      auto bs = DefaultBaseStation(name);
      if (!bs.ok()) {
        return absl::InvalidArgumentError(absl::StrCat(field, ".base_stations[", b, "]: ", bs.status().message()));
      }
      loaded->base_stations.emplace_back(name, *bs);
    } else if (name == "centre") {
      loaded->base_stations.emplace_back(name, NearestFreeToCentreOfLargestComponent(*loaded->grid));
    } else {
      return absl::InvalidArgumentError(absl::StrCat(field, ".base_stations[", b, "]: '", name,
                                                     "' is not a base station of a map file (expected 'centre')"));
    }
  }
  RELAYPLAN_RETURN_IF_ERROR(LineOfSightModel::Create(range_m).status());
  for (const auto& [name, bs] : loaded->base_stations) {
    loaded->hops.push_back(hop_bound ? CachedHops(*loaded->grid, bs, range_m) : nullptr);
  }
  return loaded;
}

struct Instance {
  const LoadedEvalMap* map = nullptr;
  int base_station = 0;
  int goals = 0;
  uint64_t seed = 0;
  int robots = 0;
  // The (strategy, execution) pairs still to run.
  std::vector<std::pair<EvalStrategy, ExecutionMode>> runs;
};

std::vector<std::string> KeyFields(const Instance& instance, const EvalStrategy& strategy, ExecutionMode mode) {
  return {instance.map->name,
          instance.map->base_stations[instance.base_station].first,
          absl::StrCat(instance.robots),
          absl::StrCat(instance.goals),
          absl::StrCat(instance.seed),
          EvalStrategyName(strategy),
          std::string(ExecutionModeName(mode))};
}

std::string Number(double value, int digits) { return absl::StrFormat("%.*f", digits, value); }

double Milliseconds(Clock::duration duration) { return std::chrono::duration<double, std::milli>(duration).count(); }

// The request of an instance, without strategy and execution.
PlanRequest InstanceRequest(const Instance& instance, const EvalConfig& config) {
  const OccupancyGrid& grid = *instance.map->grid;
  const Point2 bs = instance.map->base_stations[instance.base_station].second;
  PlanRequest request;
  request.base_station = bs;
  const std::vector<Point2> positions = RandomReachableGoals(grid, bs, instance.goals, instance.seed);
  for (size_t g = 0; g < positions.size(); ++g) request.goals.push_back(Goal{absl::StrCat("g", g), positions[g]});
  for (int r = 0; r < instance.robots; ++r) request.robots.push_back(Robot{absl::StrCat("r", r), bs});
  request.range_m = config.range_m;
  request.mission.speed_mps = config.speed_mps;
  request.mission.service_time_s = config.service_time_s;
  return request;
}

// Sets the execution mode of `request` (AUTO in PIPELINED mode also tries
// every strategy in PAPER mode and keeps the shorter plan).
void SetExecution(PlanRequest& request, ExecutionMode mode) {
  request.mission.execution =
      mode == ExecutionMode::kPipelined ? ::relayplan::ExecutionMode::kPipelined : ::relayplan::ExecutionMode::kPaper;
}

// One PlanDeployment call and its row (every column as text).
std::vector<std::string> RunOne(const Instance& instance, PlanRequest request, const EvalStrategy& strategy,
                                ExecutionMode mode, const EvalConfig& config, FieldCache& cache,
                                const StopCondition& stop) {
  const OccupancyGrid& grid = *instance.map->grid;
  const Point2 bs = request.base_station;
  request.strategy = strategy;
  SetExecution(request, mode);

  std::vector<std::string> row = KeyFields(instance, strategy, mode);
  row.push_back(Number(bs.x, 3));
  row.push_back(Number(bs.y, 3));
  auto fail = [&](const absl::Status& status, double total_ms) {
    row.push_back("");
    row.push_back(absl::StatusCodeToString(status.code()));
    while (row.size() < CsvColumns().size() - 3) row.push_back("");
    row.push_back(Number(total_ms, 2));
    row.push_back("");
    row.push_back(std::string(status.message()));
    return row;
  };

  const Clock::time_point start = Clock::now();
  const StopCondition run_stop = stop.Narrowed(config.run_timeout);
  PipelineOptions options;
  options.tour_budget = config.tour_budget;
  options.threads = 1;
  options.fewest_hop_clusters = config.fewest_hop_clusters;
  options.auto_local_search = config.auto_local_search;
  absl::StatusOr<PlanResult> result = PlanDeployment(grid, request, cache, run_stop, options);
  const double total_ms = Milliseconds(Clock::now() - start);
  if (!result.ok()) return fail(result.status(), total_ms);

  const Plan& plan = result->plan;
  const Clock::time_point validate_start = Clock::now();
  absl::StatusOr<LineOfSightModel> model = LineOfSightModel::Create(config.range_m);
  const absl::Status valid =
      model.ok() ? ValidatePlan(grid, *model, result->tree, request.robots, request.mission, plan) : model.status();
  const double validate_ms = Milliseconds(Clock::now() - validate_start);

  int too_small = 0;
  for (const UnservedGoal& u : plan.unserved) too_small += u.reason == UnservedReason::kTeamTooSmall ? 1 : 0;
  int tree_relays = 0;
  int max_relays = 0;
  int goals_at_bs = 0;
  for (const Cluster& cluster : result->tree.clusters) {
    tree_relays += cluster.relays_required();
    max_relays = std::max(max_relays, cluster.relays_required());
    if (cluster.at_base_station) goals_at_bs += static_cast<int>(cluster.goals.size());
  }
  double relay_tree_ms = 0.0;
  double costs_ms = 0.0;
  double execute_ms = 0.0;
  std::vector<std::string> stages;
  for (const StageTiming& timing : result->timings) {
    if (timing.stage == "relay_tree") {
      relay_tree_ms += timing.milliseconds;
    } else if (timing.stage == "cluster_costs" || timing.stage == "travel_table") {
      costs_ms += timing.milliseconds;
    } else if (timing.stage != "validate") {
      execute_ms += timing.milliseconds;
    }
    stages.push_back(absl::StrCat(timing.stage, "=", Number(timing.milliseconds, 2)));
  }
  const int served = static_cast<int>(plan.services.size());
  const int goals = static_cast<int>(request.goals.size());
  const std::vector<int32_t>* hops = instance.map->hops[instance.base_station].get();
  auto hops_of = [&](int goal) {
    const CellIndex cell = result->tree.goal_cells[goal];
    return hops != nullptr && cell >= 0 && cell < static_cast<CellIndex>(hops->size()) ? (*hops)[cell] : -1;
  };
  int hop_bound = 0;
  for (int g = 0; g < goals; ++g) {
    const int h = hops_of(g);
    hop_bound += h >= 0 && h <= instance.robots ? 1 : 0;
  }
  std::vector<int> robots_of_goal(result->tree.goals.size(), 0);
  for (const Cluster& cluster : result->tree.clusters) {
    for (const int g : cluster.goals) robots_of_goal[g] = cluster.relays_required() + 1;
  }
  double hops_sum = 0.0;
  double robots_sum = 0.0;
  for (const Service& service : plan.services) {
    hops_sum += hops_of(service.goal);
    robots_sum += robots_of_goal[service.goal];
  }

  row.push_back(std::string(StrategyShortName(result->strategy)));
  row.push_back("OK");
  row.push_back(Number(plan.mission_time_s, 3));
  row.push_back(Number(plan.lower_bound_s, 3));
  row.push_back(absl::StrCat(served));
  row.push_back(Number(goals > 0 ? 100.0 * served / goals : 100.0, 2));
  row.push_back(absl::StrCat(too_small));
  row.push_back(absl::StrCat(result->tree.clusters.size()));
  row.push_back(absl::StrCat(tree_relays));
  row.push_back(absl::StrCat(max_relays));
  row.push_back(absl::StrCat(goals_at_bs));
  row.push_back(hops != nullptr ? absl::StrCat(hop_bound) : "");
  row.push_back(hops == nullptr ? "" : Number(served > 0 ? hops_sum / served : 0.0, 3));
  row.push_back(Number(served > 0 ? robots_sum / served : 0.0, 3));
  row.push_back(absl::StrCat(plan.relay_posts_filled));
  row.push_back(Number(plan.total_distance_m, 3));
  row.push_back(valid.ok() ? "yes" : "no");
  row.push_back(Number(relay_tree_ms, 2));
  row.push_back(Number(costs_ms, 2));
  row.push_back(Number(execute_ms, 2));
  row.push_back(Number(validate_ms, 2));
  row.push_back(Number(total_ms, 2));
  row.push_back(absl::StrJoin(stages, ";"));
  row.push_back(valid.ok() ? "" : std::string(valid.message()));
  return row;
}

std::string FormatDuration(double seconds) {
  if (seconds < 0) seconds = 0;
  const int64_t total = static_cast<int64_t>(seconds + 0.5);
  if (total >= 3600) return absl::StrFormat("%dh%02dm", total / 3600, (total % 3600) / 60);
  return absl::StrFormat("%dm%02ds", total / 60, total % 60);
}

}  // namespace

std::vector<int32_t> LineOfSightHops(const OccupancyGrid& grid, const CommunicationModel& model,
                                     const Point2& base_station) {
  const std::vector<CellIndex> reachable_cells = ReachableFreeCells(grid, base_station);
  if (reachable_cells.empty()) return {};
  // Reachability as a distance field (0 reachable, +infinity not): the
  // search's order does not change the hops.
  std::vector<float> reachable(static_cast<size_t>(grid.cell_count()), std::numeric_limits<float>::infinity());
  for (const CellIndex c : reachable_cells) reachable[static_cast<size_t>(c)] = 0.0f;
  const CellIndex bs = grid.Index(*grid.WorldToCell(base_station));
  absl::StatusOr<HopTree> tree = ComputeHopTree(grid, model, bs, reachable, std::numeric_limits<int>::max(),
                                                StopCondition(), std::numeric_limits<int64_t>::max());
  return tree.ok() ? std::move(tree->hops) : std::vector<int32_t>{};
}

std::string_view ExecutionModeName(ExecutionMode mode) {
  return mode == ExecutionMode::kPipelined ? "pipelined" : "paper";
}

absl::StatusOr<ExecutionMode> ParseExecutionMode(std::string_view text, std::string_view field) {
  const std::string lower = Lower(text);
  if (lower == "paper") return ExecutionMode::kPaper;
  if (lower == "pipelined") return ExecutionMode::kPipelined;
  return absl::InvalidArgumentError(
      absl::StrCat(std::string(field), ": unknown execution mode '", std::string(text),
                   "' (expected paper or pipelined)"));
}

bool ExecutionModeAvailable(ExecutionMode mode) {
  return mode == ExecutionMode::kPaper || mode == ExecutionMode::kPipelined;
}

std::string EvalStrategyName(const EvalStrategy& strategy) {
  return strategy.has_value() ? std::string(StrategyShortName(*strategy)) : "AUTO";
}

EvalConfig PaperGrid() {
  EvalConfig config;
  config.maps.push_back(EvalMap{"office", "default", 0.2, {"extreme", "centre"}});
  return config;
}

absl::StatusOr<std::vector<EvalStrategy>> ParseStrategyList(std::string_view text, std::string_view field) {
  std::vector<EvalStrategy> strategies;
  int index = 0;
  for (const std::string& part : std::vector<std::string>(absl::StrSplit(std::string(text), ',', absl::SkipWhitespace()))) {
    const std::string name(absl::StripAsciiWhitespace(part));
    const std::string lower = Lower(name);
    if (lower == "all") {
      for (const Strategy s : AllStrategies()) strategies.emplace_back(s);
    } else if (lower == "auto" || lower == "strategy_auto") {
      strategies.emplace_back(std::nullopt);
    } else {
      auto parsed = ParseStrategy(name);
      if (!parsed.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(std::string(field), "[", index, "]: unknown strategy '", name, "' (S1…S8, C1…C9, LS, AUTO or all)"));
      }
      strategies.emplace_back(*parsed);
    }
    ++index;
  }
  return strategies;
}

absl::StatusOr<EvalConfig> ParseConfigYaml(std::string_view text) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat("config: not YAML or JSON: ", e.what()));
  }
  if (!root.IsMap()) return absl::InvalidArgumentError("config: expected a mapping of keys");
  RELAYPLAN_RETURN_IF_ERROR(CheckKeys(root,
                                      {"maps", "robots", "goals", "seeds", "strategies", "executions", "speed_mps",
                                       "range_m", "service_time_s", "tour_budget_ms", "run_timeout_s", "hop_bound", "fewest_hop_clusters", "auto_local_search", "derive_auto", "threads",
                                       "cache_mib"},
                                      ""));
  EvalConfig config;
  if (!root["maps"] || !root["maps"].IsSequence()) return absl::InvalidArgumentError("maps: expected a list");
  for (size_t i = 0; i < root["maps"].size(); ++i) {
    RELAYPLAN_ASSIGN_OR_RETURN(EvalMap map, ParseMap(root["maps"][i], absl::StrCat("maps[", i, "]")));
    config.maps.push_back(std::move(map));
  }
  if (root["robots"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.robots, ScalarList<int>(root["robots"], "robots"));
  }
  if (root["goals"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.goals, ScalarList<int>(root["goals"], "goals"));
  }
  if (const YAML::Node seeds = root["seeds"]) {
    if (seeds.IsMap()) {
      RELAYPLAN_RETURN_IF_ERROR(CheckKeys(seeds, {"first", "count"}, "seeds"));
      uint64_t first = 1;
      int count = 0;
      if (seeds["first"]) {
        RELAYPLAN_ASSIGN_OR_RETURN(first, Scalar<uint64_t>(seeds["first"], "seeds.first"));
      }
      RELAYPLAN_ASSIGN_OR_RETURN(count, Scalar<int>(seeds["count"], "seeds.count"));
      if (count <= 0 || count > 100000) return absl::InvalidArgumentError("seeds.count: must be in 1..100000");
      config.seeds.clear();
      for (int i = 0; i < count; ++i) config.seeds.push_back(first + static_cast<uint64_t>(i));
    } else {
      RELAYPLAN_ASSIGN_OR_RETURN(config.seeds, ScalarList<uint64_t>(seeds, "seeds"));
    }
  }
  if (const YAML::Node strategies = root["strategies"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<std::string> names,
                               ScalarList<std::string>(strategies, "strategies"));
    RELAYPLAN_ASSIGN_OR_RETURN(config.strategies, ParseStrategyList(absl::StrJoin(names, ","), "strategies"));
  }
  if (const YAML::Node executions = root["executions"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(const std::vector<std::string> names,
                               ScalarList<std::string>(executions, "executions"));
    config.executions.clear();
    for (size_t i = 0; i < names.size(); ++i) {
      RELAYPLAN_ASSIGN_OR_RETURN(ExecutionMode mode,
                                 ParseExecutionMode(names[i], absl::StrCat("executions[", i, "]")));
      config.executions.push_back(mode);
    }
  }
  if (root["speed_mps"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.speed_mps, Scalar<double>(root["speed_mps"], "speed_mps"));
  }
  if (root["range_m"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.range_m, Scalar<double>(root["range_m"], "range_m"));
  }
  if (root["service_time_s"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.service_time_s, Scalar<double>(root["service_time_s"], "service_time_s"));
  }
  if (root["tour_budget_ms"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(const int64_t ms, Scalar<int64_t>(root["tour_budget_ms"], "tour_budget_ms"));
    config.tour_budget = std::chrono::milliseconds(ms);
  }
  if (root["run_timeout_s"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(const int64_t s, Scalar<int64_t>(root["run_timeout_s"], "run_timeout_s"));
    config.run_timeout = std::chrono::seconds(s);
  }
  if (root["hop_bound"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.hop_bound, Scalar<bool>(root["hop_bound"], "hop_bound"));
  }
  if (root["threads"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.threads, Scalar<int>(root["threads"], "threads"));
  }
  if (root["fewest_hop_clusters"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.fewest_hop_clusters,
                               Scalar<bool>(root["fewest_hop_clusters"], "fewest_hop_clusters"));
  }
  if (root["auto_local_search"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.auto_local_search, Scalar<bool>(root["auto_local_search"], "auto_local_search"));
  }
  if (root["derive_auto"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.derive_auto, Scalar<bool>(root["derive_auto"], "derive_auto"));
  }
  if (root["cache_mib"]) {
    RELAYPLAN_ASSIGN_OR_RETURN(config.cache_mib, Scalar<int64_t>(root["cache_mib"], "cache_mib"));
  }
  RELAYPLAN_RETURN_IF_ERROR(ValidateConfig(config));
  return config;
}

absl::StatusOr<EvalConfig> LoadConfigFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("config: cannot read '", path, "'"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  auto config = ParseConfigYaml(buffer.str());
  if (!config.ok()) return absl::InvalidArgumentError(absl::StrCat(path, ": ", config.status().message()));
  return config;
}

absl::Status ValidateConfig(const EvalConfig& config) {
  auto positive_ints = [](const std::vector<int>& values, const char* field, int max) -> absl::Status {
    if (values.empty()) return absl::InvalidArgumentError(absl::StrCat(field, ": must not be empty"));
    for (size_t i = 0; i < values.size(); ++i) {
      if (values[i] <= 0 || values[i] > max) {
        return absl::InvalidArgumentError(absl::StrCat(field, "[", i, "]: must be in 1..", max));
      }
    }
    return absl::OkStatus();
  };
  if (config.maps.empty()) return absl::InvalidArgumentError("maps: must not be empty");
  std::set<std::string> names;
  for (size_t i = 0; i < config.maps.size(); ++i) {
    const EvalMap& map = config.maps[i];
    if (map.name.empty() || map.name.find_first_of(",\"\n\r") != std::string::npos) {
      return absl::InvalidArgumentError(absl::StrCat("maps[", i, "].name: must be non-empty, without , or \""));
    }
    if (!names.insert(map.name).second) {
      return absl::InvalidArgumentError(absl::StrCat("maps[", i, "].name: '", map.name, "' is used twice"));
    }
    if (map.file.empty()) return absl::InvalidArgumentError(absl::StrCat("maps[", i, "].file: must not be empty"));
    if (!(map.resolution_m > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat("maps[", i, "].resolution: must be positive"));
    }
  }
  RELAYPLAN_RETURN_IF_ERROR(positive_ints(config.robots, "robots", 100000));
  RELAYPLAN_RETURN_IF_ERROR(positive_ints(config.goals, "goals", 1000000));
  if (config.seeds.empty()) return absl::InvalidArgumentError("seeds: must not be empty");
  if (config.executions.empty()) return absl::InvalidArgumentError("executions: must not be empty");
  if (!(config.speed_mps > 0.0) || !std::isfinite(config.speed_mps)) {
    return absl::InvalidArgumentError("speed_mps: must be a positive number");
  }
  if (!(config.range_m > 0.0) || !std::isfinite(config.range_m)) {
    return absl::InvalidArgumentError("range_m: must be a positive number");
  }
  if (!(config.service_time_s >= 0.0) || !std::isfinite(config.service_time_s)) {
    return absl::InvalidArgumentError("service_time_s: must be a number >= 0");
  }
  if (config.tour_budget <= std::chrono::milliseconds::zero()) {
    return absl::InvalidArgumentError("tour_budget_ms: must be positive");
  }
  if (config.run_timeout <= std::chrono::seconds::zero()) {
    return absl::InvalidArgumentError("run_timeout_s: must be positive");
  }
  if (config.threads <= 0 || config.threads > 256) return absl::InvalidArgumentError("threads: must be in 1..256");
  if (config.cache_mib <= 0 || config.cache_mib > (int64_t{1} << 20)) {
    return absl::InvalidArgumentError("cache_mib: must be in 1..1048576");
  }
  return absl::OkStatus();
}

const std::vector<std::string>& CsvColumns() {
  static const std::vector<std::string>* const columns = new std::vector<std::string>{
      // the key
      "map", "bs", "robots", "goals", "seed", "strategy", "execution",
      // the instance and the outcome
      "bs_x", "bs_y", "chosen", "status", "mission_time_s", "lower_bound_s", "goals_served", "goals_served_pct",
      "unserved_team_too_small", "clusters", "tree_relays", "max_cluster_relays", "goals_at_bs",
      "hop_bound_served", "served_goal_hops_mean", "served_goal_robots_mean", "relay_posts_filled",
      "total_distance_m", "valid",
      // wall times
      "relay_tree_ms", "cluster_costs_ms", "execute_ms", "validate_ms", "total_ms", "stages", "error"};
  return *columns;
}

std::string CsvHeader() { return absl::StrJoin(CsvColumns(), ","); }

std::string LegacyCsvHeader() {
  std::vector<std::string> columns = CsvColumns();
  columns[ColumnIndex("relay_posts_filled")] = "relays_used";
  return absl::StrJoin(columns, ",");
}

absl::StatusOr<std::vector<std::string>> SplitCsvLine(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  if (quoted) return absl::InvalidArgumentError("csv: unterminated quoted field");
  fields.push_back(std::move(field));
  return fields;
}

std::string ProgressText(const EvalProgress& progress) {
  const double elapsed = std::chrono::duration<double>(progress.elapsed).count();
  const double share = progress.work_total > 0 ? static_cast<double>(progress.work_done) / progress.work_total : 1.0;
  constexpr int kBarWidth = 20;
  const int filled = std::clamp(static_cast<int>(share * kBarWidth), 0, kBarWidth);
  std::string text = absl::StrFormat("[%s%s] %d/%d rows, %.1f %%", std::string(filled, '#'),
                                     std::string(kBarWidth - filled, '.'), progress.rows_done, progress.rows_total,
                                     100.0 * share);
  if (progress.rows_skipped > 0) absl::StrAppend(&text, ", ", progress.rows_skipped, " already done");
  if (progress.rows_failed > 0) absl::StrAppend(&text, ", ", progress.rows_failed, " failed");
  absl::StrAppend(&text, ", elapsed ", FormatDuration(elapsed));
  if (progress.work_done > 0 && progress.work_done < progress.work_total) {
    absl::StrAppend(&text, ", ETA ", FormatDuration(elapsed * (1.0 - share) / share));
  }
  return text;
}

// The rows of one (map, BS, goals, seed) group made so far by this run or
// already in the output file: (robots, strategy, execution) -> row.
using GroupRows = std::map<std::tuple<int, std::string, std::string>, std::vector<std::string>>;

// AUTO's row from rows already made, when they hold every plan AUTO would
// compare (core/planner/pipeline.h): the 17 strategies of this team in this
// mode (and in PAPER mode when this is PIPELINED), LS likewise when AUTO runs
// it, and AUTO's row for the largest smaller team on the 1-2-5 ladder (which
// stands for every smaller ladder team, each on its own tree). nullopt
// otherwise (then AUTO is planned). The row is the best plan's — the most
// goals served, then the shortest mission, ties in the order AUTO uses —
// with this team's key and hop bound; execute_ms and total_ms are the sums
// over the rows it compares (the work it stands for), stages
// "derived=<rows>".
std::optional<std::vector<std::string>> DeriveAutoRow(const Instance& instance, ExecutionMode mode,
                                                      const EvalConfig& config, const GroupRows& rows) {
  const std::string mode_name(ExecutionModeName(mode));
  const auto find = [&](int robots, const std::string& strategy,
                        const std::string& execution) -> const std::vector<std::string>* {
    const auto it = rows.find({robots, strategy, execution});
    if (it == rows.end() || it->second[ColumnIndex("status")] != "OK" || it->second[ColumnIndex("valid")] != "yes") {
      return nullptr;
    }
    return &it->second;
  };
  std::vector<std::string> strategies;
  for (const Strategy s : AllStrategies()) strategies.emplace_back(StrategyShortName(s));
  if (config.auto_local_search) strategies.emplace_back(StrategyShortName(Strategy::kLSLocalSearch));
  std::vector<const std::vector<std::string>*> compared;  // in AUTO's tie order
  for (const std::string& name : strategies) {
    const std::vector<std::string>* row = find(instance.robots, name, mode_name);
    if (row == nullptr) return std::nullopt;
    compared.push_back(row);
    if (mode == ExecutionMode::kPipelined) {
      const std::vector<std::string>* paper = find(instance.robots, name, "paper");
      if (paper == nullptr) return std::nullopt;
      compared.push_back(paper);
    }
  }
  const std::vector<std::string>& first = *compared.front();
  int smaller = 0;  // the largest ladder size below this team
  for (int64_t decade = 1; decade < instance.robots; decade *= 10) {
    for (const int64_t step : {1, 2, 5}) {
      if (step * decade < instance.robots) smaller = static_cast<int>(step * decade);
    }
  }
  if (smaller > 0) {
    const std::vector<std::string>* row = find(smaller, "AUTO", mode_name);
    if (row == nullptr) return std::nullopt;
    compared.push_back(row);
  }
  const auto served = [](const std::vector<std::string>* row) { return std::stoi((*row)[ColumnIndex("goals_served")]); };
  const auto mission = [](const std::vector<std::string>* row) {
    return std::stod((*row)[ColumnIndex("mission_time_s")]);
  };
  const std::vector<std::string>* best = nullptr;
  double execute_ms = 0.0;
  double total_ms = 0.0;
  for (const std::vector<std::string>* row : compared) {
    if (best == nullptr || served(row) > served(best) ||
        (served(row) == served(best) && mission(row) < mission(best))) {
      best = row;
    }
    execute_ms += std::stod((*row)[ColumnIndex("execute_ms")]);
    total_ms += std::stod((*row)[ColumnIndex("total_ms")]);
  }
  std::vector<std::string> row = *best;
  const std::vector<std::string> key = KeyFields(instance, std::nullopt, mode);
  std::copy(key.begin(), key.end(), row.begin());
  for (const char* column : {"hop_bound_served", "relay_tree_ms", "cluster_costs_ms"}) {
    row[ColumnIndex(column)] = first[ColumnIndex(column)];
  }
  row[ColumnIndex("execute_ms")] = Number(execute_ms, 2);
  row[ColumnIndex("validate_ms")] = "0.00";
  row[ColumnIndex("total_ms")] = Number(total_ms, 2);
  row[ColumnIndex("stages")] = absl::StrCat("derived=", compared.size());
  return row;
}

absl::StatusOr<EvalSummary> RunEvaluation(const EvalConfig& config, const std::string& out_path,
                                          const std::function<void(const EvalProgress&)>& on_progress,
                                          const StopCondition& stop) {
  RELAYPLAN_RETURN_IF_ERROR(ValidateConfig(config));
  for (size_t i = 0; i < config.executions.size(); ++i) {
    if (!ExecutionModeAvailable(config.executions[i])) {
      return absl::UnimplementedError(absl::StrCat("executions[", i, "]: '",
                                                   std::string(ExecutionModeName(config.executions[i])),
                                                   "' is not available in this planner yet"));
    }
  }
  std::vector<EvalStrategy> strategies = config.strategies;
  if (strategies.empty()) {
    for (const Strategy s : AllStrategies()) strategies.emplace_back(s);
    strategies.emplace_back(Strategy::kLSLocalSearch);
    strategies.emplace_back(std::nullopt);
  }
  RELAYPLAN_ASSIGN_OR_RETURN(ExistingRows existing, PrepareOutput(out_path));
  const std::set<std::string>& done = existing.keys;
  // A group's key: (map, BS, goals, seed) of a row's key fields.
  const auto group_key = [](const std::vector<std::string>& key) {
    return absl::StrJoin({key[ColumnIndex("map")], key[ColumnIndex("bs")], key[ColumnIndex("goals")],
                          key[ColumnIndex("seed")]},
                         "\x1f");
  };
  // The file's rows per group: a restart starts each group's GroupRows with
  // them, so its AUTO rows are derived (DeriveAutoRow) as in a run that was
  // never stopped, not planned again.
  const std::map<std::string, GroupRows> file_groups = [&] {
    std::map<std::string, GroupRows> by_group;
    for (std::vector<std::string>& fields : existing.rows) {
      int robots = 0;
      if (!absl::SimpleAtoi(fields[ColumnIndex("robots")], &robots)) continue;
      GroupRows& rows = by_group[group_key(fields)];
      const std::tuple<int, std::string, std::string> key{robots, fields[ColumnIndex("strategy")],
                                                          fields[ColumnIndex("execution")]};
      rows[key] = std::move(fields);
    }
    return by_group;
  }();
  existing.rows.clear();
  std::vector<std::unique_ptr<LoadedEvalMap>> maps;
  for (size_t i = 0; i < config.maps.size(); ++i) {
    RELAYPLAN_ASSIGN_OR_RETURN(std::unique_ptr<LoadedEvalMap> map,
                               LoadEvalMap(config.maps[i], absl::StrCat("maps[", i, "]"), config.range_m,
                                           config.hop_bound));
    maps.push_back(std::move(map));
  }

  EvalSummary summary;
  summary.out_path = out_path;
  EvalProgress& progress = summary.progress;
  std::vector<Instance> instances;
  for (const auto& map : maps) {
    for (int b = 0; b < static_cast<int>(map->base_stations.size()); ++b) {
      for (const int goals : config.goals) {
        for (const uint64_t seed : config.seeds) {
          for (const int robots : config.robots) {
            Instance instance{map.get(), b, goals, seed, robots, {}};
            for (const EvalStrategy& strategy : strategies) {
              for (const ExecutionMode mode : config.executions) {
                if (done.count(KeyOf(KeyFields(instance, strategy, mode))) > 0) {
                  ++progress.rows_skipped;
                } else {
                  instance.runs.emplace_back(strategy, mode);
                }
              }
            }
            if (instance.runs.empty()) continue;
            progress.rows_total += static_cast<int64_t>(instance.runs.size());
            progress.work_total += goals * static_cast<int64_t>(instance.runs.size());
            instances.push_back(std::move(instance));
          }
        }
      }
    }
  }

  std::FILE* out = std::fopen(out_path.c_str(), "ab");
  if (out == nullptr) return absl::InvalidArgumentError(absl::StrCat("out: cannot append to '", out_path, "'"));
  FieldCacheOptions cache_options;
  cache_options.max_bytes = config.cache_mib << 20;
  FieldCache cache(cache_options);
  std::mutex mutex;
  const Clock::time_point start = Clock::now();
  absl::Status write_status = absl::OkStatus();
  if (on_progress) on_progress(progress);

  const size_t status_column = ColumnIndex("status");
  const size_t valid_column = ColumnIndex("valid");
  // Groups of instances that differ only in robots (consecutive), each taken
  // by one worker, smaller teams first, so AUTO rows can be derived from the
  // group's rows (DeriveAutoRow).
  std::vector<std::vector<size_t>> groups;
  for (size_t i = 0; i < instances.size(); ++i) {
    const Instance& a = instances[i];
    if (i == 0 || a.map != instances[i - 1].map || a.base_station != instances[i - 1].base_station ||
        a.goals != instances[i - 1].goals || a.seed != instances[i - 1].seed) {
      groups.emplace_back();
    }
    groups.back().push_back(i);
  }
  for (std::vector<size_t>& group : groups) {
    std::stable_sort(group.begin(), group.end(),
                     [&](size_t a, size_t b) { return instances[a].robots < instances[b].robots; });
  }
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t g = next++; g < groups.size(); g = next++) {
     GroupRows group_rows;
     const auto in_file =
         file_groups.find(group_key(KeyFields(instances[groups[g].front()], std::nullopt, ExecutionMode::kPaper)));
     if (in_file != file_groups.end()) group_rows = in_file->second;
     for (const size_t i : groups[g]) {
      const Instance& instance = instances[i];
      if (stop.ShouldStop()) return;
      const PlanRequest request = InstanceRequest(instance, config);
      // AUTO after the single strategies.
      std::vector<std::pair<EvalStrategy, ExecutionMode>> runs = instance.runs;
      std::stable_partition(runs.begin(), runs.end(), [](const auto& run) { return run.first.has_value(); });
      for (const auto& [strategy, mode] : runs) {
        if (stop.ShouldStop()) return;
        std::optional<std::vector<std::string>> derived;
        if (!strategy.has_value() && config.derive_auto) derived = DeriveAutoRow(instance, mode, config, group_rows);
        const std::vector<std::string> row =
            derived ? *std::move(derived) : RunOne(instance, request, strategy, mode, config, cache, stop);
        group_rows[{instance.robots, EvalStrategyName(strategy), std::string(ExecutionModeName(mode))}] = row;
        // A row cut short by the caller's stop is not a result: leave it for the restart.
        if (stop.ShouldStop() && row[status_column] != "OK") return;
        std::string line;
        for (size_t c = 0; c < row.size(); ++c) {
          if (c > 0) line += ',';
          line += CsvField(row[c]);
        }
        line += '\n';
        std::lock_guard<std::mutex> lock(mutex);
        if (std::fwrite(line.data(), 1, line.size(), out) != line.size() || std::fflush(out) != 0) {
          if (write_status.ok()) write_status = absl::InternalError(absl::StrCat("out: cannot write '", out_path, "'"));
        }
        ++progress.rows_done;
        if (row[status_column] != "OK" || row[valid_column] != "yes") ++progress.rows_failed;
        progress.work_done += instance.goals;
        progress.elapsed = Clock::now() - start;
        if (on_progress) on_progress(progress);
      }
     }
    }
  };
  std::vector<std::thread> pool;
  const int threads = std::min<int>(config.threads, std::max<int>(1, static_cast<int>(groups.size())));
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  std::fclose(out);
  progress.elapsed = Clock::now() - start;
  RELAYPLAN_RETURN_IF_ERROR(write_status);
  if (stop.ShouldStop() && progress.rows_done < progress.rows_total) return stop.Status();
  return summary;
}

}  // namespace relayplan::eval
