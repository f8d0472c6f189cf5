// The benchmark: fixed, seeded workloads; first plan, three replan
// scenarios against a from-scratch baseline in the same run, step(n) slice
// times, memory and queue high-water; a scaling curve. See
// docs/performance.md for what each figure means and how to reproduce it.
#include "bench.h"
#include "bench_rng.h"
#include "limit_astar.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#ifndef AUVPLAN_MOVINGAI_DEFAULT_DIR
#define AUVPLAN_MOVINGAI_DEFAULT_DIR "../shared/data/movingai"
#endif

namespace auvplan::bench {
namespace {

using auvplan::bench::kSeed;
using auvplan::bench::Rng;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2U == 1U ? v[n / 2U] : 0.5 * (v[n / 2U - 1U] + v[n / 2U]);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::llround(q * static_cast<double>(v.size() - 1U)));
  return v[std::min(k, v.size() - 1U)];
}

enum class Mode { kPlain, kGreedy, kLattice };
const char* mode_name(Mode m) {
  return m == Mode::kPlain ? "plain" : (m == Mode::kGreedy ? "greedy" : "lattice");
}

struct Spec {
  std::string name;
  int dim = 2;
  Dims dims{};
  double density = 0.2;
  bool corner_cutting = false;
  std::string movingai;  ///< .map path, empty for a random map
  Mode mode = Mode::kPlain;
  int repeats = 5;
  bool scenarios = true;       ///< b and c as well as a (the scaling curve runs a only)
  bool slices = true;          ///< step(n) slice times
  double restart_ratio = 0.0;  ///< PlannerConfig::replan_restart_ratio (--restart-ratio)
  /// Compressed lattice storage: PlannerConfig::lattice_cells and
  /// queue_capacity as fractions of the map's cells (0: the defaults).
  double lattice_cells_per_cell = 0;
  double queue_per_cell = 0;
};

struct Scenario {
  std::string name;
  std::vector<double> update_s, replan_s, scratch_s, replan_exp, scratch_exp;
  std::uint32_t repair_restarts = 0;  ///< replans restarted for outgrowing a fresh plan
  bool ran = false;
};

struct Slices {
  std::uint32_t n = 0;
  std::size_t count = 0;
  double p50_us = 0, p99_us = 0, max_us = 0;
};

struct Result {
  Spec spec;
  bool ok = false;
  std::string error;
  std::uint64_t cells = 0;
  double bytes_per_cell = 0;
  std::size_t arena_bytes = 0;
  std::vector<double> first_s, first_exp;
  // the limit baseline (plain cost only): the same start, goal and map
  bool has_limit = false;
  std::vector<double> limit_s, limit_exp;
  double limit_cost = 0;
  double path_cost = 0;
  std::uint32_t path_cells = 0;
  std::uint32_t queue_high_water = 0, queue_capacity = 0;
  std::uint32_t queue_peak = 0;                             ///< over every restart
  std::uint32_t lattice_cells = 0, lattice_cells_peak = 0;  ///< compressed lattice pool
  Scenario sc[3];
  std::vector<Slices> slices;
  int mismatches = 0;
  double max_rel_diff = 0;
  int neighbours = 8;
};

// Moving AI map: '.', 'G', 'S' passable, everything else blocked.
bool read_movingai_map(const std::string& path, Dims& dims, std::vector<std::uint8_t>& blocked) {
  std::ifstream in(path);
  if (!in) return false;
  std::string word;
  int w = 0, h = 0;
  while (in >> word && word != "map") {
    if (word == "width") in >> w;
    if (word == "height") in >> h;
  }
  if (w <= 0 || h <= 0) return false;
  blocked.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  std::string row;
  for (int y = 0; y < h && in >> row; ++y) {
    for (int x = 0; x < w && x < static_cast<int>(row.size()); ++x) {
      const char c = row[static_cast<std::size_t>(x)];
      blocked[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
              static_cast<std::size_t>(x)] = c == '.' || c == 'G' || c == 'S' ? 0 : 1;
    }
  }
  dims = Dims{w, h, 1};
  return true;
}

// The map and the last (longest) problem of its .scen file.
bool read_movingai(const std::string& path, Dims& dims, std::vector<std::uint8_t>& blocked,
                   Cell& start, Cell& goal) {
  if (!read_movingai_map(path, dims, blocked)) return false;
  // the last (longest) problem of the scenario file
  std::ifstream scen(path + ".scen");
  std::string line, last;
  while (std::getline(scen, line)) {
    if (!line.empty() && line.rfind("version", 0) != 0) last = line;
  }
  std::istringstream ls(last);
  std::string bucket, map;
  int mw = 0, mh = 0, sx = 0, sy = 0, gx = 0, gy = 0;
  if (!(ls >> bucket >> map >> mw >> mh >> sx >> sy >> gx >> gy)) return false;
  start = Cell{sx, sy, 0};
  goal = Cell{gx, gy, 0};
  return true;
}

template <class P>
Cell free_near(const P& p, const Cell& corner) {
  const Dims& d = p.grid().dims();
  for (std::int32_t r = 0; r < d.width; ++r) {
    for (std::int32_t dz = 0; dz <= (d.depth > 1 ? r : 0); ++dz) {
      for (std::int32_t dy = 0; dy <= r; ++dy) {
        for (std::int32_t dx = 0; dx <= r; ++dx) {
          const Cell c{corner.x == 0 ? dx : corner.x - dx, corner.y == 0 ? dy : corner.y - dy,
                       corner.z == 0 ? dz : corner.z - dz};
          if (p.grid().at(c) == Occupancy::kFree) return c;
        }
      }
    }
  }
  return corner;
}

template <int kDim, class Cost, bool kLattice>
class Runner {
 public:
  using P = GridPlanner<kDim, Cost, kLattice>;
  using Params = typename Cost::Params;

  Runner(const Spec& spec, const Params& params) : spec_(spec), params_(params) {}

