// DistanceField in boundary mode (d from the cell centre to the nearest
// point of an obstacle cell's square/cube) against brute force over the
// obstacle cells: random 2D and 3D maps, random block/free sequences (cells
// and boxes, one or many noted before a repair, slices of 1, 2, 7 or
// unbounded units, notes between slices), r_max 0 to 15 including
// non-integer; every cell exact after every repair, every changed cell
// reported and within r_max (boundary distance) of a change, no slice over
// its budget. Plus the keys (ordered as the distances, the 256-offset split)
// and the case where the nearest cell by centre distance is not the nearest
// by boundary distance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <auvplan/core/distance_field.h>

#include "cost_scenario.h"
#include "distance_field_standalone.h"

namespace auvplan_test {
namespace {

using auvplan::Cell;
using auvplan::Dims;
using BoundaryField3 = auvplan::DistanceField<3>;

/// Random changes on a map of the given density: `rounds` rounds of `batch`
/// changes (70 % single cells, else a box up to 3x3x3), each round repaired
/// in slices of `slice` units (0: a random slice, with notes between
/// slices) and checked cell by cell.
template <int kDim>
void run_boundary(const Dims& dims, double r_max, std::uint64_t seed, int rounds, int batch,
                  std::uint32_t slice, double density) {
  Standalone<kDim> s(dims, r_max, 0, Metric::kBoundary);
  ASSERT_TRUE(s.ok());
  CostRng rng(seed);
  auto random_cell = [&]() {
    return Cell{rng.range(0, dims.width - 1), rng.range(0, dims.height - 1),
                kDim == 2 ? 0 : rng.range(0, dims.depth - 1)};
  };
  std::string why;
  if (density > 0.0) {
    s.for_each_cell([&](const Cell& c) {
      if (rng.chance(density)) (void)s.set(c, true);
    });
    ASSERT_EQ(s.repair(slice == 0 ? 3U : slice, why), 0) << why;
  }
  std::string first;
  ASSERT_EQ(s.mismatches(first), 0)
      << "r_max=" << r_max << " seed=" << seed << " initial: " << first;
  for (int n = 0; n < rounds; ++n) {
    for (int b = 0; b < batch; ++b) {
      const bool block = rng.chance(0.55);
      if (rng.chance(0.7)) {
        (void)s.set(random_cell(), block);
      } else {
        const Cell a = random_cell();
        const int ex = rng.range(0, 2);
        const int ey = rng.range(0, 2);
        const int ez = kDim == 2 ? 0 : rng.range(0, 2);
        for (int z = a.z; z <= a.z + ez && z < dims.depth; ++z)
          for (int y = a.y; y <= a.y + ey && y < dims.height; ++y)
            for (int x = a.x; x <= a.x + ex && x < dims.width; ++x)
              (void)s.set(Cell{x, y, z}, block);
      }
      // notes that arrive while a repair is half done
      if (slice == 0) {
        (void)s.field().repair(static_cast<std::uint32_t>(rng.range(0, 40)), [](std::uint32_t) {});
      }
    }
    ASSERT_EQ(s.repair(slice == 0 ? 5U : slice, why), 0)
        << "r_max=" << r_max << " round " << n << ":" << why;
    ASSERT_EQ(s.mismatches(first), 0) << "r_max=" << r_max << " seed=" << seed << " slice=" << slice
                                      << " after round " << n << ": " << first;
  }
}

TEST(CostDistanceFieldBoundary, Random2D) {
  std::uint64_t seed = 0xB0DA0002ULL;
  for (const double r : {0.0, 0.5, 1.0, 1.5, 2.5, 3.0, 4.2, 7.5, 12.9, 13.0, 15.0}) {
    for (const std::uint32_t sl : {1U, 7U, 0U, 0xFFFFFFFFU}) {
      run_boundary<2>(Dims{34, 29, 1}, r, seed++, 12, 4, sl, 0.0);
      run_boundary<2>(Dims{34, 29, 1}, r, seed++, 12, 4, sl, 0.12);
    }
  }
}

TEST(CostDistanceFieldBoundary, Random3D) {
  std::uint64_t seed = 0xB0DA0003ULL;
  for (const double r : {0.5, 1.0, 1.7320508, 2.5, 3.0, 5.5}) {
    for (const std::uint32_t sl : {1U, 0U, 0xFFFFFFFFU}) {
      run_boundary<3>(Dims{13, 12, 11}, r, seed++, 8, 4, sl, 0.0);
      run_boundary<3>(Dims{13, 12, 11}, r, seed++, 8, 4, sl, 0.08);
    }
  }
}

// r_max 7 to 15 in 3D: the boundary corrections in use (stamped by blocked
// cells, read by cleared ones) and the obstacle-free region check; few
// rounds on a grid that holds the r_max 15 ball.
TEST(CostDistanceFieldBoundary, LargeRadius3D) {
  std::uint64_t seed = 0xB0DA1003ULL;
  for (const double r : {7.0, 9.5, 12.0, 15.0}) {
    for (const std::uint32_t sl : {2U, 0xFFFFFFFFU}) {
      run_boundary<3>(Dims{22, 20, 19}, r, seed++, 3, 3, sl, 0.0);
      run_boundary<3>(Dims{22, 20, 19}, r, seed++, 3, 3, sl, 0.01);
    }
  }
}

// Offsets (5, 0) and (4, 3) have the same centre distance 5, but boundary
// distances 4.5 and sqrt(3.5^2 + 2.5^2) = 4.30: the nearest by centre
// distance (ties to the smaller index, (5, 0) here) is not the nearest by
// boundary distance, so no correction of the centre result gives it.
TEST(CostDistanceFieldBoundary, NearestDiffersFromCentre) {
  const Dims dims{12, 9, 1};
  Standalone<2> boundary(dims, 6.0, 0, Metric::kBoundary);
  Standalone<2> centre(dims, 6.0, 0, Metric::kCentre);
  ASSERT_TRUE(boundary.ok() && centre.ok());
  const Cell q{1, 1, 0};
  for (auto* s : {&boundary, &centre}) {
    (void)s->set(Cell{q.x + 5, q.y, 0}, true);
    (void)s->set(Cell{q.x + 4, q.y + 3, 0}, true);
    std::string why;
    ASSERT_EQ(s->repair(1000, why), 0) << why;
  }
  const std::uint32_t i = centre.grid().index(q);
  EXPECT_EQ(centre.field().d2(i), 25);
  EXPECT_EQ(centre.field().nearest(i), centre.grid().index(Cell{q.x + 5, q.y, 0}));
  EXPECT_DOUBLE_EQ(boundary.field().key_distance(boundary.field().key(i)),
                   std::sqrt(3.5 * 3.5 + 2.5 * 2.5));
  EXPECT_EQ(boundary.field().nearest(i), boundary.grid().index(Cell{q.x + 4, q.y + 3, 0}));
  std::string first;
  EXPECT_EQ(boundary.mismatches(first), 0) << first;
}

// Keys order the boundary distances; an obstacle's face, edge and corner
// neighbours are at 0.5, sqrt(0.5), sqrt(0.75); the ball sizes of the header.
TEST(CostDistanceFieldBoundary, Keys) {
  const Dims dims{33, 33, 33};
  Standalone<3> s(dims, 15.0, 0, Metric::kBoundary);
  ASSERT_TRUE(s.ok());
  (void)s.set(Cell{16, 16, 16}, true);
  std::string why;
  ASSERT_EQ(s.repair(0xFFFFFFFFU, why), 0) << why;
  std::string first;
  ASSERT_EQ(s.mismatches(first), 0) << first;
  const auto& f = s.field();
  EXPECT_EQ(f.key_distance(f.key(s.grid().index(Cell{16, 16, 16}))), 0.0);
  EXPECT_EQ(f.key_distance(f.key(s.grid().index(Cell{17, 16, 16}))), 0.5);
  EXPECT_EQ(f.key_distance(f.key(s.grid().index(Cell{17, 15, 16}))), std::sqrt(2.0) / 2.0);
  EXPECT_EQ(f.key_distance(f.key(s.grid().index(Cell{15, 15, 17}))), std::sqrt(3.0) / 2.0);
  EXPECT_EQ(f.key(s.grid().index(Cell{31, 16, 16})), f.key(s.grid().index(Cell{1, 16, 16})));
  EXPECT_EQ(f.key_distance(f.key(s.grid().index(Cell{31, 16, 16}))), 14.5);
  EXPECT_EQ(f.key(s.grid().index(Cell{32, 16, 16})), BoundaryField3::kFar);
  // every key the ball holds stands for a larger distance than the one before
  double last = -1.0;
  int keys = 0;
  for (std::uint32_t k = 0; k < BoundaryField3::kFar; ++k) {
    const double d = f.key_distance(k);
    if (d == auvplan::kInfinity) continue;
    EXPECT_GE(d, last) << "key " << k;
    EXPECT_LE(d, 15.0);
    last = d;
    ++keys;
  }
  EXPECT_EQ(keys, 209);  // 204 distinct distances, 5 of them split (over 256 offsets)
  EXPECT_EQ(BoundaryField3::ball_count(15.0, Metric::kBoundary), 16567U);
  EXPECT_EQ(auvplan::DistanceField<2>::ball_count(15.0, Metric::kBoundary), 777U);
  EXPECT_EQ(BoundaryField3::radius_of(2.5, Metric::kBoundary), 3);
  EXPECT_EQ(BoundaryField3::radius_of(2.4, Metric::kBoundary), 2);
}

}  // namespace
}  // namespace auvplan_test
