// ImproveSequence: local search over a sequential cluster order with a
// caller's cost - in the planner, the executor's mission time (the LS
// strategy, core/planner/pipeline.h). The tour costs of S1-S8 only estimate
// the mission; this searches the orders around a start with the real cost.
//
// Neighbourhood, scanned in this fixed order (M moves for K clusters): for
// each distance d = 1 .. K - 1 (near moves first) and position i = 0 .. K-1-d,
//   swap the clusters at i and i + d;
//   for d >= 2 also: relocate the cluster at i to position i + d (the ones
//   between move up one), and the cluster at i + d to position i.
// First improvement: each move is evaluated once from the current order; a
// move whose cost is lower by more than 1e-9 (relative) is taken and the scan
// goes on with the next move. It stops after M moves in a row without
// improvement (a local optimum of the neighbourhood), after
// `max_evaluations` cost evaluations (the start's included: the effort limit,
// which alone makes the result a function of the input), or when `stop`
// fires (a safety cap: the best order so far is returned).
//
// Guarantee: the result's cost is never above the start's (only strictly
// better orders are taken). Cost: one evaluation per move tried.
//
// Status: InvalidArgument for an empty or non-permutation start or
// max_evaluations < 1; the cost function's first error is returned as is.
// Thread safety: pure; `cost` is called from the calling thread only.
#ifndef RELAYPLAN_CORE_ORDER_SEQUENCE_SEARCH_H_
#define RELAYPLAN_CORE_ORDER_SEQUENCE_SEARCH_H_

#include <functional>
#include <vector>

#include "absl/status/statusor.h"
#include "core/common/stop_condition.h"

namespace relayplan {

// The LS strategy's default effort: cost evaluations (each an execution of
// the whole mission in the planner).
inline constexpr int kDefaultSequenceSearchEvaluations = 48;

struct SequenceSearchOptions {
  int max_evaluations = kDefaultSequenceSearchEvaluations;
  const StopCondition* stop = nullptr;  // optional safety cap
};

struct SequenceSearchResult {
  std::vector<int> sequence;  // the best order found
  double cost = 0.0;          // its cost
  double start_cost = 0.0;
  int evaluations = 0;        // the start's included
  int improvements = 0;       // moves taken
  bool local_optimum = false;  // stopped because no move improved
};

// A sequence's cost (lower is better), e.g. a mission time.
using SequenceCost = std::function<absl::StatusOr<double>(const std::vector<int>& sequence)>;

// `start`: a permutation of 0 .. K-1 (cluster ids).
[[nodiscard]] absl::StatusOr<SequenceSearchResult> ImproveSequence(const std::vector<int>& start,
                                                                   const SequenceCost& cost,
                                                                   const SequenceSearchOptions& options = {});

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ORDER_SEQUENCE_SEARCH_H_
