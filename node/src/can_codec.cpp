#include <auvplan/node/can_codec.h>

#include <type_traits>

#include <auvplan/node/can_bits.h>
#include <auvplan/node/can_dbc.h>

namespace auvplan::node {
namespace {

using hal::CanFrame;

// The C++ enums must cover the VAL_ tables exactly (the generator checks
// that each table covers its signal's [min|max]).
static_assert(static_cast<std::int64_t>(CommandType::kReplan) == dbc::kCommandCommandType.raw_max);
static_assert(static_cast<std::int64_t>(CommandType::kStart) == dbc::kCommandCommandType.raw_min);
static_assert(static_cast<std::int64_t>(ObstacleAction::kClear) ==
              dbc::kObstacleReportAction.raw_max);
static_assert(static_cast<std::int64_t>(CurrentScope::kUniform) ==
              dbc::kCurrentMeasurementScope.raw_max);
static_assert(static_cast<std::int64_t>(PlannerState::kInputStale) == dbc::kHeartbeatState.raw_max);
static_assert(static_cast<std::int64_t>(BusState::kErrorActive) ==
              dbc::kDiagnosticsTxBusState.raw_min);
static_assert(static_cast<std::int64_t>(BusState::kBusOff) == dbc::kDiagnosticsTxBusState.raw_max);
static_assert(dbc::kVehiclePositionCellX.raw_max == kCanMaxCellXY);
static_assert(dbc::kVehiclePositionCellZ.raw_max == kCanMaxCellZ);
static_assert(std::is_trivially_copyable_v<InboundMessage>);
static_assert(dbc::kVehiclePositionLocalEast.raw_min * 0.25 == kCanLocalMinM);
static_assert(dbc::kVehiclePositionLocalEast.raw_max * 0.25 == kCanLocalMaxM);
static_assert(dbc::kVehiclePositionLocalDepth.raw_max * 0.5 == kCanMaxDepthM);
static_assert(dbc::kGoalLocalEast.raw_max == dbc::kVehiclePositionLocalEast.raw_max);

// Builds a payload; the first field that does not fit marks the frame bad.
class Packer {
 public:
  void put(const SignalSpec& spec, std::int64_t raw) noexcept {
    if (raw < spec.raw_min || raw > spec.raw_max) {
      ok_ = false;
      return;
    }
    put_signal_raw(data_, spec, raw);
  }

  // Counters that are defined to wrap on the bus (diagnostics).
  void put_wrapping(const SignalSpec& spec, std::uint64_t value) noexcept {
    put_bits(data_, spec.start_bit, spec.length, value & low_mask(spec.length));
  }

  void put_saturating(const SignalSpec& spec, std::uint64_t value) noexcept {
    const auto max = static_cast<std::uint64_t>(spec.raw_max);
    put_bits(data_, spec.start_bit, spec.length, value > max ? max : value);
  }

  // physical -> nearest raw step, clamped to the DBC range; NaN is rejected.
  void put_physical(const SignalSpec& spec, double physical) noexcept {
    const double scaled = (physical - spec.offset) / spec.factor;
    if (!(scaled == scaled)) {
      ok_ = false;
      return;
    }
    const auto lo = static_cast<double>(spec.raw_min);
    const auto hi = static_cast<double>(spec.raw_max);
    std::int64_t raw = spec.raw_min;
    if (scaled >= hi) {
      raw = spec.raw_max;
    } else if (scaled > lo) {
      // Round half away from zero without <cmath> (keeps the node libm-free);
      // the sign is handled here, which the rounding check cannot see.
      // NOLINTBEGIN(bugprone-incorrect-roundings)
      raw = scaled >= 0.0 ? static_cast<std::int64_t>(scaled + 0.5)
                          : -static_cast<std::int64_t>(-scaled + 0.5);
      // NOLINTEND(bugprone-incorrect-roundings)
    }
    put_signal_raw(data_, spec, raw);
  }

