// Missions (docs/scenarios.md, "Sensor missions") through the scenario library: sensor
// discovery on random maps (2D and 3D, every cost mode, both priors, narrow
// and all-round fields of view) checked against the truth map and a plain
// breadth-first reachability reference; on_path pop-ups; the paper's
// dynamic map at the settings that used to end in no_path; the waypoint
// targets on the paper's 3D map and the Moving AI maze; the new fields'
// input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../core/segment_reference.h"
#include "../core/test_rng.h"
#include "output.h"
#include "run.h"
#include "scenario.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/waypoints.h>

#ifndef AUVPLAN_MOVINGAI_DEFAULT_DIR
#define AUVPLAN_MOVINGAI_DEFAULT_DIR ""
#endif

namespace auvplan::cli::test {
namespace missions_test {  // this file's helpers: one unit with the folder's other tests in unity
                           // builds
namespace {

namespace fs = std::filesystem;
using auvplan_test::Rng;

// A random map as a set of blocked cells (the truth), with the scenario
// text that describes it.
struct World {
  int dim = 2;
  Dims dims{};
  std::vector<std::uint8_t> blocked;  // x + W (y + H z)
  Cell start{};
  Cell goal{};
  bool corner_cutting = false;
  double r_min = 0.0;

  std::size_t at(const Cell& c) const {
    const auto w = static_cast<std::size_t>(dims.width);
    const auto h = static_cast<std::size_t>(dims.height);
    return static_cast<std::size_t>(c.x) +
           w * (static_cast<std::size_t>(c.y) + h * static_cast<std::size_t>(c.z));
  }
  bool inside(const Cell& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < dims.width && c.y < dims.height &&
           c.z < dims.depth;
  }
  bool is_blocked(const Cell& c) const { return blocked[at(c)] != 0U; }
  // d <= r_min to some obstacle (brute force)
  bool impassable(const Cell& c) const {
    if (is_blocked(c)) return true;
    const int r = static_cast<int>(std::floor(r_min));
    for (int dz = dim == 3 ? -r : 0; dz <= (dim == 3 ? r : 0); ++dz) {
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          const Cell q{c.x + dx, c.y + dy, c.z + dz};
          if (!inside(q) || !is_blocked(q)) continue;
          if (dx * dx + dy * dy + dz * dz <= r_min * r_min) return true;
        }
      }
    }
    return false;
  }
  // The grid's move rule on the truth.
  bool move_ok(const Cell& a, const Cell& b) const {
    const int dx = b.x - a.x;
    const int dy = b.y - a.y;
    const int dz = b.z - a.z;
    if (std::abs(dx) > 1 || std::abs(dy) > 1 || std::abs(dz) > 1) return false;
    if (dx == 0 && dy == 0 && dz == 0) return false;
    if (!inside(b) || is_blocked(b)) return false;
    if (corner_cutting) return true;
    for (int mx = 0; mx <= std::abs(dx); ++mx) {
      for (int my = 0; my <= std::abs(dy); ++my) {
        for (int mz = 0; mz <= std::abs(dz); ++mz) {
          if (is_blocked(Cell{a.x + mx * dx, a.y + my * dy, a.z + mz * dz})) return false;
        }
      }
    }
    return true;
  }
  // Breadth-first search on the truth: is the goal reachable through
  // passable cells (the start may be within r_min)?
  bool reachable() const {
    std::vector<std::uint8_t> seen(blocked.size(), 0);
    std::deque<Cell> q{start};
    seen[at(start)] = 1;
    while (!q.empty()) {
      const Cell c = q.front();
      q.pop_front();
      if (c == goal) return true;
      for (int dz = dim == 3 ? -1 : 0; dz <= (dim == 3 ? 1 : 0); ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell n{c.x + dx, c.y + dy, c.z + dz};
            if (!move_ok(c, n) || seen[at(n)] != 0U || impassable(n)) continue;
            seen[at(n)] = 1;
            q.push_back(n);
          }
        }
      }
    }
    return false;
  }
};

std::string cell_text(const Cell& c, int dim) {
  std::ostringstream s;
  s << '[' << c.x << ", " << c.y;
  if (dim == 3) s << ", " << c.z;
  s << ']';
  return s.str();
}

