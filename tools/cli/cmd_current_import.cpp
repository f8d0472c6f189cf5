// `auvplan current import FILE.nc ...`: a CF-convention ocean-model current
// (HYCOM water_u/water_v, Copernicus uo/vo, or by standard_name) resampled
// onto a scenario's grid and written as a current field file
// (current_file.h). Method and policies: docs/tools.md.
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "current_file.h"
#include "geo.h"
#include "netcdf_header_check.h"
#include "output.h"
#include "scenario.h"
#include "tool_commands.h"

#ifdef AUVPLAN_HAVE_NETCDF
#include <netcdf.h>
#endif

namespace auvplan::cli {
namespace {

const char* const kCurrentImportHelp =
    "usage: auvplan current import FILE.nc --grid SCENARIO [--origin LAT,LON]\n"
    "                              [--cell-size METRES] -o FIELD.txt\n"
    "                              [--u VAR] [--v VAR] [--w VAR] [--time T]\n"
    "                              [--depth-range A:B] [--json]\n"
    "                              [--max-memory MB] [--max-cpu S]\n"
    "\n"
    "Resamples a CF-convention NetCDF current onto SCENARIO's grid and writes\n"
    "a current field file for `current: {file: FIELD.txt}`.\n"
    "\n"
    "  --u/--v/--w VAR  variable name, or a standard_name; default the variable\n"
    "                   with standard_name eastward_/northward_/upward_sea_water_\n"
    "                   velocity (w: optional, 3D grids only; zero if absent)\n"
    "  --time T         time coordinate value (file units); optional when the\n"
    "                   variables have no time axis or it has one value\n"
    "  --depth-range A:B  metres, positive down. 3D: layer z is at depth\n"
    "                   A + z (B - A) / (D - 1); 2D: the mean over the file's\n"
    "                   levels in [A, B]. Needed when the data has a depth axis,\n"
    "                   except for a 3D grid with geo: (its layer depths)\n"
    "  --origin LAT,LON degrees: the centre of cell [0, 0]; +x east, +y north\n"
    "  --cell-size M    horizontal cell size in metres\n"
    "                   (both default to the grid scenario's geo:, and must\n"
    "                   agree with it; WGS84 tangent plane at the origin)\n"
    "  -o FILE          output current field file\n"
    "  --json           print a JSON summary on stdout\n"
    "  --max-memory MB  address-space limit of the parsing process (default 1024)\n"
    "  --max-cpu S      CPU-time limit of the parsing process (default 60)\n"
    "\n"
    "The NetCDF file is parsed (libnetcdf) in a child process under these\n"
    "limits, without core dumps: a crash, a time-out or an allocation beyond\n"
    "the limit is reported as invalid input (exit 3). The output is written to\n"
    "a temporary file and renamed over FIELD.txt only on success.\n"
    "\n"
    "Land and fill values: corners without data are left out of the\n"
    "interpolation; a cell with no valid corner is unknown and gets zero\n"
    "current (counted in the summary).\n"
    "\n"
    "exit status: 0 written, 3 invalid input, 1 bad command line\n";

struct ImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The parse needed more memory than the limit (std::bad_alloc, NC_ENOMEM).
struct MemoryLimitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Test-only switches (docs/reliability.md): set to "1" to skip the classic
// header check, so the kept libnetcdf crash inputs reach nc_open; and a
// fault ("spin", "abort", "alloc") injected in the parsing process.
const char* const kSkipHeaderCheckEnv = "AUVPLAN_SKIP_NETCDF_HEADER_CHECK";
const char* const kTestFaultEnv = "AUVPLAN_TEST_IMPORT_FAULT";

bool env_is(const char* name, const char* value) {
  const char* v = std::getenv(name);
  return v != nullptr && std::strcmp(v, value) == 0;
}

bool parse_number(const std::string& s, double& v) {
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && std::isfinite(v);
}

bool parse_pair(const std::string& s, char sep, double& a, double& b) {
  const std::size_t p = s.find(sep);
  return p != std::string::npos && parse_number(s.substr(0, p), a) &&
         parse_number(s.substr(p + 1), b);
}

// Linear interpolation weights along one coordinate axis.
struct Bracket {
  std::size_t i0 = 0, i1 = 0;
  double w1 = 0.0;  ///< weight of i1 (1 - w1 for i0)
};

// Coordinates must be strictly monotonic; false if t is outside them by
// more than `edge_slack` times the spacing at the nearer end (lat/lon: a cell
// centre on the data's edge row may miss it by the tangent plane's curvature,
// centimetres; it takes the edge value).
bool bracket(const std::vector<double>& c, double t, Bracket& b, double edge_slack = 0.0) {
  const std::size_t n = c.size();
  if (n == 1) {
    b = Bracket{0, 0, 0.0};
    return std::fabs(t - c[0]) <= 1e-9 * std::max(1.0, std::fabs(t));
  }
  const bool up = c[n - 1] > c[0];
  const double lo = up ? c[0] : c[n - 1];
  const double hi = up ? c[n - 1] : c[0];
  const double spacing = t < 0.5 * (lo + hi) ? std::fabs(up ? c[1] - c[0] : c[n - 2] - c[n - 1])
                                             : std::fabs(up ? c[n - 1] - c[n - 2] : c[0] - c[1]);
  const double eps = 1e-9 * std::max(1.0, std::fabs(hi - lo));
  const double edge = std::max(eps, edge_slack * spacing);
  if (t < lo - edge || t > hi + edge) return false;
  t = std::clamp(t, lo, hi);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double a = c[i];
    const double z = c[i + 1];
    if ((t >= std::min(a, z) - eps) && (t <= std::max(a, z) + eps)) {
      b.i0 = i;
      b.i1 = i + 1;
      b.w1 = std::clamp((t - a) / (z - a), 0.0, 1.0);
      return true;
    }
  }
  return false;
}

#ifdef AUVPLAN_HAVE_NETCDF

enum class Axis { kX, kY, kZ, kT, kOther };

struct DimInfo {
  std::string name;
  std::size_t len = 0;
  Axis axis = Axis::kOther;
  std::vector<double> coord;  ///< empty without a coordinate variable
};

struct Var {
  std::string name;
  int id = -1;
  std::vector<DimInfo> dims;
  std::vector<double> data;  ///< unpacked; NaN where fill / missing
};

class NcFile {
 public:
  explicit NcFile(const std::string& path) : path_(path) {
    // libnetcdf trusts the counts of a classic header (huge allocations,
    // SIGFPE, name overflows): check it first (netcdf_header_check.h).
    if (!env_is(kSkipHeaderCheckEnv, "1")) {
      const NetcdfHeaderCheck h = check_netcdf_file(path);
      if (!h.ok) throw ImportError(path + ": " + h.field + ": " + h.reason);
    }
    const int st = nc_open(path.c_str(), NC_NOWRITE, &id_);
    if (st == NC_ENOMEM) throw MemoryLimitError(path + ": " + nc_strerror(st));
    if (st != NC_NOERR)
      throw ImportError(path + ": cannot open as NetCDF (" + nc_strerror(st) + ")");
  }
  ~NcFile() { (void)nc_close(id_); }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  [[noreturn]] void fail(const std::string& why) const { throw ImportError(path_ + ": " + why); }
  void check(int st, const std::string& what) const {
    if (st == NC_ENOMEM) throw MemoryLimitError(path_ + ": " + what + ": " + nc_strerror(st));
    if (st != NC_NOERR) fail(what + ": " + nc_strerror(st));
  }

