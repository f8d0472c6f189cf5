// A PlannerNode on FakeCanBus / FakeClock for the reliability tests, with
// what a receiver on the bus sees (heartbeats, assembled plans) and a check
// of a plan against the reference Dijkstra (tests/core/reference_dijkstra.h).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/node/can_codec.h>
#include <auvplan/node/planner_node.h>

#include "../core/reference_dijkstra.h"
#include "../node/node_fakes.h"

namespace auvplan_test {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::Status;
using namespace auvplan::node;
using auvplan::node::testing::CountingLog;
using auvplan::node::testing::FakeCanBus;
using auvplan::node::testing::FakeClock;

/// What a receiver assembled from the TX stream.
struct BusView {
  std::vector<HeartbeatMsg> heartbeats;
  std::vector<DiagnosticsRxMsg> diag_rx;
  std::vector<DiagnosticsDropsMsg> diag_drops;
  std::uint16_t last_plan_id = 0;
  std::vector<Cell> last_plan;  ///< the last complete plan
  std::uint32_t complete_plans = 0;
  std::uint32_t gaps = 0;  ///< waypoint sequence errors (must stay 0)
  std::uint32_t undecodable = 0;
  std::uint32_t first_undecodable_id = 0;  ///< bit 31 set once there is one

  // Room reserved up front, so that feeding it never allocates while a test
  // counts the node's allocations.
  BusView() {
    heartbeats.reserve(kRoom);
    diag_rx.reserve(kRoom);
    diag_drops.reserve(kRoom);
    last_plan.reserve(kRoom);
    cells.reserve(kRoom);
  }
  static constexpr std::size_t kRoom = 1U << 16U;

  // in-progress plan
  bool have_header = false;
  std::uint16_t id = 0;
  std::uint16_t count = 0;
  std::vector<Cell> cells;

  void feed(const auvplan::hal::CanFrame& f) {
    MessageKind k = MessageKind::kCommand;
    if (!message_kind_from_id(f.id, k)) {
      ++undecodable;
      return;
    }
    switch (k) {
      case MessageKind::kHeartbeat: {
        HeartbeatMsg m;
        if (decode(f, m) == DecodeStatus::kOk)
          heartbeats.push_back(m);
        else
          ++undecodable;
        break;
      }
      case MessageKind::kDiagnosticsRx: {
        DiagnosticsRxMsg m;
        if (decode(f, m) == DecodeStatus::kOk)
          diag_rx.push_back(m);
        else
          ++undecodable;
        break;
      }
      case MessageKind::kDiagnosticsDrops: {
        DiagnosticsDropsMsg m;
        if (decode(f, m) == DecodeStatus::kOk)
          diag_drops.push_back(m);
        else
          ++undecodable;
        break;
      }
      case MessageKind::kDiagnosticsPlanner: {
        DiagnosticsPlannerMsg m;
        if (decode(f, m) != DecodeStatus::kOk) ++undecodable;
        break;
      }
      case MessageKind::kDiagnosticsTx: {
        DiagnosticsTxMsg m;
        if (decode(f, m) != DecodeStatus::kOk) ++undecodable;
        break;
      }
      case MessageKind::kPlanHeader: {
        PlanHeaderMsg m;
        if (decode(f, m) != DecodeStatus::kOk) {
          ++undecodable;
          break;
        }
        have_header = true;
        id = m.plan_id;
        count = m.waypoint_count;
        cells.clear();
        break;
      }
      case MessageKind::kWaypoint: {
        WaypointMsg m;
        if (decode(f, m) != DecodeStatus::kOk) {
          ++undecodable;
          break;
        }
        if (!have_header || m.plan_id_low != (id & 0xFFU) || m.sequence != cells.size()) {
          ++gaps;
          break;
        }
        cells.push_back(Cell{m.cell.x, m.cell.y, m.cell.z});
        if (cells.size() == count) {
          last_plan = cells;
          last_plan_id = id;
          ++complete_plans;
          have_header = false;
        }
        break;
      }
      default: ++undecodable; break;
    }
    if (undecodable != 0U && first_undecodable_id == 0U) first_undecodable_id = f.id | 0x80000000U;
  }
};

template <class Planner, std::size_t kQueue = 64>
struct NodeRig {
  using Node = PlannerNode<Planner, kQueue>;

