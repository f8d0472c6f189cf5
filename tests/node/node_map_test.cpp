// Node maps (node_map.h): write -> parse round trips on random grids (both
// obstacle encodings), the blocked runs against the cell array they came
// from, the CRC against its published check value, and every bad input:
// each gives false with the field it names, never a read past the span.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <auvplan/node/node_map.h>

namespace {

using auvplan::Cell;
using auvplan::CostParams;
using auvplan::CurrentModel;
using auvplan::Dims;
using auvplan::TurnMode;
using auvplan::Vec3;
using namespace auvplan::node;  // NOLINT(google-build-using-namespace): test file, no helpers
                                // collide

struct Input {
  NodeMapInput in;
  std::vector<std::uint8_t> blocked;
  std::vector<std::int16_t> current;
};

// A random map: `density` of the cells blocked (in clumps along x when
// `clumped`, so that run lengths win), a per-cell current when asked.
Input random_input(std::mt19937& rng, int dim, bool clumped, double density, bool per_cell) {
  Input r;
  std::uniform_int_distribution<int> side(1, 40);
  r.in.dim = dim;
  r.in.dims = Dims{side(rng), side(rng), dim == 3 ? side(rng) % 12 + 1 : 1};
  const std::size_t cells = static_cast<std::size_t>(r.in.dims.width) *
                            static_cast<std::size_t>(r.in.dims.height) *
                            static_cast<std::size_t>(r.in.dims.depth);
  r.blocked.assign(cells, 0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < cells; ++i) {
    if (clumped) {
      if (u(rng) < density / 8.0) {
        for (std::size_t k = i; k < cells && k < i + 8; ++k) r.blocked[k] = 1;
      }
    } else if (u(rng) < density) {
      r.blocked[i] = 1;
    }
  }
  auto cell = [&](std::mt19937& g) {
    return Cell{std::uniform_int_distribution<int>(0, r.in.dims.width - 1)(g),
                std::uniform_int_distribution<int>(0, r.in.dims.height - 1)(g),
                std::uniform_int_distribution<int>(0, r.in.dims.depth - 1)(g)};
  };
  r.in.start = cell(rng);
  r.in.goal = cell(rng);
  r.in.corner_cutting = u(rng) < 0.5;
  CostParams& p = r.in.params;
  p.c = u(rng) * 3.0;
  p.r_max = u(rng) * 15.0;
  p.r_min = p.r_max * u(rng);
  p.k = u(rng) * 2.0;
  p.turn_mode = u(rng) < 0.5 ? TurnMode::kGreedy : TurnMode::kLattice;
  p.a = u(rng);
  p.model = static_cast<CurrentModel>(std::uniform_int_distribution<int>(0, 2)(rng));
  for (double& w : p.weights) w = u(rng) * 5.0;
  p.speed = 0.5 + u(rng);
  p.uniform_current = Vec3(u(rng) - 0.5, u(rng) - 0.5, dim == 3 ? u(rng) - 0.5 : 0.0);
  p.per_cell_current = per_cell;
  if (per_cell) {
    r.current.resize(cells * 3);
    std::uniform_int_distribution<int> mm(-32767, 32767);
    for (std::size_t i = 0; i < cells * 3; ++i) {
      r.current[i] = static_cast<std::int16_t>(dim == 2 && i % 3 == 2 ? 0 : mm(rng));
    }
  }
  r.in.blocked = r.blocked.data();
  r.in.current = per_cell ? r.current.data() : nullptr;
  return r;
}

std::vector<std::uint8_t> encode(const NodeMapInput& in) {
  std::vector<std::uint8_t> out(node_map_bytes(in));
  EXPECT_FALSE(out.empty());
  EXPECT_EQ(write_node_map(in, out.data(), out.size()), out.size());
  return out;
}

std::uint32_t get_u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | (static_cast<std::uint32_t>(b[at + 1]) << 8U) |
         (static_cast<std::uint32_t>(b[at + 2]) << 16U) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24U);
}
void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (std::size_t k = 0; k < 4U; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8U * k));
}
// Recomputes total_bytes and the CRC after an edit, so that the edit itself
// is what the parser sees.
void reseal(std::vector<std::uint8_t>& b) {
  put_u32(b, 8, static_cast<std::uint32_t>(b.size()));
  const std::uint32_t crc = node_map_crc32(b.data(), b.size() - 4);
  put_u32(b, b.size() - 4, crc);
}
// Offset of the section `id` (its 8-byte header), or 0.
std::size_t section(const std::vector<std::uint8_t>& b, const char* id) {
  std::size_t pos = kNodeMapHeaderBytes;
  while (pos + 8 <= b.size() - 4) {
    if (std::memcmp(&b[pos], id, 4) == 0) return pos;
    pos += 8 + get_u32(b, pos + 4);
  }
  return 0;
}
// Replaces the payload of section `id` with `payload`.
void set_section(std::vector<std::uint8_t>& b, const char* id,
                 const std::vector<std::uint8_t>& payload) {
  const std::size_t at = section(b, id);
  ASSERT_NE(at, 0U) << id;
  const std::uint32_t len = get_u32(b, at + 4);
  b.erase(b.begin() + static_cast<std::ptrdiff_t>(at + 8),
          b.begin() + static_cast<std::ptrdiff_t>(at + 8 + len));
  b.insert(b.begin() + static_cast<std::ptrdiff_t>(at + 8), payload.begin(), payload.end());
  put_u32(b, at + 4, static_cast<std::uint32_t>(payload.size()));
  reseal(b);
}