  std::string text_att(int var, const char* name) const {
    nc_type t = 0;
    std::size_t len = 0;
    if (nc_inq_att(id_, var, name, &t, &len) != NC_NOERR || t != NC_CHAR) return "";
    std::string s(len, '\0');
    if (nc_get_att_text(id_, var, name, s.data()) != NC_NOERR) return "";
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  std::vector<double> num_att(int var, const char* name) const {
    nc_type t = 0;
    std::size_t len = 0;
    if (nc_inq_att(id_, var, name, &t, &len) != NC_NOERR || t == NC_CHAR || t == NC_STRING ||
        len == 0)
      return {};
    std::vector<double> v(len);
    if (nc_get_att_double(id_, var, name, v.data()) != NC_NOERR) return {};
    return v;
  }

  /// Variable id by name, else by standard_name; -1 if neither.
  int find(const std::string& key) const {
    int v = -1;
    if (nc_inq_varid(id_, key.c_str(), &v) == NC_NOERR) return v;
    int n = 0;
    check(nc_inq_nvars(id_, &n), "listing variables");
    for (int i = 0; i < n; ++i) {
      if (text_att(i, "standard_name") == key) return i;
    }
    return -1;
  }

  std::string var_name(int v) const {
    char name[NC_MAX_NAME + 1] = {};
    check(nc_inq_varname(id_, v, name), "variable name");
    return name;
  }

  Var read(int v) const {
    Var out;
    out.id = v;
    out.name = var_name(v);
    int ndims = 0;
    check(nc_inq_varndims(id_, v, &ndims), out.name);
    std::vector<int> dimids(static_cast<std::size_t>(ndims));
    check(nc_inq_vardimid(id_, v, dimids.data()), out.name);
    std::size_t total = 1;
    for (const int d : dimids) {
      DimInfo di;
      char name[NC_MAX_NAME + 1] = {};
      check(nc_inq_dim(id_, d, name, &di.len), out.name);
      di.name = name;
      total *= di.len;
      int cv = -1;
      std::string sn;
      std::string units;
      std::string axis;
      if (nc_inq_varid(id_, name, &cv) == NC_NOERR) {
        int cnd = 0;
        check(nc_inq_varndims(id_, cv, &cnd), di.name);
        int cdim = -1;
        if (cnd == 1) check(nc_inq_vardimid(id_, cv, &cdim), di.name);
        // A coordinate variable is the 1-D variable over its own dimension
        // (a same-named variable over another one is not, and reading it
        // into di.len values would overrun).
        if (cnd == 1 && cdim == d) {
          di.coord.resize(di.len);
          check(nc_get_var_double(id_, cv, di.coord.data()), "reading coordinate " + di.name);
          sn = text_att(cv, "standard_name");
          units = text_att(cv, "units");
          axis = text_att(cv, "axis");
          if (text_att(cv, "positive") == "up") {
            for (double& z : di.coord) z = -z;  // heights -> depths
          }
        }
      }
      std::string lower = di.name;
      std::transform(lower.begin(), lower.end(), lower.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (axis == "X" || sn == "longitude" || units.rfind("degrees_east", 0) == 0 ||
          units == "degree_east" || lower == "lon" || lower == "longitude") {
        di.axis = Axis::kX;
      } else if (axis == "Y" || sn == "latitude" || units.rfind("degrees_north", 0) == 0 ||
                 units == "degree_north" || lower == "lat" || lower == "latitude") {
        di.axis = Axis::kY;
      } else if (axis == "Z" || sn == "depth" || lower == "depth" || lower == "z" ||
                 lower == "lev") {
        di.axis = Axis::kZ;
      } else if (axis == "T" || sn == "time" || lower == "time" || lower == "t") {
        di.axis = Axis::kT;
      }
      out.dims.push_back(di);
    }
    out.data.resize(total);
    check(nc_get_var_double(id_, v, out.data.data()), "reading " + out.name);
    // CF packing and missing data: compare the packed values, then unpack.
    std::vector<double> fill = num_att(v, "_FillValue");
    const std::vector<double> missing = num_att(v, "missing_value");
    fill.insert(fill.end(), missing.begin(), missing.end());
    const std::vector<double> scale = num_att(v, "scale_factor");
    const std::vector<double> offset = num_att(v, "add_offset");
    const double s = scale.empty() ? 1.0 : scale[0];
    const double o = offset.empty() ? 0.0 : offset[0];
    for (double& x : out.data) {
      bool bad = !std::isfinite(x) || std::fabs(x) >= 9.0e36;  // netCDF default fills
      for (const double f : fill) bad = bad || x == f;
      x = bad ? std::numeric_limits<double>::quiet_NaN() : x * s + o;
    }
    return out;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int id_ = -1;
};

const char* axis_name(Axis a) {
  switch (a) {
    case Axis::kX: return "longitude";
    case Axis::kY: return "latitude";
    case Axis::kZ: return "depth";
    case Axis::kT: return "time";
    case Axis::kOther: return "other";
  }
  return "other";
}

struct Options {
  std::string nc, grid, out;
  std::string u, v, w;
  bool have_time = false;
  double time = 0.0;
  bool have_depth = false;
  double depth_a = 0.0, depth_b = 0.0;
  bool have_origin = false;
  double lat0 = 0.0, lon0 = 0.0, cell = 0.0;
  std::string write_to;  ///< where import() writes (a temporary renamed to `out`)
  unsigned long max_memory_mb = 1024;
  unsigned long max_cpu_s = 60;
};

nlohmann::ordered_json import(const Options& o) {
  Scenario s;
  try {
    s = load_scenario(o.grid);
  } catch (const ScenarioError& e) {
    throw ImportError(e.what());
  }
  // The georeference: the scenario's geo:, or --origin/--cell-size (which
  // must then agree with it).
  GeoRef geo;
  if (s.has_geo) {
    geo = s.geo;
    const bool same_origin = !o.have_origin || (std::fabs(o.lat0 - geo.lat0) <= 1e-12 &&
                                                std::fabs(o.lon0 - geo.lon0) <= 1e-12);
    const bool same_cell = o.cell <= 0.0 || std::fabs(o.cell - geo.cell_size) <= 1e-12 * o.cell;
    if (!same_origin || !same_cell) {
      throw ImportError(o.grid +
                        ": geo: " + std::string(!same_origin ? "--origin" : "--cell-size") +
                        " differs from the scenario's georeference (drop the option or edit geo:)");
    }
  } else {
    if (!o.have_origin || o.cell <= 0.0)
      throw ImportError(o.grid +
                        ": geo: missing: give --origin and --cell-size, or geo: in the "
                        "grid scenario");
    geo.lat0 = o.lat0;
    geo.lon0 = o.lon0;
    geo.cell_size = o.cell;
    const double reach = std::hypot((s.dims.width - 1) * o.cell, (s.dims.height - 1) * o.cell);
    if (reach > kMaxGeoExtent) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "--cell-size: the grid reaches %g km from the origin, beyond the %g km the "
                    "tangent plane is used for",
                    reach / 1000.0, kMaxGeoExtent / 1000.0);
      throw ImportError(o.grid + ": " + buf);
    }
  }
  const GeoFrame frame(geo);
  const bool geo_layers = s.dim == 3 && s.has_geo;  // layer depths from geo:
  NcFile nc(o.nc);
  auto pick = [&](const std::string& given, const char* standard, bool required) {
    const std::string key = given.empty() ? standard : given;
    const int id = nc.find(key);
    if (id < 0 && (required || !given.empty())) {
      nc.fail("no variable named '" + key + "' (nor one with that standard_name)");
    }
    return id;
  };
  const int uid = pick(o.u, "eastward_sea_water_velocity", true);
  const int vid = pick(o.v, "northward_sea_water_velocity", true);
  int wid = -1;
  if (s.dim == 3) {
    wid = pick(o.w, "upward_sea_water_velocity", false);
  } else if (!o.w.empty()) {
    throw ImportError(o.grid + ": --w given but the grid is 2D");
  }
  std::vector<Var> vars;
  vars.push_back(nc.read(uid));
  vars.push_back(nc.read(vid));
  if (wid >= 0) vars.push_back(nc.read(wid));

  // Same dimensions for all, each one longitude, latitude, depth or time.
  const Var& ref = vars[0];
  for (const Var& v : vars) {
    bool same = v.dims.size() == ref.dims.size();
    for (std::size_t i = 0; same && i < v.dims.size(); ++i) {
      same = v.dims[i].name == ref.dims[i].name && v.dims[i].len == ref.dims[i].len;
    }
    if (!same) {
      auto shape = [](const Var& x) {
        std::string t = x.name + "(";
        for (std::size_t i = 0; i < x.dims.size(); ++i)
          t += (i ? ", " : "") + x.dims[i].name + "=" + std::to_string(x.dims[i].len);
        return t + ")";
      };
      nc.fail("mismatched dimensions: " + shape(ref) + " but " + shape(v));
    }
  }
  int where[5] = {-1, -1, -1, -1, -1};
  for (std::size_t i = 0; i < ref.dims.size(); ++i) {
    const DimInfo& d = ref.dims[i];
    if (d.axis == Axis::kOther) {
      if (d.len == 1) continue;
      nc.fail("dimension '" + d.name + "' of " + ref.name +
              " is not longitude, latitude, depth or time");
    }
    int& slot = where[static_cast<int>(d.axis)];
    if (slot >= 0) nc.fail(ref.name + " has two " + axis_name(d.axis) + " dimensions");
    slot = static_cast<int>(i);
    if (d.coord.empty()) nc.fail("dimension '" + d.name + "' has no coordinate variable");
    for (std::size_t k = 1; k < d.coord.size(); ++k) {
      const bool up = d.coord[1] > d.coord[0];
      if (up ? !(d.coord[k] > d.coord[k - 1]) : !(d.coord[k] < d.coord[k - 1]))
        nc.fail("coordinate '" + d.name + "' is not strictly monotonic");
    }
  }
  if (where[0] < 0 || where[1] < 0) nc.fail(ref.name + " has no longitude and latitude dimensions");
  const DimInfo& xd = ref.dims[static_cast<std::size_t>(where[0])];
  const DimInfo& yd = ref.dims[static_cast<std::size_t>(where[1])];
  if (xd.len < 2 || yd.len < 2) nc.fail("longitude and latitude need at least 2 values each");

  std::size_t t_index = 0;
  if (where[3] >= 0) {
    const DimInfo& td = ref.dims[static_cast<std::size_t>(where[3])];
    if (!o.have_time) {
      if (td.len != 1)
        nc.fail("--time is needed: '" + td.name + "' has " + std::to_string(td.len) + " values");
    } else {
      bool found = false;
      for (std::size_t k = 0; k < td.len && !found; ++k) {
        if (std::fabs(td.coord[k] - o.time) <= 1e-6 * std::max(1.0, std::fabs(o.time))) {
          t_index = k;
          found = true;
        }
      }
      if (!found) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "no time value %g in '%s' (%zu values, %g to %g)", o.time,
                      td.name.c_str(), td.len, td.coord.front(), td.coord.back());
        nc.fail(buf);
      }
    }
  } else if (o.have_time) {
    nc.fail("--time given but " + ref.name + " has no time dimension");
  }

