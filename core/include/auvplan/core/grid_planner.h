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
// Sizing: the queue and path capacities default to measured fractions of
// the map (default_queue_capacity, default_path_capacity) that a replan on
// a small 3D map can exceed; sizing(dims, SizingFit::kRecommended) gives a
// measured margin, kWorstCase capacities that cannot run out, and
// stats().queue_peak / path_peak the marks to size from on your own maps.
//
// Real-time contract: every call after init() is O(1), O(its budget) or
// O(the size of the change it reports); the bound is in each comment. Work
// that can outgrow a tick (distance-field repair, re-deriving the vertices
// a change touched, a new heuristic's build, clearing after a restart, path
// extraction) is queued in
// fixed memory and done inside step(n), charged to the same budget in
// expansion-equivalents (unit costs: DStarLite and the step() comment).
//
// Not thread-safe; no call allocates, throws or blocks.
#pragma once

/// step(n) charges all queued work to n (Stats::search.last_step_work).
#define AUVPLAN_PLANNER_BUDGETED 1

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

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
  /// A uniform-current change that does not shrink the heuristic: true
  /// re-derives every vertex in a sliced pass (keeps the search), false
  /// restarts it (docs/design.md compares the two).
  bool rederive_on_current_change = false;
  /// Weighted search: the heuristic of overconsistent states is multiplied
  /// by this factor (>= 1; DStarLite::set_heuristic_weight). 1 plans
  /// optimal paths; w > 1 plans paths whose cost is at most w x the optimal
  /// one, usually after fewer expansions. init() refuses w < 1, w > 1e6 or
  /// a non-finite w with kInvalidArgument.
  double heuristic_weight = 1.0;
  /// A replan gives up and restarts from scratch (sliced, in the same
  /// step() budget; Stats::repair_restarts) once its raise work
  /// (SearchStats::raise_units since the search was last consistent: work
  /// a fresh search never does) exceeds this many times the search work of
  /// the last fresh plan (Stats::fresh_plan_work), at least one unit. 0
  /// (the default) never restarts. 1 halved the worst replan measured
  /// before raises got cheaper (the Moving AI maze, 2.84 -> 1.71 fresh
  /// plans); now that repair stays under it (raise work 0.70 of a fresh
  /// plan, 1.54 fresh plans in all), and some small replans just past the
  /// limit cost more (docs/performance.md), so it is the user's choice. Paths and
  /// costs do not depend on it. init() refuses a negative or non-finite
  /// value with kInvalidArgument.
  double replan_restart_ratio = 0.0;
  /// Plain mode without steering cost: a replan's path extraction reuses
  /// the part of the last path whose choices cannot have changed (no g and
  /// no edge of their neighbourhood changed since) instead of extracting it
  /// again; the path is the same either way. false extracts every cell
  /// (a from-scratch baseline has nothing to reuse).
  bool reuse_path_suffix = true;
  /// Lattice mode: 0 (the default) gives every storage cell its kHeadings
  /// search states up front (dense). n > 0 keeps a pool of n cell blocks
  /// instead (at least 2, dense if n covers every storage cell): a cell
  /// gets its states when the search first reaches it, and D* Lite's g and
  /// position index are sized for n cells, not the map. The search and its
  /// answers are the same; a plan that needs more than n cells fails like
  /// a full queue (a replan restarts by itself, a fresh plan returns
  /// kCapacityExceeded; Stats::lattice_cells_peak is the mark to size
  /// from). The queue's default is still 2/3 of the states: set
  /// queue_capacity from Stats::queue_peak too (docs/performance.md has a
  /// 128^3 example). Ignored in plain mode.
  std::uint32_t lattice_cells = 0;
};

/// How GridPlanner::sizing() picks the queue and path capacities.
enum class SizingFit : std::uint8_t {
  /// One queue entry and one path entry per search state: the queue can
  /// never overflow (every state is queued at most once), nor the path
  /// while g decreases along it (a consistent search, weight 1). The most
  /// memory.
  kWorstCase,
  /// What PlannerConfig's 0 gives (default_queue_capacity,
  /// default_path_capacity, the lattice rule in queue_capacity_for). Sized
  /// on large maps: on 50 random 3D 40x40x36 maps with first plans and
  /// replans the queue peaked at 1.57x it (tests/core/sizing_random_test.cpp); an
  /// overflowing replan restarts by itself (Stats::recoveries), a first
  /// plan that overflows ends in kCapacityExceeded.
  kDefault,
  /// Twice the default queue (at most one entry per state) and the default
  /// path: no plan or replan overflowed it on 50 seeded random maps per
  /// mode (2D and 3D, plain and lattice; tests/core/sizing_random_test.cpp prints
  /// the peaks). A maze path can still exceed the path capacity
  /// (kWorstCase, or size from Stats::path_peak).
  kRecommended,
};

/// Re-derivation queue entries (cells); when more cells than that are
/// pending, a sliced sweep of the dirty bits takes over: one per 64 cells,
/// at least 64, at most one per cell.
constexpr std::uint32_t default_dirty_capacity(std::uint64_t cells) noexcept {
  const std::uint64_t q = cells / 64U < 64U ? 64U : cells / 64U;
  return static_cast<std::uint32_t>(q < cells ? q : cells);
}

/// Queue entries for `cells` storage cells when the caller does not say:
/// one per 13 cells (the D* Lite frontier is a surface, not a volume), at
/// least 4096, at most one per cell. Sized on replans, not first plans: 80+
/// rounds of free-a-cell / block-near-the-path / move on a 3D 128x128x32
/// 20 % map peak at 0.0685 entries per cell (1/14.6; the old 1/16 overflowed
/// there). An overflow in a replan is recovered by a sliced restart anyway.
constexpr std::uint32_t default_queue_capacity(std::uint64_t cells) noexcept {
  const std::uint64_t q = cells / 13U < 4096U ? 4096U : cells / 13U;
  return static_cast<std::uint32_t>(q < cells ? q : cells);
}

/// Path cells kept when the caller does not say: one per 32 cells, >= 1024.
constexpr std::uint32_t default_path_capacity(std::uint64_t cells) noexcept {
  const std::uint64_t p = cells / 32U < 1024U ? 1024U : cells / 32U;
  return static_cast<std::uint32_t>(p < cells ? p : cells);
}

