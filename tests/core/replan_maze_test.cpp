// The D* Lite bound on a replan: every vertex is expanded at most twice
// (once raised, once lowered), so a replan does at most 2 x (vertices it
// touches) expansions. Checked on the case where it used to fail by far (the
// Moving AI maze with the change of docs/performance.md: 1.70 million
// expansions, up to 102 per vertex, because k1 ties decided by rounding
// reordered a raise behind the vertices that depended on it), and on seeded
// corridor mazes and random maps that need no data. Per-vertex counts come
// from a Graph wrapper that counts for_each_predecessor(u) calls: the search
// makes exactly one per expansion of u (key refreshes make none). The
// replanned cost must equal a plain Dijkstra's on the changed map.
// ReplanRestart: the planner gives up a repair whose raise work outgrows the
// last fresh plan (PlannerConfig::replan_restart_ratio), in one step and in
// slices, with the same costs.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reference_dijkstra.h"
#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/cell_graph.h>
#include <auvplan/core/cost.h>
#include <auvplan/core/dstar_lite.h>
#include <auvplan/core/grid.h>
#include <auvplan/core/grid_planner.h>

#ifndef AUVPLAN_MOVINGAI_DEFAULT_DIR
#define AUVPLAN_MOVINGAI_DEFAULT_DIR ""
#endif

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
using auvplan::Status;
using Plain = auvplan::CellGraph<2, auvplan::LengthCost<2>>;

// The plain graph, counting the expansions of each state.
class CountingGraph {
 public:
  static constexpr int kDims = 2;
  static constexpr int kMoves = Plain::kMoves;
  static constexpr int kHeadings = Plain::kHeadings;
  CountingGraph(const Plain& inner, std::vector<std::uint32_t>& expanded)
      : inner_(&inner), expanded_(&expanded) {}

  std::uint32_t num_states() const { return inner_->num_states(); }
  bool is_goal(std::uint32_t s) const { return inner_->is_goal(s); }
  template <class F>
  void for_each_goal(F&& f) const {
    inner_->for_each_goal(f);
  }
  Cell point(std::uint32_t s) const { return inner_->point(s); }
  int heading_of(std::uint32_t s) const { return inner_->heading_of(s); }
  double heuristic(std::uint32_t a, std::uint32_t b) const { return inner_->heuristic(a, b); }
  double heuristic(const Cell& a, const Cell& b) const { return inner_->heuristic(a, b); }
  template <class F>
  void for_each_successor(std::uint32_t s, F&& f) const {
    inner_->for_each_successor(s, f);
  }
  template <class F>
  void for_each_predecessor(std::uint32_t t, F&& f) const {
    ++(*expanded_)[t];
    inner_->for_each_predecessor(t, f);
  }

 private:
  const Plain* inner_;
  std::vector<std::uint32_t>* expanded_;
};

struct Problem {
  std::string name;
  Dims dims{};
  bool corner_cutting = false;
  std::vector<std::uint8_t> blocked;  // row-major, 1 = blocked
  Cell start, goal;
  // The change. has_change false: derived from the first path (the vehicle
  // 10 moves on, a 6x6 box around the path's middle cell).
  bool has_change = false;
  Cell new_start, box_lo, box_hi;
};

struct Outcome {
  std::string error;  // empty: the replan ran
  double first_cost = 0.0;
  double replan_cost = 0.0;
  std::uint64_t replan_expansions = 0;  // as the search counts them
  std::uint64_t real_expansions = 0;    // counted by the graph (no key refreshes)
  std::uint64_t touched = 0;            // distinct vertices expanded in the replan
  std::uint32_t queued_before = 0;      // queue size when the change came
  std::uint32_t most = 0;               // most expansions of one vertex
  Cell most_at;
  Cell new_start, box_lo, box_hi;  // the change applied
};

// Row-major index of (x, y) in a map `width` cells wide.
std::size_t at(int x, int y, int width) {
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
         static_cast<std::size_t>(x);
}

Outcome failed(const char* why) {
  Outcome o;
  o.error = why;
  return o;
}

bool blocked_at(const Problem& p, const Cell& c) {
  return p.blocked[at(c.x, c.y, p.dims.width)] != 0U;
}

