// Fault injection into PlannerNode through FakeCanBus / FakeClock: each
// fault is held for a while and then cleared, and each test checks what a
// receiver on the bus sees (heartbeat state, diagnostics counters, plans
// without waypoint gaps), the node's counters, that no allocation happened
// during the fault and the recovery, and that the node recovers.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/grid_planner.h>

#include "node_rig.h"
#include "support/counting_alloc.h"

namespace auvplan_test {
namespace {

using Planner = auvplan::GridPlanner<3>;
using Rig = NodeRig<Planner>;
constexpr Dims kDims{16, 16, 4};
constexpr Cell kStart{1, 1, 1};
constexpr Cell kGoal{14, 14, 2};

RefMap ref_map(const Planner& p) {
  const Dims& d = p.grid().dims();
  RefMap m(3, d.width, d.height, d.depth, false);
  for (int z = 0; z < d.depth; ++z)
    for (int y = 0; y < d.height; ++y)
      for (int x = 0; x < d.width; ++x)
        if (p.grid().at(Cell{x, y, z}) == auvplan::Occupancy::kBlocked)
          m.set_blocked(RefCell{x, y, z}, true);
  return m;
}

// A rig with a published, optimal plan from kStart to kGoal.
void plan_once(Rig& r) {
  ASSERT_EQ(r.init_status, Status::kOk);
  ASSERT_TRUE(r.goal(kGoal));
  ASSERT_TRUE(r.position(kStart));
  r.settle();
  r.tick(110);  // a heartbeat with the settled state
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  ASSERT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
  ASSERT_EQ(r.view.complete_plans, 1U);
  ASSERT_EQ(check_plan(r.view.last_plan, ref_map(r.planner), kStart, kGoal), "");
}

// Keeps the position fresh (a real vehicle reports it at a few Hz).
void tick_with_position(Rig& r, int ticks, Cell at = kStart) {
  for (int i = 0; i < ticks; ++i) {
    if (i % 20 == 0) (void)r.position(at);
    r.tick();
  }
}

TEST(NodeFaults, BusOffAndErrorFramesPauseSendingThenRepublish) {
  Rig r(kDims);
  plan_once(r);
  const std::uint32_t sent_before = r.node->stats().tx_frames;
  const std::size_t hb_before = r.view.heartbeats.size();
  AllocationCounter alloc;
  r.bus->bus_state().bus_off = true;
  r.bus->bus_state().error_passive = true;
  for (int i = 0; i < 50; ++i) {
    auvplan::hal::CanFrame err;
    err.id = 0x20000004U;  // controller problem, as SocketCAN reports it
    err.flags = auvplan::hal::CanFrame::kError;
    err.len = 8;
    ASSERT_TRUE(r.bus->inject(err));
  }
  tick_with_position(r, 300);  // 3 s off the bus
  EXPECT_EQ(r.node->stats().tx_frames, sent_before) << "sent while bus-off";
  EXPECT_EQ(r.view.heartbeats.size(), hb_before);
  EXPECT_GT(r.node->stats().tx_deferred, 0U);
  EXPECT_EQ(r.node->stats().bus_off_events, 1U);
  EXPECT_EQ(r.node->stats().error_passive_events, 1U);
  EXPECT_EQ(r.node->stats().error_frames, 50U);
  EXPECT_EQ(r.node->stats().frames_malformed, 0U) << "error frames are not malformed data";
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid) << "the plan is still good";