  // Depths to sample: one per 3D layer, or the levels averaged for 2D.
  const bool has_z = where[2] >= 0;
  const DimInfo* zd = has_z ? &ref.dims[static_cast<std::size_t>(where[2])] : nullptr;
  if (has_z && !o.have_depth && !geo_layers)
    nc.fail("--depth-range is needed: the data has a depth axis");
  double depth_a = o.depth_a;
  double depth_b = o.depth_b;
  if (geo_layers) {
    // the scenario's layers; a --depth-range must name the same ones
    const double a = geo.z0_depth;
    const double b = geo.z0_depth + (s.dims.depth - 1) * geo.depth_step;
    if (o.have_depth && (std::fabs(o.depth_a - a) > 1e-9 * std::max(1.0, a) ||
                         std::fabs(o.depth_b - b) > 1e-9 * std::max(1.0, b))) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    ": geo: --depth-range %g:%g differs from the layers' depths %g:%g "
                    "(z0_depth, depth_step)",
                    o.depth_a, o.depth_b, a, b);
      throw ImportError(o.grid + buf);
    }
    depth_a = a;
    depth_b = b;
  }
  if (o.have_depth || geo_layers) {
    if (depth_a < 0.0 || depth_b < depth_a)
      throw ImportError("--depth-range: need 0 <= A <= B (metres, positive down)");
    if (has_z) {
      const double lo = std::min(zd->coord.front(), zd->coord.back());
      const double hi = std::max(zd->coord.front(), zd->coord.back());
      if (depth_a < lo - 1e-9 || depth_b > hi + 1e-9) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s %g:%g is outside the data's depths %g to %g m",
                      o.have_depth ? "--depth-range" : "the grid's layer depths (geo:)", depth_a,
                      depth_b, lo, hi);
        nc.fail(buf);
      }
    }
  }
  if (s.dim == 3 && !has_z && s.dims.depth > 1)
    nc.fail(ref.name + " has no depth axis but the grid is 3D");
  std::vector<std::vector<Bracket>> layer_depths;  // per grid layer: the depth samples
  const std::int32_t layers = s.dim == 3 ? s.dims.depth : 1;
  for (std::int32_t z = 0; z < layers; ++z) {
    std::vector<Bracket> samples;
    if (!has_z) {
      samples.push_back(Bracket{});
    } else if (s.dim == 3) {
      const double d = layers == 1 ? depth_a : depth_a + (depth_b - depth_a) * z / (layers - 1);
      Bracket b;
      (void)bracket(zd->coord, d, b);
      samples.push_back(b);
    } else {
      for (std::size_t k = 0; k < zd->len; ++k) {
        if (zd->coord[k] >= depth_a - 1e-9 && zd->coord[k] <= depth_b + 1e-9)
          samples.push_back(Bracket{k, k, 0.0});
      }
      if (samples.empty()) {
        Bracket b;
        (void)bracket(zd->coord, 0.5 * (depth_a + depth_b), b);
        samples.push_back(b);
      }
    }
    layer_depths.push_back(samples);
  }

  // strides of the variable's index
  std::vector<std::size_t> stride(ref.dims.size(), 1);
  for (std::size_t i = ref.dims.size(); i-- > 1;) stride[i - 1] = stride[i] * ref.dims[i].len;
  auto flat = [&](std::size_t xi, std::size_t yi, std::size_t zi) {
    std::size_t f = xi * stride[static_cast<std::size_t>(where[0])] +
                    yi * stride[static_cast<std::size_t>(where[1])];
    if (has_z) f += zi * stride[static_cast<std::size_t>(where[2])];
    if (where[3] >= 0) f += t_index * stride[static_cast<std::size_t>(where[3])];
    return f;
  };

  // Cell centres to lat/lon: the WGS84 tangent plane at the origin (geo.h).
  constexpr double kEdgeSlack = 0.01;  // of the data's spacing (bracket())
  const bool lon360 = std::max(xd.coord.front(), xd.coord.back()) > 180.0;

  CurrentGrid g;
  g.dims = Dims{s.dims.width, s.dims.height, layers};
  g.values.reserve(static_cast<std::size_t>(s.dims.width) *
                   static_cast<std::size_t>(s.dims.height) * static_cast<std::size_t>(layers));
  std::size_t unknown = 0;
  std::size_t partial = 0;
  double max_speed = 0.0;
  for (std::int32_t z = 0; z < layers; ++z) {
    for (std::int32_t y = 0; y < s.dims.height; ++y) {
      for (std::int32_t x = 0; x < s.dims.width; ++x) {
        double lat = 0.0;
        double lon = 0.0;
        frame.to_geodetic(x * geo.cell_size, y * geo.cell_size, lat, lon);
        Bracket by;
        if (!bracket(yd.coord, lat, by, kEdgeSlack)) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "grid cell [%d, %d] (latitude %.5f) is outside the data's latitudes", x, y,
                        lat);
          nc.fail(buf);
        }
        if (lon360 && lon < 0.0) lon += 360.0;
        if (!lon360 && lon > 180.0) lon -= 360.0;
        Bracket bx;
        if (!bracket(xd.coord, lon, bx, kEdgeSlack)) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "grid cell [%d, %d] (longitude %.5f) is outside the data's longitudes", x,
                        y, lon);
          nc.fail(buf);
        }
        Vec3 sum = Vec3::Zero();
        int used_samples = 0;
        bool any_missing = false;
        for (const Bracket& bz : layer_depths[static_cast<std::size_t>(z)]) {
          Vec3 acc = Vec3::Zero();
          double wsum = 0.0;
          for (int c = 0; c < 8; ++c) {
            const double wx = (c & 1) ? bx.w1 : 1.0 - bx.w1;
            const double wy = (c & 2) ? by.w1 : 1.0 - by.w1;
            const double wz = (c & 4) ? bz.w1 : 1.0 - bz.w1;
            const double wt = wx * wy * wz;
            if (wt <= 0.0) continue;
            const std::size_t f =
                flat((c & 1) ? bx.i1 : bx.i0, (c & 2) ? by.i1 : by.i0, (c & 4) ? bz.i1 : bz.i0);
            const double u = vars[0].data[f];
            const double v = vars[1].data[f];
            const double w = vars.size() > 2 ? vars[2].data[f] : 0.0;
            if (std::isnan(u) || std::isnan(v) || std::isnan(w)) {
              any_missing = true;
              continue;
            }
            acc += wt * Vec3(u, v, -w);  // planner z grows with depth
            wsum += wt;
          }
          if (wsum > 0.0) {
            sum += acc / wsum;
            ++used_samples;
          }
        }
        Vec3 value = Vec3::Zero();
        if (used_samples == 0) {
          ++unknown;
        } else {
          value = sum / used_samples;
          if (any_missing) ++partial;
        }
        if (s.dim == 2) value.z() = 0.0;
        max_speed = std::max(max_speed, value.norm());
        g.values.push_back(value);
      }
    }
  }
  char origin[160];
  std::snprintf(origin, sizeof origin,
                "origin %.9f, %.9f (cell [0, 0]), cell size %g m, WGS84 tangent plane", geo.lat0,
                geo.lon0, geo.cell_size);
  std::vector<std::string> comments = {
      "imported by auvplan current import from " + o.nc,
      std::string("u = ") + vars[0].name + ", v = " + vars[1].name +
          (vars.size() > 2 ? ", w = -" + vars[2].name + " (z down)" : ", w = 0"),
      origin,
      std::to_string(unknown) + " unknown cells (land or fill: zero current), " +
          std::to_string(partial) + " interpolated from fewer corners"};
  if (!write_current_file(o.write_to, g, comments)) throw ImportError(o.out + ": cannot write");
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  j["status"] = "ok";
  j["output"] = o.out;
  j["dims"] = nlohmann::ordered_json::array({g.dims.width, g.dims.height, g.dims.depth});
  j["cells"] = g.values.size();
  j["unknown"] = unknown;
  j["partial"] = partial;
  j["max_speed"] = max_speed;
  j["u"] = vars[0].name;
  j["v"] = vars[1].name;
  j["w"] = vars.size() > 2 ? nlohmann::ordered_json(vars[2].name) : nlohmann::ordered_json(nullptr);
  return j;
}

