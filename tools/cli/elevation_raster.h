// An elevation grid read for `auvplan bathy import`: a CF/GEBCO-style
// NetCDF variable over longitude and latitude (libnetcdf), or band 1 of a
// GeoTIFF (GDAL), geographic or projected. Heights in metres, positive up
// (seabed below 0); nodata as NaN. Readers throw ImportError
// (import_common.h) naming the file, the variable or field, and the reason.
// Host-only; they run in the importer's sandboxed child process.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace auvplan::cli {

struct ElevationRaster {
  std::string format;          ///< "NetCDF" or "GeoTIFF"
  std::string name;            ///< the variable (NetCDF) or "band 1" (GeoTIFF)
  std::string x_name, y_name;  ///< the coordinate variables / axes, for messages
  /// Sample coordinates, strictly monotonic, at least 2 each: longitude and
  /// latitude in degrees, or the projected CRS's x and y.
  std::vector<double> xs, ys;
  /// Elevation of sample (i, j) at z[i + xs.size() * j]; NaN = nodata.
  std::vector<double> z;
  std::size_t nodata = 0;  ///< NaN samples in the whole file
  bool geographic = true;
  /// Projected rasters: WGS84 (lat, lon) to the raster's (x, y). Must be
  /// cheap (called 4 times a grid column).
  std::function<bool(double lat, double lon, double& x, double& y)> project;
};

/// The elevation variable `var` (a name or standard_name; "" picks by the
/// usual names: elevation, z, Band1, height, topo, bathymetry, or a
/// standard_name for height or sea-floor depth) of the NetCDF file `path`.
/// A positive="down" or sea_floor_depth variable is negated. O(file values).
ElevationRaster read_netcdf_elevation(const std::string& path, const std::string& var);

/// Band 1 of the GeoTIFF `path` (GDAL, GTiff driver only); a north-up
/// geotransform and a CRS are required. GDAL is in the loadable module
/// auvplan_gdal (built when CMake found GDAL), dlopened here on first use:
/// $AUVPLAN_GDAL_MODULE, else <prefix>/<libdir>/auvplan/auvplan_gdal.so of
/// the installed binary, else the build tree's. Throws ImportError without
/// it ("built without GDAL"). O(pixels).
ElevationRaster read_geotiff_elevation(const std::string& path);

/// The module's entry point: extern "C" bool NAME(const std::string* path,
/// ElevationRaster* out, std::string* error).
constexpr const char* kGeotiffEntry = "auvplan_read_geotiff";

}  // namespace auvplan::cli
