#include "run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <map>
#include <memory>
#include <sstream>

#include "auvplan/core/arena.h"
#include "auvplan/core/cost_model.h"
#include "auvplan/core/grid_planner.h"
#include "auvplan/core/status.h"
#include "auvplan/core/waypoints.h"
#include "sonar.h"

#if defined(__clang__)
#define AUVPLAN_PROFILE_POINT __attribute__((noinline))
#else
#define AUVPLAN_PROFILE_POINT __attribute__((noipa))
#endif

namespace auvplan::cli {

const char* run_status_name(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kNoPath: return "no_path";
    case RunStatus::kInvalidInput: return "invalid_input";
    case RunStatus::kCapacityExceeded: return "capacity_exceeded";
  }
  return "unknown";
}

int exit_code(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::kOk: return 0;
    case RunStatus::kNoPath: return 2;
    case RunStatus::kInvalidInput: return 3;
    case RunStatus::kCapacityExceeded: return 4;
  }
  return 3;
}

namespace {

template <int kDim, bool kLattice>
class Runner {
 public:
  using Planner = GridPlanner<kDim, CostModel<kDim>, kLattice>;
  using M = Moves<kDim>;
  using Clock = std::chrono::steady_clock;

  Runner(const Scenario& s, Timeline* timeline)
      : s_(s), sensing_(s.sensor.enabled), timeline_(timeline) {}

