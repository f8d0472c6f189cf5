// auvplan-node: the planner node on a SocketCAN interface.
//   auvplan-node --can vcan0 --scenario mission.yaml [--tick-ms 10] [--max-expansions N]
// Loads the map and cost parameters from a scenario file, then runs
// PlannerNode::tick() once per tick period (timerfd; not on CAN data) until
// SIGINT or SIGTERM; a plan half published then is finished first (at most
// --drain-ms, default 1 s, more). Allocates at start-up only (scenario, planner arena).
#include <net/if.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>
#include <auvplan/node/can_codec.h>
#include <auvplan/node/planner_node.h>
#include <auvplan/port_linux/boot_epoch.h>
#include <auvplan/port_linux/event_loop.h>
#include <auvplan/port_linux/monotonic_clock.h>
#include <auvplan/port_linux/periodic_runner.h>
#include <auvplan/port_linux/socket_can_bus.h>
#include <auvplan/port_linux/stderr_log.h>

#include "scenario.h"

namespace {

using namespace auvplan;

constexpr int kExitUsage = 1;
constexpr int kExitSystem = 2;  // CAN interface, event loop
constexpr int kExitScenario = 3;
constexpr int kExitPlanner = 4;  // planner memory / init

constexpr const char* kUsage =
    "usage: auvplan-node --can IFNAME --scenario FILE [options]\n"
    "\n"
    "Runs the auvplan planner node on a SocketCAN interface (protocol:\n"
    "docs/can_protocol.md, tools/can/auvplan.dbc). The scenario file gives the\n"
    "grid, the static obstacles and the cost parameters; its start and goal are\n"
    "used until VehiclePosition / Goal frames replace them. With a `geo:` block\n"
    "the node also takes VehiclePositionLocal / GoalLocal in local metres.\n"
    "\n"
    "  --can IFNAME           CAN interface, e.g. vcan0 or can0\n"
    "  --scenario FILE        scenario (YAML or JSON, docs/scenarios.md)\n"
    "  --tick-ms N            tick period in ms (default 10)\n"
    "  --max-expansions N     work budget per tick in expansion-equivalents\n"
    "                         (default 2000; docs/realtime.md)\n"
    "  --max-rx N             frames read per tick (default 32)\n"
    "  --max-tx N             frames sent per tick (default 32)\n"
    "  --current-deadband-mm N  current change (mm/s) that is ignored (default 20)\n"
    "  --current-interval-ms N  least time between applied current changes\n"
    "                         (default 1000)\n"
    "  --stale-ms N           position age that reports input_stale (default 2000)\n"
    "  --publish cells|waypoints  every path cell (default), or line-of-sight\n"
    "                         waypoints (docs/node.md)\n"
    "  --waypoint-span N      path cells scanned per waypoint (default 16)\n"
    "  --idle                 ignore the scenario's start/goal; wait for CAN\n"
    "  --epoch-file FILE      persisted boot counter for the Heartbeat Epoch\n"
    "                         (+1 per start; default: a random Epoch)\n"
    "  --drain-ms N           after SIGINT/SIGTERM, time to finish a plan being\n"
    "                         published (default 1000; 0: exit at once)\n"
    "  --verbose              debug log\n"
    "  --help                 this text\n"
    "\n"
    "On SIGINT/SIGTERM a plan being published is sent to its end first (at\n"
    "most --drain-ms), then the node exits.\n"
    "Exit: 0 after SIGINT/SIGTERM; 1 bad arguments; 2 CAN interface, boot\n"
    "counter or OS error;\n"
    "3 invalid scenario; 4 planner memory.\n";

struct Options {
  std::string can;
  std::string scenario;
  std::string epoch_file;  // empty: random Epoch
  std::uint32_t tick_ms = 10;
  std::uint32_t drain_ms = 1000;
  node::NodeConfig node;
  bool idle = false;
  bool verbose = false;
};

bool parse_u32(const char* s, std::uint32_t lo, std::uint32_t hi, std::uint32_t& out) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (errno != 0 || *end != '\0' || s[0] == '-' || v < lo || v > hi) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

// 0: run; -1: --help printed; >0: exit code.
int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "auvplan-node: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    auto number = [&](const char* name, std::uint32_t lo, std::uint32_t hi, std::uint32_t& out) {
      const char* v = value(name);
      if (v == nullptr) return false;
      if (!parse_u32(v, lo, hi, out)) {
        std::fprintf(stderr, "auvplan-node: %s: '%s' is not a number in %u..%u\n", name, v, lo, hi);
        return false;
      }
      return true;
    };
    std::uint32_t n = 0;
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return -1;
    } else if (a == "--can") {
      const char* v = value("--can");
      if (v == nullptr) return kExitUsage;
      o.can = v;
    } else if (a == "--scenario") {
      const char* v = value("--scenario");
      if (v == nullptr) return kExitUsage;
      o.scenario = v;
    } else if (a == "--tick-ms") {
      if (!number("--tick-ms", 1, 10000, o.tick_ms)) return kExitUsage;
    } else if (a == "--max-expansions") {
      if (!number("--max-expansions", 1, 100000000, o.node.max_expansions_per_tick))
        return kExitUsage;
    } else if (a == "--max-rx") {
      if (!number("--max-rx", 1, 100000, o.node.max_rx_frames_per_tick)) return kExitUsage;
    } else if (a == "--max-tx") {
      if (!number("--max-tx", 1, 100000, o.node.max_tx_frames_per_tick)) return kExitUsage;
    } else if (a == "--current-deadband-mm") {
      if (!number("--current-deadband-mm", 0, 10000, n)) return kExitUsage;
      o.node.current_deadband_m_s = static_cast<double>(n) / 1000.0;
    } else if (a == "--current-interval-ms") {
      if (!number("--current-interval-ms", 0, 3600000, n)) return kExitUsage;
      o.node.current_min_interval_ns = std::uint64_t{n} * 1000000ULL;
    } else if (a == "--stale-ms") {
      if (!number("--stale-ms", 1, 3600000, n)) return kExitUsage;
      o.node.stale_timeout_ns = std::uint64_t{n} * 1000000ULL;
    } else if (a == "--publish") {
      const char* v = value("--publish");
      if (v == nullptr) return kExitUsage;
      const std::string m = v;
      if (m != "waypoints" && m != "cells") {
        std::fprintf(stderr, "auvplan-node: --publish: '%s' is not 'waypoints' or 'cells'\n", v);
        return kExitUsage;
      }
      o.node.publish_waypoints = m == "waypoints";
    } else if (a == "--waypoint-span") {
      if (!number("--waypoint-span", 2, 4096, o.node.waypoint_span)) return kExitUsage;
    } else if (a == "--epoch-file") {
      const char* v = value("--epoch-file");
      if (v == nullptr) return kExitUsage;
      o.epoch_file = v;
    } else if (a == "--drain-ms") {
      if (!number("--drain-ms", 0, 600000, o.drain_ms)) return kExitUsage;
    } else if (a == "--idle") {
      o.idle = true;
    } else if (a == "--verbose") {
      o.verbose = true;
    } else {
      std::fprintf(stderr, "auvplan-node: unknown argument '%s' (see --help)\n", a.c_str());
      return kExitUsage;
    }
  }
  if (o.can.empty() || o.scenario.empty()) {
    std::fprintf(stderr, "auvplan-node: --can and --scenario are required (see --help)\n");
    return kExitUsage;
  }
  return 0;
}