World random_world(Rng& rng, int dim) {
  World w;
  w.dim = dim;
  w.dims = Dims{rng.range(6, 24), rng.range(6, 24), dim == 3 ? rng.range(3, 8) : 1};
  w.corner_cutting = rng.chance(0.3);
  w.blocked.assign(static_cast<std::size_t>(w.dims.width) * w.dims.height * w.dims.depth, 0);
  const double density = 0.05 + rng.uniform() * 0.3;
  for (auto& b : w.blocked) b = rng.chance(density) ? 1U : 0U;
  auto pick = [&]() {
    return Cell{rng.range(0, w.dims.width - 1), rng.range(0, w.dims.height - 1),
                dim == 3 ? rng.range(0, w.dims.depth - 1) : 0};
  };
  w.start = pick();
  w.goal = pick();
  w.blocked[w.at(w.start)] = 0;
  w.blocked[w.at(w.goal)] = 0;
  return w;
}

// mode: 0 plain, 1 lattice steering, 2 greedy steering, 3 paper current,
// 4 energy current; obstacles as single cells.
std::string scenario_text(World& w, int mode, Rng& rng, const std::string& sensor) {
  std::ostringstream s;
  s << "grid: {size: [" << w.dims.width << ", " << w.dims.height;
  if (w.dim == 3) s << ", " << w.dims.depth;
  s << "], corner_cutting: " << (w.corner_cutting ? "true" : "false") << "}\n";
  s << "start: " << cell_text(w.start, w.dim) << "\ngoal: " << cell_text(w.goal, w.dim) << "\n";
  const double r_max = rng.range(0, 3);
  w.r_min = rng.chance(0.5) ? 0.0 : std::min(1.0, r_max);
  // keep start and goal valid: clear their r_min neighbourhood
  for (const Cell& e : {w.start, w.goal}) {
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell q{e.x + dx, e.y + dy, e.z + dz};
          if (w.inside(q) && dx * dx + dy * dy + dz * dz <= w.r_min * w.r_min)
            w.blocked[w.at(q)] = 0;
        }
      }
    }
  }
  s << "cost:\n  obstacle: {c: 0.5, r_min: " << w.r_min << ", r_max: " << r_max << "}\n";
  const char* current = w.dim == 3 ? "[0.3, -0.2, 0.1]" : "[0.3, -0.2]";
  switch (mode) {
    case 1: s << "  turn: {k: 1, mode: lattice}\n"; break;
    case 2: s << "  turn: {k: 0.5, mode: greedy}\n"; break;
    case 3: s << "  current: {a: 1, model: paper}\n"; break;
    case 4: s << "  current: {a: 1, model: energy}\n"; break;
    default: break;
  }
  if (mode >= 3) s << "current: {uniform: " << current << "}\n";
  s << "sensor: " << sensor << "\n";
  bool any = false;
  for (std::int32_t z = 0; z < w.dims.depth; ++z) {
    for (std::int32_t y = 0; y < w.dims.height; ++y) {
      for (std::int32_t x = 0; x < w.dims.width; ++x) {
        if (!w.is_blocked(Cell{x, y, z})) continue;
        if (!any) s << "obstacles:\n";
        any = true;
        s << "  - cell: " << cell_text(Cell{x, y, z}, w.dim) << "\n";
      }
    }
  }
  return s.str();
}