std::string parse_error(const std::vector<std::uint8_t>& b) {
  NodeMap m;
  NodeMapError err;
  if (parse_node_map(b.data(), b.size(), m, err)) return "";
  EXPECT_NE(std::string(err.reason), "");
  EXPECT_LE(err.offset, b.size());
  return err.field;
}

// The blocked cells NodeMapRuns reports, as a cell array.
std::vector<std::uint8_t> cells_from_runs(const NodeMap& m) {
  std::vector<std::uint8_t> got(m.cells(), 0);
  NodeMapRuns runs(m);
  Cell lo;
  Cell hi;
  while (runs.next(lo, hi)) {
    EXPECT_EQ(lo.y, hi.y);
    EXPECT_EQ(lo.z, hi.z);
    EXPECT_LE(lo.x, hi.x);
    for (int x = lo.x; x <= hi.x; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(x) +
          static_cast<std::size_t>(m.dims.width) *
              (static_cast<std::size_t>(lo.y) +
               static_cast<std::size_t>(m.dims.height) * static_cast<std::size_t>(lo.z));
      EXPECT_EQ(got[i], 0) << "cell reported twice";
      got[i] = 1;
    }
  }
  return got;
}

TEST(NodeMap, Crc32CheckValue) {
  const char* text = "123456789";
  EXPECT_EQ(node_map_crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926U);
  EXPECT_EQ(node_map_crc32(nullptr, 0), 0U);
}

TEST(NodeMap, RandomRoundTrips) {
  std::mt19937 rng(20261215);
  int runs_seen = 0;
  int bitmaps_seen = 0;
  for (int t = 0; t < 300; ++t) {
    const int dim = t % 2 == 0 ? 2 : 3;
    const bool clumped = t % 3 != 0;
    Input r = random_input(rng, dim, clumped, (t % 7) / 7.0, t % 4 == 1);
    if (t % 5 == 2) r.in.params.distance = auvplan::DistanceMetric::kBoundary;
    if (t % 3 == 1) {  // a georeference for the local-metres messages
      r.in.has_geo = true;
      r.in.cell_size = 0.5 + t;
      r.in.depth_step = 0.25 * (1 + t % 4);
      r.in.z0_depth = 1.5 * (t % 5);
    }
    const std::vector<std::uint8_t> bytes = encode(r.in);
    NodeMap m;
    NodeMapError err;
    ASSERT_TRUE(parse_node_map(bytes.data(), bytes.size(), m, err))
        << "case " << t << ": " << err.field << ": " << err.reason;
    (m.obstacle_encoding == NodeMapObstacles::kRuns ? runs_seen : bitmaps_seen) += 1;
    EXPECT_EQ(m.dim, dim);
    EXPECT_EQ(m.dims.width, r.in.dims.width);
    EXPECT_EQ(m.dims.height, r.in.dims.height);
    EXPECT_EQ(m.dims.depth, r.in.dims.depth);
    EXPECT_EQ(m.corner_cutting, r.in.corner_cutting);
    EXPECT_EQ(m.start, r.in.start);
    EXPECT_EQ(m.goal, r.in.goal);
    const CostParams& a = m.params;
    const CostParams& b = r.in.params;
    EXPECT_EQ(a.c, b.c);
    EXPECT_EQ(a.r_min, b.r_min);
    EXPECT_EQ(a.r_max, b.r_max);
    EXPECT_EQ(a.k, b.k);
    EXPECT_EQ(a.turn_mode, b.turn_mode);
    EXPECT_EQ(a.a, b.a);
    EXPECT_EQ(a.model, b.model);
    for (int k = 0; k < 7; ++k) EXPECT_EQ(a.weights[k], b.weights[k]);
    EXPECT_EQ(a.speed, b.speed);
    EXPECT_EQ(a.per_cell_current, b.per_cell_current);
    EXPECT_EQ(a.uniform_current, b.uniform_current);
    EXPECT_EQ(a.distance, b.distance);
    EXPECT_EQ(m.has_geo, r.in.has_geo);
    if (r.in.has_geo) {
      EXPECT_EQ(m.cell_size, r.in.cell_size);
      EXPECT_EQ(m.depth_step, r.in.depth_step);
      EXPECT_EQ(m.z0_depth, r.in.z0_depth);
    }
    std::uint32_t blocked = 0;
    for (const std::uint8_t c : r.blocked) blocked += c;
    EXPECT_EQ(m.blocked_cells, blocked);
    EXPECT_EQ(cells_from_runs(m), r.blocked) << "case " << t;
    if (r.in.current != nullptr) {
      for (std::uint32_t i = 0; i < m.cells(); ++i) {
        const Vec3 w = node_map_current(m, i);
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(w[k], r.current[3U * i + static_cast<std::uint32_t>(k)] * 0.001);
        }
      }
    } else {
      EXPECT_EQ(m.current, nullptr);
    }
  }
  EXPECT_GT(runs_seen, 50);
  EXPECT_GT(bitmaps_seen, 50);
}

