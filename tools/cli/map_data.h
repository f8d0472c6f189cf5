// Per-cell views of a scenario for plots and ParaView (docs/tools.md):
// initial occupancy, cells changed by later events, the Euclidean obstacle
// distance and the current, plus writers for the legacy VTK files and the
// JSON the plot script reads. Host-only; allocates.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run.h"
#include "scenario.h"

namespace auvplan::cli {

/// Distances are exact up to this many cells and written as this value
/// beyond (the core's largest r_max: farther obstacles never cost anything).
constexpr double kDistanceCap = 15.0;

struct MapData {
  int dim = 2;
  Dims dims{};
  /// Per cell, x fastest, then y, then z (cell index x + W (y + H z)).
  std::vector<std::uint8_t> occupied;  ///< initial map: static + after_moves 0 events
  std::vector<std::uint8_t> event;     ///< 0, 1 blocked by a later event, 2 freed by one
  std::vector<float> distance;         ///< d as the scenario measures it, <= kDistanceCap
  std::vector<float> u, v, w;          ///< current (m/s)

  std::size_t cells() const noexcept { return occupied.size(); }
  std::size_t index(std::int32_t x, std::int32_t y, std::int32_t z) const noexcept {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(dims.width) *
               (static_cast<std::size_t>(y) +
                static_cast<std::size_t>(dims.height) * static_cast<std::size_t>(z));
  }
};

/// Builds the per-cell view. O(cells + obstacle cells * 15^dim).
MapData map_data(const Scenario& s);

/// Legacy VTK ASCII STRUCTURED_POINTS with CELL_DATA occupancy, event,
/// distance, danger (d <= r_max) and current. False with `error` on I/O failure.
bool write_vtk_grid(const std::string& path, const Scenario& s, const MapData& m,
                    std::string& error);
/// Legacy VTK ASCII POLYDATA: one polyline per path (initial, replans,
/// executed) with CELL_DATA `kind` (0 initial, 1 replan, 2 executed).
bool write_vtk_paths(const std::string& path, const RunResult& r, std::string& error);

/// Everything the plot script needs: scenario, map arrays, the run's JSON.
nlohmann::ordered_json plot_json(const Scenario& s, const MapData& m, const RunResult& r);

/// `base.vtk` -> `base_paths.vtk` (any other name: NAME_paths.vtk).
std::string paths_file_for(const std::string& grid_file);

}  // namespace auvplan::cli

namespace auvplan::cli {

/// Loads and runs `file` for export/plot. Prints errors to stderr as
/// `plan` does. Returns false (with the exit code in `code`) when there is
/// nothing to draw: invalid input (3) or capacity refused before a run (4).
/// A run that ends in no_path still returns true, with code 2.
bool load_and_run(const std::string& file, Scenario& s, RunResult& r, int& code,
                  Timeline* timeline = nullptr);

}  // namespace auvplan::cli
