// Load test (issue 15): C clients x N mixed requests against the real server
// on 127.0.0.1, each client honouring RetryInfo when the server is saturated.
// Asserts that no request is lost (each ends with the outcome its kind
// expects) and that the server's peak RSS stays within its configured caches
// plus a stated allowance; prints p50 / p99 latency, retries and peak RSS.
//
// ctest runs it short (8 x 50, label "load"); the full run is
//   RELAYPLAN_LOAD_CLIENTS=8 RELAYPLAN_LOAD_REQUESTS=500 build/tests/integration/load_test
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "google/rpc/error_details.pb.h"
#include "gtest/gtest.h"
#include "tests/integration/planning_scenarios.h"
#include "tests/integration/server_process.h"

namespace relayplan {
namespace {

using ::relayplan::testing::ContextWithDeadline;
using ::relayplan::testing::DefaultMapMessage;
using ::relayplan::testing::DefaultScenario;
using ::relayplan::testing::ServerProcess;

int EnvInt(const char* name, int fallback) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return fallback;
  return std::max(1, std::atoi(value));
}

// Peak resident set of a process (VmHWM), bytes; 0 when unreadable.
int64_t PeakRssBytes(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::atoll(line.c_str() + 6) * 1024;
  }
  return 0;
}

// A random 48 x 48 room grid with a few walls, never sent before: each one is
// decoded, hashed and cached by the server.
relayplan::v1::OccupancyGrid FreshGrid(std::mt19937_64& random) {
  relayplan::v1::OccupancyGrid grid;
  grid.set_width(48);
  grid.set_height(48);
  grid.set_resolution_m(0.25);
  std::string data(48 * 48, '\0');
  for (int wall = 0; wall < 4; ++wall) {
    const int x = static_cast<int>(random() % 40) + 4;
    for (int y = 0; y < 40; ++y) data[y * 48 + x] = static_cast<char>(100);
  }
  data[47] = static_cast<char>(random() % 100);  // makes each grid's digest its own
  grid.set_data(data);
  return grid;
}

enum class Kind { kPlan, kPlanAuto, kTreeOrderAllocate, kValidateFreshGrid, kBadRequest, kByDigest };
constexpr Kind kMix[] = {Kind::kPlan,     Kind::kTreeOrderAllocate, Kind::kValidateFreshGrid, Kind::kPlan,
                         Kind::kByDigest, Kind::kBadRequest,        Kind::kPlan,              Kind::kPlanAuto};

struct Tally {
  std::mutex mutex;
  std::vector<double> latencies_ms;
  std::vector<std::string> lost;  // what went wrong, per lost request
  std::atomic<int64_t> retries{0};
  std::atomic<int64_t> calls{0};
};

class LoadClient {
 public:
  LoadClient(std::shared_ptr<grpc::Channel> channel, Tally& tally, uint64_t seed)
      : stub_(relayplan::v1::DeploymentPlanner::NewStub(channel)), tally_(tally), random_(seed) {}

  void Run(int requests, int client) {
    for (int i = 0; i < requests; ++i) {
      const Kind kind = kMix[(i + client) % std::size(kMix)];
      const auto start = std::chrono::steady_clock::now();
      const std::string problem = One(kind, i);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard<std::mutex> lock(tally_.mutex);
      tally_.latencies_ms.push_back(ms);
      if (!problem.empty()) tally_.lost.push_back(absl::StrCat("client ", client, " request ", i, ": ", problem));
    }
  }

 private:
  // Calls `call(context)` until it is not RESOURCE_EXHAUSTED, sleeping what
  // the server's RetryInfo says between attempts, as long as the request's
  // whole budget (kRequestBudget from its first attempt, as a caller's
  // deadline would be) allows: a count of attempts lost requests whenever
  // the machine was slow enough that one solve outlasted them.
  template <typename Call>
  grpc::Status WithRetries(Call call) {
    constexpr std::chrono::seconds kRequestBudget(120);
    const auto first_attempt = std::chrono::steady_clock::now();
    for (;;) {
      const auto left = kRequestBudget - (std::chrono::steady_clock::now() - first_attempt);
      auto context = ContextWithDeadline(std::chrono::duration_cast<std::chrono::milliseconds>(left));
      ++tally_.calls;
      const grpc::Status status = call(*context);
      if (status.error_code() != grpc::StatusCode::RESOURCE_EXHAUSTED) return status;
      ++tally_.retries;
      std::chrono::milliseconds delay(50);
      if (const auto wire = ParseRpcStatus(status.error_details())) {
        if (const auto retry = FindDetail<google::rpc::RetryInfo>(*wire)) {
          delay = std::chrono::milliseconds(retry->retry_delay().seconds() * 1000 +
                                            retry->retry_delay().nanos() / 1000000);
        }
      }
      if (std::chrono::steady_clock::now() - first_attempt + delay >= kRequestBudget) return status;
      std::this_thread::sleep_for(delay);
    }
  }

