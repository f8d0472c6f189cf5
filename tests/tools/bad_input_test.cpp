// Every class of bad input gives exit 3 and a FILE: FIELD: REASON message
// naming the field, on stderr and (with --json) in {"status":
// "invalid_input", "error"}; run-time failures give exit 2 or 4 with the
// partial result; the command line itself is checked too.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace auvplan::cli::test {
namespace bad_input_test {  // this file's helpers: one unit with the folder's other tests in unity
                            // builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string k2d = "grid: {size: [15, 15]}\nstart: [1, 1]\ngoal: [13, 13]\n";
const std::string k3d = "grid: {size: [15, 15, 15]}\nstart: [1, 1, 1]\ngoal: [13, 13, 13]\n";
const std::string kMapHeader = "type octile\nheight 15\nwidth 15\nmap\n";

std::string map_rows(int w, int h, char fill = '.') {
  std::string s;
  for (int y = 0; y < h; ++y) s += std::string(static_cast<std::size_t>(w), fill) + "\n";
  return s;
}

struct BadCase {
  BadCase(const char* n, std::string s, std::string f, std::string r,
          std::map<std::string, std::string> e = {}, std::string fl = "s.yaml")
      : name(n),
        scenario(std::move(s)),
        field(std::move(f)),
        reason(std::move(r)),
        extra(std::move(e)),
        file(std::move(fl)) {}
  const char* name;
  std::string scenario;                      // written to `file` (unless empty)
  std::string field;                         // must appear in the message
  std::string reason;                        // and this (may be empty)
  std::map<std::string, std::string> extra;  // more files next to it
  std::string file;                          // what to pass on the command line
};

std::vector<BadCase> bad_cases() {
  const std::string map_ok = kMapHeader + map_rows(15, 15);
  return {
      // files and syntax
      {"missing_file", "", "(file)", "cannot open", {}, "nonexistent.yaml"},
      {"directory", "", "(file)", "", {{"dir/x", "x"}}, "dir"},
      {"yaml_syntax", "grid: {size: [15, 15}\nstart: [1, 1]\n", "line 1, column 21",
       "YAML syntax error"},
      {"yaml_syntax_line", k2d + "obstacles:\n  - box: [[1, 1], [2, 2]\n  - cell: [3, 3]\n",
       "line 6, column 3", "YAML syntax error"},
      {"json_syntax",
       "{\"grid\": {\"size\": [15, 15]},\n \"start\": [1, 1]\n",
       "line 3, column 1",
       "syntax",
       {},
       "s.json"},
      {"empty_file", "# nothing\n", "(file)", "empty document"},
      {"not_a_mapping", "- 1\n- 2\n", "(top level)", "expected a mapping"},
      // unknown keys at every level
      {"unknown_top", k2d + "obstacle: []\n", "obstacle", "unknown key"},
      {"unknown_grid", "grid: {sise: [15, 15]}\nstart: [1, 1]\ngoal: [2, 2]\n", "grid.sise",
       "unknown key"},
      {"unknown_obstacle", k2d + "obstacles: [{bx: [[1, 1], [2, 2]]}]\n", "obstacles[0].bx",
       "unknown key"},
      {"unknown_cost", k2d + "cost: {threat: {}}\n", "cost.threat", "unknown key"},
      {"unknown_cost_obstacle", k2d + "cost: {obstacle: {rmax: 2}}\n", "cost.obstacle.rmax",
       "unknown key"},
      {"unknown_turn", k2d + "cost: {turn: {kk: 1}}\n", "cost.turn.kk", "unknown key"},
      {"unknown_cost_current", k2d + "cost: {current: {b: 1}}\n", "cost.current.b", "unknown key"},
      {"unknown_vehicle", k2d + "vehicle: {velocity: 1}\n", "vehicle.velocity", "unknown key"},
      {"unknown_current", k2d + "current: {swirl: 1}\n", "current.swirl", "unknown key"},
      {"unknown_vortex", k2d + "current: {vortex: {center: [7, 7], radius: 3, peak: 0.5}}\n",
       "current.vortex.center", "unknown key"},
      {"unknown_event", k2d + "events: [{after: 3}]\n", "events[0].after", "unknown key"},
      {"unknown_event_item", k2d + "events: [{after_moves: 3, add: [{bx: [[1, 1], [2, 2]]}]}]\n",
       "events[0].add[0].bx", "unknown key"},
      {"movingai_in_event", k2d + "events: [{after_moves: 3, add: [{movingai: m.map}]}]\n",
       "events[0].add[0].movingai", "unknown key"},
      {"duplicate_key", k2d + "start: [2, 2]\n", "start", "duplicate key"},
      // missing and wrongly typed values
      {"missing_grid", "start: [1, 1]\ngoal: [2, 2]\n", "grid", "missing"},
      {"missing_size", "grid: {corner_cutting: true}\nstart: [1, 1]\ngoal: [2, 2]\n", "grid.size",
       "missing"},
      {"missing_goal", "grid: {size: [15, 15]}\nstart: [1, 1]\n", "goal", "missing"},
      {"size_entries", "grid: {size: [15, 15, 15, 15]}\nstart: [1, 1]\ngoal: [2, 2]\n", "grid.size",
       "got 4 entries"},
      {"size_zero", "grid: {size: [0, 15]}\nstart: [1, 1]\ngoal: [2, 2]\n", "grid.size[0]",
       "not positive"},
      {"size_string", "grid: {size: [ab, 15]}\nstart: [1, 1]\ngoal: [2, 2]\n", "grid.size[0]",
       "expected an integer"},
      {"size_huge", "grid: {size: [100000, 100000]}\nstart: [1, 1]\ngoal: [2, 2]\n", "grid.size",
       "32-bit"},
      {"corner_cutting_type",
       "grid: {size: [15, 15], corner_cutting: \"yes\"}\nstart: [1, 1]\ngoal: [2, 2]\n",
       "grid.corner_cutting", "true or false"},
      {"number_is_string", k2d + "cost: {obstacle: {c: abc}}\n", "cost.obstacle.c",
       "expected a number"},
      {"number_is_quoted", k2d + "cost: {obstacle: {c: \"0.5\"}}\n", "cost.obstacle.c",
       "expected a number"},
      {"number_is_list", k2d + "vehicle: {speed: [1]}\n", "vehicle.speed", "expected a number"},
      {"cell_2_in_3d", "grid: {size: [15, 15, 15]}\nstart: [1, 1]\ngoal: [2, 2, 2]\n", "start",
       "3 integers"},
      {"cell_3_in_2d", "grid: {size: [15, 15]}\nstart: [1, 1]\ngoal: [2, 2, 2]\n", "goal",
       "2 integers"},
      {"cell_non_integer", "grid: {size: [15, 15]}\nstart: [1.5, 1]\ngoal: [2, 2]\n", "start[0]",
       "not an integer"},
      {"cell_is_string", "grid: {size: [15, 15]}\nstart: \"1, 1\"\ngoal: [2, 2]\n", "start",
       "expected a cell"},
      {"cell_huge", "grid: {size: [15, 15]}\nstart: [1e20, 1]\ngoal: [2, 2]\n", "start[0]", ""},
      {"mode_is_list", k2d + "cost: {turn: {mode: [lattice]}}\n", "cost.turn.mode",
       "expected a string"},
      {"events_not_list", k2d + "events: {after_moves: 3}\n", "events", "expected a list"},
      {"event_missing_count", k2d + "events: [{add: [{cell: [5, 5]}]}]\n", "events[0].after_moves",
       "missing"},
      {"obstacle_two_kinds", k2d + "obstacles: [{cell: [5, 5], box: [[1, 1], [2, 2]]}]\n",
       "obstacles[0]", "exactly one"},
      // geometry
      {"start_outside", k2d.substr(0, k2d.find("start")) + "start: [20, 3]\ngoal: [2, 2]\n",
       "start", "[20, 3] is outside the grid 15 x 15"},
      {"goal_outside", "grid: {size: [15, 15, 15]}\nstart: [1, 1, 1]\ngoal: [1, 1, -1]\n", "goal",
       "outside the grid 15 x 15 x 15"},
      {"cell_outside", k2d + "obstacles: [{cell: [15, 0]}]\n", "obstacles[0].cell", "outside"},
      {"box_partly_outside", k2d + "obstacles: [{box: [[10, 10], [16, 12]]}]\n", "obstacles[0].box",
       "partly outside the grid"},
      {"box_outside", k2d + "obstacles: [{box: [[20, 20], [22, 22]]}]\n", "obstacles[0].box",
       "is outside the grid"},
      {"box_min_gt_max",
       k2d + "obstacles:\n  - cell: [9, 9]\n  - cell: [9, 10]\n  - box: [[7, 3], [5, 5]]\n",
       "obstacles[2].box", "min x 7 > max x 5"},
      {"box_shape", k2d + "obstacles: [{box: [[1, 1]]}]\n", "obstacles[0].box", "expected a box"},
      {"event_box_outside", k2d + "events: [{after_moves: 2, clear: [{box: [[0, 0], [15, 1]]}]}]\n",
       "events[0].clear[0].box", "partly outside"},
      {"start_in_obstacle", k2d + "obstacles: [{box: [[0, 0], [2, 2]]}]\n", "start",
       "inside the obstacle obstacles[0].box"},
      {"goal_in_obstacle", k3d + "obstacles: [{cell: [13, 13, 13]}]\n", "goal", "inside"},
      {"goal_within_r_min",
       k2d + "obstacles: [{cell: [12, 12]}]\ncost: {obstacle: {r_min: 1.5, r_max: 2}}\n", "goal",
       "r_min"},
      {"start_blocked_by_event0", k2d + "events: [{after_moves: 0, add: [{cell: [1, 1]}]}]\n",
       "start", "inside the obstacle events[0].add[0].cell"},
      // cost domains
      {"r_min_negative", k2d + "cost: {obstacle: {r_min: -1}}\n", "cost.obstacle.r_min",
       "-1 is negative"},
      {"r_max_negative", k2d + "cost: {obstacle: {r_max: -2}}\n", "cost.obstacle.r_max",
       "negative"},
      {"r_min_gt_r_max", k2d + "cost: {obstacle: {r_min: 3, r_max: 2}}\n", "cost.obstacle.r_min",
       "r_min 3 > r_max 2"},
      {"r_max_too_big", k2d + "cost: {obstacle: {r_max: 16}}\n", "cost.obstacle.r_max",
       "exceeds 15"},
      {"c_negative", k2d + "cost: {obstacle: {c: -0.5}}\n", "cost.obstacle.c", "negative"},
      {"k_negative", k2d + "cost: {turn: {k: -1}}\n", "cost.turn.k", "negative"},
      {"a_negative", k2d + "cost: {current: {a: -1}}\n", "cost.current.a", "negative"},
      {"weight_negative", k2d + "cost: {current: {weights: [0, 2, -2.3, 4, 3.3, 3, 1]}}\n",
       "cost.current.weights[2]", "negative"},
      {"weights_count", k2d + "cost: {current: {weights: [0, 2, 2.3, 4, 3.3, 3]}}\n",
       "cost.current.weights", "7 numbers"},
      {"weights_not_numbers", k2d + "cost: {current: {weights: [a, b, c, d, e, f, g]}}\n",
       "cost.current.weights[0]", "expected a number"},
      {"weights_not_list", k2d + "cost: {current: {weights: 3}}\n", "cost.current.weights",
       "expected a list"},
      {"unknown_model", k2d + "cost: {current: {model: papr}}\n", "cost.current.model",
       "unknown model"},
      {"unknown_mode", k2d + "cost: {turn: {mode: exact}}\n", "cost.turn.mode", "unknown mode"},
      {"unknown_distance", k2d + "cost: {obstacle: {distance: center}}\n", "cost.obstacle.distance",
       "unknown distance \"center\" (expected centre or boundary)"},
      {"distance_is_list", k2d + "cost: {obstacle: {distance: [boundary]}}\n",
       "cost.obstacle.distance", "expected a string"},
      // d_b = 0.5 to the face neighbour's square: inside r_min 0.5 (centre d = 1 is not)
      {"start_within_r_min_boundary",
       k2d + "obstacles: [{cell: [2, 1]}]\n" +
           "cost: {obstacle: {r_min: 0.5, r_max: 2, distance: boundary}}\n",
       "start", "within cost.obstacle.r_min 0.5 of obstacles[0].cell (d = 0.5)"},
      {"speed_zero", k2d + "vehicle: {speed: 0}\n", "vehicle.speed", "not positive"},
      {"speed_negative", k2d + "vehicle: {speed: -1}\n", "vehicle.speed", "not positive"},
      // non-finite numbers
      {"nan", k2d + "cost: {obstacle: {c: .nan}}\n", "cost.obstacle.c", "not a finite number"},
      {"inf", k2d + "current: {uniform: [.inf, 0]}\n", "current.uniform[0]", "not a finite number"},
      {"minus_inf", k2d + "vehicle: {speed: -.inf}\n", "vehicle.speed", "not a finite number"},
      {"nan_cell", "grid: {size: [15, 15]}\nstart: [.nan, 1]\ngoal: [2, 2]\n", "start[0]",
       "not a finite number"},
      // currents
      {"current_too_fast", k2d + "current: {uniform: [1.0, 0.5]}\n", "current.uniform",
       ">= vehicle.speed"},
      {"current_too_fast_field", k2d + "current: {jet: {y0: 7, width: 1000, peak: 2}}\n",
       "current.jet", "every cell"},
      {"current_beyond_store",
       k2d + "vehicle: {speed: 100}\ncurrent: {vortex: {centre: [7, 7], radius: 3, peak: 50}}\n",
       "current.vortex", "per-cell store"},
      {"current_entries", k3d + "current: {uniform: [0.5, 0]}\n", "current.uniform", "[u, v, w]"},
      {"current_two_kinds",
       k2d + "current: {uniform: [0.1, 0], jet: {y0: 1, width: 1, peak: 0.1}}\n", "current",
       "exactly one"},
      {"current_file", k2d + "current: {file: c.nc}\n", "current.file", "c.nc: cannot open"},
      {"vortex_missing_radius", k2d + "current: {vortex: {centre: [7, 7], peak: 0.5}}\n",
       "current.vortex.radius", "missing"},
      {"vortex_radius_zero", k2d + "current: {vortex: {centre: [7, 7], radius: 0, peak: 0.5}}\n",
       "current.vortex.radius", "not positive"},
      {"gyre_length", k2d + "current: {double_gyre: {amplitude: 0.1, length: -3}}\n",
       "current.double_gyre.length", "not positive"},
      // events
      {"after_moves_negative", k2d + "events: [{after_moves: -1}]\n", "events[0].after_moves",
       "-1 is negative"},
      {"after_moves_fraction", k2d + "events: [{after_moves: 2.5}]\n", "events[0].after_moves",
       "not an integer"},
      // Moving AI maps
      {"movingai_missing", k2d + "obstacles: [{movingai: maps/none.map}]\n",
       "obstacles[0].movingai", "cannot open"},
      {"movingai_header",
       k2d + "obstacles: [{movingai: m.map}]\n",
       "obstacles[0].movingai",
       "line 2",
       {{"m.map", "type octile\nheigth 15\nwidth 15\nmap\n" + map_rows(15, 15)}}},
      {"movingai_no_map_line",
       k2d + "obstacles: [{movingai: m.map}]\n",
       "obstacles[0].movingai",
       "line 4",
       {{"m.map", "type octile\nheight 15\nwidth 15\n" + map_rows(15, 15)}}},
      {"movingai_size",
       k2d + "obstacles: [{movingai: m.map}]\n",
       "obstacles[0].movingai",
       "the map is 16 x 15 but grid.size is 15 x 15",
       {{"m.map", "type octile\nheight 15\nwidth 16\nmap\n" + map_rows(16, 15)}}},
      {"movingai_3d",
       k3d + "obstacles: [{movingai: m.map}]\n",
       "obstacles[0].movingai",
       "3D",
       {{"m.map", map_ok}}},
      {"movingai_short_row",
       k2d + "obstacles: [{movingai: m.map}]\n",
       "obstacles[0].movingai",
       "row has 14 characters",
       {{"m.map", kMapHeader + map_rows(14, 15)}}},
      {"movingai_few_rows",
       k2d + "obstacles: [{movingai: m.map}]\n",
       "obstacles[0].movingai",
       "missing map row",
       {{"m.map", kMapHeader + map_rows(15, 10)}}},
      {"movingai_terrain",
       k2d + "obstacles: [{movingai: m.map}]\n",
       "obstacles[0].movingai",
       "unknown terrain 'X'",
       {{"m.map", kMapHeader + "X" + map_rows(15, 15).substr(1)}}},
      {"movingai_start_blocked",
       k2d + "obstacles: [{movingai: m.map}]\n",
       "start",
       "inside the obstacle obstacles[0].movingai",
       {{"m.map", kMapHeader + map_rows(15, 15, '@')}}},
      // georeference (geo:, docs/geo.md)
      {"geo_not_mapping", k2d + "geo: [43.7, 7.4]\n", "geo", "expected a mapping"},
      {"geo_unknown_key", k2d + "geo: {origin: [43.7, 7.4], cell_size: 10, datum: wgs84}\n",
       "geo.datum", "unknown key"},
      {"geo_no_origin", k2d + "geo: {cell_size: 10}\n", "geo.origin", "missing (required)"},
      {"geo_origin_entries", k2d + "geo: {origin: [43.7], cell_size: 10}\n", "geo.origin",
       "expected [latitude, longitude] in degrees, got 1 entries"},
      {"geo_latitude", k2d + "geo: {origin: [91, 7.4], cell_size: 10}\n", "geo.origin[0]",
       "latitude 91 is outside [-90, 90] degrees"},
      {"geo_longitude", k2d + "geo: {origin: [43.7, -181], cell_size: 10}\n", "geo.origin[1]",
       "longitude -181 is outside [-180, 180] degrees"},
      {"geo_origin_text", k2d + "geo: {origin: [north, 7.4], cell_size: 10}\n", "geo.origin[0]",
       "expected a number"},
      {"geo_no_cell_size", k2d + "geo: {origin: [43.7, 7.4]}\n", "geo.cell_size",
       "missing (required)"},
      {"geo_cell_size_zero", k2d + "geo: {origin: [43.7, 7.4], cell_size: 0}\n", "geo.cell_size",
       "0 is not positive"},
      {"geo_too_far", k2d + "geo: {origin: [43.7, 7.4], cell_size: 40000}\n", "geo.cell_size",
       "the grid reaches 792 km from the origin, beyond the 500 km"},
      {"geo_3d_no_depth_step", k3d + "geo: {origin: [43.7, 7.4], cell_size: 10}\n",
       "geo.depth_step", "missing (required)"},
      {"geo_depth_step_negative",
       k3d + "geo: {origin: [43.7, 7.4], cell_size: 10, depth_step: -1}\n", "geo.depth_step",
       "-1 is not positive"},
      // ROS map_server maps (YAML + PGM)
      {"rosmap_no_file", k2d + "obstacles: [{rosmap: none.yaml}]\n", "obstacles[0].rosmap",
       "none.yaml: (file): cannot open"},
      {"rosmap_3d", k3d + "obstacles: [{rosmap: m.yaml}]\n", "obstacles[0].rosmap",
       "ROS maps are 2D but the grid is 3D"},
      {"rosmap_thresholds",
       k2d + "obstacles: [{rosmap: m.yaml}]\n",
       "obstacles[0].rosmap",
       "m.yaml: free_thresh: 0.7 > occupied_thresh 0.65",
       {{"m.yaml",
         "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
         "free_thresh: 0.7\nnegate: 0\n"}}},
      {"rosmap_raw_mode",
       k2d + "obstacles: [{rosmap: m.yaml}]\n",
       "obstacles[0].rosmap",
       "m.yaml: mode: \"raw\" is not supported",
       {{"m.yaml",
         "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
         "free_thresh: 0.2\nmode: raw\n"}}},
      {"rosmap_unknown_key",
       k2d + "obstacles: [{rosmap: m.yaml}]\n",
       "obstacles[0].rosmap",
       "m.yaml: scale: unknown key",
       {{"m.yaml",
         "image: m.pgm\nresolution: 1\nscale: 2\noccupied_thresh: 0.65\n"
         "free_thresh: 0.2\n"}}},
      {"rosmap_resolution_vs_geo",
       k2d + "obstacles: [{rosmap: m.yaml}]\ngeo: {origin: [43.7, 7.4], cell_size: 10}\n",
       "obstacles[0].rosmap",
       "m.yaml: resolution: 0.05 m differs from geo.cell_size 10 m",
       {{"m.yaml",
         "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
         "free_thresh: 0.2\n"}}},
      {"rosmap_image_size",
       k2d + "obstacles: [{rosmap: m.yaml}]\n",
       "obstacles[0].rosmap",
       "m.yaml: image: m.pgm is 2 x 1 pixels but grid.size is 15 x 15",
       {{"m.yaml",
         "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
         "free_thresh: 0.2\n"},
        {"m.pgm", "P2\n2 1\n255\n0 255\n"}}},
      {"rosmap_not_pgm",
       k2d + "obstacles: [{rosmap: m.yaml}]\n",
       "obstacles[0].rosmap",
       "m.yaml: image: m.pgm: not a PGM image",
       {{"m.yaml",
         "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
         "free_thresh: 0.2\n"},
        {"m.pgm", "GIF89a"}}},
      {"rosmap_pixel_over_maxval",
       k2d + "obstacles: [{rosmap: m.yaml}]\n",
       "obstacles[0].rosmap",
       "a pixel exceeds maxval 100",
       {{"m.yaml",
         "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
         "free_thresh: 0.2\n"},
        {"m.pgm", "P2\n2 1\n100\n0 255\n"}}},
      {"rosmap_unknown_policy", k2d + "obstacles: [{rosmap: {file: m.yaml, unknown: maybe}}]\n",
       "obstacles[0].rosmap.unknown", "unknown policy \"maybe\" (expected obstacle or free)"},
      {"geo_z0_negative", k2d + "geo: {origin: [43.7, 7.4], cell_size: 10, z0_depth: -2}\n",
       "geo.z0_depth", "-2 is negative"},
  };
}

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsThreeNamingTheField) {
  const BadCase& c = GetParam();
  const fs::path dir = scratch_dir() / c.name;
  fs::create_directories(dir);
  if (!c.scenario.empty()) write_text(dir / c.file, c.scenario);
  for (const auto& [name, text] : c.extra) write_text(dir / name, text);
  const std::string file = (dir / c.file).string();

  const Outcome plain = run_cli({"plan", file});
  EXPECT_EQ(plain.code, 3) << plain.err << plain.out;
  // FILE: FIELD: REASON
  EXPECT_EQ(plain.err.rfind(file + ": ", 0), 0U) << plain.err;
  EXPECT_NE(plain.err.find(": " + c.field + ": "), std::string::npos) << plain.err;
  EXPECT_NE(plain.err.find(c.reason), std::string::npos) << plain.err;
  EXPECT_EQ(plain.out, "");

  const Outcome js = run_cli({"plan", file, "--json"});
  EXPECT_EQ(js.code, 3);
  const json j = json::parse(js.out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << js.out;
  EXPECT_EQ(j.value("status", ""), "invalid_input");
  EXPECT_NE(j.value("error", "").find(c.field), std::string::npos) << js.out;
}

INSTANTIATE_TEST_SUITE_P(Cli, BadInput, ::testing::ValuesIn(bad_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& i) {
                           return std::string(i.param.name);
                         });

fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path p = scratch_dir() / "run" / name;
  write_text(p, text);
  return p;
}

