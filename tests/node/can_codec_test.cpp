// Codec behaviour: round trips, golden bytes, malformed frames, counters.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <auvplan/node/can_codec.h>

namespace auvplan::node {
namespace {

using hal::CanFrame;

CanFrame frame_with(std::uint32_t id, std::uint64_t word) {
  CanFrame f;
  f.id = id;
  f.flags = CanFrame::kExtended;
  f.len = 8;
  store_le64(word, f.data);
  return f;
}

TEST(CanBits, PutGetMirrorDbcIntelLayout) {
  std::uint8_t data[8] = {};
  put_bits(data, 10, 10, 0x3FF);  // bits 10..19
  EXPECT_EQ(data[0], 0x00);
  EXPECT_EQ(data[1], 0xFC);
  EXPECT_EQ(data[2], 0x0F);
  EXPECT_EQ(get_bits(data, 10, 10), 0x3FFU);
  put_bits(data, 0, 64, 0x0123456789ABCDEFULL);
  EXPECT_EQ(data[0], 0xEF);
  EXPECT_EQ(data[7], 0x01);
  EXPECT_EQ(get_bits(data, 0, 64), 0x0123456789ABCDEFULL);
  put_bits(data, 60, 4, 0xFF);  // value is truncated to its length
  EXPECT_EQ(data[7], 0xF1);
  EXPECT_EQ(get_bits(data, 60, 4), 0xFU);
}

TEST(CanBits, SignedSignalsSignExtend) {
  const SignalSpec spec{29, 10, true, 0.01, 0.0, -512, 511};
  std::uint8_t data[8] = {};
  put_signal_raw(data, spec, -1);
  EXPECT_EQ(get_bits(data, 29, 10), 0x3FFU);
  EXPECT_EQ(get_signal_raw(data, spec), -1);
  put_signal_raw(data, spec, -512);
  EXPECT_EQ(get_signal_raw(data, spec), -512);
  put_signal_raw(data, spec, 511);
  EXPECT_EQ(get_signal_raw(data, spec), 511);
  EXPECT_EQ(get_bits(data, 0, 29), 0U);  // neighbours untouched
  EXPECT_EQ(get_bits(data, 39, 25), 0U);
}

TEST(CanCodec, GoalGoldenBytes) {
  GoalMsg goal;
  goal.cell = {1, 2, 3};
  goal.counter = 5;
  CanFrame f;
  ASSERT_EQ(encode(goal, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x18A00013U);
  EXPECT_EQ(f.flags, CanFrame::kExtended);
  EXPECT_EQ(f.len, 8);
  // x=1 @0, y=2 @10, z=3 @20, counter=5 @60
  const std::uint8_t expected[8] = {0x01, 0x08, 0x30, 0x00, 0x00, 0x00, 0x00, 0x50};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(f.data[i], expected[i]) << "byte " << i;
  }
}

TEST(CanCodec, InboundRoundTrips) {
  CanFrame f;
  {
    CommandMsg in{CommandType::kReplan, 15};
    CommandMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.command, CommandType::kReplan);
    EXPECT_EQ(out.counter, 15);
  }
  {
    VehiclePositionMsg in;
    in.cell = {1023, 0, 511};
    in.heading_dx = -1;
    in.heading_dy = 1;
    in.heading_dz = 0;
    in.counter = 7;
    VehiclePositionMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.cell.x, 1023);
    EXPECT_EQ(out.cell.y, 0);
    EXPECT_EQ(out.cell.z, 511);
    EXPECT_EQ(out.heading_dx, -1);
    EXPECT_EQ(out.heading_dy, 1);
    EXPECT_EQ(out.heading_dz, 0);
    EXPECT_TRUE(out.has_heading());
    EXPECT_EQ(out.counter, 7);
  }
  {
    ObstacleReportMsg in;
    in.min = {5, 6, 7};
    in.max = {5, 6, 7};  // single cell
    in.action = ObstacleAction::kClear;
    in.counter = 3;
    ObstacleReportMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.min.x, 5);
    EXPECT_EQ(out.max.z, 7);
    EXPECT_EQ(out.action, ObstacleAction::kClear);
    EXPECT_EQ(out.counter, 3);
  }
  {
    CurrentMeasurementMsg in;
    in.cell = {10, 20, 30};
    in.u_m_s = 0.25F;
    in.v_m_s = -5.12F;
    in.w_m_s = 5.11F;
    in.scope = CurrentScope::kUniform;
    in.counter = 9;
    CurrentMeasurementMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_FLOAT_EQ(out.u_m_s, 0.25F);
    EXPECT_FLOAT_EQ(out.v_m_s, -5.12F);
    EXPECT_FLOAT_EQ(out.w_m_s, 5.11F);
    EXPECT_EQ(out.scope, CurrentScope::kUniform);
    EXPECT_EQ(out.cell.z, 30);
  }
}

