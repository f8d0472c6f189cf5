// Checks the codec against the DBC alone: a small DBC parser (BO_, SG_,
// VAL_) and a bit-by-bit Intel/Motorola-agnostic reference unpacker written
// here, independent of can_bits.h and of the generated tables.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <auvplan/node/can_codec.h>

namespace auvplan::node {
namespace {

using hal::CanFrame;

struct DbcSignal {
  std::string name;
  unsigned start = 0;
  unsigned length = 0;
  bool intel = true;
  bool is_signed = false;
  double factor = 1.0;
  double offset = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::map<std::int64_t, std::string> values;
};

struct DbcMessage {
  std::uint32_t id = 0;  // 29-bit
  bool extended = false;
  std::string name;
  unsigned dlc = 0;
  std::vector<DbcSignal> signals;
  const DbcSignal* find(const std::string& n) const {
    for (const auto& s : signals) {
      if (s.name == n) return &s;
    }
    return nullptr;
  }
};

std::map<std::string, DbcMessage> parse_dbc(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  const std::regex bo(R"(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+\w+)");
  const std::regex sg(
      R"(^\s*SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\])");
  const std::regex val(R"(^VAL_\s+(\d+)\s+(\w+)\s+(.*);)");
  const std::regex pair(R"((-?\d+)\s+\"([^\"]*)\")");
  std::map<std::string, DbcMessage> out;
  std::map<std::uint64_t, std::string> by_raw_id;
  std::string current;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, bo)) {
      const std::uint64_t raw = std::stoull(m[1]);
      DbcMessage msg;
      msg.extended = (raw & 0x80000000ULL) != 0;
      msg.id = static_cast<std::uint32_t>(raw & 0x1FFFFFFFULL);
      msg.name = m[2];
      msg.dlc = static_cast<unsigned>(std::stoul(m[3]));
      current = msg.name;
      by_raw_id[raw] = current;
      out[current] = msg;
    } else if (std::regex_search(line, m, sg)) {
      DbcSignal s;
      s.name = m[1];
      s.start = static_cast<unsigned>(std::stoul(m[2]));
      s.length = static_cast<unsigned>(std::stoul(m[3]));
      s.intel = m[4] == "1";
      s.is_signed = m[5] == "-";
      s.factor = std::stod(m[6]);
      s.offset = std::stod(m[7]);
      s.min = std::stod(m[8]);
      s.max = std::stod(m[9]);
      out[current].signals.push_back(s);
    } else if (std::regex_search(line, m, val)) {
      auto& msg = out[by_raw_id.at(std::stoull(m[1]))];
      for (auto& s : msg.signals) {
        if (s.name != m[2]) continue;
        const std::string rest = m[3];
        for (std::sregex_iterator it(rest.begin(), rest.end(), pair), end; it != end; ++it) {
          s.values[std::stoll((*it)[1])] = (*it)[2];
        }
      }
    }
  }
  return out;
}

const std::map<std::string, DbcMessage>& dbc() {
  static const auto messages = parse_dbc(AUVPLAN_DBC_FILE);
  return messages;
}

// Bit-by-bit reference, straight from the DBC definition of Intel order.
std::int64_t dbc_raw(const CanFrame& f, const DbcSignal& s) {
  std::uint64_t v = 0;
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start + i;
    v |= static_cast<std::uint64_t>((f.data[bit / 8] >> (bit % 8)) & 1U) << i;
  }
  if (s.is_signed && ((v >> (s.length - 1)) & 1U) != 0U) {
    return static_cast<std::int64_t>(v) - (std::int64_t{1} << s.length);
  }
  return static_cast<std::int64_t>(v);
}

void dbc_put_raw(CanFrame& f, const DbcSignal& s, std::int64_t raw) {
  const auto v = static_cast<std::uint64_t>(raw);
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start + i;
    const auto mask = static_cast<std::uint8_t>(1U << (bit % 8));
    if (((v >> i) & 1U) != 0U) {
      f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] | mask);
    }
  }
}

std::int64_t raw_min(const DbcSignal& s) { return std::llround((s.min - s.offset) / s.factor); }
std::int64_t raw_max(const DbcSignal& s) { return std::llround((s.max - s.offset) / s.factor); }

using Signals = std::map<std::string, double>;

// One message: how to make a random valid struct and how to read it back
// as DBC signal values (physical units).
struct Adapter {
  std::string name;
  std::function<Signals(std::mt19937&, CanFrame&)> random_encode;
  std::function<DecodeStatus(const CanFrame&, Signals&)> decode_signals;
};

