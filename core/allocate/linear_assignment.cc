#include "core/allocate/linear_assignment.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace relayplan {
namespace {

// Costs as plain doubles: +inf is a forbidden pair.
struct PlainCost {
  using Value = double;
  static Value Load(double c) { return c; }
  static Value Zero() { return 0.0; }
  static Value Unreached() { return std::numeric_limits<double>::infinity(); }
  static bool IsUnreached(Value v) { return v == Unreached(); }
};

// Lexicographic costs (forbidden pairs, finite sum): the exact big-M.
struct LexValue {
  int64_t forbidden = 0;
  double finite = 0.0;

  LexValue operator+(const LexValue& o) const { return {forbidden + o.forbidden, finite + o.finite}; }
  LexValue operator-(const LexValue& o) const { return {forbidden - o.forbidden, finite - o.finite}; }
  LexValue& operator+=(const LexValue& o) { return *this = *this + o; }
  LexValue& operator-=(const LexValue& o) { return *this = *this - o; }
  bool operator<(const LexValue& o) const {
    return forbidden != o.forbidden ? forbidden < o.forbidden : finite < o.finite;
  }
  bool operator==(const LexValue& o) const = default;
};

struct LexCost {
  using Value = LexValue;
  static Value Load(double c) { return std::isinf(c) ? LexValue{1, 0.0} : LexValue{0, c}; }
  static Value Zero() { return {}; }
  static Value Unreached() { return {std::numeric_limits<int64_t>::max() / 4, 0.0}; }
  static bool IsUnreached(const Value& v) { return v == Unreached(); }
};

// Shortest augmenting path on an nr × nc row-major matrix, nr <= nc.
// Returns true when every row is assigned, false when (PlainCost only) some
// row has no finite augmenting path; fills col4row.
template <typename Traits>
absl::StatusOr<bool> ShortestAugmentingPath(int nr, int nc, const double* cost,
                                            const StopCondition& stop,
                                            std::vector<int>& col4row) {
  using Value = typename Traits::Value;
  col4row.assign(nr, kUnassigned);
  std::vector<int> row4col(nc, kUnassigned);
  std::vector<Value> u(nr, Traits::Zero());
  std::vector<Value> v(nc, Traits::Zero());
  std::vector<int> pending;

  // Row reduction: u_i = min_j c_ij; take the cheapest column if it is free.
  for (int i = 0; i < nr; ++i) {
    const double* row = cost + static_cast<size_t>(i) * nc;
    Value best = Traits::Unreached();
    int best_col = kUnassigned;
    bool best_free = false;
    for (int j = 0; j < nc; ++j) {
      const Value c = Traits::Load(row[j]);
      if (c < best) {
        best = c;
        best_col = j;
        best_free = row4col[j] == kUnassigned;
      } else if (c == best && !best_free && row4col[j] == kUnassigned) {
        best_col = j;
        best_free = true;
      }
    }
    if (Traits::IsUnreached(best)) return false;  // a row of +inf only (PlainCost)
    u[i] = best;
    if (best_free) {
      col4row[i] = best_col;
      row4col[best_col] = i;
    } else {
      pending.push_back(i);
    }
  }
  if (pending.empty()) return true;

  std::vector<Value> dist(nc, Traits::Unreached());
  std::vector<int> path(nc, kUnassigned);
  std::vector<uint8_t> scanned(nc, 0);
  std::vector<int> scanned_rows;
  std::vector<int> scanned_cols;
  scanned_rows.reserve(nr);
  scanned_cols.reserve(nc);

  for (const int start : pending) {
    if (stop.ShouldStop()) return stop.Status();
    Value min_value = Traits::Zero();
    int i = start;
    int sink = kUnassigned;
    while (sink == kUnassigned) {
      scanned_rows.push_back(i);
      const Value offset = min_value - u[i];
      const double* row = cost + static_cast<size_t>(i) * nc;
      Value lowest = Traits::Unreached();
      int lowest_col = kUnassigned;
      bool lowest_free = false;
      for (int j = 0; j < nc; ++j) {
        if (scanned[j]) continue;
        const Value r = offset + Traits::Load(row[j]) - v[j];
        if (r < dist[j]) {
          dist[j] = r;
          path[j] = i;
        }
        const Value dj = dist[j];
        if (dj < lowest) {
          lowest = dj;
          lowest_col = j;
          lowest_free = row4col[j] == kUnassigned;
        } else if (dj == lowest && !lowest_free && row4col[j] == kUnassigned) {
          lowest_col = j;
          lowest_free = true;
        }
      }
      if (lowest_col == kUnassigned || Traits::IsUnreached(lowest)) {
        if constexpr (std::is_same_v<Traits, PlainCost>) return false;
        return absl::InternalError("assignment: lexicographic search found no free column");
      }
      min_value = lowest;
      scanned[lowest_col] = 1;
      scanned_cols.push_back(lowest_col);
      if (lowest_free) {
        sink = lowest_col;
      } else {
        i = row4col[lowest_col];
      }
    }

    // Dual update (Crouse 2016, Alg. 4): keeps reduced costs >= 0 and the
    // matched pairs tight.
    u[start] += min_value;
    for (size_t k = 1; k < scanned_rows.size(); ++k) {
      const int r = scanned_rows[k];
      u[r] += min_value - dist[col4row[r]];
    }
    for (const int j : scanned_cols) {
      v[j] -= min_value - dist[j];
      scanned[j] = 0;
    }
    scanned_rows.clear();
    scanned_cols.clear();
    std::fill(dist.begin(), dist.end(), Traits::Unreached());

    for (int j = sink;;) {
      const int r = path[j];
      row4col[j] = r;
      std::swap(col4row[r], j);
      if (r == start) break;
    }
  }
  return true;
}

}  // namespace

