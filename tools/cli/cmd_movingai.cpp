// `auvplan movingai MAP SCEN [--json]`: runs every instance of a Moving AI
// benchmark .scen file on its .map (8-connected, no corner cutting) and
// counts those whose planned length matches the listed optimum. Decisions
// (matching rule, exit codes): docs/tools.md.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "auvplan/core/arena.h"
#include "auvplan/core/grid_planner.h"
#include "commands.h"
#include "output.h"
#include "progress.h"
#include "tool_commands.h"

namespace auvplan::cli {
namespace {

using json = nlohmann::ordered_json;

const char* const kMovingaiHelp =
    "usage: auvplan movingai MAP SCEN [--json]\n"
    "\n"
    "Runs every instance of the Moving AI scenario file SCEN on MAP with\n"
    "8-connected moves (1 and sqrt 2) and no corner cutting, and reports how\n"
    "many planned lengths match the listed optimum (rounded to the digits the\n"
    ".scen prints, then within 1e-4).\n"
    "\n"
    "  --json      one JSON object on stdout instead of the summary\n"
    "  -h, --help  this text\n"
    "\n"
    "exit status: 0 all matched, 2 some did not (or had no path),\n"
    "             3 malformed MAP or SCEN, 1 bad command line\n";

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Map {
  std::int32_t width = 0;
  std::int32_t height = 0;
  std::vector<std::string> rows;
  bool passable(std::int32_t x, std::int32_t y) const {
    const char c = rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
    return c == '.' || c == 'G';
  }
};

struct Instance {
  std::size_t line = 0;
  Cell start{};
  Cell goal{};
  double optimal = 0.0;
  int decimals = 0;  ///< digits after the point in the file
};

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in || std::filesystem::is_directory(path)) throw InputError(path + ": cannot open");
  if (!std::filesystem::is_regular_file(path)) throw InputError(path + ": not a regular file");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

bool positive_int(const std::string& s, long long& out) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9)
    return false;
  out = std::stoll(s);
  return out > 0;
}

Map load_map(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  auto bad = [&](std::size_t i, const std::string& why) {
    throw InputError(path + ": line " + std::to_string(i + 1) + ": " + why);
  };
  auto words = [&](std::size_t i) {
    std::vector<std::string> w;
    if (i >= lines.size()) bad(i, "missing header line (expected type, height, width, map)");
    std::istringstream s(lines[i]);
    for (std::string t; s >> t;) w.push_back(t);
    return w;
  };
  std::vector<std::string> w = words(0);
  if (w.size() != 2 || w[0] != "type") bad(0, "expected 'type octile', got '" + lines[0] + "'");
  long long h = 0;
  long long wd = 0;
  for (std::size_t i = 1; i <= 2; ++i) {
    w = words(i);
    long long v = 0;
    if (w.size() != 2 || (w[0] != "height" && w[0] != "width"))
      bad(i, "expected 'height H' or 'width W', got '" + lines[i] + "'");
    if (!positive_int(w[1], v)) bad(i, "'" + w[1] + "' is not a positive integer");
    long long& slot = w[0] == "height" ? h : wd;
    if (slot != 0) bad(i, "'" + w[0] + "' given twice");
    slot = v;
  }
  w = words(3);
  if (w.size() != 1 || w[0] != "map") bad(3, "expected 'map', got '" + lines[3] + "'");
  Map m;
  m.width = static_cast<std::int32_t>(wd);
  m.height = static_cast<std::int32_t>(h);
  for (long long r = 0; r < h; ++r) {
    const std::size_t i = 4 + static_cast<std::size_t>(r);
    if (i >= lines.size())
      bad(i, "missing map row " + std::to_string(r) + " of " + std::to_string(h));
    const std::string& row = lines[i];
    if (static_cast<long long>(row.size()) != wd)
      bad(i,
          "row has " + std::to_string(row.size()) + " characters, expected " + std::to_string(wd));
    for (std::size_t x = 0; x < row.size(); ++x) {
      if (std::string(".G@OTSW").find(row[x]) == std::string::npos)
        bad(i, "column " + std::to_string(x + 1) + ": unknown terrain '" + row.substr(x, 1) + "'");
    }
    m.rows.push_back(row);
  }
  for (std::size_t i = 4 + static_cast<std::size_t>(h); i < lines.size(); ++i) {
    if (lines[i].find_first_not_of(" \t") != std::string::npos)
      bad(i, "more than " + std::to_string(h) + " map rows");
  }
  return m;
}

