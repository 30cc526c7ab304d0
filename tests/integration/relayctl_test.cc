// End-to-end tests of the real relayctl binary (DESIGN.md "The CLI
// contract"): the local-only commands, the --local pipeline chained through
// JSON files, pictures, bad input (exit code 2 with one line on stderr), and
// the same calls through a real relayplan-server on 127.0.0.1 (remote and
// local JSON equal apart from timings). Every run is bounded by `timeout`;
// the server is the one process this test starts and stops.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/message_differencer.h"
#include "gtest/gtest.h"
#include "proto/api/json.h"
#include "relayplan/v1/map_info.pb.h"
#include "relayplan/v1/planner_service.pb.h"
#include "tests/integration/server_process.h"
#include "tests/testing/paths.h"

namespace relayplan {
namespace {

namespace v1 = relayplan::v1;
using ::testing::HasSubstr;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Quote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) {
    if (c == '\'') {
      quoted.append("'\\''");
    } else {
      quoted += c;
    }
  }
  quoted.push_back('\'');
  return quoted;
}

class RelayctlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/relayctl-test-XXXXXX";
    const char* dir = mkdtemp(pattern);
    ASSERT_NE(dir, nullptr);
    dir_ = dir;
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  // Runs relayctl with `args` (--quiet added to planning commands by the
  // caller when wanted), at most 120 s.
  RunResult Relayctl(const std::vector<std::string>& args) {
    std::string command = absl::StrCat("timeout 120 ", Quote(RELAYCTL_BINARY));
    for (const std::string& arg : args) absl::StrAppend(&command, " ", Quote(arg));
    const std::string out = absl::StrCat(dir_, "/stdout");
    const std::string err = absl::StrCat(dir_, "/stderr");
    absl::StrAppend(&command, " >", Quote(out), " 2>", Quote(err));
    const int status = std::system(command.c_str());
    RunResult run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = ReadAll(out);
    run.err = ReadAll(err);
    return run;
  }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = absl::StrCat(dir_, "/", name);
    std::ofstream(path) << text;
    return path;
  }

  static google::protobuf::Struct ParseObject(const std::string& json) {
    google::protobuf::Struct object;
    const absl::Status status = api::FromJson(json, object);
    EXPECT_TRUE(status.ok()) << status << "\n" << json;
    return object;
  }

  static void ExpectKeys(const google::protobuf::Struct& object, const std::vector<std::string>& keys) {
    for (const std::string& key : keys) EXPECT_TRUE(object.fields().contains(key)) << "missing key " << key;
  }

  // Bad input: exit code 2 and exactly one line on stderr.
  void ExpectBadInput(const std::vector<std::string>& args, const std::string& fragment) {
    const RunResult run = Relayctl(args);
    EXPECT_EQ(run.exit_code, 2) << absl::StrJoin(args, " ") << "\n" << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_THAT(run.err, HasSubstr(fragment)) << absl::StrJoin(args, " ");
    EXPECT_TRUE(run.out.empty()) << run.out;
  }

  std::string dir_;
};

