// relayctl: the command-line client of relayplan (DESIGN.md "The CLI
// contract"). Run `relayctl --help` for the commands and `relayctl CMD
// --help` for each command's flags.
//
// Exit codes: 0 success, 2 bad input (one line on stderr; includes the
// server's INVALID_ARGUMENT / FAILED_PRECONDITION with the field paths), 1
// any other failure.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/cli_flags.h"
#include "client/cli_inputs.h"
#include "client/cli_output.h"
#include "client/deployment_planner_client.h"
#include "client/eval_command.h"
#include "client/picture.h"
#include "client/plan_viewer.h"
#include "client/progress.h"
#include "client/status_text.h"
#include "client/vda5050_out.h"
#include "core/comm/line_of_sight_model.h"
#include "core/common/allocator_tuning.h"
#include "core/fmm/fast_marching.h"
#include "core/fmm/obstacle_distance.h"
#include "core/grid/map_loader.h"
#include "core/grid/scenarios.h"
#include "core/mission/delay_simulator.h"
#include "core/mission/plan_validator.h"
#include "proto/api/plan_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/json.h"
#include "proto/api/strategy.h"
#include "server/json_log.h"
#include "server/server_runner.h"
#include "spdlog/spdlog.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;
using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;
constexpr std::chrono::seconds kDefaultDeadline{300};
constexpr std::chrono::seconds kDeadlineMargin{5};
constexpr std::chrono::seconds kHealthDeadline{5};
constexpr int64_t kMaxRepeat = 1000;

using FlagSet = std::set<std::string>;

const FlagSet kMapFlags = {"map", "resolution", "default-map", "unknown-is-free"};
const FlagSet kRemoteFlags = {"server", "local", "timeout-s", "tls", "tls-ca", "tls-cert", "tls-key",
                              "tls-server-name"};
const FlagSet kGoalFlags = {"goals", "random-goals", "seed"};
const FlagSet kRobotFlags = {"robots", "robots-at"};
const FlagSet kBooleanFlags = {"default-map", "unknown-is-free", "local", "json", "clearance", "help", "quiet", "tls"};

FlagSet Union(std::initializer_list<FlagSet> sets, std::initializer_list<const char*> extra) {
  FlagSet all = {"help", "json", "quiet"};
  for (const FlagSet& set : sets) all.insert(set.begin(), set.end());
  for (const char* name : extra) all.insert(name);
  return all;
}

constexpr const char kUsage[] = R"(relayctl: plan robot relay-chain deployments (relayplan)

usage: relayctl COMMAND [FLAGS]   (relayctl COMMAND --help for details)

  map info    (map flags) [--json]            size, resolution, origin, cell counts, digest
  map export  (map flags) --out FILE.yaml     write the map as a ROS map (YAML + PGM)
  field       (map flags) --from X,Y [--clearance] [--repeat K] [--png FILE] [--json]
  relay-tree  (map flags) --bs ... (goals) [--range-m R] [--json] [--svg FILE] [--png FILE]
  order       (map flags) --tree TREE.json (robots) --strategy S1..S8|C1..C9 [--json]
  allocate    (map flags) --tree TREE.json --order ORDER.json (robots) [--speed-mps V]
              [--service-time-s T] [--execution pipelined|paper] [--json] [--svg FILE] [--png FILE]
              [--html FILE]
  plan        (map flags) --bs ... (goals) (robots) [--strategy S1..C9|auto] [--range-m R]
              [--speed-mps V] [--service-time-s T] [--execution pipelined|paper] [--json]
              [--svg FILE] [--png FILE] [--html FILE]
              (--html: the plan viewer, one self-contained page with a time slider)
  simulate    (map flags) --plan PLAN.json [--delay D] [--seed K] [--json]   delays vs the task graph
  health      [--server HOST:PORT] [--service NAME]
  eval        --out FILE.csv [--config FILE.yaml] [grid flags]   the paper's Sect. 6 grid, in-process

map flags:   --map FILE (.yaml ROS map_server, .map MovingAI with --resolution M) | --default-map
             [--unknown-is-free]
base station: --bs X,Y (metres) | --bs centre | --bs extreme (default map only)
goals:       --goals FILE.csv (header id,x,y) | --random-goals N [--seed S] (seed 1)
robots:      --robots N (at the BS) | --robots-at FILE.csv (header id,x,y)
server:      --server HOST:PORT (default 127.0.0.1:50051) | --local (in-process core)
             [--timeout-s T] [--tls] [--tls-ca PEM] [--tls-cert PEM --tls-key PEM] [--tls-server-name N]
output:      a short summary, or --json (the response message in protobuf JSON); --quiet hides progress

exit codes:  0 success, 2 bad input (one line on stderr), 1 other failures
)";

struct Command {
  std::string name;
  FlagSet flags;
  std::string help;
  std::function<absl::Status(const CliFlags&)> run;
};

// --- helpers -------------------------------------------------------------------

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += absl::StrFormat("\\u%04x", static_cast<int>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  return absl::StrFormat("%.10g", value);
}

absl::Status PrintJson(const google::protobuf::Message& message) {
  absl::StatusOr<std::string> json = api::ToJson(message, /*pretty=*/true);
  if (!json.ok()) return json.status();
  std::cout << *json;
  if (json->empty() || json->back() != '\n') std::cout << "\n";
  return absl::OkStatus();
}

