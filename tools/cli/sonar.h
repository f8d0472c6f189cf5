// The simulated sonar of sensor missions (docs/scenarios.md, "Sensor missions"), shared by
// `auvplan plan` (tools/cli/run.cpp) and `auvplan-sim` (tools/sim): which
// cells a vehicle at a cell sees on the truth map. Header only, no
// allocation; the callers own the maps.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "auvplan/core/cost_model.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/waypoints.h"
#include "scenario.h"

namespace auvplan::cli {

/// Calls see(q) for every cell q inside the grid `dims` (dim 2: z = 0 only)
/// that the sonar at cell v sees and for which wanted(q) holds: a
/// neighbour of v (contact, always), or a cell within sensor.range of v
/// (Euclidean between centres), inside the field of view (half-angle
/// sensor.fov / 2 around `dir`; dir zero or fov >= 360: all round) and in
/// line of sight (the segment between the centres crosses no cell for
/// which truth_blocked() holds, its ends excepted; waypoint_detail::walk).
/// wanted() is tested first, so a caller can skip cells it already knows.
/// O(R^dim) cells with R = max(1, floor(range)), each O(R) for the sight
/// line.
template <class Wanted, class TruthBlocked, class See>
void sonar_scan(const Dims& dims, int dim, const SensorSpec& sensor, const Cell& v, const Vec3& dir,
                Wanted&& wanted, TruthBlocked&& truth_blocked, See&& see) {
  const double range = sensor.range;
  const auto ri = static_cast<std::int32_t>(std::floor(range));
  const std::int32_t rr = ri < 1 ? 1 : ri;
  const std::int32_t rz = dim == 2 ? 0 : rr;
  const double dir_norm = dir.norm();
  const bool all_round = dir_norm <= 0.0 || sensor.fov >= 360.0;
  const double cos_half = std::cos(sensor.fov * 0.5 * kPi / 180.0);
  const Vec3 unit = all_round ? Vec3::Zero() : Vec3(dir / dir_norm);
  for (std::int32_t dz = -rz; dz <= rz; ++dz) {
    for (std::int32_t dy = -rr; dy <= rr; ++dy) {
      for (std::int32_t dx = -rr; dx <= rr; ++dx) {
        const Cell q{v.x + dx, v.y + dy, v.z + dz};
        if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= dims.width || q.y >= dims.height ||
            q.z >= dims.depth)
          continue;
        if (!wanted(q)) continue;
        const bool contact = std::abs(dx) <= 1 && std::abs(dy) <= 1 && std::abs(dz) <= 1;
        if (!contact) {
          const double d2 = static_cast<double>(dx * dx + dy * dy + dz * dz);
          if (d2 > range * range) continue;
          if (!all_round && Vec3(dx, dy, dz).dot(unit) < cos_half * std::sqrt(d2)) continue;
          const bool clear = waypoint_detail::walk(
              v, q,
              [&](const Cell& c, double, double) { return c == v || c == q || !truth_blocked(c); },
              [](const Cell&) { return true; });
          if (!clear) continue;
        }
        see(q);
      }
    }
  }
}

}  // namespace auvplan::cli