TEST(NodeMap, WriterRefusesWhatItCannotEncode) {
  std::mt19937 rng(7);
  Input r = random_input(rng, 2, true, 0.2, false);
  NodeMapInput in = r.in;
  in.dims.depth = 2;  // 2D with depth 2
  EXPECT_EQ(node_map_bytes(in), 0U);
  in = r.in;
  in.params.per_cell_current = true;  // flag without samples
  EXPECT_EQ(node_map_bytes(in), 0U);
  in = r.in;
  in.blocked = nullptr;
  EXPECT_EQ(node_map_bytes(in), 0U);
  in = r.in;
  std::vector<std::uint8_t> small(node_map_bytes(in) - 1);
  EXPECT_EQ(write_node_map(in, small.data(), small.size()), 0U);
  EXPECT_EQ(write_node_map(in, nullptr, 1U << 20U), 0U);
  for (const int dim : {0, 1, 4}) {
    in = r.in;
    in.dim = dim;
    EXPECT_EQ(node_map_bytes(in), 0U) << dim;
  }
  // every side below 1 or above kNodeMapMaxSide, and too many cells
  std::vector<std::uint8_t> none(1);
  Input r3 = random_input(rng, 3, true, 0.2, false);
  const Dims bad[] = {{0, 4, 1},     {4, 0, 1},     {4, 4, 0},      {65536, 1, 1},
                      {1, 65536, 1}, {1, 1, 65536}, {8192, 8192, 2}};
  for (const Dims& d : bad) {
    in = r3.in;
    in.dims = d;
    EXPECT_EQ(node_map_bytes(in), 0U) << d.width << "x" << d.height << "x" << d.depth;
    EXPECT_EQ(write_node_map(in, none.data(), none.size()), 0U);
  }
  in = r3.in;
  in.dims = Dims{65535, 1, 1};  // the largest side: encodable
  std::vector<std::uint8_t> row(65535, 0);
  in.blocked = row.data();
  in.start = Cell{0, 0, 0};
  in.goal = Cell{65534, 0, 0};
  EXPECT_GT(node_map_bytes(in), 0U);
}

class NodeMapBad : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(99);
    r2_ = random_input(rng, 2, true, 0.3, false);
    map2_ = encode(r2_.in);
    r3_ = random_input(rng, 3, true, 0.3, true);
    map3_ = encode(r3_.in);
  }
  Input r2_;
  Input r3_;
  std::vector<std::uint8_t> map2_;
  std::vector<std::uint8_t> map3_;
};

