// PlannerConfig::heuristic_weight and set_heuristic_weight: bad weights are
// refused, a new weight restarts the search and keeps the cost bound, and a
// weight > 1 expands fewer vertices. The bound on random maps against
// Dijkstra: heuristic_weight_random_test.cpp.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "owned_planner.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>

namespace heuristic_weight_test {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;

constexpr double kInf = std::numeric_limits<double>::infinity();

using auvplan_test::Owned;  // owned_planner.h

// A larger weight expands fewer vertices on an open map (the point of it).
TEST(HeuristicWeight, FewerExpansionsOnAnOpenMap) {
  std::uint64_t expansions[2] = {};
  const double weights[2] = {1.0, 2.0};
  for (int i = 0; i < 2; ++i) {
    PlannerConfig cfg;
    cfg.dims = Dims{64, 64, 1};
    cfg.heuristic_weight = weights[i];
    Owned<GridPlanner<2>> o;
    ASSERT_EQ(o.init(cfg, {}), Status::kOk);
    for (int y = 10; y < 54; ++y) ASSERT_EQ(o.p->set_blocked(Cell{32, y, 0}, true), Status::kOk);
    ASSERT_EQ(o.p->set_goal(Cell{60, 40, 0}), Status::kOk);
    ASSERT_EQ(o.p->set_start(Cell{3, 20, 0}), Status::kOk);
    ASSERT_EQ(o.p->plan(), Status::kOk);
    expansions[i] = o.p->stats().search.expansions;
  }
  EXPECT_LT(expansions[1], expansions[0]);
}

TEST(HeuristicWeight, BadWeightsAreRefusedAndASetterRestarts) {
  for (const double bad : {0.5, 0.0, -1.0, 2e6, std::nan(""), kInf}) {
    PlannerConfig cfg;
    cfg.dims = Dims{8, 8, 1};
    cfg.heuristic_weight = bad;
    Owned<GridPlanner<2>> o;
    EXPECT_EQ(o.init(cfg, {}), Status::kInvalidArgument) << bad;
  }
  {
    PlannerConfig weighted;
    weighted.dims = Dims{8, 8, 1};
    weighted.heuristic_weight = 2.0;
    Owned<GridPlanner<2>> w;
    ASSERT_EQ(w.init(weighted, {}), Status::kOk);
    EXPECT_EQ(w.p->heuristic_weight(), 2.0);  // before any goal or start
  }
  PlannerConfig cfg;
  cfg.dims = Dims{40, 40, 1};
  Owned<GridPlanner<2>> o;
  GridPlanner<2>& p = *o.p;
  EXPECT_EQ(p.set_heuristic_weight(2.0), Status::kNotInitialised);
  ASSERT_EQ(o.init(cfg, {}), Status::kOk);
  for (int y = 0; y < 30; ++y) ASSERT_EQ(p.set_blocked(Cell{20, y, 0}, true), Status::kOk);
  ASSERT_EQ(p.set_goal(Cell{39, 0, 0}), Status::kOk);
  ASSERT_EQ(p.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  const double optimal = p.start_cost();
  EXPECT_EQ(p.set_heuristic_weight(0.9), Status::kInvalidArgument);
  EXPECT_EQ(p.heuristic_weight(), 1.0);
  ASSERT_EQ(p.set_heuristic_weight(2.5), Status::kOk);
  EXPECT_EQ(p.heuristic_weight(), 2.5);
  ASSERT_EQ(p.plan(), Status::kOk);
  EXPECT_LE(p.start_cost(), 2.5 * optimal + 1e-9);
  EXPECT_GE(p.start_cost(), optimal - 1e-9);
  ASSERT_EQ(p.set_heuristic_weight(1.0), Status::kOk);
  ASSERT_EQ(p.plan(), Status::kOk);
  EXPECT_DOUBLE_EQ(p.start_cost(), optimal);
}

}  // namespace heuristic_weight_test
