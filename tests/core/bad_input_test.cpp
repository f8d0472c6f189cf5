// Bad input is reported with a named status and changes nothing.
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/grid.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::Grid;
using auvplan::GridPlanner;
using auvplan::Occupancy;
using auvplan::PlannerConfig;
using auvplan::Status;

template <int kDim>
class Fixture {
 public:
  explicit Fixture(const Dims& dims) {
    cfg_.dims = dims;
    memory_.resize(GridPlanner<kDim>::bytes_required(cfg_));
    arena_ = Arena(memory_.data(), memory_.size());
    status_ = planner_.init(arena_, cfg_);
  }
  GridPlanner<kDim>& planner() { return planner_; }
  Status status() const { return status_; }

 private:
  PlannerConfig cfg_;
  std::vector<std::uint8_t> memory_;
  Arena arena_;
  GridPlanner<kDim> planner_;
  Status status_ = Status::kNotInitialised;
};

std::vector<Cell> path_cells(const GridPlanner<2>& p) {
  std::vector<Cell> cells;
  for (std::uint32_t k = 0; k < p.path_size(); ++k) cells.push_back(p.path_cell(k));
  return cells;
}

TEST(BadInput, UninitialisedPlanner) {
  GridPlanner<2> planner;
  EXPECT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kNotInitialised);
  EXPECT_EQ(planner.set_start(Cell{0, 0, 0}), Status::kNotInitialised);
  EXPECT_EQ(planner.set_blocked(Cell{0, 0, 0}, true), Status::kNotInitialised);
  EXPECT_EQ(planner.set_box(Cell{0, 0, 0}, Cell{1, 1, 0}, true), Status::kNotInitialised);
  EXPECT_EQ(planner.step(10), Status::kNotInitialised);
  EXPECT_EQ(planner.plan(), Status::kNotInitialised);
  EXPECT_EQ(planner.path_size(), 0U);
  GridPlanner<3> volume;
  EXPECT_EQ(volume.plan(), Status::kNotInitialised);
  EXPECT_EQ(volume.set_goal(Cell{0, 0, 0}), Status::kNotInitialised);
}

TEST(BadInput, InvalidDims) {
  std::vector<std::uint8_t> memory(1U << 20U);
  const Dims bad2[] = {{0, 5, 1}, {5, 0, 1}, {-3, 5, 1}, {5, 5, 0}, {5, 5, 2}, {5, -1, 1}};
  for (const Dims& d : bad2) {
    Arena arena(memory.data(), memory.size());
    GridPlanner<2> planner;
    PlannerConfig cfg;
    cfg.dims = d;
    EXPECT_EQ(planner.init(arena, cfg), Status::kInvalidArgument)
        << d.width << "x" << d.height << "x" << d.depth;
    EXPECT_EQ(planner.set_goal(Cell{0, 0, 0}), Status::kNotInitialised);
  }
  const Dims bad3[] = {{0, 5, 5}, {5, 0, 5}, {5, 5, 0}, {5, 5, -2}, {65536, 65536, 2}};
  for (const Dims& d : bad3) {
    Arena arena(memory.data(), memory.size());
    GridPlanner<3> planner;
    PlannerConfig cfg;
    cfg.dims = d;
    EXPECT_EQ(planner.init(arena, cfg), Status::kInvalidArgument)
        << d.width << "x" << d.height << "x" << d.depth;
  }
  // too many cells for 32-bit storage indices is invalid, not a short arena
  EXPECT_FALSE(Grid<3>::valid_dims(Dims{65536, 65536, 2}));
  EXPECT_EQ(Grid<3>::storage_cells(Dims{65536, 65536, 2}), 0U);
  EXPECT_TRUE(Grid<3>::valid_dims(Dims{1, 1, 1}));
  EXPECT_TRUE(Grid<2>::valid_dims(Dims{1, 1, 1}));
}

