// Golden test of `auvplan plan X --json` on every bundled scenario
// (tools/scenarios/*.yaml|*.yml|*.json, not subfolders): the output must
// match tests/tools/golden/<stem>.json ("micros" ignored, numbers to 1e-9
// relative), and the run must make sense on its own: every path is
// contiguous, avoids the obstacles of the map at the time it was planned or
// moved along, and ends at the goal. Regenerate the golden files with
//   AUVPLAN_UPDATE_GOLDEN=1 ctest --test-dir BUILD -R tools_cli_golden
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <tuple>
#include <vector>
#include <nlohmann/json.hpp>

#include "../core/segment_reference.h"
#include "cli_runner.h"
#include "scenario.h"

namespace auvplan::cli::test {
namespace golden_test {  // this file's helpers: one unit with the folder's other tests in unity
                         // builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

const fs::path kScenarios = fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios";
const fs::path kGolden = fs::path(AUVPLAN_SOURCE_DIR) / "tests" / "tools" / "golden";

std::vector<fs::path> bundled_scenarios() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml" || ext == ".json")) {
      out.push_back(e.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Recursive comparison; `where` names the place of the first difference.
void compare(const json& want, const json& got, const std::string& where,
             std::vector<std::string>& diffs) {
  if (diffs.size() > 10) return;
  if (want.is_number() && got.is_number()) {
    const double a = want.get<double>();
    const double b = got.get<double>();
    const double tol = 1e-9 * std::max(std::fabs(a), std::fabs(b)) + 1e-12;
    if (!(std::fabs(a - b) <= tol)) {
      diffs.push_back(where + ": expected " + want.dump() + ", got " + got.dump());
    }
    return;
  }
  if (want.type() != got.type()) {
    diffs.push_back(where + ": expected " + want.dump() + ", got " + got.dump());
    return;
  }
  if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      if (it.key() == "micros") continue;
      if (!got.contains(it.key())) {
        diffs.push_back(where + "." + it.key() + ": missing");
      } else {
        compare(it.value(), got[it.key()], where + "." + it.key(), diffs);
      }
    }
    for (auto it = got.begin(); it != got.end(); ++it) {
      if (!want.contains(it.key())) diffs.push_back(where + "." + it.key() + ": unexpected");
    }
  } else if (want.is_array()) {
    if (want.size() != got.size()) {
      diffs.push_back(where + ": expected " + std::to_string(want.size()) + " entries, got " +
                      std::to_string(got.size()));
      return;
    }
    for (std::size_t i = 0; i < want.size(); ++i) {
      compare(want[i], got[i], where + "[" + std::to_string(i) + "]", diffs);
    }
  } else if (want != got) {
    diffs.push_back(where + ": expected " + want.dump() + ", got " + got.dump());
  }
}

using Key = std::tuple<int, int, int>;

// The map as the scenario says it is after `moves` moves: static obstacles,
// then every event with after_moves <= moves, in file order.
class MapAt {
 public:
  MapAt(const Scenario& s, std::int64_t moves) : s_(s) {
    for (const Box& b : s.obstacles) paint(b, true);
    std::vector<const Event*> due;
    for (const Event& e : s.events) {
      if (e.after_moves <= moves) due.push_back(&e);
    }
    std::stable_sort(due.begin(), due.end(), [](const Event* a, const Event* b) {
      return a->after_moves < b->after_moves;
    });
    for (const Event* e : due) {
      for (const Box& b : e->add) paint(b, true);
      for (const Box& b : e->clear) paint(b, false);
    }
  }
  bool blocked(const Cell& c) const { return blocked_.count(Key{c.x, c.y, c.z}) != 0; }
  bool inside(const Cell& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < s_.dims.width && c.y < s_.dims.height &&
           c.z < s_.dims.depth;
  }
  // A legal move: neighbours, destination free and, without corner cutting,
  // every cell of the unit box the move spans.
  std::string check_move(const Cell& a, const Cell& b) const {
    const int dx = b.x - a.x;
    const int dy = b.y - a.y;
    const int dz = b.z - a.z;
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || std::abs(dz) > 1 ||
        (dx == 0 && dy == 0 && dz == 0)) {
      return "not neighbours";
    }
    if (!inside(b)) return "leaves the grid";
    if (blocked(b)) return "enters an obstacle";
    if (!s_.corner_cutting) {
      for (int mx = 0; mx <= std::abs(dx); ++mx) {
        for (int my = 0; my <= std::abs(dy); ++my) {
          for (int mz = 0; mz <= std::abs(dz); ++mz) {
            if (blocked(Cell{a.x + mx * dx, a.y + my * dy, a.z + mz * dz})) return "cuts a corner";
          }
        }
      }
    }
    return "";
  }

