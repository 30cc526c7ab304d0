#include "client/eval_runner.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "core/comm/line_of_sight_model.h"
#include "core/grid/occupancy_grid.h"
#include "tests/testing/paths.h"
#include "tests/testing/sanitizers.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::eval {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

using Row = std::map<std::string, std::string>;

std::string TempPath(const std::string& name) {
  // One folder per process: worktrees of one machine run this test at once.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / absl::StrCat("relayplan_eval_runner_test_", getpid());
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::filesystem::remove(path);
  return path.string();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::vector<Row> ReadRows(const std::string& path) {
  std::vector<Row> rows;
  const std::string text = ReadText(path);
  std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return rows;
  EXPECT_EQ(lines[0], CsvHeader());
  for (size_t i = 1; i < lines.size(); ++i) {
    auto fields = SplitCsvLine(lines[i]);
    EXPECT_TRUE(fields.ok()) << lines[i];
    if (!fields.ok()) continue;
    EXPECT_EQ(fields->size(), CsvColumns().size()) << lines[i];
    Row row;
    for (size_t c = 0; c < fields->size() && c < CsvColumns().size(); ++c) row[CsvColumns()[c]] = (*fields)[c];
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string InstanceKey(const Row& row) {
  return absl::StrJoin({row.at("map"), row.at("bs"), row.at("robots"), row.at("goals"), row.at("seed"),
                        row.at("execution")},
                       "/");
}

// The tiny grid: the embedded map, both BS, 2 team sizes, 2 goal counts,
// 2 seeds, every strategy and AUTO.
// Under ThreadSanitizer one seed and 12 goals (the same paths, a quarter of
// the rows) and a tour
// budget the solvers never reach: at TSan's speed the 1 s cap cut AUTO's
// tours short (AUTO 2533 s vs S4's 2439 s), so only the effort limits may
// decide, as they do in a normal build.
EvalConfig TinyGrid() {
  EvalConfig config = PaperGrid();
  // Ladder sizes: AUTO with 10 robots also plans the first 5 (pipeline.h),
  // so the larger team is never worse where both serve the same goals.
  config.robots = {5, 10};
  config.goals = {12, 25};
  config.seeds = {1, 2};
  if (relayplan::testing::kUnderTsan) {
    config.seeds = {1};
    config.goals = {12};
    config.tour_budget = std::chrono::seconds(60);
  }
  return config;
}

TEST(EvalCsvTest, HeaderNamesTheKeyFirstAndEveryColumnTheHeaderDocuments) {
  EXPECT_EQ(CsvHeader(),
            "map,bs,robots,goals,seed,strategy,execution,bs_x,bs_y,chosen,status,mission_time_s,lower_bound_s,"
            "goals_served,goals_served_pct,unserved_team_too_small,clusters,tree_relays,max_cluster_relays,"
            "goals_at_bs,hop_bound_served,served_goal_hops_mean,served_goal_robots_mean,relay_posts_filled,total_distance_m,valid,relay_tree_ms,cluster_costs_ms,execute_ms,validate_ms,"
            "total_ms,stages,error");
  EXPECT_EQ(kKeyColumns, 7);
  EXPECT_EQ(CsvColumns()[kKeyColumns - 1], "execution");
  // Files written before the column was renamed (tests/eval/results/*.csv).
  EXPECT_EQ(LegacyCsvHeader(),
            "map,bs,robots,goals,seed,strategy,execution,bs_x,bs_y,chosen,status,mission_time_s,lower_bound_s,"
            "goals_served,goals_served_pct,unserved_team_too_small,clusters,tree_relays,max_cluster_relays,"
            "goals_at_bs,hop_bound_served,served_goal_hops_mean,served_goal_robots_mean,relays_used,total_distance_m,valid,relay_tree_ms,cluster_costs_ms,execute_ms,validate_ms,"
            "total_ms,stages,error");
}

TEST(EvalCsvTest, SplitsQuotedFields) {
  ASSERT_OK_AND_ASSIGN(const std::vector<std::string> fields, SplitCsvLine("a,\"b,c\",\"say \"\"hi\"\"\",,e\r"));
  EXPECT_THAT(fields, ElementsAre("a", "b,c", "say \"hi\"", "", "e"));
  EXPECT_THAT(SplitCsvLine("a,\"b"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unterminated")));
}

TEST(EvalConfigTest, ReadsYamlAndJson) {
  ASSERT_OK_AND_ASSIGN(const EvalConfig yaml, ParseConfigYaml(R"(
maps:
  - {file: default, base_stations: [centre]}
  - {name: room, file: some/room.map, resolution: 0.25}
robots: [5, 10]
goals: [100]
seeds: {first: 3, count: 2}
strategies: [S1, c9, AUTO]
executions: [paper]
range_m: 8
tour_budget_ms: 200
hop_bound: false
threads: 1
)"));
  ASSERT_EQ(yaml.maps.size(), 2u);
  EXPECT_EQ(yaml.maps[0].name, "office");
  EXPECT_THAT(yaml.maps[0].base_stations, ElementsAre("centre"));
  EXPECT_EQ(yaml.maps[1].name, "room");
  EXPECT_DOUBLE_EQ(yaml.maps[1].resolution_m, 0.25);
  EXPECT_THAT(yaml.robots, ElementsAre(5, 10));
  EXPECT_THAT(yaml.seeds, ElementsAre(3u, 4u));
  ASSERT_EQ(yaml.strategies.size(), 3u);
  EXPECT_EQ(EvalStrategyName(yaml.strategies[0]), "S1");
  EXPECT_EQ(EvalStrategyName(yaml.strategies[1]), "C9");
  EXPECT_EQ(EvalStrategyName(yaml.strategies[2]), "AUTO");
  EXPECT_DOUBLE_EQ(yaml.range_m, 8.0);
  EXPECT_EQ(yaml.tour_budget, std::chrono::milliseconds(200));
  EXPECT_EQ(yaml.threads, 1);
  EXPECT_FALSE(yaml.hop_bound);

  ASSERT_OK_AND_ASSIGN(const EvalConfig json,
                       ParseConfigYaml(R"({"maps": [{"file": "default"}], "goals": [50], "seeds": [7]})"));
  EXPECT_EQ(json.maps[0].name, "office");
  EXPECT_THAT(json.goals, ElementsAre(50));
  EXPECT_THAT(json.seeds, ElementsAre(7u));
  EXPECT_THAT(json.robots, ElementsAre(5, 10, 20, 50));
  EXPECT_TRUE(json.hop_bound);
}

TEST(EvalConfigTest, RefusesBadFieldsNamingThem) {
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default}]\nrobot: [5]\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robot: unknown key")));
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default}]\nrobots: [5, 0]\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots[1]: must be in 1..")));
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default}]\nrobots: [5, ten]\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("robots[1]: cannot read 'ten'")));
  EXPECT_THAT(ParseConfigYaml("robots: [5]\n"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("maps:")));
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default}]\nstrategies: [S1, X4]\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("strategies[1]: unknown strategy 'X4'")));
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default}]\nexecutions: [fast]\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("executions[0]: unknown execution mode")));
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default, colour: red}]\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("maps[0].colour: unknown key")));
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default}, {file: default}]\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("maps[1].name: 'office' is used twice")));
  EXPECT_THAT(ParseConfigYaml("maps: [{file: default}]\nspeed_mps: -1\n"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("speed_mps")));
  EXPECT_THAT(ParseConfigYaml("maps: [\n"), StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("config:")));
}

