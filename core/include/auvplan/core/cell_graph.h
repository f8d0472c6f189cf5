// The search graph of the plain (non-heading) mode: one state per storage
// cell, edges to the 8 / 26 neighbours allowed by the grid's corner rule,
// costs from the Cost policy.
#pragma once

#include <cstdint>
#include <type_traits>

#include "auvplan/core/cost.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"

namespace auvplan {

template <int kDim, class Cost>
class CellGraph {
 public:
  using GridType = Grid<kDim>;
  static constexpr int kDims = kDim;
  static constexpr int kMoves = GridType::kMoves;

  CellGraph(const GridType& grid, const Cost& cost) noexcept : grid_(&grid), cost_(&cost) {}

  static constexpr int kHeadings = 1;  ///< no heading in the state
  /// D* Lite queues this graph's states in a BucketQueue (3D, length cost:
  /// measured faster there, and slower in 2D and with the full cost;
  /// docs/performance.md), others in an IndexedHeap.
  static constexpr bool kBucketQueue = kDim == 3 && std::is_same_v<Cost, LengthCost<3>>;
  /// D* Lite's searches from scratch sweep with an unordered queue
  /// (DStarLite::kSweeps): measured faster with every cost
  /// (docs/performance.md).
  static constexpr bool kSweep = true;
  /// c(s,t) == c(t,s) for every move (DStarLite::kSymmetricGraph): the
  /// length is, the full cost (threat at the cells, current) is not.
  static constexpr bool kSymmetric = std::is_same_v<Cost, LengthCost<kDim>>;
  static constexpr std::uint64_t states_for(std::uint64_t cells) noexcept { return cells; }
  static constexpr int kNoHeading = kMoves;

  void set_goal(std::uint32_t goal) noexcept { goal_ = goal; }
  [[nodiscard]] std::uint32_t state(std::uint32_t cell, int /*heading*/) const noexcept {
    return cell;
  }
  [[nodiscard]] std::uint32_t cell_of(std::uint32_t s) const noexcept { return s; }
  /// Not a state (LatticeGraph's compressed storage has absent ones; here
  /// every cell is a state). The cell of a path entry. O(1).
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;
  static constexpr std::uint32_t storage_cell_of(std::uint32_t s) noexcept { return s; }
  [[nodiscard]] int heading_of(std::uint32_t /*s*/) const noexcept { return kNoHeading; }
  [[nodiscard]] std::uint32_t goal() const noexcept { return goal_; }

  [[nodiscard]] std::uint32_t num_states() const noexcept { return grid_->storage_cells(); }
  [[nodiscard]] bool is_goal(std::uint32_t s) const noexcept { return s == goal_; }
  template <class F>
  void for_each_goal(F&& f) const {
    f(goal_);
  }

  /// A lower bound of the cost from state a to state b (Cost::heuristic).
  [[nodiscard]] double heuristic(std::uint32_t a, std::uint32_t b) const noexcept {
    return heuristic(grid_->cell(a), grid_->cell(b));
  }
  /// The same heuristic from grid cells (the search caches the start's cell
  /// and derives a neighbour's from the expanded one: no index division).
  [[nodiscard]] Cell point(std::uint32_t s) const noexcept { return grid_->cell(s); }
  [[nodiscard]] double heuristic(const Cell& a, const Cell& b) const noexcept {
    return cost_->heuristic(b.x - a.x, b.y - a.y, b.z - a.z);
  }

  // Both directions read the 3x3(x3) occupancy around the expanded cell
  // once and test each move's unit box with one mask: the box between two
  // neighbours is the same seen from either end.
  template <class F>
  void for_each_successor(std::uint32_t s, F&& f) const {
    if (grid_->blocked(s)) return;
    std::uint32_t moves = grid_->allowed_moves(grid_->neighbourhood(s));
    while (moves != 0U) {  // at most kMoves rounds, ascending d
      const int d = __builtin_ctz(moves);
      moves &= moves - 1U;
      const std::uint32_t t = grid_->neighbour(s, d);
      const double c = edge(s, t, d);
      if (c < kInfinity) f(t, c, d);
    }
  }

  /// for_each_successor among the neighbours t with keep(t) only: keep is
  /// asked first, for every neighbour, so the occupancy words and the edge
  /// costs of the others are never read (re-derivation and path extraction
  /// skip the successors with g = inf). The same successors, costs and
  /// order as for_each_successor, less those not kept. O(kMoves).
  template <class K, class F>
  void for_each_successor_if(std::uint32_t s, K&& keep, F&& f) const {
    if (grid_->blocked(s)) return;  // also every border cell: neighbours in range below
    std::uint32_t wanted = 0;
    for (int d = 0; d < kMoves; ++d) {
      if (keep(grid_->neighbour(s, d))) wanted |= 1U << static_cast<unsigned>(d);
    }
    if (wanted == 0U) return;
    std::uint32_t moves = grid_->allowed_moves(grid_->neighbourhood(s)) & wanted;
    while (moves != 0U) {  // ascending d, as for_each_successor
      const int d = __builtin_ctz(moves);
      moves &= moves - 1U;
      const std::uint32_t t = grid_->neighbour(s, d);
      const double c = edge(s, t, d);
      if (c < kInfinity) f(t, c, d);
    }
  }

  template <class F>
  void for_each_predecessor(std::uint32_t t, F&& f) const {
    if (grid_->blocked(t)) return;
    std::uint32_t moves = grid_->allowed_moves(grid_->neighbourhood(t));
    while (moves != 0U) {  // at most kMoves rounds, ascending e
      // s = t + offset(e) reaches t with the opposite move, over the same box
      const int e = __builtin_ctz(moves);
      moves &= moves - 1U;
      const std::uint32_t s = grid_->neighbour(t, e);
      const int d = Moves<kDim>::opposite(e);
      const double c = edge(s, t, d);
      if (c < kInfinity) f(s, c, d);
    }
  }

 private:
  // The plain length cost is a constant table (compile-time policy).
  double edge(std::uint32_t s, std::uint32_t t, int d) const noexcept {
    if constexpr (std::is_same_v<Cost, LengthCost<kDim>>) {
      return MoveTable<kDim>::kTable.length[d];
    } else {
      return cost_->edge(s, t, d);
    }
  }

  const GridType* grid_;
  const Cost* cost_;
  std::uint32_t goal_ = 0;
};

}  // namespace auvplan
