// `auvplan bathy import FILE --grid SCENARIO -o BATHY.txt`: a seabed
// elevation grid (CF/GEBCO-style NetCDF, or GeoTIFF through GDAL) sampled
// onto a scenario's grid and written as a bathymetry obstacle file
// (bathy_file.h) for `obstacles: [{bathymetry: BATHY.txt}]`. Sampling and
// policies: docs/geo.md.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bathy_file.h"
#include "commands.h"
#include "elevation_raster.h"
#include "geo.h"
#include "import_common.h"
#include "output.h"
#include "progress.h"
#include "scenario.h"
#include "tool_commands.h"

namespace auvplan::cli {
namespace bathy_import {
namespace {

const char* const kBathyHelp =
    "usage: auvplan bathy import FILE.nc|FILE.tif --grid SCENARIO -o BATHY.txt\n"
    "                            [--origin LAT,LON] [--cell-size M] [--var NAME]\n"
    "                            [--depth M] [--depth-range A:B] [--clearance M]\n"
    "                            [--nodata obstacle|free] [--json]\n"
    "                            [--max-memory MB] [--max-cpu S]\n"
    "\n"
    "Samples a seabed elevation grid (metres, positive up) onto SCENARIO's grid\n"
    "and writes a bathymetry obstacle file for `obstacles: [{bathymetry: F}]`.\n"
    "NetCDF: a CF/GEBCO-style variable over latitude and longitude coordinate\n"
    "variables; GeoTIFF (GDAL): band 1, geographic or projected CRS.\n"
    "\n"
    "Each grid column takes the shallowest valid sample inside its footprint\n"
    "(the cell's square, through the WGS84 tangent plane; the surrounding\n"
    "samples when none lies inside). Land (elevation >= 0) blocks the column;\n"
    "otherwise a cell at depth d is an obstacle when the seabed is shallower\n"
    "than d + clearance. 3D: layer depths from geo: (z0_depth, depth_step),\n"
    "else --depth-range A:B (layer z at A + z (B - A) / (D - 1)). 2D: the\n"
    "vehicle's --depth, default geo: z0_depth.\n"
    "\n"
    "  --var NAME       elevation variable or standard_name (NetCDF; default:\n"
    "                   elevation, z, Band1, height, topo, bathymetry, or a\n"
    "                   height / sea_floor_depth standard_name)\n"
    "  --origin LAT,LON, --cell-size M  the grid's georeference when SCENARIO\n"
    "                   has no geo: (must agree with it otherwise)\n"
    "  --clearance M    metres kept above the seabed (default 0)\n"
    "  --nodata P       columns without any valid sample: obstacle (default)\n"
    "                   or free; nodata samples are left out and counted\n"
    "  -o FILE          output bathymetry file\n"
    "  --json           print a JSON summary on stdout\n"
    "  --max-memory MB  address-space limit of the parsing process (default 1024)\n"
    "  --max-cpu S      CPU-time limit of the parsing process (default 60)\n"
    "\n"
    "The file is parsed (libnetcdf or GDAL) in a child process under these\n"
    "limits, without core dumps: a crash, a time-out or an allocation beyond\n"
    "the limit is invalid input (exit 3). The output is written to a temporary\n"
    "file and renamed over BATHY.txt only on success.\n"
    "\n"
    "exit status: 0 written, 3 invalid input, 1 bad command line\n";

struct Options : ImportArgs {
  std::string var;
  bool have_depth = false;
  double depth = 0.0;
  bool have_range = false;
  double depth_a = 0.0, depth_b = 0.0;
  double clearance = 0.0;
  bool nodata_blocked = true;
  bool geotiff = false;  ///< by the file's signature (sniff())
  std::string write_to;
};

enum class Format { kNetcdf, kGeotiff };

// By the first four bytes (CDF, HDF5; TIFF / BigTIFF), read here in the
// parent: no third-party code sees the file before the sandbox.
Format sniff(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ImportError(path + ": (file): cannot open (" + std::strerror(errno) + ")");
  char m[4] = {0, 0, 0, 0};
  f.read(m, 4);
  if (std::memcmp(m, "CDF", 3) == 0 || std::memcmp(m, "\x89HDF", 4) == 0) return Format::kNetcdf;
  if (std::memcmp(m, "II*\0", 4) == 0 || std::memcmp(m, "MM\0*", 4) == 0 ||
      std::memcmp(m, "II+\0", 4) == 0 || std::memcmp(m, "MM\0+", 4) == 0)
    return Format::kGeotiff;
  throw ImportError(path + ": (file): neither NetCDF (CDF / HDF5 signature) nor GeoTIFF");
}

// Indices [i0, i1] of the monotonic coordinates c within [lo, hi]; when
// none is, the two around t. O(log n).
void sample_range(const std::vector<double>& c, double lo, double hi, double t, std::size_t& i0,
                  std::size_t& i1) {
  const std::size_t n = c.size();
  const bool up = c[n - 1] > c[0];
  std::size_t a = 0;
  std::size_t b = 0;  // one past
  if (up) {
    a = static_cast<std::size_t>(std::lower_bound(c.begin(), c.end(), lo) - c.begin());
    b = static_cast<std::size_t>(std::upper_bound(c.begin(), c.end(), hi) - c.begin());
  } else {
    a = static_cast<std::size_t>(std::lower_bound(c.begin(), c.end(), hi, std::greater<double>()) -
                                 c.begin());
    b = static_cast<std::size_t>(std::upper_bound(c.begin(), c.end(), lo, std::greater<double>()) -
                                 c.begin());
  }
  if (a < b) {
    i0 = a;
    i1 = b - 1;
    return;
  }
  const std::size_t k =
      up ? static_cast<std::size_t>(std::lower_bound(c.begin(), c.end(), t) - c.begin())
         : static_cast<std::size_t>(
               std::lower_bound(c.begin(), c.end(), t, std::greater<double>()) - c.begin());
  i1 = std::min(k, n - 1);
  i0 = k == 0 ? 0 : std::min(k - 1, n - 1);
}

// The data's extent along c, with half a spacing beyond the end samples.
void extent(const std::vector<double>& c, double& lo, double& hi) {
  const std::size_t n = c.size();
  lo = std::min(c[0], c[n - 1]) - 0.5 * std::fabs(c[1] - c[0]);
  hi = std::max(c[0], c[n - 1]) + 0.5 * std::fabs(c[n - 1] - c[n - 2]);
}

nlohmann::ordered_json import(const Options& o) {
  // The georeference: the scenario's geo:, or --origin/--cell-size (which
  // must then agree with it).
  GeoRef geo;
  const Scenario s = import_grid(o, geo);
  const GeoFrame frame(geo);
  const std::int32_t layers = s.dim == 3 ? s.dims.depth : 1;
  std::vector<double> layer_depth(static_cast<std::size_t>(layers), 0.0);
  if (s.dim == 3) {
    if (o.have_depth) throw ImportError("--depth: for a 2D grid; " + o.grid + " is 3D");
    if (s.has_geo && o.have_range)
      throw ImportError(o.grid + ": geo: sets the layer depths; drop --depth-range");
    if (!s.has_geo && !o.have_range)
      throw ImportError(o.grid + ": geo: missing: give --depth-range A:B for the layers");
    for (std::int32_t z = 0; z < layers; ++z) {
      layer_depth[static_cast<std::size_t>(z)] =
          s.has_geo
              ? geo.z0_depth + z * geo.depth_step
              : (layers == 1 ? o.depth_a : o.depth_a + (o.depth_b - o.depth_a) * z / (layers - 1));
    }
  } else {
    if (o.have_range) throw ImportError("--depth-range: for a 3D grid; " + o.grid + " is 2D");
    if (!o.have_depth && !s.has_geo)
      throw ImportError(o.grid + ": geo: missing: give --depth M (the vehicle's depth)");
    layer_depth[0] = o.have_depth ? o.depth : geo.z0_depth;
  }

  const ElevationRaster r =
      o.geotiff ? read_geotiff_elevation(o.in) : read_netcdf_elevation(o.in, o.var);
  const std::string& path = o.in;
  const bool lon360 = r.geographic && std::max(r.xs.front(), r.xs.back()) > 180.0;
  // Grid-plane metres to data coordinates (lon/lat or projected x/y).
  auto to_data = [&](double east, double north, double& dx, double& dy) {
    double lat = 0.0;
    double lon = 0.0;
    frame.to_geodetic(east, north, lat, lon);
    if (r.geographic) {
      if (lon360 && lon < 0.0) lon += 360.0;
      dx = lon;
      dy = lat;
      return;
    }
    if (!r.project(lat, lon, dx, dy)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    ": CRS: cannot transform %.6f, %.6f (WGS84) to the raster's CRS", lat, lon);
      throw ImportError(path + buf);
    }
  };
  const std::int32_t w = s.dims.width;
  const std::int32_t h = s.dims.height;
  const double cs = geo.cell_size;
  // Footprint corners: (w + 1) x (h + 1) points at half-cell offsets.
  const std::size_t cw = static_cast<std::size_t>(w) + 1;
  std::vector<double> corner_x(cw * (static_cast<std::size_t>(h) + 1));
  std::vector<double> corner_y(corner_x.size());
  for (std::int32_t j = 0; j <= h; ++j) {
    for (std::int32_t i = 0; i <= w; ++i) {
      const std::size_t k = static_cast<std::size_t>(i) + cw * static_cast<std::size_t>(j);
      to_data((i - 0.5) * cs, (j - 0.5) * cs, corner_x[k], corner_y[k]);
    }
  }
  double x_lo = 0.0;
  double x_hi = 0.0;
  double y_lo = 0.0;
  double y_hi = 0.0;
  extent(r.xs, x_lo, x_hi);
  extent(r.ys, y_lo, y_hi);
  const std::size_t nx = r.xs.size();

