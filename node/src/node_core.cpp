// NodeCore: the planner task's protocol, slots, FIFO, budget, counters and
// publisher (node_core.h). Compiled once for every planner type.
#include "auvplan/node/node_core.h"

#include <initializer_list>

#include <auvplan/core/arena.h>
#include <auvplan/core/assert.h>
#include <auvplan/core/waypoints.h>

namespace auvplan::node {

namespace {

std::int32_t min_i(std::int32_t a, std::int32_t b) noexcept { return a < b ? a : b; }
std::int32_t max_i(std::int32_t a, std::int32_t b) noexcept { return a > b ? a : b; }

bool contains(const ObstacleBox& a, const ObstacleBox& b) noexcept {
  return a.lo.x <= b.lo.x && a.lo.y <= b.lo.y && a.lo.z <= b.lo.z && b.hi.x <= a.hi.x &&
         b.hi.y <= a.hi.y && b.hi.z <= a.hi.z;
}

ObstacleBox bound(const ObstacleBox& a, const ObstacleBox& b) noexcept {
  ObstacleBox r = a;
  r.lo = Cell{min_i(a.lo.x, b.lo.x), min_i(a.lo.y, b.lo.y), min_i(a.lo.z, b.lo.z)};
  r.hi = Cell{max_i(a.hi.x, b.hi.x), max_i(a.hi.y, b.hi.y), max_i(a.hi.z, b.hi.z)};
  return r;
}

std::uint64_t volume(const ObstacleBox& b) noexcept {
  return static_cast<std::uint64_t>(b.hi.x - b.lo.x + 1) *
         static_cast<std::uint64_t>(b.hi.y - b.lo.y + 1) *
         static_cast<std::uint64_t>(b.hi.z - b.lo.z + 1);
}

// Whether the union of a and b is exactly their bounding box: one contains
// the other, or they agree on two axes and overlap or touch on the third.
bool union_is_box(const ObstacleBox& a, const ObstacleBox& b) noexcept {
  if (contains(a, b) || contains(b, a)) return true;
  const std::int32_t alo[3] = {a.lo.x, a.lo.y, a.lo.z};
  const std::int32_t ahi[3] = {a.hi.x, a.hi.y, a.hi.z};
  const std::int32_t blo[3] = {b.lo.x, b.lo.y, b.lo.z};
  const std::int32_t bhi[3] = {b.hi.x, b.hi.y, b.hi.z};
  int differ = -1;
  for (int k = 0; k < 3; ++k) {
    if (alo[k] == blo[k] && ahi[k] == bhi[k]) continue;
    if (differ >= 0) return false;
    differ = k;
  }
  return differ < 0 || (alo[differ] <= bhi[differ] + 1 && blo[differ] <= ahi[differ] + 1);
}

// Next cell of the box walk in x, y, z order; false past the last one.
bool advance(const ObstacleBox& b, Cell& at) noexcept {
  if (at.x < b.hi.x) {
    ++at.x;
    return true;
  }
  at.x = b.lo.x;
  if (at.y < b.hi.y) {
    ++at.y;
    return true;
  }
  at.y = b.lo.y;
  if (at.z < b.hi.z) {
    ++at.z;
    return true;
  }
  return false;
}

double abs_d(double v) noexcept { return v < 0.0 ? -v : v; }

// Nearest integer to q, halves up, when it lies in [0, n); NaN is outside.
// Exact: the fraction q - trunc(q) of a double below 2^31 is exact.
bool local_round_axis(double q, std::int32_t n, std::int32_t& out) noexcept {
  if (!(q >= -0.5 && q < static_cast<double>(n) - 0.5)) return false;
  if (q < 0.0) {
    out = 0;
    return true;
  }
  const auto i = static_cast<std::int32_t>(q);
  out = q - static_cast<double>(i) >= 0.5 ? i + 1 : i;
  return true;
}

// > 0 and finite (false for NaN and inf), without <cmath>.
bool local_positive(double v) noexcept { return v > 0.0 && v <= 1.0e300; }
bool local_finite(double v) noexcept { return v >= -1.0e300 && v <= 1.0e300; }

// The horizontal move nearest to a course (degrees clockwise from north,
// [0, 360)): sector k of 45 degrees, N, NE, E, ... as (dx east, dy north).
constexpr std::int8_t kLocalCourseMoves[8][2] = {{0, 1},  {1, 1},   {1, 0},  {1, -1},
                                                 {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}};

enum StatusSlot : std::uint8_t { kSlotHeartbeat, kSlotRx, kSlotDrops, kSlotPlanner, kSlotTx };
constexpr int kSlotCount = 5;

}  // namespace

bool local_to_cell(const NodeGeo& geo, const Dims& dims, int dim, double east_m, double north_m,
                   double depth_m, Cell& out) noexcept {
  if (!geo.valid || !local_positive(geo.cell_size) || !local_finite(geo.z0_depth)) return false;
  Cell c;
  if (!local_round_axis(east_m / geo.cell_size, dims.width, c.x)) return false;
  if (!local_round_axis(north_m / geo.cell_size, dims.height, c.y)) return false;
  c.z = 0;
  if (dim != 2) {
    if (!local_positive(geo.depth_step)) return false;
    if (!local_round_axis((depth_m - geo.z0_depth) / geo.depth_step, dims.depth, c.z)) return false;
  }
  out = c;
  return true;
}

const char* planner_state_name(PlannerState state) noexcept {
  switch (state) {
    case PlannerState::kIdle: return "idle";
    case PlannerState::kPlanning: return "planning";
    case PlannerState::kPathValid: return "path_valid";
    case PlannerState::kNoPath: return "no_path";
    case PlannerState::kCapacityExceeded: return "capacity_exceeded";
    case PlannerState::kStartBlocked: return "start_blocked";
    case PlannerState::kGoalBlocked: return "goal_blocked";
    case PlannerState::kInputStale: return "input_stale";
  }
  return "unknown";
}

LogLine& LogLine::str(const char* s) noexcept {
  // bounded by the buffer: at most kMax - 1 characters are kept
  while (s != nullptr && *s != '\0' && len_ + 1U < kMax) buf_[len_++] = *s++;
  buf_[len_] = '\0';
  return *this;
}

LogLine& LogLine::num(std::uint64_t v) noexcept {
  char digits[20];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10U));
    v /= 10U;
  } while (v != 0U && n < 20);
  while (n > 0 && len_ + 1U < kMax) buf_[len_++] = digits[--n];
  buf_[len_] = '\0';
  return *this;
}

