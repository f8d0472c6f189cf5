#include "auvplan/core/cost_model.h"

#include <cmath>

namespace auvplan {

namespace {
bool finite_non_negative(double v) noexcept { return std::isfinite(v) && v >= 0.0; }
}  // namespace

const char* invalid_cost_field(const CostParams& p) noexcept {
  if (!finite_non_negative(p.c)) return "c";
  if (!finite_non_negative(p.r_min)) return "r_min";
  if (!finite_non_negative(p.r_max) || p.r_max > DistanceField<2>::kMaxRadius) return "r_max";
  if (p.r_min > p.r_max) return "r_min";
  if (p.distance != DistanceMetric::kCentre && p.distance != DistanceMetric::kBoundary) {
    return "distance";
  }
  if (p.turn_mode != TurnMode::kGreedy && p.turn_mode != TurnMode::kLattice) return "turn_mode";
  if (!finite_non_negative(p.k)) return "k";
  if (p.model != CurrentModel::kNone && p.model != CurrentModel::kPaper &&
      p.model != CurrentModel::kEnergy) {
    return "model";
  }
  if (!finite_non_negative(p.a)) return "a";
  for (const double w : p.weights) {
    if (!finite_non_negative(w)) return "weights";
  }
  if (!std::isfinite(p.speed) || p.speed <= 0.0) return "speed";
  if (!std::isfinite(p.uniform_current.x()) || !std::isfinite(p.uniform_current.y()) ||
      !std::isfinite(p.uniform_current.z())) {
    return "current";
  }
  return nullptr;
}

int paper_angle_class(double cos_angle) noexcept {
  const double c = cos_angle > 1.0 ? 1.0 : (cos_angle < -1.0 ? -1.0 : cos_angle);
  const double theta = std::acos(c);
  int best = 0;
  double best_gap = kInfinity;
  for (int k = 0; k < 7; ++k) {
    const double gap = std::fabs(theta - kAngleClasses[k]);
    if (gap < best_gap) {
      best_gap = gap;
      best = k;
    }
  }
  return best;
}

}  // namespace auvplan