TEST(EvalConfigTest, StrategyListExpandsAll) {
  ASSERT_OK_AND_ASSIGN(const std::vector<EvalStrategy> all, ParseStrategyList("all, auto", "--strategies"));
  ASSERT_EQ(all.size(), 18u);
  EXPECT_EQ(EvalStrategyName(all[0]), "S1");
  EXPECT_EQ(EvalStrategyName(all[16]), "C9");
  EXPECT_EQ(EvalStrategyName(all[17]), "AUTO");
}

TEST(EvalProgressTest, ExtrapolatesTheWorkDone) {
  EvalProgress progress;
  progress.rows_done = 10;
  progress.rows_total = 40;
  progress.rows_skipped = 5;
  progress.rows_failed = 1;
  progress.work_done = 250;
  progress.work_total = 1000;
  progress.elapsed = std::chrono::seconds(65);
  EXPECT_EQ(ProgressText(progress), "[#####...............] 10/40 rows, 25.0 %, 5 already done, 1 failed, elapsed 1m05s, ETA 3m15s");
  progress.work_done = 1000;
  progress.rows_done = 40;
  progress.elapsed = std::chrono::seconds(7300);
  EXPECT_EQ(ProgressText(progress), "[####################] 40/40 rows, 100.0 %, 5 already done, 1 failed, elapsed 2h01m");
}

