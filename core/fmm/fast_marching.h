// Fast Marching: the first-order upwind eikonal solver of the planner
// (DESIGN.md "Motion": allocation costs are FMM distances, first-order,
// 4-neighbour; paper Sect. 3).
//
// It solves |∇T(x)| · F(x) = 1 on the free cells of an OccupancyGrid with
// T = 0 at the source cells, using the standard Godunov upwind discretisation
// on the 4-neighbour stencil with grid spacing r (the resolution, metres):
//
//   max(T - a, 0)^2 + max(T - b, 0)^2 = (r / F)^2,
//   a = min(T_left, T_right), b = min(T_down, T_up).
//
// Units: with the uniform speed (F = 1, dimensionless) T is a distance in
// METRES. With a speed field F in m/s, T is in seconds; with the clearance
// speed (F = distance to obstacles in metres, see obstacle_distance.h) T is
// dimensionless (metres of path per metre of clearance). Blocked cells and free
// cells whose speed is 0 never receive a value: they and every cell not
// connected to a source by such cells stay +infinity.
//
// Algorithm. The queue is a circular array of buckets of width δ over T (a
// Dial / untidy queue, Yatziv et al. 2006) instead of a binary heap, so a
// push and a pop are O(1). Unlike the plain untidy FMM, a cell whose value
// decreases after it was popped is pushed again (label correcting inside the
// current bucket), so the solver converges to the exact solution of the
// discrete upwind system above, the same field a heap-ordered FMM computes;
// δ only trades re-pops for bucket scans, it does not change the result
// (δ = 4 × the smallest step cost r / F). With the uniform speed the four
// neighbour updates of a pop are computed side by side (SSE2, the same IEEE
// operations lane by lane: the same values bit for bit as one at a time). Why it is exact: an update never
// yields less than the popped value, so once bucket k is empty every value
// below (k + 1)·δ is final (that is what "frozen" means); and when a cell
// pops, each neighbour is updated from the popped value on that axis and the
// current smaller value on the other axis — the later of a cell's two upwind
// neighbours to pop sees the earlier one at its final value, so at the end
// every cell satisfies the discrete equation, whose solution is unique.
// Storage is float, on a grid padded with one ring of blocked cells so that no
// neighbour access needs a bounds check. The value array is a window that
// grows with the front: a rectangle of the padded grid for the uniform speed
// (a partial field holds about the square around the ball it has reached),
// a band of whole rows for other speeds (whose step costs are read by padded
// index). Where the window does not reach the map's edge its outermost cells
// hold a marker; a pop next to a marker grows the window first, so the hot
// loop needs no bounds check either.
//
// ERROR BOUND versus an exact heap-ordered FMM evaluated in double precision
// (ReferenceFastMarching below): both compute the unique solution of the same
// discrete system, so they differ only by float32 rounding:
//
//   |T_bucket − T_reference| ≤ kFastMarchingRelativeErrorBound · T_reference
//                               + kFastMarchingAbsoluteErrorBound
//
// and both are +infinity on exactly the same cells. Rounding accumulates along
// the front (about 6e-9 relative per cell of path), so the constants hold for
// maps up to width + height <= 4000 cells (measured: 2.3e-6 relative on the
// default map, 8.0e-6 on the 2000 x 2000 large scenario). (The discretisation error
// against the continuous eikonal solution is a different matter: the
// first-order scheme overestimates off-axis distances; on an obstacle-free
// grid, for a point source, 0 ≤ T − d ≤ kFirstOrderErrorCoefficient · r ·
// (1 + ln(1 + d / r)) where d is the Euclidean distance in metres; tests check
// both bounds.)
//
// Complexity: O(N) pushes and pops for N reached cells (re-pops are rare:
// about 1 % on the default map, 0.3 % on the large one), plus O(T_max / δ) bucket scans;
// memory 4 bytes per cell of the window (a queued cell keeps its value with the
// sign bit set) plus the queue.
//
// Early stop and resume: `EnsureFrozen(targets)` marches only until every
// target is frozen (its value final); a later `EnsureFrozen` or `Complete`
// continues from the saved front. Because the march stops only between pops,
// the values of a resumed solve are bit-identical to those of an
// uninterrupted one.
//
// Thread safety: SpeedGrid is immutable and safe to share. A FastMarcher is
// NOT thread-safe (use a cached `Field`, field_cache.h, for shared use); its
// const members may be called concurrently when no thread is marching.
#ifndef RELAYPLAN_CORE_FMM_FAST_MARCHING_H_
#define RELAYPLAN_CORE_FMM_FAST_MARCHING_H_

