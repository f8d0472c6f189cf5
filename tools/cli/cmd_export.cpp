// `auvplan export SCENARIO --vtk out.vtk [--json-map out.json]`: the grid
// (occupancy, events, distance, danger band, current) and the planned paths
// for ParaView, or the same data as JSON for tools/plot. Formats:
// docs/tools.md.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "map_data.h"
#include "output.h"
#include "output_file.h"
#include "tool_commands.h"

namespace auvplan::cli {
namespace {

const char* const kExportHelp =
    "usage: auvplan export SCENARIO [--vtk OUT.vtk] [--json-map OUT.json]\n"
    "\n"
    "Plans and executes SCENARIO, then writes\n"
    "  --vtk OUT.vtk       legacy VTK (ASCII) for ParaView: OUT.vtk is the grid\n"
    "                      (STRUCTURED_POINTS, cell data occupancy, event,\n"
    "                      distance, danger, current) and OUT_paths.vtk the\n"
    "                      paths (POLYDATA polylines, cell data kind)\n"
    "  --json-map OUT.json the scenario, per-cell arrays and the run as JSON\n"
    "                      (what `auvplan plot` feeds to tools/plot)\n"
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
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << kExportHelp;
      return 0;
    }
    if (a == "--vtk" || a == "--json-map") {
      if (i + 1 >= args.size()) {
        std::cerr << "auvplan export: " << a << " needs a file name\n";
        return kExitUsage;
      }
      (a == "--vtk" ? vtk : json_map) = args[++i];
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
  if (file.empty() || (vtk.empty() && json_map.empty())) {
    std::cerr << "auvplan export: need SCENARIO and --vtk or --json-map\n" << kExportHelp;
    return kExitUsage;
  }
  // Checked before the run: the reason, and no long run for nothing.
  for (const std::string* o : {&vtk, &json_map}) {
    if (o->empty()) continue;
    const std::string why = output_file_problem(*o);
    if (!why.empty()) {
      std::cerr << "auvplan export: " << (o == &vtk ? "--vtk " : "--json-map ") << *o << ": " << why
                << "\n";
      return 3;
    }
  }
  Scenario s;
  RunResult r;
  int code = 0;
  if (!load_and_run(file, s, r, code)) return code;
  const MapData m = map_data(s);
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
  return code;
}

}  // namespace auvplan::cli
