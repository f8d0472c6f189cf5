// Random cost-model scenarios for the cost tests: a seeded generator of
// maps, cost parameters and current fields, and a World that applies the
// same events to core planners and to the independent reference.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/current_field.h>
#include <auvplan/core/geometry.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>

#include "../test_rng.h"
#include "reference_lattice.h"

namespace auvplan_test {

/// The tests' seeded generator (test_rng.h), plus a uniform draw in [lo, hi).
class CostRng : public Rng {
 public:
  using Rng::Rng;
  using Rng::uniform;
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
};

/// What the per-cell field stores (mm/s), so the reference sees the same value.
inline double quantised(double v) { return static_cast<double>(std::lround(v * 1000.0)) * 0.001; }
inline auvplan::Vec3 quantised(const auvplan::Vec3& v) {
  return auvplan::Vec3(quantised(v.x()), quantised(v.y()), quantised(v.z()));
}
inline ref::V3 to_ref(const auvplan::Vec3& v) { return ref::V3{v.x(), v.y(), v.z()}; }
inline ref::P3 to_ref(const auvplan::Cell& c) { return ref::P3{c.x, c.y, c.z}; }

inline bool close_rel(double a, double b, double tol = 1e-9) {
  if (a == b) return true;
  const double scale = std::fabs(b) > 1.0 ? std::fabs(b) : 1.0;
  return std::fabs(a - b) <= tol * scale;
}

enum class FieldKind { kUniform, kVortex, kNoise };

struct Spec {
  int dim = 2;
  auvplan::Dims dims{};
  bool corner_cutting = false;
  auvplan::CostParams params{};
  FieldKind field = FieldKind::kUniform;
  auvplan::Vec3 vortex_centre = auvplan::Vec3::Zero();
  double vortex_radius = 1.0;
  double vortex_peak = 0.0;
  double vortex_w = 0.0;  ///< vertical component added in 3D
  double density = 0.1;
  std::uint64_t seed = 0;
  bool rederive_on_current_change = false;  ///< PlannerConfig's option
  /// The lattice planner's PlannerConfig::lattice_cells (0: dense storage).
  std::uint32_t lattice_cells = 0;

