// PlannerNode driven through FakeCanBus / FakeClock: every inbound message,
// malformed and out-of-range frames, per-tick bounds, bus-off, stale input,
// queue overruns, and published plans checked as paths on the planner's grid.
#include <auvplan/node/planner_node.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <memory>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "node_fakes.h"

namespace auvplan::node {
namespace {

using testing::CountingLog;
using testing::FakeCanBus;
using testing::FakeClock;

using Planner3 = GridPlanner<3, CostModel<3>, false>;
using Planner2 = GridPlanner<2, CostModel<2>, false>;

struct Plan {
  std::uint16_t id = 0;
  std::uint16_t count = 0;
  double cost = 0.0;
  std::vector<Cell> cells;
  bool complete() const { return cells.size() == count; }
};

// Frames of one kind decoded from the captured TX, in order.
template <class Msg>
std::vector<Msg> sent(const FakeCanBus& bus, MessageKind kind) {
  std::vector<Msg> out;
  for (std::size_t i = 0; i < bus.tx_size(); ++i) {
    if (bus.tx(i).id != message_id(kind)) continue;
    Msg m;
    EXPECT_EQ(decode(bus.tx(i), m), DecodeStatus::kOk);
    out.push_back(m);
  }
  return out;
}

// Plans as a receiver assembles them: a header, then waypoints that must
// continue the sequence with the header's low id byte.
std::vector<Plan> plans_sent(const FakeCanBus& bus) {
  std::vector<Plan> plans;
  for (std::size_t i = 0; i < bus.tx_size(); ++i) {
    const hal::CanFrame& f = bus.tx(i);
    if (f.id == message_id(MessageKind::kPlanHeader)) {
      PlanHeaderMsg h;
      EXPECT_EQ(decode(f, h), DecodeStatus::kOk);
      Plan p;
      p.id = h.plan_id;
      p.count = h.waypoint_count;
      p.cost = h.cost;
      plans.push_back(p);
    } else if (f.id == message_id(MessageKind::kWaypoint)) {
      WaypointMsg w;
      EXPECT_EQ(decode(f, w), DecodeStatus::kOk);
      EXPECT_FALSE(plans.empty()) << "waypoint before any header";
      if (plans.empty()) continue;
      Plan& p = plans.back();
      EXPECT_EQ(w.plan_id_low, p.id & 0xFFU);
      EXPECT_EQ(w.sequence, p.cells.size()) << "gap in plan " << p.id;
      EXPECT_LT(p.cells.size(), p.count) << "more waypoints than announced";
      p.cells.push_back(Cell{w.cell.x, w.cell.y, w.cell.z});
    }
  }
  return plans;
}

// A valid path on the planner's grid: starts at `from`, ends at `to`, every
// move one of the 8/26 neighbour moves into a free cell, no corner cutting.
template <class P>
::testing::AssertionResult valid_path(const P& planner, const std::vector<Cell>& cells,
                                      const Cell& from, const Cell& to) {
  if (cells.empty()) return ::testing::AssertionFailure() << "empty path";
  if (cells.front() != from)
    return ::testing::AssertionFailure() << "does not start at the vehicle";
  if (cells.back() != to) return ::testing::AssertionFailure() << "does not end at the goal";
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (planner.grid().at(cells[k]) != Occupancy::kFree) {
      return ::testing::AssertionFailure() << "cell " << k << " not free";
    }
    if (k == 0) continue;
    const Cell& a = cells[k - 1];
    const int dx = cells[k].x - a.x;
    const int dy = cells[k].y - a.y;
    const int dz = cells[k].z - a.z;
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || std::abs(dz) > 1 ||
        (dx == 0 && dy == 0 && dz == 0)) {
      return ::testing::AssertionFailure() << "move " << k << " is not a neighbour move";
    }
    for (int m = 1; m < 8; ++m) {  // unit box of the move
      const Cell b{a.x + ((m & 1) != 0 ? dx : 0), a.y + ((m & 2) != 0 ? dy : 0),
                   a.z + ((m & 4) != 0 ? dz : 0)};
      if (planner.grid().at(b) != Occupancy::kFree) {
        return ::testing::AssertionFailure() << "move " << k << " cuts a corner";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

template <class P, std::size_t kQ = 64, std::size_t kPath = 4096, std::size_t kWaypoints = 1024>
struct Rig {
  using Node = PlannerNode<P, kQ, kPath, kWaypoints>;

  explicit Rig(Dims dims, NodeConfig cfg = NodeConfig{},
               typename P::CostParams cp = typename P::CostParams{},
               const std::vector<std::pair<Cell, Cell>>& static_boxes = {}) {
    PlannerConfig pc;
    pc.dims = dims;
    mem.resize(P::bytes_required(pc, cp));
    Arena arena(mem.data(), mem.size());
    EXPECT_EQ(planner.init(arena, pc, cp), Status::kOk);
    for (const auto& b : static_boxes)
      EXPECT_EQ(planner.set_box(b.first, b.second, true), Status::kOk);
    node = std::make_unique<Node>(bus, clock, log, planner, cfg);
    node_mem.resize(Node::bytes_required(planner));
    Arena na(node_mem.data(), node_mem.size());
    EXPECT_EQ(node->init(na), Status::kOk);
  }

  std::uint8_t next(MessageKind k) {
    return static_cast<std::uint8_t>(counters[static_cast<int>(k)]++ % 16U);
  }

  template <class Msg>
  void inject(Msg m, MessageKind k) {
    m.counter = next(k);
    hal::CanFrame f;
    ASSERT_EQ(encode(m, f), EncodeStatus::kOk);
    ASSERT_TRUE(bus.inject(f));
  }
  void goal(Cell c) { inject(GoalMsg{can_cell(c), 0}, MessageKind::kGoal); }
  void position(Cell c, std::int8_t dx = 0, std::int8_t dy = 0, std::int8_t dz = 0) {
    VehiclePositionMsg m;
    m.cell = can_cell(c);
    m.heading_dx = dx;
    m.heading_dy = dy;
    m.heading_dz = dz;
    inject(m, MessageKind::kVehiclePosition);
  }
  void obstacle(Cell lo, Cell hi, bool appear = true) {
    ObstacleReportMsg m;
    m.min = can_cell(lo);
    m.max = can_cell(hi);
    m.action = appear ? ObstacleAction::kAppear : ObstacleAction::kClear;
    inject(m, MessageKind::kObstacleReport);
  }
  void command(CommandType c) { inject(CommandMsg{c, 0}, MessageKind::kCommand); }
  void raw(std::uint32_t id, std::uint8_t len, std::uint64_t word,
           std::uint8_t flags = hal::CanFrame::kExtended) {
    hal::CanFrame f;
    f.id = id;
    f.flags = flags;
    f.len = len;
    for (int i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(word >> (8 * i));
    ASSERT_TRUE(bus.inject(f));
  }
  static CanCell can_cell(Cell c) {
    return CanCell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                   static_cast<std::uint16_t>(c.z)};
  }

  void tick(int n = 1, std::uint64_t ms = 10) {
    for (int i = 0; i < n; ++i) {
      node->tick();
      clock.advance_ms(ms);
    }
  }
  // Ticks until the node is idle on the output side (plan sent, no work).
  void settle(int max_ticks = 500) {
    for (int i = 0; i < max_ticks; ++i) {
      tick();
      if (!node->publishing() && bus.rx_pending() == 0 && node->queued_events() == 0 &&
          node->state() != PlannerState::kPlanning) {
        return;
      }
    }
  }

  FakeCanBus bus;
  FakeClock clock;
  CountingLog log;
  P planner;
  std::vector<std::uint8_t> mem;
  std::vector<std::uint8_t> node_mem;
  std::unique_ptr<Node> node;
  unsigned counters[kMessageKindCount] = {};
};

const Dims kDims3{16, 16, 4};

TEST(PlannerNode, GoalAndPositionGiveAValidPlanHeaderAndContiguousWaypoints) {
  Rig<Planner3> r(kDims3);
  r.goal({14, 12, 2});
  r.position({1, 2, 1});
  r.settle();
  const auto plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_EQ(plans[0].id, 1U);
  ASSERT_TRUE(plans[0].complete());
  EXPECT_TRUE(valid_path(r.planner, plans[0].cells, {1, 2, 1}, {14, 12, 2}));
  EXPECT_NEAR(plans[0].cost, r.planner.start_cost(), 0.006);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.node->stats().frames_received, 2U);
  EXPECT_EQ(r.node->stats().frames_malformed, 0U);
  EXPECT_EQ(r.node->stats().counter_jumps, 0U);
}

TEST(PlannerNode, ObstacleOnThePathGivesANewPlanAroundIt) {
  Rig<Planner3> r(kDims3);
  r.goal({14, 8, 1});
  r.position({1, 8, 1});
  r.settle();
  auto plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  const Cell lo{7, 0, 0};
  const Cell hi{8, 12, 3};
  bool crosses = false;
  for (const Cell& c : plans[0].cells) crosses |= c.x >= lo.x && c.x <= hi.x && c.y <= hi.y;
  ASSERT_TRUE(crosses) << "the wall must block plan 1";
  r.bus.clear_tx();
  r.position({2, 8, 1}, 1, 0, 0);  // moved along the plan: no new plan for that
  r.settle();
  EXPECT_TRUE(plans_sent(r.bus).empty());
  r.obstacle(lo, hi);
  r.settle();
  plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_EQ(plans[0].id, 2U);
  ASSERT_TRUE(plans[0].complete());
  EXPECT_TRUE(valid_path(r.planner, plans[0].cells, {2, 8, 1}, {14, 8, 1}));
  for (const Cell& c : plans[0].cells) {
    EXPECT_FALSE(c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y && c.z >= lo.z &&
                 c.z <= hi.z);
  }
  // and clearing it again (ObstacleReport clear) gives the straight line back
  r.bus.clear_tx();
  r.obstacle(lo, hi, false);
  r.settle();
  plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_EQ(plans[0].cells.size(), 13U);
}

// A restarted node (a new run, a new Epoch from the port) sends a Heartbeat
// with its Epoch before any plan frame, and starts its PlanIds at 1: a
// receiver that drops its plan in assembly on an Epoch change sees the new
// run before any of its plan frames.
TEST(PlannerNode, EpochInEveryHeartbeatBeforeAnyPlanFrame) {
  for (const std::uint8_t epoch :
       {std::uint8_t{0}, std::uint8_t{9}, std::uint8_t{15}, std::uint8_t{0x37}}) {
    NodeConfig cfg;
    cfg.epoch = epoch;
    Rig<Planner3> r(kDims3, cfg);
    r.goal({5, 5, 1});
    r.position({1, 1, 1});
    for (int i = 0; i < 3; ++i) {
      r.tick(50);
      r.position({1, 1, 1});
    }
    ASSERT_GT(r.bus.tx_size(), 0U);
    EXPECT_EQ(r.bus.tx(0).id, message_id(MessageKind::kHeartbeat)) << int{epoch};
    const auto hb = sent<HeartbeatMsg>(r.bus, MessageKind::kHeartbeat);
    ASSERT_EQ(hb.size(), 2U);  // t = 0, 1 s
    for (const HeartbeatMsg& m : hb) EXPECT_EQ(m.epoch, epoch & 0x0FU);
    const auto plans = plans_sent(r.bus);
    ASSERT_FALSE(plans.empty());
    EXPECT_EQ(plans.front().id, 1U);
  }
}

TEST(PlannerNode, HeartbeatAndDiagnosticsAtOneHertz) {
  Rig<Planner3> r(kDims3);
  r.goal({5, 5, 1});
  r.position({1, 1, 1});
  r.raw(message_id(MessageKind::kGoal), 7, 0);  // malformed: DLC 7
  for (int i = 0; i < 7; ++i) {                 // 3.5 s at 10 ms, a position every 0.5 s
    r.tick(50);
    r.position({1, 1, 1});
  }
  const auto hb = sent<HeartbeatMsg>(r.bus, MessageKind::kHeartbeat);
  ASSERT_EQ(hb.size(), 4U);  // t = 0, 1, 2, 3 s
  for (std::size_t i = 0; i < hb.size(); ++i) {
    EXPECT_EQ(hb[i].counter, i);
    EXPECT_EQ(hb[i].uptime_s, i);
  }
  EXPECT_EQ(hb.back().state, PlannerState::kPathValid);
  EXPECT_EQ(hb.back().plan_id, 1U);
  const auto rx = sent<DiagnosticsRxMsg>(r.bus, MessageKind::kDiagnosticsRx);
  ASSERT_EQ(rx.size(), 4U);
  EXPECT_EQ(rx.back().frames_received,
            9U);  // goal, bad goal, 7 positions (the last one after t=3 s)
  EXPECT_EQ(rx.back().frames_malformed, 1U);
  const auto pl = sent<DiagnosticsPlannerMsg>(r.bus, MessageKind::kDiagnosticsPlanner);
  ASSERT_EQ(pl.size(), 4U);
  EXPECT_EQ(pl.back().expansions, r.node->stats().expansions);
  EXPECT_GT(pl.back().expansions, 0U);
  EXPECT_EQ(sent<DiagnosticsDropsMsg>(r.bus, MessageKind::kDiagnosticsDrops).size(), 4U);
  const auto txd = sent<DiagnosticsTxMsg>(r.bus, MessageKind::kDiagnosticsTx);
  ASSERT_EQ(txd.size(), 4U);
  EXPECT_EQ(txd.back().tx_deferred, 0U);
  EXPECT_EQ(txd.back().bus_state, BusState::kErrorActive);
}

TEST(PlannerNode, StepTimeIsMeasuredWithTheClock) {
  Rig<Planner3> r(kDims3);
  r.clock.step_ns = 250000;  // every clock read advances 250 us
  r.goal({5, 5, 1});
  r.position({1, 1, 1});
  r.tick();
  EXPECT_EQ(r.node->stats().last_step_us, 250U);
}

TEST(PlannerNode, OutOfGridCellsAreMalformedAndNeverActedOn) {
  Rig<Planner3> r(kDims3);
  r.goal({16, 5, 1});  // x == width
  r.goal({5, 5, 4});   // z == depth
  r.position({1, 300, 1});
  r.obstacle({1, 1, 1}, {20, 2, 2});  // partly outside: rejected whole
  CurrentMeasurementMsg cm;
  cm.cell = {100, 1, 1};
  r.inject(cm, MessageKind::kCurrentMeasurement);
  r.tick(5);
  EXPECT_EQ(r.node->stats().frames_malformed, 5U);
  EXPECT_EQ(r.node->stats().out_of_range, 5U);
  EXPECT_EQ(r.node->stats().events_applied, 0U);
  EXPECT_EQ(r.planner.grid().at(Cell{1, 1, 1}), Occupancy::kFree);
  EXPECT_EQ(r.node->state(), PlannerState::kIdle);
  // a 3D heading on a 2D grid is out of range too
  Rig<Planner2> r2(Dims{10, 10, 1});
  r2.position({1, 1, 0}, 1, 0, 1);
  r2.position({1, 1, 0}, 1, 0, 0);
  r2.tick();
  EXPECT_EQ(r2.node->stats().out_of_range, 1U);
  EXPECT_EQ(r2.node->stats().events_applied, 1U);
}

TEST(PlannerNode, MalformedFramesAndUnknownIdsAreCountedApart) {
  Rig<Planner3> r(kDims3);
  const std::uint32_t goal_id = message_id(MessageKind::kGoal);
  r.raw(goal_id, 7, 0x0000000000201805ULL);  // wrong DLC
  r.raw(goal_id, 8, 0x0000000000201805ULL, hal::CanFrame::kExtended | hal::CanFrame::kRemote);
  r.raw(message_id(MessageKind::kCommand), 8, 0x09);                          // bad enum
  r.raw(message_id(MessageKind::kObstacleReport), 8, 0x0C00000000000000ULL);  // action 3
  r.raw(goal_id, 8, 0x0000000020201805ULL);                                   // reserved bit 29
  r.raw(0x18A0001FU, 8, 0);                                                   // unused inbound slot
  r.raw(message_id(MessageKind::kHeartbeat), 8, 0);                           // outbound ID
  r.raw(0x123U, 8, 0, 0);                                                     // standard ID
  hal::CanFrame err;
  err.id = 0x40;
  err.flags = hal::CanFrame::kError;
  err.len = 8;
  ASSERT_TRUE(r.bus.inject(err));
  r.tick();
  const NodeStats& s = r.node->stats();
  EXPECT_EQ(s.frames_received, 9U);
  EXPECT_EQ(s.frames_malformed, 5U);
  EXPECT_EQ(s.frames_dropped, 3U);
  EXPECT_EQ(s.unknown_ids, 3U);
  EXPECT_EQ(s.error_frames, 1U);
  EXPECT_EQ(s.events_applied, 0U);
  EXPECT_EQ(s.counter_jumps, 0U);  // malformed frames never move the counter
  const auto drops = sent<DiagnosticsDropsMsg>(r.bus, MessageKind::kDiagnosticsDrops);
  ASSERT_EQ(drops.size(), 1U);
  EXPECT_EQ(drops[0].frames_dropped, 3U);
}

TEST(PlannerNode, CounterJumpsAndRepeatsAreCountedButAccepted) {
  Rig<Planner3> r(kDims3);
  for (int c : {0, 1, 2, 6, 6, 7}) {
    VehiclePositionMsg m;
    m.cell = {1, 1, 1};
    m.counter = static_cast<std::uint8_t>(c);
    hal::CanFrame f;
    ASSERT_EQ(encode(m, f), EncodeStatus::kOk);
    ASSERT_TRUE(r.bus.inject(f));
  }
  r.tick();
  EXPECT_EQ(r.node->stats().counter_jumps, 2U);  // 2 -> 6, 6 -> 6
  // all six accepted into the position slot; the newest is applied once
  EXPECT_EQ(r.node->stats().events_applied, 1U);
}

TEST(PlannerNode, FloodIsReadAtMostNFramesPerTick) {
  NodeConfig cfg;
  cfg.max_rx_frames_per_tick = 32;
  Rig<Planner3> r(kDims3, cfg);
  for (int i = 0; i < 100; ++i) r.position({1 + i % 10, 1, 1});
  r.tick();
  EXPECT_EQ(r.node->stats().frames_received, 32U);
  EXPECT_EQ(r.bus.rx_pending(), 68U);
  r.tick(2);
  EXPECT_EQ(r.node->stats().frames_received, 96U);
  r.tick();
  EXPECT_EQ(r.node->stats().frames_received, 100U);
  EXPECT_EQ(r.node->stats().rx_budget_hits, 3U);
  EXPECT_EQ(r.node->stats().frames_dropped, 0U);
}

TEST(PlannerNode, TxQueueFullResumesWaypointsWithoutGaps) {
  Rig<Planner3> r(kDims3);
  r.goal({14, 14, 3});
  r.position({1, 1, 0});
  for (int i = 0; i < 5; ++i) {
    r.bus.tx_room = 3;  // the controller takes 3 frames per tick
    r.tick();
  }
  EXPECT_TRUE(r.node->publishing());
  EXPECT_EQ(r.node->stats().tx_deferred, 5U);
  r.bus.fail_sends = 2;  // driver errors: retried too
  r.bus.tx_room = -1;
  r.settle();
  const auto plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  ASSERT_TRUE(plans[0].complete());
  EXPECT_TRUE(valid_path(r.planner, plans[0].cells, {1, 1, 0}, {14, 14, 3}));
  EXPECT_EQ(r.node->stats().tx_errors, 2U);
}

TEST(PlannerNode, BusOffPausesSendingAndRecoveryRepublishes) {
  Rig<Planner3> r(kDims3);
  r.tick();  // first status burst
  r.bus.bus_state().bus_off = true;
  r.bus.bus_state().error_passive = true;
  r.goal({10, 10, 1});
  r.position({1, 1, 1});
  r.bus.clear_tx();
  r.tick(150);
  EXPECT_EQ(r.bus.tx_size(), 0U);
  EXPECT_EQ(r.node->stats().bus_off_events, 1U);
  EXPECT_EQ(r.node->stats().error_passive_events, 1U);
  EXPECT_GT(r.node->stats().tx_deferred, 0U);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);  // planning goes on
  r.bus.bus_state().bus_off = false;
  r.bus.bus_state().error_passive = false;
  r.bus.bus_state().rx_overflows = 7;
  r.settle();
  const auto plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_EQ(plans[0].id, 1U);
  ASSERT_TRUE(plans[0].complete());
  EXPECT_TRUE(valid_path(r.planner, plans[0].cells, {1, 1, 1}, {10, 10, 1}));
  EXPECT_EQ(r.node->stats().rx_overruns, 7U);
  r.tick(100);
  const auto drops = sent<DiagnosticsDropsMsg>(r.bus, MessageKind::kDiagnosticsDrops);
  ASSERT_FALSE(drops.empty());
  EXPECT_EQ(drops.back().rx_overruns, 7U);
}

// DiagnosticsTx carries NodeStats::tx_deferred / tx_errors as they were
// when the status was due; a refused status frame is retried (one attempt
// per tick) with the values of its snapshot.
TEST(PlannerNode, DiagnosticsTxReportsRefusedSendsAndSendErrors) {
  Rig<Planner3> r(kDims3);
  r.tick(100);        // t = 0 .. 0.99 s: the first status burst at t = 0
  r.bus.tx_room = 0;  // TX queue full from t = 1 s: each tick one refused send
  r.tick(20);
  EXPECT_EQ(r.node->stats().tx_deferred, 20U);
  r.bus.tx_room = -1;
  r.bus.fail_sends = 3;  // then three driver errors, one per tick
  r.tick(3);
  EXPECT_EQ(r.node->stats().tx_errors, 3U);
  r.tick(80);  // the pending t = 1 s status, then the t = 2 s one
  const auto tx = sent<DiagnosticsTxMsg>(r.bus, MessageKind::kDiagnosticsTx);
  ASSERT_EQ(tx.size(), 3U);
  for (std::size_t i = 0; i < tx.size(); ++i) {
    EXPECT_EQ(tx[i].counter, i);  // a refused send does not use up a counter value
    EXPECT_EQ(tx[i].bus_state, BusState::kErrorActive);
    EXPECT_EQ(tx[i].bus_off_count, 0U);
  }
  EXPECT_EQ(tx[1].tx_deferred, 0U);  // snapshot taken at t = 1 s, before the refusals
  EXPECT_EQ(tx[1].tx_errors, 0U);
  EXPECT_EQ(tx[2].tx_deferred, 20U);
  EXPECT_EQ(tx[2].tx_errors, 3U);
  // the other diagnostics go out with it, at the same rate
  EXPECT_EQ(sent<DiagnosticsPlannerMsg>(r.bus, MessageKind::kDiagnosticsPlanner).size(), 3U);
}

TEST(PlannerNode, DiagnosticsTxReportsBusStateAndBusOffTransitions) {
  Rig<Planner3> r(kDims3);
  r.tick(100);  // t = 0: error-active
  r.bus.bus_state().error_passive = true;
  r.tick(100);                       // t = 1 s: error-passive
  r.bus.bus_state().bus_off = true;  // still error-passive too: bus-off wins
  r.tick(150);                       // t = 2 s and 3 s due, nothing can be sent
  auto tx = sent<DiagnosticsTxMsg>(r.bus, MessageKind::kDiagnosticsTx);
  ASSERT_EQ(tx.size(), 2U);
  EXPECT_EQ(tx[0].bus_state, BusState::kErrorActive);
  EXPECT_EQ(tx[1].bus_state, BusState::kErrorPassive);
  EXPECT_EQ(tx[1].bus_off_count, 0U);
  EXPECT_EQ(r.node->stats().tx_deferred, 150U);  // t = 2.00 .. 3.49 s, one per tick

  r.bus.bus_state().bus_off = false;  // restarted; error-passive until "active"
  r.tick();                           // t = 3.5 s: the pending t = 3 s snapshot goes out
  tx = sent<DiagnosticsTxMsg>(r.bus, MessageKind::kDiagnosticsTx);
  ASSERT_EQ(tx.size(), 3U);
  EXPECT_EQ(tx[2].bus_state, BusState::kBusOff);
  EXPECT_EQ(tx[2].bus_off_count, 1U);
  EXPECT_EQ(tx[2].tx_deferred, 100U);  // refusals before the t = 3 s snapshot
  r.tick(99);                          // t = 4 s
  r.bus.bus_state().error_passive = false;
  r.tick(100);  // t = 5 s
  // A bus-off that no snapshot sees still counts.
  r.bus.bus_state().bus_off = true;
  r.tick();
  r.bus.bus_state().bus_off = false;
  r.tick(100);  // t = 6 s
  tx = sent<DiagnosticsTxMsg>(r.bus, MessageKind::kDiagnosticsTx);
  ASSERT_EQ(tx.size(), 6U);
  EXPECT_EQ(tx[3].bus_state, BusState::kErrorPassive);
  EXPECT_EQ(tx[3].bus_off_count, 1U);
  EXPECT_EQ(tx[3].tx_deferred, 150U);
  EXPECT_EQ(tx[4].bus_state, BusState::kErrorActive);
  EXPECT_EQ(tx[4].bus_off_count, 1U);
  EXPECT_EQ(tx[5].bus_state, BusState::kErrorActive);
  EXPECT_EQ(tx[5].bus_off_count, 2U);
  EXPECT_EQ(r.node->stats().bus_off_events, 2U);
  for (std::size_t i = 0; i < tx.size(); ++i) EXPECT_EQ(tx[i].counter, i);
}

TEST(PlannerNode, StalePositionReportsInputStale) {
  NodeConfig cfg;
  cfg.stale_timeout_ns = 2000000000ULL;
  Rig<Planner3> r(kDims3, cfg);
  r.goal({10, 10, 1});
  r.position({1, 1, 1});
  r.tick(150);  // 1.5 s
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  r.tick(60);  // 2.1 s since the position
  EXPECT_EQ(r.node->state(), PlannerState::kInputStale);
  r.tick(100);
  const auto hb = sent<HeartbeatMsg>(r.bus, MessageKind::kHeartbeat);
  EXPECT_EQ(hb.back().state, PlannerState::kInputStale);
  r.position({2, 2, 1});
  r.tick(2);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
}

TEST(PlannerNode, FullObstacleFifoCoalescesAppearsAndNeverTouchesSlots) {
  NodeConfig cfg;
  cfg.max_rx_frames_per_tick = 32;
  cfg.max_expansions_per_tick = 1;  // one cell change per tick: the FIFO stays full
  Rig<Planner3, 8> r(kDims3, cfg);
  r.obstacle({0, 0, 0}, {15, 15, 1});  // 512 cells
  for (int i = 0; i < 20; ++i) r.obstacle({2 + (i % 5), 9, 3}, {2 + (i % 5), 9, 3});
  for (int i = 0; i < 11; ++i) r.position({1 + i % 10, 5, 3});
  r.tick();
  EXPECT_TRUE(r.node->box_in_progress());
  EXPECT_EQ(r.node->stats().frames_received, 32U);
  // 8 in the FIFO (the first popped at once), 13 appears merged into one box
  EXPECT_EQ(r.node->stats().queue_overruns, 13U);
  EXPECT_EQ(r.node->stats().obstacles_coalesced, 13U);
  EXPECT_EQ(r.node->stats().obstacles_dropped, 0U);
  EXPECT_EQ(r.node->stats().frames_dropped, r.node->stats().queue_overruns);
  EXPECT_EQ(r.node->queued_events(), 7U + 1U);
  r.tick(2000);
  EXPECT_FALSE(r.node->box_in_progress());
  EXPECT_EQ(r.node->queued_events(), 0U);
  EXPECT_EQ(r.planner.grid().at(Cell{15, 15, 1}), Occupancy::kBlocked);
  for (int x = 2; x <= 6; ++x) EXPECT_EQ(r.planner.grid().at(Cell{x, 9, 3}), Occupancy::kBlocked);
}

TEST(PlannerNode, CommandsStopStartClearReplan) {
  const std::vector<std::pair<Cell, Cell>> walls = {{{7, 0, 0}, {7, 5, 3}}};  // static
  Rig<Planner3> r(kDims3, NodeConfig{}, CostParams{}, walls);
  r.goal({14, 3, 1});
  r.position({1, 3, 1});
  r.settle();
  EXPECT_EQ(r.node->plan_id(), 1U);
  r.command(CommandType::kStop);
  r.tick();
  EXPECT_EQ(r.node->state(), PlannerState::kIdle);
  r.obstacle({10, 0, 0}, {10, 15, 3});  // a full wall: no path while stopped, and nothing planned
  r.tick(5);
  EXPECT_EQ(r.node->plan_id(), 1U);
  r.command(CommandType::kStart);
  r.settle();
  EXPECT_EQ(r.node->state(), PlannerState::kNoPath);
  r.command(CommandType::kClear);  // frees the CAN wall, keeps the static one
  r.settle();
  EXPECT_EQ(r.planner.grid().at(Cell{10, 5, 1}), Occupancy::kFree);
  EXPECT_EQ(r.planner.grid().at(Cell{7, 5, 1}), Occupancy::kBlocked);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  const std::uint16_t id = r.node->plan_id();
  r.command(CommandType::kReplan);
  r.settle();
  EXPECT_EQ(r.node->plan_id(), id + 1U);  // replan always publishes
  const auto plans = plans_sent(r.bus);
  EXPECT_TRUE(valid_path(r.planner, plans.back().cells, {1, 3, 1}, {14, 3, 1}));
  // a CAN clear never frees a static cell either
  r.obstacle({7, 0, 0}, {7, 0, 0}, false);
  r.settle();
  EXPECT_EQ(r.planner.grid().at(Cell{7, 0, 0}), Occupancy::kBlocked);
}

TEST(PlannerNode, StartAndGoalBlockedStates) {
  Rig<Planner3> r(kDims3);
  r.goal({10, 10, 1});
  r.position({1, 1, 1});
  r.settle();
  r.obstacle({10, 10, 1}, {10, 10, 1});
  r.settle();
  EXPECT_EQ(r.node->state(), PlannerState::kGoalBlocked);
  r.obstacle({10, 10, 1}, {10, 10, 1}, false);
  r.obstacle({1, 1, 1}, {1, 1, 1});
  r.settle();
  EXPECT_EQ(r.node->state(), PlannerState::kStartBlocked);
}

TEST(PlannerNode, GoalWaitsForStartWhenStartOnGoalIsOff) {
  NodeConfig cfg;
  cfg.start_on_goal = false;
  Rig<Planner3> r(kDims3, cfg);
  r.goal({5, 5, 1});
  r.position({1, 1, 1});
  r.tick(20);
  EXPECT_EQ(r.node->plan_id(), 0U);
  EXPECT_EQ(r.node->state(), PlannerState::kIdle);
  r.command(CommandType::kStart);
  r.settle();
  EXPECT_EQ(r.node->plan_id(), 1U);
}

TEST(PlannerNode, CurrentScopeMustMatchTheField) {
  CostParams cp;
  cp.model = CurrentModel::kEnergy;
  cp.per_cell_current = true;
  Rig<Planner3> r(kDims3, NodeConfig{}, cp);
  r.goal({10, 1, 1});
  r.position({1, 1, 1});
  r.settle();
  const double before = r.planner.start_cost();
  for (int x = 1; x <= 10; ++x) {
    CurrentMeasurementMsg cm;
    cm.cell = {static_cast<std::uint16_t>(x), 1, 1};
    cm.u_m_s = -0.5F;  // against the vehicle
    r.inject(cm, MessageKind::kCurrentMeasurement);
  }
  r.settle();
  EXPECT_EQ(r.node->stats().unsupported, 0U);
  EXPECT_GE(r.planner.start_cost(), before);
  EXPECT_NE(r.planner.cost().current().at(r.planner.grid().index(Cell{5, 1, 1})).x(), 0.0);
  CurrentMeasurementMsg uni;
  uni.scope = CurrentScope::kUniform;
  uni.u_m_s = 0.2F;
  r.inject(uni, MessageKind::kCurrentMeasurement);
  r.tick();
  EXPECT_EQ(r.node->stats().unsupported, 1U);
  // and a planner with a uniform field takes none
  Rig<Planner3> u(kDims3);
  CurrentMeasurementMsg cm;
  cm.cell = {2, 2, 2};
  u.inject(cm, MessageKind::kCurrentMeasurement);
  u.tick();
  EXPECT_EQ(u.node->stats().unsupported, 1U);
  // ... but a uniform measurement replaces its current and replans
  u.goal({10, 1, 1});
  u.position({1, 1, 1});
  u.settle();
  CurrentMeasurementMsg whole;
  whole.scope = CurrentScope::kUniform;
  whole.u_m_s = 0.25F;
  u.inject(whole, MessageKind::kCurrentMeasurement);
  u.settle();
  EXPECT_EQ(u.node->stats().unsupported, 1U);
  EXPECT_DOUBLE_EQ(u.planner.cost().current().at(0U).x(), 0.25);
  EXPECT_EQ(u.planner.step(1000), auvplan::Status::kOk);
}

TEST(PlannerNode, TwoDimensionalLatticePlannerWithHeading) {
  using Lattice2 = GridPlanner<2, CostModel<2>, true>;
  CostParams cp;
  cp.k = 1.0;
  Rig<Lattice2> r(Dims{20, 20, 1}, NodeConfig{}, cp);
  r.goal({15, 15, 0});
  r.position({2, 2, 0}, -1, 0, 0);  // arrived moving in -x
  r.settle();
  const auto plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_TRUE(valid_path(r.planner, plans[0].cells, {2, 2, 0}, {15, 15, 0}));
}

TEST(PlannerNode, PathLongerThanTheNodeCapacityIsReported) {
  using Small = PlannerNode<Planner3, 16, 4>;
  Rig<Planner3> base(kDims3);
  Small small(base.bus, base.clock, base.log, base.planner);
  std::vector<std::uint8_t> m(Small::bytes_required(base.planner));
  Arena a(m.data(), m.size());
  ASSERT_EQ(small.init(a), Status::kOk);
  ASSERT_EQ(small.set_goal(Cell{10, 10, 1}), Status::kOk);
  ASSERT_EQ(small.set_position(Cell{1, 1, 1}), Status::kOk);
  small.start();
  for (int i = 0; i < 10; ++i) small.tick();
  EXPECT_EQ(small.state(), PlannerState::kCapacityExceeded);
  EXPECT_GT(small.stats().paths_too_long, 0U);
  EXPECT_EQ(small.plan_id(), 0U);
}

// ---- slots, FIFO, budget, clear, currents (node_core.h) ------------------------

namespace slots {

// Obstacle reports of single cells in random order, FIFO never full: the
// grid ends exactly as applying them one by one (a plain reference).
TEST(PlannerNodeSlots, ObstacleFifoKeepsTheBusOrder) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    Rig<Planner2> r(Dims{12, 12, 1});
    std::vector<int> ref(144, 0);
    unsigned s = seed;
    for (int round = 0; round < 10; ++round) {
      for (int i = 0; i < 20; ++i) {
        s = s * 1103515245U + 12345U;
        const int x = static_cast<int>((s >> 8) % 12U);
        const int y = static_cast<int>((s >> 16) % 12U);
        const bool appear = ((s >> 24) & 1U) != 0U;
        r.obstacle({x, y, 0}, {x, y, 0}, appear);
        ref[static_cast<std::size_t>(y * 12 + x)] = appear ? 1 : 0;
      }
      r.tick(40);
      ASSERT_EQ(r.node->stats().queue_overruns, 0U);
      for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 12; ++x) {
          ASSERT_EQ(r.planner.grid().at(Cell{x, y, 0}) == Occupancy::kBlocked,
                    ref[static_cast<std::size_t>(y * 12 + x)] == 1)
              << "seed " << seed << " cell " << x << "," << y;
        }
      }
    }
  }
}

