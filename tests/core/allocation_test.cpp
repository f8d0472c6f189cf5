// "No allocation after initialisation, ever" (docs/design.md, "Memory"), checked:
// this executable links the counting allocator (tests/support/
// counting_alloc.h: every global operator new / delete and, on glibc or
// under ASan, the malloc family). The planner and its arena are built first
// (allocation allowed); then planning, map changes, replans, start moves,
// step slicing and new goals run; the counters must not move meanwhile.
//
// While that runs nothing here may allocate either, so no gtest macro runs
// then: outcomes are collected in plain variables and asserted after.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

// Eigen's own check (EIGEN_RUNTIME_NO_MALLOC, set by CMake) reports through
// eigen_assert, which NDEBUG turns off; record its verdict instead.
namespace {
std::atomic<int> g_eigen_violations{0};
}  // namespace
#define eigen_assert(x)                        \
  do {                                         \
    if (!(x)) g_eigen_violations.fetch_add(1); \
  } while (false)

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "support/counting_alloc.h"
#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "allocation_test must be compiled with -DEIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan_test::Rng;

using Counts = auvplan_test::AllocCounts;
Counts counts() { return auvplan_test::alloc_counts(); }

// Everything observed with the flag up, asserted once it is down.
struct Outcome {
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  int eigen_violations = 0;
  int replans = 0;
  int ok = 0;
  int no_path = 0;
  int capacity = 0;
  int unexpected = 0;  // statuses no call here should return
  int slices = 0;
  int start_moves = 0;
  int goals = 0;
};

// The guarded section proper; a template so that 2D and 3D share it.
template <int kDim>
void exercise(GridPlanner<kDim>& planner, const Dims& dims, std::uint64_t seed, Outcome& out) {
  Rng rng(seed);
  auto random_cell = [&]() {
    return Cell{rng.range(0, dims.width - 1), rng.range(0, dims.height - 1),
                kDim == 3 ? rng.range(0, dims.depth - 1) : 0};
  };
  auto tally = [&](Status st) {
    ++out.replans;
    switch (st) {
      case Status::kOk: ++out.ok; break;
      case Status::kNoPath:
      case Status::kStartBlocked:
      case Status::kGoalBlocked: ++out.no_path; break;
      case Status::kCapacityExceeded: ++out.capacity; break;
      default: ++out.unexpected; break;
    }
  };
  Cell goal = random_cell();
  Cell start = random_cell();
  if (planner.set_goal(goal) != Status::kOk) ++out.unexpected;
  if (planner.set_start(start) != Status::kOk) ++out.unexpected;
  for (int i = 0; i < 1000; ++i) {
    const int kind = rng.range(0, 99);
    if (kind < 50) {
      const Cell c = random_cell();
      if (c != start && c != goal) {
        const bool blocked = planner.grid().at(c) == auvplan::Occupancy::kFree;
        if (planner.set_blocked(c, blocked) != Status::kOk) ++out.unexpected;
      }
    } else if (kind < 60) {
      const Cell lo = random_cell();
      const Cell hi{lo.x + rng.range(0, 3), lo.y + rng.range(0, 3),
                    kDim == 3 ? lo.z + rng.range(0, 3) : 0};
      if (planner.set_box(lo, hi, rng.chance(0.3)) != Status::kOk) ++out.unexpected;
    } else if (kind < 85 && planner.path_size() > 1) {
      const std::uint32_t k = planner.path_size() > 3 ? 3U : planner.path_size() - 1U;
      start = planner.path_cell(static_cast<std::uint32_t>(rng.range(1, static_cast<int>(k))));
      if (planner.set_start(start) != Status::kOk) ++out.unexpected;
      ++out.start_moves;
    } else if (kind < 95) {
      start = random_cell();
      if (planner.set_start(start) != Status::kOk) ++out.unexpected;
      ++out.start_moves;
    } else {
      goal = random_cell();
      if (planner.set_goal(goal) != Status::kOk) ++out.unexpected;
      ++out.goals;
    }
    if (rng.chance(0.5)) {
      tally(planner.plan());
    } else {
      Status st = Status::kInProgress;
      for (int n = 0; n < 100000 && st == Status::kInProgress; ++n) {
        st = planner.step(static_cast<std::uint32_t>(rng.range(1, 50)));
        ++out.slices;
      }
      tally(st);
    }
    if (out.capacity > 0 && rng.chance(0.5)) {
      (void)planner.set_goal(goal);  // a restart clears a queue overflow
    }
  }
}