TEST(CanCodec, OutboundRoundTrips) {
  CanFrame f;
  {
    HeartbeatMsg in{PlannerState::kInputStale, 0xFFFFFFFFU, 65535, 1, 15};
    HeartbeatMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.state, PlannerState::kInputStale);
    EXPECT_EQ(out.uptime_s, 0xFFFFFFFFU);
    EXPECT_EQ(out.plan_id, 65535);
    EXPECT_EQ(out.epoch, 15);
    EXPECT_EQ(f.data[0] >> 4U, 15);  // bits 4..7 of byte 0
  }
  {
    PlanHeaderMsg in{513, 42, 123.45, 2};
    PlanHeaderMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.plan_id, 513);
    EXPECT_EQ(out.waypoint_count, 42);
    EXPECT_NEAR(out.cost, 123.45, 1e-9);
  }
  {
    WaypointMsg in;
    in.plan_id_low = 0x01;
    in.sequence = 65534;
    in.cell = {1, 1023, 511};
    WaypointMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.sequence, 65534);
    EXPECT_EQ(out.cell.y, 1023);
  }
  {
    DiagnosticsRxMsg in{(1U << 30) + 5U, 7, 4};  // wraps modulo 2^30
    DiagnosticsRxMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.frames_received, 5U);
    EXPECT_EQ(out.frames_malformed, 7U);
  }
  {
    DiagnosticsDropsMsg in{(1U << 20) + 1U, 2, 3, 0};  // wraps modulo 2^20
    DiagnosticsDropsMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.frames_dropped, 1U);
    EXPECT_EQ(out.rx_overruns, 2U);
    EXPECT_EQ(out.counter_jumps, 3U);
  }
  {
    DiagnosticsPlannerMsg in{0xFFFFFFFFU, 1U << 25, 0};  // step time saturates
    DiagnosticsPlannerMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.expansions, 0xFFFFFFFFU);
    EXPECT_EQ(out.last_step_us, 16777215U);
  }
  {
    // counters wrap modulo 2^24, 2^16, 2^16
    DiagnosticsTxMsg in{(1U << 24) + 9U, (1U << 16) + 4U, BusState::kBusOff, (1U << 16) + 2U, 15};
    DiagnosticsTxMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    EXPECT_EQ(f.id, 0x18A00026U);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.tx_deferred, 9U);
    EXPECT_EQ(out.tx_errors, 4U);
    EXPECT_EQ(out.bus_state, BusState::kBusOff);
    EXPECT_EQ(out.bus_off_count, 2U);
    EXPECT_EQ(out.counter, 15U);
  }
  for (BusState s : {BusState::kErrorActive, BusState::kErrorPassive, BusState::kBusOff}) {
    DiagnosticsTxMsg in{16777215U, 65535U, s, 65535U, 3};
    DiagnosticsTxMsg out;
    ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
    ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
    EXPECT_EQ(out.tx_deferred, 16777215U);
    EXPECT_EQ(out.tx_errors, 65535U);
    EXPECT_EQ(out.bus_state, s);
    EXPECT_EQ(out.bus_off_count, 65535U);
  }
}

