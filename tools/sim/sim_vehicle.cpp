#include "sim_vehicle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <auvplan/core/cost_model.h>
#include <auvplan/core/waypoints.h>
#include <auvplan/node/can_codec.h>

#include "sonar.h"

namespace auvplan::sim {

namespace sim_vehicle_detail {

constexpr double kEps = 1e-9;
constexpr double kOnSegment = 1e-6;    // cells: a point this close lies on a segment
constexpr double kMaxSubStep = 0.25;   // cells per sub-step at most
constexpr double kHoldDistance = 1.0;  // stop when a known obstacle is this close along the track
constexpr double kLookAhead = 3.0;     // cells of track searched for known obstacles
constexpr std::int32_t kClosestWindow = 3;

Vec3 centre(const Cell& c) { return Vec3(c.x, c.y, c.z); }

std::string cell_text(const Cell& c, int dim) { return cli::format_cell(c, dim); }

}  // namespace sim_vehicle_detail

namespace svd = sim_vehicle_detail;

SimVehicle::SimVehicle(const cli::Scenario& s) : s_(s) {
  const std::size_t n = static_cast<std::size_t>(s.dims.width) *
                        static_cast<std::size_t>(s.dims.height) *
                        static_cast<std::size_t>(s.dims.depth);
  truth_.assign(n, 0U);
  known_.assign(n, 0U);
  auto paint = [&](const cli::Box& b, std::vector<std::uint8_t>& map) {
    for (std::int32_t z = b.lo.z; z <= b.hi.z; ++z)
      for (std::int32_t y = b.lo.y; y <= b.hi.y; ++y)
        for (std::int32_t x = b.lo.x; x <= b.hi.x; ++x) map[index(Cell{x, y, z})] = 1U;
  };
  for (const cli::Box& b : s.obstacles) paint(b, truth_);
  for (const cli::Event& e : s.events)
    for (const cli::Box& b : e.add) paint(b, truth_);
  if (!s.sensor.enabled || s.sensor.prior_static) {
    for (const cli::Box& b : s.obstacles) paint(b, known_);
  }
  p_ = svd::centre(s.start);
  cell_ = s.start;
  summary_.closest_window = svd::kClosestWindow;
  if (truth(s.start)) {
    fail("the start " + svd::cell_text(s.start, s.dim) + " is blocked by an event box");
  } else if (truth(s.goal)) {
    fail("the goal " + svd::cell_text(s.goal, s.dim) + " is blocked by an event box");
  }
  sense();
  closest_approach();
}

std::size_t SimVehicle::index(const Cell& c) const noexcept {
  return static_cast<std::size_t>(c.x) +
         static_cast<std::size_t>(s_.dims.width) *
             (static_cast<std::size_t>(c.y) +
              static_cast<std::size_t>(s_.dims.height) * static_cast<std::size_t>(c.z));
}

bool SimVehicle::in_grid(const Cell& c) const noexcept {
  return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < s_.dims.width && c.y < s_.dims.height &&
         c.z < s_.dims.depth;
}

void SimVehicle::fail(const std::string& why) {
  if (finished()) return;
  summary_.failure = why;
}

// Every truth-blocked cell the sonar sees and the node was not told about
// is queued for an ObstacleReport, nearest first.
void SimVehicle::sense() {
  if (!s_.sensor.enabled) return;
  const Vec3 dir(heading_[0], heading_[1], heading_[2]);
  const std::size_t before = pending_.size();
  cli::sonar_scan(
      s_.dims, s_.dim, s_.sensor, cell_, dir,
      [&](const Cell& q) { return truth(q) && known_[index(q)] == 0U; },
      [&](const Cell& q) { return truth(q); },
      [&](const Cell& q) {
        known_[index(q)] = 1U;
        pending_.push_back(q);
        ++summary_.discovered;
      });
  if (pending_.size() != before) {
    const Cell v = cell_;
    auto d2 = [v](const Cell& c) {
      const std::int64_t dx = c.x - v.x, dy = c.y - v.y, dz = c.z - v.z;
      return dx * dx + dy * dy + dz * dz;
    };
    std::stable_sort(pending_.begin(), pending_.end(),
                     [&](const Cell& a, const Cell& b) { return d2(a) < d2(b); });
  }
}

void SimVehicle::on_frame(const hal::CanFrame& frame) {
  node::PlanHeaderMsg h;
  node::WaypointMsg w;
  if (node::decode(frame, h) == node::DecodeStatus::kOk) {
    rx_id_ = h.plan_id;
    rx_count_ = h.waypoint_count;
    rx_pts_.clear();
    rx_active_ = rx_count_ > 0U;
    return;
  }
  if (node::decode(frame, w) != node::DecodeStatus::kOk || !rx_active_) return;
  if (w.plan_id_low != (rx_id_ & 0xFFU) || w.sequence != rx_pts_.size()) {
    rx_active_ = false;  // a gap or a foreign plan: wait for the next header
    return;
  }
  rx_pts_.push_back(Cell{w.cell.x, w.cell.y, w.cell.z});
  if (rx_pts_.size() == rx_count_) {
    rx_active_ = false;
    adopt(rx_pts_);
  }
}

// A complete plan: rejected if it leaves the grid or crosses a cell the
// vehicle knows is blocked (stale: planned before the node saw a report);
// otherwise the vehicle finds itself on it (on a segment; or in one of its
// cells, via that cell's centre) or, failing both, goes to the centre of its
// cell and asks for a replan from there.
void SimVehicle::adopt(const std::vector<Cell>& pts) {
  bool ok = !pts.empty();
  for (std::size_t k = 0; ok && k < pts.size(); ++k) {
    ok = in_grid(pts[k]);
    if (ok && k > 0) {
      ok = waypoint_detail::walk(
          pts[k - 1], pts[k], [&](const Cell& c, double, double) { return known_[index(c)] == 0U; },
          [](const Cell&) { return true; });
    }
  }
  if (!ok) {
    ++summary_.rejected;
    return;
  }
  ++summary_.plans;
  pts_ = pts;
  has_via_ = false;
  off_plan_ = false;
  for (std::size_t k = 0; k + 1 < pts_.size(); ++k) {
    const Vec3 a = svd::centre(pts_[k]);
    const Vec3 ab = svd::centre(pts_[k + 1]) - a;
    const double t = (p_ - a).dot(ab) / ab.squaredNorm();
    if (t < -svd::kEps || t >= 1.0 - svd::kEps) continue;
    if ((a + std::max(t, 0.0) * ab - p_).norm() > svd::kOnSegment) continue;
    target_ = k + 1;
    return;
  }
  has_via_ = true;
  via_ = svd::centre(cell_);
  for (std::size_t k = 0; k < pts_.size(); ++k) {
    if (pts_[k] == cell_) {
      target_ = k + 1;
      return;
    }
  }
  target_ = pts_.size();
  off_plan_ = true;
}

// Track distance from the vehicle to the first cell of its remaining plan
// that it knows is blocked (the crossed cells, and the touched ones unless
// corner cutting); infinity if none within kLookAhead.
double SimVehicle::blocked_ahead() const {
  double along = 0.0;
  Vec3 from = p_;
  if (has_via_) {
    along = (via_ - p_).norm();  // inside the vehicle's own (free) cell
    from = via_;
  }
  for (std::size_t k = target_; k < pts_.size() && along < svd::kLookAhead; ++k) {
    const Cell a = k == target_ ? Cell{static_cast<std::int32_t>(std::lround(from.x())),
                                       static_cast<std::int32_t>(std::lround(from.y())),
                                       static_cast<std::int32_t>(std::lround(from.z()))}
                                : pts_[k - 1];
    const Cell b = pts_[k];
    // the first leg starts mid-segment: measure from the segment's start
    const Cell seg_a = (k == target_ && !has_via_ && k > 0) ? pts_[k - 1] : a;
    const double len = (svd::centre(b) - svd::centre(seg_a)).norm();
    const double offset =
        (k == target_ && !has_via_ && k > 0) ? (p_ - svd::centre(seg_a)).norm() : 0.0;
    double hit = -1.0;
    double last_t = 0.0;
    (void)waypoint_detail::walk(
        seg_a, b,
        [&](const Cell& c, double t0, double t1) {
          last_t = t1;
          if (t1 * len < offset) return true;  // behind the vehicle
          if (known_[index(c)] != 0U) {
            hit = std::max(0.0, t0 * len - offset);
            return false;
          }
          return true;
        },
        [&](const Cell& c) {
          if (s_.corner_cutting || !in_grid(c) || known_[index(c)] == 0U) return true;
          if (last_t * len < offset) return true;
          hit = std::max(0.0, last_t * len - offset);
          return false;
        });
    if (hit >= 0.0) return along + hit;
    along += len - offset;
    from = svd::centre(b);
  }
  return std::numeric_limits<double>::infinity();
}

void SimVehicle::check_truth() {
  const Cell c{static_cast<std::int32_t>(std::lround(p_.x())),
               static_cast<std::int32_t>(std::lround(p_.y())),
               static_cast<std::int32_t>(std::lround(p_.z()))};
  if (!in_grid(c)) {
    fail("left the grid at " + svd::cell_text(c, s_.dim));
    return;
  }
  const Vec3 d = p_ - svd::centre(c);
  const double inside = 0.5 - 1e-7;
  if (truth(c) && std::abs(d.x()) < inside && std::abs(d.y()) < inside && std::abs(d.z()) < inside)
    fail("entered the blocked cell " + svd::cell_text(c, s_.dim) + " (truth map)");
}

// The cell changes only once the vehicle is clearly out of the old one
// (no flicker on a shared face or corner).
void SimVehicle::update_cell() {
  const Vec3 d = p_ - svd::centre(cell_);
  const double keep = 0.5 + 1e-7;
  if (std::abs(d.x()) <= keep && std::abs(d.y()) <= keep && std::abs(d.z()) <= keep) return;
  const Cell c{static_cast<std::int32_t>(std::lround(p_.x())),
               static_cast<std::int32_t>(std::lround(p_.y())),
               static_cast<std::int32_t>(std::lround(p_.z()))};
  auto sign = [](std::int32_t v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); };
  heading_[0] = sign(c.x - cell_.x);
  heading_[1] = sign(c.y - cell_.y);
  heading_[2] = sign(c.z - cell_.z);
  cell_ = c;
  if (in_grid(c)) sense();
}

