// No sticky failure: replans that overflowed the default queue on the old
// planner (issue cases), each checked against a fresh planner on the same
// map, start, heading and goal. A replan may report kCapacityExceeded only
// when the fresh planner does too; otherwise it must find the fresh plan's
// cost.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "owned_planner.h"
#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan_test::Rng;

using auvplan_test::Owned;  // owned_planner.h

// A fresh planner on `src`'s map, start (and heading) and goal.
template <class P>
Status fresh_plan(const P& src, const PlannerConfig& cfg, const typename P::CostParams& params,
                  const Cell& goal, const Cell& start, int heading, double& cost) {
  Owned<P> f;
  if (f.init(cfg, params) != Status::kOk) return Status::kInvalidArgument;
  const Dims& d = cfg.dims;
  for (std::int32_t z = 0; z < d.depth; ++z) {
    for (std::int32_t y = 0; y < d.height; ++y) {
      for (std::int32_t x = 0; x < d.width; ++x) {
        const Cell c{x, y, z};
        if (src.grid().at(c) == auvplan::Occupancy::kBlocked) (void)f.p->set_blocked(c, true);
      }
    }
  }
  (void)f.p->set_goal(goal);
  (void)f.p->set_start(start, heading);
  const Status st = f.p->plan();
  cost = f.p->start_cost();
  return st;
}

// 2D 30x30 lattice (threat and steering terms, 10 % obstacles), a vehicle
// moving one cell along its path per round, 3 random cell toggles per move.
// With the old default queue (states / 2, sized on first plans) and no
// recovery, 10 of these 25 seeds hit kCapacityExceeded where a fresh
// planner succeeded.
// Runs the lattice scenario; `queue` 0 is the default. Returns the largest
// queue size any replan reached (the first plan excluded).
std::uint32_t lattice_toggles(std::uint32_t queue, int& replans, int& mismatches) {
  using P = GridPlanner<2, CostModel<2>, true>;
  std::uint32_t high_water = 0;
  for (std::uint64_t seed = 1; seed <= 25; ++seed) {
    Rng rng(seed * 7919U + 13U);
    PlannerConfig cfg;
    cfg.dims = Dims{30, 30, 1};
    cfg.queue_capacity = queue;
    CostParams params;
    params.c = 1.0;
    params.r_min = 0.0;
    params.r_max = 2.0;
    params.k = 5.0;
    const double density = 0.1;
    Owned<P> o;
    if (o.init(cfg, params) != Status::kOk) return 0;
    P& p = *o.p;
    const Cell goal{29, 29, 0};
    Cell start{0, 0, 0};
    int heading = P::kNoHeading;
    for (int y = 0; y < 30; ++y) {
      for (int x = 0; x < 30; ++x) {
        const Cell c{x, y, 0};
        if (rng.chance(density) && !(c == goal) && !(c == start)) (void)p.set_blocked(c, true);
      }
    }
    (void)p.set_goal(goal);
    (void)p.set_start(start, heading);
    Status st = p.plan();
    for (int round = 0; round < 60 && st == Status::kOk && p.path_size() > 1; ++round) {
      // move one cell along the path
      const Cell next = p.path_cell(1);
      heading = auvplan::Moves<2>::index_of(next.x - start.x, next.y - start.y, 0);
      start = next;
      (void)p.set_start(start, heading);
      if (start == goal) break;
      for (int t = 0; t < 3; ++t) {
        const Cell c{rng.range(0, 29), rng.range(0, 29), 0};
        if (c == goal || c == start) continue;
        (void)p.set_blocked(c, p.grid().at(c) != auvplan::Occupancy::kBlocked);
      }
      p.reset_queue_high_water();
      st = p.plan();
      if (p.stats().search.queue_high_water > high_water) {
        high_water = p.stats().search.queue_high_water;
      }
      ++replans;
      double ref_cost = 0.0;
      const Status ref = fresh_plan(p, cfg, params, goal, start, heading, ref_cost);
      const bool same = st == ref && (st != Status::kOk || std::fabs(p.start_cost() - ref_cost) <=
                                                               1e-9 * (1.0 + ref_cost));
      if (!same) {
        ++mismatches;
        ADD_FAILURE() << "seed " << seed << " round " << round << ": replan "
                      << auvplan::status_name(st) << " cost " << p.start_cost() << ", fresh "
                      << auvplan::status_name(ref) << " cost " << ref_cost << " (queue high water "
                      << p.stats().search.queue_high_water << " of "
                      << p.stats().search.queue_capacity << ")";
        break;
      }
    }
  }
  return high_water;
}

