// `auvplan export SCENARIO --mission FILE --format F`: every format is read
// back (QGC .plan JSON fields, QGC WPL 110 columns, the MOOS block's points,
// GeoJSON validity and geometry through Python's json) and its coordinates
// are checked against an independent GeographicLib construction
// (geo_reference.h) at the waypoints `plan --json` reports.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "geo_reference.h"

namespace auvplan::cli::test {
namespace mission_export_test {  // this file's helpers apart in unity builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Geo {
  double lat0, lon0, cell, step, z0;
};

// 2D, 30 x 20, two walls; with `replan` a box is dropped on the path.
std::string scenario_2d(bool replan) {
  std::string s =
      "grid: {size: [30, 20]}\nstart: [1, 1]\ngoal: [28, 18]\n"
      "obstacles:\n  - box: [[6, 0], [8, 13]]\n  - box: [[15, 6], [17, 19]]\n"
      "vehicle: {speed: 1.5}\n"
      "geo: {origin: [43.70, 7.42], cell_size: 10.0, z0_depth: 5.0}\n";
  if (replan) {
    s += "events:\n  - after_moves: 6\n    add: [{on_path: {ahead: 3, size: [2, 2]}}]\n"
         "  - after_moves: 16\n    add: [{on_path: {ahead: 2, size: [3, 3]}}]\n";
  }
  return s;
}
const Geo k2d{43.70, 7.42, 10.0, 1.0, 5.0};

std::string scenario_3d() {
  return "grid: {size: [12, 12, 6]}\nstart: [1, 1, 0]\ngoal: [10, 10, 5]\n"
         "obstacles:\n  - box: [[4, 0, 0], [6, 8, 5]]\n"
         "geo: {origin: [-33.85, 151.25], cell_size: 25.0, depth_step: 2.5, z0_depth: 3.0}\n";
}
const Geo k3d{-33.85, 151.25, 25.0, 2.5, 3.0};

fs::path dir() {
  const fs::path d = scratch_dir() / "mission";
  fs::create_directories(d);
  return d;
}

fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  write_text(p, text);
  return p;
}

struct CellPt {
  int x = 0, y = 0, z = 0;
  bool operator==(const CellPt& o) const { return x == o.x && y == o.y && z == o.z; }
};

std::vector<CellPt> cells_of(const json& list) {
  std::vector<CellPt> out;
  for (const json& c : list) {
    out.push_back({c[0].get<int>(), c[1].get<int>(), c.size() > 2 ? c[2].get<int>() : 0});
  }
  return out;
}

std::string show(const CellPt& c) {
  return "[" + std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.z) + "]";
}

// The file's lat/lon/depth at point i agree with the reference at cell c.
void expect_at(const Geo& g, const CellPt& c, double lat, double lon, double depth,
               const std::string& what) {
  double rlat = 0.0;
  double rlon = 0.0;
  reference_geodetic(g.lat0, g.lon0, c.x * g.cell, c.y * g.cell, rlat, rlon);
  EXPECT_LT(small_distance_m(rlat, rlon, lat, lon), 1e-3) << what << " " << show(c);
  EXPECT_NEAR(depth, g.z0 + c.z * g.step, 1e-9) << what << " " << show(c);
}

json plan_json(const fs::path& scenario) {
  const Outcome o = run_cli({"plan", scenario.string(), "--json"});
  EXPECT_EQ(o.code, 0) << o.err;
  return json::parse(o.out);
}

Outcome export_mission(const fs::path& scenario, const fs::path& out,
                       const std::vector<std::string>& extra) {
  std::vector<std::string> a = {"export", scenario.string(), "--mission", out.string()};
  a.insert(a.end(), extra.begin(), extra.end());
  return run_cli(a);
}

