// The planner task: CAN in, planner work in bounded slices, plans and status
// out. Portable (hal interfaces only), no heap, no exceptions, no RTTI.
//
//   GridPlanner<3, CostModel<3>> planner;   // init()ed, static map loaded
//   PlannerNode<decltype(planner)> node(bus, clock, log, planner, NodeConfig{});
//   node.init(arena);                       // snapshot of the static map
//   every tick_ms: node.tick();
//
// One tick, each phase with a named bound:
//   1. bus state (bus-off, error-passive, kernel drops) into counters;
//   2. receive at most max_rx_frames_per_tick frames, decode, check range
//      against the grid and the rolling counter, queue the valid ones
//      (full queue: counted, the frame is dropped);
//   3. apply queued events; obstacle boxes are applied cell by cell with at
//      most cell_budget_per_tick work, resuming next tick (later events wait,
//      so the order on the bus is the order of effect);
//   4. step the planner by max_expansions_per_tick when something changed
//      and no box is half applied;
//   5. send at most max_tx_frames_per_tick frames: due status frames first
//      (Heartbeat + 4 Diagnostics at status_period_ns), then the plan being
//      published (header, then waypoints 0..n-1). A refused send keeps the
//      cursor (and the rolling counter) for the next tick: nothing is skipped.
//
// The planner type is a template parameter (GridPlanner<kDim, Cost,
// kLattice> or anything with its interface), so nothing in the hot path is
// a virtual call except the hal::CanBus / Clock / LogSink ones.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <type_traits>
#include <utility>

#include <auvplan/core/arena.h>
#include <auvplan/core/current_field.h>
#include <auvplan/core/geometry.h>
#include <auvplan/core/status.h>
#include <auvplan/hal/can_bus.h>
#include <auvplan/hal/clock.h>
#include <auvplan/hal/log.h>
#include <auvplan/node/can_codec.h>
#include <auvplan/node/event_queue.h>

namespace auvplan::node {

/// Per-tick budgets and timing. Defaults are the figures in docs/node.md
/// (p99 tick < 5 ms on a 128x128x32 map with full traffic).
struct NodeConfig {
  std::uint32_t max_rx_frames_per_tick = 32;     ///< frames read per tick
  std::uint32_t max_expansions_per_tick = 2000;  ///< planner work per tick
  std::uint32_t max_tx_frames_per_tick = 32;     ///< frames sent per tick
  /// Obstacle-box work per tick: 1 per cell visited, kCellChangeCost per
  /// cell whose occupancy changes (distance-field update).
  std::uint32_t cell_budget_per_tick = 1024;
  std::uint64_t stale_timeout_ns = 2000000000ULL;  ///< no position this long: input_stale
  std::uint64_t status_period_ns = 1000000000ULL;  ///< Heartbeat + Diagnostics period
  bool start_on_goal = true;                       ///< a Goal frame also acts as Command start
};

/// Node counters. They only go up (wrap at 2^32).
struct NodeStats {
  std::uint32_t ticks = 0;
  std::uint32_t frames_received = 0;   ///< every frame read from the bus
  std::uint32_t frames_malformed = 0;  ///< inbound ID, failed to decode or out of the grid
  std::uint32_t frames_dropped = 0;    ///< foreign ID or event queue full
  std::uint32_t unknown_ids = 0;       ///< the foreign-ID part of frames_dropped
  std::uint32_t queue_overruns = 0;    ///< the queue-full part of frames_dropped
  std::uint32_t out_of_range = 0;      ///< the outside-the-grid part of frames_malformed
  std::uint32_t counter_jumps = 0;     ///< rolling counter repeated or skipped
  std::uint32_t rx_overruns = 0;       ///< driver/kernel drops (CanBusState::rx_overflows)
  std::uint32_t rx_errors = 0;         ///< receive() returned an error
  std::uint32_t rx_budget_hits = 0;    ///< ticks that stopped at max_rx_frames_per_tick
  std::uint32_t error_frames = 0;      ///< controller error frames read
  std::uint32_t bus_off_events = 0;    ///< transitions into bus-off
  std::uint32_t error_passive_events = 0;
  std::uint32_t unsupported = 0;  ///< valid messages the planner cannot apply
  std::uint32_t events_applied = 0;
  std::uint32_t tx_frames = 0;         ///< frames the bus accepted
  std::uint32_t tx_deferred = 0;       ///< sends refused (full/bus-off), retried next tick
  std::uint32_t tx_errors = 0;         ///< sends that failed otherwise (also retried)
  std::uint32_t plans_published = 0;   ///< headers started
  std::uint32_t plans_completed = 0;   ///< last waypoint sent
  std::uint32_t plans_preempted = 0;   ///< publication cut short by a newer plan
  std::uint32_t paths_too_long = 0;    ///< paths beyond the node's path capacity
  std::uint32_t clock_jumps_back = 0;  ///< hal::Clock went backwards (timers re-based)
  std::uint64_t expansions = 0;        ///< planner expansions, total
  std::uint32_t last_step_us = 0;      ///< duration of the last planner step
};

/// Work units one occupancy change costs in NodeConfig::cell_budget_per_tick.
/// (A change re-derives the threat of the cells within r_max and re-queues
/// their vertices: on the order of 10^4 edge costs in 3D, 50-250 us on a PC.)
inline constexpr std::uint32_t kCellChangeCost = 64;

/// Stable lower-case name ("path_valid") of a heartbeat state. O(1).
[[nodiscard]] const char* planner_state_name(PlannerState state) noexcept;

/// A bounded log line built without printf (the node has no stdio).
class LogLine {
 public:
  static constexpr std::size_t kMax = 120;
  LogLine& str(const char* s) noexcept;
  LogLine& num(std::uint64_t v) noexcept;
  LogLine& cell(const Cell& c) noexcept;
  [[nodiscard]] const char* c_str() const noexcept { return buf_; }