  // physical -> nearest raw step (halves away from zero), rejected (not
  // clamped) when it falls outside the DBC range; NaN and inf are rejected.
  void put_physical_strict(const SignalSpec& spec, double physical) noexcept {
    const double scaled = (physical - spec.offset) / spec.factor;
    const auto lo = static_cast<double>(spec.raw_min);
    const auto hi = static_cast<double>(spec.raw_max);
    if (!(scaled >= lo - 1.0 && scaled <= hi + 1.0)) {  // NaN too; keeps the cast defined
      ok_ = false;
      return;
    }
    // NOLINTBEGIN(bugprone-incorrect-roundings)
    const std::int64_t raw = scaled >= 0.0 ? static_cast<std::int64_t>(scaled + 0.5)
                                           : -static_cast<std::int64_t>(-scaled + 0.5);
    // NOLINTEND(bugprone-incorrect-roundings)
    put(spec, raw);
  }

  void reject() noexcept { ok_ = false; }

  [[nodiscard]] EncodeStatus finish(std::uint32_t id, CanFrame& frame) const noexcept {
    if (!ok_) {
      return EncodeStatus::kOutOfRange;
    }
    frame.id = id;
    frame.flags = CanFrame::kExtended;
    frame.len = 8U;
    for (unsigned i = 0; i < 8U; ++i) {
      frame.data[i] = data_[i];
    }
    return EncodeStatus::kOk;
  }

 private:
  std::uint8_t data_[8] = {};
  bool ok_ = true;
};

// Reads signals of a frame already checked by check_frame().
class Unpacker {
 public:
  explicit Unpacker(const CanFrame& frame) noexcept : frame_(frame) {}

  // Raw value in range, or marks the frame out of range (and returns raw_min
  // so that the caller's narrowing cast is harmless).
  template <typename T>
  [[nodiscard]] T get(const SignalSpec& spec) noexcept {
    const std::int64_t raw = get_signal_raw(frame_.data, spec);
    if (raw < spec.raw_min || raw > spec.raw_max) {
      ok_ = false;
      return static_cast<T>(spec.raw_min);
    }
    return static_cast<T>(raw);
  }

  [[nodiscard]] float get_float(const SignalSpec& spec) noexcept {
    const auto raw = get<std::int64_t>(spec);
    return static_cast<float>(static_cast<double>(raw) * spec.factor + spec.offset);
  }

  [[nodiscard]] double get_double(const SignalSpec& spec) noexcept {
    const auto raw = get<std::int64_t>(spec);
    return static_cast<double>(raw) * spec.factor + spec.offset;
  }

  void reject() noexcept { ok_ = false; }
  [[nodiscard]] bool ok() const noexcept { return ok_; }