// ---- crash isolation --------------------------------------------------------
// libnetcdf parses untrusted bytes; it has crashed (SIGSEGV, SIGFPE) and
// allocated 1.2 GB on 1 KB files. So import() runs in a child process forked
// before any output is opened, with RLIMIT_AS, RLIMIT_CPU and no core dump;
// the parent turns every way the child can end into exit 0 or 3. Under a
// sanitizer the import runs in-process instead: ASan/TSan reserve terabytes
// of address space (RLIMIT_AS would fail every allocation) and libFuzzer
// needs the parser's coverage in its own process.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kIsolate = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kIsolate = false;
#else
constexpr bool kIsolate = true;
#endif
#else
constexpr bool kIsolate = true;
#endif

/// What the parse produced: exit 0 (JSON summary) or 3 (message).
struct ImportResult {
  int code = 3;
  std::string text;  ///< JSON summary when code == 0, else the message
};

std::string memory_message(const Options& o, const std::string& detail) {
  return o.nc + ": parsing exceeded the " + std::to_string(o.max_memory_mb) + " MB memory limit (" +
         detail + ")";
}

void inject_test_fault() {
  if (env_is(kTestFaultEnv, "spin")) {
    volatile unsigned long n = 0;
    for (;;) n = n + 1;  // until RLIMIT_CPU
  }
  if (env_is(kTestFaultEnv, "abort")) std::abort();
  if (env_is(kTestFaultEnv, "alloc")) {
    std::vector<std::vector<char>> hog;
    for (;;) hog.emplace_back(std::size_t{64} << 20, '\1');  // until std::bad_alloc
  }
}

