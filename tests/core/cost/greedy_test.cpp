// Greedy steering (the paper's eq. 6: plan without T, extract by the
// minimum of cost + g + T) on the plain planner against the reference: the
// path is valid, the planned cost-to-go is the T-free optimum, and the
// path's full cost (T included) is never below the lattice optimum, equal
// to it when k = 0.
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "cost_scenario.h"

namespace auvplan_test {
namespace {

using auvplan::Status;

struct GreedyTally {
  int checks = 0;
  int worse = 0;  ///< greedy strictly above the lattice optimum
  double worst_ratio = 1.0;
};

template <int kDim>
void run_greedy(std::uint64_t base_seed, int scenarios, int max_side, int events,
                GreedyTally& tally) {
  for (int i = 0; i < scenarios; ++i) {
    const std::uint64_t seed = base_seed + static_cast<std::uint64_t>(i);
    Spec spec = random_spec(seed, kDim, i, max_side);
    CostRng rng(seed * 104729U + 3U);
    // mostly k > 0 (the interesting case), every fifth scenario k = 0
    spec.params.k = i % 5 == 0 ? 0.0 : rng.uniform(0.2, 2.0);
    World<kDim> world(spec);
    ASSERT_TRUE(world.setup(rng, false, false, true)) << spec.describe();
    bool last_ok = false;
    for (int e = 0; e <= events; ++e) {
      std::string what = "initial plan";
      if (e > 0) {
        if (last_ok && world.greedy()->path_size() > 1 && rng.chance(0.4)) {
          world.move_vehicle(world.greedy().path(), rng.range(1, 3));
          what = "vehicle moved";
        } else {
          what = random_map_event(world, rng);
        }
      }
      ASSERT_TRUE(world.ok()) << spec.describe();
      const std::string where = spec.describe() + " event " + std::to_string(e) + " (" + what + ")";
      const Status st = sliced_plan(*world.greedy(), e);
      const ref::P3 start = to_ref(world.start());
      const ref::P3 goal = to_ref(world.goal());
      const int h = world.ref_heading();
      const double lattice_opt = world.ref().optimum(start, h, goal, true);
      const double plain_opt = world.ref().optimum(start, h, goal, false);
      last_ok = false;
      ++tally.checks;
      if (plain_opt == ref::kInf) {
        ASSERT_TRUE(no_path(st)) << where << " status " << auvplan::status_name(st);
        continue;
      }
      ASSERT_EQ(st, Status::kOk) << where;
      ASSERT_TRUE(close_rel(world.greedy()->start_cost(), plain_opt))
          << where << " start_cost=" << world.greedy()->start_cost()
          << " T-free optimum=" << plain_opt;
      const std::vector<ref::P3> path = world.greedy().path();
      ASSERT_FALSE(path.empty()) << where;
      ASSERT_TRUE(path.front() == start && path.back() == goal) << where;
      const double full = world.ref().path_cost(path, h, true);
      ASSERT_NE(full, ref::kInf) << where << " greedy path is not a valid path";
      ASSERT_GE(full, lattice_opt * (1.0 - 1e-9)) << where;
      if (spec.params.k == 0.0) {
        ASSERT_TRUE(close_rel(full, lattice_opt))
            << where << " full=" << full << " opt=" << lattice_opt;
      }
      if (full > lattice_opt * (1.0 + 1e-9)) {
        ++tally.worse;
        if (full / lattice_opt > tally.worst_ratio) tally.worst_ratio = full / lattice_opt;
      }
      last_ok = true;
      if (world.start() == world.goal()) break;
    }
  }
}

TEST(CostGreedy, TwoD) {
  GreedyTally t;
  run_greedy<2>(0x6EEED002ULL, 200, 20, 10, t);
  std::cout << "[figures] greedy dim=2 checks=" << t.checks << " above_lattice_optimum=" << t.worse
            << " worst_ratio=" << t.worst_ratio << "\n";
}

TEST(CostGreedy, ThreeD) {
  GreedyTally t;
  run_greedy<3>(0x6EEED003ULL, 60, 8, 8, t);
  std::cout << "[figures] greedy dim=3 checks=" << t.checks << " above_lattice_optimum=" << t.worse
            << " worst_ratio=" << t.worst_ratio << "\n";
}

}  // namespace
}  // namespace auvplan_test
