// The planner task: CAN in, planner work in bounded slices, plans and status
// out. Portable (hal interfaces only), no heap, no exceptions, no RTTI.
//
//   GridPlanner<3, CostModel<3>> planner;   // init()ed, static map loaded
//   PlannerNode<decltype(planner)> node(bus, clock, log, planner, NodeConfig{});
//   node.init(arena);                       // snapshot of the static map
//   every tick_ms: node.tick();
//
// PlannerNode is a thin adapter: the protocol, slots, obstacle FIFO, work
// budget, counters, state and publisher are NodeCore (node_core.h, compiled
// once); this template gives it the planner through PlannerOps (plain
// function pointers) and derives the work costs from the planner's r_max,
// dimension and headings (docs/realtime.md). The four planner types the
// library ships are instantiated in node/src/planner_node.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/current_field.h>
#include <auvplan/core/geometry.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>
#include <auvplan/core/waypoints.h>
#include <auvplan/node/node_core.h>
#include <auvplan/node/planner_traits.h>

namespace auvplan::node {

/// kQueueCapacity: obstacle reports waiting (the FIFO; positions, goals,
/// currents and commands have slots). kMaxPathCells: the longest plan the
/// node can publish (a copy is kept while sending; 6 bytes per cell).
/// kMaxWaypoints: the most waypoints a plan published in waypoint mode
/// (NodeConfig::publish_waypoints) may have; 2 bytes each.
template <class Planner, std::size_t kQueueCapacity = 64, std::size_t kMaxPathCells = 4096,
          std::size_t kMaxWaypoints = 1024>
class PlannerNode {
  static_assert(kQueueCapacity >= 1, "the obstacle FIFO holds at least one report");
  static_assert(kMaxPathCells >= 1 && kMaxPathCells <= 65535, "waypoint sequence is 16 bit");
  static_assert(kMaxWaypoints >= 1 && kMaxWaypoints <= 65535, "waypoint sequence is 16 bit");

 public:
  static constexpr int kDim = Planner::GridType::kMoves == 8 ? 2 : 3;
  using M = Moves<kDim>;

  PlannerNode(hal::CanBus& bus, const hal::Clock& clock, hal::LogSink& log, Planner& planner,
              const NodeConfig& config = NodeConfig{}) noexcept
      : planner_(planner),
        core_(bus, clock, log, config,
              NodeStorage{obstacles_, static_cast<std::uint32_t>(kQueueCapacity), path_,
                          static_cast<std::uint32_t>(kMaxPathCells), waypoints_,
                          static_cast<std::uint32_t>(kMaxWaypoints)}) {}
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  /// Arena bytes init() takes: one bit per grid cell (the static map). O(1).
  [[nodiscard]] static std::size_t bytes_required(const Planner& planner) noexcept {
    return NodeCore::bytes_required(planner.grid().dims());
  }

  /// Work units per operation for this planner (docs/realtime.md). With
  /// R = ceil(r_max) (0 without a threat term), H headings per cell and M
  /// moves: an expansion M. A planner that queues its change work for
  /// step(n) (DefersChanges): a cell change or a per-cell current 3^dim
  /// marks, the rest is paid inside step(n). Otherwise the work happens in
  /// the call: a cell change (2R+1)^dim field cells plus (2R+3)^dim * H
  /// re-derived states of M edges each; a per-cell current (M+1) * H * M. O(1).
  [[nodiscard]] static WorkCosts work_costs(const Planner& planner) noexcept {
    std::uint32_t r = 0;
    if constexpr (detail::HasThreat<Planner>::value) {
      const double r_max = planner.cost().params().r_max;
      while (static_cast<double>(r) < r_max && r < 64U) ++r;
    } else {
      (void)planner;
    }
    const std::uint32_t moves = static_cast<std::uint32_t>(Planner::GridType::kMoves);
    const std::uint32_t headings = static_cast<std::uint32_t>(Planner::Graph::kHeadings);
    const auto pow_dim = [](std::uint32_t side) {
      return kDim == 2 ? side * side : side * side * side;
    };
    WorkCosts c;
    c.per_expansion = moves;
    c.per_restart = moves;
    if constexpr (detail::DefersChanges<Planner>::value) {
      c.per_cell_change = pow_dim(3U);
      c.per_current_cell = pow_dim(3U);
    } else {
      c.per_cell_change = pow_dim(2U * r + 1U) + pow_dim(2U * r + 3U) * headings * moves;
      c.per_current_cell = (moves + 1U) * headings * moves;
    }
    return c;
  }

