// Randomised incremental planning against the reference Dijkstra: random
// maps (2D 8-connected and 3D 26-connected, corner cutting on and off), then
// a random sequence of changes (cells and boxes blocked and freed, the start
// moving along its path or jumping, new goals), replanning after each one,
// either in one plan() or in small step(k) slices. After every change the
// status, start_cost() and the extracted path must match the reference.
#include <cstdint>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner_checks.h"
#include "reference_dijkstra.h"
#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/grid_planner.h>

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan_test::RefCell;
using auvplan_test::RefMap;
using auvplan_test::Rng;

constexpr int kChangesPerInstance = 20;  // the brief asks for at least 10

template <int kDim>
class RandomRun {
 public:
  RandomRun(std::uint64_t seed, bool sliced) : rng_(seed), sliced_(sliced), map_(make_map(rng_)) {}

  /// Runs the whole instance; returns "" or the first failure with context.
  std::string run() {
    PlannerConfig cfg;
    cfg.dims = auvplan::Dims{map_.width(), map_.height(), map_.depth()};
    cfg.corner_cutting = map_.corner_cutting();
    memory_.resize(GridPlanner<kDim>::bytes_required(cfg));
    Arena arena(memory_.data(), memory_.size());
    if (planner_.init(arena, cfg) != Status::kOk) return "init failed";

    const double density = rng_.uniform() * 0.35;
    start_ = random_cell();
    goal_ = random_cell();
    const int mode = rng_.range(0, 2);
    // mode 0: map before goal and start; 1: map after them, before the first
    // plan; 2: plan on the empty map first, then the whole map as one change
    if (mode == 0) scatter(density);
    if (planner_.set_goal(auvplan_test::to_core(goal_)) != Status::kOk) return "set_goal failed";
    if (planner_.set_start(auvplan_test::to_core(start_)) != Status::kOk) {
      return "set_start failed";
    }
    if (mode == 2) {
      const std::string e = solve_and_check("empty map");
      if (!e.empty()) return e;
    }
    if (mode != 0) scatter(density);
    std::string e = solve_and_check("initial map");
    if (!e.empty()) return e;

    for (int change = 0; change < kChangesPerInstance; ++change) {
      const std::string what = apply_random_change();
      e = solve_and_check("change " + std::to_string(change) + " (" + what + ")");
      if (!e.empty()) return e;
    }
    return "";
  }

  std::string describe() const {
    std::ostringstream os;
    os << kDim << "D " << map_.width() << "x" << map_.height();
    if (kDim == 3) os << "x" << map_.depth();
    os << (map_.corner_cutting() ? " corner cutting" : " no corner cutting")
       << (sliced_ ? ", sliced" : ", plan()");
    return os.str();
  }

 private:
  // one draw per statement: the order of evaluation of arguments is unspecified
  static RefMap make_map(Rng& rng) {
    const int lo = kDim == 2 ? 5 : 4;
    const int hi = kDim == 2 ? 40 : 14;
    const int w = rng.range(lo, hi);
    const int h = rng.range(lo, hi);
    const int d = kDim == 3 ? rng.range(lo, hi) : 1;
    const bool corner_cutting = rng.chance(0.5);
    return RefMap(kDim, w, h, d, corner_cutting);
  }

  RefCell random_cell() {
    return RefCell{rng_.range(0, map_.width() - 1), rng_.range(0, map_.height() - 1),
                   rng_.range(0, map_.depth() - 1)};
  }

