// Mission export (docs/geo.md): a run's waypoints in a
// georeferenced scenario as a file an autopilot or a map loads -
// QGroundControl `.plan` (ArduSub), MAVLink `QGC WPL 110`, a MOOS-IvP
// BHV_Waypoint block, GeoJSON. Host-only.
#pragma once

#include <string>
#include <vector>

#include "geo.h"
#include "run.h"
#include "scenario.h"

namespace auvplan::cli {

enum class MissionFormat { kQgcPlan, kWpl, kMoos, kGeoJson };

/// "qgc-plan", "wpl", "moos", "geojson" -> the format; false otherwise.
bool parse_mission_format(const std::string& name, MissionFormat& out);
/// The format a file name's extension implies (.plan, .waypoints, .bhv,
/// .geojson); false when it implies none.
bool mission_format_for_file(const std::string& path, MissionFormat& out);
const char* mission_format_name(MissionFormat f) noexcept;

struct MissionPoint {
  Cell cell{};
  double east = 0.0;   ///< metres from the origin
  double north = 0.0;  ///< metres from the origin
  GeoPoint geo{};
};

/// What the mission follows, and why.
struct Mission {
  bool executed = true;     ///< the executed path (else the initial plan)
  bool waypoints = true;    ///< line-of-sight waypoints (else every cell)
  std::string source_note;  ///< why cells were used, "" when waypoints
  std::vector<MissionPoint> points;
};

/// The points of r's executed (initial == false) or initial plan. The
/// executed path's waypoints are stitched from the plans it followed: each
/// plan's waypoints up to where the vehicle left it, then that plan's cells
/// from its last waypoint to the cell where the next plan starts, so every
/// segment is one that plan's waypoint check or a single move covers. When
/// the plans do not match the executed path (a failed plan), or
/// `cells_only`, every cell. O(cells of all plans).
Mission make_mission(const Scenario& s, const RunResult& r, const GeoFrame& frame, bool initial,
                     bool cells_only);

struct MissionOptions {
  double capture_radius = 0.0;  ///< metres; <= 0: the cell size
  double lead = 0.0;            ///< metres (MOOS lead); <= 0: twice the cell size
};

/// The file's text in `format`. Coordinates: lat/lon with 9 decimals or
/// more (0.1 mm), depth as written by geo.h (QGC/WPL: negative altitude in
/// MAV_FRAME_GLOBAL_RELATIVE_ALT, ArduSub's frame: metres above the
/// surface, the surface being home). O(points).
std::string mission_text(const Scenario& s, const RunResult& r, const Mission& m,
                         MissionFormat format, const MissionOptions& o);

}  // namespace auvplan::cli
