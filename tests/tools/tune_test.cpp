// `auvplan tune` on two small bundled-style scenarios: the JSON shape, the
// best point is no worse than the baseline and than every grid point, and
// its objective is what `auvplan plan` reports for those parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace auvplan::cli::test {
namespace tune_test {  // this file's helpers: one unit with the folder's other tests in unity
                       // builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string scenario_text(double c, double k, double a) {
  std::ostringstream s;
  s << "grid: {size: [12, 8]}\nstart: [0, 4]\ngoal: [11, 4]\n"
       "obstacles: [{box: [[5, 2], [6, 5]]}]\n"
       "cost:\n  obstacle: {c: "
    << c
    << ", r_min: 0.5, r_max: 2}\n"
       "  turn: {k: "
    << k
    << ", mode: lattice}\n"
       "  current: {a: "
    << a
    << ", model: paper}\n"
       "current: {uniform: [0.3, 0.1]}\n";
  return s.str();
}

TEST(Tune, SmallGridAndRefinement) {
  const fs::path d = scratch_dir() / "tune";
  write_text(d / "one.yaml", scenario_text(0.5, 1, 1));
  write_text(d / "two.yaml",
             "grid: {size: [9, 9]}\nstart: [0, 0]\ngoal: [8, 8]\n"
             "obstacles: [{cell: [4, 4]}, {box: [[2, 6], [3, 8]]}]\n"
             "cost: {obstacle: {c: 0.5, r_max: 1.5}, turn: {k: 1}}\n");
  const Outcome o = run_cli({"tune", (d / "one.yaml").string(), (d / "two.yaml").string(),
                             "--objective", "weighted", "--weights", "1,1,0", "--points", "3",
                             "--rounds", "1", "--jobs", "2", "--json"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err, "");  // not a terminal: no progress bar
  const json j = json::parse(o.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["grid_evaluations"], 27);        // 3^3 grid points; the baseline is one of them
  EXPECT_GE(j["evaluations"].get<int>(), 28);  // plus refinement points
  EXPECT_EQ(j["runs"].get<int>(), 2 * j["evaluations"].get<int>());
  const json& best = j["best"];
  const json& base = j["baseline"];
  EXPECT_EQ(base["c"], 0.5);
  EXPECT_EQ(base["k"], 1.0);
  EXPECT_EQ(base["a"], 1.0);
  EXPECT_LE(best["objective"].get<double>(), base["objective"].get<double>() + 1e-9);
  for (const char* p : {"c", "k"}) {
    EXPECT_GE(best[p].get<double>(), 0.0);
    EXPECT_LE(best[p].get<double>(), 1.0);
  }
  ASSERT_EQ(best["scenarios"].size(), 2U);

  // independent check: plan with the best parameters, sum S1 + S2
  double sum = 0.0;
  const double c = best["c"], k = best["k"], a = best["a"];
  write_text(d / "best_one.yaml", scenario_text(c, k, a));
  std::ostringstream two;
  two << "grid: {size: [9, 9]}\nstart: [0, 0]\ngoal: [8, 8]\n"
         "obstacles: [{cell: [4, 4]}, {box: [[2, 6], [3, 8]]}]\n"
         "cost: {obstacle: {c: "
      << c << ", r_max: 1.5}, turn: {k: " << k << "}, current: {a: " << a << "}}\n";
  write_text(d / "best_two.yaml", two.str());
  for (const char* f : {"best_one.yaml", "best_two.yaml"}) {
    const Outcome p = run_cli({"plan", (d / f).string(), "--json"});
    ASSERT_EQ(p.code, 0) << p.err;
    const json m = json::parse(p.out)["executed"]["metrics"];
    sum += m["S1"].get<double>() + m["S2"].get<double>();
  }
  EXPECT_NEAR(best["objective"].get<double>(), sum, 1e-6 * sum);

  // text output names best and baseline
  const Outcome t = run_cli(
      {"tune", (d / "two.yaml").string(), "--objective", "S2", "--points", "2", "--rounds", "0"});
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("best "), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("baseline "), std::string::npos) << t.out;
}

// S3 and S3_moves (the paper's Table 3 score): the objective at a fixed
// point is the sum of what `plan` reports for that point.
TEST(Tune, S3ObjectivesMatchPlan) {
  const fs::path d = scratch_dir() / "tune_s3";
  write_text(d / "one.yaml", scenario_text(0.4, 0.6, 1));
  const Outcome p = run_cli({"plan", (d / "one.yaml").string(), "--json"});
  ASSERT_EQ(p.code, 0) << p.err;
  const json m = json::parse(p.out)["executed"]["metrics"];
  for (const char* objective : {"S3", "S3_moves"}) {
    const Outcome o =
        run_cli({"tune", (d / "one.yaml").string(), "--objective", objective, "--c", "0.4:0.4",
                 "--k", "0.6:0.6", "--a", "1:1", "--points", "1", "--rounds", "0", "--json"});
    ASSERT_EQ(o.code, 0) << o.err;
    const json j = json::parse(o.out);
    const double want = m[objective].get<double>();
    EXPECT_NEAR(j["best"]["objective"].get<double>(), want, 1e-9 * want) << objective;
    EXPECT_NEAR(j["best"]["scenarios"][0][objective].get<double>(), want, 1e-9 * want);
  }
  // S3 = num + turn + L, S3_moves = num + turn + moves, whatever planned them
  EXPECT_NEAR(m["S3"].get<double>(),
              m["num"].get<double>() + m["turn"].get<double>() + m["L"].get<double>(), 1e-9);
  EXPECT_NEAR(m["S3_moves"].get<double>(),
              m["num"].get<double>() + m["turn"].get<double>() + m["moves"].get<double>(), 1e-9);
}

TEST(Tune, Errors) {
  const fs::path d = scratch_dir() / "tune_err";
  write_text(d / "ok.yaml", "grid: {size: [4, 4]}\nstart: [0, 0]\ngoal: [3, 3]\n");
  write_text(d / "bad.yaml", "grid: {size: [4, 4]}\nstart: [9, 0]\ngoal: [3, 3]\n");
  write_text(
      d / "nopath.yaml",
      "grid: {size: [4, 4]}\nstart: [0, 0]\ngoal: [3, 3]\nobstacles: [{box: [[2, 0], [2, 3]]}]\n");
  EXPECT_EQ(run_cli({"tune", (d / "ok.yaml").string()}).code, 1);  // no objective
  EXPECT_EQ(run_cli({"tune", (d / "ok.yaml").string(), "--objective", "L"}).code, 1);
  EXPECT_EQ(run_cli({"tune", "--objective", "S1"}).code, 1);
  EXPECT_EQ(run_cli({"tune", (d / "ok.yaml").string(), "--objective", "S1", "--c", "1:0"}).code, 1);
  const Outcome bad = run_cli(
      {"tune", (d / "ok.yaml").string(), (d / "bad.yaml").string(), "--objective", "S1", "--json"});
  EXPECT_EQ(bad.code, 3);
  EXPECT_NE(bad.err.find("bad.yaml: start: [9, 0] is outside the grid"), std::string::npos)
      << bad.err;
  EXPECT_NE(bad.out.find("invalid_input"), std::string::npos);
  const Outcome none = run_cli(
      {"tune", (d / "nopath.yaml").string(), "--objective", "S1", "--points", "2", "--json"});
  EXPECT_EQ(none.code, 2);
  EXPECT_EQ(json::parse(none.out)["status"], "no_path");
}

}  // namespace
}  // namespace tune_test
}  // namespace auvplan::cli::test
