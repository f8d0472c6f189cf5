// The bench's limit baseline: a from-scratch A* on an 8-connected (2D) or
// 26-connected (3D) grid with move lengths 1, sqrt 2, sqrt 3 (the plain
// cost), written for speed alone and sharing no code with core. A first
// plan costs about what a from-scratch search costs, so this is the floor
// auvplan's first plan is measured against (docs/performance.md).
//
// - Flat arrays over a grid padded by one blocked cell on every side (no
//   bounds checks): one free byte, one g double per cell, closed bits.
// - The allowed moves of a cell from its 3x3(x3) neighbourhood as a bit
//   mask, against a per-move mask of the cells the move needs free (the
//   destination and, without corner cutting, the rest of its unit box).
// - A monotone bucket queue of cell indices: f is consistent, so it never
//   falls below the f of the last pop (up to rounding: clamped). Buckets of
//   width 1/kBucketsPerCell on a ring (one move raises f by at most
//   2 sqrt 3 < 4 cells). A bucket is a stack: no order inside it, and the
//   newest first, which on a plateau of tied f is the deepest node. As a
//   bucket is not sorted, a closed cell can still improve: it is reopened.
//   The search stops once the goal is closed and no cell of its bucket has
//   f below the goal's cost, which makes the cost exact (up to rounding):
//   a cell on an optimal path with its optimal g and f <= cost stays open
//   until then. Stale entries (closed cells) are skipped on pop.
// Host tool code (header-only): allocates in init() and grows its vectors.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <auvplan/core/geometry.h>

namespace auvplan::bench {

class LimitAStar {
 public:
  /// `blocked`: one byte per cell, x fastest, then y, then z; non-zero is
  /// blocked. `dim` 2 or 3 (depth 1 in 2D). O(cells).
  void init(int dim, const Dims& dims, bool corner_cutting,
            const std::vector<std::uint8_t>& blocked);

  /// Shortest path cost from `start` to `goal` (kInfinity: none, or either
  /// is blocked or outside). Clears its state first, so each call is a
  /// whole from-scratch search: O(cells + expansions * degree * log b), b
  /// the largest bucket.
  double plan(const Cell& start, const Cell& goal);

  /// Nodes closed by the last plan().
  [[nodiscard]] std::uint64_t expansions() const { return expansions_; }

 private:
  static constexpr int kRing = 256;  // > 2 sqrt 3 * kBucketsPerCell
  static constexpr double kBucketsPerCell = 16.0;

  [[nodiscard]] std::uint32_t index(const Cell& c) const;
  [[nodiscard]] double heuristic(std::int32_t x, std::int32_t y, std::int32_t z) const;
  [[nodiscard]] std::uint32_t allowed(std::uint32_t at) const;
  void push(double f, std::uint32_t at);
  bool pop(std::uint32_t& at);
  void expand(std::uint32_t u, double gu, std::int32_t x, std::int32_t y, std::int32_t z);

  int dim_ = 2;
  int moves_ = 8;
  Dims dims_{};
  std::int32_t pw_ = 0;     // padded width
  std::int32_t plane_ = 0;  // padded width * padded height
  std::vector<std::uint8_t> free_;
  std::vector<double> g_;
  std::vector<std::uint64_t> closed_;
  std::int32_t nb_offset_[26] = {};    // neighbour cell k of the 3x3(x3) block
  std::int32_t move_offset_[26] = {};  // move d
  std::int32_t move_dx_[26] = {};
  std::int32_t move_dy_[26] = {};
  std::int32_t move_dz_[26] = {};
  double move_length_[26] = {};
  std::uint32_t need_[26] = {};       // neighbourhood bits move d needs free
  std::vector<std::uint8_t> table2_;  // 2D: allowed moves for each 8-bit neighbourhood
  Cell goal_{};

