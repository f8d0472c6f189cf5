// The paper's edge cost and beyond, in one place (docs/design.md, "Cost model"):
//   cost(s, s') = base(s, s') + J(s') + a * delta(s, s')   (+ T along a path)
//   J      = c / d for r_min < d <= r_max, 0 beyond, impassable for d <= r_min;
//            d to the nearest obstacle cell's centre, or (distance: boundary)
//            to the nearest point of its square/cube
//   delta  = paper model: weight of the angle class between move and current
//   base   = move length, or for the energy model len * V / v_g with
//            v_g = e.w + sqrt(V^2 - |w|^2 + (e.w)^2), infeasible if v_g <= 0
//   T      = (4 k / pi) |theta| between the incoming and outgoing moves
// A Cost policy for the search graphs (see cost.h for the interface).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "auvplan/core/arena.h"
#include "auvplan/core/current_field.h"
#include "auvplan/core/distance_field.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/move_bound.h"
#include "auvplan/core/status.h"

namespace auvplan {

constexpr double kPi = 3.14159265358979323846;

enum class CurrentModel : std::uint8_t { kNone, kPaper, kEnergy };
enum class TurnMode : std::uint8_t { kGreedy, kLattice };

/// The 7 angle classes of the paper (angles between 26-neighbour moves and
/// an axis-aligned current).
constexpr double kAngleClasses[7] = {
    0.0, kPi / 4.0, 0.95531661812450927816, kPi / 2.0, 2.18627603546528395, 3.0 * kPi / 4.0, kPi};

struct CostParams {
  // obstacle threat
  double c = 0.0;
  double r_min = 0.0;
  double r_max = 0.0;
  DistanceMetric distance = DistanceMetric::kCentre;  ///< what d measures (to centre or boundary)
  // steering
  double k = 0.0;
  TurnMode turn_mode = TurnMode::kLattice;
  // current
  double a = 0.0;
  CurrentModel model = CurrentModel::kNone;
  double weights[7] = {0.0, 2.0, 2.3, 4.0, 3.3, 3.0, 1.0};
  // vehicle
  double speed = 1.0;             ///< through-water speed V (m/s, one cell per second)
  bool per_cell_current = false;  ///< a spatial field instead of a uniform one
  Vec3 uniform_current = Vec3::Zero();
};

/// Which field of CostParams is wrong, or nullptr. Checks finiteness and
/// domains: c, k, a, weights >= 0; 0 <= r_min <= r_max <= 15; V > 0; a
/// known distance metric, turn mode and current model.
const char* invalid_cost_field(const CostParams& p) noexcept;

/// Index of the paper's angle class nearest to the angle whose cosine is
/// `cos_angle` (nearest by angle; documented in docs/design.md).
int paper_angle_class(double cos_angle) noexcept;

/// Ground speed along unit direction e in current w at through-water speed
/// V, or a value <= 0 when the vehicle cannot make headway along e.
inline double ground_speed(const Vec3& e, const Vec3& w, double speed) noexcept {
  const double ew = e.dot(w);
  const double radicand = speed * speed - w.squaredNorm() + ew * ew;
  if (radicand < 0.0) return -1.0;
  return ew + std::sqrt(radicand);
}

template <int kDim>
class CostModel {
 public:
  using M = Moves<kDim>;
  static constexpr int kMoves = M::kCount;
  static constexpr int kNoHeading = kMoves;
  using Params = CostParams;

  static constexpr std::size_t bytes_required(const Dims& dims, const CostParams& p) noexcept {
    return DistanceField<kDim>::bytes_required(dims, p.r_max, p.distance) +
           CurrentField<kDim>::bytes_required(dims, p.per_cell_current);
  }

