// Prints a short, fixed planner session as `candump -L` lines, encoded by the
// real codec (used by docs/can_protocol.md and dbc_canmatrix_check.py).
//   can_example_frames           candump -L log
//   can_example_frames --expect  one JSON line per frame: DBC name and the
//                                physical signal values that were encoded
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <auvplan/node/can_codec.h>

namespace {

using auvplan::hal::CanFrame;
using namespace auvplan::node;

bool g_expect = false;
int g_line = 0;
TxCounters g_tx;

void emit(MessageKind kind, const CanFrame& f, const std::string& signals) {
  if (g_expect) {
    std::printf("{\"name\": \"%s\", \"signals\": {%s}}\n", message_name(kind), signals.c_str());
  } else {
    // Fixed timestamps, 10 ms apart, so that the log is reproducible.
    const long usec = 10000L * g_line;
    std::printf("(1717000000.%06ld) vcan0 %08X#", usec, static_cast<unsigned>(f.id));
    for (unsigned i = 0; i < f.len; ++i) {
      std::printf("%02X", static_cast<unsigned>(f.data[i]));
    }
    std::printf("\n");
  }
  ++g_line;
}

std::string kv(const char* name, double value) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "\"%s\": %.6f", name, value);
  return buf;
}

std::string ks(const char* name, const char* value) {
  return std::string("\"") + name + "\": \"" + value + "\"";
}

std::string cell(const char* prefix, const CanCell& c) {
  const std::string p(prefix);
  return kv((p + "X").c_str(), c.x) + ", " + kv((p + "Y").c_str(), c.y) + ", " +
         kv((p + "Z").c_str(), c.z);
}

template <typename Msg>
CanFrame must_encode(const Msg& msg) {
  CanFrame f;
  if (encode(msg, f) != EncodeStatus::kOk) {
    std::fprintf(stderr, "can_example_frames: encode failed\n");
    std::exit(1);
  }
  return f;
}

void goal(CanCell c) {
  GoalMsg m{c, g_tx.next(MessageKind::kGoal)};
  emit(MessageKind::kGoal, must_encode(m), cell("Cell", c) + ", " + kv("Counter", m.counter));
}

void position(CanCell c, int dx, int dy, int dz) {
  VehiclePositionMsg m;
  m.cell = c;
  m.heading_dx = static_cast<std::int8_t>(dx);
  m.heading_dy = static_cast<std::int8_t>(dy);
  m.heading_dz = static_cast<std::int8_t>(dz);
  m.counter = g_tx.next(MessageKind::kVehiclePosition);
  emit(MessageKind::kVehiclePosition, must_encode(m),
       cell("Cell", c) + ", " + kv("HeadingDx", dx) + ", " + kv("HeadingDy", dy) + ", " +
           kv("HeadingDz", dz) + ", " + kv("Counter", m.counter));
}

void position_local(double east, double north, double depth, double course, bool valid) {
  VehiclePositionLocalMsg m;
  m.east_m = east;
  m.north_m = north;
  m.depth_m = depth;
  m.course_deg = course;
  m.course_valid = valid;
  m.counter = g_tx.next(MessageKind::kVehiclePositionLocal);
  emit(MessageKind::kVehiclePositionLocal, must_encode(m),
       kv("East", east) + ", " + kv("North", north) + ", " + kv("Depth", depth) + ", " +
           kv("Course", course) + ", " + ks("CourseValid", valid ? "valid" : "invalid") + ", " +
           kv("Counter", m.counter));
}

void goal_local(double east, double north, double depth) {
  GoalLocalMsg m{east, north, depth, g_tx.next(MessageKind::kGoalLocal)};
  emit(MessageKind::kGoalLocal, must_encode(m),
       kv("East", east) + ", " + kv("North", north) + ", " + kv("Depth", depth) + ", " +
           kv("Counter", m.counter));
}

void command(CommandType type, const char* name) {
  CommandMsg m{type, g_tx.next(MessageKind::kCommand)};
  emit(MessageKind::kCommand, must_encode(m),
       ks("CommandType", name) + ", " + kv("Counter", m.counter));
}

// The run of the example node (Heartbeat Epoch, 0..15).
constexpr std::uint8_t kExampleEpoch = 5;

void heartbeat(PlannerState state, const char* name, std::uint32_t uptime, std::uint16_t plan) {
  HeartbeatMsg m{state, uptime, plan, g_tx.next(MessageKind::kHeartbeat), kExampleEpoch};
  emit(MessageKind::kHeartbeat, must_encode(m),
       ks("State", name) + ", " + kv("Epoch", m.epoch) + ", " + kv("UptimeS", uptime) + ", " +
           kv("PlanId", plan) + ", " + kv("Counter", m.counter));
}

void plan(std::uint16_t id, const CanCell* cells, std::uint16_t count, double cost) {
  PlanHeaderMsg h{id, count, cost, g_tx.next(MessageKind::kPlanHeader)};
  emit(MessageKind::kPlanHeader, must_encode(h),
       kv("PlanId", id) + ", " + kv("WaypointCount", count) + ", " + kv("Cost", cost) + ", " +
           kv("Counter", h.counter));
  for (std::uint16_t i = 0; i < count; ++i) {
    WaypointMsg w{static_cast<std::uint8_t>(id & 0xFFU), i, cells[i],
                  g_tx.next(MessageKind::kWaypoint)};
    emit(MessageKind::kWaypoint, must_encode(w),
         kv("PlanIdLow", w.plan_id_low) + ", " + kv("Sequence", i) + ", " + cell("Cell", cells[i]) +
             ", " + kv("Counter", w.counter));
  }
}

