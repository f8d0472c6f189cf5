// Scenario files (schema and decisions: docs/scenarios.md):
// load a YAML (or JSON) file and validate it completely into a plain
// Scenario. Host-only: allocates and throws ScenarioError.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "auvplan/core/cost_model.h"
#include "auvplan/core/geometry.h"
#include "geo.h"

namespace auvplan::cli {

/// An input problem: "FILE: FIELD: REASON" in what(), the parts kept apart.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, const std::string& field, const std::string& reason);
  const std::string& file() const noexcept { return file_; }
  const std::string& field() const noexcept { return field_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_;
  std::string field_;
  std::string reason_;
};

/// Inclusive cell box; a `cell:` obstacle is a box with lo == hi. `field`
/// names its origin in the file (for messages), e.g. "obstacles[2].box".
struct Box {
  Cell lo;
  Cell hi;
  std::string field;
};

/// `on_path: {ahead: N, size: [...]}` in an event's add: a box of `size`
/// cells centred on the path cell N moves ahead of the vehicle when the
/// event fires, clipped so it covers neither the vehicle's cell nor the goal.
struct OnPath {
  std::int64_t ahead = 1;
  Cell size{1, 1, 1};
  std::string field;  ///< "events[i].add[j].on_path"
};

struct Event {
  std::int64_t after_moves = 0;
  std::vector<Box> add;             ///< applied first
  std::vector<OnPath> add_on_path;  ///< then these (placed on the path at the time)
  std::vector<Box> clear;           ///< then these
  std::string field;                ///< "events[i]"
};

/// `sensor: {range: R, fov: DEG, prior: none | static}` (docs/scenarios.md, "Sensor missions"):
/// the map is the truth and the vehicle learns it as it moves.
struct SensorSpec {
  bool enabled = false;
  double range = 0.0;         ///< cells, Euclidean between centres
  double fov = 360.0;         ///< full angle in degrees around the heading
  bool prior_static = false;  ///< the static obstacles are known up front
};

/// `waypoints: {max_cost_increase: X}`: the flown waypoint path may cost at
/// most (1 + X) times the cell path flown the same way.
struct WaypointSpec {
  double max_cost_increase = 0.05;
};

struct CurrentSpec {
  enum class Kind { kUniform, kVortex, kDoubleGyre, kJet, kFile };
  Kind kind = Kind::kUniform;
  Vec3 uniform = Vec3::Zero();
  // vortex
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;
  double peak = 0.0;
  // double gyre
  double amplitude = 0.0;
  double length = 0.0;
  // jet (peak above)
  double y0 = 0.0;
  double width = 0.0;
  // file (`current: {file: ...}`, tools/cli/current_file.h): one vector per
  // cell, index x + W (y + H z) of the grid
  std::shared_ptr<const std::vector<Vec3>> samples;
  Dims sample_dims{};

  bool per_cell() const noexcept { return kind != Kind::kUniform; }
  /// The current at cell centre `c` (cell units, m/s).
  Vec3 at(const Cell& c) const noexcept;
};

struct Scenario {
  std::string file;  ///< as given on the command line (used in messages)
  std::string name;  ///< optional `name:`
  int dim = 2;
  Dims dims{};
  bool corner_cutting = false;
  Cell start{};
  Cell goal{};
  std::vector<Box> obstacles;  ///< static, in file order (movingai maps as row runs)
  CostParams params{};         ///< per_cell_current set when current is analytic
  CurrentSpec current{};
  std::vector<Event> events;  ///< file order
  SensorSpec sensor{};
  WaypointSpec waypoints{};
  bool has_geo = false;  ///< `geo:` given (geo.h, docs/geo.md)
  GeoRef geo{};
  /// Seabed depth (m, positive down; NaN no data) per column, index x + W y,
  /// from an `obstacles: [{bathymetry: FILE}]` entry; null without one.
  std::shared_ptr<const std::vector<float>> seabed;
};

/// Reads and validates `path`. Throws ScenarioError for every problem
/// (missing file, YAML syntax, unknown keys, types, ranges, geometry).
Scenario load_scenario(const std::string& path);

/// As load_scenario, from `text` already in memory (fuzzing, tests); `path`
/// names it in messages and anchors relative `movingai:` / `current.file`.
Scenario load_scenario_text(const std::string& text, const std::string& path);

/// "[x, y]" or "[x, y, z]".
std::string format_cell(const Cell& c, int dim);
/// "15 x 15" or "15 x 15 x 15".
std::string format_dims(const Dims& d, int dim);

}  // namespace auvplan::cli