// D* Lite over the counting graph, driven as GridPlanner drives it: a change
// re-derives rhs of every vertex within one cell of a changed cell.
Outcome run_counted(const Problem& p) {
  Outcome out;
  using Search = auvplan::DStarLite<CountingGraph>;
  const std::uint32_t cells = static_cast<std::uint32_t>(auvplan::Grid<2>::storage_cells(p.dims));
  const std::uint32_t queue = cells;  // never the limit here
  std::vector<std::uint8_t> memory(auvplan::Grid<2>::bytes_required(p.dims) +
                                   Search::bytes_required(cells, queue));
  Arena arena(memory.data(), memory.size());
  auvplan::Grid<2> grid;
  const auvplan::LengthCost<2> cost;
  if (grid.init(arena, p.dims, p.corner_cutting) != Status::kOk) return failed("grid init failed");
  for (std::int32_t y = 0; y < p.dims.height; ++y) {
    for (std::int32_t x = 0; x < p.dims.width; ++x) {
      if (blocked_at(p, Cell{x, y, 0})) (void)grid.set_blocked(Cell{x, y, 0}, true);
    }
  }
  Plain plain(grid, cost);
  std::vector<std::uint32_t> expanded(grid.storage_cells(), 0U);
  const CountingGraph graph(plain, expanded);
  plain.set_goal(grid.index(p.goal));
  auto search = std::make_unique<Search>();
  if (search->init(arena, graph, queue) != Status::kOk) return failed("search init failed");
  search->restart(grid.index(p.start));
  if (search->step(0xFFFFFFFFU) != Status::kOk) return failed("no first plan");
  out.first_cost = search->start_cost();

  out.new_start = p.new_start;
  out.box_lo = p.box_lo;
  out.box_hi = p.box_hi;
  if (!p.has_change) {
    // the first path, along argmin c + g
    std::vector<Cell> path{p.start};
    std::uint32_t s = grid.index(p.start);
    while (s != grid.index(p.goal) && path.size() <= cells) {
      double step = 0.0;
      s = search->best_successor(s, step);
      if (s == Search::kNone) return failed("broken first path");
      path.push_back(grid.cell(s));
    }
    if (path.size() < 40U) return failed("path too short");
    out.new_start = path[10];
    const Cell mid = path[path.size() / 2U];
    out.box_lo = Cell{mid.x - 2, mid.y - 2, 0};
    out.box_hi = Cell{mid.x + 3, mid.y + 3, 0};
  }
  auto inside = [&](const Cell& c) {
    return c.x >= out.box_lo.x && c.x <= out.box_hi.x && c.y >= out.box_lo.y && c.y <= out.box_hi.y;
  };
  if (inside(out.new_start) || inside(p.goal)) return failed("box covers the start or the goal");

  search->set_start(grid.index(out.new_start));
  for (std::int32_t y = out.box_lo.y; y <= out.box_hi.y; ++y) {
    for (std::int32_t x = out.box_lo.x; x <= out.box_hi.x; ++x) {
      if (grid.in_bounds(Cell{x, y, 0})) (void)grid.set_blocked(Cell{x, y, 0}, true);
    }
  }
  for (std::int32_t y = out.box_lo.y - 1; y <= out.box_hi.y + 1; ++y) {
    for (std::int32_t x = out.box_lo.x - 1; x <= out.box_hi.x + 1; ++x) {
      if (grid.in_bounds(Cell{x, y, 0})) search->state_changed(grid.index(Cell{x, y, 0}));
    }
  }
  for (std::uint32_t& e : expanded) e = 0U;
  out.queued_before = search->stats().queue_size;
  const std::uint64_t before = search->stats().expansions;
  const Status st = search->step(0xFFFFFFFFU);
  if (st != Status::kOk && st != Status::kNoPath) return failed("replan failed");
  out.replan_cost = search->start_cost();
  out.replan_expansions = search->stats().expansions - before;
  for (std::uint32_t s = 0; s < expanded.size(); ++s) {
    if (expanded[s] == 0U) continue;
    ++out.touched;
    out.real_expansions += expanded[s];
    if (expanded[s] > out.most) {
      out.most = expanded[s];
      out.most_at = grid.cell(s);
    }
  }
  return out;
}

