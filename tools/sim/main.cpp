// auvplan-sim: a simulated vehicle on a SocketCAN interface (docs/sim.md).
//   auvplan-sim --can vcan0 --scenario mission.yaml [--speedup F] [--timeout-s N]
// Follows the latest plan auvplan-node publishes, sends VehiclePosition at
// 10 Hz and ObstacleReports from a sonar on the scenario's truth map, and
// ends at the goal with a one-line summary. Exit 0 only on arrival.
#include <net/if.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <auvplan/node/can_codec.h>
#include <auvplan/port_linux/event_loop.h>
#include <auvplan/port_linux/socket_can_bus.h>

#include "scenario.h"
#include "sim_vehicle.h"

namespace {

constexpr int kExitArrived = 0;
constexpr int kExitUsage = 1;
constexpr int kExitSystem = 2;
constexpr int kExitScenario = 3;
constexpr int kExitMission = 4;              // not arrived: timeout, blocked cell, signal
constexpr std::uint32_t kPeriodUs = 100000;  // 10 Hz

constexpr const char* kUsage =
    "usage: auvplan-sim --can IFNAME --scenario FILE [options]\n"
    "\n"
    "A simulated vehicle for auvplan-node (docs/sim.md): through-water speed\n"
    "vehicle.speed in the scenario's current, following the node's latest plan\n"
    "(cells or waypoints), VehiclePosition at 10 Hz, ObstacleReports from a sonar\n"
    "(the scenario's sensor:) on the truth map (obstacles plus event add boxes).\n"
    "\n"
    "  --can IFNAME      CAN interface, e.g. vcan0\n"
    "  --scenario FILE   the same scenario the node runs\n"
    "  --speedup F       simulated seconds per wall second, 0.1..100 (default 1)\n"
    "  --timeout-s N     wall seconds before the mission fails (default 300)\n"
    "  --help            this text\n"
    "\n"
    "Prints one summary line. Exit: 0 arrived; 1 bad arguments; 2 CAN or OS\n"
    "error; 3 invalid scenario; 4 mission failed (timeout, entered a blocked\n"
    "cell, signal).\n";

struct SimOptions {
  std::string can;
  std::string scenario;
  double speedup = 1.0;
  double timeout_s = 300.0;
};

bool sim_parse_number(const char* s, double lo, double hi, double& out) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (errno != 0 || *end != '\0' || !(v >= lo && v <= hi)) return false;
  out = v;
  return true;
}

// 0: run; -1: --help printed; >0: exit code.
int sim_parse(int argc, char** argv, SimOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    auto need = [&]() {
      if (v == nullptr) std::fprintf(stderr, "auvplan-sim: %s needs a value\n", a.c_str());
      return v != nullptr;
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return -1;
    } else if (a == "--can" || a == "--scenario") {
      if (!need()) return kExitUsage;
      (a == "--can" ? o.can : o.scenario) = v;
      ++i;
    } else if (a == "--speedup" || a == "--timeout-s") {
      if (!need()) return kExitUsage;
      const bool speed = a == "--speedup";
      const double lo = speed ? 0.1 : 1.0;
      const double hi = speed ? 100.0 : 86400.0;
      if (!sim_parse_number(v, lo, hi, speed ? o.speedup : o.timeout_s)) {
        std::fprintf(stderr, "auvplan-sim: %s: '%s' is not a number in %g..%g\n", a.c_str(), v, lo,
                     hi);
        return kExitUsage;
      }
      ++i;
    } else {
      std::fprintf(stderr, "auvplan-sim: unknown argument '%s' (see --help)\n", a.c_str());
      return kExitUsage;
    }
  }
  if (o.can.empty() || o.scenario.empty()) {
    std::fprintf(stderr, "auvplan-sim: --can and --scenario are required (see --help)\n");
    return kExitUsage;
  }
  return 0;
}