LogLine& LogLine::cell(const Cell& c) noexcept {
  auto signed_num = [this](std::int32_t v) {
    if (v < 0) {
      str("-");
      num(static_cast<std::uint64_t>(-static_cast<std::int64_t>(v)));
    } else {
      num(static_cast<std::uint64_t>(v));
    }
  };
  str("(");
  signed_num(c.x);
  str(",");
  signed_num(c.y);
  str(",");
  signed_num(c.z);
  return str(")");
}

NodeCore::NodeCore(hal::CanBus& bus, const hal::Clock& clock, hal::LogSink& log,
                   const NodeConfig& config, const NodeStorage& storage) noexcept
    : bus_(bus), clock_(clock), log_(log), config_(config), storage_(storage) {
  AUVPLAN_ASSERT(storage.obstacles != nullptr && storage.obstacle_capacity >= 1U);
  AUVPLAN_ASSERT(storage.path != nullptr && storage.path_capacity >= 1U);
}

std::size_t NodeCore::bytes_required(const Dims& d) noexcept {
  const std::size_t cells = static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height) *
                            static_cast<std::size_t>(d.depth);
  return arena_bytes_for<std::uint64_t>(cells / 64U + 1U);
}

Status NodeCore::init(Arena& arena, const Dims& dims, int dim, const PlannerOps& ops,
                      const WorkCosts& costs) noexcept {
  const NodeGeo& g = config_.geo;
  if (g.valid && (!local_positive(g.cell_size) || !local_positive(g.depth_step) ||
                  !local_finite(g.z0_depth))) {
    return Status::kInvalidArgument;
  }
  dims_ = dims;
  dim_ = dim;
  ops_ = ops;
  costs_ = costs;
  const std::size_t cells = static_cast<std::size_t>(dims.width) *
                            static_cast<std::size_t>(dims.height) *
                            static_cast<std::size_t>(dims.depth);
  const std::size_t words = cells / 64U + 1U;
  static_mask_ = arena.take<std::uint64_t>(words);
  if (static_mask_ == nullptr) return Status::kCapacityExceeded;
  for (std::size_t w = 0; w < words; ++w) static_mask_[w] = 0;
  return Status::kOk;
}

void NodeCore::mark_static(const Cell& c) noexcept {
  const std::size_t i = linear(c);
  static_mask_[i / 64U] |= std::uint64_t{1} << (i % 64U);
}

void NodeCore::start_clocks() noexcept {
  start_ns_ = clock_.now_ns();
  last_now_ns_ = start_ns_;
  position_rx_ns_ = start_ns_;
  next_status_ns_ = start_ns_;
  last_bus_ = bus_.state();
  ready_ = true;
}

Status NodeCore::set_goal(const Cell& goal) noexcept {
  if (goal.x < 0 || goal.y < 0 || goal.z < 0 || goal.x >= dims_.width || goal.y >= dims_.height ||
      goal.z >= dims_.depth) {
    return Status::kOutOfRange;
  }
  apply_goal(goal);
  return Status::kOk;
}

Status NodeCore::set_position(const Cell& cell, int dx, int dy, int dz) noexcept {
  if (cell.x < 0 || cell.y < 0 || cell.z < 0 || cell.x >= dims_.width || cell.y >= dims_.height ||
      cell.z >= dims_.depth) {
    return Status::kOutOfRange;
  }
  if (dx < -1 || dx > 1 || dy < -1 || dy > 1 || dz < -1 || dz > 1 || (dim_ == 2 && dz != 0))
    return Status::kInvalidArgument;
  position_rx_ns_ = now_ns();
  apply_position(cell, dx, dy, dz);
  return Status::kOk;
}

std::size_t NodeCore::queued_events() const noexcept {
  return fifo_size_ + (overflow_[0] ? 1U : 0U) + (overflow_[1] ? 1U : 0U);
}

Cell NodeCore::published_cell(std::uint32_t k) const noexcept {
  AUVPLAN_ASSERT(k < pub_size_);
  const CanCell& c = storage_.path[k];
  return Cell{c.x, c.y, c.z};
}

Cell NodeCore::published_frame_cell(std::uint32_t k) const noexcept {
  AUVPLAN_ASSERT(k < published_frames());
  return published_cell(wp_mode_ ? storage_.waypoints[k] : k);
}

std::size_t NodeCore::linear(const Cell& c) const noexcept {
  return static_cast<std::size_t>(c.x) +
         static_cast<std::size_t>(dims_.width) *
             (static_cast<std::size_t>(c.y) +
              static_cast<std::size_t>(dims_.height) * static_cast<std::size_t>(c.z));
}

bool NodeCore::is_static(const Cell& c) const noexcept {
  const std::size_t i = linear(c);
  return ((static_mask_[i / 64U] >> (i % 64U)) & 1U) != 0U;
}

bool NodeCore::in_grid(const CanCell& c) const noexcept {
  return c.x < dims_.width && c.y < dims_.height && c.z < dims_.depth;
}

void NodeCore::log_line(hal::LogLevel level, const LogLine& line) noexcept {
  log_.write(level, line.c_str());
}

// hal::Clock promises monotonic time. If a port breaks the promise, the
// node's timestamps move back by the jump, so that the status period, the
// stale timeout, the rate limits and the uptime go on from the new time. O(1).
std::uint64_t NodeCore::now_ns() noexcept {
  const std::uint64_t t = clock_.now_ns();
  if (t < last_now_ns_) {
    const std::uint64_t back = last_now_ns_ - t;
    ++stats_.clock_jumps_back;
    for (std::uint64_t* p : {&start_ns_, &position_rx_ns_, &next_status_ns_, &uniform_applied_ns_,
                             &cells_applied_ns_}) {
      *p = *p > back ? *p - back : 0U;
    }
    log_.write(hal::LogLevel::kWarn, "node: clock went backwards, timers re-based");
  }
  last_now_ns_ = t;
  return t;
}

