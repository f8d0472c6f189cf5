// `auvplan bathy import` on elevation grids generated here: NetCDF from CDL
// text (ncgen), GeoTIFF from an ESRI ASCII grid through the GDAL API (a
// tiny fixture writer; no gdal-bin). Every column is checked against a
// brute force: all samples tested against the cell's footprint, whose
// corners come from the independent tangent-plane reference
// (geo_reference.h); then the scenario loader's `obstacles: [{bathymetry:
// F}]` must block exactly the cells the rule says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "bathy_file.h"
#include "cli_runner.h"
#include "geo_reference.h"
#include "scenario.h"

#ifdef AUVPLAN_TEST_HAVE_GDAL
#include <cpl_conv.h>
#include <gdal.h>
#include <ogr_srs_api.h>
#endif

namespace auvplan::cli::test {
namespace bathy_import_test {  // this file's helpers (one unit with the folder's others in unity)
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr double kLat0 = 43.0;
constexpr double kLon0 = 5.0;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

bool have_ncgen() { return std::system("command -v ncgen >/dev/null 2>&1") == 0; }

fs::path dir() {
  const fs::path d = scratch_dir() / "bathy";
  fs::create_directories(d);
  return d;
}

// A generated elevation grid: samples at lon0 + i dlon, lat0 + j dlat.
struct Dem {
  double lon_start = 0.0, lat_start = 0.0, step = 0.0;
  int nx = 0, ny = 0;
  std::vector<double> z;  ///< z[i + nx j], NaN = nodata
  double lon(int i) const { return lon_start + i * step; }
  double lat(int j) const { return lat_start + j * step; }
};

// Random seabed between -80 and -5 m; `land` and `nodata` boxes of samples
// (i0, j0, i1, j1) set to +12 m and NaN.
Dem make_dem(unsigned seed, double step, int nx, int ny, std::vector<int> land = {},
             std::vector<int> nodata = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-80.0, -5.0);
  Dem d;
  d.step = step;
  d.nx = nx;
  d.ny = ny;
  // the origin sits a little inside the data's south-west corner
  d.lon_start = kLon0 - 1.3 * step - 0.0004;
  d.lat_start = kLat0 - 1.7 * step - 0.0004;
  d.z.resize(static_cast<std::size_t>(nx * ny));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      double v = std::round(u(rng) * 10.0) / 10.0;
      auto in = [&](const std::vector<int>& b) {
        return b.size() == 4 && i >= b[0] && j >= b[1] && i <= b[2] && j <= b[3];
      };
      if (in(land)) v = 12.0;
      if (in(nodata)) v = kNaN;
      d.z[static_cast<std::size_t>(i + nx * j)] = v;
    }
  }
  return d;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

fs::path write_nc(const std::string& name, const Dem& d, const std::string& var = "elevation",
                  const std::string& extra = " elevation:units = \"m\" ;") {
  std::string cdl = "netcdf " + name + " {\ndimensions:\n lat = " + std::to_string(d.ny) +
                    " ; lon = " + std::to_string(d.nx) +
                    " ;\nvariables:\n double lat(lat) ; lat:units = \"degrees_north\" ;\n"
                    " double lon(lon) ; lon:units = \"degrees_east\" ;\n float " +
                    var + "(lat, lon) ; " + var + ":_FillValue = -32767.f ;" + extra +
                    "\ndata:\n lat = ";
  for (int j = 0; j < d.ny; ++j) cdl += (j ? ", " : "") + num(d.lat(j));
  cdl += " ;\n lon = ";
  for (int i = 0; i < d.nx; ++i) cdl += (i ? ", " : "") + num(d.lon(i));
  cdl += " ;\n " + var + " = ";
  for (std::size_t k = 0; k < d.z.size(); ++k)
    cdl += (k ? ", " : "") + (std::isnan(d.z[k]) ? std::string("_") : num(d.z[k]));
  cdl += " ;\n}\n";
  const fs::path n = ncgen(dir(), name, cdl);
  EXPECT_FALSE(n.empty()) << "ncgen failed on " << name << ".cdl";
  return n;
}

