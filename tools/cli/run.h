// Executing a scenario (docs/scenarios.md): plan, follow the path one move at
// a time, apply events when their move count is reached, replan
// incrementally, and record every plan with its metrics. Host-only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "auvplan/core/metrics.h"
#include "scenario.h"

namespace auvplan::cli {

enum class RunStatus { kOk, kNoPath, kInvalidInput, kCapacityExceeded };

/// "ok", "no_path", "invalid_input", "capacity_exceeded".
const char* run_status_name(RunStatus s) noexcept;
/// The process exit code for a status: 0, 2, 3, 4.
int exit_code(RunStatus s) noexcept;

struct PlanRecord {
  std::vector<Cell> path;  ///< empty when the plan failed
  bool has_metrics = false;
  PathMetrics metrics{};
  /// Line-of-sight waypoints of `path` (core/waypoints.h), first and last
  /// cell included; empty when the plan failed.
  std::vector<Cell> waypoints;
  bool has_waypoint_metrics = false;
  PathMetrics waypoint_metrics{};  ///< flown along the waypoint segments
  double cells_flown_cost = 0.0;   ///< the cell path flown the same way
};

struct ReplanRecord {
  std::int64_t after_moves = 0;
  Cell at{};
  std::uint64_t expansions = 0;
  std::int64_t micros = 0;
  /// Repair work of this replan, from the planner's stats() across the
  /// events and plan(): planner states re-derived (stats().rederived) and
  /// cells whose distance the field reported changed (stats().field_reports).
  std::uint64_t rederived = 0;
  std::uint64_t field_changed = 0;
  PlanRecord plan;
  std::int64_t discovered = -1;  ///< sensor missions: cells learned at this move
  std::vector<Box> placed;       ///< on_path boxes placed at this move (after clipping)
};

/// Sensor missions (docs/scenarios.md, "Sensor missions"): totals over the initial plan and
/// every replan, and the same mission planned from scratch after every
/// change (the repeated-search baseline). micros: CPU time of the thread
/// spent telling each planner the learned cells and planning (the baseline:
/// restart() and plan()), so other processes do not count.
struct MissionTotals {
  std::uint64_t replans = 0;
  std::uint64_t expansions = 0;
  std::int64_t micros = 0;
  std::uint64_t baseline_expansions = 0;
  std::int64_t baseline_micros = 0;
  std::uint64_t discovered = 0;  ///< cells whose state the vehicle learned
};

struct RunResult {
  RunStatus status = RunStatus::kOk;
  std::string error;  ///< set unless kOk
  int dim = 2;
  std::string planner;  ///< e.g. "lattice (exact, k > 0)"
  PlanRecord initial;
  std::uint64_t initial_expansions = 0;
  std::int64_t initial_micros = 0;
  PlanRecord executed;  ///< always starts at the start cell
  std::vector<ReplanRecord> replans;
  std::vector<std::size_t> unapplied_events;  ///< indices into Scenario::events
  bool capacity_retried = false;              ///< the default capacities were too small
  std::size_t arena_bytes = 0;
  bool mission = false;  ///< the scenario has a sensor
  MissionTotals totals{};
};

/// The CLI refuses planner memory beyond this (exit 4, capacity_exceeded).
constexpr std::size_t kMaxArenaBytes = std::size_t{4} << 30U;

/// The run move by move, for `auvplan plot --animate` / `--frames`: every
/// change of the true map and of the map the planner was told, each with
/// the number of moves made when it happened (0: before the first plan),
/// in order; both start from an all-free map. Cells are x + W (y + H z).
struct Timeline {
  struct Change {
    std::int64_t move = 0;
    std::uint32_t cell = 0;
    bool blocked = false;
  };
  std::vector<Change> truth;
  std::vector<Change> known;
  /// Sensor missions: per cell, the move at which the sonar first saw it
  /// (-1: never); empty otherwise.
  std::vector<std::int32_t> seen_at;
};

/// Runs the scenario to the goal or to the first failure. Never throws for
/// planning outcomes (std::bad_alloc aside). With `timeline`, also records
/// it (one entry per changed cell: O(cells changed) memory, and for sensor
/// missions one more sonar scan per move).
RunResult run_scenario(const Scenario& s, Timeline* timeline = nullptr);

}  // namespace auvplan::cli