  r.bus->bus_state().bus_off = false;
  r.bus->bus_state().error_passive = false;
  tick_with_position(r, 150);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_GT(r.view.heartbeats.size(), hb_before);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
  EXPECT_EQ(r.view.complete_plans, 2U) << "the plan is sent again after recovery";
  EXPECT_EQ(r.view.last_plan_id, r.node->plan_id());
  EXPECT_EQ(r.view.gaps, 0U);
  EXPECT_EQ(check_plan(r.view.last_plan, ref_map(r.planner), kStart, kGoal), "");
}

TEST(NodeFaults, RxOverflowIsCountedAndReported) {
  Rig r(kDims);
  plan_once(r);
  AllocationCounter alloc;
  r.bus->bus_state().rx_overflows += 500;
  tick_with_position(r, 120);
  r.bus->bus_state().rx_overflows += 7;
  tick_with_position(r, 120);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(r.node->stats().rx_overruns, 507U);
  ASSERT_FALSE(r.view.diag_drops.empty());
  EXPECT_EQ(r.view.diag_drops.back().rx_overruns, 507U);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
}

TEST(NodeFaults, TxQueueFullDefersWithoutGapsOrBacklog) {
  Rig r(kDims);
  plan_once(r);
  AllocationCounter alloc;
  r.bus->tx_room = 0;                            // ENOBUFS from the kernel
  ASSERT_TRUE(r.command(CommandType::kReplan));  // a new plan to publish
  tick_with_position(r, 500);                    // 5 s: five heartbeats due
  EXPECT_GT(r.node->stats().tx_deferred, 0U);
  const std::uint32_t sent_during = r.node->stats().tx_frames;
  r.bus->tx_room = 3;  // the queue drains slowly, then fully
  tick_with_position(r, 30);
  r.bus->tx_room = -1;
  tick_with_position(r, 200);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_GT(r.node->stats().tx_frames, sent_during);
  EXPECT_EQ(r.view.gaps, 0U);
  EXPECT_EQ(r.view.complete_plans, 2U);
  EXPECT_EQ(r.view.last_plan_id, r.node->plan_id());
  // status frames are a snapshot, not a backlog: not five stale heartbeats
  EXPECT_LE(r.view.heartbeats.size(), 2U + 1U + 3U);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
  EXPECT_EQ(check_plan(r.view.last_plan, ref_map(r.planner), kStart, kGoal), "");
}

TEST(NodeFaults, TxErrorsAreRetried) {
  Rig r(kDims);
  plan_once(r);
  AllocationCounter alloc;
  r.bus->fail_sends = 40;
  ASSERT_TRUE(r.command(CommandType::kReplan));
  tick_with_position(r, 300);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_GE(r.node->stats().tx_errors, 40U);
  EXPECT_EQ(r.view.gaps, 0U);
  EXPECT_EQ(r.view.complete_plans, 2U);
}

TEST(NodeFaults, FloodFarBeyondTheBudget) {
  Rig r(kDims);
  plan_once(r);
  const NodeStats before = r.node->stats();
  const std::size_t hb_before = r.view.heartbeats.size();
  AllocationCounter alloc;
  // 4000 frames at once (125 ticks of budget): positions, obstacles far from
  // the path, garbage and foreign IDs
  for (int i = 0; i < 4000; ++i) {
    switch (i % 4) {
      case 0: ASSERT_TRUE(r.position(kStart)); break;
      case 1: ASSERT_TRUE(r.obstacle(Cell{14, 1, 0}, Cell{14, 2, 0}, (i / 4) % 2 == 0)); break;
      case 2: {
        auvplan::hal::CanFrame f;
        f.id = message_id(MessageKind::kGoal);
        f.flags = auvplan::hal::CanFrame::kExtended;
        f.len = 3;  // wrong DLC
        ASSERT_TRUE(r.bus->inject(f));
        break;
      }
      default: {
        auvplan::hal::CanFrame f;
        f.id = 0x0CF00400U;  // a J1939 engine frame from someone else
        f.flags = auvplan::hal::CanFrame::kExtended;
        f.len = 8;
        ASSERT_TRUE(r.bus->inject(f));
        break;
      }
    }
  }
  std::uint32_t max_read = 0;
  for (int t = 0; t < 200; ++t) {
    const std::uint32_t calls = r.bus->receive_calls;
    r.tick();
    max_read = std::max(max_read, r.bus->receive_calls - calls);
  }
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(max_read, r.node->config().max_rx_frames_per_tick);
  EXPECT_EQ(r.bus->rx_pending(), 0U);
  const NodeStats& s = r.node->stats();
  EXPECT_EQ(s.frames_received - before.frames_received, 4000U);
  EXPECT_EQ(s.frames_malformed - before.frames_malformed, 1000U);
  EXPECT_EQ(s.unknown_ids - before.unknown_ids, 1000U);
  EXPECT_GE(s.rx_budget_hits - before.rx_budget_hits, 124U);
  // heartbeats kept coming during the flood (2 s of ticks)
  EXPECT_GE(r.view.heartbeats.size() - hb_before, 1U);
  r.settle();
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.view.gaps, 0U);
}

