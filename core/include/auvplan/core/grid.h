// Occupancy grid stored as bits, with a one-cell border so that neighbour
// access never needs a bounds check. The border is impassable but is not an
// obstacle: it never enters the distance field (the scenario contract:
// the outside of the grid is not an obstacle; docs/scenarios.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "auvplan/core/arena.h"
#include "auvplan/core/assert.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/status.h"

namespace auvplan {

enum class Occupancy : std::uint8_t { kFree, kBlocked, kOutside };

/// Moves<kDim> as constant tables for the hot loops: Moves::move() is
/// constexpr, but outside a constant expression it rebuilds its table on
/// every call (measured: ~12 instructions per edge in the expansion loop).
template <int kDim>
struct MoveTable {
  static constexpr int kCount = Moves<kDim>::kCount;
  struct Table {
    std::int32_t dx[kCount];
    std::int32_t dy[kCount];
    std::int32_t dz[kCount];
    double length[kCount];
  };
  static constexpr Table make() noexcept {
    Table t{};
    for (int d = 0; d < kCount; ++d) {
      const auto m = Moves<kDim>::move(d);
      t.dx[d] = m.dx;
      t.dy[d] = m.dy;
      t.dz[d] = m.dz;
      t.length[d] = m.length;
    }
    return t;
  }
  static constexpr Table kTable = make();
  /// The cell that reaches `c` with move d (c minus the move).
  static constexpr Cell before(const Cell& c, int d) noexcept {
    return Cell{c.x - kTable.dx[d], c.y - kTable.dy[d], c.z - kTable.dz[d]};
  }
};

template <int kDim>
class Grid {
 public:
  using M = Moves<kDim>;
  static constexpr int kMoves = M::kCount;
  /// Most cells a move's unit box holds besides its source (2^3 - 1).
  static constexpr int kMaxBox = kDim == 2 ? 3 : 7;

  /// Storage cells (with border) for `dims`, or 0 when dims are invalid.
  static constexpr std::uint64_t storage_cells(const Dims& dims) noexcept {
    if (!valid_dims(dims)) return 0;
    const std::uint64_t pw = static_cast<std::uint64_t>(dims.width) + 2U;
    const std::uint64_t ph = static_cast<std::uint64_t>(dims.height) + 2U;
    const std::uint64_t pd = kDim == 2 ? 1U : static_cast<std::uint64_t>(dims.depth) + 2U;
    return pw * ph * pd;
  }

  static constexpr bool valid_dims(const Dims& dims) noexcept {
    if (dims.width < 1 || dims.height < 1 || dims.depth < 1) return false;
    if (kDim == 2 && dims.depth != 1) return false;
    const std::uint64_t pw = static_cast<std::uint64_t>(dims.width) + 2U;
    const std::uint64_t ph = static_cast<std::uint64_t>(dims.height) + 2U;
    const std::uint64_t pd = kDim == 2 ? 1U : static_cast<std::uint64_t>(dims.depth) + 2U;
    // index() and cell() work in int32: keep every storage index below 2^31
    return pw * ph * pd < 0x7FFFFFF0ULL;
  }

  static constexpr std::size_t bytes_required(const Dims& dims) noexcept {
    return arena_bytes_for<std::uint8_t>(static_cast<std::size_t>(storage_cells(dims) / 8U + 2U));
  }

