// A minimal program against the installed auvplan::core: plan on a 2D map,
// replan after an obstacle appears on the path, read the path in cells.
// docs/library.md shows this file; a test keeps the two identical.
#include <auvplan/core/arena.h>
#include <auvplan/core/assert.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

// The core calls this when an internal check fails. A program that links
// auvplan::port_linux gets one from it; one that links only core (or core
// and node) defines it, once.
[[noreturn]] void auvplan::panic(const char* file, int line, const char* message) noexcept {
  std::fprintf(stderr, "auvplan panic: %s:%d: %s\n", file, line, message);
  std::abort();
}

namespace {

using Planner = auvplan::GridPlanner<2>;  // 8-connected, cost = move length

void print_path(const Planner& planner) {
  std::printf("cost %.3f, %u cells:", planner.start_cost(), planner.path_size());
  for (std::uint32_t k = 0; k < planner.path_size(); ++k) {
    const auvplan::Cell c = planner.path_cell(k);
    std::printf(" (%d,%d)", c.x, c.y);
  }
  std::printf("\n");
}

bool path_is_free(const Planner& planner) {
  for (std::uint32_t k = 0; k < planner.path_size(); ++k) {
    if (planner.grid().at(planner.path_cell(k)) != auvplan::Occupancy::kFree) return false;
  }
  return true;
}

}  // namespace

int main() {
  // All memory is taken once, from a buffer sized before init().
  const auto sizing = Planner::sizing(auvplan::Dims{40, 20, 1}, auvplan::SizingFit::kRecommended);
  std::vector<std::uint8_t> memory(sizing.bytes);  // or a static array on a microcontroller
  auvplan::Arena arena(memory.data(), memory.size());
  static Planner planner;  // about 1.2 KB; static keeps it off small stacks
  auvplan::Status st = planner.init(arena, sizing.config);
  if (st != auvplan::Status::kOk) {
    std::fprintf(stderr, "init: %s\n", auvplan::status_name(st));
    return 1;
  }

  // A wall with a gap at the top, then the first plan.
  (void)planner.set_box(auvplan::Cell{20, 4, 0}, auvplan::Cell{20, 19, 0}, true);
  (void)planner.set_goal(auvplan::Cell{36, 10, 0});
  (void)planner.set_start(auvplan::Cell{3, 10, 0});
  st = planner.plan();  // in a control loop: planner.step(budget) once per tick
  if (st != auvplan::Status::kOk) {
    std::fprintf(stderr, "first plan: %s\n", auvplan::status_name(st));
    return 1;
  }
  print_path(planner);
  const double first_cost = planner.start_cost();

  // The vehicle moves two cells along the path; an obstacle appears on
  // the path ahead of it. The replan reuses the search.
  (void)planner.set_start(planner.path_cell(2));
  const auvplan::Cell ahead = planner.path_cell(planner.path_size() / 2);
  (void)planner.set_box(auvplan::Cell{ahead.x - 1, ahead.y - 1, 0},
                        auvplan::Cell{ahead.x + 1, ahead.y + 1, 0}, true);
  st = planner.plan();
  if (st != auvplan::Status::kOk) {
    std::fprintf(stderr, "replan: %s\n", auvplan::status_name(st));
    return 1;
  }
  print_path(planner);

  const Planner::Stats& stats = planner.stats();
  std::printf("%llu expansions in all, queue peak %u of %u, path peak %u of %u\n",
              static_cast<unsigned long long>(stats.search.expansions), stats.queue_peak,
              stats.search.queue_capacity, stats.path_peak, stats.path_capacity);
  AUVPLAN_ASSERT(path_is_free(planner));
  AUVPLAN_ASSERT(planner.start_cost() >= first_cost - 2.0 * 1.4142135623730951 - 1e-9);
  std::printf("auvplan consumer ok: %s\n", auvplan::status_name(st));
  return 0;
}