// The receive time of a frame: the port's (kernel) timestamp, on the
// hal::Clock time base; 0 (unknown) or a time ahead of the clock: now.
std::uint64_t NodeCore::stamp(const hal::RxFrame& rx, std::uint64_t now) const noexcept {
  return rx.timestamp_ns == 0U || rx.timestamp_ns > now ? now : rx.timestamp_ns;
}

void NodeCore::tick() noexcept {
  AUVPLAN_ASSERT(ready_);
  ++stats_.ticks;
  budget_ = static_cast<std::uint64_t>(config_.max_expansions_per_tick) * costs_.per_expansion;
  fresh_tick_ = true;
  const std::uint64_t now = now_ns();
  poll_bus_state();
  receive_frames(now);
  apply_slots(now);
  apply_obstacles();
  continue_prune();
  run_planner();
  const std::uint64_t later = now_ns();
  update_state(later);
  transmit(later);
}

// ---- 1. bus state -------------------------------------------------------------
void NodeCore::poll_bus_state() noexcept {
  const hal::CanBusState s = bus_.state();
  if (s.rx_overflows > last_bus_.rx_overflows)
    stats_.rx_overruns += s.rx_overflows - last_bus_.rx_overflows;
  if (s.bus_off && !last_bus_.bus_off) {
    ++stats_.bus_off_events;
    log_.write(hal::LogLevel::kWarn, "node: CAN bus-off, sending paused");
  } else if (!s.bus_off && last_bus_.bus_off) {
    log_.write(hal::LogLevel::kInfo, "node: CAN bus recovered");
    rx_counters_.reset();  // the senders may have restarted too
    if (pub_active_ || pub_size_ != 0U) restart_publication();  // queued frames may be lost
  }
  if (s.error_passive && !last_bus_.error_passive) {
    ++stats_.error_passive_events;
    log_.write(hal::LogLevel::kWarn, "node: CAN error-passive");
  }
  last_bus_ = s;
}

// ---- 2. receive -----------------------------------------------------------------
void NodeCore::receive_frames(std::uint64_t now) noexcept {
  std::uint32_t n = 0;
  for (; n < config_.max_rx_frames_per_tick; ++n) {
    hal::RxFrame rx;
    const hal::CanStatus st = bus_.receive(rx);
    if (st == hal::CanStatus::kWouldBlock) break;
    if (st != hal::CanStatus::kOk) {
      ++stats_.rx_errors;
      break;
    }
    ++stats_.frames_received;
    ingest(rx, now);
  }
  if (n == config_.max_rx_frames_per_tick) ++stats_.rx_budget_hits;
}

void NodeCore::ingest(const hal::RxFrame& rx, std::uint64_t now) noexcept {
  const hal::CanFrame& frame = rx.frame;
  if ((frame.flags & hal::CanFrame::kError) != 0U) {
    ++stats_.error_frames;  // state() carries the meaning
    return;
  }
  InboundMessage m;
  if (decode_inbound(frame, m) != DecodeStatus::kOk) {
    MessageKind kind = MessageKind::kCommand;
    if (message_kind_from_id(frame.id, kind) &&
        (kind == MessageKind::kCommand || kind == MessageKind::kVehiclePosition ||
         kind == MessageKind::kObstacleReport || kind == MessageKind::kGoal ||
         kind == MessageKind::kCurrentMeasurement || kind == MessageKind::kVehiclePositionLocal ||
         kind == MessageKind::kGoalLocal)) {
      ++stats_.frames_malformed;
    } else {
      ++stats_.frames_dropped;
      ++stats_.unknown_ids;
    }
    return;
  }
  const MessageKind rx_kind = m.kind;  // local frames keep their own counter sequence
  if (!localise(m)) return;
  if (!in_range(m)) {
    ++stats_.frames_malformed;
    ++stats_.out_of_range;
    return;
  }
  const CounterCheck cc = rx_counters_.check(rx_kind, m.counter);
  if (cc == CounterCheck::kJump || cc == CounterCheck::kRepeated) ++stats_.counter_jumps;
  slot(m, stamp(rx, now));
}

// A local-metres message becomes the cell message it stands for (nearest
// cell centre, local_to_cell), so that everything after this is shared.
// Without a georeference: frames_malformed + unsupported; outside the grid:
// frames_malformed + out_of_range. Rejections are logged (warn) at the 1st,
// 2nd, 4th, 8th, ... one, so a sender at 10 Hz cannot flood the log. O(1).
bool NodeCore::localise(InboundMessage& m) noexcept {
  if (m.kind != MessageKind::kVehiclePositionLocal && m.kind != MessageKind::kGoalLocal) {
    return true;
  }
  const bool position = m.kind == MessageKind::kVehiclePositionLocal;
  double e = 0.0;
  double n = 0.0;
  double d = 0.0;
  if (position) {
    e = m.msg.position_local.east_m;
    n = m.msg.position_local.north_m;
    d = m.msg.position_local.depth_m;
  } else {
    e = m.msg.goal_local.east_m;
    n = m.msg.goal_local.north_m;
    d = m.msg.goal_local.depth_m;
  }
  Cell c;
  if (!config_.geo.valid || !local_to_cell(config_.geo, dims_, dim_, e, n, d, c) || c.x > 0xFFFF ||
      c.y > 0xFFFF || c.z > 0xFFFF) {
    ++stats_.frames_malformed;
    if (config_.geo.valid) {
      ++stats_.out_of_range;
    } else {
      ++stats_.unsupported;
    }
    ++local_rejects_;
    if ((local_rejects_ & (local_rejects_ - 1U)) == 0U) {  // a power of two
      LogLine line;
      line.str("node: ").str(message_name(m.kind)).str(" rejected (");
      if (config_.geo.valid) {
        // whole metres, saturated to the int32 range for the log only
        auto metres = [](double v) {
          if (!(v > -2.0e9)) return std::int32_t{-2000000000};
          if (v > 2.0e9) return std::int32_t{2000000000};
          return static_cast<std::int32_t>(v);
        };
        line.str("outside the grid: east,north,depth m ")
            .cell(Cell{metres(e), metres(n), metres(d)});
      } else {
        line.str("the node has no georeference");
      }
      line.str("), ").num(local_rejects_).str(" so far");
      log_line(hal::LogLevel::kWarn, line);
    }
    return false;
  }
  const CanCell cell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                     static_cast<std::uint16_t>(c.z)};
  if (position) {
    const VehiclePositionLocalMsg& p = m.msg.position_local;
    VehiclePositionMsg out;
    out.cell = cell;
    std::int32_t k = 0;  // nearest sector, 0..8 (8 is north again)
    // course = 6 * raw is never on a sector boundary (22.5 + 45 k)
    if (p.course_valid && local_round_axis(p.course_deg / 45.0, 9, k)) {
      out.heading_dx = kLocalCourseMoves[k % 8][0];
      out.heading_dy = kLocalCourseMoves[k % 8][1];
    }
    out.counter = p.counter;
    m.kind = MessageKind::kVehiclePosition;
    m.msg.position = out;
  } else {
    GoalMsg out;
    out.cell = cell;
    out.counter = m.msg.goal_local.counter;
    m.kind = MessageKind::kGoal;
    m.msg.goal = out;
  }
  return true;
}

