// Regression tests for the node's real-time findings: each one drove the
// old node (one 64-entry FIFO for every message, a fixed cost per changed
// cell, a whole-grid clear walk, a restart per uniform current frame, tick
// time as the receive time) into the reported failure. They use only the
// node's public calls and NodeConfig fields that the old node also had.
#include <auvplan/node/planner_node.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "node_fakes.h"

namespace auvplan::node {
namespace {

using testing::CountingLog;
using testing::FakeCanBus;
using testing::FakeClock;

using Planner3 = GridPlanner<3, CostModel<3>, false>;
using Planner2 = GridPlanner<2, CostModel<2>, false>;

template <class P, std::size_t kQ = 64>
struct RealtimeRig {
  using Node = PlannerNode<P, kQ>;

  explicit RealtimeRig(Dims dims, NodeConfig cfg = NodeConfig{}, CostParams cp = CostParams{}) {
    PlannerConfig pc;
    pc.dims = dims;
    mem.resize(P::bytes_required(pc, cp));
    Arena arena(mem.data(), mem.size());
    EXPECT_EQ(planner.init(arena, pc, cp), Status::kOk);
    node = std::make_unique<Node>(bus, clock, log, planner, cfg);
    node_mem.resize(Node::bytes_required(planner));
    Arena na(node_mem.data(), node_mem.size());
    EXPECT_EQ(node->init(na), Status::kOk);
  }

  template <class Msg>
  void inject(Msg m, MessageKind k, std::uint64_t t_ns = 0) {
    m.counter = static_cast<std::uint8_t>(counters[static_cast<int>(k)]++ % 16U);
    hal::CanFrame f;
    ASSERT_EQ(encode(m, f), EncodeStatus::kOk);
    ASSERT_TRUE(bus.inject(f, t_ns));
  }
  static CanCell cc(Cell c) {
    return CanCell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                   static_cast<std::uint16_t>(c.z)};
  }
  void goal(Cell c) { inject(GoalMsg{cc(c), 0}, MessageKind::kGoal); }
  void position(Cell c, std::uint64_t t_ns = 0) {
    VehiclePositionMsg m;
    m.cell = cc(c);
    inject(m, MessageKind::kVehiclePosition, t_ns);
  }
  void obstacle(Cell lo, Cell hi, bool appear = true) {
    ObstacleReportMsg m;
    m.min = cc(lo);
    m.max = cc(hi);
    m.action = appear ? ObstacleAction::kAppear : ObstacleAction::kClear;
    inject(m, MessageKind::kObstacleReport);
  }
  void command(CommandType c) { inject(CommandMsg{c, 0}, MessageKind::kCommand); }
  void uniform_current(float u, float v) {
    CurrentMeasurementMsg m;
    m.u_m_s = u;
    m.v_m_s = v;
    m.scope = CurrentScope::kUniform;
    inject(m, MessageKind::kCurrentMeasurement);
  }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      node->tick();
      clock.advance_ms(10);
    }
  }
  // Ticks (with a fresh position every 10) until path_valid; the count.
  int ticks_to_path_valid(const Cell& at, int max_ticks, void (*extra)(RealtimeRig&) = nullptr) {
    for (int i = 1; i <= max_ticks; ++i) {
      if (i % 10 == 0) position(at);
      if (extra != nullptr) extra(*this);
      tick();
      if (node->state() == PlannerState::kPathValid) return i;
    }
    return -1;
  }

  FakeCanBus bus;
  FakeClock clock;
  CountingLog log;
  P planner;
  std::vector<std::uint8_t> mem;
  std::vector<std::uint8_t> node_mem;
  std::unique_ptr<Node> node;
  unsigned counters[kMessageKindCount] = {};
};

// Old node: Goal and Command shared the 64-entry FIFO with obstacle
// reports, so a burst of reports dropped them.
TEST(NodeRealtime, FullObstacleFifoNeverDropsGoalOrCommand) {
  RealtimeRig<Planner3, 8> r(Dims{24, 24, 8});
  r.goal({20, 20, 4});
  r.position({2, 2, 4});
  ASSERT_GT(r.ticks_to_path_valid({2, 2, 4}, 500), 0);
  const std::uint16_t first = r.node->plan_id();
  // a burst: a big box (many ticks of work), then more reports than the
  // FIFO holds, then a new goal and a replan, all read in one tick
  r.obstacle({0, 10, 0}, {12, 12, 7});
  for (int i = 0; i < 20; ++i) r.obstacle({14 + i % 6, 2, 0}, {14 + i % 6, 2, 0});
  r.goal({3, 20, 2});
  r.command(CommandType::kReplan);
  r.tick();
  for (int i = 0; i < 3000 && r.node->state() != PlannerState::kPathValid; ++i) {
    if (i % 10 == 0) r.position({2, 2, 4});
    r.tick();
  }
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  for (int i = 0; i < 50; ++i) r.tick();  // let the publication finish
  ASSERT_GT(r.node->plan_id(), first);
  ASSERT_GT(r.node->published_size(), 0U);
  const Cell end = r.node->published_cell(r.node->published_size() - 1U);
  EXPECT_EQ(end, (Cell{3, 20, 2})) << "the Goal frame after the burst was lost";
  EXPECT_EQ(r.planner.grid().at(Cell{12, 12, 7}), Occupancy::kBlocked);
}