void print_summary(const auvplan::cli::Scenario& s, const auvplan::sim::SimVehicle& v) {
  const auvplan::sim::SimSummary& m = v.summary();
  std::string closest =
      "none within " + std::to_string(static_cast<int>(m.closest_window)) + " cells";
  if (m.closest >= 0.0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f cells", m.closest);
    closest = buf;
  }
  const std::string where = auvplan::cli::format_cell(v.cell(), s.dim);
  std::printf(
      "auvplan-sim: %s%s at %s: time %.1f s, distance %.1f cells, energy %.1f, %u replans (%u "
      "plans, %u rejected, %u replan requests), %u obstacle cells reported, closest approach %s\n",
      m.arrived ? "arrived" : "FAILED: ", m.arrived ? "" : m.failure.c_str(), where.c_str(),
      m.time_s, m.distance, m.energy, m.plans > 0U ? m.plans - 1U : 0U, m.plans, m.rejected,
      m.replan_requests, m.reports, closest.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  namespace node = auvplan::node;
  namespace pl = auvplan::port_linux;
  SimOptions o;
  const int pr = sim_parse(argc, argv, o);
  if (pr == -1) return 0;
  if (pr != 0) return pr;
  auvplan::cli::Scenario s;
  try {
    s = auvplan::cli::load_scenario(o.scenario);
  } catch (const auvplan::cli::ScenarioError& e) {
    std::fprintf(stderr, "auvplan-sim: %s\n", e.what());
    return kExitScenario;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "auvplan-sim: %s: %s\n", o.scenario.c_str(), e.what());
    return kExitScenario;
  }
  if (!(s.params.speed > 0.0)) {
    std::fprintf(stderr, "auvplan-sim: %s: vehicle.speed: must be > 0 to move\n", s.file.c_str());
    return kExitScenario;
  }
  auvplan::sim::SimVehicle vehicle(s);
  if (vehicle.finished()) {  // the truth map blocks start or goal
    std::fprintf(stderr, "auvplan-sim: %s: events: %s\n", s.file.c_str(),
                 vehicle.summary().failure.c_str());
    return kExitScenario;
  }

  if (if_nametoindex(o.can.c_str()) == 0) {
    std::fprintf(stderr, "auvplan-sim: can interface '%s': %s\n", o.can.c_str(),
                 std::strerror(errno));
    return kExitSystem;
  }
  pl::SocketCanBus bus;
  const std::uint32_t ids[] = {node::message_id(node::MessageKind::kPlanHeader),
                               node::message_id(node::MessageKind::kWaypoint)};
  const pl::Status bs = bus.open(o.can.c_str(), ids, sizeof ids / sizeof ids[0]);
  if (!bs.ok()) {
    std::fprintf(stderr, "auvplan-sim: can interface '%s': %s\n", o.can.c_str(), bs.message());
    return kExitSystem;
  }
  pl::EventLoop loop;
  const pl::Status ls = loop.init(-1, kPeriodUs);
  if (!ls.ok()) {
    std::fprintf(stderr, "auvplan-sim: %s\n", ls.message());
    return kExitSystem;
  }
  std::fprintf(stderr, "auvplan-sim: %s on %s: from %s to %s, speed %g, speedup %g\n",
               s.file.c_str(), o.can.c_str(), auvplan::cli::format_cell(s.start, s.dim).c_str(),
               auvplan::cli::format_cell(s.goal, s.dim).c_str(), s.params.speed, o.speedup);

  std::vector<auvplan::hal::CanFrame> out;
  std::uint64_t ticks = 0;
  std::uint32_t tx_failed = 0;
  const double dt = o.speedup * static_cast<double>(kPeriodUs) * 1e-6;
  while (!vehicle.finished()) {
    const pl::Wakeup w = loop.wait();
    if (w.stop) {
      vehicle.fail("stopped by signal " + std::to_string(w.stop_signal));
      break;
    }
    if (!w.tick) continue;
    ticks += w.ticks;
    auvplan::hal::RxFrame rx;
    while (bus.receive(rx) == auvplan::hal::CanStatus::kOk) vehicle.on_frame(rx.frame);
    out.clear();
    vehicle.step(dt, out);
    for (const auvplan::hal::CanFrame& f : out) {
      if (bus.send(f, 20000) != auvplan::hal::CanStatus::kOk) ++tx_failed;
    }
    if (static_cast<double>(ticks) * kPeriodUs * 1e-6 > o.timeout_s)
      vehicle.fail("timeout after " + std::to_string(static_cast<int>(o.timeout_s)) + " s");
  }
  // the last position at the goal, so the node knows
  out.clear();
  vehicle.step(0.0, out);
  for (const auvplan::hal::CanFrame& f : out) (void)bus.send(f, 20000);
  if (tx_failed != 0U) std::fprintf(stderr, "auvplan-sim: %u frames not sent\n", tx_failed);
  print_summary(s, vehicle);
  return vehicle.summary().arrived ? kExitArrived : kExitMission;
}