void obstacle(CanCell lo, CanCell hi, ObstacleAction action, const char* name) {
  ObstacleReportMsg m{lo, hi, action, g_tx.next(MessageKind::kObstacleReport)};
  emit(MessageKind::kObstacleReport, must_encode(m),
       cell("Min", lo) + ", " + cell("Max", hi) + ", " + ks("Action", name) + ", " +
           kv("Counter", m.counter));
}

void current(CanCell c, float u, float v, float w, CurrentScope scope, const char* name) {
  CurrentMeasurementMsg m;
  m.cell = c;
  m.u_m_s = u;
  m.v_m_s = v;
  m.w_m_s = w;
  m.scope = scope;
  m.counter = g_tx.next(MessageKind::kCurrentMeasurement);
  emit(MessageKind::kCurrentMeasurement, must_encode(m),
       cell("Cell", c) + ", " + kv("CurrentU", static_cast<double>(u)) + ", " +
           kv("CurrentV", static_cast<double>(v)) + ", " + kv("CurrentW", static_cast<double>(w)) +
           ", " + ks("Scope", name) + ", " + kv("Counter", m.counter));
}

void diagnostics(std::uint32_t rx, std::uint32_t bad, std::uint32_t dropped, std::uint32_t overruns,
                 std::uint32_t jumps, std::uint32_t expansions, std::uint32_t step_us) {
  DiagnosticsRxMsg a{rx, bad, g_tx.next(MessageKind::kDiagnosticsRx)};
  emit(MessageKind::kDiagnosticsRx, must_encode(a),
       kv("FramesReceived", rx) + ", " + kv("FramesMalformed", bad) + ", " +
           kv("Counter", a.counter));
  DiagnosticsDropsMsg b{dropped, overruns, jumps, g_tx.next(MessageKind::kDiagnosticsDrops)};
  emit(MessageKind::kDiagnosticsDrops, must_encode(b),
       kv("FramesDropped", dropped) + ", " + kv("RxOverruns", overruns) + ", " +
           kv("CounterJumps", jumps) + ", " + kv("Counter", b.counter));
  DiagnosticsPlannerMsg c{expansions, step_us, g_tx.next(MessageKind::kDiagnosticsPlanner)};
  emit(MessageKind::kDiagnosticsPlanner, must_encode(c),
       kv("Expansions", expansions) + ", " + kv("LastStepUs", step_us) + ", " +
           kv("Counter", c.counter));
}

void diagnostics_tx(std::uint32_t deferred, std::uint32_t errors, BusState state,
                    const char* state_name, std::uint32_t bus_offs) {
  DiagnosticsTxMsg m{deferred, errors, state, bus_offs, g_tx.next(MessageKind::kDiagnosticsTx)};
  emit(MessageKind::kDiagnosticsTx, must_encode(m),
       kv("TxDeferred", deferred) + ", " + kv("TxErrors", errors) + ", " +
           ks("BusState", state_name) + ", " + kv("BusOffCount", bus_offs) + ", " +
           kv("Counter", m.counter));
}

}  // namespace

int main(int argc, char** argv) {
  g_expect = argc > 1 && std::strcmp(argv[1], "--expect") == 0;
  goal({5, 6, 2});
  position({2, 3, 1}, 0, 0, 0);
  current({0, 0, 0}, 0.5F, -0.25F, 0.0F, CurrentScope::kUniform, "uniform");
  command(CommandType::kStart, "start");
  heartbeat(PlannerState::kPlanning, "planning", 12, 0);
  const CanCell path1[] = {{2, 3, 1}, {3, 4, 1}, {4, 5, 2}, {5, 6, 2}};
  plan(1, path1, 4, 4.83);
  position({3, 4, 1}, 1, 1, 0);
  obstacle({4, 5, 0}, {4, 5, 3}, ObstacleAction::kAppear, "appear");
  obstacle({9, 9, 1}, {9, 9, 1}, ObstacleAction::kClear, "clear");
  const CanCell path2[] = {{3, 4, 1}, {4, 4, 2}, {5, 5, 2}, {5, 6, 2}};
  plan(2, path2, 4, 6.35);
  heartbeat(PlannerState::kPathValid, "path_valid", 13, 2);
  current({7, 8, 1}, -1.23F, 0.04F, -0.1F, CurrentScope::kCell, "cell");
  command(CommandType::kReplan, "replan");
  diagnostics(1234, 2, 1, 0, 3, 812, 95);
  diagnostics_tx(481, 0, BusState::kErrorPassive, "error_passive", 1);
  // The same vehicle and goal in local metres (georeference: 5 m cells,
  // 2 m layers from 10 m depth): goal (5, 6, 2), vehicle (3, 4, 1) then (4, 4, 1).
  goal_local(25.0, 30.0, 14.0);
  position_local(15.25, 19.0, 12.5, 42.0, true);
  position_local(20.0, 21.5, 12.0, 0.0, false);
  return 0;
}
