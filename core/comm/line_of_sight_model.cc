#include "core/comm/line_of_sight_model.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "absl/container/inlined_vector.h"
#include "absl/strings/str_cat.h"
#include "core/common/bad_input.h"

namespace relayplan {
namespace {

// Relative slack on the range (see the header's "Range policy").
constexpr double kRangeSlack = 1e-9;

// Floor of n / d for d > 0.
int64_t FloorDiv(int64_t n, int64_t d) {
  const int64_t q = n / d;
  return (n % d != 0 && n < 0) ? q - 1 : q;
}

// Floor of sqrt(n) for n >= 0, exact.
int64_t IntegerSqrt(int64_t n) {
  int64_t r = static_cast<int64_t>(std::sqrt(static_cast<double>(n)));
  while (r > 0 && r * r > n) --r;
  while ((r + 1) * (r + 1) <= n) ++r;
  return r;
}

// ---------------------------------------------------------------------------
// The sweep. Work in one octant at a time, in octant coordinates (u, v): the
// centre cell is (0, 0), cell (u, v) has the closed square
// [u - 1/2, u + 1/2] x [v - 1/2, v + 1/2], targets have 0 <= v <= u, and a
// direction is the slope s = v / u in [0, 1].
//
// Facts the sweep rests on (for targets T = (p, q), 0 <= q <= p, p >= 1):
//  (a) A cell in column u >= 1, row v >= 0 meets the ray of slope s iff s is in
//      the closed interval [(2v - 1) / (2u + 1), (2v + 1) / (2u - 1)]; rows
//      v < 0 never meet a ray of slope >= 0, rows v >= u + 2 never meet one of
//      slope <= 1, row u + 1 meets only slope 1. In column 0 only (0, 1)
//      matters, for slope 1 alone.
//  (b) A cell in a column u < p meets the segment to T iff it meets T's ray:
//      the ray crosses it at x <= u + 1/2 < p, inside the segment.
//  (c) In T's own column the segment meets no cell but T, except that the
//      diagonal target (p, p) also touches (p, p - 1) at the corner
//      (p - 1/2, p - 1/2). Columns beyond p are never touched.
//  (d) A segment between two in-grid centres never touches an out-of-grid
//      cell, so cells beyond the grid edge count as free.
// So T is linked iff T is free, its slope lies in no interval (a) of a blocked
// cell of columns 0 … p - 1 with rows 0 … u + 1, and, for q = p, (p, p - 1) is
// free. The sweep keeps the complement - the directions still visible - as
// sorted disjoint intervals of exact rational slopes with open or closed ends,
// visits column after column the targets inside them, then subtracts the
// closed intervals of the blocked cells of that column lying inside them. All
// comparisons cross-multiply integers below 2^59: no rounding anywhere.
// ---------------------------------------------------------------------------

struct Slope {
  int32_t num;  // may be -1 (the lower end of row 0's interval)
  int32_t den;  // > 0
  bool closed;
};

inline bool Less(const Slope& a, const Slope& b) { return int64_t{a.num} * b.den < int64_t{b.num} * a.den; }

// True when the interval between `lo` and `hi` holds at least one slope.
inline bool NonEmpty(const Slope& lo, const Slope& hi) {
  if (Less(lo, hi)) return true;
  return lo.closed && hi.closed && !Less(hi, lo);
}

struct Gap {
  Slope lo;
  Slope hi;
};

// Smallest k with k·d > n (strict) or k·d >= n; n >= 0, d > 0.
inline int64_t SmallestAbove(int64_t n, int64_t d, bool strict) {
  return strict ? n / d + 1 : (n + d - 1) / d;
}
// Largest k with k·d < n (strict) or k·d <= n; n >= 0, d > 0.
inline int64_t LargestBelow(int64_t n, int64_t d, bool strict) { return strict ? FloorDiv(n - 1, d) : n / d; }

using GapList = absl::InlinedVector<Gap, 32>;

struct Octant {
  int64_t du;         // index step along u
  int64_t dv;         // index step along v
  int ucap;           // largest u inside the grid
  int vcap;           // largest v inside the grid
  bool own_axis;      // this octant reports the targets with v == 0
  bool own_diagonal;  // this octant reports the targets with v == u
};

// The first q in [from, to] whose cell `column + q * dv` is blocked, or
// to + 1 when there is none. Rows along the byte mask (dv = ±1) are scanned
// eight cells per load; only cells of [from, to] are read.
inline int64_t NextBlocked(const uint8_t* blocked, int64_t column, int64_t dv, int64_t from, int64_t to) {
  int64_t q = from;
  if (dv == 1) {
    for (; q + 7 <= to; q += 8) {
      uint64_t word;
      std::memcpy(&word, blocked + column + q, sizeof(word));
      if (word != 0) return q + std::countr_zero(word) / 8;
    }
  } else if (dv == -1) {
    for (; q + 7 <= to; q += 8) {
      uint64_t word;  // cells q + 7 … q at increasing addresses
      std::memcpy(&word, blocked + column - q - 7, sizeof(word));
      if (word != 0) return q + std::countl_zero(word) / 8;
    }
  }
  for (; q <= to; ++q) {
    if (blocked[column + q * dv] != 0) return q;
  }
  return to + 1;
}

// Sinks take the visible cells of one octant column as stretches of
// consecutive q: Stretch(index of the first, count, index step dv).
class CellSink {
 public:
  explicit CellSink(std::vector<CellIndex>* out) : out_(out) {}
  void Stretch(int64_t first, int64_t length, int64_t dv) {
    for (int64_t i = 0; i < length; ++i) out_->push_back(static_cast<CellIndex>(first + i * dv));
  }