#ifdef AUVPLAN_TEST_HAVE_GDAL
// The fixture writer: the grid as an ESRI ASCII grid (rows north first,
// pixel corners at xll/yll), copied to GeoTIFF by GDAL with WGS84 set.
fs::path write_tif(const std::string& name, const Dem& d, bool with_crs = true) {
  const fs::path asc = dir() / (name + ".asc");
  std::string t = "ncols " + std::to_string(d.nx) + "\nnrows " + std::to_string(d.ny) +
                  "\nxllcorner " + num(d.lon_start - 0.5 * d.step) + "\nyllcorner " +
                  num(d.lat_start - 0.5 * d.step) + "\ncellsize " + num(d.step) +
                  "\nNODATA_value -9999\n";
  for (int j = d.ny - 1; j >= 0; --j) {
    for (int i = 0; i < d.nx; ++i) {
      const double v = d.z[static_cast<std::size_t>(i + d.nx * j)];
      t += (i ? " " : "") + (std::isnan(v) ? std::string("-9999") : num(v));
    }
    t += "\n";
  }
  write_text(asc, t);
  GDALAllRegister();
  const fs::path tif = dir() / (name + ".tif");
  GDALDatasetH src = GDALOpen(asc.c_str(), GA_ReadOnly);
  EXPECT_NE(src, nullptr) << asc;
  if (src == nullptr) return tif;
  GDALDatasetH dst = GDALCreateCopy(GDALGetDriverByName("GTiff"), tif.c_str(), src, FALSE, nullptr,
                                    nullptr, nullptr);
  EXPECT_NE(dst, nullptr) << tif;
  if (dst != nullptr && with_crs) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    OSRSetWellKnownGeogCS(srs, "WGS84");
    char* wkt = nullptr;
    OSRExportToWkt(srs, &wkt);
    GDALSetProjection(dst, wkt);
    CPLFree(wkt);
    OSRDestroySpatialReference(srs);
  }
  if (dst != nullptr) GDALClose(dst);
  GDALClose(src);
  return tif;
}
#endif

// What the brute force expects of one column.
struct Expect {
  double top = -std::numeric_limits<double>::infinity();  ///< shallowest valid sample
  std::size_t missing = 0;                                ///< nodata samples used
  bool known() const { return !std::isinf(top); }
};

// Every sample against the footprint's lat/lon box, axis by axis; along an
// axis with no sample inside, the two samples around the centre.
// O(samples) per column.
Expect brute_column(const Dem& d, double cell, int x, int y) {
  double lon_lo = 1e9, lon_hi = -1e9, lat_lo = 1e9, lat_hi = -1e9;
  for (int c = 0; c < 4; ++c) {
    double lat = 0.0;
    double lon = 0.0;
    reference_geodetic(kLat0, kLon0, (x - 0.5 + (c & 1)) * cell, (y - 0.5 + (c >> 1)) * cell, lat,
                       lon);
    lon_lo = std::min(lon_lo, lon);
    lon_hi = std::max(lon_hi, lon);
    lat_lo = std::min(lat_lo, lat);
    lat_hi = std::max(lat_hi, lat);
  }
  double clat = 0.0;
  double clon = 0.0;
  reference_geodetic(kLat0, kLon0, x * cell, y * cell, clat, clon);
  std::vector<int> is;
  std::vector<int> js;
  for (int i = 0; i < d.nx; ++i)
    if (d.lon(i) >= lon_lo && d.lon(i) <= lon_hi) is.push_back(i);
  for (int j = 0; j < d.ny; ++j)
    if (d.lat(j) >= lat_lo && d.lat(j) <= lat_hi) js.push_back(j);
  if (is.empty()) {
    for (int i = 0; i + 1 < d.nx; ++i)
      if (d.lon(i) <= clon && d.lon(i + 1) > clon) is = {i, i + 1};
  }
  if (js.empty()) {
    for (int j = 0; j + 1 < d.ny; ++j)
      if (d.lat(j) <= clat && d.lat(j + 1) > clat) js = {j, j + 1};
  }
  std::vector<std::pair<int, int>> used;
  for (const int j : js)
    for (const int i : is) used.emplace_back(i, j);
  Expect e;
  for (const auto& [i, j] : used) {
    const double v = d.z[static_cast<std::size_t>(i + d.nx * j)];
    if (std::isnan(v)) {
      ++e.missing;
    } else {
      e.top = std::max(e.top, v);
    }
  }
  return e;
}