absl::StatusOr<std::optional<std::chrono::milliseconds>> TimeoutFromFlags(const CliFlags& flags) {
  auto seconds = flags.Double("timeout-s");
  if (!seconds.ok()) return seconds.status();
  if (!seconds->has_value()) return std::optional<std::chrono::milliseconds>();
  if (**seconds <= 0.0 || **seconds > 86400.0) {
    return absl::InvalidArgumentError("--timeout-s: must be > 0 and at most 86400 seconds");
  }
  return std::optional<std::chrono::milliseconds>(
      std::chrono::milliseconds(static_cast<int64_t>(std::ceil(**seconds * 1000.0))));
}

void SetTimeout(std::optional<std::chrono::milliseconds> timeout, google::protobuf::Duration* duration) {
  if (!timeout.has_value()) return;
  duration->set_seconds(timeout->count() / 1000);
  duration->set_nanos(static_cast<int32_t>((timeout->count() % 1000) * 1000000));
}

absl::StatusOr<std::unique_ptr<DeploymentPlannerClient>> ClientFromFlags(
    const CliFlags& flags, std::optional<std::chrono::milliseconds> timeout, std::chrono::milliseconds fallback) {
  ClientOptions options;
  options.target = flags.String("server").value_or("127.0.0.1:50051");
  options.use_tls = flags.Bool("tls") || flags.Has("tls-ca") || flags.Has("tls-cert") || flags.Has("tls-key") ||
                    flags.Has("tls-server-name");
  options.tls.root_ca_file = flags.String("tls-ca").value_or("");
  options.tls.client_cert_file = flags.String("tls-cert").value_or("");
  options.tls.client_key_file = flags.String("tls-key").value_or("");
  options.tls.server_name_override = flags.String("tls-server-name").value_or("");
  // The server's own budget (the request's timeout) ends first, so its
  // DEADLINE_EXCEEDED (with details) arrives before the client gives up.
  options.default_deadline =
      timeout.has_value() ? *timeout + std::chrono::milliseconds(kDeadlineMargin) : fallback;
  auto client = DeploymentPlannerClient::Create(options);
  if (!client.ok()) return absl::InvalidArgumentError(client.status().message());
  return client;
}

absl::StatusOr<double> OptionalNonNegative(const CliFlags& flags, const std::string& name, bool strictly_positive) {
  auto value = flags.Double(name);
  if (!value.ok()) return value.status();
  if (!value->has_value()) return 0.0;
  if (strictly_positive ? !(**value > 0.0) : !(**value >= 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--", name, ": must be ", strictly_positive ? "> 0" : ">= 0", ", got ", **value));
  }
  return **value;
}

absl::StatusOr<v1::ExecutionMode> ExecutionFromFlags(const CliFlags& flags) {
  const std::optional<std::string> text = flags.String("execution");
  if (!text.has_value() || *text == "pipelined") return v1::EXECUTION_MODE_PIPELINED;
  if (*text == "paper") return v1::EXECUTION_MODE_PAPER;
  return absl::InvalidArgumentError(absl::StrCat("--execution: unknown mode '", *text, "' (use paper or pipelined)"));
}

absl::StatusOr<v1::Strategy> StrategyFromFlags(const CliFlags& flags, bool allow_auto) {
  const std::optional<std::string> text = flags.String("strategy");
  if (!text.has_value()) {
    if (allow_auto) return v1::STRATEGY_AUTO;
    return absl::InvalidArgumentError("--strategy: required (S1..S8 or C1..C9)");
  }
  auto strategy = api::ParseStrategy(*text);
  if (!strategy.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--strategy: unknown strategy '", *text, "' (use S1..S8, C1..C9",
                                                   allow_auto ? " or auto)" : ")"));
  }
  if (*strategy == v1::STRATEGY_AUTO && !allow_auto) {
    return absl::InvalidArgumentError(
        "--strategy: auto needs the executor, so only `relayctl plan` takes it (use S1..S8 or C1..C9)");
  }
  return *strategy;
}

absl::Status WritePictures(const CliFlags& flags, const LoadedMap& map, const std::function<void(Scene&)>& draw) {
  if (!flags.Has("svg") && !flags.Has("png")) return absl::OkStatus();
  auto scene = MapScene(map.map_ref.grid(), map.unknown_is_free);
  if (!scene.ok()) return scene.status();
  draw(*scene);
  if (flags.Has("svg")) {
    if (absl::Status status = WriteSvg(*scene, *flags.String("svg")); !status.ok()) return status;
  }
  if (flags.Has("png")) {
    if (absl::Status status = WritePng(*scene, *flags.String("png")); !status.ok()) return status;
  }
  return absl::OkStatus();
}

// --html FILE: the plan viewer page (client/plan_viewer.h).
absl::Status WriteViewer(const CliFlags& flags, const LoadedMap& map, const v1::RelayTree& tree,
                         const v1::Plan& plan) {
  if (!flags.Has("html")) return absl::OkStatus();
  return WritePlanViewer(map.map_ref.grid(), tree, plan, *flags.String("html"));
}

void PrintPictureNote(const CliFlags& flags) {
  if (flags.Bool("json")) return;
  for (const char* kind : {"svg", "png", "html"}) {
    if (flags.Has(kind)) std::cout << "wrote " << *flags.String(kind) << "\n";
  }
}

// The request's map: the full grid; the client library replaces it by the
// digest and sends the grid only when the server asks.
template <typename Request>
void SetMap(const LoadedMap& map, Request& request) {
  *request.mutable_map() = map.map_ref;
}

// --- map info / map export ------------------------------------------------------