  /// One attempt with `cfg`; false when a capacity ran out (the caller may
  /// retry with more room), r then holds the failure.
  bool attempt(const PlannerConfig& cfg, RunResult& r) {
    r = RunResult{};
    r.dim = kDim;
    r.mission = sensing_;
    r.planner = kLattice ? "lattice (cell x heading, exact with steering)"
                         : (s_.params.k > 0.0 ? "plain (greedy steering extraction)" : "plain");
    const std::size_t bytes = Planner::bytes_required(cfg, s_.params);
    r.arena_bytes = bytes * (sensing_ ? 2U : 1U);
    if (r.arena_bytes > kMaxArenaBytes) {
      fail(r, RunStatus::kCapacityExceeded,
           "the planner needs " + std::to_string(r.arena_bytes >> 20U) +
               " MiB, more than the CLI's limit of " + std::to_string(kMaxArenaBytes >> 20U) +
               " MiB");
      return true;  // more room cannot help
    }
    // the planner, and for sensor missions the from-scratch baseline
    const int planners = sensing_ ? 2 : 1;
    for (int k = 0; k < planners; ++k) {
      memory_[k].assign(bytes, 0);
      Arena arena(memory_[k].data(), memory_[k].size());
      planners_[k] = std::make_unique<Planner>();
      // the baseline plans from scratch: it has no last path to reuse
      PlannerConfig own = cfg;
      own.reuse_path_suffix = k == 0;
      if (!core_ok(r, planners_[k]->init(arena, own, s_.params), "init"))
        return r.status != RunStatus::kCapacityExceeded;
    }
    planner_ = planners_[0].get();
    baseline_ = sensing_ ? planners_[1].get() : nullptr;
    const std::size_t cells = static_cast<std::size_t>(s_.dims.width) *
                              static_cast<std::size_t>(s_.dims.height) *
                              static_cast<std::size_t>(s_.dims.depth);
    truth_.assign(cells, 0);
    known_.assign(cells, 0);
    move_ = 0;
    if (timeline_ != nullptr) {
      *timeline_ = Timeline{};
      if (sensing_) timeline_->seen_at.assign(cells, -1);
    }

    // the planners know the static map unless the sensor has no prior
    const bool tell_static = !sensing_ || s_.sensor.prior_static;
    for (const Box& b : s_.obstacles) {
      paint(b, true);
      if (tell_static && !tell_box(r, b, true)) return true;
    }
    if (s_.current.per_cell()) {
      for (std::int32_t z = 0; z < s_.dims.depth; ++z) {
        for (std::int32_t y = 0; y < s_.dims.height; ++y) {
          for (std::int32_t x = 0; x < s_.dims.width; ++x) {
            const Cell c{x, y, z};
            for (Planner* p : {planner_, baseline_}) {
              if (p != nullptr && !core_ok(r, p->set_current(c, s_.current.at(c)), "current"))
                return true;
            }
          }
        }
      }
    }
    std::map<std::int64_t, std::vector<std::size_t>> pending;
    for (std::size_t i = 0; i < s_.events.size(); ++i) {
      if (s_.events[i].after_moves == 0) {
        if (!apply(r, s_.events[i], tell_static, nullptr)) return true;
      } else {
        pending[s_.events[i].after_moves].push_back(i);
      }
    }
    for (Planner* p : {planner_, baseline_}) {
      if (p == nullptr) continue;
      if (!core_ok(r, p->set_goal(s_.goal), "goal")) return true;
      if (!core_ok(r, p->set_start(s_.start, Planner::kNoHeading), "start")) return true;
    }

    // The executed path starts at the start cell, whatever happens next.
    Cell vehicle = s_.start;
    int heading = Planner::kNoHeading;
    std::vector<std::uint32_t> route;  // storage indices of the path being followed
    r.executed.path.push_back(vehicle);
    r.executed.has_metrics = true;

    if (sensing_) {
      const std::int64_t learned = sense(vehicle, heading);
      r.totals.discovered += static_cast<std::uint64_t>(learned);
    }
    std::uint64_t expansions = 0;
    std::int64_t micros = 0;
    Status st = Status::kOk;
    if (sensing_) {
      if (!mission_plan(r, vehicle, heading, expansions, micros, st)) return true;
    } else {
      st = timed_plan(*planner_, expansions, micros);
    }
    // after plan(): the distance field is current once the planner has run
    if (planner_->cost().dangerous(planner_->grid().index(vehicle))) r.executed.metrics.num += 1.0;
    r.initial_expansions = expansions;
    r.initial_micros = micros;
    if (st == Status::kOk) {
      r.initial = record(route, M::kCount);
    } else {
      if (!plan_failed(r, st, "initial plan")) return false;
      finish(r, pending);
      return true;
    }

    std::int64_t moves = 0;
    std::size_t pos = 0;
    while (vehicle != s_.goal) {
      // one move along the current route, its metrics on today's map
      const std::uint32_t pair[2] = {route[pos], route[pos + 1]};
      const Cell next = planner_->grid().cell(pair[1]);
      if (truth_[local(next)] != 0U) {
        // cannot happen: the cells next to the vehicle are always sensed
        fail(r, RunStatus::kInvalidInput,
             "internal error: the plan enters " + format_cell(next, kDim) +
                 ", which the map blocks");
        finish(r, pending);
        return true;
      }
      PathMetrics m;
      (void)path_metrics(planner_->grid(), planner_->cost(), pair, 2, heading, m);
      PathMetrics& e = r.executed.metrics;
      e.L += m.L;
      e.moves += m.moves;
      e.turn += m.turn;
      e.energy += m.energy;
      e.delta_sum += m.delta_sum;
      e.cost += m.cost;
      if (planner_->cost().dangerous(pair[1])) e.num += 1.0;
      heading = M::index_of(next.x - vehicle.x, next.y - vehicle.y, next.z - vehicle.z);
      vehicle = next;
      ++pos;
      ++moves;
      move_ = moves;
      r.executed.path.push_back(vehicle);
      if (vehicle == s_.goal) break;

      ReplanRecord rp;
      const std::uint64_t rederived0 = planner_->stats().rederived;
      const std::uint64_t field0 = planner_->stats().field_reports;
      const auto due = pending.find(moves);
      const bool events = due != pending.end();
      if (events) {
        for (const std::size_t i : due->second) {
          if (!apply(r, s_.events[i], !sensing_, &rp.placed, &route, pos, vehicle)) return true;
        }
        pending.erase(due);
        if (truth_[local(vehicle)] != 0U) {
          fail(r, RunStatus::kNoPath,
               "after " + std::to_string(moves) + " moves: an event blocks the vehicle's cell " +
                   format_cell(vehicle, kDim));
          finish(r, pending);
          return true;
        }
      }
      std::int64_t learned = 0;
      if (sensing_) {
        learned = sense(vehicle, heading);
        r.totals.discovered += static_cast<std::uint64_t>(learned);
        rp.discovered = learned;
      }
      // a sensor mission replans when it learned something; a scripted
      // one when its events fired
      if (sensing_ ? learned == 0 : !events) continue;
      rp.after_moves = moves;
      rp.at = vehicle;
      Status rs = Status::kOk;
      if (sensing_) {
        if (!mission_plan(r, vehicle, heading, rp.expansions, rp.micros, rs)) return true;
      } else {
        if (!core_ok(r, planner_->set_start(vehicle, heading), "start")) return true;
        rs = timed_plan(*planner_, rp.expansions, rp.micros);
      }
      rp.rederived = planner_->stats().rederived - rederived0;
      rp.field_changed = planner_->stats().field_reports - field0;
      ++r.totals.replans;
      if (rs == Status::kOk) rp.plan = record(route, heading);
      r.replans.push_back(rp);
      if (rs != Status::kOk) {
        if (!plan_failed(r, rs,
                         "replan after " + std::to_string(moves) + " moves at " +
                             format_cell(vehicle, kDim))) {
          return false;
        }
        finish(r, pending);
        return true;
      }
      pos = 0;
    }
    finish(r, pending);
    return true;
  }