ImportResult import_here(const Options& o) {
  try {
    inject_test_fault();
    return ImportResult{0, json_text(import(o))};
  } catch (const ImportError& e) {
    return ImportResult{3, e.what()};
  } catch (const MemoryLimitError& e) {
    return ImportResult{3, memory_message(o, e.what())};
  } catch (const std::bad_alloc&) {
    return ImportResult{3, memory_message(o, "std::bad_alloc")};
  }
}

const char* signal_abbrev(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    case SIGTRAP: return "SIGTRAP";
    case SIGSYS: return "SIGSYS";
    case SIGXCPU: return "SIGXCPU";
    case SIGXFSZ: return "SIGXFSZ";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGPIPE: return "SIGPIPE";
    default: return "signal";
  }
}

// A limit already set on this process (e.g. `ulimit -v`) stays if lower:
// a process cannot raise its hard limit.
rlimit lowered(int resource, rlim_t soft, rlim_t hard) {
  rlimit cur{};
  if (getrlimit(resource, &cur) == 0 && cur.rlim_max != RLIM_INFINITY) {
    hard = std::min(hard, cur.rlim_max);
    soft = std::min(soft, hard);
  }
  return rlimit{soft, hard};
}

/// The memory limit in MB the child will run under (o's, or a lower one
/// this process already has).
unsigned long effective_memory_mb(const Options& o) {
  const rlim_t mem = static_cast<rlim_t>(o.max_memory_mb) << 20;
  return static_cast<unsigned long>(lowered(RLIMIT_AS, mem, mem).rlim_max >> 20);
}

