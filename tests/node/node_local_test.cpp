// VehiclePositionLocal / GoalLocal through the node: local metres are
// rounded to the nearest cell centre with NodeConfig::geo and then handled
// exactly like VehiclePosition / Goal. Checked against a brute-force
// nearest-centre reference and against a second node fed the equivalent
// cell frames (the whole TX stream must be identical), on several
// georeferences (non-unit cell sizes, 2D and 3D); plus the rejections.
#include <auvplan/node/planner_node.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "node_fakes.h"

// Named (not anonymous) so that a unity build with the other node tests
// cannot mix up helpers of the same name.
namespace auvplan::node::node_local_test {

using testing::CountingLog;
using testing::FakeCanBus;
using testing::FakeClock;

template <class P>
struct LocalRig {
  using Node = PlannerNode<P>;

  LocalRig(Dims dims, const NodeConfig& cfg, const CostParams& cp,
           const std::vector<std::pair<Cell, Cell>>& boxes) {
    PlannerConfig pc;
    pc.dims = dims;
    mem.resize(P::bytes_required(pc, cp));
    Arena arena(mem.data(), mem.size());
    EXPECT_EQ(planner.init(arena, pc, cp), Status::kOk);
    for (const auto& b : boxes) EXPECT_EQ(planner.set_box(b.first, b.second, true), Status::kOk);
    node = std::make_unique<Node>(bus, clock, log, planner, cfg);
    node_mem.resize(Node::bytes_required(planner));
    Arena na(node_mem.data(), node_mem.size());
    init_status = node->init(na);
  }

  template <class Msg>
  void send(Msg m, MessageKind k) {
    m.counter = static_cast<std::uint8_t>(counters[static_cast<int>(k)]++ % 16U);
    hal::CanFrame f;
    ASSERT_EQ(encode(m, f), EncodeStatus::kOk);
    ASSERT_TRUE(bus.inject(f));
  }

  void tick(int n) {
    for (int i = 0; i < n; ++i) {
      node->tick();
      clock.advance_ms(10);
    }
  }

  FakeCanBus bus;
  FakeClock clock;
  CountingLog log;
  P planner;
  std::vector<std::uint8_t> mem;
  std::vector<std::uint8_t> node_mem;
  std::unique_ptr<Node> node;
  Status init_status = Status::kOk;
  unsigned counters[kMessageKindCount] = {};
};

CanCell to_can(const Cell& c) {
  return CanCell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                 static_cast<std::uint16_t>(c.z)};
}

NodeConfig geo_config(double cell_size, double depth_step, double z0_depth) {
  NodeConfig cfg;
  cfg.geo = NodeGeo{true, cell_size, depth_step, z0_depth};
  return cfg;
}

// Reference: the index whose centre (i * step) is nearest to v, a tie to
// the larger index, searched over [-2, n + 1]; -1 when not in [0, n).
int nearest_centre(double v, double step, int n) {
  int best = -2;
  double best_d = std::fabs(v - best * step);
  for (int i = -1; i <= n + 1; ++i) {
    const double d = std::fabs(v - i * step);
    if (d <= best_d) {  // <=: ties go to the larger index
      best = i;
      best_d = d;
    }
  }
  return best >= 0 && best < n ? best : -1;
}

// Reference course -> move: the nearest of the 8 compass directions.
void course_move(double course_deg, std::int8_t& dx, std::int8_t& dy) {
  int best = 0;
  double best_d = 1e9;
  for (int k = 0; k < 8; ++k) {
    double d = std::fabs(course_deg - 45.0 * k);
    d = std::fmin(d, 360.0 - d);
    if (d < best_d) {
      best = k;
      best_d = d;
    }
  }
  const double a = 45.0 * best * std::acos(-1.0) / 180.0;
  dx = static_cast<std::int8_t>(std::lround(std::sin(a)));  // east
  dy = static_cast<std::int8_t>(std::lround(std::cos(a)));  // north
}