absl::StatusOr<Assignment> SolveLinearAssignment(const Eigen::Ref<const Eigen::MatrixXd>& costs,
                                                 const StopCondition& stop) {
  constexpr Eigen::Index kMaxSide = std::numeric_limits<int>::max();
  if (costs.rows() > kMaxSide || costs.cols() > kMaxSide) {
    return absl::InvalidArgumentError("assignment: the cost matrix has more than 2^31 rows or columns");
  }
  const int rows = static_cast<int>(costs.rows());
  const int cols = static_cast<int>(costs.cols());
  Assignment result;
  result.row_to_col.assign(rows, kUnassigned);
  result.col_to_row.assign(cols, kUnassigned);
  if (rows == 0 || cols == 0) return result;

  // Work on a row-major copy with nr <= nc: the original when rows <= cols,
  // its transpose otherwise (which is the column-major layout of `costs`).
  const bool transposed = rows > cols;
  const int nr = transposed ? cols : rows;
  const int nc = transposed ? rows : cols;
  std::vector<double> work(static_cast<size_t>(nr) * nc);
  if (transposed) {
    Eigen::Map<Eigen::MatrixXd>(work.data(), rows, cols) = costs;
  } else {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        work.data(), rows, cols) = costs;
  }

  for (size_t k = 0; k < work.size(); ++k) {
    const double c = work[k];
    if (std::isnan(c) || c == -std::numeric_limits<double>::infinity()) {
      const size_t a = k / nc;
      const size_t b = k % nc;
      const size_t r = transposed ? b : a;
      const size_t c_index = transposed ? a : b;
      return absl::InvalidArgumentError(
          absl::StrCat("assignment: cost (", r, ", ", c_index, ") is ", std::isnan(c) ? "NaN" : "-inf",
                       "; costs must be numbers or +inf (forbidden)"));
    }
  }

  std::vector<int> col4row;
  auto complete = ShortestAugmentingPath<PlainCost>(nr, nc, work.data(), stop, col4row);
  if (!complete.ok()) return complete.status();
  if (!*complete) {
    auto lex = ShortestAugmentingPath<LexCost>(nr, nc, work.data(), stop, col4row);
    if (!lex.ok()) return lex.status();
  }

  for (int i = 0; i < nr; ++i) {
    const int j = col4row[i];
    if (j == kUnassigned) continue;
    if (std::isinf(work[static_cast<size_t>(i) * nc + j])) continue;  // a forbidden pair: dropped
    const int r = transposed ? j : i;
    const int c = transposed ? i : j;
    result.row_to_col[r] = c;
    result.col_to_row[c] = r;
  }
  for (int r = 0; r < rows; ++r) {
    if (result.row_to_col[r] == kUnassigned) continue;
    result.total_cost += costs(r, result.row_to_col[r]);
    ++result.pair_count;
  }
  return result;
}

}  // namespace relayplan
