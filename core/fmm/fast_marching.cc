#include "core/fmm/fast_marching.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/fmm/path_descent.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#define RELAYPLAN_FMM_SSE2 1
#else
#define RELAYPLAN_FMM_SSE2 0
#endif

namespace relayplan {
namespace {

// Bucket width as a fraction of the smallest step cost. Any width gives the
// same field (see the header); this one minimises time on the default and
// large maps.
constexpr float kBucketWidthFactor = 4.0f;
constexpr int64_t kMaxBuckets = int64_t{1} << 16;
// Extra rows (and columns) allocated beyond what the front needs when the
// window grows, at least; growth also adds half the current extent.
constexpr int kMinGrowth = 16;
// Stored values: +infinity for a free cell not reached yet, kImpassableValue
// for an impassable cell (it acts as infinite in every min and is never
// updated), the sign bit set (-T) while a cell is queued, and kWindowEdge in
// the window's outermost cells where the window does not reach the grid's
// edge (its magnitude is kImpassableValue, so it too acts as infinite).
constexpr float kImpassableValue = std::numeric_limits<float>::max();
constexpr float kWindowEdge = -kImpassableValue;

// The padded rows [row_lo, row_hi) x columns [col_lo, col_hi) spanning the
// cells added; empty until one is.
struct PaddedBox {
  int row_lo = std::numeric_limits<int>::max();
  int row_hi = std::numeric_limits<int>::min();
  int col_lo = std::numeric_limits<int>::max();
  int col_hi = std::numeric_limits<int>::min();

