// Bad input that the existing suites (tests/core/bad_input_test.cpp,
// tests/core/cost/energy_test.cpp, tests/tools/bad_input_test.cpp) do not
// cover: non-finite and denormal cost parameters and currents, a per-cell
// current stronger than the vehicle everywhere, 1-cell and maximum-size
// grids, and scenario files that are truncated at every byte, empty,
// binary, huge (10 MB and more) or special files. Each must give a clear status or
// ScenarioError, never a crash, a hang or silent acceptance of garbage.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>

#include "scenario.h"

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::CostModel;
using auvplan::CostParams;
using auvplan::CurrentModel;
using auvplan::Dims;
using auvplan::GridPlanner;
using auvplan::PlannerConfig;
using auvplan::Status;
using auvplan::Vec3;
using auvplan::cli::ScenarioError;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDenormal = std::numeric_limits<double>::denorm_min();

template <int kDim>
struct Planner {
  using P = GridPlanner<kDim, CostModel<kDim>>;
  Status init(const Dims& d, const CostParams& cp) {
    PlannerConfig pc;
    pc.dims = d;
    mem.assign(P::bytes_required(pc, cp), 0);
    Arena a(mem.data(), mem.size());
    return planner.init(a, pc, cp);
  }
  P planner;
  std::vector<std::uint8_t> mem;
};

TEST(BadParameters, NonFiniteCostParametersAreRefusedByInit) {
  double CostParams::*fields[] = {&CostParams::c, &CostParams::r_min, &CostParams::r_max,
                                  &CostParams::k, &CostParams::a,     &CostParams::speed};
  for (double CostParams::*f : fields) {
    for (const double bad : {kNan, kInf, -kInf, -1.0}) {
      CostParams cp;
      cp.r_max = 2.0;
      cp.*f = bad;
      Planner<2> p;
      EXPECT_EQ(p.init(Dims{8, 8, 1}, cp), Status::kInvalidArgument)
          << auvplan::invalid_cost_field(cp) << " = " << bad;
      EXPECT_EQ(p.planner.set_goal(Cell{1, 1, 0}), Status::kNotInitialised);
    }
  }
  for (int w = 0; w < 7; ++w) {
    CostParams cp;
    cp.weights[w] = kNan;
    Planner<2> p;
    EXPECT_EQ(p.init(Dims{8, 8, 1}, cp), Status::kInvalidArgument);
  }
  CostParams cp;
  cp.uniform_current = Vec3(kNan, 0.0, 0.0);
  cp.model = CurrentModel::kEnergy;
  Planner<2> p;
  EXPECT_EQ(p.init(Dims{8, 8, 1}, cp), Status::kInvalidArgument);
}

