// The search graph of the lattice (exact steering) mode: a state is a cell
// and the move that entered it (or "no heading" for a vehicle that has not
// moved yet), so the steering term T is an ordinary edge cost and D* Lite
// minimises the full cost exactly. States: cells x (moves + 1).
//
// Storage (init()): dense, every storage cell owns kHeadings search ids
// (id = cell x kHeadings + heading); or compressed, a fixed pool of cell
// blocks handed out on first touch (PlannerConfig::lattice_cells): a cell
// gets the kHeadings ids block x kHeadings + heading when the search first
// relaxes one of its states, so D* Lite's per-state arrays (g, the heap's
// position index) only cover the cells the search reaches. A cell without
// a block has g = rhs = inf in every heading. The search visits the same
// states in the same order either way (successors and predecessors keep
// their order; ids only index storage), so the answers are the same.
#pragma once

#include <cstddef>
#include <cstdint>

#include "auvplan/core/arena.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/status.h"

namespace auvplan {

template <int kDim, class Cost>
class LatticeGraph {
 public:
  using GridType = Grid<kDim>;
  static constexpr int kDims = kDim;
  static constexpr int kMoves = GridType::kMoves;
  static constexpr int kHeadings = kMoves + 1;
  static constexpr int kNoHeading = kMoves;
  /// D* Lite's searches from scratch sweep with an unordered queue
  /// (DStarLite::kSweeps; docs/performance.md).
  static constexpr bool kSweep = true;

  LatticeGraph(const GridType& grid, const Cost& cost) noexcept : grid_(&grid), cost_(&cost) {}

  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;

  void set_goal(std::uint32_t goal_cell) noexcept { goal_ = goal_cell; }

  /// Dense search states for `cells` storage cells (kept under 2^32 by the
  /// caller). O(1).
  static constexpr std::uint64_t states_for(std::uint64_t cells) noexcept {
    return cells * static_cast<std::uint64_t>(kHeadings);
  }
  /// Arena bytes init() takes: none when dense (blocks 0 or >= cells),
  /// else a block index per storage cell and an owner per block. O(1).
  static constexpr std::size_t bytes_required(std::uint64_t cells, std::uint32_t blocks) noexcept {
    if (blocks == 0 || blocks >= cells) return 0;
    return arena_bytes_for<std::uint32_t>(static_cast<std::size_t>(cells)) +
           arena_bytes_for<std::uint32_t>(blocks);
  }

  /// Lays out the storage for the grid's storage cells: dense when `blocks`
  /// is 0 or at least the cell count, else a pool of max(blocks, 2) cell
  /// blocks (the start's and the goal's always fit). O(cells).
  [[nodiscard]] Status init(Arena& arena, std::uint32_t blocks) noexcept {
    cells_ = grid_->storage_cells();
    dense_ = blocks == 0 || blocks >= cells_;
    capacity_ = dense_ ? cells_ : (blocks < 2U ? 2U : blocks);
    used_ = 0;
    peak_ = 0;
    overflowed_ = false;
    index_ = nullptr;
    owner_ = nullptr;
    if (dense_) return Status::kOk;
    index_ = arena.take<std::uint32_t>(cells_);
    owner_ = arena.take<std::uint32_t>(capacity_);
    if (index_ == nullptr || owner_ == nullptr) return Status::kCapacityExceeded;
    for (std::uint32_t i = 0; i < cells_; ++i) index_[i] = kNone;
    return Status::kOk;
  }

  /// Whether storage is compressed (a block pool). O(1).
  [[nodiscard]] bool compressed() const noexcept { return !dense_; }
  /// Cell blocks in the pool (every storage cell when dense), in use since
  /// the last reset_blocks(), and the most in use at once since init().
  /// O(1).
  [[nodiscard]] std::uint32_t block_capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::uint32_t blocks_used() const noexcept { return dense_ ? capacity_ : used_; }
  [[nodiscard]] std::uint32_t blocks_peak() const noexcept { return dense_ ? capacity_ : peak_; }
  /// Whether a block was refused since the last reset_blocks() (the pool was
  /// full): the search missed states, its result is void. O(1).
  [[nodiscard]] bool overflowed() const noexcept { return overflowed_; }