  std::string describe() const {
    const auvplan::CostParams& p = params;
    return "seed=" + std::to_string(seed) + " dim=" + std::to_string(dim) +
           " size=" + std::to_string(dims.width) + "x" + std::to_string(dims.height) + "x" +
           std::to_string(dims.depth) + " cc=" + std::to_string(corner_cutting) +
           " model=" + std::to_string(static_cast<int>(p.model)) +
           " field=" + std::to_string(static_cast<int>(field)) + " c=" + std::to_string(p.c) +
           " r_min=" + std::to_string(p.r_min) + " r_max=" + std::to_string(p.r_max) +
           (p.distance == auvplan::DistanceMetric::kBoundary ? " distance=boundary" : "") +
           " k=" + std::to_string(p.k) + " a=" + std::to_string(p.a) +
           " V=" + std::to_string(p.speed) + " w=(" + std::to_string(p.uniform_current.x()) + "," +
           std::to_string(p.uniform_current.y()) + "," + std::to_string(p.uniform_current.z()) +
           ")";
  }
};

inline double pick_r_max(CostRng& rng) {
  static const double kChoices[] = {0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 1.41421356, 2.9};
  if (rng.chance(0.3)) return rng.uniform(0.0, 3.0);
  return kChoices[rng.range(0, 7)];
}

/// A unit direction: axis, 2-axis diagonal, 3-axis diagonal or random.
inline auvplan::Vec3 random_direction(CostRng& rng, int dim) {
  auvplan::Vec3 v = auvplan::Vec3::Zero();
  const int kind = rng.range(0, 3);
  const int axes = dim == 2 ? 2 : 3;
  auto sign = [&]() { return rng.chance(0.5) ? 1.0 : -1.0; };
  if (kind == 0) {
    v[rng.range(0, axes - 1)] = sign();
  } else if (kind == 1) {
    const int a = rng.range(0, axes - 1);
    const int b = (a + rng.range(1, axes - 1)) % axes;
    v[a] = sign();
    v[b] = sign();
  } else if (kind == 2 && dim == 3) {
    v = auvplan::Vec3(sign(), sign(), sign());
  } else {
    for (int i = 0; i < axes; ++i) v[i] = rng.uniform(-1.0, 1.0);
    if (v.norm() < 1e-3) v.x() = 1.0;
  }
  return v / v.norm();
}

/// Magnitude in [0, 1.4 V], kept away from V itself (the feasibility edge).
inline double random_magnitude(CostRng& rng, double speed) {
  double m = rng.chance(0.15) ? 0.0 : rng.uniform(0.0, 1.4) * speed;
  if (std::fabs(m - speed) < 1e-3 * speed) m = 0.9 * speed;
  return m;
}

/// Scenario `index` of a family: the model cycles through none/paper/energy
/// and the field through uniform/vortex/noise, so every pair is covered.
inline Spec random_spec(std::uint64_t seed, int dim, int index, int max_side) {
  CostRng rng(seed);
  Spec s;
  s.seed = seed;
  s.dim = dim;
  const int lo = 3;
  s.dims.width = rng.range(lo, max_side);
  s.dims.height = rng.range(lo, max_side);
  s.dims.depth = dim == 2 ? 1 : rng.range(lo, max_side);
  s.corner_cutting = rng.chance(0.5);
  s.density = rng.uniform(0.0, 0.2);
  auvplan::CostParams& p = s.params;
  p.model = static_cast<auvplan::CurrentModel>(index % 3);
  s.field = static_cast<FieldKind>((index / 3) % 3);
  p.c = rng.chance(0.2) ? 0.0 : rng.uniform(0.0, 2.0);
  p.r_max = pick_r_max(rng);
  p.r_min = rng.chance(0.65) ? 0.0 : (rng.chance(0.3) ? 1.0 : rng.uniform(0.0, p.r_max));
  if (p.r_min > p.r_max) p.r_min = p.r_max;
  p.k = rng.chance(0.25) ? 0.0 : rng.uniform(0.0, 2.0);
  p.a = rng.chance(0.2) ? 0.0 : rng.uniform(0.0, 2.0);
  if (rng.chance(0.3)) {
    for (double& w : p.weights) w = rng.uniform(0.0, 5.0);
  }
  p.speed = rng.uniform(0.5, 2.0);
  p.turn_mode = auvplan::TurnMode::kLattice;
  if (s.field == FieldKind::kUniform) {
    p.per_cell_current = false;
    p.uniform_current = random_direction(rng, dim) * random_magnitude(rng, p.speed);
  } else {
    p.per_cell_current = true;
    s.vortex_centre = auvplan::Vec3(rng.uniform(0.0, s.dims.width - 1.0),
                                    rng.uniform(0.0, s.dims.height - 1.0), 0.0);
    s.vortex_radius = rng.uniform(1.0, 4.0);
    s.vortex_peak = random_magnitude(rng, p.speed) * (rng.chance(0.5) ? 1.0 : -1.0);
    s.vortex_w = dim == 3 ? rng.uniform(-0.3, 0.3) * p.speed : 0.0;
  }
  return s;
}

/// A core planner with its own arena.
template <int kDim, bool kLattice>
struct CorePlanner {
  using P = auvplan::GridPlanner<kDim, auvplan::CostModel<kDim>, kLattice>;
  std::vector<std::uint8_t> memory;
  auvplan::Arena arena;
  std::unique_ptr<P> planner;

  auvplan::Status init(const auvplan::PlannerConfig& cfg, const auvplan::CostParams& params) {
    memory.assign(P::bytes_required(cfg, params), 0);
    arena = auvplan::Arena(memory.data(), memory.size());
    planner = std::make_unique<P>();
    return planner->init(arena, cfg, params);
  }
  P& operator*() { return *planner; }
  P* operator->() { return planner.get(); }

  std::vector<ref::P3> path() const {
    std::vector<ref::P3> out;
    for (std::uint32_t i = 0; i < planner->path_size(); ++i)
      out.push_back(to_ref(planner->path_cell(i)));
    return out;
  }
};

/// plan(), or for two in three calls (by `n`) step(k) with tiny budgets
/// k in {1, 2, 7}; every step's work must stay within its budget.
template <class P>
auvplan::Status sliced_plan(P& planner, int n) {
  if (n % 3 == 0) return planner.plan();
  static constexpr std::uint32_t kTiny[] = {1, 2, 7};
  auvplan::Status st = auvplan::Status::kInProgress;
  for (std::uint32_t i = 0; st == auvplan::Status::kInProgress && i < 100000000U; ++i) {
    const std::uint32_t k = kTiny[(i + static_cast<std::uint32_t>(n)) % 3U];
    st = planner.step(k);
    EXPECT_LE(planner.stats().search.last_step_work, k);
    if (planner.stats().search.last_step_work > k) break;
  }
  return st;
}

inline bool has_path(auvplan::Status st) { return st == auvplan::Status::kOk; }
inline bool no_path(auvplan::Status st) {
  return st == auvplan::Status::kNoPath || st == auvplan::Status::kGoalBlocked;
}

/// The same map, current and vehicle for a reference and several core
/// planners: lattice (with the scenario's k), plain with k = 0, and plain
/// (greedy) with the scenario's k.
template <int kDim>
class World {
 public:
  using M = auvplan::Moves<kDim>;
  static constexpr int kMoves = M::kCount;