#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/common/geometry.h"
#include "core/common/stop_condition.h"
#include "core/grid/occupancy_grid.h"

namespace relayplan {

class FastMarcher;
namespace fmm_internal {
class DescentSteps;  // fast_marching.cc: reads a field's window for path_descent.h
// FastMarcher::Complete with the neighbour updates one at a time (the code
// the four-at-a-time updates replace), for the test that they agree bit for
// bit.
[[nodiscard]] absl::Status CompleteWithScalarUpdates(FastMarcher& march);
}  // namespace fmm_internal

// See the file comment. Tests check these on the default map, random
// obstacle maps and obstacle-free grids.
inline constexpr double kFastMarchingRelativeErrorBound = 2e-5;
inline constexpr double kFastMarchingAbsoluteErrorBound = 1e-5;  // metres (or T units)
inline constexpr double kFirstOrderErrorCoefficient = 0.4;

inline constexpr float kInfiniteDistance = std::numeric_limits<float>::infinity();

// The domain of a march: the grid's free/blocked cells on a padded layout
// (one ring of blocked cells around the map) and the cost of one cell step,
// r / F, per cell. Immutable; share it between fields through shared_ptr.
class SpeedGrid {
 public:
  // Uniform speed F = 1: T is in metres.
  [[nodiscard]] static std::shared_ptr<const SpeedGrid> Uniform(const OccupancyGrid& grid);

  // A speed per cell, row-major, width*height values (units: see the file
  // comment). Blocked cells' speeds are ignored; a free cell with speed 0 is
  // impassable. InvalidArgument when the size differs from width*height or a
  // value is negative or not finite.
  [[nodiscard]] static absl::StatusOr<std::shared_ptr<const SpeedGrid>> WithSpeed(
      const OccupancyGrid& grid, absl::Span<const float> speed);

  int width() const { return width_; }
  int height() const { return height_; }
  int padded_width() const { return width_ + 2; }
  int padded_height() const { return height_ + 2; }
  double resolution() const { return resolution_; }
  bool uniform() const { return step_cost_.empty(); }
  // Padded index of an in-map cell.
  int64_t Padded(CellIndex cell) const {
    return (int64_t{cell / width_} + 1) * padded_width() + cell % width_ + 1;
  }
  // Passable (free, speed > 0) in-map cell.
  bool IsPassable(CellIndex cell) const { return blocked_[Padded(cell)] == 0; }
  // Smallest and largest step cost r / F over passable cells (metres for the
  // uniform speed); 0 when no cell is passable.
  float min_step_cost() const { return min_step_cost_; }
  float max_step_cost() const { return max_step_cost_; }
  // Heap bytes held.
  int64_t bytes() const;

  // Padded arrays (row-major, padded_width() * padded_height()): 1 = blocked;
  // the step cost (empty for the uniform speed, whose cost is resolution()).
  const std::vector<uint8_t>& padded_blocked() const { return blocked_; }
  const std::vector<float>& padded_step_cost() const { return step_cost_; }

 private:
  SpeedGrid() = default;
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.0;
  float min_step_cost_ = 0.0f;
  float max_step_cost_ = 0.0f;
  std::vector<uint8_t> blocked_;
  std::vector<float> step_cost_;
};

// A resumable Fast Marching solve (see the file comment). Move-only.
class FastMarcher {
 public:
  // Starts a march from `sources` (row-major cell indices, T = 0 there).
  // InvalidArgument when `domain` is null, `sources` is empty, or a source is
  // outside the map or impassable. O(width + rows near the sources).
  [[nodiscard]] static absl::StatusOr<FastMarcher> Create(std::shared_ptr<const SpeedGrid> domain,
                                                          absl::Span<const CellIndex> sources);

