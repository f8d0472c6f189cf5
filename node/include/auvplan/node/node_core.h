// The planner task without the planner type: CAN protocol, input slots and
// the obstacle FIFO, the tick's work budget, counters, state and the plan
// publisher. Compiled once (node/src/node_core.cpp); PlannerNode<Planner>
// (planner_node.h) is the thin adapter that gives it a planner through
// PlannerOps. hal interfaces only; no heap, exceptions, RTTI or stdio.
//
// One tick (NodeCore::tick), each phase with a named bound:
//   1. bus state into counters: O(1);
//   2. receive <= max_rx_frames_per_tick frames: decode, range-check, then
//      write a latest-value slot (position, goal, uniform current, run
//      request, clear / replan flags), the per-cell current table, or the
//      obstacle FIFO (overflow coalesced, see docs/node.md): O(frames);
//   3. apply under the work budget (docs/realtime.md): run request, clear
//      (a walk of the recorded CAN boxes, resumed across ticks), goal,
//      position, replan, currents (dead-band, rate limit), obstacle boxes
//      cell by cell (resumed across ticks); O(budget);
//   4. step the planner with what is left of the budget: O(budget);
//   5. send <= max_tx_frames_per_tick frames: status, then the plan.
#pragma once

#include <cstddef>
#include <cstdint>

#include <auvplan/core/geometry.h>
#include <auvplan/core/status.h>
#include <auvplan/hal/can_bus.h>
#include <auvplan/hal/clock.h>
#include <auvplan/hal/log.h>
#include <auvplan/node/can_codec.h>

namespace auvplan {
class Arena;
}

