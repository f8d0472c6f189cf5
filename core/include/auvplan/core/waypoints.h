// Flyable waypoints (docs/scenarios.md, "Waypoints"): a cell path reduced to the cells
// where the vehicle must change direction, by line-of-sight pruning. A
// straight segment between two kept cells is accepted only when every cell
// it crosses is free and outside r_min, and (unless corner cutting) every
// cell it only touches at an edge or a corner is free too - the segment
// version of the grid's move rule, decided exactly in integer arithmetic.
//
// "Flown" metrics describe the vehicle flying the straight segments: L is
// the Euclidean length, turn the angles between segments, and the cost
// terms are integrated along the segment cell by cell (each piece of length
// l in cell c pays base l (energy: l V / v_g), J(c) l and a delta(c) l;
// the path's first cell pays no threat, like the grid's moves). The cell
// path flown the same way is the reference of `max_cost_increase`.
//
// No heap, no exceptions, no I/O; every buffer is the caller's.
#pragma once

#include <cmath>
#include <cstdint>

#include "auvplan/core/cost_model.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/metrics.h"
#include "auvplan/core/status.h"

namespace auvplan {

namespace waypoint_detail {

inline std::int64_t iabs(std::int64_t v) noexcept { return v < 0 ? -v : v; }

/// Walks the segment between the centres of a and b (cell units). Calls
/// piece(cell, t0, t1) for every cell whose interior the segment crosses,
/// in order (t in [0, 1] along the segment), and touch(cell) for every cell
/// it meets only at an edge or corner. Either callback returning false
/// stops the walk (walk() then returns false). Crossing times are compared
/// exactly as fractions. O(|dx| + |dy| + |dz|) cells.
template <class Piece, class Touch>
bool walk(const Cell& a, const Cell& b, Piece&& piece, Touch&& touch) noexcept {
  const std::int64_t d[3] = {std::int64_t{b.x} - a.x, std::int64_t{b.y} - a.y,
                             std::int64_t{b.z} - a.z};
  const std::int64_t n[3] = {iabs(d[0]), iabs(d[1]), iabs(d[2])};
  const std::int32_t s[3] = {d[0] < 0 ? -1 : 1, d[1] < 0 ? -1 : 1, d[2] < 0 ? -1 : 1};
  std::int64_t k[3] = {0, 0, 0};  // boundaries crossed per axis
  std::int32_t cur[3] = {a.x, a.y, a.z};
  double t_prev = 0.0;
  for (;;) {
    // next crossing of axis i at t = (2 k_i + 1) / (2 n_i); find the earliest
    int best = -1;
    for (int i = 0; i < 3; ++i) {
      if (k[i] >= n[i]) continue;
      if (best < 0 || (2 * k[i] + 1) * n[best] < (2 * k[best] + 1) * n[i]) best = i;
    }
    if (best < 0) return piece(Cell{cur[0], cur[1], cur[2]}, t_prev, 1.0);
    unsigned tied = 0;  // axes crossing at the same instant (an edge or a corner)
    for (int i = 0; i < 3; ++i) {
      if (k[i] < n[i] && (2 * k[i] + 1) * n[best] == (2 * k[best] + 1) * n[i]) tied |= 1U << i;
    }
    const double t = static_cast<double>(2 * k[best] + 1) / static_cast<double>(2 * n[best]);
    if (!piece(Cell{cur[0], cur[1], cur[2]}, t_prev, t)) return false;
    if ((tied & (tied - 1U)) != 0U) {
      // every proper, non-empty subset of the tied axes: a cell met at a point
      for (unsigned sub = (tied - 1U) & tied; sub != 0U; sub = (sub - 1U) & tied) {
        std::int32_t c[3] = {cur[0], cur[1], cur[2]};
        for (int i = 0; i < 3; ++i) {
          if ((sub & (1U << i)) != 0U) c[i] += s[i];
        }
        if (!touch(Cell{c[0], c[1], c[2]})) return false;
      }
    }
    for (int i = 0; i < 3; ++i) {
      if ((tied & (1U << i)) != 0U) {
        cur[i] += s[i];
        ++k[i];
      }
    }
    t_prev = t;
  }
}

inline double turn_angle(const Vec3& u, const Vec3& v) noexcept {
  const double cx = u.y() * v.z() - u.z() * v.y();
  const double cy = u.z() * v.x() - u.x() * v.z();
  const double cz = u.x() * v.y() - u.y() * v.x();
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), u.dot(v));
}

}  // namespace waypoint_detail

