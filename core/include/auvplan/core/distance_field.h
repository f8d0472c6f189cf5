// Distance from each cell centre to the nearest obstacle cell centre, kept
// only where it matters (up to r_max <= 15 cells) and stored exactly.
//
// Storage: one uint16 code per cell, (d2 << 8) | rank, where d2 <= 225 is
// the squared distance to the nearest obstacle and rank picks that obstacle
// among the ball offsets with the same d2 (at most 240 of them), so the code
// is both the distance and a reference to the nearest obstacle; kFarCode
// (d2 byte 255 = kFar) beyond r_max. d2() is one load and a shift.
//
// Updates are queued (note_blocked / note_freed, O(1)) and repaired in
// bounded slices (repair):
//   blocked cell o: a lower wave from o, offering o to the neighbours of every
//     cell that improves (only cells whose distance drops are written);
//   freed cell o:   a scan of o's r_max ball clears exactly the cells whose
//     reference is o, and each cleared cell pulls the best valid reference of
//     its neighbours, then improves onward (a raise, then a lower wave). When
//     corrections are in use, the freed cell's 2 r_max box is first checked
//     for obstacles (a row of grid bits at a time); if it holds none, the
//     cleared cells are beyond r_max of every obstacle and need no pull.
// The lower waves run from a bucket queue keyed by d2 (pulls first, then the
// offers in increasing d2, as Dijkstra with integer keys), so a cell
// offers once per wave, at its final value. A cell offers only along moves
// leading away from its obstacle on every axis (0 or the opposite sign of
// the offset's component; any where the component is 0): the chains of the
// lemma below are monotone, so no other move can carry a reference on. That
// is 7 of the 26 moves (3 of 8 in 2D) for a general offset. A blocked
// cell's correction offsets are stamped lazily, those of a d2 once the
// lowest queued d2 has reached it (a cursor per blocked seed).
// Ties are broken towards the obstacle with the smaller storage index, so
// every cell converges to one canonical nearest obstacle. Propagating over
// the 8/26 neighbourhood is not exact for every offset (a cell's nearest
// obstacle may be held by none of its neighbours); the offsets where it is
// not proven exact are listed in distance_field_corrections.h and checked
// directly (a blocked cell stamps them, a cleared cell reads them). Proof and
// tests: docs/design.md, tests/core/cost/distance_field_lemma_test.cpp.
// A full work queue or seed store schedules a rebuild, itself sliced.
//
// Memory (fixed at init, from the arena; bytes_required): 2 B per storage
// cell (the codes), 8 B per ball offset (at most 14 147 in 3D, 709 in 2D, at
// r_max 15), 2 B per offset of the (2 r + 3)^dim code cube, 6 B per
// work-queue entry (queue_capacity: 2 balls + 1024, at most 29 318) and
// 4 KiB of seeds, and 1.5 KiB of stamp cursors in the object; no heap.
// 3D, r_max 3: 2 B per cell + 13.8 KiB; r_max 15: 2 B per cell + 356.5 KiB
// (before: + 203 KiB).
//
// Boundary mode (init with DistanceMetric::kBoundary): d is measured from
// the cell centre to the nearest point of an obstacle cell's square/cube,
// d_b(v) = sqrt(sum_i max(|v_i| - 1/2, 0)^2) for the offset v. Everything
// above holds with the integer metric 4 d_b^2 = sum_i max(2 |v_i| - 1, 0)^2
// in place of d2 (it too is non-decreasing in every |v_i|, so the lemma's
// monotone chains stay inside the ball): the ball is the offsets with 4 d_b^2
// <= floor(4 r_max^2), reaching floor(r_max + 1/2) cells along an axis; the
// code's high byte is a key, the index of 4 d_b^2 among the values the ball
// holds, with one more key per further 256 offsets of a value (split in
// z, y, x order, the obstacles' storage order, so (key, index) orders as
// (d_b, index)): 209 keys in 3D, 91 in 2D; key_distance() maps a key to d.
// An outward offer may keep the key (a component 0 becoming 1) or, across a
// split, lower it; the bucket queue takes that bucket next, and every queue
// entry is still a strict improvement of a cell's (key, index). The lemma,
// recomputed for this metric, leaves 8 offsets in 2D (from d_b 10.51) and
// 3488 in 3D (from d_b 6.54): kBoundaryCorrections2/3, used as above.
// Bounds: those of centre mode with the boundary ball and table (16 567
// offsets in 3D, 777 in 2D at r_max 15; corrections none in 3D for r_max <
// 6.54, in 2D for r_max < 10.51). Memory: 3D r_max 3, 2 B per cell + 16.3
// KiB; r_max 15, 2 B per cell + 403.8 KiB (queue at most 34 158 entries).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "auvplan/core/arena.h"
#include "auvplan/core/distance_field_corrections.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/status.h"

namespace auvplan {

/// What d measures: from the cell centre to the nearest obstacle cell's
/// centre, or to the nearest point of an obstacle cell's square/cube (the
/// paper's "nearest boundary"): for an offset v to the obstacle cell,
/// d_b(v) = sqrt(sum_i max(|v_i| - 1/2, 0)^2).
enum class DistanceMetric : std::uint8_t { kCentre, kBoundary };

template <int kDim>
class DistanceField {
 public:
  static constexpr std::uint8_t kFar = 255;
  static constexpr std::uint16_t kFarCode = 0xFFFF;
  static constexpr double kMaxRadius = 15.0;
  static constexpr int kMoves = Moves<kDim>::kCount;
  /// One repair unit is at most kReadsPerUnit cell reads (a cell's
  /// neighbourhood, or that many entries of a ball scan, correction list or
  /// rebuild sweep), each with an O(1) decode/compare, plus at most
  /// kReadsPerUnit queue pushes and changed() calls; or, in the obstacle
  /// check of a freed cell's region, at most max(kReadsPerUnit, 2 ((4 r + 1)
  /// / 8 + 4)) byte reads of grid bits (one region row at least; 22 at
  /// r_max 15). A queue push or pop is O(1) (a bitmap of 227 buckets).
  static constexpr std::uint32_t kReadsPerUnit = static_cast<std::uint32_t>(kMoves);
  /// Noted changes held until repair() takes them; one more schedules a
  /// rebuild.
  static constexpr std::uint32_t kSeedCapacity = 1024;