  explicit World(const Spec& spec)
      : spec_(spec),
        ref_(kDim, spec.dims.width, spec.dims.height, spec.dims.depth, spec.corner_cutting,
             ref_params(spec.params, spec.params.k)),
        ref_k0_(kDim, spec.dims.width, spec.dims.height, spec.dims.depth, spec.corner_cutting,
                ref_params(spec.params, 0.0)) {}

  static ref::Params ref_params(const auvplan::CostParams& p, double k) {
    ref::Params r;
    r.c = p.c;
    r.r_min = p.r_min;
    r.r_max = p.r_max;
    r.boundary = p.distance == auvplan::DistanceMetric::kBoundary;
    r.k = k;
    r.a = p.a;
    r.model =
        p.model == auvplan::CurrentModel::kNone
            ? ref::Model::kNone
            : (p.model == auvplan::CurrentModel::kPaper ? ref::Model::kPaper : ref::Model::kEnergy);
    for (int i = 0; i < 7; ++i) r.weights[i] = p.weights[i];
    r.speed = p.speed;
    return r;
  }

  /// Builds the planners, the obstacles and the field; picks start and goal.
  /// false when a planner refused its init (a test failure).
  bool setup(CostRng& rng, bool lattice, bool plain_k0, bool greedy) {
    auvplan::PlannerConfig cfg;
    cfg.dims = spec_.dims;
    cfg.corner_cutting = spec_.corner_cutting;
    cfg.rederive_on_current_change = spec_.rederive_on_current_change;
    auvplan::CostParams k0 = spec_.params;
    k0.k = 0.0;
    auvplan::PlannerConfig lattice_cfg = cfg;
    lattice_cfg.lattice_cells = spec_.lattice_cells;
    if (lattice && lattice_.init(lattice_cfg, spec_.params) != auvplan::Status::kOk) return false;
    if (plain_k0 && plain_.init(cfg, k0) != auvplan::Status::kOk) return false;
    if (greedy) {
      auvplan::CostParams g = spec_.params;
      g.turn_mode = auvplan::TurnMode::kGreedy;
      if (greedy_.init(cfg, g) != auvplan::Status::kOk) return false;
    }
    if (!spec_.params.per_cell_current) {
      const auvplan::Vec3 w = spec_.params.uniform_current;
      ref::V3 rw = to_ref(w);
      if (kDim == 2) rw.z = 0.0;
      ref_.set_uniform_current(rw);
      ref_k0_.set_uniform_current(rw);
    } else {
      for_each_cell([&](const auvplan::Cell& c) { set_current(c, field_at(rng, c)); });
    }
    for_each_cell([&](const auvplan::Cell& c) {
      if (rng.chance(spec_.density)) apply_cell(c, true);
    });
    // start and goal: free cells (the goal may still lie inside r_min)
    start_ = random_free(rng);
    goal_ = random_free(rng);
    heading_ = kMoves;
    for (auto* p : planners_lattice()) {
      if ((*p)->set_goal(goal_) != auvplan::Status::kOk) return false;
      if ((*p)->set_start(start_) != auvplan::Status::kOk) return false;
    }
    for (auto* p : planners_plain()) {
      if ((*p)->set_goal(goal_) != auvplan::Status::kOk) return false;
      if ((*p)->set_start(start_) != auvplan::Status::kOk) return false;
    }
    return true;
  }