namespace auvplan::node {

/// The scenario's georeference as the node uses it for VehiclePositionLocal
/// and GoalLocal (docs/can_protocol.md "Local metres"): the centre of cell
/// (0, 0, 0) is at east = north = 0 and depth z0_depth; x east, y north,
/// z down (depth = z0_depth + z * depth_step). Plain metres: no geodesy.
struct NodeGeo {
  bool valid = false;       ///< false: local-metres frames are rejected
  double cell_size = 1.0;   ///< metres per cell horizontally, > 0
  double depth_step = 1.0;  ///< metres per z layer, > 0 (3D only)
  double z0_depth = 0.0;    ///< depth of layer z = 0, metres
};

/// The cell whose centre is nearest to (east, north, depth): per axis
/// q = east / cell_size (north, (depth - z0_depth) / depth_step) rounded to
/// the nearest integer, a half (a point on a cell boundary) going to the
/// larger index; z = 0 on a 2D grid (dim 2: depth ignored). False, with
/// `out` untouched, when geo is not valid or usable (sizes not > 0, not
/// finite), a value is NaN or the cell is outside `dims`. O(1).
[[nodiscard]] bool local_to_cell(const NodeGeo& geo, const Dims& dims, int dim, double east_m,
                                 double north_m, double depth_m, Cell& out) noexcept;

/// Per-tick budgets and timing. Defaults: docs/node.md and docs/realtime.md.
struct NodeConfig {
  std::uint32_t max_rx_frames_per_tick = 32;  ///< frames read per tick
  /// The tick's work budget in expansion-equivalents: the node's own work
  /// (box cells visited, cell changes, goal/current updates, plan copy) is
  /// charged first, in units derived at init() from r_max, dimension and
  /// headings; the rest goes to the planner's step(n).
  std::uint32_t max_expansions_per_tick = 2000;
  std::uint32_t max_tx_frames_per_tick = 32;       ///< frames sent per tick
  std::uint64_t stale_timeout_ns = 2000000000ULL;  ///< newest position older: input_stale
  std::uint64_t status_period_ns = 1000000000ULL;  ///< Heartbeat + Diagnostics period
  bool start_on_goal = true;                       ///< a Goal frame also acts as Command start
  /// Heartbeat Epoch (0..15; higher bits ignored): the run of the node
  /// process, from the port (docs/node.md "Restarts"). The PlanId sequence
  /// of every run starts at 1; the Epoch tells a receiver which run it is.
  std::uint8_t epoch = 0;
  /// A current measurement whose every component is within this of the value
  /// in force (m/s) changes nothing.
  double current_deadband_m_s = 0.02;
  /// At most one applied change per scope (uniform field; the batch of
  /// per-cell values) per this interval; newer values wait in their slot.
  std::uint64_t current_min_interval_ns = 1000000000ULL;
  /// Publish line-of-sight waypoints instead of every cell (docs/node.md
  /// "Waypoints"): from each kept waypoint the furthest of the next
  /// waypoint_span path cells that a straight segment reaches (segment_clear:
  /// free cells, corner rule, outside r_min) up to the first blocked sight
  /// line. A plan with more waypoints than the node holds goes out as cells.
  /// Worst case per new plan: cells x waypoint_span^2 / 2 segment-cell
  /// visits (about cells x span on open water), charged to the tick budget
  /// but done in the one tick that publishes (not sliced across ticks).
  bool publish_waypoints = false;
  std::uint32_t waypoint_span = 16;  ///< path cells scanned per waypoint, >= 2
  NodeGeo geo;                       ///< for the local-metres messages (invalid: they are rejected)
};

/// Node counters. They only go up (wrap at 2^32).
struct NodeStats {
  std::uint32_t ticks = 0;
  std::uint32_t frames_received = 0;      ///< every frame read from the bus
  std::uint32_t frames_malformed = 0;     ///< inbound ID, failed to decode or out of the grid
                                          ///< (also a local-metres frame without a georeference)
  std::uint32_t frames_dropped = 0;       ///< unknown_ids + queue_overruns + current_overruns
  std::uint32_t unknown_ids = 0;          ///< foreign IDs
  std::uint32_t queue_overruns = 0;       ///< obstacle reports that found the FIFO full
  std::uint32_t obstacles_coalesced = 0;  ///< ... merged into an overflow box (applied)
  std::uint32_t obstacles_dropped = 0;    ///< ... clears not mergeable exactly (not applied)
  std::uint32_t current_overruns = 0;     ///< per-cell currents for a new cell, table full
  std::uint32_t out_of_range = 0;         ///< the outside-the-grid part of frames_malformed
  std::uint32_t counter_jumps = 0;        ///< rolling counter repeated or skipped
  std::uint32_t rx_overruns = 0;          ///< driver/kernel drops (CanBusState::rx_overflows)
  std::uint32_t rx_errors = 0;            ///< receive() returned an error
  std::uint32_t rx_budget_hits = 0;       ///< ticks that stopped at max_rx_frames_per_tick
  std::uint32_t error_frames = 0;         ///< controller error frames read
  std::uint32_t bus_off_events = 0;       ///< transitions into bus-off
  std::uint32_t error_passive_events = 0;
  std::uint32_t unsupported = 0;         ///< valid messages the planner cannot apply
                                         ///< (also local-metres frames without a georeference)
  std::uint32_t events_applied = 0;      ///< slot values and obstacle boxes applied
  std::uint32_t currents_ignored = 0;    ///< within the dead-band of the value in force
  std::uint32_t tx_frames = 0;           ///< frames the bus accepted
  std::uint32_t tx_deferred = 0;         ///< sends refused (full/bus-off), retried next tick
  std::uint32_t tx_errors = 0;           ///< sends that failed otherwise (also retried)
  std::uint32_t plans_published = 0;     ///< headers started
  std::uint32_t plans_completed = 0;     ///< last waypoint sent
  std::uint32_t plans_preempted = 0;     ///< publication cut short by a newer plan
  std::uint32_t paths_too_long = 0;      ///< paths beyond the node's path capacity
  std::uint32_t waypoint_overflows = 0;  ///< waypoint plans sent as cells (too many waypoints)
  std::uint32_t clock_jumps_back = 0;    ///< hal::Clock went backwards (timers re-based)
  std::uint64_t expansions = 0;          ///< planner expansions, total
  std::uint64_t cells_visited = 0;       ///< box / clear cells the node walked
  std::uint64_t cells_changed = 0;       ///< cells whose occupancy the node changed
  std::uint64_t work_units = 0;          ///< budget units charged, total (docs/realtime.md)
  std::uint32_t last_step_us = 0;        ///< duration of the last planner step
  std::uint32_t max_call_us = 0;         ///< longest single planner call seen
  std::uint64_t planner_ns = 0;          ///< time inside timed planner calls, total
};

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

/// An inclusive box of cells with what happens to it.
struct ObstacleBox {
  Cell lo, hi;
  bool block = false;
};

/// What the node needs from a planner: plain function pointers over an
/// opaque context (filled by PlannerNode<Planner>), so that NodeCore is not
/// a template and makes no virtual call. Each bound is the planner's.
struct PlannerOps {
  void* ctx = nullptr;
  bool (*blocked)(const void* ctx, const Cell& c) = nullptr;
  Status (*set_blocked)(void* ctx, const Cell& c, bool blocked) = nullptr;
  Status (*set_goal)(void* ctx, const Cell& c) = nullptr;
  /// (dx, dy, dz) all 0: no heading.
  Status (*set_start)(void* ctx, const Cell& c, int dx, int dy, int dz) = nullptr;
  void (*restart)(void* ctx) = nullptr;
  /// Current field: 0 none, 1 uniform, 2 per cell.
  int (*current_kind)(const void* ctx) = nullptr;
  /// The value in force (uniform: `c` ignored), m/s.
  void (*current_at)(const void* ctx, const Cell& c, double out[3]) = nullptr;
  Status (*set_current)(void* ctx, bool uniform, const Cell& c, const double w[3]) = nullptr;
  Status (*step)(void* ctx, std::uint32_t max_expansions, std::uint32_t& expansions) = nullptr;
  std::uint32_t (*path_size)(const void* ctx) = nullptr;
  Cell (*path_cell)(const void* ctx, std::uint32_t k) = nullptr;
  double (*start_cost)(const void* ctx) = nullptr;
  /// Whether the vehicle may fly straight from the centre of a to that of b
  /// (core segment_clear, or the grid's free-cell and corner rule for a
  /// planner without a threat term). O(|b - a|_1).
  bool (*segment_clear)(const void* ctx, const Cell& a, const Cell& b) = nullptr;
};

/// Work units (1 = one edge-cost evaluation or one cell visited) derived
/// from the planner at init (docs/realtime.md). All >= 1.
struct WorkCosts {
  std::uint32_t per_expansion = 1;     ///< one step(n) unit
  std::uint32_t per_cell_change = 1;   ///< one set_blocked() that changes a cell
  std::uint32_t per_current_cell = 1;  ///< one per-cell current change
  std::uint32_t per_restart = 1;       ///< set_goal / uniform current / replan (O(1) + sliced)
};

/// Storage the adapter owns (sized by its template arguments).
struct NodeStorage {
  ObstacleBox* obstacles = nullptr;  ///< obstacle FIFO
  std::uint32_t obstacle_capacity = 0;
  CanCell* path = nullptr;  ///< copy of the plan being published
  std::uint32_t path_capacity = 0;
  std::uint16_t* waypoints = nullptr;  ///< indices into path of the published waypoints
  std::uint32_t waypoint_capacity = 0;
};

class NodeCore {
 public:
  /// Per-cell current measurements waiting (newest per cell wins).
  static constexpr std::uint32_t kCurrentCells = 16;
  /// CAN-blocked boxes remembered for Command clear (merged when full).
  static constexpr std::uint32_t kRecordBoxes = 32;

