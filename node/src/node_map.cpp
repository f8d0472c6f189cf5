// Node map reader and writer (format: node_map.h, docs/node.md).
#include "auvplan/node/node_map.h"

#include <cstring>

namespace auvplan::node {
namespace node_map_detail {

constexpr std::uint8_t kMagic[4] = {'A', 'V', 'N', 'M'};
constexpr std::uint32_t kCrcBytes = 4;
constexpr std::uint32_t kSectionHeaderBytes = 8;
constexpr std::uint8_t kFlagCornerCutting = 1U;
constexpr std::uint8_t kFlagPerCellCurrent = 2U;
constexpr std::uint8_t kKnownFlags = kFlagCornerCutting | kFlagPerCellCurrent;

constexpr std::uint32_t fourcc(char a, char b, char c, char d) noexcept {
  return static_cast<std::uint32_t>(static_cast<std::uint8_t>(a)) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(b)) << 8U) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(c)) << 16U) |
         (static_cast<std::uint32_t>(static_cast<std::uint8_t>(d)) << 24U);
}
constexpr std::uint32_t kCost = fourcc('C', 'O', 'S', 'T');
constexpr std::uint32_t kObstacles = fourcc('O', 'B', 'S', 'T');
constexpr std::uint32_t kCurrent = fourcc('C', 'U', 'R', 'R');

// Cost records: tag, payload size. A record missing from a map keeps the
// CostParams default; one more field is one more tag here, in
// read_cost_record and in write_cost.
enum CostTag : std::uint8_t {
  kTagC = 1,
  kTagRMin = 2,
  kTagRMax = 3,
  kTagK = 4,
  kTagTurnMode = 5,
  kTagA = 6,
  kTagModel = 7,
  kTagWeights = 8,
  kTagSpeed = 9,
  kTagUniformCurrent = 10,
  kTagDistance = 11,  ///< written only when not centre (older maps: centre)
  kTagGeo = 12,       ///< written only when the scenario has a georeference
  kTagCount = 13,
};
constexpr std::uint32_t kCostSectionBytes = 4 * 10 + 3 + 10 + 3 + (2 + 56) + 10 + (2 + 24);
constexpr std::uint32_t kDistanceRecordBytes = 2 + 1;
constexpr std::uint32_t kGeoRecordBytes = 2 + 24;

struct CrcTable {
  std::uint32_t v[256];
};
constexpr CrcTable make_crc_table() noexcept {
  CrcTable t{};
  for (std::uint32_t n = 0; n < 256U; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0U ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
    t.v[n] = c;
  }
  return t;
}
constexpr CrcTable kCrcTable = make_crc_table();

