// No heap after construction: the counting allocator (tests/support/
// counting_alloc.h) counts every global operator new/delete variant and the
// malloc family, and while it counts the planners plan, take 300 map
// changes, current updates, vehicle moves and replans in each mode (plain,
// greedy, lattice), in 2D and 3D, with the energy and paper models.
// Failures go into plain variables while counting; the assertions come
// afterwards. Built with EIGEN_RUNTIME_NO_MALLOC as well.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <new>
#include <vector>
#include <Eigen/Core>

#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "cost_scenario.h"
#include "support/counting_alloc.h"

namespace auvplan_test {
namespace {

using auvplan::Cell;
using auvplan::Status;
using auvplan::Vec3;

struct Outcome {
  std::uint64_t allocations = 0;
  std::uint64_t frees = 0;
  int bad_status = 0;  ///< a call refused (not kOk / kNoPath / kGoalBlocked)
  int plans_ok = 0;
  int plans_no_path = 0;
  int moves = 0;
  int by_status[16] = {};  ///< refused calls by status code
  std::uint32_t queue_high_water = 0;
  std::uint32_t queue_capacity = 0;
};

template <int kDim, bool kLattice>
Outcome run(auvplan::CurrentModel model, double k, std::uint64_t seed) {
  auvplan::PlannerConfig cfg;
  cfg.dims = kDim == 2 ? auvplan::Dims{40, 32, 1} : auvplan::Dims{12, 11, 10};
  cfg.corner_cutting = false;
  // a queue entry per state: the default (states / 4 for the lattice) is
  // too small for lattice replans on this small 3D grid (high water ~50% of
  // the states), and an overflow here would hide the allocation check
  cfg.queue_capacity = CorePlanner<kDim, kLattice>::P::states_for(cfg);
  auvplan::CostParams p;
  p.c = 0.5;
  p.r_max = 2.5;
  p.k = k;
  p.turn_mode = kLattice ? auvplan::TurnMode::kLattice : auvplan::TurnMode::kGreedy;
  p.a = 1.0;
  p.model = model;
  p.per_cell_current = true;
  CorePlanner<kDim, kLattice> planner;  // all allocation happens here
  Outcome out;
  if (planner.init(cfg, p) != Status::kOk) {
    out.bad_status = 1000;
    return out;
  }
  CostRng rng(seed);
  const Cell goal{cfg.dims.width - 2, cfg.dims.height - 2, kDim == 2 ? 0 : cfg.dims.depth - 2};
  Cell here{1, 1, kDim == 2 ? 0 : 1};
  auto random_cell = [&]() {
    return Cell{rng.range(0, cfg.dims.width - 1), rng.range(0, cfg.dims.height - 1),
                kDim == 2 ? 0 : rng.range(0, cfg.dims.depth - 1)};
  };
  auto tally = [&](Status st) {
    if (st == Status::kOk) {
      ++out.plans_ok;
    } else if (st == Status::kNoPath || st == Status::kGoalBlocked) {
      ++out.plans_no_path;
    } else {
      ++out.bad_status;
      ++out.by_status[static_cast<int>(st) & 15];
    }
  };
  auto expect_ok = [&](Status st) {
    if (st != Status::kOk) {
      ++out.bad_status;
      ++out.by_status[static_cast<int>(st) & 15];
    }
  };

  Eigen::internal::set_is_malloc_allowed(false);
  // ---- no allocation from here ----
  const AllocationCounter counter;
  for (int y = 0; y < cfg.dims.height; ++y) {
    for (int x = 0; x < cfg.dims.width; ++x) {
      for (int z = 0; z < cfg.dims.depth; ++z) {
        const Vec3 w =
            auvplan::fields::rankine_vortex(Vec3(x, y, z), Vec3(15.0, 12.0, 0.0), 5.0, 0.6);
        expect_ok(planner->set_current(Cell{x, y, z}, w));
      }
    }
  }
  expect_ok(planner->set_goal(goal));
  expect_ok(planner->set_start(here));
  tally(planner->plan());
  bool last_plan_ok = true;
  int heading = auvplan::Moves<kDim>::kCount;
  for (int change = 0; change < 300; ++change) {
    const int kind = rng.range(0, 9);
    const bool fresh = last_plan_ok;  // drive only on a path planned after the last change
    last_plan_ok = false;
    if (kind <= 3) {
      const Cell c = random_cell();
      if (c != here && c != goal) expect_ok(planner->set_blocked(c, rng.chance(0.6)));
    } else if (kind <= 5) {
      const Cell lo = random_cell();
      const Cell hi{lo.x + 1, lo.y + 2, kDim == 2 ? 0 : lo.z + 1};
      const bool covers = here.x >= lo.x && here.x <= hi.x && here.y >= lo.y && here.y <= hi.y &&
                          here.z >= lo.z && here.z <= hi.z;
      if (!covers) expect_ok(planner->set_box(lo, hi, rng.chance(0.5)));
    } else if (kind <= 7) {
      const Vec3 w(rng.uniform(-0.7, 0.7), rng.uniform(-0.7, 0.7),
                   kDim == 2 ? 0.0 : rng.uniform(-0.2, 0.2));
      expect_ok(planner->set_current(random_cell(), w));
    } else if (fresh && planner->path_size() > 1 && here != goal) {
      const Cell next = planner->path_cell(1);
      heading = auvplan::Moves<kDim>::index_of(next.x - here.x, next.y - here.y, next.z - here.z);
      if (heading < 0) {
        ++out.bad_status;
        heading = auvplan::Moves<kDim>::kCount;
      } else {
        here = next;
        ++out.moves;
        expect_ok(planner->set_start(here, heading));
      }
    }
    if (change % 3 == 0) {
      // a sliced replan, the way a control loop runs it
      Status st = Status::kInProgress;
      for (int slice = 0; slice < 100000 && st == Status::kInProgress; ++slice)
        st = planner->step(64);
      tally(st);
      last_plan_ok = st == Status::kOk;
    }
  }
  tally(planner->plan());
  out.allocations = counter.count();
  out.frees = counter.deallocations();
  // ---- allocation allowed again ----
  Eigen::internal::set_is_malloc_allowed(true);
  out.queue_high_water = planner->stats().search.queue_high_water;
  out.queue_capacity = planner->stats().search.queue_capacity;
  return out;
}

void check(const Outcome& o, const char* what) {
  EXPECT_EQ(o.allocations, 0U) << what;
  EXPECT_EQ(o.frees, 0U) << what;
  EXPECT_EQ(o.bad_status, 0) << what;
  for (int i = 0; i < 16; ++i) {
    if (o.by_status[i] != 0) {
      ADD_FAILURE() << what << ": " << o.by_status[i] << " x "
                    << auvplan::status_name(static_cast<Status>(i));
    }
  }
  std::cout << "[figures] alloc " << what << " plans_ok=" << o.plans_ok
            << " no_path=" << o.plans_no_path << " moves=" << o.moves
            << " queue_high_water=" << o.queue_high_water << "/" << o.queue_capacity << "\n";
  EXPECT_GT(o.plans_ok, 10) << what << " (the scenario should mostly have paths)";
}

TEST(CostAlloc, CounterWorks) {
  std::uint64_t counted = 0;
  std::uint64_t freed = 0;
  {
    const AllocationCounter counter;
    // volatile: the compiler may drop an allocation whose memory is unused
    void* volatile p = std::malloc(16);
    int* volatile q = new int(3);
    counted = counter.count();
    delete q;
    std::free(p);
    freed = counter.deallocations();
  }
  ASSERT_TRUE(alloc_counts_malloc()) << alloc_counting_method();
  EXPECT_EQ(counted, 2U);
  EXPECT_EQ(freed, 2U);
}

TEST(CostAlloc, NoHeapAfterInit) {
  using auvplan::CurrentModel;
  for (const CurrentModel model : {CurrentModel::kEnergy, CurrentModel::kPaper}) {
    const std::uint64_t s = model == CurrentModel::kEnergy ? 11U : 23U;
    check(run<2, false>(model, 0.0, s + 1), "plain 2D");
    check(run<2, false>(model, 1.0, s + 2), "greedy 2D");
    check(run<2, true>(model, 1.0, s + 3), "lattice 2D");
    check(run<3, false>(model, 0.0, s + 4), "plain 3D");
    check(run<3, false>(model, 1.0, s + 5), "greedy 3D");
    check(run<3, true>(model, 1.0, s + 6), "lattice 3D");
  }
}

}  // namespace
}  // namespace auvplan_test
