// auvplan-node-tick-bench: PlannerNode::tick() times on a 128 x 128 x 32 map
// with 20% random blocks, a full frame budget of traffic every tick
// (positions along the plan at 10 Hz and repeated in between, a pop-up
// obstacle on the plan every 250 ms, one random sonar box per tick, current
// measurements, malformed and foreign frames, a new goal every 2000 ticks)
// and a full planning budget.
// Prints p50 / p99 / max; not a pass/fail test (docs/node.md has figures).
//   auvplan-node-tick-bench [--ticks N] [--max-expansions N] [--max-rx N]
//                           [--cell-budget N] [--seed N]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/hal/can_bus.h>
#include <auvplan/node/can_codec.h>
#include <auvplan/node/planner_node.h>
#include <auvplan/port_linux/monotonic_clock.h>

namespace {

using namespace auvplan;
using namespace auvplan::node;
using Planner = GridPlanner<3, CostModel<3>, false>;
using Node = PlannerNode<Planner>;

// Scripted bus: a ring of frames to receive, every send accepted and counted.
// final, and the hal interface has a protected destructor: no deletion
// through a base pointer (clang-tidy 14 does not look at final).
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
class BenchBus final : public hal::CanBus {
 public:
  static constexpr std::size_t kCap = 1024;
  bool inject(const hal::CanFrame& f) {
    if (size_ == kCap) return false;
    rx_[(head_ + size_) % kCap] = hal::RxFrame{f, 0};
    ++size_;
    return true;
  }
  hal::CanStatus send(const hal::CanFrame& /*frame*/, std::uint32_t /*timeout_us*/) override {
    ++sent;
    return hal::CanStatus::kOk;
  }
  hal::CanStatus receive(hal::RxFrame& out) override {
    if (size_ == 0) return hal::CanStatus::kWouldBlock;
    out = rx_[head_];
    head_ = (head_ + 1) % kCap;
    --size_;
    return hal::CanStatus::kOk;
  }
  hal::CanBusState state() const override { return hal::CanBusState{}; }
  std::size_t pending() const { return size_; }
  std::uint64_t sent = 0;

