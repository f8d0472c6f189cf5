// The incremental planner on a 2D (8-connected) or 3D (26-connected) grid:
// an occupancy grid, a cost policy and D* Lite over one state per cell
// (plain mode) or per cell and incoming heading (kLattice), all in memory
// taken once from a caller-provided Arena.
//
// Typical use:
//   GridPlanner<2> planner;
//   std::vector<std::uint8_t> mem(GridPlanner<2>::bytes_required(cfg));   // or StaticArena
//   Arena arena(mem.data(), mem.size());
//   planner.init(arena, cfg);  planner.set_goal(g);  planner.set_start(s);
//   while (planner.step(1000) == Status::kInProgress) { /* other work */ }
//   planner.set_blocked(c, true);  planner.plan();   // incremental replan
//
// Not thread-safe; no call allocates, throws or blocks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "auvplan/core/arena.h"
#include "auvplan/core/cell_graph.h"
#include "auvplan/core/cost.h"
#include "auvplan/core/dstar_lite.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/lattice_graph.h"
#include "auvplan/core/status.h"

namespace auvplan {

struct PlannerConfig {
  Dims dims{};
  bool corner_cutting = false;
  std::uint32_t queue_capacity = 0;  ///< 0: default_queue_capacity()
  std::uint32_t path_capacity = 0;   ///< 0: default_path_capacity()
};

/// Queue entries for `cells` storage cells when the caller does not say:
/// one per 16 cells (the D* Lite frontier is a surface, not a volume), at
/// least 4096, at most one per cell.
constexpr std::uint32_t default_queue_capacity(std::uint64_t cells) noexcept {
  const std::uint64_t q = cells / 16U < 4096U ? 4096U : cells / 16U;
  return static_cast<std::uint32_t>(q < cells ? q : cells);
}

/// Path cells kept when the caller does not say: one per 32 cells, >= 1024.
constexpr std::uint32_t default_path_capacity(std::uint64_t cells) noexcept {
  const std::uint64_t p = cells / 32U < 1024U ? 1024U : cells / 32U;
  return static_cast<std::uint32_t>(p < cells ? p : cells);
}

template <int kDim, class Cost = LengthCost<kDim>, bool kLattice = false>
class GridPlanner {
 public:
  using GridType = Grid<kDim>;
  using Graph = std::conditional_t<kLattice, LatticeGraph<kDim, Cost>, CellGraph<kDim, Cost>>;
  using Search = DStarLite<Graph>;
  using CostParams = typename Cost::Params;
  static constexpr int kNoHeading = Graph::kNoHeading;

  struct Stats {
    SearchStats search;
    std::uint32_t path_length = 0;  ///< cells in the current path
    std::uint32_t path_capacity = 0;
    std::uint32_t replans = 0;  ///< consistent results after a change
  };

  static constexpr std::uint32_t path_capacity_for(const PlannerConfig& cfg) noexcept {
    return cfg.path_capacity != 0 ? cfg.path_capacity
                                  : default_path_capacity(GridType::storage_cells(cfg.dims));
  }

  /// Arena bytes init() takes for `cfg`.
  /// Search states for `cfg`, or 0 when they would not fit 32-bit indices.
  static constexpr std::uint32_t states_for(const PlannerConfig& cfg) noexcept {
    const std::uint64_t n = Graph::states_for(GridType::storage_cells(cfg.dims));
    return n < 0xFFFFFFF0ULL ? static_cast<std::uint32_t>(n) : 0U;
  }
  static constexpr std::uint32_t queue_capacity_for(const PlannerConfig& cfg) noexcept {
    // lattice states enter the queue in bundles of one per heading
    const std::uint32_t states = states_for(cfg);
    if (cfg.queue_capacity != 0) return cfg.queue_capacity;
    if (!kLattice) return default_queue_capacity(states);
    // one entry per 2 states: energy-model plans in 3D reach ~0.27 (measured)
    const std::uint32_t q = states / 2U < 4096U ? 4096U : states / 2U;
    return q < states ? q : states;
  }

  /// Arena bytes init() takes for `cfg` and the cost parameters.
  static constexpr std::size_t bytes_required(const PlannerConfig& cfg,
                                              const CostParams& params = CostParams{}) noexcept {
    return GridType::bytes_required(cfg.dims) + Cost::bytes_required(cfg.dims, params) +
           Search::bytes_required(states_for(cfg), queue_capacity_for(cfg)) +
           arena_bytes_for<std::uint32_t>(path_capacity_for(cfg));
  }