  /// Takes bytes_required(dims) from `arena`; all cells start free.
  /// kInvalidArgument for bad dims, kCapacityExceeded when the arena is short.
  [[nodiscard]] Status init(Arena& arena, const Dims& dims, bool corner_cutting) noexcept {
    if (!valid_dims(dims)) return Status::kInvalidArgument;
    dims_ = dims;
    if (kDim == 2) dims_.depth = 1;
    pw_ = dims.width + 2;
    ph_ = dims.height + 2;
    plane_ = pw_ * ph_;
    inv_pw_ = 1.0 / static_cast<double>(pw_);
    inv_plane_ = 1.0 / static_cast<double>(plane_);
    cells_ = static_cast<std::uint32_t>(storage_cells(dims));
    bytes_ = cells_ / 8U + 2U;  // +1 so that a 2-byte read at the last cell stays inside
    bits_ = arena.take<std::uint8_t>(bytes_);
    if (bits_ == nullptr) return Status::kCapacityExceeded;
    corner_cutting_ = corner_cutting;
    for (int d = 0; d < kMoves; ++d) {
      const auto m = M::move(d);
      offset_[d] = m.dx + m.dy * pw_ + m.dz * plane_;
      // every cell of the move's unit box except the source
      int n = 0;
      for (int mask = 1; mask < 8; ++mask) {
        const int bx = (mask & 1) != 0 ? m.dx : 0;
        const int by = (mask & 2) != 0 ? m.dy : 0;
        const int bz = (mask & 4) != 0 ? m.dz : 0;
        // skip masks that select a zero component (duplicates of a smaller mask)
        if (((mask & 1) != 0 && m.dx == 0) || ((mask & 2) != 0 && m.dy == 0) ||
            ((mask & 4) != 0 && m.dz == 0)) {
          continue;
        }
        box_[d][n++] = bx + by * pw_ + bz * plane_;
      }
      box_count_[d] = static_cast<std::uint8_t>(n);
      // the same box as bits of the neighbourhood word (see neighbourhood())
      std::uint32_t mask = 0;
      for (int sub = 1; sub < 8; ++sub) {
        const int bx = (sub & 1) != 0 ? m.dx : 0;
        const int by = (sub & 2) != 0 ? m.dy : 0;
        const int bz = (sub & 4) != 0 ? m.dz : 0;
        const bool whole = bx == m.dx && by == m.dy && bz == m.dz;
        if (corner_cutting && !whole) continue;
        mask |= 1U << static_cast<unsigned>(neighbourhood_bit(bx, by, bz));
      }
      box_mask_[d] = mask;
    }
    if (kDim == 2) {
      for (std::uint32_t nb = 0; nb < 512U; ++nb)
        allowed2_[nb] = static_cast<std::uint8_t>(allowed_by_masks(nb));
    }
    clear();
    return Status::kOk;
  }

  /// Frees every cell inside the grid. O(cells / 64) plus the border.
  void clear() noexcept {
    for (std::uint32_t w = 0; w < bytes_; ++w) bits_[w] = 0;
    // the border is impassable
    const std::int32_t pd = kDim == 2 ? 1 : dims_.depth + 2;
    for (std::int32_t z = 0; z < pd; ++z) {
      for (std::int32_t y = 0; y < ph_; ++y) {
        for (std::int32_t x = 0; x < pw_; ++x) {
          const bool border = x == 0 || y == 0 || x == pw_ - 1 || y == ph_ - 1 ||
                              (kDim == 3 && (z == 0 || z == pd - 1));
          if (border) set_bit(static_cast<std::uint32_t>(x + y * pw_ + z * plane_), true);
        }
      }
    }
  }

  [[nodiscard]] bool in_bounds(const Cell& c) const noexcept {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < dims_.width && c.y < dims_.height &&
           c.z < dims_.depth && (kDim == 3 || c.z == 0);
  }

  /// Storage index of an in-bounds cell (precondition checked).
  [[nodiscard]] std::uint32_t index(const Cell& c) const noexcept {
    AUVPLAN_ASSERT(in_bounds(c));
    const std::int32_t z = kDim == 2 ? 0 : c.z + 1;
    return static_cast<std::uint32_t>((c.x + 1) + (c.y + 1) * pw_ + z * plane_);
  }

  /// Inverse of index(). Divisions by the row and plane sizes are done with
  /// a double reciprocal and one correction step (exact for every 32-bit
  /// index, several times cheaper than an integer divide on the hot path).
  [[nodiscard]] Cell cell(std::uint32_t i) const noexcept {
    const auto si = static_cast<std::int32_t>(i);
    Cell c;
    if (kDim == 2) {
      const std::int32_t row = div(si, pw_, inv_pw_);
      c.y = row - 1;
      c.x = si - row * pw_ - 1;
      c.z = 0;
    } else {
      const std::int32_t z = div(si, plane_, inv_plane_);
      const std::int32_t rem = si - z * plane_;
      const std::int32_t row = div(rem, pw_, inv_pw_);
      c.z = z - 1;
      c.y = row - 1;
      c.x = rem - row * pw_ - 1;
    }
    return c;
  }