absl::Status RunMapInfo(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  const OccupancyGrid& grid = map->grid();
  if (flags.Bool("json")) {
    std::string json = "{\n";
    absl::StrAppend(&json, "  \"source\": ", JsonString(map->source), ",\n");
    absl::StrAppend(&json, "  \"width\": ", grid.width(), ",\n  \"height\": ", grid.height(), ",\n");
    absl::StrAppend(&json, "  \"resolution\": ", JsonNumber(grid.resolution()), ",\n");
    absl::StrAppend(&json, "  \"origin\": {\"x\": ", JsonNumber(grid.origin().x), ", \"y\": ",
                    JsonNumber(grid.origin().y), ", \"yaw\": ", JsonNumber(grid.origin().yaw), "},\n");
    absl::StrAppend(&json, "  \"width_m\": ", JsonNumber(grid.width() * grid.resolution()), ",\n");
    absl::StrAppend(&json, "  \"height_m\": ", JsonNumber(grid.height() * grid.resolution()), ",\n");
    absl::StrAppend(&json, "  \"free_cells\": ", grid.free_cells(), ",\n");
    absl::StrAppend(&json, "  \"blocked_cells\": ", grid.blocked_cells(), ",\n");
    absl::StrAppend(&json, "  \"unknown_cells\": ", grid.unknown_cells(), ",\n");
    absl::StrAppend(&json, "  \"unknown_is_free\": ", map->unknown_is_free ? "true" : "false", ",\n");
    if (map->is_default) {
      absl::StrAppend(&json, "  \"base_stations\": {");
      bool first = true;
      for (const char* name : {"centre", "extreme"}) {
        auto bs = DefaultBaseStation(name);
        if (!bs.ok()) continue;
        absl::StrAppend(&json, first ? "" : ", ", "\"", name, "\": {\"x\": ", JsonNumber(bs->x),
                        ", \"y\": ", JsonNumber(bs->y), "}");
        first = false;
      }
      absl::StrAppend(&json, "},\n");
    }
    absl::StrAppend(&json, "  \"digest\": ", JsonString(grid.digest()), "\n}\n");
    std::cout << json;
    return absl::OkStatus();
  }
  std::cout << absl::StrFormat("map: %s\n", map->source)
            << absl::StrFormat("size: %d x %d cells, %.2f x %.2f m at %.3f m/cell\n", grid.width(), grid.height(),
                               grid.width() * grid.resolution(), grid.height() * grid.resolution(),
                               grid.resolution())
            << absl::StrFormat("origin: (%.3f, %.3f) m, yaw %.4f rad\n", grid.origin().x, grid.origin().y,
                               grid.origin().yaw)
            << absl::StrFormat("cells: %d free, %d blocked, %d unknown (%.1f %% blocked or unknown)%s\n",
                               grid.free_cells(), grid.blocked_cells(), grid.unknown_cells(),
                               100.0 * (grid.cell_count() - grid.free_cells()) / grid.cell_count(),
                               map->unknown_is_free ? ", unknown planned as free" : "")
            << "digest: " << grid.digest() << "\n";
  if (map->is_default) {
    for (const char* name : {"centre", "extreme"}) {
      if (auto bs = DefaultBaseStation(name); bs.ok()) {
        std::cout << absl::StrFormat("base station %s: (%.2f, %.2f) m\n", name, bs->x, bs->y);
      }
    }
  }
  return absl::OkStatus();
}

absl::Status RunMapExport(const CliFlags& flags) {
  const std::optional<std::string> out = flags.String("out");
  if (!out.has_value() || out->empty()) return absl::InvalidArgumentError("--out: required (FILE.yaml)");
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  if (absl::Status status = WriteRosMap(map->grid().message(), *out); !status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--out: ", status.message()));
  }
  std::string image = *out;
  if (const size_t dot = image.find_last_of('.'); dot != std::string::npos && image.find('/', dot) == std::string::npos) {
    image.resize(dot);
  }
  image += ".pgm";
  if (flags.Bool("json")) {
    std::cout << "{\n  \"yaml\": " << JsonString(*out) << ",\n  \"image\": " << JsonString(image)
              << ",\n  \"width\": " << map->grid().width() << ",\n  \"height\": " << map->grid().height()
              << ",\n  \"digest\": " << JsonString(map->grid().digest()) << "\n}\n";
  } else {
    std::cout << absl::StrFormat("wrote %s and %s (%d x %d cells, digest %s)\n", *out, image, map->grid().width(),
                                 map->grid().height(), map->grid().digest());
  }
  return absl::OkStatus();
}

// --- field ----------------------------------------------------------------------

