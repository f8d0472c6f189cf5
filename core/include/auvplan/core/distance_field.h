// Distance from each cell centre to the nearest obstacle cell centre, kept
// only where it matters (up to r_max) and stored exactly: as the squared
// distance in one byte (d^2 <= 225 for r_max <= 15 cells), kFar beyond.
// Blocking or freeing a cell updates only cells within r_max of it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "auvplan/core/arena.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/status.h"

namespace auvplan {

template <int kDim>
class DistanceField {
 public:
  static constexpr std::uint8_t kFar = 255;
  static constexpr double kMaxRadius = 15.0;

  /// Changes note_*() can hold before repair(): more schedules a rebuild.
  static constexpr std::uint32_t kSeedCapacity = 1024;
  /// Cost of one repair unit, in neighbour reads (for converting units into
  /// a search budget).
  static constexpr std::uint32_t kReadsPerUnit = static_cast<std::uint32_t>(Moves<kDim>::kCount);

  static constexpr std::size_t bytes_required(const Dims& dims,
                                              double /*r_max*/ = kMaxRadius) noexcept {
    return arena_bytes_for<std::uint8_t>(
               static_cast<std::size_t>(Grid<kDim>::storage_cells(dims))) +
           arena_bytes_for<std::uint32_t>(kSeedCapacity);
  }

  /// Takes storage for `grid` and computes the field from its current
  /// obstacles. kInvalidArgument unless 0 <= r_max <= kMaxRadius.
  /// O(cells + obstacles * r_max^dim).
  [[nodiscard]] Status init(Arena& arena, const Grid<kDim>& grid, double r_max) noexcept {
    if (!(r_max >= 0.0 && r_max <= kMaxRadius)) return Status::kInvalidArgument;
    grid_ = &grid;
    radius_ = static_cast<std::int32_t>(r_max);
    r2_max_ = static_cast<std::int32_t>(r_max * r_max + 1e-9);
    d2_ = arena.take<std::uint8_t>(grid.storage_cells());
    if (d2_ == nullptr) return Status::kCapacityExceeded;
    seeds_ = arena.take<std::uint32_t>(kSeedCapacity);
    if (seeds_ == nullptr) return Status::kCapacityExceeded;
    seed_count_ = 0;
    rebuild_pending_ = false;
    rebuild();
    return Status::kOk;
  }

  /// Recomputes everything from the grid. O(cells + obstacles * r^dim).
  void rebuild() noexcept {
    const std::uint32_t n = grid_->storage_cells();
    for (std::uint32_t i = 0; i < n; ++i) d2_[i] = kFar;
    const Dims& d = grid_->dims();
    for (std::int32_t z = 0; z < d.depth; ++z) {
      for (std::int32_t y = 0; y < d.height; ++y) {
        for (std::int32_t x = 0; x < d.width; ++x) {
          const Cell c{x, y, z};
          if (grid_->blocked(grid_->index(c))) stamp(c, [](std::uint32_t) {});
        }
      }
    }
  }

  /// Call after `i` became blocked. f(q) for each cell whose value changed.
  /// O(r^dim).
  template <class F>
  void on_blocked(std::uint32_t i, F&& changed) noexcept {
    stamp(grid_->cell(i), changed);
  }

  /// Call after `i` became free. Only cells whose nearest obstacle was `i`
  /// are recomputed, each by a scan of its own r-ball. O(r^(2 dim)) worst.
  template <class F>
  void on_freed(std::uint32_t i, F&& changed) noexcept {
    const Cell c = grid_->cell(i);
    for_ball(c, [&](const Cell& q, std::int32_t d2) {
      const std::uint32_t qi = grid_->index(q);
      if (d2_[qi] != d2) return;  // its nearest obstacle is elsewhere
      const std::uint8_t v = recompute(q);
      if (v != d2_[qi]) {
        d2_[qi] = v;
        changed(qi);
      }
    });
  }