std::vector<Instance> load_scen(const std::string& path, const std::string& map_path,
                                const Map& map) {
  const std::vector<std::string> lines = read_lines(path);
  auto bad = [&](std::size_t i, const std::string& why) {
    throw InputError(path + ": line " + std::to_string(i + 1) + ": " + why);
  };
  if (lines.empty() || lines[0].rfind("version", 0) != 0)
    bad(0, "expected 'version 1' as the first line");
  const std::string map_name = std::filesystem::path(map_path).filename().string();
  std::vector<Instance> out;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].find_first_not_of(" \t") == std::string::npos) continue;
    std::istringstream s(lines[i]);
    std::vector<std::string> f;
    for (std::string t; s >> t;) f.push_back(t);
    if (f.size() != 9)
      bad(i, "expected 9 fields (bucket map width height sx sy gx gy optimal), got " +
                 std::to_string(f.size()));
    const std::string named = std::filesystem::path(f[1]).filename().string();
    if (named != map_name)
      bad(i, "names the map '" + f[1] + "', not " + map_name + " (given as MAP)");
    long long v[6] = {};
    for (int k = 0; k < 6; ++k) {
      const std::string& t = f[2U + static_cast<std::size_t>(k)];
      if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || t.size() > 9)
        bad(i, "field " + std::to_string(3 + k) + " '" + t + "' is not a non-negative integer");
      v[k] = std::stoll(t);
    }
    if (v[0] != map.width || v[1] != map.height)
      bad(i, "size " + std::to_string(v[0]) + " x " + std::to_string(v[1]) + " but " + map_name +
                 " is " + std::to_string(map.width) + " x " + std::to_string(map.height));
    Instance in;
    in.line = i + 1;
    in.start = Cell{static_cast<std::int32_t>(v[2]), static_cast<std::int32_t>(v[3]), 0};
    in.goal = Cell{static_cast<std::int32_t>(v[4]), static_cast<std::int32_t>(v[5]), 0};
    for (const Cell* c : {&in.start, &in.goal}) {
      const char* which = c == &in.start ? "start" : "goal";
      if (c->x >= map.width || c->y >= map.height)
        bad(i, std::string(which) + " is outside the map");
      if (!map.passable(c->x, c->y)) bad(i, std::string(which) + " is on an obstacle");
    }
    std::size_t used = 0;
    try {
      in.optimal = std::stod(f[8], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != f[8].size() || !std::isfinite(in.optimal) || in.optimal < 0.0)
      bad(i, "optimal length '" + f[8] + "' is not a non-negative number");
    const std::size_t dot = f[8].find('.');
    in.decimals = dot == std::string::npos ? 0 : static_cast<int>(f[8].size() - dot - 1);
    out.push_back(in);
  }
  return out;
}

json cell_json(const Cell& c) { return json::array({c.x, c.y}); }

}  // namespace

int movingai_command(const std::vector<std::string>& args) {
  bool as_json = false;
  std::vector<std::string> files;
  for (const std::string& a : args) {
    if (a == "-h" || a == "--help") {
      std::cout << kMovingaiHelp;
      return 0;
    }
    if (a == "--json") {
      as_json = true;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "auvplan movingai: unknown option " << a << "\n" << kMovingaiHelp;
      return kExitUsage;
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 2) {
    std::cerr << "auvplan movingai: expected MAP and SCEN\n" << kMovingaiHelp;
    return kExitUsage;
  }
  Map map;
  std::vector<Instance> instances;
  try {
    map = load_map(files[0]);
    instances = load_scen(files[1], files[0], map);
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    if (as_json)
      std::cout << json_text(json{{"status", "invalid_input"}, {"error", e.what()}}) << "\n";
    return 3;
  }

  PlannerConfig cfg;
  cfg.dims = Dims{map.width, map.height, 1};
  cfg.corner_cutting = false;
  cfg.queue_capacity = GridPlanner<2>::states_for(cfg);
  cfg.path_capacity = static_cast<std::uint32_t>(Grid<2>::storage_cells(cfg.dims));
  std::vector<std::uint8_t> memory(GridPlanner<2>::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  GridPlanner<2> planner;
  if (planner.init(arena, cfg) != Status::kOk) {
    std::cerr << files[0] << ": the planner cannot hold this map\n";
    return 4;
  }
  for (std::int32_t y = 0; y < map.height; ++y) {
    for (std::int32_t x = 0; x < map.width; ++x) {
      if (!map.passable(x, y)) (void)planner.set_blocked(Cell{x, y, 0}, true);
    }
  }

  std::size_t matched = 0;
  std::size_t no_path = 0;
  std::uint64_t expansions = 0;
  json mismatches = json::array();
  const auto t0 = std::chrono::steady_clock::now();
  {
    Progress bar("movingai", instances.size());
    for (const Instance& in : instances) {
      (void)planner.set_goal(in.goal);  // restarts the search
      (void)planner.set_start(in.start);
      const std::uint64_t before = planner.stats().search.expansions;
      const Status st = planner.plan();
      expansions += planner.stats().search.expansions - before;
      bar.advance();
      double found = st == Status::kOk ? planner.start_cost() : kInfinity;
      bool ok = false;
      if (std::isfinite(found)) {
        const double scale = std::pow(10.0, in.decimals);
        ok = std::fabs(std::round(found * scale) / scale - in.optimal) <= 1e-4;
      } else {
        ++no_path;
      }
      if (ok) {
        ++matched;
        continue;
      }
      if (mismatches.size() < 20) {
        json m = json::object();
        m["line"] = in.line;
        m["start"] = cell_json(in.start);
        m["goal"] = cell_json(in.goal);
        m["optimal"] = in.optimal;
        m["found"] = std::isfinite(found) ? json(found) : json(nullptr);
        mismatches.push_back(m);
      }
    }
  }
  const auto micros =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  const bool all = matched == instances.size();
  if (as_json) {
    json o = json::object();
    o["status"] = all ? "ok" : "mismatch";
    o["map"] = files[0];
    o["scen"] = files[1];
    o["size"] = json::array({map.width, map.height});
    o["instances"] = instances.size();
    o["matched"] = matched;
    o["no_path"] = no_path;
    o["expansions"] = expansions;
    o["micros"] = micros;
    o["mismatches"] = mismatches;
    std::cout << json_text(o) << "\n";
  } else {
    std::cout << files[1] << ": " << matched << " of " << instances.size()
              << " instances match the optimal length";
    if (no_path > 0) std::cout << " (" << no_path << " without a path)";
    std::cout << "\n" << expansions << " expansions, " << micros / 1000 << " ms\n";
    for (const json& m : mismatches) {
      std::cout << "  line " << m["line"] << ": " << m["start"] << " -> " << m["goal"] << " listed "
                << m["optimal"] << ", found " << m["found"] << "\n";
    }
  }
  return all ? 0 : 2;
}

}  // namespace auvplan::cli