TEST(ReplanRecovery, Lattice2DTogglesPerMove) {
  int replans = 0;
  int mismatches = 0;
  (void)lattice_toggles(0, replans, mismatches);
  EXPECT_GT(replans, 500);
  EXPECT_EQ(mismatches, 0);
}

// The replan high-water mark of the same runs with a queue as large as the
// state space (printed; docs/design.md quotes it): what a default must hold
// for replans to never need the recovery.
TEST(ReplanRecovery, Lattice2DReplanHighWater) {
  using P = GridPlanner<2, CostModel<2>, true>;
  PlannerConfig cfg;
  cfg.dims = Dims{30, 30, 1};
  const std::uint32_t states = P::states_for(cfg);
  int replans = 0;
  int mismatches = 0;
  const std::uint32_t hw = lattice_toggles(states, replans, mismatches);
  EXPECT_EQ(mismatches, 0);
  std::printf("lattice 2D 30x30: replan queue high water %u of %u states (%.3f), default %u\n", hw,
              states, static_cast<double>(hw) / states, P::queue_capacity_for(PlannerConfig{cfg}));
  EXPECT_GT(hw, 0U);
}

}  // namespace

// Plain 3D 128x128x32, 20 % obstacles, threat r_max 1.5, default queue (one
// entry per 16 cells): rounds of ordinary replanning (free a blocked cell,
// block a free one near the path, move one cell along it). The old planner
// overflowed the queue in round 98 (a fresh plan fits) and then stayed at
// kCapacityExceeded.
TEST(ReplanRecovery, Plain3DRoundsOfReplanning) {
  using P = GridPlanner<3, CostModel<3>, false>;
  CostParams params;
  params.c = 1.0;
  params.r_max = 1.5;
  PlannerConfig cfg;
  cfg.dims = Dims{128, 128, 32};
  Owned<P> o;
  ASSERT_EQ(o.init(cfg, params), Status::kOk);
  P& p = *o.p;
  Rng rng(20261215U);
  const Cell goal{120, 120, 28};
  Cell start{4, 4, 3};
  for (int z = 0; z < 32; ++z) {
    for (int y = 0; y < 128; ++y) {
      for (int x = 0; x < 128; ++x) {
        const Cell c{x, y, z};
        if (rng.chance(0.2) && !(c == goal) && !(c == start)) (void)p.set_blocked(c, true);
      }
    }
  }
  ASSERT_EQ(p.set_goal(goal), Status::kOk);
  ASSERT_EQ(p.set_start(start), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  int rounds = 0;
  std::uint32_t high_water = 0;
  for (; rounds < 200 && p.path_size() > 3; ++rounds) {
    // free a random blocked cell
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Cell c{rng.range(0, 127), rng.range(0, 127), rng.range(0, 31)};
      if (p.grid().at(c) == auvplan::Occupancy::kBlocked) {
        (void)p.set_blocked(c, false);
        break;
      }
    }
    // block a free cell next to the path ahead
    const auto k = static_cast<std::uint32_t>(rng.range(2, static_cast<int>(p.path_size()) - 2));
    const Cell on = p.path_cell(k);
    const Cell c{on.x + rng.range(-1, 1), on.y + rng.range(-1, 1), on.z + rng.range(-1, 1)};
    if (p.grid().in_bounds(c) && !(c == goal)) (void)p.set_blocked(c, true);
    start = p.path_cell(1);
    ASSERT_EQ(p.set_start(start), Status::kOk);
    p.reset_queue_high_water();
    const Status st = p.plan();
    if (p.stats().search.queue_high_water > high_water)
      high_water = p.stats().search.queue_high_water;
    if (st != Status::kOk) {
      double ref_cost = 0.0;
      const Status ref = fresh_plan(p, cfg, params, goal, start, P::kNoHeading, ref_cost);
      ASSERT_EQ(st, ref) << "round " << rounds << ": replan " << auvplan::status_name(st)
                         << ", fresh plan " << auvplan::status_name(ref) << " (queue high water "
                         << p.stats().search.queue_high_water << " of "
                         << p.stats().search.queue_capacity << ")";
      if (ref != Status::kOk) break;
    }
  }
  std::printf(
      "plain 3D 128x128x32: replan queue high water %u of %u cells (%.4f), queue %u, "
      "recoveries %u\n",
      high_water, P::states_for(cfg), static_cast<double>(high_water) / P::states_for(cfg),
      p.stats().search.queue_capacity, p.stats().recoveries);
  EXPECT_GE(rounds, 100);
}