  /// Frees every block, for a search restarted from scratch (whose reset
  /// clears g and empties the queue for all ids). O(1): a cell's index is
  /// valid only while it points below used_ at a block that names the cell.
  void reset_blocks() noexcept {
    used_ = 0;
    overflowed_ = false;
  }

  /// The search id of (cell, heading), or kNone when the cell has no block
  /// (all its states at g = rhs = inf). O(1).
  [[nodiscard]] std::uint32_t state(std::uint32_t cell, int heading) const noexcept {
    const std::uint32_t b = block_of(cell);
    return b == kNone
               ? kNone
               : b * static_cast<std::uint32_t>(kHeadings) + static_cast<std::uint32_t>(heading);
  }
  /// state(), giving the cell a block first if it has none; kNone (and
  /// overflowed()) when the pool is full. O(1).
  [[nodiscard]] std::uint32_t acquire_state(std::uint32_t cell, int heading) const noexcept {
    const std::uint32_t b = acquire(cell);
    return b == kNone
               ? kNone
               : b * static_cast<std::uint32_t>(kHeadings) + static_cast<std::uint32_t>(heading);
  }
  /// Whether the cell has a block. O(1).
  [[nodiscard]] bool has_block(std::uint32_t cell) const noexcept {
    return block_of(cell) != kNone;
  }
  [[nodiscard]] std::uint32_t cell_of(std::uint32_t s) const noexcept {
    const std::uint32_t b = s / static_cast<std::uint32_t>(kHeadings);
    return dense_ ? b : owner_[b];
  }
  [[nodiscard]] int heading_of(std::uint32_t s) const noexcept {
    return static_cast<int>(s % static_cast<std::uint32_t>(kHeadings));
  }
  /// The dense id (cell x kHeadings + heading) of search id s: what the
  /// planner's path holds, valid after the blocks are reset. O(1).
  [[nodiscard]] std::uint32_t storage_state(std::uint32_t s) const noexcept {
    return cell_of(s) * static_cast<std::uint32_t>(kHeadings) +
           static_cast<std::uint32_t>(heading_of(s));
  }
  /// The cell of a dense id (storage_state()). O(1).
  static constexpr std::uint32_t storage_cell_of(std::uint32_t full) noexcept {
    return full / static_cast<std::uint32_t>(kHeadings);
  }

  /// Search ids: kHeadings per block. O(1).
  [[nodiscard]] std::uint32_t num_states() const noexcept {
    return static_cast<std::uint32_t>(states_for(dense_ ? grid_->storage_cells() : capacity_));
  }
  [[nodiscard]] bool is_goal(std::uint32_t s) const noexcept { return cell_of(s) == goal_; }
  /// The goal's kHeadings states (its block acquired first). O(kHeadings).
  template <class F>
  void for_each_goal(F&& f) const {
    const std::uint32_t b = acquire(goal_);
    if (b == kNone) return;
    for (int h = 0; h < kHeadings; ++h) {
      f(b * static_cast<std::uint32_t>(kHeadings) + static_cast<std::uint32_t>(h));
    }
  }

  /// A lower bound of the cost from state a to state b (Cost::heuristic).
  [[nodiscard]] double heuristic(std::uint32_t a, std::uint32_t b) const noexcept {
    return heuristic(point(a), point(b));
  }
  /// The grid cell of state s and the heuristic between grid cells (see
  /// CellGraph).
  [[nodiscard]] Cell point(std::uint32_t s) const noexcept { return grid_->cell(cell_of(s)); }
  [[nodiscard]] double heuristic(const Cell& a, const Cell& b) const noexcept {
    return cost_->heuristic(b.x - a.x, b.y - a.y, b.z - a.z);
  }

  /// f(t, c(s,t), move) for the successors t of s that have a block (the
  /// others are at g = inf, which no caller can use). O(kMoves).
  template <class F>
  void for_each_successor(std::uint32_t s, F&& f) const {
    const std::uint32_t cell = cell_of(s);
    const int h = heading_of(s);
    if (grid_->blocked(cell)) return;
    const std::uint32_t nb = grid_->neighbourhood(cell);
    for (int d = 0; d < kMoves; ++d) {
      if ((nb & grid_->box_mask(d)) != 0U) continue;
      const std::uint32_t next = grid_->neighbour(cell, d);
      const std::uint32_t t = state(next, d);
      if (t == kNone) continue;
      const double c = cost_->edge(cell, next, d);
      if (c < kInfinity) f(t, c + cost_->turn(h, d), d);
    }
  }