// FIFO full: a clear merges only into an exactly box-shaped union, else it
// is dropped (counted) and its cells stay blocked - never a cell freed that
// no report cleared.
TEST(PlannerNodeSlots, OverflowClearsNeverFreeUnreportedCells) {
  NodeConfig cfg;
  cfg.max_expansions_per_tick = 1;  // one change per tick: the FIFO stays full
  Rig<Planner2, 4> r(Dims{20, 20, 1}, cfg);
  r.obstacle({0, 0, 0}, {19, 9, 0});  // 200 cells: long enough
  r.obstacle({0, 15, 0}, {0, 15, 0});
  r.obstacle({5, 15, 0}, {5, 15, 0});
  r.obstacle({10, 15, 0}, {10, 15, 0});         // FIFO: 1 popped + 3 queued; now full
  r.obstacle({0, 15, 0}, {0, 15, 0}, false);    // overflow clear box
  r.obstacle({0, 15, 0}, {0, 15, 0}, false);    // the same box: merged
  r.obstacle({10, 15, 0}, {10, 15, 0}, false);  // a gap between: dropped
  r.obstacle({5, 15, 0}, {5, 16, 0}, true);     // appear overflow
  r.tick();
  EXPECT_EQ(r.node->stats().queue_overruns, 4U);
  EXPECT_EQ(r.node->stats().obstacles_coalesced, 3U);
  EXPECT_EQ(r.node->stats().obstacles_dropped, 1U);
  r.tick(400);
  EXPECT_EQ(r.node->queued_events(), 0U);
  EXPECT_EQ(r.planner.grid().at(Cell{0, 15, 0}), Occupancy::kFree);
  EXPECT_EQ(r.planner.grid().at(Cell{10, 15, 0}), Occupancy::kBlocked) << "dropped clear";
  EXPECT_EQ(r.planner.grid().at(Cell{5, 16, 0}), Occupancy::kBlocked);
}

