// PlannerConfig::heuristic_weight on random maps: weight 1 plans optimal
// paths, weight w > 1 paths of cost <= w x optimal, on first plans and on
// replans after random map changes and start moves (50 maps per case, 4
// replans each; heavy: about 2.5 s on the host). References: the independent grid Dijkstra
// of reference_dijkstra.h for the length cost, and a plain Dijkstra over the
// planner's own search graph (written here) for the cost model (threat,
// current and the lattice's steering term). Each path is re-costed edge by
// edge, so the bound is checked on what the vehicle would fly, not only on
// start_cost().
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "owned_planner.h"
#include "planner_checks.h"
#include "reference_dijkstra.h"
#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

namespace heuristic_weight_random_test {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan_test::RefCell;
using auvplan_test::RefMap;
using auvplan_test::Rng;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaps = 50;
constexpr int kChanges = 4;

using auvplan_test::Owned;  // owned_planner.h

// Plain Dijkstra over the planner's search graph, from `start` to the
// nearest goal state; kInf when none is reachable.
template <class Graph>
double graph_dijkstra(const Graph& g, std::uint32_t start) {
  std::vector<double> dist(g.num_states(), kInf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[start] = 0.0;
  open.push({0.0, start});
  while (!open.empty()) {
    const Item top = open.top();
    open.pop();
    if (top.first > dist[top.second]) continue;
    if (g.is_goal(top.second)) return top.first;
    g.for_each_successor(top.second, [&](std::uint32_t t, double c, int /*move*/) {
      if (top.first + c < dist[t]) {
        dist[t] = top.first + c;
        open.push({dist[t], t});
      }
    });
  }
  return kInf;
}

// The planner's path re-costed on its graph, edge by edge; kInf if two
// consecutive states are not joined by an edge.
template <class P>
double path_cost_on_graph(const P& p) {
  double sum = 0.0;
  for (std::uint32_t k = 0; k + 1 < p.path_size(); ++k) {
    const std::uint32_t to = p.path_index(k + 1);
    double c = kInf;
    p.graph().for_each_successor(p.path_index(k), [&](std::uint32_t t, double e, int /*move*/) {
      if (t == to && e < c) c = e;
    });
    if (c == kInf) return kInf;
    sum += c;
  }
  return sum;
}

// Checks one plan's result against the optimum `opt`; "" or the failure.
std::string check_bound(Status st, double opt, double path_cost, double start_cost, double w) {
  std::ostringstream os;
  if (opt == kInf) {
    if (st != Status::kNoPath) os << "no path exists, planner says " << auvplan::status_name(st);
    return os.str();
  }
  if (st != Status::kOk) {
    os << "optimum " << opt << ", planner says " << auvplan::status_name(st);
    return os.str();
  }
  const double tol = 1e-9 * (1.0 + opt);
  if (path_cost < opt - tol) os << "path cost " << path_cost << " below the optimum " << opt;
  if (w == 1.0 && std::fabs(path_cost - opt) > tol) {
    os << "weight 1: path cost " << path_cost << ", optimum " << opt;
  }
  if (w == 1.0 && std::fabs(start_cost - opt) > tol) {
    os << "weight 1: start_cost " << start_cost << ", optimum " << opt;
  }
  if (path_cost > w * opt + tol) os << "path cost " << path_cost << " > " << w << " x " << opt;
  return os.str();
}

// The length cost against the independent grid Dijkstra.
template <int kDim>
void length_cost_run(double w, std::uint64_t seed, double& worst_ratio) {
  Rng rng(seed);
  const int width = kDim == 2 ? rng.range(16, 40) : rng.range(8, 14);
  const int height = kDim == 2 ? rng.range(16, 40) : rng.range(8, 14);
  const int depth = kDim == 2 ? 1 : rng.range(4, 8);
  RefMap map(kDim, width, height, depth, rng.chance(0.5));
  PlannerConfig cfg;
  cfg.dims = Dims{width, height, depth};
  cfg.corner_cutting = map.corner_cutting();
  cfg.heuristic_weight = w;
  using P = GridPlanner<kDim>;
  Owned<P> o;
  ASSERT_EQ(o.init(cfg, {}), Status::kOk);
  P& p = *o.p;
  auto random_cell = [&] {
    return RefCell{rng.range(0, width - 1), rng.range(0, height - 1), rng.range(0, depth - 1)};
  };
  const double density = rng.uniform() * 0.3;
  RefCell start = random_cell();
  RefCell goal = random_cell();
  for (std::size_t i = 0; i < map.cells(); ++i) {
    const RefCell c = map.cell(i);
    if (c == start || c == goal || !rng.chance(density)) continue;
    map.set_blocked(c, true);
    ASSERT_EQ(p.set_blocked(auvplan_test::to_core(c), true), Status::kOk);
  }
  ASSERT_EQ(p.set_goal(auvplan_test::to_core(goal)), Status::kOk);
  ASSERT_EQ(p.set_start(auvplan_test::to_core(start)), Status::kOk);
  for (int change = 0; change <= kChanges; ++change) {
    if (change > 0) {
      // move one cell along the path, then toggle a few cells near it
      if (p.path_size() > 1) start = auvplan_test::to_ref(p.path_cell(1));
      for (int t = 0; t < 3; ++t) {
        RefCell c = random_cell();
        if (p.path_size() > 2 && rng.chance(0.7)) {
          c = auvplan_test::to_ref(p.path_cell(
              static_cast<std::uint32_t>(rng.range(1, static_cast<int>(p.path_size()) - 1))));
        }
        if (c == start || c == goal) continue;
        const bool b = !map.free(c);
        map.set_blocked(c, !b);
        ASSERT_EQ(p.set_blocked(auvplan_test::to_core(c), !b), Status::kOk);
      }
      ASSERT_EQ(p.set_start(auvplan_test::to_core(start)), Status::kOk);
    }
    const Status st = p.plan();
    const auvplan_test::RefResult ref = auvplan_test::reference_dijkstra(map, start, goal);
    double cost = st == Status::kOk ? 0.0 : kInf;
    if (st == Status::kOk) {
      for (std::uint32_t k = 0; k + 1 < p.path_size(); ++k) {
        const RefCell a = auvplan_test::to_ref(p.path_cell(k));
        const RefCell b = auvplan_test::to_ref(p.path_cell(k + 1));
        ASSERT_TRUE(map.move_allowed(a, b.x - a.x, b.y - a.y, b.z - a.z))
            << "seed " << seed << " change " << change << ": illegal move at path cell " << k;
        cost += RefMap::move_length(b.x - a.x, b.y - a.y, b.z - a.z);
      }
      ASSERT_TRUE(auvplan_test::to_ref(p.path_cell(0)) == start);
      ASSERT_TRUE(auvplan_test::to_ref(p.path_cell(p.path_size() - 1)) == goal);
      if (ref.found && ref.cost > 0.0 && cost / ref.cost > worst_ratio) {
        worst_ratio = cost / ref.cost;
      }
    }
    const std::string e =
        check_bound(st, ref.found ? ref.cost : kInf, cost, p.start_cost(), p.heuristic_weight());
    ASSERT_TRUE(e.empty()) << kDim << "D seed " << seed << " weight " << w << " change " << change
                           << ": " << e;
  }
}

// The cost model (threat, a uniform current, steering in lattice mode)
// against Dijkstra over the planner's graph.
template <int kDim, bool kLattice>
void cost_model_run(double w, std::uint64_t seed, double& worst_ratio) {
  Rng rng(seed);
  const int width = kDim == 2 ? rng.range(14, 28) : rng.range(7, 11);
  const int height = kDim == 2 ? rng.range(14, 28) : rng.range(7, 11);
  const int depth = kDim == 2 ? 1 : rng.range(3, 6);
  PlannerConfig cfg;
  cfg.dims = Dims{width, height, depth};
  cfg.heuristic_weight = w;
  CostParams params;
  params.c = rng.uniform() * 2.0;
  params.r_min = 0.5;
  params.r_max = 2.5;
  params.k = kLattice ? 0.5 + rng.uniform() * 4.0 : 0.0;
  params.model = rng.chance(0.5) ? auvplan::CurrentModel::kEnergy : auvplan::CurrentModel::kPaper;
  params.a = params.model == auvplan::CurrentModel::kPaper ? rng.uniform() : 0.0;
  params.uniform_current = auvplan::Vec3(rng.uniform() * 0.6 - 0.3, rng.uniform() * 0.6 - 0.3,
                                         kDim == 3 ? rng.uniform() * 0.2 - 0.1 : 0.0);
  using P = GridPlanner<kDim, CostModel<kDim>, kLattice>;
  Owned<P> o;
  ASSERT_EQ(o.init(cfg, params), Status::kOk);
  P& p = *o.p;
  auto random_cell = [&] {
    return Cell{rng.range(0, width - 1), rng.range(0, height - 1), rng.range(0, depth - 1)};
  };
  const double density = rng.uniform() * 0.2;
  Cell start = random_cell();
  const Cell goal = random_cell();
  int heading = P::kNoHeading;
  for (int z = 0; z < depth; ++z) {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const Cell c{x, y, z};
        if (c == start || c == goal || !rng.chance(density)) continue;
        ASSERT_EQ(p.set_blocked(c, true), Status::kOk);
      }
    }
  }
  ASSERT_EQ(p.set_goal(goal), Status::kOk);
  ASSERT_EQ(p.set_start(start, heading), Status::kOk);
  for (int change = 0; change <= kChanges; ++change) {
    if (change > 0) {
      if (p.path_size() > 1) {
        const Cell next = p.path_cell(1);
        heading = kLattice ? p.graph().heading_of(p.path_index(1)) : P::kNoHeading;
        start = next;
      }
      for (int t = 0; t < 2; ++t) {
        Cell c = random_cell();
        if (p.path_size() > 2 && rng.chance(0.7)) {
          c = p.path_cell(
              static_cast<std::uint32_t>(rng.range(1, static_cast<int>(p.path_size()) - 1)));
        }
        if (c == start || c == goal) continue;
        ASSERT_EQ(p.set_blocked(c, p.grid().at(c) != auvplan::Occupancy::kBlocked), Status::kOk);
      }
      ASSERT_EQ(p.set_start(start, heading), Status::kOk);
    }
    const Status st = p.plan();
    // the same state the planner starts from
    const std::uint32_t s0 =
        p.graph().state(p.grid().index(start), kLattice ? heading : P::kNoHeading);
    const bool start_free = p.grid().at(start) == auvplan::Occupancy::kFree;
    const bool goal_ok = p.grid().at(goal) == auvplan::Occupancy::kFree &&
                         p.cost().threat(p.grid().index(goal)) != kInf;
    if (!start_free || !goal_ok) {
      ASSERT_TRUE(st == Status::kStartBlocked || st == Status::kGoalBlocked)
          << "seed " << seed << ": " << auvplan::status_name(st);
      continue;
    }
    const double opt = graph_dijkstra(p.graph(), s0);
    const double cost = st == Status::kOk ? path_cost_on_graph(p) : kInf;
    if (st == Status::kOk) {
      ASSERT_EQ(p.path_index(0), s0);
      if (opt > 0.0 && cost / opt > worst_ratio) worst_ratio = cost / opt;
    }
    const std::string e = check_bound(st, opt, cost, p.start_cost(), w);
    ASSERT_TRUE(e.empty()) << kDim << "D " << (kLattice ? "lattice" : "plain") << " seed " << seed
                           << " weight " << w << " change " << change << ": " << e;
  }
}