  RefCell random_free_cell() {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const RefCell c = random_cell();
      if (map_.free(c)) return c;
    }
    const RefCell c = random_cell();
    set_cell(c, false);
    return c;
  }

  void set_cell(const RefCell& c, bool blocked) {
    map_.set_blocked(c, blocked);
    (void)planner_.set_blocked(auvplan_test::to_core(c), blocked);
  }

  // Random blocks over the map, leaving the start and the goal free.
  void scatter(double density) {
    const auto cells = static_cast<int>(map_.cells());
    for (int i = 0; i < cells; ++i) {
      const RefCell c = map_.cell(static_cast<std::size_t>(i));
      if (c == start_ || c == goal_) continue;
      if (rng_.chance(density)) set_cell(c, true);
    }
  }

  // A cell or box change only (no start or goal move), for the middle of a
  // sliced replan.
  std::string apply_map_change() {
    const RefCell c = random_cell();
    if (c == start_ || c == goal_) return "none";
    const bool block = map_.free(c);
    set_cell(c, block);
    return block ? "block cell" : "free cell";
  }

  std::string apply_random_change() {
    const int kind = rng_.range(0, 99);
    if (kind < 25) {  // one cell, mostly not the start or goal
      RefCell c = random_cell();
      if (rng_.chance(0.04)) c = rng_.chance(0.5) ? start_ : goal_;
      const bool block = map_.free(c);
      set_cell(c, block);
      return block ? "block cell" : "free cell";
    }
    if (kind < 45) {  // a box, possibly reaching outside the grid
      const bool block = kind < 40;
      RefCell lo = random_cell();
      lo.x -= rng_.range(0, 1);
      lo.y -= rng_.range(0, 1);
      if (kDim == 3) lo.z -= rng_.range(0, 1);
      const RefCell hi{lo.x + rng_.range(0, 4), lo.y + rng_.range(0, 4),
                       kDim == 3 ? lo.z + rng_.range(0, 4) : 0};
      for (int z = lo.z; z <= hi.z; ++z) {
        for (int y = lo.y; y <= hi.y; ++y) {
          for (int x = lo.x; x <= hi.x; ++x) map_.set_blocked(RefCell{x, y, z}, block);
        }
      }
      const Status st =
          planner_.set_box(auvplan_test::to_core(lo), auvplan_test::to_core(hi), block);
      // boxes start inside or one cell before the grid: they miss it only
      // when they end before it
      const bool overlaps = hi.x >= 0 && hi.y >= 0 && hi.z >= 0;
      if (st != (overlaps ? Status::kOk : Status::kOutOfRange)) box_error_ = true;
      return block ? "block box" : "free box";
    }
    if (kind < 75 && last_ == Status::kOk && planner_.path_size() > 1) {
      // the vehicle advances along its path by one or several cells
      const int along = rng_.chance(0.5) ? 1 : rng_.range(2, 6);
      const auto last_index = static_cast<int>(planner_.path_size() - 1);
      const int k = along < last_index ? along : last_index;
      start_ = auvplan_test::to_ref(planner_.path_cell(static_cast<std::uint32_t>(k)));
      (void)planner_.set_start(auvplan_test::to_core(start_));
      return "start +" + std::to_string(k) + " along the path";
    }
    if (kind < 85) {
      start_ = random_free_cell();
      (void)planner_.set_start(auvplan_test::to_core(start_));
      return "start jumps";
    }
    if (kind < 90) {
      goal_ = random_cell();
      (void)planner_.set_goal(auvplan_test::to_core(goal_));
      return "new goal";
    }
    const int n = rng_.range(2, 10);  // a burst of cell changes, one replan
    for (int i = 0; i < n; ++i) {
      const RefCell c = random_cell();
      if (c == start_ || c == goal_) continue;
      set_cell(c, map_.free(c));
    }
    return "burst of cells";
  }

  Status solve() {
    if (!sliced_) return planner_.plan();
    Status st = Status::kInProgress;
    // tiny budgets (1, 2, 7) or up to 50; every step's work within its budget
    static constexpr std::uint32_t kTiny[] = {1, 2, 7};
    const bool tiny = rng_.chance(0.5);
    const std::uint64_t max_slices = 400U * map_.cells() * 26U + 1000U;
    int interleaved = 0;
    for (std::uint64_t i = 0; i < max_slices && st == Status::kInProgress; ++i) {
      const auto k = tiny ? kTiny[rng_.range(0, 2)] : static_cast<std::uint32_t>(rng_.range(1, 50));
      st = planner_.step(k);
      if (planner_.stats().search.last_step_expansions > k ||
          planner_.stats().search.last_step_work > k) {
        slice_overrun_ = true;
        overrun_status_ = st;
      }
      // now and then a change arrives between two slices of a replan
      if (st == Status::kInProgress && interleaved < 3 && rng_.chance(0.02)) {
        ++interleaved;
        (void)apply_map_change();
      }
    }
    return st;
  }

  std::string solve_and_check(const std::string& what) {
    if (box_error_) return what + ": set_box returned the wrong status";
    last_ = solve();
    if (slice_overrun_) {
      return what + ": step(k) did more than k units of work (stats().search.last_step_work, " +
             "status " + auvplan::status_name(overrun_status_) + ")";
    }
    std::string e = auvplan_test::check_result(planner_, last_, map_, start_, goal_);
    if (e.empty() && last_ == Status::kOk) {
      // a consistent planner has nothing left to do
      const Status again = planner_.step(1);
      if (again != Status::kOk || planner_.stats().search.last_step_expansions != 0) {
        e = std::string("step(1) after a consistent plan returned ") + auvplan::status_name(again);
      }
    }
    if (e.empty()) return "";
    return what + ": " + e + " [start " + auvplan_test::str(start_) + ", goal " +
           auvplan_test::str(goal_) + "]";
  }

  Rng rng_;
  bool sliced_;
  RefMap map_;
  std::vector<std::uint8_t> memory_;
  GridPlanner<kDim> planner_;
  RefCell start_;
  RefCell goal_;
  Status last_ = Status::kInProgress;
  bool box_error_ = false;
  bool slice_overrun_ = false;
  Status overrun_status_ = Status::kOk;
};

