// The search graph of the lattice (exact steering) mode: a state is a cell
// and the move that entered it (or "no heading" for a vehicle that has not
// moved yet), so the steering term T is an ordinary edge cost and D* Lite
// minimises the full cost exactly. States: cells x (moves + 1).
#pragma once

#include <cstdint>

#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"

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

  /// States per storage cell times cells; kept under 2^32 by the caller.
  static constexpr std::uint64_t states_for(std::uint64_t cells) noexcept {
    return cells * static_cast<std::uint64_t>(kHeadings);
  }

  void set_goal(std::uint32_t goal_cell) noexcept { goal_ = goal_cell; }
  [[nodiscard]] std::uint32_t state(std::uint32_t cell, int heading) const noexcept {
    return cell * static_cast<std::uint32_t>(kHeadings) + static_cast<std::uint32_t>(heading);
  }
  [[nodiscard]] std::uint32_t cell_of(std::uint32_t s) const noexcept {
    return s / static_cast<std::uint32_t>(kHeadings);
  }
  [[nodiscard]] int heading_of(std::uint32_t s) const noexcept {
    return static_cast<int>(s % static_cast<std::uint32_t>(kHeadings));
  }

  [[nodiscard]] std::uint32_t num_states() const noexcept {
    return static_cast<std::uint32_t>(states_for(grid_->storage_cells()));
  }
  [[nodiscard]] bool is_goal(std::uint32_t s) const noexcept { return cell_of(s) == goal_; }
  template <class F>
  void for_each_goal(F&& f) const {
    for (int h = 0; h < kHeadings; ++h) f(state(goal_, h));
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

  template <class F>
  void for_each_successor(std::uint32_t s, F&& f) const {
    const std::uint32_t cell = cell_of(s);
    const int h = heading_of(s);
    if (grid_->blocked(cell)) return;
    const std::uint32_t nb = grid_->neighbourhood(cell);
    for (int d = 0; d < kMoves; ++d) {
      if ((nb & grid_->box_mask(d)) != 0U) continue;
      const std::uint32_t next = grid_->neighbour(cell, d);
      const double c = cost_->edge(cell, next, d);
      if (c < kInfinity) f(state(next, d), c + cost_->turn(h, d), d);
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
    for (int d = 0; d < kMoves; ++d) {
      if (keep(state(grid_->neighbour(cell, d), d))) wanted |= 1U << static_cast<unsigned>(d);
    }
    if (wanted == 0U) return;
    const std::uint32_t nb = grid_->neighbourhood(cell);
    while (wanted != 0U) {  // ascending d, as for_each_successor
      const int d = __builtin_ctz(wanted);
      wanted &= wanted - 1U;
      if ((nb & grid_->box_mask(d)) != 0U) continue;
      const std::uint32_t next = grid_->neighbour(cell, d);
      const double c = cost_->edge(cell, next, d);
      if (c < kInfinity) f(state(next, d), c + cost_->turn(h, d), d);
    }
  }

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
    for (int h = 0; h < kHeadings; ++h) f(state(from, h), c + cost_->turn(h, d), d);
  }

 private:
  const GridType* grid_;
  const Cost* cost_;
  std::uint32_t goal_ = 0;
};

}  // namespace auvplan