template <typename Msg>
Adapter make_adapter(const std::string& name, std::function<Msg(std::mt19937&)> gen,
                     std::function<Signals(const Msg&)> signals) {
  Adapter a;
  a.name = name;
  a.random_encode = [gen, signals](std::mt19937& rng, CanFrame& f) {
    const Msg msg = gen(rng);
    EXPECT_EQ(encode(msg, f), EncodeStatus::kOk);
    return signals(msg);
  };
  a.decode_signals = [signals](const CanFrame& f, Signals& out) {
    Msg msg;
    const DecodeStatus s = decode(f, msg);
    if (s == DecodeStatus::kOk) out = signals(msg);
    return s;
  };
  return a;
}

template <typename T>
T uniform(std::mt19937& rng, std::int64_t lo, std::int64_t hi) {
  return static_cast<T>(std::uniform_int_distribution<std::int64_t>(lo, hi)(rng));
}

CanCell random_cell(std::mt19937& rng) {
  return {uniform<std::uint16_t>(rng, 0, 1023), uniform<std::uint16_t>(rng, 0, 1023),
          uniform<std::uint16_t>(rng, 0, 511)};
}

std::uint8_t random_counter(std::mt19937& rng) { return uniform<std::uint8_t>(rng, 0, 15); }

float random_current(std::mt19937& rng) {
  return static_cast<float>(uniform<int>(rng, -512, 511)) * 0.01F;
}

void add_cell(Signals& s, const CanCell& c, const std::string& px) {
  s[px + "X"] = c.x;
  s[px + "Y"] = c.y;
  s[px + "Z"] = c.z;
}