TEST_F(NodeMapBad, EveryTruncationIsAnError) {
  for (const auto* b : {&map2_, &map3_}) {
    for (std::size_t n = 0; n < b->size(); ++n) {
      // a copy of exactly n bytes, so a read past it is caught by ASan
      const std::vector<std::uint8_t> cut(b->begin(), b->begin() + static_cast<std::ptrdiff_t>(n));
      const std::string field = parse_error(cut);
      EXPECT_NE(field, "") << n;
      if (n >= 4) {
        EXPECT_TRUE(field == "header" || field == "header.total_bytes") << n << field;
      }
    }
  }
}

TEST_F(NodeMapBad, EveryFlippedByteIsAnError) {
  for (const auto* b : {&map2_, &map3_}) {
    for (std::size_t i = 0; i < b->size(); ++i) {
      std::vector<std::uint8_t> c = *b;
      c[i] ^= 0x5AU;
      const std::string field = parse_error(c);
      EXPECT_NE(field, "") << i;
      if (i >= 12) {
        EXPECT_EQ(field, "crc32") << i;  // magic, version, sizes come first
      }
    }
  }
}

TEST_F(NodeMapBad, HeaderFields) {
  auto edited = [this](std::size_t at, std::uint8_t v, bool seal = true) {
    std::vector<std::uint8_t> c = map2_;
    c[at] = v;
    if (seal) reseal(c);
    return parse_error(c);
  };
  EXPECT_EQ(parse_error({}), "header.magic");
  EXPECT_EQ(edited(0, 'X', false), "header.magic");
  EXPECT_EQ(edited(4, 2), "header.version");
  EXPECT_EQ(edited(6, 40), "header.header_bytes");
  EXPECT_EQ(edited(12, 4), "header.dim");
  EXPECT_EQ(edited(13, 0x80), "header.flags");
  EXPECT_EQ(edited(14, 1), "header.reserved");
  std::vector<std::uint8_t> c = map2_;
  c.push_back(0);  // a byte more than total_bytes says
  EXPECT_EQ(parse_error(c), "header.total_bytes");
  c = map2_;
  put_u32(c, 16, 0);
  reseal(c);
  EXPECT_EQ(parse_error(c), "header.width");
  c = map2_;
  put_u32(c, 20, 70000);
  reseal(c);
  EXPECT_EQ(parse_error(c), "header.height");
  c = map2_;
  put_u32(c, 24, 2);
  reseal(c);
  EXPECT_EQ(parse_error(c), "header.depth");  // 2D with depth 2
  c = map3_;
  put_u32(c, 16, 65535);
  put_u32(c, 20, 65535);
  put_u32(c, 24, 65535);
  reseal(c);
  EXPECT_EQ(parse_error(c), "header.width");  // absurd: 2^48 cells
  c = map2_;
  put_u32(c, 28, static_cast<std::uint32_t>(r2_.in.dims.width));  // start.x = width
  reseal(c);
  EXPECT_EQ(parse_error(c), "header.start");
  c = map2_;
  put_u32(c, 44, 0xFFFFFFFFU);  // goal.y = -1
  reseal(c);
  EXPECT_EQ(parse_error(c), "header.goal");
  // each axis of each end, below 0 and at the size
  const std::uint32_t size[3] = {static_cast<std::uint32_t>(r3_.in.dims.width),
                                 static_cast<std::uint32_t>(r3_.in.dims.height),
                                 static_cast<std::uint32_t>(r3_.in.dims.depth)};
  for (std::size_t end = 0; end < 2; ++end) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      for (const std::uint32_t v : {0xFFFFFFFFU, size[axis]}) {
        c = map3_;
        put_u32(c, 28 + 12 * end + 4 * axis, v);
        reseal(c);
        EXPECT_EQ(parse_error(c), end == 0 ? "header.start" : "header.goal") << axis << " " << v;
      }
    }
  }
  c = map2_;
  put_u32(c, 36, 1);  // start.z = 1 of a 2D map
  reseal(c);
  EXPECT_EQ(parse_error(c), "header.start");
  c = map2_;
  put_u32(c, 16, static_cast<std::uint32_t>(r2_.in.dims.width + 1));  // OBST no longer fits
  reseal(c);
  EXPECT_TRUE(parse_error(c).rfind("obstacles", 0) == 0) << parse_error(c);
}

