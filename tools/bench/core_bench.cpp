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
//
// `auvplan-core-bench --realtime [--reps N]` (no Google Benchmark run): the
// worst single core call and the worst step(2000) (the node's default
// budget) after one change, per mode (plain, greedy, lattice), 2D and 3D,
// r_max 3 and 15, for two changes on a sparse map in open water: freeing
// (and re-blocking) one isolated obstacle cell, and adding (and removing) a
// 4x4x4 box next to the path (4x4 in 2D). Times are the max over the
// repetitions of thread CPU time (clock_gettime); `work` is
// stats().search.last_step_work where the planner has it (expansions
// otherwise). With AUVPLAN_RT_CURRENT=1 in the environment it compares
// instead a restart with a sliced re-derivation of every vertex after
// uniform-current changes.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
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

// ---- --realtime -----------------------------------------------------------

// Thread CPU time: on a shared machine, wall-clock maxima are preemptions.
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  }
};
double us_since(double t0) { return Clock::now() - t0; }

struct Worst {
  double call_us = 0.0;  ///< the change call itself (set_blocked / set_box)
  double step_us = 0.0;  ///< the slowest step(budget) until consistent
  std::uint32_t step_work = 0;
  std::uint32_t steps = 0;  ///< most steps to a consistent path
  void add(double call, double step, std::uint32_t work, std::uint32_t n) {
    if (call > call_us) call_us = call;
    if (step > step_us) step_us = step;
    if (work > step_work) step_work = work;
    if (n > steps) steps = n;
  }
};

template <class P>
std::uint32_t step_work_of(const P& p) {
#if defined(AUVPLAN_PLANNER_BUDGETED)
  return p.stats().search.last_step_work;
#else
  return p.stats().search.last_step_expansions;
#endif
}

// Steps with `budget` until the planner is no longer in progress; the
// slowest step and its work.
template <class P>
void settle(P& p, std::uint32_t budget, double& worst_us, std::uint32_t& worst_work,
            std::uint32_t& steps) {
  worst_us = 0.0;
  worst_work = 0;
  steps = 0;
  Status st = Status::kInProgress;
  while (st == Status::kInProgress && steps < 2000000U) {
    const Clock::time_point t0 = Clock::now();
    st = p.step(budget);
    const double us = us_since(t0);
    ++steps;
    if (us > worst_us) worst_us = us;
    if (step_work_of(p) > worst_work) worst_work = step_work_of(p);
  }
}

