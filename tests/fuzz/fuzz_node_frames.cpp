// Fuzz target: PlannerNode's frame handler over sequences of frames and bus
// events, so that state (event queue, box jobs, publication cursor, rolling
// counters, bus-off recovery, stale timer) is exercised. The input is a
// program: valid messages (encoded from fuzzed fields, cells sometimes
// outside the grid), raw frames, ticks, clock jumps both ways, bus-off,
// error-passive, kernel drops, a full or failing TX queue.
// Invariants, after every tick: every frame sent decodes with its own
// decoder; waypoints follow their header without gaps; the published plan is
// a chain of neighbour moves inside the grid; when the node says path_valid
// with nothing pending, the planner's path is a valid obstacle-free path
// from the vehicle to the goal. The first input byte picks the planner: 3D
// threat model with a per-cell current, or 2D lattice with a turn cost.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/node/can_codec.h>
#include <auvplan/node/planner_node.h>

#include "../node/node_fakes.h"
#include "fuzz_input.h"

namespace {

using namespace auvplan;
using namespace auvplan::node;
using auvplan::node::testing::CountingLog;
using auvplan::node::testing::FakeCanBus;
using auvplan::node::testing::FakeClock;

template <class Planner>
class Harness {
 public:
  using Node = PlannerNode<Planner, 8, 512>;
  static constexpr int kDim = Node::kDim;

  // the bus outlives one input (LLVMFuzzerTestOneInput)
  Harness(auvplan_fuzz::Input& in, FakeCanBus& bus) : in_(in), bus_(&bus) {}

  void run() {
    PlannerConfig pc;
    // up to 8 x 8 (x 3): paths still outrun the 1..16 frames sent per tick
    // and the 1..200 expansions per tick, and no path came near the node's
    // 512 waypoints on the older 12 x 12 x 5 either; planner searches on
    // larger maps are the planner target's job. 4.6x fewer cells on average
    // made each input 3-4x faster (docs/reliability.md).
    pc.dims = Dims{in_.range(2, 8), in_.range(2, 8), kDim == 3 ? in_.range(1, 3) : 1};
    pc.corner_cutting = false;
    // sometimes a tiny queue, so that capacity_exceeded is reachable
    pc.queue_capacity = in_.flag() ? static_cast<std::uint32_t>(in_.range(1, 40)) : 0U;
    CostParams cp;
    cp.c = 0.5;
    cp.r_max = 2.0;
    if (kDim == 3) {
      cp.per_cell_current = true;
      cp.model = CurrentModel::kEnergy;
      cp.a = 1.0;
      cp.speed = 2.0;
    } else {
      cp.k = 1.0;
    }
    mem_.assign(Planner::bytes_required(pc, cp), 0);
    Arena arena(mem_.data(), mem_.size());
    if (planner_.init(arena, pc, cp) != Status::kOk) return;
    dims_ = pc.dims;
    // a few static obstacles
    for (int i = in_.range(0, 3); i > 0; --i) (void)planner_.set_blocked(cell(0), true);

    NodeConfig nc;
    nc.max_rx_frames_per_tick = static_cast<std::uint32_t>(in_.range(1, 16));
    nc.max_expansions_per_tick = static_cast<std::uint32_t>(in_.range(1, 200));
    nc.max_tx_frames_per_tick = static_cast<std::uint32_t>(in_.range(1, 16));
    nc.current_deadband_m_s = 0.01 * static_cast<double>(in_.range(0, 5));
    nc.current_min_interval_ns = 50000000ULL * static_cast<std::uint64_t>(in_.range(0, 3));
    nc.stale_timeout_ns = 200000000ULL;
    nc.status_period_ns = 100000000ULL;
    nc.start_on_goal = in_.flag();
    bus_->reset();
    node_ = std::make_unique<Node>(*bus_, clock_, log_, planner_, nc);
    node_mem_.assign(Node::bytes_required(planner_), 0);
    Arena na(node_mem_.data(), node_mem_.size());
    AUVPLAN_FUZZ_CHECK(node_->init(na) == Status::kOk);

    for (int op = 0; op < 200 && !in_.empty(); ++op) step();
    // the fault clears: the node must settle without tripping anything
    bus_->bus_state().bus_off = false;
    bus_->tx_room = -1;
    bus_->fail_sends = 0;
    // 21 ticks (210 ms) pass the 200 ms stale timeout and two status
    // periods; after that, ticks of a quiet node (nothing queued, planned
    // or published) only repeat heartbeats already checked.
    for (int i = 0; i < 30 && (i < 21 || !quiet()); ++i) tick();
  }

 private:
  [[nodiscard]] bool quiet() const {
    return node_->state() != PlannerState::kPlanning && node_->queued_events() == 0U &&
           !node_->box_in_progress() && !node_->clear_in_progress() && !node_->publishing() &&
           bus_->rx_pending() == 0U;
  }

