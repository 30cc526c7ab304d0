// Tour-solver benchmarks (issue 4 targets, one thread):
//  - BM_ReferenceTour/<instance>: every `.tsp` file in $RELAYPLAN_TSP_DIR
//    (default $RELAYPLAN_SOURCE_DIR/../shared/tsp, then ../shared/tsp), solved
//    as a closed tour by AutoTourSolver with the default 50 ms budget; counters
//    gap_pct (length / reference - 1, reference.csv beside the files), n,
//    length, solve_ms and kicks.
//  - BM_RandomTour/<n>: uniform random points (seed 1), closed and open.
//  - BM_ExactTour/<n>: Held–Karp and branch and bound on random points.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/order/auto_tour_solver.h"
#include "core/order/branch_and_bound_tour_solver.h"
#include "core/order/held_karp_tour_solver.h"
#include "core/order/local_search_tour_solver.h"
#include "tests/benchmark/order/tsplib.h"

namespace relayplan {
namespace {

namespace fs = std::filesystem;

std::string TspDir() {
  if (const char* dir = std::getenv("RELAYPLAN_TSP_DIR")) return dir;
  if (const char* source = std::getenv("RELAYPLAN_SOURCE_DIR")) {
    const std::string candidate = std::string(source) + "/../shared/tsp";
    if (fs::exists(candidate)) return candidate;
  }
  return "../shared/tsp";
}

Eigen::MatrixXd RandomCosts(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Point2> points(n);
  for (Point2& p : points) {
    p.x = static_cast<double>(rng() % 1000000);
    p.y = static_cast<double>(rng() % 1000000);
  }
  return testing::EuclideanCosts(points);
}

// RELAYPLAN_ILS_KICKS_PER_VERTEX and RELAYPLAN_ILS_NEIGHBOURS override the
// heuristic's parameters (a tuning knob; defaults otherwise).
IteratedLocalSearchTourSolver::Parameters HeuristicParameters() {
  IteratedLocalSearchTourSolver::Parameters parameters;
  if (const char* kicks = std::getenv("RELAYPLAN_ILS_KICKS_PER_VERTEX")) parameters.kicks_per_vertex = std::atoll(kicks);
  if (const char* k = std::getenv("RELAYPLAN_ILS_NEIGHBOURS")) parameters.neighbours = std::atoi(k);
  if (const char* k = std::getenv("RELAYPLAN_ILS_KICK_SEGMENT")) parameters.max_kick_segment = std::atoi(k);
  return parameters;
}

void ReferenceTour(benchmark::State& state, const TourProblem* problem, double reference) {
  const AutoTourSolver solver(HeuristicParameters());
  double gap = 0.0, ms = 0.0, kicks = 0.0, length = 0.0;
  int runs = 0;
  for (auto _ : state) {
    auto result = solver.Solve(*problem);
    if (!result.ok()) {
      state.SkipWithError(std::string(result.status().message()).c_str());
      return;
    }
    ++runs;
    length = result->cost;
    gap += 100.0 * (result->cost / reference - 1.0);
    ms += std::chrono::duration<double, std::milli>(result->elapsed).count();
    kicks += static_cast<double>(result->effort);
  }
  state.counters["n"] = static_cast<double>(problem->costs.rows());
  state.counters["gap_pct"] = gap / runs;
  state.counters["solve_ms"] = ms / runs;
  state.counters["kicks"] = kicks / runs;
  state.counters["length"] = length;
  state.counters["reference"] = reference;
}

void BM_RandomTour(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TourProblem problem{RandomCosts(n, 1), state.range(1) ? TourKind::kOpenPath : TourKind::kClosed};
  const AutoTourSolver solver(HeuristicParameters());
  double ms = 0.0;
  int runs = 0;
  for (auto _ : state) {
    auto result = solver.Solve(problem);
    benchmark::DoNotOptimize(result);
    ms += std::chrono::duration<double, std::milli>(result->elapsed).count();
    ++runs;
  }
  state.counters["solve_ms"] = ms / runs;
}
BENCHMARK(BM_RandomTour)->ArgsProduct({{100, 500}, {0, 1}})->ArgNames({"n", "open"})->Unit(benchmark::kMillisecond);

template <typename Solver>
void BM_ExactTour(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const TourProblem problem{RandomCosts(n, 7), TourKind::kClosed};
  const Solver solver;
  TourOptions options;
  options.time_budget = std::chrono::seconds(10);
  bool optimal = true;
  int64_t effort = 0;
  for (auto _ : state) {
    auto result = solver.Solve(problem, options);
    benchmark::DoNotOptimize(result);
    optimal = optimal && result->proven_optimal;
    effort = result->effort;
  }
  state.counters["proven_optimal"] = optimal ? 1 : 0;
  state.counters["effort"] = static_cast<double>(effort);  // DP states / B&B nodes: deterministic
  state.counters["effort_per_cpu_ms"] =
      benchmark::Counter(static_cast<double>(effort) * static_cast<double>(state.iterations()) / 1000.0,
                         benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_ExactTour, HeldKarpTourSolver)->DenseRange(10, 16, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_ExactTour, BranchAndBoundTourSolver)->DenseRange(12, 20, 4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace relayplan

int main(int argc, char** argv) {
  using namespace relayplan;
  static std::vector<std::unique_ptr<TourProblem>> problems;
  const std::string dir = TspDir();
  const auto references = testing::ReadReferenceLengths(dir + "/reference.csv");
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".tsp") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    const auto na = a.filename().string(), nb = b.filename().string();
    return na.size() != nb.size() ? na.size() < nb.size() : na < nb;
  });
  for (const fs::path& file : files) {
    auto it = references.find(file.filename().string());
    if (it == references.end()) continue;
    auto instance = testing::ReadTsplib(file.string());
    if (!instance.ok()) {
      std::fprintf(stderr, "%s\n", std::string(instance.status().message()).c_str());
      continue;
    }
    problems.push_back(std::make_unique<TourProblem>(TourProblem{testing::EuclideanCosts(instance->points), TourKind::kClosed}));
    benchmark::RegisterBenchmark(("BM_ReferenceTour/" + file.stem().string()).c_str(), ReferenceTour,
                                 problems.back().get(), it->second)
        ->Unit(benchmark::kMillisecond);
  }
  if (files.empty()) std::fprintf(stderr, "no .tsp files in %s (set RELAYPLAN_TSP_DIR)\n", dir.c_str());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