void SimVehicle::closest_approach() {
  const std::int32_t w = svd::kClosestWindow;
  const std::int32_t wz = s_.dim == 2 ? 0 : w;
  for (std::int32_t dz = -wz; dz <= wz; ++dz) {
    for (std::int32_t dy = -w; dy <= w; ++dy) {
      for (std::int32_t dx = -w; dx <= w; ++dx) {
        const Cell c{cell_.x + dx, cell_.y + dy, cell_.z + dz};
        if (!in_grid(c) || !truth(c)) continue;
        const Vec3 d = (p_ - svd::centre(c)).cwiseAbs() - Vec3(0.5, 0.5, 0.5);
        const double dist = d.cwiseMax(0.0).norm();
        if (summary_.closest < 0.0 || dist < summary_.closest) summary_.closest = dist;
      }
    }
  }
}

void SimVehicle::move(double dt) {
  const Vec3 w = s_.current.at(cell_);
  const double speed = s_.params.speed;
  double left = dt;
  while (left > svd::kEps && !finished()) {
    const bool hold = !pending_.empty() || pts_.empty() || (!has_via_ && target_ >= pts_.size()) ||
                      blocked_ahead() < svd::kHoldDistance;
    if (hold) break;
    const Vec3 goal = has_via_ ? via_ : svd::centre(pts_[target_]);
    const Vec3 d = goal - p_;
    const double dist = d.norm();
    if (dist < svd::kEps) {
      if (has_via_) {
        has_via_ = false;
      } else {
        ++target_;
      }
      continue;
    }
    const Vec3 e = d / dist;
    const double vg = ground_speed(e, w, speed);
    if (vg <= svd::kEps) break;  // no headway against the current: hold
    const double travel = std::min(dist, vg * left);
    p_ += e * travel;
    if (travel >= dist) p_ = goal;
    summary_.distance += travel;
    summary_.energy += speed * travel / vg;
    left -= travel / vg;
    summary_.time_s += travel / vg;
    update_cell();
    check_truth();
    closest_approach();
    if (cell_ == s_.goal && summary_.failure.empty()) summary_.arrived = true;
  }
  if (left > svd::kEps && !finished()) {
    // holding station: the water speed that cancels the current
    summary_.energy += std::min(w.norm(), speed) * left;
    summary_.time_s += left;
  }
}