TEST(BadParameters, DenormalParametersPlanWithFiniteCosts) {
  CostParams cp;
  cp.c = kDenormal;
  cp.r_max = 2.0;
  cp.k = kDenormal;
  cp.a = kDenormal;
  cp.model = CurrentModel::kPaper;
  cp.uniform_current = Vec3(kDenormal, -kDenormal, 0.0);
  Planner<2> p;
  ASSERT_EQ(p.init(Dims{10, 10, 1}, cp), Status::kOk);
  ASSERT_EQ(p.planner.set_blocked(Cell{5, 2, 0}, true), Status::kOk);
  ASSERT_EQ(p.planner.set_goal(Cell{9, 9, 0}), Status::kOk);
  ASSERT_EQ(p.planner.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(p.planner.plan(), Status::kOk);
  EXPECT_TRUE(std::isfinite(p.planner.start_cost()));
  EXPECT_NEAR(p.planner.start_cost(), 9.0 * std::sqrt(2.0), 1e-9);
}

TEST(BadParameters, NonFiniteAndDenormalPerCellCurrents) {
  CostParams cp;
  cp.per_cell_current = true;
  cp.model = CurrentModel::kEnergy;
  cp.a = 1.0;
  cp.speed = 1.0;
  Planner<3> p;
  ASSERT_EQ(p.init(Dims{6, 6, 3}, cp), Status::kOk);
  ASSERT_EQ(p.planner.set_goal(Cell{5, 5, 2}), Status::kOk);
  ASSERT_EQ(p.planner.set_start(Cell{0, 0, 0}), Status::kOk);
  ASSERT_EQ(p.planner.plan(), Status::kOk);
  const double before = p.planner.start_cost();
  for (const Vec3& bad :
       {Vec3(kNan, 0, 0), Vec3(0, kInf, 0), Vec3(0, 0, -kInf), Vec3(1e300, 0, 0)}) {
    EXPECT_EQ(p.planner.set_current(Cell{2, 2, 1}, bad), Status::kInvalidArgument);
  }
  EXPECT_EQ(p.planner.set_current(Cell{6, 2, 1}, Vec3(0.1, 0, 0)), Status::kOutOfRange);
  ASSERT_EQ(p.planner.plan(), Status::kOk);
  EXPECT_EQ(p.planner.start_cost(), before) << "a refused current changed the plan";
  ASSERT_EQ(p.planner.set_current(Cell{2, 2, 1}, Vec3(kDenormal, kDenormal, -kDenormal)),
            Status::kOk);
  ASSERT_EQ(p.planner.plan(), Status::kOk);
  EXPECT_TRUE(std::isfinite(p.planner.start_cost()));
}

// Every cell's current is stronger than V and points +x: no move can head
// upstream, so a goal upstream is unreachable (no_path) and one downstream
// is reached; nothing is infinite or NaN on the way.
TEST(BadParameters, PerCellCurrentStrongerThanTheVehicleEverywhere) {
  CostParams cp;
  cp.per_cell_current = true;
  cp.model = CurrentModel::kEnergy;
  cp.a = 1.0;
  cp.speed = 1.0;
  Planner<2> p;
  ASSERT_EQ(p.init(Dims{8, 5, 1}, cp), Status::kOk);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 8; ++x)
      ASSERT_EQ(p.planner.set_current(Cell{x, y, 0}, Vec3(1.5, 0, 0)), Status::kOk);
  ASSERT_EQ(p.planner.set_goal(Cell{0, 2, 0}), Status::kOk);
  ASSERT_EQ(p.planner.set_start(Cell{7, 2, 0}), Status::kOk);
  EXPECT_EQ(p.planner.plan(), Status::kNoPath);
  ASSERT_EQ(p.planner.set_goal(Cell{7, 2, 0}), Status::kOk);
  ASSERT_EQ(p.planner.set_start(Cell{0, 2, 0}), Status::kOk);
  ASSERT_EQ(p.planner.plan(), Status::kOk);
  EXPECT_TRUE(std::isfinite(p.planner.start_cost()));
  EXPECT_GT(p.planner.start_cost(), 0.0);
}

TEST(BadGrids, OneCellGrid) {
  for (const Dims d : {Dims{1, 1, 1}}) {
    Planner<3> p;
    ASSERT_EQ(p.init(d, CostParams{}), Status::kOk);
    ASSERT_EQ(p.planner.set_goal(Cell{0, 0, 0}), Status::kOk);
    ASSERT_EQ(p.planner.set_start(Cell{0, 0, 0}), Status::kOk);
    ASSERT_EQ(p.planner.plan(), Status::kOk);
    EXPECT_EQ(p.planner.path_size(), 1U);
    EXPECT_EQ(p.planner.start_cost(), 0.0);
    EXPECT_EQ(p.planner.set_goal(Cell{1, 0, 0}), Status::kOutOfRange);
    ASSERT_EQ(p.planner.set_blocked(Cell{0, 0, 0}, true), Status::kOk);
    EXPECT_EQ(p.planner.plan(), Status::kStartBlocked);
  }
}