TEST(CanCodec, DiagnosticsTxGoldenBytesAndRanges) {
  // TxDeferred 0x030201, TxErrors 0x0504, BusState 2 (bit 41), BusOffCount 1
  // (bit 42), Counter 7: word 0x7000060504030201.
  DiagnosticsTxMsg in{0x030201U, 0x0504U, BusState::kBusOff, 1U, 7};
  CanFrame f;
  ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
  const std::uint8_t want[8] = {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x00, 0x70};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(f.data[i], want[i]) << i;
  EXPECT_EQ(f.len, 8U);
  EXPECT_EQ(f.flags, CanFrame::kExtended);

  DiagnosticsTxMsg out;
  out.tx_deferred = 99;
  EXPECT_EQ(decode(frame_with(0x18A00026U, 3ULL << 40), out),
            DecodeStatus::kOutOfRange);  // BusState 3: not in the VAL_ table
  EXPECT_EQ(decode(frame_with(0x18A00026U, 1ULL << 58), out),
            DecodeStatus::kOutOfRange);  // reserved bits 58-59
  EXPECT_EQ(decode(frame_with(0x18A00026U, 1ULL << 59), out), DecodeStatus::kOutOfRange);
  EXPECT_EQ(out.tx_deferred, 99U);  // untouched
  EXPECT_EQ(decode(frame_with(0x18A00026U, (2ULL << 40) | (0xFULL << 60)), out), DecodeStatus::kOk);
  EXPECT_EQ(out.bus_state, BusState::kBusOff);
  EXPECT_EQ(out.counter, 15U);
  EXPECT_EQ(decode(frame_with(0x18A00025U, 0), out), DecodeStatus::kWrongId);

  in.bus_state = static_cast<BusState>(3);  // not a state: refused, frame untouched
  f.id = 0x123;
  EXPECT_EQ(encode(in, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(f.id, 0x123U);
  in.bus_state = BusState::kErrorActive;
  in.counter = 16;
  EXPECT_EQ(encode(in, f), EncodeStatus::kOutOfRange);

  // outbound: never an inbound message
  in.counter = 0;
  ASSERT_EQ(encode(in, f), EncodeStatus::kOk);
  InboundMessage msg;
  EXPECT_EQ(decode_inbound(f, msg), DecodeStatus::kWrongId);
}

TEST(CanCodec, EncodeRejectsValuesThatDoNotFit) {
  CanFrame f;
  f.id = 0x123;  // must survive a rejected encode
  GoalMsg goal;
  goal.cell = {1024, 0, 0};
  EXPECT_EQ(encode(goal, f), EncodeStatus::kOutOfRange);
  goal.cell = {0, 0, 512};
  EXPECT_EQ(encode(goal, f), EncodeStatus::kOutOfRange);
  goal.cell = {0, 0, 0};
  goal.counter = 16;
  EXPECT_EQ(encode(goal, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(f.id, 0x123U);

  VehiclePositionMsg pos;
  pos.heading_dz = 2;
  EXPECT_EQ(encode(pos, f), EncodeStatus::kOutOfRange);

  ObstacleReportMsg box;
  box.min = {4, 4, 4};
  box.max = {4, 3, 4};
  EXPECT_EQ(encode(box, f), EncodeStatus::kOutOfRange);

  WaypointMsg wp;
  wp.sequence = 65535;
  EXPECT_EQ(encode(wp, f), EncodeStatus::kOutOfRange);

  CommandMsg cmd;
  cmd.command = static_cast<CommandType>(9);
  EXPECT_EQ(encode(cmd, f), EncodeStatus::kOutOfRange);

  CurrentMeasurementMsg cur;
  cur.u_m_s = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(encode(cur, f), EncodeStatus::kOutOfRange);

  PlanHeaderMsg hdr;
  hdr.cost = -1.0;
  EXPECT_EQ(encode(hdr, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(f.id, 0x123U);
}

TEST(CanCodec, ScaledValuesRoundAndSaturate) {
  CanFrame f;
  CurrentMeasurementMsg cur;
  cur.u_m_s = 10.0F;
  cur.v_m_s = -10.0F;
  cur.w_m_s = 0.014F;  // rounds to 0.01
  ASSERT_EQ(encode(cur, f), EncodeStatus::kOk);
  CurrentMeasurementMsg out;
  ASSERT_EQ(decode(f, out), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(out.u_m_s, 5.11F);
  EXPECT_FLOAT_EQ(out.v_m_s, -5.12F);
  EXPECT_FLOAT_EQ(out.w_m_s, 0.01F);

  PlanHeaderMsg hdr;
  hdr.cost = 1e12;
  ASSERT_EQ(encode(hdr, f), EncodeStatus::kOk);
  PlanHeaderMsg hout;
  ASSERT_EQ(decode(f, hout), DecodeStatus::kOk);
  EXPECT_NEAR(hout.cost, 2684354.55, 1e-6);
  hdr.cost = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode(hdr, f), EncodeStatus::kOk);  // saturates like any large cost
}

TEST(CanCodec, RejectsWrongLength) {
  GoalMsg goal;
  CanFrame f;
  ASSERT_EQ(encode(goal, f), EncodeStatus::kOk);
  for (std::uint8_t len = 0; len < 8; ++len) {
    f.len = len;
    GoalMsg out;
    EXPECT_EQ(decode(f, out), DecodeStatus::kWrongLength) << int{len};
    InboundMessage in;
    EXPECT_EQ(decode_inbound(f, in), DecodeStatus::kWrongLength);
  }
}

TEST(CanCodec, RejectsStandardRemoteAndErrorFrames) {
  CommandMsg cmd;
  CanFrame f;
  ASSERT_EQ(encode(cmd, f), EncodeStatus::kOk);
  CanFrame std_frame = f;
  std_frame.flags = 0;  // same number, but an 11-bit frame cannot carry it
  CommandMsg out;
  EXPECT_EQ(decode(std_frame, out), DecodeStatus::kNotExtended);
  std_frame.id = 0x010;
  InboundMessage in;
  EXPECT_EQ(decode_inbound(std_frame, in), DecodeStatus::kNotExtended);

  CanFrame rtr = f;
  rtr.flags |= CanFrame::kRemote;
  EXPECT_EQ(decode(rtr, out), DecodeStatus::kNotDataFrame);
  EXPECT_EQ(decode_inbound(rtr, in), DecodeStatus::kNotDataFrame);
  CanFrame err = f;
  err.flags |= CanFrame::kError;
  EXPECT_EQ(decode_inbound(err, in), DecodeStatus::kNotDataFrame);
}

TEST(CanCodec, RejectsWrongAndUnknownIds) {
  GoalMsg goal;
  CanFrame f;
  ASSERT_EQ(encode(goal, f), EncodeStatus::kOk);
  CommandMsg cmd;
  EXPECT_EQ(decode(f, cmd), DecodeStatus::kWrongId);

  InboundMessage in;
  in.kind = MessageKind::kCommand;
  f.id = 0x18A000FFU;
  EXPECT_EQ(decode_inbound(f, in), DecodeStatus::kWrongId);
  f.id = 0x18A00010U | 0x100U;
  EXPECT_EQ(decode_inbound(f, in), DecodeStatus::kWrongId);
  // Outbound messages are not inbound, even though they are ours.
  HeartbeatMsg hb;
  ASSERT_EQ(encode(hb, f), EncodeStatus::kOk);
  EXPECT_EQ(decode_inbound(f, in), DecodeStatus::kWrongId);
  EXPECT_EQ(in.kind, MessageKind::kCommand);  // untouched
}

TEST(CanCodec, RejectsEnumValuesOutsideValueTables) {
  CommandMsg cmd;
  for (std::uint64_t raw : {0ULL, 5ULL, 0xFFULL}) {
    EXPECT_EQ(decode(frame_with(0x18A00010U, raw), cmd), DecodeStatus::kOutOfRange) << raw;
  }
  for (std::uint64_t raw = 1; raw <= 4; ++raw) {
    EXPECT_EQ(decode(frame_with(0x18A00010U, raw), cmd), DecodeStatus::kOk) << raw;
  }
  ObstacleReportMsg box;
  EXPECT_EQ(decode(frame_with(0x18A00012U, 1ULL << 58), box), DecodeStatus::kOk);  // clear
  EXPECT_EQ(decode(frame_with(0x18A00012U, 2ULL << 58), box), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00012U, 3ULL << 58), box), DecodeStatus::kOutOfRange);
  HeartbeatMsg hb;
  for (std::uint64_t raw = 8; raw <= 15; ++raw) {
    EXPECT_EQ(decode(frame_with(0x18A00020U, raw), hb), DecodeStatus::kOutOfRange) << raw;
  }
  // Heading raw 0b10 is -2: not a move component.
  VehiclePositionMsg pos;
  EXPECT_EQ(decode(frame_with(0x18A00011U, 2ULL << 29), pos), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00011U, 2ULL << 33), pos), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00011U, 3ULL << 33), pos), DecodeStatus::kOk);  // dz = -1
  EXPECT_EQ(pos.heading_dz, -1);
  InboundMessage in;
  EXPECT_EQ(decode_inbound(frame_with(0x18A00010U, 0), in), DecodeStatus::kOutOfRange);
}