  /// floor(r_max) and floor(r_max^2) as the field uses them.
  // init() refuses r_max outside [0, kMaxRadius] (and NaN); the sizes below
  // are then those of the nearest valid value, so that bytes_required() is
  // defined (no overflow) for any argument.
  static constexpr double valid_r(double r_max) noexcept {
    if (!(r_max >= 0.0)) return 0.0;  // negative or NaN
    return r_max > kMaxRadius ? kMaxRadius : r_max;
  }
  static constexpr std::int32_t r2_of(double r_max) noexcept {
    const double r = valid_r(r_max);
    return static_cast<std::int32_t>(r * r + 1e-9);
  }
  /// The integer order of a metric for the offset (x, y, z): |v|^2 (centre),
  /// or 4 d_b^2 = sum_i max(2 |v_i| - 1, 0)^2 (boundary).
  static constexpr std::int32_t metric_of(DistanceMetric m, std::int32_t x, std::int32_t y,
                                          std::int32_t z) noexcept {
    if (m == DistanceMetric::kCentre) return x * x + y * y + z * z;
    return boundary_term(x) + boundary_term(y) + boundary_term(z);
  }
  /// The largest metric_of value within r_max: floor(r_max^2) (centre),
  /// floor(4 r_max^2) (boundary; at most 900).
  static constexpr std::int32_t metric_limit(double r_max, DistanceMetric m) noexcept {
    if (m == DistanceMetric::kCentre) return r2_of(r_max);
    const double r = valid_r(r_max);
    return static_cast<std::int32_t>(4.0 * r * r + 1e-9);
  }
  /// The ball's reach along an axis: floor(r_max) (centre), floor(r_max +
  /// 1/2) (boundary; 15 at most either way).
  static constexpr std::int32_t radius_of(double r_max,
                                          DistanceMetric m = DistanceMetric::kCentre) noexcept {
    if (m == DistanceMetric::kCentre) return static_cast<std::int32_t>(valid_r(r_max));
    const std::int32_t lim = metric_limit(r_max, m);
    std::int32_t r = 0;
    while ((2 * r + 1) * (2 * r + 1) <= lim) ++r;
    return r;
  }
  /// Lattice offsets within r_max (metric_of <= metric_limit): the ball
  /// table. At r_max 15: 14 147 (centre) / 16 567 (boundary) in 3D, 709 / 777
  /// in 2D.
  static constexpr std::uint32_t ball_count(double r_max,
                                            DistanceMetric m = DistanceMetric::kCentre) noexcept {
    const std::int32_t r = radius_of(r_max, m);
    const std::int32_t lim = metric_limit(r_max, m);
    const std::int32_t zr = kDim == 2 ? 0 : r;
    std::uint32_t n = 0;
    for (std::int32_t z = -zr; z <= zr; ++z)
      for (std::int32_t y = -r; y <= r; ++y)
        for (std::int32_t x = -r; x <= r; ++x) n += metric_of(m, x, y, z) <= lim ? 1U : 0U;
    return n;
  }
  /// Entries of the work queue: two balls plus 1024. Blocked seeds start at
  /// once only while the queue is less than a quarter full, freed seeds one
  /// at a time, so it holds about the fronts of a few waves; a repair that
  /// needs more falls back to a rebuild (rebuilds() counts them).
  static constexpr std::uint32_t queue_capacity(
      double r_max, DistanceMetric m = DistanceMetric::kCentre) noexcept {
    return 2U * ball_count(r_max, m) + 1024U;
  }

  static constexpr std::size_t bytes_required(const Dims& dims, double r_max = kMaxRadius,
                                              DistanceMetric m = DistanceMetric::kCentre) noexcept {
    const std::int32_t side = 2 * radius_of(r_max, m) + 3;  // the r-cube and a margin
    const auto cube = static_cast<std::size_t>(kDim == 2 ? side * side : side * side * side);
    return arena_bytes_for<std::uint16_t>(
               static_cast<std::size_t>(Grid<kDim>::storage_cells(dims))) +
           arena_bytes_for<Offset>(ball_count(r_max, m)) + arena_bytes_for<std::uint16_t>(cube) +
           arena_bytes_for<std::uint32_t>(queue_capacity(r_max, m)) +
           arena_bytes_for<std::uint16_t>(queue_capacity(r_max, m)) +
           arena_bytes_for<std::uint32_t>(kSeedCapacity);
  }

  /// Takes bytes_required(dims, r_max, metric) from `arena` and computes the
  /// field from the grid's current obstacles. kInvalidArgument unless 0 <=
  /// r_max <= kMaxRadius. O(cells + obstacles * ball + side^dim).
  [[nodiscard]] Status init(Arena& arena, const Grid<kDim>& grid, double r_max,
                            DistanceMetric metric = DistanceMetric::kCentre) noexcept {
    if (!(r_max >= 0.0 && r_max <= kMaxRadius)) return Status::kInvalidArgument;
    if (metric != DistanceMetric::kCentre && metric != DistanceMetric::kBoundary) {
      return Status::kInvalidArgument;
    }
    grid_ = &grid;
    metric_ = metric;
    radius_ = radius_of(r_max, metric);
    side_ = 2 * radius_ + 3;
    pw_ = grid.dims().width + 2;
    plane_ = kDim == 2 ? 0 : pw_ * (grid.dims().height + 2);
    ball_n_ = ball_count(r_max, metric);
    const auto cube = static_cast<std::size_t>(kDim == 2 ? side_ * side_ : side_ * side_ * side_);
    code_ = arena.take<std::uint16_t>(grid.storage_cells());
    ball_ = arena.take<Offset>(ball_n_);
    cube_code_ = arena.take<std::uint16_t>(cube);
    queue_cap_ = queue_capacity(r_max);
    queue_ = arena.take<std::uint32_t>(queue_cap_);
    link_ = arena.take<std::uint16_t>(queue_cap_);
    seeds_ = arena.take<std::uint32_t>(kSeedCapacity);
    if (code_ == nullptr || ball_ == nullptr || cube_code_ == nullptr || queue_ == nullptr ||
        link_ == nullptr || seeds_ == nullptr) {
      return Status::kCapacityExceeded;
    }
    static_assert(queue_capacity(kMaxRadius, DistanceMetric::kBoundary) < kNil,
                  "queue nodes are 16-bit indices");
    build_tables(metric_limit(r_max, metric));
    // a region row spans at most 4 r + 1 cells, in at most two runs
    row_reads_ = 2U * (static_cast<std::uint32_t>(4 * radius_ + 1) / 8U + 4U);
    corrections_n_ = 0;
    std::uint32_t total = 0;
    {
      namespace dd = distance_field_detail;
      const bool b = metric == DistanceMetric::kBoundary;
      corrections_ = kDim == 2 ? (b ? dd::kBoundaryCorrections2 : dd::kCorrections2)
                               : (b ? dd::kBoundaryCorrections3 : dd::kCorrections3);
      total = kDim == 2 ? (b ? sizeof(dd::kBoundaryCorrections2) : sizeof(dd::kCorrections2))
                        : (b ? sizeof(dd::kBoundaryCorrections3) : sizeof(dd::kCorrections3));
      total /= static_cast<std::uint32_t>(sizeof(dd::CorrectionOffset));
    }
    const auto* const table = corrections();
    while (corrections_n_ < total && table[corrections_n_].d2 <= key_max_) ++corrections_n_;
    for (std::uint32_t i = 0; i < grid.storage_cells(); ++i) code_[i] = kFarCode;
    clear_work();
    seed_head_ = 0;
    seed_count_ = 0;
    start_rebuild();
    while (rebuild_phase_ != 0) (void)rebuild_unit([](std::uint32_t) {});
    return Status::kOk;
  }