template <int kDim, bool kLattice>
int run(const cli::Scenario& s, Options o) {
  using Planner = GridPlanner<kDim, CostModel<kDim>, kLattice>;
  using Node = node::PlannerNode<Planner>;

  // ---- start-up: the only allocations
  PlannerConfig cfg;
  cfg.dims = s.dims;
  cfg.corner_cutting = s.corner_cutting;
  const std::size_t bytes = Planner::bytes_required(cfg, s.params);
  std::vector<std::uint8_t> memory(bytes);
  Arena arena(memory.data(), memory.size());
  auto planner = std::make_unique<Planner>();
  Status st = planner->init(arena, cfg, s.params);
  if (st != Status::kOk) {
    std::fprintf(stderr, "auvplan-node: planner init (%zu bytes): %s\n", bytes, status_name(st));
    return kExitPlanner;
  }
  // A sensor mission with `prior: none` starts on an empty map: the
  // obstacles are the truth that ObstacleReports reveal (docs/scenarios.md, "Sensor missions").
  const bool prior = !s.sensor.enabled || s.sensor.prior_static;
  if (prior) {
    for (const cli::Box& b : s.obstacles) (void)planner->set_box(b.lo, b.hi, true);
  }
  if (s.current.per_cell()) {
    for (std::int32_t z = 0; z < s.dims.depth; ++z) {
      for (std::int32_t y = 0; y < s.dims.height; ++y) {
        for (std::int32_t x = 0; x < s.dims.width; ++x) {
          const Cell c{x, y, z};
          (void)planner->set_current(c, s.current.at(c));
        }
      }
    }
  }

  // Check the interface first, for a plain message ("No such device").
  if (if_nametoindex(o.can.c_str()) == 0) {
    std::fprintf(stderr, "auvplan-node: can interface '%s': %s\n", o.can.c_str(),
                 std::strerror(errno));
    return kExitSystem;
  }
  port_linux::SocketCanBus bus;
  const std::uint32_t ids[] = {node::message_id(node::MessageKind::kCommand),
                               node::message_id(node::MessageKind::kVehiclePosition),
                               node::message_id(node::MessageKind::kObstacleReport),
                               node::message_id(node::MessageKind::kGoal),
                               node::message_id(node::MessageKind::kCurrentMeasurement),
                               node::message_id(node::MessageKind::kVehiclePositionLocal),
                               node::message_id(node::MessageKind::kGoalLocal)};
  const port_linux::Status bs = bus.open(o.can.c_str(), ids, sizeof ids / sizeof ids[0]);
  if (!bs.ok()) {
    std::fprintf(stderr, "auvplan-node: can interface '%s': %s\n", o.can.c_str(), bs.message());
    return kExitSystem;
  }
  // The Epoch of this run (docs/node.md "Restarts"): taken before the first
  // Heartbeat, after the CAN checks, so that a start that fails early does
  // not use up a boot count.
  const port_linux::Status es =
      port_linux::boot_epoch(o.epoch_file.empty() ? nullptr : o.epoch_file.c_str(), o.node.epoch);
  if (!es.ok()) {
    std::fprintf(stderr, "auvplan-node: %s\n", es.message());
    return kExitSystem;
  }
  port_linux::MonotonicClock clock;
  port_linux::StderrLog log(o.verbose ? hal::LogLevel::kDebug : hal::LogLevel::kInfo);
  // The scenario's `geo:` block converts VehiclePositionLocal / GoalLocal.
  o.node.geo = node::NodeGeo{s.has_geo, s.geo.cell_size, s.geo.depth_step, s.geo.z0_depth};
  auto node = std::make_unique<Node>(bus, clock, log, *planner, o.node);
  std::vector<std::uint8_t> node_memory(Node::bytes_required(*planner));
  Arena node_arena(node_memory.data(), node_memory.size());
  if (node->init(node_arena) != Status::kOk) {
    std::fprintf(stderr, "auvplan-node: node init failed\n");
    return kExitPlanner;
  }
  if (!o.idle) {
    (void)node->set_goal(s.goal);
    (void)node->set_position(s.start);
    node->start();
  }
  // The loop waits on the tick timer and the stop signals only, not on the
  // CAN socket: the node drains it by max_rx frames per tick, the kernel
  // buffers what comes in between (overflow: RxOverruns), and socket errors
  // (interface down) arrive through receive() as rx errors.
  port_linux::EventLoop loop;
  const port_linux::Status ls = loop.init(-1, o.tick_ms * 1000U);
  if (!ls.ok()) {
    std::fprintf(stderr, "auvplan-node: %s\n", ls.message());
    return kExitSystem;
  }
  std::fprintf(stderr,
               "auvplan-node: %s on %s: %dD %s, %d x %d x %d cells, planner %zu KiB, tick %u ms, "
               "%u expansions, %u rx / %u tx frames per tick, publishing %s, epoch %u\n",
               s.file.c_str(), o.can.c_str(), kDim, kLattice ? "lattice" : "plain", s.dims.width,
               s.dims.height, s.dims.depth, bytes >> 10U, o.tick_ms, o.node.max_expansions_per_tick,
               o.node.max_rx_frames_per_tick, o.node.max_tx_frames_per_tick,
               o.node.publish_waypoints ? "waypoints" : "cells",
               static_cast<unsigned>(o.node.epoch));

  // ---- run: no allocation from here on. tick() runs on the timer only
  // (port_linux::run_periodic, docs/node.md "The daemon").
  // The node logs into the ring of `log`; its lines reach stderr here,
  // after each tick, without blocking (port_linux/stderr_log.h).
  log.drain();
  const port_linux::RunSummary run = port_linux::run_periodic(loop, [&node, &log] {
    node->tick();
    log.drain();
  });
  // A stop in the middle of a publication: keep ticking (on the timer, at
  // most --drain-ms) until the plan's last waypoint is out, so that a
  // receiver is not left with a header and part of its waypoints.
  const bool was_publishing = node->publishing();
  const std::uint64_t drain_ticks = port_linux::drain_periodic(
      loop,
      [&node, &log] {
        node->tick();
        log.drain();
      },
      [&node] { return node->publishing(); },
      (std::uint64_t{o.drain_ms} + o.tick_ms - 1U) / o.tick_ms);
  while (log.drain() > 0) {
  }
  if (was_publishing) {
    std::fprintf(stderr, "auvplan-node: publication %s after %llu more ticks\n",
                 node->publishing() ? "still unfinished" : "finished",
                 static_cast<unsigned long long>(drain_ticks));
  }
  const node::NodeStats& ns = node->stats();
  std::fprintf(stderr,
               "auvplan-node: stopped by signal %d: %u ticks (%llu missed), %u frames received, "
               "%u malformed, %u dropped, %u counter jumps, %u rx errors, %u plans published, "
               "%u tx deferred, %u tx errors, %llu expansions, %llu poll errors\n",
               run.stop_signal, ns.ticks, static_cast<unsigned long long>(loop.missed_ticks()),
               ns.frames_received, ns.frames_malformed, ns.frames_dropped, ns.counter_jumps,
               ns.rx_errors, ns.plans_published, ns.tx_deferred, ns.tx_errors,
               static_cast<unsigned long long>(ns.expansions),
               static_cast<unsigned long long>(run.poll_errors));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const int pr = parse(argc, argv, o);
  if (pr == -1) return 0;
  if (pr != 0) return pr;
  cli::Scenario s;
  try {
    s = cli::load_scenario(o.scenario);
  } catch (const cli::ScenarioError& e) {
    std::fprintf(stderr, "auvplan-node: %s\n", e.what());
    return kExitScenario;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "auvplan-node: %s: %s\n", o.scenario.c_str(), e.what());
    return kExitScenario;
  }
  const bool lattice = s.params.turn_mode == TurnMode::kLattice && s.params.k > 0.0;
  if (s.dim == 2) return lattice ? run<2, true>(s, o) : run<2, false>(s, o);
  return lattice ? run<3, true>(s, o) : run<3, false>(s, o);
}
