// The server's components without a server: map cache, solve slots, call
// budget, request validation, status conversion, the JSON escaper.
#include <atomic>
#include <random>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "server/call_budget.h"
#include "server/concurrency_limiter.h"
#include "server/json_log.h"
#include "server/map_cache.h"
#include "server/request_limits.h"
#include "server/request_validation.h"
#include "server/status_conversion.h"
#include "tests/testing/status_matchers.h"

namespace relayplan::server {
namespace {

using ::relayplan::testing::StatusIs;
using ::testing::Contains;
using ::testing::HasSubstr;

OccupancyGrid Grid(int width, int height, int8_t fill = 0) {
  OccupancyMessage message;
  message.width = width;
  message.height = height;
  message.resolution = 1.0;
  message.data.assign(static_cast<size_t>(width) * height, fill);
  return OccupancyGrid::Create(std::move(message)).value();
}

std::vector<std::string> Fields(const absl::Status& status) {
  std::vector<std::string> fields;
  if (auto bad = GetDetail<google::rpc::BadRequest>(status)) {
    for (const auto& violation : bad->field_violations()) fields.push_back(violation.field());
  }
  return fields;
}

std::string Reason(const absl::Status& status) {
  auto info = GetDetail<google::rpc::ErrorInfo>(status);
  return info.has_value() ? info->reason() : "";
}

TEST(MapCacheTest, FindsInsertedGridsAndEvictsLeastRecentlyUsed) {
  const int64_t entry = MapCache::EntryBytes(Grid(10, 10));
  MapCache cache(2 * entry);
  const OccupancyGrid a = Grid(10, 10, 0), b = Grid(10, 10, 1), c = Grid(10, 10, 2);
  cache.Insert(a);
  cache.Insert(b);
  ASSERT_NE(cache.Find(a.digest()), nullptr);  // a is now the most recent
  cache.Insert(c);                             // evicts b
  EXPECT_NE(cache.Find(a.digest()), nullptr);
  EXPECT_EQ(cache.Find(b.digest()), nullptr);
  EXPECT_NE(cache.Find(c.digest()), nullptr);
  const MapCacheStats stats = cache.stats();
  EXPECT_EQ(stats.entries, 2);
  EXPECT_EQ(stats.bytes, 2 * entry);
  EXPECT_EQ(stats.evictions, 1);
  EXPECT_EQ(stats.hits, 3);
  EXPECT_EQ(stats.misses, 1);
}

TEST(MapCacheTest, GridLargerThanTheBoundIsReturnedUncached) {
  MapCache cache(100);
  const auto grid = cache.Insert(Grid(20, 20));
  ASSERT_NE(grid, nullptr);
  EXPECT_EQ(grid->width(), 20);
  EXPECT_EQ(cache.stats().entries, 0);
  EXPECT_EQ(cache.Find(grid->digest()), nullptr);
}

TEST(MapCacheTest, ConcurrentUseKeepsTheBound) {
  const int64_t entry = MapCache::EntryBytes(Grid(8, 8));
  MapCache cache(5 * entry);
  std::vector<OccupancyGrid> grids;
  for (int i = 0; i < 20; ++i) grids.push_back(Grid(8, 8, static_cast<int8_t>(i)));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 500; ++i) {
        const OccupancyGrid& grid = grids[(i * 7 + t) % grids.size()];
        if (cache.Find(grid.digest()) == nullptr) cache.Insert(grid);
        EXPECT_LE(cache.stats().bytes, 5 * entry);
      }
    });
  }
  for (auto& thread : threads) thread.join();
  EXPECT_LE(cache.stats().entries, 5);
}

TEST(ConcurrencyLimiterTest, SaturationIsResourceExhaustedWithRetryInfo) {
  ConcurrencyLimiter limiter(2, std::chrono::milliseconds(300));
  auto first = limiter.TryAcquire();
  auto second = limiter.TryAcquire();
  ASSERT_OK(first);
  ASSERT_OK(second);
  EXPECT_EQ(limiter.in_flight(), 2);
  auto third = limiter.TryAcquire();
  EXPECT_THAT(third, StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("2 solve slots")));
  EXPECT_EQ(Reason(third.status()), "OVERLOADED");
  auto retry = GetDetail<google::rpc::RetryInfo>(third.status());
  ASSERT_TRUE(retry.has_value());
  EXPECT_EQ(retry->retry_delay().nanos(), 300000000);
  EXPECT_EQ(limiter.rejected(), 1);
  { auto released = std::move(*first); }
  EXPECT_EQ(limiter.in_flight(), 1);
  EXPECT_OK(limiter.TryAcquire());
  EXPECT_EQ(limiter.in_flight(), 1);  // the temporary permit was released
}

