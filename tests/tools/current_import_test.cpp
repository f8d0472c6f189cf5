// `auvplan current import` on NetCDF fixtures made here from CDL text with
// ncgen (netcdf-bin), and the scenario loader's `current: {file: ...}`.
// Expected values are computed from the fixture formulas and the WGS84
// tangent plane through an independent GeographicLib construction
// (geo_reference.h), not from the importer.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "geo_reference.h"
#include "nc_fixtures.h"

namespace auvplan::cli::test {
namespace current_import_test {  // this file's helpers: one unit with the folder's other tests in
                                 // unity builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;
constexpr double kEarthRadius = 6371008.8;

bool have_ncgen() {
  return std::system("ncgen -version >/dev/null 2>&1") == 0 ||
         std::system("command -v ncgen >/dev/null 2>&1") == 0;
}

fs::path dir() {
  const fs::path d = scratch_dir() / "nc";
  fs::create_directories(d);
  return d;
}

// Writes NAME.cdl and runs ncgen; returns the .nc path.
fs::path make_nc(const std::string& name, const std::string& cdl) {
  const fs::path n = ncgen(dir(), name, cdl);
  EXPECT_FALSE(n.empty()) << "ncgen failed on " << name << ".cdl";
  return n;
}

fs::path scenario(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  write_text(p, text);
  return p;
}

// Reads a current field file: dims and u v w per cell.
struct Field {
  int w = 0, h = 0, d = 0;
  std::vector<double> u, v, z;
};
Field read_field(const fs::path& p) {
  Field f;
  std::istringstream in(read_text(p));
  std::string line;
  bool dims = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line == "auvplan-current 1") continue;
    std::istringstream s(line);
    if (!dims) {
      std::string word;
      s >> word >> f.w >> f.h >> f.d;
      EXPECT_EQ(word, "dims");
      dims = true;
      continue;
    }
    double a = 0, b = 0, c = 0;
    s >> a >> b >> c;
    f.u.push_back(a);
    f.v.push_back(b);
    f.z.push_back(c);
  }
  return f;
}

const double kLatStep = 0.02;

// Where cell (x, y) is (origin 10 N, 20 E), by the reference tangent plane.
double lat_of(int x, int y, double cell) {
  double lat = 0.0;
  double lon = 0.0;
  reference_geodetic(10.0, 20.0, x * cell, y * cell, lat, lon);
  return lat;
}
double lon_of(int x, int y, double cell) {
  double lat = 0.0;
  double lon = 0.0;
  reference_geodetic(10.0, 20.0, x * cell, y * cell, lat, lon);
  return lon;
}
// The flat-earth projection the importer used before the tangent plane
// (mean radius 6371008.8 m), for the bound on the change.
double old_lat_of(int y, double cell) { return 10.0 + y * cell / kEarthRadius * 180.0 / kPi; }
double old_lon_of(int x, double cell) {
  return 20.0 + x * cell / (kEarthRadius * std::cos(10.0 * kPi / 180.0)) * 180.0 / kPi;
}

TEST(CurrentImport, Packed2dByStandardNameDepthMean) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  const fs::path nc = make_nc("a", cdl_a());
  const fs::path grid = scenario("g2.yaml", "grid: {size: [4, 3]}\nstart: [0, 0]\ngoal: [3, 2]\n");
  const fs::path out = dir() / "a2.txt";
  const Outcome o = run_cli({"current", "import", nc.string(), "--grid", grid.string(), "--origin",
                             "10,20", "--cell-size", "2000", "--time", "0", "--depth-range", "0:10",
                             "-o", out.string(), "--json"});
  ASSERT_EQ(o.code, 0) << o.err;
  const json j = json::parse(o.out);
  EXPECT_EQ(j["unknown"], 0);
  EXPECT_EQ(j["u"], "uo");
  const Field f = read_field(out);
  ASSERT_EQ(f.w, 4);
  ASSERT_EQ(f.h, 3);
  ASSERT_EQ(f.d, 1);
  ASSERT_EQ(f.u.size(), 12U);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const std::size_t i = static_cast<std::size_t>(x + 4 * y);
      // bilinear of a linear function is exact; mean of depth levels 0 and 1
      const double fi = (lon_of(x, y, 2000) - 20.0) / kLatStep;
      const double fj = std::max(0.0, (lat_of(x, y, 2000) - 10.0) / kLatStep);  // edge: clamped
      const double u = (1000 + 100 * fj + 10 * fi + 0.5) * 0.0005;
      EXPECT_NEAR(f.u[i], u, 2e-5) << x << "," << y;
      EXPECT_NEAR(f.v[i], 0.1 + 0.002 * 2.5, 1e-6) << x << "," << y;
      EXPECT_EQ(f.z[i], 0.0);
    }
  }
  // a scenario using it plans, and sees the current (energy differs from L)
  const fs::path sc = scenario("use2.yaml",
                               "grid: {size: [4, 3]}\nstart: [0, 0]\ngoal: [3, 2]\n"
                               "cost: {current: {model: energy}}\ncurrent: {file: a2.txt}\n");
  const Outcome p = run_cli({"plan", sc.string(), "--json"});
  ASSERT_EQ(p.code, 0) << p.err;
  const json r = json::parse(p.out);
  EXPECT_LT(r["executed"]["metrics"]["energy"].get<double>(),
            r["executed"]["metrics"]["L"].get<double>());  // downstream-ish
}