  /// for_each_successor among the successor states t with keep(t) only
  /// (asked first, so the others' occupancy and edge costs are never read;
  /// see CellGraph). Same successors, costs and order, less those not kept.
  /// O(kMoves).
  template <class K, class F>
  void for_each_successor_if(std::uint32_t s, K&& keep, F&& f) const {
    const std::uint32_t cell = cell_of(s);
    const int h = heading_of(s);
    if (grid_->blocked(cell)) return;
    std::uint32_t wanted = 0;
    std::uint32_t ids[kMoves];
    for (int d = 0; d < kMoves; ++d) {
      const std::uint32_t t = state(grid_->neighbour(cell, d), d);
      ids[d] = t;
      if (t != kNone && keep(t)) wanted |= 1U << static_cast<unsigned>(d);
    }
    if (wanted == 0U) return;
    const std::uint32_t nb = grid_->neighbourhood(cell);
    while (wanted != 0U) {  // ascending d, as for_each_successor
      const int d = __builtin_ctz(wanted);
      wanted &= wanted - 1U;
      if ((nb & grid_->box_mask(d)) != 0U) continue;
      const std::uint32_t next = grid_->neighbour(cell, d);
      const double c = cost_->edge(cell, next, d);
      if (c < kInfinity) f(ids[d], c + cost_->turn(h, d), d);
    }
  }

  /// f(s, c(s,t), move) for the kHeadings predecessors of t, all in one
  /// cell, whose block is acquired first (the caller relaxes them); none
  /// when the pool is full (overflowed()). O(kHeadings).
  template <class F>
  void for_each_predecessor(std::uint32_t t, F&& f) const {
    const int d = heading_of(t);
    if (d == kNoHeading) return;  // nothing arrives without a heading
    const std::uint32_t cell = cell_of(t);
    if (grid_->blocked(cell)) return;
    const int back = Moves<kDim>::opposite(d);
    if ((grid_->neighbourhood(cell) & grid_->box_mask(back)) != 0U) return;  // same box
    const std::uint32_t from = grid_->neighbour(cell, back);
    const double c = cost_->edge(from, cell, d);
    if (!(c < kInfinity)) return;
    const std::uint32_t b = acquire(from);
    if (b == kNone) return;
    const std::uint32_t base = b * static_cast<std::uint32_t>(kHeadings);
    for (int h = 0; h < kHeadings; ++h) {
      f(base + static_cast<std::uint32_t>(h), c + cost_->turn(h, d), d);
    }
  }

 private:
  std::uint32_t block_of(std::uint32_t cell) const noexcept {
    if (dense_) return cell;
    const std::uint32_t b = index_[cell];
    return b < used_ && owner_[b] == cell ? b : kNone;
  }
  // The search only reads the graph (const); the pool is its one piece of
  // state that grows with the search, hence mutable.
  std::uint32_t acquire(std::uint32_t cell) const noexcept {
    const std::uint32_t b = block_of(cell);
    if (b != kNone) return b;
    if (used_ == capacity_) {
      overflowed_ = true;
      return kNone;
    }
    const std::uint32_t n = used_++;
    if (used_ > peak_) peak_ = used_;
    index_[cell] = n;
    owner_[n] = cell;
    return n;
  }

  const GridType* grid_;
  const Cost* cost_;
  std::uint32_t goal_ = 0;
  std::uint32_t cells_ = 0;     ///< storage cells
  std::uint32_t capacity_ = 0;  ///< blocks (cells_ when dense)
  bool dense_ = true;
  std::uint32_t* index_ = nullptr;  ///< compressed: block of each cell (valid: see block_of)
  std::uint32_t* owner_ = nullptr;  ///< compressed: cell of each block
  mutable std::uint32_t used_ = 0;
  mutable std::uint32_t peak_ = 0;
  mutable bool overflowed_ = false;
};

}  // namespace auvplan
