// No allocation after start-up: the counting allocator (tests/support/
// counting_alloc.h: every operator new/delete and the malloc family), and
// 2000 ticks of PlannerNode with traffic (positions, obstacles appearing and
// clearing, goals, commands, currents, malformed frames, a full TX queue,
// bus-off) must not allocate once. A plain main(): the test framework would
// allocate on its own.
#include <auvplan/node/planner_node.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "node_fakes.h"
#include "support/counting_alloc.h"

namespace {

using namespace auvplan;
using namespace auvplan::node;
using Planner = GridPlanner<3, CostModel<3>, false>;
using Node = PlannerNode<Planner>;

constexpr PlannerConfig kConfig{Dims{32, 32, 8}, false, 0, 0};

template <class Msg>
void inject(testing::FakeCanBus& bus, Msg m, MessageKind k,
            unsigned (&counters)[kMessageKindCount]) {
  m.counter = static_cast<std::uint8_t>(counters[static_cast<int>(k)]++ % 16U);
  hal::CanFrame f;
  if (encode(m, f) == EncodeStatus::kOk) (void)bus.inject(f);
}

CanCell cc(int x, int y, int z) {
  return CanCell{static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                 static_cast<std::uint16_t>(z)};
}

}  // namespace

int main() {
  // start-up: everything may allocate here
  CostParams cp;
  cp.c = 0.5;
  cp.r_max = 2.0;
  cp.model = CurrentModel::kEnergy;
  cp.per_cell_current = true;
  static Planner planner;
  auto* mem = new std::uint8_t[Planner::bytes_required(kConfig, cp)];
  Arena arena(mem, Planner::bytes_required(kConfig, cp));
  if (planner.init(arena, kConfig, cp) != Status::kOk) return 2;
  (void)planner.set_box(Cell{10, 0, 0}, Cell{11, 20, 7}, true);
  static testing::FakeCanBus bus;
  static testing::FakeClock clock;
  static testing::CountingLog log;
  static Node node(bus, clock, log, planner);
  auto* node_mem = new std::uint8_t[Node::bytes_required(planner)];
  Arena na(node_mem, Node::bytes_required(planner));
  if (node.init(na) != Status::kOk) return 2;
  unsigned counters[kMessageKindCount] = {};

  // the hooks must see an allocation, or the test proves nothing
  {
    const auvplan_test::AllocationCounter probe_counter;
    int* volatile probe = new int(1);
    void* volatile raw = std::malloc(16);
    const std::uint64_t seen = probe_counter.count();
    delete probe;
    std::free(raw);
    const std::uint64_t freed = probe_counter.deallocations();
    if (seen != 2 || freed != 2) {
      std::printf(
          "node_alloc: FAIL: allocation hooks not active (%s: %llu allocations, %llu frees)\n",
          auvplan_test::alloc_counting_method(), static_cast<unsigned long long>(seen),
          static_cast<unsigned long long>(freed));
      return 1;
    }
  }

  std::uint64_t allocations = 0;
  std::uint64_t frees = 0;
  const auvplan_test::AllocationCounter counter;
  int x = 1;
  for (int t = 0; t < 2000; ++t) {
    if (t % 400 == 0) {
      inject(bus, GoalMsg{cc(30, (t / 400) % 2 == 0 ? 30 : 2, 4), 0}, MessageKind::kGoal, counters);
    }
    if (t % 5 == 0) {
      VehiclePositionMsg p;
      p.cell = cc(x, 5, 3);
      p.heading_dx = 1;
      inject(bus, p, MessageKind::kVehiclePosition, counters);
      x = x >= 8 ? 1 : x + 1;
    }
    if (t % 50 == 10) {
      ObstacleReportMsg o;
      o.min = cc(15, 10 + (t / 50) % 10, 0);
      o.max = cc(17, 12 + (t / 50) % 10, 7);
      o.action = (t / 50) % 3 == 2 ? ObstacleAction::kClear : ObstacleAction::kAppear;
      inject(bus, o, MessageKind::kObstacleReport, counters);
    }
    if (t % 70 == 0) {
      CurrentMeasurementMsg c;
      c.cell = cc(20, t % 32, 2);
      c.u_m_s = 0.3F;
      inject(bus, c, MessageKind::kCurrentMeasurement, counters);
    }
    if (t % 333 == 100)
      inject(bus, CommandMsg{CommandType::kReplan, 0}, MessageKind::kCommand, counters);
    if (t == 1500) inject(bus, CommandMsg{CommandType::kClear, 0}, MessageKind::kCommand, counters);
    if (t % 97 == 0) {  // malformed: wrong length, then a foreign ID
      hal::CanFrame f;
      f.id = message_id(MessageKind::kGoal);
      f.flags = hal::CanFrame::kExtended;
      f.len = 3;
      (void)bus.inject(f);
      f.id = 0x18A00099U;
      f.len = 8;
      (void)bus.inject(f);
    }
    bus.tx_room = t % 10 == 0 ? 2 : -1;             // now and then the TX queue is full
    bus.bus_state().bus_off = t >= 900 && t < 960;  // and once the bus goes off
    node.tick();
    bus.clear_tx();
    clock.advance_ms(10);
  }
  allocations = counter.count();
  frees = counter.deallocations();

  const NodeStats& s = node.stats();
  std::printf(
      "node_alloc: %llu allocations, %llu frees in 2000 ticks (%s); %u frames, %u malformed, "
      "%u dropped, %u plans, %llu expansions\n",
      static_cast<unsigned long long>(allocations), static_cast<unsigned long long>(frees),
      auvplan_test::alloc_counting_method(), s.frames_received, s.frames_malformed,
      s.frames_dropped, s.plans_published, static_cast<unsigned long long>(s.expansions));
  delete[] mem;
  delete[] node_mem;
  if (allocations != 0 || frees != 0) {
    std::printf("node_alloc: FAIL: the node allocated or freed after start-up\n");
    return 1;
  }
  if (s.plans_published < 5 || s.frames_malformed == 0 || s.bus_off_events != 1) {
    std::printf("node_alloc: FAIL: the traffic did not exercise the node\n");
    return 1;
  }
  std::printf("node_alloc: PASS\n");
  return 0;
}