/// Whether a vehicle may fly straight from the centre of cell a to the
/// centre of cell b (both inside the grid): every cell the segment crosses
/// is free and (except a itself) outside r_min; unless the grid allows
/// corner cutting, every cell it touches at an edge or corner is free. For
/// neighbours this is the grid's own move rule (plus a passable target).
/// O(|b - a|_1) cell tests, no allocation.
template <int kDim>
[[nodiscard]] bool segment_clear(const Grid<kDim>& grid, const CostModel<kDim>& cost, const Cell& a,
                                 const Cell& b) noexcept {
  if (!grid.in_bounds(a) || !grid.in_bounds(b)) return false;
  bool first = true;
  return waypoint_detail::walk(
      a, b,
      [&](const Cell& c, double, double) {
        const std::uint32_t i = grid.index(c);  // inside: the box of a and b is
        if (grid.blocked(i)) return false;
        const bool ok = first || cost.threat(i) != kInfinity;
        first = false;
        return ok;
      },
      [&](const Cell& c) { return grid.corner_cutting() || !grid.blocked(grid.index(c)); });
}

/// Flown metrics of the polyline through the centres of cells[0..n) (grid
/// storage indices; consecutive entries need not be neighbours), arriving
/// at cells[0] with grid move `incoming` (Moves<kDim>::kCount: none). See
/// the file comment for the terms; `num` counts the dangerous cells the
/// segments cross (the shared end of two segments once). Segments are not
/// checked for obstacles (use segment_clear). O(sum of |segment|_1).
template <int kDim>
[[nodiscard]] Status flown_metrics(const Grid<kDim>& grid, const CostModel<kDim>& cost,
                                   const std::uint32_t* cells, std::uint32_t n, int incoming,
                                   PathMetrics& out) noexcept;

namespace waypoint_detail {

/// The flown cost terms of one segment (no turns).
struct SegmentCost {
  double L = 0.0;
  double num = 0.0;
  double energy = 0.0;
  double delta_sum = 0.0;
  double cost = 0.0;
  Vec3 dir = Vec3::Zero();  ///< unit direction (zero for a = b)
};

template <int kDim>
SegmentCost segment_cost(const Grid<kDim>& grid, const CostModel<kDim>& cost, const Cell& a,
                         const Cell& b, bool threat_in_first) noexcept {
  SegmentCost r;
  const Vec3 v(b.x - a.x, b.y - a.y, b.z - a.z);
  r.L = v.norm();
  if (r.L == 0.0) return r;
  r.dir = v / r.L;
  const CostParams& p = cost.params();
  bool first = true;
  (void)walk(
      a, b,
      [&](const Cell& c, double t0, double t1) {
        const std::uint32_t i = grid.index(c);
        const double l = (t1 - t0) * r.L;
        if (!first && cost.dangerous(i)) r.num += 1.0;
        const Vec3 w = cost.current().at(i);
        const double vg = ground_speed(r.dir, w, p.speed);
        const double energy = vg > 0.0 ? l * p.speed / vg : kInfinity;
        const double wn = w.norm();
        const double delta = wn < 1e-12 ? 0.0 : p.weights[paper_angle_class(r.dir.dot(w) / wn)];
        r.energy += energy;
        r.delta_sum += delta * l;
        double base = l;
        if (p.model == CurrentModel::kEnergy) base = energy;
        if (p.model == CurrentModel::kPaper) base += p.a * delta * l;
        const double j = (first && !threat_in_first) ? 0.0 : cost.threat(i) * l;
        r.cost += base + j;
        first = false;
        return true;
      },
      [](const Cell&) { return true; });
  return r;
}

template <int kDim>
Vec3 heading_dir(int h) noexcept {
  if (h < 0 || h >= Moves<kDim>::kCount) return Vec3::Zero();
  const auto m = Moves<kDim>::move(h);
  return Vec3(m.dx, m.dy, m.dz) / m.length;
}

/// Steering cost (k 4/pi theta) and turn units between directions (zero
/// vectors: no turn).
inline void turn_terms(const Vec3& u, const Vec3& v, double k, double& units,
                       double& cost) noexcept {
  units = 0.0;
  cost = 0.0;
  if (u.squaredNorm() == 0.0 || v.squaredNorm() == 0.0) return;
  units = 4.0 / kPi * turn_angle(u, v);
  cost = k * units;
}

}  // namespace waypoint_detail

template <int kDim>
Status flown_metrics(const Grid<kDim>& grid, const CostModel<kDim>& cost,
                     const std::uint32_t* cells, std::uint32_t n, int incoming,
                     PathMetrics& out) noexcept {
  out = PathMetrics{};
  if (n == 0) return Status::kInvalidArgument;
  if (cost.dangerous(cells[0])) out.num += 1.0;
  Vec3 prev = waypoint_detail::heading_dir<kDim>(incoming);
  for (std::uint32_t i = 0; i + 1 < n; ++i) {
    const waypoint_detail::SegmentCost s = waypoint_detail::segment_cost(
        grid, cost, grid.cell(cells[i]), grid.cell(cells[i + 1]), i != 0);
    double units = 0.0;
    double tc = 0.0;
    waypoint_detail::turn_terms(prev, s.dir, cost.params().k, units, tc);
    out.L += s.L;
    out.num += s.num;
    out.energy += s.energy;
    out.delta_sum += s.delta_sum;
    out.turn += units;
    out.cost += s.cost + tc;
    if (s.L > 0.0) prev = s.dir;
  }
  out.S1 = out.num + out.L;
  out.S2 = out.turn + out.L;
  return Status::kOk;
}