TEST_F(NodeMapBad, Sections) {
  std::vector<std::uint8_t> c = map2_;
  const std::size_t cost = section(c, "COST");
  c[cost] = 'X';
  reseal(c);
  EXPECT_EQ(parse_error(c), "section.id");
  c = map2_;
  put_u32(c, section(c, "OBST") + 4, 0x10000000U);
  reseal(c);
  EXPECT_EQ(parse_error(c), "section.length");
  // a dangling section header (4 bytes before the CRC)
  c = map2_;
  c.insert(c.end() - 4, {'O', 'B', 'S', 'T'});
  reseal(c);
  EXPECT_EQ(parse_error(c), "section");
  // a section given twice
  c = map2_;
  const std::size_t obst = section(c, "OBST");
  const std::vector<std::uint8_t> copy(c.begin() + static_cast<std::ptrdiff_t>(obst), c.end() - 4);
  c.insert(c.end() - 4, copy.begin(), copy.end());
  reseal(c);
  EXPECT_EQ(parse_error(c), "section.id");
  // COST / OBST missing: the section's id and length cut out
  for (const char* id : {"COST", "OBST"}) {
    c = map2_;
    const std::size_t at = section(c, id);
    const std::uint32_t len = get_u32(c, at + 4);
    c.erase(c.begin() + static_cast<std::ptrdiff_t>(at),
            c.begin() + static_cast<std::ptrdiff_t>(at + 8 + len));
    reseal(c);
    EXPECT_EQ(parse_error(c), std::string(id) == "COST" ? "cost" : "obstacles");
  }
  // per-cell current: flag without CURR, CURR without flag
  c = map3_;
  const std::size_t cur = section(c, "CURR");
  c.erase(c.begin() + static_cast<std::ptrdiff_t>(cur), c.end() - 4);
  reseal(c);
  EXPECT_EQ(parse_error(c), "current");
  c = map3_;
  c[13] = static_cast<std::uint8_t>(c[13] & ~2U);
  reseal(c);
  EXPECT_EQ(parse_error(c), "current");
}

TEST_F(NodeMapBad, CostRecords) {
  auto with_cost = [this](const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> c = map2_;
    set_section(c, "COST", payload);
    return parse_error(c);
  };
  auto f64 = [](std::uint8_t tag, double v) {
    std::vector<std::uint8_t> r = {tag, 8};
    std::uint64_t u = 0;
    std::memcpy(&u, &v, 8);
    for (int k = 0; k < 8; ++k) r.push_back(static_cast<std::uint8_t>(u >> (8 * k)));
    return r;
  };
  // an empty section keeps every default: valid
  EXPECT_EQ(with_cost({}), "");
  EXPECT_EQ(with_cost({3}), "cost");                     // record header cut off
  EXPECT_EQ(with_cost({3, 8, 0, 0}), "cost");            // payload cut off
  EXPECT_EQ(with_cost({42, 1, 0}), "cost");              // unknown tag
  EXPECT_EQ(with_cost({5, 1, 1, 5, 1, 0}), "cost");      // turn_mode twice
  EXPECT_EQ(with_cost({5, 1, 2}), "cost.turn_mode");     // not an enum value
  EXPECT_EQ(with_cost({5, 2, 1, 0}), "cost.turn_mode");  // wrong size
  EXPECT_EQ(with_cost({7, 1, 3}), "cost.model");
  EXPECT_EQ(with_cost({8, 8, 0, 0, 0, 0, 0, 0, 0, 0}), "cost.weights");
  EXPECT_EQ(with_cost({10, 8, 0, 0, 0, 0, 0, 0, 0, 0}), "cost.uniform_current");
  EXPECT_EQ(with_cost({1, 4, 0, 0, 0, 0}), "cost.c");
  EXPECT_EQ(with_cost(f64(3, 20.0)), "cost.r_max");  // beyond 15 cells
  EXPECT_EQ(with_cost(f64(1, -1.0)), "cost.c");
  EXPECT_EQ(with_cost(f64(9, 0.0)), "cost.speed");
  EXPECT_EQ(with_cost(f64(4, __builtin_nan(""))), "cost.k");
  EXPECT_EQ(with_cost({11, 1, 1}), "");               // boundary distance
  EXPECT_EQ(with_cost({11, 1, 2}), "cost.distance");  // not an enum value
  EXPECT_EQ(with_cost({11, 2, 0, 0}), "cost.distance");
  auto geo = [&f64](double cell, double step, double z0) {
    std::vector<std::uint8_t> r = {12, 24};
    for (const double v : {cell, step, z0}) {
      const std::vector<std::uint8_t> b = f64(0, v);
      r.insert(r.end(), b.begin() + 2, b.end());
    }
    return r;
  };
  EXPECT_EQ(with_cost(geo(2.5, 1.0, 3.0)), "");
  EXPECT_EQ(with_cost(geo(0.0, 1.0, 3.0)), "geo.cell_size");
  EXPECT_EQ(with_cost(geo(2.5, -1.0, 3.0)), "geo.depth_step");
  EXPECT_EQ(with_cost(geo(2.5, 1.0, __builtin_inf())), "geo.z0_depth");
  // the upper ends (1e9 m and beyond) and NaN
  EXPECT_EQ(with_cost(geo(1e9, 1.0, 3.0)), "geo.cell_size");
  EXPECT_EQ(with_cost(geo(2.5, 2e9, 3.0)), "geo.depth_step");
  EXPECT_EQ(with_cost(geo(2.5, __builtin_nan(""), 3.0)), "geo.depth_step");
  EXPECT_EQ(with_cost(geo(2.5, 1.0, -1e9)), "geo.z0_depth");
  EXPECT_EQ(with_cost(geo(2.5, 1.0, 1e9)), "geo.z0_depth");
  EXPECT_EQ(with_cost(geo(2.5, 1.0, -999999999.0)), "");
  EXPECT_EQ(with_cost({12, 8, 0, 0, 0, 0, 0, 0, 0, 0}), "geo");
}