  Cell cell(int slack) {
    return Cell{in_.range(-slack, dims_.width - 1 + slack),
                in_.range(-slack, dims_.height - 1 + slack),
                kDim == 3 ? in_.range(-slack, dims_.depth - 1 + slack) : 0};
  }
  static CanCell can(const Cell& c) {
    return CanCell{static_cast<std::uint16_t>(c.x < 0 ? 0xFFFF : c.x),
                   static_cast<std::uint16_t>(c.y < 0 ? 0xFFFF : c.y),
                   static_cast<std::uint16_t>(c.z < 0 ? 0xFFFF : c.z)};
  }
  std::uint8_t counter() { return in_.flag() ? next_counter_++ % 16U : in_.u8() % 16U; }

  template <class Msg>
  void send(Msg m) {
    m.counter = counter();
    hal::CanFrame f;
    if (encode(m, f) != EncodeStatus::kOk) return;  // e.g. a cell beyond the bus range
    (void)bus_->inject(f);
  }

  void step() {
    const std::uint8_t op = in_.u8() % 17U;
    switch (op) {
      case 0: send(CommandMsg{static_cast<CommandType>(in_.u8() % 4U), 0}); break;
      case 1: {
        VehiclePositionMsg m;
        m.cell = can(cell(1));
        m.heading_dx = static_cast<std::int8_t>(in_.range(-1, 1));
        m.heading_dy = static_cast<std::int8_t>(in_.range(-1, 1));
        m.heading_dz = static_cast<std::int8_t>(in_.range(-1, 1));
        send(m);
        break;
      }
      case 2: {
        ObstacleReportMsg m;
        const Cell a = cell(1);
        const Cell b = cell(1);
        m.min = can(Cell{a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z});
        m.max = can(Cell{a.x < b.x ? b.x : a.x, a.y < b.y ? b.y : a.y, a.z < b.z ? b.z : a.z});
        m.action = in_.flag() ? ObstacleAction::kAppear : ObstacleAction::kClear;
        send(m);
        break;
      }
      case 3: send(GoalMsg{can(cell(1)), 0}); break;
      case 4: {
        CurrentMeasurementMsg m;
        m.cell = can(cell(1));
        m.u_m_s = static_cast<float>(static_cast<std::int8_t>(in_.u8())) * 0.04F;
        m.v_m_s = static_cast<float>(static_cast<std::int8_t>(in_.u8())) * 0.04F;
        m.w_m_s = static_cast<float>(static_cast<std::int8_t>(in_.u8())) * 0.04F;
        m.scope = in_.flag() ? CurrentScope::kCell : CurrentScope::kUniform;
        send(m);
        break;
      }
      case 5: {  // any frame at all
        hal::CanFrame f;
        f.id = in_.flag() ? in_.u32() : (0x18FF0000U | in_.u8());
        f.flags = in_.u8();
        f.len = in_.u8();
        for (std::uint8_t& b : f.data) b = in_.u8();
        (void)bus_->inject(f);
        break;
      }
      case 6: {  // duplicate the last frames: replay a few valid goals/positions
        for (int i = in_.range(1, 40); i > 0; --i) send(GoalMsg{can(cell(0)), 0});
        break;
      }
      case 7:
      case 8:
      case 9:
        for (int i = in_.range(1, 8); i > 0; --i) tick();
        break;
      case 10: clock_.advance_ms(in_.u16()); break;
      case 11: {  // backwards (a broken clock source; hal::Clock promises monotonic)
        const std::uint64_t back = static_cast<std::uint64_t>(in_.u16()) * 1000000ULL;
        const std::uint64_t now = clock_.now_ns();
        clock_.set_ns(now > back ? now - back : 0U);
        break;
      }
      case 12: bus_->bus_state().bus_off = !bus_->bus_state().bus_off; break;
      case 13: bus_->bus_state().error_passive = !bus_->bus_state().error_passive; break;
      case 14: bus_->bus_state().rx_overflows += in_.u8(); break;
      case 15: bus_->tx_room = in_.range(-1, 8); break;
      default: bus_->fail_sends = in_.range(0, 4); break;
    }
  }

  void tick() {
    node_->tick();
    clock_.advance_ms(10);
    check_tx();
    check_published();
    check_planner_path();
  }