std::uint16_t get_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8U));
}
std::uint32_t get_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8U) |
         (static_cast<std::uint32_t>(p[2]) << 16U) | (static_cast<std::uint32_t>(p[3]) << 24U);
}
std::int32_t get_i32(const std::uint8_t* p) noexcept {
  const std::uint32_t u = get_u32(p);
  std::int32_t v = 0;
  std::memcpy(&v, &u, sizeof v);
  return v;
}
std::int16_t get_i16(const std::uint8_t* p) noexcept {
  const std::uint16_t u = get_u16(p);
  std::int16_t v = 0;
  std::memcpy(&v, &u, sizeof v);
  return v;
}
double get_f64(const std::uint8_t* p) noexcept {
  std::uint64_t u = 0;
  for (int k = 7; k >= 0; --k) u = (u << 8U) | p[k];
  double v = 0.0;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

// LEB128 (7 bits a byte, low first) of at most 5 bytes and 32 bits, from
// p[*pos, end); false when it runs past end or overflows.
bool get_varint(const std::uint8_t* p, std::uint32_t end, std::uint32_t& pos,
                std::uint32_t& out) noexcept {
  std::uint64_t v = 0;
  for (std::uint32_t shift = 0; shift < 35U; shift += 7U) {
    if (pos >= end) return false;
    const std::uint8_t b = p[pos++];
    v |= static_cast<std::uint64_t>(b & 0x7FU) << shift;
    if ((b & 0x80U) == 0U) {
      if (v > 0xFFFFFFFFULL) return false;
      out = static_cast<std::uint32_t>(v);
      return true;
    }
  }
  return false;
}

bool fail(NodeMapError& err, const char* field, const char* reason, std::size_t offset) noexcept {
  err.field = field;
  err.reason = reason;
  err.offset = static_cast<std::uint32_t>(offset);
  return false;
}

// The CostParams field invalid_cost_field() names, as a map field.
const char* cost_field_name(const char* core_name) noexcept {
  static constexpr const char* kNames[][2] = {
      {"c", "cost.c"},         {"r_min", "cost.r_min"},
      {"r_max", "cost.r_max"}, {"k", "cost.k"},
      {"a", "cost.a"},         {"weights", "cost.weights"},
      {"speed", "cost.speed"}, {"current", "cost.uniform_current"}};
  for (const auto& n : kNames) {
    if (std::strcmp(n[0], core_name) == 0) return n[1];
  }
  return "cost";
}

bool read_cost_record(std::uint8_t tag, const std::uint8_t* v, std::uint8_t len, NodeMap& m,
                      NodeMapError& err, std::size_t at) noexcept {
  CostParams& p = m.params;
  auto f64 = [&](double& out, const char* field) {
    if (len != 8) return fail(err, field, "record size is not 8", at);
    out = get_f64(v);
    return true;
  };
  switch (tag) {
    case kTagC: return f64(p.c, "cost.c");
    case kTagRMin: return f64(p.r_min, "cost.r_min");
    case kTagRMax: return f64(p.r_max, "cost.r_max");
    case kTagK: return f64(p.k, "cost.k");
    case kTagA: return f64(p.a, "cost.a");
    case kTagSpeed: return f64(p.speed, "cost.speed");
    case kTagTurnMode:
      if (len != 1) return fail(err, "cost.turn_mode", "record size is not 1", at);
      if (v[0] > static_cast<std::uint8_t>(TurnMode::kLattice)) {
        return fail(err, "cost.turn_mode", "not 0 (greedy) or 1 (lattice)", at);
      }
      p.turn_mode = static_cast<TurnMode>(v[0]);
      return true;
    case kTagModel:
      if (len != 1) return fail(err, "cost.model", "record size is not 1", at);
      if (v[0] > static_cast<std::uint8_t>(CurrentModel::kEnergy)) {
        return fail(err, "cost.model", "not 0 (none), 1 (paper) or 2 (energy)", at);
      }
      p.model = static_cast<CurrentModel>(v[0]);
      return true;
    case kTagWeights:
      if (len != 56) return fail(err, "cost.weights", "record size is not 56 (7 doubles)", at);
      for (std::size_t k = 0; k < 7U; ++k) p.weights[k] = get_f64(v + 8U * k);
      return true;
    case kTagUniformCurrent:
      if (len != 24) {
        return fail(err, "cost.uniform_current", "record size is not 24 (3 doubles)", at);
      }
      p.uniform_current = Vec3(get_f64(v), get_f64(v + 8), get_f64(v + 16));
      return true;
    case kTagDistance:
      if (len != 1) return fail(err, "cost.distance", "record size is not 1", at);
      if (v[0] > static_cast<std::uint8_t>(DistanceMetric::kBoundary)) {
        return fail(err, "cost.distance", "not 0 (centre) or 1 (boundary)", at);
      }
      p.distance = static_cast<DistanceMetric>(v[0]);
      return true;
    case kTagGeo: {
      if (len != 24) return fail(err, "geo", "record size is not 24 (3 doubles)", at);
      m.cell_size = get_f64(v);
      m.depth_step = get_f64(v + 8);
      m.z0_depth = get_f64(v + 16);
      // the node's own check (NodeGeo) refuses the same at init(); here the
      // map names the field
      if (!(m.cell_size > 0.0 && m.cell_size < 1e9)) {
        return fail(err, "geo.cell_size", "not a positive, finite number of metres", at);
      }
      if (!(m.depth_step > 0.0 && m.depth_step < 1e9)) {
        return fail(err, "geo.depth_step", "not a positive, finite number of metres", at);
      }
      if (!(m.z0_depth > -1e9 && m.z0_depth < 1e9)) {
        return fail(err, "geo.z0_depth", "not a finite number of metres", at);
      }
      m.has_geo = true;
      return true;
    }
    default: return fail(err, "cost", "unknown record tag (written by a newer auvplan?)", at);
  }
}

bool parse_cost(const std::uint8_t* d, std::uint32_t begin, std::uint32_t end, NodeMap& m,
                NodeMapError& err) noexcept {
  bool seen[kTagCount] = {};
  std::uint32_t pos = begin;
  while (pos < end) {
    if (end - pos < 2U) return fail(err, "cost", "record header cut off", pos);
    const std::uint8_t tag = d[pos];
    const std::uint8_t len = d[pos + 1U];
    if (end - pos - 2U < len) return fail(err, "cost", "record runs past the section", pos);
    if (tag > 0U && tag < kTagCount) {
      if (seen[tag]) return fail(err, "cost", "record given twice", pos);
      seen[tag] = true;
    }
    if (!read_cost_record(tag, d + pos + 2U, len, m, err, pos)) return false;
    pos += 2U + len;
  }
  return true;
}

bool parse_obstacles(const std::uint8_t* d, std::uint32_t begin, std::uint32_t end, NodeMap& m,
                     NodeMapError& err) noexcept {
  if (begin == end) return fail(err, "obstacles.encoding", "section is empty", begin);
  const std::uint8_t enc = d[begin];
  const std::uint32_t cells = m.cells();
  m.obstacles = d + begin + 1U;
  m.obstacle_bytes = end - begin - 1U;
  std::uint32_t blocked = 0;
  if (enc == static_cast<std::uint8_t>(NodeMapObstacles::kBitmap)) {
    m.obstacle_encoding = NodeMapObstacles::kBitmap;
    if (m.obstacle_bytes != (cells + 7U) / 8U) {
      return fail(err, "obstacles.bitmap", "size is not one bit per cell", begin);
    }
    for (std::uint32_t i = 0; i < m.obstacle_bytes; ++i) {
      const std::uint8_t b = m.obstacles[i];
      if (i + 1U == m.obstacle_bytes && cells % 8U != 0U && (b >> (cells % 8U)) != 0U) {
        return fail(err, "obstacles.bitmap", "bits past the last cell are set", begin + 1U + i);
      }
      blocked += static_cast<std::uint32_t>(__builtin_popcount(b));
    }
  } else if (enc == static_cast<std::uint8_t>(NodeMapObstacles::kRuns)) {
    m.obstacle_encoding = NodeMapObstacles::kRuns;
    std::uint32_t pos = begin + 1U;
    std::uint64_t total = 0;
    bool blocked_run = false;
    bool first = true;
    while (pos < end) {
      const std::uint32_t at = pos;
      std::uint32_t run = 0;
      if (!get_varint(d, end, pos, run)) {
        return fail(err, "obstacles.runs", "run length cut off or over 32 bits", at);
      }
      if (run == 0U && !first) return fail(err, "obstacles.runs", "empty run", at);
      total += run;
      if (total > cells)
        return fail(err, "obstacles.runs", "runs cover more cells than the grid", at);
      if (blocked_run) blocked += run;
      blocked_run = !blocked_run;
      first = false;
    }
    if (total != cells)
      return fail(err, "obstacles.runs", "runs cover fewer cells than the grid", end);
  } else {
    return fail(err, "obstacles.encoding", "not 0 (bitmap) or 1 (runs)", begin);
  }
  m.blocked_cells = blocked;
  return true;
}

bool parse_current(const std::uint8_t* d, std::uint32_t begin, std::uint32_t end, NodeMap& m,
                   NodeMapError& err) noexcept {
  const std::uint64_t need = std::uint64_t{m.cells()} * 6U;
  if (end - begin != need) return fail(err, "current", "size is not 6 bytes per cell", begin);
  for (std::uint32_t pos = begin; pos < end; pos += 2U) {
    const std::int16_t v = get_i16(d + pos);
    if (v == -32768) return fail(err, "current", "component -32768 (beyond -32.767 m/s)", pos);
    if (m.dim == 2 && (pos - begin) % 6U == 4U && v != 0) {
      return fail(err, "current", "vertical component not 0 in a 2D map", pos);
    }
  }
  m.current = d + begin;
  return true;
}

void put_u16(std::uint8_t*& p, std::uint16_t v) noexcept {
  *p++ = static_cast<std::uint8_t>(v & 0xFFU);
  *p++ = static_cast<std::uint8_t>(v >> 8U);
}
void put_u32(std::uint8_t*& p, std::uint32_t v) noexcept {
  for (unsigned k = 0; k < 4U; ++k) *p++ = static_cast<std::uint8_t>((v >> (8U * k)) & 0xFFU);
}
void put_i32(std::uint8_t*& p, std::int32_t v) noexcept {
  std::uint32_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  put_u32(p, u);
}
void put_f64(std::uint8_t*& p, double v) noexcept {
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  for (unsigned k = 0; k < 8U; ++k) *p++ = static_cast<std::uint8_t>((u >> (8U * k)) & 0xFFU);
}
std::uint32_t varint_bytes(std::uint32_t v) noexcept {
  std::uint32_t n = 1;
  while (v >= 0x80U) {
    v >>= 7U;
    ++n;
  }
  return n;
}
void put_varint(std::uint8_t*& p, std::uint32_t v) noexcept {
  while (v >= 0x80U) {
    *p++ = static_cast<std::uint8_t>((v & 0x7FU) | 0x80U);
    v >>= 7U;
  }
  *p++ = static_cast<std::uint8_t>(v);
}

// Calls f(run) for the alternating free/blocked runs (the first free, maybe 0).
template <class F>
void for_each_run(const NodeMapInput& in, std::uint32_t cells, F&& f) noexcept {
  bool blocked = false;
  std::uint32_t run = 0;
  for (std::uint32_t i = 0; i < cells; ++i) {
    const bool b = in.blocked[i] != 0U;
    if (b != blocked) {
      f(run);
      run = 0;
      blocked = b;
    }
    ++run;
  }
  if (run > 0U) f(run);
}

bool encodable(const NodeMapInput& in, std::uint64_t& cells) noexcept {
  if (in.dim != 2 && in.dim != 3) return false;
  const Dims& d = in.dims;
  if (d.width < 1 || d.height < 1 || d.depth < 1 || (in.dim == 2 && d.depth != 1)) return false;
  if (static_cast<std::uint32_t>(d.width) > kNodeMapMaxSide ||
      static_cast<std::uint32_t>(d.height) > kNodeMapMaxSide ||
      static_cast<std::uint32_t>(d.depth) > kNodeMapMaxSide) {
    return false;
  }
  cells = std::uint64_t{static_cast<std::uint32_t>(d.width)} *
          static_cast<std::uint32_t>(d.height) * static_cast<std::uint32_t>(d.depth);
  if (cells > kNodeMapMaxCells || in.blocked == nullptr) return false;
  return (in.current != nullptr) == in.params.per_cell_current;
}

std::uint32_t cost_section_bytes(const NodeMapInput& in) noexcept {
  return kCostSectionBytes +
         (in.params.distance != DistanceMetric::kCentre ? kDistanceRecordBytes : 0U) +
         (in.has_geo ? kGeoRecordBytes : 0U);
}

}  // namespace node_map_detail