OccupancyGrid SmallGrid(int width, int height, const std::vector<int8_t>& data) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = 1.0;
  message.data = data;
  return *OccupancyGrid::Create(message);
}

TEST(LineOfSightHopsTest, CountsHopsAlongACorridorAndRoundACorner) {
  // A straight corridor 25 x 1, range 10 m at 1 m cells: cell x needs
  // ceil(x / 10) hops from the BS at x = 0.
  const OccupancyGrid line = SmallGrid(25, 1, std::vector<int8_t>(25, 0));
  const LineOfSightModel model = *LineOfSightModel::Create(10.0);
  const std::vector<int32_t> hops = LineOfSightHops(line, model, Point2{0.5, 0.5});
  ASSERT_EQ(hops.size(), 25u);
  for (int x = 0; x < 25; ++x) EXPECT_EQ(hops[x], (x + 9) / 10) << x;

  // An L: row 0 free (x 0-5), column 5 free (y 0-5), the rest blocked. Range
  // 10: the top of the column is out of line of sight from (0, 0) but seen
  // from the corner (5, 0).
  std::vector<int8_t> data(36, 100);
  for (int x = 0; x < 6; ++x) data[x] = 0;
  for (int y = 0; y < 6; ++y) data[y * 6 + 5] = 0;
  const OccupancyGrid l_shape = SmallGrid(6, 6, data);
  const std::vector<int32_t> l_hops = LineOfSightHops(l_shape, model, Point2{0.5, 0.5});
  EXPECT_EQ(l_hops[0], 0);
  EXPECT_EQ(l_hops[5], 1);       // (5, 0), same row
  EXPECT_EQ(l_hops[5 * 6 + 5], 2);  // (5, 5), round the corner
  EXPECT_EQ(l_hops[6], -1);      // blocked
  EXPECT_TRUE(LineOfSightHops(l_shape, model, Point2{2.5, 2.5}).empty());  // BS on a blocked cell
}

TEST(EvalRunnerTest, RefusesAnotherHeaderAndUnavailableModes) {
  const std::string out = TempPath("other_header.csv");
  {
    std::ofstream file(out);
    file << "map,bs\n";
  }
  EvalConfig config = TinyGrid();
  EXPECT_THAT(RunEvaluation(config, out),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("has another header")));
  if (!ExecutionModeAvailable(ExecutionMode::kPipelined)) {
    config.executions = {ExecutionMode::kPaper, ExecutionMode::kPipelined};
    EXPECT_THAT(RunEvaluation(config, TempPath("pipelined.csv")),
                StatusIs(absl::StatusCode::kUnimplemented, HasSubstr("executions[1]: 'pipelined'")));
  }
  config = TinyGrid();
  config.maps[0].base_stations = {"middle"};
  EXPECT_THAT(RunEvaluation(config, TempPath("bad_bs.csv")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("maps[0].base_stations[0]")));
  // The first map's instances run before the second map is opened: one of
  // them is enough (the whole tiny grid took 223 s under TSan).
  config = TinyGrid();
  config.robots = {4};
  config.goals = {12};
  config.seeds = {1};
  config.maps[0].base_stations = {"centre"};
  config.maps.push_back(EvalMap{"missing", "no/such/map.yaml", 0.2, {}});
  EXPECT_THAT(RunEvaluation(config, TempPath("bad_map.csv")),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("maps[1].file")));
}