  BathyGrid g;
  g.dims = Dims{w, h, layers};
  g.has_frame = true;
  g.lat0 = geo.lat0;
  g.lon0 = geo.lon0;
  g.cell_size = geo.cell_size;
  const std::size_t columns = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  g.seabed.assign(columns, std::numeric_limits<float>::quiet_NaN());
  g.from.assign(columns, layers);
  std::size_t land = 0;
  std::size_t unknown = 0;
  std::size_t partial = 0;
  std::size_t dropped = 0;
  std::size_t blocked_columns = 0;
  std::size_t blocked_cells = 0;
  double shallowest = std::numeric_limits<double>::infinity();
  double deepest = -std::numeric_limits<double>::infinity();
  Progress progress("bathy import", static_cast<std::uint64_t>(h));
  for (std::int32_t y = 0; y < h; ++y) {
    for (std::int32_t x = 0; x < w; ++x) {
      double cx = 0.0;
      double cy = 0.0;
      to_data(x * cs, y * cs, cx, cy);
      if (cx < x_lo || cx > x_hi || cy < y_lo || cy > y_hi) {
        const bool on_x = cx < x_lo || cx > x_hi;
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      ": %s: grid cell [%d, %d] (%s %.6f) is outside the data's %g to %g",
                      (on_x ? r.x_name : r.y_name).c_str(), x, y,
                      on_x ? (r.geographic ? "longitude" : "x") : (r.geographic ? "latitude" : "y"),
                      on_x ? cx : cy, on_x ? x_lo : y_lo, on_x ? x_hi : y_hi);
        throw ImportError(path + buf);
      }
      double bx0 = std::numeric_limits<double>::infinity();
      double bx1 = -bx0;
      double by0 = bx0;
      double by1 = -bx0;
      for (int c = 0; c < 4; ++c) {
        const std::size_t k = static_cast<std::size_t>(x + (c & 1)) +
                              cw * static_cast<std::size_t>(y + ((c >> 1) & 1));
        bx0 = std::min(bx0, corner_x[k]);
        bx1 = std::max(bx1, corner_x[k]);
        by0 = std::min(by0, corner_y[k]);
        by1 = std::max(by1, corner_y[k]);
      }
      std::size_t i0 = 0;
      std::size_t i1 = 0;
      std::size_t j0 = 0;
      std::size_t j1 = 0;
      sample_range(r.xs, bx0, bx1, cx, i0, i1);
      sample_range(r.ys, by0, by1, cy, j0, j1);
      double top = -std::numeric_limits<double>::infinity();
      std::size_t missing = 0;
      for (std::size_t j = j0; j <= j1; ++j) {
        const double* row = r.z.data() + nx * j;
        for (std::size_t i = i0; i <= i1; ++i) {
          const double e = row[i];
          if (std::isnan(e)) {
            ++missing;
          } else if (e > top) {
            top = e;
          }
        }
      }
      dropped += missing;
      const std::size_t col =
          static_cast<std::size_t>(x) + static_cast<std::size_t>(w) * static_cast<std::size_t>(y);
      std::int32_t from = 0;  // land and (by default) no data: the whole column
      if (std::isinf(top)) {
        ++unknown;
        if (!o.nodata_blocked) from = layers;
      } else {
        if (missing > 0) ++partial;
        const double seabed = -top;
        g.seabed[col] = static_cast<float>(seabed);
        if (top >= 0.0) {
          ++land;
        } else {
          shallowest = std::min(shallowest, seabed);
          deepest = std::max(deepest, seabed);
          while (from < layers &&
                 !(layer_depth[static_cast<std::size_t>(from)] + o.clearance > seabed))
            ++from;
        }
      }
      g.from[col] = from;
      if (from < layers) {
        ++blocked_columns;
        blocked_cells += static_cast<std::size_t>(layers - from);
      }
    }
    progress.advance();
  }
  progress.done();
  char origin[160];
  std::snprintf(origin, sizeof origin,
                "origin %.9f, %.9f (cell [0, 0]), cell size %g m, WGS84 tangent plane", geo.lat0,
                geo.lon0, geo.cell_size);
  char rule[200];
  std::snprintf(rule, sizeof rule,
                "a cell at depth d is an obstacle when the seabed is shallower than d + %g m; "
                "land blocks the column; no data: %s",
                o.clearance, o.nodata_blocked ? "obstacle" : "free");
  const std::vector<std::string> comments = {
      "imported by auvplan bathy import from " + o.in + " (" + r.format + ", " + r.name + ")",
      origin, "seabed: the shallowest sample in the column's footprint (metres, positive down)",
      rule,
      std::to_string(land) + " land columns, " + std::to_string(unknown) + " without data, " +
          std::to_string(dropped) + " nodata samples left out"};
  if (!write_bathy_file(o.write_to, g, comments)) throw ImportError(o.out + ": cannot write");
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["status"] = "ok";
  j["output"] = o.out;
  j["format"] = r.format;
  j["variable"] = r.name;
  j["dims"] = nlohmann::ordered_json::array({w, h, layers});
  j["columns"] = columns;
  j["land"] = land;
  j["unknown"] = unknown;
  j["partial"] = partial;
  j["nodata_dropped"] = dropped;
  j["nodata_in_file"] = r.nodata;
  j["blocked_columns"] = blocked_columns;
  j["blocked_cells"] = blocked_cells;
  j["seabed_min"] = std::isfinite(shallowest) ? nlohmann::ordered_json(shallowest) : nullptr;
  j["seabed_max"] = std::isfinite(deepest) ? nlohmann::ordered_json(deepest) : nullptr;
  return j;
}

}  // namespace
}  // namespace bathy_import