 private:
  hal::RxFrame rx_[kCap] = {};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

// final, and the hal interface has a protected destructor: no deletion
// through a base pointer (clang-tidy 14 does not look at final).
// NOLINTNEXTLINE(cppcoreguidelines-virtual-class-destructor)
class NullLog final : public hal::LogSink {
 public:
  void write(hal::LogLevel /*level*/, const char* /*message*/) override {}
};

struct Rng {  // xorshift64*: reproducible across platforms
  std::uint64_t s;
  std::uint64_t next() {
    s ^= s >> 12U;
    s ^= s << 25U;
    s ^= s >> 27U;
    return s * 2685821657736338717ULL;
  }
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
};

CanCell cc(const Cell& c) {
  return CanCell{static_cast<std::uint16_t>(c.x), static_cast<std::uint16_t>(c.y),
                 static_cast<std::uint16_t>(c.z)};
}

bool arg_u32(int& i, int argc, char** argv, const char* name, std::uint32_t& out) {
  if (std::strcmp(argv[i], name) != 0 || i + 1 >= argc) return false;
  out = static_cast<std::uint32_t>(std::strtoul(argv[++i], nullptr, 10));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::uint32_t ticks = 10000;
  std::uint32_t seed = 1;
  NodeConfig cfg;  // the defaults under test
  for (int i = 1; i < argc; ++i) {
    if (arg_u32(i, argc, argv, "--ticks", ticks) || arg_u32(i, argc, argv, "--seed", seed) ||
        arg_u32(i, argc, argv, "--max-expansions", cfg.max_expansions_per_tick) ||
        arg_u32(i, argc, argv, "--max-rx", cfg.max_rx_frames_per_tick) ||
        arg_u32(i, argc, argv, "--cell-budget", cfg.cell_budget_per_tick)) {
      continue;
    }
    std::fprintf(
        stderr,
        "usage: %s [--ticks N] [--max-expansions N] [--max-rx N] [--cell-budget N] [--seed N]\n",
        argv[0]);
    return 1;
  }

  const Dims dims{128, 128, 32};
  PlannerConfig pc;
  pc.dims = dims;
  CostParams cp;
  cp.c = 0.5;
  cp.r_max = 2.0;
  const std::size_t bytes = Planner::bytes_required(pc, cp);
  std::vector<std::uint8_t> memory(bytes);
  Arena arena(memory.data(), memory.size());
  auto planner = std::make_unique<Planner>();
  if (planner->init(arena, pc, cp) != Status::kOk) return 2;
  Rng rng{0x9E3779B97F4A7C15ULL ^ seed};
  const Cell start{2, 2, 2};
  const Cell goals[2] = {{125, 125, 29}, {120, 8, 16}};
  std::uint32_t blocked = 0;
  for (std::int32_t z = 0; z < dims.depth; ++z) {
    for (std::int32_t y = 0; y < dims.height; ++y) {
      for (std::int32_t x = 0; x < dims.width; ++x) {
        if (rng.below(100) < 20) {
          (void)planner->set_blocked(Cell{x, y, z}, true);
          ++blocked;
        }
      }
    }
  }
  // keep the endpoints and their surroundings open
  for (const Cell& c : {start, goals[0], goals[1]}) {
    (void)planner->set_box(Cell{c.x - 1, c.y - 1, c.z - 1}, Cell{c.x + 1, c.y + 1, c.z + 1}, false);
  }

  BenchBus bus;
  port_linux::MonotonicClock clock;
  NullLog log;
  auto node = std::make_unique<Node>(bus, clock, log, *planner, cfg);
  std::vector<std::uint8_t> node_memory(Node::bytes_required(*planner));
  Arena na(node_memory.data(), node_memory.size());
  if (node->init(na) != Status::kOk) return 2;

  unsigned counters[kMessageKindCount] = {};
  auto send = [&](auto msg, MessageKind k) {
    msg.counter = static_cast<std::uint8_t>(counters[static_cast<int>(k)]++ % 16U);
    hal::CanFrame f;
    if (encode(msg, f) == EncodeStatus::kOk) (void)bus.inject(f);
  };

  std::vector<double> us;
  us.reserve(ticks);
  Cell vehicle = start;
  std::uint32_t along = 0;  // index into the published plan the vehicle has reached
  std::uint16_t followed_plan = 0;
  int goal_index = 0;
  send(GoalMsg{cc(goals[0]), 0}, MessageKind::kGoal);
  send(VehiclePositionMsg{cc(vehicle), 0, 0, 0, 0}, MessageKind::kVehiclePosition);

  for (std::uint32_t t = 0; t < ticks; ++t) {
    // a full frame budget of traffic every tick
    if (t % 2000 == 1999) {  // a new mission leg: full replan from scratch
      goal_index ^= 1;
      send(GoalMsg{cc(goals[goal_index]), 0}, MessageKind::kGoal);
    }
    if (t % 10 == 0 && node->published_size() > 1) {  // the vehicle moves one cell per 100 ms
      if (node->plan_id() != followed_plan) {
        followed_plan = node->plan_id();
        along = 0;
      }
      if (along + 1 < node->published_size()) ++along;
      const Cell next = node->published_cell(along);
      VehiclePositionMsg p;
      p.cell = cc(next);
      p.heading_dx = static_cast<std::int8_t>(next.x - vehicle.x);
      p.heading_dy = static_cast<std::int8_t>(next.y - vehicle.y);
      p.heading_dz = static_cast<std::int8_t>(next.z - vehicle.z);
      vehicle = next;
      send(p, MessageKind::kVehiclePosition);
    }
    const std::uint32_t ahead = along + 6U;
    if (t % 25 == 5 &&
        ahead + 2U < node->published_size()) {  // a pop-up obstacle a few cells ahead
      const std::uint32_t k = ahead;
      const Cell c = node->published_cell(k);
      ObstacleReportMsg o;
      o.min = cc(c);
      o.max = cc(Cell{std::min(c.x + 1, dims.width - 1), std::min(c.y + 1, dims.height - 1), c.z});
      send(o, MessageKind::kObstacleReport);
    }
    {  // one sonar report elsewhere per tick: a small box appears or clears
      const Cell c{rng.below(126), rng.below(126), rng.below(31)};
      ObstacleReportMsg o;
      o.min = cc(c);
      o.max = cc(Cell{c.x + rng.below(2), c.y + rng.below(2), c.z + rng.below(2)});
      o.action = rng.below(2) == 0 ? ObstacleAction::kAppear : ObstacleAction::kClear;
      bool spares = true;  // never on the vehicle or a goal (their cells must stay free)
      for (const Cell& e : {vehicle, goals[0], goals[1]}) {
        spares = spares && !(e.x >= o.min.x && e.x <= o.max.x && e.y >= o.min.y && e.y <= o.max.y &&
                             e.z >= o.min.z && e.z <= o.max.z);
      }
      if (spares) send(o, MessageKind::kObstacleReport);
    }
    while (bus.pending() < cfg.max_rx_frames_per_tick) {  // fill the frame budget
      const int kind = rng.below(10);
      if (kind < 5) {  // the same position again (nav at a higher rate)
        send(VehiclePositionMsg{cc(vehicle), 0, 0, 0, 0}, MessageKind::kVehiclePosition);
      } else if (kind < 7) {  // current measurements (this map's field is uniform: unsupported)
        CurrentMeasurementMsg m;
        m.cell = cc(vehicle);
        m.u_m_s = 0.1F;
        send(m, MessageKind::kCurrentMeasurement);
      } else if (kind < 9) {  // malformed: wrong DLC
        hal::CanFrame f;
        f.id = message_id(MessageKind::kObstacleReport);
        f.flags = hal::CanFrame::kExtended;
        f.len = 5;
        (void)bus.inject(f);
      } else {  // foreign traffic
        hal::CanFrame f;
        f.id = 0x0CF00400U;
        f.flags = hal::CanFrame::kExtended;
        f.len = 8;
        (void)bus.inject(f);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    node->tick();
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }

  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double p) {
    const std::size_t i = static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1));
    return sorted[i];
  };
  double sum = 0.0;
  for (double v : us) sum += v;
  const NodeStats& s = node->stats();
  std::printf("auvplan-node-tick-bench: %d x %d x %d map, %u blocked (%.1f%%), planner %zu MiB\n",
              dims.width, dims.height, dims.depth, blocked,
              100.0 * static_cast<double>(blocked) /
                  static_cast<double>(dims.width * dims.height * dims.depth),
              bytes >> 20U);
  std::printf("budgets: %u rx frames, %u expansions, %u cell work, %u tx frames per tick\n",
              cfg.max_rx_frames_per_tick, cfg.max_expansions_per_tick, cfg.cell_budget_per_tick,
              cfg.max_tx_frames_per_tick);
  std::printf("ticks %zu: p50 %.1f us, p99 %.1f us, p99.9 %.1f us, max %.1f us, mean %.1f us\n",
              us.size(), pct(0.50), pct(0.99), pct(0.999), sorted.back(),
              sum / static_cast<double>(us.size()));
  std::printf(
      "frames received %u (malformed %u, dropped %u, queue overruns %u), events %u, plans %u "
      "(preempted %u), expansions %llu, frames sent %llu\n",
      s.frames_received, s.frames_malformed, s.frames_dropped, s.queue_overruns, s.events_applied,
      s.plans_published, s.plans_preempted, static_cast<unsigned long long>(s.expansions),
      static_cast<unsigned long long>(bus.sent));
  std::printf("final state %s, plan %u, vehicle (%d,%d,%d)\n", planner_state_name(node->state()),
              node->plan_id(), vehicle.x, vehicle.y, vehicle.z);
  return 0;
}