namespace planner_detail {
// Whether a cost policy has the queued field-repair interface (cost.h).
template <class C, class = void>
struct QueuedField : std::false_type {};
template <class C>
struct QueuedField<C, std::void_t<decltype(std::declval<const C&>().field_repair_pending())>>
    : std::true_type {};
// Neighbour reads one unit of field repair costs, if the policy says.
template <class C, class = void>
struct FieldReads {
  static constexpr std::uint32_t value = 1;
};
template <class C>
struct FieldReads<C, std::void_t<decltype(C::kFieldReadsPerUnit)>> {
  static constexpr std::uint32_t value = C::kFieldReadsPerUnit;
};
}  // namespace planner_detail

template <int kDim, class Cost = LengthCost<kDim>, bool kLattice = false>
class GridPlanner {
 public:
  using GridType = Grid<kDim>;
  using Graph = std::conditional_t<kLattice, LatticeGraph<kDim, Cost>, CellGraph<kDim, Cost>>;
  using Search = DStarLite<Graph>;
  using CostParams = typename Cost::Params;
  static constexpr int kNoHeading = Graph::kNoHeading;
  static constexpr bool kQueuedField = planner_detail::QueuedField<Cost>::value;

  struct Stats {
    SearchStats search;
    std::uint32_t path_length = 0;  ///< cells in the current path
    std::uint32_t path_capacity = 0;
    std::uint32_t replans = 0;     ///< consistent results after a change
    std::uint32_t recoveries = 0;  ///< sliced restarts after an overflow in a replan
    /// Sliced restarts of replans whose raise work outgrew a fresh plan
    /// (PlannerConfig::replan_restart_ratio).
    std::uint32_t repair_restarts = 0;
    /// Search work of the last plan from scratch (restart to its first
    /// consistent result, the reset included), in units; 0 before the first.
    std::uint64_t fresh_plan_work = 0;
    std::uint32_t capacity_failures = 0;  ///< fresh plans that did not fit
    std::uint32_t pending_cells = 0;      ///< cells queued for re-derivation
    std::uint32_t dirty_overflows = 0;    ///< times the queue spilled into a sweep
    std::uint32_t max_step_work = 0;      ///< largest last_step_work since init
    std::uint64_t field_units = 0;        ///< distance-field repair units since init
    std::uint64_t rederived = 0;          ///< states re-derived after changes since init
    std::uint64_t field_reports = 0;      ///< cells the field reported changed since init
    /// Largest queue size since init, over every restart (search.queue_high_water
    /// starts again at each restart); <= search.queue_capacity. Equal to it
    /// means a plan overflowed: size the queue above it. Updated in O(1)
    /// per step().
    std::uint32_t queue_peak = 0;
    /// Longest path extracted (or attempted) since init, in states;
    /// <= path_capacity, and equal to it when a path did not fit. O(1) per
    /// extracted cell.
    std::uint32_t path_peak = 0;
    /// Path cells extracted afresh (one unit each) and copied from the last
    /// path (PlannerConfig::reuse_path_suffix), since init.
    std::uint64_t path_extracted = 0;
    std::uint64_t path_reused = 0;
    /// Lattice mode: cell blocks of the pool (PlannerConfig::lattice_cells)
    /// and the most in use at once since init(), over every restart (both
    /// every storage cell when dense). Updated in O(1) per step().
    std::uint32_t lattice_cells = 0;
    std::uint32_t lattice_cells_peak = 0;
  };

  /// A configuration and its arena size.
  struct Sizing {
    PlannerConfig config;      ///< dims and explicit queue and path capacities
    std::size_t bytes = 0;     ///< bytes_required(config, params): init() takes at most this
    std::uint32_t states = 0;  ///< search states (states_for(config))
  };

  /// The queue and path capacities for `dims` in this planner's mode (2D or
  /// 3D, plain or lattice) under `fit`, and the arena bytes init() then
  /// takes with cost parameters `params` (r_max sizes the distance field).
  /// The other config fields keep their defaults; set them afterwards (they
  /// do not change the size). states == 0 and bytes == 0 for dims that
  /// init() would refuse. constexpr, O(1).
  static constexpr Sizing sizing(const Dims& dims, SizingFit fit,
                                 const CostParams& params = CostParams{}) noexcept {
    Sizing out{};
    out.config.dims = dims;
    if (!GridType::valid_dims(dims)) return out;
    out.states = states_for(out.config);
    if (out.states == 0) return out;
    if (fit == SizingFit::kWorstCase) {
      out.config.queue_capacity = out.states;
      out.config.path_capacity = out.states;
    } else {
      const std::uint64_t q = queue_capacity_for(out.config);
      const std::uint64_t twice = 2U * q < out.states ? 2U * q : out.states;
      out.config.queue_capacity =
          static_cast<std::uint32_t>(fit == SizingFit::kRecommended ? twice : q);
      out.config.path_capacity = path_capacity_for(out.config);
    }
    out.bytes = bytes_required(out.config, params);
    return out;
  }

  static constexpr std::uint32_t path_capacity_for(const PlannerConfig& cfg) noexcept {
    return cfg.path_capacity != 0 ? cfg.path_capacity
                                  : default_path_capacity(GridType::storage_cells(cfg.dims));
  }

  /// Search states for `cfg`, or 0 when they would not fit 32-bit indices
  /// (lattice mode: the dense count must fit, for the path's ids).
  static constexpr std::uint32_t states_for(const PlannerConfig& cfg) noexcept {
    const std::uint64_t cells = GridType::storage_cells(cfg.dims);
    const std::uint64_t n = Graph::states_for(cells);
    if (!(n < 0xFFFFFFF0ULL)) return 0U;
    const std::uint64_t blocks = lattice_blocks_for(cfg);
    return static_cast<std::uint32_t>(blocks < cells ? Graph::states_for(blocks) : n);
  }
  /// Lattice mode: the cell blocks of the pool (PlannerConfig::lattice_cells,
  /// at least 2), or every storage cell when dense. O(1).
  static constexpr std::uint64_t lattice_blocks_for(const PlannerConfig& cfg) noexcept {
    const std::uint64_t cells = GridType::storage_cells(cfg.dims);
    if (!kLattice || cfg.lattice_cells == 0 || cfg.lattice_cells >= cells) return cells;
    return cfg.lattice_cells < 2U ? 2U : cfg.lattice_cells;
  }
  static constexpr std::uint32_t queue_capacity_for(const PlannerConfig& cfg) noexcept {
    // lattice states enter the queue in bundles of one per heading
    const std::uint32_t states = states_for(cfg);
    if (cfg.queue_capacity != 0) return cfg.queue_capacity;
    if (!kLattice) return default_queue_capacity(states);
    // two entries per 3 states: first plans (energy model, 3D) reach 0.27,
    // replans with strong steering (2D 30x30, k 5, 3 toggles per move) 0.632
    const std::uint32_t q = states / 3U * 2U < 4096U ? 4096U : states / 3U * 2U;
    return q < states ? q : states;
  }
  static constexpr std::uint32_t dirty_capacity_for(const PlannerConfig& cfg) noexcept {
    return default_dirty_capacity(GridType::storage_cells(cfg.dims));
  }
  static constexpr std::uint32_t dirty_words_for(const PlannerConfig& cfg) noexcept {
    return static_cast<std::uint32_t>((GridType::storage_cells(cfg.dims) + 63U) / 64U);
  }

