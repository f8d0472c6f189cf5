// Line-of-sight waypoints (core/include/auvplan/core/waypoints.h) against an
// independent reference: for every cell of a segment's bounding box, the
// slab intersection of the segment with the cell's closed square/cube,
// compared exactly as fractions, says whether the segment crosses the cell's
// interior or only touches it. Random maps, 2D and 3D, corner cutting on and
// off, every cost mode; the pruned paths are checked segment by segment and
// against the max_cost_increase bound.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "segment_reference.h"
#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/waypoints.h>

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::CurrentModel;
using auvplan::GridPlanner;
using auvplan::kInfinity;
using auvplan::PathMetrics;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan::TurnMode;
using auvplan_test::Contact;
using auvplan_test::contact;
using auvplan_test::Rng;

template <int kDim>
bool reference_clear(const auvplan::Grid<kDim>& g, const CostModel<kDim>& cost, const Cell& a,
                     const Cell& b) {
  const Cell lo{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
  const Cell hi{std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
  for (std::int32_t z = lo.z; z <= hi.z; ++z) {
    for (std::int32_t y = lo.y; y <= hi.y; ++y) {
      for (std::int32_t x = lo.x; x <= hi.x; ++x) {
        const Cell c{x, y, z};
        const Contact k = contact(a, b, c);
        const std::uint32_t i = g.index(c);
        if (k == Contact::kCross) {
          if (g.blocked(i)) return false;
          if (!(c == a) && cost.threat(i) == kInfinity) return false;
        } else if (k == Contact::kTouch && !g.corner_cutting() && g.blocked(i)) {
          return false;
        }
      }
    }
  }
  return true;
}

CostParams random_params(Rng& rng, int mode) {
  CostParams p;
  p.r_max = rng.range(0, 3);
  p.r_min = rng.chance(0.5) ? 0.0 : std::min(p.r_max, 1.0);
  p.c = rng.chance(0.5) ? 0.5 : 0.0;
  switch (mode) {
    case 0: break;  // plain length
    case 1:
      p.k = 1.0;
      p.turn_mode = TurnMode::kLattice;
      break;
    case 2:
      p.k = 0.5;
      p.turn_mode = TurnMode::kGreedy;
      break;
    case 3:
      p.a = 1.0;
      p.model = CurrentModel::kPaper;
      p.uniform_current = auvplan::Vec3(0.4, 0.1, 0.0);
      break;
    default:
      p.model = CurrentModel::kEnergy;
      p.uniform_current = auvplan::Vec3(-0.3, 0.2, 0.0);
      break;
  }
  return p;
}

template <int kDim, bool kLattice>
struct Case {
  using Planner = GridPlanner<kDim, CostModel<kDim>, kLattice>;
  std::vector<std::uint8_t> memory;
  std::unique_ptr<Planner> planner = std::make_unique<Planner>();

  // Random map; false when init failed (a test failure).
  bool make(Rng& rng, const CostParams& p, bool corner_cutting, auvplan::Dims dims,
            double density) {
    PlannerConfig cfg;
    cfg.dims = dims;
    cfg.corner_cutting = corner_cutting;
    memory.assign(Planner::bytes_required(cfg, p), 0);
    Arena arena(memory.data(), memory.size());
    if (planner->init(arena, cfg, p) != Status::kOk) return false;
    for (std::int32_t z = 0; z < dims.depth; ++z) {
      for (std::int32_t y = 0; y < dims.height; ++y) {
        for (std::int32_t x = 0; x < dims.width; ++x) {
          if (rng.chance(density)) (void)planner->set_blocked(Cell{x, y, z}, true);
        }
      }
    }
    return true;
  }
};

template <int kDim>
Cell random_cell(Rng& rng, const auvplan::Dims& d) {
  return Cell{rng.range(0, d.width - 1), rng.range(0, d.height - 1),
              kDim == 2 ? 0 : rng.range(0, d.depth - 1)};
}

// segment_clear() equals the brute-force reference on random segments.
template <int kDim>
void segments_match(std::uint64_t seed) {
  Rng rng(seed);
  for (int instance = 0; instance < 40; ++instance) {
    const auvplan::Dims dims{rng.range(2, 14), rng.range(2, 14), kDim == 2 ? 1 : rng.range(2, 8)};
    Case<kDim, false> k;
    const CostParams p = random_params(rng, instance % 5);
    ASSERT_TRUE(k.make(rng, p, rng.chance(0.5), dims, rng.uniform() * 0.3));
    (void)k.planner->plan();  // no goal: the map and distance field only
    const auto& g = k.planner->grid();
    const auto& cost = k.planner->cost();
    for (int s = 0; s < 300; ++s) {
      const Cell a = random_cell<kDim>(rng, dims);
      const Cell b = random_cell<kDim>(rng, dims);
      ASSERT_EQ(auvplan::segment_clear(g, cost, a, b), reference_clear(g, cost, a, b))
          << "seed " << seed << " instance " << instance << " segment [" << a.x << "," << a.y << ","
          << a.z << "] -> [" << b.x << "," << b.y << "," << b.z << "]";
    }
  }
}

TEST(Waypoints, SegmentMatchesBruteForce2D) { segments_match<2>(11); }
TEST(Waypoints, SegmentMatchesBruteForce3D) { segments_match<3>(12); }

// On neighbours, segment_clear() is the grid's move rule plus a passable
// target: a path of the planner is always its own valid waypoint list.
template <int kDim>
void neighbours_match_moves(std::uint64_t seed) {
  using M = auvplan::Moves<kDim>;
  Rng rng(seed);
  for (int instance = 0; instance < 20; ++instance) {
    const auvplan::Dims dims{rng.range(3, 10), rng.range(3, 10), kDim == 2 ? 1 : rng.range(3, 6)};
    Case<kDim, false> k;
    ASSERT_TRUE(k.make(rng, random_params(rng, 0), rng.chance(0.5), dims, 0.3));
    const auto& g = k.planner->grid();
    for (int s = 0; s < 200; ++s) {
      const Cell a = random_cell<kDim>(rng, dims);
      const int d = rng.range(0, M::kCount - 1);
      const auto m = M::move(d);
      const Cell b{a.x + m.dx, a.y + m.dy, a.z + m.dz};
      if (!g.in_bounds(b) || g.blocked(g.index(a))) continue;
      const bool passable = k.planner->cost().threat(g.index(b)) != kInfinity;
      EXPECT_EQ(auvplan::segment_clear(g, k.planner->cost(), a, b),
                g.move_allowed(g.index(a), d) && passable);
    }
  }
}

TEST(Waypoints, NeighboursAreGridMoves2D) { neighbours_match_moves<2>(21); }
TEST(Waypoints, NeighboursAreGridMoves3D) { neighbours_match_moves<3>(22); }

// Plans on random maps, prunes, and checks the result independently.
template <int kDim, bool kLattice>
void prune_random(std::uint64_t seed, int mode, double max_increase) {
  Rng rng(seed);
  int planned = 0;
  std::uint64_t cells_total = 0;
  std::uint64_t kept_total = 0;
  for (int instance = 0; instance < 30; ++instance) {
    const auvplan::Dims dims{rng.range(8, 30), rng.range(8, 30), kDim == 2 ? 1 : rng.range(4, 10)};
    Case<kDim, kLattice> k;
    const CostParams p = random_params(rng, mode);
    ASSERT_TRUE(k.make(rng, p, rng.chance(0.5), dims, rng.uniform() * 0.25));
    const Cell start = random_cell<kDim>(rng, dims);
    const Cell goal = random_cell<kDim>(rng, dims);
    auto& pl = *k.planner;
    (void)pl.set_blocked(start, false);
    (void)pl.set_blocked(goal, false);
    ASSERT_EQ(pl.set_goal(goal), Status::kOk);
    const int incoming = rng.chance(0.5) ? rng.range(0, auvplan::Moves<kDim>::kCount - 1)
                                         : auvplan::Moves<kDim>::kCount;
    ASSERT_EQ(pl.set_start(start, incoming), Status::kOk);
    if (pl.plan() != Status::kOk) continue;
    ++planned;
    std::vector<std::uint32_t> path(pl.path_size());
    for (std::uint32_t i = 0; i < pl.path_size(); ++i) path[i] = pl.grid().index(pl.path_cell(i));
    const auto n = static_cast<std::uint32_t>(path.size());
    std::vector<double> scratch(n);
    std::vector<std::uint32_t> keep(n);
    std::uint32_t count = 0;
    ASSERT_EQ(auvplan::prune_waypoints(pl.grid(), pl.cost(), path.data(), n, incoming, max_increase,
                                       scratch.data(), keep.data(), n, count),
              Status::kOk);
    ASSERT_GE(count, 1U);
    EXPECT_EQ(keep[0], 0U);
    EXPECT_EQ(keep[count - 1], n - 1);
    std::vector<std::uint32_t> wp;
    for (std::uint32_t i = 0; i < count; ++i) {
      if (i > 0) {
        ASSERT_LT(keep[i - 1], keep[i]);
        const Cell a = pl.grid().cell(path[keep[i - 1]]);
        const Cell b = pl.grid().cell(path[keep[i]]);
        ASSERT_TRUE(reference_clear(pl.grid(), pl.cost(), a, b))
            << "seed " << seed << " instance " << instance << " segment " << i;
      }
      wp.push_back(path[keep[i]]);
    }
    PathMetrics cells;
    PathMetrics flown;
    ASSERT_EQ(auvplan::flown_metrics(pl.grid(), pl.cost(), path.data(), n, incoming, cells),
              Status::kOk);
    ASSERT_EQ(auvplan::flown_metrics(pl.grid(), pl.cost(), wp.data(), count, incoming, flown),
              Status::kOk);
    if (std::isfinite(cells.cost)) {
      EXPECT_LE(flown.cost, cells.cost * (1.0 + max_increase) + 1e-9 * cells.cost)
          << "seed " << seed << " instance " << instance;
    }
    // the polyline is never longer than the staircase it replaces
    EXPECT_LE(flown.L, cells.L + 1e-9);
    cells_total += n;
    kept_total += count;
  }
  EXPECT_GT(planned, 5) << "too few solvable instances to say anything";
  EXPECT_LT(kept_total, cells_total) << "pruning never removed a cell";
}

TEST(Waypoints, PrunePlain2D) { prune_random<2, false>(31, 0, 0.0); }
TEST(Waypoints, PruneLattice2D) { prune_random<2, true>(32, 1, 0.0); }
TEST(Waypoints, PruneGreedy2D) { prune_random<2, false>(33, 2, 0.05); }
TEST(Waypoints, PrunePaper2D) { prune_random<2, false>(34, 3, 0.1); }
TEST(Waypoints, PruneEnergy2D) { prune_random<2, false>(35, 4, 0.0); }
TEST(Waypoints, PrunePlain3D) { prune_random<3, false>(41, 0, 0.0); }
TEST(Waypoints, PruneLattice3D) { prune_random<3, true>(42, 1, 0.02); }
TEST(Waypoints, PruneGreedy3D) { prune_random<3, false>(43, 2, 0.0); }
TEST(Waypoints, PrunePaper3D) { prune_random<3, false>(44, 3, 0.0); }
TEST(Waypoints, PruneEnergy3D) { prune_random<3, false>(45, 4, 1.0); }

// A straight corridor in open water collapses to its two ends, and the
// flown metrics of a neighbour path equal the cell path's length.
TEST(Waypoints, OpenWaterIsOneSegment) {
  Rng rng(1);
  Case<2, false> k;
  ASSERT_TRUE(k.make(rng, CostParams{}, false, auvplan::Dims{40, 20, 1}, 0.0));
  auto& pl = *k.planner;
  ASSERT_EQ(pl.set_goal(Cell{37, 11, 0}), Status::kOk);
  ASSERT_EQ(pl.set_start(Cell{1, 2, 0}), Status::kOk);
  ASSERT_EQ(pl.plan(), Status::kOk);
  std::vector<std::uint32_t> path(pl.path_size());
  for (std::uint32_t i = 0; i < pl.path_size(); ++i) path[i] = pl.grid().index(pl.path_cell(i));
  const auto n = static_cast<std::uint32_t>(path.size());
  std::vector<double> scratch(n);
  std::vector<std::uint32_t> keep(n);
  std::uint32_t count = 0;
  ASSERT_EQ(
      auvplan::prune_waypoints(pl.grid(), pl.cost(), path.data(), n, auvplan::Moves<2>::kCount, 0.0,
                               scratch.data(), keep.data(), n, count),
      Status::kOk);
  EXPECT_EQ(count, 2U);
  const std::uint32_t ends[2] = {path.front(), path.back()};
  PathMetrics m;
  ASSERT_EQ(auvplan::flown_metrics(pl.grid(), pl.cost(), ends, 2, auvplan::Moves<2>::kCount, m),
            Status::kOk);
  EXPECT_NEAR(m.L, std::sqrt(36.0 * 36.0 + 9.0 * 9.0), 1e-12);
  EXPECT_NEAR(m.cost, m.L, 1e-12);
  EXPECT_EQ(m.turn, 0.0);
}

TEST(Waypoints, BadArguments) {
  Rng rng(2);
  Case<2, false> k;
  ASSERT_TRUE(k.make(rng, CostParams{}, false, auvplan::Dims{5, 5, 1}, 0.0));
  const auto& g = k.planner->grid();
  const std::uint32_t path[3] = {g.index(Cell{0, 0, 0}), g.index(Cell{1, 0, 0}),
                                 g.index(Cell{2, 0, 0})};
  double scratch[3];
  std::uint32_t keep[3];
  std::uint32_t count = 7;
  const auto& c = k.planner->cost();
  EXPECT_EQ(auvplan::prune_waypoints(g, c, path, 0, 8, 0.0, scratch, keep, 3, count),
            Status::kInvalidArgument);
  EXPECT_EQ(count, 0U);
  EXPECT_EQ(auvplan::prune_waypoints(g, c, path, 3, 8, -0.1, scratch, keep, 3, count),
            Status::kInvalidArgument);
  EXPECT_EQ(auvplan::prune_waypoints(g, c, path, 3, 8, std::nan(""), scratch, keep, 3, count),
            Status::kInvalidArgument);
  EXPECT_EQ(auvplan::prune_waypoints(g, c, path, 3, 8, 0.0, scratch, keep, 1, count),
            Status::kCapacityExceeded);
  EXPECT_EQ(auvplan::prune_waypoints(g, c, path, 3, 8, 0.0, scratch, keep, 2, count), Status::kOk);
  EXPECT_EQ(count, 2U);
  EXPECT_FALSE(auvplan::segment_clear(g, c, Cell{0, 0, 0}, Cell{5, 0, 0}));  // outside
}

}  // namespace
