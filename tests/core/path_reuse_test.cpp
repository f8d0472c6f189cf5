// Path extraction with suffix reuse (PlannerConfig::reuse_path_suffix)
// against the same planner extracting every cell: two planners get the same
// map, changes and moves (discoveries around the vehicle as in a sensor
// mission, random cells and boxes elsewhere, moves along the path and
// jumps), and after every replan their status, cost and path must be
// identical, cell for cell. Plans run in one plan() or in step(k) slices of
// 1, 2 and 7 units (never over budget), with changes arriving between
// slices. The costs themselves are checked against Dijkstra by the random
// planner tests; this checks that reuse never changes an answer.
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "owned_planner.h"
#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

namespace path_reuse_test {

using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan_test::Owned;  // owned_planner.h
using auvplan_test::Rng;

template <int kDim, class Cost>
class ReuseRun {
 public:
  using P = GridPlanner<kDim, Cost>;
  ReuseRun(std::uint64_t seed, const typename P::CostParams& params)
      : rng_(seed), params_(params) {}

  // "" or the first difference, with context; reused counts copied cells.
  std::string run(std::uint64_t& reused) {
    const int n = kDim == 2 ? rng_.range(12, 40) : rng_.range(8, 16);
    dims_ = Dims{n, rng_.range(8, n), kDim == 3 ? rng_.range(4, 12) : 1};
    PlannerConfig cfg;
    cfg.dims = dims_;
    cfg.corner_cutting = rng_.chance(0.3);
    cfg.reuse_path_suffix = true;
    if (a_.init(cfg, params_) != Status::kOk) return "init (reuse) failed";
    cfg.reuse_path_suffix = false;
    if (b_.init(cfg, params_) != Status::kOk) return "init (no reuse) failed";
    const double density = rng_.uniform() * 0.3;
    for (int z = 0; z < dims_.depth; ++z)
      for (int y = 0; y < dims_.height; ++y)
        for (int x = 0; x < dims_.width; ++x)
          if (rng_.chance(density)) block(Cell{x, y, z}, true);
    // walls with gaps make detours; opening and closing the gaps far from
    // the path moves it (g falls or rises there without any change near it)
    const int walls = rng_.range(0, 4);
    for (int k = 0; k < walls; ++k) {
      const bool across = rng_.chance(0.5);
      const int len = across ? dims_.width : dims_.height;
      const int at = across ? rng_.range(1, dims_.height - 2) : rng_.range(1, dims_.width - 2);
      for (int t = rng_.range(0, len / 4); t < len - rng_.range(0, len / 4); ++t) {
        for (int z = 0; z < dims_.depth; ++z) {
          const Cell c = across ? Cell{t, at, z} : Cell{at, t, z};
          block(c, true);
          wall_.push_back(c);
        }
      }
    }
    start_ = random_cell();
    goal_ = random_cell();
    block(start_, false);
    block(goal_, false);
    for (P* p : {a_.p.get(), b_.p.get()}) {
      if (p->set_goal(goal_) != Status::kOk || p->set_start(start_) != Status::kOk) {
        return "set_goal / set_start failed";
      }
    }
    std::string err = plan_both("first plan");
    if (!err.empty()) return err;
    for (int round = 0; round < 40; ++round) {
      std::ostringstream what;
      what << "round " << round;
      const int kind = rng_.range(0, 11);
      if (kind <= 5) {
        // move one cell along the path, then discover cells around it
        if (a_.p->path_size() >= 2U) {
          start_ = a_.p->path_cell(1);
          for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_start(start_);
        }
        const int r = rng_.range(1, 4);
        const int count = rng_.range(0, 6);
        for (int k = 0; k < count; ++k) {
          const Cell c{start_.x + rng_.range(-r, r), start_.y + rng_.range(-r, r),
                       kDim == 3 ? start_.z + rng_.range(-r, r) : 0};
          if (inside(c) && c != start_ && c != goal_) block(c, rng_.chance(0.7));
        }
      } else if (kind <= 7) {
        // a change anywhere, cell or box, blocked or freed
        const Cell c = random_cell();
        const Cell e{c.x + rng_.range(0, 3), c.y + rng_.range(0, 3),
                     kDim == 3 ? c.z + rng_.range(0, 3) : 0};
        const bool blocked = rng_.chance(0.5);
        for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_box(c, e, blocked);
        for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_box(start_, start_, false);
        for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_box(goal_, goal_, false);
      } else if (kind >= 10) {
        // open or close a gap in a wall
        if (!wall_.empty()) {
          const Cell c =
              wall_[static_cast<std::size_t>(rng_.range(0, static_cast<int>(wall_.size()) - 1))];
          const Cell e{c.x + 1, c.y + 1, kDim == 3 ? c.z + 1 : 0};
          const bool blocked = rng_.chance(0.5);
          for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_box(c, e, blocked);
          for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_box(start_, start_, false);
          for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_box(goal_, goal_, false);
        }
      } else if (kind == 8) {
        start_ = random_cell();  // a jump
        block(start_, false);
        for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_start(start_);
      } else {
        goal_ = random_cell();  // a new goal: a restart
        block(goal_, false);
        for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_goal(goal_);
      }
      err = plan_both(what.str());
      if (!err.empty()) return err;
    }
    reused = a_.p->stats().path_reused;
    if (b_.p->stats().path_reused != 0U) return "the planner without reuse reused";
    return "";
  }