// Instances are split into shards so that CTest can run them in parallel.
struct Shard {
  int dim;
  int first;
  int count;
};
void PrintTo(const Shard& s, std::ostream* os) {
  *os << s.dim << "D instances " << s.first << ".." << s.first + s.count - 1;
}

class PlannerRandom : public ::testing::TestWithParam<Shard> {};

std::string shard_name(const ::testing::TestParamInfo<Shard>& param) {
  return "shard" + std::to_string(param.index);
}

template <int kDim>
void run_shard(const Shard& shard) {
  int failures = 0;
  for (int i = shard.first; i < shard.first + shard.count && failures < 10; ++i) {
    const std::uint64_t seed = 0xA0F1A4ULL * 1000003ULL + static_cast<std::uint64_t>(kDim) * 7919U +
                               static_cast<std::uint64_t>(i);
    const bool sliced = i % 3 == 1;  // a third of the instances plan in slices
    RandomRun<kDim> run(seed, sliced);
    const std::string e = run.run();
    if (!e.empty()) {
      ++failures;
      ADD_FAILURE() << "instance " << i << " (seed " << seed << ", " << run.describe()
                    << "): " << e;
    }
  }
}

TEST_P(PlannerRandom, MatchesReferenceDijkstra) {
  const Shard& s = GetParam();
  if (s.dim == 2) {
    run_shard<2>(s);
  } else {
    run_shard<3>(s);
  }
}

// 520 planar and 200 volumetric instances, 20 changes each.
INSTANTIATE_TEST_SUITE_P(Planar, PlannerRandom,
                         ::testing::Values(Shard{2, 0, 130}, Shard{2, 130, 130}, Shard{2, 260, 130},
                                           Shard{2, 390, 130}),
                         shard_name);
INSTANTIATE_TEST_SUITE_P(Volumetric, PlannerRandom,
                         ::testing::Values(Shard{3, 0, 50}, Shard{3, 50, 50}, Shard{3, 100, 50},
                                           Shard{3, 150, 50}),
                         shard_name);

}  // namespace
