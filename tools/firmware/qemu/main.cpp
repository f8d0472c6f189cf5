// The scenario firmware for QEMU's mps2-an500 (Cortex-M7): runs the
// portable planner scenarios (tools/firmware/scenarios/) and prints their
// lines through Arm semihosting, then measurement lines starting "m7 "
// (instructions per expansion, stack high-water mark) that the host twin
// does not print. Run and compared by tools/firmware/run_m7_qemu.sh.
//
// Semihosting by hand (BKPT 0xAB with SYS_WRITE0 and SYS_EXIT_EXTENDED)
// rather than newlib's rdimon specs: rdimon brings stdio, the heap and
// newlib's own crt0, which the image must not hold (check_firmware_symbols.sh
// runs on this image too), and two calls are all the firmware needs.
//
// Instruction counts: QEMU runs with -icount shift=0, so its virtual clock
// advances exactly 1 ns per guest instruction executed; SysTick counts that
// clock at the board's 25 MHz (CLKSOURCE = processor clock), one tick per
// 40 instructions. A calibration loop of known length checks the ratio at
// every run. These are emulator instructions, not M7 cycles: no caches, no
// wait states, no dual issue or FPU latencies are modelled.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>

#include "auvplan/core/assert.h"
#include "planner_scenarios.h"

extern "C" {
extern std::uint32_t __stack_limit[];   // NOLINT(bugprone-reserved-identifier): linker script
extern std::uint32_t __stack_top[];     // NOLINT(bugprone-reserved-identifier): linker script
void count_down_loop(std::uint32_t n);  // startup.S: 2 n + 1 instructions
[[noreturn]] void firmware_exit(int status);
void SysTick_Handler();
[[noreturn]] void Fault_Handler();
}

