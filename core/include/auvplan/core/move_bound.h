// A consistent heuristic from a lower bound of each move's cost
// (docs/design.md, "Heuristic").
//
// If every edge along move m costs at least f[m] (its "floor"), any path
// whose moves add up to the displacement D costs at least
//   H(D) = min sum_m f[m] x_m  subject to  sum_m x_m v_m = D, x_m >= 0,
// the cheapest way to make D from the moves in free space, with fractional
// move counts allowed (a linear program; v_m is move m's vector). By duality
// H(D) = max y.D over the polytope P = {y : y.v_m <= f[m] for every m}, so
// H is the largest of the linear functions y.D over P's vertices y. Each one
// is a heuristic on its own: y.(s'' - s) = y.v_m + y.(s'' - s') <= f[m] +
// y.(s'' - s') for the move s -> s' (consistent), and it is additive along a
// path (the triangle inequality D* Lite's k_m needs). So is the maximum over
// any subset of P, with 0 (y = 0 is in P: floors are positive): admissible
// and consistent whatever subset is kept.
//
// Which vertices are kept: for each orthant (sign pattern of D), those
// that give the maximum at the sample directions D with components 0 to
// kSampleMax of that orthant's signs, at most kMaxPlanes. At the sampled
// directions the bound is exact; between them it is the max over the kept
// vertices (still a lower bound). Evaluating it is one dot product per
// kept vertex of D's orthant.
//
// Built in slices (build()), so that a new current never costs more than
// a step's budget: C(kMoves, kDim) candidate vertices (28 in 2D, 2600 in
// 3D), each a kDim x kDim solve and kMoves checks, then the samples. No heap,
// no exceptions; the object holds everything (2.2 KiB in 2D, 5.8 KiB in 3D).
#pragma once

#include <cstdint>

#include "auvplan/core/geometry.h"

namespace auvplan {

template <int kDim>
class MoveBound {
 public:
  using M = Moves<kDim>;
  static constexpr int kMoves = M::kCount;
  static constexpr int kOrthants = kDim == 2 ? 4 : 8;
  static constexpr int kMaxPlanes = 16;  ///< kept vertices per orthant
  /// P has at most 2 kMoves - 4 vertices, plus the 8 / 48 seeds (seed())
  static constexpr int kMaxVertices = kDim == 2 ? 24 : 104;
  static constexpr int kSampleMax = 4;  ///< sample components 0..4
  static constexpr int kSide = kSampleMax + 1;
  static constexpr int kSamplesPerOrthant = kDim == 2 ? kSide * kSide : kSide * kSide * kSide;
  static constexpr std::uint32_t kBases = kDim == 2 ? 28U : 2600U;  ///< C(kMoves, kDim)
  static constexpr std::uint32_t kSamples = kOrthants * kSamplesPerOrthant;
  /// Work units of a whole build: one unit per kBasesPerUnit candidate
  /// vertices and per kSamplesPerUnit samples (each about one expansion's
  /// instructions or less; measured in docs/performance.md).
  static constexpr std::uint32_t kBasesPerUnit = 3;
  static constexpr std::uint32_t kSamplesPerUnit = 1;
  static constexpr int kSeedUnits = kDim == 2 ? 2 : 6;  ///< one per permutation (below)
  static constexpr std::uint32_t kBuildUnits = kSeedUnits +
                                               (kBases + kBasesPerUnit - 1) / kBasesPerUnit +
                                               (kSamples + kSamplesPerUnit - 1) / kSamplesPerUnit;

  /// Starts a build for these floors (kInfinity: the move never exists),
  /// given a scale f with floors[m] >= f x length(m) for every move: the
  /// dual vertices of f x the free-space distance join the candidates (the
  /// build's first unit), so that directions P is unbounded in (no path in
  /// free space) keep that bound. The bound reads 0 everywhere until
  /// build() has finished. O(kMoves).
  void begin(const double floors[kMoves], double scale) noexcept {
    for (int m = 0; m < kMoves; ++m) floor_[m] = floors[m];
    scale_ = scale;
    seed_ = 0;
    vertices_ = 0;
    for (int o = 0; o < kOrthants; ++o) planes_[o].n = 0;
    basis_ = 0;
    ia_ = 0;
    ib_ = 1;
    ic_ = 2;
    sample_ = 0;
    building_ = true;
    ready_ = false;
  }

  [[nodiscard]] bool building() const noexcept { return building_; }
  [[nodiscard]] bool ready() const noexcept { return ready_; }