TEST(NodeFaults, DroppedDuplicatedAndReorderedFrames) {
  Rig r(kDims);
  plan_once(r);
  const std::uint32_t jumps = r.node->stats().counter_jumps;
  // the vehicle moves along the plan; frames get lost, doubled and swapped
  const std::vector<Cell> plan = r.view.last_plan;
  ASSERT_GE(plan.size(), 6U);
  AllocationCounter alloc;
  int c = 5;
  ASSERT_TRUE(r.position(plan[1], c));      // 5
  ASSERT_TRUE(r.position(plan[1], c));      // 5 again: duplicated
  ASSERT_TRUE(r.position(plan[3], c + 2));  // 7: 6 was dropped
  ASSERT_TRUE(r.position(plan[5], c + 4));  // 9, then the late 8
  ASSERT_TRUE(r.position(plan[4], c + 3));  // reordered: older position last
  r.settle();
  r.tick(110);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  // the repeat, the skip, the jump forward past 8 and back to 8
  EXPECT_GE(r.node->stats().counter_jumps - jumps, 3U);
  // every message is absolute state, applied in bus order: the last one wins
  EXPECT_EQ(r.planner.path_cell(0), plan[4]);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
  RefMap map = ref_map(r.planner);
  std::vector<Cell> now;
  for (std::uint32_t k = 0; k < r.planner.path_size(); ++k) now.push_back(r.planner.path_cell(k));
  EXPECT_EQ(check_plan(now, map, plan[4], kGoal), "");
}

TEST(NodeFaults, StalePositionThenFresh) {
  Rig r(kDims);
  plan_once(r);
  AllocationCounter alloc;
  r.tick(250);  // 2.5 s without a position
  EXPECT_EQ(r.node->state(), PlannerState::kInputStale);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kInputStale);
  tick_with_position(r, 120);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
}

TEST(NodeFaults, ClockJumpsForward) {
  Rig r(kDims);
  plan_once(r);
  const std::size_t hb = r.view.heartbeats.size();
  AllocationCounter alloc;
  r.clock.advance_ms(3600U * 1000U);  // an hour in one step
  r.tick();
  EXPECT_EQ(r.node->state(), PlannerState::kInputStale);
  EXPECT_EQ(r.view.heartbeats.size(), hb + 1U) << "one heartbeat, not an hour's backlog";
  EXPECT_GE(r.view.heartbeats.back().uptime_s, 3600U);
  tick_with_position(r, 120);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(r.view.heartbeats.size(), hb + 2U);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
}

// hal::Clock promises a monotonic clock; a port that breaks the promise (a
// wall clock, a wrapped timer) must not stop the heartbeat or wedge state.
TEST(NodeFaults, ClockJumpsBackward) {
  Rig r(kDims);
  plan_once(r);
  r.clock.advance_ms(10000);
  tick_with_position(r, 10);
  const std::size_t hb = r.view.heartbeats.size();
  AllocationCounter alloc;
  r.clock.set_ns(r.clock.now_ns() - 5000000000ULL);  // 5 s back
  tick_with_position(r, 250);                        // 2.5 s of ticks
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(r.node->stats().clock_jumps_back, 1U);
  EXPECT_GE(r.view.heartbeats.size(), hb + 2U) << "heartbeats stopped after the jump";
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
}

TEST(NodeFaults, EventQueueFullDropsAndRecovers) {
  NodeConfig cfg;
  cfg.max_rx_frames_per_tick = 256;  // more than the queue
  cfg.max_expansions_per_tick = 1;   // boxes take a tick per changed cell
  Rig r(kDims, cfg);
  plan_once(r);
  AllocationCounter alloc;
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(r.obstacle(Cell{0, 15, 0}, Cell{3, 15, 3}, i % 2 == 0));
  r.tick();
  EXPECT_EQ(r.node->stats().queue_overruns, 200U - 64U);
  // the same box again and again: the overflow merges into one clear and one
  // appear box, exactly, nothing dropped
  EXPECT_EQ(r.node->stats().obstacles_coalesced, 200U - 64U);
  EXPECT_EQ(r.node->stats().obstacles_dropped, 0U);
  EXPECT_EQ(r.node->queued_events(), 63U + 2U) << "64 queued, the first one being applied";
  EXPECT_TRUE(r.node->box_in_progress());
  for (int i = 0; i < 20000 && (r.node->queued_events() != 0U || r.node->box_in_progress()); ++i)
    tick_with_position(r, 1);
  // one expansion-equivalent per tick: the planner's repair takes a while
  for (int i = 0; i < 200000 && r.node->state() != PlannerState::kPathValid; ++i)
    tick_with_position(r, 1);
  tick_with_position(r, 200);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(r.node->queued_events(), 0U);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
  ASSERT_FALSE(r.view.diag_drops.empty());
  EXPECT_EQ(r.view.diag_drops.back().frames_dropped, r.node->stats().frames_dropped);
}