  /// Records that grid cell i (in bounds) has just become blocked; the grid
  /// bit is already set. O(1); never loses a change (a full seed store
  /// schedules a rebuild). d2() is exact again once !repair_pending().
  void note_blocked(std::uint32_t i) noexcept { note(i, false); }
  /// Records that grid cell i has just become free. O(1), as note_blocked.
  void note_freed(std::uint32_t i) noexcept { note(i, true); }

  [[nodiscard]] bool repair_pending() const noexcept {
    // pull_active_: a pull whose correction offsets are half read (its
    // queue entry is gone: it may have been the last one)
    return rebuild_phase_ != 0 || seed_count_ != 0 || work_count_ != 0 || job_ != Job::kNone ||
           pull_active_ || stamp_count_ != 0;
  }

  /// At most max_units units of repair (see kReadsPerUnit); changed(q) for
  /// each cell whose key changed (repeats allowed). Returns the units used
  /// (>= 1 while repair_pending(); never more than max_units).
  /// Total work of a repair: a blocked cell costs one unit, plus
  /// ceil(corrections / kReadsPerUnit) (none in 3D for r_max < 7, none in 2D
  /// for r_max < 13; boundary mode: 6.54 and 10.51), plus one unit per queue
  /// entry, i.e. per time a cell's code improves (key, then obstacle index;
  /// an entry whose cell has improved since is skipped in that unit); a
  /// freed cell costs one unit, plus (corrections in use) at most
  /// (4 r + 1)^(dim - 1) rows of region check, plus ceil(ball /
  /// kReadsPerUnit) for the scan, plus, per cleared cell unless the region
  /// held no obstacle, one unit and ceil(corrections checked /
  /// kReadsPerUnit), plus one unit per time the refill lowers a cell. A
  /// rebuild costs O(cells + obstacles * ball) reads.
  template <class F>
  std::uint32_t repair(std::uint32_t max_units, F&& changed) noexcept {
    std::uint32_t used = 0;
    while (used < max_units) {
      if (rebuild_phase_ != 0) {
        used += rebuild_unit(changed);
      } else if (pull_active_) {
        pull_corrections(changed);
        ++used;
      } else if (job_ != Job::kNone) {
        // a freed seed's region check and scan first: the scan clears all
        // its cells before they pull
        job_unit(changed);
        ++used;
      } else if (stamp_count_ != 0 &&
                 (work_count_ == 0 || corrections()[stamp_k_[stamp_head_]].d2 <= lowest_d2())) {
        // correction stamps of blocked seeds, each d2 as the waves reach it
        stamp_unit(changed);
        ++used;
      } else if (seed_count_ != 0 && (work_count_ == 0 || ((seeds_[seed_head_] & kFreedTag) == 0U &&
                                                           work_count_ < queue_cap_ / 4U &&
                                                           stamp_count_ < kStampCapacity))) {
        // the next seed; blocked seeds start at once, freed ones once the
        // queue is drained
        next_seed(changed);
        ++used;
      } else if (work_count_ != 0) {
        std::uint32_t b = 0;
        const std::uint32_t e = pop(b);
        if (b == kPullBucket) {
          pull(e, changed);
        } else if (code_[e] != kFarCode && bucket_of(code_[e] >> 8U) == b) {
          offer(e, changed);  // else stale: a later entry carries the cell's current code
        }
        ++used;
      } else {
        break;
      }
    }
    return used;
  }

  /// The distance key of cell i, kFar if d > r_max: centre, the squared
  /// distance (cells^2); boundary, the index of 4 d_b^2 among the values the
  /// ball holds (key_distance gives d). Keys order distances. O(1): one load
  /// and a shift.
  [[nodiscard]] std::uint8_t key(std::uint32_t i) const noexcept {
    return static_cast<std::uint8_t>(code_[i] >> 8U);
  }
  /// key(i); in centre mode the squared distance to the nearest obstacle.
  [[nodiscard]] std::uint8_t d2(std::uint32_t i) const noexcept { return key(i); }
  /// The distance (cells) a key stands for: sqrt(k) (centre), sqrt(4 d_b^2)
  /// / 2 (boundary); kInfinity for a boundary key the ball does not hold
  /// (kFar included). O(1).
  [[nodiscard]] double key_distance(std::uint32_t k) const noexcept {
    if (metric_ == DistanceMetric::kCentre) return std::sqrt(static_cast<double>(k));
    if (k > kMaxKey || start_[k] >= start_[k + 1]) return kInfinity;
    const Offset& o = ball_[start_[k]];
    return std::sqrt(static_cast<double>(metric_of(metric_, o.dx, o.dy, o.dz))) / 2.0;
  }
  [[nodiscard]] DistanceMetric metric() const noexcept { return metric_; }
  [[nodiscard]] std::int32_t radius() const noexcept { return radius_; }
  /// Correction offsets in use for this r_max (see the file comment).
  [[nodiscard]] std::uint32_t correction_count() const noexcept { return corrections_n_; }
  [[nodiscard]] std::uint32_t queue_capacity() const noexcept { return queue_cap_; }
  /// Rebuilds scheduled by a full queue or seed store since init().
  [[nodiscard]] std::uint32_t rebuilds() const noexcept { return rebuilds_; }
  /// Storage index of the obstacle cell i refers to (i's nearest), or
  /// storage_cells() when d2(i) == kFar.
  [[nodiscard]] std::uint32_t nearest(std::uint32_t i) const noexcept {
    if (code_[i] == kFarCode) return grid_->storage_cells();
    return ref_of(i, code_[i]);
  }