TEST(CallBudgetTest, EarlierOfDeadlineAndTimeout) {
  const auto steady = StopCondition::Clock::now();
  const auto system = std::chrono::system_clock::now();
  using std::chrono::seconds;
  EXPECT_EQ(EffectiveDeadline(std::chrono::system_clock::time_point::max(), std::nullopt, steady, system),
            StopCondition::Clock::time_point::max());
  EXPECT_EQ(EffectiveDeadline(system + seconds(5), std::nullopt, steady, system), steady + seconds(5));
  EXPECT_EQ(EffectiveDeadline(system + seconds(5), seconds(2), steady, system), steady + seconds(2));
  EXPECT_EQ(EffectiveDeadline(system + seconds(1), seconds(2), steady, system), steady + seconds(1));
  EXPECT_EQ(EffectiveDeadline(std::chrono::system_clock::time_point::max(), seconds(3), steady, system),
            steady + seconds(3));
}

TEST(CallBudgetTest, CancellationAtOrAfterTheGrpcDeadlineIsTheDeadline) {
  const auto system = std::chrono::system_clock::now();
  using std::chrono::milliseconds;
  EXPECT_TRUE(CancelledByCaller(true, system + milliseconds(5), system));
  EXPECT_FALSE(CancelledByCaller(true, system, system));
  EXPECT_FALSE(CancelledByCaller(true, system - milliseconds(1), system));
  EXPECT_FALSE(CancelledByCaller(false, system + milliseconds(5), system));
  EXPECT_TRUE(CancelledByCaller(true, std::chrono::system_clock::time_point::max(), system));
}

TEST(CallBudgetTest, TimeoutValidation) {
  google::protobuf::Duration duration;
  api::ViolationCollector violations;
  EXPECT_EQ(TimeoutFromProto(duration, false, "timeout", violations), std::nullopt);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::nullopt);  // zero: no budget
  duration.set_seconds(1);
  duration.set_nanos(500000000);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::chrono::milliseconds(1500));
  EXPECT_TRUE(violations.empty());
  duration.set_seconds(-1);
  duration.set_nanos(0);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::nullopt);
  duration.set_seconds(1);
  duration.set_nanos(-5);
  EXPECT_EQ(TimeoutFromProto(duration, true, "timeout", violations), std::nullopt);
  ASSERT_EQ(violations.total(), 2u);
  EXPECT_THAT(violations.violations()[0].description, HasSubstr("negative"));
  EXPECT_THAT(violations.violations()[1].description, HasSubstr("not a valid duration"));
}

relayplan::v1::ComputeRelayTreeRequest TreeRequest(const OccupancyGrid& grid) {
  relayplan::v1::ComputeRelayTreeRequest request;
  *request.mutable_map()->mutable_grid() = api::ToProto(grid.message());
  request.mutable_base_station()->set_x(0.5);
  request.mutable_base_station()->set_y(0.5);
  auto* goal = request.add_goals();
  goal->mutable_position()->set_x(3.5);
  goal->mutable_position()->set_y(3.5);
  return request;
}

TEST(RequestValidationTest, ValidRequestResolvesAndCachesTheMap) {
  MapCache cache(1 << 20);
  const OccupancyGrid grid = Grid(6, 6);
  ASSERT_OK_AND_ASSIGN(ComputeRelayTreeCall call, ValidateRequest(TreeRequest(grid), RequestLimits(), cache));
  EXPECT_EQ(call.map.grid->digest(), grid.digest());
  EXPECT_FALSE(call.map.cache_hit);
  EXPECT_EQ(call.request.range_m, kDefaultCommRangeM);
  ASSERT_EQ(call.request.goals.size(), 1u);
  EXPECT_EQ(call.request.goals[0].id, "0");

  relayplan::v1::ComputeRelayTreeRequest by_digest = TreeRequest(grid);
  by_digest.mutable_map()->set_digest(grid.digest());
  by_digest.mutable_map()->set_unknown_is_free(true);
  ASSERT_OK_AND_ASSIGN(ComputeRelayTreeCall cached, ValidateRequest(by_digest, RequestLimits(), cache));
  EXPECT_TRUE(cached.map.cache_hit);
  EXPECT_EQ(cached.map.grid->blocking_rule(), BlockingRule::kUnknownIsFree);
}