TEST(Missions, SensorNeverEntersTruthObstaclesAndArrivesWhenReachable) {
  Rng rng(7);
  int arrived = 0;
  int unreachable = 0;
  int replanned = 0;
  for (int instance = 0; instance < 160; ++instance) {
    const int dim = instance % 2 == 0 ? 2 : 3;
    const int mode = (instance / 2) % 5;
    World w = random_world(rng, dim);
    std::ostringstream sensor;
    sensor << "{range: " << rng.range(2, 6) << ", fov: " << (rng.chance(0.5) ? 360 : 120)
           << ", prior: " << (rng.chance(0.3) ? "static" : "none") << "}";
    const std::string text = scenario_text(w, mode, rng, sensor.str());
    SCOPED_TRACE("instance " + std::to_string(instance) + "\n" + text.substr(0, 400));
    const Scenario s = load_scenario_text(text, "random.yaml");
    const RunResult r = run_scenario(s);
    ASSERT_TRUE(r.mission);
    const bool reach = w.reachable();
    if (reach) {
      EXPECT_EQ(r.status, RunStatus::kOk) << r.error;
    } else {
      EXPECT_EQ(r.status, RunStatus::kNoPath) << r.error;
      ++unreachable;
    }
    // the vehicle never enters or cuts through a cell the truth blocks
    const std::vector<Cell>& e = r.executed.path;
    ASSERT_FALSE(e.empty());
    EXPECT_EQ(e.front(), w.start);
    for (std::size_t i = 0; i + 1 < e.size(); ++i) {
      ASSERT_TRUE(w.move_ok(e[i], e[i + 1]))
          << "move " << i << " " << cell_text(e[i], dim) << " -> " << cell_text(e[i + 1], dim);
    }
    if (r.status == RunStatus::kOk) {
      EXPECT_EQ(e.back(), w.goal);
      ++arrived;
    }
    // every replan learned something, and the totals add up
    std::uint64_t learned = 0;
    for (const ReplanRecord& rp : r.replans) {
      EXPECT_GT(rp.discovered, 0);
      learned += static_cast<std::uint64_t>(rp.discovered);
      ASSERT_LT(static_cast<std::size_t>(rp.after_moves), e.size());
      EXPECT_EQ(rp.at, e[static_cast<std::size_t>(rp.after_moves)]);
      if (!rp.plan.path.empty()) {
        EXPECT_EQ(rp.plan.waypoints.front(), rp.plan.path.front());
        EXPECT_EQ(rp.plan.waypoints.back(), rp.plan.path.back());
      }
    }
    EXPECT_EQ(r.totals.replans, r.replans.size());
    EXPECT_GE(r.totals.discovered, learned);
    if (!r.replans.empty()) ++replanned;
    EXPECT_GE(r.totals.baseline_expansions + 1U, r.initial_expansions);
  }
  EXPECT_GT(arrived, 60);
  EXPECT_GT(unreachable, 0) << "no unreachable instance: the no_path side is untested";
  EXPECT_GT(replanned, 60);
}

// The run's timeline (what `plot --animate` draws), checked against the
// world it came from and the run's own records on random sensor missions:
// the truth replays to the world's map, the planner is told only true
// states, each cell it learns was seen by then, the cells next to the
// vehicle are seen at every move, the cells learned after each move add up
// to that replan's `discovered`, and recording changes nothing in the run.
TEST(Missions, TimelineAgreesWithTheWorldAndTheRun) {
  Rng rng(11);
  int learned_later = 0;
  for (int instance = 0; instance < 40; ++instance) {
    const int dim = instance % 2 == 0 ? 2 : 3;
    World w = random_world(rng, dim);
    std::ostringstream sensor;
    const bool prior = rng.chance(0.3);
    sensor << "{range: " << rng.range(2, 6) << ", fov: " << (rng.chance(0.5) ? 360 : 120)
           << ", prior: " << (prior ? "static" : "none") << "}";
    const std::string text = scenario_text(w, instance % 5, rng, sensor.str());
    SCOPED_TRACE("instance " + std::to_string(instance) + "\n" + text.substr(0, 300));
    const Scenario s = load_scenario_text(text, "timeline.yaml");
    Timeline t;
    const RunResult r = run_scenario(s, &t);
    const RunResult plain = run_scenario(s);
    ASSERT_EQ(r.executed.path, plain.executed.path);
    ASSERT_EQ(r.replans.size(), plain.replans.size());
    const std::size_t n = w.blocked.size();
    ASSERT_EQ(t.seen_at.size(), n);

    std::vector<std::uint8_t> truth(n, 0);
    for (const Timeline::Change& c : t.truth) {
      EXPECT_EQ(c.move, 0);  // no events: the truth is the map from the start
      truth[c.cell] = c.blocked ? 1U : 0U;
    }
    EXPECT_EQ(truth, w.blocked);

    std::vector<std::uint8_t> known(n, 0);
    std::map<std::int64_t, std::int64_t> learned_at;  // move -> cells told
    std::int64_t last = 0;
    for (const Timeline::Change& c : t.known) {
      ASSERT_LT(c.cell, n);
      EXPECT_GE(c.move, last);  // in order
      last = c.move;
      EXPECT_EQ(c.blocked, w.blocked[c.cell] != 0U) << "told a false state of cell " << c.cell;
      EXPECT_NE(known[c.cell], c.blocked ? 1U : 0U) << "told twice";
      known[c.cell] = c.blocked ? 1U : 0U;
      const bool from_prior = prior && c.move == 0 && c.blocked;
      if (!from_prior) {
        EXPECT_GE(t.seen_at[c.cell], 0);
        EXPECT_LE(t.seen_at[c.cell], c.move);
      }
      ++learned_at[c.move];
    }
    for (const ReplanRecord& rp : r.replans) {
      EXPECT_EQ(learned_at[rp.after_moves], rp.discovered) << "after move " << rp.after_moves;
      if (rp.after_moves > 0) ++learned_later;
    }
    const std::vector<Cell>& e = r.executed.path;
    for (std::size_t m = 0; m < e.size(); ++m) {
      if (m > 0 && m + 1 == e.size() && e[m] == w.goal) break;  // no look round at the goal
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell q{e[m].x + dx, e[m].y + dy, e[m].z + (dim == 3 ? dz : 0)};
            if (!w.inside(q)) continue;
            EXPECT_GE(t.seen_at[w.at(q)], 0);
            EXPECT_LE(t.seen_at[w.at(q)], static_cast<std::int32_t>(m))
                << "neighbour of the vehicle at move " << m << " not seen";
          }
        }
      }
    }
  }
  EXPECT_GT(learned_later, 20);
}