std::uint32_t node_map_crc32(const std::uint8_t* data, std::size_t size) noexcept {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = 0; i < size; ++i) {
    c = node_map_detail::kCrcTable.v[(c ^ data[i]) & 0xFFU] ^ (c >> 8U);
  }
  return c ^ 0xFFFFFFFFU;
}

bool parse_node_map(const std::uint8_t* data, std::size_t size, NodeMap& out,
                    NodeMapError& err) noexcept {
  namespace nm = node_map_detail;
  out = NodeMap{};
  if (data == nullptr || size < 4U) return nm::fail(err, "header.magic", "file too short", 0);
  if (std::memcmp(data, nm::kMagic, 4) != 0) {
    return nm::fail(err, "header.magic", "not a node map (no AVNM)", 0);
  }
  if (size < kNodeMapHeaderBytes + nm::kCrcBytes) {
    return nm::fail(err, "header", "truncated: shorter than the header and CRC", size);
  }
  const std::uint16_t version = nm::get_u16(data + 4);
  if (version != kNodeMapVersion) {
    return nm::fail(err, "header.version", "unknown version (this reader knows 1)", 4);
  }
  if (nm::get_u16(data + 6) != kNodeMapHeaderBytes) {
    return nm::fail(err, "header.header_bytes", "not 52", 6);
  }
  const std::uint32_t total = nm::get_u32(data + 8);
  if (total > size)
    return nm::fail(err, "header.total_bytes", "truncated: larger than the data", 8);
  if (total < size) return nm::fail(err, "header.total_bytes", "smaller than the data", 8);
  const std::uint32_t body = total - nm::kCrcBytes;
  if (nm::get_u32(data + body) != node_map_crc32(data, body)) {
    return nm::fail(err, "crc32", "mismatch (corrupt or truncated)", body);
  }
  const std::uint8_t dim = data[12];
  const std::uint8_t flags = data[13];
  if (dim != 2U && dim != 3U) return nm::fail(err, "header.dim", "not 2 or 3", 12);
  if ((flags & ~nm::kKnownFlags) != 0U) return nm::fail(err, "header.flags", "unknown flag", 13);
  if (nm::get_u16(data + 14) != 0U) return nm::fail(err, "header.reserved", "not 0", 14);
  out.dim = dim;
  out.corner_cutting = (flags & nm::kFlagCornerCutting) != 0U;
  out.params.per_cell_current = (flags & nm::kFlagPerCellCurrent) != 0U;
  const std::uint32_t side[3] = {nm::get_u32(data + 16), nm::get_u32(data + 20),
                                 nm::get_u32(data + 24)};
  static constexpr const char* kSide[3] = {"header.width", "header.height", "header.depth"};
  for (unsigned k = 0; k < 3U; ++k) {
    if (side[k] < 1U || side[k] > kNodeMapMaxSide) {
      return nm::fail(err, kSide[k], "not in 1..65535", 16U + 4U * k);
    }
  }
  if (dim == 2U && side[2] != 1U) return nm::fail(err, "header.depth", "not 1 in a 2D map", 24);
  if (std::uint64_t{side[0]} * side[1] * side[2] > kNodeMapMaxCells) {
    return nm::fail(err, "header.width", "grid larger than 2^26 cells", 16);
  }
  out.dims = Dims{static_cast<std::int32_t>(side[0]), static_cast<std::int32_t>(side[1]),
                  static_cast<std::int32_t>(side[2])};
  Cell* const ends[2] = {&out.start, &out.goal};
  static constexpr const char* kEnd[2] = {"header.start", "header.goal"};
  for (unsigned e = 0; e < 2U; ++e) {
    const std::size_t at = 28U + 12U * e;
    *ends[e] = Cell{nm::get_i32(data + at), nm::get_i32(data + at + 4), nm::get_i32(data + at + 8)};
    const Cell& c = *ends[e];
    if (c.x < 0 || c.y < 0 || c.z < 0 || c.x >= out.dims.width || c.y >= out.dims.height ||
        c.z >= out.dims.depth) {
      return nm::fail(err, kEnd[e], "outside the grid", at);
    }
  }

  bool have_cost = false;
  bool have_obstacles = false;
  bool have_current = false;
  std::uint32_t pos = kNodeMapHeaderBytes;
  while (pos < body) {
    if (body - pos < nm::kSectionHeaderBytes) {
      return nm::fail(err, "section", "section header cut off", pos);
    }
    const std::uint32_t id = nm::get_u32(data + pos);
    const std::uint32_t len = nm::get_u32(data + pos + 4U);
    const std::uint32_t begin = pos + nm::kSectionHeaderBytes;
    if (len > body - begin) return nm::fail(err, "section.length", "runs past the CRC", pos + 4U);
    const std::uint32_t end = begin + len;
    bool* seen = nullptr;
    if (id == nm::kCost) {
      seen = &have_cost;
    } else if (id == nm::kObstacles) {
      seen = &have_obstacles;
    } else if (id == nm::kCurrent) {
      seen = &have_current;
    } else {
      return nm::fail(err, "section.id", "unknown section (not COST, OBST or CURR)", pos);
    }
    if (*seen) return nm::fail(err, "section.id", "section given twice", pos);
    *seen = true;
    bool ok = true;
    if (id == nm::kCost) {
      ok = nm::parse_cost(data, begin, end, out, err);
    } else if (id == nm::kObstacles) {
      ok = nm::parse_obstacles(data, begin, end, out, err);
    } else {
      if (!out.params.per_cell_current) {
        return nm::fail(err, "current", "CURR section without the per-cell current flag", pos);
      }
      ok = nm::parse_current(data, begin, end, out, err);
    }
    if (!ok) return false;
    pos = end;
  }
  if (!have_cost) return nm::fail(err, "cost", "COST section missing", body);
  if (!have_obstacles) return nm::fail(err, "obstacles", "OBST section missing", body);
  if (out.params.per_cell_current && !have_current) {
    return nm::fail(err, "current", "per-cell current flag set but CURR section missing", body);
  }
  const char* bad = invalid_cost_field(out.params);
  if (bad != nullptr) {
    return nm::fail(err, nm::cost_field_name(bad), "out of range (docs/scenarios.md)",
                    kNodeMapHeaderBytes);
  }
  return true;
}