  /// At most `max_units` units of the build (kBuildUnits in all); returns
  /// the units used. O(max_units x kMoves x kDim).
  std::uint32_t build(std::uint32_t max_units) noexcept {
    std::uint32_t used = 0;
    while (building_ && used < max_units) {
      if (seed_ < kSeedUnits) {
        seed(seed_++);
      } else if (basis_ < kBases) {
        for (std::uint32_t i = 0; i < kBasesPerUnit && basis_ < kBases; ++i) next_basis();
      } else if (sample_ < kSamples) {
        for (std::uint32_t i = 0; i < kSamplesPerUnit && sample_ < kSamples; ++i) next_sample();
      }
      ++used;
      if (seed_ == kSeedUnits && basis_ == kBases && sample_ == kSamples) {
        building_ = false;
        ready_ = true;
      }
    }
    return used;
  }

  /// Whether the finished bound is still a lower bound under `floors`: no
  /// move's floor below the one it was built for. O(kMoves).
  [[nodiscard]] bool admits(const double floors[kMoves]) const noexcept {
    if (!ready_) return false;
    for (int m = 0; m < kMoves; ++m) {
      if (!(floors[m] >= floor_[m])) return false;
    }
    return true;
  }

  /// The bound for displacement (dx, dy, dz) (dz = 0 in 2D): >= 0, 0 before
  /// the build has finished. O(kMaxPlanes). Out of line: inlined into the
  /// search's key computation it made GCC stop inlining that (+15 %
  /// instructions on the Moving AI maze, docs/performance.md).
  [[gnu::noinline]] [[nodiscard]] double operator()(std::int32_t dx, std::int32_t dy,
                                                    std::int32_t dz) const noexcept {
    const int o = static_cast<int>(dx < 0) | (static_cast<int>(dy < 0) << 1) |
                  (kDim == 3 ? (static_cast<int>(dz < 0) << 2) : 0);
    const Planes& p = planes_[o];
    const double x = dx;
    const double y = dy;
    const double z = dz;
    double best = 0.0;
    for (int i = 0; i < p.n; ++i) {
      double v = p.x[i] * x + p.y[i] * y;
      if constexpr (kDim == 3) v += p.z[i] * z;
      best = v > best ? v : best;
    }
    return best;
  }

  /// Vertices found and kept per orthant (for tests and docs).
  [[nodiscard]] int vertices() const noexcept { return vertices_; }
  [[nodiscard]] int planes(int orthant) const noexcept { return planes_[orthant].n; }

 private:
  struct Planes {
    double x[kMaxPlanes];
    double y[kMaxPlanes];
    double z[kMaxPlanes];
    int n;
  };

