// Encoder/decoder for the auvplan CAN protocol (tools/can/auvplan.dbc).
// The layout comes from the generated tables in can_dbc.h; this file only
// maps them to plain structs. No heap, no exceptions, no I/O; every function
// is O(1) and reentrant (no shared state except in CounterTracker/TxCounters
// objects, which belong to one thread).
#pragma once

#include <cstddef>
#include <cstdint>

#include <auvplan/hal/can_bus.h>
#include <auvplan/node/can_dbc.h>

namespace auvplan::node {

/// Largest cell index per axis the protocol carries: x, y 0..1023, z 0..511.
/// Covers 2D grids up to 1024 x 1024 and 3D grids up to 1024 x 1024 x 512.
inline constexpr std::uint16_t kCanMaxCellXY = 1023U;
inline constexpr std::uint16_t kCanMaxCellZ = 511U;
inline constexpr std::uint8_t kCanCounterModulo = 16U;
/// Local-metres messages: east/north range (0.25 m steps) and depth range
/// (0.5 m steps) on the bus.
inline constexpr double kCanLocalMinM = -131072.0;
inline constexpr double kCanLocalMaxM = 131071.75;
inline constexpr double kCanMaxDepthM = 4095.5;

/// Every message of the protocol; also indexes CounterTracker/TxCounters.
enum class MessageKind : std::uint8_t {
  kCommand,
  kVehiclePosition,
  kObstacleReport,
  kGoal,
  kCurrentMeasurement,
  kHeartbeat,
  kPlanHeader,
  kWaypoint,
  kDiagnosticsRx,
  kDiagnosticsDrops,
  kDiagnosticsPlanner,
  kDiagnosticsTx,
  kVehiclePositionLocal,  ///< inbound, local metres (docs/can_protocol.md)
  kGoalLocal,             ///< inbound, local metres
};
inline constexpr std::size_t kMessageKindCount = 14U;
static_assert(kMessageKindCount == dbc::kMessageCount, "MessageKind must list every DBC message");

enum class DecodeStatus : std::uint8_t {
  kOk,
  kNotDataFrame,  ///< remote or error frame
  kNotExtended,   ///< 11-bit identifier
  kWrongId,       ///< not this message (or, for decode_inbound, not an inbound message)
  kWrongLength,   ///< DLC != 8
  kOutOfRange,    ///< value outside the DBC range / VAL_ table, reserved bit set, min > max
};

enum class EncodeStatus : std::uint8_t {
  kOk,
  kOutOfRange,  ///< a field does not fit its signal; the frame was not written
};

/// A grid cell as carried on the bus (x, y <= kCanMaxCellXY, z <= kCanMaxCellZ).
struct CanCell {
  std::uint16_t x = 0;
  std::uint16_t y = 0;
  std::uint16_t z = 0;
};

// Enumerators take their values from the DBC VAL_ tables.
enum class CommandType : std::uint8_t {
  kStart = dbc::kCommandCommandTypeStart,
  kStop = dbc::kCommandCommandTypeStop,
  kClear = dbc::kCommandCommandTypeClear,
  kReplan = dbc::kCommandCommandTypeReplan,
};

enum class ObstacleAction : std::uint8_t {
  kAppear = dbc::kObstacleReportActionAppear,
  kClear = dbc::kObstacleReportActionClear,
};

enum class CurrentScope : std::uint8_t {
  kCell = dbc::kCurrentMeasurementScopeCell,
  kUniform = dbc::kCurrentMeasurementScopeUniform,
};

enum class PlannerState : std::uint8_t {
  kIdle = dbc::kHeartbeatStateIdle,
  kPlanning = dbc::kHeartbeatStatePlanning,
  kPathValid = dbc::kHeartbeatStatePathValid,
  kNoPath = dbc::kHeartbeatStateNoPath,
  kCapacityExceeded = dbc::kHeartbeatStateCapacityExceeded,
  kStartBlocked = dbc::kHeartbeatStateStartBlocked,
  kGoalBlocked = dbc::kHeartbeatStateGoalBlocked,
  kInputStale = dbc::kHeartbeatStateInputStale,
};

/// CAN controller state as DiagnosticsTx reports it (hal::CanBusState:
/// bus_off wins over error_passive).
enum class BusState : std::uint8_t {
  kErrorActive = dbc::kDiagnosticsTxBusStateErrorActive,
  kErrorPassive = dbc::kDiagnosticsTxBusStateErrorPassive,
  kBusOff = dbc::kDiagnosticsTxBusStateBusOff,
};

// ---- Inbound (to the planner) ----------------------------------------------

struct CommandMsg {
  CommandType command = CommandType::kStart;
  std::uint8_t counter = 0;  ///< 0..15
};

struct VehiclePositionMsg {
  CanCell cell;
  /// Last move, each -1..1; all zero means no heading.
  std::int8_t heading_dx = 0;
  std::int8_t heading_dy = 0;
  std::int8_t heading_dz = 0;
  std::uint8_t counter = 0;