  // A waypoint segment (docs/scenarios.md, "Waypoints"): every cell it crosses is free
  // and, past its first cell, farther than r_min from every obstacle; the
  // cells it only touches are free unless corners may be cut. Brute force
  // over the segment's bounding box (tests/core/segment_reference.h).
  std::string check_segment(const Cell& a, const Cell& b) const {
    for (int z = std::min(a.z, b.z); z <= std::max(a.z, b.z); ++z) {
      for (int y = std::min(a.y, b.y); y <= std::max(a.y, b.y); ++y) {
        for (int x = std::min(a.x, b.x); x <= std::max(a.x, b.x); ++x) {
          const Cell c{x, y, z};
          const auvplan_test::Contact k = auvplan_test::contact(a, b, c);
          if (k == auvplan_test::Contact::kCross) {
            if (blocked(c)) return "crosses an obstacle at " + format_cell(c, s_.dim);
            if (!(c == a) && within_r_min(c)) return "crosses r_min at " + format_cell(c, s_.dim);
          } else if (k == auvplan_test::Contact::kTouch && !s_.corner_cutting && blocked(c)) {
            return "touches an obstacle's corner at " + format_cell(c, s_.dim);
          }
        }
      }
    }
    return "";
  }

 private:
  bool within_r_min(const Cell& c) const {
    const double r = s_.params.r_min;
    for (const Key& k : blocked_) {
      const double dx = std::get<0>(k) - c.x;
      const double dy = std::get<1>(k) - c.y;
      const double dz = std::get<2>(k) - c.z;
      if (dx * dx + dy * dy + dz * dz <= r * r) return true;
    }
    return false;
  }

  void paint(const Box& b, bool on) {
    for (int z = b.lo.z; z <= b.hi.z; ++z) {
      for (int y = b.lo.y; y <= b.hi.y; ++y) {
        for (int x = b.lo.x; x <= b.hi.x; ++x) {
          if (on) {
            blocked_.insert(Key{x, y, z});
          } else {
            blocked_.erase(Key{x, y, z});
          }
        }
      }
    }
  }
  const Scenario& s_;
  std::set<Key> blocked_;
};

Cell cell_of(const json& j) {
  Cell c;
  c.x = j.at(0).get<int>();
  c.y = j.at(1).get<int>();
  c.z = j.size() > 2 ? j.at(2).get<int>() : 0;
  return c;
}

std::vector<Cell> path_of(const json& j) {
  std::vector<Cell> out;
  for (const json& c : j) out.push_back(cell_of(c));
  return out;
}

// A plan made on the map after `moves` moves, from `from` to the goal.
void check_plan(const Scenario& s, const json& plan, std::int64_t moves, const Cell& from,
                const std::string& what) {
  const std::vector<Cell> p = path_of(plan.at("path"));
  ASSERT_FALSE(p.empty()) << what;
  EXPECT_EQ(p.front(), from) << what << " starts elsewhere";
  EXPECT_EQ(p.back(), s.goal) << what << " does not end at the goal";
  const MapAt map(s, moves);
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const std::string bad = map.check_move(p[i], p[i + 1]);
    EXPECT_EQ(bad, "") << what << " move " << i << " " << format_cell(p[i], s.dim) << " -> "
                       << format_cell(p[i + 1], s.dim);
  }
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const int axes = (p[i].x != p[i + 1].x) + (p[i].y != p[i + 1].y) + (p[i].z != p[i + 1].z);
    length += std::sqrt(static_cast<double>(axes));
  }
  EXPECT_NEAR(plan.at("metrics").at("L").get<double>(), length, 1e-9) << what;
  // waypoints: a subsequence of the path from its first to its last cell,
  // every segment flyable on the same map, the cost bound kept
  const std::vector<Cell> w = path_of(plan.at("waypoints"));
  ASSERT_GE(w.size(), 1U) << what;
  EXPECT_EQ(w.front(), p.front()) << what;
  EXPECT_EQ(w.back(), p.back()) << what;
  std::size_t at = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    while (at < p.size() && !(p[at] == w[i])) ++at;
    ASSERT_LT(at, p.size()) << what << " waypoint " << i << " is not on the path in order";
    if (i > 0) {
      EXPECT_EQ(map.check_segment(w[i - 1], w[i]), "") << what << " waypoint segment " << i;
    }
  }
  if (w.size() > 1) {
    EXPECT_LE(plan.at("waypoint_cost_increase").get<double>(), s.waypoints.max_cost_increase + 1e-9)
        << what;
    EXPECT_LE(plan.at("waypoint_metrics").at("L").get<double>(), length + 1e-9) << what;
  }
}