[[noreturn]] void child_main(const Options& o, int out_fd) {
  const rlim_t mem = static_cast<rlim_t>(o.max_memory_mb) << 20;
  const rlimit as = lowered(RLIMIT_AS, mem, mem);
  const rlimit cpu =
      lowered(RLIMIT_CPU, static_cast<rlim_t>(o.max_cpu_s), static_cast<rlim_t>(o.max_cpu_s + 1));
  const rlimit core{0, 0};
  // No core file, also not through a core_pattern pipe (non-dumpable).
  if (setrlimit(RLIMIT_CORE, &core) != 0 || prctl(PR_SET_DUMPABLE, 0, 0, 0, 0) != 0 ||
      setrlimit(RLIMIT_AS, &as) != 0 || setrlimit(RLIMIT_CPU, &cpu) != 0) {
    _exit(125);
  }
  ImportResult r = import_here(o);
  // Status byte then the text; the parent reads until EOF.
  std::string msg = std::string(1, static_cast<char>('0' + r.code)) + r.text;
  const char* p = msg.data();
  std::size_t left = msg.size();
  while (left > 0) {
    const ssize_t n = ::write(out_fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(126);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  _exit(r.code);  // no atexit handlers, no second flush of the parent's buffers
}

/// Runs import_here(o) in a child under o's limits. Bounded by the limits:
/// the CPU limit ends the child, and the parent waits at most
/// 2 * max_cpu_s + 10 s of wall time (a child blocked in I/O is killed).
ImportResult import_isolated(Options o) {
  o.max_memory_mb = effective_memory_mb(o);  // for the messages (the child sets it again)
  int fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return ImportResult{
        3, o.nc + ": cannot start the parsing process (pipe: " + std::strerror(errno) + ")"};
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return ImportResult{
        3, o.nc + ": cannot start the parsing process (fork: " + std::strerror(err) + ")"};
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(o, fds[1]);
  }
  ::close(fds[1]);

  constexpr std::size_t kMaxReply = 1U << 20;
  std::string reply;
  bool timed_out = false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(2 * o.max_cpu_s + 10);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int pr = ::poll(&pfd, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (pr < 0 && errno == EINTR) continue;
    if (pr <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child is gone (or closed its end)
    if (reply.size() < kMaxReply) reply.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  const double cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);

  const std::string limits = " (limits: " + std::to_string(o.max_memory_mb) + " MB, " +
                             std::to_string(o.max_cpu_s) + " s CPU)";
  if (timed_out) {
    return ImportResult{3, o.nc + ": parsing took over " + std::to_string(2 * o.max_cpu_s + 10) +
                               " s of wall time; the parsing process was killed"};
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU || (sig == SIGKILL && cpu_s >= static_cast<double>(o.max_cpu_s))) {
      return ImportResult{3, o.nc + ": parsing took over " + std::to_string(o.max_cpu_s) +
                                 " s of CPU time (" + signal_abbrev(sig) +
                                 "); the parsing process was stopped"};
    }
    return ImportResult{3, o.nc + ": the NetCDF parser crashed: signal " + std::to_string(sig) +
                               " (" + signal_abbrev(sig) + ", " + strsignal(sig) + ")" + limits};
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if ((code == 0 || code == 3) && !reply.empty() && reply[0] == static_cast<char>('0' + code)) {
    return ImportResult{code, reply.substr(1)};
  }
  return ImportResult{3, o.nc + ": the parsing process ended without a result (exit status " +
                             std::to_string(code) + ")" + limits};
}

bool parse_limit(const std::string& v, unsigned long lo, unsigned long hi, unsigned long& out) {
  if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = std::stoul(v);
  return out >= lo && out <= hi;
}

std::string temp_output_path(const std::string& out) {
  const std::size_t slash = out.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : out.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? out : out.substr(slash + 1);
  return dir + "." + base + ".tmp-" + std::to_string(::getpid());
}

#endif  // AUVPLAN_HAVE_NETCDF

}  // namespace

int current_command(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "-h" || args[0] == "--help") {
    std::cout << kCurrentImportHelp;
    return args.empty() ? kExitUsage : 0;
  }
  if (args[0] != "import") {
    std::cerr << "auvplan current: unknown subcommand '" << args[0] << "'\n" << kCurrentImportHelp;
    return kExitUsage;
  }
#ifndef AUVPLAN_HAVE_NETCDF
  std::cerr << "auvplan current import: built without libnetcdf (install libnetcdf-dev)\n";
  return 3;
#else
  Options o;
  bool as_json = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << kCurrentImportHelp;
      return 0;
    }
    if (a == "--json") {
      as_json = true;
      continue;
    }
    const bool takes = a == "--u" || a == "--v" || a == "--w" || a == "--time" ||
                       a == "--depth-range" || a == "--grid" || a == "--origin" ||
                       a == "--cell-size" || a == "-o" || a == "--max-memory" || a == "--max-cpu";
    if (takes) {
      if (i + 1 >= args.size()) {
        std::cerr << "auvplan current import: " << a << " needs a value\n";
        return kExitUsage;
      }
      const std::string& v = args[++i];
      bool ok = true;
      if (a == "--u") o.u = v;
      if (a == "--v") o.v = v;
      if (a == "--w") o.w = v;
      if (a == "--grid") o.grid = v;
      if (a == "-o") o.out = v;
      if (a == "--time") ok = o.have_time = parse_number(v, o.time);
      if (a == "--depth-range") ok = o.have_depth = parse_pair(v, ':', o.depth_a, o.depth_b);
      if (a == "--origin")
        ok = o.have_origin = parse_pair(v, ',', o.lat0, o.lon0) && std::fabs(o.lat0) <= 90.0 &&
                             std::fabs(o.lon0) <= 180.0;
      if (a == "--cell-size") ok = parse_number(v, o.cell) && o.cell > 0.0;
      if (a == "--max-memory") ok = parse_limit(v, 64, 1UL << 20, o.max_memory_mb);
      if (a == "--max-cpu") ok = parse_limit(v, 1, 86400, o.max_cpu_s);
      if (!ok) {
        std::cerr << "auvplan current import: bad value for " << a << ": '" << v << "'\n";
        return a == "--depth-range" || a == "--time" ? 3 : kExitUsage;
      }
      continue;
    }
    if (!a.empty() && a[0] == '-') {
      std::cerr << "auvplan current import: unknown option " << a << "\n" << kCurrentImportHelp;
      return kExitUsage;
    }
    if (!o.nc.empty()) {
      std::cerr << "auvplan current import: one NetCDF file only\n";
      return kExitUsage;
    }
    o.nc = a;
  }
  if (o.nc.empty() || o.grid.empty() || o.out.empty()) {
    std::cerr << "auvplan current import: need FILE.nc, --grid and -o\n" << kCurrentImportHelp;
    return kExitUsage;
  }
  // Written to a temporary next to the output, renamed over it on success:
  // FIELD.txt is never left half-written, whatever happens to the parser.
  o.write_to = temp_output_path(o.out);
  const ImportResult r = kIsolate ? import_isolated(o) : import_here(o);
  if (r.code == 0 && std::rename(o.write_to.c_str(), o.out.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    (void)std::remove(o.write_to.c_str());
    std::cerr << o.out << ": cannot write (rename: " << why << ")\n";
    return 3;
  }
  if (r.code != 0) {
    (void)std::remove(o.write_to.c_str());
    std::cerr << r.text << "\n";
    if (as_json) {
      nlohmann::ordered_json j = {{"status", "invalid_input"}, {"error", r.text}};
      std::cout << json_text(j) << "\n";
    }
    return 3;
  }
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(r.text);
  if (as_json) {
    std::cout << json_text(j) << "\n";
  } else {
    std::cout << "wrote " << o.out << ": " << j["dims"][0] << " x " << j["dims"][1] << " x "
              << j["dims"][2] << " cells, " << j["unknown"]
              << " unknown (land or fill: zero current), max speed |(u, v, w)| " << j["max_speed"]
              << " m/s\n";
  }
  return 0;
#endif
}

}  // namespace auvplan::cli
