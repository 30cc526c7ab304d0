// BuildRelayTree: the first half of the paper's Algorithm 1 (lines 1–3,
// Sect. 4.1–4.2) exactly as DESIGN.md's "Relay tree" defines it.
//
// 1. Each goal is classified, in this order: outside the map, on a blocked
//    cell, unreachable from the BS (its free cell is not 4-connected to the
//    BS cell, i.e. infinite in the BS's speed-1 field), linked directly to the
//    BS (cluster 0, no relays), or needing relays.
// 2. The coverage area of a goal needing relays is every free cell reachable
//    from the BS that is linked to it under the communication model. A goal
//    with an empty area is unserved, "not coverable". Under the line-of-sight
//    model this cannot happen for a reachable goal (a free cell is linked to
//    itself), so the reason only arises with other models; the tests use one.
// 3. Greedy maximum connectivity: repeatedly pick the cell covered by the most
//    goals not yet connected; ties go to the smaller geodesic distance from
//    the BS (the speed-1 field, metres), then to the smaller cell index. Each
//    pick `x_mc` takes the goals it covers as the next cluster (ids follow
//    the base-station cluster, which comes first when present). Implemented as lazy greedy over a max-heap: counts only decrease, so a
//    popped entry whose count is current is the true maximum.
// 4. The chain of cluster k follows the Voronoi path (the descent, from x_mc
//    to the BS, of the field from the BS with speed = distance to obstacles),
//    placed outward from the BS: starting at the BS, while x_mc is not linked
//    to the last relay (the BS at first), the next relay is the path point
//    farthest toward x_mc (anywhere between the last relay and x_mc) that is
//    linked to the last relay. The chain lists those relays BS → x_mc, x_mc
//    excluded; the cluster needs len(chain) + 1 relay robots. Descents that
//    meet coincide from there to the BS, so two clusters' paths share a
//    prefix from the BS, and their chains share every relay up to the first
//    one that either chain places beyond that prefix (each relay depends
//    only on the previous one and the path; a relay whose farthest linked
//    point lies on the prefix for both paths is the same cell). Until 2026-12
//    chains were placed from x_mc toward the BS, which gave chains sharing a
//    corridor different cells.
//
// Guarantees (checked by ValidateRelayTree and the property tests): every
// served goal is linked to its cluster's x_mc (or to the BS for cluster 0);
// consecutive chain positions, the first relay and the BS, and the last relay
// and x_mc are linked, and no position of BS, chain, x_mc is linked to one two
// or more places further on (ValidateChainPlacement checks the rule itself
// against the Voronoi paths); every relay position is a free cell reachable from the
// BS; every coverable goal is in exactly one cluster; the clusters' goal
// counts never increase with k.
//
// Complexity: three fields (BS speed-1, obstacle distance, BS clearance), one
// coverage area per goal needing relays (O(range²) each) taken as runs of
// cells (CommunicationModel::LinkedRuns): the initial counts come from the
// runs' ends (difference arrays) when the areas hold more than four times
// the grid's cells, cell by cell otherwise, and a connected goal's weight is
// subtracted run by run; runs are kept up to
// RelayTreeFields::stored_run_budget and swept again beyond it. The areas
// may be swept and counted on several threads (BuildRelayTreeFromFields).
// The greedy
// is O(C log C) over the C covered cells (a bucket is sorted when the greedy
// reaches it, its stale entries moved down first), and per cluster a path
// descent plus O(path · hops) distance checks with a line-of-sight test per
// candidate.
//
// Thread safety: BuildRelayTree is re-entrant; the field cache it uses is
// thread-safe.
#ifndef RELAYPLAN_CORE_RELAY_RELAY_TREE_BUILDER_H_
#define RELAYPLAN_CORE_RELAY_RELAY_TREE_BUILDER_H_

#include <functional>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/comm/communication_model.h"
#include "core/common/geometry.h"
#include "core/common/stop_condition.h"
#include "core/common/thread_pool.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

class FieldCache;