  Result run() {
    Result r;
    r.spec = spec_;
    r.neighbours = Moves<kDim>::kCount;
    if (!setup(r)) return r;
    P& p = *planner_;
    for (int rep = 0; rep < spec_.repeats; ++rep) {
      if (r.has_limit) limit_plan(r);
      for (int k = 0; k < (spec_.scenarios ? 3 : 1); ++k) {
        if (!fresh_plan(r)) return r;
        if (!scenario(r, k, rep)) return r;
      }
    }
    if (r.has_limit) check_limit(r);
    if (spec_.slices) {
      for (std::uint32_t n : {100U, 1000U, 10000U}) r.slices.push_back(slice_times(n));
    }
    r.queue_high_water = p.stats().search.queue_high_water;
    r.queue_capacity = p.stats().search.queue_capacity;
    r.queue_peak = p.stats().queue_peak;
    if constexpr (kLattice) {
      r.lattice_cells = p.stats().lattice_cells;
      r.lattice_cells_peak = p.stats().lattice_cells_peak;
    }
    r.ok = r.mismatches == 0;
    if (!r.ok && r.error.empty()) r.error = "incremental cost differs from the from-scratch cost";
    return r;
  }

 private:
  bool setup(Result& r) {
    cfg_.dims = spec_.dims;
    cfg_.corner_cutting = spec_.corner_cutting;
    cfg_.replan_restart_ratio = spec_.restart_ratio;
    {
      const double cells =
          static_cast<double>(spec_.dims.width) * spec_.dims.height * spec_.dims.depth;
      cfg_.lattice_cells = static_cast<std::uint32_t>(spec_.lattice_cells_per_cell * cells);
      cfg_.queue_capacity = static_cast<std::uint32_t>(spec_.queue_per_cell * cells);
    }
    std::vector<std::uint8_t> map;
    if (!spec_.movingai.empty()) {
      if (!read_movingai(spec_.movingai, cfg_.dims, map, start_, goal_)) {
        r.error = "cannot read " + spec_.movingai;
        return false;
      }
      r.spec.dims = cfg_.dims;
    }
    const std::size_t bytes = P::bytes_required(cfg_, params_);
    r.arena_bytes = bytes;
    memory_.assign(bytes, 0);
    Arena arena(memory_.data(), memory_.size());
    planner_ = std::make_unique<P>();
    P& p = *planner_;
    if (p.init(arena, cfg_, params_) != Status::kOk) {
      r.error = "init failed";
      return false;
    }
    const Dims& d = cfg_.dims;
    r.cells = static_cast<std::uint64_t>(d.width) * static_cast<std::uint64_t>(d.height) *
              static_cast<std::uint64_t>(d.depth);
    r.bytes_per_cell = static_cast<double>(sizeof(P) + bytes) / static_cast<double>(r.cells);
    if (!map.empty()) {
      for (std::int32_t y = 0; y < d.height; ++y) {
        for (std::int32_t x = 0; x < d.width; ++x) {
          if (map[static_cast<std::size_t>(y) * static_cast<std::size_t>(d.width) +
                  static_cast<std::size_t>(x)] != 0U)
            (void)p.set_blocked(Cell{x, y, 0}, true);
        }
      }
    } else {
      Rng rng(kSeed + static_cast<std::uint64_t>(kDim) * 1000U +
              static_cast<std::uint64_t>(spec_.density * 100.0));
      for (std::int32_t z = 0; z < d.depth; ++z) {
        for (std::int32_t y = 0; y < d.height; ++y) {
          for (std::int32_t x = 0; x < d.width; ++x) {
            if (rng.uniform() < spec_.density) (void)p.set_blocked(Cell{x, y, z}, true);
          }
        }
      }
      start_ = free_near(p, Cell{0, 0, 0});
      goal_ = free_near(p, Cell{d.width - 1, d.height - 1, kDim == 3 ? d.depth - 1 : 0});
    }
    if (p.set_goal(goal_) != Status::kOk || p.set_start(start_) != Status::kOk) {
      r.error = "bad start or goal";
      return false;
    }
    if constexpr (std::is_same_v<Cost, LengthCost<kDim>> && !kLattice) {
      std::vector<std::uint8_t> blocked(static_cast<std::size_t>(r.cells), 0U);
      std::size_t i = 0;
      for (std::int32_t z = 0; z < d.depth; ++z) {
        for (std::int32_t y = 0; y < d.height; ++y) {
          for (std::int32_t x = 0; x < d.width; ++x) {
            blocked[i++] = p.grid().at(Cell{x, y, z}) == Occupancy::kFree ? 0U : 1U;
          }
        }
      }
      limit_.init(kDim, d, cfg_.corner_cutting, blocked);
      r.has_limit = true;
    }
    return true;
  }

  // The limit baseline's from-scratch search on the unchanged map.
  void limit_plan(Result& r) {
    const double t0 = now();
    r.limit_cost = limit_.plan(start_, goal_);
    const double t1 = now();
    r.limit_s.push_back(t1 - t0);
    r.limit_exp.push_back(static_cast<double>(limit_.expansions()));
  }

  // Its cost must be the planner's first-plan cost (relative 1e-9).
  void check_limit(Result& r) {
    const double diff =
        std::fabs(r.limit_cost - r.path_cost) / std::max(1.0, std::fabs(r.path_cost));
    if (r.limit_cost != r.path_cost && !(diff <= 1e-9)) {
      ++r.mismatches;
      r.error = "limit A* cost differs from the first plan's";
      std::fprintf(stderr, "%s: first plan %.12g, limit A* %.12g\n", spec_.name.c_str(),
                   r.path_cost, r.limit_cost);
    }
  }

  bool fresh_plan(Result& r) {
    P& p = *planner_;
    (void)p.set_start(start_);
    (void)p.set_goal(goal_);  // restart: forget the search, keep the map
    const std::uint64_t e0 = p.stats().search.expansions;
    const double t0 = now();
    const Status st = p.plan();
    const double t1 = now();
    if (st != Status::kOk) {
      r.error = std::string("first plan: ") + status_name(st);
      return false;
    }
    r.first_s.push_back(t1 - t0);
    r.first_exp.push_back(static_cast<double>(p.stats().search.expansions - e0));
    r.path_cost = p.start_cost();
    r.path_cells = p.path_size();
    if (p.path_size() < 8U) {
      r.error = "path too short for the replan scenarios";
      return false;
    }
    return true;
  }

