#include "mission_export.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "output.h"

namespace auvplan::cli {
namespace mission_export_detail {

using ojson = nlohmann::ordered_json;

// MAVLink numbers (common.xml): MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL,
// MAV_FRAME_GLOBAL_RELATIVE_ALT, MAV_AUTOPILOT_ARDUPILOTMEGA, MAV_TYPE_SUBMARINE;
// QGC's altitude mode 1 = relative to home.
constexpr int kCmdWaypoint = 16;
constexpr int kFrameGlobal = 0;
constexpr int kFrameRelativeAlt = 3;
constexpr int kAutopilotArdupilot = 3;
constexpr int kTypeSubmarine = 12;
constexpr int kAltitudeModeRelative = 1;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "%.*f" of v (no locale surprises: the CLI never calls setlocale).
std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

MissionPoint point_of(const GeoFrame& frame, const Cell& c, int dim) {
  MissionPoint p;
  p.cell = c;
  p.east = frame.east_of(c);
  p.north = frame.north_of(c);
  p.geo = frame.cell_to_geo(c, dim);
  return p;
}

// Indices into p.path of p.waypoints (a subsequence of it); false if they
// are not one.
bool waypoint_indices(const PlanRecord& p, std::vector<std::size_t>& out) {
  out.clear();
  std::size_t w = 0;
  for (std::size_t j = 0; j < p.path.size() && w < p.waypoints.size(); ++j) {
    if (p.path[j] == p.waypoints[w]) {
      out.push_back(j);
      ++w;
    }
  }
  return !p.waypoints.empty() && w == p.waypoints.size();
}

// The executed path as waypoints (make_mission's comment); false when the
// recorded plans do not reproduce it.
bool stitch_executed(const RunResult& r, std::vector<Cell>& out, std::string& why) {
  struct Leg {
    std::int64_t start;  // moves made when this plan took over
    const PlanRecord* plan;
  };
  std::vector<Leg> legs{{0, &r.initial}};
  for (const ReplanRecord& rp : r.replans) legs.push_back({rp.after_moves, &rp.plan});
  const std::vector<Cell>& flown = r.executed.path;
  if (flown.empty()) {
    why = "nothing was executed";
    return false;
  }
  const auto last_move = static_cast<std::int64_t>(flown.size()) - 1;
  std::vector<std::size_t> idx;
  out.clear();
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const PlanRecord& p = *legs[k].plan;
    const std::int64_t start = legs[k].start;
    const std::int64_t end = k + 1 < legs.size() ? legs[k + 1].start : last_move;
    if (p.path.empty()) {
      if (end != start) {
        why = "a plan failed";
        return false;
      }
      continue;
    }
    const std::int64_t moves = end - start;
    if (start < 0 || moves < 0 || end > last_move ||
        moves > static_cast<std::int64_t>(p.path.size()) - 1) {
      why = "the plans do not cover the executed path";
      return false;
    }
    for (std::int64_t j = 0; j <= moves; ++j) {
      if (p.path[static_cast<std::size_t>(j)] != flown[static_cast<std::size_t>(start + j)]) {
        why = "the plans do not match the executed path";
        return false;
      }
    }
    if (!waypoint_indices(p, idx)) {
      why = "a plan has no waypoints";
      return false;
    }
    const auto upto = static_cast<std::size_t>(moves);
    std::size_t last = 0;
    for (const std::size_t j : idx) {
      if (j > upto) break;
      if (out.empty() || out.back() != p.path[j]) out.push_back(p.path[j]);
      last = j;
    }
    // left this plan between two of its waypoints: its cells to that point
    for (std::size_t j = last + 1; j <= upto; ++j) out.push_back(p.path[j]);
  }
  if (out.empty() || out.front() != flown.front() || out.back() != flown.back()) {
    why = "the plans do not match the executed path";
    return false;
  }
  return true;
}

std::string num_text(double v) {
  // the fewest decimals that read back the same, no exponent (MOOS and
  // comments); beyond 17 decimals the nearest such text
  for (int decimals = 0; decimals <= 17; ++decimals) {
    std::string t = fixed(v, decimals);
    if (std::strtod(t.c_str(), nullptr) == v) return t;
  }
  return fixed(v, 17);
}

std::string describe(const Scenario& s, const Mission& m) {
  return s.file + ", " + (m.executed ? "executed path" : "initial plan") + ", " +
         std::to_string(m.points.size()) + (m.waypoints ? " waypoints" : " cells") +
         (m.source_note.empty() ? "" : " (" + m.source_note + ")");
}

std::string qgc_plan(const Scenario& s, const Mission& m, const MissionOptions& o) {
  ojson items = ojson::array();
  int id = 1;
  for (const MissionPoint& p : m.points) {
    const double alt = -p.geo.depth;
    ojson it = ojson::object();
    it["AMSLAltAboveTerrain"] = nullptr;
    it["Altitude"] = alt;
    it["AltitudeMode"] = kAltitudeModeRelative;
    it["autoContinue"] = true;
    it["command"] = kCmdWaypoint;
    it["doJumpId"] = id++;
    it["frame"] = kFrameRelativeAlt;
    // hold (s), acceptance radius (m), pass radius (m), yaw (none), lat, lon, alt
    it["params"] = ojson::array({0, o.capture_radius, 0, nullptr, p.geo.lat, p.geo.lon, alt});
    it["type"] = "SimpleItem";
    items.push_back(it);
  }
  ojson mission = ojson::object();
  mission["cruiseSpeed"] = s.params.speed;
  mission["firmwareType"] = kAutopilotArdupilot;
  mission["globalPlanAltitudeMode"] = kAltitudeModeRelative;
  mission["hoverSpeed"] = s.params.speed;
  mission["items"] = items;
  // home on the surface above the first point (the launch)
  const GeoPoint& home = m.points.front().geo;
  mission["plannedHomePosition"] = ojson::array({home.lat, home.lon, 0});
  mission["vehicleType"] = kTypeSubmarine;
  mission["version"] = 2;
  ojson plan = ojson::object();
  plan["fileType"] = "Plan";
  plan["geoFence"] = {{"circles", ojson::array()}, {"polygons", ojson::array()}, {"version", 2}};
  plan["groundStation"] = "auvplan (" + describe(s, m) + ")";
  plan["mission"] = mission;
  plan["rallyPoints"] = {{"points", ojson::array()}, {"version", 2}};
  plan["version"] = 1;
  return json_text(plan) + "\n";
}

std::string wpl(const Mission& m, const MissionOptions& o) {
  // INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT AUTOCONTINUE; row 0
  // is home (absolute frame, on the surface), as QGC and Mission Planner write.
  auto row = [](std::size_t i, int current, int frame, double p2, const GeoPoint& g, double alt) {
    return std::to_string(i) + '\t' + std::to_string(current) + '\t' + std::to_string(frame) +
           '\t' + std::to_string(kCmdWaypoint) + "\t0\t" + fixed(p2, 6) + "\t0\t0\t" +
           fixed(g.lat, 10) + '\t' + fixed(g.lon, 10) + '\t' + fixed(alt, 6) + "\t1\n";
  };
  std::string t = "QGC WPL 110\n";
  t += row(0, 1, kFrameGlobal, 0.0, m.points.front().geo, 0.0);
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const GeoPoint& g = m.points[i].geo;
    t += row(i + 1, 0, kFrameRelativeAlt, o.capture_radius, g, -g.depth);
  }
  return t;
}