template <int kDim, bool kLattice>
void realtime_case(const char* mode, const Dims& dims, double r_max, double k, int reps) {
  using P = GridPlanner<kDim, auvplan::CostModel<kDim>, kLattice>;
  PlannerConfig cfg;
  cfg.dims = dims;
  auvplan::CostParams params;
  params.c = 1.0;
  params.r_max = r_max;
  params.k = k;
  params.turn_mode = kLattice ? auvplan::TurnMode::kLattice : auvplan::TurnMode::kGreedy;
  std::vector<std::uint8_t> memory(P::bytes_required(cfg, params));
  Arena arena(memory.data(), memory.size());
  auto p = std::make_unique<P>();
  if (p->init(arena, cfg, params) != Status::kOk) {
    std::printf("%s: init failed\n", mode);
    return;
  }
  // open water: isolated obstacle cells, one per (2 r_max + 6)^dim block
  Rng rng(kSeed + 11U);
  const int gap = static_cast<int>(2.0 * r_max) + 6;
  std::vector<Cell> isolated;
  const int z0 = kDim == 3 ? (gap / 2 < dims.depth / 2 ? gap / 2 : dims.depth / 2) : 0;
  for (int z = z0; z < (kDim == 3 ? dims.depth : 1); z += gap) {
    for (int y = gap / 2; y < dims.height; y += gap) {
      for (int x = gap / 2; x < dims.width; x += gap) {
        const int jx = static_cast<int>(rng.uniform() * 5.0) - 2;
        const int jy = static_cast<int>(rng.uniform() * 5.0) - 2;
        const Cell c{x + jx, y + jy, kDim == 3 ? z : 0};
        if (p->grid().in_bounds(c)) {
          (void)p->set_blocked(c, true);
          isolated.push_back(c);
        }
      }
    }
  }
  const Cell start{1, 1, kDim == 3 ? 1 : 0};
  const Cell goal{dims.width - 2, dims.height - 2, kDim == 3 ? dims.depth - 2 : 0};
  (void)p->set_goal(goal);
  (void)p->set_start(start);
  if (p->plan() != Status::kOk) {
    std::printf("%s: no first plan\n", mode);
    return;
  }
  constexpr std::uint32_t kBudget = 2000;
  Worst free_cell;
  Worst add_box;
  double us = 0.0;
  std::uint32_t work = 0;
  std::uint32_t steps = 0;
  for (int r = 0; r < reps && !isolated.empty(); ++r) {
    // the isolated obstacle nearest to the middle of the path
    const Cell mid = p->path_cell(p->path_size() / 2);
    Cell best = isolated.front();
    long best_d = 1L << 60;
    for (const Cell& c : isolated) {
      const long d = static_cast<long>(c.x - mid.x) * (c.x - mid.x) +
                     static_cast<long>(c.y - mid.y) * (c.y - mid.y) +
                     static_cast<long>(c.z - mid.z) * (c.z - mid.z);
      if (d < best_d) {
        best_d = d;
        best = c;
      }
    }
    Clock::time_point t0 = Clock::now();
    (void)p->set_blocked(best, false);
    double call = us_since(t0);
    settle(*p, kBudget, us, work, steps);
    free_cell.add(call, us, work, steps);
    t0 = Clock::now();
    (void)p->set_blocked(best, true);
    call = us_since(t0);
    settle(*p, kBudget, us, work, steps);
    free_cell.add(call, us, work, steps);

    // a 4x4(x4) box next to the path, 10 cells after its middle, and away
    const std::uint32_t at =
        p->path_size() / 2 + 10U < p->path_size() ? p->path_size() / 2 + 10U : p->path_size() / 2;
    const Cell c = p->path_cell(at);
    const Cell lo{c.x + 1, c.y + 1, kDim == 3 ? c.z : 0};
    const Cell hi{c.x + 4, c.y + 4, kDim == 3 ? c.z + 3 : 0};
    t0 = Clock::now();
    (void)p->set_box(lo, hi, true);
    call = us_since(t0);
    settle(*p, kBudget, us, work, steps);
    add_box.add(call, us, work, steps);
    t0 = Clock::now();
    (void)p->set_box(lo, hi, false);
    call = us_since(t0);
    settle(*p, kBudget, us, work, steps);
    add_box.add(call, us, work, steps);
    // the boxes may have freed isolated cells: put them back
    for (const Cell& q : isolated) {
      if (p->grid().at(q) == auvplan::Occupancy::kFree) (void)p->set_blocked(q, true);
    }
    (void)p->plan();
  }
  const std::string size = std::to_string(dims.width) + "x" + std::to_string(dims.height) +
                           (kDim == 3 ? "x" + std::to_string(dims.depth) : std::string());
#if defined(AUVPLAN_PLANNER_BUDGETED)
  std::printf(
      "  [recoveries %u, expansions %llu, dirty overflows %u, field units %llu, reports "
      "%llu, re-derived %llu]\n",
      p->stats().recoveries, static_cast<unsigned long long>(p->stats().search.expansions),
      p->stats().dirty_overflows, static_cast<unsigned long long>(p->stats().field_units),
      static_cast<unsigned long long>(p->stats().field_reports),
      static_cast<unsigned long long>(p->stats().rederived));
#endif
  std::printf(
      "%dD %-11s %-7s r_max %4.1f  free/re-block cell: call %9.1f us, step %8.1f us, work "
      "%6u, steps %5u | box add/remove: call %9.1f us, step %8.1f us, work %6u, steps "
      "%5u\n",
      kDim, size.c_str(), mode, r_max, free_cell.call_us, free_cell.step_us, free_cell.step_work,
      free_cell.steps, add_box.call_us, add_box.step_us, add_box.step_work, add_box.steps);
  std::fflush(stdout);
}

