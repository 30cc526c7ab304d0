// StageTiming and StageTimer: the wall time and field-cache traffic of one
// pipeline stage, as every response's Metrics reports them.
//
// Stage names (the wire's Metrics.stages[].stage), in pipeline order:
// "relay_tree", "fewest_hop_clusters" (only when clusters too big for the
// team were removed: core/relay/fewest_hop_clusters.h), "cluster_costs" (the travel table: the cluster costs and every
// trip's cost), "order", "execute", "validate_plan", and "auto" (AUTO's 17
// strategies, each ordered, executed and validated; with LS too), and
// "local_search" (LS: S1…S8 and the search). The server adds
// "validate" (the request) in front.
//
// Thread safety: a StageTimer is used by one thread; the counters it reads
// are a thread-safe snapshot (the cache is shared by concurrent calls, so
// under load the counts include their lookups too).
#ifndef RELAYPLAN_CORE_COMMON_STAGE_TIMING_H_
#define RELAYPLAN_CORE_COMMON_STAGE_TIMING_H_

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace relayplan {

inline constexpr char kStageRelayTree[] = "relay_tree";
inline constexpr char kStageFewestHopClusters[] = "fewest_hop_clusters";
inline constexpr char kStageClusterCosts[] = "cluster_costs";
inline constexpr char kStageOrder[] = "order";
inline constexpr char kStageExecute[] = "execute";
inline constexpr char kStageValidatePlan[] = "validate_plan";
inline constexpr char kStageAuto[] = "auto";
inline constexpr char kStageLocalSearch[] = "local_search";

struct StageTiming {
  std::string stage;          // one of the names above
  double milliseconds = 0.0;  // wall time
  int64_t cache_hits = 0;
  int64_t cache_misses = 0;
};

// Cache lookups so far (hits, misses), read at the start and end of a stage.
struct CacheCounts {
  int64_t hits = 0;
  int64_t misses = 0;
};

// Appends the stage's timing to `timings` when it goes out of scope (scope
// it so that it ends before `timings` is moved or returned).
// `counts` (may be empty) reads the cache's counters.
class StageTimer {
 public:
  StageTimer(std::string stage, std::function<CacheCounts()> counts, std::vector<StageTiming>* timings)
      : stage_(std::move(stage)),
        counts_(std::move(counts)),
        timings_(timings),
        start_(std::chrono::steady_clock::now()),
        before_(counts_ ? counts_() : CacheCounts{}) {}
  ~StageTimer() {
    const CacheCounts after = counts_ ? counts_() : CacheCounts{};
    timings_->push_back(StageTiming{
        stage_, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(),
        after.hits - before_.hits, after.misses - before_.misses});
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  std::string stage_;
  std::function<CacheCounts()> counts_;
  std::vector<StageTiming>* timings_;
  std::chrono::steady_clock::time_point start_;
  CacheCounts before_;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_STAGE_TIMING_H_