bool NodeMapRuns::next_blocked_span(std::uint32_t& first, std::uint32_t& count) noexcept {
  const NodeMap& m = *map_;
  const std::uint32_t cells = m.cells();
  if (m.obstacles == nullptr) return false;
  if (m.obstacle_encoding == NodeMapObstacles::kRuns) {
    while (pos_ < m.obstacle_bytes) {
      std::uint32_t run = 0;
      if (!node_map_detail::get_varint(m.obstacles, m.obstacle_bytes, pos_, run)) return false;
      const bool blocked = blocked_run_;
      blocked_run_ = !blocked_run_;
      if (!blocked) {
        cell_ += run;
        continue;
      }
      if (run == 0U) continue;
      first = cell_;
      count = run;
      return true;
    }
    return false;
  }
  std::uint32_t i = cell_;
  auto bit = [&m](std::uint32_t c) { return ((m.obstacles[c >> 3U] >> (c & 7U)) & 1U) != 0U; };
  while (i < cells && !bit(i)) {
    if ((i & 7U) == 0U && m.obstacles[i >> 3U] == 0U) {
      i += 8U;
    } else {
      ++i;
    }
  }
  if (i >= cells) {
    cell_ = cells;
    return false;
  }
  std::uint32_t j = i;
  while (j < cells && bit(j)) ++j;
  first = i;
  count = j - i;
  return true;
}