TEST(CanCodec, RejectsReservedBits) {
  CommandMsg cmd;
  GoalMsg goal;
  VehiclePositionMsg pos;
  WaypointMsg wp;
  HeartbeatMsg hb;
  EXPECT_EQ(decode(frame_with(0x18A00010U, 1ULL | (1ULL << 8)), cmd), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00010U, 1ULL | (1ULL << 59)), cmd), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00013U, 1ULL << 29), goal), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00011U, 1ULL << 35), pos), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00022U, 1ULL << 53), wp), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00020U, 1ULL << 59), hb), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(frame_with(0x18A00020U, 1ULL << 56), hb), DecodeStatus::kOutOfRange);
}

TEST(CanCodec, RejectsBoxesWithMinAboveMax) {
  const ObstacleReportMsg ok_box{{1, 2, 3}, {4, 5, 6}, ObstacleAction::kAppear, 0};
  for (int axis = 0; axis < 3; ++axis) {
    // Encode a valid box, then swap one axis in the bytes.
    CanFrame f;
    ASSERT_EQ(encode(ok_box, f), EncodeStatus::kOk);
    const unsigned min_start[3] = {0, 10, 20};
    const unsigned max_start[3] = {29, 39, 49};
    const unsigned width[3] = {10, 10, 9};
    const auto a = static_cast<std::size_t>(axis);
    const std::uint64_t lo = get_bits(f.data, min_start[a], width[a]);
    const std::uint64_t hi = get_bits(f.data, max_start[a], width[a]);
    put_bits(f.data, min_start[a], width[a], hi);
    put_bits(f.data, max_start[a], width[a], lo);
    ObstacleReportMsg out;
    out.counter = 11;
    EXPECT_EQ(decode(f, out), DecodeStatus::kOutOfRange) << axis;
    EXPECT_EQ(out.counter, 11);  // untouched
    InboundMessage in;
    EXPECT_EQ(decode_inbound(f, in), DecodeStatus::kOutOfRange);
  }
}