// Old node: every uniform CurrentMeasurement restarted the search, changed
// or not; one per tick kept the node from ever publishing.
TEST(NodeRealtime, UnchangedUniformCurrentChangesNothing) {
  CostParams cp;
  cp.model = CurrentModel::kEnergy;
  cp.a = 1.0;
  cp.uniform_current = Vec3(0.5, -0.25, 0.0);
  auto flood = [](RealtimeRig<Planner3>& rig) { rig.uniform_current(0.5F, -0.25F); };
  RealtimeRig<Planner3> quiet(Dims{48, 48, 8}, NodeConfig{}, cp);
  RealtimeRig<Planner3> noisy(Dims{48, 48, 8}, NodeConfig{}, cp);
  for (RealtimeRig<Planner3>* r : {&quiet, &noisy}) {
    r->goal({45, 40, 6});
    r->position({1, 2, 1});
  }
  const int t_quiet = quiet.ticks_to_path_valid({1, 2, 1}, 2000);
  const int t_noisy = noisy.ticks_to_path_valid({1, 2, 1}, 2000, flood);
  ASSERT_GT(t_quiet, 0);
  EXPECT_EQ(t_noisy, t_quiet) << "an unchanged current delayed the plan";
  // and once valid, the same value every tick keeps it valid with no work
  const std::uint64_t expansions = noisy.node->stats().expansions;
  for (int i = 0; i < 200; ++i) {
    flood(noisy);
    if (i % 10 == 0) noisy.position({1, 2, 1});
    noisy.tick();
    ASSERT_EQ(noisy.node->state(), PlannerState::kPathValid) << "tick " << i;
  }
  EXPECT_EQ(noisy.node->stats().expansions, expansions);
}

// Old node: Command clear walked every cell of the grid (1 unit each), so
// on a large grid it took tens of ticks, or one huge tick with a big budget.
TEST(NodeRealtime, ClearWalksOnlyTheReportedBoxes) {
  RealtimeRig<Planner2> r(Dims{256, 256, 1});
  r.goal({250, 5, 0});
  r.position({5, 5, 0});
  ASSERT_GT(r.ticks_to_path_valid({5, 5, 0}, 500), 0);
  r.obstacle({200, 200, 0}, {201, 201, 0});
  r.tick(3);
  ASSERT_EQ(r.planner.grid().at(Cell{201, 201, 0}), Occupancy::kBlocked);
  r.command(CommandType::kClear);
  r.tick(2);
  EXPECT_EQ(r.planner.grid().at(Cell{200, 200, 0}), Occupancy::kFree);
  EXPECT_EQ(r.planner.grid().at(Cell{201, 201, 0}), Occupancy::kFree);
  EXPECT_FALSE(r.node->box_in_progress()) << "clear still walking the grid";
}

// Old node: the receive time was the tick time, so a backlog of old
// positions (stamped seconds ago by the kernel) looked fresh.
TEST(NodeRealtime, StalenessUsesTheReceiveTimestamps) {
  RealtimeRig<Planner3> r(Dims{16, 16, 4});
  r.clock.set_ns(100000000000ULL);  // 100 s: room for stamps in the past
  r.goal({14, 12, 2});
  r.position({1, 2, 1});
  ASSERT_GT(r.ticks_to_path_valid({1, 2, 1}, 500), 0);
  r.tick(20);
  ASSERT_EQ(r.node->state(), PlannerState::kPathValid);
  // from now on every position read was received 3 s earlier (a reader that
  // lags): once the last fresh one is older than the 2 s timeout, stale
  for (int i = 0; i < 250; ++i) {
    r.position({1, 2, 1}, r.clock.now_ns() - 3000000000ULL);
    r.tick();
  }
  EXPECT_EQ(r.node->state(), PlannerState::kInputStale);
  r.position({1, 2, 1}, r.clock.now_ns());
  r.tick();
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
}

// Edge-cost evaluations, counted: the real work of a change (re-deriving
// the vertices around it) and of a search.
std::uint64_t g_edges = 0;
template <int kDim>
struct CountingCost : CostModel<kDim> {
  double edge(std::uint32_t from, std::uint32_t to, int d) const noexcept {
    ++g_edges;
    return CostModel<kDim>::edge(from, to, d);
  }
};

// Old node: every changed cell cost a fixed 64 units whatever r_max and the
// dimension, and 16 changes went into each tick, each re-deriving the
// (2 r_max + 3)^3 vertices around it at once: at r_max 4 in 3D, ~0.5 M edge
// costs in a tick whose budget is 2000 expansions (~52 k edges). The tick's
// real work must follow its budget (measured: <= 50 k edge costs per tick
// at r_max 1, 4 and 8; the old node 35 k, 191 k and 739 k).
TEST(NodeRealtime, TickWorkFollowsTheBudgetWhateverRmax) {
  using Counted = GridPlanner<3, CountingCost<3>, false>;
  for (const double r_max : {1.0, 4.0, 8.0}) {
    CostParams cp;
    cp.c = 0.5;
    cp.r_max = r_max;
    RealtimeRig<Counted> r(Dims{32, 32, 12}, NodeConfig{}, cp);
    r.goal({29, 29, 6});
    r.position({2, 2, 6});
    ASSERT_GT(r.ticks_to_path_valid({2, 2, 6}, 5000), 0);
    r.obstacle({12, 12, 2}, {19, 15, 9});  // 256 cells on the way
    std::uint64_t worst = 0;
    for (int i = 0; i < 3000; ++i) {
      if (i % 10 == 0) r.position({2, 2, 6});
      const std::uint64_t before = g_edges;
      r.tick();
      worst = std::max(worst, g_edges - before);
      if (i > 10 && r.node->state() == PlannerState::kPathValid && !r.node->box_in_progress())
        break;
    }
    EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
    const std::uint64_t budget_edges = 2000U * 26U;
    EXPECT_LE(worst, 2U * budget_edges) << "r_max " << r_max << ": " << worst << " edge costs";
  }
}

}  // namespace
}  // namespace auvplan::node