inline constexpr double kDefaultCommRangeM = 10.0;
// 96 MiB of coverage runs: every area of 5000 goals at 200 cells' range on
// the large scenario (about 6.1 M runs).
inline constexpr int64_t kDefaultStoredRunBudget = int64_t{8} << 20;

struct RelayTreeRequest {
  Point2 base_station;      // metres, map frame
  std::vector<Goal> goals;  // ids unique and non-empty
};

// Checks a request against a grid without computing anything. InvalidArgument
// naming the first offending field ("base_station", "goals[3].position",
// "goals[3].id", "goals", "comm_range_m"): a non-finite coordinate, a BS
// outside the map or on a blocked cell, no goals, an empty or duplicate goal
// id, a range that is not finite or shorter than one cell diagonal (chains
// along a path could not link).
[[nodiscard]] absl::Status ValidateRelayTreeRequest(const OccupancyGrid& grid, const RelayTreeRequest& request,
                                                    const CommunicationModel& model);

// Builds the relay tree. Fields come from `cache` (computed once per map and
// BS). Status codes: InvalidArgument as ValidateRelayTreeRequest;
// DeadlineExceeded / Cancelled when `stop` fires; Internal for a broken
// invariant (a descent that fails). On grids of 2^20 cells or more, with a
// `pool` that has a worker free, the clearance field is marched, complete,
// by that worker while the calling thread builds (with many goals - their
// areas over 100 times the grid's cells - the march pauses while the
// coverage is swept and ends during the greedy); the coverage areas are
// swept and counted as BuildRelayTreeFromFields does with the same `pool`.
// The tree is the same as on one thread; no thread is started by the call.
[[nodiscard]] absl::StatusOr<RelayTree> BuildRelayTree(const OccupancyGrid& grid, const RelayTreeRequest& request,
                                                       const CommunicationModel& model, FieldCache& cache,
                                                       const StopCondition& stop = StopCondition(),
                                                       ThreadPool* pool = nullptr);

// The fields the construction reads, for callers that hold them already
// (and for tests with hand-made fields).
struct RelayTreeFields {
  // Speed-1 distance from the BS, metres, row-major; +infinity unreachable.
  absl::Span<const float> base_station_distance;
  // The Voronoi path from a free reachable cell to the BS: cells from `from`
  // (first) to the BS cell (last), consecutive cells 8-adjacent. Called from
  // several threads at once when the construction is given a pool.
  std::function<absl::StatusOr<std::vector<CellIndex>>(CellIndex from)> voronoi_path;
  // Optional: work that makes later voronoi_path calls cheaper (BuildRelayTree
  // completes the clearance field), run on a free worker of the pool while
  // the calling thread runs the greedy; not run without one.
  std::function<void()> prepare_paths;
  // At most this many coverage runs (CommunicationModel::LinkedRuns, 12
  // bytes each) are kept between counting and the greedy; the areas beyond
  // it are swept again when their goals are taken. The tree is the same
  // whatever the budget.
  int64_t stored_run_budget = kDefaultStoredRunBudget;
};

// With a `pool`, the coverage areas (step 2, their initial counts and the
// stored runs) are swept by the calling thread and up to three of the pool's
// workers, each taking the next goal cell; the greedy (step 3) runs on the
// calling thread, and the chains (step 4, one per cluster) on the threads
// again. The tree is exactly the one-thread tree: counts are sums, whichever
// thread adds an area, the greedy reads only them (which areas are stored
// within the budget may depend on timing), and a chain depends only on its
// x_mc; a failure is the first in the one-thread order. Each thread but
// the caller holds its own counts while sweeping: 8 bytes per grid cell (4
// when the areas are few). Same status codes as BuildRelayTree; the threads
// honour `stop` every 32 goal cells each and before each chain.
[[nodiscard]] absl::StatusOr<RelayTree> BuildRelayTreeFromFields(const OccupancyGrid& grid,
                                                                 const RelayTreeRequest& request,
                                                                 const CommunicationModel& model,
                                                                 const RelayTreeFields& fields,
                                                                 const StopCondition& stop = StopCondition(),
                                                                 ThreadPool* pool = nullptr);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_RELAY_RELAY_TREE_BUILDER_H_