// start / stop: the last one read wins; clear and replan are flags.
TEST(PlannerNodeSlots, LastStartOrStopWins) {
  Rig<Planner3> r(kDims3);
  r.goal({14, 12, 2});
  r.position({1, 2, 1});
  r.command(CommandType::kStop);
  r.tick();
  EXPECT_FALSE(r.node->active()) << "stop after the goal's start";
  r.command(CommandType::kStop);
  r.command(CommandType::kStart);
  r.command(CommandType::kReplan);
  r.command(CommandType::kReplan);
  r.settle();
  EXPECT_TRUE(r.node->active());
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.node->plan_id(), 1U) << "two replans in one tick are one";
}

// Command clear walks the record of CAN boxes under the tick budget: every
// tick's visits fit the budget, CAN cells are freed, static ones kept.
TEST(PlannerNodeSlots, ClearIsSlicedUnderTheBudget) {
  NodeConfig cfg;
  cfg.max_expansions_per_tick = 20;  // 160 units per tick in 2D
  const std::vector<std::pair<Cell, Cell>> walls = {{{30, 0, 0}, {30, 20, 0}}};
  Rig<Planner2> r(Dims{64, 64, 1}, cfg, CostParams{}, walls);
  for (int i = 0; i < 40; ++i) r.obstacle({i, 40, 0}, {i, 40 + i % 7, 0});  // > kRecordBoxes
  r.obstacle({25, 0, 0}, {35, 5, 0});  // over the static wall too
  for (int i = 0; i < 5000 && (r.bus.rx_pending() != 0U || r.node->box_in_progress() ||
                               r.node->queued_events() != 0U);
       ++i) {
    r.tick();
  }
  ASSERT_EQ(r.planner.grid().at(Cell{39, 44, 0}), Occupancy::kBlocked);
  const std::uint32_t change = r.node->costs().per_cell_change;
  const std::uint64_t budget = 20U * r.node->costs().per_expansion;
  r.command(CommandType::kClear);
  int ticks = 0;
  std::uint64_t visited = r.node->stats().cells_visited;
  std::uint64_t changed = r.node->stats().cells_changed;
  do {
    r.tick();
    ++ticks;
    const std::uint64_t v = r.node->stats().cells_visited - visited;
    const std::uint64_t c = r.node->stats().cells_changed - changed;
    // the first change of a tick may overrun the budget; nothing else does
    EXPECT_LE(v + (c > 0U ? (c - 1U) * change : 0U), budget + 1U) << "tick " << ticks;
    visited = r.node->stats().cells_visited;
    changed = r.node->stats().cells_changed;
  } while (r.node->clear_in_progress() && ticks < 100000);
  EXPECT_GT(ticks, 1);
  for (int i = 0; i < 40; ++i)
    EXPECT_EQ(r.planner.grid().at(Cell{i, 40 + i % 7, 0}), Occupancy::kFree);
  EXPECT_EQ(r.planner.grid().at(Cell{25, 0, 0}), Occupancy::kFree);
  EXPECT_EQ(r.planner.grid().at(Cell{30, 3, 0}), Occupancy::kBlocked) << "static wall freed";
}