// Path-relative pop-ups on random open maps: the placed box stays in the
// grid, has at most the requested size, contains neither the vehicle nor
// the goal, and the vehicle never ends up inside an obstacle.
TEST(Missions, OnPathBoxesAvoidVehicleAndGoal) {
  Rng rng(9);
  int placed_boxes = 0;
  for (int instance = 0; instance < 80; ++instance) {
    const int dim = instance % 2 == 0 ? 2 : 3;
    const Dims d{rng.range(8, 20), rng.range(8, 20), dim == 3 ? rng.range(4, 8) : 1};
    const Cell start{0, 0, 0};
    const Cell goal{d.width - 1, d.height - 1, dim == 3 ? d.depth - 1 : 0};
    const int ahead = rng.range(1, 12);
    const Cell size{rng.range(1, 5), rng.range(1, 5), dim == 3 ? rng.range(1, 4) : 1};
    const int after = rng.range(1, 6);
    std::ostringstream s;
    s << "grid: {size: [" << d.width << ", " << d.height;
    if (dim == 3) s << ", " << d.depth;
    s << "]}\nstart: " << cell_text(start, dim) << "\ngoal: " << cell_text(goal, dim)
      << "\nevents:\n  - after_moves: " << after << "\n    add: [{on_path: {ahead: " << ahead
      << ", size: [" << size.x << ", " << size.y;
    if (dim == 3) s << ", " << size.z;
    s << "]}}]\n";
    SCOPED_TRACE(s.str());
    const Scenario sc = load_scenario_text(s.str(), "onpath.yaml");
    const RunResult r = run_scenario(sc);
    ASSERT_NE(r.status, RunStatus::kInvalidInput) << r.error;
    EXPECT_EQ(r.error.find("blocks the vehicle"), std::string::npos) << r.error;
    if (r.replans.empty()) continue;  // the goal came first
    const ReplanRecord& rp = r.replans.front();
    EXPECT_EQ(rp.after_moves, after);
    // the path the vehicle followed before: the initial plan
    const std::vector<Cell>& before = r.initial.path;
    const Cell centre =
        before[std::min(before.size() - 1U, static_cast<std::size_t>(after + ahead))];
    for (const Box& b : rp.placed) {
      ++placed_boxes;
      const std::int32_t lo[3] = {b.lo.x, b.lo.y, b.lo.z};
      const std::int32_t hi[3] = {b.hi.x, b.hi.y, b.hi.z};
      const std::int32_t c[3] = {centre.x, centre.y, centre.z};
      const std::int32_t sz[3] = {size.x, size.y, size.z};
      const std::int32_t lim[3] = {d.width, d.height, d.depth};
      for (int i = 0; i < 3; ++i) {
        EXPECT_LE(lo[i], hi[i]);
        EXPECT_GE(lo[i], 0);
        EXPECT_LT(hi[i], lim[i]);
        // inside the requested box around the centre
        const std::int32_t want_lo = c[i] - (sz[i] - 1) / 2;
        EXPECT_GE(lo[i], want_lo);
        EXPECT_LE(hi[i], want_lo + sz[i] - 1);
      }
      auto holds = [&](const Cell& p) {
        return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
               p.z <= b.hi.z;
      };
      EXPECT_FALSE(holds(rp.at)) << "the box covers the vehicle";
      EXPECT_FALSE(holds(goal)) << "the box covers the goal";
      for (std::size_t k = static_cast<std::size_t>(after); k < r.executed.path.size(); ++k)
        EXPECT_FALSE(holds(r.executed.path[k])) << "the vehicle entered the pop-up";
    }
  }
  EXPECT_GT(placed_boxes, 30);
}

