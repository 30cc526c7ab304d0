// Linear assignment on the shapes of issue 5's target (scipy's
// linear_sum_assignment on this machine: 0.12 ms for 50×500, 1.2–1.6 ms for
// 200×200, 12–17 ms for 500×500). Costs are uniform on [0, 1) or Euclidean
// distances between uniform random points in the unit square (robots ×
// tasks); the time includes the copy and validation of the matrix.
//
// Run (Release build):
//   build-allocate-release/tests/benchmark/allocate/allocate_linear_assignment_benchmark
//       --benchmark_repetitions=15 --benchmark_report_aggregates_only=true
#include <random>

#include "benchmark/benchmark.h"
#include "core/allocate/linear_assignment.h"
#include "core/allocate/relay_priority.h"

namespace relayplan {
namespace {

enum CostKind : int64_t { kUniform = 0, kEuclidean = 1 };

Eigen::MatrixXd MakeCosts(int rows, int cols, int64_t kind, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::MatrixXd costs(rows, cols);
  if (kind == kUniform) {
    for (int c = 0; c < cols; ++c) {
      for (int r = 0; r < rows; ++r) costs(r, c) = unit(rng);
    }
    return costs;
  }
  Eigen::MatrixX2d robots(rows, 2);
  Eigen::MatrixX2d tasks(cols, 2);
  for (int r = 0; r < rows; ++r) robots.row(r) << unit(rng), unit(rng);
  for (int c = 0; c < cols; ++c) tasks.row(c) << unit(rng), unit(rng);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) costs(r, c) = (robots.row(r) - tasks.row(c)).norm();
  }
  return costs;
}

// Cycles through a few instances so that one lucky matrix does not decide.
void BM_SolveLinearAssignment(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  constexpr int kInstances = 8;
  std::vector<Eigen::MatrixXd> instances;
  for (int k = 0; k < kInstances; ++k) instances.push_back(MakeCosts(rows, cols, state.range(2), 1000 + k));
  int next = 0;
  for (auto _ : state) {
    auto result = SolveLinearAssignment(instances[next]);
    benchmark::DoNotOptimize(result);
    if (!result.ok()) state.SkipWithError("assignment failed");
    next = (next + 1) % kInstances;
  }
  state.SetLabel(state.range(2) == kUniform ? "uniform" : "euclidean");
}
BENCHMARK(BM_SolveLinearAssignment)
    ->ArgNames({"rows", "cols", "euclid"})
    ->Args({50, 500, kUniform})
    ->Args({50, 500, kEuclidean})
    ->Args({500, 50, kUniform})
    ->Args({200, 200, kUniform})
    ->Args({200, 200, kEuclidean})
    ->Args({500, 500, kUniform})
    ->Args({500, 500, kEuclidean})
    ->Unit(benchmark::kMillisecond);

// The allocation of one cluster: 50 robots, 10 relay positions, 300 goals.
void BM_AssignWithRelayPriority(benchmark::State& state) {
  const Eigen::MatrixXd relay = MakeCosts(50, 10, kEuclidean, 7);
  const Eigen::MatrixXd primary = MakeCosts(50, 300, kEuclidean, 8);
  for (auto _ : state) {
    auto result = AssignWithRelayPriority(relay, primary);
    benchmark::DoNotOptimize(result);
    if (!result.ok()) state.SkipWithError("assignment failed");
  }
}
BENCHMARK(BM_AssignWithRelayPriority)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace relayplan