// The budget: each tick's planner step gets what the node's own work left;
// the node's charges never pass the budget except by the tick's first
// change (progress), and the planner's own count of its work agrees.
TEST(PlannerNodeSlots, OneBudgetForChangesAndSearch) {
  NodeConfig cfg;
  cfg.max_expansions_per_tick = 300;
  CostParams cp;
  cp.c = 0.5;
  cp.r_max = 2.0;
  Rig<Planner3> r(Dims{24, 24, 8}, cfg, cp);
  r.goal({20, 20, 4});
  r.position({2, 2, 4});
  const WorkCosts wc = r.node->costs();
  EXPECT_EQ(wc.per_expansion, 26U);
  if (Planner3::kQueuedField) {
    EXPECT_EQ(wc.per_cell_change, 27U);  // 3^3 marks; the repair is paid in step()
  } else {
    EXPECT_EQ(wc.per_cell_change, 125U + 343U * 26U);  // (2r+1)^3 + (2r+3)^3 * 1 * 26
  }
  r.obstacle({8, 8, 0}, {9, 9, 7});
  const std::uint64_t units = 300U * 26U;
  std::uint64_t charged = 0;
  for (int i = 0; i < 400; ++i) {
    if (i % 10 == 0) r.position({2, 2, 4});
    r.tick();
    const std::uint64_t c = r.node->stats().work_units - charged;
    charged = r.node->stats().work_units;
    EXPECT_LE(c, units + wc.per_cell_change) << "tick " << i;
    EXPECT_LE(r.planner.stats().search.last_step_work, 300U) << "tick " << i;
  }
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
}