 private:
  char buf_[kMax] = {};
  std::size_t len_ = 0;
};

namespace detail {

/// Whether the planner's cost model has a (possibly per-cell) current field.
template <class P, class = void>
struct HasCurrentField : std::false_type {};
template <class P>
struct HasCurrentField<P,
                       std::void_t<decltype(std::declval<const P&>().cost().current().uniform())>>
    : std::true_type {};

}  // namespace detail

/// kQueueCapacity: decoded events waiting to be applied. kMaxPathCells:
/// the longest plan the node can publish (it keeps a copy while sending, so
/// a replan never mixes two paths in one publication; 6 bytes per cell).
template <class Planner, std::size_t kQueueCapacity = 64, std::size_t kMaxPathCells = 4096>
class PlannerNode {
  static_assert(kMaxPathCells >= 1 && kMaxPathCells <= 65535, "waypoint sequence is 16 bit");

 public:
  static constexpr int kDim = Planner::GridType::kMoves == 8 ? 2 : 3;
  using M = Moves<kDim>;

  PlannerNode(hal::CanBus& bus, const hal::Clock& clock, hal::LogSink& log, Planner& planner,
              const NodeConfig& config = NodeConfig{}) noexcept
      : bus_(bus), clock_(clock), log_(log), planner_(planner), config_(config) {}
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  /// Arena bytes init() takes: one bit per grid cell (the static map).
  [[nodiscard]] static std::size_t bytes_required(const Planner& planner) noexcept {
    return arena_bytes_for<std::uint64_t>(words_for(planner.grid().dims()));
  }

  /// Call once the planner is init()ed and the static (scenario) map is in:
  /// remembers which cells are blocked now, so that CAN "clear" never frees
  /// them. Starts the clocks (uptime, stale timer, status period).
  /// kCapacityExceeded for a short arena. O(cells).
  [[nodiscard]] Status init(Arena& arena) noexcept {
    const Dims& d = planner_.grid().dims();
    const std::size_t words = words_for(d);
    static_mask_ = arena.take<std::uint64_t>(words);
    if (static_mask_ == nullptr) return Status::kCapacityExceeded;
    for (std::size_t w = 0; w < words; ++w) static_mask_[w] = 0;
    for (std::int32_t z = 0; z < d.depth; ++z) {
      for (std::int32_t y = 0; y < d.height; ++y) {
        for (std::int32_t x = 0; x < d.width; ++x) {
          const Cell c{x, y, z};
          if (planner_.grid().at(c) == Occupancy::kBlocked) {
            const std::size_t i = linear(c);
            static_mask_[i / 64U] |= std::uint64_t{1} << (i % 64U);
          }
        }
      }
    }
    start_ns_ = clock_.now_ns();
    last_now_ns_ = start_ns_;
    last_position_ns_ = start_ns_;
    next_status_ns_ = start_ns_;
    last_bus_ = bus_.state();
    ready_ = true;
    return Status::kOk;
  }

