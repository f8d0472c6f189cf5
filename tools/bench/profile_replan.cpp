// auvplan-profile-replan: the Moving AI maze replan of docs/performance.md
// (maze512-32-9, its last problem, no corner cutting; the vehicle 10 moves on
// to (383, 48) and the box [456..461] x [329..334] blocked), for callgrind:
//   valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*replan_once*'
//     BUILD/tools/bench/auvplan-profile-replan [MAP] [RATIO]
// and the same with '*fresh_once*' for a fresh plan of the changed map (a
// second planner, the changed map set before its first plan). RATIO is
// PlannerConfig::replan_restart_ratio (default: the planner's default).
// Prints costs, expansions and the work units of stats().
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>

#ifndef AUVPLAN_MOVINGAI_DEFAULT_DIR
#define AUVPLAN_MOVINGAI_DEFAULT_DIR ""
#endif

namespace {

using namespace auvplan;
using P = GridPlanner<2>;

// plan(), adding up the search work of its steps
Status plan_counted(P& p, std::uint64_t& work) {
  Status st = Status::kInProgress;
  while (st == Status::kInProgress) {
    st = p.step(0xFFFFFFFFU);
    work += p.stats().search.last_step_work;
  }
  return st;
}
// Three named functions for --toggle-collect; the counters keep the
// compiler from folding them into one.
volatile int calls[3];
__attribute__((noinline)) Status first_plan(P& p, std::uint64_t& w) {
  calls[0] = calls[0] + 1;
  return plan_counted(p, w);
}
__attribute__((noinline)) Status replan_once(P& p, std::uint64_t& w) {
  calls[1] = calls[1] + 1;
  return plan_counted(p, w);
}
__attribute__((noinline)) Status fresh_once(P& p, std::uint64_t& w) {
  calls[2] = calls[2] + 1;
  return plan_counted(p, w);
}

bool read_map(const std::string& path, Dims& dims, std::vector<std::uint8_t>& blocked) {
  std::ifstream in(path);
  if (!in) return false;
  std::string word;
  int w = 0;
  int h = 0;
  while (in >> word && word != "map") {
    if (word == "width") in >> w;
    if (word == "height") in >> h;
  }
  if (word != "map" || w <= 0 || h <= 0) return false;
  blocked.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 1U);
  std::string row;
  for (int y = 0; y < h; ++y) {
    if (!(in >> row) || static_cast<int>(row.size()) != w) return false;
    for (int x = 0; x < w; ++x) {
      const char c = row[static_cast<std::size_t>(x)];
      blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
              static_cast<std::size_t>(x)] = c == '.' || c == 'G' ? 0U : 1U;
    }
  }
  dims = Dims{w, h, 1};
  return true;
}

struct Planner {
  std::vector<std::uint8_t> memory;
  std::unique_ptr<P> p;
};

bool make(Planner& out, const PlannerConfig& cfg, const std::vector<std::uint8_t>& blocked) {
  out.memory.assign(P::bytes_required(cfg), 0U);
  Arena arena(out.memory.data(), out.memory.size());
  out.p = std::make_unique<P>();
  if (out.p->init(arena, cfg) != Status::kOk) return false;
  for (std::int32_t y = 0; y < cfg.dims.height; ++y) {
    for (std::int32_t x = 0; x < cfg.dims.width; ++x) {
      if (blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(cfg.dims.width) +
                  static_cast<std::size_t>(x)] != 0U) {
        (void)out.p->set_blocked(Cell{x, y, 0}, true);
      }
    }
  }
  return true;
}

void print(const char* what, Status st, const P& p, std::uint64_t e0, std::uint64_t r0,
           std::uint64_t w) {
  std::printf("%s: %s cost %.6f expansions %llu work %llu raise %llu restarts %u\n", what,
              status_name(st), p.start_cost(),
              static_cast<unsigned long long>(p.stats().search.expansions - e0),
              static_cast<unsigned long long>(w),
              static_cast<unsigned long long>(p.stats().search.raise_units - r0),
              p.stats().repair_restarts);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string map = argc > 1 ? argv[1] : AUVPLAN_MOVINGAI_DEFAULT_DIR "/maze512-32-9.map";
  PlannerConfig cfg;
  if (argc > 2) cfg.replan_restart_ratio = std::atof(argv[2]);
  std::vector<std::uint8_t> blocked;
  if (!read_map(map, cfg.dims, blocked)) {
    std::fprintf(stderr, "%s: cannot read the map\n", map.c_str());
    return 1;
  }
  const Cell start{373, 48, 0};
  const Cell goal{235, 236, 0};
  const Cell moved{383, 48, 0};
  const Cell lo{456, 329, 0};
  const Cell hi{461, 334, 0};
  Planner a;
  if (!make(a, cfg, blocked)) return 1;
  (void)a.p->set_goal(goal);
  (void)a.p->set_start(start);
  std::uint64_t work = 0;
  Status st = first_plan(*a.p, work);
  print("first plan", st, *a.p, 0, 0, work);
  (void)a.p->set_start(moved);
  (void)a.p->set_box(lo, hi, true);
  const std::uint64_t e0 = a.p->stats().search.expansions;
  const std::uint64_t r0 = a.p->stats().search.raise_units;
  work = 0;
  st = replan_once(*a.p, work);
  print("replan", st, *a.p, e0, r0, work);

  Planner b;
  if (!make(b, cfg, blocked)) return 1;
  (void)b.p->set_box(lo, hi, true);
  (void)b.p->set_goal(goal);
  (void)b.p->set_start(moved);
  work = 0;
  st = fresh_once(*b.p, work);
  print("fresh plan", st, *b.p, 0, 0, work);
  return 0;
}
