#include "core/relay/fewest_hop_clusters.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <list>
#include <mutex>
#include <tuple>
#include <utility>

#include "absl/container/flat_hash_map.h"
#include "absl/strings/str_cat.h"

namespace relayplan {
namespace {

constexpr int kStopCheckInterval = 64;

// A cell holding goals left out, and the candidate x_mc cells linked to it.
struct LeftCell {
  CellIndex cell = 0;
  std::vector<int> goals;  // ascending
  std::vector<CellIndex> candidates;
  bool connected = false;
};

}  // namespace

absl::StatusOr<HopTree> ComputeHopTree(const OccupancyGrid& grid, const CommunicationModel& model,
                                       CellIndex base_station, absl::Span<const float> base_station_distance,
                                       int max_hops, const StopCondition& stop, int64_t effort) {
  if (static_cast<int64_t>(base_station_distance.size()) != grid.cell_count()) {
    return absl::InvalidArgumentError("base_station_distance: the field does not match the grid");
  }
  if (base_station < 0 || base_station >= grid.cell_count() || !std::isfinite(base_station_distance[base_station])) {
    return absl::InvalidArgumentError("base_station: not a reachable free cell");
  }
  HopTree tree;
  tree.hops.assign(static_cast<size_t>(grid.cell_count()), -1);
  tree.parent.assign(static_cast<size_t>(grid.cell_count()), -1);
  tree.hops[base_station] = 0;
  std::vector<CellIndex> layer{base_station};
  std::vector<CellIndex> next;
  std::vector<CellRun> runs;
  int expanded = 0;
  int64_t visited = 0;
  for (int32_t hop = 1; hop <= max_hops && !layer.empty(); ++hop) {
    // Nearest the BS first: the first linked cell of the layer is the parent.
    std::sort(layer.begin(), layer.end(), [&](CellIndex a, CellIndex b) {
      return std::tie(base_station_distance[a], a) < std::tie(base_station_distance[b], b);
    });
    next.clear();
    for (const CellIndex from : layer) {
      if (++expanded % kStopCheckInterval == 0 && stop.ShouldStop()) return stop.Status();
      model.LinkedRuns(grid, from, &runs);
      for (const CellRun& run : runs) {
        visited += run.length;
        if (visited > effort) {
          return absl::ResourceExhaustedError(
              absl::StrCat("the fewest-hop search would visit more than ", effort, " linked cells"));
        }
        const CellIndex step = RunStep(grid, run);
        for (int32_t k = 0; k < run.length; ++k) {
          const CellIndex cell = run.first + static_cast<CellIndex>(k) * step;
          if (tree.hops[cell] >= 0 || !std::isfinite(base_station_distance[cell])) continue;
          tree.hops[cell] = hop;
          tree.parent[cell] = from;
          next.push_back(cell);
        }
      }
    }
    layer.swap(next);
  }
  return tree;
}

struct HopTreeMemo::Entry {
  std::string key;  // the search's key but for max_hops
  int max_hops = 0;
  absl::StatusOr<std::shared_ptr<const HopTree>> value;
};

HopTreeMemo::HopTreeMemo() = default;
HopTreeMemo::~HopTreeMemo() = default;

absl::StatusOr<std::shared_ptr<const HopTree>> HopTreeMemo::Search(const OccupancyGrid& grid,
                                                                   const CommunicationModel& model,
                                                                   CellIndex base_station,
                                                                   absl::Span<const float> base_station_distance,
                                                                   int max_hops, const StopCondition& stop,
                                                                   int64_t effort) {
  uint64_t range_bits = 0;
  const double range = model.range_m();
  std::memcpy(&range_bits, &range, sizeof(range_bits));
  const std::string key = absl::StrCat(grid.digest(), "/", static_cast<int>(grid.blocking_rule()), "/", base_station,
                                       "/", range_bits, "/", effort);
  std::shared_ptr<const HopTree> deeper;  // a finished search to more hops
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->key != key) continue;
      if (it->max_hops == max_hops) {
        entries_.splice(entries_.begin(), entries_, it);
        return entries_.front().value;
      }
      if (it->max_hops > max_hops && it->value.ok() && deeper == nullptr) deeper = *it->value;
    }
  }
  absl::StatusOr<std::shared_ptr<const HopTree>> value;
  if (deeper != nullptr) {
    // Layers 1 .. max_hops of a deeper search are this search's (each layer
    // is made from the one before alone), and it stayed within `effort`.
    auto truncated = std::make_shared<HopTree>(*deeper);
    for (size_t c = 0; c < truncated->hops.size(); ++c) {
      if (truncated->hops[c] > max_hops) {
        truncated->hops[c] = -1;
        truncated->parent[c] = -1;
      }
    }
    value = std::shared_ptr<const HopTree>(std::move(truncated));
  } else {
    absl::StatusOr<HopTree> searched =
        ComputeHopTree(grid, model, base_station, base_station_distance, max_hops, stop, effort);
    if (searched.ok()) {
      value = std::shared_ptr<const HopTree>(std::make_shared<const HopTree>(*std::move(searched)));
    } else {
      value = searched.status();
    }
  }
  // hops and parent: 8 bytes per cell.
  const auto bytes = [](const Entry& e) -> int64_t {
    return e.value.ok() ? static_cast<int64_t>((*e.value)->hops.size()) * 8 : 0;
  };
  constexpr int64_t kMaxBytes = int64_t{64} << 20;
  Entry entry{key, max_hops, value};
  if (!value.ok() && !absl::IsResourceExhausted(value.status())) return value;
  if (bytes(entry) > kMaxBytes) return value;
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.push_front(std::move(entry));
  int64_t total = 0;
  for (const Entry& e : entries_) total += bytes(e);
  while (entries_.size() > static_cast<size_t>(kHopTreeMemoEntries) || total > kMaxBytes) {
    total -= bytes(entries_.back());
    entries_.pop_back();
  }
  return value;
}