absl::Status RunField(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  auto from = flags.Point("from");
  if (!from.ok()) return from.status();
  if (!from->has_value()) return absl::InvalidArgumentError("--from: required (X,Y in metres)");
  auto repeat = flags.Int("repeat");
  if (!repeat.ok()) return repeat.status();
  const int64_t repeats = repeat->value_or(1);
  if (repeats < 1 || repeats > kMaxRepeat) {
    return absl::InvalidArgumentError(absl::StrCat("--repeat: must be 1 .. ", kMaxRepeat));
  }
  const OccupancyGrid& grid = map->grid();
  const Point2 point{(*from)->x(), (*from)->y()};
  const std::optional<Cell> cell = grid.WorldToCell(point);
  if (!cell.has_value()) {
    return absl::InvalidArgumentError(absl::StrFormat("--from: (%g, %g) is outside the map", point.x, point.y));
  }
  if (grid.IsBlocked(cell->x, cell->y)) {
    return absl::InvalidArgumentError(absl::StrFormat("--from: (%g, %g) is on a blocked cell", point.x, point.y));
  }
  const CellIndex source = grid.Index(*cell);
  const bool clearance = flags.Bool("clearance");

  Progress progress("field", !flags.Bool("quiet"));
  progress.SetStage(clearance ? "obstacle distance and clearance speed" : "uniform speed");
  const Clock::time_point domain_start = Clock::now();
  std::shared_ptr<const SpeedGrid> domain;
  if (clearance) {
    auto speed = ClearanceSpeed(grid);
    if (!speed.ok()) return speed.status();
    auto with_speed = SpeedGrid::WithSpeed(grid, *speed);
    if (!with_speed.ok()) return with_speed.status();
    domain = *std::move(with_speed);
  } else {
    domain = SpeedGrid::Uniform(grid);
  }
  const double domain_ms = std::chrono::duration<double, std::milli>(Clock::now() - domain_start).count();
  std::vector<double> solve_ms;
  std::vector<float> values;
  for (int64_t k = 0; k < repeats; ++k) {
    progress.SetStage(absl::StrCat("solve ", k + 1, " of ", repeats));
    const Clock::time_point start = Clock::now();
    auto marcher = FastMarcher::Create(domain, {&source, 1});
    if (!marcher.ok()) return marcher.status();
    if (absl::Status status = marcher->Complete(); !status.ok()) return status;
    solve_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    if (k + 1 == repeats) values = marcher->FrozenValues();
  }
  progress.Stop();
  std::vector<double> sorted = solve_ms;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted.size() % 2 == 1 ? sorted[sorted.size() / 2]
                                                : (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]) / 2.0;
  int64_t reached = 0;
  double max_value = 0.0;
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    ++reached;
    max_value = std::max(max_value, static_cast<double>(v));
  }
  const Point2 centre = grid.CellCentre(*cell);

  if (flags.Has("png") || flags.Has("svg")) {
    v1::Point2 source_point;
    source_point.set_x(centre.x);
    source_point.set_y(centre.y);
    absl::Status heat = absl::OkStatus();
    if (absl::Status status = WritePictures(flags, *map,
                                            [&](Scene& scene) {
                                              heat = AddFieldHeat(scene, values, source_point);
                                              scene.title = absl::StrFormat(
                                                  "%s field from (%.2f, %.2f): %lld cells reached, max %.2f%s",
                                                  clearance ? "clearance" : "distance", centre.x, centre.y,
                                                  static_cast<long long>(reached), max_value, clearance ? "" : " m");
                                            });
        !status.ok()) {
      return status;
    }
    if (!heat.ok()) return heat;
  }

  if (flags.Bool("json")) {
    std::cout << "{\n"
              << "  \"source\": {\"x\": " << JsonNumber(centre.x) << ", \"y\": " << JsonNumber(centre.y) << "},\n"
              << "  \"requested\": {\"x\": " << JsonNumber(point.x) << ", \"y\": " << JsonNumber(point.y) << "},\n"
              << "  \"source_cell\": {\"x\": " << cell->x << ", \"y\": " << cell->y << "},\n"
              << "  \"speed\": " << JsonString(clearance ? "clearance" : "uniform") << ",\n"
              << "  \"units\": " << JsonString(clearance ? "dimensionless (metres per metre of clearance)" : "m")
              << ",\n"
              << "  \"reached_cells\": " << reached << ",\n"
              << "  \"free_cells\": " << grid.free_cells() << ",\n"
              << "  \"max_distance_m\": " << JsonNumber(max_value) << ",\n"
              << "  \"repeat\": " << repeats << ",\n"
              << "  \"solve_ms_median\": " << JsonNumber(median) << ",\n"
              << "  \"solve_ms_min\": " << JsonNumber(sorted.front()) << ",\n"
              << "  \"domain_ms\": " << JsonNumber(domain_ms) << ",\n"
              << "  \"digest\": " << JsonString(grid.digest()) << "\n"
              << "}\n";
  } else {
    std::cout << absl::StrFormat("field: %s speed from (%.2f, %.2f) m (cell %d, %d) on %s\n",
                                 clearance ? "clearance" : "uniform", centre.x, centre.y, cell->x, cell->y,
                                 map->source)
              << absl::StrFormat("reached %lld of %d free cells, max %s %.3f%s\n", static_cast<long long>(reached),
                                 grid.free_cells(), clearance ? "value" : "distance", max_value,
                                 clearance ? "" : " m")
              << absl::StrFormat("solve: median %.3f ms, min %.3f ms over %lld uncached solve%s (domain %.3f ms)\n",
                                 median, sorted.front(), static_cast<long long>(repeats), repeats == 1 ? "" : "s",
                                 domain_ms);
    PrintPictureNote(flags);
  }
  return absl::OkStatus();
}

// --- the planning commands --------------------------------------------------------

// Where requests go: a server, or (--local) the real service running in this
// process behind an in-process gRPC channel, reached through the same client
// library, so local and remote output are equal by construction.
struct Backend {
  bool local = false;
  std::optional<std::chrono::milliseconds> timeout;
  std::unique_ptr<server::PlannerServer> local_server;  // --local only; outlives the client
  std::unique_ptr<DeploymentPlannerClient> client;
  std::string where;  // for progress lines
};

// The service in-process: no port, no request limits (the caller's own
// machine), one solve at a time, its log lines off (stdout carries the JSON).
absl::StatusOr<std::unique_ptr<server::PlannerServer>> StartInProcessServer() {
  server::ConfigureLogging(/*json=*/false);
  spdlog::set_level(spdlog::level::off);
  server::ServerOptions options;
  options.listen.clear();
  options.max_concurrent_solves = 1;
  options.limits.max_cells = INT64_MAX;
  options.limits.max_goals = INT64_MAX;
  options.limits.max_robots = INT64_MAX;
  options.drain_delay = std::chrono::milliseconds(0);
  return server::PlannerServer::Start(options);
}

