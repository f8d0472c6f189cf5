// The paper's path metrics (docs/metrics.md) for any path, computed with
// the same cost model the planner uses.
#pragma once

#include <cstdint>

#include "auvplan/core/cost_model.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/status.h"

namespace auvplan {

struct PathMetrics {
  double L = 0.0;          ///< sum of move lengths (cells)
  double num = 0.0;        ///< path cells with d <= r_max
  double turn = 0.0;       ///< (4/pi) sum |theta|, 45-degree units
  double S1 = 0.0;         ///< num + L
  double S2 = 0.0;         ///< turn + L
  double S3 = 0.0;         ///< num + turn + L (the paper's Table 3 score)
  double moves = 0.0;      ///< number of moves (the paper's L in its Tables 1 to 3)
  double S1_moves = 0.0;   ///< num + moves
  double S2_moves = 0.0;   ///< turn + moves
  double S3_moves = 0.0;   ///< num + turn + moves
  double energy = 0.0;     ///< energy-model cost in the scenario current
  double delta_sum = 0.0;  ///< sum of the paper model's delta (unscaled by a)
  double cost = 0.0;       ///< sum of edge costs + k * turn (the planned objective)
};

/// Metrics of the path cells[0..n) (grid storage indices, consecutive cells
/// neighbours). `incoming` is the move that brought the vehicle to cells[0]
/// (or the no-heading value Moves<kDim>::kCount): its turn is counted, so a
/// replanned path's cost is comparable with the optimum from that heading.
/// kInvalidArgument if two consecutive cells are not neighbours. O(n).
template <int kDim>
[[nodiscard]] Status path_metrics(const Grid<kDim>& grid, const CostModel<kDim>& cost,
                                  const std::uint32_t* cells, std::uint32_t n, int incoming,
                                  PathMetrics& out) noexcept {
  using M = Moves<kDim>;
  out = PathMetrics{};
  int heading = incoming;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (cost.dangerous(cells[i])) out.num += 1.0;
    if (i + 1 == n) break;
    const Cell a = grid.cell(cells[i]);
    const Cell b = grid.cell(cells[i + 1]);
    const int d = M::index_of(b.x - a.x, b.y - a.y, b.z - a.z);
    if (d < 0) return Status::kInvalidArgument;
    const Vec3 w = cost.current().on_edge(cells[i], cells[i + 1]);
    out.L += M::move(d).length;
    out.moves += 1.0;
    out.energy += cost.energy_base(d, w);
    out.delta_sum += cost.paper_delta(d, w);
    out.cost += cost.edge(cells[i], cells[i + 1], d) + cost.turn(heading, d);
    if (heading != M::kCount) out.turn += 4.0 / kPi * CostModel<kDim>::angle(heading, d);
    heading = d;
  }
  out.S1 = out.num + out.L;
  out.S2 = out.turn + out.L;
  out.S3 = out.num + out.turn + out.L;
  out.S1_moves = out.num + out.moves;
  out.S2_moves = out.turn + out.moves;
  out.S3_moves = out.num + out.turn + out.moves;
  return Status::kOk;
}

}  // namespace auvplan