void SimVehicle::send_position(std::vector<hal::CanFrame>& out) {
  if (!in_grid(cell_)) return;
  node::VehiclePositionMsg m;
  m.cell = node::CanCell{static_cast<std::uint16_t>(cell_.x), static_cast<std::uint16_t>(cell_.y),
                         static_cast<std::uint16_t>(cell_.z)};
  m.heading_dx = static_cast<std::int8_t>(heading_[0]);
  m.heading_dy = static_cast<std::int8_t>(heading_[1]);
  m.heading_dz = static_cast<std::int8_t>(heading_[2]);
  m.counter = counters_[0];
  hal::CanFrame f;
  if (node::encode(m, f) == node::EncodeStatus::kOk) {
    out.push_back(f);
    counters_[0] = static_cast<std::uint8_t>((counters_[0] + 1U) % node::kCanCounterModulo);
  }
}

void SimVehicle::step(double dt, std::vector<hal::CanFrame>& out) {
  if (!finished()) {
    const double vmax = s_.params.speed + s_.current.at(cell_).norm();
    const auto n = static_cast<int>(std::ceil(dt * vmax / svd::kMaxSubStep));
    const int subs = std::max(n, 1);
    for (int i = 0; i < subs && !finished(); ++i) move(dt / subs);
  }
  send_position(out);
  std::size_t sent = 0;
  while (sent < kMaxReportsPerStep && !pending_.empty()) {
    const Cell q = pending_.front();
    pending_.erase(pending_.begin());
    node::ObstacleReportMsg m;
    m.min = node::CanCell{static_cast<std::uint16_t>(q.x), static_cast<std::uint16_t>(q.y),
                          static_cast<std::uint16_t>(q.z)};
    m.max = m.min;
    m.action = node::ObstacleAction::kAppear;
    m.counter = counters_[1];
    hal::CanFrame f;
    if (node::encode(m, f) != node::EncodeStatus::kOk) continue;
    out.push_back(f);
    counters_[1] = static_cast<std::uint8_t>((counters_[1] + 1U) % node::kCanCounterModulo);
    ++summary_.reports;
    ++sent;
  }
  if (off_plan_ && !finished() && summary_.time_s - last_replan_request_ >= replan_period_s) {
    node::CommandMsg m;
    m.command = node::CommandType::kReplan;
    m.counter = counters_[2];
    hal::CanFrame f;
    if (node::encode(m, f) == node::EncodeStatus::kOk) {
      out.push_back(f);
      counters_[2] = static_cast<std::uint8_t>((counters_[2] + 1U) % node::kCanCounterModulo);
      last_replan_request_ = summary_.time_s;
      ++summary_.replan_requests;
    }
  }
}

}  // namespace auvplan::sim