// The same change through the public planner: its replan expansions.
std::uint64_t run_planner(const Problem& p, const Outcome& change, double& cost) {
  auvplan::PlannerConfig cfg;
  cfg.dims = p.dims;
  cfg.corner_cutting = p.corner_cutting;
  std::vector<std::uint8_t> memory(auvplan::GridPlanner<2>::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  auto planner = std::make_unique<auvplan::GridPlanner<2>>();
  cfg.replan_restart_ratio = 0.0;  // the repair itself, never given up
  EXPECT_EQ(planner->init(arena, cfg), Status::kOk);
  for (std::int32_t y = 0; y < p.dims.height; ++y) {
    for (std::int32_t x = 0; x < p.dims.width; ++x) {
      if (blocked_at(p, Cell{x, y, 0})) (void)planner->set_blocked(Cell{x, y, 0}, true);
    }
  }
  EXPECT_EQ(planner->set_goal(p.goal), Status::kOk);
  EXPECT_EQ(planner->set_start(p.start), Status::kOk);
  EXPECT_EQ(planner->plan(), Status::kOk);
  EXPECT_EQ(planner->set_start(change.new_start), Status::kOk);
  EXPECT_EQ(planner->set_box(change.box_lo, change.box_hi, true), Status::kOk);
  const std::uint64_t before = planner->stats().search.expansions;
  (void)planner->plan();
  cost = planner->start_cost();
  return planner->stats().search.expansions - before;
}

double reference_cost(const Problem& p, const Outcome& change) {
  auvplan_test::RefMap ref(2, p.dims.width, p.dims.height, 1, p.corner_cutting);
  for (std::int32_t y = 0; y < p.dims.height; ++y) {
    for (std::int32_t x = 0; x < p.dims.width; ++x) {
      const bool in_box = x >= change.box_lo.x && x <= change.box_hi.x && y >= change.box_lo.y &&
                          y <= change.box_hi.y;
      if (in_box || blocked_at(p, Cell{x, y, 0})) ref.set_blocked({x, y, 0}, true);
    }
  }
  const auvplan_test::RefResult r = auvplan_test::reference_dijkstra(
      ref, {change.new_start.x, change.new_start.y, 0}, {p.goal.x, p.goal.y, 0});
  return r.cost;
}

// The bound and the cost; returns the outcome for further checks.
Outcome check(const Problem& p) {
  Outcome o = run_counted(p);
  EXPECT_EQ(o.error, "") << p.name;
  if (!o.error.empty()) return o;
  const double ref = reference_cost(p, o);
  EXPECT_TRUE(auvplan_test::near_rel(o.replan_cost, ref, 1e-9))
      << p.name << ": replan cost " << o.replan_cost << ", Dijkstra " << ref;
  EXPECT_LE(o.most, 2U) << p.name << ": vertex (" << o.most_at.x << ", " << o.most_at.y
                        << ") expanded " << o.most << " times in one replan";
  EXPECT_LE(o.real_expansions, 2U * o.touched)
      << p.name << ": " << o.real_expansions << " expansions for " << o.touched
      << " vertices touched";
  // the search's own count adds key refreshes: at most one per vertex that
  // was queued before the vehicle moved
  EXPECT_LE(o.replan_expansions, 2U * o.touched + o.queued_before) << p.name;
  return o;
}

// A corridor maze: a randomised depth-first maze on a lattice of rooms
// `corridor` cells wide, walls `wall` cells thick; the start is in the
// first room, the goal in the last.
Problem corridor_maze(std::uint64_t seed, int rooms, int corridor, int wall, bool cc) {
  auvplan_test::Rng rng(seed);
  const int pitch = corridor + wall;
  const int n = rooms * pitch + wall;
  Problem p;
  p.dims = Dims{n, n, 1};
  p.corner_cutting = cc;
  p.blocked.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 1U);
  auto carve = [&](int x0, int y0, int w, int h) {
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) {
        p.blocked[at(x, y, n)] = 0U;
      }
    }
  };
  std::vector<std::uint8_t> seen(at(0, rooms, rooms), 0U);
  std::vector<int> stack{0};
  seen[0] = 1U;
  carve(wall, wall, corridor, corridor);
  while (!stack.empty()) {  // each room is pushed once: at most rooms^2 rounds with a push
    const int r = stack.back();
    const int rx = r % rooms;
    const int ry = r / rooms;
    int options[4];
    int k = 0;
    const int dx[4] = {1, -1, 0, 0};
    const int dy[4] = {0, 0, 1, -1};
    for (int d = 0; d < 4; ++d) {
      const int nx = rx + dx[d];
      const int ny = ry + dy[d];
      if (nx < 0 || ny < 0 || nx >= rooms || ny >= rooms) continue;
      if (seen[at(nx, ny, rooms)] == 0U) options[k++] = d;
    }
    if (k == 0) {
      stack.pop_back();
      continue;
    }
    const int d = options[rng.range(0, k - 1)];
    const int nx = rx + dx[d];
    const int ny = ry + dy[d];
    seen[at(nx, ny, rooms)] = 1U;
    stack.push_back(ny * rooms + nx);
    const int x0 = wall + (dx[d] < 0 ? nx : rx) * pitch;
    const int y0 = wall + (dy[d] < 0 ? ny : ry) * pitch;
    carve(x0, y0, dx[d] != 0 ? pitch + corridor : corridor,
          dy[d] != 0 ? pitch + corridor : corridor);
  }
  p.start = Cell{wall, wall, 0};
  p.goal = Cell{n - wall - 1, n - wall - 1, 0};
  p.name = "maze seed " + std::to_string(seed) + (cc ? " cc" : "");
  return p;
}