TEST(RequestValidationTest, OrderOfErrors) {
  MapCache cache(1 << 20);
  const OccupancyGrid grid = Grid(6, 6);
  RequestLimits limits;
  limits.max_goals = 1;
  relayplan::v1::ComputeRelayTreeRequest request = TreeRequest(grid);
  *request.add_goals() = request.goals(0);
  EXPECT_EQ(Reason(ValidateRequest(request, limits, cache).status()), "LIMIT_EXCEEDED");

  // Field problems come before the missing digest.
  relayplan::v1::ComputeRelayTreeRequest unknown = TreeRequest(grid);
  unknown.mutable_map()->set_digest(std::string(64, '0'));
  unknown.mutable_base_station()->set_y(std::numeric_limits<double>::infinity());
  auto status = ValidateRequest(unknown, RequestLimits(), cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("base_station.y")));
  unknown.mutable_base_station()->set_y(0.5);
  status = ValidateRequest(unknown, RequestLimits(), cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("send the grid")));
  EXPECT_EQ(Reason(status), "MAP_NOT_CACHED");

  // The base station on a blocked cell is checked against the grid.
  OccupancyMessage walls = grid.message();
  walls.data[0] = 100;
  relayplan::v1::ComputeRelayTreeRequest blocked = TreeRequest(OccupancyGrid::Create(walls).value());
  status = ValidateRequest(blocked, RequestLimits(), cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("blocked cell (0, 0)")));
}

TEST(RequestValidationTest, TreeOfAnotherMapAndBadStrategies) {
  MapCache cache(1 << 20);
  const OccupancyGrid grid = Grid(6, 6);
  const OccupancyGrid other = Grid(7, 6);
  RelayTree tree;
  tree.map_digest = other.digest();
  tree.base_station = Point2{0.5, 0.5};
  tree.base_station_cell = GridPosition{0, Cell{0, 0}, Point2{0.5, 0.5}};
  tree.range_m = 10;
  tree.goals = {Goal{"g", Point2{0.5, 0.5}}};
  tree.goal_cells = {0};
  Cluster base;
  base.at_base_station = true;
  base.x_mc = tree.base_station_cell;
  base.goals = {0};
  tree.clusters = {base};

  relayplan::v1::OrderClustersRequest request;
  *request.mutable_map()->mutable_grid() = api::ToProto(grid.message());
  *request.mutable_tree() = api::ToProto(tree);
  request.add_robots()->mutable_start_position()->set_x(0.5);
  request.set_strategy(relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS);
  absl::Status status = ValidateRequest(request, RequestLimits(), cache).status();
  EXPECT_THAT(Fields(status), Contains("tree.map_digest"));

  request.set_strategy(relayplan::v1::STRATEGY_UNSPECIFIED);
  status = ValidateRequest(request, RequestLimits(), cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("strategy: is required")));
  request.set_strategy(static_cast<relayplan::v1::Strategy>(99));
  status = ValidateRequest(request, RequestLimits(), cache).status();
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("unknown value 99")));

  tree.map_digest = grid.digest();
  *request.mutable_tree() = api::ToProto(tree);
  request.set_strategy(relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE);
  EXPECT_OK(ValidateRequest(request, RequestLimits(), cache));
}

// One goal, one robot, on an open 6 x 6 grid sent in full.
relayplan::v1::PlanDeploymentRequest MinimalPlanRequest() {
  relayplan::v1::PlanDeploymentRequest request;
  *request.mutable_map()->mutable_grid() = api::ToProto(Grid(6, 6).message());
  request.mutable_base_station()->set_x(0.5);
  request.mutable_base_station()->set_y(0.5);
  request.add_goals()->mutable_position()->set_x(2.5);
  request.add_robots()->mutable_start_position()->set_x(0.5);
  return request;
}

TEST(RequestValidationTest, PlanDeploymentDefaults) {
  MapCache cache(1 << 20);
  relayplan::v1::PlanDeploymentRequest request = MinimalPlanRequest();
  ASSERT_OK_AND_ASSIGN(PlanDeploymentCall call, ValidateRequest(request, RequestLimits(), cache));
  EXPECT_FALSE(call.request.strategy.has_value());  // AUTO
  EXPECT_EQ(call.request.mission.speed_mps, kDefaultSpeedMps);
  EXPECT_EQ(call.request.mission.service_time_s, 0.0);

  request.set_speed_mps(-1);
  request.set_service_time_s(std::nan(""));
  request.clear_robots();
  const absl::Status status = ValidateRequest(request, RequestLimits(), cache).status();
  EXPECT_THAT(Fields(status), ::testing::IsSupersetOf({"speed_mps", "service_time_s", "robots"}));
}

