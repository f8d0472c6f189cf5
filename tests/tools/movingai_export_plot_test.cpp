// Tests of the movingai, export and plot subcommands (docs/tools.md): `movingai` on the
// shared benchmark set and on broken files, `export --vtk` read back and
// checked against independently computed values, and `plot` producing a
// PNG/SVG of the requested size (header and dimensions, not pixels).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace auvplan::cli::test {
namespace movingai_export_plot_test {  // this file's helpers: one unit with the folder's other
                                       // tests in unity builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kData = fs::path(AUVPLAN_SOURCE_DIR) / "tests" / "tools" / "movingai_small";
const fs::path kMovingAi = fs::path(AUVPLAN_SOURCE_DIR) / ".." / "shared" / "data" / "movingai";

fs::path scratch(const std::string& name) { return scratch_dir() / name; }

// ---------------------------------------------------------------- movingai

TEST(Movingai, ArenaAllMatch) {
  const fs::path map = kMovingAi / "arena.map";
  const fs::path scen = kMovingAi / "arena.map.scen";
  if (!fs::exists(map) || !fs::exists(scen)) {
    GTEST_SKIP() << "SKIPPED: Moving AI data not found at " << kMovingAi;
  }
  const Outcome o = run_cli({"movingai", map.string(), scen.string(), "--json"});
  ASSERT_EQ(o.code, 0) << o.err << o.out;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["instances"], 160);
  EXPECT_EQ(j["matched"], 160);
  EXPECT_EQ(j["no_path"], 0);
  const Outcome text = run_cli({"movingai", map.string(), scen.string()});
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("160 of 160 instances match"), std::string::npos) << text.out;
}

TEST(Movingai, SmallBundledSet) {
  // 4 instances with hand-computed optima, one deliberately wrong (line 5).
  const Outcome o = run_cli(
      {"movingai", (kData / "small.map").string(), (kData / "small.map.scen").string(), "--json"});
  ASSERT_EQ(o.code, 2) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["status"], "mismatch");
  EXPECT_EQ(j["instances"], 4);
  EXPECT_EQ(j["matched"], 3);
  ASSERT_EQ(j["mismatches"].size(), 1U);
  EXPECT_EQ(j["mismatches"][0]["line"], 5);
  EXPECT_NEAR(j["mismatches"][0]["found"].get<double>(), 5.0, 1e-9);  // listed 5.5
}

struct BrokenCase {
  const char* name;
  std::string map;
  std::string scen;
  const char* message;  // expected in stderr
};

TEST(Movingai, MalformedInputExit3) {
  const std::string good_map = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";
  const std::string good_scen = "version 1\n0\tbroken.map\t4\t3\t0\t0\t3\t2\t3.82842712\n";
  const std::vector<BrokenCase> cases = {
      {"no type line", "height 3\nwidth 4\nmap\n....\n....\n....\n", good_scen,
       "line 1: expected 'type octile'"},
      {"bad height", "type octile\nheight x\nwidth 4\nmap\n....\n", good_scen,
       "line 2: 'x' is not a positive integer"},
      {"no map line", "type octile\nheight 3\nwidth 4\nmop\n....\n....\n....\n", good_scen,
       "line 4: expected 'map'"},
      {"short row", "type octile\nheight 3\nwidth 4\nmap\n....\n...\n....\n", good_scen,
       "line 6: row has 3 characters, expected 4"},
      {"missing rows", "type octile\nheight 3\nwidth 4\nmap\n....\n", good_scen,
       "missing map row 1 of 3"},
      {"bad terrain", "type octile\nheight 3\nwidth 4\nmap\n....\n.x..\n....\n", good_scen,
       "unknown terrain 'x'"},
      {"other map", good_map, "version 1\n0\tmaps/dao/arena.map\t4\t3\t0\t0\t3\t2\t3.8\n",
       "names the map 'maps/dao/arena.map', not broken.map"},
      {"size mismatch", good_map, "version 1\n0\tbroken.map\t5\t3\t0\t0\t3\t2\t3.8\n",
       "size 5 x 3 but broken.map is 4 x 3"},
      {"no version", good_map, "0\tbroken.map\t4\t3\t0\t0\t3\t2\t3.8\n",
       "line 1: expected 'version 1'"},
      {"few fields", good_map, "version 1\n0\tbroken.map\t4\t3\t0\t0\t3\t2\n", "expected 9 fields"},
      {"goal on obstacle", good_map, "version 1\n0\tbroken.map\t4\t3\t0\t0\t1\t1\t1\n",
       "goal is on an obstacle"},
      {"start outside", good_map, "version 1\n0\tbroken.map\t4\t3\t9\t0\t1\t0\t1\n",
       "start is outside the map"},
      {"bad optimum", good_map, "version 1\n0\tbroken.map\t4\t3\t0\t0\t3\t2\tabc\n",
       "optimal length 'abc'"},
  };
  for (const BrokenCase& c : cases) {
    const fs::path dir = scratch(std::string("mai_") + std::to_string(&c - cases.data()));
    write_text(dir / "broken.map", c.map);
    write_text(dir / "broken.map.scen", c.scen);
    const Outcome o =
        run_cli({"movingai", (dir / "broken.map").string(), (dir / "broken.map.scen").string()});
    EXPECT_EQ(o.code, 3) << c.name << ": " << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << c.name << ": " << o.err;
    const Outcome j = run_cli(
        {"movingai", (dir / "broken.map").string(), (dir / "broken.map.scen").string(), "--json"});
    EXPECT_EQ(j.code, 3) << c.name;
    EXPECT_NE(j.out.find("\"invalid_input\""), std::string::npos) << c.name << ": " << j.out;
  }
  EXPECT_EQ(run_cli({"movingai", "only-one"}).code, 1);
  EXPECT_EQ(run_cli({"movingai", "/nonexistent.map", "/nonexistent.scen"}).code, 3);
}