  friend class DescentMap;  // read the window directly (path_descent.h)
  friend class DescentTree;
  friend class fmm_internal::DescentSteps;
  friend absl::Status fmm_internal::CompleteWithScalarUpdates(FastMarcher& march);

  FastMarcher(FastMarcher&&) noexcept = default;
  FastMarcher& operator=(FastMarcher&&) noexcept = default;
  FastMarcher(const FastMarcher&) = delete;
  FastMarcher& operator=(const FastMarcher&) = delete;

  // Marches until every target cell is frozen (or the whole field is done,
  // which freezes unreachable targets at +infinity). InvalidArgument for a
  // target outside the map (nothing is marched); the stop condition's status
  // (DeadlineExceeded or Cancelled) when it fires — the march is then left in
  // a resumable state. Checks `stop` every 4096 pops.
  [[nodiscard]] absl::Status EnsureFrozen(absl::Span<const CellIndex> targets,
                                          const StopCondition& stop = StopCondition());
  // Marches until at least one target cell is frozen (or the whole field is
  // done). Then every target whose final value is the smallest among the
  // targets' is frozen, and every target not frozen has a larger final value:
  // the nearest targets are known without marching out to the farthest.
  // Same status codes as EnsureFrozen.
  [[nodiscard]] absl::Status EnsureAnyFrozen(absl::Span<const CellIndex> targets,
                                             const StopCondition& stop = StopCondition());
  // Marches to the end. Same status codes as EnsureFrozen.
  [[nodiscard]] absl::Status Complete(const StopCondition& stop = StopCondition());

  bool complete() const { return complete_; }
  // True when the cell's value is final (always true once complete).
  // Precondition: 0 <= cell < width*height.
  bool IsFrozen(CellIndex cell) const;
  // The cell's current value (T units, see the file comment): final when
  // IsFrozen(cell), otherwise an upper bound (+infinity if not reached yet).
  // Precondition: 0 <= cell < width*height.
  float Value(CellIndex cell) const { return ValuePadded(domain_->Padded(cell)); }
  // All values, row-major width*height; cells not frozen yet are +infinity.
  [[nodiscard]] std::vector<float> FrozenValues() const;
  // The frozen radius: every cell whose final value is below it is frozen.
  float frozen_below() const;

  const SpeedGrid& domain() const { return *domain_; }
  const std::shared_ptr<const SpeedGrid>& shared_domain() const { return domain_; }
  // Heap bytes held by the march (values, queue flags, buckets; not the
  // shared domain).
  int64_t bytes_held() const;
  // Number of pops so far (re-pops included), for tests and metrics.
  int64_t pops() const { return pops_; }
  // Changes whenever the set of frozen cells may have changed (a pop, the
  // current bucket moving on, completion); never decreases.
  int64_t progress() const { return pops_ + current_bucket_ + (complete_ ? 1 : 0); }
  // Rows and columns of the padded grid currently allocated (the window).
  int allocated_rows() const { return row_end_ - row_begin_; }
  int allocated_columns() const { return col_end_ - col_begin_; }