  void Add(int64_t padded, int64_t padded_width) {
    const int row = static_cast<int>(padded / padded_width);
    const int col = static_cast<int>(padded % padded_width);
    row_lo = std::min(row_lo, row);
    row_hi = std::max(row_hi, row + 1);
    col_lo = std::min(col_lo, col);
    col_hi = std::max(col_hi, col + 1);
  }
  bool empty() const { return row_lo >= row_hi; }
};

// The Godunov update from the smaller horizontal (a) and vertical (b)
// neighbour values with step cost h.
template <typename Real>
inline Real SolveQuadratic(Real a, Real b, Real h) {
  if (a > b) std::swap(a, b);
  const Real gap = b - a;
  if (gap >= h) return a + h;  // also when b is +infinity
  return Real(0.5) * (a + b + std::sqrt(Real(2) * h * h - gap * gap));
}

absl::Status ValidateSources(const OccupancyGrid& grid, absl::Span<const CellIndex> sources,
                             const std::function<bool(CellIndex)>& passable) {
  if (sources.empty()) return absl::InvalidArgumentError("a march needs at least one source cell");
  for (const CellIndex s : sources) {
    if (s < 0 || s >= grid.cell_count()) {
      return absl::InvalidArgumentError(
          absl::StrCat("source cell index ", s, " is outside the ", grid.width(), " x ", grid.height(), " map"));
    }
    if (!passable(s)) {
      const Cell c = grid.CellOf(s);
      return absl::InvalidArgumentError(
          absl::StrCat("source cell (", c.x, ", ", c.y, ") is blocked or has speed 0"));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateSpeed(const OccupancyGrid& grid, absl::Span<const float> speed) {
  if (static_cast<int64_t>(speed.size()) != grid.cell_count()) {
    return absl::InvalidArgumentError(absl::StrCat("the speed field has ", speed.size(),
                                                   " values, the map has ", grid.cell_count(), " cells"));
  }
  for (size_t i = 0; i < speed.size(); ++i) {
    if (!std::isfinite(speed[i]) || speed[i] < 0.0f) {
      return absl::InvalidArgumentError(
          absl::StrCat("speed[", i, "] = ", speed[i], " is not a finite non-negative number"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

// ---------------------------------------------------------------------------
// SpeedGrid

std::shared_ptr<const SpeedGrid> SpeedGrid::Uniform(const OccupancyGrid& grid) {
  auto domain = std::shared_ptr<SpeedGrid>(new SpeedGrid());
  domain->width_ = grid.width();
  domain->height_ = grid.height();
  domain->resolution_ = grid.resolution();
  const int pw = grid.width() + 2;
  domain->blocked_.assign(static_cast<size_t>(pw) * (grid.height() + 2), 1);
  const std::vector<uint8_t>& mask = grid.blocked_mask();
  bool any_free = false;
  for (int y = 0; y < grid.height(); ++y) {
    const uint8_t* row = mask.data() + static_cast<size_t>(y) * grid.width();
    uint8_t* out = domain->blocked_.data() + static_cast<size_t>(y + 1) * pw + 1;
    for (int x = 0; x < grid.width(); ++x) {
      out[x] = row[x] != 0 ? 1 : 0;
      any_free |= row[x] == 0;
    }
  }
  const float r = static_cast<float>(grid.resolution());
  domain->min_step_cost_ = any_free ? r : 0.0f;
  domain->max_step_cost_ = any_free ? r : 0.0f;
  return domain;
}

absl::StatusOr<std::shared_ptr<const SpeedGrid>> SpeedGrid::WithSpeed(const OccupancyGrid& grid,
                                                                       absl::Span<const float> speed) {
  if (absl::Status status = ValidateSpeed(grid, speed); !status.ok()) return status;
  auto domain = std::shared_ptr<SpeedGrid>(new SpeedGrid());
  domain->width_ = grid.width();
  domain->height_ = grid.height();
  domain->resolution_ = grid.resolution();
  const int pw = grid.width() + 2;
  const size_t padded = static_cast<size_t>(pw) * (grid.height() + 2);
  domain->blocked_.assign(padded, 1);
  domain->step_cost_.assign(padded, kInfiniteDistance);
  const double r = grid.resolution();
  float lo = kInfiniteDistance;
  float hi = 0.0f;
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const CellIndex i = grid.Index(x, y);
      const size_t p = static_cast<size_t>(y + 1) * pw + x + 1;
      if (grid.IsBlocked(i) || speed[i] <= 0.0f) continue;
      const float cost = static_cast<float>(r / speed[i]);
      if (!std::isfinite(cost)) continue;  // a denormal speed: treat as impassable
      domain->blocked_[p] = 0;
      domain->step_cost_[p] = cost;
      lo = std::min(lo, cost);
      hi = std::max(hi, cost);
    }
  }
  domain->min_step_cost_ = hi > 0.0f ? lo : 0.0f;
  domain->max_step_cost_ = hi;
  return std::shared_ptr<const SpeedGrid>(std::move(domain));
}

int64_t SpeedGrid::bytes() const {
  return static_cast<int64_t>(blocked_.capacity() + step_cost_.capacity() * sizeof(float) + sizeof(*this));
}

// ---------------------------------------------------------------------------
// FastMarcher

absl::StatusOr<FastMarcher> FastMarcher::Create(std::shared_ptr<const SpeedGrid> domain,
                                                absl::Span<const CellIndex> sources) {
  if (domain == nullptr) return absl::InvalidArgumentError("the march has no domain");
  if (sources.empty()) return absl::InvalidArgumentError("a march needs at least one source cell");
  const int64_t cells = int64_t{domain->width()} * domain->height();
  for (const CellIndex s : sources) {
    if (s < 0 || s >= cells) {
      return absl::InvalidArgumentError(absl::StrCat("source cell index ", s, " is outside the ",
                                                     domain->width(), " x ", domain->height(), " map"));
    }
    if (!domain->IsPassable(s)) {
      return absl::InvalidArgumentError(absl::StrCat("source cell (", s % domain->width(), ", ",
                                                     s / domain->width(), ") is blocked or has speed 0"));
    }
  }
  FastMarcher m;
  m.domain_ = std::move(domain);
  m.padded_width_ = m.domain_->padded_width();
  m.padded_height_ = m.domain_->padded_height();

  const float min_cost = m.domain_->min_step_cost();
  const float max_cost = m.domain_->max_step_cost();
  float width = min_cost * kBucketWidthFactor;
  if (static_cast<double>(max_cost) / width + 3.0 > static_cast<double>(kMaxBuckets)) {
    width = max_cost / static_cast<float>(kMaxBuckets - 4);
  }
  m.bucket_width_ = width;
  m.inverse_bucket_width_ = 1.0f / width;
  const auto needed = static_cast<uint64_t>(std::floor(static_cast<double>(max_cost) / width)) + 3;
  m.buckets_.resize(std::bit_ceil(needed));
  for (Bucket& bucket : m.buckets_) Reserve(bucket, 4);  // March's room checks assume 4 at least

  PaddedBox box;
  for (const CellIndex s : sources) box.Add(m.domain_->Padded(s), m.padded_width_);
  m.GrowWindow(box.row_lo - 1 - kMinGrowth, box.row_hi + 1 + kMinGrowth, box.col_lo - 1 - kMinGrowth,
               box.col_hi + 1 + kMinGrowth);
  for (const CellIndex s : sources) {
    const int64_t local = m.LocalIndex(m.domain_->Padded(s));
    if (std::signbit(m.values_[static_cast<size_t>(local)])) continue;
    m.values_[static_cast<size_t>(local)] = -0.0f;
    Bucket& first = m.buckets_[0];
    Reserve(first, 1);
    first.cells[first.size++] = static_cast<int32_t>(local);
    ++m.entries_;
  }
  return m;
}

void FastMarcher::Reserve(Bucket& bucket, size_t extra) {
  if (bucket.size + extra <= bucket.cells.size()) return;
  bucket.cells.resize(std::max({bucket.size + extra, 2 * bucket.cells.size(), size_t{64}}));
}

void FastMarcher::GrowWindow(int row_lo, int row_hi, int col_lo, int col_hi) {
  // The interior must hold the wanted cells; the storage adds the edge ring.
  row_lo = std::max(0, row_lo - 1);
  row_hi = std::min(padded_height_, row_hi + 1);
  col_lo = std::max(0, col_lo - 1);
  col_hi = std::min(padded_width_, col_hi + 1);
  if (!domain_->uniform()) {  // step costs are read by padded index: whole rows
    col_lo = 0;
    col_hi = padded_width_;
  }
  int new_row_begin = row_lo;
  int new_row_end = row_hi;
  int new_col_begin = col_lo;
  int new_col_end = col_hi;
  if (!values_.empty()) {
    const int row_extra = std::max(kMinGrowth, (row_end_ - row_begin_) / 2);
    const int col_extra = std::max(kMinGrowth, (col_end_ - col_begin_) / 2);
    new_row_begin = row_lo < row_begin_ ? std::max(0, row_lo - row_extra) : row_begin_;
    new_row_end = row_hi > row_end_ ? std::min(padded_height_, row_hi + row_extra) : row_end_;
    new_col_begin = col_lo < col_begin_ ? std::max(0, col_lo - col_extra) : col_begin_;
    new_col_end = col_hi > col_end_ ? std::min(padded_width_, col_hi + col_extra) : col_end_;
    if (new_row_begin == row_begin_ && new_row_end == row_end_ && new_col_begin == col_begin_ &&
        new_col_end == col_end_) {
      return;
    }
  }
  const int64_t pw = padded_width_;
  const int64_t width = new_col_end - new_col_begin;
  const int64_t rows = new_row_end - new_row_begin;
  decltype(values_) values(static_cast<size_t>(rows * width + kValuePadding));
  const uint8_t* blocked = domain_->padded_blocked().data();
  // Each new cell is written once: the old interior's values (its edge ring
  // held markers, not values) are copied, every other cell starts from the
  // grid (impassable or not reached).
  const auto fill = [&](int r, int c_begin, int c_end) {
    const uint8_t* in = blocked + r * pw + c_begin;
    float* out = values.data() + (r - new_row_begin) * width + (c_begin - new_col_begin);
    for (int64_t x = 0; x < c_end - c_begin; ++x) out[x] = in[x] ? kImpassableValue : kInfiniteDistance;
  };
  int r0 = new_row_end;  // the old interior: rows [r0, r1) x columns [c0, c1)
  int r1 = new_row_end;
  int c0 = new_col_begin;
  int c1 = new_col_begin;
  if (!values_.empty()) {
    r0 = row_begin_ + (row_begin_ > 0);
    r1 = row_end_ - (row_end_ < padded_height_);
    c0 = col_begin_ + (col_begin_ > 0);
    c1 = col_end_ - (col_end_ < padded_width_);
  }
  for (int r = new_row_begin; r < r0; ++r) fill(r, new_col_begin, new_col_end);
  for (int r = r0; r < r1; ++r) {
    fill(r, new_col_begin, c0);
    const float* in = values_.data() + (r - row_begin_) * window_width_ + (c0 - col_begin_);
    std::copy(in, in + (c1 - c0), values.data() + (r - new_row_begin) * width + (c0 - new_col_begin));
    fill(r, c1, new_col_end);
  }
  for (int r = std::max(r0, r1); r < new_row_end; ++r) fill(r, new_col_begin, new_col_end);
  if (!values_.empty()) {
    // Queued cells move to their new local index.
    for (Bucket& bucket : buckets_) {
      for (size_t k = 0; k < bucket.size; ++k) {
        int32_t& entry = bucket.cells[k];
        const int64_t r = entry / window_width_ + row_begin_;
        const int64_t c = entry % window_width_ + col_begin_;
        entry = static_cast<int32_t>((r - new_row_begin) * width + (c - new_col_begin));
      }
    }
  }
  if (new_row_begin > 0) std::fill(values.begin(), values.begin() + width, kWindowEdge);
  if (new_row_end < padded_height_) std::fill(values.begin() + (rows - 1) * width, values.begin() + rows * width, kWindowEdge);
  std::fill(values.begin() + rows * width, values.end(), kImpassableValue);
  for (int64_t r = 0; r < rows; ++r) {
    if (new_col_begin > 0) values[static_cast<size_t>(r * width)] = kWindowEdge;
    if (new_col_end < padded_width_) values[static_cast<size_t>(r * width + width - 1)] = kWindowEdge;
  }
  values_ = std::move(values);
  row_begin_ = new_row_begin;
  row_end_ = new_row_end;
  col_begin_ = new_col_begin;
  col_end_ = new_col_end;
  window_width_ = width;
}

int64_t FastMarcher::GrowAround(int64_t local) {
  const int64_t p = (local / window_width_ + row_begin_) * padded_width_ + local % window_width_ + col_begin_;
  const int row = static_cast<int>(p / padded_width_);
  const int col = static_cast<int>(p % padded_width_);
  // A pop reads its neighbours' neighbours: two cells each way.
  GrowWindow(row - 2, row + 3, col - 2, col + 3);
  return LocalIndex(p);
}

int64_t FastMarcher::LocalIndex(int64_t p) const {
  if (window_width_ == padded_width_) {  // whole rows (complete fields among them): no division
    const int64_t first = int64_t{row_begin_ + (row_begin_ > 0)} * padded_width_;
    const int64_t end = int64_t{row_end_ - (row_end_ < padded_height_)} * padded_width_;
    return p >= first && p < end ? p - int64_t{row_begin_} * padded_width_ : -1;
  }
  const int64_t row = p / padded_width_;
  const int64_t col = p % padded_width_;
  if (row < row_begin_ + (row_begin_ > 0) || row >= row_end_ - (row_end_ < padded_height_) ||
      col < col_begin_ + (col_begin_ > 0) || col >= col_end_ - (col_end_ < padded_width_)) {
    return -1;
  }
  return (row - row_begin_) * window_width_ + (col - col_begin_);
}

float FastMarcher::ValuePadded(int64_t p) const {
  const int64_t local = LocalIndex(p);
  if (local < 0) return kInfiniteDistance;
  const float v = std::fabs(values_[static_cast<size_t>(local)]);
  return v == kImpassableValue ? kInfiniteDistance : v;
}

bool FastMarcher::IsFrozenPadded(int64_t p) const {
  if (complete_ || domain_->padded_blocked()[static_cast<size_t>(p)] != 0) return true;
  const float v = ValuePadded(p);  // not the impassable marker here
  return v < kInfiniteDistance && BucketOf(v) < current_bucket_;
}

bool FastMarcher::IsFrozen(CellIndex cell) const { return IsFrozenPadded(domain_->Padded(cell)); }

float FastMarcher::frozen_below() const {
  if (complete_) return kInfiniteDistance;
  return static_cast<float>(current_bucket_) * bucket_width_;
}

std::vector<float> FastMarcher::FrozenValues() const {
  const int w = domain_->width();
  const int h = domain_->height();
  std::vector<float> out(static_cast<size_t>(w) * h, kInfiniteDistance);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int64_t p = int64_t{y + 1} * padded_width_ + x + 1;
      if (IsFrozenPadded(p)) out[static_cast<size_t>(y) * w + x] = ValuePadded(p);
    }
  }
  return out;
}

int64_t FastMarcher::bytes_held() const {
  int64_t bytes = static_cast<int64_t>(sizeof(*this) + values_.capacity() * sizeof(float) +
                                       buckets_.capacity() * sizeof(Bucket));
  for (const Bucket& b : buckets_) bytes += static_cast<int64_t>(b.cells.capacity() * sizeof(int32_t));
  return bytes;
}

void FastMarcher::Finish() {
  complete_ = true;
  std::vector<Bucket>().swap(buckets_);
  entries_ = 0;
  slot_position_ = 0;
}

absl::StatusOr<std::vector<int64_t>> FastMarcher::PaddedTargets(absl::Span<const CellIndex> targets) const {
  const int64_t cells = int64_t{domain_->width()} * domain_->height();
  std::vector<int64_t> padded;
  padded.reserve(targets.size());
  for (const CellIndex t : targets) {
    if (t < 0 || t >= cells) {
      return absl::InvalidArgumentError(absl::StrCat("target cell index ", t, " is outside the ",
                                                     domain_->width(), " x ", domain_->height(), " map"));
    }
    padded.push_back(domain_->Padded(t));
  }
  return padded;
}

absl::Status FastMarcher::EnsureFrozen(absl::Span<const CellIndex> targets, const StopCondition& stop) {
  absl::StatusOr<std::vector<int64_t>> padded = PaddedTargets(targets);
  if (!padded.ok()) return padded.status();
  if (complete_ || padded->empty()) return absl::OkStatus();
  GrowToHold(*padded);
  return domain_->uniform() ? March<true, false, true>(*padded, stop) : March<false, false, true>(*padded, stop);
}

void FastMarcher::GrowToHold(absl::Span<const int64_t> padded_targets) {
  // The march pops every passable target not frozen yet, or completes the
  // field (when one is unreachable).
  PaddedBox box;
  for (const int64_t p : padded_targets) {
    if (!IsFrozenPadded(p)) box.Add(p, padded_width_);  // blocked cells count as frozen
  }
  if (!box.empty()) GrowWindow(box.row_lo - 2, box.row_hi + 2, box.col_lo - 2, box.col_hi + 2);
}

absl::Status FastMarcher::EnsureAnyFrozen(absl::Span<const CellIndex> targets, const StopCondition& stop) {
  absl::StatusOr<std::vector<int64_t>> padded = PaddedTargets(targets);
  if (!padded.ok()) return padded.status();
  if (complete_ || padded->empty()) return absl::OkStatus();
  return domain_->uniform() ? March<true, true, true>(*padded, stop) : March<false, true, true>(*padded, stop);
}

absl::Status FastMarcher::Complete(const StopCondition& stop) {
  if (complete_) return absl::OkStatus();
  GrowWindow(0, padded_height_, 0, padded_width_);
  return domain_->uniform() ? March<true, false, true>({}, stop) : March<false, false, true>({}, stop);
}

namespace fmm_internal {
absl::Status CompleteWithScalarUpdates(FastMarcher& march) {
  if (march.complete_) return absl::OkStatus();
  march.GrowWindow(0, march.padded_height_, 0, march.padded_width_);
  return march.domain_->uniform() ? march.March<true, false, false>({}, StopCondition())
                                  : march.March<false, false, false>({}, StopCondition());
}
}  // namespace fmm_internal

#if RELAYPLAN_FMM_SSE2
// March's queue and pops for the uniform speed, with the four neighbour
// updates of a pop computed side by side: the 3 x 3 values around the popped
// cell (three 4-float loads) hold every neighbour and every neighbour's
// other-axis pair, and each lane performs exactly the scalar operations of
// SolveQuadratic (IEEE single precision, no fused multiply-add), so the
// values are bit for bit the scalar ones; the lowered lanes are stored and
// pushed in the scalar order W, E, S, N. With the uniform speed a candidate
// lies within one step cost (a quarter bucket) of the popped value, so its
// bucket is the current one or the next, whose ends are kept here (any other
// bucket goes through Push). Which lowered lane goes to which bucket is
// decided four lanes at a time (bucket numbers as int32: below 2^31 because
// a distance is at most cells x step and a bucket is 4 steps); each lowered
// lane writes its index at the end of both buckets and advances the one it
// belongs to, without a branch. A pop that lowers one lane (about 91 % of
// them) stores it without the loop over the lowered lanes; storing all four
// lanes (a blend) or a branch per lane measured 10 % and 40 % slower.
//
// The pops run in stretches (Step) with no call in them: a stretch ends at
// the 4096th pop for the stop check, before the two buckets' room for four
// entries a pop could run out, at the end of the bucket, and at the rare
// events (the window's edge, another bucket), which Advance handles. With
// the buckets walked through end pointers (BM_FastMarching_LargeScenario
// 43.3-43.4 -> 38.9-39.7 ms with the one-lane path, 2026-12-25).
template <bool kAny>
class FastMarcher::VectorMarch {
 public:
  VectorMarch(FastMarcher& march, absl::Span<const int64_t> targets)
      : m_(march),
        targets_(targets),
        bucket_mask_(static_cast<int64_t>(march.buckets_.size()) - 1),
        entries_(march.entries_),
        pops_(march.pops_) {
    const auto step = static_cast<float>(march.domain_->resolution());
    h_.constants = {_mm_set1_ps(step), _mm_set1_ps(2.0f * step * step), _mm_set1_ps(march.inverse_bucket_width_)};
    h_.current = march.current_bucket_;
    position_ = march.slot_position_;
    Refresh();
  }

  // Marches until the targets are frozen (all, or one for kAny; none: to
  // the end): March's result.
  absl::Status Run(const StopCondition& stop) {
    if (Begin() == State::kDone) return status_;
    while (true) {
      Hot h = h_;
      while (Step(h)) {
      }
      h_ = h;
      if (Advance(stop) == State::kDone) return status_;
    }
  }

 private:
  enum class State { kRunning, kDone };
  // What a Step reads and changes, apart from the rare events: a copy lives
  // in the stepping loop's registers (a Step's stores of values could alias
  // members, so the compiler would keep them in memory).
  struct Hot {
    struct Constants {
      __m128 step;
      __m128 two_step_squared;
      __m128 inverse;
    } constants;
    float* t = nullptr;  // the window (FastMarcher::values_)
    int64_t w = 0;
    int64_t current = 0;             // the current bucket
    const int32_t* read = nullptr;   // its next entry
    int32_t* slot_end = nullptr;     // its end
    int32_t* next_end = nullptr;     // the next bucket's end
    __m128i slot_kb = _mm_setzero_si128();
    __m128i next_kb = _mm_setzero_si128();
    int64_t budget = 0;  // pops left in the stretch
  };

  // Before the first Step: kDone (status_) when the targets are frozen
  // already, or the march ended.
  State Begin() {
    if (!targets_.empty() && TargetsFrozen()) return State::kDone;
    return Advance(StopCondition());
  }

  // Pops the next queued cell of the stretch (stale entries skipped), with
  // `h` Run's copy of h_ (written back before any other call); false when
  // the stretch has ended (then Advance, before any more Steps).
  [[gnu::always_inline]] bool Step(Hot& h) {
    const __m128 half = _mm_set1_ps(0.5f);
    const __m128 impassable = _mm_set1_ps(kImpassableValue);
    const __m128 sign = _mm_set1_ps(-0.0f);
    while (h.read < h.slot_end) {
      const int64_t lc = *h.read++;
      const float raw_c = h.t[lc];
      // Not queued: a stale entry. A queued cell with an entry here has its
      // value in this bucket (no bucket check): values only fall, never
      // below the popped value, and no push goes as far as the ring's size
      // ahead (a uniform candidate is within a quarter bucket of the pop).
      if (!std::signbit(raw_c)) [[unlikely]] continue;
      const float v = -raw_c;
      const float* below = h.t + lc - h.w;
      const float* above = h.t + lc + h.w;
      _mm_prefetch(reinterpret_cast<const char*>(above + 2 * h.w), _MM_HINT_T0);
      _mm_prefetch(reinterpret_cast<const char*>(below - 2 * h.w), _MM_HINT_T0);
      const __m128 below_row = _mm_loadu_ps(below - 1);  // b-1 b0 b1 b2
      const __m128 row = _mm_loadu_ps(h.t + lc - 1);       // r-1 r0 r1 r2
      const __m128 above_row = _mm_loadu_ps(above - 1);  // a-1 a0 a1 a2
      const __m128 low_pairs = _mm_unpacklo_ps(below_row, above_row);  // b-1 a-1 b0 a0
      const __m128 raw = _mm_shuffle_ps(row, low_pairs, _MM_SHUFFLE(3, 2, 2, 0));  // W E S N: r-1 r1 b0 a0
      const __m128 magnitude = _mm_andnot_ps(sign, raw);
      const int unusable = _mm_movemask_ps(_mm_cmpeq_ps(magnitude, impassable));  // blocked lanes
      // The window's edge marker is the negative impassable magnitude.
      if ((unusable & _mm_movemask_ps(raw)) != 0) [[unlikely]] {
        --h.read;  // popped again once the window has grown
        grow_at_ = lc;
        return false;
      }
      const __m128 corners =
          _mm_andnot_ps(sign, _mm_unpacklo_ps(low_pairs, _mm_unpackhi_ps(below_row, above_row)));  // b-1 b1 a-1 a1
      const __m128 other = _mm_min_ps(_mm_shuffle_ps(corners, corners, _MM_SHUFFLE(2, 0, 1, 0)),   // b-1 b1 b-1 a-1
                                      _mm_shuffle_ps(corners, corners, _MM_SHUFFLE(3, 1, 3, 2)));  // a-1 a1 b1 a1
      h.t[lc] = v;  // after the loads that cover it: no store-to-load stall
      --h.budget;
      const __m128 value = _mm_set1_ps(v);
      const __m128 lo = _mm_min_ps(value, other);
      const __m128 hi = _mm_max_ps(value, other);
      const __m128 gap = _mm_sub_ps(hi, lo);
      const __m128 one_sided = _mm_add_ps(lo, h.constants.step);
      const __m128 root = _mm_sqrt_ps(_mm_sub_ps(h.constants.two_step_squared, _mm_mul_ps(gap, gap)));
      const __m128 two_sided = _mm_mul_ps(half, _mm_add_ps(_mm_add_ps(lo, hi), root));
      const __m128 use_one_sided = _mm_cmpge_ps(gap, h.constants.step);
      const __m128 candidate = _mm_max_ps(
          _mm_or_ps(_mm_and_ps(use_one_sided, one_sided), _mm_andnot_ps(use_one_sided, two_sided)), value);
      const int lower = _mm_movemask_ps(_mm_cmplt_ps(candidate, magnitude)) & ~unusable;
      if (lower != 0) {
        const __m128i kb = _mm_cvttps_epi32(_mm_mul_ps(candidate, h.constants.inverse));
        const __m128i old_kb = _mm_cvttps_epi32(_mm_mul_ps(magnitude, h.constants.inverse));
        const int queued = _mm_movemask_ps(raw);
        const int same = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(kb, old_kb)));
        const int pushes = lower & ~(queued & same);
        const int to_slot = pushes & _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(kb, h.slot_kb)));
        const int to_next = pushes & _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(kb, h.next_kb)));
        _mm_store_ps(negated_, _mm_xor_ps(candidate, sign));
        if ((lower & (lower - 1)) == 0) [[likely]] {  // one lane, as in most pops
          const int k = std::countr_zero(static_cast<unsigned>(lower));
          const int64_t n = lc + offsets_[k];
          h.t[n] = negated_[k];
          *h.slot_end = static_cast<int32_t>(n);
          h.slot_end += static_cast<unsigned>(to_slot) >> k;  // 1 when it goes there, else 0
          *h.next_end = static_cast<int32_t>(n);
          h.next_end += static_cast<unsigned>(to_next) >> k;
        } else {
          int rest = lower;
          do {
            const int k = std::countr_zero(static_cast<unsigned>(rest));
            rest &= rest - 1;
            const int64_t n = lc + offsets_[k];
            h.t[n] = negated_[k];
            *h.slot_end = static_cast<int32_t>(n);
            h.slot_end += (to_slot >> k) & 1;
            *h.next_end = static_cast<int32_t>(n);
            h.next_end += (to_next >> k) & 1;
          } while (rest != 0);
        }
        if ((pushes & ~(to_slot | to_next)) != 0) [[unlikely]] {
          rare_ = pushes & ~(to_slot | to_next);
          rare_cell_ = lc;
          return false;
        }
      }
      return h.budget != 0;
    }
    return false;
  }