 private:
  static std::int64_t micros_since(Clock::time_point t0) {
    return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
  }

  // CPU time of this thread (ns): the mission totals must not count the
  // other processes of a shared machine.
  static std::int64_t cpu_nanos() {
    timespec ts{};
    (void)clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  }

  // The planning calls of each planner under their own names, so that a
  // profile can collect one of them (valgrind --tool=callgrind
  // --collect-atstart=no --toggle-collect='*incremental_calls*').
  // (noipa: GCC would otherwise fold the two identical bodies into one.)
  template <class F>
  AUVPLAN_PROFILE_POINT static Status incremental_calls(F&& f) {
    return f();
  }
  template <class F>
  AUVPLAN_PROFILE_POINT static Status baseline_calls(F&& f) {
    return f();
  }
  template <class F>
  Status on_own_planner(const Planner& p, F&& f) {
    return &p == baseline_ ? baseline_calls(f) : incremental_calls(f);
  }

  // plan() of a scripted run (no baseline).
  Status timed_plan(Planner& p, std::uint64_t& expansions, std::int64_t& micros) {
    const std::uint64_t before = p.stats().search.expansions;
    const auto t0 = Clock::now();
    const Status st = on_own_planner(p, [&p] { return p.plan(); });
    micros = micros_since(t0);
    expansions = p.stats().search.expansions - before;
    return st;
  }

  // A sensor mission's plan: each planner is told the cells just learned
  // (changes_), the vehicle's cell and heading, and plans (the baseline
  // from scratch: restart() first), all in one thread-CPU interval per
  // planner; the two intervals are back to back, so one clock read ends
  // the first and starts the second (a read costs about 0.4 us here, as
  // much as a small replan's search). `micros` is the wall time of the
  // incremental plan() alone. False: a core call failed (r holds it).
  bool mission_plan(RunResult& r, const Cell& vehicle, int heading, std::uint64_t& expansions,
                    std::int64_t& micros, Status& planned) {
    Status told[2] = {Status::kOk, Status::kOk};
    Status result[2] = {Status::kOk, Status::kOk};
    const std::uint64_t before[2] = {planner_->stats().search.expansions,
                                     baseline_->stats().search.expansions};
    std::int64_t clock[3] = {cpu_nanos(), 0, 0};
    for (int k = 0; k < 2; ++k) {
      Planner& p = k == 0 ? *planner_ : *baseline_;
      result[k] = on_own_planner(p, [&, k] {
        for (const Cell& q : changes_) {
          told[k] = p.set_blocked(q, truth_[local(q)] != 0U);
          if (told[k] != Status::kOk) return told[k];
        }
        told[k] = p.set_start(vehicle, heading);
        if (told[k] != Status::kOk) return told[k];
        if (k == 1) {
          p.restart();
          return p.plan();
        }
        const auto t0 = Clock::now();
        const Status st = p.plan();
        micros = micros_since(t0);
        return st;
      });
      clock[k + 1] = cpu_nanos();
      cpu_[k] += clock[k + 1] - clock[k];
    }
    changes_.clear();
    for (int k = 0; k < 2; ++k) {
      if (!core_ok(r, told[k], "sensor")) return false;
    }
    expansions = planner_->stats().search.expansions - before[0];
    r.totals.expansions += expansions;
    r.totals.baseline_expansions += baseline_->stats().search.expansions - before[1];
    r.totals.micros = cpu_[0] / 1000;
    r.totals.baseline_micros = cpu_[1] / 1000;
    planned = result[0];
    return true;
  }

