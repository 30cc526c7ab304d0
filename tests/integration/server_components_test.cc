// The server's components without a server: map cache, solve slots, call
// budget, the map cache as the request conversion's resolver, status
// conversion, the JSON escaper.
#include <atomic>
#include <chrono>
#include <functional>
#include <random>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "google/protobuf/struct.pb.h"
#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/relay_tree_conversion.h"
#include "proto/api/request_conversion.h"
#include "proto/grid_digest.h"
#include "proto/status_details.h"
#include "server/call_budget.h"
#include "server/concurrency_limiter.h"
#include "server/json_log.h"
#include "server/map_cache.h"
#include "server/request_limits.h"
#include "server/status_conversion.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/wire_fixtures.h"

namespace relayplan::server {
namespace {

using ::relayplan::testing::ErrorReason;
using ::relayplan::testing::OneGoalTreeRequest;
using ::relayplan::testing::StatusIs;
using ::relayplan::testing::UniformGrid;
using ::testing::Contains;
using ::testing::HasSubstr;

TEST(MapCacheTest, FindsInsertedGridsAndEvictsLeastRecentlyUsed) {
  const int64_t entry = MapCache::EntryBytes(UniformGrid(10, 10));
  MapCache cache(2 * entry);
  const OccupancyGrid a = UniformGrid(10, 10, 0), b = UniformGrid(10, 10, 1), c = UniformGrid(10, 10, 2);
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
  const auto grid = cache.Insert(UniformGrid(20, 20));
  ASSERT_NE(grid, nullptr);
  EXPECT_EQ(grid->width(), 20);
  EXPECT_EQ(cache.stats().entries, 0);
  EXPECT_EQ(cache.Find(grid->digest()), nullptr);
}

TEST(MapCacheTest, ConcurrentUseKeepsTheBound) {
  const int64_t entry = MapCache::EntryBytes(UniformGrid(8, 8));
  MapCache cache(5 * entry);
  std::vector<OccupancyGrid> grids;
  for (int i = 0; i < 20; ++i) grids.push_back(UniformGrid(8, 8, static_cast<int8_t>(i)));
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
  EXPECT_EQ(ErrorReason(third.status()), "OVERLOADED");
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

// A call's StopCondition asks gRPC (a completion-queue poll) at most once
// per interval and remembers a cancellation.
TEST(CallBudgetTest, CancellationIsAskedAtMostOncePerIntervalAndRemembered) {
  bool cancelled = false;
  int asked = 0;
  const std::function<bool()> hourly = PollAtMostEvery(std::chrono::hours(1), [&] {
    ++asked;
    return cancelled;
  });
  EXPECT_FALSE(hourly());
  cancelled = true;
  EXPECT_FALSE(hourly());  // not asked again within the hour
  EXPECT_EQ(asked, 1);

  cancelled = false;
  asked = 0;
  const std::function<bool()> always = PollAtMostEvery(std::chrono::nanoseconds(0), [&] {
    ++asked;
    return cancelled;
  });
  EXPECT_FALSE(always());
  EXPECT_FALSE(always());
  EXPECT_EQ(asked, 2);
  cancelled = true;
  EXPECT_TRUE(always());
  cancelled = false;
  EXPECT_TRUE(always());  // final: not asked again
  EXPECT_EQ(asked, 3);
}

TEST(MapCacheTest, ResolvesTheMapsOfRequests) {
  MapCache cache(1 << 20);
  const OccupancyGrid grid = UniformGrid(6, 6);
  ASSERT_OK_AND_ASSIGN(api::ComputeRelayTreeCall call, api::FromProto(OneGoalTreeRequest(grid), cache));
  EXPECT_EQ(call.map.grid->digest(), grid.digest());
  EXPECT_FALSE(call.map.cache_hit);
  EXPECT_EQ(call.request.range_m, api::kDefaultCommRangeM);
  ASSERT_EQ(call.request.goals.size(), 1u);
  EXPECT_EQ(call.request.goals[0].id, "0");

  relayplan::v1::ComputeRelayTreeRequest by_digest = OneGoalTreeRequest(grid);
  by_digest.mutable_map()->set_digest(grid.digest());
  by_digest.mutable_map()->set_unknown_is_free(true);
  ASSERT_OK_AND_ASSIGN(api::ComputeRelayTreeCall cached, api::FromProto(by_digest, cache));
  EXPECT_TRUE(cached.map.cache_hit);
  EXPECT_EQ(cached.map.grid->blocking_rule(), BlockingRule::kUnknownIsFree);
  EXPECT_EQ(cache.stats().hits, 1);
  EXPECT_EQ(cache.stats().insertions, 1);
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
  EXPECT_EQ(StatusCodeName(absl::StatusCode::kUnauthenticated), "UNAUTHENTICATED");
  EXPECT_EQ(StatusCodeName(absl::StatusCode::kOk), "OK");
}

TEST(JsonEscapeTest, EscapesAndAlwaysYieldsValidJson) {
  EXPECT_EQ(JsonEscape("plain"), "\"plain\"");
  EXPECT_EQ(JsonEscape("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonEscape("line\nnext\t\x01"), "\"line\\nnext\\t\\u0001\"");
  EXPECT_EQ(JsonEscape("caf\xc3\xa9"), "\"caf\xc3\xa9\"");             // valid UTF-8 kept
  EXPECT_EQ(JsonEscape("bad\xff\xc3"), "\"bad\\ufffd\\ufffd\"");       // invalid bytes replaced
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
  const std::string line =
      LogEvent("rpc").Add("peer", "ipv4:\"x\"").Add("ms", 1.5).Add("n", 3).Add("ok", true).Render();
  EXPECT_EQ(line, R"({"event":"rpc","peer":"ipv4:\"x\"","ms":1.5,"n":3,"ok":true})");
  ConfigureLogging(false);
  EXPECT_EQ(LogEvent("rpc").Add("n", 3).Render(), "rpc n=3");
}

}  // namespace
}  // namespace relayplan::server