// Checks every property the issue asks of a finished grid.
void CheckGrid(const std::vector<Row>& rows, size_t expected_rows) {
  ASSERT_EQ(rows.size(), expected_rows);
  std::map<std::string, std::vector<const Row*>> by_instance;
  std::set<std::string> keys;
  for (const Row& row : rows) {
    EXPECT_EQ(row.at("status"), "OK") << row.at("error");
    EXPECT_EQ(row.at("valid"), "yes") << InstanceKey(row) << " " << row.at("strategy") << ": " << row.at("error");
    EXPECT_LE(std::stod(row.at("lower_bound_s")), std::stod(row.at("mission_time_s")) + 1e-6);
    EXPECT_GT(std::stod(row.at("mission_time_s")), 0.0);
    EXPECT_EQ(std::stoi(row.at("goals_served")) + std::stoi(row.at("unserved_team_too_small")),
              std::stoi(row.at("goals")))
        << InstanceKey(row);
    // No plan serves more than the hop bound; the tree's chains need at
    // least the hops of each goal.
    EXPECT_LE(std::stoi(row.at("goals_served")), std::stoi(row.at("hop_bound_served"))) << InstanceKey(row);
    EXPECT_LE(std::stod(row.at("served_goal_hops_mean")), std::stod(row.at("served_goal_robots_mean")) + 1e-9);
    EXPECT_TRUE(keys.insert(InstanceKey(row) + "/" + row.at("strategy")).second) << "duplicate row";
    by_instance[InstanceKey(row)].push_back(&row);
  }
  for (const auto& [instance, runs] : by_instance) {
    ASSERT_EQ(runs.size(), 19u) << instance;  // S1..C9, LS, AUTO
    const Row* automatic = nullptr;
    double best = 1e300;
    std::string best_strategy;
    for (const Row* run : runs) {
      if (run->at("strategy") == "AUTO") {
        automatic = run;
        continue;
      }
      EXPECT_EQ(run->at("chosen"), run->at("strategy"));
      EXPECT_EQ(run->at("goals_served"), runs.front()->at("goals_served")) << instance;
      const double time = std::stod(run->at("mission_time_s"));
      if (time < best) {
        best = time;
        best_strategy = run->at("strategy");
      }
    }
    ASSERT_NE(automatic, nullptr) << instance;
    // AUTO is never worse than any single strategy; it is the best of them
    // unless LS, which AUTO also runs, beat them all.
    const double auto_time = std::stod(automatic->at("mission_time_s"));
    for (const Row* run : runs) {
      EXPECT_LE(auto_time, std::stod(run->at("mission_time_s")) + 1e-6) << instance << " " << run->at("strategy");
    }
    if (automatic->at("chosen") != "LS") {
      EXPECT_NEAR(auto_time, best, 1e-3) << instance;
      EXPECT_EQ(automatic->at("chosen"), best_strategy) << instance;
    }
  }
}

// A larger team is never worse for AUTO: it serves at least as many goals,
// and when both serve the same goals it is not slower. Returns the
// instances where it fails.
std::vector<std::string> LargerTeamFailures(const std::vector<Row>& rows) {
  std::map<std::string, std::map<int, const Row*>> autos;  // instance without robots -> robots -> row
  for (const Row& row : rows) {
    if (row.at("strategy") != "AUTO") continue;
    const std::string key =
        absl::StrJoin({row.at("map"), row.at("bs"), row.at("goals"), row.at("seed"), row.at("execution")}, "/");
    autos[key][std::stoi(row.at("robots"))] = &row;
  }
  std::vector<std::string> failures;
  for (const auto& [key, teams] : autos) {
    const Row* smaller = nullptr;
    for (const auto& [robots, row] : teams) {
      if (smaller != nullptr) {
        const int served_small = std::stoi(smaller->at("goals_served"));
        const int served_large = std::stoi(row->at("goals_served"));
        const double time_small = std::stod(smaller->at("mission_time_s"));
        const double time_large = std::stod(row->at("mission_time_s"));
        if (served_large < served_small || (served_large == served_small && time_large > time_small + 1e-6)) {
          failures.push_back(absl::StrCat(key, ": ", smaller->at("robots"), " robots ", time_small, " s (",
                                          served_small, " served), ", robots, " robots ", time_large, " s (",
                                          served_large, " served)"));
        }
      }
      smaller = row;
    }
  }
  return failures;
}