  /// Records that grid cell i has just become blocked (the grid bit is
  /// already set). O(1). The field is exact again once !repair_pending().
  void note_blocked(std::uint32_t i) noexcept { note(i, false); }
  /// Records that grid cell i has just become free. O(1).
  void note_freed(std::uint32_t i) noexcept { note(i, true); }
  [[nodiscard]] bool repair_pending() const noexcept {
    return seed_count_ != 0 || rebuild_pending_;
  }
  /// Does at most max_units units of repair work; changed(q) for each cell
  /// whose d2 changed (repeats allowed). Returns the units used.
  /// (Interim: one unit is one noted change, repaired by the stamp/rescan.)
  template <class F>
  std::uint32_t repair(std::uint32_t max_units, F&& changed) noexcept {
    std::uint32_t used = 0;
    if (rebuild_pending_) {
      if (max_units == 0) return 0;
      rebuild_reporting(changed);
      rebuild_pending_ = false;
      seed_count_ = 0;
      return 1;
    }
    while (used < max_units && seed_count_ != 0) {
      const std::uint32_t i = seeds_[--seed_count_] & 0x7FFFFFFFU;
      if (grid_->blocked(i)) {
        on_blocked(i, changed);
      } else {
        on_freed(i, changed);
      }
      ++used;
    }
    return used;
  }

  /// Squared distance (cells^2) to the nearest obstacle, or kFar if > r_max.
  [[nodiscard]] std::uint8_t d2(std::uint32_t i) const noexcept { return d2_[i]; }
  [[nodiscard]] std::int32_t radius() const noexcept { return radius_; }

 private:
  void note(std::uint32_t i, bool freed) noexcept {
    if (seed_count_ == kSeedCapacity) {
      rebuild_pending_ = true;
      return;
    }
    seeds_[seed_count_++] = i | (freed ? 0x80000000U : 0U);
  }

  template <class F>
  void rebuild_reporting(F&& changed) noexcept {
    const Dims& d = grid_->dims();
    for (std::int32_t z = 0; z < d.depth; ++z) {
      for (std::int32_t y = 0; y < d.height; ++y) {
        for (std::int32_t x = 0; x < d.width; ++x) {
          const Cell c{x, y, z};
          const std::uint32_t q = grid_->index(c);
          const std::uint8_t v = recompute(c);
          if (v != d2_[q]) {
            d2_[q] = v;
            changed(q);
          }
        }
      }
    }
  }

  template <class F>
  void for_ball(const Cell& c, F&& f) const {
    const Dims& d = grid_->dims();
    const std::int32_t r = radius_;
    const std::int32_t zr = kDim == 2 ? 0 : r;
    for (std::int32_t dz = -zr; dz <= zr; ++dz) {
      const std::int32_t z = c.z + dz;
      if (z < 0 || z >= d.depth) continue;
      for (std::int32_t dy = -r; dy <= r; ++dy) {
        const std::int32_t y = c.y + dy;
        if (y < 0 || y >= d.height) continue;
        for (std::int32_t dx = -r; dx <= r; ++dx) {
          const std::int32_t x = c.x + dx;
          if (x < 0 || x >= d.width) continue;
          const std::int32_t d2 = dx * dx + dy * dy + dz * dz;
          if (d2 <= r2_max_) f(Cell{x, y, z}, d2);
        }
      }
    }
  }

  template <class F>
  void stamp(const Cell& c, F&& changed) noexcept {
    for_ball(c, [&](const Cell& q, std::int32_t d2) {
      const std::uint32_t qi = grid_->index(q);
      if (d2 < d2_[qi]) {
        d2_[qi] = static_cast<std::uint8_t>(d2);
        changed(qi);
      }
    });
  }

  std::uint8_t recompute(const Cell& q) const noexcept {
    std::int32_t best = kFar;
    for_ball(q, [&](const Cell& o, std::int32_t d2) {
      if (d2 < best && grid_->blocked(grid_->index(o))) best = d2;
    });
    return static_cast<std::uint8_t>(best);
  }

  const Grid<kDim>* grid_ = nullptr;
  std::uint8_t* d2_ = nullptr;
  std::int32_t radius_ = 0;
  std::int32_t r2_max_ = 0;
  std::uint32_t* seeds_ = nullptr;
  std::uint32_t seed_count_ = 0;
  bool rebuild_pending_ = false;
};

}  // namespace auvplan