  GridPlanner() noexcept : graph_(grid_, cost_) {}
  GridPlanner(const GridPlanner&) = delete;
  GridPlanner& operator=(const GridPlanner&) = delete;

  /// Lays out all storage in `arena` (bytes_required(cfg)); every cell free,
  /// no goal yet. May be called again to start over with another arena.
  /// kInvalidArgument for bad dims, kCapacityExceeded for a short arena.
  [[nodiscard]] Status init(Arena& arena, const PlannerConfig& cfg,
                            const CostParams& params = CostParams{}) noexcept {
    ready_ = false;
    live_ = false;
    if (!GridType::valid_dims(cfg.dims) || states_for(cfg) == 0) return Status::kInvalidArgument;
    Status st = grid_.init(arena, cfg.dims, cfg.corner_cutting);
    if (st != Status::kOk) return st;
    st = cost_.init(arena, grid_, params);
    if (st != Status::kOk) return st;
    st = search_.init(arena, graph_, queue_capacity_for(cfg));
    if (st != Status::kOk) return st;
    stats_ = Stats{};
    stats_.path_capacity = path_capacity_for(cfg);
    path_ = arena.take<std::uint32_t>(stats_.path_capacity);
    if (path_ == nullptr) return Status::kCapacityExceeded;
    has_goal_ = false;
    has_start_ = false;
    ready_ = true;
    return Status::kOk;
  }

  const Cost& cost() const noexcept { return cost_; }
  const GridType& grid() const noexcept { return grid_; }
  const Search& search() const noexcept { return search_; }
  const Graph& graph() const noexcept { return graph_; }

  /// New goal: the search restarts from scratch (O(cells)). kOutOfRange for
  /// a cell outside the grid (nothing changes).
  [[nodiscard]] Status set_goal(const Cell& goal) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (!grid_.in_bounds(goal)) return Status::kOutOfRange;
    goal_ = grid_.index(goal);
    graph_.set_goal(goal_);
    has_goal_ = true;
    restart();
    return Status::kOk;
  }

