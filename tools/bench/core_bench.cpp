// Core planner benchmarks (Google Benchmark):
//   BM_FirstPlan2D  512x512, 20 % random blocks, 8-connected, no corner
//                   cutting, corner to corner: set_goal (restart) + plan()
//   BM_Replan2D     the vehicle has moved 20 cells along that path when a
//                   6x6 block appears on it 10 cells ahead; only the
//                   incremental replan is timed
//   BM_FirstPlan3D  128^3, 20 % random blocks, 26-connected, corner to corner
// Counters: expansions per plan, and for the replan its expansions as a
// fraction of a from-scratch plan on the same map. Before the benchmarks it
// prints the memory per cell, (sizeof(planner) + bytes_required) / cells,
// with the default capacities.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>

#include "bench_rng.h"

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;

using auvplan::bench::kSeed;
using auvplan::bench::Rng;
constexpr double kDensity = 0.20;

template <int kDim>
struct Setup {
  PlannerConfig cfg;
  std::vector<std::uint8_t> memory;
  Arena arena;
  std::unique_ptr<GridPlanner<kDim>> planner = std::make_unique<GridPlanner<kDim>>();
  Cell start;
  Cell goal;
  bool ok = false;
};

// The first free cell walking the diagonal from `from` towards `towards`.
template <int kDim>
Cell free_near(const GridPlanner<kDim>& p, const Cell& from, int step) {
  const Dims& d = p.grid().dims();
  for (int k = 0; k < d.width; ++k) {
    for (int j = 0; j <= k; ++j) {
      const Cell c{from.x + step * (k - j), from.y + step * j, kDim == 3 ? from.z + step * k : 0};
      if (p.grid().at(c) == auvplan::Occupancy::kFree) return c;
    }
  }
  return from;
}

// Random map; start and goal free cells near opposite corners, in the same
// connected region (checked by planning once).
template <int kDim>
void make_setup(Setup<kDim>& s, int size) {
  s.cfg.dims = Dims{size, size, kDim == 3 ? size : 1};
  s.cfg.corner_cutting = false;
  s.memory.assign(GridPlanner<kDim>::bytes_required(s.cfg), 0);
  s.arena = Arena(s.memory.data(), s.memory.size());
  GridPlanner<kDim>& p = *s.planner;
  if (p.init(s.arena, s.cfg) != Status::kOk) return;
  Rng rng(kSeed + static_cast<std::uint64_t>(kDim));
  const int depth = kDim == 3 ? size : 1;
  for (int z = 0; z < depth; ++z) {
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        if (rng.uniform() < kDensity) (void)p.set_blocked(Cell{x, y, z}, true);
      }
    }
  }
  s.start = free_near(p, Cell{0, 0, 0}, 1);
  const int far = size - 1;
  s.goal = free_near(p, Cell{far, far, kDim == 3 ? far : 0}, -1);
  s.ok = p.set_goal(s.goal) == Status::kOk && p.set_start(s.start) == Status::kOk &&
         p.plan() == Status::kOk;
}

template <int kDim>
double bytes_per_cell(int size) {
  PlannerConfig cfg;
  cfg.dims = Dims{size, size, kDim == 3 ? size : 1};
  const double cells = static_cast<double>(size) * size * (kDim == 3 ? size : 1);
  return static_cast<double>(sizeof(GridPlanner<kDim>) + GridPlanner<kDim>::bytes_required(cfg)) /
         cells;
}

template <int kDim>
void first_plan(benchmark::State& state, int size) {
  Setup<kDim> s;
  make_setup(s, size);
  if (!s.ok) {
    state.SkipWithError("no path between the corners");
    return;
  }
  GridPlanner<kDim>& p = *s.planner;
  std::uint64_t expansions = 0;
  for (auto _ : state) {
    (void)_;
    const std::uint64_t before = p.stats().search.expansions;
    (void)p.set_goal(s.goal);  // restart: forget the search, keep the map
    const Status st = p.plan();
    benchmark::DoNotOptimize(st);
    expansions += p.stats().search.expansions - before;
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  state.counters["cost"] = p.start_cost();
  state.counters["bytes_per_cell"] = bytes_per_cell<kDim>(size);
}

void BM_FirstPlan2D(benchmark::State& state) { first_plan<2>(state, 512); }
void BM_FirstPlan3D(benchmark::State& state) { first_plan<3>(state, 128); }

void BM_Replan2D(benchmark::State& state) {
  Setup<2> s;
  make_setup(s, 512);
  if (!s.ok) {
    state.SkipWithError("no path between the corners");
    return;
  }
  GridPlanner<2>& p = *s.planner;
  constexpr std::uint32_t kMoved = 20;  // cells the vehicle has travelled
  constexpr std::uint32_t kAhead = 10;  // where the block appears, ahead of it
  std::uint64_t scratch = 0;
  std::uint64_t replan = 0;
  double cost = 0.0;
  for (auto _ : state) {
    (void)_;
    state.PauseTiming();
    // from scratch on the original map, then the vehicle moves along the path
    (void)p.set_start(s.start);
    std::uint64_t before = p.stats().search.expansions;
    (void)p.set_goal(s.goal);
    if (p.plan() != Status::kOk || p.path_size() <= kMoved + kAhead + 3U) {
      state.SkipWithError("path too short");
      break;
    }
    scratch += p.stats().search.expansions - before;
    const Cell vehicle = p.path_cell(kMoved);
    const Cell centre = p.path_cell(kMoved + kAhead);
    (void)p.set_start(vehicle);
    (void)p.plan();  // consistent at the new start (no change: no work)
    const Cell lo{centre.x - 2, centre.y - 2, 0};
    const Cell hi{centre.x + 3, centre.y + 3, 0};
    // remember which cells the block covers that were free, to restore them
    std::vector<Cell> was_free;
    for (int y = lo.y; y <= hi.y; ++y) {
      for (int x = lo.x; x <= hi.x; ++x) {
        if (p.grid().at(Cell{x, y, 0}) == auvplan::Occupancy::kFree) was_free.push_back({x, y, 0});
      }
    }
    (void)p.set_box(lo, hi, true);
    before = p.stats().search.expansions;
    state.ResumeTiming();

    const Status st = p.plan();
    benchmark::DoNotOptimize(st);

    state.PauseTiming();
    replan += p.stats().search.expansions - before;
    cost = p.start_cost();
    for (const Cell& c : was_free) (void)p.set_blocked(c, false);  // the original map again
    state.ResumeTiming();
  }
  const auto n = static_cast<double>(state.iterations());
  if (n > 0 && scratch > 0) {
    state.counters["expansions"] = static_cast<double>(replan) / n;
    state.counters["scratch_expansions"] = static_cast<double>(scratch) / n;
    state.counters["ratio"] = static_cast<double>(replan) / static_cast<double>(scratch);
    state.counters["cost"] = cost;
  }
}

BENCHMARK(BM_FirstPlan2D)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Replan2D)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FirstPlan3D)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  std::printf("bytes per cell, plain mode, default capacities:\n");
  std::printf("  512x512   %.3f  (sizeof(GridPlanner<2>) = %zu)\n", bytes_per_cell<2>(512),
              sizeof(GridPlanner<2>));
  std::printf("  128^3     %.3f  (sizeof(GridPlanner<3>) = %zu)\n", bytes_per_cell<3>(128),
              sizeof(GridPlanner<3>));
  std::fflush(stdout);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