TEST(NodeLocal, LocalToCellMatchesBruteForceNearestCentre) {
  std::mt19937 rng(99);
  const double sizes[] = {0.25, 0.3, 1.0, 2.5, 7.0, 37.5, 100.0};
  const Dims dims{40, 30, 12};
  int inside = 0;
  int ties = 0;
  auto exact = [](double v) { return std::floor(v * 1024.0) == v * 1024.0; };
  for (const double cs : sizes) {
    for (const double step : {0.5, 0.7, 3.0}) {
      const NodeGeo geo{true, cs, step, 12.25};
      std::uniform_real_distribution<double> ex(-2.0 * cs, (dims.width + 1) * cs);
      std::uniform_real_distribution<double> ny(-2.0 * cs, (dims.height + 1) * cs);
      std::uniform_real_distribution<double> dz(0.0, 12.25 + (dims.depth + 1) * step);
      std::uniform_int_distribution<int> pick(-2, 40);
      for (int i = 0; i < 3000; ++i) {
        double e = ex(rng);
        double n = ny(rng);
        double d = dz(rng);
        // Exactly on a boundary, for sizes with a short binary expansion
        // (then every product and quotient below is exact; for 0.3 or 0.7
        // a "boundary" is only one to within an ulp, and either side is right).
        if (i % 4 == 0 && exact(cs)) {
          e = (pick(rng) + 0.5) * cs;
          n = (pick(rng) + 0.5) * cs;
          ++ties;
        }
        if (i % 4 == 0 && exact(step)) {
          d = 12.25 + (pick(rng) % 14 + 0.5) * step;
          ++ties;
        }
        for (const int dim : {2, 3}) {
          const int rx = nearest_centre(e, cs, dims.width);
          const int ry = nearest_centre(n, cs, dims.height);
          const int rz = dim == 2 ? 0 : nearest_centre(d - 12.25, step, dims.depth);
          Cell c{-7, -7, -7};
          const bool ok = local_to_cell(geo, dims, dim, e, n, d, c);
          ASSERT_EQ(ok, rx >= 0 && ry >= 0 && rz >= 0)
              << "cs " << cs << " e " << e << " n " << n << " d " << d << " dim " << dim;
          if (ok) {
            ++inside;
            EXPECT_EQ(c, (Cell{rx, ry, rz})) << "cs " << cs << " e " << e << " n " << n;
          } else {
            EXPECT_EQ(c, (Cell{-7, -7, -7}));  // untouched
          }
        }
      }
    }
  }
  EXPECT_GT(inside, 10000);
  EXPECT_GT(ties, 10000);
  // Ties for a binary cell size: a boundary point goes east/north/deeper.
  Cell c;
  ASSERT_TRUE(local_to_cell(NodeGeo{true, 2.5, 2.0, 10.0}, dims, 3, 1.25, 3.75, 13.0, c));
  EXPECT_EQ(c, (Cell{1, 2, 2}));
  ASSERT_TRUE(local_to_cell(NodeGeo{true, 2.5, 2.0, 10.0}, dims, 3, -1.25, 0.0, 9.0, c));
  EXPECT_EQ(c, (Cell{0, 0, 0}));  // -half a cell still rounds (up) into cell 0
  EXPECT_FALSE(local_to_cell(NodeGeo{true, 2.5, 2.0, 10.0}, dims, 3, 39.5 * 2.5, 0, 10, c));
  // No georeference, unusable sizes, NaN: never a cell.
  const double nan = std::nan("");
  EXPECT_FALSE(local_to_cell(NodeGeo{}, dims, 3, 0, 0, 0, c));
  EXPECT_FALSE(local_to_cell(NodeGeo{true, 0.0, 1.0, 0.0}, dims, 3, 0, 0, 0, c));
  EXPECT_FALSE(local_to_cell(NodeGeo{true, 1.0, -1.0, 0.0}, dims, 3, 0, 0, 0, c));
  EXPECT_FALSE(local_to_cell(NodeGeo{true, 1.0, 1.0, nan}, dims, 3, 0, 0, 0, c));
  EXPECT_FALSE(local_to_cell(NodeGeo{true, 1.0, 1.0, 0.0}, dims, 3, nan, 0, 0, c));
  EXPECT_FALSE(local_to_cell(NodeGeo{true, 1.0, 1.0, 0.0}, dims, 3, 0, 0, nan, c));
  EXPECT_TRUE(local_to_cell(NodeGeo{true, 1.0, -1.0, 0.0}, dims, 2, 0, 0, nan, c));  // 2D
}

struct GeoCase {
  Dims dims;
  double cell_size = 1.0;
  double depth_step = 1.0;
  double z0_depth = 0.0;
};