TEST(EvalRunnerTest, TinyGridValidatesEveryPlanAndAutoIsTheBest) {
  const std::string out = TempPath("tiny.csv");
  const EvalConfig config = TinyGrid();
  std::vector<EvalProgress> reports;
  ASSERT_OK_AND_ASSIGN(const EvalSummary summary,
                       RunEvaluation(config, out, [&](const EvalProgress& p) { reports.push_back(p); }));
  const size_t expected = 2 * 2 * config.goals.size() * config.seeds.size() * 19;
  EXPECT_EQ(summary.progress.rows_done, static_cast<int64_t>(expected));
  EXPECT_EQ(summary.progress.rows_total, static_cast<int64_t>(expected));
  EXPECT_EQ(summary.progress.rows_skipped, 0);
  EXPECT_EQ(summary.progress.rows_failed, 0);
  EXPECT_EQ(summary.progress.work_done, summary.progress.work_total);
  ASSERT_EQ(reports.size(), expected + 1);  // the start, then one per row
  EXPECT_EQ(reports.front().rows_done, 0);
  EXPECT_EQ(reports.back().rows_done, static_cast<int64_t>(expected));
  const std::vector<Row> rows = ReadRows(out);
  CheckGrid(rows, expected);
  for (const Row& row : rows) {
    EXPECT_EQ(row.at("map"), "office");
    EXPECT_EQ(row.at("execution"), "paper");
    // Planned rows name their stages; AUTO's are derived from the others
    // unless a smaller team's plans are not among them (a pruned tree).
    if (row.at("strategy") == "AUTO") {
      EXPECT_THAT(row.at("stages"), ::testing::AnyOf(HasSubstr("derived="), HasSubstr("auto=")));
    } else {
      EXPECT_THAT(row.at("stages"), HasSubstr("relay_tree="));
    }
  }

  EXPECT_THAT(LargerTeamFailures(rows), ::testing::IsEmpty());

  // Restart: nothing left to do, the file is untouched.
  const std::string before = ReadText(out);
  ASSERT_OK_AND_ASSIGN(const EvalSummary again, RunEvaluation(config, out));
  EXPECT_EQ(again.progress.rows_done, 0);
  EXPECT_EQ(again.progress.rows_skipped, static_cast<int64_t>(expected));
  EXPECT_EQ(ReadText(out), before);

  // A killed run: the last 5 rows gone, half a row written. The restart cuts
  // the half row, runs the 5 missing rows and gives the same values.
  std::vector<std::string> lines = absl::StrSplit(before, '\n', absl::SkipEmpty());
  std::vector<std::string> kept(lines.begin(), lines.end() - 5);
  {
    std::ofstream file(out, std::ios::trunc | std::ios::binary);
    file << absl::StrJoin(kept, "\n") << "\n" << lines.back().substr(0, 20);
  }
  ASSERT_OK_AND_ASSIGN(const EvalSummary resumed, RunEvaluation(config, out));
  EXPECT_EQ(resumed.progress.rows_done, 5);
  EXPECT_EQ(resumed.progress.rows_skipped, static_cast<int64_t>(expected) - 5);
  const std::vector<Row> after = ReadRows(out);
  CheckGrid(after, expected);
  std::map<std::string, std::string> times;
  for (const Row& row : rows) times[InstanceKey(row) + "/" + row.at("strategy")] = row.at("mission_time_s");
  for (const Row& row : after) {
    EXPECT_EQ(row.at("mission_time_s"), times[InstanceKey(row) + "/" + row.at("strategy")]) << InstanceKey(row);
  }

  // One worker gives the same values as two.
  EvalConfig single = config;
  single.threads = 1;
  single.goals = {config.goals.back()};
  single.seeds = {config.seeds.back()};
  const std::string single_out = TempPath("tiny_single.csv");
  ASSERT_OK(RunEvaluation(single, single_out).status());
  const std::vector<Row> single_rows = ReadRows(single_out);
  ASSERT_EQ(single_rows.size(), 2u * 2u * 19u);
  for (const Row& row : single_rows) {
    EXPECT_EQ(row.at("mission_time_s"), times[InstanceKey(row) + "/" + row.at("strategy")]) << InstanceKey(row);
  }
}

// One group (centre, 12 goals, seed 1) with teams 5, 10 and 20, S1…C9, LS
// and AUTO in PAPER mode: AUTO(10) and AUTO(20) can be derived (each also
// compares AUTO of the next smaller ladder size); AUTO(5) needs AUTO(2),
// which is not in the grid, so it is planned.
EvalConfig LadderGrid() {
  EvalConfig config = TinyGrid();
  config.maps.front().base_stations = {"centre"};
  config.robots = {5, 10, 20};
  config.goals = {12};
  config.seeds = {1};
  config.strategies = *ParseStrategyList("all,LS,AUTO", "strategies");
  return config;
}