  std::size_t local(const Cell& c) const {
    return static_cast<std::size_t>(c.x) +
           static_cast<std::size_t>(s_.dims.width) *
               (static_cast<std::size_t>(c.y) +
                static_cast<std::size_t>(s_.dims.height) * static_cast<std::size_t>(c.z));
  }

  void paint(const Box& b, bool blocked) {
    const auto v = static_cast<std::uint8_t>(blocked ? 1U : 0U);
    for (std::int32_t z = b.lo.z; z <= b.hi.z; ++z) {
      for (std::int32_t y = b.lo.y; y <= b.hi.y; ++y) {
        for (std::int32_t x = b.lo.x; x <= b.hi.x; ++x) {
          const std::size_t i = local(Cell{x, y, z});
          if (timeline_ != nullptr && truth_[i] != v)
            timeline_->truth.push_back({move_, static_cast<std::uint32_t>(i), blocked});
          truth_[i] = v;
        }
      }
    }
  }

  bool tell_box(RunResult& r, const Box& b, bool blocked) {
    for (Planner* p : {planner_, baseline_}) {
      if (p != nullptr && !core_ok(r, p->set_box(b.lo, b.hi, blocked), b.field)) return false;
    }
    // known_ follows what the planners were told (the timeline lists each change)
    const auto v = static_cast<std::uint8_t>(blocked ? 1U : 0U);
    for (std::int32_t z = b.lo.z; z <= b.hi.z; ++z) {
      for (std::int32_t y = b.lo.y; y <= b.hi.y; ++y) {
        for (std::int32_t x = b.lo.x; x <= b.hi.x; ++x) {
          const std::size_t i = local(Cell{x, y, z});
          if (known_[i] == v) continue;
          known_[i] = v;
          if (timeline_ != nullptr)
            timeline_->known.push_back({move_, static_cast<std::uint32_t>(i), blocked});
        }
      }
    }
    return true;
  }

  // The vehicle at `v` (arrived with move `heading`) looks around: every
  // cell within the range, inside the field of view and in line of sight
  // (the segment between the centres crosses no blocked cell before it),
  // plus its neighbours (always: contact), takes its true state. Returns the
  // number of cells whose state changed for the planner; they wait in
  // changes_ for mission_plan(), which tells the planners.
  std::int64_t sense(const Cell& v, int heading) {
    Vec3 dir = Vec3::Zero();
    if (heading != Planner::kNoHeading) {
      const auto m = M::move(heading);
      dir = Vec3(m.dx, m.dy, m.dz);
    }
    std::int64_t learned = 0;
    sonar_scan(
        planner_->grid().dims(), kDim, s_.sensor, v, dir,
        [&](const Cell& q) { return truth_[local(q)] != known_[local(q)]; },  // something to learn
        [&](const Cell& q) { return truth_[local(q)] != 0U; },
        [&](const Cell& q) {
          known_[local(q)] = truth_[local(q)];
          changes_.push_back(q);
          ++learned;
        });
    if (timeline_ != nullptr) {
      for (const Cell& q : changes_) {
        const auto i = static_cast<std::uint32_t>(local(q));
        timeline_->known.push_back({move_, i, truth_[i] != 0U});
      }
      std::vector<std::int32_t>& seen = timeline_->seen_at;
      sonar_scan(
          planner_->grid().dims(), kDim, s_.sensor, v, dir,
          [&](const Cell& q) { return seen[local(q)] < 0; },
          [&](const Cell& q) { return truth_[local(q)] != 0U; },
          [&](const Cell& q) { seen[local(q)] = static_cast<std::int32_t>(move_); });
    }
    // the planners are told by the next mission_plan() (changes_)
    return learned;
  }

