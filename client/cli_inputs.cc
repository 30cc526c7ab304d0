#include "client/cli_inputs.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/grid/map_loader.h"
#include "core/grid/scenarios.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/json.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;

constexpr int64_t kMaxCliPoints = 1'000'000;

std::string Lower(std::string text) {
  absl::AsciiStrToLower(&text);
  return text;
}

}  // namespace

absl::StatusOr<std::string> ReadFileText(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) return absl::InvalidArgumentError(absl::StrCat(path, ": no such file"));
  if (std::filesystem::is_directory(path, error)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": is a directory, not a file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(path, ": cannot read"));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

absl::StatusOr<LoadedMap> LoadMapFromFlags(const CliFlags& flags) {
  const bool has_file = flags.Has("map");
  const bool has_default = flags.Bool("default-map");
  if (has_file == has_default) {
    return absl::InvalidArgumentError(has_file ? "give either --map FILE or --default-map, not both"
                                               : "a map is needed: --map FILE (.yaml, .map) or --default-map");
  }
  auto resolution = flags.Double("resolution");
  if (!resolution.ok()) return resolution.status();
  LoadedMap loaded;
  loaded.unknown_is_free = flags.Bool("unknown-is-free");
  OccupancyMessage message;
  if (has_default) {
    if (resolution->has_value()) return absl::InvalidArgumentError("--resolution: not used with --default-map");
    loaded.is_default = true;
    loaded.source = "default map";
    message = DefaultMap().message();
  } else {
    loaded.source = *flags.String("map");
    const std::string lower = Lower(loaded.source);
    const bool takes_resolution =
        absl::EndsWith(lower, ".map") || absl::EndsWith(lower, ".pgm") || absl::EndsWith(lower, ".png");
    MapLoadOptions options;
    if (resolution->has_value()) {
      if (!takes_resolution) {
        return absl::InvalidArgumentError("--resolution: only for .map and bare image files (a .yaml has its own)");
      }
      if (**resolution <= 0.0) return absl::InvalidArgumentError("--resolution: must be > 0 metres per cell");
      options.resolution_m = **resolution;
    }
    std::error_code error;
    if (!std::filesystem::exists(loaded.source, error)) {
      return absl::InvalidArgumentError(absl::StrCat("--map: ", loaded.source, ": no such file"));
    }
    auto file = LoadMapFile(loaded.source, options);
    if (!file.ok()) return absl::InvalidArgumentError(absl::StrCat("--map: ", file.status().message()));
    message = *std::move(file);
  }
  *loaded.map_ref.mutable_grid() = api::ToProto(message);
  loaded.map_ref.set_unknown_is_free(loaded.unknown_is_free);
  auto grid = OccupancyGrid::Create(std::move(message),
                                    loaded.unknown_is_free ? BlockingRule::kUnknownIsFree : BlockingRule::kUnknownIsBlocked);
  if (!grid.ok()) return absl::InvalidArgumentError(absl::StrCat(loaded.source, ": ", grid.status().message()));
  loaded.planning_grid = *std::move(grid);
  return loaded;
}

absl::StatusOr<v1::Point2> BaseStationFromFlags(const CliFlags& flags, const LoadedMap& map) {
  const std::optional<std::string> text = flags.String("bs");
  if (!text.has_value()) return absl::InvalidArgumentError("--bs: required (X,Y in metres, or centre|extreme)");
  const std::string lower = Lower(*text);
  if (lower == "centre" || lower == "center" || lower == "extreme") {
    if (!map.is_default) {
      return absl::InvalidArgumentError(absl::StrCat("--bs ", *text, ": named base stations exist only on --default-map"));
    }
    auto bs = DefaultBaseStation(lower == "center" ? "centre" : lower);
    if (!bs.ok()) return absl::InvalidArgumentError(absl::StrCat("--bs: ", bs.status().message()));
    return api::ToProto(*bs);
  }
  if (text->find(',') == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat("--bs: expected X,Y in metres or centre|extreme, got '", *text, "'"));
  }
  return ParsePoint(*text, "--bs");
}

