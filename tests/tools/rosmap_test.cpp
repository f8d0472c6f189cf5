// `obstacles: [{rosmap: map.yaml}]`: the ROS map_server format (YAML + PGM)
// loaded by the scenario loader, checked pixel by pixel against the
// map_server rule written out here (p = (maxval - v) / maxval, or v / maxval
// with negate; p > occupied_thresh occupied, p < free_thresh free, else
// unknown), on random images in P5 and P2, 8 and 16 bits.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "scenario.h"

namespace auvplan::cli::test {
namespace rosmap_test {  // this file's helpers apart in unity builds
namespace {

namespace fs = std::filesystem;

struct Image {
  int w = 0, h = 0, maxval = 255;
  std::vector<int> v;  // row 0 = top
};

std::string pgm(const Image& im, bool binary) {
  std::string t = std::string(binary ? "P5" : "P2") + "\n# made by rosmap_test\n" +
                  std::to_string(im.w) + " " + std::to_string(im.h) + "\n" +
                  std::to_string(im.maxval) + "\n";
  for (std::size_t k = 0; k < im.v.size(); ++k) {
    if (binary) {
      if (im.maxval > 255) t += static_cast<char>(im.v[k] >> 8);
      t += static_cast<char>(im.v[k] & 0xff);
    } else {
      t += std::to_string(im.v[k]) + ((k + 1) % static_cast<std::size_t>(im.w) == 0 ? "\n" : " ");
    }
  }
  return t;
}

// map_server's trinary rule for cell (x, y), y up (image row h - 1 - y).
bool expected_blocked(const Image& im, int x, int y, double occ, double fr, bool negate,
                      bool unknown_blocked) {
  const int v = im.v[static_cast<std::size_t>((im.h - 1 - y) * im.w + x)];
  const double p =
      negate ? static_cast<double>(v) / im.maxval : static_cast<double>(im.maxval - v) / im.maxval;
  if (p > occ) return true;
  if (p < fr) return false;
  return unknown_blocked;
}

TEST(RosMap, RandomImagesMatchTheMapServerRule) {
  std::mt19937 rng(42);
  const fs::path dir = scratch_dir() / "rosmap";
  fs::create_directories(dir);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    Image im;
    im.w = 5 + static_cast<int>(rng() % 30);
    im.h = 5 + static_cast<int>(rng() % 20);
    im.maxval = trial % 4 == 3 ? 1000 : 255;
    const bool negate = trial % 2 == 1;
    const bool binary = trial % 3 != 0;
    const bool unknown_blocked = trial % 5 != 2;
    const double occ = 0.65;
    const double fr = 0.196;
    im.v.resize(static_cast<std::size_t>(im.w * im.h));
    for (int& v : im.v) v = static_cast<int>(rng() % static_cast<unsigned>(im.maxval + 1));
    // start (0, 0) and goal (w-1, h-1) free: p = 0
    const int free_value = negate ? 0 : im.maxval;
    im.v[static_cast<std::size_t>((im.h - 1) * im.w)] = free_value;
    im.v[static_cast<std::size_t>(im.w - 1)] = free_value;
    const std::string name = "m" + std::to_string(trial);
    write_text(dir / (name + ".pgm"), pgm(im, binary));
    write_text(dir / (name + ".yaml"), "image: " + name +
                                           ".pgm\nresolution: 0.5\norigin: [-3.0, 2.5, 0.0]\n"
                                           "occupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: " +
                                           std::string(negate ? "1" : "0") + "\nmode: trinary\n");
    const std::string text =
        "grid: {size: [" + std::to_string(im.w) + ", " + std::to_string(im.h) +
        "]}\nstart: [0, 0]\ngoal: [" + std::to_string(im.w - 1) + ", " + std::to_string(im.h - 1) +
        "]\nobstacles:\n  - rosmap: " +
        (unknown_blocked ? name + ".yaml" : "{file: " + name + ".yaml, unknown: free}") + "\n";
    const Scenario s = load_scenario_text(text, (dir / "s.yaml").string());
    std::vector<int> painted(static_cast<std::size_t>(im.w * im.h), 0);
    for (const Box& b : s.obstacles) {
      EXPECT_EQ(b.field, "obstacles[0].rosmap");
      EXPECT_EQ(b.lo.y, b.hi.y);  // row runs
      for (int x = b.lo.x; x <= b.hi.x; ++x) ++painted[static_cast<std::size_t>(b.lo.y * im.w + x)];
    }
    for (int y = 0; y < im.h; ++y) {
      for (int x = 0; x < im.w; ++x) {
        const int got = painted[static_cast<std::size_t>(y * im.w + x)];
        EXPECT_LE(got, 1);
        EXPECT_EQ(got == 1, expected_blocked(im, x, y, occ, fr, negate, unknown_blocked))
            << "trial " << trial << " cell " << x << "," << y;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

// A map and geo: the map's resolution must be the cell size; the planner
// goes around the map's wall.
TEST(RosMap, PlansAroundTheMapWithGeo) {
  const fs::path dir = scratch_dir() / "rosmap_plan";
  fs::create_directories(dir);
  Image im;
  im.w = 12;
  im.h = 8;
  im.v.assign(96, 254);
  for (int r = 0; r < 6; ++r)
    im.v[static_cast<std::size_t>(r * 12 + 6)] = 0;  // wall, open at y 0-1
  write_text(dir / "w.pgm", pgm(im, true));
  write_text(dir / "w.yaml",
             "image: w.pgm\nresolution: 2.0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
             "free_thresh: 0.196\nnegate: 0\n");
  const fs::path sc = dir / "s.yaml";
  write_text(sc,
             "grid: {size: [12, 8]}\nstart: [1, 6]\ngoal: [10, 6]\nobstacles: [{rosmap: w.yaml}]\n"
             "geo: {origin: [54.0, 10.0], cell_size: 2.0}\n");
  const Outcome o = run_cli({"plan", sc.string(), "--json"});
  ASSERT_EQ(o.code, 0) << o.err;
  const nlohmann::json r = nlohmann::json::parse(o.out);
  int crossings = 0;
  for (const nlohmann::json& c : r["executed"]["path"]) {
    if (c[0] != 6) continue;
    ++crossings;
    EXPECT_LE(c[1].get<int>(), 1) << c;  // through the gap at y 0-1
  }
  EXPECT_GE(crossings, 1);
}

}  // namespace
}  // namespace rosmap_test
}  // namespace auvplan::cli::test