Problem random_map(std::uint64_t seed, int n, double density, bool cc) {
  auvplan_test::Rng rng(seed);
  Problem p;
  p.dims = Dims{n, n, 1};
  p.corner_cutting = cc;
  p.blocked.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0U);
  for (std::uint8_t& b : p.blocked) b = rng.chance(density) ? 1U : 0U;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) {
      p.blocked[at(x, y, n)] = 0U;
      p.blocked[at(n - 1 - x, n - 1 - y, n)] = 0U;
    }
  }
  p.start = Cell{0, 0, 0};
  p.goal = Cell{n - 1, n - 1, 0};
  p.name = "random seed " + std::to_string(seed) + (cc ? " cc" : "");
  return p;
}

std::string data_file(const char* env_name, const char* fallback, const std::string& file) {
  const char* env = std::getenv(env_name);
  const std::string dir = env != nullptr && *env != '\0' ? env : fallback;
  return dir.empty() ? std::string() : dir + "/" + file;
}

// Moving AI map: '.' and 'G' passable (as in movingai_test.cpp).
bool load_movingai(const std::string& path, Problem& p, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open " + path;
    return false;
  }
  std::string word;
  int w = 0;
  int h = 0;
  while (in >> word && word != "map") {
    if (word == "width") in >> w;
    if (word == "height") in >> h;
  }
  if (word != "map" || w <= 0 || h <= 0) {
    error = path + ": bad header (want 'height H', 'width W', 'map')";
    return false;
  }
  p.dims = Dims{w, h, 1};
  p.blocked.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 1U);
  std::string row;
  for (int y = 0; y < h; ++y) {
    if (!(in >> row) || static_cast<int>(row.size()) != w) {
      error = path + ": row " + std::to_string(y) + " missing or not " + std::to_string(w) +
              " cells wide";
      return false;
    }
    for (int x = 0; x < w; ++x) {
      const char c = row[static_cast<std::size_t>(x)];
      p.blocked[at(x, y, w)] = c == '.' || c == 'G' ? 0U : 1U;
    }
  }
  return true;
}

