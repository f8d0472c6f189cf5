// Compressed lattice storage (PlannerConfig::lattice_cells): the planner
// with a pool of cell blocks runs the same search as the dense one (the
// reference optima are checked in cost.cost_lattice_random_compressed);
// here, on random 2D and 3D maps through replans, vehicle moves and map
// changes, the two agree bit for bit (status, cost, expansions, path), and
// a pool that is too small is a clean kCapacityExceeded that keeps the
// previous path.
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "test_rng.h"

namespace lattice_storage_test {
namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostParams;
using auvplan::Dims;
using auvplan::PlannerConfig;
using auvplan::Status;

template <int kDim>
using Lattice = auvplan::GridPlanner<kDim, auvplan::CostModel<kDim>, true>;

template <int kDim>
struct Owned {
  std::vector<std::uint8_t> memory;
  std::unique_ptr<Lattice<kDim>> p;
  Status init(const PlannerConfig& cfg, const CostParams& params) {
    memory.assign(Lattice<kDim>::bytes_required(cfg, params), 0);
    Arena arena(memory.data(), memory.size());
    p = std::make_unique<Lattice<kDim>>();
    return p->init(arena, cfg, params);
  }
};

CostParams steering_cost(double k) {
  CostParams c;
  c.c = 0.5;
  c.r_max = 2.0;
  c.k = k;
  c.turn_mode = auvplan::TurnMode::kLattice;
  c.a = 1.0;
  c.model = auvplan::CurrentModel::kPaper;
  c.uniform_current = auvplan::Vec3(0.4, 0.2, 0.0);
  return c;
}

std::uint64_t bits(double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

template <int kDim>
void expect_same(Lattice<kDim>& dense, Lattice<kDim>& packed, const char* what, int map) {
  const Status a = dense.plan();
  const Status b = packed.plan();
  ASSERT_EQ(a, b) << what << " map " << map;
  EXPECT_EQ(bits(dense.start_cost()), bits(packed.start_cost())) << what << " map " << map;
  EXPECT_EQ(dense.stats().search.expansions, packed.stats().search.expansions)
      << what << " map " << map;
  ASSERT_EQ(dense.path_size(), packed.path_size()) << what << " map " << map;
  for (std::uint32_t k = 0; k < dense.path_size(); ++k) {
    ASSERT_EQ(dense.path_index(k), packed.path_index(k)) << what << " map " << map << " k " << k;
  }
}

template <int kDim>
void same_as_dense(int maps, int side, std::uint64_t seed) {
  auvplan_test::Rng rng(seed);
  for (int m = 0; m < maps; ++m) {
    PlannerConfig cfg;
    cfg.dims = Dims{side, side - 2, kDim == 3 ? side / 2 : 1};
    const CostParams params = steering_cost(0.5 + rng.uniform());
    Owned<kDim> dense;
    Owned<kDim> packed;
    ASSERT_EQ(dense.init(cfg, params), Status::kOk);
    PlannerConfig small = cfg;
    small.lattice_cells =
        static_cast<std::uint32_t>(auvplan::Grid<kDim>::storage_cells(cfg.dims)) - 1U;
    ASSERT_EQ(packed.init(small, params), Status::kOk);
    const double density = 0.05 + 0.2 * rng.uniform();
    for (int z = 0; z < cfg.dims.depth; ++z)
      for (int y = 0; y < cfg.dims.height; ++y)
        for (int x = 0; x < cfg.dims.width; ++x)
          if (rng.uniform() < density) {
            ASSERT_EQ(dense.p->set_blocked(Cell{x, y, z}, true), Status::kOk);
            ASSERT_EQ(packed.p->set_blocked(Cell{x, y, z}, true), Status::kOk);
          }
    const Cell s{0, 0, 0};
    const Cell g{cfg.dims.width - 1, cfg.dims.height - 1, cfg.dims.depth - 1};
    for (auto* p : {dense.p.get(), packed.p.get()}) {
      ASSERT_EQ(p->set_blocked(s, false), Status::kOk);
      ASSERT_EQ(p->set_blocked(g, false), Status::kOk);
      ASSERT_EQ(p->set_goal(g), Status::kOk);
      ASSERT_EQ(p->set_start(s), Status::kOk);
    }
    expect_same(*dense.p, *packed.p, "first plan", m);
    for (int e = 0; e < 8 && dense.p->path_size() > 3U; ++e) {
      const double r = rng.uniform();
      if (e == 4) {
        // a restart (same goal): the pool starts over
        ASSERT_EQ(dense.p->set_goal(g), Status::kOk);
        ASSERT_EQ(packed.p->set_goal(g), Status::kOk);
      } else if (r < 0.4) {
        // move two cells along the path, keeping the heading
        const std::uint32_t k = 2;
        const Cell at = dense.p->path_cell(k);
        const int h = dense.p->graph().heading_of(dense.p->path_index(k));
        ASSERT_EQ(dense.p->set_start(at, h), Status::kOk);
        ASSERT_EQ(packed.p->set_start(at, h), Status::kOk);
      } else {
        // block (or free) a cell near the path, or a random one
        Cell c = dense.p->path_cell(dense.p->path_size() / 2U);
        if (r > 0.8) {
          c = Cell{rng.range(0, cfg.dims.width - 1), rng.range(0, cfg.dims.height - 1),
                   rng.range(0, cfg.dims.depth - 1)};
        }
        const Cell start = dense.p->path_cell(0);
        if ((c.x == start.x && c.y == start.y && c.z == start.z) ||
            (c.x == g.x && c.y == g.y && c.z == g.z))
          continue;
        const bool block = r < 0.75;
        ASSERT_EQ(dense.p->set_blocked(c, block), Status::kOk);
        ASSERT_EQ(packed.p->set_blocked(c, block), Status::kOk);
      }
      expect_same(*dense.p, *packed.p, "replan", m);
    }
    EXPECT_GT(packed.p->stats().lattice_cells_peak, 0U);
    EXPECT_LE(packed.p->stats().lattice_cells_peak, packed.p->stats().lattice_cells);
  }
}

TEST(LatticeStorage, SameSearchAsDense2D) { same_as_dense<2>(16, 40, 0x1A77CE02ULL); }
TEST(LatticeStorage, SameSearchAsDense3D) { same_as_dense<3>(8, 16, 0x1A77CE03ULL); }

// A pool of 40 cells: a short plan fits, a long one is refused
// (kCapacityExceeded, the short plan's path still readable); a new start
// near the goal fits again.
TEST(LatticeStorage, PoolTooSmallKeepsPreviousPath) {
  PlannerConfig cfg;
  cfg.dims = Dims{40, 40, 1};
  cfg.lattice_cells = 40;
  Owned<2> o;
  ASSERT_EQ(o.init(cfg, steering_cost(1.0)), Status::kOk);
  Lattice<2>& p = *o.p;
  EXPECT_EQ(p.stats().lattice_cells, 40U);
  ASSERT_EQ(p.set_goal(Cell{5, 5, 0}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{3, 5, 0}), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  const std::uint32_t n = p.path_size();
  ASSERT_EQ(n, 3U);
  ASSERT_EQ(p.set_goal(Cell{35, 30, 0}), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kCapacityExceeded);
  EXPECT_EQ(p.stats().capacity_failures, 1U);
  EXPECT_EQ(p.stats().lattice_cells_peak, 40U);
  ASSERT_EQ(p.path_size(), n);
  EXPECT_EQ(p.path_cell(0).x, 3);
  EXPECT_EQ(p.path_cell(n - 1U).x, 5);
  ASSERT_EQ(p.set_start(Cell{34, 30, 0}), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kOk);
  EXPECT_EQ(p.path_size(), 2U);
  EXPECT_EQ(p.path_cell(1).x, 35);
}

// A replan that outgrows the pool restarts by itself (Stats::recoveries)
// and its fresh plan fits.
TEST(LatticeStorage, ReplanOutgrowingThePoolRestarts) {
  PlannerConfig cfg;
  cfg.dims = Dims{30, 30, 1};
  Owned<2> probe;
  ASSERT_EQ(probe.init(cfg, steering_cost(1.0)), Status::kOk);
  // measure the fresh plan from the second start
  ASSERT_EQ(probe.p->set_goal(Cell{29, 15, 0}), Status::kOk);
  ASSERT_EQ(probe.p->set_start(Cell{27, 15, 0}), Status::kOk);
  ASSERT_EQ(probe.p->plan(), Status::kOk);
  cfg.lattice_cells = 200;
  Owned<2> o;
  ASSERT_EQ(o.init(cfg, steering_cost(1.0)), Status::kOk);
  Lattice<2>& p = *o.p;
  ASSERT_EQ(p.set_goal(Cell{29, 15, 0}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{0, 15, 0}), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kCapacityExceeded);  // too far for 200 cells
  ASSERT_EQ(p.set_start(Cell{27, 15, 0}), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  EXPECT_EQ(p.start_cost(), probe.p->start_cost());
  const std::uint32_t recoveries = p.stats().recoveries;
  // moving far back is a replan that needs more than the pool: it restarts
  ASSERT_EQ(p.set_start(Cell{0, 15, 0}), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kCapacityExceeded);
  EXPECT_GT(p.stats().recoveries, recoveries);
  EXPECT_LE(p.stats().lattice_cells_peak, 200U);
}

}  // namespace
}  // namespace lattice_storage_test
