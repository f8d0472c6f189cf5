// Fuzz target: the node map reader (node_map.h). Each input is parsed twice:
// as it is (mostly CRC and header errors), and resealed (total_bytes and the
// CRC recomputed) so that the section and field checks see the mutations.
// Invariants: parse_node_map never reads outside the span (ASan) and either
// fails with a field and a reason, or gives a map whose blocked runs lie in
// the grid, do not overlap, count blocked_cells, and whose current is
// finite; a small accepted map re-encodes to one that parses to the same.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <auvplan/node/node_map.h>

#include "fuzz_input.h"

namespace {

using namespace auvplan::node;  // NOLINT(google-build-using-namespace)

void check_map(const NodeMap& m) {
  const std::uint32_t cells = m.cells();
  AUVPLAN_FUZZ_CHECK(cells >= 1U && cells <= kNodeMapMaxCells);
  const bool small = cells <= (1U << 16U);
  std::vector<std::uint8_t> blocked(small ? cells : 0U, 0);
  NodeMapRuns runs(m);
  auvplan::Cell lo;
  auvplan::Cell hi;
  std::uint64_t seen = 0;
  std::uint64_t prev_end = 0;
  while (runs.next(lo, hi)) {
    AUVPLAN_FUZZ_CHECK(lo.x >= 0 && lo.x <= hi.x && hi.x < m.dims.width && lo.y == hi.y &&
                       lo.z == hi.z);
    AUVPLAN_FUZZ_CHECK(lo.y >= 0 && lo.y < m.dims.height && lo.z >= 0 && lo.z < m.dims.depth);
    const std::uint64_t first =
        static_cast<std::uint64_t>(lo.x) +
        static_cast<std::uint64_t>(m.dims.width) *
            (static_cast<std::uint64_t>(lo.y) +
             static_cast<std::uint64_t>(m.dims.height) * static_cast<std::uint64_t>(lo.z));
    AUVPLAN_FUZZ_CHECK(first >= prev_end);  // storage order, no overlap
    prev_end = first + static_cast<std::uint64_t>(hi.x - lo.x + 1);
    seen += static_cast<std::uint64_t>(hi.x - lo.x + 1);
    if (small) {
      for (std::uint64_t i = first; i < prev_end; ++i) blocked[i] = 1;
    }
  }
  AUVPLAN_FUZZ_CHECK(seen == m.blocked_cells);
  if (m.current != nullptr && small) {
    for (std::uint32_t i = 0; i < cells; ++i) {
      const auvplan::Vec3 w = node_map_current(m, i);
      AUVPLAN_FUZZ_CHECK(std::fabs(w.x()) <= 32.767 && std::fabs(w.y()) <= 32.767 &&
                         std::fabs(w.z()) <= 32.767);
    }
  }
  if (!small) return;
  std::vector<std::int16_t> current;
  if (m.current != nullptr) {
    current.resize(std::size_t{cells} * 3U);
    for (std::size_t i = 0; i < current.size(); ++i) {
      current[i] = static_cast<std::int16_t>(m.current[2 * i] | (m.current[2 * i + 1] << 8U));
    }
  }
  NodeMapInput in;
  in.dim = m.dim;
  in.dims = m.dims;
  in.corner_cutting = m.corner_cutting;
  in.start = m.start;
  in.goal = m.goal;
  in.params = m.params;
  in.blocked = blocked.data();
  in.current = current.empty() ? nullptr : current.data();
  std::vector<std::uint8_t> again(node_map_bytes(in));
  AUVPLAN_FUZZ_CHECK(!again.empty() &&
                     write_node_map(in, again.data(), again.size()) == again.size());
  NodeMap m2;
  NodeMapError err2;
  AUVPLAN_FUZZ_CHECK(parse_node_map(again.data(), again.size(), m2, err2));
  AUVPLAN_FUZZ_CHECK(m2.blocked_cells == m.blocked_cells && m2.start == m.start &&
                     m2.goal == m.goal);
}

void parse_one(const std::uint8_t* data, std::size_t size) {
  NodeMap m;
  NodeMapError err;
  if (parse_node_map(data, size, m, err)) {
    check_map(m);
  } else {
    AUVPLAN_FUZZ_CHECK(err.field != nullptr && err.reason != nullptr && err.reason[0] != '\0');
    AUVPLAN_FUZZ_CHECK(err.offset <= size);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  parse_one(data, size);
  if (size >= kNodeMapHeaderBytes + 4U && size < (1U << 24U)) {
    std::vector<std::uint8_t> c(data, data + size);  // exactly size bytes: ASan sees overreads
    const auto total = static_cast<std::uint32_t>(size);
    for (std::size_t k = 0; k < 4U; ++k) c[8U + k] = static_cast<std::uint8_t>(total >> (8U * k));
    const std::uint32_t crc = node_map_crc32(c.data(), size - 4U);
    for (std::size_t k = 0; k < 4U; ++k) {
      c[size - 4U + k] = static_cast<std::uint8_t>(crc >> (8U * k));
    }
    parse_one(c.data(), c.size());
  }
  return 0;
}
