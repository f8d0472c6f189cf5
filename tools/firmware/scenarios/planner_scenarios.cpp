#include "planner_scenarios.h"

#include <cmath>
#include <cstring>

#include "auvplan/core/arena.h"
#include "auvplan/core/cost_model.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid_planner.h"
#include "auvplan/core/metrics.h"
#include "auvplan/core/status.h"

namespace auvplan::fw {
namespace planner_scenarios_detail {

struct Box {
  Cell lo;
  Cell hi;
};

/// An obstacle that appears `after_moves` moves into the mission: a box of
/// `size` centred on the route cell `ahead` moves ahead of the vehicle
/// (the scenario files' `on_path` event).
struct PopUp {
  std::int32_t after_moves = 0;
  std::int32_t ahead = 0;
  Cell size;
};

struct Mission {
  Dims dims;
  Cell start;
  Cell goal;
  const Box* boxes = nullptr;
  std::int32_t box_count = 0;
  const PopUp* popups = nullptr;
  std::int32_t popup_count = 0;
  double c = 0.0, r_min = 0.0, r_max = 0.0, k = 0.0;
};

// ---- the paper's 3D map: tools/scenarios/paper/map3d_dynamic.yaml --------
// (15x15x15, four static boxes, two pop-ups on the path; c = 0.5,
// r_min = 0.5, r_max = 3, k = 0.5, no current). A host test compares this
// definition with the scenario file through the CLI (firmware_scenarios_match_cli).
constexpr Box kPaperBoxes[] = {
    {{4, 4, 3}, {6, 6, 7}},
    {{8, 8, 7}, {10, 10, 11}},
    {{10, 2, 1}, {12, 4, 6}},
    {{2, 10, 10}, {3, 12, 13}},
};
constexpr PopUp kPaperPopUps[] = {{3, 3, {4, 3, 4}}, {8, 3, {3, 3, 3}}};
constexpr Mission kPaper3d{Dims{15, 15, 15},
                           Cell{1, 1, 1},
                           Cell{13, 14, 14},
                           kPaperBoxes,
                           4,
                           kPaperPopUps,
                           2,
                           0.5,
                           0.5,
                           3.0,
                           0.5};

// ---- the seeded random 2D map ---------------------------------------------
constexpr std::int32_t kRandomSide = 128;
constexpr std::int32_t kRandomBoxes = 200;
constexpr std::uint32_t kRandomSeed = 20261215U;
constexpr PopUp kRandomPopUps[] = {
    {4, 4, {3, 3, 1}}, {12, 3, {5, 2, 1}}, {22, 5, {2, 6, 1}}, {34, 4, {4, 4, 1}}};

Box g_random_boxes[kRandomBoxes];

/// Boxes of 1..7 cells a side anywhere on the map, except within 4 cells of
/// the start or the goal (so both stay outside r_min). O(boxes).
Mission make_random_2d() noexcept {
  const Cell start{2, 2, 0};
  const Cell goal{kRandomSide - 3, kRandomSide - 3, 0};
  SeededRandom rng(kRandomSeed);
  std::int32_t n = 0;
  for (std::int32_t tries = 0; tries < 4 * kRandomBoxes && n < kRandomBoxes; ++tries) {
    Box b;
    b.lo = Cell{rng.below(kRandomSide), rng.below(kRandomSide), 0};
    b.hi = Cell{b.lo.x + rng.below(7), b.lo.y + rng.below(7), 0};
    if (b.hi.x >= kRandomSide) b.hi.x = kRandomSide - 1;
    if (b.hi.y >= kRandomSide) b.hi.y = kRandomSide - 1;
    bool near = false;
    for (const Cell& keep : {start, goal}) {
      near = near || (b.lo.x <= keep.x + 4 && b.hi.x >= keep.x - 4 && b.lo.y <= keep.y + 4 &&
                      b.hi.y >= keep.y - 4);
    }
    if (!near) g_random_boxes[n++] = b;
  }
  return Mission{Dims{kRandomSide, kRandomSide, 1},
                 start,
                 goal,
                 g_random_boxes,
                 n,
                 kRandomPopUps,
                 4,
                 0.5,
                 0.5,
                 3.0,
                 0.5};
}

CostParams cost_params(const Mission& m, bool lattice) noexcept {
  CostParams p;
  p.c = m.c;
  p.r_min = m.r_min;
  p.r_max = m.r_max;
  p.k = m.k;
  p.turn_mode = lattice ? TurnMode::kLattice : TurnMode::kGreedy;
  p.a = 0.0;
  p.model = CurrentModel::kNone;
  return p;
}

/// Lattice queues at one entry per 4 states instead of the default 2 per
/// 3 (4.4 MB for the paper's map): the scenarios peak far below it (the
/// "q" figure of each plan line), and an overflow would show as a status.
template <class P>
PlannerConfig planner_config(const Mission& m, bool lattice) noexcept {
  PlannerConfig cfg;
  cfg.dims = m.dims;
  cfg.corner_cutting = false;
  if (lattice) cfg.queue_capacity = P::states_for(cfg) / 4U;
  return cfg;
}

// ---- output: a fixed line buffer, no printf --------------------------------
class Line {
 public:
  Line& s(const char* text) noexcept {
    for (const char* p = text; *p != '\0' && n_ + 1 < kCap; ++p) buf_[n_++] = *p;
    buf_[n_] = '\0';
    return *this;
  }
  Line& u(std::uint64_t v) noexcept {
    char tmp[24];
    int k = 0;
    do {
      tmp[k++] = static_cast<char>('0' + static_cast<int>(v % 10U));
      v /= 10U;
    } while (v != 0U && k < 23);
    while (k > 0 && n_ + 1 < kCap) buf_[n_++] = tmp[--k];
    buf_[n_] = '\0';
    return *this;
  }
  Line& i(std::int64_t v) noexcept {
    if (v < 0) {
      s("-");
      return u(static_cast<std::uint64_t>(-(v + 1)) + 1U);
    }
    return u(static_cast<std::uint64_t>(v));
  }
  Line& hex(std::uint64_t v, int digits) noexcept {
    s("0x");
    for (int d = digits - 1; d >= 0 && n_ + 1 < kCap; --d) {
      buf_[n_++] = "0123456789abcdef"[(v >> (4U * static_cast<std::uint32_t>(d))) & 0xFU];
    }
    buf_[n_] = '\0';
    return *this;
  }
  /// The double's bits (exact), then a 6-decimal rendering for the reader
  /// (rounded from the same bits, so it is the same on every target).
  Line& real(double v) noexcept {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    hex(bits, 16);
    if (!(v < 1e12 && v > -1e12)) return s(" (inf)");
    s(" (");
    if (v < 0.0) {
      s("-");
      v = -v;
    }
    const auto scaled = static_cast<std::uint64_t>(std::llround(v * 1e6));
    u(scaled / 1000000U).s(".");
    const std::uint64_t frac = scaled % 1000000U;
    for (std::uint64_t d = 100000U; d > 0U; d /= 10U) {
      const char digit[2] = {static_cast<char>('0' + static_cast<int>(frac / d % 10U)), '\0'};
      s(digit);
    }
    return s(")");
  }
  Line& cell(const Cell& c, int dim) noexcept {
    s("(").i(c.x).s(",").i(c.y);
    if (dim == 3) s(",").i(c.z);
    return s(")");
  }
  [[nodiscard]] const char* text() const noexcept { return buf_; }