  // Blocks the 6x6(x6) box around path cell k (skipping the vehicle and the
  // goal), remembering the cells that changed.
  void block_around(std::uint32_t k, const Cell& vehicle) {
    P& p = *planner_;
    for (std::uint32_t j = k; j + 1U < p.path_size(); ++j) {
      const Cell c = p.path_cell(j);
      const Cell lo{c.x - 2, c.y - 2, kDim == 3 ? c.z - 2 : 0};
      const Cell hi{c.x + 3, c.y + 3, kDim == 3 ? c.z + 3 : 0};
      auto inside = [&](const Cell& q) {
        return q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y && q.z >= lo.z &&
               q.z <= hi.z;
      };
      if (inside(vehicle) || inside(goal_)) continue;
      for (std::int32_t z = lo.z; z <= hi.z; ++z) {
        for (std::int32_t y = lo.y; y <= hi.y; ++y) {
          for (std::int32_t x = lo.x; x <= hi.x; ++x) {
            const Cell q{x, y, z};
            if (p.grid().at(q) == Occupancy::kFree) changed_.push_back({q, true});
          }
        }
      }
      (void)p.set_box(lo, hi, true);
      return;
    }
  }

  bool scenario(Result& r, int k, int rep) {
    P& p = *planner_;
    Scenario& s = r.sc[k];
    s.ran = true;
    changed_.clear();
    Cell vehicle = start_;
    // 10 cells, or a third of a short path
    const std::uint32_t ahead = std::min(10U, (p.path_size() - 2U) / 3U);
    double t0 = now();
    if (k == 0) {
      s.name = "a_block_near";
      block_around(ahead, vehicle);
    } else if (k == 1) {
      s.name = "b_move10_block";
      vehicle = p.path_cell(ahead);
      (void)p.set_start(vehicle, p.graph().heading_of(p.path_index(ahead)));
      block_around(2U * ahead, vehicle);
    } else {
      s.name = "c_50_far";
      random_far_changes(rep);
    }
    double t1 = now();
    std::uint64_t e0 = p.stats().search.expansions;
    const std::uint32_t rr0 = p.stats().repair_restarts;
    Status st = p.plan();
    const double t2 = now();
    const double inc_cost = p.start_cost();
    s.update_s.push_back(t1 - t0);
    s.replan_s.push_back(t2 - t1);
    s.replan_exp.push_back(static_cast<double>(p.stats().search.expansions - e0));
    s.repair_restarts += p.stats().repair_restarts - rr0;
    if (st != Status::kOk && st != Status::kNoPath) {
      r.error = s.name + ": replan " + status_name(st);
      return false;
    }
    // the baseline: the same planner from scratch on the changed map
    e0 = p.stats().search.expansions;
    t0 = now();
    (void)p.set_goal(goal_);
    const Status st2 = p.plan();
    t1 = now();
    s.scratch_s.push_back(t1 - t0);
    s.scratch_exp.push_back(static_cast<double>(p.stats().search.expansions - e0));
    const double scr_cost = p.start_cost();
    const double diff = std::fabs(inc_cost - scr_cost) / std::max(1.0, std::fabs(scr_cost));
    if (st2 != st || (inc_cost != scr_cost && !(diff <= 1e-9))) {
      ++r.mismatches;
      std::fprintf(stderr, "%s %s: incremental %.12g (%s), from scratch %.12g (%s)\n",
                   spec_.name.c_str(), s.name.c_str(), inc_cost, status_name(st), scr_cost,
                   status_name(st2));
    } else if (std::isfinite(diff)) {
      r.max_rel_diff = std::max(r.max_rel_diff, diff);
    }
    for (auto it = changed_.rbegin(); it != changed_.rend(); ++it)
      (void)p.set_blocked(it->first, !it->second);
    return true;
  }

  // 50 cells at least `far` (Chebyshev) from every path cell flip state.
  void random_far_changes(int rep) {
    P& p = *planner_;
    const Dims& d = cfg_.dims;
    const std::int32_t far = std::max(8, std::min(d.width, d.height) / 8);
    Rng rng(kSeed + 77U + static_cast<std::uint64_t>(rep));
    int made = 0;
    for (int tries = 0; made < 50 && tries < 100000; ++tries) {
      const Cell c{rng.below(d.width), rng.below(d.height), kDim == 3 ? rng.below(d.depth) : 0};
      bool near = false;
      for (std::uint32_t j = 0; j < p.path_size() && !near; ++j) {
        const Cell q = p.path_cell(j);
        near =
            std::abs(q.x - c.x) <= far && std::abs(q.y - c.y) <= far && std::abs(q.z - c.z) <= far;
      }
      if (near) continue;
      const bool block = p.grid().at(c) == Occupancy::kFree;
      (void)p.set_blocked(c, block);
      changed_.push_back({c, block});
      ++made;
    }
  }

  Slices slice_times(std::uint32_t n) {
    P& p = *planner_;
    (void)p.set_start(start_);
    (void)p.set_goal(goal_);
    std::vector<double> t;
    Status st = Status::kInProgress;
    while (st == Status::kInProgress) {
      const double t0 = now();
      st = p.step(n);
      t.push_back((now() - t0) * 1e6);
    }
    Slices s;
    s.n = n;
    s.count = t.size();
    s.p50_us = percentile(t, 0.5);
    s.p99_us = percentile(t, 0.99);
    s.max_us = *std::max_element(t.begin(), t.end());
    return s;
  }

  Spec spec_;
  Params params_;
  PlannerConfig cfg_;
  std::vector<std::uint8_t> memory_;
  std::unique_ptr<P> planner_;
  LimitAStar limit_;
  Cell start_, goal_;
  std::vector<std::pair<Cell, bool>> changed_;  // cell, blocked by the scenario
};

CostParams full_cost(int /*dim*/, Mode m) {
  CostParams c;
  c.c = 0.5;
  c.r_min = 0.0;
  c.r_max = 3.0;
  c.k = 1.0;
  c.turn_mode = m == Mode::kLattice ? TurnMode::kLattice : TurnMode::kGreedy;
  c.a = 1.0;
  c.model = CurrentModel::kPaper;
  c.uniform_current = Vec3(0.5, 0.0, 0.0);  // along x in 2D and 3D
  return c;
}

Result run_spec(const Spec& s) {
  if (s.dim == 2) {
    if (s.mode == Mode::kPlain)
      return Runner<2, LengthCost<2>, false>(s, LengthCost<2>::Params{}).run();
    if (s.mode == Mode::kGreedy)
      return Runner<2, CostModel<2>, false>(s, full_cost(2, s.mode)).run();
    return Runner<2, CostModel<2>, true>(s, full_cost(2, s.mode)).run();
  }
  if (s.mode == Mode::kPlain)
    return Runner<3, LengthCost<3>, false>(s, LengthCost<3>::Params{}).run();
  if (s.mode == Mode::kGreedy) return Runner<3, CostModel<3>, false>(s, full_cost(3, s.mode)).run();
  return Runner<3, CostModel<3>, true>(s, full_cost(3, s.mode)).run();
}

