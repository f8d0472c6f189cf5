#include "elevation_raster.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "import_common.h"
#include "netcdf_file.h"

namespace auvplan::cli {
namespace elevation_raster {
namespace {

bool is_metres(const std::string& u) {
  return u.empty() || u == "m" || u == "metre" || u == "metres" || u == "meter" || u == "meters" ||
         u == "m above sea level";
}

#ifdef AUVPLAN_HAVE_NETCDF
// The elevation variable: --var, else the first of the usual names, else a
// variable with a height or sea-floor-depth standard_name.
int pick_variable(const NcFile& nc, const std::string& var) {
  if (!var.empty()) {
    const int id = nc.find(var);
    if (id < 0) nc.fail("--var: no variable named '" + var + "' (nor one with that standard_name)");
    return id;
  }
  for (const char* key :
       {"elevation", "z", "Band1", "height", "topo", "bathymetry", "height_above_mean_sea_level",
        "height_above_reference_ellipsoid", "altitude", "sea_floor_depth_below_sea_surface",
        "sea_floor_depth_below_geoid", "sea_floor_depth"}) {
    const int id = nc.find(key);
    if (id >= 0) return id;
  }
  nc.fail(
      "no elevation variable (looked for elevation, z, Band1, height, topo, bathymetry and the "
      "height / sea_floor_depth standard_names; give --var)");
}
#endif

}  // namespace
}  // namespace elevation_raster

#ifdef AUVPLAN_HAVE_NETCDF
ElevationRaster read_netcdf_elevation(const std::string& path, const std::string& var) {
  const NcFile nc(path);
  const int id = elevation_raster::pick_variable(nc, var);
  Var v = nc.read(id);
  const std::string name = v.name;
  const std::string units = nc.text_att(id, "units");
  if (!elevation_raster::is_metres(units))
    nc.fail(name + ": units: '" + units + "' is not metres (m)");
  const std::string sn = nc.text_att(id, "standard_name");
  const bool depth_down =
      nc.text_att(id, "positive") == "down" || sn.rfind("sea_floor_depth", 0) == 0;
  int xi = -1;
  int yi = -1;
  for (std::size_t i = 0; i < v.dims.size(); ++i) {
    const DimInfo& d = v.dims[i];
    if (d.axis == Axis::kX && xi < 0) {
      xi = static_cast<int>(i);
    } else if (d.axis == Axis::kY && yi < 0) {
      yi = static_cast<int>(i);
    } else if (d.len != 1) {
      std::string why = name;
      why += ": dimension '" + d.name + "' (" + axis_name(d.axis) + ")";
      why += " is not a single longitude or latitude axis (need " + name;
      why += "(lat, lon); projected NetCDF grids: convert to GeoTIFF)";
      nc.fail(why);
    }
  }
  if (xi < 0 || yi < 0) nc.fail(name + ": has no longitude and latitude dimensions");
  const DimInfo& xd = v.dims[static_cast<std::size_t>(xi)];
  const DimInfo& yd = v.dims[static_cast<std::size_t>(yi)];
  for (const DimInfo* d : {&xd, &yd}) {
    if (d->coord.empty()) nc.fail(d->name + ": dimension has no coordinate variable");
    if (d->len < 2) nc.fail(d->name + ": needs at least 2 values");
    const bool up = d->coord[1] > d->coord[0];
    for (std::size_t k = 1; k < d->coord.size(); ++k) {
      if (up ? !(d->coord[k] > d->coord[k - 1]) : !(d->coord[k] < d->coord[k - 1]))
        nc.fail(d->name + ": coordinate is not strictly monotonic");
    }
  }
  ElevationRaster r;
  r.format = "NetCDF";
  r.name = name;
  r.x_name = xd.name;
  r.y_name = yd.name;
  r.xs = xd.coord;
  r.ys = yd.coord;
  r.nodata = v.fill_count;
  // Other dimensions have length 1: the flat index is i * sx + j * sy.
  std::size_t sx = 1;
  std::size_t sy = 1;
  for (std::size_t i = v.dims.size(); i-- > 0;) {
    std::size_t stride = 1;
    for (std::size_t k = i + 1; k < v.dims.size(); ++k) stride *= v.dims[k].len;
    if (static_cast<int>(i) == xi) sx = stride;
    if (static_cast<int>(i) == yi) sy = stride;
  }
  const std::size_t nx = xd.len;
  const std::size_t ny = yd.len;
  if (sx == 1 && sy == nx && !depth_down) {
    r.z = std::move(v.data);  // (lat, lon) order already
  } else {
    r.z.resize(nx * ny);
    const double sign = depth_down ? -1.0 : 1.0;
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) r.z[i + nx * j] = sign * v.data[i * sx + j * sy];
  }
  return r;
}
#else
ElevationRaster read_netcdf_elevation(const std::string& path, const std::string&) {
  throw ImportError(path + ": built without libnetcdf (install libnetcdf-dev and rebuild)");
}
#endif

ElevationRaster read_geotiff_elevation(const std::string& path) {
#ifndef AUVPLAN_GDAL_MODULE_BUILD
  throw ImportError(path +
                    ": GeoTIFF: auvplan was built without GDAL (install libgdal-dev and "
                    "re-run cmake)");
#else
  using Entry = bool (*)(const std::string*, ElevationRaster*, std::string*);
  std::vector<std::string> where;
  if (const char* env = std::getenv("AUVPLAN_GDAL_MODULE"); env != nullptr && *env != '\0')
    where.emplace_back(env);
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    where.push_back((self.parent_path().parent_path() / AUVPLAN_GDAL_MODULE_INSTALLED).string());
  }
  where.emplace_back(AUVPLAN_GDAL_MODULE_BUILD);
  std::string tried;
  for (const std::string& w : where) {
    if (!std::filesystem::exists(w, ec)) {
      tried += (tried.empty() ? "" : ", ") + w;
      continue;
    }
    void* h = dlopen(w.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (h == nullptr) {
      const char* why = dlerror();
      std::string msg = path;
      msg += ": GeoTIFF: cannot load the GDAL module " + w;
      msg += std::string(" (") + (why != nullptr ? why : "dlopen failed") + ")";
      throw ImportError(msg);
    }
    const auto entry = reinterpret_cast<Entry>(dlsym(h, kGeotiffEntry));
    if (entry == nullptr) {
      std::string msg = path;
      msg += ": GeoTIFF: " + w;
      msg += " has no entry auvplan_read_geotiff";
      throw ImportError(msg);
    }
    ElevationRaster r;
    std::string error;
    if (!entry(&path, &r, &error)) throw ImportError(error);
    return r;  // the module stays loaded: r.project calls into it
  }
  throw ImportError(path + ": GeoTIFF: the GDAL module is not installed (looked for " + tried +
                    "; set AUVPLAN_GDAL_MODULE)");
#endif
}

}  // namespace auvplan::cli