  auvplan::Vec3 field_at(CostRng& rng, const auvplan::Cell& c) const {
    auvplan::Vec3 w;
    if (spec_.field == FieldKind::kVortex) {
      w = auvplan::fields::rankine_vortex(auvplan::Vec3(c.x, c.y, c.z), spec_.vortex_centre,
                                          spec_.vortex_radius, spec_.vortex_peak);
      w.z() = spec_.vortex_w;
    } else {
      w = random_direction(rng, kDim) * random_magnitude(rng, spec_.params.speed);
    }
    if (kDim == 2) w.z() = 0.0;
    return quantised(w);
  }

  template <class F>
  void for_each_cell(F&& f) const {
    for (int z = 0; z < spec_.dims.depth; ++z) {
      for (int y = 0; y < spec_.dims.height; ++y) {
        for (int x = 0; x < spec_.dims.width; ++x) f(auvplan::Cell{x, y, z});
      }
    }
  }

  auvplan::Cell random_cell(CostRng& rng) const {
    return auvplan::Cell{rng.range(0, spec_.dims.width - 1), rng.range(0, spec_.dims.height - 1),
                         kDim == 2 ? 0 : rng.range(0, spec_.dims.depth - 1)};
  }
  auvplan::Cell random_free(CostRng& rng) {
    for (int tries = 0; tries < 1000; ++tries) {
      const auvplan::Cell c = random_cell(rng);
      if (!ref_.blocked(to_ref(c))) return c;
    }
    const auvplan::Cell c = random_cell(rng);
    apply_cell(c, false);
    return c;
  }

  /// Sets one cell everywhere (never the vehicle's cell).
  void apply_cell(const auvplan::Cell& c, bool blocked) {
    ref_.set_blocked(to_ref(c), blocked);
    ref_k0_.set_blocked(to_ref(c), blocked);
    for (auto* p : planners_lattice()) ok_ &= (*p)->set_blocked(c, blocked) == auvplan::Status::kOk;
    for (auto* p : planners_plain()) ok_ &= (*p)->set_blocked(c, blocked) == auvplan::Status::kOk;
  }
  /// A box event through set_box, unless it holds the vehicle (then per cell).
  void apply_box(const auvplan::Cell& lo, const auvplan::Cell& hi, bool blocked) {
    const bool holds_vehicle = start_.x >= lo.x && start_.x <= hi.x && start_.y >= lo.y &&
                               start_.y <= hi.y && start_.z >= lo.z && start_.z <= hi.z;
    if (holds_vehicle && blocked) {
      for (int z = lo.z; z <= hi.z; ++z) {
        for (int y = lo.y; y <= hi.y; ++y) {
          for (int x = lo.x; x <= hi.x; ++x) {
            const auvplan::Cell c{x, y, z};
            if (c != start_ && in_grid(c)) apply_cell(c, true);
          }
        }
      }
      return;
    }
    for (int z = lo.z; z <= hi.z; ++z) {
      for (int y = lo.y; y <= hi.y; ++y) {
        for (int x = lo.x; x <= hi.x; ++x) {
          const auvplan::Cell c{x, y, z};
          if (in_grid(c)) {
            ref_.set_blocked(to_ref(c), blocked);
            ref_k0_.set_blocked(to_ref(c), blocked);
          }
        }
      }
    }
    for (auto* p : planners_lattice())
      ok_ &= (*p)->set_box(lo, hi, blocked) == auvplan::Status::kOk;
    for (auto* p : planners_plain()) ok_ &= (*p)->set_box(lo, hi, blocked) == auvplan::Status::kOk;
  }
  bool in_grid(const auvplan::Cell& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < spec_.dims.width && c.y < spec_.dims.height &&
           c.z < spec_.dims.depth;
  }
  void set_current(const auvplan::Cell& c, const auvplan::Vec3& w) {
    ref_.set_current(to_ref(c), to_ref(w));
    ref_k0_.set_current(to_ref(c), to_ref(w));
    for (auto* p : planners_lattice()) ok_ &= (*p)->set_current(c, w) == auvplan::Status::kOk;
    for (auto* p : planners_plain()) ok_ &= (*p)->set_current(c, w) == auvplan::Status::kOk;
  }

  /// Replaces the uniform current everywhere (uniform fields only): `w` is
  /// quantised to mm/s first, as the core stores it.
  void set_uniform_current(const auvplan::Vec3& w) {
    auvplan::Vec3 q = quantised(w);
    if (kDim == 2) q.z() = 0.0;
    ref_.set_uniform_current(to_ref(q));
    ref_k0_.set_uniform_current(to_ref(q));
    for (auto* p : planners_lattice()) ok_ &= (*p)->set_uniform_current(q) == auvplan::Status::kOk;
    for (auto* p : planners_plain()) ok_ &= (*p)->set_uniform_current(q) == auvplan::Status::kOk;
  }