  // Ends the stretch (the rare events, the stop check) and begins the next,
  // moving on through the buckets: kRunning, or kDone with status_ — OK when
  // the targets are frozen or the field is complete, the stop condition's
  // status when it fired (the march is then resumable).
  State Advance(const StopCondition& stop) {
    if (in_stretch_ && EndStretch() && (pops_ & 4095) == 0 && stop.ShouldStop()) [[unlikely]] {
      Save();
      status_ = stop.Status();
      return State::kDone;
    }
    while (true) {
      if (slot_ != nullptr) {
        if (h_.read < h_.slot_end) {
          BeginStretch();
          return State::kRunning;
        }
        // The current bucket is empty: every value below the next is final.
        entries_ -= static_cast<int64_t>(slot_->size);
        slot_->size = 0;
        slot_ = nullptr;
        position_ = 0;
        ++h_.current;
        if (!targets_.empty()) {
          Save();
          if (TargetsFrozen()) return State::kDone;
        }
      }
      if (entries_ <= 0) {
        Save();
        m_.Finish();
        return State::kDone;
      }
      slot_ = &m_.buckets_[static_cast<size_t>(h_.current & bucket_mask_)];
      next_ = &m_.buckets_[static_cast<size_t>((h_.current + 1) & bucket_mask_)];
      h_.slot_kb = _mm_set1_epi32(static_cast<int32_t>(h_.current));
      h_.next_kb = _mm_set1_epi32(static_cast<int32_t>(h_.current + 1));
      LoadBuckets();
    }
  }