std::vector<Adapter> adapters() {
  std::vector<Adapter> v;
  v.push_back(make_adapter<CommandMsg>(
      "Command",
      [](std::mt19937& r) {
        return CommandMsg{uniform<CommandType>(r, 1, 4), random_counter(r)};
      },
      [](const CommandMsg& m) {
        return Signals{{"CommandType", static_cast<double>(m.command)}, {"Counter", m.counter}};
      }));
  v.push_back(make_adapter<VehiclePositionMsg>(
      "VehiclePosition",
      [](std::mt19937& r) {
        VehiclePositionMsg m;
        m.cell = random_cell(r);
        m.heading_dx = uniform<std::int8_t>(r, -1, 1);
        m.heading_dy = uniform<std::int8_t>(r, -1, 1);
        m.heading_dz = uniform<std::int8_t>(r, -1, 1);
        m.counter = random_counter(r);
        return m;
      },
      [](const VehiclePositionMsg& m) {
        Signals s{{"HeadingDx", m.heading_dx},
                  {"HeadingDy", m.heading_dy},
                  {"HeadingDz", m.heading_dz},
                  {"Counter", m.counter}};
        add_cell(s, m.cell, "Cell");
        return s;
      }));
  v.push_back(make_adapter<ObstacleReportMsg>(
      "ObstacleReport",
      [](std::mt19937& r) {
        ObstacleReportMsg m;
        m.min = random_cell(r);
        m.max = {uniform<std::uint16_t>(r, m.min.x, 1023), uniform<std::uint16_t>(r, m.min.y, 1023),
                 uniform<std::uint16_t>(r, m.min.z, 511)};
        m.action = uniform<ObstacleAction>(r, 0, 1);
        m.counter = random_counter(r);
        return m;
      },
      [](const ObstacleReportMsg& m) {
        Signals s{{"Action", static_cast<double>(m.action)}, {"Counter", m.counter}};
        add_cell(s, m.min, "Min");
        add_cell(s, m.max, "Max");
        return s;
      }));
  v.push_back(make_adapter<GoalMsg>(
      "Goal",
      [](std::mt19937& r) {
        return GoalMsg{random_cell(r), random_counter(r)};
      },
      [](const GoalMsg& m) {
        Signals s{{"Counter", m.counter}};
        add_cell(s, m.cell, "Cell");
        return s;
      }));
  v.push_back(make_adapter<CurrentMeasurementMsg>(
      "CurrentMeasurement",
      [](std::mt19937& r) {
        CurrentMeasurementMsg m;
        m.cell = random_cell(r);
        m.u_m_s = random_current(r);
        m.v_m_s = random_current(r);
        m.w_m_s = random_current(r);
        m.scope = uniform<CurrentScope>(r, 0, 1);
        m.counter = random_counter(r);
        return m;
      },
      [](const CurrentMeasurementMsg& m) {
        Signals s{{"CurrentU", static_cast<double>(m.u_m_s)},
                  {"CurrentV", static_cast<double>(m.v_m_s)},
                  {"CurrentW", static_cast<double>(m.w_m_s)},
                  {"Scope", static_cast<double>(m.scope)},
                  {"Counter", m.counter}};
        add_cell(s, m.cell, "Cell");
        return s;
      }));
  v.push_back(make_adapter<HeartbeatMsg>(
      "Heartbeat",
      [](std::mt19937& r) {
        return HeartbeatMsg{uniform<PlannerState>(r, 0, 7),
                            uniform<std::uint32_t>(r, 0, 0xFFFFFFFF),
                            uniform<std::uint16_t>(r, 0, 0xFFFF), random_counter(r),
                            uniform<std::uint8_t>(r, 0, 15)};
      },
      [](const HeartbeatMsg& m) {
        return Signals{{"State", static_cast<double>(m.state)},
                       {"Epoch", m.epoch},
                       {"UptimeS", m.uptime_s},
                       {"PlanId", m.plan_id},
                       {"Counter", m.counter}};
      }));
  v.push_back(make_adapter<PlanHeaderMsg>(
      "PlanHeader",
      [](std::mt19937& r) {
        return PlanHeaderMsg{uniform<std::uint16_t>(r, 0, 0xFFFF),
                             uniform<std::uint16_t>(r, 0, 0xFFFF),
                             static_cast<double>(uniform<std::int64_t>(r, 0, (1 << 28) - 1)) * 0.01,
                             random_counter(r)};
      },
      [](const PlanHeaderMsg& m) {
        return Signals{{"PlanId", m.plan_id},
                       {"WaypointCount", m.waypoint_count},
                       {"Cost", m.cost},
                       {"Counter", m.counter}};
      }));
  v.push_back(make_adapter<WaypointMsg>(
      "Waypoint",
      [](std::mt19937& r) {
        return WaypointMsg{uniform<std::uint8_t>(r, 0, 255), uniform<std::uint16_t>(r, 0, 65534),
                           random_cell(r), random_counter(r)};
      },
      [](const WaypointMsg& m) {
        Signals s{{"PlanIdLow", m.plan_id_low}, {"Sequence", m.sequence}, {"Counter", m.counter}};
        add_cell(s, m.cell, "Cell");
        return s;
      }));
  v.push_back(make_adapter<DiagnosticsRxMsg>(
      "DiagnosticsRx",
      [](std::mt19937& r) {
        return DiagnosticsRxMsg{uniform<std::uint32_t>(r, 0, (1 << 30) - 1),
                                uniform<std::uint32_t>(r, 0, (1 << 30) - 1), random_counter(r)};
      },
      [](const DiagnosticsRxMsg& m) {
        return Signals{{"FramesReceived", m.frames_received},
                       {"FramesMalformed", m.frames_malformed},
                       {"Counter", m.counter}};
      }));
  v.push_back(make_adapter<DiagnosticsDropsMsg>(
      "DiagnosticsDrops",
      [](std::mt19937& r) {
        return DiagnosticsDropsMsg{uniform<std::uint32_t>(r, 0, (1 << 20) - 1),
                                   uniform<std::uint32_t>(r, 0, (1 << 20) - 1),
                                   uniform<std::uint32_t>(r, 0, (1 << 20) - 1), random_counter(r)};
      },
      [](const DiagnosticsDropsMsg& m) {
        return Signals{{"FramesDropped", m.frames_dropped},
                       {"RxOverruns", m.rx_overruns},
                       {"CounterJumps", m.counter_jumps},
                       {"Counter", m.counter}};
      }));
  v.push_back(make_adapter<DiagnosticsPlannerMsg>(
      "DiagnosticsPlanner",
      [](std::mt19937& r) {
        return DiagnosticsPlannerMsg{uniform<std::uint32_t>(r, 0, 0xFFFFFFFF),
                                     uniform<std::uint32_t>(r, 0, (1 << 24) - 1),
                                     random_counter(r)};
      },
      [](const DiagnosticsPlannerMsg& m) {
        return Signals{
            {"Expansions", m.expansions}, {"LastStepUs", m.last_step_us}, {"Counter", m.counter}};
      }));
  v.push_back(make_adapter<DiagnosticsTxMsg>(
      "DiagnosticsTx",
      [](std::mt19937& r) {
        return DiagnosticsTxMsg{uniform<std::uint32_t>(r, 0, (1 << 24) - 1),
                                uniform<std::uint32_t>(r, 0, 0xFFFF), uniform<BusState>(r, 0, 2),
                                uniform<std::uint32_t>(r, 0, 0xFFFF), random_counter(r)};
      },
      [](const DiagnosticsTxMsg& m) {
        return Signals{{"TxDeferred", m.tx_deferred},
                       {"TxErrors", m.tx_errors},
                       {"BusState", static_cast<double>(m.bus_state)},
                       {"BusOffCount", m.bus_off_count},
                       {"Counter", m.counter}};
      }));
  // Local metres: random raw steps (0.25 m, 0.5 m, 6 degrees).
  v.push_back(make_adapter<VehiclePositionLocalMsg>(
      "VehiclePositionLocal",
      [](std::mt19937& r) {
        VehiclePositionLocalMsg m;
        m.east_m = uniform<double>(r, -524288, 524287) * 0.25;
        m.north_m = uniform<double>(r, -524288, 524287) * 0.25;
        m.depth_m = uniform<double>(r, 0, 8191) * 0.5;
        m.course_deg = uniform<double>(r, 0, 59) * 6.0;
        m.course_valid = uniform<int>(r, 0, 1) == 1;
        m.counter = random_counter(r);
        return m;
      },
      [](const VehiclePositionLocalMsg& m) {
        return Signals{{"East", m.east_m},
                       {"North", m.north_m},
                       {"Depth", m.depth_m},
                       {"Course", m.course_deg},
                       {"CourseValid", m.course_valid ? 1.0 : 0.0},
                       {"Counter", m.counter}};
      }));
  v.push_back(make_adapter<GoalLocalMsg>(
      "GoalLocal",
      [](std::mt19937& r) {
        GoalLocalMsg m;
        m.east_m = uniform<double>(r, -524288, 524287) * 0.25;
        m.north_m = uniform<double>(r, -524288, 524287) * 0.25;
        m.depth_m = uniform<double>(r, 0, 8191) * 0.5;
        m.counter = random_counter(r);
        return m;
      },
      [](const GoalLocalMsg& m) {
        return Signals{
            {"East", m.east_m}, {"North", m.north_m}, {"Depth", m.depth_m}, {"Counter", m.counter}};
      }));
  return v;
}

