// A scenario as auvplan-node sees it: the node map bytes (`auvplan export
// --node-map`, node/include/auvplan/node/node_map.h) and the set-up the node
// does from the scenario itself (both used by tools/node/main.cpp and by the
// round-trip test). Host-only: allocates, throws ScenarioError.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "auvplan/core/geometry.h"
#include "auvplan/core/status.h"
#include "scenario.h"

namespace auvplan::cli {

/// True when the node applies the scenario's static obstacles at start-up: a
/// sensor mission with `prior: none` starts on an empty map (the obstacles
/// are the truth that ObstacleReports reveal; docs/scenarios.md).
inline bool node_applies_obstacles(const Scenario& s) noexcept {
  return !s.sensor.enabled || s.sensor.prior_static;
}

/// The node map of `s`: the cells the node blocks at start-up, the per-cell
/// current as the planner stores it (int16 mm/s; a cell whose current the
/// planner refuses, beyond +-32.767 m/s or not finite, stays 0 as in the
/// node), the cost parameters, start and goal. Throws ScenarioError (field
/// "dims") if the grid is beyond what a node map holds. O(cells + box cells).
std::vector<std::uint8_t> node_map_bytes(const Scenario& s);

/// Writes node_map_bytes(s) to `path`; throws ScenarioError naming `path`.
void write_node_map_file(const Scenario& s, const std::string& path);

/// The node's start-up set-up from a scenario: the static obstacles (unless
/// a sensor mission without prior) and the per-cell current, in file and
/// storage order. O(box cells + cells) planner calls.
template <class Planner>
void apply_scenario(const Scenario& s, Planner& planner) {
  if (node_applies_obstacles(s)) {
    for (const Box& b : s.obstacles) (void)planner.set_box(b.lo, b.hi, true);
  }
  if (s.current.per_cell()) {
    for (std::int32_t z = 0; z < s.dims.depth; ++z) {
      for (std::int32_t y = 0; y < s.dims.height; ++y) {
        for (std::int32_t x = 0; x < s.dims.width; ++x) {
          const Cell c{x, y, z};
          (void)planner.set_current(c, s.current.at(c));
        }
      }
    }
  }
}

}  // namespace auvplan::cli