// With LS among the strategies, AUTO's rows come from the instance's other
// rows (DeriveAutoRow) and give the mission time a planned AUTO gives: 17
// strategies, LS and AUTO of the next smaller ladder size (10 for 20, 5 for
// 10), in both modes.
TEST(EvalRunnerTest, DerivedAutoRowsMatchPlannedOnes) {
  EvalConfig config = LadderGrid();
  config.executions = {ExecutionMode::kPaper, ExecutionMode::kPipelined};
  const std::string derived_path = TempPath("derived.csv");
  ASSERT_OK(RunEvaluation(config, derived_path).status());
  config.derive_auto = false;
  const std::string planned_path = TempPath("planned.csv");
  ASSERT_OK(RunEvaluation(config, planned_path).status());
  std::map<std::string, const Row*> planned;
  const std::vector<Row> planned_rows = ReadRows(planned_path);
  for (const Row& row : planned_rows) planned[InstanceKey(row) + "/" + row.at("strategy")] = &row;
  int autos = 0;
  for (const Row& row : ReadRows(derived_path)) {
    const Row* other = planned[InstanceKey(row) + "/" + row.at("strategy")];
    ASSERT_NE(other, nullptr);
    EXPECT_EQ(row.at("mission_time_s"), other->at("mission_time_s")) << InstanceKey(row) << " " << row.at("strategy");
    EXPECT_EQ(row.at("goals_served"), other->at("goals_served"));
    EXPECT_EQ(row.at("lower_bound_s"), other->at("lower_bound_s"));
    if (row.at("strategy") != "AUTO") continue;
    ++autos;
    if (row.at("robots") == "5") {
      EXPECT_THAT(row.at("stages"), HasSubstr("auto=")) << InstanceKey(row);
    } else {
      // PIPELINED compares each strategy and LS in both modes.
      EXPECT_EQ(row.at("stages"), row.at("execution") == "paper" ? "derived=19" : "derived=37") << InstanceKey(row);
    }
    EXPECT_THAT(other->at("stages"), HasSubstr("auto="));
  }
  EXPECT_EQ(autos, 6);
}

// A restart derives AUTO rows from the rows already in the file, as a run
// never stopped derives them from the rows it made: (a) a grid run in two
// parts, the strategies first, then a config that adds AUTO; (b) a run killed
// while writing the last AUTO row (20 robots, which also compares the file's
// AUTO row of 10 robots).
TEST(EvalRunnerTest, ARestartDerivesAutoRowsFromTheRowsInTheFile) {
  EvalConfig config = LadderGrid();
  const std::string whole_path = TempPath("restart_whole.csv");
  ASSERT_OK(RunEvaluation(config, whole_path).status());
  const std::vector<Row> whole = ReadRows(whole_path);
  ASSERT_EQ(whole.size(), 3u * 19u);
  std::map<std::string, Row> whole_autos;  // robots -> AUTO row
  for (const Row& row : whole) {
    if (row.at("strategy") == "AUTO") whole_autos[row.at("robots")] = row;
  }
  ASSERT_EQ(whole_autos.size(), 3u);
  for (const auto& [robots, row] : whole_autos) {
    EXPECT_THAT(row.at("stages"), HasSubstr(robots == "5" ? "auto=" : "derived=")) << robots;
  }

  // (a) Two parts.
  EvalConfig strategies_only = config;
  ASSERT_OK_AND_ASSIGN(strategies_only.strategies, ParseStrategyList("all,LS", "strategies"));
  const std::string parts_path = TempPath("restart_parts.csv");
  ASSERT_OK(RunEvaluation(strategies_only, parts_path).status());
  ASSERT_OK_AND_ASSIGN(const EvalSummary second, RunEvaluation(config, parts_path));
  EXPECT_EQ(second.progress.rows_done, 3);
  EXPECT_EQ(second.progress.rows_skipped, 3 * 18);
  const std::vector<Row> parts = ReadRows(parts_path);
  CheckGrid(parts, 3u * 19u);
  int autos = 0;
  for (const Row& row : parts) {
    if (row.at("strategy") != "AUTO") continue;
    ++autos;
    const Row& expected = whole_autos[row.at("robots")];
    // Every column but the wall times (another run's plans were timed),
    // stages "derived=<n>" included (a planned row's stages hold times).
    for (const std::string& column : CsvColumns()) {
      if (column.ends_with("_ms") || (column == "stages" && row.at("robots") == "5")) continue;
      EXPECT_EQ(row.at(column), expected.at(column)) << row.at("robots") << " robots, " << column;
    }
  }
  EXPECT_EQ(autos, 3);

  // (b) Killed while writing AUTO(20), the last row (one group: one worker,
  // smaller teams first, AUTO last).
  const std::string text = ReadText(whole_path);
  std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
  ASSERT_THAT(lines.back(), HasSubstr(",20,12,1,AUTO,paper,"));
  const std::string killed_path = TempPath("restart_killed.csv");
  {
    std::ofstream file(killed_path, std::ios::trunc | std::ios::binary);
    const std::vector<std::string> kept(lines.begin(), lines.end() - 1);
    file << absl::StrJoin(kept, "\n") << "\n" << lines.back().substr(0, 30);
  }
  ASSERT_OK_AND_ASSIGN(const EvalSummary resumed, RunEvaluation(config, killed_path));
  EXPECT_EQ(resumed.progress.rows_done, 1);
  // The same compared rows: the same row, wall-time sums included.
  EXPECT_EQ(ReadText(killed_path), text);
}