// Cells must lie in the planner's grid (the codec only checks the bus
// limits); a heading must be a move of this grid (no dz in 2D).
bool NodeCore::in_range(const InboundMessage& m) const noexcept {
  switch (m.kind) {
    case MessageKind::kVehiclePosition: {
      const VehiclePositionMsg& p = m.msg.position;
      return in_grid(p.cell) && (dim_ == 3 || p.heading_dz == 0);
    }
    case MessageKind::kObstacleReport:
      return in_grid(m.msg.obstacle.min) && in_grid(m.msg.obstacle.max);
    case MessageKind::kGoal: return in_grid(m.msg.goal.cell);
    case MessageKind::kCurrentMeasurement:
      return m.msg.current.scope == CurrentScope::kUniform || in_grid(m.msg.current.cell);
    default: return true;
  }
}

// Writes the message into its slot (the newest value wins) or queues it.
void NodeCore::slot(const InboundMessage& m, std::uint64_t rx_ns) noexcept {
  switch (m.kind) {
    case MessageKind::kCommand:
      switch (m.msg.command.command) {
        case CommandType::kStart: run_request_ = RunRequest::kStart; break;
        case CommandType::kStop: run_request_ = RunRequest::kStop; break;
        case CommandType::kClear:
          // every queued report is older than the clear: the clear undoes
          // the appears and makes the clears moot, so they go now
          clear_pending_ = true;
          fifo_size_ = 0;
          overflow_[0] = overflow_[1] = false;
          if (job_.active && !job_.clear) job_.active = false;  // recorded when it started
          break;
        case CommandType::kReplan: replan_pending_ = true; break;
      }
      break;
    case MessageKind::kVehiclePosition: {
      const VehiclePositionMsg& p = m.msg.position;
      position_slot_ = Cell{p.cell.x, p.cell.y, p.cell.z};
      heading_slot_[0] = p.heading_dx;
      heading_slot_[1] = p.heading_dy;
      heading_slot_[2] = p.heading_dz;
      position_pending_ = true;
      if (rx_ns > position_rx_ns_) position_rx_ns_ = rx_ns;
      break;
    }
    case MessageKind::kGoal:
      goal_slot_ = Cell{m.msg.goal.cell.x, m.msg.goal.cell.y, m.msg.goal.cell.z};
      goal_pending_ = true;
      if (config_.start_on_goal) run_request_ = RunRequest::kStart;
      break;
    case MessageKind::kCurrentMeasurement: {
      const CurrentMeasurementMsg& c = m.msg.current;
      const double w[3] = {static_cast<double>(c.u_m_s), static_cast<double>(c.v_m_s),
                           static_cast<double>(c.w_m_s)};
      if (c.scope == CurrentScope::kUniform) {
        for (int k = 0; k < 3; ++k) uniform_slot_[k] = w[k];
        uniform_pending_ = true;
        break;
      }
      const Cell cell{c.cell.x, c.cell.y, c.cell.z};
      std::uint32_t i = 0;  // O(kCurrentCells)
      while (i < cell_current_count_ && !(cell_currents_[i].cell == cell)) ++i;
      if (i == kCurrentCells) {
        ++stats_.current_overruns;
        ++stats_.frames_dropped;
        break;
      }
      if (i == cell_current_count_) ++cell_current_count_;
      cell_currents_[i].cell = cell;
      for (int k = 0; k < 3; ++k) cell_currents_[i].w[k] = w[k];
      break;
    }
    case MessageKind::kObstacleReport: {
      const ObstacleReportMsg& o = m.msg.obstacle;
      ObstacleBox b;
      b.lo = Cell{o.min.x, o.min.y, o.min.z};
      b.hi = Cell{o.max.x, o.max.y, o.max.z};
      b.block = o.action == ObstacleAction::kAppear;
      queue_obstacle(b);
      break;
    }
    default: break;
  }
}

// ---- the obstacle FIFO ----------------------------------------------------------
bool NodeCore::push_box(const ObstacleBox& b) noexcept {
  if (fifo_size_ == storage_.obstacle_capacity) return false;
  std::uint32_t tail = fifo_head_ + fifo_size_;
  if (tail >= storage_.obstacle_capacity) tail -= storage_.obstacle_capacity;
  storage_.obstacles[tail] = b;
  ++fifo_size_;
  return true;
}

bool NodeCore::pop_box(ObstacleBox& b) noexcept {
  if (fifo_size_ == 0U) return false;
  b = storage_.obstacles[fifo_head_];
  fifo_head_ = fifo_head_ + 1U == storage_.obstacle_capacity ? 0U : fifo_head_ + 1U;
  --fifo_size_;
  return true;
}

// Moves the pending overflow boxes (clear first) into the FIFO while there
// is room; true when none is left. Keeps the bus order: every report that
// arrives while an overflow box waits joins the overflow.
bool NodeCore::flush_overflow() noexcept {
  for (int k = 0; k < 2; ++k) {
    if (!overflow_[k]) continue;
    if (!push_box(overflow_box_[k])) return false;
    overflow_[k] = false;
  }
  return true;
}