  [[nodiscard]] constexpr bool has_heading() const noexcept {
    return heading_dx != 0 || heading_dy != 0 || heading_dz != 0;
  }
};

/// Inclusive box; min <= max on every axis (a single cell has min == max).
struct ObstacleReportMsg {
  CanCell min;
  CanCell max;
  ObstacleAction action = ObstacleAction::kAppear;
  std::uint8_t counter = 0;
};

struct GoalMsg {
  CanCell cell;
  std::uint8_t counter = 0;
};

/// Vehicle position in local metres of the scenario georeference: east and
/// north of the origin (the centre of cell 0,0,0) and depth below the
/// surface. The bus carries east/north in 0.25 m steps over
/// kCanLocalMinM..kCanLocalMaxM, depth in 0.5 m steps over 0..kCanMaxDepthM,
/// course in 6 degree steps (0..354, clockwise from north).
struct VehiclePositionLocalMsg {
  double east_m = 0.0;
  double north_m = 0.0;
  double depth_m = 0.0;
  double course_deg = 0.0;    ///< [0, 360); sent (and kept) even when !course_valid
  bool course_valid = false;  ///< false: no heading
  std::uint8_t counter = 0;
};

/// Goal in local metres (same signals and steps as VehiclePositionLocalMsg).
struct GoalLocalMsg {
  double east_m = 0.0;
  double north_m = 0.0;
  double depth_m = 0.0;
  std::uint8_t counter = 0;
};

/// Water velocity over ground, m/s, resolution 0.01, range -5.12..5.11.
struct CurrentMeasurementMsg {
  CanCell cell;  ///< ignored when scope == kUniform
  float u_m_s = 0.0F;
  float v_m_s = 0.0F;
  float w_m_s = 0.0F;
  CurrentScope scope = CurrentScope::kCell;
  std::uint8_t counter = 0;
};

// ---- Outbound (from the planner) -------------------------------------------

struct HeartbeatMsg {
  PlannerState state = PlannerState::kIdle;
  std::uint32_t uptime_s = 0;
  std::uint16_t plan_id = 0;
  std::uint8_t counter = 0;
  std::uint8_t epoch = 0;  ///< 0..15: the node process's run (NodeConfig::epoch)
};

struct PlanHeaderMsg {
  std::uint16_t plan_id = 0;
  std::uint16_t waypoint_count = 0;
  double cost = 0.0;  ///< >= 0; resolution 0.01, saturates at 2684354.55
  std::uint8_t counter = 0;
};

struct WaypointMsg {
  std::uint8_t plan_id_low = 0;  ///< PlanHeaderMsg::plan_id & 0xFF
  std::uint16_t sequence = 0;    ///< 0..65534, no gaps
  CanCell cell;
  std::uint8_t counter = 0;
};

/// Counters only go up; they are sent modulo 2^30 (the encoder wraps them).
struct DiagnosticsRxMsg {
  std::uint32_t frames_received = 0;
  std::uint32_t frames_malformed = 0;
  std::uint8_t counter = 0;
};

/// Counters only go up; they are sent modulo 2^20 (the encoder wraps them).
struct DiagnosticsDropsMsg {
  std::uint32_t frames_dropped = 0;
  std::uint32_t rx_overruns = 0;
  std::uint32_t counter_jumps = 0;
  std::uint8_t counter = 0;
};

struct DiagnosticsPlannerMsg {
  std::uint32_t expansions = 0;    ///< sent modulo 2^32
  std::uint32_t last_step_us = 0;  ///< saturates at 16777215 on the bus
  std::uint8_t counter = 0;
};

/// Counters only go up; the encoder wraps them (2^24, 2^16, 2^16).
struct DiagnosticsTxMsg {
  std::uint32_t tx_deferred = 0;  ///< sends refused (queue full, bus-off, timeout)
  std::uint32_t tx_errors = 0;    ///< sends that failed otherwise
  BusState bus_state = BusState::kErrorActive;
  std::uint32_t bus_off_count = 0;  ///< transitions into bus-off
  std::uint8_t counter = 0;
};

// ---- Encode / decode ---------------------------------------------------------
// encode(): fills `frame` (extended ID, DLC 8, reserved bits 0) and returns
// kOk, or returns kOutOfRange and leaves `frame` untouched when an integer or
// enum field does not fit (cells, ids, sequence, counter, min > max, NaN).
// Scaled values (current, cost) are rounded to the nearest step and clamped
// to the signal range; wrapping/saturating counters are documented per field.
// Local metres and course are rounded to the nearest step (halves away from
// zero; a course that rounds to 360 is sent as 0) but never clamped: a value
// outside its range after rounding, a course outside [0, 360), or NaN is
// kOutOfRange.
// decode(): checks flags, ID, DLC, reserved bits and every value's range;
// on anything but kOk `msg` is left untouched. All O(1).

[[nodiscard]] EncodeStatus encode(const CommandMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const VehiclePositionMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const ObstacleReportMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const GoalMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const CurrentMeasurementMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const HeartbeatMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const PlanHeaderMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const WaypointMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const DiagnosticsRxMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const DiagnosticsDropsMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const DiagnosticsPlannerMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const DiagnosticsTxMsg& msg, hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const VehiclePositionLocalMsg& msg,
                                  hal::CanFrame& frame) noexcept;
[[nodiscard]] EncodeStatus encode(const GoalLocalMsg& msg, hal::CanFrame& frame) noexcept;

[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, CommandMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, VehiclePositionMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, ObstacleReportMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, GoalMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, CurrentMeasurementMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, HeartbeatMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, PlanHeaderMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, WaypointMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, DiagnosticsRxMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, DiagnosticsDropsMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, DiagnosticsPlannerMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, DiagnosticsTxMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame,
                                  VehiclePositionLocalMsg& msg) noexcept;
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& frame, GoalLocalMsg& msg) noexcept;