TEST(EvalRunnerTest, ARealMapFileWithTheBsInItsLargestComponent) {
  const std::string path = relayplan::testing::SharedMapsDir() + "/movingai/room-64-64-16.map";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shared maps at " << path;
  EvalConfig config;
  config.maps.push_back(EvalMap{"room64", path, 0.2, {}});
  config.robots = {3, 6};
  config.goals = {40};
  config.seeds = {1};
  config.range_m = 4.0;
  const std::string out = TempPath("room64.csv");
  ASSERT_OK(RunEvaluation(config, out).status());
  const std::vector<Row> rows = ReadRows(out);
  CheckGrid(rows, 2u * 19u);
  for (const Row& row : rows) {
    EXPECT_EQ(row.at("map"), "room64");
    EXPECT_EQ(row.at("bs"), "centre");
  }
  EXPECT_THAT(LargerTeamFailures(rows), ::testing::IsEmpty());
}

TEST(EvalRunnerTest, AStoppedRunKeepsItsRowsAndResumes) {
  const std::string out = TempPath("stopped.csv");
  EvalConfig config = TinyGrid();
  config.goals = {12};
  config.seeds = {1};
  config.threads = 1;
  int calls = 0;
  bool cancel = false;
  const StopCondition stop(StopCondition::Clock::time_point::max(), [&] { return cancel; });
  auto status = RunEvaluation(
      config, out, [&](const EvalProgress& p) { cancel = p.rows_done >= 3 || ++calls > 100; }, stop);
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancelled")));
  EXPECT_EQ(ReadRows(out).size(), 3u);
  ASSERT_OK_AND_ASSIGN(const EvalSummary resumed, RunEvaluation(config, out));
  EXPECT_EQ(resumed.progress.rows_skipped, 3);
  CheckGrid(ReadRows(out), 2u * 2u * 19u);
}

// A file from before relay_posts_filled was renamed (its header names the
// column relays_used) is resumed under its own header.
TEST(EvalRunnerTest, AppendsToAFileWithTheLegacyHeader) {
  const std::string out = TempPath("legacy.csv");
  {
    std::ofstream file(out, std::ios::trunc);
    file << LegacyCsvHeader() << "\n";
  }
  EvalConfig config = TinyGrid();
  config.goals = {12};
  config.seeds = {1};
  config.threads = 1;
  bool cancel = false;
  const StopCondition stop(StopCondition::Clock::time_point::max(), [&] { return cancel; });
  EXPECT_THAT(RunEvaluation(
                  config, out, [&](const EvalProgress& p) { cancel = p.rows_done >= 1; }, stop),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("cancelled")));
  std::ifstream in(out);
  std::string header, row;
  ASSERT_TRUE(std::getline(in, header));
  EXPECT_EQ(header, LegacyCsvHeader());
  ASSERT_TRUE(std::getline(in, row));
  ASSERT_OK_AND_ASSIGN(const std::vector<std::string> fields, SplitCsvLine(row));
  EXPECT_EQ(fields.size(), CsvColumns().size());
}

}  // namespace
}  // namespace relayplan::eval