absl::StatusOr<Backend> BackendFromFlags(const CliFlags& flags, Progress* progress) {
  Backend backend;
  auto timeout = TimeoutFromFlags(flags);
  if (!timeout.ok()) return timeout.status();
  backend.timeout = *timeout;
  backend.local = flags.Bool("local");
  if (backend.local) {
    if (flags.Has("server") || flags.Has("tls") || flags.Has("tls-ca") || flags.Has("tls-cert") ||
        flags.Has("tls-key") || flags.Has("tls-server-name")) {
      return absl::InvalidArgumentError("--local runs in-process: --server and --tls* do not apply");
    }
    backend.where = "in process";
    if (progress != nullptr) progress->SetStage("starting the service in process");
    auto server = StartInProcessServer();
    if (!server.ok()) return server.status();
    backend.local_server = *std::move(server);
    ClientOptions options;
    options.target = "in-process";
    options.default_deadline = backend.timeout.has_value()
                                   ? *backend.timeout + std::chrono::milliseconds(kDeadlineMargin)
                                   : std::chrono::milliseconds(kDefaultDeadline);
    auto client = DeploymentPlannerClient::CreateWithChannel(backend.local_server->InProcessChannel(), options);
    if (!client.ok()) return client.status();
    backend.client = *std::move(client);
    return backend;
  }
  auto client = ClientFromFlags(flags, backend.timeout, std::chrono::milliseconds(kDefaultDeadline));
  if (!client.ok()) return client.status();
  backend.client = *std::move(client);
  backend.where = backend.client->options().target;
  return backend;
}

absl::Status RunRelayTree(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  auto bs = BaseStationFromFlags(flags, *map);
  if (!bs.ok()) return bs.status();
  auto goals = GoalsFromFlags(flags, *map, *bs);
  if (!goals.ok()) return goals.status();
  auto range = OptionalNonNegative(flags, "range-m", /*strictly_positive=*/true);
  if (!range.ok()) return range.status();
  Progress progress("relay-tree", !flags.Bool("quiet"));
  auto backend = BackendFromFlags(flags, &progress);
  if (!backend.ok()) return backend.status();

  v1::ComputeRelayTreeRequest request;
  SetMap(*map, request);
  *request.mutable_base_station() = *bs;
  for (v1::Goal& goal : *goals) *request.add_goals() = std::move(goal);
  request.set_comm_range_m(*range);
  SetTimeout(backend->timeout, request.mutable_timeout());
  progress.SetStage(backend->local ? "in process" : "waiting for " + backend->where);
  auto response = backend->client->ComputeRelayTree(request);
  progress.Stop();
  if (!response.ok()) return response.status();
  if (absl::Status status = WritePictures(flags, *map, [&](Scene& scene) { AddRelayTree(scene, response->tree()); });
      !status.ok()) {
    return status;
  }
  if (flags.Bool("json")) return PrintJson(*response);
  std::cout << Summarise(*response);
  PrintPictureNote(flags);
  return absl::OkStatus();
}

absl::Status RunOrder(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  const std::optional<std::string> tree_path = flags.String("tree");
  if (!tree_path.has_value()) return absl::InvalidArgumentError("--tree: required (the JSON of relay-tree --json)");
  auto tree = ReadTreeJson(*tree_path);
  if (!tree.ok()) return tree.status();
  auto robots = RobotsFromFlags(flags, tree->base_station());
  if (!robots.ok()) return robots.status();
  auto strategy = StrategyFromFlags(flags, /*allow_auto=*/false);
  if (!strategy.ok()) return strategy.status();
  Progress progress("order", !flags.Bool("quiet"));
  auto backend = BackendFromFlags(flags, &progress);
  if (!backend.ok()) return backend.status();

  v1::OrderClustersRequest request;
  SetMap(*map, request);
  *request.mutable_tree() = *std::move(tree);
  for (v1::Robot& robot : *robots) *request.add_robots() = std::move(robot);
  request.set_strategy(*strategy);
  SetTimeout(backend->timeout, request.mutable_timeout());
  progress.SetStage(backend->local ? "in process" : "waiting for " + backend->where);
  auto response = backend->client->OrderClusters(request);
  progress.Stop();
  if (!response.ok()) return response.status();
  if (flags.Bool("json")) return PrintJson(*response);
  std::cout << Summarise(*response);
  return absl::OkStatus();
}