// The rule: FROM for one column with layer depths `depth`.
int expected_from(const Expect& e, const std::vector<double>& depth, double clearance,
                  bool nodata_blocked) {
  const int layers = static_cast<int>(depth.size());
  if (!e.known()) return nodata_blocked ? 0 : layers;
  if (e.top >= 0.0) return 0;
  for (int z = 0; z < layers; ++z)
    if (depth[static_cast<std::size_t>(z)] + clearance > -e.top) return z;
  return layers;
}

struct Case {
  std::string name;
  Dem dem;
  bool tif = false;
  int w = 0, h = 0, layers = 1;  ///< layers 1: a 2D grid
  double cell = 100.0;
  double depth_step = 4.0, z0 = 2.0;  ///< 3D layers (geo:); 2D: the vehicle depth is z0
  double clearance = 0.0;
  bool nodata_free = false;
};

fs::path grid_file(const Case& c) {
  std::string g = c.layers == 1
                      ? "grid: {size: [" + std::to_string(c.w) + ", " + std::to_string(c.h) + "]}\n"
                      : "grid: {size: [" + std::to_string(c.w) + ", " + std::to_string(c.h) + ", " +
                            std::to_string(c.layers) + "]}\n";
  g += "geo: {origin: [" + num(kLat0) + ", " + num(kLon0) + "], cell_size: " + num(c.cell) +
       ", depth_step: " + num(c.depth_step) + ", z0_depth: " + num(c.z0) + "}\n";
  const fs::path p = dir() / (c.name + "_grid.yaml");
  write_text(p, g + (c.layers == 1 ? "start: [0, 0]\ngoal: [1, 0]\n"
                                   : "start: [0, 0, 0]\ngoal: [1, 0, 0]\n"));
  return p;
}