  /// Builds the distance field from `grid`'s obstacles and the tables.
  /// kInvalidArgument for bad parameters (see invalid_cost_field).
  [[nodiscard]] Status init(Arena& arena, const Grid<kDim>& grid, const CostParams& p) noexcept {
    if (invalid_cost_field(p) != nullptr) return Status::kInvalidArgument;
    params_ = p;
    grid_ = &grid;
    Status st = dist_.init(arena, grid, p.r_max, p.distance);
    if (st != Status::kOk) return st;
    st = p.per_cell_current ? current_.init_per_cell(arena, grid)
                            : current_.init_uniform(grid, p.uniform_current);
    if (st != Status::kOk) return st;
    for (int q = 0; q < 256; ++q) threat_[q] = threat_of(q);
    for (int h = 0; h <= kMoves; ++h) {
      for (int d = 0; d < kMoves; ++d)
        turn_[h][d] = h == kNoHeading ? 0.0 : p.k * 4.0 / kPi * angle(h, d);
    }
    refresh_uniform_tables();
    refresh_heuristic();
    bound_ = MoveBound<kDim>{};
    bound_on_ = false;
    refresh_bound();
    while (heuristic_pending()) (void)build_heuristic(0xFFFFFFFFU);
    lowered_ = false;
    return Status::kOk;
  }

  /// Edge cost of the allowed move d from `from` to `to`; kInfinity if
  /// impassable (threat) or infeasible (energy model). O(1).
  [[nodiscard]] double edge(std::uint32_t from, std::uint32_t to, int d) const noexcept {
    const double j = threat_[dist_.d2(to)];
    if (j == kInfinity) return kInfinity;
    if (current_.uniform()) return uniform_edge_[d] + j;
    return field_edge(from, to, d, j);
  }

  /// Steering cost of arriving with move h (or kNoHeading) and leaving with d.
  [[nodiscard]] double turn(int h, int d) const noexcept { return turn_[h][d]; }
  [[nodiscard]] double heuristic_scale() const noexcept { return heuristic_scale_; }

  /// Lower bound of the cost of any path whose moves add up to (dx, dy, dz)
  /// (dz = 0 in 2D), consistent and additive along paths (cost.h). With a
  /// uniform current under the paper or energy model: the move-floor bound
  /// (MoveBound), each move's floor its exact cost in the current without
  /// the threat; otherwise heuristic_scale() x the free-space distance.
  /// O(MoveBound::kMaxPlanes).
  [[nodiscard]] double heuristic(std::int32_t dx, std::int32_t dy, std::int32_t dz) const noexcept {
    if (bound_on_) return bound_(dx, dy, dz);
    return grid_distance(dx, dy, dz) * heuristic_scale_;
  }
  /// Whether a new move-floor bound is being built (build_heuristic()):
  /// no search may read heuristic() until it is done. O(1).
  [[nodiscard]] bool heuristic_pending() const noexcept { return bound_.building(); }
  /// At most max_units units of that build (MoveBound::kBuildUnits in all);
  /// returns the units used. O(max_units).
  std::uint32_t build_heuristic(std::uint32_t max_units) noexcept {
    const std::uint32_t used = bound_.build(max_units);
    if (!bound_.building()) bound_on_ = bound_.ready() && bound_wanted_;
    return used;
  }
  /// Whether the last set_uniform_current() may have lowered heuristic()
  /// somewhere (then stored keys are no longer lower bounds: the search
  /// must restart). O(1).
  [[nodiscard]] bool heuristic_lowered() const noexcept { return lowered_; }
  [[nodiscard]] bool has_turn_cost() const noexcept { return params_.k > 0.0; }

  /// The part of an edge's cost that depends on the current (base + a*delta).
  [[nodiscard]] double current_edge(int d, const Vec3& w) const noexcept {
    const double len = M::move(d).length;
    switch (params_.model) {
      case CurrentModel::kNone: return len;
      case CurrentModel::kPaper: return len + params_.a * paper_delta(d, w);
      case CurrentModel::kEnergy: {
        const double vg = ground_speed(unit(d), w, params_.speed);
        return vg > 0.0 ? len * params_.speed / vg : kInfinity;
      }
    }
    return len;
  }

  /// The paper's delta of move d in current w (0 in still water).
  [[nodiscard]] double paper_delta(int d, const Vec3& w) const noexcept {
    const double n = w.norm();
    if (n < 1e-12) return 0.0;
    return params_.weights[paper_angle_class(unit(d).dot(w) / n)];
  }

  /// The energy model's base cost of move d in current w (kInfinity if
  /// infeasible), whatever model plans.
  [[nodiscard]] double energy_base(int d, const Vec3& w) const noexcept {
    const double vg = ground_speed(unit(d), w, params_.speed);
    return vg > 0.0 ? M::move(d).length * params_.speed / vg : kInfinity;
  }