// The command words, help and the one-line errors of the contract, exactly
// (CLI11 reads the command line; the texts are relayctl's own).
TEST_F(RelayctlTest, CommandWordsHelpAndExactErrors) {
  const RunResult none = Relayctl({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(none.err.rfind("relayctl: plan robot relay-chain deployments (relayplan)\n", 0) == 0) << none.err;
  const RunResult usage = Relayctl({"--help"});
  EXPECT_EQ(usage.exit_code, 0);
  EXPECT_EQ(usage.out, none.err);
  EXPECT_EQ(Relayctl({"help"}).out, none.err);

  const RunResult map_help = Relayctl({"map", "--help"});
  EXPECT_EQ(map_help.exit_code, 0);
  EXPECT_EQ(map_help.out, "relayctl map info | relayctl map export (see --help of each)\n");
  const RunResult health_help = Relayctl({"health", "--nope", "--help"});
  EXPECT_EQ(health_help.exit_code, 0);
  EXPECT_EQ(health_help.out,
            "relayctl health [--server HOST:PORT] [--service NAME] [--timeout-s T] [--json]\n"
            "  grpc.health.v1 Check; exit 0 when SERVING, 1 otherwise\n");
  // A flag that takes a value takes the next word, whatever it is: --help
  // still wins.
  EXPECT_EQ(Relayctl({"health", "--server", "--help"}).out, health_help.out);

  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"nope"}, "relayctl: unknown command 'nope' (relayctl --help lists the commands)\n"},
      {{"nope", "plan"}, "relayctl: unknown command 'nope' (relayctl --help lists the commands)\n"},
      {{"map"}, "relayctl map: expected a subcommand: info or export\n"},
      {{"map", "--json"}, "relayctl map: expected a subcommand: info or export\n"},
      {{"map", "foo"}, "relayctl: unknown command 'map foo' (relayctl --help lists the commands)\n"},
      {{"map", "info", "--map"}, "relayctl map info: INVALID_ARGUMENT: --map: missing value\n"},
      {{"map", "info", "--default-map", "--default-map"},
       "relayctl map info: INVALID_ARGUMENT: relayctl map info: --default-map is given twice\n"},
      {{"map", "info", "--default-map", "--nope=3"},
       "relayctl map info: INVALID_ARGUMENT: relayctl map info: unknown flag --nope (relayctl map info --help lists "
       "the flags)\n"},
      {{"map", "info", "--default-map", "info"},
       "relayctl map info: INVALID_ARGUMENT: relayctl map info: unexpected argument 'info' (flags start with --; see "
       "relayctl map info --help)\n"},
      {{"map", "info", "--default-map", "--"},
       "relayctl map info: INVALID_ARGUMENT: relayctl map info: unexpected argument '--' (flags start with --; see "
       "relayctl map info --help)\n"},
      {{"map", "info", "--default-map", "--json=maybe"},
       "relayctl map info: INVALID_ARGUMENT: --json: expected true or false, got 'maybe'\n"},
      {{"map", "info", "--default-map", "--json="},
       "relayctl map info: INVALID_ARGUMENT: --json: expected true or false, got ''\n"},
      {{"map", "export", "--default-map", "--out="},
       "relayctl map export: INVALID_ARGUMENT: --out: required (FILE.yaml)\n"},
      {{"map", "info", "--map", "--json"}, "relayctl map info: INVALID_ARGUMENT: --map: --json: no such file\n"},
      // The --repeat micro-benchmark is tests/benchmark/fmm's now.
      {{"field", "--default-map", "--from", "5,5", "--repeat", "3"},
       "relayctl field: INVALID_ARGUMENT: relayctl field: unknown flag --repeat (relayctl field --help lists the "
       "flags)\n"},
      // A map id for orders that are not asked for would be ignored.
      {{"plan", "--default-map", "--vda5050-map-id", "floor2"},
       "relayctl plan: INVALID_ARGUMENT: --vda5050-map-id: only with --vda5050-out\n"},
      {{"health", "--local"},
       "relayctl health: INVALID_ARGUMENT: relayctl health: unknown flag --local (relayctl health --help lists the "
       "flags)\n"},
  };
  for (const auto& [args, err] : cases) {
    const RunResult run = Relayctl(args);
    EXPECT_EQ(run.exit_code, 2) << absl::StrJoin(args, " ");
    EXPECT_EQ(run.err, err) << absl::StrJoin(args, " ");
    EXPECT_EQ(run.out, "") << absl::StrJoin(args, " ");
  }
  // A boolean flag's value; a negative number as a value.
  EXPECT_THAT(Relayctl({"map", "info", "--default-map", "--json=0"}).out, HasSubstr("size: 229 x 328 cells"));
  const RunResult outside = Relayctl({"field", "--default-map", "--from", "-5,5", "--quiet"});
  EXPECT_EQ(outside.err, "relayctl field: INVALID_ARGUMENT: --from: (-5, 5) is outside the map\n");
}