 private:
  struct Offset {
    std::int8_t dx;
    std::int8_t dy;
    std::int8_t dz;
    std::uint8_t key;  ///< its distance key (centre: d2)
    std::int32_t off;  ///< the same offset in storage indices
  };
  enum class Job : std::uint8_t { kNone, kRegion, kScan };
  /// Blocked seeds whose correction offsets are still to be stamped.
  static constexpr std::uint32_t kStampCapacity = 256;
  static constexpr std::uint32_t kFreedTag = 0x80000000U;
  /// Work buckets: 0 holds pulls (taken first), 1 + key the offers of cells
  /// whose distance key is key (taken in increasing key, so that a wave
  /// settles each cell once, as Dijkstra with integer keys).
  static constexpr std::uint32_t kPullBucket = 0;
  static constexpr std::uint32_t kBuckets = 227;  // 1 + (kMaxKey + 1)
  static constexpr std::uint16_t kNil = 0xFFFF;
  /// Index of the sign pattern (-, 0, +) of an offset's three components.
  static std::uint32_t sign_class(const Offset& o) noexcept {
    auto s = [](std::int32_t v) { return v > 0 ? 2U : (v < 0 ? 0U : 1U); };
    return s(o.dx) + 3U * s(o.dy) + 9U * s(o.dz);
  }
  static std::int32_t max_(std::int32_t a, std::int32_t b) noexcept { return a > b ? a : b; }
  static std::int32_t min_(std::int32_t a, std::int32_t b) noexcept { return a < b ? a : b; }
  using MT = MoveTable<kDim>;

  static constexpr std::int32_t boundary_term(std::int32_t a) noexcept {
    const std::int32_t t = 2 * (a < 0 ? -a : a) - 1;
    return t > 0 ? t * t : 0;
  }

  const distance_field_detail::CorrectionOffset* corrections() const noexcept {
    return corrections_;
  }

  void build_tables(std::int32_t lim) noexcept {
    for (int d = 0; d < kMoves; ++d)
      cube_move_[d] = MT::kTable.dx[d] + side_ * (MT::kTable.dy[d] + side_ * MT::kTable.dz[d]);
    // move m leads away from an obstacle at offset w when on every axis it
    // is 0 or has the sign opposite to w's component (any sign where w's is 0)
    for (std::uint32_t k = 0; k < 27; ++k) {
      const std::int32_t sx = static_cast<std::int32_t>(k % 3U) - 1;
      const std::int32_t sy = static_cast<std::int32_t>(k / 3U % 3U) - 1;
      const std::int32_t sz = static_cast<std::int32_t>(k / 9U) - 1;
      std::uint32_t mask = 0;
      for (int d = 0; d < kMoves; ++d) {
        const bool away =
            sx * MT::kTable.dx[d] <= 0 && sy * MT::kTable.dy[d] <= 0 && sz * MT::kTable.dz[d] <= 0;
        if (away) mask |= 1U << static_cast<unsigned>(d);
      }
      outward_[k] = mask;
    }
    // counting sort of the ball by metric, then z, y, x. Keys: centre, the
    // metric itself (d2 <= 225, at most 240 offsets each); boundary, one per
    // distinct metric value (4 d_b^2 <= 900) and one more per further 256
    // offsets of a value (the rank is a byte: 336 offsets share 4 d_b^2 = 899
    // in 3D), 209 keys at most. The split follows (z, y, x), the storage
    // order of the obstacles, so (key, obstacle index) is still (d, index).
    // queue_ and link_ are scratch here: per metric value its count | first
    // key << 16, and its fill.
    const bool dense = metric_ == DistanceMetric::kBoundary;
    const std::int32_t r = radius_;
    const std::int32_t zr = kDim == 2 ? 0 : r;
    for (std::int32_t m = 0; m <= lim; ++m) {
      queue_[m] = 0;
      link_[m] = 0;
    }
    for (std::int32_t z = -zr; z <= zr; ++z)
      for (std::int32_t y = -r; y <= r; ++y)
        for (std::int32_t x = -r; x <= r; ++x) {
          const std::int32_t m = metric_of(metric_, x, y, z);
          if (m <= lim) ++queue_[m];
        }
    for (std::int32_t k = 0; k <= kMaxKey + 1; ++k) start_[k] = 0;
    std::uint32_t keys = 0;  // dense: keys assigned so far
    std::uint32_t pos = 0;   // offsets of smaller metric
    key_max_ = 0;
    for (std::int32_t m = 0; m <= lim; ++m) {
      const std::uint32_t n = queue_[m];
      if (n == 0U) continue;
      const std::uint32_t first = dense ? keys : static_cast<std::uint32_t>(m);
      const std::uint32_t parts = (n + 255U) / 256U;
      for (std::uint32_t j = 0; j < parts; ++j) start_[first + j] = pos + 256U * j;
      keys = first + parts;
      key_max_ = static_cast<std::int32_t>(keys) - 1;
      pos += n;
      queue_[m] = n | first << 16U;
    }
    // empty keys start where the next key does (key_distance, the scan)
    start_[kMaxKey + 1] = pos;
    for (std::int32_t k = kMaxKey; k >= 0; --k) {
      if (k > key_max_ || (start_[k] == 0 && k != 0)) start_[k] = start_[k + 1];
    }
    // the cube reaches one cell beyond r (kFarCode there), so that an
    // offset of the ball plus or minus a move stays inside it
    const std::int32_t mr = r + 1;
    const std::int32_t mz = kDim == 2 ? 0 : mr;
    for (std::int32_t z = -mz; z <= mz; ++z)
      for (std::int32_t y = -mr; y <= mr; ++y)
        for (std::int32_t x = -mr; x <= mr; ++x) cube_code_[cube_index(x, y, z)] = kFarCode;
    for (std::int32_t z = -zr; z <= zr; ++z)
      for (std::int32_t y = -r; y <= r; ++y)
        for (std::int32_t x = -r; x <= r; ++x) {
          const std::int32_t m = metric_of(metric_, x, y, z);
          if (m > lim) continue;
          const std::uint32_t fill = link_[m]++;
          const std::uint32_t k = (queue_[m] >> 16U) + fill / 256U;
          const std::uint32_t at = start_[k] + fill % 256U;
          ball_[at] = Offset{static_cast<std::int8_t>(x), static_cast<std::int8_t>(y),
                             static_cast<std::int8_t>(z), static_cast<std::uint8_t>(k),
                             storage_offset(x, y, z)};
          cube_code_[cube_index(x, y, z)] = static_cast<std::uint16_t>(k << 8U | fill % 256U);
        }
  }

