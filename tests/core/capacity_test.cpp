// Fixed capacities: a queue or path buffer that is too small is reported as
// kCapacityExceeded and leaves the previous path in place; an arena that is
// too small fails init(); a new init() with more room recovers.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;

PlannerConfig config_2d(int w, int h, std::uint32_t queue = 0, std::uint32_t path = 0) {
  PlannerConfig cfg;
  cfg.dims = Dims{w, h, 1};
  cfg.queue_capacity = queue;
  cfg.path_capacity = path;
  return cfg;
}

std::vector<Cell> path_of(const GridPlanner<2>& p) {
  std::vector<Cell> cells;
  for (std::uint32_t k = 0; k < p.path_size(); ++k) cells.push_back(p.path_cell(k));
  return cells;
}

// A 64x64 map with an 8-entry queue: a plan that needs only a few entries
// works, a larger search is refused and the old path survives; restarting
// with a larger arena recovers.
TEST(Capacity, QueueTooSmallKeepsPreviousPath) {
  const PlannerConfig small = config_2d(64, 64, 8);
  std::vector<std::uint8_t> memory(GridPlanner<2>::bytes_required(small));
  Arena arena(memory.data(), memory.size());
  GridPlanner<2> planner;
  ASSERT_EQ(planner.init(arena, small), Status::kOk);
  // start == goal: the goal's 8 predecessors fill the queue exactly
  ASSERT_EQ(planner.set_goal(Cell{32, 32, 0}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{32, 32, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  ASSERT_EQ(planner.path_size(), 1U);
  EXPECT_EQ(planner.stats().search.queue_capacity, 8U);
  EXPECT_EQ(planner.stats().search.overflows, 0U);

  ASSERT_EQ(planner.set_start(Cell{0, 0, 0}), Status::kOk);
  EXPECT_EQ(planner.plan(), Status::kCapacityExceeded);
  EXPECT_GT(planner.stats().search.overflows, 0U);
  EXPECT_LE(planner.stats().search.queue_high_water, 8U);
  ASSERT_EQ(planner.path_size(), 1U);  // the previous path is kept
  EXPECT_EQ(planner.path_cell(0), (Cell{32, 32, 0}));
  // and the condition is sticky until a restart (set_goal or init)
  EXPECT_EQ(planner.step(100), Status::kCapacityExceeded);
  EXPECT_EQ(planner.path_size(), 1U);

  const PlannerConfig roomy = config_2d(64, 64);
  std::vector<std::uint8_t> more(GridPlanner<2>::bytes_required(roomy));
  Arena arena2(more.data(), more.size());
  ASSERT_EQ(planner.init(arena2, roomy), Status::kOk);
  ASSERT_EQ(planner.set_goal(Cell{32, 32, 0}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  EXPECT_NEAR(planner.start_cost(), 32.0 * std::sqrt(2.0), 1e-9);
  EXPECT_EQ(planner.path_size(), 33U);
}

// A corridor needs a tiny queue; opening the map up around it overflows the
// queue, and the corridor path is kept.
TEST(Capacity, QueueOverflowAfterMapChangeKeepsPath) {
  const PlannerConfig cfg = config_2d(64, 64, 8);
  std::vector<std::uint8_t> memory(GridPlanner<2>::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  GridPlanner<2> planner;
  ASSERT_EQ(planner.init(arena, cfg), Status::kOk);
  ASSERT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{20, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.set_box(Cell{0, 1, 0}, Cell{63, 63, 0}, true), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  const std::vector<Cell> corridor = path_of(planner);
  ASSERT_EQ(corridor.size(), 21U);
  EXPECT_NEAR(planner.start_cost(), 20.0, 1e-12);

  ASSERT_EQ(planner.set_box(Cell{0, 1, 0}, Cell{63, 63, 0}, false), Status::kOk);
  EXPECT_EQ(planner.plan(), Status::kCapacityExceeded);
  EXPECT_EQ(path_of(planner), corridor);

  // set_goal restarts the search and clears the condition
  ASSERT_EQ(planner.set_box(Cell{0, 1, 0}, Cell{63, 63, 0}, true), Status::kOk);
  ASSERT_EQ(planner.set_goal(Cell{2, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  EXPECT_NEAR(planner.start_cost(), 18.0, 1e-12);
}

// Loading the map before the goal and start is the documented typical use;
// it must not leave anything behind in the search (queue entries, overflow
// counts) from the time before the search existed.
TEST(Capacity, MapLoadedBeforeGoalLeavesNoOverflow) {
  const PlannerConfig cfg = config_2d(64, 64, 8);
  std::vector<std::uint8_t> memory(GridPlanner<2>::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  GridPlanner<2> planner;
  ASSERT_EQ(planner.init(arena, cfg), Status::kOk);
  ASSERT_EQ(planner.set_box(Cell{0, 1, 0}, Cell{63, 63, 0}, true), Status::kOk);
  ASSERT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{20, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  EXPECT_NEAR(planner.start_cost(), 20.0, 1e-12);
  EXPECT_EQ(planner.stats().search.overflows, 0U)
      << "set_blocked() before set_goal()/set_start() ran the search's update on "
         "a search that had not been started";
}

TEST(Capacity, ArenaTooSmallForInit) {
  const PlannerConfig cfg = config_2d(16, 12);
  const std::size_t need = GridPlanner<2>::bytes_required(cfg);
  std::vector<std::uint8_t> memory(need + 64);
  GridPlanner<2> planner;
  std::size_t used = 0;
  {
    Arena arena(memory.data(), memory.size());
    ASSERT_EQ(planner.init(arena, cfg), Status::kOk);
    used = arena.used();
    EXPECT_LE(used, need);
  }
  // every shorter arena fails, whichever part of the layout it runs out in,
  // and leaves the planner unusable rather than half set up
  for (std::size_t size = 0; size < used; ++size) {
    Arena arena(memory.data(), size);
    ASSERT_EQ(planner.init(arena, cfg), Status::kCapacityExceeded) << "arena of " << size;
    ASSERT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kNotInitialised) << "arena of " << size;
    ASSERT_EQ(planner.step(10), Status::kNotInitialised) << "arena of " << size;
  }
  Arena null_arena;
  EXPECT_EQ(planner.init(null_arena, cfg), Status::kCapacityExceeded);
  // bytes_required() covers any alignment of the caller's memory
  for (std::size_t shift = 0; shift < 64; ++shift) {
    Arena arena(memory.data() + shift, need);
    ASSERT_EQ(planner.init(arena, cfg), Status::kOk) << "memory offset " << shift;
  }
  // and after all that, a planner that works
  Arena arena(memory.data(), memory.size());
  ASSERT_EQ(planner.init(arena, cfg), Status::kOk);
  ASSERT_EQ(planner.set_goal(Cell{15, 11, 0}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  EXPECT_NEAR(planner.start_cost(), 11.0 * std::sqrt(2.0) + 4.0, 1e-9);
}

TEST(Capacity, ArenaTooSmallFor3D) {
  PlannerConfig cfg;
  cfg.dims = Dims{10, 9, 8};
  const std::size_t need = GridPlanner<3>::bytes_required(cfg);
  std::vector<std::uint8_t> memory(need);
  GridPlanner<3> planner;
  Arena short_arena(memory.data(), need / 2);
  EXPECT_EQ(planner.init(short_arena, cfg), Status::kCapacityExceeded);
  Arena arena(memory.data(), need);
  ASSERT_EQ(planner.init(arena, cfg), Status::kOk);
  ASSERT_EQ(planner.set_goal(Cell{9, 8, 7}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  EXPECT_NEAR(planner.start_cost(), 7.0 * std::sqrt(3.0) + std::sqrt(2.0) + 1.0, 1e-9);
}

// A path buffer of 5 cells: a 4-cell path fits, an 11-cell one is refused
// (the search result stands, the old path is kept), exactly 5 cells fit.
TEST(Capacity, PathTooLongKeepsPreviousPath) {
  const PlannerConfig cfg = config_2d(20, 20, 0, 5);
  std::vector<std::uint8_t> memory(GridPlanner<2>::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  GridPlanner<2> planner;
  ASSERT_EQ(planner.init(arena, cfg), Status::kOk);
  EXPECT_EQ(planner.stats().path_capacity, 5U);
  ASSERT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{3, 3, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  const std::vector<Cell> short_path = path_of(planner);
  ASSERT_EQ(short_path.size(), 4U);

  ASSERT_EQ(planner.set_start(Cell{10, 10, 0}), Status::kOk);
  EXPECT_EQ(planner.plan(), Status::kCapacityExceeded);
  EXPECT_EQ(path_of(planner), short_path);
  EXPECT_NEAR(planner.start_cost(), 10.0 * std::sqrt(2.0), 1e-9);

  // a new goal: until a path fits, the old one is still what path() holds
  ASSERT_EQ(planner.set_goal(Cell{19, 19, 0}), Status::kOk);
  EXPECT_EQ(planner.plan(), Status::kCapacityExceeded);
  EXPECT_EQ(path_of(planner), short_path);

  ASSERT_EQ(planner.set_start(Cell{15, 19, 0}), Status::kOk);  // 5 cells: exactly full
  ASSERT_EQ(planner.plan(), Status::kOk);
  ASSERT_EQ(planner.path_size(), 5U);
  EXPECT_EQ(planner.path_cell(0), (Cell{15, 19, 0}));
  EXPECT_EQ(planner.path_cell(4), (Cell{19, 19, 0}));

  // more room: init() again
  const PlannerConfig roomy = config_2d(20, 20);
  std::vector<std::uint8_t> more(GridPlanner<2>::bytes_required(roomy));
  Arena arena2(more.data(), more.size());
  ASSERT_EQ(planner.init(arena2, roomy), Status::kOk);
  EXPECT_EQ(planner.path_size(), 0U);
  ASSERT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(planner.set_start(Cell{10, 10, 0}), Status::kOk);
  ASSERT_EQ(planner.plan(), Status::kOk);
  EXPECT_EQ(planner.path_size(), 11U);
}

TEST(Capacity, DefaultCapacities) {
  EXPECT_EQ(auvplan::default_queue_capacity(100), 100U);
  EXPECT_EQ(auvplan::default_queue_capacity(10000), 4096U);
  EXPECT_EQ(auvplan::default_queue_capacity(514U * 514U), 514U * 514U / 13U);
  EXPECT_EQ(auvplan::default_path_capacity(100), 100U);
  EXPECT_EQ(auvplan::default_path_capacity(10000), 1024U);
  EXPECT_EQ(auvplan::default_path_capacity(514U * 514U), 514U * 514U / 32U);
}

}  // namespace
