// `auvplan export --node-map`: a scenario encoded for auvplan-node.
#include "node_map_export.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "auvplan/core/current_field.h"
#include "auvplan/node/node_map.h"
#include "output_file.h"

namespace auvplan::cli {
namespace node_map_export_detail {

// As CurrentField<>::set: a component beyond +-kMaxComponent or a value that
// is not finite is refused (the cell keeps 0); else each is rounded to mm/s.
bool quantise_current(const Vec3& w, int dim, std::int16_t out[3]) {
  constexpr double kMax = CurrentField<3>::kMaxComponent;
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(w[k]) || std::fabs(w[k]) > kMax) return false;
  }
  for (int k = 0; k < 3; ++k) {
    const double v = k == 2 && dim == 2 ? 0.0 : w[k];
    out[k] = static_cast<std::int16_t>(std::lround(v / CurrentField<3>::kScale));
  }
  return true;
}

}  // namespace node_map_export_detail

std::vector<std::uint8_t> node_map_bytes(const Scenario& s) {
  const Dims& d = s.dims;
  const std::uint64_t cells = std::uint64_t{static_cast<std::uint32_t>(d.width)} *
                              static_cast<std::uint32_t>(d.height) *
                              static_cast<std::uint32_t>(d.depth);
  if (cells == 0 || cells > node::kNodeMapMaxCells) {
    throw ScenarioError(s.file, "dims", "more cells than a node map holds (2^26)");
  }
  std::vector<std::uint8_t> blocked(cells, 0);
  if (node_applies_obstacles(s)) {
    for (const Box& b : s.obstacles) {
      const Cell lo{std::max(b.lo.x, 0), std::max(b.lo.y, 0), std::max(b.lo.z, 0)};
      const Cell hi{std::min(b.hi.x, d.width - 1), std::min(b.hi.y, d.height - 1),
                    std::min(b.hi.z, d.depth - 1)};
      for (std::int32_t z = lo.z; z <= hi.z; ++z) {
        for (std::int32_t y = lo.y; y <= hi.y; ++y) {
          for (std::int32_t x = lo.x; x <= hi.x; ++x) {
            blocked[static_cast<std::size_t>(x) +
                    static_cast<std::size_t>(d.width) *
                        (static_cast<std::size_t>(y) +
                         static_cast<std::size_t>(d.height) * static_cast<std::size_t>(z))] = 1;
          }
        }
      }
    }
  }
  std::vector<std::int16_t> current;
  if (s.current.per_cell()) {
    current.assign(cells * 3U, 0);
    std::size_t i = 0;
    for (std::int32_t z = 0; z < d.depth; ++z) {
      for (std::int32_t y = 0; y < d.height; ++y) {
        for (std::int32_t x = 0; x < d.width; ++x, ++i) {
          std::int16_t q[3];
          if (node_map_export_detail::quantise_current(s.current.at(Cell{x, y, z}), s.dim, q)) {
            std::memcpy(&current[3 * i], q, sizeof q);
          }
        }
      }
    }
  }
  node::NodeMapInput in;
  in.dim = s.dim;
  in.dims = d;
  in.corner_cutting = s.corner_cutting;
  in.start = s.start;
  in.goal = s.goal;
  in.params = s.params;
  in.params.per_cell_current = s.current.per_cell();
  in.blocked = blocked.data();
  in.current = current.empty() ? nullptr : current.data();
  in.has_geo = s.has_geo;
  in.cell_size = s.geo.cell_size;
  in.depth_step = s.geo.depth_step;
  in.z0_depth = s.geo.z0_depth;
  std::vector<std::uint8_t> out(node::node_map_bytes(in));
  if (out.empty() || node::write_node_map(in, out.data(), out.size()) != out.size()) {
    throw ScenarioError(s.file, "dims", "not encodable as a node map");
  }
  return out;
}

void write_node_map_file(const Scenario& s, const std::string& path) {
  const std::vector<std::uint8_t> bytes = node_map_bytes(s);
  errno = 0;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) throw ScenarioError(path, "--node-map", write_error(path, errno));
}

}  // namespace auvplan::cli
