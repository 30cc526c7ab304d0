// Exact rectangular linear assignment (the "Hungarian" step of the paper's
// Sect. 5.1) on a dense Eigen cost matrix.
//
// Algorithm: Jonker–Volgenant shortest augmenting path with dual potentials,
// in the rectangular form of D. F. Crouse, "On implementing 2D rectangular
// assignment algorithms", IEEE Trans. Aerospace and Electronic Systems 52(4),
// 2016 (the algorithm behind scipy's linear_sum_assignment), preceded by a
// row-reduction start (u_i = min_j c_ij, each row takes its cheapest column if
// that column is still free). Each remaining row is added by one Dijkstra
// search on reduced costs over a row-major copy of the matrix; the matrix is
// transposed first when it has more rows than columns, so the search always
// runs over the longer side.
//
// Guarantee: exact. The result assigns min(rows, cols) pairs of minimum total
// cost whenever such a complete assignment with finite cost exists. Otherwise
// it is a maximum-cardinality assignment of minimum total cost among all
// maximum-cardinality ones (no pair ever has an infinite cost). That case is
// solved with lexicographic costs (number of forbidden pairs, sum of finite
// costs): the exact form of "replace +inf by a big M and drop the M pairs",
// without M's rounding. The fast double-precision search runs first and the
// lexicographic one only when some row finds no finite augmenting path.
//
// Each row scan (relax every column, find the nearest) is branch-free; on
// x86-64 CPUs with AVX2 it runs four columns at a time (chosen at run time),
// with the same arithmetic in the same order as the portable loop, so both
// give identical results.
//
// Complexity: O(n² m) time for n = min(rows, cols), m = max(rows, cols), far
// less on random instances; O(n m) extra memory (the copy).
//
// Units: any; costs are typically metres (FMM distances). Negative costs are
// allowed (an assignment problem is unchanged by adding a constant to a row).
// +infinity means "this robot cannot do this task".
//
// Tie-breaking is deterministic: rows (of the possibly transposed matrix) are
// added in increasing index; in every search, among columns at the same
// tentative distance a free column is preferred, then the lower index. A
// constant matrix yields the identity pairing (row k ↔ column k). Equal
// inputs always give equal outputs, on every platform with IEEE doubles.
//
// Thread safety: the functions are reentrant; they keep no state.
#ifndef RELAYPLAN_CORE_ALLOCATE_LINEAR_ASSIGNMENT_H_
#define RELAYPLAN_CORE_ALLOCATE_LINEAR_ASSIGNMENT_H_

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "core/common/stop_condition.h"

namespace relayplan {

// Marks a row or column that takes part in no pair.
inline constexpr int kUnassigned = -1;

// The outcome of an assignment: which column each row takes and back.
struct Assignment {
  std::vector<int> row_to_col;  // size rows; a column or kUnassigned
  std::vector<int> col_to_row;  // size cols; a row or kUnassigned
  double total_cost = 0.0;      // sum of the assigned costs (finite), rows in order
  int pair_count = 0;           // number of assigned pairs

  friend bool operator==(const Assignment&, const Assignment&) = default;
};

// Solves min Σ costs(r, c) over an injective pairing of rows and columns of
// maximum cardinality (see the file comment). `costs` may have any shape,
// including 0 rows or 0 columns (then nothing is assigned).
//
// Returns:
//   InvalidArgument    an entry is NaN or -infinity (the message names it);
//   DeadlineExceeded / Cancelled   `stop` fired (checked once per augmentation).
[[nodiscard]] absl::StatusOr<Assignment> SolveLinearAssignment(const Eigen::Ref<const Eigen::MatrixXd>& costs,
                                                               const StopCondition& stop = StopCondition());

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_ALLOCATE_LINEAR_ASSIGNMENT_H_