// Per-cell current: within the dead-band nothing happens; beyond it the
// value reaches the planner, at most one batch per interval.
TEST(PlannerNodeSlots, CurrentDeadBandAndRateLimit) {
  NodeConfig cfg;
  cfg.current_deadband_m_s = 0.05;
  cfg.current_min_interval_ns = 500000000ULL;  // 0.5 s
  CostParams cp;
  cp.model = CurrentModel::kEnergy;
  cp.a = 1.0;
  cp.per_cell_current = true;
  Rig<Planner3> r(kDims3, cfg, cp);
  r.goal({14, 12, 2});
  r.position({1, 2, 1});
  r.settle();
  auto measure = [&](float u) {
    CurrentMeasurementMsg m;
    m.cell = Rig<Planner3>::can_cell(Cell{5, 5, 1});
    m.u_m_s = u;
    r.inject(m, MessageKind::kCurrentMeasurement);
  };
  const std::uint32_t index = r.planner.grid().index(Cell{5, 5, 1});
  measure(0.04F);  // inside the band around 0
  r.tick();
  EXPECT_EQ(r.planner.cost().current().at(index).x(), 0.0);
  EXPECT_EQ(r.node->stats().currents_ignored, 1U);
  measure(0.30F);
  r.tick();
  EXPECT_NEAR(r.planner.cost().current().at(index).x(), 0.30, 1e-9);
  measure(0.60F);  // 10 ms later: waits
  measure(0.70F);  // the newest wins
  r.tick(10);
  EXPECT_NEAR(r.planner.cost().current().at(index).x(), 0.30, 1e-9);
  r.tick(45);  // past 0.5 s
  EXPECT_NEAR(r.planner.cost().current().at(index).x(), 0.70, 1e-9);
  r.settle();
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
}

}  // namespace slots