TEST(CanCodec, DecodeInboundDispatches) {
  CanFrame f;
  InboundMessage in;
  ObstacleReportMsg box{{1, 2, 0}, {3, 4, 0}, ObstacleAction::kAppear, 6};
  ASSERT_EQ(encode(box, f), EncodeStatus::kOk);
  ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
  EXPECT_EQ(in.kind, MessageKind::kObstacleReport);
  EXPECT_EQ(in.counter, 6);
  EXPECT_EQ(in.msg.obstacle.max.y, 4);

  CurrentMeasurementMsg cur;
  cur.u_m_s = 1.5F;
  cur.counter = 2;
  ASSERT_EQ(encode(cur, f), EncodeStatus::kOk);
  ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
  EXPECT_EQ(in.kind, MessageKind::kCurrentMeasurement);
  EXPECT_FLOAT_EQ(in.msg.current.u_m_s, 1.5F);

  ASSERT_EQ(encode(CommandMsg{CommandType::kStop, 1}, f), EncodeStatus::kOk);
  ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
  EXPECT_EQ(in.kind, MessageKind::kCommand);
  EXPECT_EQ(in.msg.command.command, CommandType::kStop);

  GoalMsg goal;
  goal.cell = {9, 8, 7};
  ASSERT_EQ(encode(goal, f), EncodeStatus::kOk);
  ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
  EXPECT_EQ(in.kind, MessageKind::kGoal);
  EXPECT_EQ(in.msg.goal.cell.x, 9);

  VehiclePositionMsg pos;
  pos.cell = {4, 5, 6};
  ASSERT_EQ(encode(pos, f), EncodeStatus::kOk);
  ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
  EXPECT_EQ(in.kind, MessageKind::kVehiclePosition);
  EXPECT_FALSE(in.msg.position.has_heading());
}

TEST(CanCodec, MessageIdsAndNames) {
  for (std::size_t i = 0; i < kMessageKindCount; ++i) {
    const auto kind = static_cast<MessageKind>(i);
    const std::uint32_t id = message_id(kind);
    EXPECT_EQ(id & 0xFFFFFF00U, 0x18A00000U);
    MessageKind back = MessageKind::kCommand;
    ASSERT_TRUE(message_kind_from_id(id, back));
    EXPECT_EQ(back, kind);
  }
  MessageKind k = MessageKind::kCommand;
  EXPECT_FALSE(message_kind_from_id(0x18A000FFU, k));
  EXPECT_STREQ(message_name(MessageKind::kDiagnosticsPlanner), "DiagnosticsPlanner");
  EXPECT_STREQ(message_name(MessageKind::kDiagnosticsTx), "DiagnosticsTx");
  EXPECT_EQ(message_id(MessageKind::kDiagnosticsTx), 0x18A00026U);
  EXPECT_STREQ(decode_status_name(DecodeStatus::kWrongLength), "wrong_length");
}