absl::Status RunAllocate(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  const std::optional<std::string> tree_path = flags.String("tree");
  if (!tree_path.has_value()) return absl::InvalidArgumentError("--tree: required (the JSON of relay-tree --json)");
  const std::optional<std::string> order_path = flags.String("order");
  if (!order_path.has_value()) return absl::InvalidArgumentError("--order: required (the JSON of order --json)");
  auto tree = ReadTreeJson(*tree_path);
  if (!tree.ok()) return tree.status();
  auto order = ReadOrderJson(*order_path);
  if (!order.ok()) return order.status();
  auto robots = RobotsFromFlags(flags, tree->base_station());
  if (!robots.ok()) return robots.status();
  auto speed = OptionalNonNegative(flags, "speed-mps", /*strictly_positive=*/true);
  if (!speed.ok()) return speed.status();
  auto service = OptionalNonNegative(flags, "service-time-s", /*strictly_positive=*/false);
  if (!service.ok()) return service.status();
  auto execution = ExecutionFromFlags(flags);
  if (!execution.ok()) return execution.status();
  Progress progress("allocate", !flags.Bool("quiet"));
  auto backend = BackendFromFlags(flags, &progress);
  if (!backend.ok()) return backend.status();

  v1::AllocateRequest request;
  SetMap(*map, request);
  *request.mutable_tree() = *tree;
  *request.mutable_order() = *std::move(order);
  for (v1::Robot& robot : *robots) *request.add_robots() = std::move(robot);
  request.set_speed_mps(*speed);
  request.set_service_time_s(*service);
  request.set_execution(*execution);
  SetTimeout(backend->timeout, request.mutable_timeout());
  progress.SetStage(backend->local ? "in process" : "waiting for " + backend->where);
  auto response = backend->client->Allocate(request);
  progress.Stop();
  if (!response.ok()) return response.status();
  if (absl::Status status =
          WritePictures(flags, *map, [&](Scene& scene) { AddPlan(scene, response->plan(), &*tree); });
      !status.ok()) {
    return status;
  }
  if (absl::Status status = WriteViewer(flags, *map, *tree, response->plan()); !status.ok()) return status;
  if (flags.Bool("json")) return PrintJson(*response);
  std::cout << Summarise(*response, tree->goals_size());
  PrintPictureNote(flags);
  return absl::OkStatus();
}

absl::Status RunPlan(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  auto bs = BaseStationFromFlags(flags, *map);
  if (!bs.ok()) return bs.status();
  auto goals = GoalsFromFlags(flags, *map, *bs);
  if (!goals.ok()) return goals.status();
  auto robots = RobotsFromFlags(flags, *bs);
  if (!robots.ok()) return robots.status();
  auto strategy = StrategyFromFlags(flags, /*allow_auto=*/true);
  if (!strategy.ok()) return strategy.status();
  auto range = OptionalNonNegative(flags, "range-m", /*strictly_positive=*/true);
  if (!range.ok()) return range.status();
  auto speed = OptionalNonNegative(flags, "speed-mps", /*strictly_positive=*/true);
  if (!speed.ok()) return speed.status();
  auto service = OptionalNonNegative(flags, "service-time-s", /*strictly_positive=*/false);
  if (!service.ok()) return service.status();
  auto execution = ExecutionFromFlags(flags);
  if (!execution.ok()) return execution.status();
  Progress progress("plan", !flags.Bool("quiet"));
  auto backend = BackendFromFlags(flags, &progress);
  if (!backend.ok()) return backend.status();

  v1::PlanDeploymentRequest request;
  SetMap(*map, request);
  *request.mutable_base_station() = *bs;
  for (v1::Goal& goal : *goals) *request.add_goals() = std::move(goal);
  for (v1::Robot& robot : *robots) *request.add_robots() = std::move(robot);
  request.set_strategy(*strategy);
  request.set_comm_range_m(*range);
  request.set_speed_mps(*speed);
  request.set_service_time_s(*service);
  request.set_execution(*execution);
  const std::optional<std::string> vda5050_out = flags.String("vda5050-out");
  if (vda5050_out.has_value()) {
    request.mutable_vda5050()->set_include_orders(true);
    request.mutable_vda5050()->set_map_id(flags.String("vda5050-map-id").value_or(""));
  }
  SetTimeout(backend->timeout, request.mutable_timeout());
  progress.SetStage(backend->local ? "in process" : "waiting for " + backend->where);
  auto response = backend->client->PlanDeployment(request);
  progress.Stop();
  if (!response.ok()) return response.status();
  if (absl::Status status = WritePictures(flags, *map,
                                          [&](Scene& scene) { AddPlan(scene, response->plan(), &response->tree()); });
      !status.ok()) {
    return status;
  }
  if (absl::Status status = WriteViewer(flags, *map, response->tree(), response->plan()); !status.ok()) {
    return status;
  }
  if (vda5050_out.has_value()) {
    if (absl::Status status = client::WriteVda5050Orders(*vda5050_out, *response); !status.ok()) return status;
  }
  if (flags.Bool("json")) return PrintJson(*response);
  std::cout << Summarise(*response);
  PrintPictureNote(flags);
  return absl::OkStatus();
}

