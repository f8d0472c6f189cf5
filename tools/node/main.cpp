// auvplan-node: the planner node on a SocketCAN interface.
//   auvplan-node --can vcan0 --scenario mission.yaml [--tick-ms 10] [--max-expansions N]
//   auvplan-node --can vcan0 --node-map mission.avnm ...
// Loads the map and cost parameters from a scenario file or a node map
// (`auvplan export --node-map`, node_map.h; the build without the host tools,
// AUVPLAN_BUILD_TOOLS=OFF, reads node maps only), then runs
// PlannerNode::tick() once per tick period (timerfd; not on CAN data) until
// SIGINT or SIGTERM; a plan half published then is finished first (at most
// --drain-ms, default 1 s, more). Allocates at start-up only (scenario, planner arena).
#include <net/if.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/cost_model.h>
#include <auvplan/core/grid_planner.h>
#include <auvplan/core/status.h>
#include <auvplan/node/can_codec.h>
#include <auvplan/node/node_map.h>
#include <auvplan/node/planner_node.h>
#include <auvplan/port_linux/boot_epoch.h>
#include <auvplan/port_linux/event_loop.h>
#include <auvplan/port_linux/monotonic_clock.h>
#include <auvplan/port_linux/periodic_runner.h>
#include <auvplan/port_linux/socket_can_bus.h>
#include <auvplan/port_linux/stderr_log.h>

#if AUVPLAN_NODE_SCENARIO
#include "node_map_export.h"
#include "scenario.h"
#endif

namespace {

using namespace auvplan;

constexpr int kExitUsage = 1;
constexpr int kExitSystem = 2;  // CAN interface, event loop
constexpr int kExitScenario = 3;
constexpr int kExitPlanner = 4;  // planner memory / init
constexpr int kExitNoPath = 5;   // --plan-once: no path

constexpr const char* kUsage =
    "usage: auvplan-node --can IFNAME (--scenario FILE | --node-map FILE) [options]\n"
    "\n"
    "Runs the auvplan planner node on a SocketCAN interface (protocol:\n"
    "docs/can_protocol.md, tools/can/auvplan.dbc). The scenario file gives the\n"
    "grid, the static obstacles and the cost parameters; its start and goal are\n"
    "used until VehiclePosition / Goal frames replace them. With a `geo:` block\n"
    "the node also takes VehiclePositionLocal / GoalLocal in local metres.\n"
    "\n"
    "  --can IFNAME           CAN interface, e.g. vcan0 or can0\n"
    "  --scenario FILE        scenario (YAML or JSON, docs/scenarios.md), or a\n"
    "                         node map (recognised by its magic AVNM)\n"
    "  --node-map FILE        node map only (auvplan export --node-map; docs/node.md)\n"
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
    "  --plan-once            no CAN: plan start to goal once, print the cost (exact,\n"
    "                         hex float), path length and path hash, exit 0 (path)\n"
    "                         or 5 (none); checks a map offline, and that a\n"
    "                         cross-built node plans as the host does\n"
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
    "3 invalid scenario; 4 planner memory; 5 no path (--plan-once).\n";

struct Options {
  std::string can;
  std::string scenario;
  bool node_map_only = false;  ///< --node-map: the file must be a node map
  std::string epoch_file;      // empty: random Epoch
  std::uint32_t tick_ms = 10;
  std::uint32_t drain_ms = 1000;
  node::NodeConfig node;
  bool idle = false;
  bool plan_once = false;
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
    } else if (a == "--scenario" || a == "--node-map") {
      const char* v = value(a.c_str());
      if (v == nullptr) return kExitUsage;
      if (!o.scenario.empty()) {
        std::fprintf(stderr, "auvplan-node: one --scenario or --node-map only\n");
        return kExitUsage;
      }
      o.scenario = v;
      o.node_map_only = a == "--node-map";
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
    } else if (a == "--plan-once") {
      o.plan_once = true;
    } else if (a == "--verbose") {
      o.verbose = true;
    } else {
      std::fprintf(stderr, "auvplan-node: unknown argument '%s' (see --help)\n", a.c_str());
      return kExitUsage;
    }
  }
  if ((o.can.empty() && !o.plan_once) || o.scenario.empty()) {
    std::fprintf(stderr,
                 "auvplan-node: --can and --scenario (or --node-map) are required (see --help)\n");
    return kExitUsage;
  }
  return 0;
}

// What the node takes from its input file: a scenario (host build) or a
// node map (node_map.h), one of the two pointers set.
struct Source {
  std::string file;
  int dim = 2;
  Dims dims{};
  bool corner_cutting = false;
  CostParams params{};
  Cell start{};
  Cell goal{};
  node::NodeGeo geo{};  ///< for VehiclePositionLocal / GoalLocal
  const node::NodeMap* map = nullptr;
#if AUVPLAN_NODE_SCENARIO
  const cli::Scenario* scenario = nullptr;
#endif
};