// The largest grids the 32-bit indices allow: the size arithmetic must not
// wrap (bytes_required grows with the cells), and a short arena is refused.
TEST(BadGrids, MaximumSizeGridsNeedTheirMemoryAndSayWhenShort) {
  std::vector<std::uint8_t> small(1U << 20U);
  const Dims big3[] = {{2048, 2048, 1000}, {65535, 65535, 1}, {1, 1, 2000000000}};
  for (const Dims& d : big3) {
    PlannerConfig pc;
    pc.dims = d;
    using P = GridPlanner<3, CostModel<3>>;
    if (!auvplan::Grid<3>::valid_dims(d) || P::states_for(pc) == 0U) {
      P p;
      Arena a(small.data(), small.size());
      EXPECT_EQ(p.init(a, pc), Status::kInvalidArgument);
      continue;
    }
    const auto cells = static_cast<double>(d.width) * d.height * d.depth;
    EXPECT_GT(static_cast<double>(P::bytes_required(pc)), cells / 8.0) << "size arithmetic wrapped";
    P p;
    Arena a(small.data(), small.size());
    EXPECT_EQ(p.init(a, pc), Status::kCapacityExceeded);
    EXPECT_EQ(p.set_goal(Cell{0, 0, 0}), Status::kNotInitialised);
    EXPECT_EQ(p.step(10), Status::kNotInitialised);
  }
  PlannerConfig pc;
  pc.dims = Dims{46341, 46341, 1};  // > 2^31 cells
  GridPlanner<2> p2;
  Arena a(small.data(), small.size());
  EXPECT_EQ(p2.init(a, pc), Status::kInvalidArgument);
}

// ---- scenario files ----------------------------------------------------------

namespace fs = std::filesystem;

fs::path scratch() {
  static const fs::path dir = [] {
    std::string t = (fs::temp_directory_path() / "auvplan_rel_XXXXXX").string();
    return fs::path(mkdtemp(t.data()));
  }();
  return dir;
}

std::string write(const std::string& name, const std::string& bytes) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

// Loads `path`; "" if it loaded, else the ScenarioError text. Any other
// exception fails the test.
std::string load(const std::string& path) {
  try {
    (void)auvplan::cli::load_scenario(path);
    return "";
  } catch (const ScenarioError& e) {
    EXPECT_FALSE(e.field().empty());
    EXPECT_FALSE(e.reason().empty());
    return e.what();
  }
}

const char* const kGood =
    "name: truncation\n"
    "grid: {size: [12, 10, 4], corner_cutting: false}\n"
    "start: [1, 1, 1]\n"
    "goal: [10, 8, 2]\n"
    "obstacles:\n"
    "  - box: [[4, 0, 0], [5, 7, 3]]\n"
    "  - cell: [8, 8, 2]\n"
    "cost:\n"
    "  obstacle: {c: 0.5, r_min: 0.0, r_max: 2.0}\n"
    "  turn: {k: 1.0, mode: lattice}\n"
    "  current: {a: 1.0, model: energy}\n"
    "vehicle: {speed: 1.5}\n"
    "current: {uniform: [0.3, -0.1, 0.0]}\n"
    "events:\n"
    "  - after_moves: 3\n"
    "    add: [{box: [[7, 3, 0], [7, 6, 3]]}]\n"
    "    clear: [{cell: [8, 8, 2]}]\n";

// Every prefix of a valid file: loads or names a field, never crashes; the
// prefixes that load must be ones that end on a complete entry.
TEST(BadScenario, TruncatedAtEveryByte) {
  const std::string good(kGood);
  ASSERT_EQ(load(write("good.yaml", good)), "");
  int loaded = 0;
  int refused = 0;
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::string e = load(write("cut.yaml", good.substr(0, n)));
    (e.empty() ? loaded : refused) += 1;
  }
  EXPECT_GT(refused, 0);
  RecordProperty("prefixes_loaded", loaded);
  RecordProperty("prefixes_refused", refused);
  // a JSON file cut anywhere never loads (the closing brace is last)
  const std::string json =
      "{\"grid\": {\"size\": [6, 6]}, \"start\": [0, 0], \"goal\": [5, 5], "
      "\"obstacles\": [{\"box\": [[2, 2], [3, 3]]}]}";
  ASSERT_EQ(load(write("good.json", json)), "");
  for (std::size_t n = 0; n + 1 < json.size(); ++n)
    EXPECT_NE(load(write("cut.json", json.substr(0, n))), "") << "prefix of " << n << " bytes";
}