  // Room in both buckets for this many pops' entries (four each, at most)
  // at the start of a stretch.
  static constexpr size_t kRoomPops = 256;

  // Counts the stretch's pops, stores the buckets' sizes and handles the
  // event that ended it; true when it popped at least one cell.
  bool EndStretch() {
    in_stretch_ = false;
    pops_ += stretch_ - h_.budget;
    StoreSizes();
    if (grow_at_ >= 0) [[unlikely]] {
      m_.GrowAround(grow_at_);
      grow_at_ = -1;
      Refresh();
      LoadBuckets();
    }
    for (int k = 0; k < 4; ++k) {
      if (((rare_ >> k) & 1) == 0) continue;
      Push(m_.BucketOf(-negated_[k]), rare_cell_ + offsets_[k]);
      LoadBuckets();
    }
    rare_ = 0;
    return h_.budget != stretch_;
  }
  bool TargetsFrozen() {
    if constexpr (kAny) {
      return std::any_of(targets_.begin(), targets_.end(), [&](int64_t p) { return m_.IsFrozenPadded(p); });
    }
    while (target_cursor_ < targets_.size() && m_.IsFrozenPadded(targets_[target_cursor_])) ++target_cursor_;
    return target_cursor_ == targets_.size();
  }
  void Refresh() {
    h_.t = m_.values_.data();
    h_.w = m_.window_width_;
    offsets_[0] = -1;
    offsets_[1] = 1;
    offsets_[2] = -h_.w;
    offsets_[3] = h_.w;
  }
  // Writes the two buckets' sizes back, counting the entries pushed into
  // them since the last store (Step only advances the local sizes).
  void StoreSizes() {
    const auto slot_size = static_cast<size_t>(h_.slot_end - slot_->cells.data());
    const auto next_size = static_cast<size_t>(h_.next_end - next_->cells.data());
    entries_ += static_cast<int64_t>(slot_size - slot_->size) + static_cast<int64_t>(next_size - next_->size);
    slot_->size = slot_size;
    next_->size = next_size;
    position_ = static_cast<size_t>(h_.read - slot_->cells.data());
  }
  void LoadBuckets() {
    h_.read = slot_->cells.data() + position_;
    h_.slot_end = slot_->cells.data() + slot_->size;
    h_.next_end = next_->cells.data() + next_->size;
  }
  void BeginStretch() {
    // The sizes are stored here.
    if (slot_->cells.size() < slot_->size + 4 * kRoomPops || next_->cells.size() < next_->size + 4 * kRoomPops) {
      Reserve(*slot_, 4 * kRoomPops);
      Reserve(*next_, 4 * kRoomPops);
      LoadBuckets();
    }
    const size_t room = std::min(slot_->cells.size() - slot_->size, next_->cells.size() - next_->size) / 4;
    stretch_ = std::min(static_cast<int64_t>(room), 4096 - (pops_ & 4095));
    h_.budget = stretch_;
    in_stretch_ = true;
  }
  // Queues local cell `n` in bucket `kb` (the sizes are stored).
  void Push(int64_t kb, int64_t n) {
    Bucket& bucket = m_.buckets_[static_cast<size_t>(kb & bucket_mask_)];
    Reserve(bucket, 1);
    bucket.cells[bucket.size++] = static_cast<int32_t>(n);
    ++entries_;
  }
  void Save() {
    m_.entries_ = entries_;
    m_.pops_ = pops_;
    m_.current_bucket_ = h_.current;
    m_.slot_position_ = position_;
  }