TEST(CurrentImport, Trilinear3dLayers) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  const fs::path nc = make_nc("a3", cdl_a());
  const fs::path grid =
      scenario("g3.yaml", "grid: {size: [3, 2, 5]}\nstart: [0, 0, 0]\ngoal: [2, 1, 4]\n");
  const fs::path out = dir() / "a3.txt";
  const Outcome o =
      run_cli({"current", "import", nc.string(), "--u", "eastward_sea_water_velocity", "--v", "vo",
               "--grid", grid.string(), "--origin", "10,20", "--cell-size", "1500", "--time", "0",
               "--depth-range", "0:20", "-o", out.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("0 unknown"), std::string::npos) << o.out;
  // The text names the speed as a speed (the JSON's max_speed), with its value.
  const Outcome oj = run_cli(
      {"current",       "import",      nc.string(), "--u",         "eastward_sea_water_velocity",
       "--v",           "vo",          "--grid",    grid.string(), "--origin",
       "10,20",         "--cell-size", "1500",      "--time",      "0",
       "--depth-range", "0:20",        "-o",        out.string(),  "--json"});
  ASSERT_EQ(oj.code, 0) << oj.err;
  const std::string label = "max speed |(u, v, w)| ";
  const std::size_t at = o.out.find(label);
  ASSERT_NE(at, std::string::npos) << o.out;
  EXPECT_EQ(o.out.find("max |w|"), std::string::npos) << o.out;
  EXPECT_NEAR(std::stod(o.out.substr(at + label.size())),
              json::parse(oj.out)["max_speed"].get<double>(), 1e-9);
  const Field f = read_field(out);
  ASSERT_EQ(f.d, 5);
  ASSERT_EQ(f.u.size(), 30U);
  for (int z = 0; z < 5; ++z) {
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 3; ++x) {
        const std::size_t i = static_cast<std::size_t>(x + 3 * (y + 2 * z));
        const double fi = (lon_of(x, y, 1500) - 20.0) / kLatStep;
        const double fj = std::max(0.0, (lat_of(x, y, 1500) - 10.0) / kLatStep);
        const double fk = z * 5.0 / 10.0;  // layer depth 5 z m, levels every 10 m
        EXPECT_NEAR(f.u[i], (1000 + 100 * fj + 10 * fi + fk) * 0.0005, 1e-5) << x << y << z;
        EXPECT_NEAR(f.v[i], 0.1 + 0.002 * 5 * fk, 1e-6);
        EXPECT_EQ(f.z[i], 0.0);  // no w variable
      }
    }
  }
}