  /// Call once the planner is init()ed and the static (scenario) map is in:
  /// remembers which cells are blocked now, so that CAN "clear" never frees
  /// them. Starts the clocks. kCapacityExceeded for a short arena;
  /// kInvalidArgument for an unusable NodeConfig::geo. O(cells).
  [[nodiscard]] Status init(Arena& arena) noexcept {
    const Dims& d = planner_.grid().dims();
    const Status st = core_.init(arena, d, kDim, ops(), work_costs(planner_));
    if (st != Status::kOk) return st;
    for (std::int32_t z = 0; z < d.depth; ++z) {
      for (std::int32_t y = 0; y < d.height; ++y) {
        for (std::int32_t x = 0; x < d.width; ++x) {
          if (planner_.grid().at(Cell{x, y, z}) == Occupancy::kBlocked)
            core_.mark_static({x, y, z});
        }
      }
    }
    core_.start_clocks();
    return Status::kOk;
  }

  /// Goal or start known before any CAN traffic (e.g. from the scenario).
  /// Same checks as the CAN frames. kOutOfRange outside the grid. O(1) + the
  /// planner's set_goal / set_start.
  [[nodiscard]] Status set_goal(const Cell& goal) noexcept { return core_.set_goal(goal); }
  [[nodiscard]] Status set_position(const Cell& cell, int heading = Planner::kNoHeading) noexcept {
    if (heading < 0 || heading > Planner::kNoHeading) return Status::kInvalidArgument;
    if (heading == Planner::kNoHeading) return core_.set_position(cell, 0, 0, 0);
    const auto m = M::move(heading);
    return core_.set_position(cell, m.dx, m.dy, m.dz);
  }
  /// As Command start / stop. O(1).
  void start() noexcept { core_.start(); }
  void stop() noexcept { core_.stop(); }

  /// One bounded slice of work (node_core.h). Precondition: init().
  void tick() noexcept { core_.tick(); }

  [[nodiscard]] const NodeStats& stats() const noexcept { return core_.stats(); }
  void reset_peaks() noexcept { core_.reset_peaks(); }
  [[nodiscard]] PlannerState state() const noexcept { return core_.state(); }
  [[nodiscard]] const NodeConfig& config() const noexcept { return core_.config(); }
  [[nodiscard]] const WorkCosts& costs() const noexcept { return core_.work_costs(); }
  [[nodiscard]] std::uint16_t plan_id() const noexcept { return core_.plan_id(); }
  [[nodiscard]] bool active() const noexcept { return core_.active(); }
  [[nodiscard]] bool publishing() const noexcept { return core_.publishing(); }
  [[nodiscard]] std::size_t queued_events() const noexcept { return core_.queued_events(); }
  [[nodiscard]] bool box_in_progress() const noexcept { return core_.box_in_progress(); }
  [[nodiscard]] bool clear_in_progress() const noexcept { return core_.clear_in_progress(); }
  /// The plan being (or last) published: cells 0..published_size()-1.
  [[nodiscard]] std::uint32_t published_size() const noexcept { return core_.published_size(); }
  [[nodiscard]] Cell published_cell(std::uint32_t k) const noexcept {
    return core_.published_cell(k);
  }
  /// Waypoint frames of that plan (NodeCore::published_frames) and their cells.
  [[nodiscard]] std::uint32_t published_frames() const noexcept { return core_.published_frames(); }
  [[nodiscard]] Cell published_frame_cell(std::uint32_t k) const noexcept {
    return core_.published_frame_cell(k);
  }