// FIFO full: an appear joins one bounding box (a superset, safe); a clear
// joins the pending clear box only when the union is exactly a box (never
// frees a cell nobody reported clear), else it is dropped. Both counted.
void NodeCore::queue_obstacle(const ObstacleBox& b) noexcept {
  if (flush_overflow() && push_box(b)) return;
  ++stats_.queue_overruns;
  ++stats_.frames_dropped;
  const int k = b.block ? 1 : 0;
  if (!overflow_[k]) {
    overflow_[k] = true;
    overflow_box_[k] = b;
    ++stats_.obstacles_coalesced;
  } else if (b.block || union_is_box(overflow_box_[k], b)) {
    overflow_box_[k] = bound(overflow_box_[k], b);
    ++stats_.obstacles_coalesced;
  } else {
    ++stats_.obstacles_dropped;
  }
}

// Remembers a CAN-blocked box for Command clear: O(kRecordBoxes). When the
// record is full the box merges into the entry it grows least (a superset:
// clear then visits more cells, never fewer).
void NodeCore::record_box(const ObstacleBox& b) noexcept {
  std::uint32_t best = 0;
  std::uint64_t best_growth = ~std::uint64_t{0};
  for (std::uint32_t i = 0; i < record_count_; ++i) {
    if (contains(record_[i], b)) return;
    const std::uint64_t growth = volume(bound(record_[i], b)) - volume(record_[i]);
    if (growth < best_growth) {
      best_growth = growth;
      best = i;
    }
  }
  if (record_count_ < kRecordBoxes) {
    record_[record_count_++] = b;
  } else {
    record_[best] = bound(record_[best], b);
  }
}

// ---- 3. apply -----------------------------------------------------------------------
bool NodeCore::charge(std::uint64_t units) noexcept {
  stats_.work_units += units;
  budget_ = budget_ > units ? budget_ - units : 0U;
  return budget_ > 0U;
}

// Records the duration of a planner call that began at t0; returns the end.
std::uint64_t NodeCore::timed_call_end(std::uint64_t t0) noexcept {
  const std::uint64_t t1 = now_ns();
  const std::uint64_t ns = t1 >= t0 ? t1 - t0 : 0U;
  stats_.planner_ns += ns;
  const std::uint64_t us = ns / 1000U;
  const std::uint32_t u = us > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(us);
  if (u > stats_.max_call_us) stats_.max_call_us = u;
  return t1;
}

void NodeCore::activate() noexcept {
  if (!active_) log_.write(hal::LogLevel::kInfo, "node: start");
  active_ = true;
  needs_step_ = true;
}

// The slots in a fixed order: run request, clear, goal, position, replan,
// currents. Each is O(1) planner work (a restart is sliced into step()).
void NodeCore::apply_slots(std::uint64_t now) noexcept {
  if (run_request_ == RunRequest::kStart) {
    activate();
    ++stats_.events_applied;
  } else if (run_request_ == RunRequest::kStop) {
    if (active_) log_.write(hal::LogLevel::kInfo, "node: stop");
    active_ = false;
    ++stats_.events_applied;
  }
  run_request_ = RunRequest::kNone;
  if (clear_pending_) {
    clear_pending_ = false;
    ++stats_.events_applied;
    job_ = Job{};
    job_.active = record_count_ != 0U;
    job_.clear = true;
    if (job_.active) {
      job_.box = record_[0];
      job_.box.block = false;
      job_.at = job_.box.lo;
    }
    log_.write(hal::LogLevel::kInfo, "node: clear CAN obstacles");
  }
  if (goal_pending_) {
    goal_pending_ = false;
    ++stats_.events_applied;
    apply_goal(goal_slot_);
  }
  if (position_pending_) {
    position_pending_ = false;
    ++stats_.events_applied;
    apply_position(position_slot_, heading_slot_[0], heading_slot_[1], heading_slot_[2]);
  }
  if (replan_pending_) {
    replan_pending_ = false;
    ++stats_.events_applied;
    (void)charge(costs_.per_restart);
    const std::uint64_t t0 = now_ns();
    ops_.restart(ops_.ctx);
    timed_call_end(t0);
    needs_step_ = true;
    force_publish_ = true;
    log_.write(hal::LogLevel::kInfo, "node: replan from scratch");
  }
  apply_current_slots(now);
}

void NodeCore::apply_goal(const Cell& goal) noexcept {
  if (has_goal_ && goal == goal_) return;
  (void)charge(costs_.per_restart);
  const std::uint64_t t0 = now_ns();
  const Status st = ops_.set_goal(ops_.ctx, goal);
  timed_call_end(t0);
  if (st != Status::kOk) {
    ++stats_.unsupported;
    return;
  }
  goal_ = goal;
  has_goal_ = true;
  needs_step_ = true;
  force_publish_ = true;
  log_line(hal::LogLevel::kInfo, LogLine().str("node: goal ").cell(goal));
}

void NodeCore::apply_position(const Cell& c, int dx, int dy, int dz) noexcept {
  if (has_position_ && c == position_ && dx == heading_[0] && dy == heading_[1] &&
      dz == heading_[2]) {
    return;
  }
  (void)charge(1);
  const std::uint64_t t0 = now_ns();
  const Status st = ops_.set_start(ops_.ctx, c, dx, dy, dz);
  timed_call_end(t0);
  if (st != Status::kOk) {
    ++stats_.unsupported;
    return;
  }
  position_ = c;
  heading_[0] = dx;
  heading_[1] = dy;
  heading_[2] = dz;
  has_position_ = true;
  needs_step_ = true;
}

// Changed beyond the dead-band (and beyond half the field's quantum, so a
// value that quantises to the one in force changes nothing).
bool NodeCore::current_changed(bool uniform, const Cell& c, const double w[3]) const noexcept {
  double now[3] = {0.0, 0.0, 0.0};
  ops_.current_at(ops_.ctx, c, now);
  const double quantum_half = uniform ? 0.0 : 0.0005;  // CurrentField: mm/s per cell
  const double band =
      config_.current_deadband_m_s > quantum_half ? config_.current_deadband_m_s : quantum_half;
  for (int k = 0; k < (dim_ == 2 ? 2 : 3); ++k) {
    if (abs_d(w[k] - now[k]) > band) return true;
  }
  return false;
}