std::string moos(const Scenario& s, const Mission& m, const MissionOptions& o) {
  const GeoRef& g = s.geo;
  std::string t = "// auvplan mission: " + describe(s, m) + "\n";
  t += "// local frame: x east, y north, metres from the datum; in the .moos file:\n";
  t += "//   LatOrigin  = " + num_text(g.lat0) + "\n";
  t += "//   LongOrigin = " + num_text(g.lon0) + "\n";
  std::string points;
  std::string depths;
  for (const MissionPoint& p : m.points) {
    if (!points.empty()) {
      points += ':';
      depths += ':';
    }
    points += fixed(p.east, 3) + ',' + fixed(p.north, 3);
    depths += num_text(p.geo.depth);
  }
  if (s.dim == 3) {
    t += "// BHV_Waypoint is horizontal; depth (m) at each point, in order:\n";
    t += "//   " + depths + "\n";
  }
  t += "\nBehavior = BHV_Waypoint\n{\n";
  t += "  name           = auvplan_path\n";
  t += "  pwt            = 100\n";
  t += "  condition      = DEPLOY = true\n";
  t += "  speed          = " + num_text(s.params.speed) + "\n";
  t += "  lead           = " + num_text(o.lead) + "\n";
  t += "  capture_radius = " + num_text(o.capture_radius) + "\n";
  t += "  slip_radius    = " + num_text(2.0 * o.capture_radius) + "\n";
  t += "  points         = " + points + "\n";
  t += "}\n";
  if (s.dim == 2) {
    t += "\nBehavior = BHV_ConstantDepth\n{\n";
    t += "  name      = auvplan_depth\n";
    t += "  pwt       = 100\n";
    t += "  condition = DEPLOY = true\n";
    t += "  depth     = " + num_text(g.z0_depth) + "\n";
    t += "}\n";
  }
  return t;
}