struct Options {
  bool quick = false;
  bool workloads = true;
  bool scaling = true;
  std::string json;
  std::string filter;
  std::string movingai_dir = AUVPLAN_MOVINGAI_DEFAULT_DIR;
  bool peers = false;
  std::string peers_dir = AUVPLAN_MOVINGAI_DEFAULT_DIR "/../peers";
  int repeats = 0;             ///< 0: per workload default
  double restart_ratio = 0.0;  ///< --restart-ratio
};

std::string dims_name(const Dims& d, int dim) {
  char b[64];
  if (dim == 2) {
    std::snprintf(b, sizeof b, "%dx%d", d.width, d.height);
  } else {
    std::snprintf(b, sizeof b, "%dx%dx%d", d.width, d.height, d.depth);
  }
  return b;
}

Spec make(int dim, Dims d, double density, bool cc, Mode m, int repeats) {
  Spec s;
  s.dim = dim;
  s.dims = d;
  s.density = density;
  s.corner_cutting = cc;
  s.mode = m;
  s.repeats = repeats;
  char b[128];
  std::snprintf(b, sizeof b, "%s%s-%d%%-%s%s", dim == 2 ? "2d-" : "3d-", dims_name(d, dim).c_str(),
                static_cast<int>(std::lround(density * 100.0)), mode_name(m), cc ? "-cc" : "");
  s.name = b;
  return s;
}

std::vector<Spec> workload_set(const Options& o) {
  std::vector<Spec> v;
  const bool q = o.quick;
  const std::string maze = o.movingai_dir + "/maze512-32-9.map";
  const bool have_maze = static_cast<bool>(std::ifstream(maze));
  if (!have_maze)
    std::printf("note: %s not found, the Moving AI workload is skipped\n", maze.c_str());
  const int r2 = q ? 1 : 5;
  for (Mode m : {Mode::kPlain, Mode::kGreedy, Mode::kLattice}) {
    for (bool cc : {false, true}) {
      if (have_maze && (m == Mode::kPlain || !cc)) {
        Spec s = make(2, Dims{512, 512, 1}, 0.0, cc, m, r2);
        s.movingai = maze;
        s.name = std::string("2d-maze512-32-9-") + mode_name(m) + (cc ? "-cc" : "");
        s.slices = m == Mode::kPlain && !cc;
        v.push_back(s);
      }
      // full-cost variants without corner cutting only: the corner rule is a
      // property of the grid, not of the cost
      if (m != Mode::kPlain && cc) continue;
      for (int size : {512, 1024}) {
        if (m == Mode::kLattice && size > 512) continue;
        const int n = q ? size / 8 : size;
        for (double dens : {0.05, 0.20}) {
          Spec s = make(2, Dims{n, n, 1}, dens, cc, m, size > 512 && !q ? 3 : r2);
          s.slices = m == Mode::kPlain && !cc;
          v.push_back(s);
        }
      }
    }
    for (const Dims& d : {Dims{64, 64, 64}, Dims{128, 128, 128}, Dims{256, 256, 64}}) {
      // dense lattice: 1.7 GB at 128^3; the compressed one runs 128^3 10 %
      const bool packed = m == Mode::kLattice && d.width == 128 && d.depth == 128;
      if (m == Mode::kLattice && d.width > 64 && !packed) continue;
      const Dims dq = q ? Dims{d.width / 4, d.height / 4, d.depth / 4} : d;
      const bool big = d.width > 64;
      for (double dens : {0.10, 0.20}) {
        if (packed && dens > 0.15) continue;
        Spec s = make(3, dq, dens, false, m, q ? 1 : (big ? 3 : 5));
        if (m == Mode::kLattice) s.repeats = q ? 1 : (packed ? 1 : 3);
        if (packed) {
          // pool and queue sized from the first plan's peaks (docs/performance.md),
          // with more room on the small quick map (its frontier is a larger share)
          s.lattice_cells_per_cell = q ? 0.5 : 0.25;
          s.queue_per_cell = q ? 3.0 : 0.75;
          s.name += "-packed";
        }
        s.slices = m == Mode::kPlain;
        v.push_back(s);
      }
    }
  }
  if (!o.filter.empty()) {
    std::vector<Spec> f;
    for (const Spec& s : v) {
      if (s.name.find(o.filter) != std::string::npos) f.push_back(s);
    }
    v = f;
  }
  if (o.repeats > 0) {
    for (Spec& s : v) s.repeats = o.repeats;
  }
  return v;
}

std::vector<Spec> scaling_set(const Options& o) {
  std::vector<Spec> v;
  const std::vector<int> s2 = o.quick ? std::vector<int>{32, 64, 128, 181, 256}
                                      : std::vector<int>{128, 256, 512, 1024, 1448, 2000};
  const std::vector<int> s3 =
      o.quick ? std::vector<int>{12, 16, 20, 24, 32} : std::vector<int>{32, 50, 64, 100, 128, 158};
  for (int n : s2) {
    Spec s = make(2, Dims{n, n, 1}, 0.20, false, Mode::kPlain, o.quick ? 1 : 3);
    s.scenarios = false;
    s.slices = false;
    v.push_back(s);
  }
  for (int n : s3) {
    Spec s = make(3, Dims{n, n, n}, 0.20, false, Mode::kPlain, o.quick ? 1 : 3);
    s.scenarios = false;
    s.slices = false;
    v.push_back(s);
  }
  if (!o.filter.empty()) {  // --scaling-only --filter SUBSTR: a part of the curve
    std::vector<Spec> f;
    for (const Spec& s : v) {
      if (s.name.find(o.filter) != std::string::npos) f.push_back(s);
    }
    v = f;
  }
  return v;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      return c == std::string::npos ? line : line.substr(c + 2);
    }
  }
  return "unknown";
}

void print_header() {
  std::printf(
      "%-32s %9s %9s %6s %6s %9s %8s %7s %6s | %9s %7s %9s %6s | %9s %7s %9s | %9s %6s %9s | "
      "%7s\n",
      "workload", "first_ms", "limit_ms", "x_lim", "ns/exp", "exp", "ns/nbr", "B/cell", "q_hw",
      "a_ms", "a_exp", "scr_ms", "x", "b_ms", "b_exp", "scr_ms", "c_ms", "c_exp", "scr_ms",
      "maxrel");
}