namespace {

constexpr std::uint32_t kStackPaint = 0x5AC3A55CU;  // startup.S paints with it
constexpr std::uint32_t kInsnsPerTick = 40U;        // 1 ns per insn, 25 MHz SysTick

// ---- semihosting -----------------------------------------------------------
constexpr std::uint32_t kSysWrite0 = 0x04U;
constexpr std::uint32_t kSysExitExtended = 0x20U;
constexpr std::uint32_t kAdpApplicationExit = 0x20026U;

std::uint32_t semihost(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void write_text(const char* text) { (void)semihost(kSysWrite0, text); }

// ---- SysTick as an instruction counter -------------------------------------
struct SysTickRegs {
  volatile std::uint32_t csr, rvr, cvr, calib;
};
SysTickRegs* systick() {
  return reinterpret_cast<SysTickRegs*>(0xE000E010U);  // NOLINT: a fixed MMIO address
}
volatile std::uint32_t g_wraps = 0;  // SysTick_Handler, every 2^24 ticks

void start_counter() {
  systick()->rvr = 0x00FFFFFFU;
  systick()->cvr = 0U;
  systick()->csr = 0x7U;  // enable, interrupt on wrap, processor clock
  // the cleared counter reloads on its first tick: count from there
  while (systick()->cvr == 0U) {
  }
}

/// Ticks since start_counter(), wraps included. O(1).
std::uint64_t ticks() {
  std::uint32_t w = 0;
  std::uint32_t v = 0;
  do {
    w = g_wraps;
    v = systick()->cvr;
  } while (w != g_wraps);
  return (static_cast<std::uint64_t>(w) << 24U) + (0x00FFFFFFU - v);
}

// ---- output ----------------------------------------------------------------
class Text {
 public:
  Text& s(const char* t) {
    while (*t != '\0' && n_ + 2 < kCap) buf_[n_++] = *t++;
    buf_[n_] = '\0';
    return *this;
  }
  Text& u(std::uint64_t v) {
    char tmp[24];
    int k = 0;
    do {
      tmp[k++] = static_cast<char>('0' + static_cast<int>(v % 10U));
      v /= 10U;
    } while (v != 0U && k < 23);
    while (k > 0 && n_ + 2 < kCap) buf_[n_++] = tmp[--k];
    buf_[n_] = '\0';
    return *this;
  }
  /// num / den with one decimal, rounded.
  Text& ratio(std::uint64_t num, std::uint64_t den) {
    if (den == 0U) return s("-");
    const std::uint64_t tenths = (num * 10U + den / 2U) / den;
    u(tenths / 10U).s(".");
    const char digit[2] = {static_cast<char>('0' + static_cast<int>(tenths % 10U)), '\0'};
    return s(digit);
  }
  void print() {
    buf_[n_++] = '\n';
    buf_[n_] = '\0';
    write_text(buf_);
    n_ = 0;
  }

 private:
  static constexpr int kCap = 240;
  char buf_[kCap] = {};
  int n_ = 0;
};

struct Tally {
  std::uint64_t first_exp = 0, first_insns = 0, replan_exp = 0, replan_insns = 0;
  std::uint64_t fresh_exp = 0, fresh_insns = 0;
  std::uint32_t replans = 0;
  std::uint32_t plan_stack = 0;  ///< deepest stack below plan()'s caller
};

struct Measure {
  std::uint64_t t0 = 0;
  std::uintptr_t sp0 = 0;
  std::uintptr_t lowest = ~std::uintptr_t{0};  ///< deepest stack word before the last repaint
  Tally tally[auvplan::fw::kScenarioCount];
};

std::uintptr_t stack_pointer() {
  std::uintptr_t sp = 0;
  __asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

/// Paints the free stack below the caller's frame again. O(stack words).
void repaint_below(std::uintptr_t sp) {
  for (std::uint32_t* p = __stack_limit; reinterpret_cast<std::uintptr_t>(p) < sp; ++p) {
    *p = kStackPaint;
  }
}

/// The lowest stack address written since the last paint. O(stack words).
std::uintptr_t lowest_written() {
  const std::uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == kStackPaint) ++p;
  return reinterpret_cast<std::uintptr_t>(p);
}
Measure g_measure;

void on_line(void* /*ctx*/, const char* text) { Text().s(text).print(); }

// Around each plan(): the stack below this hook's frame is painted afresh
// (before the counter starts) and scanned (after it stops), so each plan's
// own stack depth is measured without being counted as its instructions.
void on_plan_begin(void* ctx) {
  Measure& m = *static_cast<Measure*>(ctx);
  m.sp0 = stack_pointer();
  const std::uintptr_t low = lowest_written();
  if (low < m.lowest) m.lowest = low;
  repaint_below(m.sp0 - 16U);  // 16: this frame's spill room below sp
  m.t0 = ticks();
}

void on_plan_end(void* ctx, const char* scenario, int plan, std::uint64_t expansions) {
  const std::uint64_t t = ticks();
  Measure& m = *static_cast<Measure*>(ctx);
  const std::uint64_t insns = (t - m.t0) * kInsnsPerTick;
  const auto depth = static_cast<std::uint32_t>(m.sp0 - lowest_written());
  for (int s = 0; s < auvplan::fw::kScenarioCount; ++s) {
    if (std::strcmp(scenario, auvplan::fw::kScenarioNames[s]) != 0) continue;
    Tally& y = m.tally[s];
    if (depth > y.plan_stack) y.plan_stack = depth;
    if (plan < 0) {
      y.fresh_exp += expansions;
      y.fresh_insns += insns;
    } else if (plan == 0) {
      y.first_exp += expansions;
      y.first_insns += insns;
    } else {
      y.replan_exp += expansions;
      y.replan_insns += insns;
      ++y.replans;
    }
  }
}

/// Bytes of the stack ever written since reset: the deepest word found
/// before each repaint and now. O(stack words).
std::uint32_t stack_high_water(const Measure& m) {
  const std::uintptr_t now = lowest_written();
  const std::uintptr_t low = now < m.lowest ? now : m.lowest;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) - low);
}

// The planners' storage, one arena reused by each scenario in turn; a
// short arena is reported by run_scenarios with the size it needs (the last
// line also prints scenario_arena_bytes()).
constexpr std::size_t kArenaBytes = 3584U * 1024U;  // of the 4 MiB SSRAM2/3
alignas(16) std::uint8_t g_arena[kArenaBytes];

}  // namespace