void NodeCore::apply_current_slots(std::uint64_t now) noexcept {
  const int kind = ops_.current_kind(ops_.ctx);
  if (uniform_pending_) {
    if (kind != 1) {
      ++stats_.unsupported;
      uniform_pending_ = false;
    } else if (!current_changed(true, Cell{}, uniform_slot_)) {
      ++stats_.currents_ignored;
      uniform_pending_ = false;
    } else if (!uniform_ever_ || now - uniform_applied_ns_ >= config_.current_min_interval_ns) {
      uniform_pending_ = false;
      uniform_ever_ = true;
      uniform_applied_ns_ = now;
      ++stats_.events_applied;
      (void)charge(costs_.per_restart);
      const std::uint64_t t0 = now_ns();
      if (ops_.set_current(ops_.ctx, true, Cell{}, uniform_slot_) == Status::kOk) {
        needs_step_ = true;
      } else {
        ++stats_.unsupported;
      }
      timed_call_end(t0);
    }  // else: rate-limited, the newest value waits in the slot
  }
  if (cell_current_count_ == 0U) return;
  if (kind != 2) {
    stats_.unsupported += cell_current_count_;
    cell_current_count_ = 0;
    return;
  }
  if (cells_ever_ && now - cells_applied_ns_ < config_.current_min_interval_ns) return;
  // the batch: each entry applied (or found unchanged) while the budget lasts
  std::uint32_t done = 0;
  bool applied = false;
  for (; done < cell_current_count_; ++done) {
    const CellCurrent& e = cell_currents_[done];
    (void)charge(1);
    if (!current_changed(false, e.cell, e.w)) {
      ++stats_.currents_ignored;
      continue;
    }
    if (budget_ < costs_.per_current_cell && !fresh_tick_) break;
    fresh_tick_ = false;
    (void)charge(costs_.per_current_cell);
    ++stats_.events_applied;
    applied = true;
    const std::uint64_t t0 = now_ns();
    if (ops_.set_current(ops_.ctx, false, e.cell, e.w) == Status::kOk) {
      needs_step_ = true;
    } else {
      ++stats_.unsupported;
    }
    timed_call_end(t0);
  }
  for (std::uint32_t i = done; i < cell_current_count_; ++i)
    cell_currents_[i - done] = cell_currents_[i];
  cell_current_count_ -= done;
  if (applied && cell_current_count_ == 0U) {
    cells_ever_ = true;
    cells_applied_ns_ = now;
  }
}

// Obstacle boxes (and the clear walk) in bus order under the budget; each
// pass either finishes a job or stops for this tick.
void NodeCore::apply_obstacles() noexcept {
  for (;;) {
    if (job_.active && !run_job()) return;  // out of budget: resumes next tick
    if (fifo_size_ == 0U) (void)flush_overflow();
    ObstacleBox b;
    if (!pop_box(b)) return;
    ++stats_.events_applied;
    if (b.block) record_box(b);
    job_ = Job{};
    job_.active = true;
    job_.box = b;
    job_.at = b.lo;
    if (budget_ == 0U) return;
  }
}

// Walks the job's cells from job_.at: 1 unit per cell visited, plus
// per_cell_change for a cell whose occupancy changes. A change starts only
// when the budget covers it or it is the tick's first change (progress). true
// when the job is done.
bool NodeCore::run_job() noexcept {
  while (budget_ > 0U) {
    const Cell c = job_.at;
    const bool block = job_.box.block;
    const bool blocked = ops_.blocked(ops_.ctx, c);
    if (block != blocked && (block || !is_static(c))) {
      if (budget_ < costs_.per_cell_change + 1U && !fresh_tick_) return false;
      fresh_tick_ = false;
      (void)charge(costs_.per_cell_change);
      const std::uint64_t t0 = now_ns();
      (void)ops_.set_blocked(ops_.ctx, c, block);
      timed_call_end(t0);
      ++stats_.cells_changed;
      needs_step_ = true;
    }
    ++stats_.cells_visited;
    (void)charge(1);
    if (advance(job_.box, job_.at)) continue;
    if (!job_.clear || ++job_.record_at >= record_count_) {
      if (job_.clear) record_count_ = 0;
      job_.active = false;
      return true;
    }
    job_.box = record_[job_.record_at];
    job_.box.block = false;
    job_.at = job_.box.lo;
  }
  return false;
}

// ---- 4. plan ----------------------------------------------------------------------
void NodeCore::run_planner() noexcept {
  if (!active_ || !has_goal_ || !has_position_ || !needs_step_ || job_.active) return;
  const std::uint64_t n = budget_ / costs_.per_expansion;
  if (n == 0U) return;
  const std::uint32_t max_n = n > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(n);
  std::uint32_t expansions = 0;
  const std::uint64_t t0 = now_ns();
  const Status st = ops_.step(ops_.ctx, max_n, expansions);
  const std::uint64_t t1 = timed_call_end(t0);
  const std::uint64_t us = t1 >= t0 ? (t1 - t0) / 1000U : 0U;
  stats_.last_step_us = us > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(us);
  stats_.expansions += expansions;
  (void)charge(static_cast<std::uint64_t>(max_n) * costs_.per_expansion);
  last_step_ = st;
  if (st == Status::kInProgress) return;
  needs_step_ = false;
  if (st == Status::kOk) consider_publishing();
}

