// The simulated vehicle of auvplan-sim (docs/sim.md):
// kinematics in the scenario's current, plan following, a sonar on the
// truth map and the mission checks. No CAN here: frames go in through
// on_frame() and out through step(), so tests can drive it without a bus.
// Host only (allocates at construction and for plans).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <auvplan/core/current_field.h>
#include <auvplan/core/geometry.h>
#include <auvplan/hal/can_bus.h>

#include "scenario.h"

namespace auvplan::sim {

/// One line of the mission summary (docs/sim.md).
struct SimSummary {
  bool arrived = false;
  std::string failure;                ///< why the mission failed (empty: no failure)
  double time_s = 0.0;                ///< simulated time
  double distance = 0.0;              ///< over ground, cells
  double energy = 0.0;                ///< through-water distance, cells (energy model unit)
  std::uint32_t plans = 0;            ///< plans adopted (the first included)
  std::uint32_t rejected = 0;         ///< complete plans not adopted (cross a known obstacle)
  std::uint32_t reports = 0;          ///< ObstacleReport frames sent
  std::uint32_t discovered = 0;       ///< truth-blocked cells the sonar found
  std::uint32_t replan_requests = 0;  ///< Command replan sent (vehicle off the plan)
  double closest = -1.0;              ///< least distance to a blocked cell's cube (-1: none seen)
  double closest_window = 0.0;        ///< cells searched around the vehicle for `closest`
};

class SimVehicle {
 public:
  /// Frames per step at most (ObstacleReports beyond it wait).
  static constexpr std::size_t kMaxReportsPerStep = 24;

  /// The truth map is the scenario's obstacles plus every event's `add`
  /// box (hidden obstacles; on_path and clear entries are not simulated).
  /// The sonar is `sensor:` (none: the node knows the map, nothing is
  /// reported). The node's prior: the static obstacles when prior is static
  /// or there is no sensor. O(cells).
  explicit SimVehicle(const cli::Scenario& s);

  /// A frame from the bus: PlanHeader and Waypoint build the next plan
  /// (adopted when complete, sequence without gaps); anything else is
  /// ignored. O(1) amortised.
  void on_frame(const hal::CanFrame& frame);

  /// Advances the vehicle by dt seconds of simulated time (in sub-steps of
  /// at most 0.25 cell), senses after every cell change, and appends the
  /// frames to send: one VehiclePosition, then pending ObstacleReports (at
  /// most kMaxReportsPerStep), then a Command replan when the vehicle is off
  /// its plan (at most once per `replan_period_s` of simulated time).
  /// O(dt V + sonar cells + plan length).
  void step(double dt, std::vector<hal::CanFrame>& out);

  [[nodiscard]] bool finished() const noexcept {
    return summary_.arrived || !summary_.failure.empty();
  }
  [[nodiscard]] const SimSummary& summary() const noexcept { return summary_; }
  [[nodiscard]] Cell cell() const noexcept { return cell_; }
  [[nodiscard]] const Vec3& position() const noexcept { return p_; }
  /// Marks the mission failed (e.g. timeout) unless it already ended.
  void fail(const std::string& why);
  double replan_period_s = 2.0;

 private:
  std::size_t index(const Cell& c) const noexcept;
  bool in_grid(const Cell& c) const noexcept;
  bool truth(const Cell& c) const noexcept { return truth_[index(c)] != 0U; }
  void sense();
  void adopt(const std::vector<Cell>& pts);
  double blocked_ahead() const;
  void move(double dt);
  void update_cell();
  void check_truth();
  void closest_approach();
  void send_position(std::vector<hal::CanFrame>& out);

  const cli::Scenario& s_;
  std::vector<std::uint8_t> truth_;
  std::vector<std::uint8_t> known_;  ///< what the node has been told (prior + reports)
  std::vector<Cell> pending_;        ///< detections not yet sent, nearest first
  Vec3 p_ = Vec3::Zero();
  Cell cell_{};
  int heading_[3] = {0, 0, 0};
  // the plan: the vehicle flies via_ (if set), then pts_[target_..]
  std::vector<Cell> pts_;
  std::size_t target_ = 0;
  bool has_via_ = false;
  Vec3 via_ = Vec3::Zero();
  bool off_plan_ = false;
  double last_replan_request_ = -1e9;
  // plan being received
  std::uint16_t rx_id_ = 0;
  std::uint32_t rx_count_ = 0;
  bool rx_active_ = false;
  std::vector<Cell> rx_pts_;
  std::uint8_t counters_[3] = {0, 0, 0};  ///< position, obstacle, command
  SimSummary summary_;
};

}  // namespace auvplan::sim