  /// Index in the (2 r + 3)^dim cube of an offset with |components| <= r + 1.
  std::uint32_t cube_index(std::int32_t x, std::int32_t y, std::int32_t z) const noexcept {
    const std::int32_t r = radius_ + 1;
    return static_cast<std::uint32_t>((x + r) +
                                      side_ * ((y + r) + (kDim == 2 ? 0 : side_ * (z + r))));
  }
  /// Code of the offset (x, y, z) from a cell to its obstacle (in the
  /// r-cube), kFarCode beyond r_max.
  std::uint16_t encode(std::int32_t x, std::int32_t y, std::int32_t z) const noexcept {
    return cube_code_[cube_index(x, y, z)];
  }
  const Offset& decode(std::uint16_t c) const noexcept {
    return ball_[start_[c >> 8U] + (c & 0xFFU)];
  }
  std::int32_t storage_offset(std::int32_t x, std::int32_t y, std::int32_t z) const noexcept {
    return x + y * pw_ + z * plane_;
  }
  static std::uint32_t add(std::uint32_t i, std::int32_t off) noexcept {
    return static_cast<std::uint32_t>(static_cast<std::int64_t>(i) + off);
  }
  std::uint32_t ref_of(std::uint32_t q, std::uint16_t c) const noexcept {
    return add(q, decode(c).off);
  }
  /// Whether code c (not kFarCode) with obstacle ref beats cell q's
  /// current code cur (ties in d2: the smaller obstacle index).
  bool better(std::uint32_t q, std::uint16_t cur, std::uint16_t c,
              std::uint32_t ref) const noexcept {
    if ((c >> 8U) != (cur >> 8U)) return c < cur;  // kFarCode is the largest
    return ref < ref_of(q, cur);
  }
  bool inside(const Cell& c) const noexcept {
    const Dims& d = grid_->dims();
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < d.width && c.y < d.height && c.z < d.depth;
  }

  template <class F>
  void set_code(std::uint32_t q, std::uint16_t c, F& changed) noexcept {
    const std::uint16_t old = code_[q];
    code_[q] = c;
    if ((old >> 8U) != (c >> 8U)) changed(q);
  }

  static bool in_box(const Cell& c, const Cell& lo, const Cell& hi) noexcept {
    return c.x >= lo.x && c.y >= lo.y && c.z >= lo.z && c.x <= hi.x && c.y <= hi.y && c.z <= hi.z;
  }

  void note(std::uint32_t i, bool freed) noexcept {
    if (!freed) {
      clean_valid_ = false;
      region_spoiled_ = true;  // a region being checked may already be past i
    }
    if (seed_count_ == kSeedCapacity) {
      start_rebuild();  // the rebuild reads the grid: every noted change is in it
      return;
    }
    std::uint32_t at = seed_head_ + seed_count_;
    if (at >= kSeedCapacity) at -= kSeedCapacity;
    seeds_[at] = i | (freed ? kFreedTag : 0U);
    ++seed_count_;
  }

  static std::uint32_t bucket_of(std::uint32_t d2) noexcept { return d2 + 1U; }

  /// Queues cell q in bucket b (a pull, or an offer at q's d2). O(1).
  void push(std::uint32_t q, std::uint32_t b) noexcept {
    std::uint16_t node = free_head_;
    if (node != kNil) {
      free_head_ = link_[node];
    } else if (fresh_ < queue_cap_) {
      node = static_cast<std::uint16_t>(fresh_++);
    } else {
      start_rebuild();
      return;
    }
    queue_[node] = q;
    link_[node] = head_[b];
    head_[b] = node;
    occupied_[b >> 6U] |= std::uint64_t{1} << (b & 63U);
    ++work_count_;
  }

  /// Takes an entry of the lowest non-empty bucket (work_count_ != 0). O(1).
  std::uint32_t pop(std::uint32_t& b) noexcept {
    std::uint32_t w = 0;
    while (occupied_[w] == 0U) ++w;
    b = w * 64U + static_cast<std::uint32_t>(__builtin_ctzll(occupied_[w]));
    const std::uint16_t node = head_[b];
    head_[b] = link_[node];
    if (head_[b] == kNil) occupied_[w] &= ~(std::uint64_t{1} << (b & 63U));
    link_[node] = free_head_;
    free_head_ = node;
    --work_count_;
    return queue_[node];
  }

  void clear_work() noexcept {
    for (std::uint32_t b = 0; b < kBuckets; ++b) head_[b] = kNil;
    for (std::uint64_t& w : occupied_) w = 0;
    free_head_ = kNil;
    fresh_ = 0;
    work_count_ = 0;
    job_ = Job::kNone;
    pull_active_ = false;
    stamp_head_ = 0;
    stamp_count_ = 0;
  }

  // ---- lower: s offers its (valid) obstacle to its neighbours -------------
  template <class F>
  void offer(std::uint32_t s, F& changed) noexcept {
    const std::uint16_t c = code_[s];
    if (c == kFarCode) return;
    const Offset& o = decode(c);
    const std::uint32_t ref = add(s, o.off);
    if (!grid_->blocked(ref)) return;  // stale: the freed cell's scan clears s
    const auto base = static_cast<std::int32_t>(cube_index(o.dx, o.dy, o.dz));
    // only the moves away from the obstacle on every axis (the lemma's
    // chains are monotone, so no other move can carry the reference on)
    for (std::uint32_t bits = outward_[sign_class(o)]; bits != 0U; bits &= bits - 1U) {
      const int d = __builtin_ctz(bits);
      const std::uint16_t nc = cube_code_[base - cube_move_[d]];  // offset o - move
      if (nc == kFarCode) continue;                               // beyond r_max
      const std::uint32_t n = grid_->neighbour(s, d);
      if (grid_->blocked(n)) continue;  // an obstacle (0 already) or the border
      if (!better(n, code_[n], nc, ref)) continue;
      set_code(n, nc, changed);
      push(n, bucket_of(nc >> 8U));
      if (rebuild_phase_ != 0) return;
    }
  }