TEST(ReplanBound, MovingAiMaze) {
  const std::string path =
      data_file("AUVPLAN_MOVINGAI_DIR", AUVPLAN_MOVINGAI_DEFAULT_DIR, "maze512-32-9.map");
  if (path.empty() || !std::ifstream(path).good()) {
    GTEST_SKIP() << "Moving AI data not found: no '" << path
                 << "' (set AUVPLAN_MOVINGAI_DIR); the maze replan bound is NOT checked";
  }
  Problem p;
  std::string error;
  ASSERT_TRUE(load_movingai(path, p, error)) << error;
  // the last problem of maze512-32-9.map.scen and the change of the peer
  // comparison: the vehicle 10 moves on, a 6x6 box across the path's middle
  p.name = "maze512-32-9";
  p.start = Cell{373, 48, 0};
  p.goal = Cell{235, 236, 0};
  p.has_change = true;
  p.new_start = Cell{383, 48, 0};
  p.box_lo = Cell{456, 329, 0};
  p.box_hi = Cell{461, 334, 0};
  const Outcome o = check(p);
  ASSERT_EQ(o.error, "");
  EXPECT_NEAR(o.first_cost, 3201.4470, 1e-4);  // the .scen optimum
  EXPECT_NEAR(o.replan_cost, 3196.5180, 1e-4);
  // the public planner does the same work
  double cost = 0.0;
  const std::uint64_t planner_expansions = run_planner(p, o, cost);
  EXPECT_LE(planner_expansions, 2U * o.touched + o.queued_before);
  EXPECT_TRUE(auvplan_test::near_rel(cost, o.replan_cost, 1e-9));
  std::printf("maze512-32-9 replan: %llu expansions (planner %llu), %llu vertices touched\n",
              static_cast<unsigned long long>(o.replan_expansions),
              static_cast<unsigned long long>(planner_expansions),
              static_cast<unsigned long long>(o.touched));
}

TEST(ReplanBound, CorridorMazes) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const int corridor = 3 + static_cast<int>(seed % 6U);  // 3..8 cells wide
    check(corridor_maze(seed, 12, corridor, 1 + static_cast<int>(seed % 2U), seed % 3U == 0U));
  }
}

TEST(ReplanBound, RandomMaps) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    check(random_map(100U + seed, 160, seed % 2U == 0U ? 0.2 : 0.05, seed % 3U == 0U));
  }
}

// A replan that gives up: PlannerConfig::replan_restart_ratio. The same
// change through the public planner, driven by step(n) with budget n
// (0xFFFFFFFF: one step), with the given ratio.
struct RestartRun {
  std::string error;
  double cost = 0.0;
  std::uint64_t fresh_work = 0;   // Stats::fresh_plan_work after the first plan
  std::uint64_t work = 0;         // units the replan's steps were charged
  std::uint64_t raise_units = 0;  // raise work in the replan
  std::uint32_t restarts = 0;     // Stats::repair_restarts in the replan
  std::uint32_t steps = 0;
  std::uint32_t max_step_work = 0;
  std::uint64_t fresh_after = 0;  // work of a plan from scratch of the changed map
};

RestartRun run_restart(const Problem& p, const Outcome& change, double ratio, std::uint32_t n) {
  RestartRun r;
  using P = auvplan::GridPlanner<2>;
  auvplan::PlannerConfig cfg;
  cfg.dims = p.dims;
  cfg.corner_cutting = p.corner_cutting;
  cfg.queue_capacity = P::states_for(cfg);  // no overflow recovery in the way
  cfg.replan_restart_ratio = ratio;
  std::vector<std::uint8_t> memory(P::bytes_required(cfg));
  Arena arena(memory.data(), memory.size());
  auto planner = std::make_unique<P>();
  if (planner->init(arena, cfg) != Status::kOk) {
    r.error = "init failed";
    return r;
  }
  for (std::int32_t y = 0; y < p.dims.height; ++y) {
    for (std::int32_t x = 0; x < p.dims.width; ++x) {
      if (blocked_at(p, Cell{x, y, 0})) (void)planner->set_blocked(Cell{x, y, 0}, true);
    }
  }
  (void)planner->set_goal(p.goal);
  (void)planner->set_start(p.start);
  if (planner->plan() != Status::kOk) {
    r.error = "no first plan";
    return r;
  }
  r.fresh_work = planner->stats().fresh_plan_work;
  (void)planner->set_start(change.new_start);
  (void)planner->set_box(change.box_lo, change.box_hi, true);
  const std::uint64_t raise0 = planner->stats().search.raise_units;
  const std::uint32_t restarts0 = planner->stats().repair_restarts;
  Status st = Status::kInProgress;
  // every step does at least one unit of work, and a replan is far below
  // 64 x states units: a bound on the loop
  const std::uint64_t max_steps = 64ULL * P::states_for(cfg) / (n < 64U ? n : 64U) + 16U;
  while (st == Status::kInProgress && r.steps < max_steps) {
    st = planner->step(n);
    ++r.steps;
    const std::uint32_t used = planner->stats().search.last_step_work;
    r.work += used;
    if (used > r.max_step_work) r.max_step_work = used;
  }
  if (st != Status::kOk && st != Status::kNoPath) {
    r.error = std::string("replan: ") + auvplan::status_name(st);
    return r;
  }
  r.cost = planner->start_cost();
  r.raise_units = planner->stats().search.raise_units - raise0;
  r.restarts = planner->stats().repair_restarts - restarts0;
  (void)planner->set_goal(p.goal);  // from scratch on the changed map
  st = planner->step(0xFFFFFFFFU);
  r.fresh_after = planner->stats().search.last_step_work;
  if (st != Status::kOk && st != Status::kNoPath) r.error = "fresh plan of the changed map failed";
  return r;
}