// A new path is published unless it is the tail of the published one (the
// vehicle moved along the plan); replan and goal changes always publish.
// O(path size) for the tail check and the copy (bounded by the path
// capacity), plus in waypoint mode the budgeted first slice of the pruning.
void NodeCore::consider_publishing() noexcept {
  const std::uint32_t n = ops_.path_size(ops_.ctx);
  if (n > storage_.path_capacity) {
    ++stats_.paths_too_long;
    too_long_ = true;
    return;
  }
  too_long_ = false;
  CanCell* path = storage_.path;
  if (!force_publish_ && n <= pub_size_ && n != 0U) {
    const std::uint32_t off = pub_size_ - n;
    bool tail = true;
    for (std::uint32_t k = 0; k < n && tail; ++k) {
      const Cell c = ops_.path_cell(ops_.ctx, k);
      const CanCell& p = path[off + k];
      tail = p.x == c.x && p.y == c.y && p.z == c.z;
    }
    if (tail) return;
  }
  if (!force_publish_ && n != 0U && still_on_waypoints(n)) return;
  force_publish_ = false;
  if (pub_active_) ++stats_.plans_preempted;
  pub_active_ = false;
  for (std::uint32_t k = 0; k < n; ++k) {
    const Cell c = ops_.path_cell(ops_.ctx, k);
    path[k] = CanCell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                      static_cast<std::uint16_t>(c.z)};
  }
  pub_size_ = n;
  pub_cost_ = ops_.start_cost(ops_.ctx);
  wp_mode_ = false;
  prune_ = Prune{};
  if (config_.publish_waypoints && n != 0U && storage_.waypoints != nullptr &&
      storage_.waypoint_capacity != 0U && ops_.segment_clear != nullptr) {
    prune_.active = true;
    prune_.j = 2;
    prune_.best = 1;
    prune_.count = 1;
    storage_.waypoints[0] = 0;
    if (!run_prune()) return;  // out of budget: continue_prune() in the next ticks
  }
  announce_plan();
}

// The copied path becomes the published plan: a new PlanId, frames from
// the header on.
void NodeCore::announce_plan() noexcept {
  plan_id_ = static_cast<std::uint16_t>(plan_id_ == 0xFFFFU ? 1U : plan_id_ + 1U);
  ++stats_.plans_published;
  restart_publication();
  log_line(hal::LogLevel::kInfo, LogLine()
                                     .str("node: plan ")
                                     .num(plan_id_)
                                     .str(", ")
                                     .num(pub_size_)
                                     .str(" cells, to ")
                                     .cell(goal_));
}

// A pruning left unfinished by an earlier tick runs first, before the
// planner, on this tick's budget.
void NodeCore::continue_prune() noexcept {
  if (prune_.active && run_prune()) announce_plan();
}

// Greedy line-of-sight pruning of path[0..pub_size_) into the waypoint
// indices: from each kept waypoint a, the furthest j <= a + waypoint_span
// with segment_clear(a, j) before the first j that fails. wp_mode_ false
// (publish cells) when the waypoints do not fit. Sliced: a segment test
// costs its cells (j - a units) and starts only when the budget covers it,
// except the tick's first test beyond the budget (progress, <= span units);
// false when the budget ran out first. The whole pruning costs
// O(pub_size_ * waypoint_span^2) units at worst.
bool NodeCore::run_prune() noexcept {
  const std::uint32_t n = pub_size_;
  const std::uint32_t span = config_.waypoint_span < 2U ? 2U : config_.waypoint_span;
  const CanCell* path = storage_.path;
  auto cell = [path](std::uint32_t k) { return Cell{path[k].x, path[k].y, path[k].z}; };
  Prune& p = prune_;
  while (p.a + 1U < n) {
    const std::uint32_t last = n - 1U < p.a + span ? n - 1U : p.a + span;
    if (p.j <= last) {
      const std::uint32_t work = p.j - p.a;
      if (budget_ < work) {
        if (prune_forced_tick_ == stats_.ticks) return false;
        prune_forced_tick_ = stats_.ticks;
      }
      (void)charge(work);
      if (ops_.segment_clear(ops_.ctx, cell(p.a), cell(p.j))) {
        p.best = p.j++;
        continue;
      }
    }
    if (p.count == storage_.waypoint_capacity) {
      ++stats_.waypoint_overflows;
      p.active = false;
      return true;  // cells
    }
    storage_.waypoints[p.count++] = static_cast<std::uint16_t>(p.best);
    p.a = p.best;
    p.j = p.a + 2U;
    p.best = p.a + 1U;
  }
  wp_count_ = p.count;
  wp_mode_ = true;
  p.active = false;
  return true;
}

// Waypoint mode: the new path (n cells from the vehicle's cell) needs no
// new plan when the vehicle's cell lies on a published segment k -> k+1,
// the new path joins the published cells at or before waypoint k+1 and
// agrees with them from there to the goal, and every published segment
// from k on is still clear (the map may have changed). O(n + the cells of
// the published segments), charged to the budget.
bool NodeCore::still_on_waypoints(std::uint32_t n) noexcept {
  if (!wp_mode_ || pub_size_ == 0U || wp_count_ < 2U) return false;
  const CanCell* path = storage_.path;
  auto cell = [path](std::uint32_t k) { return Cell{path[k].x, path[k].y, path[k].z}; };
  std::uint32_t common = 0;
  while (common < n && common < pub_size_) {
    const Cell c = ops_.path_cell(ops_.ctx, n - 1U - common);
    if (c != cell(pub_size_ - 1U - common)) break;
    ++common;
  }
  std::uint64_t work = common + 1U;
  if (common == 0U) {
    (void)charge(work);
    return false;
  }
  const std::uint32_t join = pub_size_ - common;
  const Cell v = ops_.path_cell(ops_.ctx, 0);
  std::uint32_t k = 0;
  bool found = false;
  for (; k + 1U < wp_count_ && !found; ++k) {
    const std::uint32_t b = storage_.waypoints[k + 1U];
    if (b < join) continue;
    const Cell ca = cell(storage_.waypoints[k]);
    const Cell cb = cell(b);
    work += static_cast<std::uint64_t>(waypoint_detail::iabs(cb.x - ca.x) +
                                       waypoint_detail::iabs(cb.y - ca.y) +
                                       waypoint_detail::iabs(cb.z - ca.z));
    (void)waypoint_detail::walk(
        ca, cb,
        [&](const Cell& c, double, double) {
          found = found || c == v;
          return !found;
        },
        [](const Cell&) { return true; });
    if (found) break;
  }
  bool clear = found;
  for (std::uint32_t s = k; clear && s + 1U < wp_count_; ++s) {
    const Cell ca = cell(storage_.waypoints[s]);
    const Cell cb = cell(storage_.waypoints[s + 1U]);
    work += static_cast<std::uint64_t>(waypoint_detail::iabs(cb.x - ca.x) +
                                       waypoint_detail::iabs(cb.y - ca.y) +
                                       waypoint_detail::iabs(cb.z - ca.z));
    clear = ops_.segment_clear(ops_.ctx, ca, cb);
  }
  (void)charge(work);
  return clear;
}