  FastMarcher& m_;
  const absl::Span<const int64_t> targets_;
  size_t target_cursor_ = 0;
  const int64_t bucket_mask_;
  Hot h_;
  int64_t offsets_[4] = {};  // W E S N, refreshed whenever the window grows
  // The queue's counters live here while marching; Save writes them back
  // (with the current bucket).
  int64_t entries_;
  int64_t pops_;
  size_t position_ = 0;  // of h_.read in the current bucket, as of the last StoreSizes
  // The current bucket (null between buckets) and the next.
  Bucket* slot_ = nullptr;
  Bucket* next_ = nullptr;
  // The stretch: its length in pops (h_.budget: the pops left).
  bool in_stretch_ = false;
  int64_t stretch_ = 0;
  // The event that ended it, if any.
  int64_t grow_at_ = -1;  // a cell next to the window's edge, not popped yet
  int rare_ = 0;          // lanes of the last pop queued in another bucket
  int64_t rare_cell_ = 0;
  alignas(16) float negated_[4] = {};
  absl::Status status_;
};
#endif

template <bool kUniform, bool kAny, bool kVector>
absl::Status FastMarcher::March(absl::Span<const int64_t> targets, const StopCondition& stop) {
#if RELAYPLAN_FMM_SSE2
  if constexpr (kUniform && kVector) {
    VectorMarch<kAny> march(*this, targets);
    return march.Run(stop);
  }
#endif
  const float uniform_cost = static_cast<float>(domain_->resolution());
  const int64_t bucket_mask = static_cast<int64_t>(buckets_.size()) - 1;
  const float inverse_width = inverse_bucket_width_;
  // Refreshed whenever the window grows. Non-uniform windows are whole rows,
  // so a local index plus the window's first padded cell is a padded index.
  float* t = nullptr;
  int64_t w = 0;
  const float* cost = nullptr;
  const auto refresh = [&] {
    t = values_.data();
    w = window_width_;
    if constexpr (!kUniform) cost = domain_->padded_step_cost().data() + int64_t{row_begin_} * padded_width_;
  };
  refresh();

  size_t cursor = 0;
  const auto targets_frozen = [&] {
    if constexpr (kAny) {
      return std::any_of(targets.begin(), targets.end(), [&](int64_t p) { return IsFrozenPadded(p); });
    }
    while (cursor < targets.size() && IsFrozenPadded(targets[cursor])) ++cursor;
    return cursor == targets.size();
  };
  if (!targets.empty() && targets_frozen()) return absl::OkStatus();

  // The queue's counters live here while marching (the pushes' stores could
  // alias members); `save` writes them back.
  int64_t entries = entries_;
  int64_t pops = pops_;
  int64_t current = current_bucket_;
  size_t position = slot_position_;
  const auto save = [&] {
    entries_ = entries;
    pops_ = pops;
    current_bucket_ = current;
    slot_position_ = position;
  };
  // Moves on from the current bucket `slot`, emptied; true when the targets
  // are frozen then.
  const auto bucket_done = [&](Bucket& slot) {
    entries -= static_cast<int64_t>(slot.size);
    slot.size = 0;
    position = 0;
    ++current;
    if (targets.empty()) return false;
    save();
    return targets_frozen();
  };
  const auto finish = [&] {
    save();
    Finish();
    return absl::OkStatus();
  };

  // Queues local cell `n` in bucket `kb`.
  const auto push = [&](int64_t kb, int64_t n) {
    Bucket& bucket = buckets_[static_cast<size_t>(kb & bucket_mask)];
    Reserve(bucket, 1);
    bucket.cells[bucket.size++] = static_cast<int32_t>(n);
    ++entries;
  };
  // Lowers local cell `n` (stored `raw`, magnitude `old`) to `candidate` if
  // smaller, queueing it in the candidate's bucket.
  const auto relax = [&](int64_t n, float raw, float old, float candidate) {
    if (!(candidate < old)) return;
    t[n] = -candidate;
    const int64_t kb = static_cast<int64_t>(candidate * inverse_width);
    if (!std::signbit(raw) || kb != static_cast<int64_t>(old * inverse_width)) push(kb, n);
  };
  // Updates the neighbours of the popped local cell `lc` (final value v).
  // A neighbour's update uses v on the popped cell's axis and the current
  // smaller value on the other axis (exact: see the header). A neighbour at
  // or below v cannot improve, and candidates never fall below v. Returns
  // false, having changed nothing that a repeat would not, when a neighbour
  // is the window's edge: the caller grows the window and repeats.
  const auto update_neighbours = [&](int64_t lc, float v) {
    // `across`: the stride of the axis perpendicular to the step.
    const auto update = [&](int64_t n, int64_t across) {
      const float raw = t[n];
      const float tn = std::fabs(raw);
      if (tn <= v || tn == kImpassableValue) return raw != kWindowEdge;
      const float h = kUniform ? uniform_cost : cost[n];
      const float other = std::min(std::fabs(t[n - across]), std::fabs(t[n + across]));
      relax(n, raw, tn, std::max(SolveQuadratic(v, other, h), v));  // symmetric in its first two
      return true;
    };
    return update(lc - 1, w) && update(lc + 1, w) && update(lc - w, 1) && update(lc + w, 1);
  };

  while (entries > 0) {
    Bucket& slot = buckets_[static_cast<size_t>(current & bucket_mask)];
    while (position < slot.size) {
      int64_t lc = slot.cells[position++];
      const float raw_c = t[lc];
      if (!std::signbit(raw_c)) continue;  // not queued: a stale entry
      const float v = -raw_c;
      if (static_cast<int64_t>(v * inverse_width) != current) continue;  // stale
      t[lc] = v;
      ++pops;
      while (!update_neighbours(lc, v)) {
        lc = GrowAround(lc);
        refresh();
      }
      if ((pops & 4095) == 0 && stop.ShouldStop()) {
        save();
        return stop.Status();
      }
    }
    if (bucket_done(slot)) return absl::OkStatus();
  }
  return finish();
}

// ---------------------------------------------------------------------------
// DescentMap (path_descent.h): here, because it reads the window directly.

namespace {

// DescendPath's step from a cell of value v > 0 (descent_internal codes),
// given its neighbours' values n[k] in kSteps order (+infinity when the step
// is not allowed). The steepest slope (v - n) / length wins, ties to the
// first step. Axis slopes are v - n exactly; among diagonals the largest
// v - n gives the largest slope (division by a constant is monotonic), so
// one division decides, and more only where rounding could tie.
uint8_t DescentStep(float v, const float (&n)[8]) {
  using descent_internal::kDiagonal;
  float best_axis = 0.0f;
  int axis = -1;
  for (int k = 0; k < 4; ++k) {
    if (!(n[k] < v)) continue;
    const float slope = v - n[k];
    if (slope > best_axis) {
      best_axis = slope;
      axis = k;
    }
  }
  float largest = 0.0f;
  for (int k = 4; k < 8; ++k) {
    if (n[k] < v) largest = std::max(largest, v - n[k]);
  }
  if (largest > 0.0f) {
    const float best_diagonal = largest / kDiagonal;
    if (best_diagonal > best_axis) {
      for (int k = 4; k < 8; ++k) {
        if (n[k] < v && (v - n[k] == largest || (v - n[k]) / kDiagonal == best_diagonal)) {
          return static_cast<uint8_t>(k + 1);
        }
      }
    }
  }
  return axis >= 0 ? static_cast<uint8_t>(axis + 1) : descent_internal::kStuckCode;
}

}  // namespace

namespace fmm_internal {

// The descent step (descent_internal code) of every frozen cell of a field,
// read from its window. Cells not frozen, blocked or unreachable have none.
class DescentSteps {
 public:
  explicit DescentSteps(const FastMarcher& field) : field_(field), blocked_(field.domain_->padded_blocked().data()) {
    const int64_t ww = field.window_width_;
    for (int k = 0; k < 8; ++k) step_local_[k] = descent_internal::kSteps[k].dy * ww + descent_internal::kSteps[k].dx;
  }