std::string geojson(const Scenario& s, const RunResult& r, const Mission& m) {
  ojson features = ojson::array();
  ojson line = ojson::array();
  ojson depth = ojson::array();
  double length = 0.0;
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const MissionPoint& p = m.points[i];
    line.push_back(ojson::array({p.geo.lon, p.geo.lat}));
    depth.push_back(p.geo.depth);
    if (i > 0) {
      const MissionPoint& q = m.points[i - 1];
      length += std::sqrt((p.east - q.east) * (p.east - q.east) +
                          (p.north - q.north) * (p.north - q.north) +
                          (p.geo.depth - q.geo.depth) * (p.geo.depth - q.geo.depth));
    }
  }
  const ojson run = run_json(r);
  const ojson& plan = m.executed ? run["executed"] : run["initial"];
  if (m.points.size() >= 2) {  // RFC 7946: a LineString has two or more positions
    ojson props = ojson::object();
    props["name"] = std::string("auvplan ") + (m.executed ? "executed path" : "initial plan");
    props["scenario"] = s.file;
    props["plan"] = m.executed ? "executed" : "initial";
    props["points"] = m.waypoints ? "waypoints" : "cells";
    if (!m.source_note.empty()) props["points_note"] = m.source_note;
    props["depths"] = depth;
    props["length_m"] = length;
    props["cell_size"] = s.geo.cell_size;
    props["metrics"] = plan.contains("metrics") ? plan["metrics"] : ojson(nullptr);
    // flown along these waypoints: the initial plan's, which the executed
    // path is when nothing replanned
    const bool one_plan = !m.executed || r.replans.empty();
    if (m.waypoints && one_plan && run["initial"].contains("waypoint_metrics"))
      props["waypoint_metrics"] = run["initial"]["waypoint_metrics"];
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                        {"properties", props}});
  }
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const MissionPoint& p = m.points[i];
    ojson cell = ojson::array({p.cell.x, p.cell.y});
    if (s.dim == 3) cell.push_back(p.cell.z);
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", line[i]}}},
                        {"properties",
                         {{"index", i},
                          {"cell", cell},
                          {"depth", p.geo.depth},
                          {"east", p.east},
                          {"north", p.north}}}});
  }
  return json_text(ojson{{"type", "FeatureCollection"}, {"features", features}}) + "\n";
}

}  // namespace mission_export_detail

bool parse_mission_format(const std::string& name, MissionFormat& out) {
  if (name == "qgc-plan") {
    out = MissionFormat::kQgcPlan;
  } else if (name == "wpl") {
    out = MissionFormat::kWpl;
  } else if (name == "moos") {
    out = MissionFormat::kMoos;
  } else if (name == "geojson") {
    out = MissionFormat::kGeoJson;
  } else {
    return false;
  }
  return true;
}

bool mission_format_for_file(const std::string& path, MissionFormat& out) {
  using mission_export_detail::ends_with;
  if (ends_with(path, ".plan")) {
    out = MissionFormat::kQgcPlan;
  } else if (ends_with(path, ".waypoints")) {
    out = MissionFormat::kWpl;
  } else if (ends_with(path, ".bhv")) {
    out = MissionFormat::kMoos;
  } else if (ends_with(path, ".geojson")) {
    out = MissionFormat::kGeoJson;
  } else {
    return false;
  }
  return true;
}

const char* mission_format_name(MissionFormat f) noexcept {
  switch (f) {
    case MissionFormat::kQgcPlan: return "qgc-plan";
    case MissionFormat::kWpl: return "wpl";
    case MissionFormat::kMoos: return "moos";
    case MissionFormat::kGeoJson: return "geojson";
  }
  return "?";
}

Mission make_mission(const Scenario& s, const RunResult& r, const GeoFrame& frame, bool initial,
                     bool cells_only) {
  Mission m;
  m.executed = !initial;
  std::vector<Cell> cells;
  std::string why;
  if (cells_only) {
    why = "--cells";
  } else if (initial) {
    if (!r.initial.waypoints.empty()) {
      cells = r.initial.waypoints;
    } else {
      why = "the plan has no waypoints";
    }
  } else if (!mission_export_detail::stitch_executed(r, cells, why)) {
    cells.clear();
  }
  if (cells.empty()) {
    m.waypoints = false;
    m.source_note = why;
    cells = initial ? r.initial.path : r.executed.path;
  }
  for (const Cell& c : cells) m.points.push_back(mission_export_detail::point_of(frame, c, s.dim));
  return m;
}

std::string mission_text(const Scenario& s, const RunResult& r, const Mission& m,
                         MissionFormat format, const MissionOptions& o) {
  MissionOptions opt = o;
  if (!(opt.capture_radius > 0.0)) opt.capture_radius = s.geo.cell_size;
  if (!(opt.lead > 0.0)) opt.lead = 2.0 * s.geo.cell_size;
  switch (format) {
    case MissionFormat::kQgcPlan: return mission_export_detail::qgc_plan(s, m, opt);
    case MissionFormat::kWpl: return mission_export_detail::wpl(m, opt);
    case MissionFormat::kMoos: return mission_export_detail::moos(s, m, opt);
    case MissionFormat::kGeoJson: return mission_export_detail::geojson(s, r, m);
  }
  return "";
}

}  // namespace auvplan::cli