fs::path paper_dir() { return fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios" / "paper"; }

// The settings that ended in no_path when the dynamic map's pop-ups were
// fixed boxes (one landed on the vehicle): each now replans twice and
// arrives.
TEST(Missions, PaperDynamicMapReplansAtEverySetting) {
  const double settings[][2] = {{0.0, 0.5}, {0.0, 0.8}, {0.0, 1.0}, {0.5, 2.0},
                                {0.2, 8.0}, {0.5, 0.5}, {0.7, 1.0}, {0.0, 0.0}};
  for (const auto& ck : settings) {
    Scenario s = load_scenario((paper_dir() / "map3d_dynamic.yaml").string());
    s.params.c = ck[0];
    s.params.k = ck[1];
    SCOPED_TRACE("c = " + std::to_string(ck[0]) + ", k = " + std::to_string(ck[1]));
    const RunResult r = run_scenario(s);
    EXPECT_EQ(r.status, RunStatus::kOk) << r.error;
    EXPECT_EQ(r.replans.size(), 2U);
    for (const ReplanRecord& rp : r.replans) EXPECT_EQ(rp.placed.size(), 1U);
  }
}

// A cheap exact segment check for long segments: only the cells near the
// line are candidates (per unit step of the major axis, the minor
// coordinates within one cell of the line), each decided by the
// brute-force contact test.
template <int kDim>
std::string segment_problem(const Grid<kDim>& g, const CostModel<kDim>& cost, const Cell& a,
                            const Cell& b) {
  const int d[3] = {b.x - a.x, b.y - a.y, b.z - a.z};
  int major = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::abs(d[i]) > std::abs(d[major])) major = i;
  }
  const int av[3] = {a.x, a.y, a.z};
  const int n = std::abs(d[major]);
  std::set<std::tuple<int, int, int>> seen;
  for (int step = -1; step <= n + 1; ++step) {
    const double t = n == 0 ? 0.0 : static_cast<double>(step) / n;
    int lo[3];
    int hi[3];
    for (int i = 0; i < 3; ++i) {
      const double v = av[i] + t * d[i];
      lo[i] = static_cast<int>(std::floor(v)) - 1;
      hi[i] = static_cast<int>(std::ceil(v)) + 1;
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
      for (int y = lo[1]; y <= hi[1]; ++y) {
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const Cell c{x, y, z};
          if (!g.in_bounds(c) || !seen.insert({x, y, z}).second) continue;
          const auvplan_test::Contact k = auvplan_test::contact(a, b, c);
          const std::uint32_t i = g.index(c);
          if (k == auvplan_test::Contact::kCross &&
              (g.blocked(i) || (!(c == a) && cost.threat(i) == kInfinity))) {
            return "crosses " + cell_text(c, kDim);
          }
          if (k == auvplan_test::Contact::kTouch && !g.corner_cutting() && g.blocked(i))
            return "touches " + cell_text(c, kDim);
        }
      }
    }
  }
  return "";
}

// Plans start -> goal on the scenario's static map and prunes; returns
// cells / waypoints and checks every segment. `increase` receives the flown
// cost increase over the cell path.
template <int kDim>
class StaticMap {
 public:
  using Planner = GridPlanner<kDim, CostModel<kDim>, false>;
  explicit StaticMap(const Scenario& s) : s_(s) {
    PlannerConfig cfg;
    cfg.dims = s.dims;
    cfg.corner_cutting = s.corner_cutting;
    cfg.queue_capacity = Planner::states_for(cfg);
    cfg.path_capacity = static_cast<std::uint32_t>(Grid<kDim>::storage_cells(cfg.dims));
    memory_.assign(Planner::bytes_required(cfg, s.params), 0);
    Arena arena(memory_.data(), memory_.size());
    ok_ = p_.init(arena, cfg, s.params) == Status::kOk;
    for (const Box& b : s.obstacles) ok_ = ok_ && p_.set_box(b.lo, b.hi, true) == Status::kOk;
  }
  bool ok() const { return ok_; }