void print_row(const Result& r) {
  if (!r.ok) {
    std::printf("%-32s FAILED: %s\n", r.spec.name.c_str(), r.error.c_str());
    return;
  }
  const double first = median(r.first_s);
  const double exp = median(r.first_exp);
  std::printf("%-32s %9.2f", r.spec.name.c_str(), first * 1e3);
  if (r.has_limit) {
    const double lim = median(r.limit_s);
    std::printf(" %9.2f %6.2f", lim * 1e3, lim > 0 ? first / lim : 0.0);
  } else {
    std::printf(" %9s %6s", "-", "-");
  }
  std::printf(" %6.0f %9.0f %8.2f %7.2f %6u", exp > 0 ? first / exp * 1e9 : 0.0, exp,
              exp > 0 ? first / exp / r.neighbours * 1e9 : 0.0, r.bytes_per_cell,
              r.queue_high_water);
  for (int k = 0; k < 3; ++k) {
    const Scenario& s = r.sc[k];
    if (!s.ran) {
      std::printf(" | %9s %7s %9s%s", "-", "-", "-", k == 0 ? "       " : "");
      continue;
    }
    const double rep = median(s.replan_s);
    const double scr = median(s.scratch_s);
    std::printf(" | %9.3f %7.0f %9.2f", rep * 1e3, median(s.replan_exp), scr * 1e3);
    if (k == 0) std::printf(" %6.0f", rep > 0 ? scr / rep : 0.0);
  }
  std::printf(" | %7.1e\n", r.max_rel_diff);
  if (r.spec.lattice_cells_per_cell > 0) {
    std::printf("%-32s   lattice pool %u cells, peak %u; queue %u, peak %u\n", "", r.lattice_cells,
                r.lattice_cells_peak, r.queue_capacity, r.queue_peak);
  }
  for (const Slices& s : r.slices) {
    std::printf("%-32s   step(%u): %zu slices, p50 %.1f us, p99 %.1f us, max %.1f us\n", "", s.n,
                s.count, s.p50_us, s.p99_us, s.max_us);
  }
  std::fflush(stdout);
}

void json_vec_stats(std::ostream& o, const char* name, const std::vector<double>& v, double scale) {
  o << "\"" << name << "\": " << median(v) * scale;
}

// limit_ms / limit_expansions / limit_ratio (first_ms / limit_ms), null
// for the full-cost modes (the baseline knows the plain cost only).
void json_limit(std::ostream& o, const Result& r) {
  if (!r.has_limit) {
    o << "\"limit_ms\": null, \"limit_expansions\": null, \"limit_ratio\": null";
    return;
  }
  const double lim = median(r.limit_s);
  json_vec_stats(o, "limit_ms", r.limit_s, 1e3);
  o << ", ";
  json_vec_stats(o, "limit_expansions", r.limit_exp, 1.0);
  o << ", \"limit_ratio\": " << (lim > 0 ? median(r.first_s) / lim : 0.0);
}

void write_json(const std::string& path, const std::vector<Result>& work,
                const std::vector<Result>& scaling, const Options& opt, double total_s) {
  std::ofstream o(path);
  o.precision(9);
  o << "{\n  \"machine\": {\"nproc\": " << std::thread::hardware_concurrency() << ", \"cpu\": \""
    << cpu_model() << "\", \"compiler\": \"" << __VERSION__ << "\"},\n";
  o << "  \"quick\": " << (opt.quick ? "true" : "false") << ", \"total_s\": " << total_s
    << ",\n  \"units\": \"times in ms unless named _us; medians over the repeats\",\n";
  auto emit = [&](const char* key, const std::vector<Result>& rs) {
    o << "  \"" << key << "\": [\n";
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const Result& r = rs[i];
      o << "    {\"name\": \"" << r.spec.name << "\", \"dim\": " << r.spec.dim << ", \"dims\": ["
        << r.spec.dims.width << ", " << r.spec.dims.height << ", " << r.spec.dims.depth
        << "], \"cells\": " << r.cells << ", \"density\": " << r.spec.density
        << ", \"corner_cutting\": " << (r.spec.corner_cutting ? "true" : "false")
        << ", \"mode\": \"" << mode_name(r.spec.mode) << "\", \"repeats\": " << r.spec.repeats
        << ", \"ok\": " << (r.ok ? "true" : "false") << ", \"error\": \"" << r.error
        << "\",\n     ";
      json_vec_stats(o, "first_ms", r.first_s, 1e3);
      o << ", ";
      json_vec_stats(o, "first_expansions", r.first_exp, 1.0);
      o << ", ";
      json_limit(o, r);
      const double fe = median(r.first_exp);
      const double ft = median(r.first_s);
      o << ", \"ns_per_expansion\": " << (fe > 0 ? ft / fe * 1e9 : 0.0)
        << ", \"ns_per_neighbour\": " << (fe > 0 ? ft / fe / r.neighbours * 1e9 : 0.0)
        << ", \"bytes_per_cell\": " << r.bytes_per_cell << ", \"arena_bytes\": " << r.arena_bytes
        << ", \"queue_high_water\": " << r.queue_high_water
        << ", \"queue_capacity\": " << r.queue_capacity << ", \"queue_peak\": " << r.queue_peak
        << ", \"lattice_cells\": " << r.lattice_cells
        << ", \"lattice_cells_peak\": " << r.lattice_cells_peak
        << ", \"path_cost\": " << r.path_cost << ", \"path_cells\": " << r.path_cells
        << ", \"max_rel_cost_diff\": " << r.max_rel_diff << ",\n     \"replans\": {";
      bool first = true;
      for (const Scenario& s : r.sc) {
        if (!s.ran) continue;
        if (!first) o << ", ";
        first = false;
        o << "\"" << s.name << "\": {";
        json_vec_stats(o, "update_ms", s.update_s, 1e3);
        o << ", ";
        json_vec_stats(o, "replan_ms", s.replan_s, 1e3);
        o << ", ";
        json_vec_stats(o, "replan_expansions", s.replan_exp, 1.0);
        o << ", ";
        json_vec_stats(o, "scratch_ms", s.scratch_s, 1e3);
        o << ", ";
        json_vec_stats(o, "scratch_expansions", s.scratch_exp, 1.0);
        const double rp = median(s.replan_s);
        o << ", \"speedup\": " << (rp > 0 ? median(s.scratch_s) / rp : 0.0)
          << ", \"repair_restarts\": " << s.repair_restarts << "}";
      }
      o << "},\n     \"slices\": [";
      for (std::size_t k = 0; k < r.slices.size(); ++k) {
        const Slices& s = r.slices[k];
        o << (k ? ", " : "") << "{\"n\": " << s.n << ", \"count\": " << s.count
          << ", \"p50_us\": " << s.p50_us << ", \"p99_us\": " << s.p99_us
          << ", \"max_us\": " << s.max_us << "}";
      }
      o << "]}" << (i + 1 < rs.size() ? "," : "") << "\n";
    }
    o << "  ]";
  };
  emit("workloads", work);
  o << ",\n";
  emit("scaling", scaling);
  o << "\n}\n";
}