TEST(CliOutcome, NoPathExitsTwoWithPartialResult) {
  // the goal is walled in
  const fs::path p = write_scenario(
      "walled.yaml",
      k2d + "obstacles:\n  - box: [[11, 11], [14, 11]]\n  - box: [[11, 12], [11, 14]]\n");
  const Outcome o = run_cli({"plan", p.string(), "--json"});
  EXPECT_EQ(o.code, 2) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["status"], "no_path");
  EXPECT_NE(j["error"].get<std::string>().find("no path"), std::string::npos);
  EXPECT_TRUE(j["initial"]["path"].empty());
  EXPECT_TRUE(j["initial"]["metrics"].is_null());
  EXPECT_EQ(j["executed"]["path"], json::parse("[[1, 1]]"));
  EXPECT_NE(o.err.find("no path"), std::string::npos);
}

TEST(CliOutcome, ReplanWithoutPathExitsTwo) {
  const fs::path p =
      write_scenario("closing.yaml", k2d +
                                         "events:\n  - after_moves: 2\n    add: [{box: [[11, 11], "
                                         "[14, 11]]}, {box: [[11, 12], [11, 14]]}]\n");
  const Outcome o = run_cli({"plan", p.string(), "--json"});
  EXPECT_EQ(o.code, 2) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["status"], "no_path");
  EXPECT_EQ(j["initial"]["path"].back(), json::parse("[13, 13]"));
  ASSERT_EQ(j["replans"].size(), 1U);
  EXPECT_EQ(j["replans"][0]["after_moves"], 2);
  EXPECT_TRUE(j["replans"][0]["path"].empty());
  EXPECT_TRUE(j["replans"][0]["metrics"].is_null());
  EXPECT_EQ(j["executed"]["path"].size(), 3U);  // start + 2 moves
  EXPECT_EQ(j["executed"]["path"][2], j["replans"][0]["at"]);
}

