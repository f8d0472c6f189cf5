// Bathymetry obstacle files (`obstacles: [{bathymetry: FILE}]` in a
// scenario; written by `auvplan bathy import`). Text, docs/geo.md:
//   auvplan-bathymetry 1
//   dims W H D            (D = 1 for a 2D grid)
//   frame LAT LON CELL    (optional: the georeference it was imported for)
//   SEABED FROM           one line per grid column, x fastest, then y
// SEABED is the seabed depth in metres (positive down; negative on land;
// "nan" where the data had none), FROM the first blocked layer (cells z >=
// FROM of the column are obstacles; D: none). Lines starting with '#' are
// comments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "auvplan/core/geometry.h"

namespace auvplan::cli {

struct BathyGrid {
  Dims dims{};  ///< depth 1 for 2D
  bool has_frame = false;
  double lat0 = 0.0, lon0 = 0.0, cell_size = 0.0;
  std::vector<float> seabed;       ///< per column, index x + W y; NaN = no data
  std::vector<std::int32_t> from;  ///< per column, in [0, D]
};

/// Reads `path`. False with a reason in `error` (no file name: "line N:
/// ...") when it cannot be read or is malformed. O(file size).
bool read_bathy_file(const std::string& path, BathyGrid& out, std::string& error);

/// Writes `g` with `comments` (one per line, '#' added). False on I/O
/// failure. O(columns).
bool write_bathy_file(const std::string& path, const BathyGrid& g,
                      const std::vector<std::string>& comments);

}  // namespace auvplan::cli