// Imports, checks every column and every cell against the brute force,
// and returns the summary.
json run_case(const Case& c) {
  const fs::path input = c.tif ?
#ifdef AUVPLAN_TEST_HAVE_GDAL
                               write_tif(c.name, c.dem)
#else
                               fs::path()
#endif
                               : write_nc(c.name, c.dem);
  const fs::path grid = grid_file(c);
  const fs::path out = dir() / (c.name + "_bathy.txt");
  std::vector<std::string> args = {
      "bathy", "import",     input.string(), "--grid",      grid.string(),
      "-o",    out.string(), "--json",       "--clearance", num(c.clearance)};
  if (c.nodata_free) {
    args.push_back("--nodata");
    args.push_back("free");
  }
  const Outcome o = run_cli(args);
  EXPECT_EQ(o.code, 0) << c.name << ": " << o.err;
  if (o.code != 0) return json();
  json j = json::parse(o.out);
  BathyGrid g;
  std::string error;
  EXPECT_TRUE(read_bathy_file(out.string(), g, error)) << error;
  EXPECT_EQ(g.dims.width, c.w);
  EXPECT_EQ(g.dims.height, c.h);
  EXPECT_EQ(g.dims.depth, c.layers);
  std::vector<double> depth;
  for (int z = 0; z < c.layers; ++z) depth.push_back(c.z0 + (c.layers == 1 ? 0 : z * c.depth_step));
  std::size_t dropped = 0, unknown = 0, land = 0;
  std::set<std::tuple<int, int, int>> blocked;
  for (int y = 0; y < c.h; ++y) {
    for (int x = 0; x < c.w; ++x) {
      const Expect e = brute_column(c.dem, c.cell, x, y);
      dropped += e.missing;
      unknown += e.known() ? 0 : 1;
      land += e.known() && e.top >= 0.0 ? 1 : 0;
      const std::size_t k = static_cast<std::size_t>(x + c.w * y);
      const int from = expected_from(e, depth, c.clearance, !c.nodata_free);
      EXPECT_EQ(g.from[k], from) << c.name << " column [" << x << ", " << y << "] top " << e.top;
      if (e.known()) {
        EXPECT_NEAR(g.seabed[k], -e.top, 1e-3) << c.name << " [" << x << ", " << y << "]";
      } else {
        EXPECT_TRUE(std::isnan(g.seabed[k])) << c.name << " [" << x << ", " << y << "]";
      }
      for (int z = from; z < c.layers; ++z) blocked.emplace(x, y, z);
    }
  }
  EXPECT_EQ(j["nodata_dropped"].get<std::size_t>(), dropped) << c.name;
  EXPECT_EQ(j["unknown"].get<std::size_t>(), unknown) << c.name;
  EXPECT_EQ(j["land"].get<std::size_t>(), land) << c.name;
  EXPECT_EQ(j["blocked_cells"].get<std::size_t>(), blocked.size()) << c.name;

  // The scenario loader turns the file into exactly these obstacle cells
  // (start and goal on two free cells of layer 0, r_min 0).
  std::vector<std::string> free_cells;
  for (int y = 0; y < c.h && free_cells.size() < 2; ++y)
    for (int x = 0; x < c.w && free_cells.size() < 2; ++x)
      if (blocked.count({x, y, 0}) == 0)
        free_cells.push_back("[" + std::to_string(x) + ", " + std::to_string(y) +
                             (c.layers == 1 ? "]" : ", 0]"));
  if (free_cells.size() < 2) {
    ADD_FAILURE() << c.name << ": the fixture leaves fewer than 2 free cells in layer 0";
    return j;
  }
  std::string text = read_text(grid);
  text = text.substr(0, text.find("start:"));
  text +=
      "start: " + free_cells[0] + "\ngoal: " + free_cells[1] +
      "\ncost: {obstacle: {r_min: 0}}\nobstacles:\n  - {bathymetry: " + out.filename().string() +
      "}\n";
  const fs::path scen = dir() / (c.name + "_scenario.yaml");
  write_text(scen, text);
  std::set<std::tuple<int, int, int>> loaded;
  try {
    const Scenario s = load_scenario(scen.string());
    for (const Box& b : s.obstacles)
      for (int z = b.lo.z; z <= b.hi.z; ++z)
        for (int y = b.lo.y; y <= b.hi.y; ++y)
          for (int x = b.lo.x; x <= b.hi.x; ++x) loaded.emplace(x, y, z);
    EXPECT_TRUE(s.seabed != nullptr);
  } catch (const ScenarioError& e) {
    ADD_FAILURE() << e.what();
  }
  EXPECT_EQ(loaded, blocked) << c.name;
  return j;
}

TEST(BathyImport, ThreeDimensionalMatchesBruteForce) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  for (unsigned seed = 1; seed <= 4; ++seed) {
    Case c;
    c.name = "b3d_" + std::to_string(seed);
    c.dem = make_dem(seed, 0.00031 + 0.00004 * seed, 48, 40);
    c.w = 11 + static_cast<int>(seed);
    c.h = 9;
    c.layers = 16;
    c.depth_step = 5.0;
    c.clearance = 0.5 * (seed - 1);
    const json j = run_case(c);
    EXPECT_GT(j.value("blocked_cells", 0), 0) << c.name;
  }
}