  /// Arena bytes init() takes for `cfg` and the cost parameters.
  static constexpr std::size_t bytes_required(const PlannerConfig& cfg,
                                              const CostParams& params = CostParams{}) noexcept {
    return GridType::bytes_required(cfg.dims) + Cost::bytes_required(cfg.dims, params) +
           Search::bytes_required(states_for(cfg), queue_capacity_for(cfg)) +
           2U * arena_bytes_for<std::uint32_t>(path_capacity_for(cfg)) +
           arena_bytes_for<std::uint64_t>(dirty_words_for(cfg)) * (kLattice ? 1U : 2U) +
           arena_bytes_for<std::uint32_t>(dirty_capacity_for(cfg)) + graph_bytes(cfg);
  }

  GridPlanner() noexcept : graph_(grid_, cost_) {}

 private:
  static constexpr std::size_t graph_bytes(const PlannerConfig& cfg) noexcept {
    if constexpr (kLattice) {
      const std::uint64_t cells = GridType::storage_cells(cfg.dims);
      return Graph::bytes_required(cells, static_cast<std::uint32_t>(lattice_blocks_for(cfg)));
    } else {
      return 0;
    }
  }

 public:
  GridPlanner(const GridPlanner&) = delete;
  GridPlanner& operator=(const GridPlanner&) = delete;

  /// Lays out all storage in `arena` (bytes_required(cfg)); every cell free,
  /// no goal yet. May be called again to start over with another arena.
  /// kInvalidArgument for bad dims, kCapacityExceeded for a short arena.
  /// O(cells): the one call that is not bounded by a budget.
  [[nodiscard]] Status init(Arena& arena, const PlannerConfig& cfg,
                            const CostParams& params = CostParams{}) noexcept {
    ready_ = false;
    live_ = false;
    if (!GridType::valid_dims(cfg.dims) || states_for(cfg) == 0) return Status::kInvalidArgument;
    if (!search_.set_heuristic_weight(cfg.heuristic_weight)) return Status::kInvalidArgument;
    // !(x <= max) also refuses NaN
    if (!(cfg.replan_restart_ratio >= 0.0) || !(cfg.replan_restart_ratio <= 1e300)) {
      return Status::kInvalidArgument;
    }
    restart_ratio_ = cfg.replan_restart_ratio;
    Status st = grid_.init(arena, cfg.dims, cfg.corner_cutting);
    if (st != Status::kOk) return st;
    st = cost_.init(arena, grid_, params);
    if (st != Status::kOk) return st;
    if constexpr (kLattice) {
      st = graph_.init(arena, static_cast<std::uint32_t>(lattice_blocks_for(cfg)));
      if (st != Status::kOk) return st;
    }
    st = search_.init(arena, graph_, queue_capacity_for(cfg));
    if (st != Status::kOk) return st;
    stats_ = Stats{};
    if constexpr (kLattice) stats_.lattice_cells = graph_.block_capacity();
    stats_.path_capacity = path_capacity_for(cfg);
    path_ = arena.take<std::uint32_t>(stats_.path_capacity);
    back_ = arena.take<std::uint32_t>(stats_.path_capacity);
    dirty_words_ = dirty_words_for(cfg);
    dirty_ = arena.take<std::uint64_t>(dirty_words_);
    ring_cap_ = dirty_capacity_for(cfg);
    ring_ = arena.take<std::uint32_t>(ring_cap_);
    if constexpr (!kLattice) touched_ = arena.take<std::uint64_t>(dirty_words_);
    if (path_ == nullptr || back_ == nullptr || dirty_ == nullptr || ring_ == nullptr ||
        (!kLattice && touched_ == nullptr)) {
      return Status::kCapacityExceeded;
    }
    for (std::uint32_t i = 0; i < dirty_words_; ++i) dirty_[i] = 0;
    if constexpr (!kLattice) {
      for (std::uint32_t i = 0; i < dirty_words_; ++i) touched_[i] = 0;
      // the padded grid's row and layer strides (Grid: one border cell per side)
      row_ = static_cast<std::uint32_t>(cfg.dims.width) + 2U;
      plane_ = kDim == 3 ? row_ * (static_cast<std::uint32_t>(cfg.dims.height) + 2U) : 0U;
    }
    reuse_ = !kLattice && cfg.reuse_path_suffix;
    search_.set_change_marks(reuse_ ? touched_ : nullptr);
    reuse_valid_ = false;
    clear_next_ = 0;
    clear_end_ = 0;
    ring_head_ = 0;
    ring_size_ = 0;
    sweep_ = false;
    sweep_again_ = false;
    sweep_word_ = 0;
    all_ = false;
    cur_active_ = false;
    rederive_on_current_ = cfg.rederive_on_current_change;
    // one unit of field repair, in ticks: kFieldReadsPerUnit neighbour
    // reads, against the kMoves successor evaluations of one unit
    field_ticks_ = static_cast<std::uint64_t>(planner_detail::FieldReads<Cost>::value) *
                   Work::kTicksPerUnit / GridType::kMoves;
    if (field_ticks_ == 0) field_ticks_ = 1;
    has_goal_ = false;
    has_start_ = false;
    failed_ = false;
    path_current_ = false;
    ext_active_ = false;
    ready_ = true;
    return Status::kOk;
  }

  const Cost& cost() const noexcept { return cost_; }
  const GridType& grid() const noexcept { return grid_; }
  const Search& search() const noexcept { return search_; }
  const Graph& graph() const noexcept { return graph_; }