TEST(CounterTracker, ReportsSequenceRepeatAndJump) {
  CounterTracker t;
  EXPECT_EQ(t.check(MessageKind::kGoal, 14), CounterCheck::kFirst);
  EXPECT_EQ(t.check(MessageKind::kGoal, 15), CounterCheck::kInSequence);
  EXPECT_EQ(t.check(MessageKind::kGoal, 0), CounterCheck::kInSequence);  // wraps
  EXPECT_EQ(t.check(MessageKind::kGoal, 0), CounterCheck::kRepeated);
  EXPECT_EQ(t.check(MessageKind::kGoal, 3), CounterCheck::kJump);
  EXPECT_EQ(t.check(MessageKind::kGoal, 4), CounterCheck::kInSequence);  // resyncs
  EXPECT_EQ(t.check(MessageKind::kGoal, 2), CounterCheck::kJump);        // backwards
  // Per message type: another type has its own sequence.
  EXPECT_EQ(t.check(MessageKind::kObstacleReport, 9), CounterCheck::kFirst);
  EXPECT_EQ(t.check(MessageKind::kObstacleReport, 10), CounterCheck::kInSequence);
  EXPECT_EQ(t.check(MessageKind::kGoal, 3), CounterCheck::kInSequence);
  t.reset();
  EXPECT_EQ(t.check(MessageKind::kGoal, 8), CounterCheck::kFirst);
  EXPECT_EQ(t.check(MessageKind::kObstacleReport, 0), CounterCheck::kFirst);
}

TEST(CounterTracker, FollowsDecodedFrames) {
  TxCounters tx;
  CounterTracker rx;
  CanFrame f;
  InboundMessage in;
  int jumps = 0;
  for (int i = 0; i < 40; ++i) {
    GoalMsg goal;
    goal.counter = tx.next(MessageKind::kGoal);
    ASSERT_EQ(encode(goal, f), EncodeStatus::kOk);
    if (i == 20 || i == 21) {
      continue;  // two frames lost on the bus
    }
    ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
    if (rx.check(in.kind, in.counter) == CounterCheck::kJump) {
      ++jumps;
    }
  }
  EXPECT_EQ(jumps, 1);
}

TEST(TxCounters, CountsModulo16PerMessage) {
  TxCounters tx;
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(tx.next(MessageKind::kWaypoint), i);
  }
  EXPECT_EQ(tx.next(MessageKind::kWaypoint), 0);
  EXPECT_EQ(tx.next(MessageKind::kHeartbeat), 0);
}

// Every decode status has its own stable name (logs, the CLI's candump
// reader); an unknown value reads "unknown".
TEST(CanCodecNames, DecodeStatusNamesAreDistinct) {
  const DecodeStatus all[] = {DecodeStatus::kOk,          DecodeStatus::kNotDataFrame,
                              DecodeStatus::kNotExtended, DecodeStatus::kWrongId,
                              DecodeStatus::kWrongLength, DecodeStatus::kOutOfRange};
  std::set<std::string> names;
  for (const DecodeStatus st : all) {
    const std::string n = decode_status_name(st);
    EXPECT_FALSE(n.empty());
    EXPECT_NE(n, "unknown");
    names.insert(n);
  }
  EXPECT_EQ(names.size(), std::size(all));
  EXPECT_STREQ(decode_status_name(DecodeStatus::kWrongLength), "wrong_length");
  EXPECT_STREQ(decode_status_name(static_cast<DecodeStatus>(200)), "unknown");
}

// ---- local metres (VehiclePositionLocal, GoalLocal) ---------------------------