  /// Goal or start known before any CAN traffic (e.g. from the scenario).
  /// Same checks as the CAN frames. kOutOfRange outside the grid.
  [[nodiscard]] Status set_goal(const Cell& goal) noexcept {
    if (!planner_.grid().in_bounds(goal)) return Status::kOutOfRange;
    apply_goal(goal);
    return Status::kOk;
  }
  [[nodiscard]] Status set_position(const Cell& cell, int heading = Planner::kNoHeading) noexcept {
    if (!planner_.grid().in_bounds(cell)) return Status::kOutOfRange;
    if (heading < 0 || heading > Planner::kNoHeading) return Status::kInvalidArgument;
    last_position_ns_ = now_ns();
    apply_position(cell, heading);
    return Status::kOk;
  }
  /// As Command start / stop.
  void start() noexcept { activate(); }
  void stop() noexcept { active_ = false; }

  /// One bounded slice of work (see the file comment). Precondition: init().
  void tick() noexcept {
    AUVPLAN_ASSERT(ready_);
    ++stats_.ticks;
    const std::uint64_t now = now_ns();
    poll_bus_state();
    receive_frames(now);
    apply_events();
    run_planner();
    update_state(now_ns());
    transmit(now_ns());
  }

  [[nodiscard]] const NodeStats& stats() const noexcept { return stats_; }
  [[nodiscard]] PlannerState state() const noexcept { return state_; }
  [[nodiscard]] const NodeConfig& config() const noexcept { return config_; }
  [[nodiscard]] std::uint16_t plan_id() const noexcept { return plan_id_; }
  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] bool publishing() const noexcept { return pub_active_; }
  [[nodiscard]] std::size_t queued_events() const noexcept { return queue_.size(); }
  [[nodiscard]] bool box_in_progress() const noexcept { return job_.active; }
  /// The plan being (or last) published: cells 0..published_size()-1.
  [[nodiscard]] std::uint32_t published_size() const noexcept { return pub_size_; }
  [[nodiscard]] Cell published_cell(std::uint32_t k) const noexcept {
    AUVPLAN_ASSERT(k < pub_size_);
    return Cell{pub_path_[k].x, pub_path_[k].y, pub_path_[k].z};
  }

 private:
  struct Event {
    InboundMessage msg;
  };

  // An obstacle box (or the whole grid, for Command clear) being applied.
  struct BoxJob {
    bool active = false;
    bool block = false;
    Cell lo, hi, at;
  };

  static std::size_t words_for(const Dims& d) noexcept {
    const std::size_t cells = static_cast<std::size_t>(d.width) *
                              static_cast<std::size_t>(d.height) *
                              static_cast<std::size_t>(d.depth);
    return cells / 64U + 1U;
  }
  std::size_t linear(const Cell& c) const noexcept {
    const Dims& d = planner_.grid().dims();
    return static_cast<std::size_t>(c.x) +
           static_cast<std::size_t>(d.width) *
               (static_cast<std::size_t>(c.y) +
                static_cast<std::size_t>(d.height) * static_cast<std::size_t>(c.z));
  }
  bool is_static(const Cell& c) const noexcept {
    const std::size_t i = linear(c);
    return ((static_mask_[i / 64U] >> (i % 64U)) & 1U) != 0U;
  }
  static Cell to_cell(const CanCell& c) noexcept { return Cell{c.x, c.y, c.z}; }
  bool in_grid(const CanCell& c) const noexcept { return planner_.grid().in_bounds(to_cell(c)); }

  // hal::Clock promises monotonic time. If a port breaks the promise (a wall
  // clock, a wrapped hardware timer), the node's timestamps move back by the
  // jump, so that the status period, the stale timeout and the uptime go on
  // from the new time instead of waiting for the clock to catch up. O(1).
  std::uint64_t now_ns() noexcept {
    const std::uint64_t t = clock_.now_ns();
    if (t < last_now_ns_) {
      const std::uint64_t back = last_now_ns_ - t;
      ++stats_.clock_jumps_back;
      for (std::uint64_t* p :
           {&start_ns_, &last_position_ns_, &last_position_rx_ns_, &next_status_ns_}) {
        *p = *p > back ? *p - back : 0U;
      }
      log_.write(hal::LogLevel::kWarn, "node: clock went backwards, timers re-based");
    }
    last_now_ns_ = t;
    return t;
  }

