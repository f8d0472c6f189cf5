// Refused inputs of the cost layer and of planner set-up: every cost
// parameter out of its domain, every arena size short of bytes_required(),
// the current field's own checks, move indices and sizing of bad dims. Each
// refusal has its status and changes nothing that a later call can see.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/current_field.h>
#include <auvplan/core/geometry.h>
#include <auvplan/core/grid.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>
#include <auvplan/core/waypoints.h>

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::CurrentField;
using auvplan::CurrentModel;
using auvplan::Dims;
using auvplan::DistanceMetric;
using auvplan::Grid;
using auvplan::GridPlanner;
using auvplan::Moves;
using auvplan::PathMetrics;
using auvplan::PlannerConfig;
using auvplan::SizingFit;
using auvplan::Status;
using auvplan::TurnMode;
using auvplan::Vec3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using Plain2 = GridPlanner<2, CostModel<2>, false>;
using Lattice2 = GridPlanner<2, CostModel<2>, true>;
using Plain3 = GridPlanner<3, CostModel<3>, false>;
using Lattice3 = GridPlanner<3, CostModel<3>, true>;

CostParams valid_params() {
  CostParams p;
  p.c = 1.0;
  p.r_min = 0.5;
  p.r_max = 2.0;
  p.k = 0.5;
  p.a = 1.0;
  p.model = CurrentModel::kPaper;
  return p;
}

// One bad field of CostParams: the name invalid_cost_field() must give.
struct BadField {
  const char* name;
  void (*apply)(CostParams&);
};

const BadField kBadFields[] = {
    {"c", [](CostParams& p) { p.c = -1.0; }},
    {"c", [](CostParams& p) { p.c = kNaN; }},
    {"r_min", [](CostParams& p) { p.r_min = -0.5; }},
    {"r_min", [](CostParams& p) { p.r_min = kInf; }},
    {"r_max", [](CostParams& p) { p.r_max = kNaN; }},
    {"r_max", [](CostParams& p) { p.r_max = 15.5; }},
    {"r_min", [](CostParams& p) { p.r_min = 3.0; }},  // above r_max
    {"distance", [](CostParams& p) { p.distance = static_cast<DistanceMetric>(7); }},
    {"turn_mode", [](CostParams& p) { p.turn_mode = static_cast<TurnMode>(2); }},
    {"model", [](CostParams& p) { p.model = static_cast<CurrentModel>(3); }},
    {"k", [](CostParams& p) { p.k = -0.1; }},
    {"a", [](CostParams& p) { p.a = -1.0; }},
    {"a", [](CostParams& p) { p.a = kInf; }},
    {"weights", [](CostParams& p) { p.weights[0] = -1.0; }},
    {"weights", [](CostParams& p) { p.weights[6] = kNaN; }},
    {"speed", [](CostParams& p) { p.speed = 0.0; }},
    {"speed", [](CostParams& p) { p.speed = kNaN; }},
    {"current", [](CostParams& p) { p.uniform_current = Vec3(kNaN, 0.0, 0.0); }},
    {"current", [](CostParams& p) { p.uniform_current = Vec3(0.0, kInf, 0.0); }},
    {"current", [](CostParams& p) { p.uniform_current = Vec3(0.0, 0.0, -kInf); }},
};

template <class P>
Status init_with(const PlannerConfig& cfg, const CostParams& p, std::vector<std::uint8_t>& mem,
                 P& planner) {
  mem.assign(P::bytes_required(cfg, p) + 64U, 0);
  Arena arena(mem.data(), mem.size());
  return planner.init(arena, cfg, p);
}

