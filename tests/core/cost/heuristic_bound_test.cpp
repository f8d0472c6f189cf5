// The move-floor heuristic (core/include/auvplan/core/move_bound.h) against
// the independent reference (reference_lattice.h) on random seeded
// scenarios: every current model, uniform currents (the bound's case) and
// per-cell fields (the scaled distance), random c, r_min, r_max, k, a and
// weights, with map, vehicle and uniform-current events, both settings of
// rederive_on_current_change. After every event:
//   - each planner's cost equals the reference optimum (lattice: with T;
//     plain k = 0 and greedy: without T), no path iff the reference has none;
//   - h(vehicle, s) <= the reference's T-free optimum from the vehicle to s
//     for every cell s (admissible), and h(vehicle, t) <= h(vehicle, s) +
//     c(s, t) for every allowed move (consistent);
//   - h(a, c) <= h(a, b) + h(b, c) for random triples (what k_m needs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include "cost_scenario.h"

namespace auvplan_test {
namespace heuristic_bound {

using auvplan::Cell;
using auvplan::Status;

struct Tally {
  int scenarios = 0;
  int checks = 0;
  long long bound_checks = 0;
  int current_changes = 0;
  int bound_scenarios = 0;  ///< scenarios where the bound beat the scaled distance somewhere
  int failures = 0;
};

bool not_above(double h, double cost) { return h <= cost + 1e-9 * (cost > 1.0 ? cost : 1.0); }

template <int kDim, class Graph>
bool check_heuristic(const Graph& graph, const World<kDim>& world, CostRng& rng,
                     const std::string& where, Tally& tally) {
  const ref::LatticeReference& r = world.ref_k0();
  const Cell start = world.start();
  const std::vector<double> cost = r.costs_from(to_ref(start));
  bool good = true;
  world.for_each_cell([&](const Cell& s) {
    if (!good) return;
    const std::size_t i = r.index(to_ref(s));
    const double h = graph.heuristic(start, s);
    ++tally.bound_checks;
    if (!not_above(h, cost[i])) {
      ADD_FAILURE() << where << " h(" << s.x << "," << s.y << "," << s.z << ") = " << h
                    << " > cost " << cost[i];
      good = false;
      return;
    }
    if (cost[i] == ref::kInf) return;
    for (int m = 0; m < r.num_moves(); ++m) {
      const double e = r.edge(to_ref(s), m);
      if (e == ref::kInf) continue;
      const ref::Move& mv = r.move(m);
      const Cell t{s.x + mv.dx, s.y + mv.dy, s.z + mv.dz};
      const double ht = graph.heuristic(start, t);
      if (!not_above(ht, h + e)) {
        ADD_FAILURE() << where << " inconsistent: h(t) = " << ht << " > h(s) " << h << " + c " << e;
        good = false;
        return;
      }
    }
  });
  for (int k = 0; k < 50 && good; ++k) {
    const Cell a = world.random_cell(rng);
    const Cell b = world.random_cell(rng);
    const Cell c = world.random_cell(rng);
    const double hac = graph.heuristic(a, c);
    const double sum = graph.heuristic(a, b) + graph.heuristic(b, c);
    if (!not_above(hac, sum)) {
      ADD_FAILURE() << where << " triangle: h(a,c) = " << hac << " > " << sum;
      good = false;
    }
  }
  return good;
}

template <int kDim, bool kLattice>
bool check_cost(CorePlanner<kDim, kLattice>& planner, const ref::LatticeReference& reference,
                const World<kDim>& world, bool with_turn, int n, const std::string& where,
                Tally& tally) {
  const Status st = sliced_plan(*planner, n);
  const double opt = reference.optimum(to_ref(world.start()), world.ref_heading(),
                                       to_ref(world.goal()), with_turn);
  ++tally.checks;
  if (opt == ref::kInf) {
    EXPECT_TRUE(no_path(st)) << where << " status " << auvplan::status_name(st);
    return no_path(st);
  }
  EXPECT_EQ(st, Status::kOk) << where << " reference optimum " << opt;
  if (st != Status::kOk) return false;
  EXPECT_TRUE(close_rel(planner->start_cost(), opt))
      << where << " start_cost " << planner->start_cost() << " reference " << opt;
  return close_rel(planner->start_cost(), opt);
}

template <int kDim>
auvplan::Vec3 random_current(CostRng& rng, double speed) {
  auvplan::Vec3 w = random_direction(rng, kDim) * random_magnitude(rng, speed);
  if (kDim == 2) w.z() = 0.0;
  return w;
}

template <int kDim>
void run_family(std::uint64_t base_seed, int scenarios, int max_side, int events, Tally& tally) {
  for (int i = 0; i < scenarios; ++i) {
    const std::uint64_t seed = base_seed + static_cast<std::uint64_t>(i);
    Spec spec = random_spec(seed, kDim, i, max_side);
    CostRng rng(seed * 6271U + 5U);
    // two uniform scenarios in three: the bound's case
    if (i % 3 != 2 && spec.params.per_cell_current) {
      spec.field = FieldKind::kUniform;
      spec.params.per_cell_current = false;
      spec.params.uniform_current = random_current<kDim>(rng, spec.params.speed);
    }
    spec.rederive_on_current_change = rng.chance(0.5);
    World<kDim> world(spec);
    ASSERT_TRUE(world.setup(rng, true, true, true)) << spec.describe();
    ++tally.scenarios;
    bool beat = false;
    bool failed = false;
    bool last_ok = false;
    for (int e = 0; e <= events && !failed; ++e) {
      std::string what = "initial plan";
      if (e > 0) {
        const int kind = rng.range(0, 9);
        if (last_ok && kind <= 2 && world.lattice()->path_size() > 1) {
          world.move_vehicle(world.lattice().path(), rng.range(1, 3));
          what = "vehicle moved";
        } else if (kind <= 5 && !spec.params.per_cell_current) {
          world.set_uniform_current(random_current<kDim>(rng, spec.params.speed));
          ++tally.current_changes;
          what = "uniform current";
        } else {
          what = random_map_event(world, rng);
        }
      }
      ASSERT_TRUE(world.ok()) << spec.describe() << " core refused an event (" << what << ")";
      const std::string where = spec.describe() +
                                " rederive=" + std::to_string(spec.rederive_on_current_change) +
                                " event " + std::to_string(e) + " (" + what + ")";
      bool good =
          check_cost(world.lattice(), world.ref(), world, true, e, "[lattice] " + where, tally);
      last_ok = good && world.lattice()->path_size() > 1 &&
                world.lattice().path().front() == to_ref(world.start());
      last_ok &= world.ref().optimum(to_ref(world.start()), world.ref_heading(),
                                     to_ref(world.goal()), true) != ref::kInf;
      good &= check_cost(world.plain(), world.ref_k0(), world, false, e + 1, "[plain k=0] " + where,
                         tally);
      good &= check_cost(world.greedy(), world.ref_k0(), world, false, e + 2, "[greedy] " + where,
                         tally);
      good &= check_heuristic(world.lattice()->graph(), world, rng, "[lattice h] " + where, tally);
      good &= check_heuristic(world.plain()->graph(), world, rng, "[plain h] " + where, tally);
      const auto& cm = world.plain()->cost();
      const Cell g = world.goal();
      const Cell s = world.start();
      const double h = cm.heuristic(g.x - s.x, g.y - s.y, g.z - s.z);
      beat |= h > cm.heuristic_scale() * auvplan::grid_distance(g.x - s.x, g.y - s.y, g.z - s.z);
      if (!good) {
        ++tally.failures;
        failed = true;
      }
      if (world.start() == world.goal()) break;
    }
    if (beat) ++tally.bound_scenarios;
    if (tally.failures > 5) {
      ADD_FAILURE() << "stopping after " << tally.failures << " failing scenarios";
      return;
    }
  }
}

TEST(CostHeuristicBound, RandomTwoD) {
  Tally t;
  run_family<2>(0x4E0B0002ULL, 240, 14, 10, t);
  EXPECT_GT(t.bound_scenarios, 60);
  std::cout << "[figures] heuristic_bound dim=2 scenarios=" << t.scenarios
            << " plan_checks=" << t.checks << " bound_checks=" << t.bound_checks
            << " current_changes=" << t.current_changes
            << " bound_above_scaled_distance=" << t.bound_scenarios << "\n";
}

TEST(CostHeuristicBound, RandomThreeD) {
  Tally t;
  run_family<3>(0x4E0B0003ULL, 80, 7, 8, t);
  EXPECT_GT(t.bound_scenarios, 20);
  std::cout << "[figures] heuristic_bound dim=3 scenarios=" << t.scenarios
            << " plan_checks=" << t.checks << " bound_checks=" << t.bound_checks
            << " current_changes=" << t.current_changes
            << " bound_above_scaled_distance=" << t.bound_scenarios << "\n";
}

// With the benchmark's full cost (paper model, a = 1, default weights, 0.5
// along +x) the straight diagonal is the cheapest way to the far corner in
// free space, and the bound finds exactly its cost (the scaled distance
// had the length alone).
TEST(CostHeuristicBound, ExactOnTheDiagonal) {
  auvplan::CostParams p;
  p.c = 0.5;
  p.r_max = 3.0;
  p.k = 1.0;
  p.a = 1.0;
  p.model = auvplan::CurrentModel::kPaper;
  p.uniform_current = auvplan::Vec3(0.5, 0.0, 0.0);
  auvplan::PlannerConfig cfg;
  cfg.dims = auvplan::Dims{8, 8, 8};
  CorePlanner<3, false> p3;
  ASSERT_EQ(p3.init(cfg, p), Status::kOk);
  EXPECT_NEAR(p3->cost().heuristic(127, 127, 127), 127.0 * (std::sqrt(3.0) + 2.3), 1e-7);
  cfg.dims = auvplan::Dims{8, 8, 1};
  CorePlanner<2, false> p2;
  ASSERT_EQ(p2.init(cfg, p), Status::kOk);
  EXPECT_NEAR(p2->cost().heuristic(511, 511, 0), 511.0 * (std::sqrt(2.0) + 2.0), 1e-7);
  // downstream: the length alone; upstream: the 180-degree weight on top
  EXPECT_NEAR(p2->cost().heuristic(10, 0, 0), 10.0, 1e-9);
  EXPECT_NEAR(p2->cost().heuristic(-10, 0, 0), 20.0, 1e-9);
}

// A new uniform current's bound is built inside step(n)'s budget: with
// step(1) no step does more than one unit, and the plan still matches a
// planner that was given the current at init().
TEST(CostHeuristicBound, BuildIsSlicedIntoSteps) {
  auvplan::CostParams p;
  p.c = 0.5;
  p.r_max = 2.0;
  p.a = 1.0;
  p.model = auvplan::CurrentModel::kPaper;
  auvplan::PlannerConfig cfg;
  cfg.dims = auvplan::Dims{12, 10, 6};
  CorePlanner<3, false> late;
  CorePlanner<3, false> early;
  ASSERT_EQ(late.init(cfg, p), Status::kOk);
  p.uniform_current = auvplan::Vec3(0.3, -0.2, 0.1);
  ASSERT_EQ(early.init(cfg, p), Status::kOk);
  for (auto* q : {&late, &early}) {
    ASSERT_EQ((*q)->set_box(Cell{4, 0, 0}, Cell{5, 7, 5}, true), Status::kOk);
    ASSERT_EQ((*q)->set_goal(Cell{11, 9, 5}), Status::kOk);
    ASSERT_EQ((*q)->set_start(Cell{0, 0, 0}), Status::kOk);
  }
  ASSERT_EQ(late->plan(), Status::kOk);
  ASSERT_EQ(late->set_uniform_current(p.uniform_current), Status::kOk);
  EXPECT_TRUE(late->cost().heuristic_pending());
  Status st = Status::kInProgress;
  std::uint32_t steps = 0;
  while (st == Status::kInProgress && steps < 1000000U) {
    st = late->step(1);
    ++steps;
    ASSERT_LE(late->stats().search.last_step_work, 1U);
  }
  EXPECT_GE(steps, auvplan::MoveBound<3>::kBuildUnits);
  ASSERT_EQ(st, Status::kOk);
  ASSERT_EQ(early->plan(), Status::kOk);
  EXPECT_TRUE(close_rel(late->start_cost(), early->start_cost()))
      << late->start_cost() << " vs " << early->start_cost();
  EXPECT_DOUBLE_EQ(late->cost().heuristic(5, 4, 3), early->cost().heuristic(5, 4, 3));
}

}  // namespace heuristic_bound
}  // namespace auvplan_test