TEST(BadInput, StepBeforeGoalAndStart) {
  Fixture<2> fx(Dims{8, 8, 1});
  ASSERT_EQ(fx.status(), Status::kOk);
  EXPECT_EQ(fx.planner().step(10), Status::kInvalidArgument);
  ASSERT_EQ(fx.planner().set_goal(Cell{1, 1, 0}), Status::kOk);
  EXPECT_EQ(fx.planner().plan(), Status::kInvalidArgument);
  ASSERT_EQ(fx.planner().set_start(Cell{4, 1, 0}), Status::kOk);
  EXPECT_EQ(fx.planner().plan(), Status::kOk);
}

TEST(BadInput, StartAndGoalOutOfRangeChangeNothing) {
  Fixture<2> fx(Dims{10, 6, 1});
  ASSERT_EQ(fx.status(), Status::kOk);
  GridPlanner<2>& p = fx.planner();
  ASSERT_EQ(p.set_goal(Cell{9, 5, 0}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  const std::vector<Cell> before = path_cells(p);
  const double cost = p.start_cost();
  const Cell outside[] = {{-1, 0, 0}, {10, 0, 0}, {0, -1, 0}, {0, 6, 0},
                          {0, 0, 1},  {0, 0, -1}, {10, 6, 0}, {-5, -5, 0}};
  for (const Cell& c : outside) {
    EXPECT_EQ(p.set_goal(c), Status::kOutOfRange);
    EXPECT_EQ(p.set_start(c), Status::kOutOfRange);
  }
  // nothing changed: no restart, no new start
  EXPECT_EQ(p.step(1), Status::kOk);
  EXPECT_EQ(p.stats().search.last_step_expansions, 0U);
  EXPECT_EQ(path_cells(p), before);
  EXPECT_EQ(p.start_cost(), cost);

  Fixture<3> fx3(Dims{4, 5, 6});
  ASSERT_EQ(fx3.status(), Status::kOk);
  GridPlanner<3>& q = fx3.planner();
  ASSERT_EQ(q.set_goal(Cell{3, 4, 5}), Status::kOk);
  ASSERT_EQ(q.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(q.plan(), Status::kOk);
  const Cell outside3[] = {{4, 0, 0}, {0, 5, 0}, {0, 0, 6}, {-1, 0, 0}, {0, 0, -1}};
  for (const Cell& c : outside3) {
    EXPECT_EQ(q.set_goal(c), Status::kOutOfRange);
    EXPECT_EQ(q.set_start(c), Status::kOutOfRange);
    EXPECT_EQ(q.set_blocked(c, true), Status::kOutOfRange);
  }
  EXPECT_EQ(q.step(1), Status::kOk);
  EXPECT_EQ(q.stats().search.last_step_expansions, 0U);
  EXPECT_EQ(q.path_cell(0), (Cell{0, 0, 0}));
  EXPECT_EQ(q.path_cell(q.path_size() - 1), (Cell{3, 4, 5}));
}

TEST(BadInput, StartOrGoalBlocked) {
  Fixture<2> fx(Dims{10, 10, 1});
  ASSERT_EQ(fx.status(), Status::kOk);
  GridPlanner<2>& p = fx.planner();
  ASSERT_EQ(p.set_goal(Cell{8, 8, 0}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{1, 1, 0}), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  const std::vector<Cell> before = path_cells(p);

  ASSERT_EQ(p.set_blocked(Cell{1, 1, 0}, true), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kStartBlocked);
  EXPECT_EQ(path_cells(p), before);
  ASSERT_EQ(p.set_blocked(Cell{8, 8, 0}, true), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kStartBlocked);  // the start is checked first
  ASSERT_EQ(p.set_blocked(Cell{1, 1, 0}, false), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kGoalBlocked);
  EXPECT_EQ(path_cells(p), before);
  ASSERT_EQ(p.set_blocked(Cell{8, 8, 0}, false), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  EXPECT_NEAR(p.start_cost(), 7.0 * std::sqrt(2.0), 1e-9);

  // a start blocked before the first plan
  Fixture<3> fx3(Dims{5, 5, 5});
  ASSERT_EQ(fx3.status(), Status::kOk);
  GridPlanner<3>& q = fx3.planner();
  ASSERT_EQ(q.set_blocked(Cell{2, 2, 2}, true), Status::kOk);
  ASSERT_EQ(q.set_goal(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(q.set_start(Cell{2, 2, 2}), Status::kOk);
  EXPECT_EQ(q.plan(), Status::kStartBlocked);
  ASSERT_EQ(q.set_start(Cell{4, 4, 4}), Status::kOk);
  ASSERT_EQ(q.set_goal(Cell{2, 2, 2}), Status::kOk);
  EXPECT_EQ(q.plan(), Status::kGoalBlocked);
}

// stats().search.last_step_expansions is the expansions of the last step(),
// last_step_work all its work (never above the budget); a step() that
// returns early because the start or goal is blocked expanded nothing. A
// change is applied by the following steps (queued re-derivation), so the
// early return comes once that is done.
TEST(BadInput, EarlyReturnReportsNoWork) {
  Fixture<2> fx(Dims{20, 20, 1});
  ASSERT_EQ(fx.status(), Status::kOk);
  GridPlanner<2>& p = fx.planner();
  ASSERT_EQ(p.set_goal(Cell{19, 19, 0}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{0, 0, 0}), Status::kOk);
  // the first steps clear the search state (part of their budget), then expand
  for (int i = 0; i < 100 && p.stats().search.last_step_expansions == 0; ++i) {
    ASSERT_EQ(p.step(3), Status::kInProgress);
    ASSERT_LE(p.stats().search.last_step_work, 3U);
  }
  EXPECT_GT(p.stats().search.last_step_expansions, 0U);
  EXPECT_LE(p.stats().search.last_step_expansions, 3U);
  auto steps_until_done = [&p](std::uint32_t k) {
    Status st = Status::kInProgress;
    for (int i = 0; i < 100 && st == Status::kInProgress; ++i) {
      st = p.step(k);
      EXPECT_LE(p.stats().search.last_step_work, k);
    }
    return st;
  };
  ASSERT_EQ(p.set_blocked(Cell{19, 19, 0}, true), Status::kOk);
  EXPECT_TRUE(p.changes_pending());
  EXPECT_EQ(steps_until_done(1), Status::kGoalBlocked);
  EXPECT_EQ(p.stats().search.last_step_expansions, 0U);
  ASSERT_EQ(p.set_blocked(Cell{19, 19, 0}, false), Status::kOk);
  for (int i = 0; i < 100 && p.stats().search.last_step_expansions == 0; ++i) {
    ASSERT_EQ(p.step(2), Status::kInProgress);
    ASSERT_LE(p.stats().search.last_step_work, 2U);
  }
  EXPECT_GT(p.stats().search.last_step_expansions, 0U);
  EXPECT_LE(p.stats().search.last_step_expansions, 2U);
  ASSERT_EQ(p.set_blocked(Cell{0, 0, 0}, true), Status::kOk);
  EXPECT_EQ(steps_until_done(1), Status::kStartBlocked);
  EXPECT_EQ(p.stats().search.last_step_expansions, 0U);
}

TEST(BadInput, UnreachableGoal) {
  Fixture<2> fx(Dims{12, 7, 1});
  ASSERT_EQ(fx.status(), Status::kOk);
  GridPlanner<2>& p = fx.planner();
  ASSERT_EQ(p.set_goal(Cell{11, 3, 0}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{0, 3, 0}), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  const std::vector<Cell> before = path_cells(p);
  // a wall across the map
  ASSERT_EQ(p.set_box(Cell{6, -10, 0}, Cell{6, 20, 0}, true), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kNoPath);
  EXPECT_EQ(p.start_cost(), auvplan::kInfinity);
  EXPECT_EQ(path_cells(p), before);  // the last consistent path, as documented
  // a gap that only a corner-cutting planner could use is no gap: column 5
  // blocked at y 0..2, column 6 at y 3..6; the only crossing is the diagonal
  // (5,3) -> (6,2), whose unit box holds (5,2) and (6,3)
  ASSERT_EQ(p.set_box(Cell{6, 0, 0}, Cell{6, 6, 0}, false), Status::kOk);
  ASSERT_EQ(p.set_box(Cell{5, 0, 0}, Cell{5, 2, 0}, true), Status::kOk);
  ASSERT_EQ(p.set_box(Cell{6, 3, 0}, Cell{6, 6, 0}, true), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kNoPath);
  EXPECT_EQ(path_cells(p), before);
  ASSERT_EQ(p.set_blocked(Cell{6, 3, 0}, false), Status::kOk);
  EXPECT_EQ(p.plan(), Status::kOk);

  PlannerConfig cfg;
  cfg.dims = Dims{12, 7, 1};
  cfg.corner_cutting = true;
  std::vector<std::uint8_t> memory(GridPlanner<2>::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  GridPlanner<2> cutter;
  ASSERT_EQ(cutter.init(arena, cfg), Status::kOk);
  ASSERT_EQ(cutter.set_box(Cell{5, 0, 0}, Cell{5, 2, 0}, true), Status::kOk);
  ASSERT_EQ(cutter.set_box(Cell{6, 3, 0}, Cell{6, 6, 0}, true), Status::kOk);
  ASSERT_EQ(cutter.set_goal(Cell{11, 3, 0}), Status::kOk);
  ASSERT_EQ(cutter.set_start(Cell{0, 3, 0}), Status::kOk);
  EXPECT_EQ(cutter.plan(), Status::kOk);
  // through (5,3) -> (6,2): 5 straight, 1 diagonal, then (6,2) -> (11,3)
  EXPECT_NEAR(cutter.start_cost(), 5.0 + 2.0 * std::sqrt(2.0) + 4.0, 1e-9);
}

TEST(BadInput, SetBox) {
  Fixture<2> fx(Dims{8, 8, 1});
  ASSERT_EQ(fx.status(), Status::kOk);
  GridPlanner<2>& p = fx.planner();
  EXPECT_EQ(p.set_box(Cell{3, 3, 0}, Cell{2, 5, 0}, true), Status::kOutOfRange);  // lo.x > hi.x
  EXPECT_EQ(p.set_box(Cell{3, 6, 0}, Cell{5, 5, 0}, true), Status::kOutOfRange);  // lo.y > hi.y
  EXPECT_EQ(p.set_box(Cell{0, 0, 1}, Cell{5, 5, 0}, true), Status::kOutOfRange);  // lo.z > hi.z
  EXPECT_EQ(p.set_box(Cell{8, 0, 0}, Cell{9, 3, 0}, true), Status::kOutOfRange);  // misses
  EXPECT_EQ(p.set_box(Cell{-4, -4, 0}, Cell{-1, 7, 0}, true), Status::kOutOfRange);
  EXPECT_EQ(p.set_box(Cell{0, 0, 1}, Cell{7, 7, 3}, true), Status::kOutOfRange);  // 2D: z 0 only
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      ASSERT_EQ(p.grid().at(Cell{x, y, 0}), Occupancy::kFree) << x << "," << y;
    }
  }
  // partly outside: clipped
  ASSERT_EQ(p.set_box(Cell{6, -3, -1}, Cell{12, 1, 4}, true), Status::kOk);
  int blocked = 0;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const bool inside = x >= 6 && y <= 1;
      EXPECT_EQ(p.grid().at(Cell{x, y, 0}), inside ? Occupancy::kBlocked : Occupancy::kFree);
      blocked += p.grid().at(Cell{x, y, 0}) == Occupancy::kBlocked ? 1 : 0;
    }
  }
  EXPECT_EQ(blocked, 4);
}

template <int kDim>
void grid_outside_checks(const Dims& dims) {
  std::vector<std::uint8_t> memory(Grid<kDim>::bytes_required(dims));
  Arena arena(memory.data(), memory.size());
  Grid<kDim> grid;
  ASSERT_EQ(grid.init(arena, dims, false), Status::kOk);
  const std::int32_t zmax = kDim == 3 ? dims.depth : 1;
  // all free, outside is kOutside
  for (std::int32_t z = -1; z <= zmax; ++z) {
    for (std::int32_t y = -1; y <= dims.height; ++y) {
      for (std::int32_t x = -1; x <= dims.width; ++x) {
        const Cell c{x, y, z};
        const bool inside =
            x >= 0 && y >= 0 && z >= 0 && x < dims.width && y < dims.height && z < zmax;
        EXPECT_EQ(grid.in_bounds(c), inside);
        EXPECT_EQ(grid.at(c), inside ? Occupancy::kFree : Occupancy::kOutside);
        if (!inside) {
          // out of range: refused, and nothing anywhere changes
          EXPECT_EQ(grid.set_blocked(c, true), Status::kOutOfRange);
          EXPECT_EQ(grid.set_blocked(c, false), Status::kOutOfRange);
        }
      }
    }
  }
  for (std::uint32_t i = 0; i < grid.storage_cells(); ++i) {
    const Cell c = grid.cell(i);
    EXPECT_EQ(grid.blocked(i), !grid.in_bounds(c)) << "storage cell " << i;
    if (grid.in_bounds(c)) {
      EXPECT_EQ(grid.index(c), i);
    }
  }
  EXPECT_EQ(grid.at(Cell{1000000, 0, 0}), Occupancy::kOutside);
  EXPECT_EQ(grid.at(Cell{0, -1000000, 0}), Occupancy::kOutside);
  // blocking a corner cell touches only that cell
  ASSERT_EQ(grid.set_blocked(Cell{0, 0, 0}, true), Status::kOk);
  EXPECT_EQ(grid.at(Cell{0, 0, 0}), Occupancy::kBlocked);
  std::uint32_t blocked_inside = 0;
  for (std::uint32_t i = 0; i < grid.storage_cells(); ++i) {
    if (grid.in_bounds(grid.cell(i)) && grid.blocked(i)) ++blocked_inside;
  }
  EXPECT_EQ(blocked_inside, 1U);
  ASSERT_EQ(grid.set_blocked(Cell{0, 0, 0}, false), Status::kOk);
  EXPECT_EQ(grid.at(Cell{0, 0, 0}), Occupancy::kFree);
}

TEST(BadInput, GridOutsideCells) {
  grid_outside_checks<2>(Dims{7, 5, 1});
  grid_outside_checks<2>(Dims{1, 1, 1});
  grid_outside_checks<3>(Dims{4, 3, 5});
  grid_outside_checks<3>(Dims{1, 1, 1});
}

TEST(BadInput, StatusNames) {
  EXPECT_STREQ(auvplan::status_name(Status::kOk), "ok");
  EXPECT_STREQ(auvplan::status_name(Status::kNoPath), "no_path");
  EXPECT_STREQ(auvplan::status_name(Status::kCapacityExceeded), "capacity_exceeded");
  EXPECT_STREQ(auvplan::status_name(Status::kOutOfRange), "out_of_range");
  EXPECT_STREQ(auvplan::status_name(Status::kStartBlocked), "start_blocked");
  EXPECT_STREQ(auvplan::status_name(Status::kGoalBlocked), "goal_blocked");
  EXPECT_STREQ(auvplan::status_name(Status::kInvalidArgument), "invalid_argument");
  EXPECT_STREQ(auvplan::status_name(Status::kNotInitialised), "not_initialised");
}

}  // namespace
