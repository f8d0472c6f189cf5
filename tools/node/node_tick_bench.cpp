// auvplan-node-tick-bench: PlannerNode::tick() times on a 128 x 128 x 32 map
// with 20% random blocks, a full frame budget of traffic every tick
// (positions along the plan at 10 Hz and repeated in between, a pop-up
// obstacle on the plan every 250 ms, one random sonar box per tick, current
// measurements, malformed and foreign frames, a new goal every 2000 ticks)
// and a full planning budget.
// Prints p50 / p99 / max; not a pass/fail test (docs/node.md has figures).
//   auvplan-node-tick-bench [--ticks N] [--max-expansions N] [--max-rx N] [--seed N]
// --adversarial: the worst input mixes per mode instead (plain, greedy,
// lattice; 2D and 3D; open water, r_max 15 unless --r-max): isolated cells
// freed and re-blocked, 4x4x4 box floods, a goal change every tick, uniform
// current floods (unchanged and changing), clear commands, full mixed RX
// queues. Prints p50 / p99 / max tick and the longest single planner call
// per scenario, and the ticks to path_valid with and without an unchanged
// current flood (docs/realtime.md).
//   auvplan-node-tick-bench --adversarial [--ticks N] [--r-max R] [--max-expansions N]
//                           [--only plain|greedy|lattice] [--dim 2|3]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <time.h>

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

// --cpu-time: whole ticks are measured in the thread's CPU time, so that
// other jobs on a shared machine do not count (the default is the monotonic
// wall clock). The node's own timing of single planner calls ("max call")
// stays on the monotonic clock: the thread CPU clock is a system call, and
// reading it around every set_blocked() would cost more than the call.
bool g_cpu_time = false;