TEST(BathyImport, TwoDimensionalAtDepthAndCoarseData) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Case c;
    c.name = "b2d_" + std::to_string(seed);
    c.dem = make_dem(seed + 10, 0.0004, 48, 40);
    c.w = 14;
    c.h = 12;
    c.z0 = 1.0 + 2.0 * seed;  // the vehicle depth
    c.clearance = 1.0;
    run_case(c);
  }
  // Data coarser than the cells: the 2 x 2 samples around each centre.
  Case c;
  c.name = "b2d_coarse";
  c.dem = make_dem(7, 0.004, 10, 10);
  c.w = 20;
  c.h = 20;
  c.cell = 120.0;
  c.z0 = 10.0;
  run_case(c);
}

TEST(BathyImport, LandAndNodataAreReported) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  Case c;
  c.name = "land_nodata";
  c.dem = make_dem(3, 0.0004, 40, 36, {4, 4, 12, 10}, {20, 14, 30, 22});
  c.w = 12;
  c.h = 12;
  c.layers = 8;
  const json j = run_case(c);
  EXPECT_GT(j.value("land", 0), 0);
  EXPECT_GT(j.value("unknown", 0), 0);
  EXPECT_GT(j.value("nodata_dropped", 0), 0);
  EXPECT_GT(j.value("partial", 0), 0);
  c.name = "land_nodata_free";
  c.nodata_free = true;
  run_case(c);
}

TEST(BathyImport, GeoTiffMatchesBruteForce) {
#ifndef AUVPLAN_TEST_HAVE_GDAL
  GTEST_SKIP() << "SKIPPED: built without GDAL (libgdal-dev): no GeoTIFF import to test";
#else
  for (unsigned seed = 1; seed <= 2; ++seed) {
    Case c;
    c.name = "tif_" + std::to_string(seed);
    c.tif = true;
    c.dem = make_dem(seed + 20, 0.0004, 40, 36, {30, 2, 36, 8}, {2, 20, 8, 30});
    c.w = 12;
    c.h = 12;
    c.layers = seed == 1 ? 1 : 10;
    c.z0 = seed == 1 ? 30.0 : 2.0;
    c.clearance = 1.0;
    const json j = run_case(c);
    EXPECT_EQ(j.value("format", ""), "GeoTIFF");
    EXPECT_GT(j.value("land", 0), 0);
    EXPECT_GT(j.value("nodata_dropped", 0), 0);
  }
#endif
}

// Every refusal names the file, the field or variable, and the reason;
// exit 3, no output left.
TEST(BathyImport, BadInputNamesFileAndField) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  Case c;
  c.name = "bad";
  c.w = 8;
  c.h = 8;
  const fs::path grid = grid_file(c);
  const Dem d = make_dem(5, 0.0004, 30, 30);
  const fs::path out = dir() / "bad_out.txt";
  const fs::path text = dir() / "not_a_grid.nc";
  write_text(text, "hello\n");
  Dem tiny = make_dem(5, 0.0004, 4, 4);
  Dem flat = d;
  flat.step = 0.0;  // every coordinate equal: not monotonic
  struct Bad {
    fs::path file;
    std::vector<std::string> extra;
    std::string field, reason;
  };
  const std::vector<Bad> bad = {
      {text, {}, "(file)", "neither NetCDF"},
      {dir() / "missing.nc", {}, "(file)", "cannot open"},
      {write_nc("bad_units", d, "elevation", " elevation:units = \"ft\" ;"),
       {},
       "elevation: units",
       "not metres"},
      {write_nc("bad_name", d, "topo_x", " topo_x:units = \"m\" ;"),
       {},
       "no elevation variable",
       "give --var"},
      {write_nc("bad_var", d), {"--var", "depth"}, "--var", "no variable named 'depth'"},
      {write_nc("bad_small", tiny), {}, "lon: grid cell [", "outside the data"},
      {write_nc("bad_flat", flat), {}, "lon: coordinate", "not strictly monotonic"},
  };
  for (const Bad& b : bad) {
    std::vector<std::string> args = {"bathy",       "import", b.file.string(), "--grid",
                                     grid.string(), "-o",     out.string()};
    args.insert(args.end(), b.extra.begin(), b.extra.end());
    const Outcome o = run_cli(args);
    EXPECT_EQ(o.code, 3) << b.file << ": " << o.err;
    EXPECT_EQ(o.err.rfind(b.file.string() + ": ", 0), 0U) << o.err;
    EXPECT_NE(o.err.find(b.field), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(b.reason), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out)) << b.file;
  }
  // The grid scenario's problems name it and its field.
  const fs::path nc = write_nc("bad_ok", d);
  const fs::path nogeo = dir() / "nogeo.yaml";
  write_text(nogeo, "grid: {size: [4, 4]}\nstart: [0, 0]\ngoal: [1, 0]\n");
  Outcome o =
      run_cli({"bathy", "import", nc.string(), "--grid", nogeo.string(), "-o", out.string()});
  EXPECT_EQ(o.code, 3);
  EXPECT_NE(o.err.find(nogeo.string() + ": geo: missing"), std::string::npos) << o.err;