  PlanRecord record(std::vector<std::uint32_t>& route, int incoming) {
    const Planner& p = *planner_;
    PlanRecord out;
    route.clear();
    for (std::uint32_t k = 0; k < p.path_size(); ++k) {
      const Cell c = p.path_cell(k);
      out.path.push_back(c);
      route.push_back(p.grid().index(c));
    }
    const auto n = static_cast<std::uint32_t>(route.size());
    out.has_metrics =
        path_metrics(p.grid(), p.cost(), route.data(), n, incoming, out.metrics) == Status::kOk;
    scratch_.resize(n);
    keep_.resize(n);
    std::uint32_t count = 0;
    if (prune_waypoints(p.grid(), p.cost(), route.data(), n, incoming,
                        s_.waypoints.max_cost_increase, scratch_.data(), keep_.data(), n,
                        count) == Status::kOk) {
      std::vector<std::uint32_t> wp(count);
      for (std::uint32_t k = 0; k < count; ++k) {
        wp[k] = route[keep_[k]];
        out.waypoints.push_back(out.path[keep_[k]]);
      }
      PathMetrics cells;
      out.has_waypoint_metrics =
          flown_metrics(p.grid(), p.cost(), wp.data(), count, incoming, out.waypoint_metrics) ==
              Status::kOk &&
          flown_metrics(p.grid(), p.cost(), route.data(), n, incoming, cells) == Status::kOk;
      out.cells_flown_cost = cells.cost;
    }
    return out;
  }

  // The changes of event e: to the truth, and to the planners when `tell`.
  // on_path boxes are placed on `route` (from position pos, the vehicle at
  // `vehicle`) and listed in `placed`.
  bool apply(RunResult& r, const Event& e, bool tell, std::vector<Box>* placed,
             const std::vector<std::uint32_t>* route = nullptr, std::size_t pos = 0,
             const Cell& vehicle = Cell{}) {
    for (const Box& b : e.add) {
      paint(b, true);
      if (tell && !tell_box(r, b, true)) return false;
    }
    if (route != nullptr) {
      for (const OnPath& o : e.add_on_path) {
        Box b;
        if (!place(o, *route, pos, vehicle, b)) continue;
        paint(b, true);
        if (tell && !tell_box(r, b, true)) return false;
        if (placed != nullptr) placed->push_back(b);
      }
    }
    for (const Box& b : e.clear) {
      paint(b, false);
      if (tell && !tell_box(r, b, false)) return false;
    }
    return true;
  }

  // The box of `o` centred on the route cell o.ahead moves ahead (the last
  // one if the route is shorter), clipped to the grid, then shrunk so that
  // it covers neither the vehicle nor the goal. false: nothing is left.
  bool place(const OnPath& o, const std::vector<std::uint32_t>& route, std::size_t pos,
             const Cell& vehicle, Box& out) const {
    const std::size_t at = std::min(route.size() - 1U, pos + static_cast<std::size_t>(o.ahead));
    const Cell c = planner_->grid().cell(route[at]);
    std::int32_t lo[3] = {c.x, c.y, c.z};
    std::int32_t hi[3] = {c.x, c.y, c.z};
    const std::int32_t size[3] = {o.size.x, o.size.y, kDim == 2 ? 1 : o.size.z};
    const std::int32_t lim[3] = {s_.dims.width, s_.dims.height, s_.dims.depth};
    for (int i = 0; i < 3; ++i) {
      lo[i] -= (size[i] - 1) / 2;
      hi[i] = lo[i] + size[i] - 1;
      lo[i] = std::max(lo[i], 0);
      hi[i] = std::min(hi[i], lim[i] - 1);
    }
    for (const Cell& keep_out : {vehicle, s_.goal}) {
      if (!exclude(lo, hi, keep_out)) return false;
    }
    out = Box{Cell{lo[0], lo[1], lo[2]}, Cell{hi[0], hi[1], hi[2]}, o.field};
    return true;
  }

  // Shrinks [lo, hi] along one axis so that it no longer holds `p`, keeping
  // as many cells as possible (ties: the lower axis, then the low side).
  static bool exclude(std::int32_t* lo, std::int32_t* hi, const Cell& p) {
    const std::int32_t v[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i) {
      if (v[i] < lo[i] || v[i] > hi[i]) return true;
    }
    std::int64_t best = 0;
    int best_axis = -1;
    bool best_low = false;
    for (int i = 0; i < 3; ++i) {
      std::int64_t other = 1;
      for (int j = 0; j < 3; ++j) {
        if (j != i) other *= hi[j] - lo[j] + 1;
      }
      const std::int64_t low_part = static_cast<std::int64_t>(v[i] - lo[i]) * other;
      const std::int64_t high_part = static_cast<std::int64_t>(hi[i] - v[i]) * other;
      if (low_part > best) {
        best = low_part;
        best_axis = i;
        best_low = true;
      }
      if (high_part > best) {
        best = high_part;
        best_axis = i;
        best_low = false;
      }
    }
    if (best_axis < 0) return false;
    if (best_low) {
      hi[best_axis] = v[best_axis] - 1;
    } else {
      lo[best_axis] = v[best_axis] + 1;
    }
    return true;
  }