 private:
  FastMarcher() = default;
  float ValuePadded(int64_t p) const;
  bool IsFrozenPadded(int64_t p) const;
  // Index into values_ of padded cell p, or -1 when p is outside the window's
  // interior (not reached yet).
  int64_t LocalIndex(int64_t p) const;
  int64_t BucketOf(float value) const { return static_cast<int64_t>(value * inverse_bucket_width_); }
  // Grows the window so that its interior holds padded rows [row_lo, row_hi)
  // and columns [col_lo, col_hi) (clamped to the grid), with slack.
  void GrowWindow(int row_lo, int row_hi, int col_lo, int col_hi);
  // Grows the window around the padded cell at local index `local`, which
  // has a window-edge marker for a neighbour; returns its new local index.
  int64_t GrowAround(int64_t local);
  void Finish();
  // Grows the window to the bounding box of the padded targets not frozen
  // yet (and the two cells a pop reads around it), which a march to them
  // reaches: allocating it at once saves the copies of growing step by step.
  void GrowToHold(absl::Span<const int64_t> padded_targets);
  // The uniform speed's queue and pops, four neighbour updates at a time
  // (fast_marching.cc).
  template <bool kAny>
  class VectorMarch;
  // Marches until every target (kAny: one target) is frozen; no targets:
  // to the end.
  // kVector: the uniform speed's neighbour updates four at a time (the same
  // values; false only for the test that checks so).
  template <bool kUniform, bool kAny, bool kVector>
  absl::Status March(absl::Span<const int64_t> targets, const StopCondition& stop);
  // Padded targets, InvalidArgument for one outside the map.
  absl::StatusOr<std::vector<int64_t>> PaddedTargets(absl::Span<const CellIndex> targets) const;

  std::shared_ptr<const SpeedGrid> domain_;
  int padded_width_ = 0;
  int padded_height_ = 0;
  // The window: padded rows [row_begin_, row_end_) x columns [col_begin_,
  // col_end_), row-major with window_width_ values a row. Its outermost rows
  // and columns hold the edge marker unless they are the padded grid's.
  int row_begin_ = 0;
  int row_end_ = 0;
  int col_begin_ = 0;
  int col_end_ = 0;
  int64_t window_width_ = 0;
  // Allocates without zeroing: GrowWindow writes every value it allocates.
  template <typename T>
  struct UninitialisedAllocator : std::allocator<T> {
    template <typename U>
    struct rebind {
      using other = UninitialisedAllocator<U>;
    };
    template <typename U>
    void construct(U* p) noexcept {
      ::new (static_cast<void*>(p)) U;
    }
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
  };
  // A bucket of the queue: `size` local indices in push order, the first of
  // `cells` (whose size is the capacity: pushes reserve room first, then
  // write without a check).
  struct Bucket {
    std::vector<int32_t, UninitialisedAllocator<int32_t>> cells;
    size_t size = 0;
  };
  // Makes room in `bucket` for `extra` more entries.
  static void Reserve(Bucket& bucket, size_t extra);
  // The value array holds this many floats past the window, so that the
  // 4-float loads around the window's last interior cell stay inside it.
  static constexpr int64_t kValuePadding = 4;
  std::vector<float, UninitialisedAllocator<float>> values_;
  std::vector<Bucket> buckets_;
  float bucket_width_ = 1.0f;
  float inverse_bucket_width_ = 1.0f;
  int64_t current_bucket_ = 0;
  size_t slot_position_ = 0;
  int64_t entries_ = 0;
  int64_t pops_ = 0;
  bool complete_ = false;
};

// One full field (convenience): row-major width*height values in T units.
// InvalidArgument as FastMarcher::Create; the stop condition's status.
[[nodiscard]] absl::StatusOr<std::vector<float>> SolveFastMarching(const OccupancyGrid& grid,
                                                                   absl::Span<const CellIndex> sources,
                                                                   const StopCondition& stop = StopCondition());

// The reference: a textbook heap-ordered FMM (std::priority_queue with lazy
// deletion, double precision, bounds-checked neighbours), the same discrete
// scheme. For tests and the benchmark ratio. O(N log N). `speed` empty means
// uniform F = 1; otherwise width*height values as SpeedGrid::WithSpeed.
// InvalidArgument for bad sources or speeds.
[[nodiscard]] absl::StatusOr<std::vector<double>> ReferenceFastMarching(const OccupancyGrid& grid,
                                                                        absl::Span<const CellIndex> sources,
                                                                        absl::Span<const float> speed = {});

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_FMM_FAST_MARCHING_H_