TEST(CliOutcome, EventOnTheVehicleExitsTwo) {
  const fs::path p =
      write_scenario("squash.yaml", k2d + "events: [{after_moves: 1, add: [{cell: [2, 2]}]}]\n");
  const Outcome o = run_cli({"plan", p.string()});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("blocks the vehicle's cell [2, 2]"), std::string::npos) << o.err;
  EXPECT_NE(o.out.find("status    no_path"), std::string::npos) << o.out;
}

TEST(CliOutcome, CapacityExceededExitsFour) {
  const fs::path p = write_scenario(
      "huge.yaml", "grid: {size: [5000, 5000, 60]}\nstart: [1, 1, 1]\ngoal: [2, 2, 2]\n");
  const Outcome o = run_cli({"plan", p.string(), "--json"});
  EXPECT_EQ(o.code, 4) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["status"], "capacity_exceeded");
  EXPECT_NE(j["error"].get<std::string>().find("MiB"), std::string::npos);
}

TEST(CliOutcome, StartIsGoalAndUnreachedEvents) {
  const fs::path p = write_scenario(
      "here.yaml",
      "grid: {size: [5, 5]}\nstart: [2, 2]\ngoal: [2, 2]\nevents: [{after_moves: 3}]\n");
  const Outcome o = run_cli({"plan", p.string(), "--json"});
  EXPECT_EQ(o.code, 0) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["initial"]["path"], json::parse("[[2, 2]]"));
  EXPECT_EQ(j["executed"]["metrics"]["L"], 0.0);
  EXPECT_TRUE(j["replans"].empty());
  const Outcome text = run_cli({"plan", p.string()});
  EXPECT_NE(text.out.find("events not applied"), std::string::npos) << text.out;
}