constexpr double kWeights[] = {1.0, 1.5, 3.0};

TEST(HeuristicWeightRandom, LengthCostWithinWeightOfDijkstra2D) {
  for (const double w : kWeights) {
    double worst = 1.0;
    for (int m = 0; m < kMaps; ++m) {
      length_cost_run<2>(w, 1000U + static_cast<std::uint64_t>(m), worst);
      if (HasFatalFailure()) return;
    }
    RecordProperty("worst_ratio_w" + std::to_string(w), std::to_string(worst));
    std::printf("2D length cost, weight %.1f: worst path / optimum %.4f\n", w, worst);
  }
}

TEST(HeuristicWeightRandom, LengthCostWithinWeightOfDijkstra3D) {
  for (const double w : kWeights) {
    double worst = 1.0;
    for (int m = 0; m < kMaps; ++m) {
      length_cost_run<3>(w, 2000U + static_cast<std::uint64_t>(m), worst);
      if (HasFatalFailure()) return;
    }
    std::printf("3D length cost, weight %.1f: worst path / optimum %.4f\n", w, worst);
  }
}

TEST(HeuristicWeightRandom, CostModelPlainWithinWeightOfGraphDijkstra) {
  for (const double w : kWeights) {
    double worst = 1.0;
    for (int m = 0; m < kMaps; ++m) {
      cost_model_run<2, false>(w, 3000U + static_cast<std::uint64_t>(m), worst);
      if (HasFatalFailure()) return;
      cost_model_run<3, false>(w, 4000U + static_cast<std::uint64_t>(m), worst);
      if (HasFatalFailure()) return;
    }
    std::printf("cost model plain, weight %.1f: worst path / optimum %.4f\n", w, worst);
  }
}

TEST(HeuristicWeightRandom, CostModelLatticeWithinWeightOfGraphDijkstra) {
  for (const double w : kWeights) {
    double worst = 1.0;
    for (int m = 0; m < kMaps; ++m) {
      cost_model_run<2, true>(w, 5000U + static_cast<std::uint64_t>(m), worst);
      if (HasFatalFailure()) return;
      cost_model_run<3, true>(w, 6000U + static_cast<std::uint64_t>(m), worst);
      if (HasFatalFailure()) return;
    }
    std::printf("cost model lattice, weight %.1f: worst path / optimum %.4f\n", w, worst);
  }
}

}  // namespace heuristic_weight_random_test