// QGC .plan: the fields QGroundControl reads, then the coordinates.
void check_qgc(const fs::path& file, const Geo& g, const std::vector<CellPt>& want, double speed,
               double radius) {
  const json p = json::parse(read_text(file));
  EXPECT_EQ(p["fileType"], "Plan");
  EXPECT_EQ(p["version"], 1);
  EXPECT_TRUE(p["groundStation"].is_string());
  EXPECT_EQ(p["geoFence"]["version"], 2);
  EXPECT_EQ(p["rallyPoints"]["version"], 2);
  const json& m = p["mission"];
  EXPECT_EQ(m["version"], 2);
  EXPECT_EQ(m["firmwareType"], 3);  // MAV_AUTOPILOT_ARDUPILOTMEGA
  EXPECT_EQ(m["vehicleType"], 12);  // MAV_TYPE_SUBMARINE
  EXPECT_DOUBLE_EQ(m["cruiseSpeed"].get<double>(), speed);
  ASSERT_EQ(m["plannedHomePosition"].size(), 3U);
  EXPECT_EQ(m["plannedHomePosition"][2].get<double>(), 0.0);  // home on the surface
  const json& items = m["items"];
  ASSERT_EQ(items.size(), want.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const json& it = items[i];
    EXPECT_EQ(it["type"], "SimpleItem");
    EXPECT_EQ(it["command"], 16);  // MAV_CMD_NAV_WAYPOINT
    EXPECT_EQ(it["frame"], 3);     // MAV_FRAME_GLOBAL_RELATIVE_ALT
    EXPECT_EQ(it["AltitudeMode"], 1);
    EXPECT_EQ(it["doJumpId"], i + 1);
    EXPECT_EQ(it["autoContinue"], true);
    ASSERT_EQ(it["params"].size(), 7U);
    EXPECT_DOUBLE_EQ(it["params"][1].get<double>(), radius);
    const double alt = it["params"][6].get<double>();
    EXPECT_DOUBLE_EQ(it["Altitude"].get<double>(), alt);
    EXPECT_LE(alt, 0.0);  // depth is negative altitude
    expect_at(g, want[i], it["params"][4].get<double>(), it["params"][5].get<double>(), -alt,
              "qgc item " + std::to_string(i));
  }
  double hlat = 0.0;
  double hlon = 0.0;
  reference_geodetic(g.lat0, g.lon0, want[0].x * g.cell, want[0].y * g.cell, hlat, hlon);
  EXPECT_LT(small_distance_m(hlat, hlon, m["plannedHomePosition"][0].get<double>(),
                             m["plannedHomePosition"][1].get<double>()),
            1e-3);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

// QGC WPL 110: header, then 12 tab-separated columns per row, row 0 home.
void check_wpl(const fs::path& file, const Geo& g, const std::vector<CellPt>& want) {
  const std::vector<std::string> lines = split(read_text(file), '\n');
  ASSERT_EQ(lines.size(), want.size() + 2);
  EXPECT_EQ(lines[0], "QGC WPL 110");
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> f = split(lines[r], '\t');
    ASSERT_EQ(f.size(), 12U) << lines[r];
    EXPECT_EQ(std::stoi(f[0]), static_cast<int>(r - 1));  // INDEX
    EXPECT_EQ(std::stoi(f[1]), r == 1 ? 1 : 0);           // CURRENT
    EXPECT_EQ(std::stoi(f[2]), r == 1 ? 0 : 3);           // COORD FRAME
    EXPECT_EQ(std::stoi(f[3]), 16);                       // COMMAND
    EXPECT_EQ(std::stoi(f[11]), 1);                       // AUTOCONTINUE
    const double lat = std::stod(f[8]);
    const double lon = std::stod(f[9]);
    const double alt = std::stod(f[10]);
    if (r == 1) {
      EXPECT_EQ(alt, 0.0);
      expect_at(g, want[0], lat, lon, g.z0 + want[0].z * g.step, "wpl home");
    } else {
      expect_at(g, want[r - 2], lat, lon, -alt, "wpl row " + std::to_string(r - 1));
    }
  }
}

std::string moos_value(const std::string& text, const std::string& key) {
  for (const std::string& line : split(text, '\n')) {
    const std::size_t k = line.find_first_not_of(' ');
    if (k == std::string::npos || line.compare(k, key.size(), key) != 0) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos || line.find_first_not_of(' ', k + key.size()) != eq) continue;
    return line.substr(line.find_first_not_of(' ', eq + 1));
  }
  return "";
}