  /// The vehicle is at `start` now, having arrived with move `heading`
  /// (lattice mode; kNoHeading before its first move). O(1); replanning
  /// happens in step().
  [[nodiscard]] Status set_start(const Cell& start, int heading = kNoHeading) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (!grid_.in_bounds(start)) return Status::kOutOfRange;
    if (heading < 0 || heading > kNoHeading) return Status::kInvalidArgument;
    start_cell_ = grid_.index(start);
    start_heading_plain_ = heading;
    start_ = graph_.state(start_cell_, kLattice ? heading : kNoHeading);
    if (!has_start_) {
      has_start_ = true;
      if (has_goal_) restart();
    } else if (live_) {
      search_.set_start(start_);
    }
    return Status::kOk;
  }

  /// Blocks or frees one cell. Only the vertices whose edges changed (the
  /// cell, its neighbours, and the cells whose threat changed, with theirs)
  /// are re-queued. O(r^dim) field work plus queue operations.
  [[nodiscard]] Status set_blocked(const Cell& c, bool blocked) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (!grid_.in_bounds(c)) return Status::kOutOfRange;
    return set_box(c, c, blocked);
  }

  /// Blocks or frees every cell of the inclusive box [lo, hi], clipped to
  /// the grid; then re-derives each affected vertex once (the bounding box
  /// of all changed cells, grown by one cell). kOutOfRange when lo > hi or
  /// the box misses the grid entirely.
  [[nodiscard]] Status set_box(const Cell& lo, const Cell& hi, bool blocked) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return Status::kOutOfRange;
    const Dims& d = grid_.dims();
    const Cell a{max0(lo.x), max0(lo.y), max0(lo.z)};
    const Cell b{min_(hi.x, d.width - 1), min_(hi.y, d.height - 1), min_(hi.z, d.depth - 1)};
    if (a.x > b.x || a.y > b.y || a.z > b.z) return Status::kOutOfRange;
    Region changed;
    for (std::int32_t z = a.z; z <= b.z; ++z) {
      for (std::int32_t y = a.y; y <= b.y; ++y) {
        for (std::int32_t x = a.x; x <= b.x; ++x) {
          const Cell c{x, y, z};
          const std::uint32_t i = grid_.index(c);
          if (grid_.blocked(i) == blocked) continue;
          (void)grid_.set_blocked(c, blocked);
          changed.add(c);
          cost_.on_cell_changed(i, blocked, [&](std::uint32_t q) { changed.add(grid_.cell(q)); });
        }
      }
    }
    region_changed(changed);
    return Status::kOk;
  }

  /// The costs of moves into or out of storage cell `i` (or passing by its
  /// corner) may have changed: re-derive the affected vertices.
  void cell_changed(std::uint32_t i) noexcept {
    if (!live_) return;
    states_changed(i);
    for (int d = 0; d < GridType::kMoves; ++d) states_changed(grid_.neighbour(i, d));
  }

  /// Sets the current of one cell (per-cell current fields only) and
  /// re-queues the affected vertices; restarts the search if the stronger
  /// current weakened the heuristic.
  template <class Vector>
  [[nodiscard]] Status set_current(const Cell& c, const Vector& w) noexcept {
    if (!ready_) return Status::kNotInitialised;
    bool heuristic_changed = false;
    const Status st = cost_.set_current(c, w, heuristic_changed);
    if (st != Status::kOk) return st;
    if (heuristic_changed) {
      restart();
    } else {
      cell_changed(grid_.index(c));
    }
    return Status::kOk;
  }

  /// Replaces a uniform current (cost models with a current field only).
  /// Every edge changes, so the search restarts (its reset is sliced into
  /// the following steps). kInvalidArgument for a per-cell field.
  template <class Vector>
  [[nodiscard]] Status set_uniform_current(const Vector& w) noexcept {
    if (!ready_) return Status::kNotInitialised;
    const Status st = cost_.set_uniform_current(w);
    if (st != Status::kOk) return st;
    restart();
    return Status::kOk;
  }

  /// Forget the search (not the map) and plan from scratch on the next step.
  void restart() noexcept {
    if (has_goal_ && has_start_) {
      search_.restart(start_);
      live_ = true;
    }
  }

  /// Runs at most `max_expansions` expansions. kOk: the path is consistent
  /// and path() holds it; kInProgress: call again; kNoPath, kStartBlocked,
  /// kGoalBlocked: no path (path() keeps the last one, check the status);
  /// kCapacityExceeded: the queue or the path buffer is full, the previous
  /// path is kept; init() with more room to recover.
  [[nodiscard]] Status step(std::uint32_t max_expansions) noexcept {
    if (!ready_) return Status::kNotInitialised;
    stats_.search.last_step_expansions = 0;  // an early return below does no work
    if (!has_goal_ || !has_start_) return Status::kInvalidArgument;
    stats_.search.last_step_expansions = 0;  // the early returns below do no work
    if (grid_.blocked(start_cell_)) return Status::kStartBlocked;
    if (grid_.blocked(goal_) || cost_.threat(goal_) == kInfinity) return Status::kGoalBlocked;
    const Status st = search_.step(max_expansions);
    stats_.search = search_.stats();
    if (st != Status::kOk) return st;
    ++stats_.replans;
    return extract_path();
  }

  /// step() until it is no longer kInProgress.
  [[nodiscard]] Status plan() noexcept {
    Status st = Status::kInProgress;
    while (st == Status::kInProgress) st = step(0xFFFFFFFFU);
    return st;
  }

  /// The last consistent path, start to goal inclusive (storage indices).
  [[nodiscard]] std::uint32_t path_size() const noexcept { return stats_.path_length; }
  [[nodiscard]] std::uint32_t path_index(std::uint32_t k) const noexcept {
    AUVPLAN_ASSERT(k < stats_.path_length);
    return path_[k];
  }
  [[nodiscard]] Cell path_cell(std::uint32_t k) const noexcept {
    return grid_.cell(graph_.cell_of(path_index(k)));
  }
  /// The cost of the path the search found (kInfinity if none).
  [[nodiscard]] double start_cost() const noexcept { return search_.start_cost(); }
  [[nodiscard]] const Stats& stats() const noexcept { return stats_; }

 private:
  static std::int32_t max0(std::int32_t v) noexcept { return v < 0 ? 0 : v; }

  // Bounding box of changed cells.
  struct Region {
    Cell lo{0x7FFFFFFF, 0x7FFFFFFF, 0x7FFFFFFF};
    Cell hi{-1, -1, -1};
    void add(const Cell& c) noexcept {
      lo = Cell{min_(lo.x, c.x), min_(lo.y, c.y), min_(lo.z, c.z)};
      hi = Cell{c.x > hi.x ? c.x : hi.x, c.y > hi.y ? c.y : hi.y, c.z > hi.z ? c.z : hi.z};
    }
    bool empty() const noexcept { return hi.x < lo.x; }
  };

  // Every vertex whose outgoing edges may touch a changed cell lies within
  // one cell of it: re-derive each of those once.
  void region_changed(const Region& r) noexcept {
    if (!live_ || r.empty()) return;
    const Dims& d = grid_.dims();
    const std::int32_t z0 = kDim == 2 ? 0 : max0(r.lo.z - 1);
    const std::int32_t z1 = kDim == 2 ? 0 : min_(r.hi.z + 1, d.depth - 1);
    for (std::int32_t z = z0; z <= z1; ++z) {
      for (std::int32_t y = max0(r.lo.y - 1); y <= min_(r.hi.y + 1, d.height - 1); ++y) {
        for (std::int32_t x = max0(r.lo.x - 1); x <= min_(r.hi.x + 1, d.width - 1); ++x) {
          states_changed(grid_.index(Cell{x, y, z}));
        }
      }
    }
  }
  static std::int32_t min_(std::int32_t a, std::int32_t b) noexcept { return a < b ? a : b; }

  // Follows argmin c(s,t) + g(t) from the start (in greedy steering mode,
  // argmin c + g + T among successors with a smaller g, the paper's eq. 6;
  // the g condition rules out cycles). Two passes so that a path that does
  // not fit leaves the previous one intact; each pass is bounded by the path
  // capacity, so a broken state can never loop forever.
  Status extract_path() noexcept {
    const std::uint32_t cap = stats_.path_capacity;
    std::uint32_t n = 0;
    std::uint32_t s = start_;
    int heading = graph_.heading_of(start_);
    if (!kLattice) heading = start_heading_plain_;
    for (;;) {
      if (n == cap) return Status::kCapacityExceeded;
      ++n;
      if (graph_.is_goal(s)) break;
      int move = 0;
      const std::uint32_t t = next_on_path(s, heading, move);
      if (t == Search::kNone) return Status::kNoPath;
      s = t;
      heading = move;
    }
    s = start_;
    heading = kLattice ? graph_.heading_of(start_) : start_heading_plain_;
    for (std::uint32_t k = 0; k < n; ++k) {
      path_[k] = s;
      int move = 0;
      if (k + 1 < n) {
        s = next_on_path(s, heading, move);
        heading = move;
      }
    }
    stats_.path_length = n;
    return Status::kOk;
  }

  std::uint32_t next_on_path(std::uint32_t s, int heading, int& move) const noexcept {
    const bool greedy = !kLattice && cost_.has_turn_cost();
    const double here = s == start_ ? search_.start_cost() : search_.g(s);
    std::uint32_t best = Search::kNone;
    double best_total = kInfinity;
    graph_.for_each_successor(s, [&](std::uint32_t t, double c, int d) {
      const double gt = search_.g(t);
      if (gt == kInfinity) return;
      if (greedy && !(gt < here)) return;
      const double total = c + gt + (greedy ? cost_.turn(heading, d) : 0.0);
      if (total < best_total) {
        best_total = total;
        best = t;
        move = d;
      }
    });
    return best;
  }

  void states_changed(std::uint32_t cell) noexcept {
    for (int h = 0; h < Graph::kHeadings; ++h) search_.state_changed(graph_.state(cell, h));
  }

  GridType grid_;
  Cost cost_{};
  Graph graph_;
  Search search_;
  std::uint32_t* path_ = nullptr;
  std::uint32_t start_ = 0;       ///< search state of the vehicle
  std::uint32_t start_cell_ = 0;  ///< its storage cell
  int start_heading_plain_ = kNoHeading;
  bool live_ = false;  ///< search seeded (goal and start known)
  std::uint32_t goal_ = 0;
  bool has_start_ = false;
  bool has_goal_ = false;
  bool ready_ = false;
  Stats stats_;
};

// The plain planners libauvplan_core ships (core/src/instantiations.cpp;
// those over CostModel are declared in cost_model.h): users link them
// instead of compiling them again in every file. A file built with Eigen's
// malloc check (EIGEN_RUNTIME_NO_MALLOC, the allocation tests) instantiates
// its own, so that the check covers the planner code.
#ifndef EIGEN_RUNTIME_NO_MALLOC
extern template class GridPlanner<2>;
extern template class GridPlanner<3>;
#endif

}  // namespace auvplan