  // A core call that should not fail on validated input; a failure is
  // reported, not hidden (capacity as such, anything else as invalid input).
  bool core_ok(RunResult& r, Status st, const std::string& what) const {
    if (st == Status::kOk) return true;
    fail(r,
         st == Status::kCapacityExceeded ? RunStatus::kCapacityExceeded : RunStatus::kInvalidInput,
         s_.file + ": " + what + ": the core rejected it (" + status_name(st) + ")");
    return false;
  }

  // false: capacity ran out (retry).
  bool plan_failed(RunResult& r, Status st, const std::string& when) const {
    const std::string at = when + ": ";
    switch (st) {
      case Status::kCapacityExceeded:
        fail(r, RunStatus::kCapacityExceeded, at + "the planner's queue or path buffer is full");
        return false;
      case Status::kStartBlocked:
        fail(r, RunStatus::kNoPath, at + "the vehicle's cell is blocked");
        return true;
      case Status::kGoalBlocked:
        fail(r, RunStatus::kNoPath,
             at + "the goal " + format_cell(s_.goal, kDim) +
                 " is blocked or within r_min of an obstacle");
        return true;
      case Status::kNoPath:
        fail(r, RunStatus::kNoPath, at + "no path to the goal " + format_cell(s_.goal, kDim));
        return true;
      default:
        fail(r, RunStatus::kInvalidInput, at + "the planner failed (" + status_name(st) + ")");
        return true;
    }
  }

  static void fail(RunResult& r, RunStatus st, const std::string& msg) {
    r.status = st;
    r.error = msg;
  }

  static void finish(RunResult& r,
                     const std::map<std::int64_t, std::vector<std::size_t>>& pending) {
    PathMetrics& e = r.executed.metrics;
    e.S1 = e.num + e.L;
    e.S2 = e.turn + e.L;
    e.S3 = e.num + e.turn + e.L;
    e.S1_moves = e.num + e.moves;
    e.S2_moves = e.turn + e.moves;
    e.S3_moves = e.num + e.turn + e.moves;
    for (const auto& kv : pending) {
      for (const std::size_t i : kv.second) r.unapplied_events.push_back(i);
    }
  }

  const Scenario& s_;
  const bool sensing_;
  Timeline* timeline_;     ///< recorded when not null
  std::int64_t move_ = 0;  ///< moves made so far

  std::vector<std::uint8_t> memory_[2];
  std::unique_ptr<Planner> planners_[2];
  Planner* planner_ = nullptr;
  Planner* baseline_ = nullptr;
  std::vector<std::uint8_t> truth_;  ///< the scenario's map now (local index)
  std::vector<std::uint8_t> known_;  ///< what the planners were told
  std::vector<Cell> changes_;        ///< cells learned by the current scan
  std::int64_t cpu_[2] = {0, 0};     ///< planning CPU ns: incremental, baseline
  std::vector<double> scratch_;
  std::vector<std::uint32_t> keep_;
};

template <int kDim, bool kLattice>
RunResult run_with(const Scenario& s, Timeline* timeline) {
  using Planner = typename Runner<kDim, kLattice>::Planner;
  Runner<kDim, kLattice> runner(s, timeline);
  RunResult r;
  PlannerConfig cfg;
  cfg.dims = s.dims;
  cfg.corner_cutting = s.corner_cutting;
  if (runner.attempt(cfg, r)) return r;
  // Default capacities too small: once more with room for everything.
  cfg.queue_capacity = Planner::states_for(cfg);
  cfg.path_capacity = static_cast<std::uint32_t>(Grid<kDim>::storage_cells(cfg.dims));
  (void)runner.attempt(cfg, r);
  r.capacity_retried = true;
  return r;
}

}  // namespace

RunResult run_scenario(const Scenario& s, Timeline* timeline) {
  const bool lattice = s.params.turn_mode == TurnMode::kLattice && s.params.k > 0.0;
  if (s.dim == 2) return lattice ? run_with<2, true>(s, timeline) : run_with<2, false>(s, timeline);
  return lattice ? run_with<3, true>(s, timeline) : run_with<3, false>(s, timeline);
}

}  // namespace auvplan::cli
