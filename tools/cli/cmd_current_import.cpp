// `auvplan current import FILE.nc ...`: a CF-convention ocean-model current
// (HYCOM water_u/water_v, Copernicus uo/vo, or by standard_name) resampled
// onto a scenario's grid and written as a current field file
// (current_file.h). Method and policies: docs/tools.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "current_file.h"
#include "netcdf_header_check.h"
#include "output.h"
#include "scenario.h"
#include "tool_commands.h"

#ifdef AUVPLAN_HAVE_NETCDF
#include <netcdf.h>
#endif

namespace auvplan::cli {
namespace {

const char* const kHelp =
    "usage: auvplan current import FILE.nc --grid SCENARIO --origin LAT,LON\n"
    "                              --cell-size METRES -o FIELD.txt\n"
    "                              [--u VAR] [--v VAR] [--w VAR] [--time T]\n"
    "                              [--depth-range A:B] [--json]\n"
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
    "                   levels in [A, B]. Needed when the data has a depth axis\n"
    "  --origin LAT,LON degrees: the centre of cell [0, 0]; +x east, +y north\n"
    "  --cell-size M    horizontal cell size in metres (flat earth about origin)\n"
    "  -o FILE          output current field file\n"
    "  --json           print a JSON summary on stdout\n"
    "\n"
    "Land and fill values: corners without data are left out of the\n"
    "interpolation; a cell with no valid corner is unknown and gets zero\n"
    "current (counted in the summary).\n"
    "\n"
    "exit status: 0 written, 3 invalid input, 1 bad command line\n";

struct ImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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

// Coordinates must be strictly monotonic; false if t is outside them.
bool bracket(const std::vector<double>& c, double t, Bracket& b) {
  const std::size_t n = c.size();
  if (n == 1) {
    b = Bracket{0, 0, 0.0};
    return std::fabs(t - c[0]) <= 1e-9 * std::max(1.0, std::fabs(t));
  }
  const bool up = c[n - 1] > c[0];
  const double lo = up ? c[0] : c[n - 1];
  const double hi = up ? c[n - 1] : c[0];
  const double eps = 1e-9 * std::max(1.0, std::fabs(hi - lo));
  if (t < lo - eps || t > hi + eps) return false;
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
    const NetcdfHeaderCheck h = check_netcdf_file(path);
    if (!h.ok) throw ImportError(path + ": " + h.field + ": " + h.reason);
    const int st = nc_open(path.c_str(), NC_NOWRITE, &id_);
    if (st != NC_NOERR)
      throw ImportError(path + ": cannot open as NetCDF (" + nc_strerror(st) + ")");
  }
  ~NcFile() { (void)nc_close(id_); }
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  [[noreturn]] void fail(const std::string& why) const { throw ImportError(path_ + ": " + why); }
  void check(int st, const std::string& what) const {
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
  double lat0 = 0.0, lon0 = 0.0, cell = 0.0;
};

nlohmann::ordered_json import(const Options& o) {
  Scenario s;
  try {
    s = load_scenario(o.grid);
  } catch (const ScenarioError& e) {
    throw ImportError(e.what());
  }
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
  if (has_z && !o.have_depth) nc.fail("--depth-range is needed: the data has a depth axis");
  if (o.have_depth) {
    if (o.depth_a < 0.0 || o.depth_b < o.depth_a)
      throw ImportError("--depth-range: need 0 <= A <= B (metres, positive down)");
    if (has_z) {
      const double lo = std::min(zd->coord.front(), zd->coord.back());
      const double hi = std::max(zd->coord.front(), zd->coord.back());
      if (o.depth_a < lo - 1e-9 || o.depth_b > hi + 1e-9) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "--depth-range %g:%g is outside the data's depths %g to %g m", o.depth_a,
                      o.depth_b, lo, hi);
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
      const double d =
          layers == 1 ? o.depth_a : o.depth_a + (o.depth_b - o.depth_a) * z / (layers - 1);
      Bracket b;
      (void)bracket(zd->coord, d, b);
      samples.push_back(b);
    } else {
      for (std::size_t k = 0; k < zd->len; ++k) {
        if (zd->coord[k] >= o.depth_a - 1e-9 && zd->coord[k] <= o.depth_b + 1e-9)
          samples.push_back(Bracket{k, k, 0.0});
      }
      if (samples.empty()) {
        Bracket b;
        (void)bracket(zd->coord, 0.5 * (o.depth_a + o.depth_b), b);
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

  // Local flat earth about the origin (cell [0, 0] centre).
  constexpr double kEarthRadius = 6371008.8;  // mean radius, m
  constexpr double kPi = 3.14159265358979323846;
  const double deg = 180.0 / kPi;
  const double coslat = std::cos(o.lat0 / deg);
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
      const double lat = o.lat0 + y * o.cell / kEarthRadius * deg;
      Bracket by;
      if (!bracket(yd.coord, lat, by)) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "grid row y = %d (latitude %.5f) is outside the data's latitudes", y, lat);
        nc.fail(buf);
      }
      for (std::int32_t x = 0; x < s.dims.width; ++x) {
        double lon = o.lon0 + x * o.cell / (kEarthRadius * coslat) * deg;
        if (lon360 && lon < 0.0) lon += 360.0;
        if (!lon360 && lon > 180.0) lon -= 360.0;
        Bracket bx;
        if (!bracket(xd.coord, lon, bx)) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "grid column x = %d (longitude %.5f) is outside the data's longitudes", x,
                        lon);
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
  std::snprintf(origin, sizeof origin, "origin %.6f, %.6f (cell [0, 0]), cell size %g m", o.lat0,
                o.lon0, o.cell);
  std::vector<std::string> comments = {
      "imported by auvplan current import from " + o.nc,
      std::string("u = ") + vars[0].name + ", v = " + vars[1].name +
          (vars.size() > 2 ? ", w = -" + vars[2].name + " (z down)" : ", w = 0"),
      origin,
      std::to_string(unknown) + " unknown cells (land or fill: zero current), " +
          std::to_string(partial) + " interpolated from fewer corners"};
  if (!write_current_file(o.out, g, comments)) throw ImportError(o.out + ": cannot write");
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

#endif  // AUVPLAN_HAVE_NETCDF

}  // namespace

int current_command(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "-h" || args[0] == "--help") {
    std::cout << kHelp;
    return args.empty() ? kExitUsage : 0;
  }
  if (args[0] != "import") {
    std::cerr << "auvplan current: unknown subcommand '" << args[0] << "'\n" << kHelp;
    return kExitUsage;
  }
#ifndef AUVPLAN_HAVE_NETCDF
  std::cerr << "auvplan current import: built without libnetcdf (install libnetcdf-dev)\n";
  return 3;
#else
  Options o;
  bool json = false;
  bool have_origin = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << kHelp;
      return 0;
    }
    if (a == "--json") {
      json = true;
      continue;
    }
    const bool takes = a == "--u" || a == "--v" || a == "--w" || a == "--time" ||
                       a == "--depth-range" || a == "--grid" || a == "--origin" ||
                       a == "--cell-size" || a == "-o";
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
      if (a == "--origin") ok = have_origin = parse_pair(v, ',', o.lat0, o.lon0);
      if (a == "--cell-size") ok = parse_number(v, o.cell) && o.cell > 0.0;
      if (!ok) {
        std::cerr << "auvplan current import: bad value for " << a << ": '" << v << "'\n";
        return a == "--depth-range" || a == "--time" ? 3 : kExitUsage;
      }
      continue;
    }
    if (!a.empty() && a[0] == '-') {
      std::cerr << "auvplan current import: unknown option " << a << "\n" << kHelp;
      return kExitUsage;
    }
    if (!o.nc.empty()) {
      std::cerr << "auvplan current import: one NetCDF file only\n";
      return kExitUsage;
    }
    o.nc = a;
  }
  if (o.nc.empty() || o.grid.empty() || o.out.empty() || !have_origin || o.cell <= 0.0) {
    std::cerr << "auvplan current import: need FILE.nc, --grid, --origin, --cell-size and -o\n"
              << kHelp;
    return kExitUsage;
  }
  if (std::fabs(o.lat0) >= 89.0) {
    std::cerr << "auvplan current import: --origin latitude must be within +-89 degrees\n";
    return 3;
  }
  try {
    const nlohmann::ordered_json j = import(o);
    if (json) {
      std::cout << json_text(j) << "\n";
    } else {
      std::cout << "wrote " << o.out << ": " << j["dims"][0] << " x " << j["dims"][1] << " x "
                << j["dims"][2] << " cells, " << j["unknown"]
                << " unknown (land or fill: zero current), max speed |(u, v, w)| " << j["max_speed"]
                << " m/s\n";
    }
    return 0;
  } catch (const ImportError& e) {
    std::cerr << e.what() << "\n";
    if (json) {
      nlohmann::ordered_json j = {{"status", "invalid_input"}, {"error", e.what()}};
      std::cout << json_text(j) << "\n";
    }
    return 3;
  }
#endif
}

}  // namespace auvplan::cli