/// Line-of-sight pruning of the cell path path[0..n) (storage indices,
/// consecutive cells neighbours, arriving at path[0] with move `incoming`).
/// Writes the positions (into path) of the kept waypoints to keep[0..count):
/// always 0 and n - 1, increasing. From each kept waypoint the furthest
/// cell is taken that is reachable by segment_clear() segments from it up
/// to the first blocked sight line, and for which the flown cost of the
/// waypoints so far, that segment and the rest of the cell path stays
/// within (1 + max_cost_increase) times the flown cost of the cell path, so
/// the result never exceeds that bound. `scratch` holds n doubles;
/// `keep` has room for `keep_capacity` entries (n always suffices).
/// kInvalidArgument for n == 0, a negative or NaN max_cost_increase or
/// missing buffers; kCapacityExceeded when keep is too short.
/// O(sum over kept waypoints of w^2) cell tests, w the number of path
/// cells scanned from that waypoint (<= n): O(n^2) in the worst case, O(n)
/// when sight lines are short.
template <int kDim>
[[nodiscard]] Status prune_waypoints(const Grid<kDim>& grid, const CostModel<kDim>& cost,
                                     const std::uint32_t* path, std::uint32_t n, int incoming,
                                     double max_cost_increase, double* scratch, std::uint32_t* keep,
                                     std::uint32_t keep_capacity, std::uint32_t& count) noexcept {
  using waypoint_detail::segment_cost;
  using waypoint_detail::SegmentCost;
  using waypoint_detail::turn_terms;
  count = 0;
  if (n == 0 || path == nullptr || scratch == nullptr || keep == nullptr ||
      !(max_cost_increase >= 0.0)) {
    return Status::kInvalidArgument;
  }
  const double k = cost.params().k;
  auto cell = [&](std::uint32_t i) { return grid.cell(path[i]); };
  auto move_dir = [&](std::uint32_t i) {  // direction of the cell move i -> i + 1
    const Cell a = cell(i);
    const Cell b = cell(i + 1);
    return Vec3(b.x - a.x, b.y - a.y, b.z - a.z).normalized();
  };
  // scratch[j]: flown cost of the cell path from j to the end, without the
  // turn at j
  scratch[n - 1] = 0.0;
  for (std::uint32_t j = n - 1; j-- > 0;) {
    double units = 0.0;
    double tc = 0.0;
    if (j + 2 < n) turn_terms(move_dir(j), move_dir(j + 1), k, units, tc);
    scratch[j] = segment_cost(grid, cost, cell(j), cell(j + 1), j != 0).cost + tc + scratch[j + 1];
  }
  const Vec3 in = waypoint_detail::heading_dir<kDim>(incoming);
  double units = 0.0;
  double tc = 0.0;
  if (n > 1) turn_terms(in, move_dir(0), k, units, tc);
  const double reference = tc + scratch[0];
  const double budget = reference * (1.0 + max_cost_increase);
  const double slack = 1e-12 * (reference < 0.0 ? -reference : reference);

  if (keep_capacity < 1) return Status::kCapacityExceeded;
  keep[count++] = 0;
  double prefix = 0.0;  // flown cost of the kept segments, without the turn at the last one
  Vec3 prev = in;
  std::uint32_t i = 0;
  while (i + 1 < n) {
    std::uint32_t chosen = i + 1;
    SegmentCost chosen_seg = segment_cost(grid, cost, cell(i), cell(i + 1), i != 0);
    for (std::uint32_t j = i + 2; j < n; ++j) {
      if (!segment_clear(grid, cost, cell(i), cell(j))) break;
      const SegmentCost seg = segment_cost(grid, cost, cell(i), cell(j), i != 0);
      double u0 = 0.0;
      double t0 = 0.0;
      double u1 = 0.0;
      double t1 = 0.0;
      turn_terms(prev, seg.dir, k, u0, t0);
      if (j + 1 < n) turn_terms(seg.dir, move_dir(j), k, u1, t1);
      const double total = prefix + t0 + seg.cost + t1 + scratch[j];
      if (std::isfinite(total) && total <= budget + slack) {
        chosen = j;
        chosen_seg = seg;
      }
    }
    double u0 = 0.0;
    double t0 = 0.0;
    turn_terms(prev, chosen_seg.dir, k, u0, t0);
    prefix += t0 + chosen_seg.cost;
    prev = chosen_seg.dir;
    if (count >= keep_capacity) return Status::kCapacityExceeded;
    keep[count++] = chosen;
    i = chosen;
  }
  return Status::kOk;
}

}  // namespace auvplan