  NodeCore(hal::CanBus& bus, const hal::Clock& clock, hal::LogSink& log, const NodeConfig& config,
           const NodeStorage& storage) noexcept;
  NodeCore(const NodeCore&) = delete;
  NodeCore& operator=(const NodeCore&) = delete;

  /// Arena bytes init() takes: one bit per grid cell (the static map).
  [[nodiscard]] static std::size_t bytes_required(const Dims& dims) noexcept;

  /// Takes the static-map mask from `arena` (all clear); then mark_static()
  /// each blocked cell and start(). kCapacityExceeded for a short arena;
  /// kInvalidArgument for a valid config.geo whose sizes are not > 0 and
  /// finite. O(cells).
  [[nodiscard]] Status init(Arena& arena, const Dims& dims, int dim, const PlannerOps& ops,
                            const WorkCosts& costs) noexcept;
  /// Remembers `c` as a static (scenario) obstacle: CAN never frees it. O(1).
  void mark_static(const Cell& c) noexcept;
  /// Starts the clocks (uptime, stale timer, status period). O(1).
  void start_clocks() noexcept;

  /// Goal or start known before any CAN traffic; same checks as the frames.
  [[nodiscard]] Status set_goal(const Cell& goal) noexcept;
  [[nodiscard]] Status set_position(const Cell& cell, int dx, int dy, int dz) noexcept;
  void start() noexcept { activate(); }
  void stop() noexcept { active_ = false; }