// kDegree: the raise limit may be passed by the re-derivations of one raise.
constexpr std::uint64_t kRaiseSlack = 8U + 1U;

// The replan with restarts allowed (`ratio`) against the repair run to the
// end (ratio 0): same cost as Dijkstra, raise work within the limit, and
// the same answers in slices of n units with no step over its budget.
// `keep_work` and `fresh_after` return the repair's work and that of a
// fresh plan of the changed map.
void check_restart(const Problem& p, double ratio, std::uint32_t& restarted,
                   std::uint64_t& work_with, std::uint64_t& work_without,
                   std::uint64_t* fresh_after = nullptr) {
  const Outcome o = run_counted(p);
  ASSERT_EQ(o.error, "") << p.name;
  const double ref = reference_cost(p, o);
  const RestartRun keep = run_restart(p, o, 0.0, 0xFFFFFFFFU);
  const RestartRun give_up = run_restart(p, o, ratio, 0xFFFFFFFFU);
  const RestartRun sliced = run_restart(p, o, ratio, 97U);
  const auto limit = static_cast<std::uint64_t>(ratio * static_cast<double>(keep.fresh_work));
  for (const RestartRun* r : {&keep, &give_up, &sliced}) {
    ASSERT_EQ(r->error, "") << p.name;
    EXPECT_TRUE(auvplan_test::near_rel(r->cost, ref, 1e-9))
        << p.name << ": replan cost " << r->cost << ", Dijkstra " << ref;
  }
  EXPECT_EQ(keep.restarts, 0U) << p.name;
  EXPECT_LE(give_up.restarts, 1U) << p.name;
  EXPECT_LE(give_up.raise_units, limit + kRaiseSlack) << p.name;
  // a repair that stays within the limit is not touched
  if (keep.raise_units <= limit) {
    EXPECT_EQ(give_up.restarts, 0U) << p.name;
    EXPECT_EQ(give_up.work, keep.work) << p.name;
  } else if (keep.raise_units > limit + kRaiseSlack) {
    EXPECT_EQ(give_up.restarts, 1U) << p.name;
  }
  // in slices: the same decision, each step within its budget
  EXPECT_EQ(sliced.restarts, give_up.restarts) << p.name;
  EXPECT_LE(sliced.max_step_work, 97U) << p.name;
  EXPECT_LE(sliced.raise_units, limit + kRaiseSlack) << p.name;
  if (fresh_after != nullptr) *fresh_after = keep.fresh_after;
  if (std::getenv("AUVPLAN_TEST_VERBOSE") != nullptr) {
    std::printf("%s: fresh %llu (after %llu), raise %llu, work %llu (restarts %u) against %llu\n",
                p.name.c_str(), static_cast<unsigned long long>(keep.fresh_work),
                static_cast<unsigned long long>(keep.fresh_after),
                static_cast<unsigned long long>(keep.raise_units),
                static_cast<unsigned long long>(give_up.work), give_up.restarts,
                static_cast<unsigned long long>(keep.work));
  }
  restarted += give_up.restarts;
  work_with += give_up.work;
  work_without += keep.work;
}

