// path_metrics on hand-made paths, every figure computed by hand from
// docs/metrics.md (closed forms below, nothing taken from core).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid.h>
#include <auvplan/core/metrics.h>

namespace auvplan_test {
namespace {

using auvplan::Cell;
using auvplan::CostParams;
using auvplan::CurrentModel;
using auvplan::Dims;
using auvplan::PathMetrics;
using auvplan::Status;
using auvplan::Vec3;

constexpr double kTol = 1e-12;
const double kS2 = std::sqrt(2.0);
const double kS3 = std::sqrt(3.0);

template <int kDim>
struct Fixture {
  std::vector<std::uint8_t> memory;
  auvplan::Arena arena;
  auvplan::Grid<kDim> grid;
  auvplan::CostModel<kDim> cost;

  Fixture(const Dims& dims, const CostParams& p, const std::vector<Cell>& obstacles) {
    memory.assign(auvplan::Grid<kDim>::bytes_required(dims) +
                      auvplan::CostModel<kDim>::bytes_required(dims, p),
                  0);
    arena = auvplan::Arena(memory.data(), memory.size());
    EXPECT_EQ(grid.init(arena, dims, false), Status::kOk);
    for (const Cell& c : obstacles) EXPECT_EQ(grid.set_blocked(c, true), Status::kOk);
    EXPECT_EQ(cost.init(arena, grid, p), Status::kOk);
  }
  Status metrics(const std::vector<Cell>& path, int incoming, PathMetrics& m) {
    std::vector<std::uint32_t> cells;
    for (const Cell& c : path) cells.push_back(grid.index(c));
    return auvplan::path_metrics(grid, cost, cells.data(), static_cast<std::uint32_t>(cells.size()),
                                 incoming, m);
  }
};

// Obstacle at (5,5); path (2,3) E (3,3) NE (4,4) N (4,5) NW (3,6).
// d: (2,3) sqrt13, (3,3) sqrt8, (4,4) sqrt2, (4,5) 1, (3,6) sqrt5; r_max 2
// makes (4,4) and (4,5) dangerous: num = 2, J = 0.5/sqrt2 and 0.5.
// Turns E->NE->N->NW: three 45-degree turns. Current (0.5, 0), V = 1:
// E: v_g 1.5; NE: sqrt(.125)+sqrt(.875); N: sqrt(.75); NW: -sqrt(.125)+sqrt(.875).
// Paper classes vs +x: E 0 (w 0), NE pi/4 (2), N pi/2 (4), NW 3pi/4 (3).
struct Expected2D {
  double L = 2.0 + 2.0 * kS2;
  double num = 2.0;
  double turn = 3.0;
  double energy = 1.0 / 1.5 + kS2 / (std::sqrt(0.125) + std::sqrt(0.875)) + 1.0 / std::sqrt(0.75) +
                  kS2 / (std::sqrt(0.875) - std::sqrt(0.125));
  double delta = 0.0 + 2.0 + 4.0 + 3.0;
  double threat = 0.5 / kS2 + 0.5;
};

const std::vector<Cell> kPath2D = {Cell{2, 3, 0}, Cell{3, 3, 0}, Cell{4, 4, 0}, Cell{4, 5, 0},
                                   Cell{3, 6, 0}};

CostParams params2d(CurrentModel model, double k, double a) {
  CostParams p;
  p.c = 0.5;
  p.r_min = 0.0;
  p.r_max = 2.0;
  p.k = k;
  p.a = a;
  p.model = model;
  p.speed = 1.0;
  p.uniform_current = Vec3(0.5, 0.0, 0.0);
  return p;
}

TEST(CostMetrics, HandPath2DPaperModel) {
  Fixture<2> f(Dims{10, 10, 1}, params2d(CurrentModel::kPaper, 1.0, 1.0), {Cell{5, 5, 0}});
  PathMetrics m;
  ASSERT_EQ(f.metrics(kPath2D, 8, m), Status::kOk);
  const Expected2D e;
  EXPECT_NEAR(m.L, e.L, kTol);
  EXPECT_NEAR(m.num, e.num, kTol);
  EXPECT_NEAR(m.turn, e.turn, kTol);
  EXPECT_NEAR(m.S1, e.num + e.L, kTol);
  EXPECT_NEAR(m.S2, e.turn + e.L, kTol);
  EXPECT_NEAR(m.S3, e.num + e.turn + e.L, kTol);
  // the paper's Tables 1 to 3 count moves: 4 moves, 2 of them diagonal
  EXPECT_EQ(m.moves, 4.0);
  EXPECT_NEAR(m.S1_moves, e.num + 4.0, kTol);
  EXPECT_NEAR(m.S2_moves, e.turn + 4.0, kTol);
  EXPECT_NEAR(m.S3_moves, e.num + e.turn + 4.0, kTol);
  EXPECT_NEAR(m.energy, e.energy, kTol);
  EXPECT_NEAR(m.delta_sum, e.delta, kTol);
  // cost = L + sum J + a * delta + k * turn
  EXPECT_NEAR(m.cost, e.L + e.threat + 1.0 * e.delta + 1.0 * e.turn, kTol);
}

TEST(CostMetrics, HandPath2DIncomingHeadingCounts) {
  // arriving with move N (0,1) and leaving E: one more 90-degree turn (2 units)
  Fixture<2> f(Dims{10, 10, 1}, params2d(CurrentModel::kPaper, 0.5, 2.0), {Cell{5, 5, 0}});
  PathMetrics m;
  const int north = auvplan::Moves<2>::index_of(0, 1, 0);
  ASSERT_EQ(f.metrics(kPath2D, north, m), Status::kOk);
  const Expected2D e;
  EXPECT_NEAR(m.turn, e.turn + 2.0, kTol);
  EXPECT_NEAR(m.S2, e.turn + 2.0 + e.L, kTol);
  EXPECT_NEAR(m.cost, e.L + e.threat + 2.0 * e.delta + 0.5 * (e.turn + 2.0), kTol);
}

TEST(CostMetrics, HandPath2DEnergyAndNoneModels) {
  const Expected2D e;
  {
    Fixture<2> f(Dims{10, 10, 1}, params2d(CurrentModel::kEnergy, 1.0, 1.0), {Cell{5, 5, 0}});
    PathMetrics m;
    ASSERT_EQ(f.metrics(kPath2D, 8, m), Status::kOk);
    EXPECT_NEAR(m.energy, e.energy, kTol);
    EXPECT_NEAR(m.delta_sum, e.delta, kTol);  // reported whichever model plans
    EXPECT_NEAR(m.cost, e.energy + e.threat + e.turn, kTol);
  }
  {
    Fixture<2> f(Dims{10, 10, 1}, params2d(CurrentModel::kNone, 2.0, 1.0), {Cell{5, 5, 0}});
    PathMetrics m;
    ASSERT_EQ(f.metrics(kPath2D, 8, m), Status::kOk);
    EXPECT_NEAR(m.energy, e.energy, kTol);
    EXPECT_NEAR(m.cost, e.L + e.threat + 2.0 * e.turn, kTol);
  }
}

TEST(CostMetrics, SingleCellAndInvalidPaths) {
  Fixture<2> f(Dims{10, 10, 1}, params2d(CurrentModel::kPaper, 1.0, 1.0), {Cell{5, 5, 0}});
  PathMetrics m;
  ASSERT_EQ(f.metrics({Cell{4, 5, 0}}, 8, m), Status::kOk);
  EXPECT_EQ(m.L, 0.0);
  EXPECT_EQ(m.num, 1.0);
  EXPECT_EQ(m.cost, 0.0);
  EXPECT_EQ(m.S1, 1.0);
  EXPECT_EQ(f.metrics({Cell{1, 1, 0}, Cell{3, 1, 0}}, 8, m), Status::kInvalidArgument);
  EXPECT_EQ(f.metrics({Cell{1, 1, 0}, Cell{1, 1, 0}}, 8, m), Status::kInvalidArgument);
}

// 3D: (1,1,1) -(1,1,1)-> (2,2,2) -(1,0,0)-> (3,2,2) -(1,0,0)-> (4,2,2) in an
// upwelling (0,0,0.5), V = 1, obstacle at (4,4,2) with r_max 2: (4,2,2) at
// distance 2 is dangerous (J = c/2), (3,2,2) at sqrt5 is not.
// Turn (1,1,1)->(1,0,0): acos(1/sqrt3) = 0.9553 rad = 1.2163 units; then 0.
// Classes vs +z: (1,1,1) acos(1/sqrt3) -> 2.3; (1,0,0) pi/2 -> 4 (twice).
TEST(CostMetrics, HandPath3D) {
  CostParams p;
  p.c = 0.8;
  p.r_max = 2.0;
  p.k = 1.5;
  p.a = 0.5;
  p.model = CurrentModel::kPaper;
  p.uniform_current = Vec3(0.0, 0.0, 0.5);
  Fixture<3> f(Dims{6, 6, 5}, p, {Cell{4, 4, 2}});
  PathMetrics m;
  const std::vector<Cell> path = {Cell{1, 1, 1}, Cell{2, 2, 2}, Cell{3, 2, 2}, Cell{4, 2, 2}};
  ASSERT_EQ(f.metrics(path, 26, m), Status::kOk);
  const double L = kS3 + 2.0;
  const double turn = 4.0 / 3.14159265358979323846 * std::acos(1.0 / kS3);
  const double e1 = kS3 / (0.5 / kS3 + std::sqrt(1.0 - 0.25 + 0.25 / 3.0));
  const double e2 = 1.0 / std::sqrt(0.75);
  EXPECT_NEAR(m.L, L, kTol);
  EXPECT_NEAR(m.num, 1.0, kTol);
  EXPECT_NEAR(m.turn, turn, kTol);
  EXPECT_NEAR(turn, 1.2163468, 1e-6);
  EXPECT_NEAR(m.S1, 1.0 + L, kTol);
  EXPECT_NEAR(m.S2, turn + L, kTol);
  EXPECT_NEAR(m.energy, e1 + 2.0 * e2, kTol);
  EXPECT_NEAR(m.delta_sum, 2.3 + 4.0 + 4.0, kTol);
  EXPECT_NEAR(m.cost, L + 0.8 / 2.0 + 0.5 * (2.3 + 8.0) + 1.5 * turn, kTol);
}

}  // namespace
}  // namespace auvplan_test
