// A uniform current that changes while a search is live (the CAN node's
// CurrentMeasurement with scope "uniform"): after every change the
// planner's optimum equals the independent reference's under the new
// current, in 2D and 3D, plain and lattice graphs, paper and energy models,
// whether the planner re-derives every vertex (rederive_on_current_change)
// or restarts, for a rotated (same speed), weaker and stronger current (a
// stronger one shrinks the energy model's heuristic: always a restart).
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>

#include "cost_scenario.h"
#include "reference_lattice.h"

namespace {

using auvplan::Cell;
using auvplan::CostParams;
using auvplan::CurrentModel;
using auvplan::Dims;
using auvplan::Status;
using auvplan::Vec3;
using auvplan_test::close_rel;
using auvplan_test::CorePlanner;
using auvplan_test::CostRng;
using auvplan_test::sliced_plan;
using auvplan_test::to_ref;
using auvplan_test::World;
namespace ref = auvplan_test::ref;

template <int kDim, bool kLattice>
void run_changes(CurrentModel model, bool rederive, std::uint64_t seed) {
  const std::string what = "dim " + std::to_string(kDim) + (kLattice ? " lattice" : " plain") +
                           " model " + std::to_string(static_cast<int>(model)) +
                           (rederive ? " rederive" : " restart") + " seed " + std::to_string(seed);
  CostRng rng(seed);
  const Dims dims{9, 7, kDim == 3 ? 3 : 1};
  CostParams p;
  p.c = 0.5;
  p.r_max = 1.5;
  p.k = kLattice ? 0.5 : 0.0;
  p.a = 1.0;
  p.model = model;
  p.speed = 1.0;
  p.uniform_current = Vec3(0.6, 0.0, 0.0);
  auvplan::PlannerConfig cfg;
  cfg.dims = dims;
  cfg.rederive_on_current_change = rederive;
  CorePlanner<kDim, kLattice> planner;
  ASSERT_EQ(planner.init(cfg, p), Status::kOk) << what;
  ref::LatticeReference reference(kDim, dims.width, dims.height, dims.depth, false,
                                  World<kDim>::ref_params(p, p.k));
  reference.set_uniform_current(ref::V3{0.6, 0.0, 0.0});
  const Cell start{0, 0, 0};
  const Cell goal{dims.width - 1, dims.height - 1, dims.depth - 1};
  for (int z = 0; z < dims.depth; ++z) {
    for (int y = 0; y < dims.height; ++y) {
      for (int x = 0; x < dims.width; ++x) {
        const Cell c{x, y, z};
        if (c == start || c == goal || !rng.chance(0.15)) continue;
        ASSERT_EQ(planner->set_blocked(c, true), Status::kOk);
        reference.set_blocked(to_ref(c), true);
      }
    }
  }
  ASSERT_EQ(planner->set_goal(goal), Status::kOk);
  ASSERT_EQ(planner->set_start(start), Status::kOk);
  // rotated (same speed), weaker, stronger, back to the first; 3D ones
  // with a vertical part
  const Vec3 changes[] = {Vec3(0.0, 0.6, 0.0), Vec3(-0.3, 0.0, kDim == 3 ? 0.2 : 0.0),
                          Vec3(0.0, -0.8, 0.0), Vec3(0.6, 0.0, 0.0)};
  int n = 0;
  for (const Vec3& w : changes) {
    const Status st = sliced_plan(*planner, n++);
    const double want = reference.optimum(to_ref(start), reference.no_heading(), to_ref(goal));
    if (want == ref::kInf) {
      EXPECT_EQ(st, Status::kNoPath) << what;
    } else {
      ASSERT_EQ(st, Status::kOk) << what;
      EXPECT_TRUE(close_rel(planner->start_cost(), want))
          << what << ": " << planner->start_cost() << " vs " << want;
      EXPECT_TRUE(close_rel(reference.path_cost(planner.path(), reference.no_heading()), want))
          << what;
    }
    ASSERT_EQ(planner->set_uniform_current(w), Status::kOk) << what;
    EXPECT_TRUE(planner->changes_pending() || planner->search().resetting()) << what;
    reference.set_uniform_current(ref::V3{w.x(), w.y(), kDim == 3 ? w.z() : 0.0});
  }
}

TEST(UniformCurrentChange, EveryGraphModelAndModeMatchesTheReference) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    for (const CurrentModel m : {CurrentModel::kPaper, CurrentModel::kEnergy}) {
      for (const bool rederive : {true, false}) {
        run_changes<2, false>(m, rederive, seed);
        run_changes<2, true>(m, rederive, seed);
        run_changes<3, false>(m, rederive, seed);
        run_changes<3, true>(m, rederive, seed);
      }
    }
  }
}

}  // namespace