bool NodeMapRuns::next(Cell& lo, Cell& hi) noexcept {
  const NodeMap& m = *map_;
  if (left_ == 0U) {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
    if (!next_blocked_span(first, count)) return false;
    cell_ = first;
    left_ = count;
  }
  const auto w = static_cast<std::uint32_t>(m.dims.width);
  const auto h = static_cast<std::uint32_t>(m.dims.height);
  const std::uint32_t x = cell_ % w;
  const std::uint32_t row = cell_ / w;
  const std::uint32_t n = left_ < w - x ? left_ : w - x;
  lo = Cell{static_cast<std::int32_t>(x), static_cast<std::int32_t>(row % h),
            static_cast<std::int32_t>(row / h)};
  hi = Cell{static_cast<std::int32_t>(x + n - 1U), lo.y, lo.z};
  cell_ += n;
  left_ -= n;
  return true;
}

Vec3 node_map_current(const NodeMap& map, std::uint32_t i) noexcept {
  if (map.current == nullptr) return map.params.uniform_current;
  const std::uint8_t* p = map.current + std::size_t{i} * 6U;
  constexpr double kScale = 0.001;  // CurrentField<>::kScale: mm/s
  return Vec3(node_map_detail::get_i16(p) * kScale, node_map_detail::get_i16(p + 2) * kScale,
              node_map_detail::get_i16(p + 4) * kScale);
}