  // True when the cell at window index `local` (inside the window's
  // interior) is frozen at a finite value; then *code is its step. The 3 x 3
  // values around it decide: a blocked cell holds the impassable marker, so
  // it reads as +infinity like an unreached one, and a diagonal is allowed
  // when neither side cell holds it. (A side cell on the window's edge holds
  // the edge marker instead, but then so does the diagonal cell beyond it.)
  bool CodeOf(int64_t local, uint8_t* code) const {
    const float* c = field_.values_.data() + local;
    const float v = Value(c[0]);
    if (!(v < kInfiniteDistance) || !(field_.complete_ || field_.BucketOf(v) < field_.current_bucket_)) return false;
    *code = v > 0.0f ? Step(c, v) : descent_internal::kSourceCode;
    return true;
  }
  // Local index of padded cell p, which must lie in the window's interior.
  int64_t Local(int64_t p) const {
    return (p / field_.padded_width_ - field_.row_begin_) * field_.window_width_ +
           (p % field_.padded_width_ - field_.col_begin_);
  }
  bool Blocked(int64_t p) const { return blocked_[p] != 0; }
  // The local index offset of step `code` (1-8).
  int64_t LocalStep(uint8_t code) const { return step_local_[code - 1]; }

 private:
  static float Value(float raw) {
    const float v = std::fabs(raw);
    return v == kImpassableValue ? kInfiniteDistance : v;
  }
  // DescentStep of the cell at `c` (value v > 0) from its 3 x 3 values.
  uint8_t Step(const float* c, float v) const {
    const int64_t ww = field_.window_width_;
    float n[8];
    for (int k = 0; k < 8; ++k) n[k] = Value(c[step_local_[k]]);
    for (int k = 4; k < 8; ++k) {  // no corner cutting
      if (c[descent_internal::kSteps[k].dx] == kImpassableValue ||
          c[descent_internal::kSteps[k].dy * ww] == kImpassableValue) {
        n[k] = kInfiniteDistance;
      }
    }
    return DescentStep(v, n);
  }
  const FastMarcher& field_;
  const uint8_t* blocked_;
  int64_t step_local_[8];
};

}  // namespace fmm_internal

DescentMap DescentMap::Build(const FastMarcher& field) {
  using namespace descent_internal;
  const SpeedGrid& domain = field.domain();
  DescentMap map;
  map.width_ = domain.width();
  map.height_ = domain.height();
  map.codes_.assign(static_cast<size_t>((int64_t{map.width_} * map.height_ + 1) / 2), 0xff);
  const fmm_internal::DescentSteps steps(field);
  const int64_t pw = field.padded_width_;
  const int64_t ww = field.window_width_;
  // In-map cells of the window's interior (their 8 neighbours are stored).
  const int r0 = std::max(1, field.row_begin_ + (field.row_begin_ > 0));
  const int r1 = std::min(field.padded_height_ - 1, field.row_end_ - (field.row_end_ < field.padded_height_));
  const int c0 = std::max(1, field.col_begin_ + (field.col_begin_ > 0));
  const int c1 = std::min(field.padded_width_ - 1, field.col_end_ - (field.col_end_ < field.padded_width_));
  for (int r = r0; r < r1; ++r) {
    for (int c = c0; c < c1; ++c) {
      const int64_t p = r * pw + c;
      if (steps.Blocked(p)) continue;
      const int64_t local = (r - field.row_begin_) * ww + (c - field.col_begin_);
      uint8_t code = 0;
      if (!steps.CodeOf(local, &code)) continue;
      const int64_t cell = int64_t{r - 1} * map.width_ + (c - 1);
      uint8_t& byte = map.codes_[static_cast<size_t>(cell >> 1)];
      const int shift = static_cast<int>(cell & 1) * 4;
      byte = static_cast<uint8_t>((byte & ~(0xf << shift)) | (code << shift));
    }
  }
  return map;
}

namespace {

// Descents DescentTree::Build follows at once, one step of each in turn.
constexpr int kDescentLanes = 8;
// How far ahead a descent prefetches, in its own steps.
constexpr int64_t kPrefetchSteps = 3;
// Node ids are taken in blocks of 2^kNodeBlockBits (fewer on huge maps).
constexpr int kNodeBlockBits = 8;
// How many starts ahead a new descent asks for a start's data.
constexpr size_t kPrefetchStarts = 4;
// Steps a descent's buffer holds at first (it doubles when full).
constexpr int64_t kLaneRoom = 1024;

#if RELAYPLAN_FMM_SSE2
// DescentStep(v, n) of the cell at `c` in a window `ww` wide (its value v
// is finite), true with *step; false when no neighbour is lower (stuck, or
// v == 0 at the source), *step being meaningless then. It is computed
// without branches on the values, so that one descent's unpredictable step
// does not flush the steps of the others followed with it. DescentStep's choice is the first neighbour, in
// tie order, whose slope equals the largest slope over all eight, where an
// invalid neighbour's slope is 0 and a largest slope of 0 means stuck: axes
// come first, so an axis wins a tie with a diagonal, and the largest diagonal
// slope is the largest v - n divided by the length, division being
// monotonic. The same float operations give the same code. Neighbour values
// are read as DescentSteps reads them: |raw| < v leaves out the impassable
// marker (above every finite value) and +infinity. v may be given raw (its
// sign is dropped).
[[gnu::always_inline]] inline bool SteepestStepWithoutBranches(const float* c, int64_t ww, float v,
                                                               uint8_t* step) {
  // The rows below and above through their own pointers, so that the eight
  // reads need one register for ww, not one per offset.
  const float* below = c - ww;
  const float* above = c + ww;
  asm("" : "+r"(below), "+r"(above));
  // W, E, S, N and SW, SE, NW, NE (descent_internal::kSteps' order).
  const __m128 axis_raw = _mm_setr_ps(c[-1], c[1], below[0], above[0]);
  const __m128 diagonal_raw = _mm_setr_ps(below[-1], below[1], above[-1], above[1]);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 vv = _mm_and_ps(_mm_set1_ps(v), abs_mask);
  const __m128 axis = _mm_and_ps(axis_raw, abs_mask);
  const __m128 diagonal = _mm_and_ps(diagonal_raw, abs_mask);
  // No corner cutting: SW beside W and S, SE beside E and S, and so on.
  const __m128 side_blocked = _mm_cmpeq_ps(axis_raw, _mm_set1_ps(kImpassableValue));
  const __m128 cut = _mm_or_ps(_mm_shuffle_ps(side_blocked, side_blocked, _MM_SHUFFLE(1, 0, 1, 0)),
                               _mm_shuffle_ps(side_blocked, side_blocked, _MM_SHUFFLE(3, 3, 2, 2)));
  const __m128 axis_slope = _mm_and_ps(_mm_cmplt_ps(axis, vv), _mm_sub_ps(vv, axis));
  const __m128 diagonal_slope = _mm_andnot_ps(
      cut, _mm_and_ps(_mm_cmplt_ps(diagonal, vv),
                      _mm_div_ps(_mm_sub_ps(vv, diagonal), _mm_set1_ps(descent_internal::kDiagonal))));
  __m128 largest = _mm_max_ps(axis_slope, diagonal_slope);
  largest = _mm_max_ps(largest, _mm_shuffle_ps(largest, largest, _MM_SHUFFLE(2, 3, 0, 1)));
  largest = _mm_max_ps(largest, _mm_shuffle_ps(largest, largest, _MM_SHUFFLE(1, 0, 3, 2)));
  const int at_largest = _mm_movemask_ps(_mm_cmpeq_ps(axis_slope, largest)) |
                         (_mm_movemask_ps(_mm_cmpeq_ps(diagonal_slope, largest)) << 4);
  // (0x100: no zero case; at_largest is not 0 when the largest slope is > 0.)
  *step = static_cast<uint8_t>(std::countr_zero(static_cast<unsigned>(at_largest) | 0x100u) + 1);
  return _mm_cvtss_f32(largest) > 0.0f;
}
#endif

}  // namespace

