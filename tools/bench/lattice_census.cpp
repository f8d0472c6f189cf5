// auvplan-lattice-census: what a 3D lattice first plan on the benchmark's
// random map (auvplan-bench's seed, start and goal, full cost) touches:
// states and cells relaxed (g or rhs finite), expanded and queued, the
// heuristic at the start and the free cells beyond r_max of every obstacle.
//   auvplan-lattice-census SIDE DENSITY [POOL QUEUE]
// POOL and QUEUE: PlannerConfig::lattice_cells and queue_capacity as
// fractions of the cells (compressed storage; then only the plan's figures
// and the pool's peak are printed). docs/performance.md, "Compressed
// lattice storage". Dense storage at 128^3 needs 1.9 GB.
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*plan_once*'
//     BUILD/tools/bench/auvplan-lattice-census 32 0.1 [0.5 3]
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "bench_rng.h"

namespace {

using namespace auvplan;
using P = GridPlanner<3, CostModel<3>, true>;

Cell free_near(const P& p, const Cell& corner) {
  const Dims& d = p.grid().dims();
  for (std::int32_t r = 0; r < d.width; ++r) {
    for (std::int32_t dz = 0; dz <= r; ++dz) {
      for (std::int32_t dy = 0; dy <= r; ++dy) {
        for (std::int32_t dx = 0; dx <= r; ++dx) {
          const Cell c{corner.x == 0 ? dx : corner.x - dx, corner.y == 0 ? dy : corner.y - dy,
                       corner.z == 0 ? dz : corner.z - dz};
          if (p.grid().at(c) == Occupancy::kFree) return c;
        }
      }
    }
  }
  return corner;
}

// The first plan, for callgrind --toggle-collect='*plan_once*'.
__attribute__((noinline)) Status plan_once(P& p) { return p.plan(); }

unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 64;
  const double density = argc > 2 ? std::atof(argv[2]) : 0.1;
  const double pool = argc > 3 ? std::atof(argv[3]) : 0.0;
  const double queue = argc > 4 ? std::atof(argv[4]) : 0.0;
  if (n < 4 || n > 512 || !(density >= 0.0 && density < 1.0)) {
    std::fprintf(stderr, "usage: auvplan-lattice-census SIDE(4..512) DENSITY(0..1) [POOL QUEUE]\n");
    return 2;
  }
  CostParams c;  // auvplan-bench's full cost, lattice steering
  c.c = 0.5;
  c.r_min = 0.0;
  c.r_max = 3.0;
  c.k = 1.0;
  c.turn_mode = TurnMode::kLattice;
  c.a = 1.0;
  c.model = CurrentModel::kPaper;
  c.uniform_current = Vec3(0.5, 0.0, 0.0);
  PlannerConfig cfg;
  cfg.dims = Dims{n, n, n};
  const double cells = static_cast<double>(n) * n * n;
  cfg.lattice_cells = static_cast<std::uint32_t>(pool * cells);
  cfg.queue_capacity = static_cast<std::uint32_t>(queue * cells);
  std::vector<std::uint8_t> mem(P::bytes_required(cfg, c));
  Arena arena(mem.data(), mem.size());
  auto p = std::make_unique<P>();
  if (p->init(arena, cfg, c) != Status::kOk) return 1;
  std::printf("arena %zu bytes, %.2f B/cell with the planner object\n", mem.size(),
              static_cast<double>(mem.size() + sizeof(P)) / cells);
  bench::Rng rng(bench::kSeed + 3000U + static_cast<std::uint64_t>(density * 100.0));
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (rng.uniform() < density) (void)p->set_blocked(Cell{x, y, z}, true);
  const Cell s = free_near(*p, Cell{0, 0, 0});
  const Cell g = free_near(*p, Cell{n - 1, n - 1, n - 1});
  (void)p->set_goal(g);
  (void)p->set_start(s);
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = plan_once(*p);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const auto& stats = p->stats();
  std::printf("%s cost %.9f expansions %llu path %u, %.1f ms; queue peak %u of %u; pool %u of %u\n",
              status_name(st), p->start_cost(), ull(stats.search.expansions), p->path_size(), ms,
              stats.queue_peak, stats.search.queue_capacity, stats.lattice_cells_peak,
              stats.lattice_cells);
  std::uint64_t free_cells = 0;
  std::uint64_t beyond = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::uint32_t i = p->grid().index(Cell{x, y, z});
        if (p->grid().blocked(i)) continue;
        ++free_cells;
        if (p->cost().threat(i) == 0.0) ++beyond;
      }
  std::printf("heuristic at the start %.3f; free cells %llu, beyond r_max of every obstacle %llu\n",
              p->cost().heuristic(g.x - s.x, g.y - s.y, g.z - s.z), ull(free_cells), ull(beyond));
  if (p->graph().compressed()) return 0;
  // dense: every state has a search id
  const auto& search = p->search();
  const auto& graph = p->graph();
  std::uint64_t expanded = 0, relaxed = 0, queued = 0, cells_relaxed = 0, cells_expanded = 0;
  for (std::uint32_t cell = 0; cell < p->grid().storage_cells(); ++cell) {
    int r = 0;
    int e = 0;
    for (int h = 0; h < P::Graph::kHeadings; ++h) {
      const std::uint32_t id = graph.state(cell, h);
      const bool gf = search.g(id) < kInfinity;
      const bool rf = search.rhs(id) < kInfinity;
      e += gf ? 1 : 0;
      r += gf || rf ? 1 : 0;
      queued += search.g(id) != search.rhs(id) ? 1U : 0U;
    }
    expanded += static_cast<std::uint64_t>(e);
    relaxed += static_cast<std::uint64_t>(r);
    cells_relaxed += r > 0 ? 1U : 0U;
    cells_expanded += e > 0 ? 1U : 0U;
  }
  std::printf("states: %llu storage, %llu relaxed, %llu with finite g, %llu queued now\n",
              ull(static_cast<std::uint64_t>(p->grid().storage_cells()) * P::Graph::kHeadings),
              ull(relaxed), ull(expanded), ull(queued));
  std::printf("cells: %u storage, %llu relaxed, %llu with a finite g\n", p->grid().storage_cells(),
              ull(cells_relaxed), ull(cells_expanded));
  return 0;
}
