// GeoTIFF elevation through GDAL's C API: the loadable module auvplan_gdal
// (built only when CMake found GDAL). `auvplan` dlopens it in the importer's
// sandboxed child only (elevation_raster.cpp), so that the ~70 shared
// libraries GDAL pulls in are not loaded by every other auvplan command.
#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <memory>
#include <new>
#include <string>

#include "elevation_raster.h"

namespace auvplan::cli {
namespace elevation_gdal {
namespace {

// GDAL's last error text, for the messages.
std::string gdal_reason() {
  const char* m = CPLGetLastErrorMsg();
  return m != nullptr && *m != '\0' ? std::string(m) : std::string("unknown GDAL error");
}

// Thrown inside this module only (the entry point catches it).
struct GeotiffError {
  std::string what;
};

[[noreturn]] void fail(const std::string& path, const std::string& field, const std::string& why) {
  throw GeotiffError{path + ": " + field + ": " + why};
}

struct DatasetCloser {
  void operator()(void* d) const { GDALClose(d); }
};
struct SrsReleaser {
  void operator()(void* s) const { OSRDestroySpatialReference(s); }
};
struct TransformDestroyer {
  void operator()(void* t) const { OCTDestroyCoordinateTransformation(t); }
};

ElevationRaster read(const std::string& path) {
  GDALAllRegister();
  CPLSetErrorHandler(CPLQuietErrorHandler);
  // Only the GeoTIFF driver parses the file: no other format's code sees it.
  const char* const drivers[] = {"GTiff", nullptr};
  std::unique_ptr<void, DatasetCloser> ds(
      GDALOpenEx(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, drivers, nullptr, nullptr));
  if (!ds) fail(path, "(file)", "cannot open as GeoTIFF (" + gdal_reason() + ")");
  const int nx = GDALGetRasterXSize(ds.get());
  const int ny = GDALGetRasterYSize(ds.get());
  if (GDALGetRasterCount(ds.get()) < 1) fail(path, "band 1", "the file has no raster band");
  if (nx < 2 || ny < 2)
    fail(path, "size",
         std::to_string(nx) + " x " + std::to_string(ny) + " pixels: need at least 2 x 2");
  double gt[6] = {0, 1, 0, 0, 0, 1};
  if (GDALGetGeoTransform(ds.get(), gt) != CE_None)
    fail(path, "geotransform", "missing (the raster is not georeferenced)");
  if (gt[2] != 0.0 || gt[4] != 0.0) fail(path, "geotransform", "rotated rasters are not supported");
  if (!(gt[1] != 0.0) || !(gt[5] != 0.0) || !std::isfinite(gt[0] + gt[1] + gt[3] + gt[5]))
    fail(path, "geotransform", "zero or non-finite pixel size");
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  const char* unit = GDALGetRasterUnitType(band);
  const std::string u = unit != nullptr ? unit : "";
  if (!(u.empty() || u == "m" || u == "metre" || u == "meter" || u == "metres" || u == "meters"))
    fail(path, "band 1 unit", "'" + u + "' is not metres (m)");

  ElevationRaster r;
  r.format = "GeoTIFF";
  r.name = "band 1";
  r.x_name = "x (geotransform)";
  r.y_name = "y (geotransform)";
  const OGRSpatialReferenceH file_srs = GDALGetSpatialRef(ds.get());
  if (file_srs == nullptr) fail(path, "CRS", "missing (need a geographic or projected CRS)");
  if (OSRIsGeographic(file_srs) != 0) {
    r.geographic = true;
    r.x_name = "longitude (geotransform)";
    r.y_name = "latitude (geotransform)";
  } else if (OSRIsProjected(file_srs) != 0) {
    r.geographic = false;
    std::unique_ptr<void, SrsReleaser> wgs84(OSRNewSpatialReference(nullptr));
    std::unique_ptr<void, SrsReleaser> target(OSRClone(file_srs));
    if (OSRSetWellKnownGeogCS(wgs84.get(), "WGS84") != OGRERR_NONE)
      fail(path, "CRS", "cannot set up WGS84 (" + gdal_reason() + ")");
    // (lat, lon) in and (x, y) out, whatever the CRS's axis order.
    OSRSetAxisMappingStrategy(wgs84.get(), OAMS_TRADITIONAL_GIS_ORDER);
    OSRSetAxisMappingStrategy(target.get(), OAMS_TRADITIONAL_GIS_ORDER);
    std::shared_ptr<void> ct(OCTNewCoordinateTransformation(wgs84.get(), target.get()),
                             TransformDestroyer{});
    if (!ct) fail(path, "CRS", "no transformation from WGS84 (" + gdal_reason() + ")");
    r.project = [ct](double lat, double lon, double& x, double& y) {
      x = lon;  // traditional GIS order: x = longitude
      y = lat;
      return OCTTransform(ct.get(), 1, &x, &y, nullptr) != 0 && std::isfinite(x) &&
             std::isfinite(y);
    };
  } else {
    fail(path, "CRS", "neither geographic nor projected (e.g. a local or vertical CRS)");
  }
  r.xs.resize(static_cast<std::size_t>(nx));
  r.ys.resize(static_cast<std::size_t>(ny));
  for (int i = 0; i < nx; ++i) r.xs[static_cast<std::size_t>(i)] = gt[0] + (i + 0.5) * gt[1];
  for (int j = 0; j < ny; ++j) r.ys[static_cast<std::size_t>(j)] = gt[3] + (j + 0.5) * gt[5];
  r.z.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  if (GDALRasterIO(band, GF_Read, 0, 0, nx, ny, r.z.data(), nx, ny, GDT_Float64, 0, 0) != CE_None)
    fail(path, "band 1", "cannot read the pixels (" + gdal_reason() + ")");
  int has_nodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &has_nodata);
  const double scale = GDALGetRasterScale(band, nullptr);
  const double offset = GDALGetRasterOffset(band, nullptr);
  for (double& z : r.z) {
    const bool bad = !std::isfinite(z) || (has_nodata != 0 && z == nodata);
    if (bad) {
      ++r.nodata;
      z = std::nan("");
    } else {
      z = z * scale + offset;
    }
  }
  return r;
}

}  // namespace
}  // namespace elevation_gdal
}  // namespace auvplan::cli

/// The module's entry point (kGeotiffEntry in elevation_raster.h): fills
/// `out`, or returns false with the message in `error`.
extern "C" bool auvplan_read_geotiff(const std::string* path, auvplan::cli::ElevationRaster* out,
                                     std::string* error) {
  try {
    *out = auvplan::cli::elevation_gdal::read(*path);
    return true;
  } catch (const auvplan::cli::elevation_gdal::GeotiffError& e) {
    *error = e.what;
  } catch (const std::bad_alloc&) {
    *error = *path + ": GeoTIFF: out of memory (std::bad_alloc)";
  }
  return false;
}