 private:
  std::vector<CellIndex>* out_;
};

// Stretches become CellRuns: along a grid row when the octant's q step is
// ±1, along a column when it is ±width; normalised to start at the smaller
// index.
class RunSink {
 public:
  explicit RunSink(std::vector<CellRun>* out) : out_(out) {}
  void Stretch(int64_t first, int64_t length, int64_t dv) {
    const int64_t lowest = dv > 0 ? first : first + (length - 1) * dv;
    out_->push_back(CellRun{static_cast<CellIndex>(lowest), static_cast<int32_t>(length), dv != 1 && dv != -1});
  }

 private:
  std::vector<CellRun>* out_;
};

// `row_limit[p]`: the largest q with p² + q² in range (p <= radius).
template <typename Sink>
void SweepOctant(const uint8_t* blocked, int64_t centre, const Octant& o, int radius,
                 const absl::InlinedVector<int64_t, 128>& row_limit, GapList& gaps_storage,
                 GapList& next_storage, Sink& sink) {
  const int last_column = std::min(radius, o.ucap);
  if (last_column < 1) return;
  const auto row_cap = [&](int p) -> int64_t { return std::min<int64_t>({p, row_limit[p], o.vcap}); };
  // The visible intervals of this column and the next; swapped by pointer
  // (swapping inlined storage would copy it).
  GapList* gaps = &gaps_storage;
  GapList* next = &next_storage;
  gaps->clear();
  {
    Gap g{Slope{0, 1, true}, Slope{1, 1, true}};
    if (o.vcap >= 1 && blocked[centre + o.dv] != 0) g.hi.closed = false;  // (0, 1): slope 1
    const Slope cap{static_cast<int32_t>(row_cap(1)), 1, true};
    if (Less(cap, g.hi)) g.hi = cap;
    if (NonEmpty(g.lo, g.hi)) gaps->push_back(g);
  }
  for (int u = 1; u <= last_column && !gaps->empty(); ++u) {
    const int64_t column = centre + u * o.du;
    const int64_t top = row_cap(u);
    for (const Gap& g : *gaps) {
      const int64_t q_first = SmallestAbove(int64_t{g.lo.num} * u, g.lo.den, !g.lo.closed);
      const int64_t q_last = std::min(top, LargestBelow(int64_t{g.hi.num} * u, g.hi.den, !g.hi.closed));
      // Free stretches between blocked cells; the axis belongs to one
      // octant, and the diagonal target (u, u) also needs (u, u - 1) free.
      for (int64_t q = q_first; q <= q_last;) {
        const int64_t blocked_q = NextBlocked(blocked, column, o.dv, q, q_last);
        int64_t lo = q;
        int64_t hi = blocked_q - 1;
        if (lo == 0 && !o.own_axis) lo = 1;
        if (hi == u && (!o.own_diagonal || blocked[column + (u - 1) * o.dv] != 0)) hi = u - 1;
        if (lo <= hi) sink.Stretch(column + lo * o.dv, hi - lo + 1, o.dv);
        q = blocked_q + 1;
      }
    }
    if (u == last_column) break;

    // Only slopes of targets in later columns matter: q <= row_cap(p) for
    // p > u, and row_cap(p) / p does not grow with p.
    const Slope cap{static_cast<int32_t>(row_cap(u + 1)), u + 1, true};
    const int64_t v_cap = std::min<int64_t>(u + 1, o.vcap);
    const int32_t cell_lo_den = 2 * u + 1;
    const int32_t cell_hi_den = 2 * u - 1;
    next->clear();
    for (Gap g : *gaps) {
      if (Less(cap, g.hi)) g.hi = cap;
      if (!NonEmpty(g.lo, g.hi)) break;  // this and every later gap lie above the cap
      // Rows whose interval [(2v-1)/(2u+1), (2v+1)/(2u-1)] meets the gap.
      const int64_t v_first = SmallestAbove(int64_t{g.lo.num} * cell_hi_den, g.lo.den, !g.lo.closed) / 2;
      const int64_t v_last =
          std::min(v_cap, (LargestBelow(int64_t{g.hi.num} * cell_lo_den, g.hi.den, !g.hi.closed) + 1) / 2);
      Slope lo = g.lo;
      bool rest_visible = true;
      for (int64_t v = NextBlocked(blocked, column, o.dv, v_first, v_last); v <= v_last;
           v = NextBlocked(blocked, column, o.dv, v + 1, v_last)) {
        const Slope cell_lo{static_cast<int32_t>(2 * v - 1), cell_lo_den, false};
        if (NonEmpty(lo, cell_lo)) next->push_back(Gap{lo, cell_lo});
        lo = Slope{static_cast<int32_t>(2 * v + 1), cell_hi_den, false};
        if (!Less(lo, g.hi)) {
          rest_visible = false;
          break;
        }
      }
      if (rest_visible && NonEmpty(lo, g.hi)) next->push_back(Gap{lo, g.hi});
    }
    std::swap(gaps, next);
  }
}

}  // namespace

absl::StatusOr<LineOfSightModel> LineOfSightModel::Create(double range_m) {
  if (!std::isfinite(range_m) || range_m < 0.0) {
    return BadInput({"", -1, "range_m"}, absl::StrCat("must be a finite number of metres >= 0, got ", range_m));
  }
  return LineOfSightModel(range_m);
}

int64_t LineOfSightModel::MaxSquaredCellDistance(double resolution_m) const {
  double cells = range_m_ / resolution_m * (1.0 + kRangeSlack);
  if (!(cells < static_cast<double>(kMaxRangeCells))) cells = static_cast<double>(kMaxRangeCells);
  return static_cast<int64_t>(std::floor(cells * cells));
}

bool LineOfSightModel::Linked(const OccupancyGrid& grid, CellIndex a, CellIndex b) const {
  const CellIndex n = grid.cell_count();
  if (a < 0 || b < 0 || a >= n || b >= n) return false;
  if (grid.IsBlocked(a) || grid.IsBlocked(b)) return false;
  if (a == b) return true;
  const Cell ca = grid.CellOf(a);
  const Cell cb = grid.CellOf(b);
  const int64_t dx = cb.x - ca.x;
  const int64_t dy = cb.y - ca.y;
  if (dx * dx + dy * dy > MaxSquaredCellDistance(grid.resolution())) return false;

  // Walk the major axis cell column by cell column (p columns), in doubled
  // coordinates relative to a's centre: column u spans x in [2u-1, 2u+1]
  // clipped to [0, 2p], the segment is y = q·x / p and row v spans
  // [2v-1, 2v+1]. Row v of column u is touched iff the closed ranges overlap:
  //   ceil((q·x_lo - p) / 2p) <= v <= floor((q·x_hi + p) / 2p).
  // Both numerators grow by 2q <= 2p per column, so the quotients are kept
  // incrementally (one carry at most per column).
  const int64_t width = grid.width();
  int64_t p, q, major_step, minor_step;
  if (std::abs(dx) >= std::abs(dy)) {
    p = std::abs(dx);
    q = std::abs(dy);
    major_step = dx > 0 ? 1 : -1;
    minor_step = dy >= 0 ? width : -width;
  } else {
    p = std::abs(dy);
    q = std::abs(dx);
    major_step = dy > 0 ? width : -width;
    minor_step = dx >= 0 ? 1 : -1;
  }
  const uint8_t* blocked = grid.blocked_mask().data();
  const int64_t two_p = 2 * p;
  const int64_t two_q = 2 * q;
  // Column 0 (x in [0, 1]): rows 0 … floor((q + p) / 2p).
  int64_t last = (q + p) / two_p;
  int64_t last_rem = (q + p) % two_p;
  for (int64_t v = 0; v <= last; ++v) {
    if (blocked[a + v * minor_step] != 0) return false;
  }
  // Columns 1 … p - 1 (x_lo = 2u - 1, x_hi = 2u + 1): the lower bound's
  // numerator q·(2u-1) - p + 2p - 1 starts at q + p - 1 >= 0.
  int64_t first = (q + p - 1) / two_p;
  int64_t first_rem = (q + p - 1) % two_p;
  int64_t column = a;
  for (int64_t u = 1; u < p; ++u) {
    column += major_step;
    last_rem += two_q;
    if (last_rem >= two_p) {
      last_rem -= two_p;
      ++last;
    }
    for (int64_t v = first; v <= last; ++v) {
      if (blocked[column + v * minor_step] != 0) return false;
    }
    first_rem += two_q;
    if (first_rem >= two_p) {
      first_rem -= two_p;
      ++first;
    }
  }
  // Column p (x in [2p-1, 2p]): rows `first` … q (b's own row).
  column = a + p * major_step;
  for (int64_t v = first; v <= q; ++v) {
    if (blocked[column + v * minor_step] != 0) return false;
  }
  return true;
}

namespace {

// Every cell linked to the free in-grid `centre` except `centre` itself,
// octant by octant, into `sink`.
template <typename Sink>
void SweepAround(const OccupancyGrid& grid, CellIndex centre, int64_t max_d2, Sink& sink) {
  const int width = grid.width();
  const int height = grid.height();
  const int radius = static_cast<int>(std::min<int64_t>(IntegerSqrt(max_d2), std::max(width, height)));
  if (radius < 1) return;
  absl::InlinedVector<int64_t, 128> row_limit(radius + 1);
  for (int p = 0; p <= radius; ++p) row_limit[p] = IntegerSqrt(max_d2 - int64_t{p} * p);

  const Cell c = grid.CellOf(centre);
  const uint8_t* blocked = grid.blocked_mask().data();
  GapList gaps;
  GapList next;
  for (const int sx : {1, -1}) {
    for (const int sy : {1, -1}) {
      const int x_room = sx > 0 ? width - 1 - c.x : c.x;
      const int y_room = sy > 0 ? height - 1 - c.y : c.y;
      // u along x, v along y: owns the diagonals and the x axis (for sy > 0).
      SweepOctant(blocked, centre,
                  Octant{sx, int64_t{sy} * width, x_room, y_room, /*own_axis=*/sy > 0, /*own_diagonal=*/true},
                  radius, row_limit, gaps, next, sink);
      // u along y, v along x: owns the y axis (for sx > 0).
      SweepOctant(
          blocked, centre,
          Octant{int64_t{sy} * width, sx, y_room, x_room, /*own_axis=*/sx > 0, /*own_diagonal=*/false},
          radius, row_limit, gaps, next, sink);
    }
  }
}

}  // namespace

void LineOfSightModel::LinkedCells(const OccupancyGrid& grid, CellIndex centre,
                                   std::vector<CellIndex>* out) const {
  out->clear();
  if (centre < 0 || centre >= grid.cell_count() || grid.IsBlocked(centre)) return;
  out->push_back(centre);
  CellSink sink(out);
  SweepAround(grid, centre, MaxSquaredCellDistance(grid.resolution()), sink);
}

void LineOfSightModel::LinkedRuns(const OccupancyGrid& grid, CellIndex centre, std::vector<CellRun>* out) const {
  out->clear();
  if (centre < 0 || centre >= grid.cell_count() || grid.IsBlocked(centre)) return;
  out->push_back(CellRun{centre, 1, false});
  RunSink sink(out);
  SweepAround(grid, centre, MaxSquaredCellDistance(grid.resolution()), sink);
}

}  // namespace relayplan