TEST(CanDbc, ProtocolRulesHold) {
  ASSERT_EQ(dbc().size(), kMessageKindCount);
  std::set<std::uint32_t> ids;
  for (const auto& [name, msg] : dbc()) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(msg.extended);
    EXPECT_EQ(msg.dlc, 8U);
    EXPECT_EQ(msg.id & 0xFFFFFF00U, 0x18A00000U);
    EXPECT_TRUE(ids.insert(msg.id).second);
    MessageKind kind = MessageKind::kCommand;
    ASSERT_TRUE(message_kind_from_id(msg.id, kind));
    EXPECT_EQ(name, message_name(kind));
    const DbcSignal* counter = msg.find("Counter");
    ASSERT_NE(counter, nullptr);
    EXPECT_EQ(counter->start, 60U);
    EXPECT_EQ(counter->length, 4U);
    std::uint64_t used = 0;
    for (const auto& s : msg.signals) {
      EXPECT_TRUE(s.intel) << s.name;
      ASSERT_LE(s.start + s.length, 64U) << s.name;
      const std::uint64_t mask = (s.length == 64 ? ~0ULL : ((1ULL << s.length) - 1)) << s.start;
      EXPECT_EQ(used & mask, 0U) << s.name << " overlaps";
      used |= mask;
    }
  }
}

