#include <gtest/gtest.h>

#include <csignal>

#include "auvplan/core/assert.h"

// In a --coverage build (AUVPLAN_COVERAGE, tests/port_linux/CMakeLists.txt):
// the death tests' child dies by SIGABRT, which skips libgcov's exit-time
// dump, so a SIGABRT handler dumps first and then re-raises the signal.
#ifdef AUVPLAN_COVERAGE
extern "C" void __gcov_dump();  // NOLINT(bugprone-reserved-identifier)
#endif

namespace {

void dump_coverage_on_abort() {
#ifdef AUVPLAN_COVERAGE
  std::signal(SIGABRT, [](int sig) {
    __gcov_dump();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  });
#endif
}

TEST(PanicDeathTest, PrintsFileLineMessageAndAborts) {
  EXPECT_DEATH(
      {
        dump_coverage_on_abort();
        auvplan::panic("planner.cpp", 1234, "heap full");
      },
      "auvplan panic: planner\\.cpp:1234: heap full");
}

TEST(PanicDeathTest, AssertMacroRoutesToPanic) {
  const int capacity = 0;
  EXPECT_DEATH(
      {
        dump_coverage_on_abort();
        AUVPLAN_ASSERT(capacity > 0);
      },
      "panic_test\\.cpp:[0-9]+: capacity > 0");
}

}  // namespace