// ---------------------------------------------------------------- export

// Whitespace tokens of a legacy VTK file, with a cursor.
struct Tokens {
  std::vector<std::string> t;
  std::size_t i = 0;
  explicit Tokens(const std::string& text) {
    std::istringstream s(text);
    for (std::string w; s >> w;) t.push_back(w);
  }
  const std::string& next() { return t.at(i++); }
  double number() { return std::stod(next()); }
  void expect(const std::string& w) { ASSERT_EQ(next(), w); }
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

// Reads CELL_DATA arrays: name -> values (vectors flattened).
std::map<std::string, std::vector<double>> cell_arrays(Tokens& tk, std::size_t n) {
  std::map<std::string, std::vector<double>> out;
  while (tk.i < tk.t.size()) {
    const std::string kind = tk.next();
    const std::string name = tk.next();
    (void)tk.next();  // type
    std::size_t count = n;
    if (kind == "SCALARS") {
      EXPECT_EQ(tk.next(), "1");
      EXPECT_EQ(tk.next(), "LOOKUP_TABLE");
      EXPECT_EQ(tk.next(), "default");
    } else {
      EXPECT_EQ(kind, "VECTORS");
      count = 3 * n;
    }
    std::vector<double>& v = out[name];
    for (std::size_t k = 0; k < count; ++k) v.push_back(tk.number());
  }
  return out;
}

TEST(Export, Vtk2dGridAndPaths) {
  // 6 x 4, one obstacle at [2, 1], a box appearing after 1 move at [4, 3].
  const fs::path sc = scratch("vtk2d.yaml");
  write_text(sc,
             "grid: {size: [6, 4]}\nstart: [0, 0]\ngoal: [5, 0]\n"
             "obstacles: [{cell: [2, 1]}]\n"
             "cost: {obstacle: {c: 0.5, r_max: 1.5}}\n"
             "current: {uniform: [0.25, -0.5]}\n"
             "events: [{after_moves: 1, add: [{cell: [4, 3]}]}]\n");
  const fs::path out = scratch("vtk2d.vtk");
  const Outcome o = run_cli({"export", sc.string(), "--vtk", out.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string text = read_text(out);
  const std::vector<std::string> lines = lines_of(text);
  ASSERT_GE(lines.size(), 8U);
  EXPECT_EQ(lines[0], "# vtk DataFile Version 3.0");
  EXPECT_EQ(lines[2], "ASCII");
  EXPECT_EQ(lines[3], "DATASET STRUCTURED_POINTS");
  EXPECT_EQ(lines[4], "DIMENSIONS 7 5 1");
  EXPECT_EQ(lines[5], "ORIGIN -0.5 -0.5 0");
  EXPECT_EQ(lines[6], "SPACING 1 1 1");
  EXPECT_EQ(lines[7], "CELL_DATA 24");
  Tokens tk(text);
  while (tk.next() != "CELL_DATA") {
  }
  ASSERT_EQ(tk.next(), "24");
  const auto a = cell_arrays(tk, 24);
  ASSERT_EQ(a.size(), 5U);
  const auto at = [](int x, int y) { return static_cast<std::size_t>(x + 6 * y); };
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 6; ++x) {
      const std::size_t i = at(x, y);
      const double d = std::sqrt(double((x - 2) * (x - 2) + (y - 1) * (y - 1)));
      EXPECT_EQ(a.at("occupancy")[i], x == 2 && y == 1 ? 1.0 : 0.0) << x << "," << y;
      EXPECT_EQ(a.at("event")[i], x == 4 && y == 3 ? 1.0 : 0.0) << x << "," << y;
      EXPECT_NEAR(a.at("distance")[i], d, 1e-5) << x << "," << y;
      EXPECT_EQ(a.at("danger")[i], d <= 1.5 ? 1.0 : 0.0) << x << "," << y;
      EXPECT_DOUBLE_EQ(a.at("current")[3 * i], 0.25);
      EXPECT_DOUBLE_EQ(a.at("current")[3 * i + 1], -0.5);
      EXPECT_DOUBLE_EQ(a.at("current")[3 * i + 2], 0.0);
    }
  }

  // the paths file against `plan --json`
  const Outcome plan = run_cli({"plan", sc.string(), "--json"});
  ASSERT_EQ(plan.code, 0);
  const json run = json::parse(plan.out);
  std::vector<json> paths = {run["initial"]["path"]};
  for (const json& rp : run["replans"]) paths.push_back(rp["path"]);
  paths.push_back(run["executed"]["path"]);
  std::size_t points = 0;
  for (const json& p : paths) points += p.size();
  const std::string ptext = read_text(scratch("vtk2d_paths.vtk"));
  Tokens pt(ptext);
  EXPECT_EQ(lines_of(ptext)[0], "# vtk DataFile Version 3.0");
  while (pt.next() != "DATASET") {
  }
  pt.expect("POLYDATA");
  pt.expect("POINTS");
  ASSERT_EQ(pt.number(), double(points));
  pt.expect("float");
  std::vector<std::vector<double>> xyz;
  for (std::size_t k = 0; k < points; ++k) xyz.push_back({pt.number(), pt.number(), pt.number()});
  pt.expect("LINES");
  ASSERT_EQ(pt.number(), double(paths.size()));
  ASSERT_EQ(pt.number(), double(points + paths.size()));
  std::size_t next = 0;
  for (const json& p : paths) {
    ASSERT_EQ(pt.number(), double(p.size()));
    for (const json& c : p) {
      const auto id = static_cast<std::size_t>(pt.number());
      ASSERT_EQ(id, next++);
      EXPECT_EQ(xyz[id][0], c[0].get<double>());
      EXPECT_EQ(xyz[id][1], c[1].get<double>());
      EXPECT_EQ(xyz[id][2], 0.0);
    }
  }
  pt.expect("CELL_DATA");
  ASSERT_EQ(pt.number(), double(paths.size()));
  pt.expect("SCALARS");
  pt.expect("kind");
  pt.expect("int");
  pt.expect("1");
  pt.expect("LOOKUP_TABLE");
  pt.expect("default");
  EXPECT_EQ(pt.number(), 0.0);
  for (std::size_t k = 1; k + 1 < paths.size(); ++k) EXPECT_EQ(pt.number(), 1.0);
  EXPECT_EQ(pt.number(), 2.0);
  EXPECT_EQ(pt.i, pt.t.size());
}

TEST(Export, Vtk3dHeaderCountsAndCap) {
  // 20 x 3 x 2 with one obstacle at the x = 0 end: distances reach the cap.
  const fs::path sc = scratch("vtk3d.yaml");
  write_text(sc,
             "grid: {size: [20, 3, 2]}\nstart: [5, 1, 0]\ngoal: [19, 1, 1]\n"
             "obstacles: [{cell: [0, 0, 0]}]\n"
             "current: {vortex: {centre: [10, 1], radius: 3, peak: 0.4}}\n");
  const fs::path out = scratch("vtk3d.vtk");
  const Outcome o = run_cli({"export", sc.string(), "--vtk", out.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string text = read_text(out);
  const std::vector<std::string> lines = lines_of(text);
  EXPECT_EQ(lines[4], "DIMENSIONS 21 4 3");
  EXPECT_EQ(lines[5], "ORIGIN -0.5 -0.5 -0.5");
  EXPECT_EQ(lines[7], "CELL_DATA 120");
  Tokens tk(text);
  while (tk.next() != "CELL_DATA") {
  }
  ASSERT_EQ(tk.next(), "120");
  const auto a = cell_arrays(tk, 120);
  const auto at = [](int x, int y, int z) {
    return static_cast<std::size_t>(x + 20 * (y + 3 * z));
  };
  EXPECT_EQ(a.at("occupancy")[at(0, 0, 0)], 1.0);
  EXPECT_NEAR(a.at("distance")[at(3, 2, 1)], std::sqrt(14.0), 1e-5);
  EXPECT_EQ(a.at("distance")[at(19, 2, 1)], 15.0);  // beyond the cap
  EXPECT_EQ(a.at("danger")[at(1, 0, 0)], 0.0);      // r_max = 0: no band
  // vortex: counter-clockwise, at [13, 1] (r = 3 = radius) the flow is +y at 0.4
  EXPECT_NEAR(a.at("current")[3 * at(13, 1, 1)], 0.0, 1e-6);
  EXPECT_NEAR(a.at("current")[3 * at(13, 1, 1) + 1], 0.4, 1e-6);
  EXPECT_TRUE(fs::exists(scratch("vtk3d_paths.vtk")));
}

TEST(Export, Errors) {
  EXPECT_EQ(run_cli({"export", "x.yaml"}).code, 1);  // no output named
  const Outcome bad = run_cli({"export", "/nonexistent.yaml", "--vtk", scratch("n.vtk").string()});
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("/nonexistent.yaml: (file): cannot open"), std::string::npos);
  const fs::path sc = fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios" / "example_2d.yaml";
  EXPECT_EQ(run_cli({"export", sc.string(), "--vtk", "/nonexistent-dir/x.vtk"}).code, 3);
}

// ---------------------------------------------------------------- plot

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t k = 0; k < 4; ++k) v = (v << 8U) | static_cast<unsigned char>(s[at + k]);
  return v;
}

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0 ||
         std::system("python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

TEST(Plot, Png2dSize) {
  if (!have_matplotlib()) GTEST_SKIP() << "SKIPPED: python3-matplotlib not installed";
  const fs::path sc = fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios" / "example_2d.yaml";
  const fs::path out = scratch("ex.png");
  const Outcome o = run_cli({"plot", sc.string(), "-o", out.string(), "--size", "640x480"});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string png = read_text(out);
  ASSERT_GT(png.size(), 33U);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 640U);
  EXPECT_EQ(be32(png, 20), 480U);
}