  /// false: no path. Fails the test on a bad segment.
  bool run(const Cell& start, const Cell& goal, std::size_t& cells, std::size_t& waypoints,
           double& increase) {
    if (p_.set_goal(goal) != Status::kOk || p_.set_start(start) != Status::kOk) return false;
    if (p_.plan() != Status::kOk) return false;
    std::vector<std::uint32_t> path(p_.path_size());
    for (std::uint32_t i = 0; i < p_.path_size(); ++i) path[i] = p_.grid().index(p_.path_cell(i));
    const auto n = static_cast<std::uint32_t>(path.size());
    std::vector<double> scratch(n);
    std::vector<std::uint32_t> keep(n);
    std::uint32_t count = 0;
    EXPECT_EQ(
        prune_waypoints(p_.grid(), p_.cost(), path.data(), n, Moves<kDim>::kCount,
                        s_.waypoints.max_cost_increase, scratch.data(), keep.data(), n, count),
        Status::kOk);
    std::vector<std::uint32_t> wp;
    for (std::uint32_t k = 0; k < count; ++k) {
      wp.push_back(path[keep[k]]);
      if (k > 0) {
        const std::string bad =
            segment_problem(p_.grid(), p_.cost(), p_.grid().cell(wp[k - 1]), p_.grid().cell(wp[k]));
        EXPECT_EQ(bad, "") << "segment " << k << " of " << cell_text(start, kDim) << " -> "
                           << cell_text(goal, kDim);
      }
    }
    PathMetrics a;
    PathMetrics b;
    EXPECT_EQ(flown_metrics(p_.grid(), p_.cost(), path.data(), n, Moves<kDim>::kCount, a),
              Status::kOk);
    EXPECT_EQ(flown_metrics(p_.grid(), p_.cost(), wp.data(), count, Moves<kDim>::kCount, b),
              Status::kOk);
    increase = a.cost > 0.0 ? b.cost / a.cost - 1.0 : 0.0;
    EXPECT_LE(increase, s_.waypoints.max_cost_increase + 1e-9);
    cells = n;
    waypoints = count;
    return true;
  }

 private:
  const Scenario& s_;
  std::vector<std::uint8_t> memory_;
  Planner p_;
  bool ok_ = false;
};

TEST(Missions, WaypointsOnThePaper3DMap) {
  const Scenario s = load_scenario((paper_dir() / "map3d_static.yaml").string());
  StaticMap<3> m(s);
  ASSERT_TRUE(m.ok());
  std::size_t cells = 0;
  std::size_t wps = 0;
  double increase = 0.0;
  ASSERT_TRUE(m.run(s.start, s.goal, cells, wps, increase));
  std::printf("paper 3D map: %zu cells -> %zu waypoints (%.1fx), flown cost %+.2f %%\n", cells, wps,
              static_cast<double>(cells) / static_cast<double>(wps), 100.0 * increase);
  EXPECT_GE(cells, 5 * wps);
  // and from every free cell of the map's mid-plane to the goal
  int checked = 0;
  for (std::int32_t y = 0; y < s.dims.height; ++y) {
    for (std::int32_t x = 0; x < s.dims.width; ++x) {
      if (m.run(Cell{x, y, 7}, s.goal, cells, wps, increase)) ++checked;
    }
  }
  EXPECT_GT(checked, 150);
}

TEST(Missions, WaypointsOnTheMovingAiMaze) {
  const char* env = std::getenv("AUVPLAN_MOVINGAI_DIR");
  const fs::path dir =
      env != nullptr && *env != '\0' ? fs::path(env) : fs::path(AUVPLAN_MOVINGAI_DEFAULT_DIR);
  const fs::path map = dir / "maze512-32-9.map";
  const fs::path scen = dir / "maze512-32-9.map.scen";
  if (!fs::exists(map) || !fs::exists(scen)) {
    GTEST_SKIP() << "Moving AI maze not found at " << dir << " (set AUVPLAN_MOVINGAI_DIR)";
  }
  const Scenario s = load_scenario_text(
      "grid: {size: [512, 512]}\nstart: [222, 286]\ngoal: [392, 9]\n"
      "obstacles: [{movingai: " +
          map.string() + "}]\n",
      "maze.yaml");
  StaticMap<2> m(s);
  ASSERT_TRUE(m.ok());
  std::ifstream in(scen);
  std::string line;
  std::getline(in, line);  // version
  std::size_t total_cells = 0;
  std::size_t total_wps = 0;
  double worst = -1.0;
  int cases = 0;
  // every case with AUVPLAN_MAZE_ALL=1 (about 2.5 CPU minutes), else every 8th
  const bool all = std::getenv("AUVPLAN_MAZE_ALL") != nullptr;
  int index = -1;
  while (std::getline(in, line)) {
    if (!all && ++index % 8 != 0) continue;
    std::istringstream ls(line);
    int bucket = 0;
    std::string name;
    int w = 0;
    int h = 0;
    Cell a{};
    Cell b{};
    ls >> bucket >> name >> w >> h >> a.x >> a.y >> b.x >> b.y;
    if (!ls) continue;
    std::size_t cells = 0;
    std::size_t wps = 0;
    double increase = 0.0;
    if (!m.run(a, b, cells, wps, increase)) continue;
    total_cells += cells;
    total_wps += wps;
    worst = std::max(worst, increase);
    ++cases;
  }
  std::printf(
      "maze512-32-9: %d cases, %zu cells -> %zu waypoints (%.1fx), worst flown cost "
      "%+.2f %%\n",
      cases, total_cells, total_wps,
      static_cast<double>(total_cells) / static_cast<double>(total_wps), 100.0 * worst);
  EXPECT_GT(cases, all ? 8000 : 1000);
  EXPECT_GE(total_cells, 5 * total_wps);
}