void check_invariants(const Scenario& s, const json& out) {
  ASSERT_EQ(out.at("status"), "ok");
  check_plan(s, out.at("initial"), 0, s.start, "initial");
  const std::vector<Cell> exec = path_of(out.at("executed").at("path"));
  ASSERT_FALSE(exec.empty());
  EXPECT_EQ(exec.front(), s.start);
  EXPECT_EQ(exec.back(), s.goal);
  // Move i (0-based) is made with the map after i moves.
  for (std::size_t i = 0; i + 1 < exec.size(); ++i) {
    const MapAt map(s, static_cast<std::int64_t>(i));
    EXPECT_EQ(map.check_move(exec[i], exec[i + 1]), "")
        << "executed move " << i << " " << format_cell(exec[i], s.dim) << " -> "
        << format_cell(exec[i + 1], s.dim);
  }
  std::int64_t last = 0;
  std::set<std::int64_t> due;
  for (const Event& e : s.events) {
    if (e.after_moves > 0 && e.after_moves < static_cast<std::int64_t>(exec.size()) - 1) {
      due.insert(e.after_moves);
    }
  }
  EXPECT_EQ(out.at("replans").size(), due.size()) << "one replan per distinct event count";
  for (const json& r : out.at("replans")) {
    const std::int64_t m = r.at("after_moves").get<std::int64_t>();
    EXPECT_GT(m, last) << "replans in move order";
    last = m;
    EXPECT_EQ(due.count(m), 1U) << "replan without an event at " << m;
    ASSERT_LT(static_cast<std::size_t>(m), exec.size());
    EXPECT_EQ(cell_of(r.at("at")), exec[static_cast<std::size_t>(m)]);
    check_plan(s, r, m, exec[static_cast<std::size_t>(m)], "replan after " + std::to_string(m));
    // the vehicle followed this plan until the next replan
    const std::vector<Cell> p = path_of(r.at("path"));
    for (std::size_t k = 0;
         k < p.size() && m + static_cast<std::int64_t>(k) < static_cast<std::int64_t>(exec.size());
         ++k) {
      const std::int64_t at = m + static_cast<std::int64_t>(k);
      bool superseded = false;
      for (const std::int64_t d : due) superseded = superseded || (d > m && d < at);
      if (superseded) break;
      EXPECT_EQ(exec[static_cast<std::size_t>(at)], p[k]) << "executed path leaves replan " << m;
    }
  }
  if (out.at("replans").empty()) {
    std::vector<std::string> diffs;
    compare(out.at("initial").at("path"), out.at("executed").at("path"), "initial vs executed",
            diffs);
    compare(out.at("initial").at("metrics"), out.at("executed").at("metrics"),
            "initial vs executed", diffs);
    EXPECT_TRUE(diffs.empty()) << diffs.front();
  }
}

TEST(CliGolden, BundledScenariosMatchAndMakeSense) {
  const bool update = std::getenv("AUVPLAN_UPDATE_GOLDEN") != nullptr;
  const std::vector<fs::path> files = bundled_scenarios();
  ASSERT_GE(files.size(), 4U);
  std::set<std::string> stems;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.filename().string());
    ASSERT_TRUE(stems.insert(f.stem().string()).second) << "two scenarios share a stem";
    const Outcome o = run_cli({"plan", f.string(), "--json"});
    ASSERT_EQ(o.code, 0) << o.err;
    const json got = json::parse(o.out);
    const Scenario s = load_scenario(f.string());
    check_invariants(s, got);

    const fs::path golden = kGolden / (f.stem().string() + ".json");
    if (update) {
      json stable = got;
      for (json& r : stable["replans"]) r["micros"] = 0;
      // one cell per line keeps the diffs of a regenerated file readable
      static const std::regex kCell3(R"(\[\s*(-?\d+),\s*(-?\d+),\s*(-?\d+)\s*\])");
      static const std::regex kCell2(R"(\[\s*(-?\d+),\s*(-?\d+)\s*\])");
      std::string text = std::regex_replace(stable.dump(1), kCell3, "[$1, $2, $3]");
      write_text(golden, std::regex_replace(text, kCell2, "[$1, $2]") + "\n");
      continue;
    }
    ASSERT_TRUE(fs::exists(golden))
        << golden << " missing; regenerate with AUVPLAN_UPDATE_GOLDEN=1";
    const json want = json::parse(read_text(golden));
    std::vector<std::string> diffs;
    compare(want, got, "$", diffs);
    for (const std::string& d : diffs) ADD_FAILURE() << d;
  }
}

// The README's main job must keep its shape: 3D, a replan, a current.
TEST(CliGolden, MainJobScenarioReplans) {
  const Outcome o = run_cli({"plan", (kScenarios / "paper_3d_current.yaml").string(), "--json"});
  ASSERT_EQ(o.code, 0) << o.err;
  const json got = json::parse(o.out);
  ASSERT_FALSE(got["replans"].empty());
  EXPECT_EQ(got["initial"]["path"][0].size(), 3U);
  EXPECT_GT(got["initial"]["metrics"]["delta_sum"].get<double>(), 0.0);
}

}  // namespace
}  // namespace golden_test
}  // namespace auvplan::cli::test