TEST(Plot, Png3dAndSvgSize) {
  if (!have_matplotlib()) GTEST_SKIP() << "SKIPPED: python3-matplotlib not installed";
  const fs::path sc =
      fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios" / "paper_3d_current.yaml";
  const fs::path png = scratch("p3.png");
  ASSERT_EQ(run_cli({"plot", sc.string(), "-o", png.string(), "--size", "500x400"}).code, 0);
  const std::string p = read_text(png);
  ASSERT_GT(p.size(), 33U);
  EXPECT_EQ(p.substr(1, 3), "PNG");
  EXPECT_EQ(be32(p, 16), 500U);
  EXPECT_EQ(be32(p, 20), 400U);

  const fs::path svg = scratch("vx.svg");
  const fs::path vx = fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios" / "vortex_2d.yaml";
  const Outcome o =
      run_cli({"plot", vx.string(), "-o", svg.string(), "--size", "800x600", "--dpi", "100"});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string s = read_text(svg);
  const std::size_t root = s.find("<svg ");
  ASSERT_NE(root, std::string::npos);
  const std::string tag = s.substr(root, s.find('>', root) - root);
  // 8 x 6 inches at 72 pt per inch
  EXPECT_NE(tag.find("width=\"576pt\""), std::string::npos) << tag;
  EXPECT_NE(tag.find("height=\"432pt\""), std::string::npos) << tag;
  EXPECT_NE(s.find("</svg>"), std::string::npos);
}

