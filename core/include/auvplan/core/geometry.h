// Cells, grid dimensions and the 8 / 26 neighbour moves.
#pragma once

#include <cstdint>

namespace auvplan {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;
constexpr double kInfinity = __builtin_huge_val();

/// A grid cell in user coordinates (z = 0 in 2D).
struct Cell {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;
  friend constexpr bool operator==(const Cell& a, const Cell& b) noexcept {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend constexpr bool operator!=(const Cell& a, const Cell& b) noexcept { return !(a == b); }
};

/// Grid size in cells (depth = 1 in 2D).
struct Dims {
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::int32_t depth = 1;
};

/// One neighbour move (Moves<kDim>::Move).
struct GridMove {
  std::int32_t dx, dy, dz;
  std::uint8_t axes;  ///< number of non-zero components: 1, 2 or 3
  double length;      ///< 1, sqrt 2 or sqrt 3 cells
};

namespace geometry_detail {

template <int kDim>
struct MoveTable {
  GridMove m[kDim == 2 ? 8 : 26];
};

template <int kDim>
constexpr MoveTable<kDim> make_move_table() noexcept {
  MoveTable<kDim> t{};
  int n = 0;
  const int zlo = kDim == 2 ? 0 : -1;
  const int zhi = kDim == 2 ? 0 : 1;
  for (int dz = zlo; dz <= zhi; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int axes = (dx != 0) + (dy != 0) + (dz != 0);
        const double len = axes == 1 ? 1.0 : (axes == 2 ? kSqrt2 : kSqrt3);
        t.m[n] = GridMove{dx, dy, dz, static_cast<std::uint8_t>(axes), len};
        ++n;
      }
    }
  }
  return t;
}

// Computed once at compile time: move(d) is a table read, also in builds
// whose instrumentation keeps the compiler from folding a per-call rebuild
// (coverage, sanitizers, the fuzzers).
template <int kDim>
inline constexpr MoveTable<kDim> kMoveTable = make_move_table<kDim>();

}  // namespace geometry_detail

/// The neighbour moves of a `kDim`-dimensional grid, in a fixed order where
/// move d and move kCount-1-d are opposite.
template <int kDim>
struct Moves {
  static_assert(kDim == 2 || kDim == 3, "2D or 3D grids only");
  static constexpr int kCount = kDim == 2 ? 8 : 26;

  using Move = GridMove;

  /// O(1).
  static constexpr Move move(int d) noexcept { return geometry_detail::kMoveTable<kDim>.m[d]; }
  /// The move with these components (each -1, 0 or 1, not all 0), or -1.
  static constexpr int index_of(int dx, int dy, int dz) noexcept {
    if (dx < -1 || dx > 1 || dy < -1 || dy > 1 || dz < -1 || dz > 1) return -1;
    if (kDim == 2 && dz != 0) return -1;
    if (dx == 0 && dy == 0 && dz == 0) return -1;
    const int lex = kDim == 2 ? (dy + 1) * 3 + (dx + 1) : (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1);
    const int centre = kDim == 2 ? 4 : 13;
    return lex > centre ? lex - 1 : lex;
  }
  static constexpr int opposite(int d) noexcept { return kCount - 1 - d; }
};

/// Shortest 8/26-connected distance in an empty grid (octile distance and
/// its 3D analogue). A metric, so it is a consistent heuristic for any edge
/// cost that is at least the move length.
constexpr double grid_distance(std::int32_t dx, std::int32_t dy, std::int32_t dz) noexcept {
  std::int32_t a = dx < 0 ? -dx : dx;
  std::int32_t b = dy < 0 ? -dy : dy;
  std::int32_t c = dz < 0 ? -dz : dz;
  // sort so that a >= b >= c
  if (a < b) {
    const std::int32_t t = a;
    a = b;
    b = t;
  }
  if (b < c) {
    const std::int32_t t = b;
    b = c;
    c = t;
  }
  if (a < b) {
    const std::int32_t t = a;
    a = b;
    b = t;
  }
  return kSqrt3 * c + kSqrt2 * (b - c) + static_cast<double>(a - b);
}

}  // namespace auvplan
