// `auvplan export SCENARIO --vtk out.vtk [--json-map out.json]`: the grid
// (occupancy, events, distance, danger band, current) and the planned paths
// for ParaView, or the same data as JSON for tools/plot. Formats:
// docs/tools.md. `--mission FILE --format F`: the plan's waypoints for an
// autopilot or a map (mission_export.h, docs/geo.md). `--node-map FILE`:
// the scenario as a node map for auvplan-node (node_map_export.h, docs/node.md).
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "map_data.h"
#include "mission_export.h"
#include "node_map_export.h"
#include "output.h"
#include "output_file.h"
#include "tool_commands.h"

namespace auvplan::cli {
namespace {

const char* const kExportHelp =
    "usage: auvplan export SCENARIO [--vtk OUT.vtk] [--json-map OUT.json]\n"
    "                      [--mission FILE [--format F] [--plan executed|initial]\n"
    "                       [--cells] [--capture-radius M] [--lead M]]\n"
    "                      [--node-map OUT.avnm]\n"
    "\n"
    "Plans and executes SCENARIO, then writes\n"
    "  --vtk OUT.vtk       legacy VTK (ASCII) for ParaView: OUT.vtk is the grid\n"
    "                      (STRUCTURED_POINTS, cell data occupancy, event,\n"
    "                      distance, danger, current) and OUT_paths.vtk the\n"
    "                      paths (POLYDATA polylines, cell data kind)\n"
    "  --json-map OUT.json the scenario, per-cell arrays and the run as JSON\n"
    "                      (what `auvplan plot` feeds to tools/plot)\n"
    "  --mission FILE      the plan as a mission (needs the scenario's geo:)\n"
    "  --format F          qgc-plan  QGroundControl .plan JSON for ArduSub: depth as\n"
    "                                negative altitude, frame 3 (relative to home\n"
    "                                on the surface)\n"
    "                      wpl       MAVLink QGC WPL 110 text, same frame\n"
    "                      moos      MOOS-IvP BHV_Waypoint block, points in local\n"
    "                                metres (x east, y north of the origin)\n"
    "                      geojson   LineString and Point features, depth and\n"
    "                                metrics as properties\n"
    "                      default: from FILE's extension (.plan, .waypoints,\n"
    "                      .bhv, .geojson)\n"
    "  --plan P            executed (default: the path the vehicle flew) or\n"
    "                      initial (the first plan)\n"
    "  --cells             every cell of the path instead of its line-of-sight\n"
    "                      waypoints\n"
    "  --capture-radius M  waypoint acceptance radius in metres (default: the\n"
    "                      cell size); MOOS slip_radius is twice it\n"
    "  --lead M            MOOS lead distance in metres (default: 2 cell sizes)\n"
    "  --node-map OUT      the scenario as a node map for auvplan-node (binary,\n"
    "                      CRC-checked; docs/node.md); needs no plan: alone, it\n"
    "                      only loads the scenario\n"
    "  -h, --help          this text\n"
    "\n"
    "exit status: 0 written (path found), 2 written but no path to the goal,\n"
    "             3 invalid input or unwritable output, 4 capacity exceeded,\n"
    "             1 bad command line\n";

}  // namespace

int export_command(const std::vector<std::string>& args) {
  std::string file;
  std::string vtk;
  std::string json_map;
  std::string mission;
  std::string node_map;
  std::string format_name;
  bool initial = false;
  bool cells = false;
  MissionOptions mo;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << kExportHelp;
      return 0;
    }
    if (a == "--vtk" || a == "--json-map" || a == "--mission" || a == "--node-map") {
      if (i + 1 >= args.size()) {
        std::cerr << "auvplan export: " << a << " needs a file name\n";
        return kExitUsage;
      }
      (a == "--vtk"        ? vtk
       : a == "--json-map" ? json_map
       : a == "--mission"  ? mission
                           : node_map) = args[++i];
    } else if (a == "--format" || a == "--plan" || a == "--capture-radius" || a == "--lead") {
      if (i + 1 >= args.size()) {
        std::cerr << "auvplan export: " << a << " needs a value\n";
        return kExitUsage;
      }
      const std::string& v = args[++i];
      bool ok = true;
      if (a == "--format") {
        MissionFormat f{};
        ok = parse_mission_format(v, f);
        format_name = v;
      } else if (a == "--plan") {
        ok = v == "executed" || v == "initial";
        initial = v == "initial";
      } else {
        std::size_t used = 0;
        double m = 0.0;
        try {
          m = std::stod(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        ok = used == v.size() && std::isfinite(m) && m > 0.0;
        (a == "--lead" ? mo.lead : mo.capture_radius) = m;
      }
      if (!ok) {
        std::cerr << "auvplan export: bad value for " << a << ": '" << v << "' ("
                  << (a == "--format" ? "expected qgc-plan, wpl, moos or geojson"
                      : a == "--plan" ? "expected executed or initial"
                                      : "expected a positive number of metres")
                  << ")\n";
        return kExitUsage;
      }
    } else if (a == "--cells") {
      cells = true;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "auvplan export: unknown option " << a << "\n" << kExportHelp;
      return kExitUsage;
    } else if (file.empty()) {
      file = a;
    } else {
      std::cerr << "auvplan export: one scenario only\n";
      return kExitUsage;
    }
  }
  if (file.empty() || (vtk.empty() && json_map.empty() && mission.empty() && node_map.empty())) {
    std::cerr << "auvplan export: need SCENARIO and --vtk, --json-map, --mission or --node-map\n"
              << kExportHelp;
    return kExitUsage;
  }
  const bool mission_only =
      !format_name.empty() || initial || cells || mo.lead > 0.0 || mo.capture_radius > 0.0;
  if (mission.empty() && mission_only) {
    std::cerr << "auvplan export: --format, --plan, --cells, --capture-radius and --lead go with "
                 "--mission\n";
    return kExitUsage;
  }
  MissionFormat format = MissionFormat::kGeoJson;
  if (!mission.empty()) {
    const bool ok = format_name.empty() ? mission_format_for_file(mission, format)
                                        : parse_mission_format(format_name, format);
    if (!ok) {
      std::cerr << "auvplan export: --mission " << mission
                << ": give --format (qgc-plan, wpl, moos or geojson); the extension implies none\n";
      return kExitUsage;
    }
  }
  // Checked before the run: the reason, and no long run for nothing.
  for (const std::string* o : {&vtk, &json_map, &mission, &node_map}) {
    if (o->empty()) continue;
    const std::string why = output_file_problem(*o);
    if (!why.empty()) {
      std::cerr << "auvplan export: "
                << (o == &vtk        ? "--vtk "
                    : o == &json_map ? "--json-map "
                    : o == &mission  ? "--mission "
                                     : "--node-map ")
                << *o << ": " << why << "\n";
      return 3;
    }
  }
  if (!node_map.empty()) {
    try {
      write_node_map_file(load_scenario(file), node_map);
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return 3;
    }
    if (vtk.empty() && json_map.empty() && mission.empty()) return 0;
  }
  Scenario s;
  RunResult r;
  int code = 0;
  if (!mission.empty()) {
    // the georeference is checked before the run, as a file problem
    try {
      s = load_scenario(file);
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      return 3;
    }
    if (!s.has_geo) {
      std::cerr << ScenarioError(file, "geo",
                                 "missing: --mission needs the scenario's georeference (geo: "
                                 "{origin: [lat, lon], cell_size: M, ...}, docs/geo.md)")
                       .what()
                << "\n";
      return 3;
    }
  }
  if (mission.empty()) {
    if (!load_and_run(file, s, r, code)) return code;
  } else {
    try {
      r = run_scenario(s);
    } catch (const std::bad_alloc&) {
      std::cerr << file << ": out of memory for the planner\n";
      return exit_code(RunStatus::kCapacityExceeded);
    }
    code = exit_code(r.status);
    if (r.status != RunStatus::kOk) std::cerr << r.error << "\n";
    if (r.executed.path.empty()) return code;
  }
  const MapData m = vtk.empty() && json_map.empty() ? MapData{} : map_data(s);
  std::string error;
  if (!vtk.empty()) {
    errno = 0;
    if (!write_vtk_grid(vtk, s, m, error) || !write_vtk_paths(paths_file_for(vtk), r, error)) {
      const int err = errno;
      std::cerr << "auvplan export: " << error;
      if (err != 0) std::cerr << " (" << std::strerror(err) << ")";
      std::cerr << "\n";
      return 3;
    }
  }
  if (!json_map.empty()) {
    errno = 0;
    std::ofstream out(json_map);
    out << json_text(plot_json(s, m, r)) << "\n";
    out.flush();
    if (!out) {
      std::cerr << "auvplan export: " << write_error(json_map, errno) << "\n";
      return 3;
    }
  }
  if (!mission.empty()) {
    const GeoFrame frame(s.geo);
    const Mission plan = make_mission(s, r, frame, initial, cells);
    if (plan.points.empty()) {
      std::cerr << "auvplan export: --mission " << mission << ": the "
                << (initial ? "initial plan" : "run") << " has no path to export\n";
      return code == 0 ? 2 : code;
    }
    errno = 0;
    std::ofstream out(mission);
    out << mission_text(s, r, plan, format, mo);
    out.flush();
    if (!out) {
      std::cerr << "auvplan export: " << write_error(mission, errno) << "\n";
      return 3;
    }
  }
  return code;
}

}  // namespace auvplan::cli