template <class P>
void expect_bad_params_refused(const Dims& dims) {
  PlannerConfig cfg;
  cfg.dims = dims;
  std::vector<std::uint8_t> mem;
  for (const BadField& bad : kBadFields) {
    CostParams p = valid_params();
    bad.apply(p);
    ASSERT_NE(auvplan::invalid_cost_field(p), nullptr) << bad.name;
    EXPECT_EQ(std::string(auvplan::invalid_cost_field(p)), bad.name);
    P planner;
    EXPECT_EQ(init_with(cfg, p, mem, planner), Status::kInvalidArgument) << bad.name;
    // a refused init leaves the planner unusable, not half set up
    EXPECT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kNotInitialised) << bad.name;
    EXPECT_EQ(planner.plan(), Status::kNotInitialised) << bad.name;
  }
  CostParams boundary = valid_params();
  boundary.distance = DistanceMetric::kBoundary;
  boundary.r_min = boundary.r_max;  // r_min == r_max is allowed
  EXPECT_EQ(auvplan::invalid_cost_field(boundary), nullptr);
  P planner;
  EXPECT_EQ(init_with(cfg, boundary, mem, planner), Status::kOk);
}

TEST(CostInputs, EveryBadCostFieldIsNamedAndRefusedByEveryPlanner) {
  expect_bad_params_refused<Plain2>(Dims{5, 4, 1});
  expect_bad_params_refused<Lattice2>(Dims{5, 4, 1});
  expect_bad_params_refused<Plain3>(Dims{4, 3, 3});
  expect_bad_params_refused<Lattice3>(Dims{4, 3, 3});
}

// init() in every arena shorter than what it takes from a full one fails
// with kCapacityExceeded (whichever part no longer fits first), and that
// many bytes (at most bytes_required()) work and plan. Arena::take never
// hands out memory past the arena, so under ASan this also checks that no
// part writes beyond it.
template <class P>
void expect_short_arenas_refused(const PlannerConfig& cfg, const CostParams& params) {
  const std::size_t need = P::bytes_required(cfg, params);
  std::vector<std::uint8_t> mem(need);
  std::size_t used = 0;
  {
    P planner;
    Arena arena(mem.data(), need);
    ASSERT_EQ(planner.init(arena, cfg, params), Status::kOk);
    used = arena.used();
  }
  ASSERT_GT(used, 0U);
  ASSERT_LE(used, need);
  // every 8th size below used (the parts are 8-aligned), and the last 8
  for (std::size_t n = 0; n < used; n += (n + 8 < used ? 8 : 1)) {
    P planner;
    Arena arena(mem.data(), n);
    ASSERT_EQ(planner.init(arena, cfg, params), Status::kCapacityExceeded) << n << " of " << used;
    EXPECT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kNotInitialised);
  }
  P planner;
  Arena arena(mem.data(), used);
  ASSERT_EQ(planner.init(arena, cfg, params), Status::kOk);
  const Dims d = cfg.dims;
  ASSERT_EQ(planner.set_goal(Cell{d.width - 1, d.height - 1, d.depth - 1}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{0, 0, 0}), Status::kOk);
  EXPECT_EQ(planner.plan(), Status::kOk);
  EXPECT_GT(planner.path_size(), 1U);
}

TEST(CostInputs, EveryShortArenaIsRefusedInEveryCostMode) {
  // small queue and path capacities: fewer bytes to sweep (the defaults
  // are at least 4096 and 1024 entries)
  PlannerConfig c2;
  c2.dims = Dims{6, 5, 1};
  c2.queue_capacity = 200;
  c2.path_capacity = 40;
  PlannerConfig c3;
  c3.dims = Dims{4, 4, 3};
  c3.queue_capacity = 600;
  c3.path_capacity = 40;
  CostParams threat = valid_params();  // distance field + paper current, uniform
  CostParams boundary = valid_params();
  boundary.distance = DistanceMetric::kBoundary;
  CostParams energy = valid_params();  // per-cell current field, energy model
  energy.model = CurrentModel::kEnergy;
  energy.per_cell_current = true;
  energy.speed = 2.0;
  CostParams still;  // no threat, no current: the smallest parts
  expect_short_arenas_refused<Plain2>(c2, threat);
  expect_short_arenas_refused<Plain2>(c2, energy);
  expect_short_arenas_refused<Lattice2>(c2, boundary);
  expect_short_arenas_refused<Plain3>(c3, energy);
  expect_short_arenas_refused<Plain3>(c3, still);
  expect_short_arenas_refused<Lattice3>(c3, threat);
}