// The same mission sent as local metres to one node and as cells to another
// gives the same TX stream, frame for frame (plans, status, diagnostics).
template <class P>
void same_as_cell_frames(const GeoCase& g, unsigned seed) {
  std::mt19937 rng(seed);
  const int dim = g.dims.depth == 1 ? 2 : 3;
  std::uniform_int_distribution<int> ux(0, g.dims.width - 1);
  std::uniform_int_distribution<int> uy(0, g.dims.height - 1);
  std::uniform_int_distribution<int> uz(0, g.dims.depth - 1);
  // A wall with a gap, so that plans are not straight lines.
  const int wx = g.dims.width / 2;
  const std::vector<std::pair<Cell, Cell>> boxes = {
      {Cell{wx, 2, 0}, Cell{wx, g.dims.height - 1, g.dims.depth - 1}}};
  auto free_cell = [&]() {
    for (;;) {
      const Cell c{ux(rng), uy(rng), uz(rng)};
      if (c.x != wx || c.y < 2) return c;
    }
  };
  // Offsets that stay inside the cell after the bus quantisation (0.25 m
  // horizontally, 0.5 m in depth: half a step of error).
  const double oh = std::fmax(0.0, g.cell_size / 2.0 - 0.13);
  const double od = std::fmax(0.0, g.depth_step / 2.0 - 0.26);
  std::uniform_real_distribution<double> off_h(-oh, oh);
  std::uniform_real_distribution<double> off_d(-od, od);
  std::uniform_int_distribution<int> course_raw(0, 59);
  CostParams cp;
  cp.k = 1.0;  // turn costs: the heading changes the plan
  LocalRig<P> local(g.dims, geo_config(g.cell_size, g.depth_step, g.z0_depth), cp, boxes);
  LocalRig<P> cells(g.dims, NodeConfig{}, cp, boxes);
  ASSERT_EQ(local.init_status, Status::kOk);
  ASSERT_EQ(cells.init_status, Status::kOk);

  const Cell goal = free_cell();
  GoalLocalMsg gl;
  gl.east_m = goal.x * g.cell_size + off_h(rng);
  gl.north_m = goal.y * g.cell_size + off_h(rng);
  gl.depth_m = dim == 2 ? 1000.0 : g.z0_depth + goal.z * g.depth_step + off_d(rng);
  local.send(gl, MessageKind::kGoalLocal);
  cells.send(GoalMsg{to_can(goal), 0}, MessageKind::kGoal);
  for (int leg = 0; leg < 4; ++leg) {
    const Cell v = free_cell();
    VehiclePositionLocalMsg pl;
    pl.east_m = v.x * g.cell_size + off_h(rng);
    pl.north_m = v.y * g.cell_size + off_h(rng);
    pl.depth_m = dim == 2 ? 3.0 * leg : g.z0_depth + v.z * g.depth_step + off_d(rng);
    pl.course_deg = 6.0 * course_raw(rng);
    pl.course_valid = leg != 1;
    VehiclePositionMsg pc;
    pc.cell = to_can(v);
    if (pl.course_valid) course_move(pl.course_deg, pc.heading_dx, pc.heading_dy);
    local.send(pl, MessageKind::kVehiclePositionLocal);
    cells.send(pc, MessageKind::kVehiclePosition);
    local.tick(60);
    cells.tick(60);
  }
  EXPECT_EQ(local.node->stats().frames_malformed, 0U);
  EXPECT_EQ(local.node->stats().counter_jumps, 0U);
  EXPECT_GE(local.node->stats().plans_published, 1U);
  EXPECT_EQ(local.node->state(), cells.node->state());
  ASSERT_EQ(local.bus.tx_size(), cells.bus.tx_size());
  for (std::size_t i = 0; i < local.bus.tx_size(); ++i) {
    const hal::CanFrame& a = local.bus.tx(i);
    const hal::CanFrame& b = cells.bus.tx(i);
    ASSERT_EQ(a.id, b.id) << "frame " << i;
    for (int k = 0; k < 8; ++k) ASSERT_EQ(a.data[k], b.data[k]) << "frame " << i;
  }
}