TEST(CliOutcome, InfeasibleEnergyIsNull) {
  // A jet faster than the vehicle along y = 1 (only there): the shortest
  // path runs straight against it, which the energy model calls infeasible.
  const fs::path p = write_scenario("energy.yaml",
                                    "grid: {size: [15, 3]}\nstart: [13, 1]\ngoal: [1, 1]\n"
                                    "current: {jet: {y0: 1, width: 0.5, peak: 1.2}}\n");
  const Outcome o = run_cli({"plan", p.string(), "--json"});
  EXPECT_EQ(o.code, 0) << o.err;
  const json j = json::parse(o.out);
  EXPECT_TRUE(j["initial"]["metrics"]["energy"].is_null()) << o.out;
  EXPECT_TRUE(j["executed"]["metrics"]["energy"].is_null());
  EXPECT_EQ(j["initial"]["metrics"]["L"], 12.0);
}

TEST(CliCommandLine, HelpAndUsage) {
  const Outcome help = run_cli({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("plan"), std::string::npos);
  const Outcome plan_help = run_cli({"plan", "--help"});
  EXPECT_EQ(plan_help.code, 0);
  EXPECT_NE(plan_help.out.find("--json"), std::string::npos);
  EXPECT_EQ(run_cli({}).code, 1);
  EXPECT_EQ(run_cli({"frobnicate"}).code, 1);
  EXPECT_EQ(run_cli({"plan"}).code, 1);
  EXPECT_EQ(run_cli({"plan", "a.yaml", "--jsn"}).code, 1);
}

}  // namespace
}  // namespace bad_input_test
}  // namespace auvplan::cli::test