 private:
  Cell random_cell() {
    return Cell{rng_.range(0, dims_.width - 1), rng_.range(0, dims_.height - 1),
                kDim == 3 ? rng_.range(0, dims_.depth - 1) : 0};
  }
  bool inside(const Cell& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < dims_.width && c.y < dims_.height &&
           c.z < dims_.depth;
  }
  void block(const Cell& c, bool blocked) {
    for (P* p : {a_.p.get(), b_.p.get()}) (void)p->set_blocked(c, blocked);
  }

  // Plans both (the one with reuse sliced or not, a change between slices
  // now and then), then compares.
  std::string plan_both(const std::string& what) {
    P& a = *a_.p;
    P& b = *b_.p;
    Status sa = Status::kInProgress;
    const int mode = rng_.range(0, 3);
    const std::uint32_t budget = mode == 0 ? 0U : (mode == 1 ? 1U : (mode == 2 ? 2U : 7U));
    if (budget == 0U) {
      sa = a.plan();
    } else {
      for (int k = 0; k < 1000000 && sa == Status::kInProgress; ++k) {
        sa = a.step(budget);
        if (a.stats().search.last_step_work > budget) return what + ": a step went over budget";
        if (sa == Status::kInProgress && rng_.chance(0.01)) {
          // a discovery between slices: both planners learn it
          const Cell c{start_.x + rng_.range(-2, 2), start_.y + rng_.range(-2, 2),
                       kDim == 3 ? start_.z + rng_.range(-2, 2) : 0};
          if (inside(c) && c != start_ && c != goal_) block(c, true);
        }
      }
    }
    const Status sb = b.plan();
    std::ostringstream os;
    os << what << ": ";
    if (sa != sb) {
      os << "status " << static_cast<int>(sa) << " vs " << static_cast<int>(sb);
      return os.str();
    }
    if (sa != Status::kOk) return "";
    if (a.start_cost() != b.start_cost()) {
      os << "cost " << a.start_cost() << " vs " << b.start_cost();
      return os.str();
    }
    if (a.path_size() != b.path_size()) {
      os << "path length " << a.path_size() << " vs " << b.path_size();
      return os.str();
    }
    for (std::uint32_t k = 0; k < a.path_size(); ++k) {
      if (a.path_index(k) != b.path_index(k)) {
        os << "paths differ at cell " << k << " of " << a.path_size();
        return os.str();
      }
    }
    return "";
  }

  Rng rng_;
  typename P::CostParams params_;
  Dims dims_{};
  Owned<P> a_;
  Owned<P> b_;
  Cell start_{};
  Cell goal_{};
  std::vector<Cell> wall_;
};

template <int kDim, class Cost>
void check_seeds(const typename GridPlanner<kDim, Cost>::CostParams& params, std::uint64_t base) {
  std::uint64_t reused = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    ReuseRun<kDim, Cost> run(base + seed, params);
    std::uint64_t r = 0;
    const std::string err = run.run(r);
    ASSERT_EQ(err, "") << "seed " << base + seed;
    reused += r;
  }
  EXPECT_GT(reused, 0U);  // the reuse was exercised
}

TEST(PathReuse, SameAsFullExtraction2D) { check_seeds<2, auvplan::LengthCost<2>>({}, 1000); }
TEST(PathReuse, SameAsFullExtraction3D) { check_seeds<3, auvplan::LengthCost<3>>({}, 2000); }
TEST(PathReuse, SameAsFullExtractionWithThreat2D) {
  CostParams params;
  params.c = 0.5;
  params.r_min = 0.0;
  params.r_max = 3.0;
  check_seeds<2, CostModel<2>>(params, 3000);
}
TEST(PathReuse, SameAsFullExtractionWithThreat3D) {
  CostParams params;
  params.c = 0.5;
  params.r_min = 0.0;
  params.r_max = 2.0;
  check_seeds<3, CostModel<3>>(params, 4000);
}

}  // namespace path_reuse_test