// MOOS-IvP: points = x,y:x,y in local metres, lead and capture_radius set.
void check_moos(const fs::path& file, const Geo& g, const std::vector<CellPt>& want, double lead,
                double radius) {
  const std::string t = read_text(file);
  EXPECT_NE(t.find("Behavior = BHV_Waypoint"), std::string::npos) << t;
  EXPECT_DOUBLE_EQ(std::stod(moos_value(t, "lead")), lead);
  EXPECT_DOUBLE_EQ(std::stod(moos_value(t, "capture_radius")), radius);
  const std::vector<std::string> pts = split(moos_value(t, "points"), ':');
  ASSERT_EQ(pts.size(), want.size()) << t;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::vector<std::string> xy = split(pts[i], ',');
    ASSERT_EQ(xy.size(), 2U) << pts[i];
    EXPECT_NEAR(std::stod(xy[0]), want[i].x * g.cell, 1e-9) << i;
    EXPECT_NEAR(std::stod(xy[1]), want[i].y * g.cell, 1e-9) << i;
  }
  // the datum the points are relative to
  EXPECT_NE(t.find("LatOrigin"), std::string::npos);
  EXPECT_NE(t.find("LongOrigin"), std::string::npos);
}

// GeoJSON: Python's json parses it and a geometry check passes (RFC 7946
// shapes, [lon, lat] in range, the Points are the LineString's vertices);
// then the coordinates. Returns the cells the features name.
std::vector<CellPt> check_geojson(const fs::path& file, const Geo& g) {
  const fs::path py = dir() / "check_geojson.py";
  write_text(py,
             "import json, sys\n"
             "d = json.load(open(sys.argv[1]))\n"
             "assert d['type'] == 'FeatureCollection'\n"
             "lines = [f for f in d['features'] if f['geometry']['type'] == 'LineString']\n"
             "points = [f for f in d['features'] if f['geometry']['type'] == 'Point']\n"
             "assert len(lines) == 1 and len(lines) + len(points) == len(d['features'])\n"
             "coords = lines[0]['geometry']['coordinates']\n"
             "assert len(coords) >= 2\n"
             "for c in coords:\n"
             "    assert len(c) == 2 and all(isinstance(v, float) for v in c)\n"
             "    assert -180 <= c[0] <= 180 and -90 <= c[1] <= 90\n"
             "assert [p['geometry']['coordinates'] for p in points] == coords\n"
             "assert [p['properties']['index'] for p in points] == list(range(len(coords)))\n"
             "assert len(lines[0]['properties']['depths']) == len(coords)\n"
             "assert lines[0]['properties']['length_m'] > 0\n");
  const std::string cmd = "python3 " + quote(py.string()) + " " + quote(file.string());
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const json d = json::parse(read_text(file));
  std::vector<CellPt> cells;
  for (const json& f : d["features"]) {
    if (f["geometry"]["type"] != "Point") continue;
    const json& pr = f["properties"];
    const CellPt c = cells_of(json::array({pr["cell"]}))[0];
    cells.push_back(c);
    expect_at(g, c, f["geometry"]["coordinates"][1].get<double>(),
              f["geometry"]["coordinates"][0].get<double>(), pr["depth"].get<double>(),
              "geojson point");
    EXPECT_NEAR(pr["east"].get<double>(), c.x * g.cell, 1e-9);
    EXPECT_NEAR(pr["north"].get<double>(), c.y * g.cell, 1e-9);
  }
  return cells;
}

void check_all_formats(const fs::path& sc, const Geo& g, const std::vector<CellPt>& want,
                       const std::vector<std::string>& extra, double speed) {
  const std::string base = sc.stem().string();
  const fs::path plan = dir() / (base + ".plan");
  const fs::path wpl = dir() / (base + ".waypoints");
  const fs::path moos = dir() / (base + ".bhv");
  const fs::path gj = dir() / (base + ".geojson");
  // formats by extension, and by --format with another name
  for (const fs::path& f : {plan, wpl, moos, gj}) {
    const Outcome o = export_mission(sc, f, extra);
    ASSERT_EQ(o.code, 0) << f << ": " << o.err;
  }
  const fs::path named = dir() / (base + "_plan.json");
  std::vector<std::string> with_format = extra;
  with_format.insert(with_format.end(), {"--format", "qgc-plan"});
  ASSERT_EQ(export_mission(sc, named, with_format).code, 0);
  EXPECT_EQ(read_text(named), read_text(plan));

  check_qgc(plan, g, want, speed, g.cell);
  check_wpl(wpl, g, want);
  check_moos(moos, g, want, 2.0 * g.cell, g.cell);
  const std::vector<CellPt> cells = check_geojson(gj, g);
  EXPECT_EQ(cells, want);
}

