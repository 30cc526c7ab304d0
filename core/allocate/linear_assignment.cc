#include "core/allocate/linear_assignment.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(RELAYPLAN_ALLOCATE_NO_SIMD)
#include <immintrin.h>
#endif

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

// One scan of row `i` for PlainCost: relaxes every column (masked columns
// have reduced cost +inf) and returns the lowest tentative distance, its first
// column, and the lowest distance over free columns.
struct ScanResult {
  double lowest;
  int lowest_col;
  double lowest_free;
};

ScanResult ScanRowScalar(int begin, int nc, int i, double offset, const double* row, const double* masked_v,
                         const double* free_penalty, double* dist, int* path, ScanResult acc) {
  for (int j = begin; j < nc; ++j) {
    const double r = offset + row[j] - masked_v[j];
    double dj = dist[j];
    const bool relax = r < dj;
    dj = relax ? r : dj;
    dist[j] = dj;
    path[j] = relax ? i : path[j];
    const bool better = dj < acc.lowest;
    acc.lowest = better ? dj : acc.lowest;
    acc.lowest_col = better ? j : acc.lowest_col;
    const double df = dj + free_penalty[j];
    acc.lowest_free = df < acc.lowest_free ? df : acc.lowest_free;
  }
  return acc;
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(RELAYPLAN_ALLOCATE_NO_SIMD)
__attribute__((target("avx2"))) ScanResult ScanRowAvx2(int nc, int i, double offset, const double* row,
                                                       const double* masked_v, const double* free_penalty,
                                                       double* dist, int* path) {
  const double inf = std::numeric_limits<double>::infinity();
  const __m256d offset4 = _mm256_set1_pd(offset);
  const __m128i row4 = _mm_set1_epi32(i);
  const __m256i step = _mm256_set1_epi64x(4);
  const __m256i pick_odd = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
  __m256d low = _mm256_set1_pd(inf);
  __m256d low_free = _mm256_set1_pd(inf);
  __m256i low_index = _mm256_set1_epi64x(-1);
  __m256i index = _mm256_setr_epi64x(0, 1, 2, 3);
  const int vector_end = nc & ~3;
  for (int j = 0; j < vector_end; j += 4) {
    const __m256d r =
        _mm256_sub_pd(_mm256_add_pd(offset4, _mm256_loadu_pd(row + j)), _mm256_loadu_pd(masked_v + j));
    __m256d dj = _mm256_loadu_pd(dist + j);
    const __m256d relax = _mm256_cmp_pd(r, dj, _CMP_LT_OQ);
    dj = _mm256_blendv_pd(dj, r, relax);
    _mm256_storeu_pd(dist + j, dj);
    const __m128i relax32 =
        _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(relax), pick_odd));
    _mm_maskstore_epi32(path + j, relax32, row4);
    const __m256d better = _mm256_cmp_pd(dj, low, _CMP_LT_OQ);
    low = _mm256_blendv_pd(low, dj, better);
    low_index = _mm256_castpd_si256(
        _mm256_blendv_pd(_mm256_castsi256_pd(low_index), _mm256_castsi256_pd(index), better));
    low_free = _mm256_min_pd(low_free, _mm256_add_pd(dj, _mm256_loadu_pd(free_penalty + j)));
    index = _mm256_add_epi64(index, step);
  }
  alignas(32) double lows[4];
  alignas(32) int64_t indices[4];
  alignas(32) double frees[4];
  _mm256_store_pd(lows, low);
  _mm256_store_si256(reinterpret_cast<__m256i*>(indices), low_index);
  _mm256_store_pd(frees, low_free);
  ScanResult acc{inf, kUnassigned, inf};
  for (int k = 0; k < 4; ++k) {
    if (indices[k] < 0) continue;
    if (lows[k] < acc.lowest || (lows[k] == acc.lowest && indices[k] < acc.lowest_col)) {
      acc.lowest = lows[k];
      acc.lowest_col = static_cast<int>(indices[k]);
    }
    acc.lowest_free = frees[k] < acc.lowest_free ? frees[k] : acc.lowest_free;
  }
  return ScanRowScalar(vector_end, nc, i, offset, row, masked_v, free_penalty, dist, path, acc);
}

bool HasAvx2() {
  static const bool has_avx2 = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has_avx2;
}
#endif

ScanResult ScanRow(int nc, int i, double offset, const double* row, const double* masked_v,
                   const double* free_penalty, double* dist, int* path) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(RELAYPLAN_ALLOCATE_NO_SIMD)
  if (HasAvx2()) return ScanRowAvx2(nc, i, offset, row, masked_v, free_penalty, dist, path);
#endif
  const double inf = std::numeric_limits<double>::infinity();
  return ScanRowScalar(0, nc, i, offset, row, masked_v, free_penalty, dist, path, {inf, kUnassigned, inf});
}

