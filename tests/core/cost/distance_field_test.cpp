// DistanceField against brute force: after random block/free sequences
// (single cells and boxes, one or many noted before a repair, repaired in
// slices of 1, 2, 7 or unbounded units, notes between slices) every cell
// holds d^2 to the nearest obstacle exactly when d <= r_max and kFar beyond,
// in 2D and 3D, for integer and non-integer r_max; a repair changes only
// cells within r_max of a changed cell, reports every cell it changed and
// keeps to its budget; seed and queue overflow rebuild; arena sizing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/distance_field.h>
#include <auvplan/core/grid.h>
#include <auvplan/core/grid_planner.h>

#include "cost_scenario.h"
#include "distance_field_standalone.h"

namespace auvplan_test {
namespace {

using auvplan::Cell;
using auvplan::Dims;
using auvplan::Status;

/// Random blocks and frees (single cells and small boxes); `batch` changes
/// are noted before one repair in slices of `slice` units.
template <int kDim>
void run_standalone(const Dims& dims, double r_max, std::uint64_t seed, int changes, int batch,
                    std::uint32_t slice, double density = 0.0) {
  Standalone<kDim> s(dims, r_max);
  ASSERT_TRUE(s.ok());
  CostRng rng(seed);
  auto random_cell = [&]() {
    return Cell{rng.range(0, dims.width - 1), rng.range(0, dims.height - 1),
                kDim == 2 ? 0 : rng.range(0, dims.depth - 1)};
  };
  if (density > 0.0) {
    s.for_each_cell([&](const Cell& c) {
      if (rng.chance(density)) (void)s.set(c, true);
    });
    std::string why;
    ASSERT_EQ(s.repair(slice, why), 0) << why;
  }
  for (int n = 0; n < changes; ++n) {
    for (int b = 0; b < batch; ++b) {
      const bool block = rng.chance(0.55);
      if (rng.chance(0.7)) {
        (void)s.set(random_cell(), block);
      } else {
        const Cell a = random_cell();
        const int ez = kDim == 2 ? 0 : rng.range(0, 2);
        const int ey = rng.range(0, 2);
        for (int z = a.z; z <= a.z + ez && z < dims.depth; ++z) {
          for (int y = a.y; y <= a.y + ey && y < dims.height; ++y) {
            for (int x = a.x; x <= a.x + 2 && x < dims.width; ++x)
              (void)s.set(Cell{x, y, z}, block);
          }
        }
      }
    }
    std::string why;
    ASSERT_EQ(s.repair(slice, why), 0) << "r_max=" << r_max << " change " << n << ":" << why;
    std::string first;
    ASSERT_EQ(s.mismatches(first), 0)
        << "r_max=" << r_max << " seed=" << seed << " after change " << n << ": " << first
        << " (rebuilds " << s.field().rebuilds() << ")";
  }
}

TEST(CostDistanceField, Standalone2D) {
  const double radii[] = {0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.2, 15.0};
  std::uint64_t seed = 0xD15D0002ULL;
  for (const double r : radii) run_standalone<2>(Dims{21, 17, 1}, r, seed++, 160, 1, 1000000);
}

TEST(CostDistanceField, Standalone3D) {
  const double radii[] = {0.0, 1.0, 1.7320508, 2.5, 3.0, 4.5};
  std::uint64_t seed = 0xD15D0003ULL;
  for (const double r : radii) run_standalone<3>(Dims{8, 8, 7}, r, seed++, 100, 1, 1000000);
}

// Many changes queued before one repair, repaired in slices of 1, 2 and 7
// units, on sparse and dense maps.
TEST(CostDistanceField, QueuedAndSliced2D) {
  const double radii[] = {1.0, 2.5, 4.0, 7.3, 12.9, 13.0, 15.0};
  const std::uint32_t slices[] = {1, 2, 7};
  std::uint64_t seed = 0xD15D1002ULL;
  for (const double r : radii) {
    for (const std::uint32_t sl : slices) {
      run_standalone<2>(Dims{34, 29, 1}, r, seed++, 25, 6, sl, 0.0);
      run_standalone<2>(Dims{34, 29, 1}, r, seed++, 25, 6, sl, 0.15);
    }
  }
}

TEST(CostDistanceField, QueuedAndSliced3D) {
  const double radii[] = {1.0, 1.7320508, 3.0, 5.5, 7.0, 9.9};
  const std::uint32_t slices[] = {1, 2, 7};
  std::uint64_t seed = 0xD15D1003ULL;
  for (const double r : radii) {
    for (const std::uint32_t sl : slices) {
      run_standalone<3>(Dims{14, 12, 11}, r, seed++, 12, 5, sl, 0.0);
      run_standalone<3>(Dims{14, 12, 11}, r, seed++, 12, 5, sl, 0.1);
    }
  }
}

// Notes that arrive while a repair is half done (the planner notes changes
// between slices).
template <int kDim>
void run_interleaved(const Dims& dims, double r_max, std::uint64_t seed, double density) {
  Standalone<kDim> s(dims, r_max);
  ASSERT_TRUE(s.ok());
  CostRng rng(seed);
  s.for_each_cell([&](const Cell& c) {
    if (rng.chance(density)) (void)s.set(c, true);
  });
  std::string why;
  ASSERT_EQ(s.repair(1000000, why), 0) << why;
  for (int n = 0; n < 300; ++n) {
    const Cell c{rng.range(0, dims.width - 1), rng.range(0, dims.height - 1),
                 kDim == 2 ? 0 : rng.range(0, dims.depth - 1)};
    const bool blocked = s.grid().blocked(s.grid().index(c));
    (void)s.set(c, !blocked);
    (void)s.field().repair(static_cast<std::uint32_t>(rng.range(0, 40)), [](std::uint32_t) {});
  }
  ASSERT_EQ(s.repair(3, why), 0) << why;
  std::string first;
  ASSERT_EQ(s.mismatches(first), 0) << "r_max=" << r_max << " seed=" << seed << ": " << first;
}

// Seed 0xD15D2008 (2D, r_max 15) caught a cell blocked and freed again
// before its blocked seed ran: it kept its old value and took no offers.
TEST(CostDistanceField, NotesBetweenSlices) {
  std::uint64_t seed = 0xD15D2000ULL;
  for (int rep = 0; rep < 6; ++rep) {
    for (const double r : {1.5, 3.0, 6.0, 13.5, 15.0}) {
      run_interleaved<2>(Dims{30, 26, 1}, r, seed++, 0.05);
      run_interleaved<2>(Dims{30, 26, 1}, r, seed++, 0.3);
    }
    for (const double r : {1.5, 3.0, 7.5, 10.0}) {
      run_interleaved<3>(Dims{13, 12, 10}, r, seed++, 0.04);
      run_interleaved<3>(Dims{13, 12, 10}, r, seed++, 0.25);
    }
  }
}

// More changes than the seed store holds: the sliced rebuild takes over and
// the result is still exact.
TEST(CostDistanceField, SeedOverflowRebuilds) {
  using DF = auvplan::DistanceField<2>;
  Standalone<2> s(Dims{70, 40, 1}, 3.5);
  ASSERT_TRUE(s.ok());
  CostRng rng(0xD15D3000ULL);
  int noted = 0;
  while (noted <= static_cast<int>(DF::kSeedCapacity) + 10) {
    if (s.set(Cell{rng.range(0, 69), rng.range(0, 39), 0}, rng.chance(0.7))) ++noted;
  }
  std::string why;
  ASSERT_EQ(s.repair(5, why), 0) << why;
  EXPECT_GE(s.field().rebuilds(), 2U);  // the one of init() and the overflow
  std::string first;
  ASSERT_EQ(s.mismatches(first), 0) << first;
}

// Many far-apart changes in one batch (each seed's wave is drained before
// the next seed starts, so the work queue holds about one ball).
TEST(CostDistanceField, LargeBatch3D) {
  Standalone<3> s(Dims{40, 40, 30}, 6.0);
  ASSERT_TRUE(s.ok());
  for (int z = 2; z < 28; z += 3) {
    for (int y = 2; y < 38; y += 9) {
      for (int x = 2; x < 38; x += 9) (void)s.set(Cell{x, y, z}, true);
    }
  }
  std::string why;
  ASSERT_EQ(s.repair(64, why), 0) << why;
  std::string first;
  ASSERT_EQ(s.mismatches(first), 0) << first;
  for (int z = 2; z < 28; z += 3) {
    for (int y = 2; y < 38; y += 9) {
      for (int x = 2; x < 38; x += 9) (void)s.set(Cell{x, y, z}, false);
    }
  }
  ASSERT_EQ(s.repair(64, why), 0) << why;
  ASSERT_EQ(s.mismatches(first), 0) << first;
}

// 4x4x4 boxes added and removed at random places, with single cells and a
// sparse background, on a grid large enough for the r_max 7.5 and 15 balls
// (corrections stamped and read, the obstacle-free region check and its
// no-pull shortcut, several waves in the bucket queue at once), repaired in
// slices of 1 and unbounded units. The reference is brute force over the
// list of obstacles. Slices of 1 caught a pull left half done by the last
// queue entry: repair_pending() was false and the cell stayed kFar.
void run_boxes3(double r_max, std::uint64_t seed, double density, std::uint32_t slice) {
  const Dims dims{26, 24, 22};
  Standalone<3> s(dims, r_max);
  ASSERT_TRUE(s.ok());
  CostRng rng(seed);
  std::string why;
  if (density > 0.0) {
    s.for_each_cell([&](const Cell& c) {
      if (rng.chance(density)) (void)s.set(c, true);
    });
    ASSERT_EQ(s.repair(slice, why), 0) << why;
  }
  const double r2 = std::floor(r_max * r_max + 1e-9);
  for (int n = 0; n < 8; ++n) {
    const Cell lo{rng.range(0, dims.width - 4), rng.range(0, dims.height - 4),
                  rng.range(0, dims.depth - 4)};
    const bool block = n % 2 == 0 || rng.chance(0.3);
    for (int z = lo.z; z < lo.z + 4; ++z)
      for (int y = lo.y; y < lo.y + 4; ++y)
        for (int x = lo.x; x < lo.x + 4; ++x) (void)s.set(Cell{x, y, z}, block);
    for (int k = rng.range(0, 3); k > 0; --k) {
      const Cell c{rng.range(0, dims.width - 1), rng.range(0, dims.height - 1),
                   rng.range(0, dims.depth - 1)};
      (void)s.set(c, !s.grid().blocked(s.grid().index(c)));
    }
    ASSERT_EQ(s.repair(slice, why), 0) << "r_max=" << r_max << " change " << n << ":" << why;
    std::vector<Cell> obstacles;
    s.for_each_cell([&](const Cell& c) {
      if (s.grid().blocked(s.grid().index(c))) obstacles.push_back(c);
    });
    int bad = 0;
    std::string first;
    s.for_each_cell([&](const Cell& c) {
      long best = -1;
      for (const Cell& o : obstacles) {
        const long dx = c.x - o.x;
        const long dy = c.y - o.y;
        const long dz = c.z - o.z;
        const long d = dx * dx + dy * dy + dz * dz;
        if (best < 0 || d < best) best = d;
      }
      const int want = best < 0 || static_cast<double>(best) > r2 ? auvplan::DistanceField<3>::kFar
                                                                  : static_cast<int>(best);
      const int got = s.field().d2(s.grid().index(c));
      if (got != want && bad++ == 0) {
        first = "(" + std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.z) +
                ") got " + std::to_string(got) + " want " + std::to_string(want);
      }
    });
    ASSERT_EQ(bad, 0) << "r_max=" << r_max << " seed=" << seed << " slice=" << slice
                      << " after change " << n << ": " << first;
  }
}

TEST(CostDistanceField, BoxesAddedAndRemoved3D) {
  std::uint64_t seed = 0xD15D5003ULL;
  for (const double r : {3.0, 7.5, 15.0}) {
    for (const std::uint32_t sl : {1U, 0xFFFFFFFFU}) {
      run_boxes3(r, seed++, 0.0, sl);
      run_boxes3(r, seed++, 0.01, sl);
    }
  }
}

// Grid::any_blocked (the region check reads rows with it) against one bit
// at a time, on every run of a few rows of random bits.
TEST(CostDistanceField, GridAnyBlocked) {
  const Dims dims{37, 5, 3};
  std::vector<std::uint8_t> memory(auvplan::Grid<3>::bytes_required(dims));
  auvplan::Arena arena(memory.data(), memory.size());
  auvplan::Grid<3> g;
  ASSERT_EQ(g.init(arena, dims, false), Status::kOk);
  CostRng rng(0xD15D6003ULL);
  for (int round = 0; round < 4; ++round) {
    const double density = round == 0 ? 0.0 : 0.02 * round;
    for (int z = 0; z < dims.depth; ++z)
      for (int y = 0; y < dims.height; ++y)
        for (int x = 0; x < dims.width; ++x)
          (void)g.set_blocked(Cell{x, y, z}, rng.chance(density));
    const std::uint32_t first_row = g.index(Cell{0, 1, 1}) - 1U;  // includes a border cell
    for (std::uint32_t a = first_row; a < first_row + 120U; ++a) {
      for (std::uint32_t n = 0; n <= 90U; ++n) {
        bool want = false;
        for (std::uint32_t i = a; i < a + n; ++i) want |= g.blocked(i);
        ASSERT_EQ(g.any_blocked(a, n), want) << "first " << a << " count " << n;
      }
    }
  }
}

// The arena: bytes_required is enough; short by the work queue, init refuses.
TEST(CostDistanceField, ArenaSizing) {
  for (const double r : {0.0, 2.5, 15.0}) {
    const Dims d2{33, 21, 1};
    const std::size_t need2 =
        auvplan::Grid<2>::bytes_required(d2) + auvplan::DistanceField<2>::bytes_required(d2, r);
    EXPECT_TRUE(Standalone<2>(d2, r, need2).ok());
    const std::size_t queue2 = std::size_t{4} * auvplan::DistanceField<2>::queue_capacity(r);
    EXPECT_FALSE(Standalone<2>(d2, r, need2 - queue2).ok());
    const Dims d3{9, 8, 7};
    const std::size_t need3 =
        auvplan::Grid<3>::bytes_required(d3) + auvplan::DistanceField<3>::bytes_required(d3, r);
    EXPECT_TRUE(Standalone<3>(d3, r, need3).ok());
    const std::size_t queue3 = std::size_t{4} * auvplan::DistanceField<3>::queue_capacity(r);
    EXPECT_FALSE(Standalone<3>(d3, r, need3 - queue3).ok());
  }
}

// The same through the planner (set_blocked / set_box route the changes).
template <int kDim>
void run_through_planner(const Dims& dims, double r_max, std::uint64_t seed) {
  CorePlanner<kDim, false> p;
  auvplan::PlannerConfig cfg;
  cfg.dims = dims;
  auvplan::CostParams params;
  params.c = 0.5;
  params.r_max = r_max;
  ASSERT_EQ(p.init(cfg, params), Status::kOk);
  ASSERT_EQ(p->set_goal(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(p->set_start(Cell{dims.width - 1, dims.height - 1, dims.depth - 1}), Status::kOk);
  ref::LatticeReference reference(kDim, dims.width, dims.height, dims.depth, false, ref::Params{});
  CostRng rng(seed);
  for (int n = 0; n < 120; ++n) {
    const Cell lo{rng.range(0, dims.width - 1), rng.range(0, dims.height - 1),
                  kDim == 2 ? 0 : rng.range(0, dims.depth - 1)};
    const Cell hi{lo.x + rng.range(0, 3), lo.y + rng.range(0, 3),
                  kDim == 2 ? 0 : lo.z + rng.range(0, 2)};
    const bool block = rng.chance(0.55);
    ASSERT_EQ(p->set_box(lo, hi, block), Status::kOk);
    for (int z = lo.z; z <= hi.z && z < dims.depth; ++z) {
      for (int y = lo.y; y <= hi.y && y < dims.height; ++y) {
        for (int x = lo.x; x <= hi.x && x < dims.width; ++x)
          reference.set_blocked(ref::P3{x, y, z}, block);
      }
    }
    if (rng.chance(0.3)) (void)p->plan();  // interleave searches with changes
    // the planner repairs the field inside step(): finish the queued work
    while (p->changes_pending()) (void)p->step(1000);
    int bad = 0;
    for (int z = 0; z < dims.depth; ++z) {
      for (int y = 0; y < dims.height; ++y) {
        for (int x = 0; x < dims.width; ++x) {
          const double d = reference.distance(ref::P3{x, y, z});
          const std::uint8_t want = d <= r_max ? static_cast<std::uint8_t>(std::lround(d * d))
                                               : auvplan::DistanceField<kDim>::kFar;
          bad += p->cost().distance().d2(p->grid().index(Cell{x, y, z})) != want ? 1 : 0;
        }
      }
    }
    ASSERT_EQ(bad, 0) << "r_max=" << r_max << " after box change " << n;
  }
}

TEST(CostDistanceField, ThroughPlanner) {
  run_through_planner<2>(Dims{30, 25, 1}, 2.5, 0xD15DA002ULL);
  run_through_planner<2>(Dims{30, 25, 1}, 3.0, 0xD15DB002ULL);
  run_through_planner<3>(Dims{10, 9, 8}, 2.5, 0xD15DA003ULL);
  run_through_planner<3>(Dims{10, 9, 8}, 1.0, 0xD15DB003ULL);
}

}  // namespace
}  // namespace auvplan_test