template <int kDim, bool kLattice>
int run(const Source& s, Options o) {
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
  // Static obstacles and per-cell current. A sensor mission with `prior:
  // none` starts on an empty map (the obstacles are the truth that
  // ObstacleReports reveal; docs/scenarios.md, "Sensor missions"); its node
  // map holds no obstacles.
  if (s.map != nullptr) {
    (void)node::apply_node_map(*s.map, *planner);
  }
#if AUVPLAN_NODE_SCENARIO
  if (s.scenario != nullptr) cli::apply_scenario(*s.scenario, *planner);
#endif

  if (o.plan_once) {
    // FNV-1a over the path cells: equal output means the same plan, bit for bit.
    (void)planner->set_goal(s.goal);
    (void)planner->set_start(s.start);
    const Status ps = planner->plan();
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (std::uint32_t k = 0; k < planner->path_size(); ++k) {
      const Cell c = planner->path_cell(k);
      for (const std::int32_t v : {c.x, c.y, c.z}) {
        for (int b = 0; b < 4; ++b) {
          hash ^= (static_cast<std::uint32_t>(v) >> (8 * b)) & 0xFFU;
          hash *= 0x100000001b3ULL;
        }
      }
    }
    std::printf("plan-once: %s, cost %a, %u cells, path hash %016llx\n", status_name(ps),
                planner->start_cost(), static_cast<unsigned>(planner->path_size()),
                static_cast<unsigned long long>(hash));
    return ps == Status::kOk ? 0 : kExitNoPath;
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
  o.node.geo = s.geo;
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

// Reads `path` whole (at start-up; the only file the node reads). False
// with the errno text in `why`.
bool read_file(const std::string& path, std::vector<std::uint8_t>& out, std::string& why) {
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = errno != 0 ? std::strerror(errno) : "cannot open";
    return false;
  }
  out.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    why = "read error";
    return false;
  }
  return true;
}

bool is_node_map(const std::vector<std::uint8_t>& bytes) {
  return bytes.size() >= 4 && std::memcmp(bytes.data(), "AVNM", 4) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const int pr = parse(argc, argv, o);
  if (pr == -1) return 0;
  if (pr != 0) return pr;
  std::vector<std::uint8_t> bytes;
  std::string why;
  if (!read_file(o.scenario, bytes, why)) {
    std::fprintf(stderr, "auvplan-node: %s: %s\n", o.scenario.c_str(), why.c_str());
    return kExitScenario;
  }
  Source src;
  src.file = o.scenario;
  node::NodeMap map;
#if AUVPLAN_NODE_SCENARIO
  cli::Scenario scenario;
#endif
  if (o.node_map_only || is_node_map(bytes)) {
    node::NodeMapError err;
    if (!node::parse_node_map(bytes.data(), bytes.size(), map, err)) {
      std::fprintf(stderr, "auvplan-node: %s: %s: %s (byte %u)\n", o.scenario.c_str(), err.field,
                   err.reason, static_cast<unsigned>(err.offset));
      return kExitScenario;
    }
    src.dim = map.dim;
    src.dims = map.dims;
    src.corner_cutting = map.corner_cutting;
    src.params = map.params;
    src.start = map.start;
    src.goal = map.goal;
    src.geo = node::NodeGeo{map.has_geo, map.cell_size, map.depth_step, map.z0_depth};
    src.map = &map;
  } else {
#if AUVPLAN_NODE_SCENARIO
    try {
      scenario = cli::load_scenario(o.scenario);
    } catch (const cli::ScenarioError& e) {
      std::fprintf(stderr, "auvplan-node: %s\n", e.what());
      return kExitScenario;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "auvplan-node: %s: %s\n", o.scenario.c_str(), e.what());
      return kExitScenario;
    }
    src.dim = scenario.dim;
    src.dims = scenario.dims;
    src.corner_cutting = scenario.corner_cutting;
    src.params = scenario.params;
    src.start = scenario.start;
    src.goal = scenario.goal;
    src.geo = node::NodeGeo{scenario.has_geo, scenario.geo.cell_size, scenario.geo.depth_step,
                            scenario.geo.z0_depth};
    src.scenario = &scenario;
#else
    std::fprintf(stderr,
                 "auvplan-node: %s: header.magic: not a node map (no AVNM); this build reads "
                 "node maps only (auvplan export --node-map; docs/node.md)\n",
                 o.scenario.c_str());
    return kExitScenario;
#endif
  }
  const bool lattice = src.params.turn_mode == TurnMode::kLattice && src.params.k > 0.0;
  if (src.dim == 2) return lattice ? run<2, true>(src, o) : run<2, false>(src, o);
  return lattice ? run<3, true>(src, o) : run<3, false>(src, o);
}