void NodeCore::restart_publication() noexcept {
  pub_active_ = pub_size_ != 0U && !prune_.active;
  pub_next_ = -1;  // header first
}

void NodeCore::update_state(std::uint64_t now) noexcept {
  PlannerState s = PlannerState::kIdle;
  if (active_ && has_goal_) {
    if (now > position_rx_ns_ && now - position_rx_ns_ > config_.stale_timeout_ns) {
      s = PlannerState::kInputStale;
    } else if (too_long_) {
      s = PlannerState::kCapacityExceeded;
    } else if (!has_position_ || needs_step_ || job_.active || prune_.active) {
      s = PlannerState::kPlanning;
    } else {
      switch (last_step_) {
        case Status::kOk: s = PlannerState::kPathValid; break;
        case Status::kNoPath: s = PlannerState::kNoPath; break;
        case Status::kCapacityExceeded: s = PlannerState::kCapacityExceeded; break;
        case Status::kStartBlocked: s = PlannerState::kStartBlocked; break;
        case Status::kGoalBlocked: s = PlannerState::kGoalBlocked; break;
        default: s = PlannerState::kPlanning; break;
      }
    }
  }
  if (s != state_) {
    log_line(hal::LogLevel::kInfo, LogLine().str("node: state ").str(planner_state_name(s)));
    state_ = s;
  }
}

// ---- 5. transmit ------------------------------------------------------------------
void NodeCore::transmit(std::uint64_t now) noexcept {
  if (now >= next_status_ns_) {
    snapshot_status(now);
    next_status_ns_ += config_.status_period_ns;
    if (next_status_ns_ <= now) next_status_ns_ = now + config_.status_period_ns;  // fell behind
  }
  std::uint32_t budget = config_.max_tx_frames_per_tick;
  for (int s = 0; s < kSlotCount; ++s) {
    if (!status_ready_[s]) continue;
    if (budget == 0U || !send_status(s)) return;
    status_ready_[s] = false;
    --budget;
  }
  // one frame per pass; bounded by the budget
  while (pub_active_ && budget > 0U) {
    if (!send_plan_frame()) return;
    --budget;
    ++pub_next_;
    if (pub_next_ == static_cast<std::int32_t>(published_frames())) {
      pub_active_ = false;
      ++stats_.plans_completed;
    }
  }
}

// Encodes with the message's next rolling counter and advances it only when
// the bus took the frame, so retries never skip a counter value.
template <class Msg>
bool NodeCore::send_msg(Msg msg, MessageKind kind) noexcept {
  TxCounters peek = tx_counters_;
  msg.counter = peek.next(kind);
  hal::CanFrame f;
  if (encode(msg, f) != EncodeStatus::kOk) {
    ++stats_.tx_errors;  // cannot happen for values the node produces
    return true;         // skip rather than retry forever
  }
  const hal::CanStatus st = bus_.send(f, 0);
  if (st == hal::CanStatus::kOk) {
    (void)tx_counters_.next(kind);
    ++stats_.tx_frames;
    return true;
  }
  if (st == hal::CanStatus::kWouldBlock || st == hal::CanStatus::kBusOff ||
      st == hal::CanStatus::kTimeout) {
    ++stats_.tx_deferred;
  } else {
    ++stats_.tx_errors;
  }
  return false;
}

bool NodeCore::send_status(int slot) noexcept {
  switch (slot) {
    case kSlotHeartbeat: return send_msg(hb_, MessageKind::kHeartbeat);
    case kSlotRx: return send_msg(diag_rx_, MessageKind::kDiagnosticsRx);
    case kSlotDrops: return send_msg(diag_drops_, MessageKind::kDiagnosticsDrops);
    case kSlotPlanner: return send_msg(diag_planner_, MessageKind::kDiagnosticsPlanner);
    default: return send_msg(diag_tx_, MessageKind::kDiagnosticsTx);
  }
}

void NodeCore::snapshot_status(std::uint64_t now) noexcept {
  hb_.state = state_;
  hb_.uptime_s = static_cast<std::uint32_t>((now - start_ns_) / 1000000000ULL);
  hb_.plan_id = plan_id_;
  hb_.epoch = static_cast<std::uint8_t>(config_.epoch & 0x0FU);
  diag_rx_.frames_received = stats_.frames_received;
  diag_rx_.frames_malformed = stats_.frames_malformed;
  diag_drops_.frames_dropped = stats_.frames_dropped;
  diag_drops_.rx_overruns = stats_.rx_overruns;
  diag_drops_.counter_jumps = stats_.counter_jumps;
  diag_planner_.expansions = static_cast<std::uint32_t>(stats_.expansions & 0xFFFFFFFFULL);
  diag_planner_.last_step_us = stats_.last_step_us;
  diag_tx_.tx_deferred = stats_.tx_deferred;
  diag_tx_.tx_errors = stats_.tx_errors;
  diag_tx_.bus_state = last_bus_.bus_off         ? BusState::kBusOff
                       : last_bus_.error_passive ? BusState::kErrorPassive
                                                 : BusState::kErrorActive;
  diag_tx_.bus_off_count = stats_.bus_off_events;
  for (bool& r : status_ready_) r = true;
}

bool NodeCore::send_plan_frame() noexcept {
  if (pub_next_ < 0) {
    PlanHeaderMsg h;
    h.plan_id = plan_id_;
    h.waypoint_count = static_cast<std::uint16_t>(published_frames());
    h.cost = pub_cost_ >= 0.0 ? pub_cost_ : 0.0;
    return send_msg(h, MessageKind::kPlanHeader);
  }
  WaypointMsg w;
  w.plan_id_low = static_cast<std::uint8_t>(plan_id_ & 0xFFU);
  w.sequence = static_cast<std::uint16_t>(pub_next_);
  w.cell =
      storage_
          .path[wp_mode_ ? storage_.waypoints[pub_next_] : static_cast<std::uint32_t>(pub_next_)];
  return send_msg(w, MessageKind::kWaypoint);
}

}  // namespace auvplan::node