// The planner's own queue overflows: capacity_exceeded on the heartbeat, the
// previous plan kept (same id, nothing new published); clearing the cause
// and a replan recover.
TEST(NodeFaults, PlannerQueueFullKeepsThePreviousPlan) {
  using Small = NodeRig<Planner>;
  // a corridor: y = 0 row free, everything else blocked -> tiny frontier
  NodeConfig cfg;
  cfg.max_expansions_per_tick = 1U << 20U;  // the whole box in one tick
  Small r(Dims{40, 40, 1}, cfg, 24);
  ASSERT_EQ(r.init_status, Status::kOk);
  ASSERT_TRUE(r.obstacle(Cell{0, 1, 0}, Cell{39, 39, 0}));
  ASSERT_TRUE(r.goal(Cell{0, 0, 0}));
  ASSERT_TRUE(r.position(Cell{30, 0, 0}));
  r.settle(5000);
  r.tick(110);
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  ASSERT_EQ(r.view.complete_plans, 1U);
  const std::uint16_t id = r.node->plan_id();
  const std::vector<Cell> plan = r.view.last_plan;

  AllocationCounter alloc;
  ASSERT_TRUE(r.obstacle(Cell{0, 1, 0}, Cell{39, 39, 0}, false));  // open sea: wide frontier
  for (int i = 0; i < 3000 && r.node->state() != PlannerState::kCapacityExceeded; ++i) {
    if (i % 20 == 0) (void)r.position(Cell{30, 0, 0});
    r.tick();
  }
  r.tick(110);
  EXPECT_EQ(r.node->state(), PlannerState::kCapacityExceeded);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kCapacityExceeded);
  EXPECT_EQ(r.view.heartbeats.back().plan_id, id) << "the previous plan id is kept";
  EXPECT_EQ(r.node->plan_id(), id);
  EXPECT_EQ(r.view.complete_plans, 1U);
  EXPECT_EQ(r.view.last_plan, plan);
  EXPECT_GT(r.planner.stats().search.overflows, 0U);

  // the cause clears (the corridor is back) and the operator asks for a replan
  ASSERT_TRUE(r.obstacle(Cell{0, 1, 0}, Cell{39, 39, 0}));
  ASSERT_TRUE(r.command(CommandType::kReplan));
  for (int i = 0; i < 3000; ++i) {
    if (i % 20 == 0) (void)r.position(Cell{30, 0, 0});
    r.tick();
  }
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
  EXPECT_EQ(r.view.complete_plans, 2U);
  EXPECT_EQ(check_plan(r.view.last_plan, ref_map(r.planner), Cell{30, 0, 0}, Cell{0, 0, 0}), "");
}

TEST(NodeFaults, ObstacleOnTheVehicleCellIsStartBlockedUntilCleared) {
  Rig r(kDims);
  plan_once(r);
  AllocationCounter alloc;
  ASSERT_TRUE(r.obstacle(kStart, kStart));
  tick_with_position(r, 120);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kStartBlocked);
  ASSERT_TRUE(r.obstacle(kGoal, kGoal));
  ASSERT_TRUE(r.obstacle(kStart, kStart, false));
  tick_with_position(r, 120);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kGoalBlocked);
  ASSERT_TRUE(r.command(CommandType::kClear));
  tick_with_position(r, 200);
  EXPECT_EQ(alloc.count(), 0U);
  EXPECT_EQ(alloc.deallocations(), 0U);
  EXPECT_EQ(r.last_heartbeat_state(), PlannerState::kPathValid);
}

}  // namespace
}  // namespace auvplan_test