// ---- waypoint publishing (NodeConfig::publish_waypoints)

namespace waypoint_test {

// Independent check of one straight segment between cell centres on the
// truth map: every cell it crosses and (no corner cutting) every cell it
// touches at an edge or corner is free. Sampled densely, not by the core's
// exact walk: a point at distance < 1e-6 from a cell's closed square counts.
bool segment_free(const std::vector<std::uint8_t>& blocked, std::int32_t w, std::int32_t h,
                  const Cell& a, const Cell& b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const int samples = 400 * (1 + static_cast<int>(std::abs(dx) + std::abs(dy)));
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    const double x = a.x + t * dx;
    const double y = a.y + t * dy;
    for (std::int32_t cy = static_cast<std::int32_t>(std::floor(y)) - 1; cy <= y + 1; ++cy) {
      for (std::int32_t cx = static_cast<std::int32_t>(std::floor(x)) - 1; cx <= x + 1; ++cx) {
        if (cx < 0 || cy < 0 || cx >= w || cy >= h) continue;
        if (blocked[static_cast<std::size_t>(cy) * w + cx] == 0U) continue;
        if (std::abs(x - cx) <= 0.5 + 1e-6 && std::abs(y - cy) <= 0.5 + 1e-6) return false;
      }
    }
  }
  return true;
}

}  // namespace waypoint_test

// Random 2D maps: the waypoint plan starts at the vehicle, ends at the
// goal, is a subsequence of the node's cell path, and each of its segments
// is free on the truth map (checked by sampling); the cells plan of the
// same map sends every cell.
TEST(PlannerNodeWaypoints, RandomMapsSegmentsFreeAndSubsequenceOfCells) {
  constexpr std::int32_t kW = 32;
  constexpr std::int32_t kH = 24;
  std::uint64_t seed = 99;
  auto rnd = [&seed](std::uint32_t n) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>((seed >> 33) % n);
  };
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(kW * kH), 0U);
    std::vector<std::pair<Cell, Cell>> boxes;
    for (std::int32_t y = 0; y < kH; ++y) {
      for (std::int32_t x = 0; x < kW; ++x) {
        if ((x < 2 && y < 2) || (x >= kW - 2 && y >= kH - 2) || rnd(100) >= 20) continue;
        blocked[static_cast<std::size_t>(y * kW + x)] = 1U;
        boxes.push_back({Cell{x, y, 0}, Cell{x, y, 0}});
      }
    }
    const Cell start{0, 0, 0};
    const Cell goal{kW - 1, kH - 1, 0};
    NodeConfig wcfg;
    wcfg.publish_waypoints = true;
    Rig<Planner2> wp(Dims{kW, kH, 1}, wcfg, CostParams{}, boxes);
    Rig<Planner2> cells(Dims{kW, kH, 1}, NodeConfig{}, CostParams{}, boxes);
    for (auto* r : {&wp, &cells}) {
      r->goal(goal);
      r->position(start);
      r->settle(2000);
    }
    if (cells.node->state() != PlannerState::kPathValid) {
      EXPECT_NE(wp.node->state(), PlannerState::kPathValid);
      continue;  // no path on this map
    }
    ASSERT_EQ(wp.node->state(), PlannerState::kPathValid) << "trial " << trial;
    const std::vector<Plan> wplans = plans_sent(wp.bus);
    const std::vector<Plan> cplans = plans_sent(cells.bus);
    ASSERT_FALSE(wplans.empty());
    ASSERT_FALSE(cplans.empty());
    const Plan& w = wplans.back();
    const Plan& c = cplans.back();
    ASSERT_TRUE(w.complete());
    ASSERT_TRUE(c.complete());
    EXPECT_EQ(c.count, cells.node->published_size());
    EXPECT_EQ(w.cells.front(), start);
    EXPECT_EQ(w.cells.back(), goal);
    EXPECT_LE(w.count, wp.node->published_size());
    EXPECT_EQ(w.count, wp.node->published_frames());
    std::uint32_t k = 0;  // the waypoints are a subsequence of the cell path
    for (const Cell& q : w.cells) {
      while (k < wp.node->published_size() && wp.node->published_cell(k) != q) ++k;
      EXPECT_LT(k, wp.node->published_size()) << "waypoint not on the cell path, trial " << trial;
    }
    for (std::size_t i = 1; i < w.cells.size(); ++i) {
      EXPECT_TRUE(waypoint_test::segment_free(blocked, kW, kH, w.cells[i - 1], w.cells[i]))
          << "trial " << trial << " segment " << i;
    }
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

// Open water: a long plan collapses to a few waypoints (span 16: at most
// 16 cells per segment).
TEST(PlannerNodeWaypoints, OpenWaterFewWaypoints) {
  NodeConfig cfg;
  cfg.publish_waypoints = true;
  Rig<Planner2> r(Dims{80, 80, 1}, cfg);
  r.goal(Cell{79, 50, 0});
  r.position(Cell{0, 0, 0});
  r.settle(2000);
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  const std::vector<Plan> plans = plans_sent(r.bus);
  ASSERT_FALSE(plans.empty());
  const std::uint32_t cells = r.node->published_size();
  EXPECT_EQ(cells, 80U);
  EXPECT_LE(plans.back().count * 5U, cells);
  EXPECT_GE(plans.back().count, 2U);
}

// The waypoint pruning of a long path is sliced under the tick's budget: a
// serpentine of 1-cell corridors in a walled 64 x 64 corner of a 320 x 256
// map (the planner's default path capacity, cells / 32, holds its ~2080
// cells; ~18 000 units of segment tests) with a budget of 20
// expansion-equivalents (160 units) per tick. No tick charges more than its
// budget plus one segment test, nothing is published before the pruning
// ends, and the waypoints are those of a node whose budget prunes the path
// in one tick.
TEST(PlannerNodeWaypoints, LongPathPruningSlicedUnderTheBudget) {
  constexpr std::int32_t kW = 64;  // the serpentine's side
  std::vector<std::pair<Cell, Cell>> walls = {{Cell{kW, 0, 0}, Cell{kW, kW, 0}},
                                              {Cell{0, kW, 0}, Cell{kW, kW, 0}}};
  for (std::int32_t y = 2; y < kW - 1; y += 2) {  // gap at the right, then at the left
    const bool gap_right = (y / 2) % 2 == 1;
    walls.push_back({Cell{gap_right ? 0 : 1, y, 0}, Cell{gap_right ? kW - 2 : kW - 1, y, 0}});
  }
  const Dims dims{320, 256, 1};
  const Cell start{0, 0, 0};
  const Cell goal{kW - 1, kW - 1, 0};
  NodeConfig small;
  small.publish_waypoints = true;
  small.max_expansions_per_tick = 20;
  NodeConfig big = small;
  big.max_expansions_per_tick = 100000;
  Rig<Planner2> s(dims, small, CostParams{}, walls);
  Rig<Planner2> b(dims, big, CostParams{}, walls);
  b.goal(goal);
  b.position(start);
  b.settle(100);
  ASSERT_EQ(b.node->state(), PlannerState::kPathValid);
  ASSERT_GT(b.node->published_size(), 1900U);
  const std::vector<Plan> bplans = plans_sent(b.bus);
  ASSERT_EQ(bplans.size(), 1U);

  s.goal(goal);
  s.position(start);
  const std::uint64_t budget = 20U * s.node->costs().per_expansion;
  const std::uint64_t span = NodeConfig{}.waypoint_span;
  std::uint64_t charged = 0;
  int pruning_ticks = 0;
  for (int i = 0; i < 20000 && s.node->state() != PlannerState::kPathValid; ++i) {
    const std::uint32_t published = s.node->stats().plans_published;
    if (i % 10 == 9) s.position(start);  // not stale
    s.tick();
    const std::uint64_t c = s.node->stats().work_units - charged;
    charged = s.node->stats().work_units;
    ASSERT_LE(c, budget + span) << "tick " << i;
    if (s.planner.path_size() > 1900U && s.node->stats().plans_published == published) {
      ++pruning_ticks;  // the planner has its path, the pruning is not done
      EXPECT_EQ(s.node->state(), PlannerState::kPlanning);
      EXPECT_FALSE(s.node->publishing());
    }
  }
  ASSERT_EQ(s.node->state(), PlannerState::kPathValid);
  EXPECT_GT(pruning_ticks, 50);
  s.settle(2000);
  const std::vector<Plan> splans = plans_sent(s.bus);
  ASSERT_EQ(splans.size(), 1U);
  ASSERT_TRUE(splans[0].complete());
  EXPECT_EQ(splans[0].cells, bplans[0].cells);
  EXPECT_EQ(splans[0].id, 1U);
}