// Local only: runs the plan's task graph under random delays (core/mission/
// delay_simulator.h) and compares it with executing the time stamps.
absl::Status RunSimulate(const CliFlags& flags) {
  auto map = LoadMapFromFlags(flags);
  if (!map.ok()) return map.status();
  const std::optional<std::string> plan_path = flags.String("plan");
  if (!plan_path.has_value()) return absl::InvalidArgumentError("--plan: required (relayctl plan --json output)");
  auto response = ReadPlanJson(*plan_path);
  if (!response.ok()) return response.status();
  auto delay = flags.Double("delay");
  if (!delay.ok()) return delay.status();
  auto seed = flags.Int("seed");
  if (!seed.ok()) return seed.status();
  if (seed->value_or(1) < 0) return absl::InvalidArgumentError("--seed: must be >= 0");
  auto speed = OptionalNonNegative(flags, "speed-mps", /*strictly_positive=*/true);
  if (!speed.ok()) return speed.status();
  auto service = OptionalNonNegative(flags, "service-time-s", /*strictly_positive=*/false);
  if (!service.ok()) return service.status();
  auto stop_robot = flags.Int("stop-robot");
  if (!stop_robot.ok()) return stop_robot.status();
  auto stop_at = OptionalNonNegative(flags, "stop-at-s", /*strictly_positive=*/false);
  if (!stop_at.ok()) return stop_at.status();
  auto stop_for = OptionalNonNegative(flags, "stop-for-s", /*strictly_positive=*/false);
  if (!stop_for.ok()) return stop_for.status();

  auto tree = api::FromProto(response->tree());
  if (!tree.ok()) return absl::InvalidArgumentError(absl::StrCat("--plan: its tree: ", tree.status().message()));
  auto plan = api::FromProto(response->plan());
  if (!plan.ok()) return absl::InvalidArgumentError(absl::StrCat("--plan: ", plan.status().message()));
  if (plan->map_digest != map->grid().digest()) {
    return absl::InvalidArgumentError("--plan: it was made for another map than the map flags give");
  }
  std::vector<Robot> robots;
  for (const RobotPlan& robot : plan->robots) robots.push_back(Robot{robot.id, robot.start});
  MissionOptions mission;
  if (*speed > 0.0) mission.speed_mps = *speed;
  mission.service_time_s = *service;
  mission.execution = plan->execution;
  DelayOptions options;
  options.delay = delay->value_or(0.5);
  options.seed = static_cast<uint64_t>(seed->value_or(1));
  if (stop_robot->has_value()) {
    options.stop_robot = static_cast<int>(**stop_robot);
    options.stop_at_s = *stop_at;
    options.stop_for_s = *stop_for;
  }
  auto model = LineOfSightModel::Create(tree->range_m);
  if (!model.ok()) return model.status();
  // The plan as given must be valid before it is delayed.
  if (absl::Status valid = ValidatePlan(map->grid(), *model, *tree, robots, mission, *plan); !valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--plan: the plan fails validation: ", valid.message()));
  }
  auto outcome = SimulateDelays(map->grid(), *model, *tree, robots, mission, *plan, options);
  if (!outcome.ok()) return outcome.status();
  const std::string verdict = outcome->graph_validation.ok() ? "valid" : std::string(outcome->graph_validation.message());
  if (flags.Bool("json")) {
    std::cout << absl::StrFormat(
        "{\n  \"delay\": %.17g,\n  \"seed\": %d,\n  \"services\": %d,\n  \"nominal_mission_s\": %.17g,\n"
        "  \"graph_mission_s\": %.17g,\n  \"graph_broken_services\": %d,\n  \"graph_validation\": %s,\n"
        "  \"timestamp_mission_s\": %.17g,\n  \"timestamp_broken_services\": %d\n}\n",
        options.delay, static_cast<int64_t>(options.seed), outcome->services, outcome->nominal_mission_s,
        outcome->graph_mission_s, outcome->broken_by_graph, JsonString(verdict), outcome->timestamp_mission_s,
        outcome->broken_by_timestamps);
  } else {
    std::cout << absl::StrFormat(
        "simulate: %s plan, %d services, delay %.2f, seed %d\n"
        "  by the task graph: mission %.1f s (nominal %.1f s), %d services without their chain; timeline %s\n"
        "  by the time stamps: mission %.1f s, %d services without their chain\n",
        ExecutionModeName(plan->execution), outcome->services, options.delay, static_cast<int64_t>(options.seed),
        outcome->graph_mission_s, outcome->nominal_mission_s, outcome->broken_by_graph, verdict,
        outcome->timestamp_mission_s, outcome->broken_by_timestamps);
  }
  if (!outcome->graph_validation.ok() || outcome->broken_by_graph > 0) {
    return absl::InternalError("the task graph lost a chain under delays (a bug)");
  }
  return absl::OkStatus();
}

// Returns NotFound-free statuses: SERVING is OK, NOT_SERVING is Unavailable.
absl::Status RunHealth(const CliFlags& flags) {
  auto timeout = TimeoutFromFlags(flags);
  if (!timeout.ok()) return timeout.status();
  auto client = ClientFromFlags(flags, std::nullopt,
                                timeout->value_or(std::chrono::milliseconds(kHealthDeadline)));
  if (!client.ok()) return client.status();
  const std::string service = flags.String("service").value_or("");
  auto status = (*client)->CheckHealth(service);
  if (!status.ok()) return status.status();
  const std::string target = (*client)->options().target;
  if (flags.Bool("json")) {
    std::cout << "{\n  \"server\": " << JsonString(target) << ",\n  \"service\": " << JsonString(service)
              << ",\n  \"status\": " << JsonString(ServingStatusName(*status)) << "\n}\n";
  } else {
    std::cout << target << (service.empty() ? "" : " " + service) << ": " << ServingStatusName(*status) << "\n";
  }
  if (*status != ServingStatus::kServing) {
    return absl::UnavailableError(absl::StrCat(target, " is ", ServingStatusName(*status)));
  }
  return absl::OkStatus();
}

