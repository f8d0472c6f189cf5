// GridPlanner::sizing(SizingFit::kRecommended) on seeded random maps: no
// first plan or replan overflows it in any mode (2D / 3D, plain / lattice;
// 50 maps each, the peaks printed), the high-water marks Stats::queue_peak
// and path_peak match what step() showed, and the default queue is
// overflowed by a replan on one 3D map (recovered by a restart). Heavy:
// about 6 s on the host.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

namespace sizing_random_test {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::SizingFit;
using auvplan::Status;
using auvplan_test::Rng;

constexpr int kMaps = 50;
constexpr int kReplans = 8;

struct Peaks {
  std::uint32_t queue = 0;
  std::uint32_t queue_capacity = 0;
  std::uint32_t path = 0;
  std::uint32_t path_capacity = 0;
  std::uint32_t recoveries = 0;  ///< replans that overflowed and restarted
  std::uint32_t failures = 0;    ///< plans that ended in kCapacityExceeded
  int plans = 0;
};

// One random map in `P`'s mode, sized by `fit`: a first plan, then
// replans after the vehicle moves and cells near its path toggle; returns
// the marks (checked against what step() showed) and the overflows.
// `restart_ratio`: PlannerConfig::replan_restart_ratio (a replan that gives
// up for its raise work also ends an overflow before it happens).
template <class P>
Peaks random_run(const Dims& dims, std::uint64_t seed, SizingFit fit,
                 double restart_ratio = auvplan::PlannerConfig{}.replan_restart_ratio) {
  Rng rng(seed);
  CostParams params;
  params.c = rng.uniform() * 2.0;
  params.r_min = 0.5;
  params.r_max = 1.0 + rng.uniform() * 3.0;
  params.k = P::Graph::kHeadings > 1 ? 1.0 + rng.uniform() * 4.0 : 0.0;
  params.model = rng.chance(0.5) ? auvplan::CurrentModel::kEnergy : auvplan::CurrentModel::kNone;
  params.uniform_current = auvplan::Vec3(rng.uniform() * 0.4 - 0.2, rng.uniform() * 0.4 - 0.2, 0.0);
  auto sz = P::sizing(dims, fit, params);
  sz.config.replan_restart_ratio = restart_ratio;
  std::vector<std::uint8_t> memory(sz.bytes);
  Arena arena(memory.data(), memory.size());
  auto p = std::make_unique<P>();
  Peaks out;
  if (p->init(arena, sz.config, params) != Status::kOk) {
    ADD_FAILURE() << "init with sizing().bytes = " << sz.bytes << " failed";
    return out;
  }
  EXPECT_LE(arena.used(), sz.bytes);
  auto random_cell = [&] {
    return Cell{rng.range(0, dims.width - 1), rng.range(0, dims.height - 1),
                rng.range(0, dims.depth - 1)};
  };
  const double density = 0.05 + rng.uniform() * 0.25;
  Cell start = random_cell();
  const Cell goal = random_cell();
  for (int z = 0; z < dims.depth; ++z) {
    for (int y = 0; y < dims.height; ++y) {
      for (int x = 0; x < dims.width; ++x) {
        const Cell c{x, y, z};
        if (!(c == start) && !(c == goal) && rng.chance(density)) (void)p->set_blocked(c, true);
      }
    }
  }
  (void)p->set_goal(goal);
  int heading = P::kNoHeading;
  (void)p->set_start(start, heading);
  std::uint32_t seen_queue = 0;
  std::uint32_t seen_path = 0;
  for (int round = 0; round <= kReplans; ++round) {
    if (round > 0) {
      if (p->path_size() < 2) break;
      start = p->path_cell(1);
      heading = P::Graph::kHeadings > 1 ? p->graph().heading_of(p->path_index(1)) : P::kNoHeading;
      (void)p->set_start(start, heading);
      for (int t = 0; t < 4; ++t) {
        Cell c = random_cell();
        if (p->path_size() > 2 && rng.chance(0.75)) {
          c = p->path_cell(
              static_cast<std::uint32_t>(rng.range(1, static_cast<int>(p->path_size()) - 1)));
        }
        if (c == start || c == goal) continue;
        (void)p->set_blocked(c, p->grid().at(c) != auvplan::Occupancy::kBlocked);
      }
    }
    // in slices, reading the search's own mark after each one
    Status st = Status::kInProgress;
    while (st == Status::kInProgress) {
      st = p->step(500);
      if (p->stats().search.queue_high_water > seen_queue) {
        seen_queue = p->stats().search.queue_high_water;
      }
    }
    ++out.plans;
    if (st == Status::kOk && p->path_size() > seen_path) seen_path = p->path_size();
    if (st != Status::kOk) break;
  }
  const auto& s = p->stats();
  out.recoveries = s.recoveries;
  out.failures = s.capacity_failures;
  // a replan that overflows (or gives up for its raise work) restarts
  // within the same step(), so only queue_peak keeps its mark
  EXPECT_GE(s.queue_peak, seen_queue) << "seed " << seed;
  if (s.recoveries == 0U && s.repair_restarts == 0U) {
    EXPECT_EQ(s.queue_peak, seen_queue) << "seed " << seed;
  }
  EXPECT_GE(s.path_peak, seen_path) << "seed " << seed;
  out.queue = s.queue_peak;
  out.queue_capacity = s.search.queue_capacity;
  out.path = s.path_peak;
  out.path_capacity = s.path_capacity;
  return out;
}

template <class P>
void fits(const Dims& dims, std::uint64_t seed0, const char* mode, SizingFit fit) {
  Peaks worst;
  int plans = 0;
  for (int m = 0; m < kMaps; ++m) {
    const Peaks k = random_run<P>(dims, seed0 + static_cast<std::uint64_t>(m), fit);
    if (::testing::Test::HasFailure()) return;
    plans += k.plans;
    EXPECT_EQ(k.recoveries, 0U) << "seed " << seed0 + static_cast<std::uint64_t>(m);
    EXPECT_EQ(k.failures, 0U) << "seed " << seed0 + static_cast<std::uint64_t>(m);
    EXPECT_LT(k.queue, k.queue_capacity);
    EXPECT_LT(k.path, k.path_capacity);
    if (k.queue > worst.queue) worst.queue = k.queue;
    if (k.path > worst.path) worst.path = k.path;
    worst.queue_capacity = k.queue_capacity;
    worst.path_capacity = k.path_capacity;
  }
  const std::uint32_t def = P::queue_capacity_for(auvplan::PlannerConfig{dims});
  std::printf(
      "%s %dx%dx%d, %d plans: queue peak %u of %u (%.0f %%; default %u), path peak %u of %u\n",
      mode, dims.width, dims.height, dims.depth, plans, worst.queue, worst.queue_capacity,
      100.0 * worst.queue / worst.queue_capacity, def, worst.path, worst.path_capacity);
}

// Maps large enough that the default queue is a fraction of the states
// (not its 4096-entry floor or the whole state space).
TEST(SizingRandom, RecommendedFitsRandomMaps2DPlain) {
  fits<GridPlanner<2, CostModel<2>, false>>(Dims{240, 240, 1}, 100, "2D plain",
                                            SizingFit::kRecommended);
}
TEST(SizingRandom, RecommendedFitsRandomMaps3DPlain) {
  fits<GridPlanner<3, CostModel<3>, false>>(Dims{40, 40, 36}, 200, "3D plain",
                                            SizingFit::kRecommended);
}
TEST(SizingRandom, RecommendedFitsRandomMaps2DLattice) {
  fits<GridPlanner<2, CostModel<2>, true>>(Dims{40, 40, 1}, 300, "2D lattice",
                                           SizingFit::kRecommended);
}
TEST(SizingRandom, RecommendedFitsRandomMaps3DLattice) {
  fits<GridPlanner<3, CostModel<3>, true>>(Dims{14, 14, 8}, 400, "3D lattice",
                                           SizingFit::kRecommended);
}

// The default queue is not enough for one of the maps above: a replan
// overflows it, restarts by itself and then fits (queue_peak says so). The
// replan is kept from giving up earlier for its raise work (ratio 0).
// Seed 222 is the first of the seeds above whose default run overflows (it
// was 204 until the move-floor heuristic made that search narrower).
TEST(SizingRandom, DefaultQueueOverflowsAReplanOnA3DMap) {
  using P = GridPlanner<3, CostModel<3>, false>;
  const std::uint64_t seed = 222;
  const Peaks k = random_run<P>(Dims{40, 40, 36}, seed, SizingFit::kDefault, 0.0);
  EXPECT_EQ(k.queue, k.queue_capacity);
  EXPECT_EQ(k.queue_capacity, P::queue_capacity_for(auvplan::PlannerConfig{Dims{40, 40, 36}}));
  EXPECT_GE(k.recoveries, 1U);
  EXPECT_EQ(k.failures, 0U);
  const Peaks r = random_run<P>(Dims{40, 40, 36}, seed, SizingFit::kRecommended, 0.0);
  EXPECT_LT(r.queue, r.queue_capacity);
  EXPECT_EQ(r.recoveries, 0U);
}

}  // namespace sizing_random_test