#ifdef AUVPLAN_TEST_HAVE_GDAL
  const fs::path no_crs = write_tif("bad_nocrs", d, false);
  o = run_cli({"bathy", "import", no_crs.string(), "--grid", grid.string(), "-o", out.string()});
  EXPECT_EQ(o.code, 3) << o.err;
  EXPECT_EQ(o.err.rfind(no_crs.string() + ": CRS: missing", 0), 0U) << o.err;
  const fs::path tif = write_tif("bad_var_tif", d);
  o = run_cli(
      {"bathy", "import", tif.string(), "--grid", grid.string(), "-o", out.string(), "--var", "z"});
  EXPECT_EQ(o.code, 3);
  EXPECT_NE(o.err.find("--var: " + tif.string() + " is a GeoTIFF"), std::string::npos) << o.err;
#else
  const fs::path tif = dir() / "fake.tif";
  write_text(tif, std::string("II*\0", 4) + "rest");
  o = run_cli({"bathy", "import", tif.string(), "--grid", grid.string(), "-o", out.string()});
  EXPECT_EQ(o.code, 3);
  EXPECT_NE(o.err.find(tif.string() + ": GeoTIFF: auvplan was built without GDAL"),
            std::string::npos)
      << o.err;
#endif
  EXPECT_FALSE(fs::exists(out));
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// Files left in `d` (sorted).
std::vector<std::string> listing(const fs::path& d) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(d)) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

// The kept libnetcdf crash inputs (tests/fuzz/regressions/current_import),
// header check off: exit 3 from the sandbox, the old output untouched, no
// temporary left. And a crash injected into the GDAL path.
TEST(BathyImportHostile, CrashInputsGiveExitThreeAndNoPartialOutput) {
  if (kSanitized) GTEST_SKIP() << "the import runs in-process under a sanitizer";
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  Case c;
  c.name = "hostile";
  c.w = 4;
  c.h = 4;
  const fs::path grid = grid_file(c);
  const fs::path outdir = dir() / "hostile_out";
  fs::create_directories(outdir);
  const fs::path out = outdir / "bathy.txt";
  write_text(out, "old\n");
  const fs::path regress = fs::path(AUVPLAN_SOURCE_DIR) / "tests/fuzz/regressions/current_import";
  ::setenv("AUVPLAN_SKIP_NETCDF_HEADER_CHECK", "1", 1);
  int replayed = 0;
  for (const auto& e : fs::directory_iterator(regress)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("libnetcdf_", 0) != 0) continue;
    const std::string bytes = read_text(e.path());
    ASSERT_FALSE(bytes.empty()) << name;
    const fs::path nc = dir() / (name + ".nc");
    write_text(nc, bytes.substr(1));  // byte 0 selects the fuzz target's mode
    const Outcome o = run_cli({"bathy", "import", nc.string(), "--grid", grid.string(), "-o",
                               out.string(), "--max-memory", "256", "--max-cpu", "5"});
    ++replayed;
    EXPECT_EQ(o.code, 3) << name << ": " << o.err;
    EXPECT_EQ(o.err.rfind(nc.string() + ": ", 0), 0U) << o.err;
    const bool crashed = o.err.find("the NetCDF parser crashed: signal ") != std::string::npos;
    const bool memory = o.err.find("MB memory limit") != std::string::npos;
    EXPECT_TRUE(crashed || memory) << name << ": " << o.err;
    EXPECT_EQ(listing(outdir), std::vector<std::string>{"bathy.txt"}) << name;
    EXPECT_EQ(read_text(out), "old\n") << name;
  }
  ::unsetenv("AUVPLAN_SKIP_NETCDF_HEADER_CHECK");
  EXPECT_GE(replayed, 3);