std::vector<Command> Commands() {
  return {
      {"map info", Union({kMapFlags}, {}),
       "relayctl map info (--map FILE [--resolution M] | --default-map) [--unknown-is-free] [--json]\n"
       "  size, resolution, origin, free/blocked/unknown cell counts and the digest of a map (local only)\n",
       RunMapInfo},
      {"map export", Union({kMapFlags}, {"out"}),
       "relayctl map export (--default-map | --map FILE) --out FILE.yaml [--json]\n"
       "  writes the map as a ROS map_server map: FILE.yaml and FILE.pgm beside it (local only)\n",
       RunMapExport},
      {"field", Union({kMapFlags}, {"from", "clearance", "repeat", "png", "svg"}),
       "relayctl field (map flags) --from X,Y [--clearance] [--repeat K] [--png FILE] [--svg FILE] [--json]\n"
       "  one Fast Marching field from X,Y (metres); --clearance: speed = distance to obstacles (the\n"
       "  Voronoi-path field); --repeat K: median time of K uncached solves; --png: heat map (local only)\n",
       RunField},
      {"relay-tree", Union({kMapFlags, kRemoteFlags, kGoalFlags}, {"bs", "range-m", "svg", "png"}),
       "relayctl relay-tree (map flags) --bs X,Y|centre|extreme (--goals FILE.csv | --random-goals N [--seed S])\n"
       "  [--range-m R] [--json] [--svg FILE] [--png FILE] [--local | --server HOST:PORT] [--timeout-s T]\n"
       "  clusters, x_mc and relay chains (paper Sect. 4)\n",
       RunRelayTree},
      {"order", Union({kMapFlags, kRemoteFlags, kRobotFlags}, {"tree", "strategy"}),
       "relayctl order (map flags) --tree TREE.json (--robots N | --robots-at FILE.csv)\n"
       "  --strategy S1..S8|C1..C9 [--json] [--local | --server HOST:PORT] [--timeout-s T]\n"
       "  the cluster visit order (paper Sect. 5.2); TREE.json is relay-tree --json output\n",
       RunOrder},
      {"allocate",
       Union({kMapFlags, kRemoteFlags, kRobotFlags},
             {"tree", "order", "speed-mps", "service-time-s", "execution", "svg", "png", "html"}),
       "relayctl allocate (map flags) --tree TREE.json --order ORDER.json (--robots N | --robots-at FILE.csv)\n"
       "  [--speed-mps V] [--service-time-s T] [--execution pipelined|paper] [--json] [--svg FILE] [--png FILE]\n"
       "  [--html FILE] [--local | --server HOST:PORT]\n"
       "  assigns robots and executes the order into a time-stamped plan (paper Sect. 5.1)\n",
       RunAllocate},
      {"plan",
       Union({kMapFlags, kRemoteFlags, kGoalFlags, kRobotFlags},
             {"bs", "strategy", "range-m", "speed-mps", "service-time-s", "execution", "svg", "png", "html",
              "vda5050-out", "vda5050-map-id"}),
       "relayctl plan (map flags) --bs ... (goals) (robots) [--strategy S1..S8|C1..C9|auto] [--range-m R]\n"
       "  [--speed-mps V] [--service-time-s T] [--execution pipelined|paper] [--json] [--svg FILE] [--png FILE]\n"
       "  [--html FILE] [--vda5050-out DIR [--vda5050-map-id ID]] [--local | --server HOST:PORT]\n"
       "  the whole pipeline (Algorithm 1) in one call; the default strategy is auto, the default execution\n"
       "  pipelined (auto then tries every strategy in both modes; paper: only in the paper's mode)\n",
       RunPlan},
      {"simulate", Union({kMapFlags}, {"plan", "delay", "seed", "speed-mps", "service-time-s", "stop-robot",
                                       "stop-at-s", "stop-for-s"}),
       "relayctl simulate (map flags) --plan PLAN.json [--delay D] [--seed K] [--speed-mps V] [--service-time-s T]\n"
       "  [--stop-robot I --stop-at-s T --stop-for-s S] [--json]\n"
       "  executes the plan's task graph with each GO stretched by a random factor in [1, 1 + D] (default 0.5;\n"
       "  robot I stops for S s at T s) and counts services without their chain, against executing the time\n"
       "  stamps; PLAN.json is plan --json output; speed and service time must be the plan's (local only)\n",
       RunSimulate},
      {"health", Union({}, {"server", "service", "timeout-s", "tls", "tls-ca", "tls-cert", "tls-key", "tls-server-name"}),
       "relayctl health [--server HOST:PORT] [--service NAME] [--timeout-s T] [--json]\n"
       "  grpc.health.v1 Check; exit 0 when SERVING, 1 otherwise\n",
       RunHealth},
      {"eval", EvalCommandFlags(), EvalCommandHelp(), RunEvalCommand},
  };
}

int Main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << kUsage;
    return kExitBadInput;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return kExitOk;
  }
  std::string name = args[0];
  size_t consumed = 1;
  if (name == "map") {
    if (args.size() < 2 || args[1].rfind("--", 0) == 0) {
      if (args.size() >= 2 && args[1] == "--help") {
        std::cout << "relayctl map info | relayctl map export (see --help of each)\n";
        return kExitOk;
      }
      std::cerr << "relayctl map: expected a subcommand: info or export\n";
      return kExitBadInput;
    }
    name += " " + args[1];
    consumed = 2;
  }
  const std::vector<Command> commands = Commands();
  const auto command = std::find_if(commands.begin(), commands.end(), [&](const Command& c) { return c.name == name; });
  if (command == commands.end()) {
    std::cerr << "relayctl: unknown command '" << name << "' (relayctl --help lists the commands)\n";
    return kExitBadInput;
  }
  const std::vector<std::string> rest(args.begin() + static_cast<std::ptrdiff_t>(consumed), args.end());
  if (std::find(rest.begin(), rest.end(), "--help") != rest.end() ||
      std::find(rest.begin(), rest.end(), "-h") != rest.end()) {
    std::cout << command->help;
    return kExitOk;
  }
  auto flags = CliFlags::Parse(rest, command->flags, kBooleanFlags, "relayctl " + name);
  absl::Status status = flags.ok() ? command->run(*flags) : flags.status();
  std::cout.flush();
  if (status.ok()) return kExitOk;
  std::cerr << "relayctl " << name << ": " << DescribeStatus(status) << "\n";
  return IsBadInput(status) ? kExitBadInput : kExitFailure;
}

}  // namespace
}  // namespace relayplan::client

int main(int argc, char** argv) {
  relayplan::KeepFreedMemoryForReuse();
  return relayplan::client::Main(argc, argv);
}