  void log_line(hal::LogLevel level, const LogLine& line) noexcept {
    log_.write(level, line.c_str());
  }

  // ---- 1. bus state ---------------------------------------------------------
  void poll_bus_state() noexcept {
    const hal::CanBusState s = bus_.state();
    if (s.rx_overflows > last_bus_.rx_overflows)
      stats_.rx_overruns += s.rx_overflows - last_bus_.rx_overflows;
    if (s.bus_off && !last_bus_.bus_off) {
      ++stats_.bus_off_events;
      log_.write(hal::LogLevel::kWarn, "node: CAN bus-off, sending paused");
    } else if (!s.bus_off && last_bus_.bus_off) {
      log_.write(hal::LogLevel::kInfo, "node: CAN bus recovered");
      rx_counters_.reset();  // the senders may have restarted too
      if (pub_active_ || pub_size_ != 0U)
        restart_publication();  // frames queued before bus-off may be lost
    }
    if (s.error_passive && !last_bus_.error_passive) {
      ++stats_.error_passive_events;
      log_.write(hal::LogLevel::kWarn, "node: CAN error-passive");
    }
    last_bus_ = s;
  }

  // ---- 2. receive -------------------------------------------------------------
  void receive_frames(std::uint64_t now) noexcept {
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
      ingest(rx.frame, now);
    }
    if (n == config_.max_rx_frames_per_tick) ++stats_.rx_budget_hits;
  }

  void ingest(const hal::CanFrame& frame, std::uint64_t now) noexcept {
    if ((frame.flags & hal::CanFrame::kError) != 0U) {
      ++stats_.error_frames;  // state() carries the meaning
      return;
    }
    Event ev;
    const DecodeStatus ds = decode_inbound(frame, ev.msg);
    if (ds != DecodeStatus::kOk) {
      MessageKind kind = MessageKind::kCommand;
      if (message_kind_from_id(frame.id, kind) && is_inbound(kind)) {
        ++stats_.frames_malformed;
      } else {
        ++stats_.frames_dropped;
        ++stats_.unknown_ids;
      }
      return;
    }
    if (!in_range(ev.msg)) {
      ++stats_.frames_malformed;
      ++stats_.out_of_range;
      return;
    }
    const CounterCheck cc = rx_counters_.check(ev.msg.kind, ev.msg.counter);
    if (cc == CounterCheck::kJump || cc == CounterCheck::kRepeated) ++stats_.counter_jumps;
    if (ev.msg.kind == MessageKind::kVehiclePosition) last_position_rx_ns_ = now;
    if (!queue_.push(ev)) {
      ++stats_.frames_dropped;
      ++stats_.queue_overruns;
    }
  }

  static bool is_inbound(MessageKind k) noexcept {
    return k == MessageKind::kCommand || k == MessageKind::kVehiclePosition ||
           k == MessageKind::kObstacleReport || k == MessageKind::kGoal ||
           k == MessageKind::kCurrentMeasurement;
  }

  // Cells must lie in the planner's grid (the codec only checks the bus
  // limits); the heading must be a move of this grid (no dz in 2D).
  bool in_range(const InboundMessage& m) const noexcept {
    switch (m.kind) {
      case MessageKind::kVehiclePosition: {
        const VehiclePositionMsg& p = m.msg.position;
        if (!in_grid(p.cell)) return false;
        return !p.has_heading() || M::index_of(p.heading_dx, p.heading_dy, p.heading_dz) >= 0;
      }
      case MessageKind::kObstacleReport:
        return in_grid(m.msg.obstacle.min) && in_grid(m.msg.obstacle.max);
      case MessageKind::kGoal: return in_grid(m.msg.goal.cell);
      case MessageKind::kCurrentMeasurement:
        return m.msg.current.scope == CurrentScope::kUniform || in_grid(m.msg.current.cell);
      default: return true;
    }
  }

  // ---- 3. apply -----------------------------------------------------------------
  void apply_events() noexcept {
    std::uint32_t budget = config_.cell_budget_per_tick;
    // each pass either pops an event or returns: bounded by the queue size
    for (std::size_t guard = 0; guard <= kQueueCapacity; ++guard) {
      if (job_.active) {
        run_job(budget);
        if (job_.active) return;  // out of budget: the rest waits for the next tick
      }
      Event ev;
      if (!queue_.pop(ev)) return;
      ++stats_.events_applied;
      apply(ev.msg);
    }
  }

  void apply(const InboundMessage& m) noexcept {
    switch (m.kind) {
      case MessageKind::kCommand: apply_command(m.msg.command.command); break;
      case MessageKind::kVehiclePosition: {
        const VehiclePositionMsg& p = m.msg.position;
        const int h = p.has_heading() ? M::index_of(p.heading_dx, p.heading_dy, p.heading_dz)
                                      : Planner::kNoHeading;
        last_position_ns_ = last_position_rx_ns_;
        apply_position(to_cell(p.cell), h);
        break;
      }
      case MessageKind::kObstacleReport: {
        const ObstacleReportMsg& o = m.msg.obstacle;
        job_.active = true;
        job_.block = o.action == ObstacleAction::kAppear;
        job_.lo = to_cell(o.min);
        job_.hi = to_cell(o.max);
        job_.at = job_.lo;
        break;
      }
      case MessageKind::kGoal: {
        apply_goal(to_cell(m.msg.goal.cell));
        if (config_.start_on_goal) activate();
        break;
      }
      case MessageKind::kCurrentMeasurement: apply_current(m.msg.current); break;
      default: break;
    }
  }

  void apply_command(CommandType c) noexcept {
    switch (c) {
      case CommandType::kStart: activate(); break;
      case CommandType::kStop:
        active_ = false;
        log_.write(hal::LogLevel::kInfo, "node: stop");
        break;
      case CommandType::kClear: {
        // every cell blocked over CAN (i.e. not in the static map) is freed
        const Dims& d = planner_.grid().dims();
        job_.active = true;
        job_.block = false;
        job_.lo = Cell{0, 0, 0};
        job_.hi = Cell{d.width - 1, d.height - 1, d.depth - 1};
        job_.at = job_.lo;
        log_.write(hal::LogLevel::kInfo, "node: clear CAN obstacles");
        break;
      }
      case CommandType::kReplan:
        planner_.restart();
        needs_step_ = true;
        force_publish_ = true;
        log_.write(hal::LogLevel::kInfo, "node: replan from scratch");
        break;
    }
  }

  void activate() noexcept {
    if (!active_) log_.write(hal::LogLevel::kInfo, "node: start");
    active_ = true;
    needs_step_ = true;
  }

  void apply_goal(const Cell& goal) noexcept {
    if (has_goal_ && goal == goal_) return;
    if (planner_.set_goal(goal) != Status::kOk) {
      ++stats_.unsupported;
      return;
    }
    goal_ = goal;
    has_goal_ = true;
    needs_step_ = true;
    force_publish_ = true;
    log_line(hal::LogLevel::kInfo, LogLine().str("node: goal ").cell(goal));
  }

  void apply_position(const Cell& cell, int heading) noexcept {
    if (has_position_ && cell == position_ && heading == heading_) return;
    if (planner_.set_start(cell, heading) != Status::kOk) {
      ++stats_.unsupported;
      return;
    }
    position_ = cell;
    heading_ = heading;
    has_position_ = true;
    needs_step_ = true;
  }

  void apply_current(const CurrentMeasurementMsg& c) noexcept {
    if constexpr (detail::HasCurrentField<Planner>::value) {
      const Vec3 w(static_cast<double>(c.u_m_s), static_cast<double>(c.v_m_s),
                   static_cast<double>(c.w_m_s));
      const bool uniform = planner_.cost().current().uniform();
      Status st = Status::kInvalidArgument;
      if (c.scope == CurrentScope::kCell && !uniform) st = planner_.set_current(to_cell(c.cell), w);
      if (c.scope == CurrentScope::kUniform && uniform) st = planner_.set_uniform_current(w);
      if (st == Status::kOk) {
        needs_step_ = true;
        return;
      }
    } else {
      (void)c;
    }
    ++stats_.unsupported;  // scope and field kind differ, or no current field
  }

  // Visits box cells in x, y, z order from job_.at; stops when the budget
  // is spent. Each visited cell costs >= 1, so the loop is bounded by it.
  void run_job(std::uint32_t& budget) noexcept {
    while (budget > 0U) {
      const Cell c = job_.at;
      std::uint32_t cost = 1;
      const bool blocked = planner_.grid().at(c) == Occupancy::kBlocked;
      if (job_.block != blocked && (job_.block || !is_static(c))) {
        (void)planner_.set_blocked(c, job_.block);
        needs_step_ = true;
        cost = kCellChangeCost;
      }
      budget = budget > cost ? budget - cost : 0U;
      if (!advance(job_)) {
        job_.active = false;
        return;
      }
    }
  }

  static bool advance(BoxJob& j) noexcept {
    if (j.at.x < j.hi.x) {
      ++j.at.x;
      return true;
    }
    j.at.x = j.lo.x;
    if (j.at.y < j.hi.y) {
      ++j.at.y;
      return true;
    }
    j.at.y = j.lo.y;
    if (j.at.z < j.hi.z) {
      ++j.at.z;
      return true;
    }
    return false;
  }

  // ---- 4. plan --------------------------------------------------------------------
  void run_planner() noexcept {
    if (!active_ || !has_goal_ || !has_position_ || !needs_step_ || job_.active) return;
    const std::uint64_t t0 = now_ns();
    const Status st = planner_.step(config_.max_expansions_per_tick);
    const std::uint64_t t1 = now_ns();
    const std::uint64_t us = t1 >= t0 ? (t1 - t0) / 1000U : 0U;
    stats_.last_step_us = us > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(us);
    stats_.expansions += planner_.stats().search.last_step_expansions;
    last_step_ = st;
    if (st == Status::kInProgress) return;
    needs_step_ = false;
    if (st == Status::kOk) consider_publishing();
  }

  // A new path is published unless it is the tail of the published one (the
  // vehicle moved along the plan); replan and goal changes always publish.
  void consider_publishing() noexcept {
    const std::uint32_t n = planner_.path_size();
    if (n > kMaxPathCells) {
      ++stats_.paths_too_long;
      too_long_ = true;
      return;
    }
    too_long_ = false;
    if (!force_publish_ && n <= pub_size_ && n != 0U) {
      const std::uint32_t off = pub_size_ - n;
      bool tail = true;
      for (std::uint32_t k = 0; k < n && tail; ++k)
        tail = same(pub_path_[off + k], planner_.path_cell(k));
      if (tail) return;
    }
    force_publish_ = false;
    if (pub_active_) ++stats_.plans_preempted;
    for (std::uint32_t k = 0; k < n; ++k) {
      const Cell c = planner_.path_cell(k);
      pub_path_[k] = CanCell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                             static_cast<std::uint16_t>(c.z)};
    }
    pub_size_ = n;
    pub_cost_ = planner_.start_cost();
    plan_id_ = static_cast<std::uint16_t>(plan_id_ == 0xFFFFU ? 1U : plan_id_ + 1U);
    ++stats_.plans_published;
    restart_publication();
    log_line(
        hal::LogLevel::kInfo,
        LogLine().str("node: plan ").num(plan_id_).str(", ").num(n).str(" cells, to ").cell(goal_));
  }

  static bool same(const CanCell& a, const Cell& b) noexcept {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }

  void restart_publication() noexcept {
    pub_active_ = pub_size_ != 0U;
    pub_next_ = -1;  // header first
  }

  void update_state(std::uint64_t now) noexcept {
    PlannerState s = PlannerState::kIdle;
    if (active_ && has_goal_) {
      if (now - last_position_ns_ > config_.stale_timeout_ns) {
        s = PlannerState::kInputStale;
      } else if (too_long_) {
        s = PlannerState::kCapacityExceeded;
      } else if (!has_position_ || needs_step_ || job_.active) {
        s = PlannerState::kPlanning;
      } else {
        s = state_of(last_step_);
      }
    }
    if (s != state_) {
      log_line(hal::LogLevel::kInfo, LogLine().str("node: state ").str(planner_state_name(s)));
      state_ = s;
    }
  }

  static PlannerState state_of(Status st) noexcept {
    switch (st) {
      case Status::kOk: return PlannerState::kPathValid;
      case Status::kInProgress: return PlannerState::kPlanning;
      case Status::kNoPath: return PlannerState::kNoPath;
      case Status::kCapacityExceeded: return PlannerState::kCapacityExceeded;
      case Status::kStartBlocked: return PlannerState::kStartBlocked;
      case Status::kGoalBlocked: return PlannerState::kGoalBlocked;
      default: return PlannerState::kPlanning;
    }
  }

  // ---- 5. transmit ----------------------------------------------------------------
  enum StatusSlot : std::uint8_t {
    kSlotHeartbeat,
    kSlotRx,
    kSlotDrops,
    kSlotPlanner,
    kSlotTx,
    kSlotCount
  };

  void transmit(std::uint64_t now) noexcept {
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
      if (pub_next_ == static_cast<std::int32_t>(pub_size_)) {
        pub_active_ = false;
        ++stats_.plans_completed;
      }
    }
  }

  // Encodes with the message's next rolling counter and advances it only
  // when the bus took the frame, so retries never skip a counter value.
  template <class Msg>
  bool send_msg(Msg msg, MessageKind kind) noexcept {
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

  bool send_status(int slot) noexcept {
    switch (slot) {
      case kSlotHeartbeat: return send_msg(hb_, MessageKind::kHeartbeat);
      case kSlotRx: return send_msg(diag_rx_, MessageKind::kDiagnosticsRx);
      case kSlotDrops: return send_msg(diag_drops_, MessageKind::kDiagnosticsDrops);
      case kSlotPlanner: return send_msg(diag_planner_, MessageKind::kDiagnosticsPlanner);
      default: return send_msg(diag_tx_, MessageKind::kDiagnosticsTx);
    }
  }

  void snapshot_status(std::uint64_t now) noexcept {
    hb_.state = state_;
    hb_.uptime_s = static_cast<std::uint32_t>((now - start_ns_) / 1000000000ULL);
    hb_.plan_id = plan_id_;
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

  bool send_plan_frame() noexcept {
    if (pub_next_ < 0) {
      PlanHeaderMsg h;
      h.plan_id = plan_id_;
      h.waypoint_count = static_cast<std::uint16_t>(pub_size_);
      h.cost = pub_cost_ >= 0.0 ? pub_cost_ : 0.0;
      return send_msg(h, MessageKind::kPlanHeader);
    }
    WaypointMsg w;
    w.plan_id_low = static_cast<std::uint8_t>(plan_id_ & 0xFFU);
    w.sequence = static_cast<std::uint16_t>(pub_next_);
    w.cell = pub_path_[pub_next_];
    return send_msg(w, MessageKind::kWaypoint);
  }

  hal::CanBus& bus_;
  const hal::Clock& clock_;
  hal::LogSink& log_;
  Planner& planner_;
  NodeConfig config_;
  bool ready_ = false;

  std::uint64_t* static_mask_ = nullptr;
  EventQueue<Event, kQueueCapacity> queue_;
  BoxJob job_;
  CounterTracker rx_counters_;
  TxCounters tx_counters_;
  hal::CanBusState last_bus_;
  NodeStats stats_;

  bool active_ = false;
  bool has_goal_ = false;
  bool has_position_ = false;
  bool needs_step_ = false;
  bool force_publish_ = false;
  bool too_long_ = false;
  Cell goal_{};
  Cell position_{};
  int heading_ = Planner::kNoHeading;
  Status last_step_ = Status::kInProgress;
  PlannerState state_ = PlannerState::kIdle;

  std::uint64_t start_ns_ = 0;
  std::uint64_t last_position_ns_ = 0;     // when the applied position arrived
  std::uint64_t last_position_rx_ns_ = 0;  // when the latest queued one arrived
  std::uint64_t next_status_ns_ = 0;
  std::uint64_t last_now_ns_ = 0;  // latest clock reading (backward-jump check)

  // status values taken when due, sent (and retried) until the bus takes them
  HeartbeatMsg hb_;
  DiagnosticsRxMsg diag_rx_;
  DiagnosticsDropsMsg diag_drops_;
  DiagnosticsPlannerMsg diag_planner_;
  DiagnosticsTxMsg diag_tx_;
  bool status_ready_[kSlotCount] = {};

  // plan publication: a copy of the path, the next frame (-1 = header)
  CanCell pub_path_[kMaxPathCells] = {};
  std::uint32_t pub_size_ = 0;
  double pub_cost_ = 0.0;
  std::uint16_t plan_id_ = 0;
  bool pub_active_ = false;
  std::int32_t pub_next_ = -1;
};

}  // namespace auvplan::node