  /// One bounded slice of work (file comment). Precondition: init().
  void tick() noexcept;

  [[nodiscard]] const NodeStats& stats() const noexcept { return stats_; }
  /// Restarts the max_call_us peak (benchmarks measure it per phase). O(1).
  void reset_peaks() noexcept { stats_.max_call_us = 0; }
  [[nodiscard]] PlannerState state() const noexcept { return state_; }
  [[nodiscard]] const NodeConfig& config() const noexcept { return config_; }
  [[nodiscard]] const WorkCosts& work_costs() const noexcept { return costs_; }
  [[nodiscard]] std::uint16_t plan_id() const noexcept { return plan_id_; }
  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] bool publishing() const noexcept { return pub_active_; }
  /// Obstacle reports waiting (FIFO plus pending overflow boxes).
  [[nodiscard]] std::size_t queued_events() const noexcept;
  /// An obstacle box or a clear walk is half done.
  [[nodiscard]] bool box_in_progress() const noexcept { return job_.active; }
  [[nodiscard]] bool clear_in_progress() const noexcept { return job_.active && job_.clear; }
  [[nodiscard]] std::uint32_t published_size() const noexcept { return pub_size_; }
  [[nodiscard]] Cell published_cell(std::uint32_t k) const noexcept;
  /// Frames of the plan being (or last) published after its header: the
  /// waypoints in waypoint mode, else published_size(). O(1).
  [[nodiscard]] std::uint32_t published_frames() const noexcept {
    return wp_mode_ ? wp_count_ : pub_size_;
  }
  /// Cell of Waypoint frame k (k < published_frames()). O(1).
  [[nodiscard]] Cell published_frame_cell(std::uint32_t k) const noexcept;

 private:
  struct Job {
    bool active = false;
    bool clear = false;  ///< walking the record (Command clear)
    std::uint32_t record_at = 0;
    ObstacleBox box;
    Cell at;
  };
  struct CellCurrent {
    Cell cell;
    double w[3];
  };
  enum class RunRequest : std::uint8_t { kNone, kStart, kStop };

  std::uint64_t now_ns() noexcept;
  std::uint64_t stamp(const hal::RxFrame& rx, std::uint64_t now) const noexcept;
  void poll_bus_state() noexcept;
  void receive_frames(std::uint64_t now) noexcept;
  void ingest(const hal::RxFrame& rx, std::uint64_t now) noexcept;
  bool localise(InboundMessage& m) noexcept;
  bool in_range(const InboundMessage& m) const noexcept;
  bool in_grid(const CanCell& c) const noexcept;
  void slot(const InboundMessage& m, std::uint64_t rx_ns) noexcept;
  void queue_obstacle(const ObstacleBox& b) noexcept;
  bool flush_overflow() noexcept;
  bool push_box(const ObstacleBox& b) noexcept;
  bool pop_box(ObstacleBox& b) noexcept;
  void record_box(const ObstacleBox& b) noexcept;
  void apply_slots(std::uint64_t now) noexcept;
  void apply_current_slots(std::uint64_t now) noexcept;
  bool current_changed(bool uniform, const Cell& c, const double w[3]) const noexcept;
  void apply_goal(const Cell& goal) noexcept;
  void apply_position(const Cell& c, int dx, int dy, int dz) noexcept;
  void activate() noexcept;
  void apply_obstacles() noexcept;
  bool run_job() noexcept;
  bool charge(std::uint64_t units) noexcept;
  std::uint64_t timed_call_end(std::uint64_t t0) noexcept;
  void run_planner() noexcept;
  void consider_publishing() noexcept;
  void announce_plan() noexcept;
  void restart_publication() noexcept;
  bool run_prune() noexcept;
  void continue_prune() noexcept;
  bool still_on_waypoints(std::uint32_t n) noexcept;
  void update_state(std::uint64_t now) noexcept;
  void transmit(std::uint64_t now) noexcept;
  template <class Msg>
  bool send_msg(Msg msg, MessageKind kind) noexcept;
  bool send_status(int slot) noexcept;
  void snapshot_status(std::uint64_t now) noexcept;
  bool send_plan_frame() noexcept;
  std::size_t linear(const Cell& c) const noexcept;
  bool is_static(const Cell& c) const noexcept;
  void log_line(hal::LogLevel level, const LogLine& line) noexcept;