  /// Moves the vehicle along `path` by up to `steps` moves; updates every planner.
  void move_vehicle(const std::vector<ref::P3>& path, int steps) {
    for (int i = 0; i < steps && static_cast<std::size_t>(i) + 1 < path.size(); ++i) {
      const ref::P3 a = path[static_cast<std::size_t>(i)];
      const ref::P3 b = path[static_cast<std::size_t>(i) + 1];
      heading_ = M::index_of(b.x - a.x, b.y - a.y, b.z - a.z);
      start_ = auvplan::Cell{b.x, b.y, b.z};
    }
    for (auto* p : planners_lattice())
      ok_ &= (*p)->set_start(start_, heading_) == auvplan::Status::kOk;
    for (auto* p : planners_plain())
      ok_ &= (*p)->set_start(start_, heading_) == auvplan::Status::kOk;
  }

  /// The vehicle's heading in the reference's own move numbering.
  int ref_heading() const {
    if (heading_ == kMoves) return ref_.no_heading();
    const auto m = M::move(heading_);
    return ref_.move_index(m.dx, m.dy, m.dz);
  }

  std::vector<CorePlanner<kDim, true>*> planners_lattice() {
    std::vector<CorePlanner<kDim, true>*> out;
    if (lattice_.planner) out.push_back(&lattice_);
    return out;
  }
  std::vector<CorePlanner<kDim, false>*> planners_plain() {
    std::vector<CorePlanner<kDim, false>*> out;
    if (plain_.planner) out.push_back(&plain_);
    if (greedy_.planner) out.push_back(&greedy_);
    return out;
  }

  const Spec& spec() const { return spec_; }
  const ref::LatticeReference& ref() const { return ref_; }
  const ref::LatticeReference& ref_k0() const { return ref_k0_; }
  CorePlanner<kDim, true>& lattice() { return lattice_; }
  CorePlanner<kDim, false>& plain() { return plain_; }
  CorePlanner<kDim, false>& greedy() { return greedy_; }
  auvplan::Cell start() const { return start_; }
  auvplan::Cell goal() const { return goal_; }
  int heading() const { return heading_; }
  bool ok() const { return ok_; }

 private:
  Spec spec_;
  ref::LatticeReference ref_;
  ref::LatticeReference ref_k0_;
  CorePlanner<kDim, true> lattice_;
  CorePlanner<kDim, false> plain_;
  CorePlanner<kDim, false> greedy_;
  auvplan::Cell start_{};
  auvplan::Cell goal_{};
  int heading_ = kMoves;
  bool ok_ = true;
};

/// One random map event: a cell or box blocked or cleared, or (per-cell
/// fields) a few currents changed. Returns a short description.
template <int kDim>
std::string random_map_event(World<kDim>& world, CostRng& rng) {
  const int kind = rng.range(0, 9);
  if (kind <= 2) {
    const auvplan::Cell c = world.random_cell(rng);
    if (c == world.start()) return "none";
    world.apply_cell(c, true);
    return "block cell";
  }
  if (kind <= 4) {
    const auvplan::Cell c = world.random_cell(rng);
    world.apply_cell(c, false);
    return "clear cell";
  }
  if (kind <= 7 || !world.spec().params.per_cell_current) {
    const auvplan::Cell a = world.random_cell(rng);
    auvplan::Cell b{a.x + rng.range(-1, 3), a.y + rng.range(-1, 3),
                    kDim == 2 ? 0 : a.z + rng.range(-1, 2)};
    auvplan::Cell lo{a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
    auvplan::Cell hi{a.x < b.x ? b.x : a.x, a.y < b.y ? b.y : a.y, a.z < b.z ? b.z : a.z};
    const bool block = rng.chance(0.6);
    world.apply_box(lo, hi, block);
    return block ? "block box" : "clear box";
  }
  const int n = rng.range(1, 4);
  for (int i = 0; i < n; ++i) {
    const auvplan::Cell c = world.random_cell(rng);
    auvplan::Vec3 w =
        random_direction(rng, kDim) * random_magnitude(rng, world.spec().params.speed);
    if (kDim == 2) w.z() = 0.0;
    world.set_current(c, quantised(w));
  }
  return "current";
}

}  // namespace auvplan_test
