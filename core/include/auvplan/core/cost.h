// Edge-cost policies. A policy is a compile-time interface used by the
// search graphs (no virtual calls in the expansion loop):
//   double edge(std::uint32_t from, std::uint32_t to, int move) const;
//       cost of the allowed move `move` from storage cell `from` to `to`,
//       > 0, or kInfinity when the move is infeasible;
//   double heuristic_scale() const;
//       a factor f such that edge(...) >= f * move length for every edge,
//       so that f * grid_distance is an admissible, consistent heuristic;
//   double heuristic(dx, dy, dz) const;
//       a lower bound h(D) of the cost of any path whose moves add up to D,
//       with h(D) <= c + h(D - v) for every move v of cost c (consistent)
//       and h(A + B) <= h(A) + h(B) (D* Lite's k_m); f * grid_distance(D)
//       qualifies;
//   bool heuristic_pending() const;  std::uint32_t build_heuristic(units);
//       a heuristic being rebuilt in slices: no search reads heuristic()
//       until heuristic_pending() is false;
//   double turn(int incoming, int outgoing) const;   // steering term T >= 0
//   bool has_turn_cost() const;                      // any T > 0 at all
//   double threat(std::uint32_t cell) const;         // kInfinity: cannot enter
//   struct Params; bytes_required(dims, params); init(arena, grid, params);
//   template <class F> void on_cell_changed(std::uint32_t cell, bool blocked, F&& f);
//       keeps derived fields current; f(q) for each cell whose edges changed;
//   or the queued form (GridPlanner prefers it when present):
//   void note_cell_changed(std::uint32_t cell, bool blocked);      // O(1)
//   bool field_repair_pending() const;                             // O(1)
//   template <class F> std::uint32_t repair_field(std::uint32_t max_units, F&& f);
//       at most max_units units of derived-field repair, f(q) for each cell
//       whose edges into it changed; returns the units used;
//   kFieldReadsPerUnit: neighbour reads one repair unit costs.
#pragma once

#include <cstdint>

#include <cstddef>

#include "auvplan/core/arena.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/status.h"

namespace auvplan {

/// The plain cost: the move length (1, sqrt 2 or sqrt 3 cells).
template <int kDim>
struct LengthCost {
  struct Params {};
  static constexpr std::size_t bytes_required(const Dims& /*dims*/, const Params& /*p*/) noexcept {
    return 0;
  }
  [[nodiscard]] Status init(Arena& /*arena*/, const Grid<kDim>& /*grid*/,
                            const Params& /*p*/) noexcept {
    return Status::kOk;
  }
  double turn(int /*incoming*/, int /*outgoing*/) const noexcept { return 0.0; }
  double threat(std::uint32_t /*cell*/) const noexcept { return 0.0; }
  bool has_turn_cost() const noexcept { return false; }
  template <class F>
  void on_cell_changed(std::uint32_t /*cell*/, bool /*blocked*/, F&& /*changed*/) noexcept {}
  void note_cell_changed(std::uint32_t /*cell*/, bool /*blocked*/) noexcept {}
  bool field_repair_pending() const noexcept { return false; }
  template <class F>
  std::uint32_t repair_field(std::uint32_t /*max_units*/, F&& /*changed*/) noexcept {
    return 0;
  }
  static constexpr std::uint32_t kFieldReadsPerUnit = 1;
  double edge(std::uint32_t /*from*/, std::uint32_t /*to*/, int move) const noexcept {
    return Moves<kDim>::move(move).length;
  }
  double heuristic_scale() const noexcept { return 1.0; }
  double heuristic(std::int32_t dx, std::int32_t dy, std::int32_t dz) const noexcept {
    return grid_distance(dx, dy, dz);
  }
  bool heuristic_pending() const noexcept { return false; }
  std::uint32_t build_heuristic(std::uint32_t /*max_units*/) noexcept { return 0; }
};

}  // namespace auvplan