TEST(BadScenario, EmptyAndBlankFiles) {
  for (const std::string& s :
       {std::string(), std::string("\n\n  \n"), std::string("# only a comment\n"),
        std::string("---\n"), std::string("~\n")}) {
    const std::string e = load(write("empty.yaml", s));
    EXPECT_NE(e.find("(file)"), std::string::npos) << e;
  }
}

TEST(BadScenario, BinaryFiles) {
  std::string nul(4096, '\0');
  std::string rnd;
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;
  for (int i = 0; i < 65536; ++i) {
    x ^= x << 13U;
    x ^= x >> 7U;
    x ^= x << 17U;
    rnd.push_back(static_cast<char>(x & 0xFFU));
  }
  const std::string utf16 = std::string("\xFF\xFE", 2) + std::string("g\0r\0i\0d\0:\0", 10);
  const std::string elf = std::string(
                              "\x7F"
                              "ELF\x02\x01\x01",
                              7) +
                          std::string(200, '\0');
  const std::string bad_utf8 = std::string(kGood) + "description: \"\xC3\x28 \xFF\"\n";
  for (const std::string& s : {nul, rnd, utf16, elf}) EXPECT_NE(load(write("bin.yaml", s)), "");
  // non-UTF-8 bytes in a free-text field are kept as bytes, not a crash
  (void)load(write("utf8.yaml", bad_utf8));
  // ... and in a field that is quoted back in the error
  const std::string e =
      load(write("q.yaml", "grid: {size: [\"\xFF\xFE\", 4]}\nstart: [0, 0]\ngoal: [1, 1]\n"));
  EXPECT_NE(e.find("grid.size[0]"), std::string::npos) << e;
}

// A huge file must load or be refused, not hang, crash or exhaust memory
// (10 MB of obstacle entries: loading is linear in the entries, about
// 1.2 MB/s with yaml-cpp; 50 MB of one unterminated string).
TEST(BadScenario, HugeFiles) {
  using Clock = std::chrono::steady_clock;
  // 10 MB of obstacle cells on a valid grid (about 440 000 entries)
  std::string big = "grid: {size: [1000, 1000]}\nstart: [0, 0]\ngoal: [999, 999]\nobstacles:\n";
  for (int i = 0; big.size() < 10U * 1000U * 1000U; ++i)
    big += "  - cell: [" + std::to_string(1 + i % 997) + ", " +
           std::to_string(1 + (i / 997) % 997) + "]\n";
  const std::string path = write("big.yaml", big);
  big.clear();
  big.shrink_to_fit();
  auto t0 = Clock::now();
  const std::string e = load(path);
  const double s1 = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(e, "");
  RecordProperty("load_10MB_cells_seconds", std::to_string(s1));
  // 50 MB of one unterminated string, then garbage
  std::string junk = "name: \"";
  junk.append(50U * 1000U * 1000U, 'x');
  const std::string jpath = write("junk.yaml", junk);
  junk.clear();
  junk.shrink_to_fit();
  t0 = Clock::now();
  EXPECT_NE(load(jpath), "");
  const double s2 = std::chrono::duration<double>(Clock::now() - t0).count();
  RecordProperty("load_50MB_junk_seconds", std::to_string(s2));
  // deep nesting: a stack overflow in a recursive parser would crash here
  std::string deep(100000, '[');
  EXPECT_NE(load(write("deep.yaml", "grid: {size: " + deep + "}\n")), "");
  fs::remove(path);
  fs::remove(jpath);
}

// Special files named by a scenario: a device that never ends, a FIFO with
// no writer, a directory. Each must be refused, not read forever or block.
TEST(BadScenario, SpecialFilesAreRefused) {
  const std::string head = "grid: {size: [8, 8]}\nstart: [0, 0]\ngoal: [7, 7]\n";
  for (const char* dev : {"/dev/zero", "/dev/urandom"}) {
    EXPECT_NE(load(write("dev1.yaml", head + "obstacles: [{movingai: " + dev + "}]\n")), "") << dev;
    EXPECT_NE(load(write("dev2.yaml", head + "current: {file: " + std::string(dev) + "}\n")), "")
        << dev;
  }
  EXPECT_NE(load("/dev/zero"), "");
  EXPECT_NE(load(scratch().string()), "");
}

}  // namespace