TEST(MissionExport, EveryFormatReadBackAtTheWaypoints2d) {
  const fs::path sc = write_scenario("m2.yaml", scenario_2d(false));
  const json r = plan_json(sc);
  ASSERT_TRUE(r["replans"].empty());
  const std::vector<CellPt> want = cells_of(r["initial"]["waypoints"]);
  ASSERT_GE(want.size(), 3U);  // the walls force turns
  EXPECT_LT(want.size(), r["initial"]["path"].size());
  check_all_formats(sc, k2d, want, {}, 1.5);
  // the initial plan is the same here; --cells writes every cell
  const fs::path initial = dir() / "m2_initial.waypoints";
  ASSERT_EQ(export_mission(sc, initial, {"--plan", "initial"}).code, 0);
  check_wpl(initial, k2d, want);
  const fs::path cells = dir() / "m2_cells.geojson";
  ASSERT_EQ(export_mission(sc, cells, {"--cells"}).code, 0);
  EXPECT_EQ(check_geojson(cells, k2d), cells_of(r["executed"]["path"]));
  // the LineString's length is the waypoint path's L in metres
  const json g = json::parse(read_text(dir() / "m2.geojson"));
  const json& props = g["features"][0]["properties"];
  EXPECT_NEAR(props["length_m"].get<double>(),
              r["initial"]["waypoint_metrics"]["L"].get<double>() * k2d.cell, 1e-6);
  EXPECT_EQ(props["waypoint_metrics"], r["initial"]["waypoint_metrics"]);
  EXPECT_EQ(props["metrics"], r["executed"]["metrics"]);
}

TEST(MissionExport, EveryFormatReadBackAtTheWaypoints3d) {
  const fs::path sc = write_scenario("m3.yaml", scenario_3d());
  const json r = plan_json(sc);
  const std::vector<CellPt> want = cells_of(r["initial"]["waypoints"]);
  ASSERT_GE(want.size(), 2U);
  check_all_formats(sc, k3d, want, {}, 1.0);
  // MOOS: the depths in order, as a comment (BHV_Waypoint is horizontal)
  const std::string t = read_text(dir() / "m3.bhv");
  std::string depths;
  for (const CellPt& c : want) {
    std::ostringstream d;
    d << k3d.z0 + c.z * k3d.step;
    depths += (depths.empty() ? "" : ":") + d.str();
  }
  EXPECT_NE(t.find("//   " + depths + "\n"), std::string::npos) << t;
}

// Options reach the files.
TEST(MissionExport, CaptureRadiusAndLead) {
  const fs::path sc = write_scenario("m2o.yaml", scenario_2d(false));
  const std::vector<CellPt> want = cells_of(plan_json(sc)["initial"]["waypoints"]);
  const fs::path moos = dir() / "m2o.bhv";
  const fs::path plan = dir() / "m2o.plan";
  const std::vector<std::string> o = {"--capture-radius", "4.5", "--lead", "12"};
  ASSERT_EQ(export_mission(sc, moos, o).code, 0);
  ASSERT_EQ(export_mission(sc, plan, o).code, 0);
  check_moos(moos, k2d, want, 12.0, 4.5);
  check_qgc(plan, k2d, want, 1.5, 4.5);
}

bool adjacent(const CellPt& a, const CellPt& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)}) == 1;
}