// With geo: in the grid scenario the frame (and, in 3D, the layer depths)
// come from it: the same field as with the options; options that disagree
// with it, or no frame at all, are refused.
TEST(CurrentImport, FrameFromTheScenarioGeo) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  const fs::path nc = make_nc("ageo", cdl_a());
  const fs::path plain =
      scenario("g3plain.yaml", "grid: {size: [3, 2, 5]}\nstart: [0, 0, 0]\ngoal: [2, 1, 4]\n");
  const fs::path geo = scenario("g3geo.yaml",
                                "grid: {size: [3, 2, 5]}\nstart: [0, 0, 0]\ngoal: [2, 1, 4]\n"
                                "geo: {origin: [10, 20], cell_size: 1500, depth_step: 5}\n");
  const fs::path by_options = dir() / "ageo_options.txt";
  const fs::path by_geo = dir() / "ageo_geo.txt";
  Outcome o = run_cli({"current", "import", nc.string(), "--grid", plain.string(), "--origin",
                       "10,20", "--cell-size", "1500", "--time", "0", "--depth-range", "0:20", "-o",
                       by_options.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  o = run_cli({"current", "import", nc.string(), "--grid", geo.string(), "--time", "0", "-o",
               by_geo.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const Field a = read_field(by_options);
  const Field b = read_field(by_geo);
  ASSERT_EQ(a.u.size(), 30U);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
  // agreeing options are accepted, disagreeing ones refused
  o = run_cli({"current", "import", nc.string(), "--grid", geo.string(), "--origin", "10,20",
               "--cell-size", "1500", "--depth-range", "0:20", "--time", "0", "-o",
               by_geo.string()});
  EXPECT_EQ(o.code, 0) << o.err;
  struct Case {
    std::vector<std::string> opts;
    std::string grid;
    const char* message;
  };
  const std::vector<Case> cases = {
      {{"--origin", "10,20.01"}, geo.string(), "g3geo.yaml: geo: --origin differs"},
      {{"--cell-size", "1000"}, geo.string(), "g3geo.yaml: geo: --cell-size differs"},
      {{"--depth-range", "0:30"},
       geo.string(),
       "g3geo.yaml: geo: --depth-range 0:30 differs from the layers' depths 0:20"},
      {{"--depth-range", "0:20"}, plain.string(), "g3plain.yaml: geo: missing: give --origin"},
      {{"--origin", "10,20", "--cell-size", "250000", "--depth-range", "0:20"},
       plain.string(),
       "--cell-size: the grid reaches 559.017 km"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"current", "import", nc.string(),
                                     "--grid",  c.grid,   "--time",
                                     "0",       "-o",     (dir() / "never.txt").string()};
    args.insert(args.end(), c.opts.begin(), c.opts.end());
    const Outcome r = run_cli(args);
    EXPECT_EQ(r.code, 3) << c.message << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir() / "never.txt"));
}

// The change from the flat-earth projection (mean radius, before the
// tangent plane) is the projection error only: cell positions move by at
// most B(d) = 0.006 d + d^2 (1 + |tan lat0|) / R metres at distance d from
// the origin (radii of curvature within 0.6 % of the mean radius; the
// plane's curvature), so an imported value moves by at most |grad u| B(d).
TEST(CurrentImport, ProjectionChangeIsBounded) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  const fs::path nc = make_nc("abound", cdl_a());
  const int w = 17;
  const int h = 13;
  const double cell = 500.0;
  const fs::path grid =
      scenario("gbound.yaml", "grid: {size: [17, 13]}\nstart: [0, 0]\ngoal: [16, 12]\n");
  const fs::path out = dir() / "abound.txt";
  const Outcome o =
      run_cli({"current", "import", nc.string(), "--grid", grid.string(), "--origin", "10,20",
               "--cell-size", "500", "--time", "0", "--depth-range", "0:10", "-o", out.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  const Field f = read_field(out);
  ASSERT_EQ(f.u.size(), static_cast<std::size_t>(w * h));
  // u = (1000 + 100 j + 10 i + 0.5) 0.0005 with j, i in steps of 0.02 degrees
  const double du_dlat = 100 * 0.0005 / kLatStep;  // per degree
  const double du_dlon = 10 * 0.0005 / kLatStep;
  const double tan0 = std::tan(10.0 * kPi / 180.0);
  double worst_move = 0.0;  // metres, and as a fraction of the bound
  double worst_ratio = 0.0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double lat = lat_of(x, y, cell);
      const double lon = lon_of(x, y, cell);
      const double old_lat = old_lat_of(y, cell);
      const double old_lon = old_lon_of(x, cell);
      const double d = std::hypot(x * cell, y * cell);
      const double bound = 0.006 * d + d * d * (1.0 + tan0) / kEarthRadius + 1e-6;  // + rounding
      const double moved = small_distance_m(lat, lon, old_lat, old_lon);
      EXPECT_LE(moved, bound) << x << "," << y;
      worst_move = std::max(worst_move, moved);
      if (d > 0.0) worst_ratio = std::max(worst_ratio, moved / bound);
      const std::size_t i = static_cast<std::size_t>(x + w * y);
      const double old_u = (1000 + 100 * std::max(0.0, (old_lat - 10.0) / kLatStep) +
                            10 * (old_lon - 20.0) / kLatStep + 0.5) *
                           0.0005;
      const double value_bound =
          du_dlat * std::fabs(lat - old_lat) + du_dlon * std::fabs(lon - old_lon);
      EXPECT_LE(std::fabs(f.u[i] - old_u), value_bound + 2e-5) << x << "," << y;
    }
  }
  // the bound is of the right size: the largest move is a good part of it
  EXPECT_GT(worst_ratio, 0.3) << worst_move;
  RecordProperty("worst_move_m", std::to_string(worst_move));
}

// Fixture B (nc_fixtures.h). The grid rows sit on the data's latitudes
// (0.01 degrees of the WGS84 meridian at the equator, a (1 - e^2) radians);
// the columns fall at 0.01 (1 - e^2) degrees of longitude.
TEST(CurrentImport, FillValuesAreUnknownZero) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  const fs::path nc = make_nc("b", cdl_b());
  const fs::path grid = scenario("gb.yaml", "grid: {size: [7, 6]}\nstart: [0, 0]\ngoal: [6, 5]\n");
  const fs::path out = dir() / "b.txt";
  const double f = GeographicLib::Constants::WGS84_f();
  const double cell =
      GeographicLib::Constants::WGS84_a() * (1.0 - f * (2.0 - f)) * kPi / 180.0 * 0.01;
  std::ostringstream cs;
  cs.precision(12);
  cs << cell;
  const Outcome o = run_cli({"current", "import", nc.string(), "--u", "water_u", "--v", "water_v",
                             "--grid", grid.string(), "--origin", "0,0", "--cell-size", cs.str(),
                             "-o", out.string(), "--json"});
  ASSERT_EQ(o.code, 0) << o.err;
  const json j = json::parse(o.out);
  EXPECT_GE(j["unknown"].get<int>(), 1);
  EXPECT_LE(j["unknown"].get<int>(), 9);
  const Field fb = read_field(out);
  ASSERT_EQ(fb.u.size(), 42U);
  const auto at = [](int x, int y) { return static_cast<std::size_t>(x + 7 * y); };
  // u = 0.1 per 0.01 degree of longitude: 10 * lon
  const auto u_at = [&](int x, int y) {
    double lat = 0.0;
    double lon = 0.0;
    reference_geodetic(0.0, 0.0, x * cell, y * cell, lat, lon);
    return 10.0 * lon;
  };
  EXPECT_EQ(fb.u[at(3, 2)], 0.0);  // the middle of the land block: unknown -> zero
  EXPECT_EQ(fb.v[at(3, 2)], 0.0);
  EXPECT_NEAR(fb.u[at(0, 0)], 0.0, 1e-6);
  EXPECT_NEAR(fb.u[at(6, 5)], u_at(6, 5), 1e-5);
  EXPECT_NEAR(fb.v[at(6, 0)], 0.05, 1e-6);
  EXPECT_NEAR(fb.u[at(3, 5)], u_at(3, 5), 1e-5);
  EXPECT_NE(read_text(out).find("unknown cells (land or fill: zero current)"), std::string::npos);
}