absl::StatusOr<DescentTree> DescentTree::Build(const FastMarcher& field, absl::Span<const CellIndex> starts,
                                               std::vector<int32_t>* scratch) {
  using namespace descent_internal;
  const SpeedGrid& domain = field.domain();
  const int64_t cells = int64_t{domain.width()} * domain.height();
  if (scratch != nullptr && static_cast<int64_t>(scratch->size()) != cells) {
    return absl::InvalidArgumentError(
        absl::StrCat("the scratch has ", scratch->size(), " cells, the map ", cells));
  }
  DescentTree tree;
  tree.width_ = domain.width();
  tree.height_ = domain.height();
  tree.starts_.assign(starts.begin(), starts.end());
  std::sort(tree.starts_.begin(), tree.starts_.end());
  tree.starts_.erase(std::unique(tree.starts_.begin(), tree.starts_.end()), tree.starts_.end());
  const auto check_start = [&](CellIndex s) {
    if (s < 0 || s >= cells) {
      return absl::InvalidArgumentError(absl::StrCat("start cell index ", s, " is outside the ", domain.width(),
                                                     " x ", domain.height(), " map"));
    }
    if (!field.IsFrozen(s)) {
      return absl::FailedPreconditionError(absl::StrCat("start cell (", s % domain.width(), ", ",
                                                        s / domain.width(), ") is not frozen yet"));
    }
    return absl::OkStatus();
  };
  // The first start in order that fails check_start decides the error. With
  // a start outside the map (first or last in order) that is found here;
  // else the descents check each start when they reach it (in order; a start
  // already on the tree is frozen, as all of it is), which reads its data
  // once instead of twice.
  if (!tree.starts_.empty() && (tree.starts_.front() < 0 || tree.starts_.back() >= cells)) {
    for (const CellIndex s : tree.starts_) {
      if (absl::Status status = check_start(s); !status.ok()) return status;
    }
  }
  std::vector<int32_t> own;
  if (scratch == nullptr) {
    own.assign(static_cast<size_t>(cells), 0);
    scratch = &own;
  }
  // scratch[cell]: 0 for a cell not on the tree yet, else 1 + its node id.
  // Ids come in blocks, each taken by one descent: block b holds the nodes
  // at offsets blocks[b].offset, +1, ... of segment blocks[b].segment. A
  // segment leaves at most part of one block unused, so ids stay below
  // cells + block size * starts.
  int32_t* const node_of = scratch->data();
  const auto start_count = static_cast<int64_t>(tree.starts_.size());
  int block_bits = kNodeBlockBits;
  while (block_bits > 0 && cells + (start_count << block_bits) > std::numeric_limits<int32_t>::max()) {
    --block_bits;
  }
  const int32_t block_mask = (int32_t{1} << block_bits) - 1;
  std::vector<Location> blocks;
  const fmm_internal::DescentSteps steps(field);
  const auto locate = [&](int32_t node) {
    const Location& block = blocks[static_cast<size_t>(node >> block_bits)];
    return Location{block.segment, block.offset + (node & block_mask)};
  };
  CellIndex not_frozen = -1;  // a start found not frozen, which ends the build
  // A broken invariant or a start not frozen: rare, so all of the scratch is cleared.
  const auto fail = [&](const char* message) {
    std::fill(node_of, node_of + cells, 0);
    return absl::InternalError(message);
  };
  const auto fail_not_frozen = [&] {
    std::fill(node_of, node_of + cells, 0);
    return check_start(not_frozen);
  };
  // steps.CodeOf with the march's state read once (it does not change
  // here), and a request for the three rows around a window index (any
  // index: a prefetch never faults).
  const float* values = field.values_.data();
  const int64_t window_width = field.window_width_;
  const auto prefetch = [values, window_width](int64_t local) {
    __builtin_prefetch(values + local - window_width);
    __builtin_prefetch(values + local);
    __builtin_prefetch(values + local + window_width);
  };
#if RELAYPLAN_FMM_SSE2
  const bool complete = field.complete_;
  const int64_t current_bucket = field.current_bucket_;
#endif
  const auto code_of = [=, &field, &steps](int64_t local, uint8_t* code) {
#if RELAYPLAN_FMM_SSE2
    const float* c = values + local;
    const float v = std::fabs(c[0]);  // below the impassable marker: finite
    if (!(v < kImpassableValue) || !(complete || field.BucketOf(v) < current_bucket)) return false;
    if (!(v > 0.0f)) {
      *code = kSourceCode;
    } else if (!SteepestStepWithoutBranches(c, window_width, v, code)) {
      *code = kStuckCode;
    }
    return true;
#else
    return steps.CodeOf(local, code);
#endif
  };
  // code_of on a cell a descent stepped onto, true when its code is a step
  // (else code_of tells which code it is). code_of's frozen check needs no
  // repeating there: it held at the descent's start, and each step goes to a
  // lower value, so to an equal or lower bucket.
  const auto step_of = [=, &steps](int64_t local, uint8_t* code) {
#if RELAYPLAN_FMM_SSE2
    const float* c = values + local;
    return SteepestStepWithoutBranches(c, window_width, c[0], code);
#else
    return steps.CodeOf(local, code) && static_cast<unsigned>(*code - 1) < 8u;
#endif
  };
  // The descents being followed, each a segment in the making: its steps go
  // to its own buffer until it ends on the source or on a cell already on the
  // tree (whose location is fixed once taken, even while the descent that
  // took it goes on), then to `codes` in one piece. The cell at offset s
  // (steps from the segment's start) gets scratch value id_base + s, 1 + its
  // node id, while s is below block_end.
  struct Lane {
    int64_t local = 0;  // window index of `cell`
    CellIndex cell = 0;
    uint8_t* out = nullptr;    // where its next step goes: codes + the offset of `cell`
    uint8_t* limit = nullptr;  // codes + min(block_end, room): there the block or the buffer needs more
    // id_base - the address `codes`, so that cell's scratch value is id_bias
    // + the address `out` (scratch_value()).
    int64_t id_bias = 0;
    uint8_t code = 0;  // the step from `cell`
    int32_t segment = -1;
    uint8_t* codes = nullptr;  // the steps taken, room of them
    int64_t id_base = 0;
    int64_t block_end = 0;
    int64_t room = 0;
    int64_t steps() const { return out - codes; }  // the offset of `cell`
    int32_t scratch_value() const { return static_cast<int32_t>(id_bias + reinterpret_cast<intptr_t>(out)); }
    void Refresh() {
      limit = codes + std::min(block_end, room);
      id_bias = id_base - reinterpret_cast<intptr_t>(codes);
    }
  };
  Lane lanes[kDescentLanes];
  std::vector<uint8_t> lane_codes[kDescentLanes];  // lane k's buffer is lane_codes[k]
  std::vector<uint8_t> codes;  // one a byte while building
  // Room for the usual case (the travel table's trees: about 100 steps a
  // start), which saves most of its regrowth copies.
  codes.reserve(
      static_cast<size_t>(std::min<int64_t>(cells, 128 * static_cast<int64_t>(tree.starts_.size()))));
  const auto new_block = [&](Lane& lane) {
    lane.id_base = static_cast<int64_t>(blocks.size() << block_bits) + 1 - lane.steps();
    lane.block_end = lane.steps() + block_mask + 1;
    blocks.push_back(Location{lane.segment, static_cast<int32_t>(lane.steps())});
    lane.Refresh();
  };
  const auto grow = [&](Lane& lane) {
    const int64_t steps = lane.steps();
    std::vector<uint8_t>& buffer = lane_codes[&lane - lanes];
    buffer.resize(2 * buffer.size());
    lane.codes = buffer.data();
    lane.out = lane.codes + steps;
    lane.room = static_cast<int64_t>(buffer.size());
    lane.Refresh();
  };
  const auto end_segment = [&](Lane& lane, Location next) {
    Segment& segment = tree.segments_[static_cast<size_t>(lane.segment)];
    segment.first_code = static_cast<int64_t>(codes.size());
    segment.steps = static_cast<int32_t>(lane.steps());
    segment.next_segment = next.segment;
    segment.next_offset = next.offset;
    codes.insert(codes.end(), lane.codes, lane.out);
  };
  size_t next_start = 0;
  // Gives the lane the descent from the next start not on the tree yet, if
  // any (false, also when that start is not frozen).
  const auto begin_descent = [&](Lane& lane) {
    while (next_start < tree.starts_.size()) {
      const size_t i = next_start++;
      const CellIndex start = tree.starts_[i];
      // Ask for the data of a later start, reached a few descents on.
      if (const size_t later = i + kPrefetchStarts; later < tree.starts_.size()) {
        const CellIndex s = tree.starts_[later];
        const int64_t p = domain.Padded(s);
        __builtin_prefetch(node_of + s);
        __builtin_prefetch(domain.padded_blocked().data() + p);
        __builtin_prefetch(values + steps.Local(p));
      }
      if (node_of[static_cast<size_t>(start)] != 0) {
        tree.locations_[i] = locate(node_of[static_cast<size_t>(start)] - 1);
        continue;
      }
      const int64_t p = domain.Padded(start);
      if (!field.IsFrozenPadded(p)) {
        not_frozen = start;
        return false;
      }
      uint8_t code = 0;
      if (steps.Blocked(p) || !code_of(steps.Local(p), &code)) continue;  // not covered
      lane.cell = start;
      lane.local = steps.Local(p);
      lane.segment = static_cast<int32_t>(tree.segments_.size());
      lane.out = lane.codes;
      lane.code = code;
      tree.segments_.push_back(Segment{});
      tree.locations_[i] = Location{lane.segment, 0};
      new_block(lane);
      node_of[static_cast<size_t>(start)] = lane.scratch_value();
      if (code == kSourceCode) {
        end_segment(lane, Location{});
        continue;
      }
      return true;
    }
    return false;
  };
  tree.locations_.resize(tree.starts_.size());
  // Per code: the cell and window index offsets of its step, and of
  // kPrefetchSteps such steps (0 for codes that are not steps).
  const int w = domain.width();
  int64_t cell_step[16] = {};
  int64_t local_step[16] = {};
  int64_t cell_ahead[16] = {};
  int64_t local_ahead[16] = {};
  for (uint8_t code = 1; code <= 8; ++code) {
    cell_step[code] = int64_t{kSteps[code - 1].dy} * w + kSteps[code - 1].dx;
    local_step[code] = steps.LocalStep(code);
    cell_ahead[code] = kPrefetchSteps * cell_step[code];
    local_ahead[code] = kPrefetchSteps * local_step[code];
  }
  int active = 0;  // lanes[0, active) are following descents, in the order they take turns
  while (active < kDescentLanes) {
    Lane& lane = lanes[active];
    lane_codes[active].resize(kLaneRoom);
    lane.codes = lane_codes[active].data();
    lane.room = kLaneRoom;
    if (!begin_descent(lane)) break;
    ++active;
  }
  if (not_frozen >= 0) return fail_not_frozen();
  Lane* lane = lanes;
  Lane* lanes_end = lanes + active;
  while (lanes_end != lanes) {
    // One step of each descent in turn, without calls, until one needs more
    // than a step: it ran onto the tree, its block or buffer is used up, or
    // its new cell's code is not a step.
    bool taken;  // whether it took its new cell
    for (;;) {
      const uint8_t code = lane->code;
      lane->cell += static_cast<CellIndex>(cell_step[code]);
      lane->local += local_step[code];
      // Ask for the rows and the scratch a few steps on in this direction
      // (most steps keep it); the other descents' steps run meanwhile.
      prefetch(lane->local + local_ahead[code]);
      __builtin_prefetch(node_of + lane->cell + cell_ahead[code], 1);
      *lane->out++ = code;
      if (node_of[static_cast<size_t>(lane->cell)] != 0 || lane->out == lane->limit) {
        taken = false;
        break;
      }
      node_of[static_cast<size_t>(lane->cell)] = lane->scratch_value();
      if (!step_of(lane->local, &lane->code)) {
        taken = true;
        break;
      }
      if (++lane == lanes_end) lane = lanes;
    }
    if (!taken) {
      // A stuck descent (code 14: no step) stays on its cell, which is on
      // the tree: it fails here, on its first turn after the stuck cell.
      if (static_cast<unsigned>(lane->out[-1] - 1) >= 8u) {
        return fail("a descent found no lower neighbour");
      }
      const int32_t seen = node_of[static_cast<size_t>(lane->cell)];
      if (seen != 0) {
        end_segment(*lane, locate(seen - 1));
      } else {
        if (lane->steps() == lane->room) grow(*lane);
        if (lane->steps() == lane->block_end) new_block(*lane);
        node_of[static_cast<size_t>(lane->cell)] = lane->scratch_value();
        taken = true;
        if (step_of(lane->local, &lane->code)) {
          if (++lane == lanes_end) lane = lanes;
          continue;
        }
      }
    }
    if (taken) {
      uint8_t code = 0;
      if (!code_of(lane->local, &code)) return fail("a descent left the frozen cells");
      if (code != kSourceCode) {  // stuck: fails on its next turn
        lane->code = code;
        if (++lane == lanes_end) lane = lanes;
        continue;
      }
      end_segment(*lane, Location{});
    }
    if (begin_descent(*lane)) {
      if (++lane == lanes_end) lane = lanes;
      continue;
    }
    if (not_frozen >= 0) return fail_not_frozen();
    // No start left for it: the others keep their turns' order.
    const int64_t k = lane - lanes;
    std::rotate(lanes + k, lanes + k + 1, lanes_end);
    std::rotate(lane_codes + k, lane_codes + k + 1, lane_codes + (lanes_end - lanes));
    if (--lanes_end == lane) lane = lanes;
  }
  // Clear the scratch along each segment, from its start (the start located
  // at its offset 0; starts are unique). A segment holds its cells but the
  // last when it ends on another segment.
  for (size_t i = 0; i < tree.starts_.size(); ++i) {
    const Location at = tree.locations_[i];
    if (at.segment < 0 || at.offset != 0) continue;
    const Segment& segment = tree.segments_[static_cast<size_t>(at.segment)];
    CellIndex cell = tree.starts_[i];
    node_of[static_cast<size_t>(cell)] = 0;
    const uint8_t* const first = codes.data() + segment.first_code;
    const uint8_t* const last = first + segment.steps;
    for (const uint8_t* code = first; code != last; ++code) {
      cell += static_cast<CellIndex>(cell_step[*code]);
      node_of[static_cast<size_t>(cell)] = 0;
    }
    tree.tree_cells_ += 1 + segment.steps - (segment.next_segment >= 0 ? 1 : 0);
  }
  codes.push_back(0);  // pairs them up
  tree.codes_.resize(codes.size() / 2);
  const uint8_t* one_a_byte = codes.data();
  uint8_t* two_a_byte = tree.codes_.data();
  for (size_t k = 0, n = tree.codes_.size(); k < n; ++k) {
    two_a_byte[k] = static_cast<uint8_t>(one_a_byte[2 * k] | (one_a_byte[2 * k + 1] << 4));
  }
  return tree;
}

