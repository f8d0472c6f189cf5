// Free-space distances that can be written down by hand: in an empty grid
// the optimum is the octile distance (2D) or its 3D analogue, independent of
// the corner rule.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "planner_checks.h"
#include "reference_dijkstra.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;

template <int kDim>
void expect_free_space(const Dims& dims, const Cell& start, const Cell& goal, double expected) {
  for (const bool corner_cutting : {false, true}) {
    SCOPED_TRACE(corner_cutting ? "corner cutting" : "no corner cutting");
    PlannerConfig cfg;
    cfg.dims = dims;
    cfg.corner_cutting = corner_cutting;
    std::vector<std::uint8_t> memory(GridPlanner<kDim>::bytes_required(cfg));
    Arena arena(memory.data(), memory.size());
    GridPlanner<kDim> planner;
    ASSERT_EQ(planner.init(arena, cfg), Status::kOk);
    ASSERT_EQ(planner.set_goal(goal), Status::kOk);
    ASSERT_EQ(planner.set_start(start), Status::kOk);
    ASSERT_EQ(planner.plan(), Status::kOk);
    EXPECT_NEAR(planner.start_cost(), expected, 1e-9);

    auvplan_test::RefMap map(kDim, dims.width, dims.height, dims.depth, corner_cutting);
    double length = 0.0;
    EXPECT_EQ(auvplan_test::check_path(planner, map, auvplan_test::to_ref(start),
                                       auvplan_test::to_ref(goal), length),
              "");
    EXPECT_NEAR(length, expected, 1e-9);
    EXPECT_NEAR(auvplan_test::reference_dijkstra(map, auvplan_test::to_ref(start),
                                                 auvplan_test::to_ref(goal))
                    .cost,
                expected, 1e-9);
  }
}

// The 15^3 example of the grid contract: 12 diagonal-3 moves and one
// diagonal-2 move, 12 sqrt 3 + sqrt 2 = 22.19882...
TEST(FreeSpace, Cube15DesignExample) {
  const double expected = 12.0 * std::sqrt(3.0) + std::sqrt(2.0);
  EXPECT_NEAR(expected, 22.1988, 1e-4);
  expect_free_space<3>(Dims{15, 15, 15}, Cell{1, 1, 1}, Cell{13, 14, 14}, expected);
}

TEST(FreeSpace, Cube3DAllThreeMoveKinds) {
  // dx 9, dy 5, dz 2: 2 sqrt 3 + 3 sqrt 2 + 4
  expect_free_space<3>(Dims{12, 8, 6}, Cell{10, 6, 1}, Cell{1, 1, 3},
                       2.0 * std::sqrt(3.0) + 3.0 * std::sqrt(2.0) + 4.0);
}

TEST(FreeSpace, Octile2D) {
  expect_free_space<2>(Dims{40, 30, 1}, Cell{0, 0, 0}, Cell{39, 10, 0},
                       10.0 * std::sqrt(2.0) + 29.0);
  expect_free_space<2>(Dims{40, 30, 1}, Cell{39, 29, 0}, Cell{0, 0, 0},
                       29.0 * std::sqrt(2.0) + 10.0);
  expect_free_space<2>(Dims{17, 5, 1}, Cell{3, 2, 0}, Cell{16, 2, 0}, 13.0);
  expect_free_space<2>(Dims{1, 9, 1}, Cell{0, 8, 0}, Cell{0, 0, 0}, 8.0);
}

TEST(FreeSpace, StartIsGoal) {
  expect_free_space<2>(Dims{6, 6, 1}, Cell{2, 3, 0}, Cell{2, 3, 0}, 0.0);
  expect_free_space<3>(Dims{4, 4, 4}, Cell{3, 0, 2}, Cell{3, 0, 2}, 0.0);
}

}  // namespace
