// The lattice planner against the independent reference (reference_lattice.h)
// on random seeded scenarios: every current model, uniform and per-cell
// fields, corner cutting on and off, random c, r_min, r_max, k, a, with map,
// current and vehicle events; a smoke-sized family with d measured to the
// obstacle cells' boundary. After every event the planner's start_cost()
// and the reference's cost of the extracted path equal the reference
// optimum from the vehicle's cell and heading; no_path iff the reference
// finds none. The plain planner with k = 0 is checked the same way.
#include <gtest/gtest.h>

#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "cost_scenario.h"

namespace auvplan_test {
namespace {

using auvplan::Status;

struct Tally {
  int checks = 0;
  int no_paths = 0;
  int moves = 0;
  int failures = 0;
  int mid_changes = 0;  ///< map events between the slices of a replan
};

// Plans in slices of 1, 2 or 7 units, and after some slices that leave the
// replan unfinished applies a map event to every planner and reference of
// `world` (at most 3 per plan): a change in the middle of a repair, raises
// half done included.
template <int kDim, class P>
Status plan_with_changes(P& planner, World<kDim>& world, CostRng& rng, int n, int& applied) {
  static constexpr std::uint32_t kTiny[] = {1, 2, 7};
  Status st = Status::kInProgress;
  int changes = 0;
  for (std::uint32_t i = 0; st == Status::kInProgress && i < 100000000U; ++i) {
    const std::uint32_t k = kTiny[(i + static_cast<std::uint32_t>(n)) % 3U];
    st = planner.step(k);
    EXPECT_LE(planner.stats().search.last_step_work, k);
    if (planner.stats().search.last_step_work > k) break;
    if (st == Status::kInProgress && changes < 3 && rng.chance(0.01)) {
      ++changes;
      ++applied;
      (void)random_map_event(world, rng);
    }
  }
  return st;
}

template <int kDim, bool kLattice>
bool check_planner(CorePlanner<kDim, kLattice>& planner, const ref::LatticeReference& reference,
                   World<kDim>& world, bool with_turn, const std::string& where, Tally& tally,
                   bool& path_ok, CostRng* changes = nullptr) {
  const Status st = changes != nullptr ? plan_with_changes(*planner, world, *changes, tally.checks,
                                                           tally.mid_changes)
                                       : sliced_plan(*planner, tally.checks);
  const ref::P3 start = to_ref(world.start());
  const ref::P3 goal = to_ref(world.goal());
  const int heading = world.ref_heading();
  const double opt = reference.optimum(start, heading, goal, with_turn);
  path_ok = false;
  ++tally.checks;
  if (opt == ref::kInf) {
    ++tally.no_paths;
    EXPECT_TRUE(no_path(st)) << where << " status=" << auvplan::status_name(st)
                             << " start_cost=" << planner->start_cost();
    return no_path(st);
  }
  EXPECT_EQ(st, Status::kOk) << where << " reference optimum " << opt;
  if (st != Status::kOk) return false;
  bool good = true;
  const double sc = planner->start_cost();
  EXPECT_TRUE(close_rel(sc, opt)) << where << " start_cost=" << sc << " reference=" << opt;
  good &= close_rel(sc, opt);
  const std::vector<ref::P3> path = planner.path();
  EXPECT_FALSE(path.empty()) << where;
  if (path.empty()) return false;
  EXPECT_TRUE(path.front() == start && path.back() == goal) << where << " path ends wrong";
  good &= path.front() == start && path.back() == goal;
  const double pc = reference.path_cost(path, heading, with_turn);
  EXPECT_TRUE(close_rel(pc, opt)) << where << " path cost=" << pc << " reference=" << opt
                                  << " cells=" << path.size();
  good &= close_rel(pc, opt);
  path_ok = good;
  return good;
}

// compressed: the lattice planner keeps its states in a pool of cell blocks
// (PlannerConfig::lattice_cells) one short of the storage cells, so that
// the pool is in use but never full (border cells never get a block).
template <int kDim>
void run_family(std::uint64_t base_seed, int scenarios, int max_side, int events, Tally& tally,
                auvplan::DistanceMetric metric = auvplan::DistanceMetric::kCentre,
                bool mid_changes = false, bool compressed = false) {
  for (int i = 0; i < scenarios; ++i) {
    const std::uint64_t seed = base_seed + static_cast<std::uint64_t>(i);
    Spec spec = random_spec(seed, kDim, i, max_side);
    spec.params.distance = metric;
    if (compressed) {
      using G = auvplan::Grid<kDim>;
      spec.lattice_cells = static_cast<std::uint32_t>(G::storage_cells(spec.dims)) - 1U;
    }
    CostRng rng(seed * 7919U + 17U);
    World<kDim> world(spec);
    ASSERT_TRUE(world.setup(rng, true, true, false)) << spec.describe();
    bool failed = false;
    bool last_ok = false;  // the vehicle only drives on a consistent path
    for (int e = 0; e <= events && !failed; ++e) {
      std::string what = "initial plan";
      if (e > 0) {
        const bool can_move = last_ok && world.lattice()->path_size() > 1;
        if (can_move && rng.chance(0.4)) {
          world.move_vehicle(world.lattice().path(), rng.range(1, 3));
          ++tally.moves;
          what = "vehicle moved";
        } else {
          what = random_map_event(world, rng);
        }
      }
      ASSERT_TRUE(world.ok()) << spec.describe() << " core refused an event (" << what << ")";
      const std::string where = spec.describe() + " event " + std::to_string(e) + " (" + what + ")";
      bool lattice_path = false;
      bool plain_path = false;
      const bool a = check_planner(world.lattice(), world.ref(), world, true, "[lattice] " + where,
                                   tally, lattice_path, mid_changes ? &rng : nullptr);
      const bool b = check_planner(world.plain(), world.ref_k0(), world, false,
                                   "[plain k=0] " + where, tally, plain_path);
      if (!a || !b) {
        ++tally.failures;
        failed = true;  // one report per scenario is enough
      }
      last_ok = lattice_path;
      if (world.start() == world.goal()) break;
    }
    if (tally.failures > 5) {
      ADD_FAILURE() << "stopping after " << tally.failures << " failing scenarios";
      return;
    }
  }
}

// A small slice of the same families for the emulated cross run (not heavy).
TEST(CostLatticeRandomSmoke, TwoAndThreeD) {
  Tally t;
  run_family<2>(0x5A0E0002ULL, 24, 12, 8, t);
  run_family<3>(0x5A0E0003ULL, 9, 5, 6, t);
  EXPECT_GT(t.checks, 100);
}

// The same with d measured to the obstacle cells' boundary (the reference
// computes it by brute force, per axis max(|delta| - 1/2, 0)).
TEST(CostLatticeRandomBoundary, TwoAndThreeD) {
  Tally t;
  run_family<2>(0xB0DA5002ULL, 24, 12, 8, t, auvplan::DistanceMetric::kBoundary);
  run_family<3>(0xB0DA5003ULL, 9, 5, 6, t, auvplan::DistanceMetric::kBoundary);
  EXPECT_GT(t.checks, 100);
}

// The smoke families again with compressed lattice storage: the same
// reference optima (the search is the same, only its ids differ).
TEST(CostLatticeRandomCompressed, TwoAndThreeD) {
  Tally t;
  run_family<2>(0x5A0E0002ULL, 24, 12, 8, t, auvplan::DistanceMetric::kCentre, false, true);
  run_family<3>(0x5A0E0003ULL, 9, 5, 6, t, auvplan::DistanceMetric::kCentre, false, true);
  run_family<3>(0xC0570003ULL, 30, 8, 10, t, auvplan::DistanceMetric::kCentre, false, true);
  // and with map events between the slices of a repair
  run_family<2>(0x511CE002ULL, 20, 14, 8, t, auvplan::DistanceMetric::kCentre, true, true);
  EXPECT_GT(t.checks, 300);
}

TEST(CostLatticeRandom, TwoD) {
  Tally t;
  run_family<2>(0xC0570002ULL, 300, 20, 12, t);
  std::cout << "[figures] lattice_random dim=2 scenarios=300 checks=" << t.checks
            << " no_path=" << t.no_paths << " moves=" << t.moves << "\n";
}

// Map events between the slices of the lattice planner's replans (the
// plain planner then replans after them): the raise path's state (vertices
// queued for a raise, a raised vertex's rhs without them) across changes.
TEST(CostLatticeRandomSmoke, ChangesBetweenSlices) {
  Tally t;
  run_family<2>(0x511CE002ULL, 40, 14, 8, t, auvplan::DistanceMetric::kCentre, true);
  run_family<3>(0x511CE003ULL, 10, 6, 6, t, auvplan::DistanceMetric::kCentre, true);
  EXPECT_GT(t.checks, 100);
  EXPECT_GT(t.mid_changes, 50);
  std::cout << "[figures] lattice_random changes between slices: checks=" << t.checks
            << " mid_changes=" << t.mid_changes << "\n";
}

TEST(CostLatticeRandom, ThreeD) {
  Tally t;
  run_family<3>(0xC0570003ULL, 100, 8, 10, t);
  std::cout << "[figures] lattice_random dim=3 scenarios=100 checks=" << t.checks
            << " no_path=" << t.no_paths << " moves=" << t.moves << "\n";
}

}  // namespace
}  // namespace auvplan_test