std::uint16_t le16(const std::string& s, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(s[at]) |
                                    (static_cast<unsigned char>(s[at + 1]) << 8U));
}

// Image descriptors in a GIF (its block structure walked, not searched for
// a byte); -1 when the file is not a well-formed GIF.
int gif_frames(const std::string& g) {
  if (g.size() < 13 || (g.substr(0, 6) != "GIF89a" && g.substr(0, 6) != "GIF87a")) return -1;
  std::size_t at = 13;
  const auto flags = static_cast<unsigned char>(g[10]);
  if ((flags & 0x80U) != 0U) at += 3U * (1U << ((flags & 7U) + 1U));
  auto skip_sub_blocks = [&]() {
    while (at < g.size()) {
      const auto len = static_cast<unsigned char>(g[at++]);
      if (len == 0) return true;
      at += len;
    }
    return false;
  };
  int frames = 0;
  while (at < g.size()) {
    const auto tag = static_cast<unsigned char>(g[at++]);
    if (tag == 0x3B) return frames;  // trailer
    if (tag == 0x21) {               // extension: label, sub-blocks
      ++at;
      if (!skip_sub_blocks()) return -1;
    } else if (tag == 0x2C) {  // image: descriptor, local table, LZW size, data
      if (at + 9 > g.size()) return -1;
      const auto f = static_cast<unsigned char>(g[at + 8]);
      at += 9;
      if ((f & 0x80U) != 0U) at += 3U * (1U << ((f & 7U) + 1U));
      ++at;
      if (!skip_sub_blocks()) return -1;
      ++frames;
    } else {
      return -1;
    }
  }
  return -1;
}

