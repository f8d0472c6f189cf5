// Soak test: PlannerNode on FakeCanBus / FakeClock for many ticks (default
// one million) with random valid traffic (the vehicle following its plan,
// obstacle boxes appearing and clearing, new goals, commands, currents) and
// faults (bus-off, full TX queue, TX errors, floods beyond the per-tick
// budget, kernel drops, error frames, malformed and foreign frames, clock
// jumps both ways). Every 1000 ticks, when the node reports path_valid with
// nothing pending, the planner's grid must equal an independent model of
// what was sent, and its path must be a valid path from the vehicle to the
// goal with the reference Dijkstra's optimal cost. No allocation after
// start-up (counting operator new), no waypoint gap on the bus.
//   test_soak [--ticks N] [--seed S]      exit 0 pass, 1 fail
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <auvplan/core/grid_planner.h>

#include "../core/test_rng.h"
#include "node_rig.h"
#include "support/counting_alloc.h"

namespace auvplan_test {
namespace {

using Planner = auvplan::GridPlanner<3>;
constexpr Dims kDims{12, 12, 3};

class Soak {
 public:
  explicit Soak(std::uint64_t seed) : rng_(seed), rig_(kDims), model_(3, 12, 12, 3, false) {
    static_mask_.assign(12U * 12U * 3U, 0);
    // a static map: two pillars (CAN can never free these)
    for (const Cell c :
         {Cell{5, 3, 0}, Cell{5, 4, 0}, Cell{5, 5, 0}, Cell{8, 8, 1}, Cell{8, 9, 1}}) {
      (void)rig_.planner.set_blocked(c, true);
      model_.set_blocked(ref(c), true);
      static_mask_[model_.index(ref(c))] = 1;
    }
    // the static mask is taken at node init: rebuild the node on this map
    rig_.node = std::make_unique<NodeRig<Planner>::Node>(*rig_.bus, rig_.clock, rig_.log,
                                                         rig_.planner, NodeConfig{});
    Arena na(rig_.node_mem.data(), rig_.node_mem.size());
    ok_ = rig_.node->init(na) == Status::kOk;
    vehicle_ = Cell{0, 0, 0};
    goal_ = Cell{11, 11, 2};
  }

  bool run(std::uint64_t ticks) {
    if (!ok_) return fail("init");
    (void)rig_.goal(goal_);
    (void)rig_.position(vehicle_);
    {
      AllocationCounter alloc;
      for (std::uint64_t t = 1; t <= ticks && failures_ == 0; ++t) {
        traffic(t);
        rig_.node->tick();
        rig_.clock.advance_ms(10);
        rig_.drain();
        if (t % 1000U == 0U) check(t);
      }
      allocations_ = alloc.count();
    }
    if (allocations_ != 0U) fail("allocations after start-up: " + std::to_string(allocations_));
    if (rig_.view.gaps != 0U) fail("waypoint gaps on the bus: " + std::to_string(rig_.view.gaps));
    if (rig_.view.undecodable != 0U) {
      fail("undecodable frames sent, first ID " +
           std::to_string(rig_.view.first_undecodable_id & 0x7FFFFFFFU));
    }
    return failures_ == 0;
  }

  void report(std::uint64_t ticks) const {
    const NodeStats& s = rig_.node->stats();
    std::printf(
        "soak: %llu ticks, %llu checks (%llu path_valid and settled, each vs reference Dijkstra), "
        "%u failures\n"
        "soak: frames received %u (malformed %u, dropped %u, queue overruns %u, counter jumps %u), "
        "events applied %u\n"
        "soak: faults injected %llu (bus-off %u, tx-full %llu, tx-error %llu, floods %llu, "
        "kernel drops %u, error frames %u, clock jumps %llu fwd / %u back)\n"
        "soak: plans published %u, completed %u, preempted %u; goals %llu; vehicle moves %llu; "
        "allocations %llu\n",
        static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(checks_),
        static_cast<unsigned long long>(valid_checks_), failures_, s.frames_received,
        s.frames_malformed, s.frames_dropped, s.queue_overruns, s.counter_jumps, s.events_applied,
        static_cast<unsigned long long>(faults_), s.bus_off_events,
        static_cast<unsigned long long>(tx_full_), static_cast<unsigned long long>(tx_err_),
        static_cast<unsigned long long>(floods_), s.rx_overruns, s.error_frames,
        static_cast<unsigned long long>(jumps_fwd_), s.clock_jumps_back, s.plans_published,
        s.plans_completed, s.plans_preempted, static_cast<unsigned long long>(goals_),
        static_cast<unsigned long long>(moves_), static_cast<unsigned long long>(allocations_));
  }