  void check_tx() {
    for (std::size_t i = 0; i < bus_->tx_size(); ++i) {
      const hal::CanFrame& f = bus_->tx(i);
      MessageKind k = MessageKind::kCommand;
      AUVPLAN_FUZZ_CHECK(message_kind_from_id(f.id, k));
      switch (k) {
        case MessageKind::kHeartbeat: {
          HeartbeatMsg m;
          AUVPLAN_FUZZ_CHECK(decode(f, m) == DecodeStatus::kOk);
          break;
        }
        case MessageKind::kPlanHeader: {
          PlanHeaderMsg m;
          AUVPLAN_FUZZ_CHECK(decode(f, m) == DecodeStatus::kOk);
          AUVPLAN_FUZZ_CHECK(m.waypoint_count > 0U);
          header_id_ = m.plan_id;
          header_count_ = m.waypoint_count;
          next_seq_ = 0;
          have_header_ = true;
          break;
        }
        case MessageKind::kWaypoint: {
          WaypointMsg m;
          AUVPLAN_FUZZ_CHECK(decode(f, m) == DecodeStatus::kOk);
          AUVPLAN_FUZZ_CHECK(have_header_);
          AUVPLAN_FUZZ_CHECK(m.plan_id_low == (header_id_ & 0xFFU));
          AUVPLAN_FUZZ_CHECK(m.sequence == next_seq_);
          AUVPLAN_FUZZ_CHECK(m.sequence < header_count_);
          AUVPLAN_FUZZ_CHECK(planner_.grid().in_bounds(Cell{m.cell.x, m.cell.y, m.cell.z}));
          ++next_seq_;
          break;
        }
        case MessageKind::kDiagnosticsRx: {
          DiagnosticsRxMsg m;
          AUVPLAN_FUZZ_CHECK(decode(f, m) == DecodeStatus::kOk);
          break;
        }
        case MessageKind::kDiagnosticsDrops: {
          DiagnosticsDropsMsg m;
          AUVPLAN_FUZZ_CHECK(decode(f, m) == DecodeStatus::kOk);
          break;
        }
        case MessageKind::kDiagnosticsPlanner: {
          DiagnosticsPlannerMsg m;
          AUVPLAN_FUZZ_CHECK(decode(f, m) == DecodeStatus::kOk);
          break;
        }
        case MessageKind::kDiagnosticsTx: {
          DiagnosticsTxMsg m;
          AUVPLAN_FUZZ_CHECK(decode(f, m) == DecodeStatus::kOk);
          break;
        }
        default: AUVPLAN_FUZZ_FAIL("the node sent an inbound message");
      }
    }
    bus_->clear_tx();
  }

  static bool neighbours(const Cell& a, const Cell& b) {
    const int dx = std::abs(a.x - b.x);
    const int dy = std::abs(a.y - b.y);
    const int dz = std::abs(a.z - b.z);
    return dx <= 1 && dy <= 1 && dz <= 1 && dx + dy + dz > 0;
  }

  void check_published() {
    const std::uint32_t n = node_->published_size();
    for (std::uint32_t k = 0; k < n; ++k) {
      AUVPLAN_FUZZ_CHECK(planner_.grid().in_bounds(node_->published_cell(k)));
      if (k > 0)
        AUVPLAN_FUZZ_CHECK(neighbours(node_->published_cell(k - 1), node_->published_cell(k)));
    }
  }

  // path_valid with no event, box or step pending: the planner's path is
  // consistent with the map as it is now.
  void check_planner_path() {
    if (node_->state() != PlannerState::kPathValid || node_->queued_events() != 0U ||
        node_->box_in_progress() || bus_->rx_pending() != 0U) {
      return;
    }
    const std::uint32_t n = planner_.path_size();
    AUVPLAN_FUZZ_CHECK(n > 0U);
    for (std::uint32_t k = 0; k < n; ++k) {
      const Cell c = planner_.path_cell(k);
      AUVPLAN_FUZZ_CHECK(planner_.grid().at(c) == Occupancy::kFree);
      if (k == 0) continue;
      const Cell a = planner_.path_cell(k - 1);
      AUVPLAN_FUZZ_CHECK(neighbours(a, c));
      for (int m = 1; m < 8; ++m) {  // no corner cutting: the move's unit box is free
        const Cell b{a.x + ((m & 1) != 0 ? c.x - a.x : 0), a.y + ((m & 2) != 0 ? c.y - a.y : 0),
                     a.z + ((m & 4) != 0 ? c.z - a.z : 0)};
        AUVPLAN_FUZZ_CHECK(planner_.grid().at(b) == Occupancy::kFree);
      }
    }
  }

  auvplan_fuzz::Input& in_;
  Planner planner_;
  Dims dims_{};
  // per input and sized exactly, so that ASan sees any access past an arena
  std::vector<std::uint8_t> mem_;
  std::vector<std::uint8_t> node_mem_;
  FakeCanBus* bus_;
  FakeClock clock_;
  CountingLog log_;
  std::unique_ptr<Node> node_;
  std::uint8_t next_counter_ = 0;
  bool have_header_ = false;
  std::uint16_t header_id_ = 0;
  std::uint16_t header_count_ = 0;
  std::uint32_t next_seq_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // One bus for all inputs (its 12 k frame slots are 230 KB): reset() gives
  // each input a new bus without a large zeroed allocation per input.
  static FakeCanBus bus;
  auvplan_fuzz::Input in(data, size);
  if (in.flag()) {
    Harness<GridPlanner<3, CostModel<3>, false>> h(in, bus);
    h.run();
  } else {
    Harness<GridPlanner<2, CostModel<2>, true>> h(in, bus);
    h.run();
  }
  return 0;
}
