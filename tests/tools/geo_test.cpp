// The scenario georeference (tools/cli/geo.h): cell -> lat/lon -> cell is
// exact for every cell of a 1024 x 1024 grid at 1 m and 100 m cells, and the
// lat/lon agree with an independent construction on GeographicLib's
// Geocentric forward/reverse (geo_reference.h) to under 1 mm; depth, the
// antimeridian, the poles and random origins; the loader keeps geo:.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

#include "geo.h"
#include "geo_reference.h"
#include "scenario.h"

namespace auvplan::cli::test {
namespace geo_test {  // this file's helpers apart in unity builds
namespace {

struct Worst {
  double vs_reference = 0.0;  ///< metres, lat/lon against the reference
  double plane = 0.0;         ///< metres, to_local(to_geodetic(p)) - p
  std::int64_t wrong_cells = 0;
};

// Every cell of a w x h grid (x, y from 0), 2D: the round trip and the
// reference for all; the plane residual (a second inverse) every 5th cell.
Worst sweep(const GeoRef& ref, std::int32_t w, std::int32_t h) {
  const GeoFrame frame(ref);
  const ReferencePlane plane(ref.lat0, ref.lon0);
  Worst out;
  std::int64_t k = 0;
  for (std::int32_t y = 0; y < h; ++y) {
    for (std::int32_t x = 0; x < w; ++x) {
      const Cell c{x, y, 0};
      const GeoPoint p = frame.cell_to_geo(c, 2);
      double lat = 0.0;
      double lon = 0.0;
      plane.geodetic(x * ref.cell_size, y * ref.cell_size, lat, lon);
      out.vs_reference = std::max(out.vs_reference, small_distance_m(lat, lon, p.lat, p.lon));
      if (frame.geo_to_cell(p, 2) != c) ++out.wrong_cells;
      if (k++ % 5 == 0) {
        double e = 0.0;
        double n = 0.0;
        frame.to_local(p.lat, p.lon, e, n);
        out.plane = std::max(out.plane, std::hypot(e - x * ref.cell_size, n - y * ref.cell_size));
      }
    }
  }
  return out;
}

TEST(Geo, RoundTripEveryCellOf1024SquaredAt1mAnd100m) {
  for (const double cell : {1.0, 100.0}) {
    GeoRef ref;
    ref.lat0 = 43.70;
    ref.lon0 = 7.42;
    ref.cell_size = cell;
    const Worst w = sweep(ref, 1024, 1024);
    EXPECT_EQ(w.wrong_cells, 0) << "cell " << cell;
    EXPECT_LT(w.vs_reference, 1e-3) << "cell " << cell;
    EXPECT_LT(w.plane, 1e-3) << "cell " << cell;
    std::ostringstream t;
    t.precision(3);
    t << w.vs_reference << " m vs reference, " << w.plane << " m plane residual";
    RecordProperty(cell == 1.0 ? "max_error_1m_cells" : "max_error_100m_cells", t.str());
  }
}

// Origins anywhere (poles, antimeridian, southern hemisphere), 64 x 64 grids
// at up to 5 km cells (315 km reach, inside the 500 km limit).
TEST(Geo, RandomOriginsPolesAndTheAntimeridian) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> lat(-90.0, 90.0);
  std::uniform_real_distribution<double> lon(-180.0, 180.0);
  std::uniform_real_distribution<double> cell(0.5, 5000.0);
  struct Origin {
    double lat, lon, cell;
  };
  std::vector<Origin> origins = {
      {89.999, 0.0, 1000.0}, {-90.0, 45.0, 100.0},  {0.0, 179.999, 2000.0},
      {-33.9, -180.0, 50.0}, {60.0, 179.9, 4000.0}, {0.0, 0.0, 1.0},
  };
  for (int i = 0; i < 30; ++i) origins.push_back({lat(rng), lon(rng), cell(rng)});
  for (const Origin& o : origins) {
    GeoRef ref;
    ref.lat0 = o.lat;
    ref.lon0 = o.lon;
    ref.cell_size = o.cell;
    const Worst w = sweep(ref, 64, 64);
    EXPECT_EQ(w.wrong_cells, 0) << o.lat << ", " << o.lon << " cell " << o.cell;
    EXPECT_LT(w.vs_reference, 1e-3) << o.lat << ", " << o.lon << " cell " << o.cell;
    EXPECT_LT(w.plane, 1e-3) << o.lat << ", " << o.lon << " cell " << o.cell;
  }
}

TEST(Geo, AxesAndDepth) {
  GeoRef ref;
  ref.lat0 = -12.5;
  ref.lon0 = 130.8;
  ref.cell_size = 25.0;
  ref.depth_step = 2.5;
  ref.z0_depth = 4.0;
  const GeoFrame frame(ref);
  const GeoPoint o = frame.cell_to_geo(Cell{0, 0, 0}, 3);
  EXPECT_DOUBLE_EQ(o.lat, -12.5);
  EXPECT_DOUBLE_EQ(o.lon, 130.8);
  EXPECT_DOUBLE_EQ(o.depth, 4.0);
  const GeoPoint east = frame.cell_to_geo(Cell{4, 0, 0}, 3);  // 100 m east
  EXPECT_GT(east.lon, o.lon);
  EXPECT_NEAR(small_distance_m(o.lat, o.lon, east.lat, east.lon), 100.0, 1e-3);
  const GeoPoint north = frame.cell_to_geo(Cell{0, 4, 0}, 3);
  EXPECT_GT(north.lat, o.lat);
  EXPECT_NEAR(small_distance_m(o.lat, o.lon, north.lat, north.lon), 100.0, 1e-3);
  for (std::int32_t z = 0; z < 64; ++z) {
    const Cell c{3, 7, z};
    const GeoPoint p = frame.cell_to_geo(c, 3);
    EXPECT_DOUBLE_EQ(p.depth, 4.0 + 2.5 * z);
    EXPECT_EQ(frame.geo_to_cell(p, 3), c);
  }
  // 2D: the grid is at z0_depth, z stays 0
  const GeoPoint flat = frame.cell_to_geo(Cell{3, 7, 0}, 2);
  EXPECT_DOUBLE_EQ(flat.depth, 4.0);
  EXPECT_EQ(frame.geo_to_cell(flat, 2), (Cell{3, 7, 0}));
  // negative cells (west/south of the origin) round the same way
  const Cell sw{-5, -9, 0};
  EXPECT_EQ(frame.geo_to_cell(frame.cell_to_geo(sw, 2), 2), sw);
}

TEST(Geo, LoaderKeepsGeoAndScenariosWithoutItStayInCells) {
  const Scenario with = load_scenario_text(
      "grid: {size: [10, 10, 4]}\nstart: [0, 0, 0]\ngoal: [9, 9, 3]\n"
      "geo: {origin: [43.70, 7.42], cell_size: 10.0, depth_step: 5.0, z0_depth: 2.0}\n",
      "geo.yaml");
  ASSERT_TRUE(with.has_geo);
  EXPECT_DOUBLE_EQ(with.geo.lat0, 43.70);
  EXPECT_DOUBLE_EQ(with.geo.lon0, 7.42);
  EXPECT_DOUBLE_EQ(with.geo.cell_size, 10.0);
  EXPECT_DOUBLE_EQ(with.geo.depth_step, 5.0);
  EXPECT_DOUBLE_EQ(with.geo.z0_depth, 2.0);
  const Scenario json_form = load_scenario_text(
      "{\"grid\": {\"size\": [10, 10]}, \"start\": [0, 0], \"goal\": [9, 9],"
      " \"geo\": {\"origin\": [-33.9, 151.2], \"cell_size\": 2}}",
      "geo.json");
  ASSERT_TRUE(json_form.has_geo);
  EXPECT_DOUBLE_EQ(json_form.geo.z0_depth, 0.0);
  const Scenario without =
      load_scenario_text("grid: {size: [10, 10]}\nstart: [0, 0]\ngoal: [9, 9]\n", "plain.yaml");
  EXPECT_FALSE(without.has_geo);
}

}  // namespace
}  // namespace geo_test
}  // namespace auvplan::cli::test