extern "C" void SysTick_Handler() { g_wraps = g_wraps + 1U; }

extern "C" [[noreturn]] void Fault_Handler() {
  write_text("m7 fault: the firmware took an exception\n");
  firmware_exit(3);
}

extern "C" [[noreturn]] void firmware_exit(int status) {
  const std::uint32_t block[2] = {kAdpApplicationExit, static_cast<std::uint32_t>(status)};
  for (;;) (void)semihost(kSysExitExtended, block);
}

// A failed check stops the run with its place (the portable code has no
// other way out of an impossible state).
[[noreturn]] void auvplan::panic(const char* file, int line, const char* message) noexcept {
  Text()
      .s("m7 panic ")
      .s(file)
      .s(":")
      .u(static_cast<std::uint64_t>(line))
      .s(" ")
      .s(message)
      .print();
  firmware_exit(4);
}

int main() {
  start_counter();
  // calibration: a loop of a known number of instructions
  constexpr std::uint32_t kRounds = 1000000U;
  const std::uint64_t c0 = ticks();
  count_down_loop(kRounds);
  const std::uint64_t cal = ticks() - c0;

  auvplan::fw::ScenarioHooks hooks;
  hooks.ctx = &g_measure;
  hooks.line = on_line;
  hooks.plan_begin = on_plan_begin;
  hooks.plan_end = on_plan_end;
  const int failures = auvplan::fw::run_scenarios(g_arena, kArenaBytes, hooks);

  Text()
      .s("m7 calibration: a loop of ")
      .u(2U * kRounds + 1U)
      .s(" instructions took ")
      .u(cal)
      .s(" SysTick ticks = ")
      .u(cal * kInsnsPerTick)
      .s(" counted instructions")
      .print();
  for (int s = 0; s < auvplan::fw::kScenarioCount; ++s) {
    const Tally& y = g_measure.tally[s];
    Text()
        .s("m7 insns ")
        .s(auvplan::fw::kScenarioNames[s])
        .s(" first plan ")
        .u(y.first_insns)
        .s(" / ")
        .u(y.first_exp)
        .s(" exp = ")
        .ratio(y.first_insns, y.first_exp)
        .s(" per expansion; ")
        .u(y.replans)
        .s(" replans ")
        .u(y.replan_insns)
        .s(" / ")
        .u(y.replan_exp)
        .s(" exp = ")
        .ratio(y.replan_insns, y.replan_exp)
        .s("; fresh plan ")
        .u(y.fresh_insns)
        .s(" / ")
        .u(y.fresh_exp)
        .s(" exp = ")
        .ratio(y.fresh_insns, y.fresh_exp)
        .s("; plan() stack ")
        .u(y.plan_stack)
        .s(" B")
        .print();
  }
  Text()
      .s("m7 stack high-water ")
      .u(stack_high_water(g_measure))
      .s(" of ")
      .u(static_cast<std::uint64_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(__stack_limit)))
      .s(" bytes; arena ")
      .u(kArenaBytes)
      .s(" bytes, scenarios need ")
      .u(auvplan::fw::scenario_arena_bytes())
      .print();
  // the largest square (cube) maps whose planner fits 512 KiB and 2 MiB
  for (const std::uint32_t kib : {512U, 2048U}) {
    Text t;
    t.s("m7 fits ").u(kib).s(" KiB:");
    for (int dim = 2; dim <= 3; ++dim) {
      for (const bool lattice : {false, true}) {
        std::int32_t side = 4;
        while (side < 4096 &&
               auvplan::fw::planner_footprint(dim, lattice, side + 1) <= kib * 1024U) {
          ++side;
        }
        t.s(" ").u(static_cast<std::uint64_t>(dim)).s("D-").s(lattice ? "lattice " : "plain ");
        t.u(static_cast<std::uint64_t>(side)).s(dim == 3 ? "^3 (" : "^2 (");
        t.u(auvplan::fw::planner_footprint(dim, lattice, side)).s(" B)");
      }
    }
    t.print();
  }
  return failures == 0 ? 0 : 1;
}