// Shortest augmenting path on an nr × nc row-major matrix, nr <= nc.
// Returns true when every row is assigned, false when (PlainCost only) some
// row has no finite augmenting path; fills col4row.
template <typename Traits>
absl::StatusOr<bool> ShortestAugmentingPath(int nr, int nc, const double* cost, const StopCondition& stop,
                                            std::vector<int>& col4row) {
  using Value = typename Traits::Value;
  col4row.assign(nr, kUnassigned);
  std::vector<int> row4col(nc, kUnassigned);
  std::vector<Value> u(nr, Traits::Zero());
  std::vector<Value> v(nc, Traits::Zero());
  std::vector<int> pending;

  // A square matrix starts with a column reduction, v_j = min_i c_ij: every
  // column ends up matched, so free columns need not keep v_j = 0 (the
  // rectangular case does, and keeps v = 0 until a column is matched).
  if (nr == nc) {
    std::vector<Value> column_min(nc, Traits::Unreached());
    for (int i = 0; i < nr; ++i) {
      const double* row = cost + static_cast<size_t>(i) * nc;
      for (int j = 0; j < nc; ++j) {
        const Value c = Traits::Load(row[j]);
        if (c < column_min[j]) column_min[j] = c;
      }
    }
    for (int j = 0; j < nc; ++j) {
      if (Traits::IsUnreached(column_min[j])) return false;  // a column of +inf only (PlainCost)
      v[j] = column_min[j];
    }
  }

  // Row reduction: u_i = min_j (c_ij - v_j); take the cheapest column if it
  // is free.
  for (int i = 0; i < nr; ++i) {
    const double* row = cost + static_cast<size_t>(i) * nc;
    Value best = Traits::Unreached();
    int best_col = kUnassigned;
    bool best_free = false;
    for (int j = 0; j < nc; ++j) {
      const Value c = Traits::Load(row[j]) - v[j];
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

  constexpr bool kPlain = std::is_same_v<Traits, PlainCost>;
  // dist: tentative distances of unscanned columns. For PlainCost a scanned
  // column is masked instead of skipped (dist = +inf, masked_v = -inf, so its
  // reduced cost is +inf), which keeps the scan loop branch-free.
  std::vector<Value> dist(nc, Traits::Unreached());
  std::vector<Value> final_dist(nc, Traits::Zero());
  std::vector<int> path(nc, kUnassigned);
  std::vector<uint8_t> scanned(kPlain ? 0 : nc, 0);
  std::vector<double> masked_v;
  if constexpr (kPlain) masked_v = v;
  std::vector<double> free_penalty(kPlain ? nc : 0, 0.0);  // 0 if free, +inf if matched
  if constexpr (kPlain) {
    for (int j = 0; j < nc; ++j) {
      if (row4col[j] != kUnassigned) free_penalty[j] = std::numeric_limits<double>::infinity();
    }
  }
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
      if constexpr (kPlain) {
        const ScanResult scan =
            ScanRow(nc, i, offset, row, masked_v.data(), free_penalty.data(), dist.data(), path.data());
        lowest = scan.lowest;
        lowest_col = scan.lowest_col;
        lowest_free = lowest_col != kUnassigned && row4col[lowest_col] == kUnassigned;
        if (!lowest_free && scan.lowest_free == scan.lowest && lowest != Traits::Unreached()) {
          for (int j = lowest_col + 1; j < nc; ++j) {
            if (dist[j] == lowest && row4col[j] == kUnassigned) {
              lowest_col = j;
              lowest_free = true;
              break;
            }
          }
        }
      } else {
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
      }
      if (lowest_col == kUnassigned || Traits::IsUnreached(lowest)) {
        if constexpr (kPlain) return false;
        return absl::InternalError("assignment: lexicographic search found no free column");
      }
      min_value = lowest;
      final_dist[lowest_col] = lowest;
      if constexpr (kPlain) {
        dist[lowest_col] = Traits::Unreached();
        masked_v[lowest_col] = -std::numeric_limits<double>::infinity();
      } else {
        scanned[lowest_col] = 1;
      }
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
      u[r] += min_value - final_dist[col4row[r]];
    }
    for (const int j : scanned_cols) {
      v[j] -= min_value - final_dist[j];
      if constexpr (kPlain) {
        masked_v[j] = v[j];
      } else {
        scanned[j] = 0;
      }
    }
    if constexpr (kPlain) free_penalty[sink] = std::numeric_limits<double>::infinity();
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
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(work.data(), rows,
                                                                                       cols) = costs;
  }

  for (size_t k = 0; k < work.size(); ++k) {
    const double c = work[k];
    if (std::isnan(c) || c == -std::numeric_limits<double>::infinity()) {
      const size_t a = k / nc;
      const size_t b = k % nc;
      const size_t r = transposed ? b : a;
      const size_t c_index = transposed ? a : b;
      return absl::InvalidArgumentError(absl::StrCat("assignment: cost (", r, ", ", c_index, ") is ",
                                                     std::isnan(c) ? "NaN" : "-inf",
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