  // ---- raise: a cleared cell q takes the best valid obstacle of its
  // neighbours, then the correction offsets (pull_corrections) ----------------
  template <class F>
  void pull(std::uint32_t q, F& changed) noexcept {
    if (grid_->blocked(q)) return;
    std::uint16_t best = code_[q];
    std::uint32_t best_ref = 0;
    if (best != kFarCode) {
      best_ref = ref_of(q, best);
      if (!grid_->blocked(best_ref)) best = kFarCode;
    }
    for (int d = 0; d < kMoves; ++d) {
      const std::uint32_t n = grid_->neighbour(q, d);
      const std::uint16_t c = code_[n];
      if (c == kFarCode) continue;
      const Offset& o = decode(c);
      const std::uint16_t nc =
          cube_code_[static_cast<std::int32_t>(cube_index(o.dx, o.dy, o.dz)) + cube_move_[d]];
      if (nc == kFarCode || (nc >> 8U) > (best >> 8U)) continue;  // beyond r_max, or farther
      const std::uint32_t ref = add(n, o.off);
      if (!grid_->blocked(ref)) continue;
      if (!better(q, best, nc, ref)) continue;
      best = nc;
      best_ref = ref;
    }
    pull_q_ = q;
    pull_best_ = best;
    pull_ref_ = best_ref;
    pull_k_ = 0;
    pull_cell_ = grid_->cell(q);
    pull_active_ = corrections_n_ != 0;
    if (!pull_active_) finish_pull(changed);
  }

  template <class F>
  void pull_corrections(F& changed) noexcept {
    const auto* const table = corrections();
    const std::uint32_t end = pull_k_ + kReadsPerUnit;
    for (; pull_k_ < corrections_n_ && pull_k_ < end; ++pull_k_) {
      const auto& v = table[pull_k_];
      const std::int32_t dd = v.d2;
      if (pull_best_ != kFarCode && dd > static_cast<std::int32_t>(pull_best_ >> 8U)) {
        pull_k_ = corrections_n_;
        break;
      }
      const Cell t{pull_cell_.x + v.dx, pull_cell_.y + v.dy, pull_cell_.z + v.dz};
      if (!inside(t)) continue;
      const std::uint32_t ref = add(pull_q_, storage_offset(v.dx, v.dy, v.dz));
      if (!grid_->blocked(ref)) continue;
      const std::uint16_t vc = encode(v.dx, v.dy, v.dz);
      if (!better(pull_q_, pull_best_, vc, ref)) continue;
      pull_best_ = vc;
      pull_ref_ = ref;
    }
    if (pull_k_ >= corrections_n_) {
      pull_active_ = false;
      finish_pull(changed);
    }
  }

  template <class F>
  void finish_pull(F& changed) noexcept {
    const std::uint32_t q = pull_q_;
    if (grid_->blocked(q)) return;
    if (pull_best_ != kFarCode && !grid_->blocked(pull_ref_)) {
      push(q, kPullBucket);  // its obstacle went away meanwhile: pull again
      return;
    }
    if (pull_best_ == code_[q]) return;
    set_code(q, pull_best_, changed);
    if (pull_best_ != kFarCode) push(q, bucket_of(pull_best_ >> 8U));
  }

  // ---- seeds -----------------------------------------------------------------
  template <class F>
  void next_seed(F& changed) noexcept {
    const std::uint32_t e = seeds_[seed_head_];
    seed_head_ = seed_head_ + 1U == kSeedCapacity ? 0U : seed_head_ + 1U;
    --seed_count_;
    start_job(e & ~kFreedTag, (e & kFreedTag) != 0U, changed);
  }

  template <class F>
  void start_job(std::uint32_t o, bool freed, F& changed) noexcept {
    job_o_ = o;
    job_k_ = 0;
    job_cell_ = grid_->cell(o);
    {
      const Dims& dm = grid_->dims();
      const std::int32_t r = radius_;
      job_interior_ = job_cell_.x >= r && job_cell_.y >= r && job_cell_.x < dm.width - r &&
                      job_cell_.y < dm.height - r &&
                      (kDim == 2 || (job_cell_.z >= r && job_cell_.z < dm.depth - r));
    }
    if (freed) {
      // with corrections in use (pulls are then costly), first look for
      // obstacles within 2 r (Chebyshev) of o: if none, every cell this scan
      // clears is beyond r_max of every obstacle (kFar) and needs no pull
      job_ = corrections_n_ != 0 ? Job::kRegion : Job::kScan;
      job_clean_ = false;
      region_spoiled_ = false;
      const Dims& dm = grid_->dims();
      const std::int32_t h = 2 * radius_;
      region_lo_ =
          Cell{max_(job_cell_.x - h, 0), max_(job_cell_.y - h, 0), max_(job_cell_.z - h, 0)};
      region_hi_ = Cell{min_(job_cell_.x + h, dm.width - 1), min_(job_cell_.y + h, dm.height - 1),
                        min_(job_cell_.z + h, dm.depth - 1)};
      region_at_ = region_lo_;
      return;
    }
    if (!grid_->blocked(o)) return;  // freed again since: its own seed follows
    set_code(o, 0, changed);
    push(o, bucket_of(0));
    if (rebuild_phase_ != 0 || corrections_n_ == 0) return;
    if (stamp_count_ == kStampCapacity) {
      start_rebuild();  // not reached: blocked seeds wait for a free cursor
      return;
    }
    std::uint32_t at = stamp_head_ + stamp_count_;
    if (at >= kStampCapacity) at -= kStampCapacity;
    stamp_o_[at] = o;
    stamp_k_[at] = 0;
    ++stamp_count_;
  }

