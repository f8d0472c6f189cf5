// The node map: a compact, versioned binary form of everything auvplan-node
// takes from a scenario (grid size, static obstacles, cost parameters,
// per-cell current, start and goal), written by `auvplan export --node-map`
// and read here without the host tools' dependencies. Field table:
// docs/node.md, "Node maps".
//
// Portable like core: no heap, no exceptions, no I/O. parse_node_map()
// checks a byte span completely and fills a NodeMap that points into it
// (so on an M7 the map can stay in flash); apply_node_map() then gives the
// obstacles and the current to a planner. Little-endian throughout; a
// CRC-32 (IEEE 802.3, as zlib's crc32) over all bytes before it ends the map.
#pragma once

#include <cstddef>
#include <cstdint>

#include <auvplan/core/cost_model.h>
#include <auvplan/core/geometry.h>
#include <auvplan/core/status.h>

namespace auvplan::node {

constexpr std::uint16_t kNodeMapVersion = 1;
constexpr std::uint32_t kNodeMapHeaderBytes = 52;
/// Largest grid a node map may describe (cells), and per side.
constexpr std::uint32_t kNodeMapMaxCells = 1U << 26U;
constexpr std::uint32_t kNodeMapMaxSide = 65535;

/// Obstacle encodings (the first byte of the OBST section).
enum class NodeMapObstacles : std::uint8_t { kBitmap = 0, kRuns = 1 };

/// What is wrong with a map: the field (as named in docs/node.md, e.g.
/// "header.version", "cost.r_max", "obstacles.runs") and the reason, both
/// static strings; `offset` is the byte where the problem was found.
struct NodeMapError {
  const char* field = "";
  const char* reason = "";
  std::uint32_t offset = 0;
};

/// A checked node map. The pointers are into the parsed bytes, which must
/// outlive it.
struct NodeMap {
  int dim = 2;
  Dims dims{};
  bool corner_cutting = false;
  Cell start{};
  Cell goal{};
  CostParams params{};  ///< per_cell_current set iff `current` is not null
  NodeMapObstacles obstacle_encoding = NodeMapObstacles::kBitmap;
  const std::uint8_t* obstacles = nullptr;  ///< the encoded cells (after the encoding byte)
  std::uint32_t obstacle_bytes = 0;
  std::uint32_t blocked_cells = 0;
  /// Per cell (x + W (y + H z)) three int16 in mm/s (u, v, w; w = 0 in 2D),
  /// or nullptr for the uniform current of `params`.
  const std::uint8_t* current = nullptr;
  /// The scenario's georeference as the node uses it (VehiclePositionLocal,
  /// GoalLocal): metres per cell, per layer, depth of layer 0. has_geo
  /// false when the map has none.
  bool has_geo = false;
  double cell_size = 0.0;
  double depth_step = 0.0;
  double z0_depth = 0.0;
  [[nodiscard]] std::uint32_t cells() const noexcept {
    return static_cast<std::uint32_t>(dims.width) * static_cast<std::uint32_t>(dims.height) *
           static_cast<std::uint32_t>(dims.depth);
  }
};

/// CRC-32 (reflected, polynomial 0xEDB88320, initial and final XOR ~0).
/// O(size), a 1 KiB table in flash.
[[nodiscard]] std::uint32_t node_map_crc32(const std::uint8_t* data, std::size_t size) noexcept;

/// Checks `data[0, size)` and fills `out`; false with `err` set on the
/// first problem (too short, magic, version, sizes, CRC, a section or a
/// field out of range). Reads every byte at most a constant number of
/// times: O(size) time (<= 2 passes: CRC, then fields), O(1) stack, and it
/// never reads outside the span, whatever the bytes.
[[nodiscard]] bool parse_node_map(const std::uint8_t* data, std::size_t size, NodeMap& out,
                                  NodeMapError& err) noexcept;

/// The blocked cells of a parsed map as runs along x, in storage order
/// (x fastest, then y, then z). next() gives one run [lo, hi] of one row per
/// call; false at the end. O(1) per call for run-length maps; a bitmap
/// costs O(cells / 8) over all calls.
class NodeMapRuns {
 public:
  explicit NodeMapRuns(const NodeMap& map) noexcept : map_(&map) {}
  [[nodiscard]] bool next(Cell& lo, Cell& hi) noexcept;

 private:
  [[nodiscard]] bool next_blocked_span(std::uint32_t& first, std::uint32_t& count) noexcept;
  const NodeMap* map_;
  std::uint32_t pos_ = 0;     ///< byte (runs) or cell (bitmap) reached
  std::uint32_t cell_ = 0;    ///< next cell of the map not yet reported
  std::uint32_t left_ = 0;    ///< cells of the current blocked span still to report
  bool blocked_run_ = false;  ///< runs: the next run is a blocked one
};

/// The current of cell `i` (storage order) of a map with a per-cell field,
/// in m/s. O(1).
[[nodiscard]] Vec3 node_map_current(const NodeMap& map, std::uint32_t i) noexcept;

/// Blocks the map's obstacles (set_box per run) and sets the per-cell
/// current (set_current per cell, in storage order) of an initialised
/// planner made with the map's dims and params. O(cells x 3^dim) at worst.
/// The first status that is not kOk, else kOk.
template <class Planner>
[[nodiscard]] Status apply_node_map(const NodeMap& map, Planner& planner) noexcept {
  Status result = Status::kOk;
  NodeMapRuns runs(map);
  Cell lo{};
  Cell hi{};
  while (runs.next(lo, hi)) {
    const Status st = planner.set_box(lo, hi, true);
    if (st != Status::kOk && result == Status::kOk) result = st;
  }
  if (map.current != nullptr) {
    std::uint32_t i = 0;
    for (std::int32_t z = 0; z < map.dims.depth; ++z) {
      for (std::int32_t y = 0; y < map.dims.height; ++y) {
        for (std::int32_t x = 0; x < map.dims.width; ++x, ++i) {
          const Status st = planner.set_current(Cell{x, y, z}, node_map_current(map, i));
          if (st != Status::kOk && result == Status::kOk) result = st;
        }
      }
    }
  }
  return result;
}

/// What write_node_map() encodes. `blocked`: one byte per cell (non-zero:
/// blocked), storage order; `current`: three int16 (mm/s) per cell or
/// nullptr (then params.per_cell_current must be false).
struct NodeMapInput {
  int dim = 2;
  Dims dims{};
  bool corner_cutting = false;
  Cell start{};
  Cell goal{};
  CostParams params{};
  const std::uint8_t* blocked = nullptr;
  const std::int16_t* current = nullptr;
  bool has_geo = false;  ///< then cell_size, depth_step, z0_depth are written
  double cell_size = 0.0;
  double depth_step = 0.0;
  double z0_depth = 0.0;
};

/// Bytes write_node_map() needs for `in` (the smaller of bitmap and
/// run-length obstacles), or 0 if `in` is not encodable (bad dims, no
/// `blocked`, current and per_cell_current disagree). O(cells).
[[nodiscard]] std::size_t node_map_bytes(const NodeMapInput& in) noexcept;

/// Encodes `in` into out[0, capacity); the bytes written, or 0 when
/// node_map_bytes(in) is 0 or larger than `capacity`. O(cells).
[[nodiscard]] std::size_t write_node_map(const NodeMapInput& in, std::uint8_t* out,
                                         std::size_t capacity) noexcept;

}  // namespace auvplan::node
