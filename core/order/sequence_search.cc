#include "core/order/sequence_search.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"

namespace relayplan {
namespace {

enum class MoveKind { kSwap, kForward, kBackward };

struct Move {
  MoveKind kind;
  int i;
  int j;  // i < j
};

std::vector<Move> Neighbourhood(int k) {
  std::vector<Move> moves;
  for (int d = 1; d < k; ++d) {
    for (int i = 0; i + d < k; ++i) {
      moves.push_back({MoveKind::kSwap, i, i + d});
      if (d >= 2) {
        moves.push_back({MoveKind::kForward, i, i + d});
        moves.push_back({MoveKind::kBackward, i, i + d});
      }
    }
  }
  return moves;
}

std::vector<int> Apply(std::vector<int> sequence, const Move& move) {
  switch (move.kind) {
    case MoveKind::kSwap:
      std::swap(sequence[move.i], sequence[move.j]);
      break;
    case MoveKind::kForward:  // the cluster at i goes to j
      std::rotate(sequence.begin() + move.i, sequence.begin() + move.i + 1, sequence.begin() + move.j + 1);
      break;
    case MoveKind::kBackward:  // the cluster at j goes to i
      std::rotate(sequence.begin() + move.i, sequence.begin() + move.j, sequence.begin() + move.j + 1);
      break;
  }
  return sequence;
}

bool Better(double candidate, double best) { return candidate < best - 1e-9 * std::max(1.0, std::abs(best)); }

}  // namespace

absl::StatusOr<SequenceSearchResult> ImproveSequence(const std::vector<int>& start, const SequenceCost& cost,
                                                     const SequenceSearchOptions& options) {
  const int k = static_cast<int>(start.size());
  if (k == 0) return absl::InvalidArgumentError("sequence: empty");
  if (options.max_evaluations < 1) {
    return absl::InvalidArgumentError(absl::StrCat("max_evaluations: must be >= 1, got ", options.max_evaluations));
  }
  std::vector<int> seen(static_cast<size_t>(k), 0);
  for (const int c : start) {
    if (c < 0 || c >= k || seen[c]++ != 0) {
      return absl::InvalidArgumentError(absl::StrCat("sequence: cluster ", c, " is unknown or repeated"));
    }
  }
  SequenceSearchResult result;
  result.sequence = start;
  absl::StatusOr<double> first = cost(start);
  if (!first.ok()) return first.status();
  result.cost = result.start_cost = *first;
  result.evaluations = 1;
  const std::vector<Move> moves = Neighbourhood(k);
  const int m = static_cast<int>(moves.size());
  if (m == 0) {
    result.local_optimum = true;
    return result;
  }
  int failures = 0;
  for (int next = 0; failures < m; next = (next + 1) % m) {
    if (result.evaluations >= options.max_evaluations) return result;
    if (options.stop != nullptr && options.stop->ShouldStop()) return result;
    std::vector<int> candidate = Apply(result.sequence, moves[next]);
    absl::StatusOr<double> value = cost(candidate);
    if (!value.ok()) return value.status();
    ++result.evaluations;
    if (Better(*value, result.cost)) {
      result.sequence = std::move(candidate);
      result.cost = *value;
      ++result.improvements;
      failures = 0;
    } else {
      ++failures;
    }
  }
  result.local_optimum = true;
  return result;
}

}  // namespace relayplan