  /// Checks the region row at region_at_ (outside the last clean box) and
  /// moves on; leaves Job::kRegion on an obstacle or at the region's end.
  /// Returns the byte reads used (at most row_reads_).
  std::uint32_t region_row() noexcept {
    std::int32_t a = region_lo_.x;
    std::int32_t b = region_hi_.x;
    std::uint32_t reads = 0;
    const std::uint32_t row = grid_->index(Cell{0, region_at_.y, region_at_.z});
    auto any = [&](std::int32_t from, std::int32_t to) {
      if (from > to) return false;
      const auto n = static_cast<std::uint32_t>(to - from + 1);
      reads += n / 8U + 4U;
      const std::uint32_t first = row + static_cast<std::uint32_t>(from);
      // o itself is free or re-blocked (its own seed then follows): skip it
      if (job_o_ >= first && job_o_ < first + n) {
        const std::uint32_t k = job_o_ - first;
        return grid_->any_blocked(first, k) || grid_->any_blocked(job_o_ + 1U, n - k - 1U);
      }
      return grid_->any_blocked(first, n);
    };
    bool hit = false;
    if (clean_valid_ && region_at_.y >= clean_lo_.y && region_at_.y <= clean_hi_.y &&
        region_at_.z >= clean_lo_.z && region_at_.z <= clean_hi_.z) {
      hit = any(a, min_(b, clean_lo_.x - 1)) || any(max_(a, clean_hi_.x + 1), b);
    } else {
      hit = any(a, b);
    }
    if (hit) {
      job_ = Job::kScan;  // an obstacle nearby: the cleared cells pull
      return reads;
    }
    if (++region_at_.y > region_hi_.y) {
      region_at_.y = region_lo_.y;
      if (++region_at_.z > region_hi_.z) {
        job_clean_ = true;  // none: the cleared cells stay kFar
        job_ = Job::kScan;
        if (!region_spoiled_) {
          clean_lo_ = region_lo_;  // free of obstacles until a cell is blocked
          clean_hi_ = region_hi_;
          clean_valid_ = true;
        }
      }
    }
    return reads == 0U ? 1U : reads;  // 1: a row inside the clean box
  }

  template <class F>
  void job_unit(F& changed) noexcept {
    const std::uint32_t end = job_k_ + kReadsPerUnit;
    if (job_ == Job::kRegion) {
      // rows of the region, 8 grid bits per byte read: one row, then more
      // while they fit in kReadsPerUnit reads (a row costs at most
      // row_reads_ = 2 ((4 r + 1) / 8 + 4) <= 22)
      std::uint32_t reads = 0;
      do {
        reads += region_row();
      } while (job_ == Job::kRegion && reads + row_reads_ <= kReadsPerUnit);
      return;
    }
    if (job_ == Job::kScan) {
      // clear every cell whose reference is job_o_: the cell q = o - w
      // refers to o when it holds the code of w, (d2 << 8) | its rank
      const bool interior = job_interior_;
      if (job_k_ == 0) {
        // o itself is always recomputed (unless blocked again): while blocked
        // it took no offers, and if its blocked seed came too late it never
        // held 0
        if (!grid_->blocked(job_o_)) {
          set_code(job_o_, kFarCode, changed);
          if (!job_clean_) push(job_o_, kPullBucket);
          if (rebuild_phase_ != 0) return;
        }
        ++job_k_;
      }
      for (; job_k_ < ball_n_ && job_k_ < end; ++job_k_) {
        const Offset& w = ball_[job_k_];
        if (!interior) {
          const Cell t{job_cell_.x - w.dx, job_cell_.y - w.dy, job_cell_.z - w.dz};
          if (!inside(t)) continue;
        }
        const std::uint32_t q = add(job_o_, -w.off);
        const auto want = static_cast<std::uint16_t>(static_cast<std::uint32_t>(w.key) << 8U |
                                                     (job_k_ - start_[w.key]));
        if (code_[q] != want) continue;
        set_code(q, kFarCode, changed);
        if (job_clean_) continue;  // no obstacle within r_max of q
        push(q, kPullBucket);
        if (rebuild_phase_ != 0) return;
      }
      if (job_k_ >= ball_n_) job_ = Job::kNone;
      return;
    }
  }

  /// d2 of the lowest non-empty offer bucket (-1 for pulls); work_count_ != 0.
  std::int32_t lowest_d2() const noexcept {
    std::uint32_t w = 0;
    while (occupied_[w] == 0U) ++w;
    const auto b = w * 64U + static_cast<std::uint32_t>(__builtin_ctzll(occupied_[w]));
    return static_cast<std::int32_t>(b) - 1;
  }

  /// Up to kReadsPerUnit correction offsets of the first stamp cursor, those
  /// with d2 at most the lowest queued d2 (all once the queue is empty):
  /// cells q = o - v whose nearest may be o are offered o directly.
  template <class F>
  void stamp_unit(F& changed) noexcept {
    const std::uint32_t o = stamp_o_[stamp_head_];
    std::uint32_t k = stamp_k_[stamp_head_];
    bool done = !grid_->blocked(o);  // freed since: its own seed follows
    bool rotate = false;
    if (!done) {
      const std::int32_t limit = work_count_ == 0 ? kMaxKey : lowest_d2();
      const Cell c = grid_->cell(o);
      const auto* const table = corrections();
      for (std::uint32_t n = 0; n < kReadsPerUnit && k < corrections_n_; ++n, ++k) {
        const auto& v = table[k];
        if (static_cast<std::int32_t>(v.d2) > limit) {
          rotate = true;  // the waves are not there yet: let the next cursor go
          break;
        }
        const Cell t{c.x - v.dx, c.y - v.dy, c.z - v.dz};
        if (!inside(t)) continue;
        const std::uint32_t q = add(o, -storage_offset(v.dx, v.dy, v.dz));
        if (grid_->blocked(q)) continue;
        const std::uint16_t vc = encode(v.dx, v.dy, v.dz);
        if (!better(q, code_[q], vc, o)) continue;
        set_code(q, vc, changed);
        push(q, bucket_of(v.d2));
        if (rebuild_phase_ != 0) return;
      }
      done = k >= corrections_n_;
    }
    stamp_head_ = stamp_head_ + 1U == kStampCapacity ? 0U : stamp_head_ + 1U;
    --stamp_count_;
    if (done) return;
    std::uint32_t at = stamp_head_ + stamp_count_;
    if (at >= kStampCapacity) at -= kStampCapacity;
    if (!rotate) {
      // keep it first: step the head back onto it
      stamp_head_ = stamp_head_ == 0U ? kStampCapacity - 1U : stamp_head_ - 1U;
      at = stamp_head_;
    }
    stamp_o_[at] = o;
    stamp_k_[at] = static_cast<std::uint16_t>(k);
    ++stamp_count_;
  }

