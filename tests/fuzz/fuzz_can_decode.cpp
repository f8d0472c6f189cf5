// Fuzz target: the CAN codec. Each 11..15-byte record of the input is one
// frame (an ID from the protocol or any 32-bit value, flags, DLC, 8 bytes).
// Invariants: decode_inbound and every per-message decoder return without
// touching memory they should not (ASan/UBSan); a frame that decodes kOk
// carries values inside the DBC ranges and encodes back to the same bytes;
// anything else leaves the output untouched.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <auvplan/node/can_codec.h>

#include "fuzz_input.h"

namespace {

using namespace auvplan::node;
using auvplan::hal::CanFrame;

constexpr MessageKind kKinds[] = {MessageKind::kCommand,
                                  MessageKind::kVehiclePosition,
                                  MessageKind::kObstacleReport,
                                  MessageKind::kGoal,
                                  MessageKind::kCurrentMeasurement,
                                  MessageKind::kHeartbeat,
                                  MessageKind::kPlanHeader,
                                  MessageKind::kWaypoint,
                                  MessageKind::kDiagnosticsRx,
                                  MessageKind::kDiagnosticsDrops,
                                  MessageKind::kDiagnosticsPlanner,
                                  MessageKind::kDiagnosticsTx,
                                  MessageKind::kVehiclePositionLocal,
                                  MessageKind::kGoalLocal};
constexpr unsigned kKindCount = sizeof kKinds / sizeof kKinds[0];
static_assert(kKindCount == kMessageKindCount, "every message");

CanFrame read_frame(auvplan_fuzz::Input& in) {
  CanFrame f;
  const std::uint8_t sel = in.u8();
  if ((sel & 0x80U) != 0U) {
    f.id = in.u32();
  } else {
    f.id = message_id(kKinds[sel % kKindCount]);
  }
  f.flags = in.u8();
  f.len = in.u8();
  for (std::uint8_t& b : f.data) b = in.u8();
  return f;
}

bool cell_ok(const CanCell& c) {
  return c.x <= kCanMaxCellXY && c.y <= kCanMaxCellXY && c.z <= kCanMaxCellZ;
}

bool same_payload(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && b.len == 8U && (b.flags & CanFrame::kExtended) != 0U &&
         std::memcmp(a.data, b.data, 8) == 0;
}

// decode -> encode must give the frame back (the codec is a bijection on
// valid frames: reserved bits are zero and every value is a raw step).
template <class Msg>
void round_trip(const CanFrame& f) {
  // A pattern in raw storage: a failed decode must not write a single byte
  // (comparing two Msg objects would read their unspecified padding).
  alignas(Msg) unsigned char raw[sizeof(Msg)];
  std::memset(raw, 0xA5, sizeof raw);
  Msg& m = *reinterpret_cast<Msg*>(raw);
  const DecodeStatus st = decode(f, m);
  if (st != DecodeStatus::kOk) {
    for (const unsigned char b : raw) AUVPLAN_FUZZ_CHECK(b == 0xA5U);
    return;
  }
  AUVPLAN_FUZZ_CHECK(f.len == 8U);
  AUVPLAN_FUZZ_CHECK(m.counter < kCanCounterModulo);
  CanFrame back;
  AUVPLAN_FUZZ_CHECK(encode(m, back) == EncodeStatus::kOk);
  AUVPLAN_FUZZ_CHECK(same_payload(f, back));
}

void check_inbound(const CanFrame& f) {
  InboundMessage out;
  out.counter = 0xAB;
  const DecodeStatus st = decode_inbound(f, out);
  (void)decode_status_name(st);
  if (st != DecodeStatus::kOk) {
    AUVPLAN_FUZZ_CHECK(out.counter == 0xAB);
    return;
  }
  MessageKind k = MessageKind::kHeartbeat;
  AUVPLAN_FUZZ_CHECK(message_kind_from_id(f.id, k) && k == out.kind);
  AUVPLAN_FUZZ_CHECK(out.counter < kCanCounterModulo);
  (void)message_name(out.kind);
  switch (out.kind) {
    case MessageKind::kVehiclePosition: {
      const VehiclePositionMsg& p = out.msg.position;
      AUVPLAN_FUZZ_CHECK(cell_ok(p.cell));
      AUVPLAN_FUZZ_CHECK(p.heading_dx >= -1 && p.heading_dx <= 1);
      AUVPLAN_FUZZ_CHECK(p.heading_dy >= -1 && p.heading_dy <= 1);
      AUVPLAN_FUZZ_CHECK(p.heading_dz >= -1 && p.heading_dz <= 1);
      break;
    }
    case MessageKind::kObstacleReport: {
      const ObstacleReportMsg& o = out.msg.obstacle;
      AUVPLAN_FUZZ_CHECK(cell_ok(o.min) && cell_ok(o.max));
      AUVPLAN_FUZZ_CHECK(o.min.x <= o.max.x && o.min.y <= o.max.y && o.min.z <= o.max.z);
      break;
    }
    case MessageKind::kGoal: AUVPLAN_FUZZ_CHECK(cell_ok(out.msg.goal.cell)); break;
    case MessageKind::kCurrentMeasurement: {
      const CurrentMeasurementMsg& c = out.msg.current;
      AUVPLAN_FUZZ_CHECK(cell_ok(c.cell));
      for (const float v : {c.u_m_s, c.v_m_s, c.w_m_s})
        AUVPLAN_FUZZ_CHECK(v == v && v >= -5.13F && v <= 5.12F);
      break;
    }
    case MessageKind::kVehiclePositionLocal: {
      const VehiclePositionLocalMsg& p = out.msg.position_local;
      AUVPLAN_FUZZ_CHECK(p.east_m >= kCanLocalMinM && p.east_m <= kCanLocalMaxM);
      AUVPLAN_FUZZ_CHECK(p.north_m >= kCanLocalMinM && p.north_m <= kCanLocalMaxM);
      AUVPLAN_FUZZ_CHECK(p.depth_m >= 0.0 && p.depth_m <= kCanMaxDepthM);
      AUVPLAN_FUZZ_CHECK(p.course_deg >= 0.0 && p.course_deg < 360.0);
      break;
    }
    case MessageKind::kGoalLocal: {
      const GoalLocalMsg& g = out.msg.goal_local;
      AUVPLAN_FUZZ_CHECK(g.east_m >= kCanLocalMinM && g.east_m <= kCanLocalMaxM);
      AUVPLAN_FUZZ_CHECK(g.north_m >= kCanLocalMinM && g.north_m <= kCanLocalMaxM);
      AUVPLAN_FUZZ_CHECK(g.depth_m >= 0.0 && g.depth_m <= kCanMaxDepthM);
      break;
    }
    case MessageKind::kCommand: break;
    default: AUVPLAN_FUZZ_FAIL("decode_inbound accepted an outbound message");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auvplan_fuzz::Input in(data, size);
  CounterTracker tracker;
  for (int n = 0; n < 64 && !in.empty(); ++n) {
    const CanFrame f = read_frame(in);
    check_inbound(f);
    round_trip<CommandMsg>(f);
    round_trip<VehiclePositionMsg>(f);
    round_trip<ObstacleReportMsg>(f);
    round_trip<GoalMsg>(f);
    round_trip<CurrentMeasurementMsg>(f);
    round_trip<HeartbeatMsg>(f);
    round_trip<PlanHeaderMsg>(f);
    round_trip<WaypointMsg>(f);
    round_trip<DiagnosticsRxMsg>(f);
    round_trip<DiagnosticsDropsMsg>(f);
    round_trip<DiagnosticsPlannerMsg>(f);
    round_trip<DiagnosticsTxMsg>(f);
    round_trip<VehiclePositionLocalMsg>(f);
    round_trip<GoalLocalMsg>(f);
    MessageKind k = MessageKind::kCommand;
    if (message_kind_from_id(f.id, k)) (void)tracker.check(k, f.data[7]);
  }
  return 0;
}