// `plot --animate` / `--frames` on a small sensor mission: a GIF of the
// requested size with one frame per --every moves plus the last, and the
// same number of PNG frames.
TEST(Plot, AnimateMissionGifAndFrames) {
  if (!have_matplotlib()) GTEST_SKIP() << "SKIPPED: python3-matplotlib not installed";
  if (std::system("/usr/bin/python3 -c 'import PIL' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "SKIPPED: python3-pil not installed";
  const fs::path sc = scratch("mission.yaml");
  write_text(sc,
             "grid: {size: [14, 10]}\nstart: [0, 0]\ngoal: [13, 9]\n"
             "sensor: {range: 3, prior: none}\n"
             "obstacles:\n  - box: [[4, 0], [5, 7]]\n  - box: [[9, 3], [10, 9]]\n");
  const Outcome plan = run_cli({"plan", sc.string(), "--json"});
  ASSERT_EQ(plan.code, 0) << plan.err;
  const json j = json::parse(plan.out);
  const auto moves = static_cast<int>(j["executed"]["path"].size()) - 1;
  ASSERT_GT(moves, 12);
  ASSERT_FALSE(j["replans"].empty());  // the walls are discovered on the way
  const int every = 5;
  const int expected = moves / every + 1 + (moves % every != 0 ? 1 : 0);

  const fs::path gif = scratch("mission.gif");
  const fs::path dir = scratch("mission_frames");
  const Outcome o =
      run_cli({"plot", sc.string(), "--animate", gif.string(), "--frames", dir.string(), "--every",
               std::to_string(every), "--size", "320x240", "--dpi", "80"});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string g = read_text(gif);
  EXPECT_EQ(le16(g, 6), 320U);
  EXPECT_EQ(le16(g, 8), 240U);
  EXPECT_EQ(gif_frames(g), expected);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string p = read_text(e.path());
    ASSERT_GT(p.size(), 24U);
    EXPECT_EQ(p.substr(1, 3), "PNG");
    EXPECT_EQ(be32(p, 16), 320U);
    EXPECT_EQ(be32(p, 20), 240U);
    ++pngs;
  }
  EXPECT_EQ(pngs, expected);
  EXPECT_FALSE(fs::exists(scratch(".mission.gif.part.gif")));
}

TEST(Plot, Errors) {
  const fs::path sc = fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios" / "example_2d.yaml";
  EXPECT_EQ(run_cli({"plot", sc.string()}).code, 1);                        // no -o
  EXPECT_EQ(run_cli({"plot", sc.string(), "--animate", "x.png"}).code, 1);  // not a GIF
  EXPECT_EQ(run_cli({"plot", sc.string(), "--frames", "d", "--every", "-1"}).code, 1);
  EXPECT_EQ(run_cli({"plot", sc.string(), "--frames", "d", "--fps", "0"}).code, 1);
  EXPECT_EQ(run_cli({"plot", sc.string(), "--frames", sc.string()}).code, 3);  // a file
  EXPECT_EQ(run_cli({"plot", sc.string(), "-o", "x.gif"}).code, 1);            // format
  EXPECT_EQ(run_cli({"plot", sc.string(), "-o", "x.png", "--size", "9"}).code, 1);
  EXPECT_EQ(run_cli({"plot", "/nonexistent.yaml", "-o", scratch("n.png").string()}).code, 3);
}

}  // namespace
}  // namespace movingai_export_plot_test
}  // namespace auvplan::cli::test