 private:
  static Planner& p(void* ctx) noexcept { return *static_cast<Planner*>(ctx); }
  static const Planner& p(const void* ctx) noexcept { return *static_cast<const Planner*>(ctx); }

  PlannerOps ops() noexcept {
    PlannerOps o;
    o.ctx = &planner_;
    o.blocked = [](const void* c, const Cell& cell) {
      return p(c).grid().at(cell) == Occupancy::kBlocked;
    };
    o.set_blocked = [](void* c, const Cell& cell, bool b) { return p(c).set_blocked(cell, b); };
    o.set_goal = [](void* c, const Cell& cell) { return p(c).set_goal(cell); };
    o.set_start = [](void* c, const Cell& cell, int dx, int dy, int dz) {
      const int h = dx == 0 && dy == 0 && dz == 0 ? Planner::kNoHeading : M::index_of(dx, dy, dz);
      return h < 0 ? Status::kInvalidArgument : p(c).set_start(cell, h);
    };
    o.restart = [](void* c) { p(c).restart(); };
    o.current_kind = [](const void* c) {
      if constexpr (detail::HasCurrentField<Planner>::value) {
        return p(c).cost().current().uniform() ? 1 : 2;
      } else {
        (void)c;
        return 0;
      }
    };
    o.current_at = [](const void* c, const Cell& cell, double out[3]) {
      if constexpr (detail::HasCurrentField<Planner>::value) {
        const auto& field = p(c).cost().current();
        const Vec3 w = field.uniform() ? field.at(0U) : field.at(p(c).grid().index(cell));
        for (int k = 0; k < 3; ++k) out[k] = w[k];
      } else {
        (void)c;
        (void)cell;
        out[0] = out[1] = out[2] = 0.0;
      }
    };
    o.set_current = [](void* c, bool uniform, const Cell& cell, const double w[3]) {
      if constexpr (detail::HasCurrentField<Planner>::value) {
        const Vec3 v(w[0], w[1], w[2]);
        return uniform ? p(c).set_uniform_current(v) : p(c).set_current(cell, v);
      } else {
        (void)c;
        (void)uniform;
        (void)cell;
        (void)w;
        return Status::kInvalidArgument;
      }
    };
    o.step = [](void* c, std::uint32_t n, std::uint32_t& expansions) {
      const Status st = p(c).step(n);
      expansions = p(c).stats().search.last_step_expansions;
      return st;
    };
    o.path_size = [](const void* c) { return p(c).path_size(); };
    o.path_cell = [](const void* c, std::uint32_t k) { return p(c).path_cell(k); };
    o.start_cost = [](const void* c) { return p(c).start_cost(); };
    o.segment_clear = [](const void* c, const Cell& a, const Cell& b) {
      const auto& grid = p(c).grid();
      using CostType = std::decay_t<decltype(p(c).cost())>;
      if constexpr (std::is_same_v<CostType, CostModel<kDim>>) {
        return segment_clear(grid, p(c).cost(), a, b);
      } else {
        if (!grid.in_bounds(a) || !grid.in_bounds(b)) return false;
        return waypoint_detail::walk(
            a, b, [&](const Cell& q, double, double) { return !grid.blocked(grid.index(q)); },
            [&](const Cell& q) { return grid.corner_cutting() || !grid.blocked(grid.index(q)); });
      }
    };
    return o;
  }

  Planner& planner_;
  ObstacleBox obstacles_[kQueueCapacity] = {};
  CanCell path_[kMaxPathCells] = {};
  std::uint16_t waypoints_[kMaxWaypoints] = {};
  NodeCore core_;
};

// The planners the library ships: compiled once in node/src/planner_node.cpp.
extern template class PlannerNode<GridPlanner<2, CostModel<2>, false>>;
extern template class PlannerNode<GridPlanner<3, CostModel<3>, false>>;
extern template class PlannerNode<GridPlanner<3, CostModel<3>, true>>;
extern template class PlannerNode<GridPlanner<3>>;

}  // namespace auvplan::node