 private:
  static RefCell ref(const Cell& c) { return RefCell{c.x, c.y, c.z}; }
  Cell random_cell() {
    const int x = rng_.range(0, kDims.width - 1);
    const int y = rng_.range(0, kDims.height - 1);
    const int z = rng_.range(0, kDims.depth - 1);
    return Cell{x, y, z};
  }
  bool fail(const std::string& what) {
    ++failures_;
    std::fprintf(stderr, "soak FAILED: %s\n", what.c_str());
    return false;
  }

  void traffic(std::uint64_t t) {
    // the vehicle follows its plan: one move every 10 ticks, reported at 10 Hz
    if (t % 10U == 0U) {
      if (rig_.node->state() == PlannerState::kPathValid && rig_.planner.path_size() > 1U &&
          rig_.planner.path_cell(0) == vehicle_) {
        const Cell next = rig_.planner.path_cell(1);
        if (model_.free(ref(next))) {
          vehicle_ = next;
          ++moves_;
        }
      }
      (void)rig_.position(vehicle_);
      if (vehicle_ == goal_ || rng_.chance(0.002)) new_goal();
    }
    if (rng_.chance(0.12)) obstacle();
    if (rng_.chance(0.01))
      (void)rig_.inject(CurrentMeasurementMsg{}, MessageKind::kCurrentMeasurement);
    if (rng_.chance(0.002)) (void)rig_.command(CommandType::kReplan);
    if (rng_.chance(0.0005)) clear_all();
    if (rng_.chance(0.01)) garbage();
    if (t % 20000U == 10000U) fault();
    if (fault_end_ == t) end_fault();
  }

  void new_goal() {
    for (int i = 0; i < 100; ++i) {
      const Cell g = random_cell();
      if (model_.free(ref(g)) && !(g == vehicle_)) {
        goal_ = g;
        (void)rig_.goal(goal_);
        ++goals_;
        return;
      }
    }
  }

  void obstacle() {
    const Cell lo = random_cell();
    const Cell hi{std::min(lo.x + rng_.range(0, 1), kDims.width - 1),
                  std::min(lo.y + rng_.range(0, 1), kDims.height - 1),
                  std::min(lo.z + rng_.range(0, 1), kDims.depth - 1)};
    const bool appear = rng_.chance(0.5);
    auto covers = [&](const Cell& c) {
      return c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y && c.z >= lo.z && c.z <= hi.z;
    };
    if (appear && (covers(vehicle_) || covers(goal_)) && !rng_.chance(0.05)) return;
    (void)rig_.obstacle(lo, hi, appear);
    for (int z = lo.z; z <= hi.z; ++z)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
          const RefCell c{x, y, z};
          if (appear || static_mask_[model_.index(c)] == 0) model_.set_blocked(c, appear);
        }
  }

  void clear_all() {
    (void)rig_.command(CommandType::kClear);
    for (std::size_t i = 0; i < model_.cells(); ++i)
      if (static_mask_[i] == 0) model_.set_blocked(model_.cell(i), false);
  }

  void garbage() {
    auvplan::hal::CanFrame f;
    f.flags = auvplan::hal::CanFrame::kExtended;
    f.id = rng_.chance(0.5) ? message_id(MessageKind::kObstacleReport) : 0x0CF00400U;
    f.len = static_cast<std::uint8_t>(rng_.range(0, 8));
    for (std::uint8_t& b : f.data) b = static_cast<std::uint8_t>(rng_.range(0, 255));
    // an out-of-grid goal is decoded fine and must be refused as out of range
    if (rng_.chance(0.3)) {
      GoalMsg g{CanCell{500, 2, 1}, 0};
      (void)rig_.inject(g, MessageKind::kGoal);
      return;
    }
    (void)rig_.bus->inject(f);
  }