// The JSON of a sensor mission: waypoints beside every path, discovered
// per replan, the mission totals last.
// `plan --json --repair-stats`: per replan, the cells the distance field
// reported changed equal a brute-force count (cells not blocked before whose
// squared distance to the nearest obstacle-cell centre, capped at r_max^2,
// differs before and after a one-cell pop-up), on random 2D maps; the
// fields are absent without the flag.
TEST(Missions, RepairStatsFieldCountMatchesBruteForce) {
  Rng rng(0x5EED14);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int w = rng.range(8, 20);
    const int h = rng.range(8, 20);
    const int r2 = rng.chance(0.5) ? 9 : 4;  // r_max 3 or 2
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(w) * static_cast<std::size_t>(h),
                                      0U);
    auto at = [w](int x, int y) {
      return static_cast<std::size_t>(x) +
             static_cast<std::size_t>(w) * static_cast<std::size_t>(y);
    };
    std::ostringstream text;
    text << "grid: {size: [" << w << ", " << h << "]}\nstart: [0, 0]\ngoal: [" << w - 1 << ", "
         << h - 1 << "]\nobstacles: [";
    const int n = rng.range(0, 6);
    for (int i = 0; i < n; ++i) {
      const int x = rng.range(2, w - 3);
      const int y = rng.range(2, h - 3);
      blocked[at(x, y)] = 1U;
      text << (i != 0 ? ", " : "") << "{cell: [" << x << ", " << y << "]}";
    }
    const int px = rng.range(3, w - 2);
    const int py = rng.range(3, h - 2);
    if (blocked[at(px, py)] != 0U) continue;
    text << "]\ncost: {obstacle: {c: 0.5, r_min: 0.5, r_max: " << (r2 == 9 ? 3 : 2)
         << "}}\nevents:\n  - after_moves: 1\n    add: [{cell: [" << px << ", " << py << "]}]\n";
    const Scenario sc = load_scenario_text(text.str(), "repair.yaml");
    const RunResult r = run_scenario(sc);
    if (r.status != RunStatus::kOk || r.replans.empty()) continue;
    auto capped = [&](int x, int y, bool with_popup) {
      int best = r2 + 1;
      for (int oy = 0; oy < h; ++oy) {
        for (int ox = 0; ox < w; ++ox) {
          const bool obstacle = blocked[at(ox, oy)] != 0U || (with_popup && ox == px && oy == py);
          if (obstacle) best = std::min(best, (ox - x) * (ox - x) + (oy - y) * (oy - y));
        }
      }
      return best;
    };
    std::uint64_t want = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        if (blocked[at(x, y)] == 0U && capped(x, y, false) != capped(x, y, true)) ++want;
      }
    }
    EXPECT_EQ(r.replans[0].field_changed, want) << text.str();
    EXPECT_GE(r.replans[0].rederived, want - 1U) << "every changed free cell is re-derived";
    const nlohmann::ordered_json with = run_json(r, true);
    const nlohmann::ordered_json without = run_json(r);
    EXPECT_EQ(with.at("replans")[0].at("field_changed").get<std::uint64_t>(), want);
    EXPECT_EQ(with.at("initial_expansions").get<std::uint64_t>(), r.initial_expansions);
    EXPECT_FALSE(without.at("replans")[0].contains("rederived"));
    EXPECT_FALSE(without.contains("initial_expansions"));
    ++checked;
  }
  EXPECT_GE(checked, 20) << "too few random maps planned and replanned";
}