// Largest square (2D) and cube (3D) whose plain-mode planner, default
// capacities, fits `budget` bytes: arena (bytes_required) plus the object.
template <int kDim>
int largest_fitting(std::size_t budget) {
  int lo = 1, hi = kDim == 2 ? 46000 : 1300;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    PlannerConfig cfg;
    cfg.dims = Dims{mid, mid, kDim == 3 ? mid : 1};
    const std::size_t need = GridPlanner<kDim>::bytes_required(cfg) + sizeof(GridPlanner<kDim>);
    if (need <= budget) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

void print_footprint() {
  std::printf("largest grid, plain mode, default capacities (bytes_required + sizeof planner):\n");
  for (std::size_t kib : {512U, 2048U}) {
    const int n2 = largest_fitting<2>(kib * 1024U);
    const int n3 = largest_fitting<3>(kib * 1024U);
    PlannerConfig c2, c3;
    c2.dims = Dims{n2, n2, 1};
    c3.dims = Dims{n3, n3, n3};
    std::printf("  %5zu KiB: 2D %dx%d (%zu B), 3D %d^3 (%zu B)\n", kib, n2, n2,
                GridPlanner<2>::bytes_required(c2) + sizeof(GridPlanner<2>), n3,
                GridPlanner<3>::bytes_required(c3) + sizeof(GridPlanner<3>));
  }
}

// The peer comparison (docs/performance.md): the maps other planners were
// measured on, each with one change (the vehicle ~10 moves on along the
// optimal path, a 6x6 box blocked across the path near its middle). Start
// (0, 0) and goal (n-1, n-1) on the random maps; the maze's start and goal
// are the last problem of its .scen. The optima are those listed with the
// maps (4 decimals, from an exact Dijkstra); NaN: not listed.
struct PeerProblem {
  const char* map;  ///< relative to the peers directory
  bool corner_cutting;
  Cell start, goal;  ///< goal.x < 0: (n-1, n-1)
  Cell box_lo, box_hi, new_start;
  double optimum, optimum_after;
};

std::vector<PeerProblem> peer_problems() {
  const Cell corner{0, 0, 0};
  const Cell far{-1, -1, 0};
  const double nan = std::nan("");
  return {
      {"random512-20-s42.map",
       true,
       corner,
       far,
       {250, 257, 0},
       {255, 262, 0},
       {10, 7, 0},
       746.0946,
       734.3667},
      {"random512-20-s42.map",
       false,
       corner,
       far,
       {242, 268, 0},
       {247, 273, 0},
       {9, 8, 0},
       814.0458,
       802.9037},
      {"random1024-5-s42.map",
       true,
       corner,
       far,
       {508, 512, 0},
       {513, 517, 0},
       {9, 10, 0},
       1454.9415,
       1441.7993},
      {"random1024-5-s42.map",
       false,
       corner,
       far,
       {495, 520, 0},
       {500, 525, 0},
       {8, 8, 0},
       1490.0887,
       1478.1892},
      {"random2048-20-s7.map",
       true,
       corner,
       far,
       {1023, 1023, 0},
       {1028, 1028, 0},
       {9, 8, 0},
       2975.1479,
       2962.8342},
      {"random2048-20-s7.map",
       false,
       corner,
       far,
       {1060, 990, 0},
       {1065, 995, 0},
       {9, 4, 0},
       3246.9528,
       3236.2960},
      // the listed change is for the no-corner-cutting path; the cutting run
      // reuses it (its optimum is checked against the limit A* only)
      {"../movingai/maze512-32-9.map",
       true,
       {373, 48, 0},
       {235, 236, 0},
       {456, 329, 0},
       {461, 334, 0},
       {383, 48, 0},
       nan,
       nan},
      {"../movingai/maze512-32-9.map",
       false,
       {373, 48, 0},
       {235, 236, 0},
       {456, 329, 0},
       {461, 334, 0},
       {383, 48, 0},
       3201.4470,
       3196.5180},
  };
}

struct PeerResult {
  std::string name;
  bool ok = true;
  std::string error;
  std::vector<double> first_s, replan_s, fresh_s, limit_s, limit_after_s;
  double first_exp = 0, replan_exp = 0, fresh_exp = 0, limit_exp = 0;
  double cost = 0, cost_after = 0;
};

// The peer runs are timed in this thread's CPU time: on a shared machine
// the wall clock also counts the time other jobs hold the core.
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double best(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

bool close_to(double a, double b, double rel) {
  return a == b || std::fabs(a - b) <= rel * std::max(1.0, std::fabs(b));
}

PeerResult run_peer(const std::string& dir, const PeerProblem& pp, int repeats) {
  PeerResult r;
  const std::string path = dir + "/" + pp.map;
  std::string base = pp.map;
  base = base.substr(base.rfind('/') + 1);
  r.name = base.substr(0, base.size() - 4) + (pp.corner_cutting ? "-cc" : "");
  Dims dims;
  std::vector<std::uint8_t> map;
  if (!read_movingai_map(path, dims, map)) {
    r.ok = false;
    r.error = "cannot read " + path;
    return r;
  }
  const Cell goal = pp.goal.x < 0 ? Cell{dims.width - 1, dims.height - 1, 0} : pp.goal;
  std::vector<std::uint8_t> changed = map;
  for (std::int32_t y = pp.box_lo.y; y <= pp.box_hi.y; ++y) {
    for (std::int32_t x = pp.box_lo.x; x <= pp.box_hi.x; ++x) {
      changed[static_cast<std::size_t>(y) * static_cast<std::size_t>(dims.width) +
              static_cast<std::size_t>(x)] = 1U;
    }
  }
  LimitAStar before, after;
  before.init(2, dims, pp.corner_cutting, map);
  after.init(2, dims, pp.corner_cutting, changed);
  PlannerConfig cfg;
  cfg.dims = dims;
  cfg.corner_cutting = pp.corner_cutting;
  using P = GridPlanner<2>;
  std::vector<std::uint8_t> memory(P::bytes_required(cfg));
  auto fail = [&](const std::string& why) {
    r.ok = false;
    if (r.error.empty()) r.error = why;
  };
  for (int rep = 0; rep < repeats; ++rep) {
    Arena arena(memory.data(), memory.size());
    auto planner = std::make_unique<P>();
    P& p = *planner;
    if (p.init(arena, cfg) != Status::kOk) {
      fail("init failed");
      return r;
    }
    for (std::int32_t y = 0; y < dims.height; ++y) {
      for (std::int32_t x = 0; x < dims.width; ++x) {
        if (map[static_cast<std::size_t>(y) * static_cast<std::size_t>(dims.width) +
                static_cast<std::size_t>(x)] != 0U)
          (void)p.set_blocked(Cell{x, y, 0}, true);
      }
    }
    double t0 = cpu_now();
    (void)p.set_goal(goal);
    (void)p.set_start(pp.start);
    Status st = p.plan();
    double t1 = cpu_now();
    r.first_s.push_back(t1 - t0);
    r.first_exp = static_cast<double>(p.stats().search.expansions);
    r.cost = p.start_cost();
    if (st != Status::kOk) fail(std::string("first plan: ") + status_name(st));
    std::uint64_t e0 = p.stats().search.expansions;
    (void)p.set_start(pp.new_start);
    (void)p.set_box(pp.box_lo, pp.box_hi, true);
    t0 = cpu_now();
    st = p.plan();
    t1 = cpu_now();
    r.replan_s.push_back(t1 - t0);
    r.replan_exp = static_cast<double>(p.stats().search.expansions - e0);
    r.cost_after = p.start_cost();
    if (st != Status::kOk) fail(std::string("replan: ") + status_name(st));
    e0 = p.stats().search.expansions;
    t0 = cpu_now();
    (void)p.set_goal(goal);  // restart on the changed map
    st = p.plan();
    t1 = cpu_now();
    r.fresh_s.push_back(t1 - t0);
    r.fresh_exp = static_cast<double>(p.stats().search.expansions - e0);
    if (st != Status::kOk || !close_to(p.start_cost(), r.cost_after, 1e-9))
      fail("fresh plan on the changed map differs from the replan");
    t0 = cpu_now();
    const double lim = before.plan(pp.start, goal);
    t1 = cpu_now();
    r.limit_s.push_back(t1 - t0);
    r.limit_exp = static_cast<double>(before.expansions());
    t0 = cpu_now();
    const double lim_after = after.plan(pp.new_start, goal);
    t1 = cpu_now();
    r.limit_after_s.push_back(t1 - t0);
    if (!close_to(lim, r.cost, 1e-9) || !close_to(lim_after, r.cost_after, 1e-9))
      fail("limit A* cost differs");
  }
  if (!std::isnan(pp.optimum) &&
      (std::fabs(r.cost - pp.optimum) > 1e-4 || std::fabs(r.cost_after - pp.optimum_after) > 1e-4))
    fail("cost differs from the listed optimum");
  return r;
}

int peers_command(const std::string& dir, const std::string& json, int repeats) {
  std::printf("machine: %u cores, %s; peer maps in %s, %d repeats (median, best; thread CPU ms)\n",
              std::thread::hardware_concurrency(), cpu_model().c_str(), dir.c_str(), repeats);
  std::printf("%-22s %15s %9s %15s %9s %15s %9s %9s %9s %12s %12s\n", "map", "first_ms",
              "first_exp", "replan_ms", "rep_exp", "fresh_ms", "fresh_exp", "limit_ms", "lim_aft",
              "cost", "cost_after");
  std::vector<PeerResult> rs;
  int failed = 0;
  for (const PeerProblem& pp : peer_problems()) {
    rs.push_back(run_peer(dir, pp, repeats));
    const PeerResult& r = rs.back();
    if (!r.ok) {
      ++failed;
      std::printf("%-22s FAILED: %s\n", r.name.c_str(), r.error.c_str());
      if (r.first_s.empty()) continue;
    }
    std::printf(
        "%-22s %7.2f %7.2f %9.0f %7.2f %7.2f %9.0f %7.2f %7.2f %9.0f %9.2f %9.2f %12.4f "
        "%12.4f\n",
        r.name.c_str(), median(r.first_s) * 1e3, best(r.first_s) * 1e3, r.first_exp,
        median(r.replan_s) * 1e3, best(r.replan_s) * 1e3, r.replan_exp, median(r.fresh_s) * 1e3,
        best(r.fresh_s) * 1e3, r.fresh_exp, median(r.limit_s) * 1e3, median(r.limit_after_s) * 1e3,
        r.cost, r.cost_after);
    std::fflush(stdout);
  }
  if (!json.empty()) {
    std::ofstream o(json);
    o.precision(9);
    o << "{\n  \"machine\": {\"nproc\": " << std::thread::hardware_concurrency() << ", \"cpu\": \""
      << cpu_model() << "\", \"compiler\": \"" << __VERSION__ << "\"},\n  \"repeats\": " << repeats
      << ",\n  \"units\": \"thread CPU time in ms; _ms medians, _best_ms minima over the "
         "repeats\",\n  \"peers\": [\n";
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const PeerResult& r = rs[i];
      o << "    {\"name\": \"" << r.name << "\", \"ok\": " << (r.ok ? "true" : "false")
        << ", \"error\": \"" << r.error << "\", \"first_ms\": " << median(r.first_s) * 1e3
        << ", \"first_best_ms\": " << best(r.first_s) * 1e3
        << ", \"first_expansions\": " << r.first_exp
        << ", \"replan_ms\": " << median(r.replan_s) * 1e3
        << ", \"replan_best_ms\": " << best(r.replan_s) * 1e3
        << ", \"replan_expansions\": " << r.replan_exp
        << ", \"fresh_ms\": " << median(r.fresh_s) * 1e3
        << ", \"fresh_expansions\": " << r.fresh_exp
        << ", \"limit_ms\": " << median(r.limit_s) * 1e3
        << ", \"limit_expansions\": " << r.limit_exp
        << ", \"limit_after_ms\": " << median(r.limit_after_s) * 1e3 << ", \"cost\": " << r.cost
        << ", \"cost_after\": " << r.cost_after << "}" << (i + 1 < rs.size() ? "," : "") << "\n";
    }
    o << "  ]\n}\n";
  }
  std::printf("\n%d failed\n", failed);
  return failed == 0 ? 0 : 1;
}

void usage() {
  std::printf(
      "usage: auvplan bench [--quick] [--json FILE] [--filter SUBSTR] [--repeats N]\n"
      "                     [--no-scaling | --scaling-only] [--movingai-dir DIR]\n"
      "                     [--restart-ratio R]\n"
      "       auvplan bench --footprint\n"
      "\n"
      "Times first plans and three kinds of replan on seeded random 2D/3D grids\n"
      "(and the Moving AI maze512-32-9 when found), each against a from-scratch\n"
      "plan of the changed map, then a scaling curve (docs/performance.md).\n"
      "\n"
      "  --quick          grids at 1/8 (2D) or 1/4 (3D) of the side, one repeat: the CI\n"
      "                   run; exits 1 unless every incremental path cost equals the\n"
      "                   from-scratch cost. Its time depends mostly on whether the\n"
      "                   Moving AI maze is found (it runs at full size, 512 x 512)\n"
      "                   and on the machine's load\n"
      "  --json FILE      also write every figure as JSON\n"
      "  --filter SUBSTR  only the workloads whose name contains SUBSTR (e.g.\n"
      "                   2d-512x512, lattice); skips the scaling curve\n"
      "  --repeats N      N repeats per workload instead of the defaults (5; 3 for\n"
      "                   maps over 1M cells and 3D lattice; medians are reported)\n"
      "  --no-scaling     skip the scaling curve\n"
      "  --restart-ratio R  PlannerConfig::replan_restart_ratio of the planners\n"
      "                   (default 0, the planner's default)\n"
      "  --scaling-only   only the scaling curve\n"
      "  --movingai-dir DIR  folder with maze512-32-9.map (default: %s);\n"
      "                   without it that workload is skipped with a note\n"
      "  --footprint      print the largest plain-mode grids that fit 512 KiB and\n"
      "                   2 MiB, and exit\n"
      "  -h, --help       this text\n"
      "\n"
      "Columns: first_ms first plan (set_goal + plan from nothing), ns/exp and\n"
      "ns/nbr its time per expansion and per neighbour, exp expansions, B/cell\n"
      "memory per cell, q_hw queue high-water mark. Replans, each timed on plan()\n"
      "after the change and compared with scr_ms, the same planner restarted on\n"
      "the changed map:\n"
      "  a  a block of 6 cells a side (6^2 or 6^3) appears on the path 10 cells ahead\n"
      "  b  the vehicle moves 10 cells along the path, then a block appears 10\n"
      "     cells ahead of it\n"
      "  c  50 random cells at least max(8, side/8) cells from the path flip\n"
      "     between free and blocked\n"
      "x = scr_ms / a_ms; maxrel the largest relative path-cost difference to\n"
      "the from-scratch plan (0 expected).\n",
      AUVPLAN_MOVINGAI_DEFAULT_DIR);
}

}  // namespace