std::vector<CellIndex> FewestHopChain(const HopTree& hop_tree, CellIndex cell) {
  std::vector<CellIndex> chain;
  for (CellIndex c = hop_tree.parent[cell]; c >= 0 && hop_tree.hops[c] > 0; c = hop_tree.parent[c]) {
    chain.push_back(c);
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

absl::StatusOr<int> AddFewestHopClusters(const OccupancyGrid& grid, const CommunicationModel& model,
                                         absl::Span<const float> base_station_distance, int usable_robots,
                                         RelayTree& tree, const StopCondition& stop, int64_t effort,
                                         HopTreeMemo* memo) {
  if (static_cast<int64_t>(base_station_distance.size()) != grid.cell_count()) {
    return absl::InvalidArgumentError("base_station_distance: the field does not match the grid");
  }
  // An x_mc at h hops needs h relay robots and a visitor.
  const int max_x_mc_hops = usable_robots - 1;
  std::vector<LeftCell> left;
  absl::flat_hash_map<CellIndex, int> left_of;
  for (const UnservedGoal& unserved : tree.unserved) {
    if (unserved.reason != UnservedReason::kTeamTooSmall) continue;
    const CellIndex cell = tree.goal_cells[unserved.goal];
    auto [it, inserted] = left_of.try_emplace(cell, static_cast<int>(left.size()));
    if (inserted) left.push_back(LeftCell{cell, {}, {}, false});
    left[it->second].goals.push_back(unserved.goal);
  }
  if (left.empty() || max_x_mc_hops < 1) return 0;

  HopTreeMemo own;  // without a memo: this call's alone
  absl::StatusOr<std::shared_ptr<const HopTree>> searched =
      (memo != nullptr ? *memo : own)
          .Search(grid, model, tree.base_station_cell.index, base_station_distance, max_x_mc_hops, stop, effort);
  if (absl::IsResourceExhausted(searched.status())) return 0;
  if (!searched.ok()) return searched.status();
  const HopTree& hops = **searched;

  // Coverage counts of the candidate cells (1 <= hops <= M - 1).
  absl::flat_hash_map<CellIndex, int32_t> count;
  std::vector<CellRun> runs;
  for (size_t i = 0; i < left.size(); ++i) {
    if (i % kStopCheckInterval == 0 && stop.ShouldStop()) return stop.Status();
    LeftCell& goal_cell = left[i];
    model.LinkedRuns(grid, goal_cell.cell, &runs);
    for (const CellRun& run : runs) {
      const CellIndex step = RunStep(grid, run);
      for (int32_t k = 0; k < run.length; ++k) {
        const CellIndex cell = run.first + static_cast<CellIndex>(k) * step;
        if (hops.hops[cell] < 1) continue;
        goal_cell.candidates.push_back(cell);
        count[cell] += static_cast<int32_t>(goal_cell.goals.size());
      }
    }
  }
  std::vector<CellIndex> candidates;
  candidates.reserve(count.size());
  for (const auto& [cell, c] : count) candidates.push_back(cell);
  std::sort(candidates.begin(), candidates.end());

  std::vector<Cluster> added;
  std::vector<int> served;
  while (true) {
    if (stop.ShouldStop()) return stop.Status();
    CellIndex pick = -1;
    int32_t best = 0;
    for (const CellIndex cell : candidates) {
      const int32_t c = count[cell];
      if (c <= 0) continue;
      if (pick < 0 || c > best ||
          (c == best && std::tie(hops.hops[cell], base_station_distance[cell], cell) <
                            std::tie(hops.hops[pick], base_station_distance[pick], pick))) {
        pick = cell;
        best = c;
      }
    }
    if (pick < 0) break;
    Cluster cluster;
    cluster.x_mc = GridPositionOf(grid, pick);
    for (const CellIndex c : FewestHopChain(hops, pick)) cluster.chain.push_back(GridPositionOf(grid, c));
    for (LeftCell& goal_cell : left) {
      if (goal_cell.connected || !model.Linked(grid, goal_cell.cell, pick)) continue;
      goal_cell.connected = true;
      cluster.goals.insert(cluster.goals.end(), goal_cell.goals.begin(), goal_cell.goals.end());
      for (const CellIndex c : goal_cell.candidates) count[c] -= static_cast<int32_t>(goal_cell.goals.size());
    }
    if (count[pick] != 0) {
      return absl::InternalError(absl::StrCat("fewest-hop coverage count of cell ", pick, " is ", count[pick],
                                              " after its goals were taken"));
    }
    std::sort(cluster.goals.begin(), cluster.goals.end());
    served.insert(served.end(), cluster.goals.begin(), cluster.goals.end());
    added.push_back(std::move(cluster));
  }
  std::sort(served.begin(), served.end());
  std::erase_if(tree.unserved, [&](const UnservedGoal& u) {
    return u.reason == UnservedReason::kTeamTooSmall && std::binary_search(served.begin(), served.end(), u.goal);
  });
  for (Cluster& cluster : added) {
    cluster.id = static_cast<int>(tree.clusters.size());
    tree.clusters.push_back(std::move(cluster));
  }
  return static_cast<int>(added.size());
}

}  // namespace relayplan