absl::StatusOr<std::vector<CsvPoint>> ReadPointsCsv(const std::string& path) {
  auto text = ReadFileText(path);
  if (!text.ok()) return text.status();
  std::vector<CsvPoint> points;
  bool header_seen = false;
  int line_number = 0;
  for (absl::string_view raw : absl::StrSplit(*text, '\n')) {
    ++line_number;
    const absl::string_view line = absl::StripAsciiWhitespace(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string> fields =
        absl::StrSplit(line, ',');
    if (!header_seen) {
      header_seen = true;
      if (fields.size() != 3 || Lower(std::string(absl::StripAsciiWhitespace(fields[0]))) != "id" ||
          Lower(std::string(absl::StripAsciiWhitespace(fields[1]))) != "x" ||
          Lower(std::string(absl::StripAsciiWhitespace(fields[2]))) != "y") {
        return absl::InvalidArgumentError(
            absl::StrCat(path, ":", line_number, ": expected the header line id,x,y"));
      }
      continue;
    }
    double x = 0.0;
    double y = 0.0;
    if (fields.size() != 3 || !absl::SimpleAtod(absl::StripAsciiWhitespace(fields[1]), &x) ||
        !absl::SimpleAtod(absl::StripAsciiWhitespace(fields[2]), &y) || !std::isfinite(x) || !std::isfinite(y)) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ":", line_number, ": expected id,x,y with x and y finite metres"));
    }
    if (static_cast<int64_t>(points.size()) >= kMaxCliPoints) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": more than ", kMaxCliPoints, " rows"));
    }
    CsvPoint point;
    point.id = std::string(absl::StripAsciiWhitespace(fields[0]));
    point.position.set_x(x);
    point.position.set_y(y);
    points.push_back(std::move(point));
  }
  if (!header_seen) return absl::InvalidArgumentError(absl::StrCat(path, ": empty (expected the header id,x,y)"));
  if (points.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no rows after the header"));
  return points;
}

absl::StatusOr<std::vector<v1::Goal>> GoalsFromFlags(const CliFlags& flags, const LoadedMap& map,
                                                     const v1::Point2& bs) {
  const bool from_file = flags.Has("goals");
  const bool random = flags.Has("random-goals");
  if (from_file == random) {
    return absl::InvalidArgumentError(from_file ? "give either --goals FILE.csv or --random-goals N, not both"
                                                : "goals are needed: --goals FILE.csv or --random-goals N [--seed S]");
  }
  std::vector<v1::Goal> goals;
  if (from_file) {
    if (flags.Has("seed")) return absl::InvalidArgumentError("--seed: only with --random-goals");
    auto points = ReadPointsCsv(*flags.String("goals"));
    if (!points.ok()) return absl::InvalidArgumentError(absl::StrCat("--goals: ", points.status().message()));
    for (CsvPoint& point : *points) {
      v1::Goal goal;
      goal.set_id(std::move(point.id));
      *goal.mutable_position() = point.position;
      goals.push_back(std::move(goal));
    }
    return goals;
  }
  auto count = flags.Int("random-goals");
  if (!count.ok()) return count.status();
  if (**count < 1 || **count > kMaxCliPoints) {
    return absl::InvalidArgumentError(absl::StrCat("--random-goals: must be 1 .. ", kMaxCliPoints));
  }
  auto seed = flags.Int("seed");
  if (!seed.ok()) return seed.status();
  if (seed->has_value() && **seed < 0) return absl::InvalidArgumentError("--seed: must be >= 0");
  const Point2 base{bs.x(), bs.y()};
  const std::optional<Cell> cell = map.grid().WorldToCell(base);
  if (!cell.has_value() || map.grid().IsBlocked(cell->x, cell->y)) {
    return absl::InvalidArgumentError(
        "--bs: random goals are drawn around the BS, which must lie on a free cell of the map");
  }
  const std::vector<Point2> positions = RandomReachableGoals(map.grid(), base, static_cast<int>(**count),
                                                             static_cast<uint64_t>(seed->value_or(1)));
  for (size_t i = 0; i < positions.size(); ++i) {
    v1::Goal goal;
    goal.set_id(absl::StrCat("g", i));
    *goal.mutable_position() = api::ToProto(positions[i]);
    goals.push_back(std::move(goal));
  }
  return goals;
}