TEST(NodeLocal, LocalFramesPlanExactlyLikeTheEquivalentCellFrames) {
  using Lattice2 = GridPlanner<2, CostModel<2>, true>;
  using Lattice3 = GridPlanner<3, CostModel<3>, true>;
  const GeoCase flat[] = {
      {Dims{24, 20, 1}, 1.0, 1.0, 0.0},
      {Dims{24, 20, 1}, 37.5, 1.0, 50.0},
      {Dims{30, 16, 1}, 0.3, 1.0, 0.0},
  };
  const GeoCase deep[] = {
      {Dims{16, 14, 6}, 2.5, 3.5, 12.25},
      {Dims{14, 12, 5}, 100.0, 10.0, 200.0},
      {Dims{12, 12, 4}, 1.0, 1.0, 0.0},
  };
  unsigned seed = 1;
  for (const GeoCase& g : flat) {
    for (int t = 0; t < 3; ++t) {
      SCOPED_TRACE(::testing::Message() << "2D cell " << g.cell_size << " seed " << seed);
      same_as_cell_frames<Lattice2>(g, seed++);
    }
  }
  for (const GeoCase& g : deep) {
    for (int t = 0; t < 2; ++t) {
      SCOPED_TRACE(::testing::Message()
                   << "3D cell " << g.cell_size << " step " << g.depth_step << " seed " << seed);
      same_as_cell_frames<Lattice3>(g, seed++);
    }
  }
}

using Plain3 = GridPlanner<3, CostModel<3>, false>;
using Plain2 = GridPlanner<2, CostModel<2>, false>;

TEST(NodeLocal, OutsideTheGridIsMalformedAndOutOfRangeAndLogged) {
  LocalRig<Plain3> r(Dims{10, 8, 4}, geo_config(5.0, 2.0, 10.0), CostParams{}, {});
  GoalLocalMsg g{20.0, 15.0, 12.0, 0};  // cell (4, 3, 1)
  r.send(g, MessageKind::kGoalLocal);
  VehiclePositionLocalMsg p;
  p.east_m = 12.0;  // cell (2, 1, 0)
  p.north_m = 3.0;
  p.depth_m = 10.0;
  r.send(p, MessageKind::kVehiclePositionLocal);
  r.tick(30);
  EXPECT_EQ(r.node->stats().frames_malformed, 0U);
  ASSERT_GE(r.node->stats().plans_published, 1U);
  const std::uint32_t plans = r.node->stats().plans_published;
  // Each of these lies outside the 10 x 8 x 4 grid on one axis.
  const double bad[][3] = {
      {-2.5, 3.0, 10.0},  // x = -0.5 rounds (up) to 0: inside; so use the next one
      {-2.75, 3.0, 10.0}, {47.5, 3.0, 10.0}, {3.0, 37.5, 10.0},  {3.0, -3.0, 10.0},
      {3.0, 3.0, 8.5},    {3.0, 3.0, 17.0},  {3.0, 3.0, 4000.0},
  };
  const std::uint32_t warn0 = r.log.lines[static_cast<int>(hal::LogLevel::kWarn)];
  int rejected = 0;
  for (std::size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
    p.east_m = bad[i][0];
    p.north_m = bad[i][1];
    p.depth_m = bad[i][2];
    r.send(p, MessageKind::kVehiclePositionLocal);
    if (i > 0) ++rejected;
  }
  GoalLocalMsg far{1000.0, 0.0, 10.0, 0};
  r.send(far, MessageKind::kGoalLocal);
  ++rejected;
  r.tick(30);
  EXPECT_EQ(r.node->stats().frames_malformed, static_cast<std::uint32_t>(rejected));
  EXPECT_EQ(r.node->stats().out_of_range, static_cast<std::uint32_t>(rejected));
  EXPECT_EQ(r.node->stats().unsupported, 0U);
  // logged at the 1st, 2nd, 4th and 8th rejection
  EXPECT_EQ(r.log.lines[static_cast<int>(hal::LogLevel::kWarn)] - warn0, 4U);
  // the goal stayed; the vehicle went to (0, 1, 0) with the inside frame only
  EXPECT_EQ(r.node->stats().plans_published, plans + 1U);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.node->published_cell(0), (Cell{0, 1, 0}));
  EXPECT_EQ(r.node->published_cell(r.node->published_size() - 1U), (Cell{4, 3, 1}));
}