template <int kDim>
Outcome guarded_run(const Dims& dims, double density, std::uint64_t seed) {
  // allocation allowed: the planner, its arena and the map
  PlannerConfig cfg;
  cfg.dims = dims;
  std::vector<std::uint8_t> memory(GridPlanner<kDim>::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  auto planner = std::make_unique<GridPlanner<kDim>>();
  Outcome out;
  if (planner->init(arena, cfg) != Status::kOk) {
    out.unexpected = 1000;
    return out;
  }
  Rng rng(seed ^ 0x5555U);
  for (int z = 0; z < dims.depth; ++z) {
    for (int y = 0; y < dims.height; ++y) {
      for (int x = 0; x < dims.width; ++x) {
        if (rng.chance(density)) (void)planner->set_blocked(Cell{x, y, z}, true);
      }
    }
  }

  // from here on, nothing may allocate
  Eigen::internal::set_is_malloc_allowed(false);
  const int eigen_before = g_eigen_violations.load();
  const Counts before = counts();
  exercise<kDim>(*planner, dims, seed, out);
  const Counts after = counts();
  out.eigen_violations = g_eigen_violations.load() - eigen_before;
  Eigen::internal::set_is_malloc_allowed(true);
  out.allocations = after.allocations - before.allocations;
  out.deallocations = after.deallocations - before.deallocations;
  return out;
}

void expect_clean(const Outcome& out) {
  EXPECT_EQ(out.allocations, 0U) << "heap allocations while planning";
  EXPECT_EQ(out.deallocations, 0U) << "heap deallocations while planning";
  EXPECT_EQ(out.eigen_violations, 0);
  EXPECT_EQ(out.unexpected, 0);
  // the run did what it says
  EXPECT_EQ(out.replans, 1000);
  EXPECT_GT(out.ok, 200);
  EXPECT_GT(out.slices, 300);
  EXPECT_GT(out.start_moves, 100);
  EXPECT_GT(out.goals, 10);
}

// The counters are live: an allocation in the window would be seen. (The
// pointers are volatile: a new/delete or malloc/free pair whose memory is
// never used may be left out by the compiler, C++14 [expr.new].)
TEST(Allocation, CountersSeeAllocations) {
  const Counts a = counts();
  int* volatile p = new int(3);
  const Counts b = counts();
  delete p;
  const Counts c = counts();
  EXPECT_EQ(b.allocations - a.allocations, 1U);
  EXPECT_EQ(c.deallocations - b.deallocations, 1U);
  // the aligned and nothrow forms too
  struct alignas(64) Wide {
    double v[8];
  };
  Wide* volatile w = new Wide();
  int* volatile n = new (std::nothrow) int[4];
  const Counts d = counts();
  delete w;
  delete[] n;
  const Counts e = counts();
  EXPECT_EQ(d.allocations - c.allocations, 2U);
  EXPECT_EQ(e.deallocations - d.deallocations, 2U);
  if (auvplan_test::alloc_counts_malloc()) {
    void* volatile m = std::malloc(10);
    const Counts f = counts();
    std::free(m);
    const Counts g = counts();
    EXPECT_EQ(f.allocations - e.allocations, 1U);
    EXPECT_EQ(g.deallocations - f.deallocations, 1U);
    const std::vector<double> v(100, 1.0);
    const double* volatile data = v.data();
    EXPECT_GT(counts().allocations, g.allocations);
    EXPECT_EQ(data[99], 1.0);
  } else {
    ADD_FAILURE() << "this build counts " << auvplan_test::alloc_counting_method()
                  << ": the malloc family is not checked";
  }
  // and so is Eigen's own check
  Eigen::internal::set_is_malloc_allowed(false);
  const int before = g_eigen_violations.load();
  {
    Eigen::VectorXd dynamic(16);
    dynamic.setZero();
  }
  const int seen = g_eigen_violations.load() - before;
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_GT(seen, 0);
}

TEST(Allocation, NoneWhilePlanning2D) { expect_clean(guarded_run<2>(Dims{96, 80, 1}, 0.2, 11)); }

TEST(Allocation, NoneWhilePlanning3D) { expect_clean(guarded_run<3>(Dims{20, 18, 16}, 0.15, 12)); }

}  // namespace
