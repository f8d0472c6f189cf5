// Sensor-mission replans against the independent reference
// (reference_lattice.h): the planners start on an empty map (prior none),
// the vehicle follows the plain planner's path and after every move learns
// the true state of the cells within a radius, so almost every change is a
// cell becoming blocked; now and then the truth
// frees or blocks a cell far away, learned when seen, so frees and their
// threat decreases mix in. Random cost models (threat c / d with r_min and
// r_max, paper and energy currents, steering k for the lattice planner),
// corner cutting on and off, 2D and 3D, plans sliced or not. After every
// replan start_cost() and the reference's cost of the extracted path equal
// the reference optimum from the vehicle's cell (and heading); no path iff
// the reference has none.
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "cost_scenario.h"

namespace discovery_random_test {

using auvplan::Cell;
using auvplan::Status;
using auvplan_test::close_rel;
using auvplan_test::CostRng;
using auvplan_test::World;
namespace ref = auvplan_test::ref;

struct Tally {
  int checks = 0;
  int replans = 0;
  int failures = 0;
  std::uint64_t rederived = 0;
};

template <int kDim, bool kLattice>
bool check(auvplan_test::CorePlanner<kDim, kLattice>& planner,
           const ref::LatticeReference& reference, const World<kDim>& w, bool with_turn,
           const std::string& where, Tally& tally) {
  const Status st = auvplan_test::sliced_plan(*planner, tally.checks);
  ++tally.checks;
  const ref::P3 start = auvplan_test::to_ref(w.start());
  const ref::P3 goal = auvplan_test::to_ref(w.goal());
  const int heading = w.ref_heading();
  const double opt = reference.optimum(start, heading, goal, with_turn);
  if (opt == ref::kInf) {
    EXPECT_TRUE(auvplan_test::no_path(st)) << where << " status " << auvplan::status_name(st);
    return auvplan_test::no_path(st);
  }
  EXPECT_EQ(st, Status::kOk) << where << " reference optimum " << opt;
  if (st != Status::kOk) return false;
  const double sc = planner->start_cost();
  EXPECT_TRUE(close_rel(sc, opt)) << where << " start_cost " << sc << " reference " << opt;
  const std::vector<ref::P3> path = planner.path();
  const bool ends = !path.empty() && path.front() == start && path.back() == goal;
  EXPECT_TRUE(ends) << where << " path ends wrong";
  if (!ends) return false;
  const double pc = reference.path_cost(path, heading, with_turn);
  EXPECT_TRUE(close_rel(pc, opt)) << where << " path cost " << pc << " reference " << opt;
  return close_rel(sc, opt) && close_rel(pc, opt);
}

template <int kDim>
void run_family(std::uint64_t base_seed, int scenarios, int max_side, int max_moves, Tally& tally) {
  for (int i = 0; i < scenarios; ++i) {
    const std::uint64_t seed = base_seed + static_cast<std::uint64_t>(i);
    auvplan_test::Spec spec = auvplan_test::random_spec(seed, kDim, i, max_side);
    const double density = 0.1 + 0.25 * static_cast<double>(i % 5) / 4.0;
    spec.density = 0.0;  // the planners know nothing
    CostRng rng(seed * 104729U + 3U);
    World<kDim> world(spec);
    ASSERT_TRUE(world.setup(rng, true, true, false)) << spec.describe();
    const auvplan::Dims& d = spec.dims;
    auto at = [&](const Cell& c) {
      return static_cast<std::size_t>((c.z * d.height + c.y) * d.width + c.x);
    };
    std::vector<std::uint8_t> truth(static_cast<std::size_t>(d.width) *
                                        static_cast<std::size_t>(d.height) *
                                        static_cast<std::size_t>(d.depth),
                                    0);
    std::vector<std::uint8_t> known(truth.size(), 0);
    world.for_each_cell([&](const Cell& c) { truth[at(c)] = rng.chance(density) ? 1U : 0U; });
    truth[at(world.start())] = 0;
    truth[at(world.goal())] = 0;
    // the sensor sees at least every neighbour (sqrt 3 in 3D)
    const double range = rng.uniform(1.8, kDim == 2 ? 5.0 : 3.5);
    const std::uint64_t rederived0 =
        world.plain()->stats().rederived + world.lattice()->stats().rederived;
    bool failed = false;
    for (int move = 0; move <= max_moves && !failed; ++move) {
      if (move > 0) {
        const std::vector<ref::P3> path = world.plain().path();
        if (path.size() < 2) break;
        world.move_vehicle(path, 1);
        if (rng.chance(0.3)) {
          // the truth changes, mostly near the vehicle (seen at once: an
          // obstacle it knows may vanish), never at the vehicle or the goal
          const Cell v = world.start();
          const int r = 3;
          const Cell near{v.x + rng.range(-r, r), v.y + rng.range(-r, r),
                          kDim == 3 ? v.z + rng.range(-r, r) : 0};
          const Cell c = rng.chance(0.8) && world.in_grid(near) ? near : world.random_cell(rng);
          if (c != world.start() && c != world.goal()) truth[at(c)] ^= 1U;
        }
      }
      const Cell v = world.start();
      int learned = 0;
      world.for_each_cell([&](const Cell& c) {
        const double dx = c.x - v.x;
        const double dy = c.y - v.y;
        const double dz = c.z - v.z;
        if (dx * dx + dy * dy + dz * dz > range * range) return;
        if (truth[at(c)] == known[at(c)]) return;
        known[at(c)] = truth[at(c)];
        world.apply_cell(c, truth[at(c)] != 0U);
        ++learned;
      });
      ASSERT_TRUE(world.ok()) << spec.describe();
      if (move > 0 && learned == 0) continue;
      ++tally.replans;
      const std::string where = spec.describe() + " move " + std::to_string(move);
      const bool a = check(world.lattice(), world.ref(), world, true, "[lattice] " + where, tally);
      const bool b =
          check(world.plain(), world.ref_k0(), world, false, "[plain k=0] " + where, tally);
      if (!a || !b) {
        ++tally.failures;
        failed = true;
      }
      if (world.start() == world.goal()) break;
    }
    tally.rederived +=
        world.plain()->stats().rederived + world.lattice()->stats().rederived - rederived0;
    if (tally.failures > 5) {
      ADD_FAILURE() << "stopping after " << tally.failures << " failing scenarios";
      return;
    }
  }
}

TEST(CostDiscoveryRandom, TwoD) {
  Tally t;
  run_family<2>(0xD15C0002ULL, 100, 26, 60, t);
  EXPECT_GT(t.replans, 300);
  std::cout << "[figures] discovery_random dim=2 scenarios=100 replans=" << t.replans
            << " checks=" << t.checks << " rederived=" << t.rederived << "\n";
}

TEST(CostDiscoveryRandom, ThreeD) {
  Tally t;
  run_family<3>(0xD15C0003ULL, 40, 10, 30, t);
  EXPECT_GT(t.replans, 100);
  std::cout << "[figures] discovery_random dim=3 scenarios=40 replans=" << t.replans
            << " checks=" << t.checks << " rederived=" << t.rederived << "\n";
}

}  // namespace discovery_random_test