TEST(NodeLocal, WithoutAGeoreferenceLocalFramesAreRejectedAndCounted) {
  LocalRig<Plain2> r(Dims{10, 10, 1}, NodeConfig{}, CostParams{}, {});
  const std::uint32_t warn0 = r.log.lines[static_cast<int>(hal::LogLevel::kWarn)];
  for (int i = 0; i < 5; ++i) {
    r.send(GoalLocalMsg{1.0, 1.0, 0.0, 0}, MessageKind::kGoalLocal);
  }
  VehiclePositionLocalMsg p;
  r.send(p, MessageKind::kVehiclePositionLocal);
  r.tick(120);  // past one status period
  const NodeStats& s = r.node->stats();
  EXPECT_EQ(s.frames_received, 6U);
  EXPECT_EQ(s.frames_malformed, 6U);
  EXPECT_EQ(s.unsupported, 6U);
  EXPECT_EQ(s.out_of_range, 0U);
  EXPECT_EQ(s.frames_dropped, 0U);
  EXPECT_EQ(s.plans_published, 0U);
  EXPECT_FALSE(r.node->active());
  EXPECT_EQ(r.log.lines[static_cast<int>(hal::LogLevel::kWarn)] - warn0, 3U);  // 1, 2, 4
  // FramesMalformed on the bus says so
  bool seen = false;
  for (std::size_t i = 0; i < r.bus.tx_size(); ++i) {
    if (r.bus.tx(i).id != message_id(MessageKind::kDiagnosticsRx)) continue;
    DiagnosticsRxMsg m;
    ASSERT_EQ(decode(r.bus.tx(i), m), DecodeStatus::kOk);
    seen = m.frames_malformed == 6U;
  }
  EXPECT_TRUE(seen);
  // A malformed local frame (reserved bit) is malformed, not unsupported.
  hal::CanFrame f;
  ASSERT_EQ(encode(GoalLocalMsg{}, f), EncodeStatus::kOk);
  f.data[7] = static_cast<std::uint8_t>(f.data[7] | 0x01U);  // bit 56
  ASSERT_TRUE(r.bus.inject(f));
  r.tick(1);
  EXPECT_EQ(r.node->stats().frames_malformed, 7U);
  EXPECT_EQ(r.node->stats().unsupported, 6U);
}

TEST(NodeLocal, LocalPositionsKeepTheInputFreshLikeCellPositions) {
  NodeConfig cfg = geo_config(2.0, 1.0, 0.0);
  cfg.stale_timeout_ns = 500000000ULL;
  LocalRig<Plain3> r(Dims{12, 12, 3}, cfg, CostParams{}, {});
  r.send(GoalLocalMsg{20.0, 20.0, 2.0, 0}, MessageKind::kGoalLocal);
  VehiclePositionLocalMsg p;
  p.east_m = 2.0;
  p.north_m = 2.0;
  p.depth_m = 1.0;
  for (int i = 0; i < 10; ++i) {  // 3 s of positions every 300 ms
    r.send(p, MessageKind::kVehiclePositionLocal);
    // interleaved cell positions of the same cell, own counter sequence
    r.send(VehiclePositionMsg{CanCell{1, 1, 1}, 0, 0, 0, 0}, MessageKind::kVehiclePosition);
    r.tick(30);
    EXPECT_EQ(r.node->state(), PlannerState::kPathValid) << i;
  }
  EXPECT_EQ(r.node->stats().counter_jumps, 0U);
  r.tick(60);  // 0.9 s without a position
  EXPECT_EQ(r.node->state(), PlannerState::kInputStale);
  r.send(p, MessageKind::kVehiclePositionLocal);
  r.tick(2);
  EXPECT_EQ(r.node->state(), PlannerState::kPathValid);
  EXPECT_EQ(r.node->published_cell(0), (Cell{1, 1, 1}));
}

TEST(NodeLocal, InitRejectsAnUnusableGeoreference) {
  for (const NodeGeo& g :
       {NodeGeo{true, 0.0, 1.0, 0.0}, NodeGeo{true, 1.0, 0.0, 0.0}, NodeGeo{true, -2.0, 1.0, 0.0},
        NodeGeo{true, 1.0, 1.0, std::nan("")}, NodeGeo{true, HUGE_VAL, 1.0, 0.0}}) {
    NodeConfig cfg;
    cfg.geo = g;
    LocalRig<Plain2> r(Dims{4, 4, 1}, cfg, CostParams{}, {});
    EXPECT_EQ(r.init_status, Status::kInvalidArgument) << g.cell_size << " " << g.depth_step;
  }
  NodeConfig cfg;
  cfg.geo = NodeGeo{false, 0.0, 0.0, 0.0};  // not valid: sizes are not looked at
  LocalRig<Plain2> r(Dims{4, 4, 1}, cfg, CostParams{}, {});
  EXPECT_EQ(r.init_status, Status::kOk);
}

}  // namespace auvplan::node::node_local_test