 private:
  const CanFrame& frame_;
  bool ok_ = true;
};

[[nodiscard]] DecodeStatus check_frame(const CanFrame& frame, std::uint32_t id,
                                       std::uint64_t used_bits) noexcept {
  if ((frame.flags & (CanFrame::kRemote | CanFrame::kError)) != 0U) {
    return DecodeStatus::kNotDataFrame;
  }
  if ((frame.flags & CanFrame::kExtended) == 0U) {
    return DecodeStatus::kNotExtended;
  }
  if (frame.id != id) {
    return DecodeStatus::kWrongId;
  }
  if (frame.len != 8U) {
    return DecodeStatus::kWrongLength;
  }
  if ((load_le64(frame.data) & ~used_bits) != 0U) {
    return DecodeStatus::kOutOfRange;  // reserved bit set
  }
  return DecodeStatus::kOk;
}

void put_cell(Packer& p, const CanCell& c, const SignalSpec& x, const SignalSpec& y,
              const SignalSpec& z) noexcept {
  p.put(x, c.x);
  p.put(y, c.y);
  p.put(z, c.z);
}

[[nodiscard]] CanCell get_cell(Unpacker& u, const SignalSpec& x, const SignalSpec& y,
                               const SignalSpec& z) noexcept {
  CanCell c;
  c.x = u.get<std::uint16_t>(x);
  c.y = u.get<std::uint16_t>(y);
  c.z = u.get<std::uint16_t>(z);
  return c;
}

[[nodiscard]] bool box_ordered(const CanCell& lo, const CanCell& hi) noexcept {
  return lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z;
}

[[nodiscard]] std::int64_t as_raw(CommandType v) noexcept { return static_cast<std::int64_t>(v); }
[[nodiscard]] std::int64_t as_raw(ObstacleAction v) noexcept {
  return static_cast<std::int64_t>(v);
}
[[nodiscard]] std::int64_t as_raw(CurrentScope v) noexcept { return static_cast<std::int64_t>(v); }
[[nodiscard]] std::int64_t as_raw(PlannerState v) noexcept { return static_cast<std::int64_t>(v); }
[[nodiscard]] std::int64_t as_raw(BusState v) noexcept { return static_cast<std::int64_t>(v); }

// East, north, depth of a local-metres message (same layout in both).
void put_local(Packer& p, double east, double north, double depth, const SignalSpec& se,
               const SignalSpec& sn, const SignalSpec& sd) noexcept {
  p.put_physical_strict(se, east);
  p.put_physical_strict(sn, north);
  p.put_physical_strict(sd, depth);
}

// Course in [0, 360) -> nearest 6-degree step; 360 after rounding wraps to 0.
void put_course(Packer& p, double course_deg) noexcept {
  if (!(course_deg >= 0.0 && course_deg < 360.0)) {
    p.reject();
    return;
  }
  const SignalSpec& spec = dbc::kVehiclePositionLocalCourse;
  // NOLINTNEXTLINE(bugprone-incorrect-roundings): course_deg >= 0 here
  std::int64_t raw = static_cast<std::int64_t>(course_deg / spec.factor + 0.5);
  if (raw > spec.raw_max) raw = 0;
  p.put(spec, raw);
}

[[nodiscard]] std::size_t index_of(MessageKind kind) noexcept {
  const auto i = static_cast<std::size_t>(kind);
  AUVPLAN_ASSERT(i < kMessageKindCount);
  return i;
}

struct MessageInfo {
  std::uint32_t id;
  const char* name;
};

// Indexed by MessageKind.
constexpr MessageInfo kMessages[kMessageKindCount] = {
    {dbc::kCommandId, "Command"},
    {dbc::kVehiclePositionId, "VehiclePosition"},
    {dbc::kObstacleReportId, "ObstacleReport"},
    {dbc::kGoalId, "Goal"},
    {dbc::kCurrentMeasurementId, "CurrentMeasurement"},
    {dbc::kHeartbeatId, "Heartbeat"},
    {dbc::kPlanHeaderId, "PlanHeader"},
    {dbc::kWaypointId, "Waypoint"},
    {dbc::kDiagnosticsRxId, "DiagnosticsRx"},
    {dbc::kDiagnosticsDropsId, "DiagnosticsDrops"},
    {dbc::kDiagnosticsPlannerId, "DiagnosticsPlanner"},
    {dbc::kDiagnosticsTxId, "DiagnosticsTx"},
    {dbc::kVehiclePositionLocalId, "VehiclePositionLocal"},
    {dbc::kGoalLocalId, "GoalLocal"},
};

}  // namespace

// ---- encode -------------------------------------------------------------------

EncodeStatus encode(const CommandMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put(dbc::kCommandCommandType, as_raw(msg.command));
  p.put(dbc::kCommandCounter, msg.counter);
  return p.finish(dbc::kCommandId, frame);
}

EncodeStatus encode(const VehiclePositionMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  put_cell(p, msg.cell, dbc::kVehiclePositionCellX, dbc::kVehiclePositionCellY,
           dbc::kVehiclePositionCellZ);
  p.put(dbc::kVehiclePositionHeadingDx, msg.heading_dx);
  p.put(dbc::kVehiclePositionHeadingDy, msg.heading_dy);
  p.put(dbc::kVehiclePositionHeadingDz, msg.heading_dz);
  p.put(dbc::kVehiclePositionCounter, msg.counter);
  return p.finish(dbc::kVehiclePositionId, frame);
}

EncodeStatus encode(const ObstacleReportMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  put_cell(p, msg.min, dbc::kObstacleReportMinX, dbc::kObstacleReportMinY,
           dbc::kObstacleReportMinZ);
  put_cell(p, msg.max, dbc::kObstacleReportMaxX, dbc::kObstacleReportMaxY,
           dbc::kObstacleReportMaxZ);
  p.put(dbc::kObstacleReportAction, as_raw(msg.action));
  p.put(dbc::kObstacleReportCounter, msg.counter);
  if (!box_ordered(msg.min, msg.max)) {
    p.reject();
  }
  return p.finish(dbc::kObstacleReportId, frame);
}

EncodeStatus encode(const GoalMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  put_cell(p, msg.cell, dbc::kGoalCellX, dbc::kGoalCellY, dbc::kGoalCellZ);
  p.put(dbc::kGoalCounter, msg.counter);
  return p.finish(dbc::kGoalId, frame);
}

EncodeStatus encode(const CurrentMeasurementMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  put_cell(p, msg.cell, dbc::kCurrentMeasurementCellX, dbc::kCurrentMeasurementCellY,
           dbc::kCurrentMeasurementCellZ);
  p.put_physical(dbc::kCurrentMeasurementCurrentU, static_cast<double>(msg.u_m_s));
  p.put_physical(dbc::kCurrentMeasurementCurrentV, static_cast<double>(msg.v_m_s));
  p.put_physical(dbc::kCurrentMeasurementCurrentW, static_cast<double>(msg.w_m_s));
  p.put(dbc::kCurrentMeasurementScope, as_raw(msg.scope));
  p.put(dbc::kCurrentMeasurementCounter, msg.counter);
  return p.finish(dbc::kCurrentMeasurementId, frame);
}

EncodeStatus encode(const HeartbeatMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put(dbc::kHeartbeatState, as_raw(msg.state));
  p.put(dbc::kHeartbeatEpoch, msg.epoch);
  p.put(dbc::kHeartbeatUptimeS, msg.uptime_s);
  p.put(dbc::kHeartbeatPlanId, msg.plan_id);
  p.put(dbc::kHeartbeatCounter, msg.counter);
  return p.finish(dbc::kHeartbeatId, frame);
}

EncodeStatus encode(const PlanHeaderMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put(dbc::kPlanHeaderPlanId, msg.plan_id);
  p.put(dbc::kPlanHeaderWaypointCount, msg.waypoint_count);
  if (msg.cost < 0.0) {
    p.reject();  // a cost is never negative; NaN is rejected by put_physical
  }
  p.put_physical(dbc::kPlanHeaderCost, msg.cost);
  p.put(dbc::kPlanHeaderCounter, msg.counter);
  return p.finish(dbc::kPlanHeaderId, frame);
}

EncodeStatus encode(const WaypointMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put(dbc::kWaypointPlanIdLow, msg.plan_id_low);
  p.put(dbc::kWaypointSequence, msg.sequence);
  put_cell(p, msg.cell, dbc::kWaypointCellX, dbc::kWaypointCellY, dbc::kWaypointCellZ);
  p.put(dbc::kWaypointCounter, msg.counter);
  return p.finish(dbc::kWaypointId, frame);
}

EncodeStatus encode(const DiagnosticsRxMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put_wrapping(dbc::kDiagnosticsRxFramesReceived, msg.frames_received);
  p.put_wrapping(dbc::kDiagnosticsRxFramesMalformed, msg.frames_malformed);
  p.put(dbc::kDiagnosticsRxCounter, msg.counter);
  return p.finish(dbc::kDiagnosticsRxId, frame);
}

EncodeStatus encode(const DiagnosticsDropsMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put_wrapping(dbc::kDiagnosticsDropsFramesDropped, msg.frames_dropped);
  p.put_wrapping(dbc::kDiagnosticsDropsRxOverruns, msg.rx_overruns);
  p.put_wrapping(dbc::kDiagnosticsDropsCounterJumps, msg.counter_jumps);
  p.put(dbc::kDiagnosticsDropsCounter, msg.counter);
  return p.finish(dbc::kDiagnosticsDropsId, frame);
}

EncodeStatus encode(const DiagnosticsPlannerMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put_wrapping(dbc::kDiagnosticsPlannerExpansions, msg.expansions);
  p.put_saturating(dbc::kDiagnosticsPlannerLastStepUs, msg.last_step_us);
  p.put(dbc::kDiagnosticsPlannerCounter, msg.counter);
  return p.finish(dbc::kDiagnosticsPlannerId, frame);
}

EncodeStatus encode(const DiagnosticsTxMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  p.put_wrapping(dbc::kDiagnosticsTxTxDeferred, msg.tx_deferred);
  p.put_wrapping(dbc::kDiagnosticsTxTxErrors, msg.tx_errors);
  p.put(dbc::kDiagnosticsTxBusState, as_raw(msg.bus_state));
  p.put_wrapping(dbc::kDiagnosticsTxBusOffCount, msg.bus_off_count);
  p.put(dbc::kDiagnosticsTxCounter, msg.counter);
  return p.finish(dbc::kDiagnosticsTxId, frame);
}

EncodeStatus encode(const VehiclePositionLocalMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  put_local(p, msg.east_m, msg.north_m, msg.depth_m, dbc::kVehiclePositionLocalEast,
            dbc::kVehiclePositionLocalNorth, dbc::kVehiclePositionLocalDepth);
  put_course(p, msg.course_deg);
  p.put(dbc::kVehiclePositionLocalCourseValid, msg.course_valid ? 1 : 0);
  p.put(dbc::kVehiclePositionLocalCounter, msg.counter);
  return p.finish(dbc::kVehiclePositionLocalId, frame);
}

EncodeStatus encode(const GoalLocalMsg& msg, CanFrame& frame) noexcept {
  Packer p;
  put_local(p, msg.east_m, msg.north_m, msg.depth_m, dbc::kGoalLocalEast, dbc::kGoalLocalNorth,
            dbc::kGoalLocalDepth);
  p.put(dbc::kGoalLocalCounter, msg.counter);
  return p.finish(dbc::kGoalLocalId, frame);
}

// ---- decode -------------------------------------------------------------------

DecodeStatus decode(const CanFrame& frame, CommandMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kCommandId, dbc::kCommandUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  CommandMsg out;
  out.command = static_cast<CommandType>(u.get<std::uint8_t>(dbc::kCommandCommandType));
  out.counter = u.get<std::uint8_t>(dbc::kCommandCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, VehiclePositionMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kVehiclePositionId, dbc::kVehiclePositionUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  VehiclePositionMsg out;
  out.cell = get_cell(u, dbc::kVehiclePositionCellX, dbc::kVehiclePositionCellY,
                      dbc::kVehiclePositionCellZ);
  out.heading_dx = u.get<std::int8_t>(dbc::kVehiclePositionHeadingDx);
  out.heading_dy = u.get<std::int8_t>(dbc::kVehiclePositionHeadingDy);
  out.heading_dz = u.get<std::int8_t>(dbc::kVehiclePositionHeadingDz);
  out.counter = u.get<std::uint8_t>(dbc::kVehiclePositionCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, ObstacleReportMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kObstacleReportId, dbc::kObstacleReportUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  ObstacleReportMsg out;
  out.min =
      get_cell(u, dbc::kObstacleReportMinX, dbc::kObstacleReportMinY, dbc::kObstacleReportMinZ);
  out.max =
      get_cell(u, dbc::kObstacleReportMaxX, dbc::kObstacleReportMaxY, dbc::kObstacleReportMaxZ);
  out.action = static_cast<ObstacleAction>(u.get<std::uint8_t>(dbc::kObstacleReportAction));
  out.counter = u.get<std::uint8_t>(dbc::kObstacleReportCounter);
  if (!box_ordered(out.min, out.max)) {
    u.reject();
  }
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, GoalMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kGoalId, dbc::kGoalUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  GoalMsg out;
  out.cell = get_cell(u, dbc::kGoalCellX, dbc::kGoalCellY, dbc::kGoalCellZ);
  out.counter = u.get<std::uint8_t>(dbc::kGoalCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, CurrentMeasurementMsg& msg) noexcept {
  const DecodeStatus s =
      check_frame(frame, dbc::kCurrentMeasurementId, dbc::kCurrentMeasurementUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  CurrentMeasurementMsg out;
  out.cell = get_cell(u, dbc::kCurrentMeasurementCellX, dbc::kCurrentMeasurementCellY,
                      dbc::kCurrentMeasurementCellZ);
  out.u_m_s = u.get_float(dbc::kCurrentMeasurementCurrentU);
  out.v_m_s = u.get_float(dbc::kCurrentMeasurementCurrentV);
  out.w_m_s = u.get_float(dbc::kCurrentMeasurementCurrentW);
  out.scope = static_cast<CurrentScope>(u.get<std::uint8_t>(dbc::kCurrentMeasurementScope));
  out.counter = u.get<std::uint8_t>(dbc::kCurrentMeasurementCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, HeartbeatMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kHeartbeatId, dbc::kHeartbeatUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  HeartbeatMsg out;
  out.state = static_cast<PlannerState>(u.get<std::uint8_t>(dbc::kHeartbeatState));
  out.uptime_s = u.get<std::uint32_t>(dbc::kHeartbeatUptimeS);
  out.plan_id = u.get<std::uint16_t>(dbc::kHeartbeatPlanId);
  out.epoch = u.get<std::uint8_t>(dbc::kHeartbeatEpoch);
  out.counter = u.get<std::uint8_t>(dbc::kHeartbeatCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, PlanHeaderMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kPlanHeaderId, dbc::kPlanHeaderUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  PlanHeaderMsg out;
  out.plan_id = u.get<std::uint16_t>(dbc::kPlanHeaderPlanId);
  out.waypoint_count = u.get<std::uint16_t>(dbc::kPlanHeaderWaypointCount);
  out.cost = u.get_double(dbc::kPlanHeaderCost);
  out.counter = u.get<std::uint8_t>(dbc::kPlanHeaderCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, WaypointMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kWaypointId, dbc::kWaypointUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  WaypointMsg out;
  out.plan_id_low = u.get<std::uint8_t>(dbc::kWaypointPlanIdLow);
  out.sequence = u.get<std::uint16_t>(dbc::kWaypointSequence);
  out.cell = get_cell(u, dbc::kWaypointCellX, dbc::kWaypointCellY, dbc::kWaypointCellZ);
  out.counter = u.get<std::uint8_t>(dbc::kWaypointCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, DiagnosticsRxMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kDiagnosticsRxId, dbc::kDiagnosticsRxUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  DiagnosticsRxMsg out;
  out.frames_received = u.get<std::uint32_t>(dbc::kDiagnosticsRxFramesReceived);
  out.frames_malformed = u.get<std::uint32_t>(dbc::kDiagnosticsRxFramesMalformed);
  out.counter = u.get<std::uint8_t>(dbc::kDiagnosticsRxCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, DiagnosticsDropsMsg& msg) noexcept {
  const DecodeStatus s =
      check_frame(frame, dbc::kDiagnosticsDropsId, dbc::kDiagnosticsDropsUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  DiagnosticsDropsMsg out;
  out.frames_dropped = u.get<std::uint32_t>(dbc::kDiagnosticsDropsFramesDropped);
  out.rx_overruns = u.get<std::uint32_t>(dbc::kDiagnosticsDropsRxOverruns);
  out.counter_jumps = u.get<std::uint32_t>(dbc::kDiagnosticsDropsCounterJumps);
  out.counter = u.get<std::uint8_t>(dbc::kDiagnosticsDropsCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, DiagnosticsPlannerMsg& msg) noexcept {
  const DecodeStatus s =
      check_frame(frame, dbc::kDiagnosticsPlannerId, dbc::kDiagnosticsPlannerUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  DiagnosticsPlannerMsg out;
  out.expansions = u.get<std::uint32_t>(dbc::kDiagnosticsPlannerExpansions);
  out.last_step_us = u.get<std::uint32_t>(dbc::kDiagnosticsPlannerLastStepUs);
  out.counter = u.get<std::uint8_t>(dbc::kDiagnosticsPlannerCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, DiagnosticsTxMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kDiagnosticsTxId, dbc::kDiagnosticsTxUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  DiagnosticsTxMsg out;
  out.tx_deferred = u.get<std::uint32_t>(dbc::kDiagnosticsTxTxDeferred);
  out.tx_errors = u.get<std::uint32_t>(dbc::kDiagnosticsTxTxErrors);
  out.bus_state = static_cast<BusState>(u.get<std::uint8_t>(dbc::kDiagnosticsTxBusState));
  out.bus_off_count = u.get<std::uint32_t>(dbc::kDiagnosticsTxBusOffCount);
  out.counter = u.get<std::uint8_t>(dbc::kDiagnosticsTxCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, VehiclePositionLocalMsg& msg) noexcept {
  const DecodeStatus s =
      check_frame(frame, dbc::kVehiclePositionLocalId, dbc::kVehiclePositionLocalUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  VehiclePositionLocalMsg out;
  out.east_m = u.get_double(dbc::kVehiclePositionLocalEast);
  out.north_m = u.get_double(dbc::kVehiclePositionLocalNorth);
  out.depth_m = u.get_double(dbc::kVehiclePositionLocalDepth);
  out.course_deg = u.get_double(dbc::kVehiclePositionLocalCourse);
  out.course_valid = u.get<std::uint8_t>(dbc::kVehiclePositionLocalCourseValid) != 0U;
  out.counter = u.get<std::uint8_t>(dbc::kVehiclePositionLocalCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

DecodeStatus decode(const CanFrame& frame, GoalLocalMsg& msg) noexcept {
  const DecodeStatus s = check_frame(frame, dbc::kGoalLocalId, dbc::kGoalLocalUsedBits);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  Unpacker u(frame);
  GoalLocalMsg out;
  out.east_m = u.get_double(dbc::kGoalLocalEast);
  out.north_m = u.get_double(dbc::kGoalLocalNorth);
  out.depth_m = u.get_double(dbc::kGoalLocalDepth);
  out.counter = u.get<std::uint8_t>(dbc::kGoalLocalCounter);
  if (!u.ok()) {
    return DecodeStatus::kOutOfRange;
  }
  msg = out;
  return DecodeStatus::kOk;
}

// ---- dispatch -------------------------------------------------------------------

DecodeStatus decode_inbound(const CanFrame& frame, InboundMessage& out) noexcept {
  if ((frame.flags & (CanFrame::kRemote | CanFrame::kError)) != 0U) {
    return DecodeStatus::kNotDataFrame;
  }
  if ((frame.flags & CanFrame::kExtended) == 0U) {
    return DecodeStatus::kNotExtended;
  }
  // Union members are assigned directly so that the assignment is what
  // makes the member active.
  DecodeStatus s = DecodeStatus::kWrongId;
  switch (frame.id) {
    case dbc::kCommandId: {
      CommandMsg m;
      s = decode(frame, m);
      if (s == DecodeStatus::kOk) {
        out.kind = MessageKind::kCommand;
        out.counter = m.counter;
        out.msg.command = m;
      }
      break;
    }
    case dbc::kVehiclePositionId: {
      VehiclePositionMsg m;
      s = decode(frame, m);
      if (s == DecodeStatus::kOk) {
        out.kind = MessageKind::kVehiclePosition;
        out.counter = m.counter;
        out.msg.position = m;
      }
      break;
    }
    case dbc::kObstacleReportId: {
      ObstacleReportMsg m;
      s = decode(frame, m);
      if (s == DecodeStatus::kOk) {
        out.kind = MessageKind::kObstacleReport;
        out.counter = m.counter;
        out.msg.obstacle = m;
      }
      break;
    }
    case dbc::kGoalId: {
      GoalMsg m;
      s = decode(frame, m);
      if (s == DecodeStatus::kOk) {
        out.kind = MessageKind::kGoal;
        out.counter = m.counter;
        out.msg.goal = m;
      }
      break;
    }
    case dbc::kCurrentMeasurementId: {
      CurrentMeasurementMsg m;
      s = decode(frame, m);
      if (s == DecodeStatus::kOk) {
        out.kind = MessageKind::kCurrentMeasurement;
        out.counter = m.counter;
        out.msg.current = m;
      }
      break;
    }
    case dbc::kVehiclePositionLocalId: {
      VehiclePositionLocalMsg m;
      s = decode(frame, m);
      if (s == DecodeStatus::kOk) {
        out.kind = MessageKind::kVehiclePositionLocal;
        out.counter = m.counter;
        out.msg.position_local = m;
      }
      break;
    }
    case dbc::kGoalLocalId: {
      GoalLocalMsg m;
      s = decode(frame, m);
      if (s == DecodeStatus::kOk) {
        out.kind = MessageKind::kGoalLocal;
        out.counter = m.counter;
        out.msg.goal_local = m;
      }
      break;
    }
    default: break;
  }
  return s;
}

std::uint32_t message_id(MessageKind kind) noexcept { return kMessages[index_of(kind)].id; }

const char* message_name(MessageKind kind) noexcept { return kMessages[index_of(kind)].name; }

bool message_kind_from_id(std::uint32_t id, MessageKind& kind) noexcept {
  for (std::size_t i = 0; i < kMessageKindCount; ++i) {  // 14 entries
    if (kMessages[i].id == id) {
      kind = static_cast<MessageKind>(i);
      return true;
    }
  }
  return false;
}

const char* decode_status_name(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kNotDataFrame: return "not_data_frame";
    case DecodeStatus::kNotExtended: return "not_extended";
    case DecodeStatus::kWrongId: return "wrong_id";
    case DecodeStatus::kWrongLength: return "wrong_length";
    case DecodeStatus::kOutOfRange: return "out_of_range";
  }
  return "unknown";
}

// ---- counters ---------------------------------------------------------------------

CounterCheck CounterTracker::check(MessageKind kind, std::uint8_t counter) noexcept {
  const std::size_t i = index_of(kind);
  const auto now = static_cast<std::uint8_t>(counter % kCanCounterModulo);
  const bool seen = seen_[i];
  const std::uint8_t last = last_[i];
  seen_[i] = true;
  last_[i] = now;
  if (!seen) {
    return CounterCheck::kFirst;
  }
  if (now == static_cast<std::uint8_t>((last + 1U) % kCanCounterModulo)) {
    return CounterCheck::kInSequence;
  }
  return now == last ? CounterCheck::kRepeated : CounterCheck::kJump;
}

void CounterTracker::reset() noexcept {
  for (std::size_t i = 0; i < kMessageKindCount; ++i) {
    seen_[i] = false;
    last_[i] = 0;
  }
}

std::uint8_t TxCounters::next(MessageKind kind) noexcept {
  const std::size_t i = index_of(kind);
  const std::uint8_t value = next_[i];
  next_[i] = static_cast<std::uint8_t>((value + 1U) % kCanCounterModulo);
  return value;
}

}  // namespace auvplan::node