absl::StatusOr<std::vector<v1::Robot>> RobotsFromFlags(const CliFlags& flags, const v1::Point2& bs) {
  const bool at_bs = flags.Has("robots");
  const bool from_file = flags.Has("robots-at");
  if (at_bs == from_file) {
    return absl::InvalidArgumentError(at_bs ? "give either --robots N or --robots-at FILE.csv, not both"
                                            : "robots are needed: --robots N (at the BS) or --robots-at FILE.csv");
  }
  std::vector<v1::Robot> robots;
  if (from_file) {
    auto points = ReadPointsCsv(*flags.String("robots-at"));
    if (!points.ok()) return absl::InvalidArgumentError(absl::StrCat("--robots-at: ", points.status().message()));
    for (CsvPoint& point : *points) {
      v1::Robot robot;
      robot.set_id(std::move(point.id));
      *robot.mutable_start_position() = point.position;
      robots.push_back(std::move(robot));
    }
    return robots;
  }
  auto count = flags.Int("robots");
  if (!count.ok()) return count.status();
  if (**count < 1 || **count > kMaxCliPoints) {
    return absl::InvalidArgumentError(absl::StrCat("--robots: must be 1 .. ", kMaxCliPoints));
  }
  for (int64_t i = 0; i < **count; ++i) {
    v1::Robot robot;
    robot.set_id(absl::StrCat("r", i));
    *robot.mutable_start_position() = bs;
    robots.push_back(std::move(robot));
  }
  return robots;
}

namespace {

template <typename Container, typename Message, typename Extract>
void TryParseInto(const std::string& text, const Extract& extract, std::optional<Message>& found) {
  if (found.has_value()) return;
  Container container;
  if (api::FromJson(text, container).ok()) found = extract(container);
}

// Parses `path` as the first of `Containers` that accepts it and holds the
// wanted message.
template <typename Message, typename Extract, typename... Containers>
absl::StatusOr<Message> ReadMessageJson(const std::string& path, const std::string& flag, const std::string& what,
                                        Extract extract) {
  auto text = ReadFileText(path);
  if (!text.ok()) return absl::InvalidArgumentError(absl::StrCat(flag, ": ", text.status().message()));
  std::optional<Message> found;
  (TryParseInto<Containers>(*text, extract, found), ...);
  if (found.has_value() && found->ByteSizeLong() > 0) return *found;
  Message bare;
  const absl::Status status = api::FromJson(*text, bare);
  if (!status.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": ", path, " is not ", what, " JSON: ", status.message()));
  }
  return bare;
}

}  // namespace

absl::StatusOr<v1::RelayTree> ReadTreeJson(const std::string& path) {
  struct Extract {
    v1::RelayTree operator()(const v1::ComputeRelayTreeResponse& r) const { return r.tree(); }
    v1::RelayTree operator()(const v1::PlanDeploymentResponse& r) const { return r.tree(); }
  };
  return ReadMessageJson<v1::RelayTree, Extract, v1::ComputeRelayTreeResponse, v1::PlanDeploymentResponse>(
      path, "--tree", "a relay tree (relay-tree --json)", Extract{});
}

absl::StatusOr<v1::ClusterOrder> ReadOrderJson(const std::string& path) {
  struct Extract {
    v1::ClusterOrder operator()(const v1::OrderClustersResponse& r) const { return r.order(); }
    v1::ClusterOrder operator()(const v1::PlanDeploymentResponse& r) const { return r.order(); }
  };
  return ReadMessageJson<v1::ClusterOrder, Extract, v1::OrderClustersResponse, v1::PlanDeploymentResponse>(
      path, "--order", "a cluster order (order --json)", Extract{});
}

absl::StatusOr<v1::PlanDeploymentResponse> ReadPlanJson(const std::string& path) {
  auto text = ReadFileText(path);
  if (!text.ok()) return absl::InvalidArgumentError(absl::StrCat("--plan: ", text.status().message()));
  v1::PlanDeploymentResponse response;
  const absl::Status status = api::FromJson(*text, response);
  if (!status.ok() || !response.has_plan() || !response.has_tree()) {
    return absl::InvalidArgumentError(absl::StrCat("--plan: ", path, " is not a plan (plan --json) JSON",
                                                   status.ok() ? std::string(": it has no plan or tree")
                                                               : absl::StrCat(": ", status.message())));
  }
  return response;
}

}  // namespace relayplan::client
