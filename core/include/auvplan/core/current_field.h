// Ocean current over the grid: uniform, or one quantised vector per cell
// (three int16 in mm/s: +-32.767 m/s, 6 bytes per cell). Pure data plus the
// analytic fields used by tests and demos.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <Eigen/Core>

#include "auvplan/core/arena.h"
#include "auvplan/core/grid.h"
#include "auvplan/core/status.h"

namespace auvplan {

using Vec3 = Eigen::Vector3d;

template <int kDim>
class CurrentField {
 public:
  static constexpr double kScale = 0.001;  ///< m/s per stored unit
  static constexpr double kMaxComponent = 32.767;

  struct Sample {
    std::int16_t u, v, w;
  };

  static constexpr std::size_t bytes_required(const Dims& dims, bool per_cell) noexcept {
    return per_cell
               ? arena_bytes_for<Sample>(static_cast<std::size_t>(Grid<kDim>::storage_cells(dims)))
               : 0U;
  }

  /// The same current everywhere. kInvalidArgument for non-finite values.
  [[nodiscard]] Status init_uniform(const Grid<kDim>& grid, const Vec3& w) noexcept {
    grid_ = &grid;
    samples_ = nullptr;
    if (!finite(w)) return Status::kInvalidArgument;
    uniform_ = w;
    if (kDim == 2) uniform_.z() = 0.0;
    max_speed_ = uniform_.norm();
    return Status::kOk;
  }

  /// A per-cell field, all zero until set(). kCapacityExceeded if the arena
  /// is short.
  [[nodiscard]] Status init_per_cell(Arena& arena, const Grid<kDim>& grid) noexcept {
    grid_ = &grid;
    samples_ = arena.take<Sample>(grid.storage_cells());
    if (samples_ == nullptr) return Status::kCapacityExceeded;
    for (std::uint32_t i = 0; i < grid.storage_cells(); ++i) samples_[i] = Sample{0, 0, 0};
    uniform_ = Vec3::Zero();
    max_speed_ = 0.0;
    return Status::kOk;
  }

  [[nodiscard]] bool uniform() const noexcept { return samples_ == nullptr; }

  /// Replaces the current of a uniform field with `w` quantised like a
  /// per-cell sample (kScale steps), so that a value within half a step of
  /// the stored one leaves it unchanged. kInvalidArgument for a per-cell
  /// field or a value that is not finite or beyond +-kMaxComponent. O(1).
  [[nodiscard]] Status set_uniform(const Vec3& w) noexcept {
    if (samples_ != nullptr || !finite(w)) return Status::kInvalidArgument;
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(w[k]) > kMaxComponent) return Status::kInvalidArgument;
    }
    uniform_ = Vec3(quantise(w.x()) * kScale, quantise(w.y()) * kScale, quantise(w.z()) * kScale);
    if (kDim == 2) uniform_.z() = 0.0;
    max_speed_ = uniform_.norm();
    return Status::kOk;
  }

  /// Sets the (quantised) current of one cell of a per-cell field.
  /// kInvalidArgument for a uniform field or a value that is not finite or
  /// beyond +-kMaxComponent; kOutOfRange for a cell outside the grid.
  [[nodiscard]] Status set(const Cell& c, const Vec3& w) noexcept {
    if (samples_ == nullptr || !finite(w)) return Status::kInvalidArgument;
    if (!grid_->in_bounds(c)) return Status::kOutOfRange;
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(w[k]) > kMaxComponent) return Status::kInvalidArgument;
    }
    const double wz = kDim == 2 ? 0.0 : w.z();
    Sample& s = samples_[grid_->index(c)];
    s = Sample{quantise(w.x()), quantise(w.y()), quantise(wz)};
    const double speed = at(grid_->index(c)).norm();
    if (speed > max_speed_) max_speed_ = speed;
    return Status::kOk;
  }

  /// Current at a storage cell (zero on the border of a per-cell field).
  [[nodiscard]] Vec3 at(std::uint32_t i) const noexcept {
    if (samples_ == nullptr) return uniform_;
    const Sample& s = samples_[i];
    return Vec3(s.u * kScale, s.v * kScale, s.w * kScale);
  }

  /// Current used for the move from -> to: the mean of the two cell centres.
  [[nodiscard]] Vec3 on_edge(std::uint32_t from, std::uint32_t to) const noexcept {
    if (samples_ == nullptr) return uniform_;
    return 0.5 * (at(from) + at(to));
  }

  /// Largest |w| seen (never decreases). O(1).
  [[nodiscard]] double max_speed() const noexcept { return max_speed_; }

 private:
  static bool finite(const Vec3& w) noexcept {
    return std::isfinite(w.x()) && std::isfinite(w.y()) && std::isfinite(w.z());
  }
  static std::int16_t quantise(double v) noexcept {
    return static_cast<std::int16_t>(std::lround(v / kScale));
  }

  const Grid<kDim>* grid_ = nullptr;
  Sample* samples_ = nullptr;
  Vec3 uniform_ = Vec3::Zero();
  double max_speed_ = 0.0;
};

/// Analytic fields, evaluated at a point p in cell units (cell centres are
/// at integer coordinates). Each returns the current in m/s.
namespace fields {

/// Rankine vortex about the vertical axis through `centre`: solid-body
/// rotation inside `radius`, 1/r decay outside; `peak` is the speed at r =
/// radius (counter-clockwise for peak > 0).
inline Vec3 rankine_vortex(const Vec3& p, const Vec3& centre, double radius, double peak) noexcept {
  const double dx = p.x() - centre.x();
  const double dy = p.y() - centre.y();
  const double r = std::sqrt(dx * dx + dy * dy);
  if (r < 1e-12 || radius <= 0.0) return Vec3::Zero();
  const double speed = r <= radius ? peak * r / radius : peak * radius / r;
  return Vec3(-dy / r * speed, dx / r * speed, 0.0);
}

/// Steady double gyre (Shadden et al. 2005, epsilon = 0) on the cell domain
/// [0, length_x] x [0, length_x / 2], mapped onto the classic [0,2] x [0,1]:
/// u = -pi A sin(pi X) cos(pi Y), v = pi A cos(pi X) sin(pi Y).
inline Vec3 double_gyre(const Vec3& p, double length_x, double amplitude) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  const double sx = kPi * 2.0 * p.x() / length_x;
  const double sy = kPi * 2.0 * p.y() / length_x;
  return Vec3(-kPi * amplitude * std::sin(sx) * std::cos(sy),
              kPi * amplitude * std::cos(sx) * std::sin(sy), 0.0);
}

/// A Gaussian jet along x centred on y = y0: u = peak exp(-((y-y0)/width)^2).
inline Vec3 jet(const Vec3& p, double y0, double width, double peak) noexcept {
  const double s = (p.y() - y0) / width;
  return Vec3(peak * std::exp(-s * s), 0.0, 0.0);
}

}  // namespace fields

}  // namespace auvplan
