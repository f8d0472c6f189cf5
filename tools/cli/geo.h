// A scenario's georeference (docs/geo.md): `geo: {origin:
// [lat, lon], cell_size: M, depth_step: M, z0_depth: M}`. The centre of cell
// (0, 0, 0) is at the origin; x east, y north in the WGS84 tangent plane at
// the origin (GeographicLib::LocalCartesian), z down with depth = z0_depth +
// z * depth_step. Host-only (tools/cli): GeographicLib, doubles, no heap.
#pragma once

#include <GeographicLib/LocalCartesian.hpp>

#include "auvplan/core/geometry.h"

namespace auvplan::cli {

/// The `geo:` fields as loaded (scenario.cpp validates them).
struct GeoRef {
  double lat0 = 0.0;        ///< degrees, [-90, 90]
  double lon0 = 0.0;        ///< degrees, [-180, 180]
  double cell_size = 1.0;   ///< metres per cell, horizontally
  double depth_step = 1.0;  ///< metres per z layer (3D)
  double z0_depth = 0.0;    ///< depth of layer z = 0 (and of a 2D grid), metres
};

/// A geodetic position with depth (metres below the surface, positive down).
struct GeoPoint {
  double lat = 0.0;
  double lon = 0.0;  ///< [-180, 180)
  double depth = 0.0;
};

/// Farthest a grid cell centre may lie from the origin, in metres: the
/// tangent plane's scale error grows as (d / R)^2, 0.6 % at this distance.
constexpr double kMaxGeoExtent = 500.0e3;

/// Conversions between grid cells, tangent-plane metres and lat/lon. Every
/// call is O(1) (a few dozen flops and trigonometric calls) and const, so
/// one frame may be shared by threads.
class GeoFrame {
 public:
  explicit GeoFrame(const GeoRef& ref);

  const GeoRef& ref() const noexcept { return ref_; }

  /// Tangent-plane metres (east, north) -> the lat/lon of the ellipsoid
  /// point below (on the normal through) that plane point.
  void to_geodetic(double east, double north, double& lat, double& lon) const;
  /// The inverse of to_geodetic: the plane point whose ellipsoid normal
  /// passes through (lat, lon). Exact up to rounding (the normal is a
  /// straight line: one Forward call and the normal's direction, no
  /// iteration). The inverse holds within kMaxGeoExtent of the origin.
  void to_local(double lat, double lon, double& east, double& north) const;

  /// Metres east/north of the origin of cell c's centre.
  double east_of(const Cell& c) const noexcept { return c.x * ref_.cell_size; }
  double north_of(const Cell& c) const noexcept { return c.y * ref_.cell_size; }
  /// Depth of cell c: z0_depth (2D) or z0_depth + z * depth_step (3D).
  double depth_of(const Cell& c, int dim) const noexcept {
    return dim == 2 ? ref_.z0_depth : ref_.z0_depth + c.z * ref_.depth_step;
  }

  /// The centre of cell c as lat/lon/depth.
  GeoPoint cell_to_geo(const Cell& c, int dim) const;
  /// The cell whose centre is nearest to p (rounded per axis; no grid
  /// bounds check, z = 0 in 2D). Coordinates beyond +-2^31 cells saturate.
  Cell geo_to_cell(const GeoPoint& p, int dim) const;

 private:
  GeoRef ref_;
  GeographicLib::LocalCartesian plane_;
  double sin_lat0_ = 0.0;
  double cos_lat0_ = 1.0;
};

}  // namespace auvplan::cli