  [[nodiscard]] double threat(std::uint32_t cell) const noexcept { return threat_[dist_.d2(cell)]; }
  /// Whether the cell is within r_max of an obstacle (a "dangerous" cell).
  [[nodiscard]] bool dangerous(std::uint32_t cell) const noexcept {
    return dist_.d2(cell) != DistanceField<kDim>::kFar;
  }

  /// Records that grid cell i has just been blocked or freed (the grid bit
  /// is already set); the field is repaired by repair_field(). O(1).
  void note_cell_changed(std::uint32_t i, bool blocked) noexcept {
    if (blocked) {
      dist_.note_blocked(i);
    } else {
      dist_.note_freed(i);
    }
  }
  /// Whether noted changes still wait for repair_field() (threat() and
  /// edge() may then be stale near them).
  [[nodiscard]] bool field_repair_pending() const noexcept { return dist_.repair_pending(); }
  /// At most max_units units of field repair (DistanceField::repair); f(q)
  /// for every cell whose threat may have changed. Returns the units used.
  template <class F>
  std::uint32_t repair_field(std::uint32_t max_units, F&& changed) noexcept {
    return dist_.repair(max_units, changed);
  }
  /// Cost of one repair unit in neighbour reads.
  static constexpr std::uint32_t kFieldReadsPerUnit = DistanceField<kDim>::kReadsPerUnit;

  /// note_cell_changed + repair_field to completion (the unsliced form);
  /// f(q) for every cell whose threat changed. Costs the repair's units
  /// (DistanceField::repair): O(cells changed + r^dim) for one cell.
  template <class F>
  void on_cell_changed(std::uint32_t i, bool blocked, F&& changed) noexcept {
    note_cell_changed(i, blocked);
    while (dist_.repair_pending()) (void)dist_.repair(0xFFFFFFFFU, changed);
  }

  /// Sets the current of one cell of a per-cell field. Returns whether the
  /// heuristic scale had to shrink (the caller must then restart the search,
  /// since stored keys were computed with the larger scale).
  [[nodiscard]] Status set_current(const Cell& c, const Vec3& w, bool& heuristic_changed) noexcept {
    const Status st = current_.set(c, w);
    heuristic_changed = false;
    if (st != Status::kOk) return st;
    const double before = heuristic_scale_;
    refresh_heuristic();
    heuristic_changed = heuristic_scale_ != before;
    return Status::kOk;
  }

  /// Replaces a uniform current: every edge cost changes (the caller
  /// replans from scratch). kInvalidArgument for a per-cell field or a
  /// non-finite value. O(moves).
  [[nodiscard]] Status set_uniform_current(const Vec3& w) noexcept {
    const Status st = current_.set_uniform(w);
    if (st != Status::kOk) return st;
    params_.uniform_current = current_.at(0U);
    const double scale = heuristic_scale_;
    const bool was_on = bound_on_;
    refresh_uniform_tables();
    refresh_heuristic();
    lowered_ = refresh_bound() || heuristic_scale_ < scale || (was_on && !bound_on_);
    return Status::kOk;
  }

  const CostParams& params() const noexcept { return params_; }
  const DistanceField<kDim>& distance() const noexcept { return dist_; }
  const CurrentField<kDim>& current() const noexcept { return current_; }

  static Vec3 unit(int d) noexcept {
    const auto m = M::move(d);
    return Vec3(m.dx, m.dy, m.dz) / m.length;
  }
  /// Angle between moves a and b, exactly 0 for equal and pi for opposite
  /// moves: atan2(|a x b|, a . b) on the integer vectors (acos of the dot of
  /// unit vectors gives 2e-8 for a straight diagonal).
  static double angle(int a, int b) noexcept {
    const auto ma = M::move(a);
    const auto mb = M::move(b);
    const int dot = ma.dx * mb.dx + ma.dy * mb.dy + ma.dz * mb.dz;
    const int cx = ma.dy * mb.dz - ma.dz * mb.dy;
    const int cy = ma.dz * mb.dx - ma.dx * mb.dz;
    const int cz = ma.dx * mb.dy - ma.dy * mb.dx;
    const double cross = std::sqrt(static_cast<double>(cx * cx + cy * cy + cz * cz));
    return std::atan2(cross, static_cast<double>(dot));
  }