#ifdef AUVPLAN_TEST_HAVE_GDAL
  const fs::path tif = write_tif("hostile_tif", make_dem(9, 0.0004, 20, 20));
  ::setenv("AUVPLAN_TEST_IMPORT_FAULT", "abort", 1);
  const Outcome o =
      run_cli({"bathy", "import", tif.string(), "--grid", grid.string(), "-o", out.string()});
  ::unsetenv("AUVPLAN_TEST_IMPORT_FAULT");
  EXPECT_EQ(o.code, 3) << o.err;
  EXPECT_NE(o.err.find(tif.string() + ": the GeoTIFF (GDAL) parser crashed: signal 6 (SIGABRT"),
            std::string::npos)
      << o.err;
  EXPECT_EQ(listing(outdir), std::vector<std::string>{"bathy.txt"});
  EXPECT_EQ(read_text(out), "old\n");
#endif
}

// The loader's checks of a bathymetry file: file and field named.
TEST(BathyFile, LoaderChecks) {
  const fs::path d = dir() / "loader";
  fs::create_directories(d);
  const std::string head =
      "grid: {size: [3, 2]}\ngeo: {origin: [43, 5], cell_size: 50}\nstart: [0, 0]\ngoal: [2, 1]\n"
      "obstacles:\n  - {bathymetry: b.txt}\n";
  write_text(d / "s.yaml", head);
  auto error_with = [&](const std::string& file) {
    write_text(d / "b.txt", file);
    try {
      (void)load_scenario((d / "s.yaml").string());
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  const std::string ok_body = "dims 3 2 1\nframe 43 5 50\n10 1\n10 1\nnan 0\n-3 0\n10 1\n10 1\n";
  EXPECT_EQ(error_with("auvplan-bathymetry 1\n" + ok_body), "(loaded)");
  const std::string where = (d / "s.yaml").string() + ": obstacles[0].bathymetry: b.txt: ";
  EXPECT_EQ(error_with("auvplan-bathymetry 2\n"),
            where + "line 1: expected 'auvplan-bathymetry 1'");
  EXPECT_EQ(error_with("auvplan-bathymetry 1\ndims 4 2 1\n" + ok_body.substr(11) + "1 1\n1 1\n"),
            where + "dims 4 x 2 x 1 but grid.size is 3 x 2 (depth 1 for 2D)");
  EXPECT_EQ(error_with("auvplan-bathymetry 1\ndims 3 2 1\nframe 43 5 60\n" + ok_body.substr(25)),
            where +
                "frame 43, 5, 60 m differs from geo: (origin, cell_size): imported for "
                "another grid");
  EXPECT_EQ(error_with("auvplan-bathymetry 1\ndims 3 2 1\n10 1\n10 x\n"),
            where + "line 4: expected 'SEABED FROM' (metres or nan, a layer index)");
  EXPECT_EQ(error_with("auvplan-bathymetry 1\ndims 3 2 1\n10 2\n"),
            where + "line 3: FROM 2 is outside 0..1");
  EXPECT_EQ(error_with("auvplan-bathymetry 1\ndims 3 2 1\n10 1\n"),
            where + "has 1 column lines, dims need 6");
  EXPECT_EQ(error_with("auvplan-bathymetry 1\ndims 60000 60000 1\n"),
            where + "line 2: dims 60000 x 60000 need more column lines than the file can hold");
}

}  // namespace
}  // namespace bathy_import_test
}  // namespace auvplan::cli::test
