#include "output.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace auvplan::cli {

using json = nlohmann::ordered_json;

namespace {

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json path_json(const std::vector<Cell>& path, int dim) {
  json a = json::array();
  for (const Cell& c : path) {
    if (dim == 2) {
      a.push_back(json::array({c.x, c.y}));
    } else {
      a.push_back(json::array({c.x, c.y, c.z}));
    }
  }
  return a;
}

json metrics_json(const PathMetrics& m) {
  json o = json::object();
  o["L"] = number(m.L);
  o["num"] = number(m.num);
  o["turn"] = number(m.turn);
  o["S1"] = number(m.S1);
  o["S2"] = number(m.S2);
  o["S3"] = number(m.S3);
  o["moves"] = number(m.moves);
  o["S1_moves"] = number(m.S1_moves);
  o["S2_moves"] = number(m.S2_moves);
  o["S3_moves"] = number(m.S3_moves);
  o["energy"] = number(m.energy);
  o["delta_sum"] = number(m.delta_sum);
  o["cost"] = number(m.cost);
  return o;
}

json metrics_json(const PlanRecord& p) {
  if (!p.has_metrics) return nullptr;
  return metrics_json(p.metrics);
}

// "waypoints", "waypoint_metrics" and "waypoint_cost_increase" (relative to
// the cell path flown the same way) of a plan, into o.
void waypoints_json(json& o, const PlanRecord& p, int dim) {
  o["waypoints"] = path_json(p.waypoints, dim);
  if (!p.has_waypoint_metrics) {
    o["waypoint_metrics"] = nullptr;
    o["waypoint_cost_increase"] = nullptr;
    return;
  }
  o["waypoint_metrics"] = metrics_json(p.waypoint_metrics);
  const double ref = p.cells_flown_cost;
  o["waypoint_cost_increase"] = number(ref > 0.0 ? p.waypoint_metrics.cost / ref - 1.0 : 0.0);
}

json plan_json(const PlanRecord& p, int dim) {
  json o = json{{"path", path_json(p.path, dim)}, {"metrics", metrics_json(p)}};
  waypoints_json(o, p, dim);
  return o;
}

json box_json(const Box& b, int dim) {
  return json::array({path_json({b.lo}, dim)[0], path_json({b.hi}, dim)[0]});
}

// "[1, 1] [2, 2] ... (40 more) ... [17, 12] [18, 13]": the whole path up to
// kPathShown cells, else its first and last kPathEnds cells.
constexpr std::size_t kPathShown = 20;
constexpr std::size_t kPathEnds = 6;
std::string path_text(const std::vector<Cell>& path, int dim) {
  std::string t;
  auto add = [&](std::size_t i) {
    if (!t.empty()) t += ' ';
    t += format_cell(path[i], dim);
  };
  if (path.size() <= kPathShown) {
    for (std::size_t i = 0; i < path.size(); ++i) add(i);
    return t;
  }
  for (std::size_t i = 0; i < kPathEnds; ++i) add(i);
  t += " ... (" + std::to_string(path.size() - 2 * kPathEnds) + " more) ...";
  for (std::size_t i = path.size() - kPathEnds; i < path.size(); ++i) add(i);
  return t;
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

const char* const kMetricsLegend =
    "(L length in cells; num cells with d <= r_max; turn turns in 45-degree units; S1 = num + L; "
    "S2 = turn + L; S3 = num + turn + L; moves number of moves (--json adds S1/S2/S3 with L "
    "counted in moves); energy of the path in the current; delta_sum paper current term; cost as "
    "planned; docs/metrics.md)";

json run_json(const RunResult& r, bool repair_stats) {
  // failed before the vehicle existed (arena refused, init): no paths at all
  if (r.executed.path.empty()) return error_json(run_status_name(r.status), r.error);
  json o = json::object();
  o["status"] = run_status_name(r.status);
  if (r.status != RunStatus::kOk) o["error"] = r.error;
  o["initial"] = plan_json(r.initial, r.dim);
  if (repair_stats) o["initial_expansions"] = r.initial_expansions;
  o["executed"] =
      json{{"path", path_json(r.executed.path, r.dim)}, {"metrics", metrics_json(r.executed)}};
  json reps = json::array();
  for (const ReplanRecord& rp : r.replans) {
    json e = json::object();
    e["after_moves"] = rp.after_moves;
    e["at"] = path_json({rp.at}, r.dim)[0];
    e["expansions"] = rp.expansions;
    e["micros"] = rp.micros;
    if (repair_stats) {
      e["rederived"] = rp.rederived;
      e["field_changed"] = rp.field_changed;
    }
    e["path"] = path_json(rp.plan.path, r.dim);
    e["metrics"] = metrics_json(rp.plan);
    waypoints_json(e, rp.plan, r.dim);
    if (rp.discovered >= 0) e["discovered"] = rp.discovered;
    if (!rp.placed.empty()) {
      json placed = json::array();
      for (const Box& b : rp.placed) placed.push_back(box_json(b, r.dim));
      e["placed"] = placed;
    }
    reps.push_back(e);
  }
  o["replans"] = reps;
  if (r.mission) {
    const MissionTotals& t = r.totals;
    json m = json::object();
    m["replans"] = t.replans;
    m["expansions"] = t.expansions;
    m["micros"] = t.micros;
    m["baseline_expansions"] = t.baseline_expansions;
    m["baseline_micros"] = t.baseline_micros;
    m["discovered"] = t.discovered;
    o["mission"] = m;
  }
  return o;
}

std::string json_text(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

json error_json(const std::string& status, const std::string& error) {
  json o = json::object();
  o["status"] = status;
  o["error"] = error;
  return o;
}

std::string run_summary(const Scenario& s, const RunResult& r) {
  std::ostringstream out;
  out << "scenario  " << s.file;
  if (!s.name.empty()) out << " (" << s.name << ")";
  out << "\ngrid      " << s.dim << "D " << format_dims(s.dims, s.dim)
      << (s.corner_cutting ? ", corner cutting" : "") << ", start " << format_cell(s.start, s.dim)
      << ", goal " << format_cell(s.goal, s.dim) << "\n";
  out << "planner   " << r.planner << ", " << (r.arena_bytes + 1023U) / 1024U << " KiB arena"
      << (r.capacity_retried ? " (retried with full capacities)" : "") << "\n";
  out << "status    " << run_status_name(r.status) << "\n";
  if (r.status != RunStatus::kOk) out << "error     " << r.error << "\n";
  out << "initial   ";
  if (r.initial.path.empty()) {
    out << "no path";
  } else {
    out << r.initial.path.size() << " cells";
  }
  out << ", " << r.initial_expansions << " expansions, " << r.initial_micros << " us\n";
  for (std::size_t i = 0; i < r.replans.size(); ++i) {
    const ReplanRecord& rp = r.replans[i];
    out << "replan " << i + 1 << "  after " << rp.after_moves << " moves at "
        << format_cell(rp.at, s.dim) << ": ";
    if (rp.plan.path.empty()) {
      out << "no path";
    } else {
      out << rp.plan.path.size() << " cells";
    }
    out << ", " << rp.expansions << " expansions, " << rp.micros << " us\n";
  }
  out << "executed  " << r.executed.path.size() << " cells (" << r.executed.path.size() - 1U
      << " moves)" << (r.status == RunStatus::kOk ? ", reached the goal" : ", stopped") << "\n";
  out << "path      " << path_text(r.executed.path, s.dim)
      << (r.executed.path.size() > kPathShown ? "  (all cells: --json)" : "") << "\n";

  out << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %9s %6s %6s %8s %9s %9s %9s %9s %9s %9s\n", "metrics",
                "L", "moves", "num", "turn", "S1", "S2", "S3", "energy", "delta_sum", "cost");
  out << line;
  auto row = [&](const std::string& name, const PlanRecord& p) {
    if (!p.has_metrics) return;
    const PathMetrics& m = p.metrics;
    std::snprintf(line, sizeof line, "%-10s %9s %6s %6s %8s %9s %9s %9s %9s %9s %9s\n",
                  name.c_str(), fmt(m.L).c_str(), fmt(m.moves).c_str(), fmt(m.num).c_str(),
                  fmt(m.turn).c_str(), fmt(m.S1).c_str(), fmt(m.S2).c_str(), fmt(m.S3).c_str(),
                  fmt(m.energy).c_str(), fmt(m.delta_sum).c_str(), fmt(m.cost).c_str());
    out << line;
  };
  row("initial", r.initial);
  for (std::size_t i = 0; i < r.replans.size(); ++i)
    row("replan " + std::to_string(i + 1), r.replans[i].plan);
  row("executed", r.executed);
  out << kMetricsLegend << "\n";
  if (!r.unapplied_events.empty()) {
    out << "\nevents not applied ("
        << (r.status == RunStatus::kOk ? "the goal came first" : "the run stopped first") << "):";
    for (const std::size_t i : r.unapplied_events) {
      out << " " << s.events[i].field << " (after_moves " << s.events[i].after_moves << ")";
    }
    out << "\n";
  }
  if (!r.initial.waypoints.empty()) {
    out << "\nwaypoints " << r.initial.waypoints.size() << " for " << r.initial.path.size()
        << " cells (initial plan)";
    if (r.initial.has_waypoint_metrics) {
      out << ", flown L " << fmt(r.initial.waypoint_metrics.L) << ", cost "
          << fmt(r.initial.waypoint_metrics.cost) << " vs " << fmt(r.initial.cells_flown_cost)
          << " along the cells";
    }
    out << "\n";
  }
  if (r.mission) {
    const MissionTotals& t = r.totals;
    out << "mission   " << t.replans << " replans, " << t.discovered << " cells discovered, "
        << t.expansions << " expansions, " << t.micros << " us\n";
    out << "baseline  from scratch after every change: " << t.baseline_expansions << " expansions, "
        << t.baseline_micros << " us";
    if (t.micros > 0) {
      out << " (" << fmt(static_cast<double>(t.baseline_micros) / static_cast<double>(t.micros))
          << "x the time";
      if (t.expansions > 0) {
        out << ", "
            << fmt(static_cast<double>(t.baseline_expansions) / static_cast<double>(t.expansions))
            << "x the expansions";
      }
      out << ")";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace auvplan::cli