TEST_F(RelayctlTest, MapInfoOnTheDefaultMap) {
  const RunResult run = Relayctl({"map", "info", "--default-map", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const google::protobuf::Struct info = ParseObject(run.out);
  ExpectKeys(info, {"width", "height", "resolution", "origin", "free_cells", "blocked_cells", "unknown_cells",
                    "digest"});
  EXPECT_EQ(info.fields().at("width").number_value(), 229);
  EXPECT_EQ(info.fields().at("height").number_value(), 328);
  EXPECT_DOUBLE_EQ(info.fields().at("resolution").number_value(), 0.2);
  ExpectKeys(info.fields().at("origin").struct_value(), {"x", "y", "yaw"});
  EXPECT_EQ(info.fields().at("free_cells").number_value() + info.fields().at("blocked_cells").number_value() +
                info.fields().at("unknown_cells").number_value(),
            229 * 328);
  EXPECT_EQ(info.fields().at("digest").string_value().size(), 64u);

  // The JSON is the MapInfo message (relayplan/v1/map_info.proto), field for field.
  v1::MapInfo message;
  ASSERT_TRUE(api::FromJson(run.out, message).ok()) << run.out;
  EXPECT_EQ(message.source(), "default map");
  EXPECT_EQ(message.width(), 229);
  EXPECT_EQ(message.free_cells() + message.blocked_cells() + message.unknown_cells(), 229 * 328);
  EXPECT_DOUBLE_EQ(message.base_stations().centre().x(), 22.9);
  EXPECT_DOUBLE_EQ(message.base_stations().extreme().y(), 0.7);
  EXPECT_EQ(message.digest(), info.fields().at("digest").string_value());

  const RunResult human = Relayctl({"map", "info", "--default-map"});
  ASSERT_EQ(human.exit_code, 0);
  EXPECT_THAT(human.out, HasSubstr("229 x 328 cells"));
  EXPECT_THAT(human.out, HasSubstr(info.fields().at("digest").string_value()));
}

TEST_F(RelayctlTest, MapInfoOnTheSharedMaps) {
  const std::string maps = testing::SharedMapsDir();
  if (!std::filesystem::exists(maps)) GTEST_SKIP() << "no " << maps;
  int checked = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(maps)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".yaml" && ext != ".map") continue;
    std::vector<std::string> args = {"map", "info", "--map", entry.path().string(), "--json"};
    if (ext == ".map") {
      args.push_back("--resolution");
      args.push_back("0.2");
    }
    const RunResult run = Relayctl(args);
    ASSERT_EQ(run.exit_code, 0) << entry.path() << ": " << run.err;
    const google::protobuf::Struct info = ParseObject(run.out);
    ExpectKeys(info, {"width", "height", "resolution", "origin", "free_cells", "blocked_cells", "unknown_cells",
                      "digest"});
    EXPECT_GT(info.fields().at("width").number_value(), 0) << entry.path();
    EXPECT_EQ(info.fields().at("digest").string_value().size(), 64u);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST_F(RelayctlTest, MapExportReloadsWithTheSameDigest) {
  const std::string yaml = absl::StrCat(dir_, "/office.yaml");
  const RunResult exported = Relayctl({"map", "export", "--default-map", "--out", yaml});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_TRUE(std::filesystem::exists(absl::StrCat(dir_, "/office.pgm")));
  const RunResult original = Relayctl({"map", "info", "--default-map", "--json"});
  const RunResult reloaded = Relayctl({"map", "info", "--map", yaml, "--json"});
  ASSERT_EQ(reloaded.exit_code, 0) << reloaded.err;
  EXPECT_EQ(ParseObject(original.out).fields().at("digest").string_value(),
            ParseObject(reloaded.out).fields().at("digest").string_value());
}

TEST_F(RelayctlTest, FieldJsonAndHeatMap) {
  const std::string png = absl::StrCat(dir_, "/field.png");
  const RunResult run = Relayctl({"field", "--default-map", "--from", "22.9,32.9", "--json", "--png", png});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const google::protobuf::Struct field = ParseObject(run.out);
  ExpectKeys(field, {"source", "reached_cells", "max_distance_m", "solve_ms_median"});
  ExpectKeys(field.fields().at("source").struct_value(), {"x", "y"});
  EXPECT_GT(field.fields().at("reached_cells").number_value(), 60000);
  EXPECT_GT(field.fields().at("max_distance_m").number_value(), 10);
  // The JSON is the FieldInfo message (relayplan/v1/map_info.proto).
  v1::FieldInfo info;
  ASSERT_TRUE(api::FromJson(run.out, info).ok()) << run.out;
  EXPECT_EQ(info.source_cell().x(), 114);
  EXPECT_EQ(info.source_cell().y(), 164);
  EXPECT_DOUBLE_EQ(info.source().x(), 22.9);
  EXPECT_DOUBLE_EQ(info.requested().y(), 32.9);
  EXPECT_EQ(info.speed(), "uniform");
  EXPECT_EQ(info.reached_cells(), info.free_cells());  // the default map's free space is connected
  EXPECT_GT(info.solve_ms_median(), 0.0);
  const std::string bytes = ReadAll(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");

  const RunResult clearance = Relayctl({"field", "--default-map", "--from", "22.9,32.9", "--clearance", "--json"});
  ASSERT_EQ(clearance.exit_code, 0) << clearance.err;
  EXPECT_EQ(ParseObject(clearance.out).fields().at("speed").string_value(), "clearance");
}

const std::vector<std::string> kScenario = {"--default-map", "--bs", "centre", "--random-goals", "60", "--seed",
                                            "1"};

std::vector<std::string> With(std::vector<std::string> head, const std::vector<std::string>& tail) {
  head.insert(head.end(), tail.begin(), tail.end());
  return head;
}

TEST_F(RelayctlTest, LocalPipelineChainedThroughJson) {
  const RunResult tree = Relayctl(With({"relay-tree", "--local", "--json", "--quiet"}, kScenario));
  ASSERT_EQ(tree.exit_code, 0) << tree.err;
  v1::ComputeRelayTreeResponse tree_response;
  ASSERT_TRUE(api::FromJson(tree.out, tree_response).ok());
  EXPECT_EQ(tree_response.tree().goals_size(), 60);
  EXPECT_GT(tree_response.tree().clusters_size(), 1);
  EXPECT_GT(tree_response.metrics().stages_size(), 0);
  const std::string tree_path = Write("tree.json", tree.out);
  const std::string bare_tree_path = Write("bare_tree.json", *api::ToJson(tree_response.tree()));

  const RunResult order = Relayctl({"order", "--local", "--default-map", "--tree", tree_path, "--robots", "20", "--strategy",
                              "C1", "--json", "--quiet"});
  ASSERT_EQ(order.exit_code, 0) << order.err;
  v1::OrderClustersResponse order_response;
  ASSERT_TRUE(api::FromJson(order.out, order_response).ok());
  EXPECT_EQ(order_response.order().strategy(), v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  EXPECT_EQ(order_response.order().graph_size(), order_response.tree().clusters_size());
  const std::string order_path = Write("order.json", order.out);

  const RunResult sequential = Relayctl({"order", "--local", "--default-map", "--tree", bare_tree_path, "--robots", "20",
                                   "--strategy", "S1", "--quiet"});
  ASSERT_EQ(sequential.exit_code, 0) << sequential.err;
  EXPECT_THAT(sequential.out, HasSubstr("order: strategy S1"));

  const std::string svg = absl::StrCat(dir_, "/allocate.svg");
  const RunResult allocate = Relayctl({"allocate", "--local", "--default-map", "--tree", tree_path, "--order", order_path,
                                 "--robots", "20", "--json", "--quiet", "--svg", svg});
  ASSERT_EQ(allocate.exit_code, 0) << allocate.err;
  v1::AllocateResponse allocate_response;
  ASSERT_TRUE(api::FromJson(allocate.out, allocate_response).ok());
  EXPECT_EQ(allocate_response.plan().services_size() + allocate_response.plan().unserved_size(), 60);
  EXPECT_GT(allocate_response.plan().mission_time_s(), 0);
  EXPECT_THAT(ReadAll(svg), ::testing::StartsWith("<svg"));
}

TEST_F(RelayctlTest, LocalPlanWithPictures) {
  const std::string svg = absl::StrCat(dir_, "/plan.svg");
  const std::string png = absl::StrCat(dir_, "/plan.png");
  const RunResult plan = Relayctl(With({"plan", "--local", "--robots", "20", "--strategy", "C1", "--svg", svg, "--png", png},
                                 kScenario));
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("plan: strategy C1, mission time"));
  EXPECT_THAT(plan.out, HasSubstr("\n  bound: no valid plan is shorter; it counts the straight-line trip"));
  EXPECT_THAT(plan.out, HasSubstr("timings:"));
  const std::string svg_text = ReadAll(svg);
  EXPECT_THAT(svg_text, ::testing::StartsWith("<svg"));
  EXPECT_THAT(svg_text, HasSubstr("<polyline"));
  EXPECT_THAT(svg_text, HasSubstr("</svg>"));
  const std::string png_bytes = ReadAll(png);
  ASSERT_GT(png_bytes.size(), 24u);
  EXPECT_EQ(png_bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png_bytes.substr(12, 4), "IHDR");

  const std::string tree_svg = absl::StrCat(dir_, "/tree.svg");
  const RunResult tree = Relayctl(With({"relay-tree", "--local", "--svg", tree_svg}, kScenario));
  ASSERT_EQ(tree.exit_code, 0) << tree.err;
  EXPECT_THAT(ReadAll(tree_svg), HasSubstr("x_mc of cluster 1"));

  const RunResult json = Relayctl(With({"plan", "--local", "--robots", "20", "--json", "--quiet"}, kScenario));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  v1::PlanDeploymentResponse response;
  ASSERT_TRUE(api::FromJson(json.out, response).ok());
  EXPECT_TRUE(response.automatic());
  EXPECT_EQ(response.runners_up_size(), 35);  // 17 strategies and LS in both modes, less the chosen pair
  EXPECT_EQ(response.robots_used(), 0);
}

// At the extreme BS with these 100 goals, 10 robots plan on their own
// (fewest-hop) tree faster than 20 robots on the paper's: AUTO with 20 says
// its first 10 robots' plan won, on the wire and in the summary.
TEST_F(RelayctlTest, AutoSaysWhenASmallerTeamsPlanWon) {
  const std::vector<std::string> scenario = {"--default-map", "--bs",        "extreme", "--random-goals", "100",
                                             "--seed",        "1",           "--execution", "paper"};
  const RunResult text = Relayctl(With({"plan", "--local", "--quiet", "--robots", "20"}, scenario));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("plan: strategy LS, mission time 3785.1 s"));
  EXPECT_THAT(text.out, HasSubstr("\n  auto: the first 10 robots' plan won (the others stay at their start)\n"));
  const RunResult json = Relayctl(With({"plan", "--local", "--quiet", "--robots", "20", "--json"}, scenario));
  ASSERT_EQ(json.exit_code, 0) << json.err;
  v1::PlanDeploymentResponse response;
  ASSERT_TRUE(api::FromJson(json.out, response).ok());
  EXPECT_EQ(response.robots_used(), 10);
  ASSERT_GT(response.plan().tasks_size(), 0);
  for (const v1::Task& task : response.plan().tasks()) EXPECT_LT(task.robot_index(), 10);
}

TEST_F(RelayctlTest, BadInputIsExitTwoWithOneLine) {
  ExpectBadInput(With({"relay-tree", "--local", "--bs", "nowhere"}, {"--default-map", "--random-goals", "5"}),
                 "--bs");
  ExpectBadInput({"map", "info", "--map", absl::StrCat(dir_, "/missing.yaml")}, "no such file");
  ExpectBadInput(With({"plan", "--local", "--robots", "5", "--strategy", "S9"}, kScenario), "unknown strategy");
  ExpectBadInput(With({"plan", "--local", "--robots", "5", "--path-detail", "some"}, kScenario),
                 "--path-detail: unknown detail 'some' (use full or corners)");
  ExpectBadInput(With({"plan", "--local", "--robots", "5", "--auto-team-sizes", "all"}, kScenario),
                 "--auto-team-sizes: unknown sizes 'all' (use ladder or every)");
  ExpectBadInput(With({"relay-tree", "--local", "--range-m", "-1"}, kScenario), "--range-m");
  ExpectBadInput({"plan", "--local", "--default-map", "--bs", "centre", "--robots", "5"}, "goals are needed");
  ExpectBadInput({"plan", "--local", "--nope"}, "unknown flag --nope");
  ExpectBadInput({"frobnicate"}, "unknown command");
  ExpectBadInput({"order", "--local", "--default-map", "--tree", Write("t.json", "{}"), "--robots", "2", "--strategy",
                  "auto"},
                 "auto");
  ExpectBadInput({"field", "--default-map", "--from", "-5,-5"}, "outside the map");
  ExpectBadInput({"relay-tree", "--local", "--map", Write("bad.yaml", "image: x.pgm\n"), "--bs", "1,1",
                  "--random-goals", "3"},
                 "--map");
  // A goal file whose goal sits on a BS that is a wall: the core refuses the BS.
  // --quiet: a call slower than the progress delay (e.g. under TSan) would add
  // a progress line.
  ExpectBadInput({"relay-tree", "--local", "--quiet", "--default-map", "--bs", "0.1,0.1", "--goals",
                  Write("goals.csv", "id,x,y\na,22.9,32.9\n")},
                 "base_station");
}

TEST_F(RelayctlTest, ThroughARealServer) {
  testing::ServerProcess server({}, /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();
  const std::string address = server.address();

  const RunResult health = Relayctl({"health", "--server", address});
  ASSERT_EQ(health.exit_code, 0) << health.err;
  EXPECT_THAT(health.out, HasSubstr("SERVING"));

  const RunResult remote_tree = Relayctl(With({"relay-tree", "--server", address, "--json", "--quiet"}, kScenario));
  ASSERT_EQ(remote_tree.exit_code, 0) << remote_tree.err;
  const RunResult local_tree = Relayctl(With({"relay-tree", "--local", "--json", "--quiet"}, kScenario));
  ASSERT_EQ(local_tree.exit_code, 0) << local_tree.err;
  v1::ComputeRelayTreeResponse remote;
  v1::ComputeRelayTreeResponse local;
  ASSERT_TRUE(api::FromJson(remote_tree.out, remote).ok());
  ASSERT_TRUE(api::FromJson(local_tree.out, local).ok());
  remote.clear_metrics();
  local.clear_metrics();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(remote, local))
      << "remote and local trees differ";
  const std::string tree_path = Write("tree.json", remote_tree.out);

  const RunResult order = Relayctl({"order", "--server", address, "--default-map", "--tree", tree_path, "--robots", "20",
                              "--strategy", "C1", "--json", "--quiet"});
  ASSERT_EQ(order.exit_code, 0) << order.err;
  const RunResult local_order = Relayctl({"order", "--local", "--default-map", "--tree", tree_path, "--robots", "20",
                                    "--strategy", "C1", "--json", "--quiet"});
  ASSERT_EQ(local_order.exit_code, 0) << local_order.err;
  v1::OrderClustersResponse remote_order_response;
  v1::OrderClustersResponse local_order_response;
  ASSERT_TRUE(api::FromJson(order.out, remote_order_response).ok());
  ASSERT_TRUE(api::FromJson(local_order.out, local_order_response).ok());
  // The graph orders (C1) are exact: equal apart from the solve time.
  remote_order_response.clear_metrics();
  local_order_response.clear_metrics();
  remote_order_response.mutable_order()->clear_solve_ms();
  local_order_response.mutable_order()->clear_solve_ms();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(remote_order_response, local_order_response));
  const std::string order_path = Write("order.json", order.out);

  const RunResult allocate = Relayctl({"allocate", "--server", address, "--default-map", "--tree", tree_path, "--order",
                                 order_path, "--robots", "20", "--quiet"});
  ASSERT_EQ(allocate.exit_code, 0) << allocate.err;
  EXPECT_THAT(allocate.out, HasSubstr("plan: strategy C1"));

  const std::string png = absl::StrCat(dir_, "/remote.png");
  const RunResult plan = Relayctl(With({"plan", "--server", address, "--robots", "20", "--quiet", "--png", png}, kScenario));
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("auto: chose"));
  EXPECT_EQ(ReadAll(png).substr(1, 3), "PNG");

  // The server's INVALID_ARGUMENT comes back as exit 2 with the field path.
  ExpectBadInput({"relay-tree", "--server", address, "--default-map", "--bs", "0.1,0.1", "--goals",
                  Write("goals.csv", "id,x,y\na,22.9,32.9\n")},
                 "base_station");
  ExpectBadInput({"order", "--server", address, "--map", Write("other.map", "type octile\nheight 2\nwidth 2\nmap\n..\n..\n"),
                  "--tree", tree_path, "--robots", "20", "--strategy", "C1"},
                 "tree");
  const RunResult still = Relayctl({"health", "--server", address});
  EXPECT_EQ(still.exit_code, 0) << still.err;

  server.Signal(SIGTERM);
  EXPECT_EQ(server.WaitForExit(std::chrono::seconds(20)), std::optional<int>(0));
  const RunResult gone = Relayctl({"health", "--server", address, "--timeout-s", "2"});
  EXPECT_EQ(gone.exit_code, 1);
  EXPECT_THAT(gone.err, HasSubstr("UNAVAILABLE"));
}

}  // namespace
}  // namespace relayplan