TEST(Missions, JsonShape) {
  const Scenario s = load_scenario_text(
      "grid: {size: [20, 12]}\nstart: [0, 0]\ngoal: [19, 11]\n"
      "obstacles: [{box: [[5, 0], [6, 9]]}, {box: [[12, 2], [13, 11]]}]\n"
      "sensor: {range: 4}\n",
      "shape.yaml");
  const RunResult r = run_scenario(s);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.error;
  const nlohmann::ordered_json j = run_json(r);
  ASSERT_TRUE(j.contains("mission"));
  const auto& m = j.at("mission");
  for (const char* k : {"replans", "expansions", "micros", "baseline_expansions", "baseline_micros",
                        "discovered"}) {
    EXPECT_TRUE(m.contains(k)) << k;
  }
  EXPECT_EQ(m.at("replans").get<std::size_t>(), j.at("replans").size());
  EXPECT_GT(m.at("replans").get<int>(), 0);
  EXPECT_GT(m.at("baseline_expansions").get<std::uint64_t>(),
            m.at("expansions").get<std::uint64_t>());
  EXPECT_EQ(j.begin().key(), "status");
  EXPECT_EQ((--j.end()).key(), "mission");
  for (const auto& p : j.at("replans")) {
    EXPECT_TRUE(p.contains("discovered"));
    EXPECT_FALSE(p.at("waypoints").empty());
    EXPECT_TRUE(p.at("waypoint_metrics").is_object());
    EXPECT_LE(p.at("waypoints").size(), p.at("path").size());
  }
  EXPECT_LE(j.at("initial").at("waypoints").size(), 4U) << "two walls: few bends";
  // a scenario without a sensor has no mission object
  const Scenario plain =
      load_scenario_text("grid: {size: [20, 12]}\nstart: [0, 0]\ngoal: [19, 11]\n", "plain.yaml");
  EXPECT_FALSE(run_json(run_scenario(plain)).contains("mission"));
}

// The new fields' input errors: FILE: FIELD: REASON.
TEST(Missions, BadMissionInput) {
  const std::string head = "grid: {size: [10, 10]}\nstart: [0, 0]\ngoal: [9, 9]\n";
  struct Case {
    std::string text;
    std::string field;
    std::string reason;
  };
  const Case cases[] = {
      {"sensor: {fov: 90}\n", "sensor.range", "missing"},
      {"sensor: {range: 0}\n", "sensor.range", "not positive"},
      {"sensor: {range: 65}\n", "sensor.range", "exceeds"},
      {"sensor: {range: 5, fov: 400}\n", "sensor.fov", "360"},
      {"sensor: {range: 5, fov: 0}\n", "sensor.fov", "not positive"},
      {"sensor: {range: 5, prior: maybe}\n", "sensor.prior", "unknown prior"},
      {"sensor: {range: 5, sonar: 1}\n", "sensor.sonar", "unknown key"},
      {"sensor: 5\n", "sensor", "expected a mapping"},
      {"waypoints: {max_cost_increase: -0.1}\n", "waypoints.max_cost_increase", "negative"},
      {"waypoints: {max: 1}\n", "waypoints.max", "unknown key"},
      {"events: [{after_moves: 2, add: [{on_path: {ahead: 0, size: [1, 1]}}]}]\n",
       "events[0].add[0].on_path.ahead", "not positive"},
      {"events: [{after_moves: 2, add: [{on_path: {ahead: 2, size: [1, 1, 1]}}]}]\n",
       "events[0].add[0].on_path.size", "2D grid"},
      {"events: [{after_moves: 2, add: [{on_path: {ahead: 2, size: [0, 1]}}]}]\n",
       "events[0].add[0].on_path.size[0]", "not positive"},
      {"events: [{after_moves: 2, add: [{on_path: {ahead: 2, size: [11, 1]}}]}]\n",
       "events[0].add[0].on_path.size[0]", "larger than the grid"},
      {"events: [{after_moves: 2, add: [{on_path: {ahead: 2}}]}]\n",
       "events[0].add[0].on_path.size", "missing"},
      {"events: [{after_moves: 0, add: [{on_path: {ahead: 2, size: [1, 1]}}]}]\n",
       "events[0].add[0].on_path", "after_moves must be at least 1"},
      {"events: [{after_moves: 2, add: [{on_path: {ahead: 2, size: [1, 1]}, cell: [1, 1]}]}]\n",
       "events[0].add[0]", "exactly one"},
      {"events: [{after_moves: 2, clear: [{on_path: {ahead: 2, size: [1, 1]}}]}]\n",
       "events[0].clear[0].on_path", "unknown key"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      (void)load_scenario_text(head + c.text, "m.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file(), "m.yaml");
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_NE(e.reason().find(c.reason), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace missions_test
}  // namespace auvplan::cli::test