// ---- Every planner the node library ships (node/src/planner_node.cpp), in
// cells and in waypoint mode, with a heading and a uniform current: the
// plan is valid on the planner's grid, the waypoints are a subsequence of
// it with free segments, and a current is applied exactly when the planner
// has a current field.

namespace shipped_test {

// Independent segment check on the planner's grid (2D or 3D): every cell
// whose closed unit box a densely sampled point of the segment touches is
// free (the no-corner-cutting rule of the node's planners).
template <class P>
bool segment_free(const P& planner, const Cell& a, const Cell& b) {
  const double d[3] = {static_cast<double>(b.x - a.x), static_cast<double>(b.y - a.y),
                       static_cast<double>(b.z - a.z)};
  const int samples =
      200 * (1 + static_cast<int>(std::abs(d[0]) + std::abs(d[1]) + std::abs(d[2])));
  for (int i = 0; i <= samples; ++i) {
    const double t = static_cast<double>(i) / samples;
    const double q[3] = {a.x + t * d[0], a.y + t * d[1], a.z + t * d[2]};
    for (int m = 0; m < 27; ++m) {
      const Cell c{static_cast<std::int32_t>(std::lround(q[0])) + m % 3 - 1,
                   static_cast<std::int32_t>(std::lround(q[1])) + m / 3 % 3 - 1,
                   static_cast<std::int32_t>(std::lround(q[2])) + m / 9 - 1};
      if (!planner.grid().in_bounds(c) || planner.grid().at(c) == Occupancy::kFree) continue;
      if (std::abs(q[0] - c.x) <= 0.5 + 1e-6 && std::abs(q[1] - c.y) <= 0.5 + 1e-6 &&
          std::abs(q[2] - c.z) <= 0.5 + 1e-6) {
        return false;
      }
    }
  }
  return true;
}

template <class P>
constexpr bool kHasCurrentField = detail::HasCurrentField<P>::value;

}  // namespace shipped_test

template <class P>
class PlannerNodeShipped : public ::testing::Test {};
using ShippedPlanners =
    ::testing::Types<GridPlanner<2, CostModel<2>, false>, GridPlanner<3, CostModel<3>, false>,
                     GridPlanner<3, CostModel<3>, true>, GridPlanner<3>>;
TYPED_TEST_SUITE(PlannerNodeShipped, ShippedPlanners);

TYPED_TEST(PlannerNodeShipped, CellsAndWaypointPlansAroundAWallWithHeadingAndCurrent) {
  using P = TypeParam;
  constexpr int kDim = PlannerNode<P>::kDim;
  const Dims dims{14, 10, kDim == 3 ? 3 : 1};
  // a wall across x = 6 with a gap at the top: the plan must bend
  const std::vector<std::pair<Cell, Cell>> wall = {{Cell{6, 0, 0}, Cell{6, 7, dims.depth - 1}}};
  const Cell start{1, 1, 0};
  const Cell goal{12, 2, dims.depth - 1};
  for (const bool waypoints : {false, true}) {
    SCOPED_TRACE(waypoints ? "waypoints" : "cells");
    NodeConfig cfg;
    cfg.publish_waypoints = waypoints;
    Rig<P> r(dims, cfg, typename P::CostParams{}, wall);
    r.goal(goal);
    r.position(start, 1, 0, 0);  // moving in +x
    r.settle(3000);
    ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
    std::vector<Plan> plans = plans_sent(r.bus);
    ASSERT_EQ(plans.size(), 1U);
    const Plan& plan = plans[0];
    ASSERT_TRUE(plan.complete());
    std::vector<Cell> cells;
    for (std::uint32_t k = 0; k < r.node->published_size(); ++k)
      cells.push_back(r.node->published_cell(k));
    EXPECT_TRUE(valid_path(r.planner, cells, start, goal));
    ASSERT_EQ(plan.count, r.node->published_frames());
    for (std::uint32_t k = 0; k < plan.count; ++k)
      EXPECT_EQ(plan.cells[k], r.node->published_frame_cell(k)) << "frame " << k;
    if (!waypoints) {
      EXPECT_EQ(plan.cells, cells);
    } else {
      EXPECT_LT(plan.cells.size(), cells.size());  // the wall's corner, not every cell
      EXPECT_EQ(plan.cells.front(), start);
      EXPECT_EQ(plan.cells.back(), goal);
      std::size_t k = 0;
      for (const Cell& q : plan.cells) {
        while (k < cells.size() && cells[k] != q) ++k;
        EXPECT_LT(k, cells.size()) << "waypoint not on the cell path";
      }
      for (std::size_t i = 1; i < plan.cells.size(); ++i)
        EXPECT_TRUE(shipped_test::segment_free(r.planner, plan.cells[i - 1], plan.cells[i]))
            << "segment " << i;
    }
    // a uniform current: applied and replanned only with a current field
    const std::uint32_t applied = r.node->stats().events_applied;
    CurrentMeasurementMsg cm;
    cm.scope = CurrentScope::kUniform;
    cm.u_m_s = 0.4F;
    r.inject(cm, MessageKind::kCurrentMeasurement);
    r.settle(3000);
    if constexpr (shipped_test::kHasCurrentField<P>) {
      EXPECT_EQ(r.node->stats().unsupported, 0U);
      EXPECT_EQ(r.node->stats().events_applied, applied + 1U);
      EXPECT_NEAR(r.planner.cost().current().at(0U).x(), 0.4, 0.01);
      EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
    } else {
      EXPECT_EQ(r.node->stats().unsupported, 1U);
      EXPECT_EQ(r.node->stats().events_applied, applied);
    }
    // a heading the dimension cannot have (dz in 2D) is refused, the plan kept
    const std::uint32_t bad = r.node->stats().frames_malformed;
    const std::uint16_t id = r.node->plan_id();
    r.position(start, 0, 0, 1);
    r.settle(3000);
    EXPECT_EQ(r.node->stats().frames_malformed, bad + (kDim == 2 ? 1U : 0U));
    if (kDim == 2) {
      EXPECT_EQ(r.node->plan_id(), id);
    }
    EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  }
}

// The start-up calls (goal and position before any CAN traffic) of every
// shipped planner: a heading index out of range is refused, no heading and
// each valid heading plan from the cell; and, with a per-cell current
// field, a per-cell CurrentMeasurement changes that cell's current only.
TYPED_TEST(PlannerNodeShipped, StartUpCallsHeadingsAndPerCellCurrents) {
  using P = TypeParam;
  constexpr int kDim = PlannerNode<P>::kDim;
  const Dims dims{8, 6, kDim == 3 ? 2 : 1};
  typename P::CostParams cp{};
  if constexpr (shipped_test::kHasCurrentField<P>) {
    cp.per_cell_current = true;
    cp.model = CurrentModel::kEnergy;
  }
  Rig<P> r(dims, NodeConfig{}, cp);
  const Cell goal{6, 4, dims.depth - 1};
  ASSERT_EQ(r.node->set_goal(goal), Status::kOk);
  EXPECT_EQ(r.node->set_position(Cell{1, 1, 0}, -1), Status::kInvalidArgument);
  EXPECT_EQ(r.node->set_position(Cell{1, 1, 0}, P::kNoHeading + 1), Status::kInvalidArgument);
  std::set<int> headings = {0, P::kNoHeading / 2, P::kNoHeading};  // lattice: a few of them
  for (const int h : headings) {
    ASSERT_EQ(r.node->set_position(Cell{1, 1, 0}, h), Status::kOk) << "heading " << h;
    r.node->start();
    r.settle(3000);
    ASSERT_EQ(r.node->state(), PlannerState::kPathValid) << "heading " << h;
    EXPECT_EQ(r.planner.path_cell(0), (Cell{1, 1, 0}));
    EXPECT_EQ(r.planner.path_cell(r.planner.path_size() - 1U), goal);
  }
  CurrentMeasurementMsg cm;
  cm.scope = CurrentScope::kCell;
  cm.cell = {3, 2, 0};
  cm.u_m_s = -0.3F;
  r.inject(cm, MessageKind::kCurrentMeasurement);
  r.settle(3000);
  if constexpr (shipped_test::kHasCurrentField<P>) {
    const auto& field = r.planner.cost().current();
    EXPECT_NEAR(field.at(r.planner.grid().index(Cell{3, 2, 0})).x(), -0.3, 0.01);
    EXPECT_EQ(field.at(r.planner.grid().index(Cell{4, 2, 0})).x(), 0.0);
    EXPECT_EQ(r.node->stats().unsupported, 0U);
    // the same value again is within the dead-band: ignored
    r.clock.advance_ms(2000);
    r.position(Cell{1, 1, 0});  // fresh again (stale after 2 s)
    r.inject(cm, MessageKind::kCurrentMeasurement);
    r.settle(3000);
    EXPECT_EQ(r.node->stats().currents_ignored, 1U);
  } else {
    EXPECT_EQ(r.node->stats().unsupported, 1U);
  }
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
}