TEST(CanCodecLocal, GoldenBytes) {
  VehiclePositionLocalMsg p;
  p.east_m = 1.25;    // raw 5 @0
  p.north_m = -0.5;   // raw -2 @20 (20-bit two's complement)
  p.depth_m = 10.5;   // raw 21 @40
  p.course_deg = 90;  // raw 15 @53
  p.course_valid = true;
  p.counter = 3;
  CanFrame f;
  ASSERT_EQ(encode(p, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x18A00015U);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(load_le64(f.data), 0x39E015FFFFE00005ULL);

  GoalLocalMsg g{-1.0, kCanLocalMaxM, kCanMaxDepthM, 15};
  ASSERT_EQ(encode(g, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x18A00016U);
  EXPECT_EQ(load_le64(f.data), 0xF01FFF7FFFFFFFFCULL);
  GoalLocalMsg back;
  ASSERT_EQ(decode(f, back), DecodeStatus::kOk);
  EXPECT_EQ(back.east_m, -1.0);
  EXPECT_EQ(back.north_m, kCanLocalMaxM);
  EXPECT_EQ(back.depth_m, kCanMaxDepthM);
  EXPECT_EQ(back.counter, 15);
}

TEST(CanCodecLocal, RoundTripsToTheNearestStep) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> metres(kCanLocalMinM + 1.0, kCanLocalMaxM - 1.0);
  std::uniform_real_distribution<double> depth(0.0, kCanMaxDepthM);
  std::uniform_real_distribution<double> course(0.0, 360.0);
  CanFrame f;
  for (int i = 0; i < 2000; ++i) {
    VehiclePositionLocalMsg p;
    p.east_m = metres(rng);
    p.north_m = metres(rng);
    p.depth_m = depth(rng);
    p.course_deg = course(rng);
    p.course_valid = (i % 3) != 0;
    p.counter = static_cast<std::uint8_t>(i % 16);
    ASSERT_EQ(encode(p, f), EncodeStatus::kOk);
    VehiclePositionLocalMsg q;
    ASSERT_EQ(decode(f, q), DecodeStatus::kOk);
    EXPECT_LE(std::fabs(q.east_m - p.east_m), 0.125);
    EXPECT_LE(std::fabs(q.north_m - p.north_m), 0.125);
    EXPECT_LE(std::fabs(q.depth_m - p.depth_m), 0.25);
    // course error on the circle, half a 6-degree step at most
    const double dc = std::fabs(q.course_deg - p.course_deg);
    EXPECT_LE(std::min(dc, 360.0 - dc), 3.0 + 1e-9) << p.course_deg;
    EXPECT_EQ(q.course_valid, p.course_valid);
    EXPECT_EQ(q.counter, p.counter);
    // decoded values are exact steps: a second trip is the identity
    CanFrame again;
    ASSERT_EQ(encode(q, again), EncodeStatus::kOk);
    EXPECT_EQ(load_le64(again.data), load_le64(f.data));

    GoalLocalMsg g{p.north_m, p.east_m, p.depth_m, p.counter};
    ASSERT_EQ(encode(g, f), EncodeStatus::kOk);
    GoalLocalMsg h;
    ASSERT_EQ(decode(f, h), DecodeStatus::kOk);
    EXPECT_LE(std::fabs(h.east_m - g.east_m), 0.125);
    EXPECT_LE(std::fabs(h.north_m - g.north_m), 0.125);
    EXPECT_LE(std::fabs(h.depth_m - g.depth_m), 0.25);
    EXPECT_EQ(h.counter, g.counter);
  }
}

TEST(CanCodecLocal, EncodeRejectsValuesOutsideTheRangeInsteadOfClamping) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  auto pos_ok = [](double e, double n, double d, double c) {
    VehiclePositionLocalMsg p;
    p.east_m = e;
    p.north_m = n;
    p.depth_m = d;
    p.course_deg = c;
    p.course_valid = true;
    CanFrame f;
    f.data[0] = 0xAA;
    const EncodeStatus s = encode(p, f);
    if (s != EncodeStatus::kOk) {
      EXPECT_EQ(f.data[0], 0xAA);  // untouched
    }
    return s == EncodeStatus::kOk;
  };
  EXPECT_TRUE(pos_ok(kCanLocalMinM, kCanLocalMaxM, 0.0, 0.0));
  EXPECT_TRUE(pos_ok(kCanLocalMaxM + 0.12, 0, 0, 0));  // rounds to the last step
  EXPECT_FALSE(pos_ok(kCanLocalMaxM + 0.13, 0, 0, 0));
  EXPECT_FALSE(pos_ok(kCanLocalMinM - 0.13, 0, 0, 0));
  EXPECT_FALSE(pos_ok(0, kCanLocalMaxM + 0.25, 0, 0));
  EXPECT_FALSE(pos_ok(1.0e12, 0, 0, 0));
  EXPECT_FALSE(pos_ok(0, -inf, 0, 0));
  EXPECT_FALSE(pos_ok(nan, 0, 0, 0));
  EXPECT_TRUE(pos_ok(0, 0, -0.2, 0));  // rounds to depth 0
  EXPECT_FALSE(pos_ok(0, 0, -0.25, 0));
  EXPECT_FALSE(pos_ok(0, 0, kCanMaxDepthM + 0.25, 0));
  EXPECT_FALSE(pos_ok(0, 0, nan, 0));
  EXPECT_FALSE(pos_ok(0, 0, 0, -0.1));
  EXPECT_FALSE(pos_ok(0, 0, 0, 360.0));
  EXPECT_FALSE(pos_ok(0, 0, 0, nan));
  // a course that rounds to 360 goes out as 0
  VehiclePositionLocalMsg p;
  p.course_deg = 357.5;
  CanFrame f;
  ASSERT_EQ(encode(p, f), EncodeStatus::kOk);
  ASSERT_EQ(decode(f, p), DecodeStatus::kOk);
  EXPECT_EQ(p.course_deg, 0.0);
  GoalLocalMsg g{0.0, 0.0, 0.0, 16};  // counter too big
  EXPECT_EQ(encode(g, f), EncodeStatus::kOutOfRange);
  g = GoalLocalMsg{nan, 0.0, 0.0, 0};
  EXPECT_EQ(encode(g, f), EncodeStatus::kOutOfRange);
  g = GoalLocalMsg{0.0, 0.0, -1.0, 0};
  EXPECT_EQ(encode(g, f), EncodeStatus::kOutOfRange);
}