// Ratio 1, the setting docs/performance.md measured, and 0.1, which
// restarts all but one of these repairs (their raise work is 0.07 to 0.50
// of a fresh plan's): the mechanism, in one step and in slices.
TEST(ReplanRestart, CorridorMazes) {
  for (const double ratio : {1.0, 0.1}) {
    std::uint32_t restarted = 0;
    std::uint64_t with = 0;
    std::uint64_t without = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      const int corridor = 3 + static_cast<int>(seed % 6U);
      check_restart(
          corridor_maze(seed, 12, corridor, 1 + static_cast<int>(seed % 2U), seed % 3U == 0U),
          ratio, restarted, with, without);
    }
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      std::uint32_t unused = 0;
      check_restart(random_map(100U + seed, 160, seed % 2U == 0U ? 0.2 : 0.05, seed % 3U == 0U),
                    ratio, unused, with, without);
    }
    if (ratio < 1.0) {
      EXPECT_GE(restarted, 6U);  // the mechanism is exercised
    }
    std::printf(
        "ratio %.1f: %u of 12 corridor-maze replans restarted; work %llu units against "
        "%llu\n",
        ratio, restarted, static_cast<unsigned long long>(with),
        static_cast<unsigned long long>(without));
  }
}

TEST(ReplanRestart, RefusesABadRatio) {
  auvplan::PlannerConfig cfg;
  cfg.dims = Dims{8, 8, 1};
  std::vector<std::uint8_t> memory(auvplan::GridPlanner<2>::bytes_required(cfg));
  auto planner = std::make_unique<auvplan::GridPlanner<2>>();
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    cfg.replan_restart_ratio = bad;
    Arena arena(memory.data(), memory.size());
    EXPECT_EQ(planner->init(arena, cfg), Status::kInvalidArgument) << bad;
  }
  for (const double good : {0.0, 0.25, 1.0, 1e6}) {
    cfg.replan_restart_ratio = good;
    Arena arena(memory.data(), memory.size());
    EXPECT_EQ(planner->init(arena, cfg), Status::kOk) << good;
  }
}

TEST(ReplanRestart, MovingAiMaze) {
  const std::string path =
      data_file("AUVPLAN_MOVINGAI_DIR", AUVPLAN_MOVINGAI_DEFAULT_DIR, "maze512-32-9.map");
  if (path.empty() || !std::ifstream(path).good()) {
    GTEST_SKIP() << "Moving AI data not found: no '" << path
                 << "' (set AUVPLAN_MOVINGAI_DIR); the maze replan restart is NOT checked";
  }
  Problem p;
  std::string error;
  ASSERT_TRUE(load_movingai(path, p, error)) << error;
  p.name = "maze512-32-9";
  p.start = Cell{373, 48, 0};
  p.goal = Cell{235, 236, 0};
  p.has_change = true;
  p.new_start = Cell{383, 48, 0};
  p.box_lo = Cell{456, 329, 0};
  p.box_hi = Cell{461, 334, 0};
  std::uint32_t restarted = 0;
  std::uint64_t with = 0;
  std::uint64_t without = 0;
  std::uint64_t fresh = 0;
  // the repair raises 128 000 vertices, about half the maze, and lowers
  // them again: measured 290 836 units against 231 846 for a fresh plan of
  // the changed map (1.25), its raise work 0.70 of the first plan's
  // (160 697 against 230 024), so ratio 1 leaves it alone and 0.5 gives it up
  check_restart(p, 1.0, restarted, with, without, &fresh);
  EXPECT_EQ(restarted, 0U);
  EXPECT_LE(without * 10U, fresh * 13U) << without << " units against " << fresh;
  check_restart(p, 0.5, restarted, with, without);
  EXPECT_EQ(restarted, 1U);
  std::printf("maze512-32-9 repair: %llu units, fresh plan of the changed map %llu\n",
              static_cast<unsigned long long>(without / 2U),
              static_cast<unsigned long long>(fresh));
}

}  // namespace