  /// New goal: the search restarts from scratch. O(1) here; the restart's
  /// clearing (O(states)) is sliced into the following step()s. The last
  /// path stays in path() until the new one is complete. kOutOfRange for a
  /// cell outside the grid (nothing changes).
  [[nodiscard]] Status set_goal(const Cell& goal) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (!grid_.in_bounds(goal)) return Status::kOutOfRange;
    goal_ = grid_.index(goal);
    graph_.set_goal(goal_);
    has_goal_ = true;
    failed_ = false;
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
    const std::uint32_t cell = grid_.index(start);
    if (has_start_ && cell == start_cell_ && heading == start_heading_plain_) {
      return Status::kOk;  // nothing moved
    }
    start_cell_ = cell;
    start_heading_plain_ = heading;
    invalidate_path();
    if (!has_start_) {
      has_start_ = true;
      if (has_goal_) restart();
      return Status::kOk;
    }
    if (live_) {
      start_ = start_state();
      if (start_ == Graph::kNone) {  // lattice pool full: plan afresh
        recover();
        return Status::kOk;
      }
      search_.set_start(start_);
      if (consistent_once_) fresh_ = false;  // a replan from here on
    }
    input_changed();
    return Status::kOk;
  }

  /// Blocks or frees one cell. O(1) (3^dim bit marks); the field repair and
  /// the re-derivation of the affected vertices are queued for step().
  [[nodiscard]] Status set_blocked(const Cell& c, bool blocked) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (!grid_.in_bounds(c)) return Status::kOutOfRange;
    return set_box(c, c, blocked);
  }

  /// Blocks or frees every cell of the inclusive box [lo, hi], clipped to
  /// the grid. O(box cells x 3^dim): sets the grid bits, notes each change
  /// for the distance field, and marks the cells whose vertices must be
  /// re-derived (a queue in fixed memory; when it is full, a sliced sweep
  /// of the dirty bits takes over, so no change is lost). The work itself
  /// is done by step(). kOutOfRange when lo > hi or the box misses the grid
  /// entirely. (With a cost policy that has only on_cell_changed, the field
  /// update runs here, O(box x r^dim).)
  [[nodiscard]] Status set_box(const Cell& lo, const Cell& hi, bool blocked) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return Status::kOutOfRange;
    const Dims& d = grid_.dims();
    const Cell a{max0(lo.x), max0(lo.y), max0(lo.z)};
    const Cell b{min_(hi.x, d.width - 1), min_(hi.y, d.height - 1), min_(hi.z, d.depth - 1)};
    if (a.x > b.x || a.y > b.y || a.z > b.z) return Status::kOutOfRange;
    bool any = false;
    for (std::int32_t z = a.z; z <= b.z; ++z) {
      for (std::int32_t y = a.y; y <= b.y; ++y) {
        for (std::int32_t x = a.x; x <= b.x; ++x) {
          const Cell c{x, y, z};
          const std::uint32_t i = grid_.index(c);
          if (grid_.blocked(i) == blocked) continue;
          (void)grid_.set_blocked(c, blocked);
          any = true;
          mark_around(i);
          if constexpr (kQueuedField) {
            cost_.note_cell_changed(i, blocked);
          } else {
            cost_.on_cell_changed(i, blocked, [this](std::uint32_t q) { mark_around(q); });
          }
        }
      }
    }
    if (any) input_changed();
    return Status::kOk;
  }

  /// The costs of moves into or out of storage cell `i` (or passing by its
  /// corner) may have changed: queue the affected vertices. O(3^dim).
  void cell_changed(std::uint32_t i) noexcept {
    mark_around(i);
    input_changed();
  }

  /// Sets the current of one cell (per-cell current fields only) and queues
  /// the affected vertices; restarts the search (sliced) if the stronger
  /// current weakened the heuristic. O(3^dim).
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
  /// O(moves). A value equal to the stored one after quantisation (mm/s)
  /// changes nothing. Otherwise every edge changes: the search restarts
  /// (sliced) when the heuristic may have become lower somewhere
  /// (Cost::heuristic_lowered: a stronger current, or a new move-floor
  /// bound, built in step()), and else either restarts or
  /// re-derives every vertex in a sliced pass (rederive_on_current_change).
  /// kInvalidArgument for a per-cell field or a bad value.
  template <class Vector>
  [[nodiscard]] Status set_uniform_current(const Vector& w) noexcept {
    if (!ready_) return Status::kNotInitialised;
    const auto before = cost_.current().at(0U);
    const Status st = cost_.set_uniform_current(w);
    if (st != Status::kOk) return st;
    if (cost_.current().at(0U) == before) return Status::kOk;
    if (cost_.heuristic_lowered() || !rederive_on_current_) {
      restart();
      return Status::kOk;
    }
    all_ = true;
    all_next_ = 0;
    input_changed();
    return Status::kOk;
  }

  /// Changes PlannerConfig::heuristic_weight after init(): the search
  /// restarts (restart()) with the new weight. kInvalidArgument (nothing
  /// changes) for w < 1, w > 1e6 or not finite. O(1); the clearing is
  /// sliced into step().
  [[nodiscard]] Status set_heuristic_weight(double weight) noexcept {
    if (!ready_) return Status::kNotInitialised;
    if (!search_.set_heuristic_weight(weight)) return Status::kInvalidArgument;
    restart();
    return Status::kOk;
  }
  /// The weight set by the config or set_heuristic_weight (1 unless set);
  /// the search plans with it from the restart that a goal and a start
  /// begin (at once if both are set). O(1).
  [[nodiscard]] double heuristic_weight() const noexcept {
    return search_.pending_heuristic_weight();
  }

  /// Forget the search (not the map) and plan from scratch in the next
  /// steps. O(1); the clearing is sliced into step().
  void restart() noexcept {
    all_ = false;
    invalidate_path();
    failed_ = false;
    reuse_valid_ = false;  // the reset changes every g without marks
    if (has_goal_ && has_start_) {
      if constexpr (kLattice) graph_.reset_blocks();  // the reset clears every id's g
      start_ = start_state();                         // fits: the pool was just emptied
      search_.restart(start_);                        // also lifts the raise limit
      live_ = true;
      fresh_ = true;
      consistent_once_ = false;
      restart_work_ = 0;
      fresh_measured_ = false;
    }
  }

  /// Runs at most `max_expansions` expansion-equivalents of work, in this
  /// order: the change-bit clearing around the last published path's fresh
  /// cells (suffix reuse, 1/kDegree per cell), distance-field repair,
  /// re-deriving queued vertices, a new heuristic's build
  /// (Cost::build_heuristic, one unit each), a pending restart's clearing,
  /// expansions, path extraction. Unit costs (one unit = one expansion,
  /// kDegree relaxations): re-deriving one state 1; extracting one path
  /// cell 1 (checking or copying a reused one 1/kDegree); one queue pop or
  /// dirty-queue entry 1/kDegree; moving one queue entry from a bucket list
  /// into the heap (3D plain, BucketQueue::settle) 1/32; clearing 16
  /// kDegree states 1; one field-repair unit
  /// kFieldReadsPerUnit/kMoves. stats().search.last_step_work
  /// never exceeds `max_expansions`. O(max_expansions * degree * log queue).
  /// kOk: the path is consistent and path() holds it; kInProgress: call
  /// again; kNoPath, kStartBlocked, kGoalBlocked: no path (path() keeps the
  /// last one, check the status); kCapacityExceeded: a fresh plan does not
  /// fit the queue or the path buffer (a replan that overflowed restarts by
  /// itself first); the previous path is kept, and the next change of
  /// start, goal, map or current tries again. A replan whose raise work
  /// outgrows the last fresh plan (PlannerConfig::replan_restart_ratio)
  /// restarts in O(1) and goes on clearing in the same budget.
  [[nodiscard]] Status step(std::uint32_t max_expansions) noexcept {
    if (!ready_) return Status::kNotInitialised;
    Work w = Work::units(max_expansions);
    std::uint32_t expansions = 0;
    const Status st = run_step(w, expansions);
    stats_.search.last_step_expansions = expansions;
    stats_.search.last_step_work = w.used_units();
    if (stats_.search.last_step_work > stats_.max_step_work) {
      stats_.max_step_work = stats_.search.last_step_work;
    }
    stats_.pending_cells = ring_size_ + (cur_active_ ? 1U : 0U);
    return st;
  }

  /// Starts a new queue high-water mark (stats().search.queue_high_water)
  /// at the current queue size, e.g. to measure one replan. O(1).
  void reset_queue_high_water() noexcept { search_.reset_high_water(); }

  /// step() until it is no longer kInProgress.
  [[nodiscard]] Status plan() noexcept {
    Status st = Status::kInProgress;
    while (st == Status::kInProgress) st = step(0xFFFFFFFFU);
    return st;
  }

  /// Whether step() has queued work left besides the search itself
  /// (field repair, re-derivation). O(1).
  [[nodiscard]] bool changes_pending() const noexcept {
    return field_pending() || cur_active_ || ring_size_ != 0 || sweep_ || all_;
  }

  /// The last consistent path, start to goal inclusive (storage indices; in
  /// lattice mode cell x kHeadings + heading, which are the graph's search
  /// ids only with dense storage: PlannerConfig::lattice_cells).
  [[nodiscard]] std::uint32_t path_size() const noexcept { return stats_.path_length; }
  [[nodiscard]] std::uint32_t path_index(std::uint32_t k) const noexcept {
    AUVPLAN_ASSERT(k < stats_.path_length);
    return path_[k];
  }
  [[nodiscard]] Cell path_cell(std::uint32_t k) const noexcept {
    return grid_.cell(Graph::storage_cell_of(path_index(k)));
  }
  /// The cost of the path the search found (kInfinity if none).
  [[nodiscard]] double start_cost() const noexcept { return search_.start_cost(); }
  [[nodiscard]] const Stats& stats() const noexcept { return stats_; }

 private:
  static std::int32_t max0(std::int32_t v) noexcept { return v < 0 ? 0 : v; }
  static std::int32_t min_(std::int32_t a, std::int32_t b) noexcept { return a < b ? a : b; }

  // The search id of the vehicle's state (its cell's lattice block acquired
  // first), or Graph::kNone when the pool is full. O(1).
  std::uint32_t start_state() const noexcept {
    if constexpr (kLattice) {
      return graph_.acquire_state(start_cell_, start_heading_plain_);
    } else {
      return graph_.state(start_cell_, kNoHeading);
    }
  }
  // Whether the lattice pool refused a block since the last restart.
  bool graph_overflowed() const noexcept {
    if constexpr (kLattice) {
      return graph_.overflowed();
    } else {
      return false;
    }
  }
  // The search id of (cell, heading) for a re-derivation, kNone when it
  // needs none: a lattice cell without a block is at g = rhs = inf in
  // every heading, and its rhs stays inf if it is blocked or no successor
  // cell has a block (only those can have a finite g); else it gets one.
  // O(kMoves).
  std::uint32_t rederive_state(std::uint32_t cell, int h) const noexcept {
    if constexpr (kLattice) {
      if (!graph_.compressed() || graph_.has_block(cell)) return graph_.state(cell, h);
      if (grid_.blocked(cell)) return Graph::kNone;  // no successors (border cells too)
      for (int d = 0; d < GridType::kMoves; ++d) {
        if (graph_.has_block(grid_.neighbour(cell, d))) return graph_.acquire_state(cell, h);
      }
      return Graph::kNone;
    } else {
      return graph_.state(cell, h);
    }
  }

  bool field_pending() const noexcept {
    if constexpr (kQueuedField) {
      return cost_.field_repair_pending();
    } else {
      return false;
    }
  }

  // Anything the search reads changed: the published path no longer
  // matches it, and a capacity failure may be worth another try.
  void input_changed() noexcept {
    invalidate_path();
    if (!failed_) return;
    failed_ = false;
    if (search_.overflowed() || graph_overflowed()) restart();
  }
  void invalidate_path() noexcept {
    path_current_ = false;
    ext_active_ = false;
  }

  // Every vertex whose outgoing edges may touch cell i (moves into it, out
  // of it, or across its corner) lies within one cell of it.
  void mark_around(std::uint32_t i) noexcept {
    mark(i);
    for (int d = 0; d < GridType::kMoves; ++d) mark(grid_.neighbour(i, d));
  }
  void mark(std::uint32_t i) noexcept {
    std::uint64_t& word = dirty_[i >> 6U];
    const std::uint64_t bit = 1ULL << (i & 63U);
    if ((word & bit) != 0U) return;
    word |= bit;
    if (ring_size_ < ring_cap_) {
      std::uint32_t at = ring_head_ + ring_size_;
      if (at >= ring_cap_) at -= ring_cap_;
      ring_[at] = i;
      ++ring_size_;
      return;
    }
    // full: the bit alone records it; a sweep finds it
    if (!sweep_) {
      sweep_ = true;
      sweep_word_ = 0;
      ++stats_.dirty_overflows;
    } else if ((i >> 6U) < sweep_word_) {
      sweep_again_ = true;
    }
  }

  static constexpr std::uint64_t kUnit = Work::kTicksPerUnit;
  static constexpr std::uint64_t kSmall = Search::kPopTicks;  // a bit test, a queue entry

  // Re-derives the states of cur_cell_ from heading cur_h_ on, one unit
  // each. False when the budget ran out.
  bool continue_cell(Work& w) noexcept {
    const bool searching = live_ && !search_.resetting();
    // a first plan's unordered queue is ordered before its first change
    if (searching && !search_.order_queue(w)) return false;
    while (cur_h_ < Graph::kHeadings) {
      const std::uint64_t cost = searching ? kUnit : kSmall;
      if (!w.afford(cost)) return false;
      w.charge(cost);
      if (searching) ++stats_.rederived;
      const std::uint32_t s = searching ? rederive_state(cur_cell_, cur_h_) : Graph::kNone;
      if (s != Graph::kNone && search_.state_changed(s)) {
        fresh_ = false;
        invalidate_path();
      }
      ++cur_h_;
    }
    cur_active_ = false;
    return true;
  }
  void begin_cell(std::uint32_t i) noexcept {
    if (reuse_) touch(i);  // its edges may have changed
    cur_cell_ = i;
    cur_h_ = 0;
    cur_active_ = true;
  }

  // Field repair, then the re-derivation queue, the dirty sweep and the
  // all-vertices pass. False when the budget ran out first.
  bool apply_changes(Work& w) noexcept {
    if constexpr (kQueuedField) {
      while (cost_.field_repair_pending()) {
        const std::uint64_t units = w.left / field_ticks_;
        if (units == 0) return false;
        const std::uint32_t max_units =
            units > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(units);
        const std::uint32_t used = cost_.repair_field(max_units, [this](std::uint32_t q) {
          ++stats_.field_reports;
          mark_around(q);
        });
        stats_.field_units += used;
        w.charge(static_cast<std::uint64_t>(used < max_units ? used : max_units) * field_ticks_);
        if (used == 0) break;  // nothing it could do: do not spin
      }
    }
    for (;;) {
      if (cur_active_ && !continue_cell(w)) return false;
      if (ring_size_ != 0) {
        if (!w.afford(kSmall)) return false;
        w.charge(kSmall);
        const std::uint32_t i = ring_[ring_head_];
        ring_head_ = ring_head_ + 1U == ring_cap_ ? 0U : ring_head_ + 1U;
        --ring_size_;
        std::uint64_t& word = dirty_[i >> 6U];
        const std::uint64_t bit = 1ULL << (i & 63U);
        if ((word & bit) == 0U) continue;  // a sweep took it
        word &= ~bit;
        begin_cell(i);
        continue;
      }
      if (sweep_) {
        if (sweep_word_ == dirty_words_) {
          if (!sweep_again_) {
            sweep_ = false;
            continue;
          }
          sweep_again_ = false;
          sweep_word_ = 0;
        }
        if (!w.afford(kSmall)) return false;
        w.charge(kSmall);
        std::uint64_t& word = dirty_[sweep_word_];
        if (word == 0U) {
          ++sweep_word_;
          continue;
        }
        const auto b = static_cast<std::uint32_t>(__builtin_ctzll(word));
        word &= word - 1U;
        begin_cell(sweep_word_ * 64U + b);
        continue;
      }
      if (all_) {
        if (all_next_ == grid_.storage_cells()) {
          all_ = false;
          continue;
        }
        begin_cell(all_next_++);
        continue;
      }
      return true;
    }
  }

  Status run_step(Work& w, std::uint32_t& expansions) noexcept {
    // the clearing must precede anything that sets a touched_ bit (re-
    // derivation, expansions); a current path with nothing queued needs none
    if ((!path_current_ || changes_pending()) && !continue_clear(w)) return Status::kInProgress;
    if (!apply_changes(w)) return Status::kInProgress;
    if (!continue_heuristic(w)) return Status::kInProgress;
    if (!has_goal_ || !has_start_) return Status::kInvalidArgument;
    if (grid_.blocked(start_cell_)) return Status::kStartBlocked;
    if (grid_.blocked(goal_) || cost_.threat(goal_) == kInfinity) return Status::kGoalBlocked;
    for (;;) {
      if (failed_) return Status::kCapacityExceeded;
      if (path_current_) return last_result_;
      if (!ext_active_) {
        const std::uint64_t used0 = w.used;
        Status st = search_.run(w);
        restart_work_ += w.used - used0;
        const std::uint32_t work = stats_.search.last_step_work;
        if constexpr (kLattice) {
          if (graph_.blocks_peak() > stats_.lattice_cells_peak) {
            stats_.lattice_cells_peak = graph_.blocks_peak();
          }
        }
        // a refused lattice block voids the search like a full queue
        if (graph_overflowed()) st = Status::kCapacityExceeded;
        expansions += search_.stats().last_step_expansions;
        stats_.search = search_.stats();
        stats_.search.last_step_work = work;
        if (stats_.search.queue_high_water > stats_.queue_peak) {
          stats_.queue_peak = stats_.search.queue_high_water;
        }
        if (st == Status::kCapacityExceeded) {
          if (!fresh_) {
            recover();
            continue;
          }
          failed_ = true;
          ++stats_.capacity_failures;
          return st;
        }
        if (st == Status::kInProgress && search_.raise_limited()) {
          ++stats_.repair_restarts;
          restart();
          continue;
        }
        if (st == Status::kOk || st == Status::kNoPath) arm_repair_limit();
        if (st != Status::kOk) return st;
        consistent_once_ = true;
        begin_extract();
      }
      Status out = Status::kOk;
      if (!continue_extract(w, out)) return Status::kInProgress;
      ext_active_ = false;
      if (out == Status::kCapacityExceeded) {
        if (!fresh_) {
          recover();
          continue;
        }
        failed_ = true;
        ++stats_.capacity_failures;
        return out;
      }
      if (out == Status::kOk) ++stats_.replans;
      path_current_ = true;
      last_result_ = out;
      return out;
    }
  }

  // A heuristic being rebuilt (a new uniform current) is finished before
  // any search reads it, one unit of budget per unit of the build. False
  // when the budget ran out first.
  bool continue_heuristic(Work& w) noexcept {
    while (cost_.heuristic_pending()) {
      const std::uint64_t units = w.left / kUnit;
      if (units == 0) return false;
      const std::uint32_t max_units =
          units > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(units);
      const std::uint32_t used = cost_.build_heuristic(max_units);
      w.charge(static_cast<std::uint64_t>(used < max_units ? used : max_units) * kUnit);
      if (used == 0) break;
    }
    return !cost_.heuristic_pending();
  }

  void recover() noexcept {
    ++stats_.recoveries;
    restart();
  }

  // The search is consistent: the work of a plan from scratch is measured
  // (if no change came in since its restart), and the next repair may
  // raise at most restart_ratio_ x that much before it is restarted. O(1).
  void arm_repair_limit() noexcept {
    if (fresh_ && !fresh_measured_) {
      fresh_measured_ = true;
      stats_.fresh_plan_work = (restart_work_ + kUnit - 1U) / kUnit;
    }
    if (restart_ratio_ <= 0.0 || stats_.fresh_plan_work == 0) return;
    const double allowance = restart_ratio_ * static_cast<double>(stats_.fresh_plan_work);
    const std::uint64_t units = allowance < 1.0       ? 1U
                                : allowance >= 1.8e19 ? Search::kNoRaiseLimit
                                                      : static_cast<std::uint64_t>(allowance);
    const std::uint64_t now = search_.stats().raise_units;
    search_.set_raise_limit(units > Search::kNoRaiseLimit - now ? Search::kNoRaiseLimit
                                                                : now + units);
  }

  // Path extraction, with suffix reuse (PlannerConfig::reuse_path_suffix).
  //
  // touched_ holds a bit per cell, set when the search changes the cell's g
  // (DStarLite::set_change_marks) and when the cell is re-derived after a
  // change (its edges may differ). Invariant while reuse_valid_: when a
  // path is published, every bit within one cell of it is clear (the
  // cells extracted afresh have theirs cleared by continue_clear() at the
  // start of the next step, before anything can set a bit again; the
  // reused ones were checked clear). So a path cell whose 3x3(x3) block is
  // still clear has the same successors, edge costs and successor g as
  // when it was chosen: next_on_path() would choose the same next cell.
  // A new extraction first walks the last path back from the goal while
  // the blocks are clear (valid_from_), then extracts from the start; once
  // it reaches a cell of that clean suffix it copies the rest.

  void begin_extract() noexcept {
    ext_active_ = true;
    ext_n_ = 0;
    ext_s_ = start_;
    ext_heading_ = kLattice ? graph_.heading_of(start_) : start_heading_plain_;
    ext_fresh_ = 0;
    ext_copy_ = 0;
    const std::uint32_t n = stats_.path_length;
    ext_reuse_ = reuse_ && !cost_.has_turn_cost();
    ext_checking_ = ext_reuse_ && reuse_valid_ && n >= 2U;
    valid_from_ = ext_checking_ ? n - 1U : n;
  }

  // The walk back over the last path: one bit-block test per cell, kSmall.
  bool continue_check(Work& w) noexcept {
    while (ext_checking_) {
      if (valid_from_ == 0U) {
        ext_checking_ = false;
        break;
      }
      if (!w.afford(kSmall)) return false;
      w.charge(kSmall);
      if (touched_near(path_[valid_from_ - 1U])) {
        ext_checking_ = false;
        break;
      }
      --valid_from_;
    }
    return true;
  }

  // The index j >= valid_from_ (before the goal) with path_[j] == s, found
  // by its g (it falls along a path; a miss only costs the reuse), or n.
  std::uint32_t find_in_suffix(std::uint32_t s) const noexcept {
    const std::uint32_t n = stats_.path_length;
    if (valid_from_ + 1U >= n) return n;
    std::uint32_t lo = valid_from_;
    std::uint32_t hi = n - 2U;
    if (path_[lo] == s) return lo;
    const double gs = search_.g(s);
    if (gs == kInfinity) return n;
    // first index in [lo, hi] whose g is <= g(s)
    while (lo < hi) {
      const std::uint32_t mid = lo + (hi - lo) / 2U;
      if (search_.g(path_[mid]) > gs) {
        lo = mid + 1U;
      } else {
        hi = mid;
      }
    }
    return path_[lo] == s ? lo : n;
  }

  // Follows argmin c(s,t) + g(t) from the start (in greedy steering mode,
  // argmin c + g + T among successors with a smaller g, the paper's eq. 6;
  // the g condition rules out cycles), one unit per cell (its suffix
  // lookup, at most log2(path) + 2 g reads, included), into the back
  // buffer; a reused suffix is copied at kSmall per cell. The buffers swap when the goal is
  // reached, so a path that does not fit leaves the previous one intact. Bounded by the path
  // capacity, so a broken state can never loop forever. False: budget ran
  // out.
  bool continue_extract(Work& w, Status& out) noexcept {
    if (!continue_check(w)) return false;
    const std::uint32_t cap = stats_.path_capacity;
    for (;;) {
      if (ext_copy_ != 0U) {
        // copying path_[ext_copy_ ..] (the clean suffix), as many as affordable
        const std::uint32_t n = stats_.path_length;
        while (ext_copy_ < n) {
          if (ext_n_ == cap) {
            out = Status::kCapacityExceeded;
            return true;
          }
          std::uint64_t k = w.left / kSmall;
          if (k == 0U) return false;
          const std::uint32_t room = cap - ext_n_;
          const std::uint32_t left = n - ext_copy_;
          if (k > room) k = room;
          if (k > left) k = left;
          const auto m = static_cast<std::uint32_t>(k);
          w.charge(k * kSmall);
          for (std::uint32_t i = 0; i < m; ++i) back_[ext_n_ + i] = path_[ext_copy_ + i];
          ext_n_ += m;
          ext_copy_ += m;
          stats_.path_reused += m;
          if (ext_n_ > stats_.path_peak) stats_.path_peak = ext_n_;
        }
        publish();
        out = Status::kOk;
        return true;
      }
      if (ext_n_ == cap) {
        out = Status::kCapacityExceeded;
        return true;
      }
      if (!w.afford(kUnit)) return false;
      w.charge(kUnit);
      back_[ext_n_++] = path_entry(ext_s_);
      ++ext_fresh_;
      ++stats_.path_extracted;
      if (ext_n_ > stats_.path_peak) stats_.path_peak = ext_n_;
      if (graph_.is_goal(ext_s_)) {
        publish();
        out = Status::kOk;
        return true;
      }
      if (valid_from_ < stats_.path_length) {
        const std::uint32_t j = find_in_suffix(ext_s_);
        if (j < stats_.path_length) {
          ext_copy_ = j + 1U;  // path_[j] is ext_s_, already stored
          continue;
        }
      }
      int move = 0;
      const std::uint32_t next = next_on_path(ext_s_, ext_heading_, move);
      if (next == Search::kNone) {
        out = Status::kNoPath;
        return true;
      }
      ext_s_ = next;
      ext_heading_ = move;
    }
  }

  // What the path holds for search id s: its dense id (cell x kHeadings +
  // heading in lattice mode), which outlives a restart of the pool. O(1).
  std::uint32_t path_entry(std::uint32_t s) const noexcept {
    if constexpr (kLattice) {
      return graph_.storage_state(s);
    } else {
      return s;
    }
  }

  // The back buffer becomes the path; the blocks around its cells extracted
  // afresh are cleared by the next step (continue_clear), which restores
  // the invariant above.
  void publish() noexcept {
    std::uint32_t* t = path_;
    path_ = back_;
    back_ = t;
    stats_.path_length = ext_n_;
    reuse_valid_ = ext_reuse_;
    clear_next_ = 0;
    clear_end_ = ext_reuse_ ? ext_fresh_ : 0U;
  }

  // Clears the touched_ blocks of path_[clear_next_ .. clear_end_), kSmall
  // per cell. Runs first in every step, so no bit set after the publish is
  // lost (set_box and the like only queue work; bits are set in step()).
  bool continue_clear(Work& w) noexcept {
    while (clear_next_ < clear_end_) {
      if (!w.afford(kSmall)) return false;
      w.charge(kSmall);
      clear_near(path_[clear_next_++]);
    }
    return true;
  }

  void touch(std::uint32_t i) noexcept { touched_[i >> 6U] |= 1ULL << (i & 63U); }
  // The bits of touched_ for cells b, b + 1, b + 2 (one row of a block).
  std::uint64_t row_bits(std::uint32_t b) const noexcept {
    const std::uint32_t o = b & 63U;
    std::uint64_t v = touched_[b >> 6U] >> o;
    if (o > 61U) v |= touched_[(b >> 6U) + 1U] << (64U - o);
    return v & 7U;
  }
  void clear_row(std::uint32_t b) noexcept {
    const std::uint32_t o = b & 63U;
    touched_[b >> 6U] &= ~(7ULL << o);
    if (o > 61U) touched_[(b >> 6U) + 1U] &= ~(7ULL >> (64U - o));
  }
  // Whether a bit is set within one cell of free cell i (never a border
  // cell: its block lies inside the storage). O(3^(dim-1)) word reads.
  bool touched_near(std::uint32_t i) const noexcept {
    const std::uint32_t b = i - row_ - 1U;
    if constexpr (kDim == 2) {
      return (row_bits(b) | row_bits(b + row_) | row_bits(b + 2U * row_)) != 0U;
    } else {
      std::uint64_t any = 0;
      for (std::uint32_t z = 0; z < 3U; ++z) {
        const std::uint32_t r = b + z * plane_ - plane_;
        any |= row_bits(r) | row_bits(r + row_) | row_bits(r + 2U * row_);
      }
      return any != 0U;
    }
  }
  void clear_near(std::uint32_t i) noexcept {
    const std::uint32_t b = i - row_ - 1U;
    const std::uint32_t layers = kDim == 2 ? 1U : 3U;
    for (std::uint32_t z = 0; z < layers; ++z) {
      const std::uint32_t r = kDim == 2 ? b : b + z * plane_ - plane_;
      clear_row(r);
      clear_row(r + row_);
      clear_row(r + 2U * row_);
    }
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

  GridType grid_;
  Cost cost_{};
  Graph graph_;
  Search search_;
  std::uint32_t* path_ = nullptr;  ///< the published path
  std::uint32_t* back_ = nullptr;  ///< the one being extracted
  std::uint32_t start_ = 0;        ///< search state of the vehicle
  std::uint32_t start_cell_ = 0;   ///< its storage cell
  int start_heading_plain_ = kNoHeading;
  bool live_ = false;  ///< search seeded (goal and start known)
  std::uint32_t goal_ = 0;
  bool has_start_ = false;
  bool has_goal_ = false;
  bool ready_ = false;
  // recovery
  bool fresh_ = false;            ///< no change re-derived since the restart
  bool consistent_once_ = false;  ///< the search has been consistent since it
  bool failed_ = false;           ///< a fresh plan did not fit; waits for a change
  // repair restarts
  double restart_ratio_ = 0.0;      ///< PlannerConfig::replan_restart_ratio
  std::uint64_t restart_work_ = 0;  ///< search ticks since the last restart
  bool fresh_measured_ = false;     ///< fresh_plan_work taken since it
  // path extraction
  bool path_current_ = false;  ///< path_/last_result_ match the search
  bool ext_active_ = false;
  Status last_result_ = Status::kInProgress;
  std::uint32_t ext_n_ = 0;
  std::uint32_t ext_s_ = 0;
  int ext_heading_ = kNoHeading;
  // suffix reuse (begin_extract() has the invariant)
  std::uint64_t* touched_ = nullptr;  ///< plain mode: a bit per cell
  std::uint32_t row_ = 0;             ///< storage index step of one row
  std::uint32_t plane_ = 0;           ///< and of one layer (3D)
  bool reuse_ = false;                ///< PlannerConfig::reuse_path_suffix, plain mode
  bool reuse_valid_ = false;          ///< path_ and touched_ satisfy the invariant
  bool ext_reuse_ = false;            ///< this extraction keeps it
  bool ext_checking_ = false;         ///< walking the last path back
  std::uint32_t valid_from_ = 0;      ///< path_[valid_from_ ..] has clean blocks
  std::uint32_t ext_fresh_ = 0;       ///< cells extracted afresh so far
  std::uint32_t ext_copy_ = 0;        ///< next path_ index to copy, 0: not copying
  std::uint32_t clear_next_ = 0;      ///< continue_clear(): path_[next, end)
  std::uint32_t clear_end_ = 0;
  // re-derivation queue: dirty bit per cell, FIFO of cells, sweep on overflow
  std::uint64_t* dirty_ = nullptr;
  std::uint32_t dirty_words_ = 0;
  std::uint32_t* ring_ = nullptr;
  std::uint32_t ring_cap_ = 0;
  std::uint32_t ring_head_ = 0;
  std::uint32_t ring_size_ = 0;
  bool sweep_ = false;
  bool sweep_again_ = false;
  std::uint32_t sweep_word_ = 0;
  bool all_ = false;  ///< re-derive every cell (uniform current change)
  std::uint32_t all_next_ = 0;
  bool cur_active_ = false;
  std::uint32_t cur_cell_ = 0;
  int cur_h_ = 0;
  bool rederive_on_current_ = false;
  std::uint64_t field_ticks_ = 1;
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