std::uint64_t bench_now_ns() {
  timespec ts{};
  (void)clock_gettime(g_cpu_time ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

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

// ---- --adversarial -----------------------------------------------------------

struct AdvOptions {
  std::uint32_t ticks = 200;  // recorded ticks per scenario
  double r_max = 15.0;
  std::uint32_t seed = 1;
  const char* only = nullptr;
  int dim = 0;  // 0: both
  NodeConfig node;
};

struct Summary {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
  std::uint32_t max_call_us = 0;
  double max_own = 0.0;  // the node's own part of a tick (tick - planner calls)
};

Summary summarise(std::vector<double> us, std::uint32_t max_call_us) {
  Summary s;
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  auto pct = [&](double p) {
    return us[static_cast<std::size_t>(p * static_cast<double>(us.size() - 1))];
  };
  s.p50 = pct(0.50);
  s.p99 = pct(0.99);
  s.max = us.back();
  s.max_call_us = max_call_us;
  return s;
}

// One planner and node on open water (the worst case for field updates:
// every change reaches the full r_max ball), planned to path_valid.
template <class P>
struct AdvRig {
  static constexpr int kDim = P::GridType::kMoves == 8 ? 2 : 3;
  using AdvNode = PlannerNode<P, 64, 4096>;

  AdvRig(const Dims& d, const CostParams& cp, const NodeConfig& nc) : dims(d) {
    PlannerConfig pc;
    pc.dims = d;
    memory.resize(P::bytes_required(pc, cp));
    Arena arena(memory.data(), memory.size());
    planner = std::make_unique<P>();
    ok = planner->init(arena, pc, cp) == Status::kOk;
    if (!ok) return;
    node = std::make_unique<AdvNode>(bus, clock, log, *planner, nc);
    node_memory.resize(AdvNode::bytes_required(*planner));
    Arena na(node_memory.data(), node_memory.size());
    ok = node->init(na) == Status::kOk;
    start = Cell{2, 2, kDim == 3 ? 2 : 0};
    goal_a = Cell{d.width - 3, d.height - 3, kDim == 3 ? d.depth - 3 : 0};
    goal_b = Cell{d.width - 3, 2, kDim == 3 ? d.depth / 2 : 0};
  }

  template <class Msg>
  void send(Msg msg, MessageKind k) {
    msg.counter = static_cast<std::uint8_t>(counters[static_cast<int>(k)]++ % 16U);
    hal::CanFrame f;
    if (encode(msg, f) == EncodeStatus::kOk) (void)bus.inject(f);
  }
  void position() {
    send(VehiclePositionMsg{cc(start), 0, 0, 0, 0}, MessageKind::kVehiclePosition);
  }
  void goal(const Cell& g) { send(GoalMsg{cc(g), 0}, MessageKind::kGoal); }
  void uniform(float u, float v) {
    CurrentMeasurementMsg m;
    m.u_m_s = u;
    m.v_m_s = v;
    m.scope = CurrentScope::kUniform;
    send(m, MessageKind::kCurrentMeasurement);
  }
  void box(const Cell& lo, int side, bool appear) {
    ObstacleReportMsg o;
    o.min = cc(lo);
    o.max = cc(Cell{std::min(lo.x + side - 1, dims.width - 1),
                    std::min(lo.y + side - 1, dims.height - 1),
                    kDim == 3 ? std::min(lo.z + side - 1, dims.depth - 1) : 0});
    o.action = appear ? ObstacleAction::kAppear : ObstacleAction::kClear;
    send(o, MessageKind::kObstacleReport);
  }
  // A random cell away from the vehicle and both goals (their cells stay free).
  Cell random_cell(Rng& rng, int margin) {
    for (;;) {
      const Cell c{rng.below(dims.width - margin), rng.below(dims.height - margin),
                   kDim == 3 ? rng.below(dims.depth - std::min(margin, dims.depth - 1)) : 0};
      bool far = true;
      for (const Cell& e : {start, goal_a, goal_b}) {
        far = far && (std::abs(e.x - c.x) > margin + 1 || std::abs(e.y - c.y) > margin + 1 ||
                      std::abs(e.z - c.z) > margin + 1);
      }
      if (far) return c;
    }
  }
  // Ticks until path_valid (a position every 10 ticks); -1 after max_ticks.
  int settle(int max_ticks, bool current_flood, float u, float v) {
    for (int i = 1; i <= max_ticks; ++i) {
      if (i % 10 == 1) position();
      if (current_flood) {
        while (bus.pending() < node->config().max_rx_frames_per_tick) uniform(u, v);
      }
      node->tick();
      if (node->state() == PlannerState::kPathValid && !node->publishing()) return i;
    }
    return -1;
  }

  Dims dims;
  bool ok = false;
  BenchBus bus;
  port_linux::MonotonicClock clock;
  NullLog log;
  std::vector<std::uint8_t> memory;
  std::vector<std::uint8_t> node_memory;
  std::unique_ptr<P> planner;
  std::unique_ptr<AdvNode> node;
  Cell start{}, goal_a{}, goal_b{};
  unsigned counters[kMessageKindCount] = {};
};

enum class Scenario {
  kIsolated,
  kBoxFlood,
  kGoalEveryTick,
  kGoalWaypoints,
  kCurrentSame,
  kCurrentChanging,
  kClear,
  kFullRx
};
constexpr Scenario kScenarios[] = {Scenario::kIsolated,      Scenario::kBoxFlood,
                                   Scenario::kGoalEveryTick, Scenario::kGoalWaypoints,
                                   Scenario::kCurrentSame,   Scenario::kCurrentChanging,
                                   Scenario::kClear,         Scenario::kFullRx};
const char* scenario_name(Scenario s) {
  switch (s) {
    case Scenario::kIsolated: return "isolated cell free/block";
    case Scenario::kBoxFlood: return "4x4x4 box flood";
    case Scenario::kGoalEveryTick: return "goal every tick";
    case Scenario::kGoalWaypoints: return "goal every tick, waypoints";
    case Scenario::kCurrentSame: return "current flood, unchanged";
    case Scenario::kCurrentChanging: return "current flood, changing";
    case Scenario::kClear: return "clear commands";
    case Scenario::kFullRx: return "full mixed rx";
  }
  return "?";
}

template <class P>
void run_mode(const char* mode, const Dims& dims, CostParams cp, const AdvOptions& opt,
              Summary& worst) {
  cp.c = 0.5;
  cp.r_max = opt.r_max;
  cp.model = CurrentModel::kEnergy;
  cp.a = 1.0;
  cp.uniform_current = Vec3(0.3, 0.1, 0.0);
  const float u0 = 0.3F, v0 = 0.1F;
  std::printf("\n%s, %dD %d x %d x %d, r_max %.0f, budget %u expansion-equivalents/tick\n", mode,
              P::GridType::kMoves == 8 ? 2 : 3, dims.width, dims.height, dims.depth, cp.r_max,
              opt.node.max_expansions_per_tick);
  {  // ticks to path_valid with and without an unchanged current flood
    AdvRig<P> quiet(dims, cp, opt.node);
    AdvRig<P> noisy(dims, cp, opt.node);
    if (!quiet.ok || !noisy.ok) {
      std::printf("  planner memory: init failed\n");
      return;
    }
    quiet.goal(quiet.goal_a);
    noisy.goal(noisy.goal_a);
    const int tq = quiet.settle(100000, false, u0, v0);
    const int tn = noisy.settle(100000, true, u0, v0);
    const WorkCosts& wc = quiet.node->costs();
    std::printf("  work units: expansion %u, cell change %u, per-cell current %u\n",
                wc.per_expansion, wc.per_cell_change, wc.per_current_cell);
    std::printf("  first plan: %d ticks to path_valid; %d under an unchanged-current flood\n", tq,
                tn);
  }
  std::printf("  %-28s %10s %10s %10s %12s %10s\n", "scenario", "p50 us", "p99 us", "max us",
              "max call us", "own us");
  for (Scenario sc : kScenarios) {
    NodeConfig nc = opt.node;
    nc.publish_waypoints = sc == Scenario::kGoalWaypoints;  // pruning each new plan
    AdvRig<P> r(dims, cp, nc);
    r.goal(r.goal_a);
    if (r.settle(100000, false, u0, v0) < 0) {
      std::printf("  %-28s no plan\n", scenario_name(sc));
      continue;
    }
    r.node->reset_peaks();
    Rng rng{0x9E3779B97F4A7C15ULL ^ opt.seed};
    const std::uint32_t rx = opt.node.max_rx_frames_per_tick;
    Cell isolated = r.random_cell(rng, 1);
    bool isolated_blocked = false;
    std::vector<double> us;
    us.reserve(opt.ticks);
    double max_own = 0.0;
    const NodeStats before = r.node->stats();
    for (std::uint32_t t = 0; t < opt.ticks; ++t) {
      if (t % 10 == 0) r.position();
      switch (sc) {
        case Scenario::kIsolated:  // one isolated cell: blocked, freed, moved
          if (!isolated_blocked) isolated = r.random_cell(rng, 1);
          r.box(isolated, 1, !isolated_blocked);
          isolated_blocked = !isolated_blocked;
          break;
        case Scenario::kBoxFlood:
          while (r.bus.pending() < rx) r.box(r.random_cell(rng, 4), 4, rng.below(2) == 0);
          break;
        case Scenario::kGoalEveryTick:
        case Scenario::kGoalWaypoints: r.goal(t % 2 == 0 ? r.goal_b : r.goal_a); break;
        case Scenario::kCurrentSame:
          while (r.bus.pending() < rx) r.uniform(u0, v0);
          break;
        case Scenario::kCurrentChanging:
          while (r.bus.pending() < rx)
            r.uniform(static_cast<float>(rng.below(60)) * 0.01F,
                      static_cast<float>(rng.below(60)) * 0.01F);
          break;
        case Scenario::kClear:
          if (t % 10 == 9) {
            r.send(CommandMsg{CommandType::kClear, 0}, MessageKind::kCommand);
          } else {
            r.box(r.random_cell(rng, 4), 4, true);
          }
          break;
        case Scenario::kFullRx:
          while (r.bus.pending() < rx) {
            const int k = rng.below(6);
            if (k == 0)
              r.box(r.random_cell(rng, 2), 2, rng.below(2) == 0);
            else if (k == 1)
              r.position();
            else if (k == 2)
              r.uniform(static_cast<float>(rng.below(60)) * 0.01F, v0);
            else if (k == 3)
              r.goal(rng.below(2) == 0 ? r.goal_a : r.goal_b);
            else {
              hal::CanFrame f;
              f.id = k == 4 ? message_id(MessageKind::kObstacleReport) : 0x0CF00400U;
              f.flags = hal::CanFrame::kExtended;
              f.len = k == 4 ? 5 : 8;
              (void)r.bus.inject(f);
            }
          }
          break;
      }
      const std::uint64_t planner_before = r.node->stats().planner_ns;
      const std::uint64_t t0 = bench_now_ns();
      r.node->tick();
      const std::uint64_t t1 = bench_now_ns();
      const double tick_us = static_cast<double>(t1 - t0) / 1000.0;
      us.push_back(tick_us);
      const double inside =
          static_cast<double>(r.node->stats().planner_ns - planner_before) / 1000.0;
      max_own = std::max(max_own, tick_us - inside);
    }
    Summary s = summarise(us, r.node->stats().max_call_us);
    s.max_own = max_own;
    const NodeStats& after = r.node->stats();
    std::printf(
        "  %-28s %10.1f %10.1f %10.1f %12u %10.1f   %llu changed, %u coalesced, %u dropped, %u "
        "plans\n",
        scenario_name(sc), s.p50, s.p99, s.max, s.max_call_us, s.max_own,
        static_cast<unsigned long long>(after.cells_changed - before.cells_changed),
        after.obstacles_coalesced - before.obstacles_coalesced,
        after.obstacles_dropped - before.obstacles_dropped,
        after.plans_published - before.plans_published);
    worst.max_own = std::max(worst.max_own, s.max_own);
    worst.max = std::max(worst.max, s.max);
    worst.p99 = std::max(worst.p99, s.p99);
    worst.max_call_us = std::max(worst.max_call_us, s.max_call_us);
  }
}

int adversarial_main(int argc, char** argv) {
  AdvOptions opt;
  for (int i = 1; i < argc; ++i) {
    std::uint32_t r = 0;
    if (std::strcmp(argv[i], "--adversarial") == 0) continue;
    if (arg_u32(i, argc, argv, "--ticks", opt.ticks) ||
        arg_u32(i, argc, argv, "--seed", opt.seed) ||
        arg_u32(i, argc, argv, "--max-expansions", opt.node.max_expansions_per_tick) ||
        arg_u32(i, argc, argv, "--max-rx", opt.node.max_rx_frames_per_tick)) {
      continue;
    }
    if (arg_u32(i, argc, argv, "--r-max", r) && r <= 15U) {
      opt.r_max = static_cast<double>(r);
      continue;
    }
    if (arg_u32(i, argc, argv, "--dim", r) && (r == 2U || r == 3U)) {
      opt.dim = static_cast<int>(r);
      continue;
    }
    if (std::strcmp(argv[i], "--cpu-time") == 0) {
      g_cpu_time = true;
      continue;
    }
    if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) {
      opt.only = argv[++i];
      continue;
    }
    std::fprintf(stderr,
                 "usage: %s --adversarial [--ticks N] [--r-max 0..15] [--max-expansions N] "
                 "[--max-rx N] [--only plain|greedy|lattice] [--dim 2|3] [--seed N] [--cpu-time]\n",
                 argv[0]);
    return 1;
  }
  std::printf("auvplan-node-tick-bench --adversarial: %u ticks per scenario, open water, %s\n",
              opt.ticks, g_cpu_time ? "thread CPU time" : "wall time");
  auto want = [&](const char* m, int d) {
    return (opt.only == nullptr || std::strcmp(opt.only, m) == 0) && (opt.dim == 0 || opt.dim == d);
  };
  Summary worst;
  CostParams plain;
  CostParams greedy;
  greedy.k = 1.0;
  greedy.turn_mode = TurnMode::kGreedy;
  CostParams lattice;
  lattice.k = 1.0;
  lattice.turn_mode = TurnMode::kLattice;
  const Dims d2{256, 256, 1};
  const Dims d3{128, 128, 32};
  const Dims d3_lattice{64, 64, 16};
  if (want("plain", 2))
    run_mode<GridPlanner<2, CostModel<2>, false>>("plain", d2, plain, opt, worst);
  if (want("greedy", 2))
    run_mode<GridPlanner<2, CostModel<2>, false>>("greedy", d2, greedy, opt, worst);
  if (want("lattice", 2))
    run_mode<GridPlanner<2, CostModel<2>, true>>("lattice", d2, lattice, opt, worst);
  if (want("plain", 3))
    run_mode<GridPlanner<3, CostModel<3>, false>>("plain", d3, plain, opt, worst);
  if (want("greedy", 3))
    run_mode<GridPlanner<3, CostModel<3>, false>>("greedy", d3, greedy, opt, worst);
  if (want("lattice", 3))
    run_mode<GridPlanner<3, CostModel<3>, true>>("lattice", d3_lattice, lattice, opt, worst);
  std::printf(
      "\nworst over all: max tick %.1f us, p99 %.1f us, max single planner call %u us, max "
      "node-own "
      "part of a tick %.1f us\n",
      worst.max, worst.p99, worst.max_call_us, worst.max_own);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--adversarial") == 0) return adversarial_main(argc, argv);
  }
  std::uint32_t ticks = 10000;
  std::uint32_t seed = 1;
  NodeConfig cfg;  // the defaults under test
  for (int i = 1; i < argc; ++i) {
    if (arg_u32(i, argc, argv, "--ticks", ticks) || arg_u32(i, argc, argv, "--seed", seed) ||
        arg_u32(i, argc, argv, "--max-expansions", cfg.max_expansions_per_tick) ||
        arg_u32(i, argc, argv, "--max-rx", cfg.max_rx_frames_per_tick)) {
      continue;
    }
    std::fprintf(
        stderr,
        "usage: %s [--ticks N] [--max-expansions N] [--max-rx N] [--seed N]\n"
        "       %s --adversarial [options]   (the worst input mixes per mode; --adversarial "
        "--help)\n",
        argv[0], argv[0]);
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
  std::printf("budgets: %u rx frames, %u expansion-equivalents, %u tx frames per tick\n",
              cfg.max_rx_frames_per_tick, cfg.max_expansions_per_tick, cfg.max_tx_frames_per_tick);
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