// With replans the executed mission follows the path the vehicle flew: the
// points are a subsequence of it from start to goal, through every replan's
// cell, and each leg is one move or two consecutive waypoints of one plan.
TEST(MissionExport, ExecutedPathWithReplansIsStitchedFromThePlans) {
  const fs::path sc = write_scenario("m2r.yaml", scenario_2d(true));
  const json r = plan_json(sc);
  ASSERT_GE(r["replans"].size(), 1U);
  const std::vector<CellPt> flown = cells_of(r["executed"]["path"]);
  std::vector<std::vector<CellPt>> plans = {cells_of(r["initial"]["waypoints"])};
  for (const json& rp : r["replans"]) plans.push_back(cells_of(rp["waypoints"]));

  const fs::path gj = dir() / "m2r.geojson";
  ASSERT_EQ(export_mission(sc, gj, {}).code, 0);
  const std::vector<CellPt> pts = check_geojson(gj, k2d);
  ASSERT_GE(pts.size(), 2U);
  EXPECT_EQ(pts.front(), flown.front());
  EXPECT_EQ(pts.back(), flown.back());
  EXPECT_LT(pts.size(), flown.size());
  std::size_t k = 0;
  for (const CellPt& p : pts) {
    while (k < flown.size() && !(flown[k] == p)) ++k;
    ASSERT_LT(k, flown.size()) << show(p) << " is not on the executed path (in order)";
  }
  for (const json& rp : r["replans"]) {
    const CellPt at = cells_of(json::array({rp["at"]}))[0];
    EXPECT_NE(std::find(pts.begin(), pts.end(), at), pts.end()) << show(at);
  }
  for (std::size_t i = 1; i < pts.size(); ++i) {
    bool ok = adjacent(pts[i - 1], pts[i]);
    for (const std::vector<CellPt>& w : plans) {
      for (std::size_t j = 1; j < w.size() && !ok; ++j)
        ok = w[j - 1] == pts[i - 1] && w[j] == pts[i];
    }
    EXPECT_TRUE(ok) << show(pts[i - 1]) << " -> " << show(pts[i]);
  }
  // the other formats carry the same points
  const fs::path wpl = dir() / "m2r.waypoints";
  ASSERT_EQ(export_mission(sc, wpl, {}).code, 0);
  check_wpl(wpl, k2d, pts);
}

TEST(MissionExport, BadUseIsRefused) {
  const fs::path plain =
      write_scenario("nogeo.yaml", "grid: {size: [10, 10]}\nstart: [0, 0]\ngoal: [9, 9]\n");
  const Outcome nogeo = export_mission(plain, dir() / "x.plan", {});
  EXPECT_EQ(nogeo.code, 3);
  EXPECT_NE(nogeo.err.find(plain.string() + ": geo: missing: --mission needs"), std::string::npos)
      << nogeo.err;
  const fs::path sc = write_scenario("bad.yaml", scenario_2d(false));
  struct Case {
    std::vector<std::string> args;
    int code;
    const char* message;
  };
  const std::string out = (dir() / "out.plan").string();
  const std::vector<Case> cases = {
      {{"--mission", (dir() / "out.txt").string()}, 1, "the extension implies none"},
      {{"--mission", out, "--format", "kml"}, 1, "bad value for --format: 'kml'"},
      {{"--mission", out, "--plan", "last"}, 1, "bad value for --plan: 'last'"},
      {{"--mission", out, "--capture-radius", "-1"}, 1, "expected a positive number of metres"},
      {{"--mission", out, "--lead", "x"}, 1, "bad value for --lead: 'x'"},
      {{"--mission"}, 1, "--mission needs a file name"},
      {{"--format", "wpl", "--vtk", (dir() / "v.vtk").string()}, 1, "go with --mission"},
      {{"--mission", (dir() / "no" / "such.plan").string()}, 3, "--mission"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> a = {"export", sc.string()};
    a.insert(a.end(), c.args.begin(), c.args.end());
    const Outcome o = run_cli(a);
    EXPECT_EQ(o.code, c.code) << c.message << ": " << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << o.err;
  }
  // no path: exit 2, nothing written for an initial plan that failed
  const fs::path walled = write_scenario(
      "walled.yaml",
      "grid: {size: [10, 10]}\nstart: [0, 0]\ngoal: [9, 9]\nobstacles: [{box: [[5, 0], [5, 9]]}]\n"
      "geo: {origin: [10, 20], cell_size: 5}\n");
  const fs::path none = dir() / "none.plan";
  fs::remove(none);
  const Outcome np = export_mission(walled, none, {"--plan", "initial"});
  EXPECT_EQ(np.code, 2) << np.err;
  EXPECT_NE(np.err.find("has no path to export"), std::string::npos) << np.err;
  EXPECT_FALSE(fs::exists(none));
}

}  // namespace
}  // namespace mission_export_test
}  // namespace auvplan::cli::test