#if defined(AUVPLAN_PLANNER_BUDGETED)
// A uniform-current change that keeps the heuristic (the current weakens):
// total units and steps of step(2000) to a consistent path, with a restart
// and with the sliced re-derivation of every vertex.
template <int kDim>
void current_case(const Dims& dims, bool rederive) {
  using P = GridPlanner<kDim, auvplan::CostModel<kDim>, false>;
  PlannerConfig cfg;
  cfg.dims = dims;
  cfg.rederive_on_current_change = rederive;
  auvplan::CostParams params;
  params.c = 1.0;
  params.r_max = 3.0;
  params.model = auvplan::CurrentModel::kEnergy;
  params.uniform_current = auvplan::Vec3(0.5, 0.2, 0.0);
  std::vector<std::uint8_t> memory(P::bytes_required(cfg, params));
  Arena arena(memory.data(), memory.size());
  auto p = std::make_unique<P>();
  if (p->init(arena, cfg, params) != Status::kOk) return;
  Rng rng(kSeed + 5U);
  for (int z = 0; z < dims.depth; ++z) {
    for (int y = 0; y < dims.height; ++y) {
      for (int x = 0; x < dims.width; ++x) {
        if (rng.uniform() < 0.1) (void)p->set_blocked(Cell{x, y, z}, true);
      }
    }
  }
  const Cell start{1, 1, kDim == 3 ? 1 : 0};
  const Cell goal{dims.width - 2, dims.height - 2, kDim == 3 ? dims.depth - 2 : 0};
  (void)p->set_blocked(start, false);
  (void)p->set_blocked(goal, false);
  (void)p->set_goal(goal);
  (void)p->set_start(start);
  (void)p->plan();
  std::uint64_t units = 0;
  std::uint32_t steps = 0;
  double worst = 0.0;
  const auvplan::Vec3 weaker[] = {auvplan::Vec3(0.45, 0.2, 0.0), auvplan::Vec3(0.4, 0.25, 0.0),
                                  auvplan::Vec3(0.3, 0.3, 0.0)};
  for (const auvplan::Vec3& w : weaker) {
    (void)p->set_uniform_current(w);
    Status st = Status::kInProgress;
    while (st == Status::kInProgress) {
      const double t0 = Clock::now();
      st = p->step(2000);
      const double us = us_since(t0);
      if (us > worst) worst = us;
      units += p->stats().search.last_step_work;
      ++steps;
    }
  }
  std::printf(
      "%dD current change (energy model, 3 weaker values), %-9s: %8llu units, %5u steps of "
      "2000, worst step %.1f us\n",
      kDim, rederive ? "re-derive" : "restart", static_cast<unsigned long long>(units), steps,
      worst);
}
#endif

int realtime_mode(int reps) {
#if defined(AUVPLAN_PLANNER_BUDGETED)
  if (std::getenv("AUVPLAN_RT_CURRENT") != nullptr) {
    current_case<2>(Dims{256, 256, 1}, false);
    current_case<2>(Dims{256, 256, 1}, true);
    current_case<3>(Dims{64, 64, 32}, false);
    current_case<3>(Dims{64, 64, 32}, true);
    return 0;
  }
#endif
  for (const double r : {3.0, 15.0}) {
    realtime_case<2, false>("plain", Dims{256, 256, 1}, r, 0.0, reps);
    realtime_case<2, false>("greedy", Dims{256, 256, 1}, r, 1.0, reps);
    realtime_case<2, true>("lattice", Dims{256, 256, 1}, r, 1.0, reps);
    realtime_case<3, false>("plain", Dims{128, 128, 32}, r, 0.0, reps);
    realtime_case<3, false>("greedy", Dims{128, 128, 32}, r, 1.0, reps);
    realtime_case<3, true>("lattice", Dims{64, 64, 16}, r, 1.0, reps);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--realtime") == 0) {
      int reps = 3;
      if (i + 2 < argc && std::strcmp(argv[i + 1], "--reps") == 0) {
        reps = std::atoi(argv[i + 2]);
      }
      return realtime_mode(reps);
    }
  }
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
