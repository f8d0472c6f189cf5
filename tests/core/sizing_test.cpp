// GridPlanner::sizing(): kWorstCase plans a maze whose path does not fit
// the default (and path_peak shows the shortfall); the bytes it names are
// enough for init() with at most the alignment slack to spare; bad dims
// give zeros. The random-map measurements: sizing_random_test.cpp.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

namespace sizing_test {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::SizingFit;
using auvplan::Status;

// A serpentine maze: the path crosses half the map, more than the default
// path capacity. The default reports kCapacityExceeded (and path_peak says
// by how much it was short: it reaches the capacity); kWorstCase plans it.
TEST(Sizing, WorstCasePlansAMazeTheDefaultCannot) {
  using P = GridPlanner<2>;
  const Dims dims{64, 64, 1};
  auto run = [&](SizingFit fit, std::uint32_t& path, std::uint32_t& peak,
                 std::uint32_t& cap) -> Status {
    const auto sz = P::sizing(dims, fit);
    std::vector<std::uint8_t> memory(sz.bytes);
    Arena arena(memory.data(), memory.size());
    auto p = std::make_unique<P>();
    if (p->init(arena, sz.config) != Status::kOk) return Status::kInvalidArgument;
    // walls on every other row, a gap at alternating ends
    for (int y = 1; y < 64; y += 2) {
      for (int x = 0; x < 64; ++x) {
        const bool gap = ((y / 2) % 2 == 0) ? x == 63 : x == 0;
        if (!gap) (void)p->set_blocked(Cell{x, y, 0}, true);
      }
    }
    (void)p->set_goal(Cell{0, 62, 0});
    (void)p->set_start(Cell{0, 0, 0});
    const Status st = p->plan();
    path = p->path_size();
    peak = p->stats().path_peak;
    cap = p->stats().path_capacity;
    return st;
  };
  std::uint32_t path = 0, peak = 0, cap = 0;
  EXPECT_EQ(run(SizingFit::kDefault, path, peak, cap), Status::kCapacityExceeded);
  EXPECT_EQ(cap, auvplan::default_path_capacity(66U * 66U));
  EXPECT_EQ(peak, cap);
  EXPECT_EQ(path, 0U);
  EXPECT_EQ(run(SizingFit::kWorstCase, path, peak, cap), Status::kOk);
  EXPECT_GT(path, auvplan::default_path_capacity(66U * 66U));
  EXPECT_EQ(peak, path);
  EXPECT_EQ(cap, 66U * 66U);
}

TEST(Sizing, NamesTheBytesInitTakesAndRefusesBadDims) {
  using P3 = GridPlanner<3, CostModel<3>, true>;
  CostParams params;
  params.r_max = 4.0;
  constexpr auto kSmall = GridPlanner<2>::sizing(Dims{10, 10, 1}, SizingFit::kWorstCase);
  static_assert(kSmall.states == 144U, "2D plain: one state per storage cell (with the border)");
  static_assert(kSmall.config.queue_capacity == 144U && kSmall.config.path_capacity == 144U, "");
  static_assert(kSmall.bytes == GridPlanner<2>::bytes_required(kSmall.config), "");
  for (const SizingFit fit : {SizingFit::kWorstCase, SizingFit::kDefault}) {
    const auto sz = P3::sizing(Dims{20, 16, 6}, fit, params);
    EXPECT_EQ(sz.states, P3::states_for(sz.config));
    EXPECT_EQ(sz.bytes, P3::bytes_required(sz.config, params));
    std::vector<std::uint8_t> memory(sz.bytes);
    Arena arena(memory.data(), memory.size());
    auto p = std::make_unique<P3>();
    ASSERT_EQ(p->init(arena, sz.config, params), Status::kOk);
    EXPECT_LE(arena.used(), sz.bytes);
    EXPECT_GT(arena.used() + 512U, sz.bytes);  // alignment slack only
    std::vector<std::uint8_t> short_memory(arena.used() - 1U);
    Arena short_arena(short_memory.data(), short_memory.size());
    EXPECT_EQ(p->init(short_arena, sz.config, params), Status::kCapacityExceeded);
  }
  const auto bad = GridPlanner<2>::sizing(Dims{0, 10, 1}, SizingFit::kDefault);
  EXPECT_EQ(bad.states, 0U);
  EXPECT_EQ(bad.bytes, 0U);
}

}  // namespace sizing_test