  std::vector<std::uint32_t> ring_[kRing];  // bucket b at b % kRing
  std::int64_t bucket_ = 0;                 // the current bucket's number
  std::uint64_t queued_ = 0;                // entries in all buckets
  std::uint64_t expansions_ = 0;
};

namespace limit_detail {

constexpr double kRoot2 = 1.41421356237309504880;
constexpr double kRoot3 = 1.73205080756887729353;

}  // namespace limit_detail

inline void LimitAStar::init(int dim, const Dims& dims, bool corner_cutting,
                             const std::vector<std::uint8_t>& blocked) {
  dim_ = dim;
  moves_ = dim == 2 ? 8 : 26;
  dims_ = dims;
  if (dim == 2) dims_.depth = 1;
  pw_ = dims_.width + 2;
  const std::int32_t ph = dims_.height + 2;
  const std::int32_t pd = dim == 2 ? 1 : dims_.depth + 2;
  plane_ = pw_ * ph;
  const auto cells = static_cast<std::size_t>(plane_) * static_cast<std::size_t>(pd);
  free_.assign(cells, 0U);
  const std::int32_t z0 = dim == 2 ? 0 : 1;
  for (std::int32_t z = 0; z < dims_.depth; ++z) {
    for (std::int32_t y = 0; y < dims_.height; ++y) {
      for (std::int32_t x = 0; x < dims_.width; ++x) {
        const std::size_t in =
            (static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_.height) +
             static_cast<std::size_t>(y)) *
                static_cast<std::size_t>(dims_.width) +
            static_cast<std::size_t>(x);
        const std::size_t at = static_cast<std::size_t>(z + z0) * static_cast<std::size_t>(plane_) +
                               static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(pw_) +
                               static_cast<std::size_t>(x + 1);
        free_[at] = blocked[in] == 0U ? 1U : 0U;
      }
    }
  }
  g_.assign(cells, kInfinity);
  closed_.assign(cells / 64U + 1U, 0U);

  // neighbour k = move k: lexicographic (dz, dy, dx), the centre left out
  int k = 0;
  const int zr = dim == 2 ? 0 : 1;
  for (int dz = -zr; dz <= zr; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        nb_offset_[k] = dx + dy * pw_ + dz * plane_;
        move_offset_[k] = nb_offset_[k];
        move_dx_[k] = dx;
        move_dy_[k] = dy;
        move_dz_[k] = dz;
        const int axes = (dx != 0) + (dy != 0) + (dz != 0);
        move_length_[k] =
            axes == 1 ? 1.0 : (axes == 2 ? limit_detail::kRoot2 : limit_detail::kRoot3);
        ++k;
      }
    }
  }
  auto neighbour_bit = [&](int dx, int dy, int dz) {
    for (int j = 0; j < moves_; ++j) {
      if (move_dx_[j] == dx && move_dy_[j] == dy && move_dz_[j] == dz) return 1U << j;
    }
    return 0U;
  };
  for (int d = 0; d < moves_; ++d) {
    std::uint32_t need = 1U << d;
    if (!corner_cutting) {  // every other cell of the unit box
      for (int bz = 0; bz <= (move_dz_[d] != 0 ? 1 : 0); ++bz) {
        for (int by = 0; by <= (move_dy_[d] != 0 ? 1 : 0); ++by) {
          for (int bx = 0; bx <= (move_dx_[d] != 0 ? 1 : 0); ++bx) {
            need |= neighbour_bit(bx * move_dx_[d], by * move_dy_[d], bz * move_dz_[d]);
          }
        }
      }
    }
    need_[d] = need;
  }
  if (dim == 2) {
    table2_.assign(256, 0U);
    for (std::uint32_t nb = 0; nb < 256U; ++nb) {
      std::uint32_t m = 0;
      for (int d = 0; d < 8; ++d) {
        if ((nb & need_[d]) == need_[d]) m |= 1U << d;
      }
      table2_[nb] = static_cast<std::uint8_t>(m);
    }
  }
  for (auto& r : ring_) r.reserve(1024);
}

inline std::uint32_t LimitAStar::index(const Cell& c) const {
  const std::int32_t z = dim_ == 2 ? 0 : c.z + 1;
  return static_cast<std::uint32_t>(z * plane_ + (c.y + 1) * pw_ + c.x + 1);
}

inline double LimitAStar::heuristic(std::int32_t x, std::int32_t y, std::int32_t z) const {
  // padded coordinates against the goal's padded coordinates
  std::int32_t a = std::abs(x - (goal_.x + 1));
  std::int32_t b = std::abs(y - (goal_.y + 1));
  std::int32_t c = dim_ == 2 ? 0 : std::abs(z - (goal_.z + 1));
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  return limit_detail::kRoot3 * c + limit_detail::kRoot2 * (b - c) + (a - b);
}