TEST(CanCodecLocal, DecodeRejectsCourseOutOfRangeReservedBitsAndLength) {
  // Course raw 60..63 (bits 53..58) are outside the DBC range.
  for (std::uint64_t raw = 0; raw < 64; ++raw) {
    const CanFrame f = frame_with(0x18A00015U, raw << 53U);
    VehiclePositionLocalMsg p;
    EXPECT_EQ(decode(f, p), raw < 60 ? DecodeStatus::kOk : DecodeStatus::kOutOfRange) << raw;
  }
  // GoalLocal: bits 53..59 are reserved.
  for (unsigned bit = 0; bit < 64; ++bit) {
    const CanFrame f = frame_with(0x18A00016U, std::uint64_t{1} << bit);
    GoalLocalMsg g;
    const bool reserved = bit >= 53 && bit < 60;
    EXPECT_EQ(decode(f, g), reserved ? DecodeStatus::kOutOfRange : DecodeStatus::kOk) << bit;
  }
  // Every bit of VehiclePositionLocal is a signal bit.
  for (unsigned bit = 0; bit < 64; ++bit) {
    const CanFrame f = frame_with(0x18A00015U, std::uint64_t{1} << bit);
    VehiclePositionLocalMsg p;
    EXPECT_EQ(decode(f, p), DecodeStatus::kOk) << bit;
  }
  CanFrame f = frame_with(0x18A00016U, 0);
  f.len = 7;
  GoalLocalMsg g;
  EXPECT_EQ(decode(f, g), DecodeStatus::kWrongLength);
  f = frame_with(0x18A00016U, 0);
  VehiclePositionLocalMsg p;
  EXPECT_EQ(decode(f, p), DecodeStatus::kWrongId);
  f.flags = 0;
  EXPECT_EQ(decode(f, g), DecodeStatus::kNotExtended);
}

TEST(CanCodecLocal, DecodeInboundAndNames) {
  VehiclePositionLocalMsg p;
  p.east_m = -3.5;
  p.north_m = 7.25;
  p.depth_m = 2.0;
  p.course_deg = 354.0;
  p.course_valid = true;
  p.counter = 9;
  CanFrame f;
  ASSERT_EQ(encode(p, f), EncodeStatus::kOk);
  InboundMessage in;
  ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
  EXPECT_EQ(in.kind, MessageKind::kVehiclePositionLocal);
  EXPECT_EQ(in.counter, 9);
  EXPECT_EQ(in.msg.position_local.east_m, -3.5);
  EXPECT_EQ(in.msg.position_local.north_m, 7.25);
  EXPECT_EQ(in.msg.position_local.course_deg, 354.0);
  GoalLocalMsg g{100.0, 200.5, 30.5, 4};
  ASSERT_EQ(encode(g, f), EncodeStatus::kOk);
  ASSERT_EQ(decode_inbound(f, in), DecodeStatus::kOk);
  EXPECT_EQ(in.kind, MessageKind::kGoalLocal);
  EXPECT_EQ(in.msg.goal_local.north_m, 200.5);
  EXPECT_STREQ(message_name(MessageKind::kVehiclePositionLocal), "VehiclePositionLocal");
  EXPECT_STREQ(message_name(MessageKind::kGoalLocal), "GoalLocal");
  MessageKind k = MessageKind::kCommand;
  ASSERT_TRUE(message_kind_from_id(0x18A00016U, k));
  EXPECT_EQ(k, MessageKind::kGoalLocal);
}

}  // namespace
}  // namespace auvplan::node