int bench_command(const std::vector<std::string>& args) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_next = i + 1 < args.size();
    if (a == "--quick") {
      o.quick = true;
    } else if (a == "--json" && has_next) {
      o.json = args[++i];
    } else if (a == "--filter" && has_next) {
      o.filter = args[++i];
    } else if (a == "--repeats" && has_next) {
      o.repeats = std::atoi(args[++i].c_str());
    } else if (a == "--restart-ratio" && has_next) {
      o.restart_ratio = std::atof(args[++i].c_str());
    } else if (a == "--movingai-dir" && has_next) {
      o.movingai_dir = args[++i];
    } else if (a == "--peers") {
      o.peers = true;
      if (has_next && args[i + 1].rfind("--", 0) != 0) o.peers_dir = args[++i];
    } else if (a == "--footprint") {
      print_footprint();
      return 0;
    } else if (a == "--no-scaling") {
      o.scaling = false;
    } else if (a == "--scaling-only") {
      o.workloads = false;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      usage();
      return 2;
    }
  }
  if (o.peers) return peers_command(o.peers_dir, o.json, o.repeats > 0 ? o.repeats : 7);
  if (!o.filter.empty() && o.workloads) o.scaling = false;
  const double t_begin = now();
  std::printf("machine: %u cores, %s; %s\n", std::thread::hardware_concurrency(),
              cpu_model().c_str(), o.quick ? "quick mode (reduced sizes, 1 repeat)" : "full run");
  std::printf(
      "times: medians; first = set_goal + plan from nothing; a/b/c replans = plan() after\n"
      "the change (scr = the same planner restarted on the changed map; x = scr/a)\n"
      "a: a 6-cell block appears 10 cells ahead on the path; b: the vehicle moves 10 cells,\n"
      "then a block appears 10 cells ahead; c: 50 cells far from the path flip (--help)\n\n");
  int failed = 0;
  std::vector<Result> work, scaling;
  if (o.workloads) {
    print_header();
    for (Spec s : workload_set(o)) {
      s.restart_ratio = o.restart_ratio;
      work.push_back(run_spec(s));
      print_row(work.back());
      if (!work.back().ok) ++failed;
    }
  }
  if (o.scaling) {
    std::printf("\nscaling (plain, 20%% random, no corner cutting; replan = scenario a):\n");
    std::printf("%-28s %10s %10s %10s %6s %10s %10s\n", "workload", "cells", "first_ms", "limit_ms",
                "x_lim", "replan_ms", "ns/exp");
    for (const Spec& s : scaling_set(o)) {
      scaling.push_back(run_spec(s));
      const Result& r = scaling.back();
      if (!r.ok) {
        ++failed;
        std::printf("%-28s FAILED: %s\n", s.name.c_str(), r.error.c_str());
        continue;
      }
      const double f = median(r.first_s);
      const double lim = median(r.limit_s);
      std::printf("%-28s %10llu %10.2f %10.2f %6.2f %10.3f %10.1f\n", s.name.c_str(),
                  static_cast<unsigned long long>(r.cells), f * 1e3, lim * 1e3,
                  lim > 0 ? f / lim : 0.0, median(r.sc[0].replan_s) * 1e3,
                  f / median(r.first_exp) * 1e9);
      std::fflush(stdout);
    }
  }
  const double total = now() - t_begin;
  if (!o.json.empty()) write_json(o.json, work, scaling, o, total);
  std::printf("\n%d failed; total %.1f s\n", failed, total);
  return failed == 0 ? 0 : 1;
}

}  // namespace auvplan::bench
