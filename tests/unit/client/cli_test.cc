// relayctl's pieces: the flag parser, the CSV and JSON inputs, the status
// text.
#include <filesystem>
#include <fstream>
#include <string>

#include "client/cli_flags.h"
#include "client/cli_inputs.h"
#include "client/status_text.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "proto/api/json.h"
#include "proto/status_details.h"

namespace relayplan::client {
namespace {

namespace v1 = relayplan::v1;
using ::testing::HasSubstr;

const std::set<std::string> kAllowed = {"json", "map", "bs", "range-m", "repeat"};
const std::set<std::string> kBoolean = {"json"};

std::string Message(const absl::Status& status) { return std::string(status.message()); }

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(CliFlagsTest, ParsesBothFormsAndBooleans) {
  auto flags = CliFlags::Parse({"--map", "a.yaml", "--bs=-1.5,2", "--json", "--range-m", "7.5"}, kAllowed, kBoolean,
                               "relayctl plan");
  ASSERT_TRUE(flags.ok()) << flags.status();
  EXPECT_EQ(flags->String("map").value(), "a.yaml");
  EXPECT_TRUE(flags->Bool("json"));
  EXPECT_EQ(flags->Double("range-m")->value(), 7.5);
  auto bs = flags->Point("bs");
  ASSERT_TRUE(bs.ok());
  EXPECT_EQ((*bs)->x(), -1.5);
  EXPECT_EQ((*bs)->y(), 2.0);
  EXPECT_FALSE(flags->Has("repeat"));
}

TEST(CliFlagsTest, ErrorsNameTheFlag) {
  EXPECT_THAT(Message(CliFlags::Parse({"--nope"}, kAllowed, kBoolean, "relayctl plan").status()),
              HasSubstr("unknown flag --nope"));
  EXPECT_THAT(Message(CliFlags::Parse({"--map"}, kAllowed, kBoolean, "relayctl plan").status()),
              HasSubstr("--map: missing value"));
  EXPECT_THAT(Message(CliFlags::Parse({"--map", "a", "--map", "b"}, kAllowed, kBoolean, "c").status()),
              HasSubstr("given twice"));
  EXPECT_THAT(Message(CliFlags::Parse({"stray"}, kAllowed, kBoolean, "c").status()), HasSubstr("'stray'"));
  auto flags = CliFlags::Parse({"--range-m", "ten", "--repeat", "1.5", "--bs", "1;2"}, kAllowed, kBoolean, "c");
  ASSERT_TRUE(flags.ok());
  EXPECT_THAT(Message(flags->Double("range-m").status()), HasSubstr("--range-m: expected a finite number"));
  EXPECT_THAT(Message(flags->Int("repeat").status()), HasSubstr("--repeat: expected an integer"));
  EXPECT_THAT(Message(flags->Point("bs").status()), HasSubstr("--bs: expected X,Y"));
  auto nan = CliFlags::Parse({"--range-m", "nan"}, kAllowed, kBoolean, "c");
  EXPECT_FALSE(nan->Double("range-m").ok());
}

TEST(CliFlagsTest, ExactMessagesAndValueForms) {
  const std::string command = "relayctl plan";
  EXPECT_EQ(Message(CliFlags::Parse({"--nope=3"}, kAllowed, kBoolean, command).status()),
            "relayctl plan: unknown flag --nope (relayctl plan --help lists the flags)");
  EXPECT_EQ(Message(CliFlags::Parse({"-x"}, kAllowed, kBoolean, command).status()),
            "relayctl plan: unexpected argument '-x' (flags start with --; see relayctl plan --help)");
  EXPECT_EQ(Message(CliFlags::Parse({"--json", "--json"}, kAllowed, kBoolean, command).status()),
            "relayctl plan: --json is given twice");
  EXPECT_EQ(Message(CliFlags::Parse({"--map"}, kAllowed, kBoolean, command).status()), "--map: missing value");
  EXPECT_EQ(Message(CliFlags::Parse({"--json=maybe"}, kAllowed, kBoolean, command).status()),
            "--json: expected true or false, got 'maybe'");
  EXPECT_EQ(Message(CliFlags::Parse({"--json="}, kAllowed, kBoolean, command).status()),
            "--json: expected true or false, got ''");
  // An empty value, a value that looks like a flag, a negative number.
  auto flags = CliFlags::Parse({"--map=", "--bs", "--json", "--range-m", "-2.5", "--json=0"}, kAllowed, kBoolean,
                               command);
  ASSERT_TRUE(flags.ok()) << flags.status();
  EXPECT_EQ(flags->String("map").value(), "");
  EXPECT_EQ(flags->String("bs").value(), "--json");
  EXPECT_EQ(flags->Double("range-m")->value(), -2.5);
  EXPECT_TRUE(flags->Has("json"));
  EXPECT_FALSE(flags->Bool("json"));
}

TEST(CliInputsTest, ReadsPointsCsv) {
  const std::string path = WriteTemp("goals.csv", "id,x,y\r\n# comment\na, 1.5, 2\n\nb,3,-4\n");
  auto points = ReadPointsCsv(path);
  ASSERT_TRUE(points.ok()) << points.status();
  ASSERT_EQ(points->size(), 2u);
  EXPECT_EQ((*points)[0].id, "a");
  EXPECT_EQ((*points)[0].position.x(), 1.5);
  EXPECT_EQ((*points)[1].position.y(), -4.0);
}

TEST(CliInputsTest, CsvErrorsNameFileAndLine) {
  EXPECT_THAT(Message(ReadPointsCsv(WriteTemp("h.csv", "name,x,y\n")).status()), HasSubstr("h.csv:1: expected the header"));
  EXPECT_THAT(Message(ReadPointsCsv(WriteTemp("r.csv", "id,x,y\na,1\n")).status()), HasSubstr("r.csv:2:"));
  EXPECT_THAT(Message(ReadPointsCsv(WriteTemp("e.csv", "id,x,y\n")).status()), HasSubstr("no rows"));
  EXPECT_THAT(Message(ReadPointsCsv("/nonexistent/g.csv").status()), HasSubstr("no such file"));
}

TEST(CliInputsTest, TreeJsonAcceptsResponseOrBareMessage) {
  v1::ComputeRelayTreeResponse response;
  response.mutable_tree()->set_map_digest(std::string(64, 'a'));
  response.mutable_tree()->set_comm_range_m(10);
  response.mutable_metrics()->set_total_ms(1.0);
  const std::string whole = WriteTemp("tree.json", *api::ToJson(response));
  const std::string bare = WriteTemp("bare.json", *api::ToJson(response.tree()));
  auto a = ReadTreeJson(whole);
  auto b = ReadTreeJson(bare);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->map_digest(), std::string(64, 'a'));
  EXPECT_EQ(b->comm_range_m(), 10);
  EXPECT_THAT(Message(ReadTreeJson(WriteTemp("bad.json", "{\"nope\": 1}")).status()), HasSubstr("--tree:"));
}

TEST(CliInputsTest, OrderJsonAcceptsResponseOrBareMessage) {
  v1::OrderClustersResponse response;
  response.mutable_order()->set_strategy(v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  response.mutable_order()->add_sequence(0);
  auto a = ReadOrderJson(WriteTemp("order.json", *api::ToJson(response)));
  auto b = ReadOrderJson(WriteTemp("order_bare.json", *api::ToJson(response.order())));
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ(a->strategy(), v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  EXPECT_EQ(b->sequence_size(), 1);
}

TEST(CliInputsTest, MapFlagsNeedExactlyOneMap) {
  const std::set<std::string> allowed = {"map", "default-map", "resolution", "unknown-is-free"};
  const std::set<std::string> boolean = {"default-map", "unknown-is-free"};
  auto none = CliFlags::Parse({}, allowed, boolean, "c");
  EXPECT_THAT(Message(LoadMapFromFlags(*none).status()), HasSubstr("a map is needed"));
  auto both = CliFlags::Parse({"--map", "x.yaml", "--default-map"}, allowed, boolean, "c");
  EXPECT_THAT(Message(LoadMapFromFlags(*both).status()), HasSubstr("not both"));
  auto missing = CliFlags::Parse({"--map", "/nonexistent/x.yaml"}, allowed, boolean, "c");
  EXPECT_THAT(Message(LoadMapFromFlags(*missing).status()), HasSubstr("no such file"));
  auto fine = CliFlags::Parse({"--default-map"}, allowed, boolean, "c");
  auto map = LoadMapFromFlags(*fine);
  ASSERT_TRUE(map.ok()) << map.status();
  EXPECT_EQ(map->grid().width(), 229);
  EXPECT_EQ(map->grid().height(), 328);
  EXPECT_EQ(map->map_ref.grid().data().size(), 229u * 328u);
}

TEST(StatusTextTest, OneLineWithDetails) {
  absl::Status status = absl::InvalidArgumentError("goals[3].position.x: must be finite (and 1 more problem)");
  google::rpc::BadRequest bad;
  auto* first = bad.add_field_violations();
  first->set_field("goals[3].position.x");
  first->set_description("must be finite");
  auto* second = bad.add_field_violations();
  second->set_field("robots");
  second->set_description("at least one\nrobot");
  AttachDetail(status, bad);
  const std::string text = DescribeStatus(status);
  EXPECT_THAT(text, HasSubstr("INVALID_ARGUMENT: goals[3].position.x: must be finite"));
  EXPECT_THAT(text, HasSubstr("robots: at least one robot"));
  EXPECT_EQ(text.find('\n'), std::string::npos);
  EXPECT_TRUE(IsBadInput(status));
  EXPECT_FALSE(IsBadInput(absl::UnavailableError("x")));
  EXPECT_FALSE(IsBadInput(absl::DeadlineExceededError("x")));
  absl::Status busy = ErrorWithInfo(absl::StatusCode::kResourceExhausted, "busy", error_reason::kOverloaded);
  AttachRetryInfo(busy, std::chrono::milliseconds(250));
  EXPECT_THAT(DescribeStatus(busy), HasSubstr("retry after 250 ms"));
  EXPECT_THAT(DescribeStatus(busy), HasSubstr("reason OVERLOADED"));
}

}  // namespace
}  // namespace relayplan::client