  /// kOutside for out-of-range input (nothing is touched).
  [[nodiscard]] Occupancy at(const Cell& c) const noexcept {
    if (!in_bounds(c)) return Occupancy::kOutside;
    return blocked(index(c)) ? Occupancy::kBlocked : Occupancy::kFree;
  }

  /// kOutOfRange (and no change) for a cell outside the grid. O(1).
  [[nodiscard]] Status set_blocked(const Cell& c, bool blocked) noexcept {
    if (!in_bounds(c)) return Status::kOutOfRange;
    set_bit(index(c), blocked);
    return Status::kOk;
  }

  /// Hot path: storage index in [0, storage_cells()).
  [[nodiscard]] bool blocked(std::uint32_t i) const noexcept {
    return ((bits_[i >> 3U] >> (i & 7U)) & 1U) != 0U;
  }

  /// Whether any of the storage cells [first, first + count) is blocked
  /// (border cells count as blocked); first + count <= storage_cells().
  /// O(count / 8 + 2) byte reads.
  [[nodiscard]] bool any_blocked(std::uint32_t first, std::uint32_t count) const noexcept {
    if (count == 0U) return false;
    const std::uint32_t last = first + count - 1U;
    std::uint32_t b = first >> 3U;
    const std::uint32_t end = last >> 3U;
    const auto lo_mask = static_cast<std::uint8_t>(0xFFU << (first & 7U));
    const auto hi_mask = static_cast<std::uint8_t>(0xFFU >> (7U - (last & 7U)));
    if (b == end) return (bits_[b] & lo_mask & hi_mask) != 0U;
    if ((bits_[b] & lo_mask) != 0U) return true;
    for (++b; b < end; ++b) {
      if (bits_[b] != 0U) return true;
    }
    return (bits_[end] & hi_mask) != 0U;
  }

  /// Occupancy of the 3x3 (x3) block around storage cell i as one word: bit
  /// neighbourhood_bit(dx, dy, dz) is the cell at that offset. i must not be
  /// a border cell. Three (2D) or nine (3D) two-byte reads.
  [[nodiscard]] std::uint32_t neighbourhood(std::uint32_t i) const noexcept {
    if (kDim == 2) {
      const auto pw = static_cast<std::uint32_t>(pw_);
      return row3(i - pw - 1U) | row3(i - 1U) << 3U | row3(i + pw - 1U) << 6U;
    }
    std::uint32_t nb = 0;
    const auto pw = static_cast<std::uint32_t>(pw_);
    const auto plane = static_cast<std::uint32_t>(plane_);
    unsigned shift = 0;
    for (std::uint32_t z = 0; z < 3U; ++z) {
      for (std::uint32_t y = 0; y < 3U; ++y) {
        nb |= row3(i + z * plane + y * pw - plane - pw - 1U) << shift;
        shift += 3U;
      }
    }
    return nb;
  }

  /// Bit d set for every move d allowed from a free cell whose
  /// neighbourhood() is `nb`: one table read in 2D, 26 branch-free tests in
  /// 3D, so the neighbour loops branch once per allowed move, not per move
  /// (random maps made the per-move test a coin toss for the predictor).
  [[nodiscard]] std::uint32_t allowed_moves(std::uint32_t nb) const noexcept {
    if (kDim == 2) return allowed2_[nb & 511U];
    return allowed_by_masks(nb);
  }

  /// Bits of neighbourhood() that must be free for move d (the unit box
  /// without its source; only the destination with corner cutting).
  [[nodiscard]] std::uint32_t box_mask(int d) const noexcept { return box_mask_[d]; }

  static constexpr int neighbourhood_bit(int dx, int dy, int dz) noexcept {
    return kDim == 2 ? (dy + 1) * 3 + (dx + 1) : (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1);
  }