struct Bad {
  const char* name;
  std::vector<std::string> extra;  // replaces the defaults' options where named
  const char* message;
};

TEST(CurrentImport, MalformedInputRejected) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  const fs::path good = make_nc("good", cdl_a());
  const fs::path mismatched = make_nc("mism", cdl_a("uo", "time, depth, lon, lat"));
  const fs::path notnc = dir() / "not.nc";
  write_text(notnc, "this is not netcdf\n");
  const fs::path grid =
      scenario("gbad.yaml", "grid: {size: [4, 3]}\nstart: [0, 0]\ngoal: [3, 2]\n");
  const fs::path big =
      scenario("gbig.yaml", "grid: {size: [40, 3]}\nstart: [0, 0]\ngoal: [3, 2]\n");
  const fs::path out = dir() / "bad.txt";
  auto run = [&](const fs::path& nc, const std::vector<std::string>& opts) {
    std::vector<std::string> a = {"current",     "import", nc.string(), "--origin",  "10,20",
                                  "--cell-size", "2000",   "-o",        out.string()};
    a.insert(a.end(), opts.begin(), opts.end());
    return run_cli(a);
  };
  const std::string g = grid.string();
  struct Case {
    const char* name;
    fs::path nc;
    std::vector<std::string> opts;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"missing variable",
       good,
       {"--grid", g, "--u", "water_u", "--time", "0", "--depth-range", "0:10"},
       "no variable named 'water_u'"},
      {"w on a 2D grid",
       good,
       {"--grid", g, "--w", "wo", "--time", "0", "--depth-range", "0:10"},
       "--w given but the grid is 2D"},
      {"mismatched dimensions",
       mismatched,
       {"--grid", g, "--time", "0", "--depth-range", "0:10"},
       "mismatched dimensions: uo(time=2, depth=3, lat=4, lon=5) but vo(time=2, depth=3, lon=5, "
       "lat=4)"},
      {"no such time",
       good,
       {"--grid", g, "--time", "3", "--depth-range", "0:10"},
       "no time value 3 in 'time' (2 values, 0 to 6)"},
      {"time needed",
       good,
       {"--grid", g, "--depth-range", "0:10"},
       "--time is needed: 'time' has 2 values"},
      {"depth outside",
       good,
       {"--grid", g, "--time", "0", "--depth-range", "0:30"},
       "--depth-range 0:30 is outside the data's depths 0 to 20 m"},
      {"depth reversed",
       good,
       {"--grid", g, "--time", "0", "--depth-range", "10:5"},
       "--depth-range: need 0 <= A <= B"},
      {"depth not numbers",
       good,
       {"--grid", g, "--time", "0", "--depth-range", "a:b"},
       "bad value for --depth-range"},
      {"depth needed", good, {"--grid", g, "--time", "0"}, "--depth-range is needed"},
      {"grid outside data",
       good,
       {"--grid", big.string(), "--time", "0", "--depth-range", "0:10"},
       "is outside the data's longitudes"},
      {"not netcdf", notnc, {"--grid", g}, "not.nc: magic: not a NetCDF file"},
      {"no such file", dir() / "none.nc", {"--grid", g}, "none.nc: (file): cannot open"},
      {"bad grid scenario",
       good,
       {"--grid", (dir() / "none.yaml").string()},
       "none.yaml: (file): cannot open"},
  };
  for (const Case& c : cases) {
    const Outcome o = run(c.nc, c.opts);
    EXPECT_EQ(o.code, 3) << c.name << ": " << o.err;
    EXPECT_NE(o.err.find(c.message), std::string::npos) << c.name << ": " << o.err;
  }
  // command line
  EXPECT_EQ(run_cli({"current"}).code, 1);
  EXPECT_EQ(run_cli({"current", "export"}).code, 1);
  EXPECT_EQ(run_cli({"current", "import", good.string(), "--grid", g}).code, 1);  // no -o etc
}

