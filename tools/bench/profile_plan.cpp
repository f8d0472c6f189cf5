// auvplan-profile-plan: one first plan and one replan on a seeded random
// map, for callgrind / perf (instruction counts are the before/after figure
// of docs/performance.md; wall time on a shared VM is noisy).
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect=plan_once
//     BUILD/tools/bench/auvplan-profile-plan 2 512 0.2
// Prints expansions so that instructions per expansion can be computed.
// A fourth argument "greedy" plans with the benchmark's full cost (the
// paper model, c 0.5, r_max 3, k 1 greedy, a 1, 0.5 along +x) instead of
// the length.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include <cstring>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

namespace {

using namespace auvplan;

std::uint64_t rng_state = 20240611U;
double uniform() {
  std::uint64_t z = (rng_state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return static_cast<double>((z ^ (z >> 31U)) >> 11U) * 0x1.0p-53;
}

template <class P>
__attribute__((noinline)) Status plan_once(P& p) {
  return p.plan();
}

CostParams full_cost() {
  CostParams c;
  c.c = 0.5;
  c.r_max = 3.0;
  c.k = 1.0;
  c.turn_mode = TurnMode::kGreedy;
  c.a = 1.0;
  c.model = CurrentModel::kPaper;
  c.uniform_current = Vec3(0.5, 0.0, 0.0);
  return c;
}

template <int kDim, class Cost>
int run(int n, double density, const typename Cost::Params& params) {
  using P = GridPlanner<kDim, Cost>;
  PlannerConfig cfg;
  cfg.dims = Dims{n, n, kDim == 3 ? n : 1};
  std::vector<std::uint8_t> mem(P::bytes_required(cfg, params));
  Arena arena(mem.data(), mem.size());
  auto p = std::make_unique<P>();
  if (p->init(arena, cfg, params) != Status::kOk) return 1;
  for (int z = 0; z < cfg.dims.depth; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (uniform() < density) (void)p->set_blocked(Cell{x, y, z}, true);
  const Cell s{0, 0, 0};
  const Cell g{n - 1, n - 1, kDim == 3 ? n - 1 : 0};
  for (const Cell& c : {s, g}) (void)p->set_blocked(c, false);
  (void)p->step(0xFFFFFFFFU);  // the distance field's repair (greedy), outside plan_once
  (void)p->set_goal(g);
  (void)p->set_start(s);
  const auto t0 = std::chrono::steady_clock::now();
  const Status st = plan_once(*p);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const std::uint64_t first = p->stats().search.expansions;
  std::printf("first plan: %s cost %.9f expansions %llu path %u, %.3f ms\n",
              st == Status::kOk ? "ok" : "fail", p->start_cost(),
              static_cast<unsigned long long>(first), p->path_size(), ms);
  const Cell c = p->path_cell(10);
  (void)p->set_box(Cell{c.x - 2, c.y - 2, kDim == 3 ? c.z - 2 : 0},
                   Cell{c.x + 3, c.y + 3, kDim == 3 ? c.z + 3 : 0}, true);
  const Status st2 = plan_once(*p);
  std::printf("replan: %s cost %.9f expansions %llu\n", st2 == Status::kOk ? "ok" : "fail",
              p->start_cost(),
              static_cast<unsigned long long>(p->stats().search.expansions - first));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int dim = argc > 1 ? std::atoi(argv[1]) : 2;
  const int n = argc > 2 ? std::atoi(argv[2]) : 512;
  const double density = argc > 3 ? std::atof(argv[3]) : 0.2;
  if (argc > 4 && std::strcmp(argv[4], "greedy") == 0) {
    return dim == 3 ? run<3, CostModel<3>>(n, density, full_cost())
                    : run<2, CostModel<2>>(n, density, full_cost());
  }
  return dim == 3 ? run<3, LengthCost<3>>(n, density, {}) : run<2, LengthCost<2>>(n, density, {});
}