  explicit NodeRig(Dims dims, NodeConfig cfg = NodeConfig{}, std::uint32_t planner_queue = 0) {
    auvplan::PlannerConfig pc;
    pc.dims = dims;
    pc.queue_capacity = planner_queue;
    mem.resize(Planner::bytes_required(pc));
    Arena arena(mem.data(), mem.size());
    init_status = planner.init(arena, pc);
    bus = std::make_unique<FakeCanBus>();
    node = std::make_unique<Node>(*bus, clock, log, planner, cfg);
    node_mem.resize(Node::bytes_required(planner));
    Arena na(node_mem.data(), node_mem.size());
    if (init_status == Status::kOk) init_status = node->init(na);
  }

  std::uint8_t next(MessageKind k) {
    return static_cast<std::uint8_t>(counters[static_cast<int>(k)]++ % 16U);
  }
  static CanCell can(const Cell& c) {
    return CanCell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                   static_cast<std::uint16_t>(c.z)};
  }
  template <class Msg>
  bool inject(Msg m, MessageKind k, int counter = -1) {
    m.counter = counter >= 0 ? static_cast<std::uint8_t>(counter) : next(k);
    auvplan::hal::CanFrame f;
    if (encode(m, f) != EncodeStatus::kOk) return false;
    return bus->inject(f);
  }
  bool goal(Cell c) { return inject(GoalMsg{can(c), 0}, MessageKind::kGoal); }
  bool position(Cell c, int counter = -1) {
    VehiclePositionMsg m;
    m.cell = can(c);
    return inject(m, MessageKind::kVehiclePosition, counter);
  }
  bool obstacle(Cell lo, Cell hi, bool appear = true) {
    ObstacleReportMsg m;
    m.min = can(lo);
    m.max = can(hi);
    m.action = appear ? ObstacleAction::kAppear : ObstacleAction::kClear;
    return inject(m, MessageKind::kObstacleReport);
  }
  bool command(CommandType c) { return inject(CommandMsg{c, 0}, MessageKind::kCommand); }

  /// One tick, then the clock moves by `ms`; what was sent goes to `view`.
  void tick(int n = 1, std::uint64_t ms = 10) {
    for (int i = 0; i < n; ++i) {
      node->tick();
      clock.advance_ms(ms);
      drain();
    }
  }
  void drain() {
    for (std::size_t i = 0; i < bus->tx_size(); ++i) view.feed(bus->tx(i));
    bus->clear_tx();
  }
  /// Ticks until nothing is pending (plan sent, queue empty, no step).
  void settle(int max_ticks = 2000) {
    for (int i = 0; i < max_ticks; ++i) {
      tick();
      if (!node->publishing() && bus->rx_pending() == 0 && node->queued_events() == 0 &&
          !node->box_in_progress() && node->state() != PlannerState::kPlanning) {
        return;
      }
    }
  }
  PlannerState last_heartbeat_state() const {
    return view.heartbeats.empty() ? PlannerState::kIdle : view.heartbeats.back().state;
  }

  FakeClock clock;
  CountingLog log;
  Planner planner;
  std::vector<std::uint8_t> mem;
  std::vector<std::uint8_t> node_mem;
  std::unique_ptr<FakeCanBus> bus;
  std::unique_ptr<Node> node;
  Status init_status = Status::kOk;
  unsigned counters[kMessageKindCount] = {};
  BusView view;
};

/// The plan is a valid path on `map` from `from` to `to` with the reference
/// optimal cost (length cost). "" or what is wrong.
inline std::string check_plan(const std::vector<Cell>& cells, const RefMap& map, const Cell& from,
                              const Cell& to) {
  if (cells.empty()) return "empty plan";
  if (!(cells.front() == from)) return "plan does not start at the vehicle";
  if (!(cells.back() == to)) return "plan does not end at the goal";
  double length = 0.0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const RefCell c{cells[k].x, cells[k].y, cells[k].z};
    if (!map.free(c)) return "plan cell " + std::to_string(k) + " is not free";
    if (k == 0) continue;
    const RefCell a{cells[k - 1].x, cells[k - 1].y, cells[k - 1].z};
    const int dx = c.x - a.x;
    const int dy = c.y - a.y;
    const int dz = c.z - a.z;
    if (!map.move_allowed(a, dx, dy, dz)) return "move " + std::to_string(k) + " not allowed";
    length += RefMap::move_length(dx, dy, dz);
  }
  const RefResult ref =
      reference_dijkstra(map, RefCell{from.x, from.y, from.z}, RefCell{to.x, to.y, to.z});
  if (!ref.found) return "the reference finds no path";
  if (!near_rel(length, ref.cost, 1e-9))
    return "plan length " + std::to_string(length) + " != optimum " + std::to_string(ref.cost);
  return "";
}

}  // namespace auvplan_test
