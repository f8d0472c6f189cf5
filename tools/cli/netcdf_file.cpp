#include "netcdf_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "netcdf_header_check.h"

#ifdef AUVPLAN_HAVE_NETCDF
#include <netcdf.h>
#endif

namespace auvplan::cli {

const char* const kSkipHeaderCheckEnv = "AUVPLAN_SKIP_NETCDF_HEADER_CHECK";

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

#ifdef AUVPLAN_HAVE_NETCDF

NcFile::NcFile(const std::string& path) : path_(path) {
  // libnetcdf trusts the counts of a classic header (huge allocations,
  // SIGFPE, name overflows): check it first (netcdf_header_check.h).
  if (!env_is(kSkipHeaderCheckEnv, "1")) {
    const NetcdfHeaderCheck h = check_netcdf_file(path);
    if (!h.ok) throw ImportError(path + ": " + h.field + ": " + h.reason);
  }
  const int st = nc_open(path.c_str(), NC_NOWRITE, &id_);
  if (st == NC_ENOMEM) throw MemoryLimitError(path + ": " + nc_strerror(st));
  if (st != NC_NOERR) throw ImportError(path + ": cannot open as NetCDF (" + nc_strerror(st) + ")");
}

NcFile::~NcFile() { (void)nc_close(id_); }

void NcFile::fail(const std::string& why) const { throw ImportError(path_ + ": " + why); }

void NcFile::check(int st, const std::string& what) const {
  if (st == NC_ENOMEM) throw MemoryLimitError(path_ + ": " + what + ": " + nc_strerror(st));
  if (st != NC_NOERR) fail(what + ": " + nc_strerror(st));
}

std::string NcFile::text_att(int var, const char* name) const {
  nc_type t = 0;
  std::size_t len = 0;
  if (nc_inq_att(id_, var, name, &t, &len) != NC_NOERR || t != NC_CHAR) return "";
  std::string s(len, '\0');
  if (nc_get_att_text(id_, var, name, s.data()) != NC_NOERR) return "";
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::vector<double> NcFile::num_att(int var, const char* name) const {
  nc_type t = 0;
  std::size_t len = 0;
  if (nc_inq_att(id_, var, name, &t, &len) != NC_NOERR || t == NC_CHAR || t == NC_STRING ||
      len == 0)
    return {};
  std::vector<double> v(len);
  if (nc_get_att_double(id_, var, name, v.data()) != NC_NOERR) return {};
  return v;
}

int NcFile::find(const std::string& key) const {
  int v = -1;
  if (nc_inq_varid(id_, key.c_str(), &v) == NC_NOERR) return v;
  int n = 0;
  check(nc_inq_nvars(id_, &n), "listing variables");
  for (int i = 0; i < n; ++i) {
    if (text_att(i, "standard_name") == key) return i;
  }
  return -1;
}

std::string NcFile::var_name(int v) const {
  char name[NC_MAX_NAME + 1] = {};
  check(nc_inq_varname(id_, v, name), "variable name");
  return name;
}

Var NcFile::read(int v) const {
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
        di.units = units;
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
    } else if (axis == "Z" || sn == "depth" || lower == "depth" || lower == "z" || lower == "lev") {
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
    if (bad) ++out.fill_count;
    x = bad ? std::numeric_limits<double>::quiet_NaN() : x * s + o;
  }
  return out;
}

#endif  // AUVPLAN_HAVE_NETCDF

}  // namespace auvplan::cli