  // ---- rebuild: reset every cell, then stamp every obstacle's ball -----------
  void start_rebuild() noexcept {
    clear_work();
    clean_valid_ = false;
    seed_head_ = 0;
    seed_count_ = 0;
    rebuild_phase_ = 1;
    rebuild_i_ = 0;
    rebuild_k_ = 0;
    ++rebuilds_;
  }

  template <class F>
  std::uint32_t rebuild_unit(F&& changed) noexcept {
    const std::uint32_t n = grid_->storage_cells();
    if (rebuild_phase_ == 1) {
      const std::uint32_t end = rebuild_i_ + kReadsPerUnit;
      for (; rebuild_i_ < n && rebuild_i_ < end; ++rebuild_i_) {
        const Cell c = grid_->cell(rebuild_i_);
        if (!inside(c)) continue;
        set_code(rebuild_i_, grid_->blocked(rebuild_i_) ? std::uint16_t{0} : kFarCode, changed);
      }
      if (rebuild_i_ >= n) {
        rebuild_phase_ = 2;
        rebuild_i_ = 0;
        rebuild_k_ = 0;
      }
      return 1;
    }
    // phase 2: up to kReadsPerUnit cells skipped or ball entries stamped
    std::uint32_t budget = kReadsPerUnit;
    while (budget != 0 && rebuild_i_ < n) {
      const std::uint32_t o = rebuild_i_;
      const Cell c = grid_->cell(o);
      if (rebuild_k_ == 0 && (!inside(c) || !grid_->blocked(o))) {
        ++rebuild_i_;
        --budget;
        continue;
      }
      for (; rebuild_k_ < ball_n_ && budget != 0; ++rebuild_k_, --budget) {
        const Offset& w = ball_[rebuild_k_];
        const Cell t{c.x + w.dx, c.y + w.dy, c.z + w.dz};
        if (!inside(t)) continue;
        const std::uint32_t q = add(o, w.off);
        if (grid_->blocked(q) && rebuild_k_ != 0) continue;
        if (rebuild_k_ == 0) {
          if (code_[q] != 0) set_code(q, 0, changed);
          continue;
        }
        const std::uint16_t wc = encode(-w.dx, -w.dy, -w.dz);
        if (!better(q, code_[q], wc, o)) continue;
        set_code(q, wc, changed);
      }
      if (rebuild_k_ >= ball_n_) {
        rebuild_k_ = 0;
        ++rebuild_i_;
      }
    }
    if (rebuild_i_ >= n) rebuild_phase_ = 0;
    return 1;
  }

  static constexpr std::int32_t kMaxKey = 225;

  const Grid<kDim>* grid_ = nullptr;
  std::uint16_t* code_ = nullptr;
  Offset* ball_ = nullptr;
  std::uint16_t* cube_code_ = nullptr;     ///< code of each offset of the r-cube
  std::uint32_t start_[kMaxKey + 2] = {};  ///< first ball offset of each key
  std::int32_t cube_move_[kMoves] = {};    ///< rank-cube stride of each move
  std::uint32_t ball_n_ = 0;
  std::uint32_t corrections_n_ = 0;
  std::int32_t radius_ = 0;
  std::int32_t key_max_ = 0;  ///< the largest key of the ball
  DistanceMetric metric_ = DistanceMetric::kCentre;
  const distance_field_detail::CorrectionOffset* corrections_ = nullptr;
  std::int32_t side_ = 1;
  std::int32_t pw_ = 0;
  std::int32_t plane_ = 0;
  // work queue: queue_cap_ nodes (cell, next) in LIFO lists, one per bucket
  std::uint32_t* queue_ = nullptr;
  std::uint16_t* link_ = nullptr;
  std::uint32_t queue_cap_ = 0;
  std::uint16_t head_[kBuckets] = {};
  std::uint64_t occupied_[(kBuckets + 63) / 64] = {};  ///< non-empty buckets
  std::uint16_t free_head_ = kNil;
  std::uint32_t fresh_ = 0;  ///< nodes [fresh_, queue_cap_) never used since clear_work
  std::uint32_t work_count_ = 0;
  std::uint32_t outward_[27] = {};  ///< moves away from an offset, by sign_class
  // stamp cursors (ring): blocked seed, next correction offset
  std::uint32_t stamp_o_[kStampCapacity] = {};
  std::uint16_t stamp_k_[kStampCapacity] = {};
  std::uint32_t stamp_head_ = 0;
  std::uint32_t stamp_count_ = 0;
  // noted changes (ring): cell | kFreedTag
  std::uint32_t* seeds_ = nullptr;
  std::uint32_t seed_head_ = 0;
  std::uint32_t seed_count_ = 0;
  // the seed in progress (correction stamp or ball scan)
  Job job_ = Job::kNone;
  std::uint32_t job_o_ = 0;
  std::uint32_t job_k_ = 0;
  Cell job_cell_{};
  bool job_clean_ = false;       ///< no other obstacle within 2 r of the freed seed
  std::uint32_t row_reads_ = 0;  ///< byte reads of one region row, at most
  bool job_interior_ = false;    ///< the seed's r-box lies inside the grid
  bool region_spoiled_ = false;  ///< a cell was blocked while the region was checked
  Cell region_lo_{};
  Cell region_hi_{};
  Cell region_at_{};
  // the last region found free of obstacles (valid until a cell is blocked)
  bool clean_valid_ = false;
  Cell clean_lo_{};
  Cell clean_hi_{};
  // the pull in progress (its correction offsets)
  bool pull_active_ = false;
  std::uint32_t pull_q_ = 0;
  std::uint16_t pull_best_ = kFarCode;
  std::uint32_t pull_ref_ = 0;
  std::uint32_t pull_k_ = 0;
  Cell pull_cell_{};
  // rebuild: phase 1 resets, phase 2 stamps; 0 = none
  std::uint8_t rebuild_phase_ = 0;
  std::uint32_t rebuild_i_ = 0;
  std::uint32_t rebuild_k_ = 0;
  std::uint32_t rebuilds_ = 0;
};

}  // namespace auvplan
