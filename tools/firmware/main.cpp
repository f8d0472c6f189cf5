// Bare-metal example: one plan on a small built-in map, all storage in a
// static arena, then the CAN node on that planner through a minimal
// bare-metal port of the hal (a frame ring standing in for the controller's
// mailboxes, a SysTick clock, a log that drops lines). Built only for
// arm-none-eabi (AUVPLAN_BARE_METAL); it shows that core, node and a hal
// port link without heap, exceptions or an OS (tools/checks/
// check_firmware_symbols.sh checks the linked ELF), and sizes the result.
#include <auvplan/core/arena.h>
#include <auvplan/core/assert.h>
#include <auvplan/core/geometry.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>
#include <auvplan/hal/can_bus.h>
#include <auvplan/hal/clock.h>
#include <auvplan/hal/log.h>
#include <auvplan/node/planner_node.h>

#include <cstddef>
#include <cstdint>

namespace {

using Planner = auvplan::GridPlanner<2>;

constexpr auvplan::PlannerConfig kConfig{auvplan::Dims{32, 32, 1}, false, 0, 0};
constexpr std::uint32_t kSliceExpansions = 256;  // per control-loop tick

// Read back by a debugger; volatile so the linker keeps the whole plan.
volatile auvplan::Status g_status = auvplan::Status::kNotInitialised;
volatile std::uint32_t g_path_cells = 0;

auvplan::StaticArena<Planner::bytes_required(kConfig)> g_memory;  // .bss
Planner g_planner;

auvplan::Status plan_once() {
  auvplan::Arena arena = g_memory.arena();
  auvplan::Status s = g_planner.init(arena, kConfig);
  if (s != auvplan::Status::kOk) return s;
  // A wall across the middle with a gap at the top.
  s = g_planner.set_box(auvplan::Cell{16, 0, 0}, auvplan::Cell{16, 27, 0}, true);
  if (s != auvplan::Status::kOk) return s;
  s = g_planner.set_goal(auvplan::Cell{30, 2, 0});
  if (s != auvplan::Status::kOk) return s;
  s = g_planner.set_start(auvplan::Cell{1, 1, 0});
  if (s != auvplan::Status::kOk) return s;
  // Planned in slices, as a control loop would; each step() is bounded.
  do {
    s = g_planner.step(kSliceExpansions);
  } while (s == auvplan::Status::kInProgress);
  return s;
}

// ---- the bare-metal hal port ---------------------------------------------
// Owned by value (statics), never through a hal pointer: the interfaces have
// protected non-virtual destructors, so these vtables need no operator delete.

/// Frames in and out through two fixed rings; a real port fills rx_ from the
/// CAN RX interrupt and drains tx_ into the controller's TX mailboxes.
class RingCanBus final : public auvplan::hal::CanBus {
 public:
  static constexpr std::size_t kSlots = 16;

  /// O(1): kWouldBlock when the TX ring is full.
  auvplan::hal::CanStatus send(const auvplan::hal::CanFrame& frame,
                               std::uint32_t /*timeout_us*/) override {
    if (tx_count_ == kSlots) return auvplan::hal::CanStatus::kWouldBlock;
    tx_[(tx_head_ + tx_count_) % kSlots] = frame;
    ++tx_count_;
    return auvplan::hal::CanStatus::kOk;
  }
  /// O(1).
  auvplan::hal::CanStatus receive(auvplan::hal::RxFrame& out) override {
    if (rx_count_ == 0) return auvplan::hal::CanStatus::kWouldBlock;
    out = rx_[rx_head_];
    rx_head_ = (rx_head_ + 1) % kSlots;
    --rx_count_;
    return auvplan::hal::CanStatus::kOk;
  }
  /// O(1).
  [[nodiscard]] auvplan::hal::CanBusState state() const override { return state_; }

  /// The "mailboxes": frees every TX slot, as the controller would. O(1).
  std::size_t transmit_all() {
    const std::size_t n = tx_count_;
    tx_head_ = (tx_head_ + tx_count_) % kSlots;
    tx_count_ = 0;
    return n;
  }

 private:
  auvplan::hal::RxFrame rx_[kSlots] = {};
  auvplan::hal::CanFrame tx_[kSlots] = {};
  std::size_t rx_head_ = 0, rx_count_ = 0, tx_head_ = 0, tx_count_ = 0;
  auvplan::hal::CanBusState state_;
};

volatile std::uint32_t g_systicks = 0;  // 1 kHz, from SysTick_Handler

/// Milliseconds since reset from the SysTick counter. O(1).
class SysTickClock final : public auvplan::hal::Clock {
 public:
  [[nodiscard]] std::uint64_t now_ns() const override {
    return std::uint64_t{g_systicks} * 1000000ULL;
  }
};

/// Drops every line (a real port would copy it to a UART ring). O(1).
class NullLog final : public auvplan::hal::LogSink {
 public:
  void write(auvplan::hal::LogLevel /*level*/, const char* /*message*/) override {}
};

using Node = auvplan::node::PlannerNode<Planner>;
constexpr std::size_t kNodeArenaBytes = 1024;  // >= Node::bytes_required (checked)

RingCanBus g_bus;
SysTickClock g_clock;
NullLog g_log;
auvplan::StaticArena<kNodeArenaBytes> g_node_memory;  // .bss
Node g_node(g_bus, g_clock, g_log, g_planner);        // no function-local static: no __cxa_guard
volatile std::uint32_t g_frames_sent = 0;

}  // namespace

extern "C" void SysTick_Handler() { g_systicks = g_systicks + 1U; }

// A failed check stops the core; a real port would record it and reset.
[[noreturn]] void auvplan::panic(const char* /*file*/, int /*line*/,
                                 const char* /*message*/) noexcept {
  __builtin_trap();
}

int main() {
  const auvplan::Status s = plan_once();
  g_status = s;
  g_path_cells = s == auvplan::Status::kOk ? g_planner.path_size() : 0U;
  // The CAN node on the same planner: one tick per SysTick period of 10 ms.
  Node& node = g_node;
  if (Node::bytes_required(g_planner) > kNodeArenaBytes) __builtin_trap();
  auvplan::Arena arena = g_node_memory.arena();
  if (node.init(arena) != auvplan::Status::kOk) __builtin_trap();
  std::uint32_t last_tick = g_systicks;
  for (;;) {
    if (g_systicks - last_tick >= 10U) {
      last_tick = g_systicks;
      node.tick();
      g_frames_sent = g_frames_sent + static_cast<std::uint32_t>(g_bus.transmit_all());
    }
    __asm volatile("wfi");  // sleep until the next interrupt
  }
}