TEST_F(NodeMapBad, Obstacles) {
  const std::uint32_t cells = static_cast<std::uint32_t>(r2_.in.dims.width) *
                              static_cast<std::uint32_t>(r2_.in.dims.height);
  auto with_obst = [this](const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> c = map2_;
    set_section(c, "OBST", payload);
    return parse_error(c);
  };
  auto varint = [](std::vector<std::uint8_t>& out, std::uint32_t v) {
    while (v >= 0x80U) {
      out.push_back(static_cast<std::uint8_t>((v & 0x7FU) | 0x80U));
      v >>= 7U;
    }
    out.push_back(static_cast<std::uint8_t>(v));
  };
  EXPECT_EQ(with_obst({}), "obstacles.encoding");
  EXPECT_EQ(with_obst({7}), "obstacles.encoding");
  std::vector<std::uint8_t> bitmap(1 + (cells + 7) / 8, 0);
  EXPECT_EQ(with_obst(bitmap), "");
  bitmap.push_back(0);
  EXPECT_EQ(with_obst(bitmap), "obstacles.bitmap");  // a byte too many
  bitmap.pop_back();
  if (cells % 8 != 0) {
    bitmap.back() = 0x80;  // a bit past the last cell
    EXPECT_EQ(with_obst(bitmap), "obstacles.bitmap");
  }
  std::vector<std::uint8_t> runs = {1};
  varint(runs, cells);
  EXPECT_EQ(with_obst(runs), "");  // all free
  runs = {1};
  varint(runs, cells - 1);
  EXPECT_EQ(with_obst(runs), "obstacles.runs");  // one cell short
  varint(runs, 2);
  EXPECT_EQ(with_obst(runs), "obstacles.runs");  // one cell over
  runs = {1, 0};
  varint(runs, 0);  // an empty blocked run
  varint(runs, cells);
  EXPECT_EQ(with_obst(runs), "obstacles.runs");
  EXPECT_EQ(with_obst({1, 0x80, 0x80}), "obstacles.runs");                    // varint cut off
  EXPECT_EQ(with_obst({1, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F}), "obstacles.runs");  // over 32 bits
}

TEST_F(NodeMapBad, Current) {
  const std::size_t cells = r3_.current.size() / 3;
  auto with_current = [this](const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> c = map3_;
    set_section(c, "CURR", payload);
    return parse_error(c);
  };
  std::vector<std::uint8_t> cur(cells * 6, 0);
  EXPECT_EQ(with_current(cur), "");
  cur[3] = 0x80;  // v of cell 0 = -32768
  EXPECT_EQ(with_current(cur), "current");
  cur[3] = 0;
  cur.pop_back();
  EXPECT_EQ(with_current(cur), "current");
  // 2D: the vertical component must be 0
  std::mt19937 rng(5);
  Input r = random_input(rng, 2, true, 0.2, true);
  std::vector<std::uint8_t> c = encode(r.in);
  const std::size_t at = section(c, "CURR");
  c[at + 8 + 4] = 1;
  reseal(c);
  EXPECT_EQ(parse_error(c), "current");
}

}  // namespace