  static std::string Unexpected(const char* what, const grpc::Status& status) {
    return absl::StrCat(what, ": code ", status.error_code(), " ", status.error_message());
  }

  std::string One(Kind kind, int index) {
    const int goals = 10 + static_cast<int>(random_() % 30);
    const int robots = 4 + static_cast<int>(random_() % 8);
    const uint64_t seed = random_();
    switch (kind) {
      case Kind::kPlan:
      case Kind::kPlanAuto:
      case Kind::kByDigest: {
        relayplan::v1::PlanDeploymentRequest request =
            DefaultScenario(goals, robots, seed,
                            kind == Kind::kPlanAuto ? relayplan::v1::STRATEGY_AUTO
                            : index % 2 == 0        ? relayplan::v1::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS
                                                    : relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE,
                            /*send_grid=*/kind != Kind::kByDigest);
        relayplan::v1::PlanDeploymentResponse response;
        grpc::Status status = WithRetries([&](grpc::ClientContext& c) { return stub_->PlanDeployment(&c, request, &response); });
        if (kind == Kind::kByDigest && status.error_code() == grpc::StatusCode::FAILED_PRECONDITION) {
          *request.mutable_map()->mutable_grid() = DefaultMapMessage();  // MAP_NOT_CACHED: resend the grid once
          status = WithRetries([&](grpc::ClientContext& c) { return stub_->PlanDeployment(&c, request, &response); });
        }
        if (!status.ok()) return Unexpected("PlanDeployment", status);
        if (response.plan().services_size() + response.plan().unserved_size() != goals) {
          return absl::StrCat("PlanDeployment: ", response.plan().services_size(), " services and ",
                              response.plan().unserved_size(), " unserved for ", goals, " goals");
        }
        return "";
      }
      case Kind::kTreeOrderAllocate: {
        const relayplan::v1::PlanDeploymentRequest scenario =
            DefaultScenario(goals, robots, seed, relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE, true);
        relayplan::v1::ComputeRelayTreeRequest tree_request;
        *tree_request.mutable_map() = scenario.map();
        *tree_request.mutable_base_station() = scenario.base_station();
        *tree_request.mutable_goals() = scenario.goals();
        relayplan::v1::ComputeRelayTreeResponse tree;
        grpc::Status status =
            WithRetries([&](grpc::ClientContext& c) { return stub_->ComputeRelayTree(&c, tree_request, &tree); });
        if (!status.ok()) return Unexpected("ComputeRelayTree", status);
        relayplan::v1::OrderClustersRequest order_request;
        *order_request.mutable_map() = scenario.map();
        *order_request.mutable_tree() = tree.tree();
        *order_request.mutable_robots() = scenario.robots();
        order_request.set_strategy(relayplan::v1::STRATEGY_C3_RELAY_LEVEL_MOST_PRIMARIES);
        relayplan::v1::OrderClustersResponse order;
        status = WithRetries([&](grpc::ClientContext& c) { return stub_->OrderClusters(&c, order_request, &order); });
        if (!status.ok()) return Unexpected("OrderClusters", status);
        relayplan::v1::AllocateRequest allocate_request;
        *allocate_request.mutable_map() = scenario.map();
        *allocate_request.mutable_tree() = order.tree();
        *allocate_request.mutable_order() = order.order();
        *allocate_request.mutable_robots() = scenario.robots();
        allocate_request.set_service_time_s(2.0);
        relayplan::v1::AllocateResponse plan;
        status = WithRetries([&](grpc::ClientContext& c) { return stub_->Allocate(&c, allocate_request, &plan); });
        if (!status.ok()) return Unexpected("Allocate", status);
        return "";
      }
      case Kind::kValidateFreshGrid: {
        relayplan::v1::ComputeRelayTreeRequest request;
        *request.mutable_map()->mutable_grid() = FreshGrid(random_);
        request.mutable_base_station()->set_x(0.5);
        request.mutable_base_station()->set_y(11.5);
        relayplan::v1::Goal* goal = request.add_goals();
        goal->mutable_position()->set_x(11.0);
        goal->mutable_position()->set_y(11.5);
        request.set_validate_only(true);
        relayplan::v1::ComputeRelayTreeResponse response;
        const grpc::Status status =
            WithRetries([&](grpc::ClientContext& c) { return stub_->ComputeRelayTree(&c, request, &response); });
        return status.ok() ? "" : Unexpected("validate-only ComputeRelayTree", status);
      }
      case Kind::kBadRequest: {
        relayplan::v1::PlanDeploymentRequest request =
            DefaultScenario(goals, robots, seed, relayplan::v1::STRATEGY_S1_CLUSTER_DISTANCE, true);
        request.mutable_goals(0)->mutable_position()->set_x(std::nan(""));
        relayplan::v1::PlanDeploymentResponse response;
        const grpc::Status status =
            WithRetries([&](grpc::ClientContext& c) { return stub_->PlanDeployment(&c, request, &response); });
        if (status.error_code() != grpc::StatusCode::INVALID_ARGUMENT) return Unexpected("bad request", status);
        return "";
      }
    }
    return "unknown kind";
  }

