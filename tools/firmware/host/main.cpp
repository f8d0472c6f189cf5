// The host twin of the Cortex-M7 scenario firmware (tools/firmware/qemu/):
// the same portable scenarios (tools/firmware/scenarios/), the same lines,
// on stdout. The CTest firmware_m7_matches_host compares the two outputs
// byte for byte.
//   auvplan-firmware-host [SCENARIO]   (one of planner_scenarios.h's names)
// Exit status: 0 every plan ok, 1 a plan failed, 2 bad command line.
// Under callgrind (docs/performance.md, Cortex-M7 section) every plan() is a
// profile part of its own: a dump before it and one named after it, so the
// x86-64 instructions per plan can be set beside the emulator's count.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "auvplan/core/assert.h"
#include "planner_scenarios.h"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define AUVPLAN_TWIN_DUMP(label) CALLGRIND_DUMP_STATS_AT(label)
#else
#define AUVPLAN_TWIN_DUMP(label) static_cast<void>(label)
#endif

// A failed core check: say where, then stop (as the firmware does).
[[noreturn]] void auvplan::panic(const char* file, int line, const char* message) noexcept {
  std::fprintf(stderr, "panic %s:%d %s\n", file, line, message);
  std::abort();
}

namespace {

void print_line(void* /*ctx*/, const char* text) {
  std::fputs(text, stdout);
  std::fputc('\n', stdout);
}

void dump_before(void* /*ctx*/) { AUVPLAN_TWIN_DUMP("between plans"); }

void dump_after(void* /*ctx*/, const char* scenario, int plan, std::uint64_t expansions) {
  char label[96];
  std::snprintf(label, sizeof label, "%s plan %d exp %llu", scenario, plan,
                static_cast<unsigned long long>(expansions));
  AUVPLAN_TWIN_DUMP(label);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 ||
      (argc == 2 && (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0))) {
    std::fprintf(stderr, "usage: %s [SCENARIO]\nscenarios:", argv[0]);
    for (const char* name : auvplan::fw::kScenarioNames) std::fprintf(stderr, " %s", name);
    std::fprintf(stderr, "\n");
    return 2;
  }
  std::vector<unsigned char> memory(auvplan::fw::scenario_arena_bytes());
  auvplan::fw::ScenarioHooks hooks;
  hooks.line = print_line;
  hooks.plan_begin = dump_before;
  hooks.plan_end = dump_after;
  const int failures = auvplan::fw::run_scenarios(memory.data(), memory.size(), hooks,
                                                  argc == 2 ? argv[1] : nullptr);
  std::fflush(stdout);
  return failures == 0 ? 0 : 1;
}