TEST(CostInputs, SizingOfBadDimsIsEmptyAndTheDefaultFitMatchesTheConfigRules) {
  for (const Dims& bad : {Dims{0, 4, 1}, Dims{4, -1, 1}, Dims{4, 4, 0}}) {
    const auto s = Plain3::sizing(bad, SizingFit::kDefault);
    EXPECT_EQ(s.states, 0U);
    EXPECT_EQ(s.bytes, 0U);
  }
  const Dims dims{20, 10, 4};
  const auto def = Lattice3::sizing(dims, SizingFit::kDefault);
  PlannerConfig cfg;
  cfg.dims = dims;
  EXPECT_EQ(def.config.queue_capacity, Lattice3::queue_capacity_for(cfg));
  EXPECT_EQ(def.config.path_capacity, Lattice3::path_capacity_for(cfg));
  EXPECT_EQ(def.bytes, Lattice3::bytes_required(def.config, CostParams{}));
  const auto rec = Lattice3::sizing(dims, SizingFit::kRecommended);
  EXPECT_GE(rec.config.queue_capacity, def.config.queue_capacity);
  EXPECT_LE(rec.config.queue_capacity, rec.states);
}

TEST(CostInputs, SetStartRefusesHeadingsOutsideTheMoveTable) {
  PlannerConfig cfg;
  cfg.dims = Dims{4, 4, 1};
  std::vector<std::uint8_t> mem;
  Lattice2 p;
  ASSERT_EQ(init_with(cfg, valid_params(), mem, p), Status::kOk);
  EXPECT_EQ(p.set_start(Cell{1, 1, 0}, -1), Status::kInvalidArgument);
  EXPECT_EQ(p.set_start(Cell{1, 1, 0}, Lattice2::kNoHeading + 1), Status::kInvalidArgument);
  ASSERT_EQ(p.set_goal(Cell{3, 3, 0}), Status::kOk);
  // refused starts set nothing: planning needs a start still
  EXPECT_EQ(p.plan(), Status::kInvalidArgument);
  EXPECT_EQ(p.set_start(Cell{1, 1, 0}, Lattice2::kNoHeading), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kOk);
}