TEST(CurrentFile, LoaderChecks) {
  const fs::path d = dir();
  write_text(d / "ok.txt", "auvplan-current 1\n# c\ndims 2 1 1\n0.1 0 0\n0.2 0 0\n");
  write_text(d / "short.txt", "auvplan-current 1\ndims 2 1 1\n0.1 0 0\n");
  write_text(d / "magic.txt", "current 1\ndims 2 1 1\n0.1 0 0\n0.1 0 0\n");
  write_text(d / "num.txt", "auvplan-current 1\ndims 2 1 1\n0.1 x 0\n0.1 0 0\n");
  write_text(d / "fast.txt", "auvplan-current 1\ndims 2 1 1\n2 0 0\n2 0 0\n");
  auto sc = [&](const std::string& file, const std::string& size) {
    return scenario(
        "cf_" + file + size + ".yaml",
        "grid: {size: " + size + "}\nstart: [0, 0]\ngoal: [1, 0]\ncurrent: {file: " + file + "}\n");
  };
  EXPECT_EQ(run_cli({"plan", sc("ok.txt", "[2, 1]").string()}).code, 0);
  const struct {
    std::string file, size, message;
  } bad[] = {
      {"ok.txt", "[3, 1]", "current.file: ok.txt: the field is 2 x 1 x 1 but grid.size is 3 x 1"},
      {"short.txt", "[2, 1]", "current.file: short.txt: has 1 cells, dims say 2"},
      {"magic.txt", "[2, 1]", "current.file: magic.txt: line 1: expected 'auvplan-current 1'"},
      {"num.txt", "[2, 1]", "current.file: num.txt: line 3: expected three numbers"},
      {"fast.txt", "[2, 1]", "current.file: |w| >= vehicle.speed"},
      {"missing.txt", "[2, 1]", "current.file: missing.txt: cannot open"},
  };
  for (const auto& b : bad) {
    const Outcome o = run_cli({"plan", sc(b.file, b.size).string()});
    EXPECT_EQ(o.code, 3) << b.file;
    EXPECT_NE(o.err.find(b.message), std::string::npos) << b.file << ": " << o.err;
  }
}

