// Fewest-hop clusters: serving the goals of clusters too big for the team
// (issue 12, "goals served with small teams").
//
// The paper's tree (relay_tree_builder.h) places each chain along the Voronoi
// path to its x_mc, and a cluster whose relays + 1 visitor exceed the usable
// robots is removed (core/team, PruneClustersForTeam): all of its goals become
// unserved "team too small", even those a shorter chain could reach. Under
// line of sight no plan serves a goal g with more than M robots' worth of
// hops: a service needs a robot on g and a chain of robots standing still
// that joins g to the BS by links (DESIGN.md "Mission semantics"), so it needs
// at least hops(g) robots, hops(g) being the fewest links from the BS to g
// through reachable free cells. Every goal with hops(g) <= M can be served by
// M robots, and this stage makes clusters that do so.
//
// ComputeHopTree: breadth-first search over links from the BS, layer by
// layer, up to `max_hops`. Each layer is expanded in ascending (BS geodesic
// distance, cell index) order and a cell's parent is the first cell of the
// previous layer linked to it, so every cell's fewest-hop chain is made of the
// cells nearest the BS that such a chain can use, and the chains form one tree
// (chains to nearby cells share their posts).
//
// AddFewestHopClusters: on a tree already pruned for M usable robots, takes
// the goals unserved "team too small" and, with the greedy rule of the paper's
// Sect. 4.1 restricted to cells the team can hold, picks x_mc cells among the
// cells with 1 <= hops <= M - 1: the cell linked to the most goals still
// without a cluster (ties: fewer hops, then the smaller BS distance, then the
// smaller cell index). Each pick becomes a new cluster appended to the tree
// (id = its index): its goals are those linked to it, its chain the pick's
// fewest-hop chain (BS -> x_mc, x_mc excluded: hops(x_mc) - 1 relays), so it
// needs hops(x_mc) + 1 <= M robots. Goals linked to no such cell (hops(g) > M)
// stay unserved "team too small". The result is the hop bound exactly: a goal
// is served iff hops(g) <= M.
//
// What the tree then holds: the paper's clusters the team fits (unchanged,
// Voronoi-path chains) followed by the fewest-hop clusters. Both pass
// ValidateRelayTree (a fewest-hop chain links and skips no position: a link
// two or more places ahead would be a shorter chain); ValidateChainPlacement
// (the Voronoi rule) holds for BuildRelayTree's clusters only. The clusters'
// goal counts no longer decrease with the id beyond the paper's clusters.
//
// Cost: one LinkedRuns per cell of layers 0 .. M - 2 (the search), one per
// goal cell left out, and per pick a scan of the candidate cells; the search
// is memoised (HopTreeMemo).
// Thread safety: thread-safe (the memo is locked).
#ifndef RELAYPLAN_CORE_RELAY_FEWEST_HOP_CLUSTERS_H_
#define RELAYPLAN_CORE_RELAY_FEWEST_HOP_CLUSTERS_H_

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/comm/communication_model.h"
#include "core/common/stop_condition.h"
#include "core/grid/occupancy_grid.h"
#include "core/relay/relay_tree.h"

namespace relayplan {

struct HopTree {
  // Per cell: the fewest links from the BS (0 at the BS), -1 when the cell is
  // not a reachable free cell or needs more than max_hops.
  std::vector<int32_t> hops;
  // Per cell: the position before it on its fewest-hop chain, -1 at the BS
  // and where hops is -1.
  std::vector<CellIndex> parent;
};

// The search's effort limit: linked cells it may visit (over all its
// LinkedRuns). The embedded office map's whole search (range 10 m) visits
// about 10^8; a 0.05 m map with a 10 m range visits far more per layer, and
// there the stage gives up (deterministically, whatever the machine) rather
// than spend the request's budget.
inline constexpr int64_t kDefaultHopSearchEffort = int64_t{400} << 20;

// `base_station_distance`: the speed-1 field from the BS (metres, row-major,
// +infinity where unreachable); it decides reachability and the expansion
// order. `max_hops` >= 0. ResourceExhausted when the search would visit more
// than `effort` linked cells; DeadlineExceeded / Cancelled from `stop`.
[[nodiscard]] absl::StatusOr<HopTree> ComputeHopTree(const OccupancyGrid& grid, const CommunicationModel& model,
                                                     CellIndex base_station,
                                                     absl::Span<const float> base_station_distance, int max_hops,
                                                     const StopCondition& stop = StopCondition(),
                                                     int64_t effort = kDefaultHopSearchEffort);

// ComputeHopTree memoised: the last kHopTreeMemoEntries searches (key: map
// digest, blocking rule, BS cell, range, max_hops, effort) holding at most
// 64 MiB together (8 bytes per cell), least recently used evicted first.
// The search is a function of that key (the BS field is too), so a hit is
// the same tree; it saves the search for every strategy and request on one
// map, BS and team size (the eval runner asks 18 times per instance). A
// search with fewer hops than a finished one of the same key is that one cut
// at max_hops (the same tree: each layer is made from the one before alone),
// so AUTO's smaller teams search once. Errors from `stop` are not kept.
// The planner keeps one beside its fields (FieldCache::Companion), so a warm
// cache has it warm and a new cache starts cold. Thread-safe.
inline constexpr int kHopTreeMemoEntries = 8;
class HopTreeMemo {
 public:
  HopTreeMemo();
  ~HopTreeMemo();
  HopTreeMemo(const HopTreeMemo&) = delete;
  HopTreeMemo& operator=(const HopTreeMemo&) = delete;

  // ComputeHopTree's result for these arguments, from the memo when it has
  // it. Same status codes as ComputeHopTree.
  [[nodiscard]] absl::StatusOr<std::shared_ptr<const HopTree>> Search(
      const OccupancyGrid& grid, const CommunicationModel& model, CellIndex base_station,
      absl::Span<const float> base_station_distance, int max_hops, const StopCondition& stop = StopCondition(),
      int64_t effort = kDefaultHopSearchEffort);

 private:
  struct Entry;
  std::mutex mutex_;
  std::list<Entry> entries_;  // most recent first
};

// The fewest-hop chain of `cell` in `hop_tree`: BS -> cell, both excluded.
// Precondition: hop_tree.hops[cell] >= 1.
[[nodiscard]] std::vector<CellIndex> FewestHopChain(const HopTree& hop_tree, CellIndex cell);

// Adds fewest-hop clusters to `tree` (pruned for `usable_robots` robots, so
// every cluster fits) for its goals unserved "team too small"; returns how
// many were added. `base_station_distance` as for ComputeHopTree, on the
// tree's grid. When the search exceeds `effort` (ComputeHopTree) nothing is
// added and the result is 0. InvalidArgument when the field does not match
// the grid; DeadlineExceeded / Cancelled from `stop` (the tree is then
// unchanged).
// The search is `memo`'s (null: searched for this call alone).
[[nodiscard]] absl::StatusOr<int> AddFewestHopClusters(const OccupancyGrid& grid, const CommunicationModel& model,
                                                       absl::Span<const float> base_station_distance,
                                                       int usable_robots, RelayTree& tree,
                                                       const StopCondition& stop = StopCondition(),
                                                       int64_t effort = kDefaultHopSearchEffort,
                                                       HopTreeMemo* memo = nullptr);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_RELAY_FEWEST_HOP_CLUSTERS_H_
