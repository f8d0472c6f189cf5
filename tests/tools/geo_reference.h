// An independent reference for the tangent-plane georeference (tools/cli/
// geo.h), shared by the geo, mission export and current import tests: the
// plane point east/north of the origin is taken to Earth-centred
// coordinates by the textbook east/north/up rotation, then to lat/lon by
// GeographicLib's own Geocentric forward/reverse (not LocalCartesian, which
// the code under test uses). Distances between nearby lat/lon pairs use the
// WGS84 meridian and prime-vertical radii.
#pragma once

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>

#include <cmath>

namespace auvplan::cli::test {

constexpr double kRefPi = 3.14159265358979323846;
constexpr double kRefDeg = kRefPi / 180.0;

/// The tangent plane at (lat0, lon0, 0): lat/lon (degrees) of the ellipsoid
/// point below the plane point (east, north, 0).
class ReferencePlane {
 public:
  ReferencePlane(double lat0, double lon0)
      : sp_(std::sin(lat0 * kRefDeg)),
        cp_(std::cos(lat0 * kRefDeg)),
        sl_(std::sin(lon0 * kRefDeg)),
        cl_(std::cos(lon0 * kRefDeg)) {
    GeographicLib::Geocentric::WGS84().Forward(lat0, lon0, 0.0, x0_, y0_, z0_);
  }
  void geodetic(double east, double north, double& lat, double& lon) const {
    // east = (-sl, cl, 0), north = (-sp cl, -sp sl, cp)
    const double x = x0_ - sl_ * east - sp_ * cl_ * north;
    const double y = y0_ + cl_ * east - sp_ * sl_ * north;
    const double z = z0_ + cp_ * north;
    double h = 0.0;
    GeographicLib::Geocentric::WGS84().Reverse(x, y, z, lat, lon, h);
  }

 private:
  double sp_, cp_, sl_, cl_;
  double x0_ = 0.0, y0_ = 0.0, z0_ = 0.0;
};

inline void reference_geodetic(double lat0, double lon0, double east, double north, double& lat,
                               double& lon) {
  ReferencePlane(lat0, lon0).geodetic(east, north, lat, lon);
}

/// Metres between two lat/lon points a few metres apart at most (local
/// radii; the error is far below a micrometre for sub-metre separations).
inline double small_distance_m(double lat_a, double lon_a, double lat_b, double lon_b) {
  const double a = GeographicLib::Constants::WGS84_a();
  const double f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2.0 - f);
  const double s = std::sin(lat_a * kRefDeg);
  const double w = std::sqrt(1.0 - e2 * s * s);
  const double meridian = a * (1.0 - e2) / (w * w * w);
  const double prime = a / w;
  double dlon = lon_b - lon_a;
  if (dlon > 180.0) dlon -= 360.0;
  if (dlon < -180.0) dlon += 360.0;
  const double dn = (lat_b - lat_a) * kRefDeg * meridian;
  const double de = dlon * kRefDeg * prime * std::cos(lat_a * kRefDeg);
  return std::hypot(dn, de);
}

}  // namespace auvplan::cli::test