  /// Whether the move d from free cell `from` is allowed: the destination is
  /// free and, without corner cutting, so is every cell of its unit box.
  [[nodiscard]] bool move_allowed(std::uint32_t from, int d) const noexcept {
    if (corner_cutting_) return !blocked(add(from, offset_[d]));
    const int n = box_count_[d];
    for (int k = 0; k < n; ++k) {
      if (blocked(add(from, box_[d][k]))) return false;
    }
    return true;
  }

  [[nodiscard]] std::uint32_t neighbour(std::uint32_t i, int d) const noexcept {
    return add(i, offset_[d]);
  }
  [[nodiscard]] std::int32_t offset(int d) const noexcept { return offset_[d]; }
  [[nodiscard]] std::uint32_t storage_cells() const noexcept { return cells_; }
  [[nodiscard]] const Dims& dims() const noexcept { return dims_; }
  [[nodiscard]] std::uint64_t cell_count() const noexcept {
    return static_cast<std::uint64_t>(dims_.width) * static_cast<std::uint64_t>(dims_.height) *
           static_cast<std::uint64_t>(dims_.depth);
  }
  [[nodiscard]] bool corner_cutting() const noexcept { return corner_cutting_; }

  /// Shortest empty-grid distance between two storage cells, in cells.
  [[nodiscard]] double distance(std::uint32_t a, std::uint32_t b) const noexcept {
    const Cell ca = cell(a);
    const Cell cb = cell(b);
    return grid_distance(ca.x - cb.x, ca.y - cb.y, ca.z - cb.z);
  }

 private:
  std::uint32_t allowed_by_masks(std::uint32_t nb) const noexcept {
    std::uint32_t m = 0;
    for (int d = 0; d < kMoves; ++d)
      m |= static_cast<std::uint32_t>((nb & box_mask_[d]) == 0U) << static_cast<unsigned>(d);
    return m;
  }

  static std::int32_t div(std::int32_t n, std::int32_t d, double inv) noexcept {
    auto q = static_cast<std::int32_t>(static_cast<double>(n) * inv);
    if (q * d > n) {
      --q;
    } else if ((q + 1) * d <= n) {
      ++q;
    }
    return q;
  }
  static std::uint32_t add(std::uint32_t i, std::int32_t off) noexcept {
    return static_cast<std::uint32_t>(static_cast<std::int64_t>(i) + off);
  }
  // bits j, j+1, j+2 (they span at most two bytes)
  std::uint32_t row3(std::uint32_t j) const noexcept {
    const std::uint32_t b = j >> 3U;
    const std::uint32_t v =
        static_cast<std::uint32_t>(bits_[b]) | static_cast<std::uint32_t>(bits_[b + 1U]) << 8U;
    return (v >> (j & 7U)) & 7U;
  }
  void set_bit(std::uint32_t i, bool v) noexcept {
    const auto mask = static_cast<std::uint8_t>(1U << (i & 7U));
    if (v) {
      bits_[i >> 3U] = static_cast<std::uint8_t>(bits_[i >> 3U] | mask);
    } else {
      bits_[i >> 3U] = static_cast<std::uint8_t>(bits_[i >> 3U] & ~mask);
    }
  }

  Dims dims_{};
  std::int32_t pw_ = 0;
  std::int32_t ph_ = 0;
  std::int32_t plane_ = 0;
  double inv_pw_ = 0.0;
  double inv_plane_ = 0.0;
  std::uint32_t cells_ = 0;
  std::uint32_t bytes_ = 0;
  std::uint8_t* bits_ = nullptr;
  bool corner_cutting_ = false;
  std::int32_t offset_[kMoves] = {};
  std::int32_t box_[kMoves][kMaxBox] = {};
  std::uint8_t box_count_[kMoves] = {};
  std::uint32_t box_mask_[kMoves] = {};
  std::uint8_t allowed2_[kDim == 2 ? 512 : 1] = {};  ///< allowed_moves() in 2D
};

}  // namespace auvplan