inline std::uint32_t LimitAStar::allowed(std::uint32_t at) const {
  std::uint32_t nb = 0;
  for (int k = 0; k < moves_; ++k) {
    nb |= static_cast<std::uint32_t>(free_[at + static_cast<std::uint32_t>(nb_offset_[k])]) << k;
  }
  if (dim_ == 2) return table2_[nb];
  std::uint32_t m = 0;
  for (int d = 0; d < moves_; ++d) {
    m |= static_cast<std::uint32_t>((nb & need_[d]) == need_[d]) << d;
  }
  return m;
}

inline void LimitAStar::push(double f, std::uint32_t at) {
  auto b = static_cast<std::int64_t>(f * kBucketsPerCell);
  if (b < bucket_) b = bucket_;  // rounding: f a few ulps below the last pop's
  if (b - bucket_ >= kRing) {    // one move raises f by < 4 cells: cannot happen
    std::fprintf(stderr, "limit A*: f %g beyond the bucket ring\n", f);
    std::abort();
  }
  ring_[static_cast<std::size_t>(b % kRing)].push_back(at);
  ++queued_;
}

inline bool LimitAStar::pop(std::uint32_t& at) {
  std::vector<std::uint32_t>* cur = &ring_[static_cast<std::size_t>(bucket_ % kRing)];
  while (cur->empty()) {  // at most kRing empty buckets in a row while queued_ > 0
    if (queued_ == 0U) return false;
    ++bucket_;
    cur = &ring_[static_cast<std::size_t>(bucket_ % kRing)];
  }
  at = cur->back();
  cur->pop_back();
  --queued_;
  return true;
}

inline void LimitAStar::expand(std::uint32_t u, double gu, std::int32_t x, std::int32_t y,
                               std::int32_t z) {
  std::uint32_t moves = allowed(u);
  while (moves != 0U) {
    const int d = __builtin_ctz(moves);
    moves &= moves - 1U;
    const std::uint32_t v = u + static_cast<std::uint32_t>(move_offset_[d]);
    const double ng = gu + move_length_[d];
    if (!(ng < g_[v])) continue;
    g_[v] = ng;
    closed_[v / 64U] &= ~(1ULL << (v % 64U));  // reopened if it was closed
    push(ng + heuristic(x + move_dx_[d], y + move_dy_[d], z + move_dz_[d]), v);
  }
}

inline double LimitAStar::plan(const Cell& start, const Cell& goal) {
  std::fill(g_.begin(), g_.end(), kInfinity);
  std::fill(closed_.begin(), closed_.end(), 0U);
  for (auto& r : ring_) r.clear();
  queued_ = 0;
  expansions_ = 0;
  auto inside = [&](const Cell& c) {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < dims_.width && c.y < dims_.height &&
           c.z < dims_.depth;
  };
  if (!inside(start) || !inside(goal)) return kInfinity;
  goal_ = goal;
  const std::uint32_t s = index(start);
  const std::uint32_t t = index(goal);
  if (free_[s] == 0U || free_[t] == 0U) return kInfinity;
  const std::int32_t z0 = dim_ == 2 ? 0 : 1;
  const double h0 = heuristic(start.x + 1, start.y + 1, start.z + z0);
  bucket_ = static_cast<std::int64_t>(h0 * kBucketsPerCell);
  g_[s] = 0.0;
  push(h0, s);
  std::int64_t last_bucket = -1;  // the goal's bucket, once it is closed
  std::uint32_t u = 0;
  // each round closes a cell or drops an entry; a cell reopens only on a
  // strictly smaller g, so the rounds are finite (in practice ~1.01 per cell)
  while (pop(u)) {
    if (last_bucket >= 0 && bucket_ > last_bucket) break;
    std::uint64_t& word = closed_[u / 64U];
    const std::uint64_t bit = 1ULL << (u % 64U);
    if ((word & bit) != 0U) continue;  // a stale entry
    word |= bit;
    const auto z = static_cast<std::int32_t>(u / static_cast<std::uint32_t>(plane_));
    const auto rest = static_cast<std::int32_t>(u % static_cast<std::uint32_t>(plane_));
    const std::int32_t y = rest / pw_;
    const std::int32_t x = rest % pw_;
    if (u == t) {
      last_bucket = bucket_;
      continue;
    }
    const double gu = g_[u];
    if (last_bucket >= 0 && !(gu + heuristic(x, y, z) < g_[t])) continue;
    ++expansions_;
    expand(u, gu, x, y, z);
  }
  return g_[t];
}

}  // namespace auvplan::bench