// The NetCDF-side fuzz regression inputs (first byte even; the rest is the
// file, as tests/fuzz/fuzz_current_import.cpp feeds it) through the real
// CLI under a 512 MB address-space limit. Before the header check, the
// libnetcdf_* ones made nc_open allocate 1.2 GB and crash (SIGSEGV) or
// divide by zero (SIGFPE); the others overran the importer's buffers. Each
// must now be refused with exit 3 and "FILE: FIELD: REASON".
TEST(CurrentImportHostile, FuzzRegressionsRejectedUnderMemoryLimit) {
  constexpr long kLimitKib = 512L * 1024L;
  const fs::path regress = fs::path(AUVPLAN_SOURCE_DIR) / "tests/fuzz/regressions/current_import";
  const fs::path grid =
      scenario("ghostile.yaml", "grid: {size: [4, 3, 2]}\nstart: [0, 0, 0]\ngoal: [3, 2, 1]\n");
  const fs::path out = dir() / "hostile.txt";
  auto import = [&](const fs::path& nc) {
    return run_cli(
        {"current", "import", nc.string(), "--grid", grid.string(), "--origin", "10,20",
         "--cell-size", "1500", "--time", "0", "--depth-range", "0:10", "-o", out.string()},
        kLimitKib);
  };
  // The limit leaves room for an ordinary import (fixture A, 3D).
  if (have_ncgen()) {
    const Outcome ok = import(make_nc("hostile_ok", cdl_a()));
    EXPECT_EQ(ok.code, 0) << ok.err;
  }
  struct Expect {
    const char* file;
    const char* field;  ///< nullptr: refused by the importer after nc_open
    const char* reason;
  };
  const std::vector<Expect> known = {
      {"libnetcdf_huge_attr_count", "var_list.nelems", "23164278 variables cannot fit"},
      {"libnetcdf_fpe_bad_type", "var_list[0] 'time'.vatt_list[0].name", "name contains byte 0x00"},
      {"libnetcdf_fpe_var_type_12", "var_list[0] 'lon'.nc_type", "invalid type 12"},
      {"name_longer_than_nc_max_name", "dim_list[0].name", "longer than NC_MAX_NAME (256)"},
      {"coord_var_other_dim", nullptr, "dimension 'lat' has no coordinate variable"},
  };
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(regress)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int libnetcdf = 0;
  for (const fs::path& f : files) {
    const std::string bytes = read_text(f);
    if (bytes.empty() || (static_cast<unsigned char>(bytes[0]) & 1U) != 0) continue;  // text side
    const std::string name = f.filename().string();
    const fs::path nc = dir() / (name + ".nc");
    write_text(nc, bytes.substr(1));
    const Outcome o = import(nc);
    EXPECT_EQ(o.code, 3) << name << ": " << o.err;
    const auto it =
        std::find_if(known.begin(), known.end(), [&](const Expect& k) { return name == k.file; });
    if (name.rfind("libnetcdf_", 0) == 0) {
      ++libnetcdf;
      ASSERT_NE(it, known.end()) << name << ": add its expected field and reason here";
      ASSERT_NE(it->field, nullptr) << name;
    }
    if (it == known.end()) continue;
    const std::string prefix =
        nc.string() + ": " + (it->field != nullptr ? std::string(it->field) + ": " : "");
    EXPECT_EQ(o.err.rfind(prefix, 0), 0U) << name << ": " << o.err;
    EXPECT_NE(o.err.find(it->reason), std::string::npos) << name << ": " << o.err;
  }
  EXPECT_GE(libnetcdf, 3);
}