  void fault() {
    ++faults_;
    const int kind = rng_.range(0, 7);
    fault_end_ = 0;
    const std::uint64_t now_tick = rig_.node->stats().ticks;
    switch (kind) {
      case 0: rig_.bus->bus_state().bus_off = true; break;
      case 1:
        rig_.bus->tx_room = 0;
        ++tx_full_;
        break;
      case 2:
        rig_.bus->fail_sends = rng_.range(1, 100);
        ++tx_err_;
        break;
      case 3: {  // a flood: 2000 frames (60+ ticks of budget)
        ++floods_;
        for (int i = 0; i < 2000; ++i) (void)rig_.position(vehicle_);
        break;
      }
      case 4:
        rig_.bus->bus_state().rx_overflows += static_cast<std::uint32_t>(rng_.range(1, 1000));
        break;
      case 5: {
        for (int i = 0; i < 20; ++i) {
          auvplan::hal::CanFrame e;
          e.flags = auvplan::hal::CanFrame::kError;
          (void)rig_.bus->inject(e);
        }
        rig_.bus->bus_state().error_passive = true;
        break;
      }
      case 6:
        rig_.clock.advance_ms(static_cast<std::uint64_t>(rng_.range(100, 5000)));
        ++jumps_fwd_;
        break;
      default: rig_.clock.set_ns(rig_.clock.now_ns() - 3000000000ULL); break;
    }
    fault_end_ = now_tick + static_cast<std::uint64_t>(rng_.range(50, 600));
  }

  void end_fault() {
    rig_.bus->bus_state().bus_off = false;
    rig_.bus->bus_state().error_passive = false;
    rig_.bus->tx_room = -1;
    rig_.bus->fail_sends = 0;
  }

  void check(std::uint64_t t) {
    const AllocationPause pause;  // the reference and the messages allocate
    ++checks_;
    rig_.view.heartbeats.clear();  // keeps its capacity: no allocation
    rig_.view.diag_rx.clear();
    rig_.view.diag_drops.clear();
    if (rig_.node->state() != PlannerState::kPathValid || rig_.node->queued_events() != 0U ||
        rig_.node->box_in_progress() || rig_.bus->rx_pending() != 0U) {
      return;
    }
    // the node's map is exactly what was sent
    for (std::size_t i = 0; i < model_.cells(); ++i) {
      const RefCell c = model_.cell(i);
      const bool blocked =
          rig_.planner.grid().at(Cell{c.x, c.y, c.z}) == auvplan::Occupancy::kBlocked;
      if (blocked == model_.free(c)) {
        fail("tick " + std::to_string(t) + ": grid differs from the model at cell " +
             std::to_string(i));
        return;
      }
    }
    path_.clear();
    for (std::uint32_t k = 0; k < rig_.planner.path_size(); ++k)
      path_.push_back(rig_.planner.path_cell(k));
    const std::string e = check_plan(path_, model_, vehicle_, goal_);
    if (!e.empty()) {
      fail("tick " + std::to_string(t) + ": " + e);
      return;
    }
    ++valid_checks_;
  }

  Rng rng_;
  NodeRig<Planner> rig_;
  RefMap model_;
  std::vector<std::uint8_t> static_mask_;
  std::vector<Cell> path_ = std::vector<Cell>(12U * 12U * 3U + 1U);
  bool ok_ = false;
  Cell vehicle_{};
  Cell goal_{};
  std::uint64_t fault_end_ = 0;
  std::uint64_t checks_ = 0, valid_checks_ = 0, faults_ = 0, tx_full_ = 0, tx_err_ = 0, floods_ = 0,
                jumps_fwd_ = 0, goals_ = 0, moves_ = 0, allocations_ = 0;
  unsigned failures_ = 0;
};

}  // namespace
}  // namespace auvplan_test

int main(int argc, char** argv) {
  std::uint64_t ticks = 1000000;
  std::uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--ticks") == 0) ticks = std::strtoull(argv[i + 1], nullptr, 10);
    if (std::strcmp(argv[i], "--seed") == 0) seed = std::strtoull(argv[i + 1], nullptr, 10);
  }
  auto soak = std::make_unique<auvplan_test::Soak>(seed);
  const bool ok = soak->run(ticks);
  soak->report(ticks);
  std::printf("soak: %s (seed %llu)\n", ok ? "PASS" : "FAIL",
              static_cast<unsigned long long>(seed));
  return ok ? 0 : 1;
}