// ---------------------------------------------------------------------------
// Convenience and reference

absl::StatusOr<std::vector<float>> SolveFastMarching(const OccupancyGrid& grid, absl::Span<const CellIndex> sources,
                                                     const StopCondition& stop) {
  absl::StatusOr<FastMarcher> marcher = FastMarcher::Create(SpeedGrid::Uniform(grid), sources);
  if (!marcher.ok()) return marcher.status();
  if (absl::Status status = marcher->Complete(stop); !status.ok()) return status;
  return marcher->FrozenValues();
}

absl::StatusOr<std::vector<double>> ReferenceFastMarching(const OccupancyGrid& grid,
                                                          absl::Span<const CellIndex> sources,
                                                          absl::Span<const float> speed) {
  if (!speed.empty()) {
    if (absl::Status status = ValidateSpeed(grid, speed); !status.ok()) return status;
  }
  const auto passable = [&](CellIndex i) {
    if (grid.IsBlocked(i)) return false;
    if (speed.empty()) return true;
    return speed[i] > 0.0f && std::isfinite(grid.resolution() / speed[i]);
  };
  if (absl::Status status = ValidateSources(grid, sources, passable); !status.ok()) return status;

  const int w = grid.width();
  const int h = grid.height();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> t(static_cast<size_t>(grid.cell_count()), inf);
  std::vector<uint8_t> known(t.size(), 0);
  using Entry = std::pair<double, CellIndex>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  for (const CellIndex s : sources) {
    t[s] = 0.0;
    heap.push({0.0, s});
  }
  const auto known_value = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return inf;
    const CellIndex i = grid.Index(x, y);
    return known[i] ? t[i] : inf;
  };
  while (!heap.empty()) {
    const auto [value, c] = heap.top();
    heap.pop();
    if (known[c] || value != t[c]) continue;
    known[c] = 1;
    const Cell cc = grid.CellOf(c);
    const Cell neighbours[4] = {{cc.x - 1, cc.y}, {cc.x + 1, cc.y}, {cc.x, cc.y - 1}, {cc.x, cc.y + 1}};
    for (const Cell& nb : neighbours) {
      if (!grid.InBounds(nb.x, nb.y)) continue;
      const CellIndex n = grid.Index(nb);
      if (known[n] || !passable(n)) continue;
      const double a = std::min(known_value(nb.x - 1, nb.y), known_value(nb.x + 1, nb.y));
      const double b = std::min(known_value(nb.x, nb.y - 1), known_value(nb.x, nb.y + 1));
      const double step = speed.empty() ? grid.resolution() : grid.resolution() / static_cast<double>(speed[n]);
      const double candidate = SolveQuadratic(a, b, step);
      if (candidate < t[n]) {
        t[n] = candidate;
        heap.push({candidate, n});
      }
    }
  }
  return t;
}

}  // namespace relayplan