TEST(CostInputs, CurrentFieldChecksEveryValueAndCell) {
  const Dims dims{4, 3, 2};
  std::vector<std::uint8_t> mem(Grid<3>::bytes_required(dims) +
                                CurrentField<3>::bytes_required(dims, true) + 64U);
  Arena arena(mem.data(), mem.size());
  Grid<3> grid;
  ASSERT_EQ(grid.init(arena, dims, false), Status::kOk);

  CurrentField<3> uniform;
  EXPECT_EQ(uniform.init_uniform(grid, Vec3(0.0, kNaN, 0.0)), Status::kInvalidArgument);
  EXPECT_EQ(uniform.init_uniform(grid, Vec3(0.0, 0.0, kInf)), Status::kInvalidArgument);
  ASSERT_EQ(uniform.init_uniform(grid, Vec3(0.3, 0.4, 0.0)), Status::kOk);
  EXPECT_TRUE(uniform.uniform());
  EXPECT_DOUBLE_EQ(uniform.max_speed(), 0.5);
  // a uniform field has no cells to set
  EXPECT_EQ(uniform.set(Cell{0, 0, 0}, Vec3(1.0, 0.0, 0.0)), Status::kInvalidArgument);
  for (int k = 0; k < 3; ++k) {
    Vec3 w = Vec3::Zero();
    w[k] = kNaN;
    EXPECT_EQ(uniform.set_uniform(w), Status::kInvalidArgument) << k;
    w[k] = -32.768;  // one step beyond the int16 range
    EXPECT_EQ(uniform.set_uniform(w), Status::kInvalidArgument) << k;
    w[k] = 32.767;
    EXPECT_EQ(uniform.set_uniform(w), Status::kOk) << k;
  }
  // refused values left the last accepted one
  EXPECT_EQ(uniform.at(0U), Vec3(0.0, 0.0, 32.767));
  // quantised to mm/s
  ASSERT_EQ(uniform.set_uniform(Vec3(0.12345, -0.0004, 0.0006)), Status::kOk);
  EXPECT_NEAR(uniform.at(7U).x(), 0.123, 1e-12);
  EXPECT_EQ(uniform.at(7U).y(), 0.0);
  EXPECT_NEAR(uniform.at(7U).z(), 0.001, 1e-12);

  // per-cell: an arena one sample short
  CurrentField<3> per_cell;
  {
    std::vector<std::uint8_t> small(grid.storage_cells() * sizeof(CurrentField<3>::Sample) - 1U);
    Arena a(small.data(), small.size());
    EXPECT_EQ(per_cell.init_per_cell(a, grid), Status::kCapacityExceeded);
  }
  ASSERT_EQ(per_cell.init_per_cell(arena, grid), Status::kOk);
  EXPECT_FALSE(per_cell.uniform());
  EXPECT_EQ(per_cell.set_uniform(Vec3(1.0, 0.0, 0.0)), Status::kInvalidArgument);
  for (const Cell& out : {Cell{-1, 0, 0}, Cell{4, 0, 0}, Cell{0, 3, 0}, Cell{0, 0, 2}}) {
    EXPECT_EQ(per_cell.set(out, Vec3(1.0, 0.0, 0.0)), Status::kOutOfRange);
  }
  for (int k = 0; k < 3; ++k) {
    Vec3 w(0.1, 0.1, 0.1);
    w[k] = kInf;
    EXPECT_EQ(per_cell.set(Cell{1, 1, 1}, w), Status::kInvalidArgument) << k;
    w[k] = 40.0;
    EXPECT_EQ(per_cell.set(Cell{1, 1, 1}, w), Status::kInvalidArgument) << k;
  }
  EXPECT_EQ(per_cell.max_speed(), 0.0);
  const std::uint32_t i = grid.index(Cell{1, 1, 1});
  EXPECT_EQ(per_cell.at(i), Vec3::Zero());
  ASSERT_EQ(per_cell.set(Cell{1, 1, 1}, Vec3(0.0, 3.0, 4.0)), Status::kOk);
  EXPECT_DOUBLE_EQ(per_cell.max_speed(), 5.0);
  ASSERT_EQ(per_cell.set(Cell{1, 1, 1}, Vec3(0.0, 0.0, 1.0)), Status::kOk);
  EXPECT_DOUBLE_EQ(per_cell.max_speed(), 5.0);  // never decreases
  EXPECT_EQ(per_cell.on_edge(i, grid.index(Cell{2, 1, 1})), Vec3(0.0, 0.0, 0.5));

  // 2D fields drop the vertical component
  Grid<2> flat;
  std::vector<std::uint8_t> m2(Grid<2>::bytes_required(Dims{3, 3, 1}) + 64U);
  Arena a2(m2.data(), m2.size());
  ASSERT_EQ(flat.init(a2, Dims{3, 3, 1}, false), Status::kOk);
  CurrentField<2> f2;
  ASSERT_EQ(f2.init_uniform(flat, Vec3(0.0, 0.6, 0.8)), Status::kOk);
  EXPECT_EQ(f2.at(0U), Vec3(0.0, 0.6, 0.0));
  EXPECT_DOUBLE_EQ(f2.max_speed(), 0.6);
}

