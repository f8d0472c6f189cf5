// `auvplan current import FILE.nc ...`: a CF-convention ocean-model current
// (HYCOM water_u/water_v, Copernicus uo/vo, or by standard_name) resampled
// onto a scenario's grid and written as a current field file
// (current_file.h). Method and policies: docs/tools.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "current_file.h"
#include "geo.h"
#include "import_common.h"
#include "netcdf_file.h"
#include "output.h"
#include "scenario.h"
#include "tool_commands.h"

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

#ifdef AUVPLAN_HAVE_NETCDF

struct Options : ImportArgs {  // `in` is the NetCDF file
  std::string u, v, w;
  bool have_time = false;
  double time = 0.0;
  bool have_depth = false;
  double depth_a = 0.0, depth_b = 0.0;
  std::string write_to;  ///< where import() writes (a temporary renamed to `out`)
};

nlohmann::ordered_json import(const Options& o) {
  // The georeference: the scenario's geo:, or --origin/--cell-size (which
  // must then agree with it).
  GeoRef geo;
  const Scenario s = import_grid(o, geo);
  const GeoFrame frame(geo);
  const bool geo_layers = s.dim == 3 && s.has_geo;  // layer depths from geo:
  NcFile nc(o.in);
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
      "imported by auvplan current import from " + o.in,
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
  const int code = parse_import_args(
      args, "auvplan current import", kCurrentImportHelp,
      {"--u", "--v", "--w", "--time", "--depth-range"},
      [&o](const std::string& a, const std::string& v) {
        if (a == "--u") o.u = v;
        if (a == "--v") o.v = v;
        if (a == "--w") o.w = v;
        if (a == "--time") o.have_time = parse_number(v, o.time);
        if (a == "--depth-range") o.have_depth = parse_pair(v, ':', o.depth_a, o.depth_b);
        const bool bad = (a == "--time" && !o.have_time) || (a == "--depth-range" && !o.have_depth);
        return bad ? 3 : 0;
      },
      o);
  if (code >= 0) return code;
  // Written to a temporary next to the output, renamed over it on success:
  // FIELD.txt is never left half-written, whatever happens to the parser.
  o.write_to = temp_output_path(o.out);
  const ImportResult r = commit_output(
      run_import_isolated(o.in, "NetCDF", o.limits, [&o] { return json_text(import(o)); }),
      o.write_to, o.out);
  return report_import(r, o.as_json, [&o](const nlohmann::ordered_json& j) {
    std::ostringstream line;
    line << "wrote " << o.out << ": " << j["dims"][0] << " x " << j["dims"][1] << " x "
         << j["dims"][2] << " cells, " << j["unknown"]
         << " unknown (land or fill: zero current), max speed |(u, v, w)| " << j["max_speed"]
         << " m/s";
    return line.str();
  });
#endif
}

}  // namespace auvplan::cli