  hal::CanBus& bus_;
  const hal::Clock& clock_;
  hal::LogSink& log_;
  NodeConfig config_;
  NodeStorage storage_;
  PlannerOps ops_;
  WorkCosts costs_;
  Dims dims_{};
  int dim_ = 3;
  bool ready_ = false;
  std::uint64_t* static_mask_ = nullptr;

  // ---- inputs: latest-value slots, the per-cell current table, the FIFO
  RunRequest run_request_ = RunRequest::kNone;
  bool clear_pending_ = false;
  bool replan_pending_ = false;
  bool goal_pending_ = false;
  Cell goal_slot_{};
  bool position_pending_ = false;
  Cell position_slot_{};
  std::int8_t heading_slot_[3] = {};
  bool uniform_pending_ = false;
  double uniform_slot_[3] = {};
  CellCurrent cell_currents_[kCurrentCells] = {};
  std::uint32_t cell_current_count_ = 0;
  std::uint32_t local_rejects_ = 0;  ///< local-metres frames rejected (log rate limit)
  std::uint32_t fifo_head_ = 0;
  std::uint32_t fifo_size_ = 0;
  bool overflow_[2] = {};        ///< [0] clear, [1] appear: a pending overflow box
  ObstacleBox overflow_box_[2];  ///< applied clear first, then appear
  ObstacleBox record_[kRecordBoxes];
  std::uint32_t record_count_ = 0;
  Job job_;

  CounterTracker rx_counters_;
  TxCounters tx_counters_;
  hal::CanBusState last_bus_;
  NodeStats stats_;
  std::uint64_t budget_ = 0;  ///< units left in this tick
  bool fresh_tick_ = true;    ///< no cell or current change yet this tick

  bool active_ = false;
  bool has_goal_ = false;
  bool has_position_ = false;
  bool needs_step_ = false;
  bool force_publish_ = false;
  bool too_long_ = false;
  Cell goal_{};
  Cell position_{};
  int heading_[3] = {};
  Status last_step_ = Status::kInProgress;
  PlannerState state_ = PlannerState::kIdle;

  std::uint64_t start_ns_ = 0;
  std::uint64_t position_rx_ns_ = 0;  ///< kernel receive time of the newest position
  std::uint64_t next_status_ns_ = 0;
  std::uint64_t uniform_applied_ns_ = 0;
  std::uint64_t cells_applied_ns_ = 0;
  bool uniform_ever_ = false;
  bool cells_ever_ = false;
  std::uint64_t last_now_ns_ = 0;

  HeartbeatMsg hb_;
  DiagnosticsRxMsg diag_rx_;
  DiagnosticsDropsMsg diag_drops_;
  DiagnosticsPlannerMsg diag_planner_;
  DiagnosticsTxMsg diag_tx_;
  bool status_ready_[5] = {};

  std::uint32_t pub_size_ = 0;
  double pub_cost_ = 0.0;
  std::uint16_t plan_id_ = 0;
  bool pub_active_ = false;
  std::int32_t pub_next_ = -1;
  bool wp_mode_ = false;  ///< the published plan is waypoints
  std::uint32_t wp_count_ = 0;
  /// Waypoint pruning of the copied path, resumable across ticks: segment
  /// a -> j is tested next, best is the furthest clear j so far, count
  /// waypoints are kept. The plan is announced when it ends.
  struct Prune {
    bool active = false;
    std::uint32_t a = 0;
    std::uint32_t j = 0;
    std::uint32_t best = 0;
    std::uint32_t count = 0;
  };
  Prune prune_;
  std::uint64_t prune_forced_tick_ = 0;  ///< the tick that spent its one over-budget test
};

}  // namespace auvplan::node