// The planner passes the field's refusals on, and a refusal changes no plan.
TEST(CostInputs, PlannerCurrentCallsPassRefusalsOnAndChangeNothing) {
  PlannerConfig cfg;
  cfg.dims = Dims{5, 5, 3};
  Plain3 not_ready;
  EXPECT_EQ(not_ready.set_current(Cell{0, 0, 0}, Vec3(1.0, 0.0, 0.0)), Status::kNotInitialised);
  EXPECT_EQ(not_ready.set_uniform_current(Vec3(1.0, 0.0, 0.0)), Status::kNotInitialised);

  CostParams energy = valid_params();
  energy.model = CurrentModel::kEnergy;
  energy.per_cell_current = true;
  energy.speed = 2.0;
  std::vector<std::uint8_t> mem;
  Plain3 p;
  ASSERT_EQ(init_with(cfg, energy, mem, p), Status::kOk);
  ASSERT_EQ(p.set_goal(Cell{4, 4, 2}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  const double cost = p.start_cost();
  EXPECT_EQ(p.set_current(Cell{5, 0, 0}, Vec3(1.0, 0.0, 0.0)), Status::kOutOfRange);
  EXPECT_EQ(p.set_current(Cell{1, 1, 1}, Vec3(kNaN, 0.0, 0.0)), Status::kInvalidArgument);
  EXPECT_EQ(p.set_uniform_current(Vec3(0.5, 0.0, 0.0)), Status::kInvalidArgument);
  EXPECT_FALSE(p.changes_pending());
  ASSERT_EQ(p.plan(), Status::kOk);
  EXPECT_EQ(p.start_cost(), cost);

  // uniform field: an equal value (after quantisation) is no change at all
  CostParams paper = valid_params();
  paper.uniform_current = Vec3(0.5, 0.0, 0.0);
  cfg.rederive_on_current_change = true;
  Plain3 u;
  ASSERT_EQ(init_with(cfg, paper, mem, u), Status::kOk);
  ASSERT_EQ(u.set_goal(Cell{4, 4, 2}), Status::kOk);
  ASSERT_EQ(u.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(u.plan(), Status::kOk);
  const double before = u.start_cost();
  EXPECT_EQ(u.set_uniform_current(Vec3(0.5002, 0.0, 0.0)), Status::kOk);
  EXPECT_FALSE(u.changes_pending());
  EXPECT_EQ(u.set_uniform_current(Vec3(0.0, 0.0, kNaN)), Status::kInvalidArgument);
  EXPECT_EQ(u.set_current(Cell{0, 0, 0}, Vec3(1.0, 0.0, 0.0)), Status::kInvalidArgument);
  EXPECT_FALSE(u.changes_pending());
  ASSERT_EQ(u.plan(), Status::kOk);
  EXPECT_EQ(u.start_cost(), before);
}

TEST(CostInputs, MoveIndexOfRefusesNonUnitComponents) {
  EXPECT_EQ(Moves<3>::index_of(2, 0, 0), -1);
  EXPECT_EQ(Moves<3>::index_of(0, -2, 0), -1);
  EXPECT_EQ(Moves<3>::index_of(0, 0, 2), -1);
  EXPECT_EQ(Moves<3>::index_of(0, 0, -2), -1);
  EXPECT_EQ(Moves<3>::index_of(0, 0, 0), -1);
  EXPECT_EQ(Moves<2>::index_of(1, 0, 1), -1);  // no vertical moves in 2D
  EXPECT_EQ(Moves<2>::index_of(0, 0, 0), -1);
  for (int d = 0; d < Moves<3>::kCount; ++d) {
    const auto m = Moves<3>::move(d);
    EXPECT_EQ(Moves<3>::index_of(m.dx, m.dy, m.dz), d);
  }
  for (int d = 0; d < Moves<2>::kCount; ++d) {
    const auto m = Moves<2>::move(d);
    EXPECT_EQ(Moves<2>::index_of(m.dx, m.dy, 0), d);
  }
}

TEST(CostInputs, RankineVortexIsStillAtItsAxisAndWithoutARadius) {
  const Vec3 c(2.0, 2.0, 0.0);
  EXPECT_EQ(auvplan::fields::rankine_vortex(c, c, 1.0, 3.0), Vec3::Zero());
  EXPECT_EQ(auvplan::fields::rankine_vortex(Vec3(3.0, 2.0, 0.0), c, 0.0, 3.0), Vec3::Zero());
  EXPECT_EQ(auvplan::fields::rankine_vortex(Vec3(3.0, 2.0, 0.0), c, -1.0, 3.0), Vec3::Zero());
  const Vec3 w = auvplan::fields::rankine_vortex(Vec3(3.0, 2.0, 0.0), c, 1.0, 3.0);
  EXPECT_NEAR(w.x(), 0.0, 1e-12);
  EXPECT_NEAR(w.y(), 3.0, 1e-12);  // peak at r = radius, counter-clockwise
}

// Flown metrics of waypoint polylines at their edges: no waypoint, a
// repeated waypoint (a zero-length segment adds nothing and keeps the last
// direction for the next turn), an incoming heading outside the move table
// (no incoming turn, as kNoHeading), segments outside the grid, and a
// segment the vehicle cannot fly against the current (energy infinite).
TEST(CostInputs, FlownMetricsOfEmptyRepeatedAndInfeasiblePolylines) {
  PlannerConfig cfg;
  cfg.dims = Dims{8, 6, 1};
  CostParams p = valid_params();
  p.model = CurrentModel::kEnergy;
  p.per_cell_current = true;
  p.speed = 1.0;
  std::vector<std::uint8_t> mem;
  Plain2 pl;
  ASSERT_EQ(init_with(cfg, p, mem, pl), Status::kOk);
  const auto& g = pl.grid();
  const auto idx = [&](int x, int y) { return g.index(Cell{x, y, 0}); };
  PathMetrics m;
  EXPECT_EQ(auvplan::flown_metrics(g, pl.cost(), nullptr, 0U, Plain2::kNoHeading, m),
            Status::kInvalidArgument);

  const std::uint32_t plain[] = {idx(0, 0), idx(4, 0), idx(4, 3)};
  const std::uint32_t repeated[] = {idx(0, 0), idx(4, 0), idx(4, 0), idx(4, 3)};
  PathMetrics a;
  PathMetrics b;
  ASSERT_EQ(auvplan::flown_metrics(g, pl.cost(), plain, 3U, Plain2::kNoHeading, a), Status::kOk);
  ASSERT_EQ(auvplan::flown_metrics(g, pl.cost(), repeated, 4U, Plain2::kNoHeading, b), Status::kOk);
  EXPECT_DOUBLE_EQ(a.L, 7.0);
  EXPECT_DOUBLE_EQ(a.turn, 2.0);  // one right angle: two 45-degree units
  EXPECT_DOUBLE_EQ(b.L, a.L);
  EXPECT_DOUBLE_EQ(b.turn, a.turn);
  EXPECT_DOUBLE_EQ(b.cost, a.cost);
  EXPECT_DOUBLE_EQ(b.energy, a.energy);
  PathMetrics c;
  for (const int bad : {-1, Moves<2>::kCount + 3}) {
    ASSERT_EQ(auvplan::flown_metrics(g, pl.cost(), plain, 3U, bad, c), Status::kOk);
    EXPECT_DOUBLE_EQ(c.turn, a.turn) << bad;
    EXPECT_DOUBLE_EQ(c.cost, a.cost) << bad;
  }
  EXPECT_FALSE(auvplan::segment_clear(g, pl.cost(), Cell{0, 0, 0}, Cell{8, 0, 0}));
  EXPECT_FALSE(auvplan::segment_clear(g, pl.cost(), Cell{0, -1, 0}, Cell{3, 0, 0}));
  EXPECT_TRUE(auvplan::segment_clear(g, pl.cost(), Cell{0, 0, 0}, Cell{7, 0, 0}));

  // a current of 1.5 m/s against the 1 m/s vehicle on the second segment
  for (int y = 0; y < 6; ++y)
    ASSERT_EQ(pl.set_current(Cell{4, y, 0}, Vec3(0.0, -1.5, 0.0)), Status::kOk);
  ASSERT_EQ(auvplan::flown_metrics(g, pl.cost(), plain, 3U, Plain2::kNoHeading, c), Status::kOk);
  EXPECT_EQ(c.energy, auvplan::kInfinity);
  EXPECT_DOUBLE_EQ(c.L, a.L);
}

TEST(CostInputs, GridRefusesBadDimsItself) {
  std::vector<std::uint8_t> mem(4096);
  Arena arena(mem.data(), mem.size());
  Grid<3> g3;
  EXPECT_EQ(g3.init(arena, Dims{0, 2, 2}, false), Status::kInvalidArgument);
  EXPECT_EQ(g3.init(arena, Dims{2, 2, 0}, false), Status::kInvalidArgument);
  Grid<2> g2;
  EXPECT_EQ(g2.init(arena, Dims{3, 0, 1}, false), Status::kInvalidArgument);
  EXPECT_EQ(arena.used(), 0U);  // refused before taking anything
  EXPECT_EQ(g2.init(arena, Dims{3, 3, 1}, false), Status::kOk);
}

}  // namespace
