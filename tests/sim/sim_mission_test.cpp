// auvplan-sim's vehicle against the real PlannerNode in one process: the
// frames go between them through an in-memory bus, the node ticks every
// 10 ms and the vehicle every 100 ms of simulated time. The mission must
// end at the goal, never in a blocked cell (SimVehicle checks the truth
// map on every sub-step), after obstacles were discovered and replanned.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/node/planner_node.h>

#include "scenario.h"
#include "sim_vehicle.h"

namespace {

using namespace auvplan;

// Owned by value, never deleted through the interface.
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
struct QueueBus final : public hal::CanBus {
  std::deque<hal::CanFrame> rx;
  std::vector<hal::CanFrame> tx;
  hal::CanStatus send(const hal::CanFrame& f, std::uint32_t) override {
    tx.push_back(f);
    return hal::CanStatus::kOk;
  }
  hal::CanStatus receive(hal::RxFrame& out) override {
    if (rx.empty()) return hal::CanStatus::kWouldBlock;
    out = hal::RxFrame{rx.front(), 0};
    rx.pop_front();
    return hal::CanStatus::kOk;
  }
  hal::CanBusState state() const override { return {}; }
};

// Owned by value, never deleted through the interface.
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
struct TestClock final : public hal::Clock {
  std::uint64_t t = 0;
  std::uint64_t now_ns() const override { return t; }
};

// Owned by value, never deleted through the interface.
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
struct NullLog final : public hal::LogSink {
  void write(hal::LogLevel, const char*) override {}
};

template <int kDim>
sim::SimSummary run_mission(const cli::Scenario& s, double max_s, bool waypoints = false) {
  using Planner = GridPlanner<kDim, CostModel<kDim>, false>;
  using Node = node::PlannerNode<Planner>;
  PlannerConfig cfg;
  cfg.dims = s.dims;
  cfg.corner_cutting = s.corner_cutting;
  std::vector<std::uint8_t> mem(Planner::bytes_required(cfg, s.params));
  Arena arena(mem.data(), mem.size());
  auto planner = std::make_unique<Planner>();
  EXPECT_EQ(planner->init(arena, cfg, s.params), Status::kOk);
  if (!s.sensor.enabled || s.sensor.prior_static) {
    for (const cli::Box& b : s.obstacles) (void)planner->set_box(b.lo, b.hi, true);
  }
  QueueBus bus;
  TestClock clock;
  NullLog log;
  node::NodeConfig config;
  config.publish_waypoints = waypoints;
  auto n = std::make_unique<Node>(bus, clock, log, *planner, config);
  std::vector<std::uint8_t> nmem(Node::bytes_required(*planner));
  Arena narena(nmem.data(), nmem.size());
  EXPECT_EQ(n->init(narena), Status::kOk);
  (void)n->set_goal(s.goal);
  (void)n->set_position(s.start);
  n->start();
  sim::SimVehicle v(s);
  std::vector<hal::CanFrame> out;
  for (int tick = 0; tick < static_cast<int>(max_s * 100) && !v.finished(); ++tick) {
    clock.t += 10000000ULL;
    n->tick();
    if (tick % 10 != 9) continue;
    for (const hal::CanFrame& f : bus.tx) v.on_frame(f);
    bus.tx.clear();
    out.clear();
    v.step(0.1, out);
    for (const hal::CanFrame& f : out) bus.rx.push_back(f);
  }
  if (!v.finished()) v.fail("timeout");
  return v.summary();
}

std::string data(const char* rel) { return std::string(AUVPLAN_SOURCE_DIR) + "/" + rel; }

class SimMissionPublish : public ::testing::TestWithParam<bool> {};

TEST_P(SimMissionPublish, VcanScenarioArrivesAfterDiscoveries) {
  const cli::Scenario s = cli::load_scenario(data("tests/vcan/sim_mission_scenario.json"));
  const sim::SimSummary m = run_mission<2>(s, 400.0, GetParam());
  EXPECT_TRUE(m.arrived) << m.failure;
  EXPECT_GT(m.reports, 0U);
  EXPECT_GE(m.plans, 2U);
  EXPECT_GE(m.closest, 0.0);
  std::printf("mission: time %.1f s, distance %.1f, energy %.1f, %u plans, %u reports\n", m.time_s,
              m.distance, m.energy, m.plans, m.reports);
}

// Random maps, 2D and 3D, nothing known up front, a uniform current: every
// mission that has a path on the truth map must arrive (a blocked start or
// goal is cleared first), never entering a blocked cell.
TEST_P(SimMissionPublish, RandomUnknownMapsArrive) {
  std::uint64_t seed = 12345;
  auto rnd = [&seed](std::uint32_t n) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::int32_t>((seed >> 33) % n);
  };
  for (int trial = 0; trial < 8; ++trial) {
    const bool three = trial % 2 == 1;
    std::string json =
        three ? R"({"grid": {"size": [16, 16, 6]}, "start": [0, 0, 0], "goal": [15, 15, 5],)"
              : R"({"grid": {"size": [24, 24]}, "start": [0, 0], "goal": [23, 23],)";
    json +=
        R"("cost": {"obstacle": {"c": 0.0, "r_max": 0.0}, "turn": {"k": 0.0, "mode": "greedy"}, "current": {"a": 0.0, "model": "none"}},)";
    json += three ? R"("current": {"uniform": [0.3, -0.1, 0.0]},)"
                  : R"("current": {"uniform": [0.0, 0.3]},)";
    json += R"("sensor": {"range": 4, "prior": "none"}, "obstacles": [)";
    const int boxes = three ? 14 : 18;
    for (int b = 0; b < boxes; ++b) {
      const std::int32_t x = 2 + rnd(three ? 11 : 19), y = 2 + rnd(three ? 11 : 19);
      if (b > 0) json += ",";
      if (three) {
        json += "{\"box\": [[" + std::to_string(x) + "," + std::to_string(y) + ",0],[" +
                std::to_string(x + rnd(3)) + "," + std::to_string(y + rnd(3)) + "," +
                std::to_string(rnd(5)) + "]]}";
      } else {
        json += "{\"box\": [[" + std::to_string(x) + "," + std::to_string(y) + "],[" +
                std::to_string(x + rnd(3)) + "," + std::to_string(y + rnd(3)) + "]]}";
      }
    }
    json += "]}";
    SCOPED_TRACE(json);
    const cli::Scenario s = cli::load_scenario_text(json, "random.json");
    const sim::SimSummary m =
        three ? run_mission<3>(s, 600.0, GetParam()) : run_mission<2>(s, 600.0, GetParam());
    EXPECT_TRUE(m.arrived) << m.failure;
  }
}

INSTANTIATE_TEST_SUITE_P(CellsAndWaypoints, SimMissionPublish, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "waypoints" : "cells";
                         });

// Manual: AUVPLAN_SIM_SCENARIO=FILE runs that mission in process (docs/sim.md).
TEST(SimMission, ScenarioFromEnvironment) {
  const char* file = std::getenv("AUVPLAN_SIM_SCENARIO");
  if (file == nullptr) GTEST_SKIP() << "AUVPLAN_SIM_SCENARIO not set";
  const cli::Scenario s = cli::load_scenario(file);
  const bool wp = std::getenv("AUVPLAN_SIM_WAYPOINTS") != nullptr;
  const sim::SimSummary m =
      s.dim == 2 ? run_mission<2>(s, 3600.0, wp) : run_mission<3>(s, 3600.0, wp);
  std::printf(
      "mission %s: %s, time %.1f s, distance %.1f, energy %.1f, %u plans, %u reports, "
      "closest %.2f\n",
      file, m.arrived ? "arrived" : m.failure.c_str(), m.time_s, m.distance, m.energy, m.plans,
      m.reports, m.closest);
  EXPECT_TRUE(m.arrived) << m.failure;
}

}  // namespace