TEST(CanDbc, EncoderMatchesDbcForRandomValues) {
  std::mt19937 rng(12345);
  const auto all = adapters();
  ASSERT_EQ(all.size(), dbc().size());
  for (const auto& a : all) {
    SCOPED_TRACE(a.name);
    const DbcMessage& msg = dbc().at(a.name);
    for (int trial = 0; trial < 500; ++trial) {
      CanFrame f;
      const Signals expected = a.random_encode(rng, f);
      ASSERT_EQ(f.id, msg.id);
      ASSERT_EQ(f.flags, CanFrame::kExtended);
      ASSERT_EQ(f.len, msg.dlc);
      ASSERT_EQ(expected.size(), msg.signals.size());
      CanFrame covered;  // every bit outside the signals must be 0
      for (const auto& s : msg.signals) {
        ASSERT_EQ(expected.count(s.name), 1U) << s.name;
        const std::int64_t raw = dbc_raw(f, s);
        const double physical = static_cast<double>(raw) * s.factor + s.offset;
        EXPECT_NEAR(physical, expected.at(s.name), s.factor * 1e-3) << s.name;
        EXPECT_GE(physical, s.min - s.factor * 1e-3) << s.name;
        EXPECT_LE(physical, s.max + s.factor * 1e-3) << s.name;
        if (!s.values.empty()) {
          EXPECT_EQ(s.values.count(raw), 1U) << s.name << " raw " << raw;
        }
        dbc_put_raw(covered, s, -1);
      }
      for (int i = 0; i < 8; ++i) {
        EXPECT_EQ(f.data[i] & ~covered.data[i], 0) << "reserved bits in byte " << i;
      }
    }
  }
}

TEST(CanDbc, DecoderMatchesDbcForRandomFrames) {
  std::mt19937 rng(777);
  for (const auto& a : adapters()) {
    SCOPED_TRACE(a.name);
    const DbcMessage& msg = dbc().at(a.name);
    for (int trial = 0; trial < 500; ++trial) {
      CanFrame f;
      f.id = msg.id;
      f.flags = CanFrame::kExtended;
      f.len = static_cast<std::uint8_t>(msg.dlc);
      Signals expected;
      std::map<std::string, std::int64_t> raws;
      for (const auto& s : msg.signals) {
        std::int64_t raw = 0;
        if (!s.values.empty()) {
          auto it = s.values.begin();
          std::advance(it, uniform<long>(rng, 0, static_cast<long>(s.values.size()) - 1));
          raw = it->first;
        } else {
          raw = uniform<std::int64_t>(rng, raw_min(s), raw_max(s));
        }
        raws[s.name] = raw;
      }
      if (a.name == "ObstacleReport") {  // keep the box ordered
        for (const char* axis : {"X", "Y", "Z"}) {
          auto& lo = raws[std::string("Min") + axis];
          auto& hi = raws[std::string("Max") + axis];
          if (lo > hi) std::swap(lo, hi);
        }
      }
      for (const auto& s : msg.signals) {
        dbc_put_raw(f, s, raws[s.name]);
        expected[s.name] = static_cast<double>(raws[s.name]) * s.factor + s.offset;
      }
      Signals got;
      ASSERT_EQ(a.decode_signals(f, got), DecodeStatus::kOk);
      for (const auto& s : msg.signals) {
        EXPECT_NEAR(got.at(s.name), expected.at(s.name), s.factor * 1e-3) << s.name;
      }
    }
  }
}

TEST(CanDbc, DecoderRejectsEveryRawValueOutsideDbcRange) {
  // For each signal whose range is narrower than its bits, every raw value
  // outside [min|max] must be rejected.
  for (const auto& a : adapters()) {
    const DbcMessage& msg = dbc().at(a.name);
    for (const auto& target : msg.signals) {
      const std::int64_t lo_bits = target.is_signed ? -(std::int64_t{1} << (target.length - 1)) : 0;
      const std::int64_t hi_bits = target.is_signed ? (std::int64_t{1} << (target.length - 1)) - 1
                                                    : (std::int64_t{1} << target.length) - 1;
      if (target.length > 16) continue;  // wide signals use their full range here
      for (std::int64_t raw = lo_bits; raw <= hi_bits; ++raw) {
        CanFrame f;
        f.id = msg.id;
        f.flags = CanFrame::kExtended;
        f.len = 8;
        for (const auto& s : msg.signals) {
          // Others at a valid value; Max* at their maximum keeps boxes ordered.
          const std::int64_t other = s.name.rfind("Max", 0) == 0 ? raw_max(s) : raw_min(s);
          dbc_put_raw(f, s, s.name == target.name ? raw : other);
        }
        const bool valid = raw >= raw_min(target) && raw <= raw_max(target) &&
                           (target.values.empty() || target.values.count(raw) == 1);
        Signals got;
        EXPECT_EQ(a.decode_signals(f, got) == DecodeStatus::kOk, valid)
            << a.name << "." << target.name << " raw " << raw;
      }
    }
  }
}

}  // namespace
}  // namespace auvplan::node