  std::unique_ptr<relayplan::v1::DeploymentPlanner::Stub> stub_;
  Tally& tally_;
  std::mt19937_64 random_;
};

double Percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t index = std::min(values.size() - 1, static_cast<size_t>(fraction * (values.size() - 1) + 0.5));
  return values[index];
}

TEST(LoadTest, MixedRequestsFromConcurrentClientsAreAllAnswered) {
  const int clients = EnvInt("RELAYPLAN_LOAD_CLIENTS", 8);
  const int requests = EnvInt("RELAYPLAN_LOAD_REQUESTS", relayplan::testing::kSanitized ? 10 : 50);
  constexpr int64_t kCacheBytes = int64_t{128} << 20;
  constexpr int64_t kMapCacheBytes = int64_t{32} << 20;
  constexpr int kSolves = 2;
  constexpr int64_t kRequestMemoryBytes = int64_t{64} << 20;  // per solve (--request_memory_bytes)
  // Beyond the caches and the per-request budgets: the process itself
  // (~30 MiB), buffers outside the budget (AUTO's executions, responses),
  // requests held by gRPC's threads while they wait, and the freed memory the
  // allocator keeps for reuse (core/common/allocator_tuning.h).
  constexpr int64_t kAllowanceBytes = int64_t{128} << 20;
  ServerProcess server({absl::StrCat("--max_concurrent_solves=", kSolves), "--retry_delay_ms=20",
                        absl::StrCat("--cache_bytes=", kCacheBytes), absl::StrCat("--map_cache_bytes=", kMapCacheBytes),
                        absl::StrCat("--request_memory_bytes=", kRequestMemoryBytes)},
                       /*metrics=*/false);
  ASSERT_TRUE(server.ok()) << server.log();
  const grpc::ChannelArguments arguments = [] {
    grpc::ChannelArguments a;
    a.SetMaxReceiveMessageSize(64 << 20);
    return a;
  }();
  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      // One channel per client, as separate fleet managers would have.
      grpc::ChannelArguments own = arguments;
      own.SetInt("relayplan.load_client", c);
      LoadClient client(grpc::CreateCustomChannel(server.address(), grpc::InsecureChannelCredentials(), own),
                        tally, 1000 + c);
      client.Run(requests, c);
    });
  }
  for (std::thread& thread : threads) thread.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int64_t peak_rss = PeakRssBytes(server.pid());

  EXPECT_TRUE(tally.lost.empty()) << tally.lost.size() << " lost, first: " << tally.lost.front();
  EXPECT_EQ(tally.latencies_ms.size(), static_cast<size_t>(clients) * requests);
  ASSERT_GT(peak_rss, 0);
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // ASan's shadow memory and quarantine keep freed blocks resident (676 MiB at
  // 8 x 10 where the release build peaks near 320 MiB), TSan's shadow and
  // history cost several times the program's own memory: the bound is the
  // release build's, the sanitized run only reports the peak.
  constexpr bool kCheckPeakRss = false;
#else
  constexpr bool kCheckPeakRss = true;
#endif
  if (kCheckPeakRss) {
    EXPECT_LE(peak_rss, kCacheBytes + kMapCacheBytes + kSolves * kRequestMemoryBytes + kAllowanceBytes);
  }
  std::printf("load: %d clients x %d requests in %.1f s: p50 %.1f ms, p99 %.1f ms, max %.1f ms; %lld calls, "
              "%lld retries after RESOURCE_EXHAUSTED; server peak RSS %.1f MiB (caches %lld + %lld MiB, %d x %lld MiB "
              "request budget)\n",
              clients, requests, seconds, Percentile(tally.latencies_ms, 0.5), Percentile(tally.latencies_ms, 0.99),
              Percentile(tally.latencies_ms, 1.0), static_cast<long long>(tally.calls.load()),
              static_cast<long long>(tally.retries.load()), peak_rss / 1048576.0,
              static_cast<long long>(kCacheBytes >> 20), static_cast<long long>(kMapCacheBytes >> 20), kSolves,
              static_cast<long long>(kRequestMemoryBytes >> 20));
}

}  // namespace
}  // namespace relayplan
