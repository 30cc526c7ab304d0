// DESIGN.md's default scenario (default map, BS centre, 200 goals seed 1,
// 20 robots, C1) planned in-process (core's PlanDeployment, warm cache) and
// through a real relayplan-server on 127.0.0.1 (grid sent once, then the
// digest; warm), through the same service on an in-process channel
// (relayctl --local), and an 8-client load reporting plans/s and p50/p99 latency.
// Targets (DESIGN.md / issue 6): loopback within 1.2x of in-process. The
// plan message benchmarks show the wire share: building, serialising, parsing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "benchmark/benchmark.h"
#include "core/fmm/field_cache.h"
#include "core/planner/planner.h"
#include "proto/api/fleet_conversion.h"
#include "proto/api/grid_conversion.h"
#include "proto/api/plan_conversion.h"
#include "server/json_log.h"
#include "server/server_runner.h"
#include "spdlog/spdlog.h"
#include "tests/integration/planning_scenarios.h"
#include "tests/integration/server_process.h"

namespace relayplan {
namespace {

namespace pb = ::relayplan::v1;
using ::relayplan::testing::ContextWithDeadline;
using ::relayplan::testing::DefaultScenario;
using ::relayplan::testing::ServerProcess;

constexpr int kGoals = 200;
constexpr int kRobots = 20;

PlanRequest InProcessRequest() {
  const pb::PlanDeploymentRequest wire = DefaultScenario(kGoals, kRobots, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS,
                                                         false);
  PlanRequest request;
  request.base_station = api::FromProto(wire.base_station());
  api::ViolationCollector violations;
  request.goals = *api::FromProto(wire.goals(), "goals", violations);
  request.robots = *api::FromProto(wire.robots(), "robots", violations);
  request.strategy = Strategy::kC1RelayLevelLowestChains;
  request.range_m = 10.0;
  request.mission.speed_mps = 0.2;
  return request;
}

void BM_InProcessWarm(benchmark::State& state) {
  FieldCache cache(FieldCacheOptions{int64_t{512} << 20});
  const PlanRequest request = InProcessRequest();
  (void)PlanDeployment(DefaultMap(), request, cache).value();  // warm
  for (auto _ : state) {
    auto result = PlanDeployment(DefaultMap(), request, cache);
    if (!result.ok()) state.SkipWithError(std::string(result.status().message()).c_str());
    benchmark::DoNotOptimize(result);
  }
}
BENCHMARK(BM_InProcessWarm)->Unit(benchmark::kMillisecond)->UseRealTime();

// Where loopback time goes besides planning: the default plan's message
// built (ToProto), serialised, and parsed on the heap and on an arena.
const pb::Plan& DefaultPlanMessage() {
  static const pb::Plan message = [] {
    FieldCache cache;
    const PlanResult result = PlanDeployment(DefaultMap(), InProcessRequest(), cache).value();
    return api::ToProto(result.plan, result.tree, result.strategy);
  }();
  return message;
}

void BM_PlanToProto(benchmark::State& state) {
  FieldCache cache;
  const PlanResult result = PlanDeployment(DefaultMap(), InProcessRequest(), cache).value();
  for (auto _ : state) benchmark::DoNotOptimize(api::ToProto(result.plan, result.tree, result.strategy));
}
BENCHMARK(BM_PlanToProto)->Unit(benchmark::kMillisecond);

void BM_PlanSerialize(benchmark::State& state) {
  const pb::Plan& message = DefaultPlanMessage();
  std::string bytes;
  for (auto _ : state) {
    bytes.clear();
    message.SerializeToString(&bytes);
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_PlanSerialize)->Unit(benchmark::kMillisecond);

void BM_PlanParse(benchmark::State& state) {
  const std::string bytes = DefaultPlanMessage().SerializeAsString();
  const bool on_arena = state.range(0) != 0;
  for (auto _ : state) {
    if (on_arena) {
      google::protobuf::Arena arena;
      auto* message = google::protobuf::Arena::CreateMessage<pb::Plan>(&arena);
      benchmark::DoNotOptimize(message->ParseFromString(bytes));
    } else {
      pb::Plan message;
      benchmark::DoNotOptimize(message.ParseFromString(bytes));
    }
  }
}
BENCHMARK(BM_PlanParse)->ArgName("arena")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

class Server {
 public:
  static Server& Get() {
    // Destroyed at exit, which stops the process it started (by its pid).
    static Server server;
    return server;
  }
  bool ok() const { return process_.ok(); }
  std::shared_ptr<grpc::Channel> NewChannel() const {
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(64 << 20);
    args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);  // one connection per client
    return grpc::CreateCustomChannel(process_.address(), grpc::InsecureChannelCredentials(), args);
  }

 private:
  Server() : process_({"--max_concurrent_solves=8"}, /*metrics=*/false) {
    if (!process_.ok()) return;
    auto stub = pb::DeploymentPlanner::NewStub(NewChannel());
    pb::PlanDeploymentRequest request = DefaultScenario(kGoals, kRobots, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS,
                                                        true);
    pb::PlanDeploymentResponse response;
    auto context = ContextWithDeadline(std::chrono::seconds(120));
    (void)stub->PlanDeployment(context.get(), request, &response);  // grid cached, fields warm
  }
  ServerProcess process_;
};

void BM_LoopbackWarm(benchmark::State& state) {
  Server& server = Server::Get();
  if (!server.ok()) {
    state.SkipWithError("the server did not start");
    return;
  }
  auto stub = pb::DeploymentPlanner::NewStub(server.NewChannel());
  const pb::PlanDeploymentRequest request =
      DefaultScenario(kGoals, kRobots, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false);
  double server_ms = 0.0;
  for (auto _ : state) {
    pb::PlanDeploymentResponse response;
    auto context = ContextWithDeadline(std::chrono::seconds(120));
    const grpc::Status status = stub->PlanDeployment(context.get(), request, &response);
    if (!status.ok()) state.SkipWithError(status.error_message().c_str());
    server_ms += response.metrics().total_ms();
  }
  state.counters["server_ms"] = benchmark::Counter(server_ms / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_LoopbackWarm)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same call through the service in this process, on an in-process
// channel (what relayctl --local does): the wire without the socket.
void BM_InProcessChannelWarm(benchmark::State& state) {
  server::ConfigureLogging(/*json=*/false);
  spdlog::set_level(spdlog::level::off);  // one line per call otherwise
  server::ServerOptions options;
  options.listen.clear();
  options.drain_delay = std::chrono::milliseconds(0);
  auto server = server::PlannerServer::Start(options);
  if (!server.ok()) {
    state.SkipWithError(std::string(server.status().message()).c_str());
    return;
  }
  auto stub = pb::DeploymentPlanner::NewStub((*server)->InProcessChannel());
  {
    const pb::PlanDeploymentRequest first =
        DefaultScenario(kGoals, kRobots, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, true);
    pb::PlanDeploymentResponse response;
    auto context = ContextWithDeadline(std::chrono::seconds(120));
    (void)stub->PlanDeployment(context.get(), first, &response);  // grid cached, fields warm
  }
  const pb::PlanDeploymentRequest request =
      DefaultScenario(kGoals, kRobots, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false);
  for (auto _ : state) {
    pb::PlanDeploymentResponse response;
    auto context = ContextWithDeadline(std::chrono::seconds(120));
    const grpc::Status status = stub->PlanDeployment(context.get(), request, &response);
    if (!status.ok()) state.SkipWithError(status.error_message().c_str());
  }
}
BENCHMARK(BM_InProcessChannelWarm)->Unit(benchmark::kMillisecond)->UseRealTime();

// 8 clients, each with its own connection, for a fixed number of plans each;
// reports plans/s and latency percentiles.
void BM_EightClientLoad(benchmark::State& state) {
  Server& server = Server::Get();
  if (!server.ok()) {
    state.SkipWithError("the server did not start");
    return;
  }
  const int clients = 8;
  const int per_client = static_cast<int>(state.range(0));
  for (auto _ : state) {
    std::vector<double> latencies_ms;
    std::mutex mutex;
    std::atomic<int> errors{0};
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> threads;
    for (int c = 0; c < clients; ++c) {
      threads.emplace_back([&] {
        auto stub = pb::DeploymentPlanner::NewStub(server.NewChannel());
        const pb::PlanDeploymentRequest request =
            DefaultScenario(kGoals, kRobots, 1, pb::STRATEGY_C1_RELAY_LEVEL_LOWEST_CHAINS, false);
        for (int i = 0; i < per_client; ++i) {
          pb::PlanDeploymentResponse response;
          auto context = ContextWithDeadline(std::chrono::seconds(300));
          const auto t0 = std::chrono::steady_clock::now();
          const grpc::Status status = stub->PlanDeployment(context.get(), request, &response);
          const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          if (!status.ok()) ++errors;
          std::lock_guard<std::mutex> lock(mutex);
          latencies_ms.push_back(ms);
        }
      });
    }
    for (auto& thread : threads) thread.join();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::sort(latencies_ms.begin(), latencies_ms.end());
    const auto percentile = [&](double p) {
      return latencies_ms[std::min(latencies_ms.size() - 1, static_cast<size_t>(p * latencies_ms.size()))];
    };
    state.counters["plans_per_s"] = benchmark::Counter(latencies_ms.size() / seconds);
    state.counters["p50_ms"] = benchmark::Counter(percentile(0.50));
    state.counters["p99_ms"] = benchmark::Counter(percentile(0.99));
    state.counters["errors"] = benchmark::Counter(errors.load());
  }
}
BENCHMARK(BM_EightClientLoad)->Arg(std::getenv("RELAYPLAN_BENCHMARK_SMOKE") != nullptr ? 1 : 10)
    ->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace relayplan