int bathy_command(const std::vector<std::string>& args) {
  using bathy_import::kBathyHelp;
  if (args.empty() || args[0] == "-h" || args[0] == "--help") {
    std::cout << kBathyHelp;
    return args.empty() ? kExitUsage : 0;
  }
  if (args[0] != "import") {
    std::cerr << "auvplan bathy: unknown subcommand '" << args[0] << "'\n" << kBathyHelp;
    return kExitUsage;
  }
  bathy_import::Options o;
  const int code = parse_import_args(
      args, "auvplan bathy import", kBathyHelp,
      {"--var", "--depth", "--depth-range", "--clearance", "--nodata"},
      [&o](const std::string& a, const std::string& v) {
        bool ok = true;
        if (a == "--var") o.var = v;
        if (a == "--depth") ok = o.have_depth = parse_number(v, o.depth) && o.depth >= 0.0;
        if (a == "--depth-range")
          ok = o.have_range = parse_pair(v, ':', o.depth_a, o.depth_b) && o.depth_a >= 0.0 &&
                              o.depth_b >= o.depth_a;
        if (a == "--clearance") ok = parse_number(v, o.clearance) && o.clearance >= 0.0;
        if (a == "--nodata") {
          ok = v == "obstacle" || v == "free";
          o.nodata_blocked = v != "free";
        }
        return ok ? 0 : kExitUsage;
      },
      o);
  if (code >= 0) return code;
  o.write_to = temp_output_path(o.out);
  ImportResult r;
  try {
    o.geotiff = bathy_import::sniff(o.in) == bathy_import::Format::kGeotiff;
    if (o.geotiff && !o.var.empty())
      throw ImportError("--var: " + o.in + " is a GeoTIFF: band 1 is read, --var is for NetCDF");
#ifndef AUVPLAN_GDAL_MODULE_BUILD
    if (o.geotiff) (void)read_geotiff_elevation(o.in);  // says "built without GDAL"
#endif
    r = commit_output(run_import_isolated(o.in, o.geotiff ? "GeoTIFF (GDAL)" : "NetCDF", o.limits,
                                          [&o] { return json_text(bathy_import::import(o)); }),
                      o.write_to, o.out);
  } catch (const ImportError& e) {
    r = ImportResult{3, e.what()};
  }
  return report_import(r, o.as_json, [&o](const nlohmann::ordered_json& j) {
    std::ostringstream line;
    line << "wrote " << o.out << ": " << j["dims"][0] << " x " << j["dims"][1] << " x "
         << j["dims"][2] << " cells, " << j["blocked_cells"] << " blocked (" << j["land"]
         << " land columns, " << j["unknown"] << " without data, " << j["nodata_dropped"]
         << " nodata samples left out)";
    return line.str();
  });
}

}  // namespace auvplan::cli