TEST(RequestValidationTest, SpeedAndServiceTimeHaveADocumentedRange) {
  // Extremes that passed "finite and >= 0" and then failed the plan validator
  // as INTERNAL (issue 15, fault 1) are refused as INVALID_ARGUMENT.
  MapCache cache(1 << 20);
  relayplan::v1::PlanDeploymentRequest request = MinimalPlanRequest();
  for (const double speed : {1e-300, 9.99e-4, 100.5, 1e308, -1.0}) {
    SCOPED_TRACE(speed);
    request.set_speed_mps(speed);
    const absl::Status status = ValidateRequest(request, RequestLimits(), cache).status();
    EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("within [0.001, 100]")));
    EXPECT_THAT(Fields(status), ::testing::ElementsAre("speed_mps"));
  }
  request.set_speed_mps(0.0);
  for (const double service : {1e12, 1e300, 1000000.5, -0.5}) {
    SCOPED_TRACE(service);
    request.set_service_time_s(service);
    const absl::Status status = ValidateRequest(request, RequestLimits(), cache).status();
    EXPECT_THAT(status, StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("within [0, 1e+06]")));
    EXPECT_THAT(Fields(status), ::testing::ElementsAre("service_time_s"));
  }
  // The ends of the ranges are accepted, and 0 speed is the default.
  for (const auto& [speed, service] : {std::pair{0.001, 1e6}, std::pair{100.0, 0.0}, std::pair{0.0, 5.0}}) {
    request.set_speed_mps(speed);
    request.set_service_time_s(service);
    ASSERT_OK_AND_ASSIGN(PlanDeploymentCall call, ValidateRequest(request, RequestLimits(), cache));
    EXPECT_EQ(call.request.mission.speed_mps, speed == 0.0 ? kDefaultSpeedMps : speed);
    EXPECT_EQ(call.request.mission.service_time_s, service);
  }
  relayplan::v1::AllocateRequest allocate;
  allocate.set_speed_mps(1e308);
  allocate.set_service_time_s(1e12);
  EXPECT_THAT(Fields(ValidateRequest(allocate, RequestLimits(), cache).status()),
              ::testing::IsSupersetOf({"speed_mps", "service_time_s"}));
}

TEST(StatusConversionTest, DetailsTravelAsGoogleRpcStatus) {
  const absl::Status status = CheckLimit("robots", "max_robots", 5, 3);
  const grpc::Status wire = ToGrpcStatus(status);
  EXPECT_EQ(wire.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(wire.error_message(), HasSubstr("--max_robots"));
  const auto parsed = ParseRpcStatus(wire.error_details());
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->code(), 3);
  const auto info = FindDetail<google::rpc::ErrorInfo>(*parsed);
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->reason(), "LIMIT_EXCEEDED");
  EXPECT_EQ(info->metadata().at("maximum"), "3");
  EXPECT_TRUE(FindDetail<google::rpc::BadRequest>(*parsed).has_value());
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  EXPECT_EQ(StatusCodeName(absl::StatusCode::kFailedPrecondition), "FAILED_PRECONDITION");
}

TEST(JsonEscapeTest, EscapesAndAlwaysYieldsValidJson) {
  EXPECT_EQ(JsonEscape("plain"), "\"plain\"");
  EXPECT_EQ(JsonEscape("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonEscape("line\nnext\t\x01"), "\"line\\nnext\\t\\u0001\"");
  EXPECT_EQ(JsonEscape("caf\xc3\xa9"), "\"caf\xc3\xa9\"");       // valid UTF-8 kept
  EXPECT_EQ(JsonEscape("bad\xff\xc3"), "\"bad\\ufffd\\ufffd\"");  // invalid bytes replaced
  EXPECT_EQ(JsonEscape("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");  // a surrogate is invalid

  std::mt19937 random(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::string text(random() % 40, '\0');
    for (auto& c : text) c = static_cast<char>(random() % 256);
    google::protobuf::Struct parsed;
    const std::string json = "{\"v\":" + JsonEscape(text) + "}";
    EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &parsed).ok()) << json;
  }
}

TEST(JsonEscapeTest, LogEventRendersOneObject) {
  ConfigureLogging(true);
  const std::string line = LogEvent("rpc").Add("peer", "ipv4:\"x\"").Add("ms", 1.5).Add("n", 3).Add("ok", true).Render();
  EXPECT_EQ(line, R"({"event":"rpc","peer":"ipv4:\"x\"","ms":1.5,"n":3,"ok":true})");
  ConfigureLogging(false);
  EXPECT_EQ(LogEvent("rpc").Add("n", 3).Render(), "rpc n=3");
}

}  // namespace
}  // namespace relayplan::server