 private:
  double threat_of(int d2) const noexcept {
    if (d2 == DistanceField<kDim>::kFar) return 0.0;
    const double d = dist_.key_distance(static_cast<std::uint32_t>(d2));  // centre: sqrt(d2)
    if (d <= params_.r_min) return kInfinity;
    if (d > params_.r_max) return 0.0;
    return params_.c / d;
  }

  // From the field, not params_: in 2D the field has dropped the vertical
  // component, as every other reader of the current (metrics) sees it.
  void refresh_uniform_tables() noexcept {
    const Vec3 w = current_.uniform() ? current_.on_edge(0U, 0U) : Vec3::Zero();
    for (int d = 0; d < kMoves; ++d) uniform_edge_[d] = current_edge(d, w);
  }

  // Every edge costs at least f * len: 1 for the length-based models (the
  // other terms are >= 0), V / (V + max|w|) for the energy model since the
  // ground speed never exceeds V + |w|.
  void refresh_heuristic() noexcept {
    heuristic_scale_ = params_.model == CurrentModel::kEnergy
                           ? params_.speed / (params_.speed + current_.max_speed())
                           : 1.0;
  }

  // edge() in a per-cell field. Out of line, so that edge()'s uniform path
  // (the common one) needs no stack frame and stays a few instructions.
  [[gnu::noinline]] double field_edge(std::uint32_t from, std::uint32_t to, int d,
                                      double j) const noexcept {
    return current_edge(d, current_.on_edge(from, to)) + j;
  }

  // The move floors of a uniform current (its exact cost per move, without
  // the threat), and whether the bound from them is wanted: it beats the
  // scaled distance only when the current makes moves differ. Starts a
  // rebuild unless the bound in use stays valid for the new floors (no
  // floor below the one it was built for); returns whether it started one
  // (the bound may be lower somewhere: the caller restarts the search).
  // O(kMoves).
  bool refresh_bound() noexcept {
    const bool paper = params_.model == CurrentModel::kPaper && params_.a > 0.0;
    const bool energy = params_.model == CurrentModel::kEnergy;
    bound_wanted_ =
        current_.uniform() && (paper || energy) && current_.on_edge(0U, 0U).squaredNorm() > 0.0;
    if (!bound_wanted_) {
      bound_on_ = false;
      return false;
    }
    if (bound_on_ && bound_.admits(uniform_edge_)) return false;
    bound_on_ = false;
    bound_.begin(uniform_edge_, heuristic_scale_);
    return true;
  }

  CostParams params_{};
  const Grid<kDim>* grid_ = nullptr;
  DistanceField<kDim> dist_;
  CurrentField<kDim> current_;
  double threat_[256] = {};
  double turn_[kMoves + 1][kMoves] = {};
  double uniform_edge_[kMoves] = {};
  double heuristic_scale_ = 1.0;
  MoveBound<kDim> bound_;
  bool bound_wanted_ = false;  ///< a uniform current that makes move costs differ
  bool bound_on_ = false;      ///< heuristic() reads bound_
  bool lowered_ = false;       ///< see heuristic_lowered()
};

}  // namespace auvplan

// The planners over this cost model that libauvplan_core ships
// (core/src/instantiations.cpp): users link them instead of compiling them
// again in every file (tools/cli/run.cpp: object code 153 -> 105 KB;
// node/src/planner_node.cpp: 119 -> 88 KB). Declared here, where every user
// of CostModel looks, rather than in grid_planner.h, which would then pull
// in Eigen for the plain planners' users (+1.8 s per file). A file built
// with Eigen's malloc check (EIGEN_RUNTIME_NO_MALLOC, the allocation tests)
// instantiates its own, so that the check covers the planner code.
#include "auvplan/core/grid_planner.h"

namespace auvplan {
#ifndef EIGEN_RUNTIME_NO_MALLOC
extern template class GridPlanner<2, CostModel<2>, false>;
extern template class GridPlanner<3, CostModel<3>, false>;
extern template class GridPlanner<2, CostModel<2>, true>;
extern template class GridPlanner<3, CostModel<3>, true>;
#endif
}  // namespace auvplan