// Start-up calls outside the grid on any axis are refused and change
// nothing; the same goal again is no new plan; a uniform current waits out
// the rate limit in its slot (the newest value wins); a clock that jumps
// back is counted and the heartbeat goes on.
TEST(PlannerNode, StartUpBoundsSameGoalCurrentRateLimitAndClockBack) {
  CostParams cp;
  cp.model = CurrentModel::kEnergy;
  Rig<Planner3> r(Dims{8, 6, 3}, NodeConfig{}, cp);
  for (const Cell& c : {Cell{-1, 0, 0}, Cell{0, -1, 0}, Cell{0, 0, -1}, Cell{8, 0, 0},
                        Cell{0, 6, 0}, Cell{0, 0, 3}}) {
    EXPECT_EQ(r.node->set_goal(c), Status::kOutOfRange);
    EXPECT_EQ(r.node->set_position(c), Status::kOutOfRange);
  }
  r.tick(3);
  EXPECT_EQ(r.node->state(), PlannerState::kIdle);
  EXPECT_EQ(r.node->stats().plans_published, 0U);
  ASSERT_EQ(r.node->set_goal(Cell{6, 4, 2}), Status::kOk);
  ASSERT_EQ(r.node->set_position(Cell{1, 1, 0}), Status::kOk);
  r.node->start();
  r.settle(3000);
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.node->stats().plans_published, 1U);
  r.goal(Cell{6, 4, 2});  // the goal in force
  r.settle(3000);
  EXPECT_EQ(r.node->stats().plans_published, 1U);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);

  CurrentMeasurementMsg cm;
  cm.scope = CurrentScope::kUniform;
  cm.u_m_s = 0.2F;
  r.inject(cm, MessageKind::kCurrentMeasurement);
  r.tick();
  EXPECT_NEAR(r.planner.cost().current().at(0U).x(), 0.2, 0.01);
  cm.u_m_s = 0.5F;  // within the 1 s rate limit: waits
  r.inject(cm, MessageKind::kCurrentMeasurement);
  r.tick(5);
  EXPECT_NEAR(r.planner.cost().current().at(0U).x(), 0.2, 0.01);
  r.clock.advance_ms(1000);
  r.position(Cell{1, 1, 0});
  r.tick();
  EXPECT_NEAR(r.planner.cost().current().at(0U).x(), 0.5, 0.01);

  r.settle(3000);
  r.bus.clear_tx();
  r.clock.set_ns(r.clock.now_ns() - 3000000000ULL);  // 3 s back
  r.position(Cell{1, 1, 0});
  r.tick(150);  // 1.5 s
  EXPECT_EQ(r.node->stats().clock_jumps_back, 1U);
  EXPECT_GE(sent<HeartbeatMsg>(r.bus, MessageKind::kHeartbeat).size(), 1U);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
}

// Waypoint mode: while the vehicle stays on a published segment the plan
// stands (no new PlanId) even when it is not on the cell path; off the
// segments, or with a published segment blocked, a new plan goes out.
TEST(PlannerNodeWaypoints, VehicleOnASegmentKeepsThePlanOffItOrBlockedReplans) {
  NodeConfig cfg;
  cfg.publish_waypoints = true;
  Rig<Planner2> r(Dims{20, 12, 1}, cfg);
  const Cell goal{16, 8, 0};
  r.goal(goal);
  r.position(Cell{0, 0, 0});
  r.settle(3000);
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  std::vector<Plan> plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  // open water: one segment, (0,0) -> (16,8); its cell centres (2k, k)
  ASSERT_EQ(plans[0].cells, (std::vector<Cell>{{0, 0, 0}, goal}));
  std::vector<Cell> published;
  for (std::uint32_t k = 0; k < r.node->published_size(); ++k)
    published.push_back(r.node->published_cell(k));
  std::vector<Cell> on_segment;  // first those not on the cell path
  for (int pass = 0; pass < 2; ++pass) {
    for (std::int32_t k = 1; k < 8; ++k) {
      const Cell c{2 * k, k, 0};
      const bool on_path = std::find(published.begin(), published.end(), c) != published.end();
      if (on_path == (pass == 1)) on_segment.push_back(c);
    }
  }
  const std::uint16_t id = r.node->plan_id();
  const std::uint32_t before = r.node->stats().plans_published;
  for (const Cell& v : on_segment) {
    r.position(v);
    r.settle(3000);
    ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
    EXPECT_EQ(r.planner.path_cell(0), v);
    EXPECT_EQ(r.node->plan_id(), id) << "new plan at (" << v.x << "," << v.y << ")";
    EXPECT_EQ(r.node->stats().plans_published, before);
  }
  // off the segment: a new plan from there
  r.bus.clear_tx();
  r.position(Cell{8, 1, 0});
  r.settle(3000);
  plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_NE(plans[0].id, id);
  EXPECT_EQ(plans[0].cells.front(), (Cell{8, 1, 0}));
  EXPECT_EQ(plans[0].cells.back(), goal);
  // back on a segment of the new plan, then a wall across its last segment
  ASSERT_TRUE(plans[0].complete());
  const Cell a = plans[0].cells[plans[0].cells.size() - 2];
  const Cell block{(a.x + goal.x) / 2, (a.y + goal.y) / 2, 0};
  ASSERT_NE(block, a);
  ASSERT_NE(block, goal);
  const std::uint16_t id2 = plans[0].id;
  r.bus.clear_tx();
  r.obstacle(Cell{block.x, block.y - 1, 0}, Cell{block.x, block.y + 1, 0});
  r.settle(3000);
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_NE(plans[0].id, id2);
  ASSERT_TRUE(plans[0].complete());
  for (std::size_t i = 1; i < plans[0].cells.size(); ++i)
    EXPECT_TRUE(shipped_test::segment_free(r.planner, plans[0].cells[i - 1], plans[0].cells[i]))
        << "segment " << i;
}

// More waypoints than the node holds: the plan goes out as cells, counted.
TEST(PlannerNodeWaypoints, TooManyWaypointsAreSentAsCells) {
  NodeConfig cfg;
  cfg.publish_waypoints = true;
  // a comb of walls: the path zig-zags, needing more than 3 waypoints
  std::vector<std::pair<Cell, Cell>> walls;
  for (std::int32_t x = 2; x < 18; x += 4) {
    walls.push_back({Cell{x, 0, 0}, Cell{x, 8, 0}});
    walls.push_back({Cell{x + 2, 2, 0}, Cell{x + 2, 10, 0}});
  }
  Rig<Planner2, 64, 4096, 3> r(Dims{20, 11, 1}, cfg, CostParams{}, walls);
  Rig<Planner2> ref(Dims{20, 11, 1}, cfg, CostParams{}, walls);
  r.goal(Cell{19, 0, 0});
  r.position(Cell{0, 0, 0});
  r.settle(3000);
  ref.goal(Cell{19, 0, 0});
  ref.position(Cell{0, 0, 0});
  ref.settle(3000);
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  ASSERT_EQ(ref.node->state(), PlannerState::kPathValid);
  const std::vector<Plan> wide = plans_sent(ref.bus);
  ASSERT_EQ(wide.size(), 1U);
  ASSERT_GT(wide[0].count, 3U) << "the map needs more waypoints than the small node holds";
  EXPECT_EQ(r.node->stats().waypoint_overflows, 1U);
  const std::vector<Plan> plans = plans_sent(r.bus);
  ASSERT_EQ(plans.size(), 1U);
  ASSERT_TRUE(plans[0].complete());
  EXPECT_EQ(plans[0].count, r.node->published_size());
  std::vector<Cell> cells;
  for (std::uint32_t k = 0; k < r.node->published_size(); ++k)
    cells.push_back(r.node->published_cell(k));
  EXPECT_EQ(plans[0].cells, cells);
  EXPECT_TRUE(valid_path(r.planner, cells, Cell{0, 0, 0}, Cell{19, 0, 0}));
}

// The heartbeat state names of the log and the diagnostics tools, and a
// value outside the enum (a corrupted state byte) named as such.
TEST(PlannerNode, StateNamesCoverEveryStateAndAnUnknownValue) {
  EXPECT_STREQ(planner_state_name(PlannerState::kIdle), "idle");
  EXPECT_STREQ(planner_state_name(PlannerState::kPlanning), "planning");
  EXPECT_STREQ(planner_state_name(PlannerState::kPathValid), "path_valid");
  EXPECT_STREQ(planner_state_name(PlannerState::kNoPath), "no_path");
  EXPECT_STREQ(planner_state_name(PlannerState::kCapacityExceeded), "capacity_exceeded");
  EXPECT_STREQ(planner_state_name(PlannerState::kStartBlocked), "start_blocked");
  EXPECT_STREQ(planner_state_name(PlannerState::kGoalBlocked), "goal_blocked");
  EXPECT_STREQ(planner_state_name(PlannerState::kInputStale), "input_stale");
  EXPECT_STREQ(planner_state_name(static_cast<PlannerState>(200)), "unknown");
}

}  // namespace
}  // namespace auvplan::node
