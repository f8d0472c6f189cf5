#include "geo.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Math.hpp>

#include <cmath>
#include <cstdint>

namespace auvplan::cli {
namespace geo_detail {

std::int32_t round_to_cell(double v) {
  const double r = std::nearbyint(v);
  if (!(r > -2147483648.0)) return INT32_MIN;  // NaN too
  if (r > 2147483647.0) return INT32_MAX;
  return static_cast<std::int32_t>(r);
}

}  // namespace geo_detail

GeoFrame::GeoFrame(const GeoRef& ref)
    : ref_(ref), plane_(ref.lat0, ref.lon0, 0.0, GeographicLib::Geocentric::WGS84()) {
  GeographicLib::Math::sincosd(ref.lat0, sin_lat0_, cos_lat0_);
}

void GeoFrame::to_geodetic(double east, double north, double& lat, double& lon) const {
  double h = 0.0;
  plane_.Reverse(east, north, 0.0, lat, lon, h);
}

void GeoFrame::to_local(double lat, double lon, double& east, double& north) const {
  // The ellipsoid point p = (lat, lon, 0) and its up unit vector n, both in
  // the origin's east/north/up frame: the plane point is p + t n, t chosen
  // so that its up component is 0.
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  plane_.Forward(lat, lon, 0.0, x, y, z);
  double sphi = 0.0;
  double cphi = 0.0;
  double slam = 0.0;
  double clam = 0.0;
  GeographicLib::Math::sincosd(lat, sphi, cphi);
  GeographicLib::Math::sincosd(GeographicLib::Math::AngDiff(ref_.lon0, lon), slam, clam);
  // n in the origin's frame (longitude measured from lon0)
  const double ne = cphi * slam;
  const double nn = sphi * cos_lat0_ - cphi * clam * sin_lat0_;
  const double nu = sphi * sin_lat0_ + cphi * clam * cos_lat0_;
  const double t = -z / nu;
  east = x + t * ne;
  north = y + t * nn;
}

GeoPoint GeoFrame::cell_to_geo(const Cell& c, int dim) const {
  GeoPoint p;
  to_geodetic(east_of(c), north_of(c), p.lat, p.lon);
  p.depth = depth_of(c, dim);
  return p;
}

Cell GeoFrame::geo_to_cell(const GeoPoint& p, int dim) const {
  double e = 0.0;
  double n = 0.0;
  to_local(p.lat, p.lon, e, n);
  Cell c;
  c.x = geo_detail::round_to_cell(e / ref_.cell_size);
  c.y = geo_detail::round_to_cell(n / ref_.cell_size);
  c.z = dim == 2 ? 0 : geo_detail::round_to_cell((p.depth - ref_.z0_depth) / ref_.depth_step);
  return c;
}

}  // namespace auvplan::cli