// ---- crash isolation (tools/cli/cmd_current_import.cpp) ----------------------
// libnetcdf runs in a child process under RLIMIT_AS / RLIMIT_CPU, without
// core dumps; the CLI turns a crash, a time-out or an allocation beyond the
// limit into exit 3 naming the file, and writes its output through a
// temporary renamed on success. Under a sanitizer the import runs in-process
// (no isolation), so these tests skip there.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

/// Sets an environment variable for the CLI runs in one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

std::vector<std::string> core_files() {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(fs::current_path())) {
    const std::string n = e.path().filename().string();
    if (n == "core" || n.rfind("core.", 0) == 0) found.push_back(n);
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::string> files_in(const fs::path& d) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct IsolatedRun {
  Outcome outcome;
  std::vector<std::string> out_dir;  ///< files left in the output directory
};

// One import into a fresh directory that already holds an older FIELD.txt.
IsolatedRun import_isolated(const std::string& tag, const fs::path& nc,
                            const std::vector<std::string>& extra = {}) {
  const fs::path grid =
      scenario("giso.yaml", "grid: {size: [4, 3, 2]}\nstart: [0, 0, 0]\ngoal: [3, 2, 1]\n");
  const fs::path out_dir = dir() / ("iso_" + tag);
  fs::remove_all(out_dir);
  fs::create_directories(out_dir);
  write_text(out_dir / "field.txt", "previous\n");
  std::vector<std::string> args = {
      "current",  "import",        nc.string(),   "--grid", grid.string(),
      "--origin", "10,20",         "--cell-size", "1500",   "--time",
      "0",        "--depth-range", "0:10",        "-o",     (out_dir / "field.txt").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  IsolatedRun r;
  r.outcome = run_cli(args);
  r.out_dir = files_in(out_dir);
  EXPECT_EQ(read_text(out_dir / "field.txt"), "previous\n") << tag << ": output touched";
  return r;
}

// Every kept libnetcdf crash input, with the header check switched off so
// the bytes reach nc_open: exit 3 and what happened, no core dump, the old
// output untouched and no temporary left. (In-process, these crash the CLI
// with SIGSEGV / SIGFPE, as they did before the header check.)
TEST(CurrentImportHostile, LibnetcdfCrashInputsAreIsolatedWithoutTheHeaderCheck) {
  if (kSanitized) GTEST_SKIP() << "the import runs in-process under a sanitizer";
  const fs::path regress = fs::path(AUVPLAN_SOURCE_DIR) / "tests/fuzz/regressions/current_import";
  const std::vector<std::string> cores_before = core_files();
  ScopedEnv skip("AUVPLAN_SKIP_NETCDF_HEADER_CHECK", "1");
  int replayed = 0;
  for (const auto& e : fs::directory_iterator(regress)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("libnetcdf_", 0) != 0) continue;
    const std::string bytes = read_text(e.path());
    ASSERT_FALSE(bytes.empty()) << name;
    ASSERT_EQ(static_cast<unsigned char>(bytes[0]) & 1U, 0U) << name << ": not a NetCDF input";
    const fs::path nc = dir() / (name + ".nc");
    write_text(nc, bytes.substr(1));
    const IsolatedRun r = import_isolated(name, nc);
    ++replayed;
    EXPECT_EQ(r.outcome.code, 3) << name << ": " << r.outcome.err;
    EXPECT_EQ(r.outcome.err.rfind(nc.string() + ": ", 0), 0U) << name << ": " << r.outcome.err;
    const bool crashed =
        r.outcome.err.find("the NetCDF parser crashed: signal ") != std::string::npos;
    const bool memory = r.outcome.err.find("MB memory limit") != std::string::npos;
    EXPECT_TRUE(crashed || memory) << name << ": " << r.outcome.err;
    if (name.find("fpe") != std::string::npos) {
      EXPECT_NE(r.outcome.err.find("signal 8 (SIGFPE"), std::string::npos) << r.outcome.err;
    }
    EXPECT_EQ(r.out_dir, std::vector<std::string>{"field.txt"}) << name;
  }
  EXPECT_GE(replayed, 3);
  EXPECT_EQ(core_files(), cores_before);
}

// The other ways the parsing process can end, injected (test-only switch
// AUVPLAN_TEST_IMPORT_FAULT, run in the child before the import).
TEST(CurrentImportHostile, TimeOutAllocationAndAbortInTheParserAreExitThree) {
  if (kSanitized) GTEST_SKIP() << "the import runs in-process under a sanitizer";
  if (!have_ncgen()) GTEST_SKIP() << "ncgen (netcdf-bin) not installed";
  const fs::path nc = make_nc("iso_ok", cdl_a());
  const std::vector<std::string> cores_before = core_files();
  {
    ScopedEnv fault("AUVPLAN_TEST_IMPORT_FAULT", "spin");
    const auto t0 = std::chrono::steady_clock::now();
    const IsolatedRun r = import_isolated("spin", nc, {"--max-cpu", "1"});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.outcome.code, 3) << r.outcome.err;
    EXPECT_NE(r.outcome.err.find(nc.string() + ": parsing took over 1 s of CPU time"),
              std::string::npos)
        << r.outcome.err;
    EXPECT_EQ(r.out_dir, std::vector<std::string>{"field.txt"});
    EXPECT_LT(s, 30.0);
  }
  {
    ScopedEnv fault("AUVPLAN_TEST_IMPORT_FAULT", "alloc");
    const IsolatedRun r = import_isolated("alloc", nc, {"--max-memory", "256"});
    EXPECT_EQ(r.outcome.code, 3) << r.outcome.err;
    EXPECT_NE(r.outcome.err.find(nc.string() + ": parsing exceeded the 256 MB memory limit"),
              std::string::npos)
        << r.outcome.err;
    EXPECT_EQ(r.out_dir, std::vector<std::string>{"field.txt"});
  }
  {
    ScopedEnv fault("AUVPLAN_TEST_IMPORT_FAULT", "abort");
    const IsolatedRun r = import_isolated("abort", nc, {"--json"});
    EXPECT_EQ(r.outcome.code, 3) << r.outcome.err;
    EXPECT_NE(r.outcome.err.find(nc.string() + ": the NetCDF parser crashed: signal 6 (SIGABRT"),
              std::string::npos)
        << r.outcome.err;
    const json j = json::parse(r.outcome.out);
    EXPECT_EQ(j["status"], "invalid_input");
    EXPECT_EQ(r.out_dir, std::vector<std::string>{"field.txt"});
  }
  EXPECT_EQ(core_files(), cores_before);
  // Without a fault the same file imports, renamed over the old output,
  // and no temporary is left beside it.
  const IsolatedRun ok = [&] {
    const fs::path grid =
        scenario("giso.yaml", "grid: {size: [4, 3, 2]}\nstart: [0, 0, 0]\ngoal: [3, 2, 1]\n");
    const fs::path out_dir = dir() / "iso_success";
    fs::remove_all(out_dir);
    fs::create_directories(out_dir);
    write_text(out_dir / "field.txt", "previous\n");
    IsolatedRun r;
    r.outcome = run_cli({"current", "import", nc.string(), "--grid", grid.string(), "--origin",
                         "10,20", "--cell-size", "1500", "--time", "0", "--depth-range", "0:10",
                         "-o", (out_dir / "field.txt").string()});
    r.out_dir = files_in(out_dir);
    EXPECT_EQ(read_text(out_dir / "field.txt").rfind("auvplan-current 1\n", 0), 0U);
    return r;
  }();
  EXPECT_EQ(ok.outcome.code, 0) << ok.outcome.err;
  EXPECT_EQ(ok.out_dir, std::vector<std::string>{"field.txt"});
}

TEST(CurrentImportHostile, LimitOptionsAreChecked) {
  for (const char* bad : {"0", "-5", "12x", "", "63"}) {
    const Outcome o = run_cli({"current", "import", "x.nc", "--grid", "g.yaml", "--origin", "1,2",
                               "--cell-size", "5", "-o", "o.txt", "--max-memory", bad});
    EXPECT_EQ(o.code, 1) << bad;
    EXPECT_NE(o.err.find("bad value for --max-memory"), std::string::npos) << o.err;
  }
  const Outcome o = run_cli({"current", "import", "x.nc", "--grid", "g.yaml", "--origin", "1,2",
                             "--cell-size", "5", "-o", "o.txt", "--max-cpu", "0"});
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("bad value for --max-cpu"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace current_import_test
}  // namespace auvplan::cli::test
