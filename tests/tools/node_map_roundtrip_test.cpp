// YAML -> node map -> node: for bundled scenarios (2D and 3D, plain and
// lattice, uniform and per-cell current, a sensor mission without prior),
// a planner set up the way auvplan-node does from the scenario
// (cli::apply_scenario) and one set up from the scenario's node map
// (node::apply_node_map) hold the same grid and current and give the same
// plans, bit for bit, before and after a change on the path. And
// `auvplan export --node-map` writes exactly node_map_bytes().
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/node/node_map.h>

#include "node_map_export.h"
#include "scenario.h"

namespace {

namespace fs = std::filesystem;
using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan::cli::Scenario;

const fs::path kRoot = fs::path(AUVPLAN_SOURCE_DIR);

template <class P>
struct OwnedPlanner {
  std::vector<std::uint8_t> memory;
  std::unique_ptr<Arena> arena;
  std::unique_ptr<P> p = std::make_unique<P>();
  OwnedPlanner(const PlannerConfig& cfg, const CostParams& params)
      : memory(P::bytes_required(cfg, params)),
        arena(std::make_unique<Arena>(memory.data(), memory.size())) {
    EXPECT_EQ(p->init(*arena, cfg, params), Status::kOk);
  }
};

struct Plan {
  Status status = Status::kOk;
  double cost = 0.0;
  std::vector<Cell> path;
};

template <class P>
Plan plan(P& p, const Cell& start, const Cell& goal) {
  Plan r;
  EXPECT_EQ(p.set_goal(goal), Status::kOk);
  EXPECT_EQ(p.set_start(start), Status::kOk);
  r.status = p.plan();
  r.cost = p.start_cost();
  for (std::uint32_t k = 0; k < p.path_size(); ++k) r.path.push_back(p.path_cell(k));
  return r;
}

void expect_same(const Plan& a, const Plan& b, const std::string& what) {
  EXPECT_EQ(a.status, b.status) << what;
  std::uint64_t bits_a = 0;
  std::uint64_t bits_b = 0;
  std::memcpy(&bits_a, &a.cost, sizeof bits_a);
  std::memcpy(&bits_b, &b.cost, sizeof bits_b);
  EXPECT_EQ(bits_a, bits_b) << what << ": cost " << a.cost << " vs " << b.cost;
  ASSERT_EQ(a.path.size(), b.path.size()) << what;
  for (std::size_t k = 0; k < a.path.size(); ++k)
    EXPECT_EQ(a.path[k], b.path[k]) << what << " " << k;
}

template <int kDim, bool kLattice>
void compare(const Scenario& s, const auvplan::node::NodeMap& m) {
  using P = GridPlanner<kDim, CostModel<kDim>, kLattice>;
  PlannerConfig cfg_a;
  cfg_a.dims = s.dims;
  cfg_a.corner_cutting = s.corner_cutting;
  OwnedPlanner<P> a(cfg_a, s.params);
  auvplan::cli::apply_scenario(s, *a.p);
  PlannerConfig cfg_b;
  cfg_b.dims = m.dims;
  cfg_b.corner_cutting = m.corner_cutting;
  OwnedPlanner<P> b(cfg_b, m.params);
  EXPECT_EQ(auvplan::node::apply_node_map(m, *b.p), Status::kOk);

  std::uint32_t blocked = 0;
  for (std::int32_t z = 0; z < s.dims.depth; ++z) {
    for (std::int32_t y = 0; y < s.dims.height; ++y) {
      for (std::int32_t x = 0; x < s.dims.width; ++x) {
        const std::uint32_t i = a.p->grid().index(Cell{x, y, z});
        ASSERT_EQ(a.p->grid().blocked(i), b.p->grid().blocked(i)) << s.file << " " << x << "," << y;
        blocked += a.p->grid().blocked(i) ? 1U : 0U;
        ASSERT_EQ(a.p->cost().current().at(i), b.p->cost().current().at(i)) << s.file;
      }
    }
  }
  EXPECT_EQ(blocked, m.blocked_cells) << s.file;
  const Plan pa = plan(*a.p, s.start, s.goal);
  const Plan pb = plan(*b.p, m.start, m.goal);
  expect_same(pa, pb, s.file + " first plan");
  if (pa.path.size() > 4) {
    // a pop-up on the middle of the path, then a replan on both
    const Cell c = pa.path[pa.path.size() / 2];
    const Cell lo{c.x - 1, c.y - 1, kDim == 3 ? c.z - 1 : 0};
    const Cell hi{c.x + 1, c.y + 1, kDim == 3 ? c.z + 1 : 0};
    EXPECT_EQ(a.p->set_box(lo, hi, true), Status::kOk);
    EXPECT_EQ(b.p->set_box(lo, hi, true), Status::kOk);
    expect_same(plan(*a.p, s.start, s.goal), plan(*b.p, m.start, m.goal), s.file + " replan");
  }
}

std::vector<std::uint8_t> read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class NodeMapRoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(NodeMapRoundTrip, SamePlansAsTheScenario) {
  const Scenario s = auvplan::cli::load_scenario((kRoot / GetParam()).string());
  const std::vector<std::uint8_t> bytes = auvplan::cli::node_map_bytes(s);
  auvplan::node::NodeMap m;
  auvplan::node::NodeMapError err;
  ASSERT_TRUE(auvplan::node::parse_node_map(bytes.data(), bytes.size(), m, err))
      << err.field << ": " << err.reason;
  EXPECT_EQ(m.dim, s.dim);
  EXPECT_EQ(m.current != nullptr, s.current.per_cell());
  const bool lattice = s.params.turn_mode == auvplan::TurnMode::kLattice && s.params.k > 0.0;
  EXPECT_EQ(lattice, m.params.turn_mode == auvplan::TurnMode::kLattice && m.params.k > 0.0);
  if (s.dim == 2) {
    lattice ? compare<2, true>(s, m) : compare<2, false>(s, m);
  } else {
    lattice ? compare<3, true>(s, m) : compare<3, false>(s, m);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, NodeMapRoundTrip,
    ::testing::Values("tools/scenarios/example_2d.yaml", "tools/scenarios/vortex_2d.yaml",
                      "tools/scenarios/movingai_2d.yaml", "tools/scenarios/gyre_greedy_2d.json",
                      "tools/scenarios/paper_3d_current.yaml",
                      "tools/scenarios/paper/map3d_dynamic.yaml",
                      "tools/scenarios/paper/t6_3d_x_full_energy.yaml",
                      "tools/scenarios/paper/t4_2d_x_full_paper.yaml",
                      "tests/vcan/node_e2e_scenario.json", "tests/vcan/node_faults_scenario.json",
                      "tests/vcan/sim_mission_scenario.json"));

// tests/node/maps/NAME.avnm (run by node_plan_once.* and, cross-built, by
// node_aarch64_plan_once.*) is what the export writes today.
TEST(NodeMapExport, CommittedMapsAreCurrent) {
  const std::pair<const char*, const char*> maps[] = {
      {"example_2d", "tools/scenarios/example_2d.yaml"},
      {"vortex_2d", "tools/scenarios/vortex_2d.yaml"},
      {"paper_3d_current", "tools/scenarios/paper_3d_current.yaml"},
      {"map3d_dynamic", "tools/scenarios/paper/map3d_dynamic.yaml"},
      {"node_e2e", "tests/vcan/node_e2e_scenario.json"},
      {"node_faults", "tests/vcan/node_faults_scenario.json"}};
  for (const auto& [name, scenario] : maps) {
    EXPECT_EQ(
        read_bytes(kRoot / "tests/node/maps" / (std::string(name) + ".avnm")),
        auvplan::cli::node_map_bytes(auvplan::cli::load_scenario((kRoot / scenario).string())))
        << name << ": regenerate with auvplan export " << scenario << " --node-map";
  }
}

TEST(NodeMapExport, CliWritesTheSameBytes) {
  const fs::path scenario = kRoot / "tools/scenarios/vortex_2d.yaml";
  const fs::path out = fs::path(AUVPLAN_BUILD_DIR) / "node_map_export_test.avnm";
  fs::remove(out);
  const std::string cmd =
      std::string(AUVPLAN_CLI) + " export " + scenario.string() + " --node-map " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_EQ(read_bytes(out),
            auvplan::cli::node_map_bytes(auvplan::cli::load_scenario(scenario.string())));
  fs::remove(out);
  // an output in a directory that does not exist: exit 3, nothing written
  const std::string bad = std::string(AUVPLAN_CLI) + " export " + scenario.string() +
                          " --node-map /nonexistent-dir/x.avnm 2>/dev/null";
  const int rc = std::system(bad.c_str());
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 3) << rc;
}

}  // namespace