std::size_t node_map_bytes(const NodeMapInput& in) noexcept {
  namespace nm = node_map_detail;
  std::uint64_t cells = 0;
  if (!nm::encodable(in, cells)) return 0;
  const auto n = static_cast<std::uint32_t>(cells);
  std::uint64_t runs = 0;
  nm::for_each_run(in, n, [&runs](std::uint32_t r) { runs += nm::varint_bytes(r); });
  const std::uint64_t bitmap = (cells + 7U) / 8U;
  const std::uint64_t obst = 1U + (runs < bitmap ? runs : bitmap);
  const std::uint64_t cur = in.current != nullptr ? nm::kSectionHeaderBytes + cells * 6U : 0U;
  const std::uint64_t total = kNodeMapHeaderBytes + nm::kSectionHeaderBytes +
                              nm::cost_section_bytes(in) + nm::kSectionHeaderBytes + obst + cur +
                              nm::kCrcBytes;
  return total > 0xFFFFFFFFULL ? 0U : static_cast<std::size_t>(total);
}

std::size_t write_node_map(const NodeMapInput& in, std::uint8_t* out,
                           std::size_t capacity) noexcept {
  namespace nm = node_map_detail;
  const std::size_t total = node_map_bytes(in);
  if (total == 0U || out == nullptr || total > capacity) return 0;
  const std::uint32_t cells = NodeMap{in.dim, in.dims}.cells();
  std::uint8_t* p = out;
  for (const std::uint8_t b : nm::kMagic) *p++ = b;
  nm::put_u16(p, kNodeMapVersion);
  nm::put_u16(p, kNodeMapHeaderBytes);
  nm::put_u32(p, static_cast<std::uint32_t>(total));
  *p++ = static_cast<std::uint8_t>(in.dim);
  *p++ = static_cast<std::uint8_t>((in.corner_cutting ? nm::kFlagCornerCutting : 0U) |
                                   (in.current != nullptr ? nm::kFlagPerCellCurrent : 0U));
  nm::put_u16(p, 0);
  nm::put_i32(p, in.dims.width);
  nm::put_i32(p, in.dims.height);
  nm::put_i32(p, in.dims.depth);
  for (const Cell* c : {&in.start, &in.goal}) {
    nm::put_i32(p, c->x);
    nm::put_i32(p, c->y);
    nm::put_i32(p, c->z);
  }
  // COST
  const CostParams& q = in.params;
  nm::put_u32(p, nm::kCost);
  nm::put_u32(p, nm::cost_section_bytes(in));
  auto f64 = [&p](std::uint8_t tag, double v) {
    *p++ = tag;
    *p++ = 8;
    nm::put_f64(p, v);
  };
  f64(nm::kTagC, q.c);
  f64(nm::kTagRMin, q.r_min);
  f64(nm::kTagRMax, q.r_max);
  f64(nm::kTagK, q.k);
  *p++ = nm::kTagTurnMode;
  *p++ = 1;
  *p++ = static_cast<std::uint8_t>(q.turn_mode);
  f64(nm::kTagA, q.a);
  *p++ = nm::kTagModel;
  *p++ = 1;
  *p++ = static_cast<std::uint8_t>(q.model);
  *p++ = nm::kTagWeights;
  *p++ = 56;
  for (const double w : q.weights) nm::put_f64(p, w);
  f64(nm::kTagSpeed, q.speed);
  *p++ = nm::kTagUniformCurrent;
  *p++ = 24;
  for (int k = 0; k < 3; ++k) nm::put_f64(p, q.uniform_current[k]);
  if (q.distance != DistanceMetric::kCentre) {
    *p++ = nm::kTagDistance;
    *p++ = 1;
    *p++ = static_cast<std::uint8_t>(q.distance);
  }
  if (in.has_geo) {
    *p++ = nm::kTagGeo;
    *p++ = 24;
    nm::put_f64(p, in.cell_size);
    nm::put_f64(p, in.depth_step);
    nm::put_f64(p, in.z0_depth);
  }
  // OBST: the smaller of run lengths and bitmap
  std::uint64_t run_bytes = 0;
  nm::for_each_run(in, cells, [&run_bytes](std::uint32_t r) { run_bytes += nm::varint_bytes(r); });
  const std::uint32_t bitmap_bytes = (cells + 7U) / 8U;
  nm::put_u32(p, nm::kObstacles);
  if (run_bytes < bitmap_bytes) {
    nm::put_u32(p, static_cast<std::uint32_t>(1U + run_bytes));
    *p++ = static_cast<std::uint8_t>(NodeMapObstacles::kRuns);
    nm::for_each_run(in, cells, [&p](std::uint32_t r) { nm::put_varint(p, r); });
  } else {
    nm::put_u32(p, 1U + bitmap_bytes);
    *p++ = static_cast<std::uint8_t>(NodeMapObstacles::kBitmap);
    std::memset(p, 0, bitmap_bytes);
    for (std::uint32_t i = 0; i < cells; ++i) {
      if (in.blocked[i] != 0U)
        p[i >> 3U] = static_cast<std::uint8_t>(p[i >> 3U] | (1U << (i & 7U)));
    }
    p += bitmap_bytes;
  }
  // CURR
  if (in.current != nullptr) {
    nm::put_u32(p, nm::kCurrent);
    nm::put_u32(p, cells * 6U);
    for (std::uint32_t i = 0; i < cells * 3U; ++i) {
      std::uint16_t u = 0;
      std::memcpy(&u, &in.current[i], sizeof u);
      nm::put_u16(p, u);
    }
  }
  const auto body = static_cast<std::size_t>(p - out);
  nm::put_u32(p, node_map_crc32(out, body));
  return static_cast<std::size_t>(p - out);
}

}  // namespace auvplan::node