/// One decoded inbound frame. `kind` says which member of `msg` is valid.
/// Trivially copyable, so it can sit in a fixed-capacity event queue.
struct InboundMessage {
  union Payload {
    constexpr Payload() noexcept : command{} {}
    CommandMsg command;
    VehiclePositionMsg position;
    ObstacleReportMsg obstacle;
    GoalMsg goal;
    CurrentMeasurementMsg current;
    VehiclePositionLocalMsg position_local;
    GoalLocalMsg goal_local;
  };
  MessageKind kind = MessageKind::kCommand;
  std::uint8_t counter = 0;  ///< the frame's rolling counter, for CounterTracker
  Payload msg;
};

/// Decodes any inbound frame by its ID. Outbound and foreign IDs give
/// kWrongId; on anything but kOk `out` is left untouched. O(1).
[[nodiscard]] DecodeStatus decode_inbound(const hal::CanFrame& frame, InboundMessage& out) noexcept;

/// The 29-bit ID of a message. O(1).
[[nodiscard]] std::uint32_t message_id(MessageKind kind) noexcept;

/// Maps an ID to its message; false for IDs outside the protocol. O(1).
[[nodiscard]] bool message_kind_from_id(std::uint32_t id, MessageKind& kind) noexcept;

/// Short, stable name ("VehiclePosition") matching the DBC. O(1).
[[nodiscard]] const char* message_name(MessageKind kind) noexcept;
[[nodiscard]] const char* decode_status_name(DecodeStatus status) noexcept;

// ---- Rolling counters --------------------------------------------------------

enum class CounterCheck : std::uint8_t {
  kFirst,       ///< first frame of this message since construction/reset
  kInSequence,  ///< previous + 1 mod 16
  kRepeated,    ///< same as previous: most likely a duplicated frame
  kJump,        ///< anything else: frames were lost (or the sender restarted)
};

/// Receive side: remembers the last counter per message. 2 bytes per message,
/// O(1) per call, not thread-safe.
class CounterTracker {
 public:
  /// Compares `counter` (low 4 bits used) with the last one seen for `kind`
  /// and records it, whatever the result.
  [[nodiscard]] CounterCheck check(MessageKind kind, std::uint8_t counter) noexcept;

  /// Forget everything (e.g. after a bus-off recovery): next frames are kFirst.
  void reset() noexcept;

 private:
  std::uint8_t last_[kMessageKindCount] = {};
  bool seen_[kMessageKindCount] = {};
};

/// Transmit side: next counter per message, starting at 0. O(1).
class TxCounters {
 public:
  /// Returns the counter to put in the next frame of `kind` and advances it.
  [[nodiscard]] std::uint8_t next(MessageKind kind) noexcept;

 private:
  std::uint8_t next_[kMessageKindCount] = {};
};

}  // namespace auvplan::node