  // grid_distance in sorted |components| a >= b >= c is a + (sqrt 2 - 1) b
  // + (sqrt 3 - sqrt 2) c: its dual vertices are the signed permutations of
  // (1, sqrt 2 - 1, sqrt 3 - sqrt 2), here times the scale. One unit per
  // permutation: its 4 / 8 sign patterns, each checked against every move.
  void seed(int q) noexcept {
    const double w[3] = {scale_, scale_ * (kSqrt2 - 1.0), scale_ * (kSqrt3 - kSqrt2)};
    static constexpr int kPerm3[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                         {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    static constexpr int kPerm2[2][3] = {{0, 1, 2}, {1, 0, 2}};
    const int* perm = kDim == 2 ? kPerm2[q] : kPerm3[q];
    for (int sg = 0; sg < (1 << kDim); ++sg) {
      double y[3] = {0.0, 0.0, 0.0};
      for (int c = 0; c < kDim; ++c) y[c] = (((sg >> c) & 1) != 0 ? -1.0 : 1.0) * w[perm[c]];
      add_vertex(y);
    }
  }

  static double comp(int m, int axis) noexcept {
    const auto mv = M::move(m);
    return axis == 0 ? mv.dx : (axis == 1 ? mv.dy : mv.dz);
  }

  // Tests the candidate vertex where the constraints of the current basis
  // (moves ia_, ib_[, ic_]) are tight, then advances the basis.
  void next_basis() noexcept {
    try_basis();
    ++basis_;
    if constexpr (kDim == 2) {
      if (++ib_ == kMoves) {
        ++ia_;
        ib_ = ia_ + 1;
      }
    } else {
      if (++ic_ == kMoves) {
        if (++ib_ == kMoves - 1) {
          ++ia_;
          ib_ = ia_ + 1;
        }
        ic_ = ib_ + 1;
      }
    }
  }

  void try_basis() noexcept {
    double y[3] = {0.0, 0.0, 0.0};
    if constexpr (kDim == 2) {
      const double fa = floor_[ia_];
      const double fb = floor_[ib_];
      if (!(fa < kInfinity) || !(fb < kInfinity)) return;
      const double a0 = comp(ia_, 0), a1 = comp(ia_, 1);
      const double b0 = comp(ib_, 0), b1 = comp(ib_, 1);
      const double det = a0 * b1 - a1 * b0;  // integer: exactly 0 or not
      if (det == 0.0) return;
      y[0] = (fa * b1 - a1 * fb) / det;
      y[1] = (a0 * fb - fa * b0) / det;
    } else {
      const int idx[3] = {ia_, ib_, ic_};
      double a[3][3];
      double f[3];
      for (int r = 0; r < 3; ++r) {
        f[r] = floor_[idx[r]];
        if (!(f[r] < kInfinity)) return;
        for (int c = 0; c < 3; ++c) a[r][c] = comp(idx[r], c);
      }
      const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
      if (det == 0.0) return;
      for (int c = 0; c < 3; ++c) {  // Cramer: column c replaced by f
        double b[3][3];
        for (int r = 0; r < 3; ++r) {
          for (int k = 0; k < 3; ++k) b[r][k] = k == c ? f[r] : a[r][k];
        }
        y[c] = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) -
                b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) +
                b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0])) /
               det;
      }
    }
    add_vertex(y);
  }

  // Keeps y if it is in P (relative 1e-12 for the solve's rounding), shrunk
  // by 1e-11 so that it lies strictly inside, and new.
  void add_vertex(double* y) noexcept {
    for (int m = 0; m < kMoves; ++m) {
      if (!(floor_[m] < kInfinity)) continue;
      double dot = 0.0;
      for (int c = 0; c < kDim; ++c) dot += y[c] * comp(m, c);
      if (dot > floor_[m] * (1.0 + 1e-12)) return;
    }
    for (int c = 0; c < 3; ++c) y[c] *= 1.0 - 1e-11;
    for (int v = 0; v < vertices_; ++v) {
      double gap = 0.0;
      for (int c = 0; c < kDim; ++c) {
        const double d = vx_[v][c] - y[c];
        gap += d < 0.0 ? -d : d;
      }
      if (gap < 1e-9) return;  // the same vertex from another basis
    }
    if (vertices_ == kMaxVertices) return;  // cannot happen (see kMaxVertices)
    for (int c = 0; c < 3; ++c) vx_[vertices_][c] = y[c];
    ++vertices_;
  }

  // Keeps the vertex that is largest at the next sample direction.
  void next_sample() noexcept {
    const int o = static_cast<int>(sample_ / kSamplesPerOrthant);
    int s = static_cast<int>(sample_ % kSamplesPerOrthant);
    ++sample_;
    double d[3] = {0.0, 0.0, 0.0};
    for (int c = 0; c < kDim; ++c) {
      const double sign = ((o >> c) & 1) != 0 ? -1.0 : 1.0;
      d[c] = sign * static_cast<double>(s % kSide);
      s /= kSide;
    }
    int best = -1;
    double best_v = 0.0;
    for (int v = 0; v < vertices_; ++v) {
      double val = 0.0;
      for (int c = 0; c < kDim; ++c) val += vx_[v][c] * d[c];
      if (val > best_v) {
        best_v = val;
        best = v;
      }
    }
    if (best < 0) return;
    Planes& p = planes_[o];
    for (int i = 0; i < p.n; ++i) {
      if (p.x[i] == vx_[best][0] && p.y[i] == vx_[best][1] && p.z[i] == vx_[best][2]) return;
    }
    if (p.n == kMaxPlanes) return;  // still a lower bound without it
    p.x[p.n] = vx_[best][0];
    p.y[p.n] = vx_[best][1];
    p.z[p.n] = vx_[best][2];
    ++p.n;
  }

  double floor_[kMoves] = {};
  double scale_ = 1.0;
  int seed_ = 0;
  double vx_[kMaxVertices][3] = {};
  int vertices_ = 0;
  Planes planes_[kOrthants] = {};
  std::uint32_t basis_ = 0;
  int ia_ = 0;
  int ib_ = 1;
  int ic_ = 2;
  std::uint32_t sample_ = 0;
  bool building_ = false;
  bool ready_ = false;
};

}  // namespace auvplan