 private:
  static constexpr int kCap = 200;
  char buf_[kCap] = {};
  int n_ = 0;
};

void emit(const ScenarioHooks& h, const Line& line) noexcept {
  if (h.line != nullptr) h.line(h.ctx, line.text());
}

// ---- pop-up placement (the scenario files' on_path rule) -------------------

/// Shrinks [lo, hi] along one axis so that it no longer holds `p`, keeping
/// the larger part (ties: the lower axis, then the low side). False when
/// nothing is left. O(1).
bool cut_out(std::int32_t* lo, std::int32_t* hi, const Cell& p) noexcept {
  const std::int32_t v[3] = {p.x, p.y, p.z};
  for (int a = 0; a < 3; ++a) {
    if (v[a] < lo[a] || v[a] > hi[a]) return true;
  }
  std::int64_t best = 0;
  int axis = -1;
  bool keep_low = false;
  for (int a = 0; a < 3; ++a) {
    std::int64_t cross = 1;
    for (int b = 0; b < 3; ++b) {
      if (b != a) cross *= hi[b] - lo[b] + 1;
    }
    const std::int64_t below = static_cast<std::int64_t>(v[a] - lo[a]) * cross;
    const std::int64_t above = static_cast<std::int64_t>(hi[a] - v[a]) * cross;
    if (below > best) {
      best = below;
      axis = a;
      keep_low = true;
    }
    if (above > best) {
      best = above;
      axis = a;
      keep_low = false;
    }
  }
  if (axis < 0) return false;
  if (keep_low) {
    hi[axis] = v[axis] - 1;
  } else {
    lo[axis] = v[axis] + 1;
  }
  return true;
}

/// The box of `u` on the route (route[pos] is the vehicle), clipped to the
/// map and cut so that it covers neither the vehicle nor the goal. O(1).
template <int kDim>
bool place(const PopUp& u, const Grid<kDim>& grid, const std::uint32_t* route, std::uint32_t n,
           std::uint32_t pos, const Mission& m, Box& out) noexcept {
  std::uint32_t at = pos + static_cast<std::uint32_t>(u.ahead);
  if (at > n - 1U) at = n - 1U;
  const Cell c = grid.cell(route[at]);
  const Cell vehicle = grid.cell(route[pos]);
  std::int32_t lo[3] = {c.x, c.y, c.z};
  std::int32_t hi[3] = {c.x, c.y, c.z};
  const std::int32_t size[3] = {u.size.x, u.size.y, kDim == 2 ? 1 : u.size.z};
  const std::int32_t lim[3] = {m.dims.width, m.dims.height, m.dims.depth};
  for (int a = 0; a < 3; ++a) {
    lo[a] -= (size[a] - 1) / 2;
    hi[a] = lo[a] + size[a] - 1;
    if (lo[a] < 0) lo[a] = 0;
    if (hi[a] > lim[a] - 1) hi[a] = lim[a] - 1;
  }
  if (!cut_out(lo, hi, vehicle) || !cut_out(lo, hi, m.goal)) return false;
  out = Box{Cell{lo[0], lo[1], lo[2]}, Cell{hi[0], hi[1], hi[2]}};
  return true;
}

// ---- one mission -----------------------------------------------------------

template <class P>
std::size_t mission_bytes(const Mission& m, bool lattice) noexcept {
  const PlannerConfig cfg = planner_config<P>(m, lattice);
  return P::bytes_required(cfg, cost_params(m, lattice)) +
         arena_bytes_for<std::uint32_t>(P::path_capacity_for(cfg));
}

/// Plans, follows the path cell by cell, drops each pop-up on the path when
/// its move count comes, replans from the vehicle's cell and heading, and
/// prints a line per plan. Returns the number of failures. O(plans x plan).
template <int kDim, bool kLattice>
int fly(GridPlanner<kDim, CostModel<kDim>, kLattice>& p, const char* name, const Mission& m,
        Arena& arena, const ScenarioHooks& h) noexcept {
  using P = GridPlanner<kDim, CostModel<kDim>, kLattice>;
  using M = Moves<kDim>;
  const PlannerConfig cfg = planner_config<P>(m, kLattice);
  const CostParams params = cost_params(m, kLattice);
  const std::size_t need = mission_bytes<P>(m, kLattice);
  if (need > arena.capacity()) {
    emit(h, Line().s(name).s(" error arena needs ").u(need).s(" bytes, has ").u(arena.capacity()));
    return 1;
  }
  Status st = p.init(arena, cfg, params);
  std::uint32_t* route = arena.take<std::uint32_t>(P::path_capacity_for(cfg));
  if (st != Status::kOk || route == nullptr) {
    emit(h, Line().s(name).s(" error init ").s(status_name(st)));
    return 1;
  }
  std::uint32_t map_hash = kFnvOffset;
  for (std::int32_t b = 0; b < m.box_count; ++b) {
    if (p.set_box(m.boxes[b].lo, m.boxes[b].hi, true) != Status::kOk) {
      emit(h, Line().s(name).s(" error box ").i(b));
      return 1;
    }
  }
  std::uint64_t blocked = 0;
  for (std::int32_t z = 0; z < m.dims.depth; ++z) {
    for (std::int32_t y = 0; y < m.dims.height; ++y) {
      for (std::int32_t x = 0; x < m.dims.width; ++x) {
        const Cell c{x, y, z};
        if (p.grid().at(c) != Occupancy::kBlocked) continue;
        ++blocked;
        map_hash = fnv1a_add(map_hash, p.grid().index(c));
      }
    }
  }
  emit(h, Line()
              .s(name)
              .s(" map ")
              .i(m.dims.width)
              .s("x")
              .i(m.dims.height)
              .s("x")
              .i(m.dims.depth)
              .s(" boxes ")
              .i(m.box_count)
              .s(" blocked ")
              .u(blocked)
              .s(" fnv ")
              .hex(map_hash, 8)
              .s(" start ")
              .cell(m.start, kDim)
              .s(" goal ")
              .cell(m.goal, kDim));
  if (p.set_goal(m.goal) != Status::kOk || p.set_start(m.start, P::kNoHeading) != Status::kOk) {
    emit(h, Line().s(name).s(" error start or goal"));
    return 1;
  }

  Cell vehicle = m.start;
  int heading = P::kNoHeading;
  std::uint32_t flown = kFnvOffset;  // the cells the vehicle moved to
  std::int32_t moves = 0;
  std::int32_t next_popup = 0;
  std::uint32_t n = 0;
  std::uint32_t pos = 0;
  int failures = 0;
  // plans: the first one, then one per move count that has pop-ups
  for (int plan = 0;; ++plan) {
    const std::uint64_t before = p.stats().search.expansions;
    p.reset_queue_high_water();
    if (h.plan_begin != nullptr) h.plan_begin(h.ctx);
    st = p.plan();
    const std::uint64_t expansions = p.stats().search.expansions - before;
    if (h.plan_end != nullptr) h.plan_end(h.ctx, name, plan, expansions);
    Line line;
    line.s(name).s(" plan ").i(plan).s(" moves ").i(moves).s(" at ").cell(vehicle, kDim);
    line.s(" ")
        .s(status_name(st))
        .s(" exp ")
        .u(expansions)
        .s(" q ")
        .u(p.stats().search.queue_high_water);
    if (st != Status::kOk) {
      emit(h, line);
      ++failures;
      break;
    }
    n = p.path_size();
    std::uint32_t path_hash = kFnvOffset;
    for (std::uint32_t q = 0; q < n; ++q) {
      const Cell c = p.path_cell(q);
      route[q] = p.grid().index(c);
      path_hash = fnv1a_add(fnv1a_add(fnv1a_add(path_hash, static_cast<std::uint32_t>(c.x)),
                                      static_cast<std::uint32_t>(c.y)),
                            static_cast<std::uint32_t>(c.z));
    }
    PathMetrics pm;
    (void)path_metrics(p.grid(), p.cost(), route, n, heading, pm);
    line.s(" g ").real(p.start_cost());
    emit(h, line);
    emit(h, Line()
                .s(name)
                .s(" plan ")
                .i(plan)
                .s(" cells ")
                .u(n)
                .s(" fnv ")
                .hex(path_hash, 8)
                .s(" cost ")
                .real(pm.cost)
                .s(" L ")
                .real(pm.L));
    pos = 0;
    // follow the path to the goal or to the next pop-up
    bool replan = false;
    while (!replan && pos + 1U < n) {
      const Cell next = p.grid().cell(route[pos + 1U]);
      heading = M::index_of(next.x - vehicle.x, next.y - vehicle.y, next.z - vehicle.z);
      vehicle = next;
      flown = fnv1a_add(fnv1a_add(fnv1a_add(flown, static_cast<std::uint32_t>(vehicle.x)),
                                  static_cast<std::uint32_t>(vehicle.y)),
                        static_cast<std::uint32_t>(vehicle.z));
      ++pos;
      ++moves;
      if (vehicle == m.goal) break;
      while (next_popup < m.popup_count && m.popups[next_popup].after_moves == moves) {
        Box b;
        Line pl;
        pl.s(name).s(" popup ").i(next_popup).s(" moves ").i(moves);
        if (place(m.popups[next_popup], p.grid(), route, n, pos, m, b)) {
          if (p.set_box(b.lo, b.hi, true) != Status::kOk) ++failures;
          pl.s(" box ").cell(b.lo, kDim).s("-").cell(b.hi, kDim);
        } else {
          pl.s(" nothing left after clipping");
        }
        emit(h, pl);
        ++next_popup;
        replan = true;
      }
    }
    if (!replan) break;
    if (p.set_start(vehicle, heading) != Status::kOk) {
      emit(h, Line().s(name).s(" error set_start"));
      ++failures;
      break;
    }
  }
  emit(h, Line()
              .s(name)
              .s(" done moves ")
              .i(moves)
              .s(" at ")
              .cell(vehicle, kDim)
              .s(vehicle == m.goal ? " goal" : " short")
              .s(" flown fnv ")
              .hex(flown, 8)
              .s(" replans ")
              .u(p.stats().replans));
  // A fresh plan on the final map from the start: the search alone (the
  // distance field is built by now), for the per-expansion figure.
  p.restart();
  if (p.set_start(m.start, P::kNoHeading) != Status::kOk) ++failures;
  const std::uint64_t before = p.stats().search.expansions;
  if (h.plan_begin != nullptr) h.plan_begin(h.ctx);
  st = p.plan();
  const std::uint64_t expansions = p.stats().search.expansions - before;
  if (h.plan_end != nullptr) h.plan_end(h.ctx, name, -1, expansions);
  emit(h, Line()
              .s(name)
              .s(" fresh plan ")
              .s(status_name(st))
              .s(" exp ")
              .u(expansions)
              .s(" cells ")
              .u(p.path_size())
              .s(" g ")
              .real(p.start_cost()));
  if (st != Status::kOk) ++failures;
  return vehicle == m.goal ? failures : failures + 1;
}

// Planner objects: namespace-scope statics (no function-local statics: the
// firmware has no __cxa_guard), constructed before main.
GridPlanner<3, CostModel<3>, true> g_paper_lattice;
GridPlanner<3, CostModel<3>, false> g_paper_plain;
GridPlanner<2, CostModel<2>, true> g_random_lattice;
GridPlanner<2, CostModel<2>, false> g_random_plain;

bool same(const char* a, const char* b) noexcept { return std::strcmp(a, b) == 0; }

}  // namespace planner_scenarios_detail

std::size_t scenario_arena_bytes() noexcept {
  namespace d = planner_scenarios_detail;
  const d::Mission r = d::make_random_2d();
  std::size_t need = d::mission_bytes<GridPlanner<3, CostModel<3>, true>>(d::kPaper3d, true);
  const std::size_t others[] = {
      d::mission_bytes<GridPlanner<3, CostModel<3>, false>>(d::kPaper3d, false),
      d::mission_bytes<GridPlanner<2, CostModel<2>, true>>(r, true),
      d::mission_bytes<GridPlanner<2, CostModel<2>, false>>(r, false)};
  for (const std::size_t b : others) need = b > need ? b : need;
  return need;
}

std::size_t planner_footprint(int dim, bool lattice, std::int32_t side) noexcept {
  namespace d = planner_scenarios_detail;
  d::Mission m = d::kPaper3d;
  m.dims = Dims{side, side, dim == 3 ? side : 1};
  PlannerConfig cfg;
  cfg.dims = m.dims;
  const CostParams p = d::cost_params(m, lattice);
  if (dim == 2) {
    return lattice ? GridPlanner<2, CostModel<2>, true>::bytes_required(cfg, p) +
                         sizeof(GridPlanner<2, CostModel<2>, true>)
                   : GridPlanner<2, CostModel<2>, false>::bytes_required(cfg, p) +
                         sizeof(GridPlanner<2, CostModel<2>, false>);
  }
  return lattice ? GridPlanner<3, CostModel<3>, true>::bytes_required(cfg, p) +
                       sizeof(GridPlanner<3, CostModel<3>, true>)
                 : GridPlanner<3, CostModel<3>, false>::bytes_required(cfg, p) +
                       sizeof(GridPlanner<3, CostModel<3>, false>);
}

int run_scenarios(void* memory, std::size_t bytes, const ScenarioHooks& hooks,
                  const char* only) noexcept {
  namespace d = planner_scenarios_detail;
  const d::Mission random2d = d::make_random_2d();
  int failures = 0;
  bool any = false;
  for (int s = 0; s < kScenarioCount; ++s) {
    const char* name = kScenarioNames[s];
    if (only != nullptr && !d::same(only, name)) continue;
    any = true;
    Arena arena(memory, bytes);
    switch (s) {
      case 0: failures += d::fly(d::g_paper_lattice, name, d::kPaper3d, arena, hooks); break;
      case 1: failures += d::fly(d::g_paper_plain, name, d::kPaper3d, arena, hooks); break;
      case 2: failures += d::fly(d::g_random_lattice, name, random2d, arena, hooks); break;
      default: failures += d::fly(d::g_random_plain, name, random2d, arena, hooks); break;
    }
  }
  if (!any) {
    d::emit(hooks, d::Line().s("error unknown scenario ").s(only != nullptr ? only : ""));
    return 1;
  }
  return failures;
}

}  // namespace auvplan::fw
