// `auvplan tune SCENARIO... --objective S1|S2|S3|S3_moves|energy|weighted`: searches the
// cost parameters (c, k, a) that minimise the summed executed-path metric
// over a set of scenarios. Method: a full grid over the box, then a pattern
// search (compass moves on each axis, best of the six, halving the step when
// none improves). Every evaluation runs the whole scenario set; the runs go
// in parallel on all cores. Details: docs/tuning.md.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "output.h"
#include "progress.h"
#include "run.h"
#include "scenario.h"
#include "tool_commands.h"

namespace auvplan::cli {
namespace {

using json = nlohmann::ordered_json;

const char* const kTuneHelp =
    "usage: auvplan tune SCENARIO... --objective S1|S2|S3|S3_moves|energy|weighted\n"
    "       [options]\n"
    "\n"
    "Finds the cost parameters c (obstacle), k (steering) and a (current) that\n"
    "minimise the sum over the scenarios of the executed path's metric:\n"
    "a grid of --points values per axis, then a pattern search from the best\n"
    "grid point (step = half the grid spacing, halved --rounds times).\n"
    "Each scenario keeps its other settings (r_min, r_max, model, mode, ...).\n"
    "\n"
    "  --objective O     S1 (num + L), S2 (turn + L), S3 (num + turn + L),\n"
    "                    S3_moves (S3 with L in moves), energy, or weighted\n"
    "  --weights A,B,C   weighted = A S1 + B S2 + C energy (default 1,1,1)\n"
    "  --c LO:HI         search range of c (default 0:1)\n"
    "  --k LO:HI         search range of k (default 0:1)\n"
    "  --a LO:HI         search range of a (default 0:2)\n"
    "  --points N        grid values per axis (default 5; 1 = the range's middle)\n"
    "  --rounds R        refinement step halvings (default 3; 0 = grid only)\n"
    "  --baseline C,K,A  also report this point (default 0.5,1,1: the paper's)\n"
    "  --jobs N          threads (default: all cores)\n"
    "  --json            one JSON object on stdout\n"
    "\n"
    "A scenario without a path at some point makes that point infinitely bad.\n"
    "A progress bar is drawn on stderr when it is a terminal.\n"
    "\n"
    "exit status: 0 found, 2 no point gave paths for every scenario,\n"
    "             3 invalid input, 1 bad command line\n";

struct Point {
  double c = 0.0, k = 0.0, a = 0.0;
  bool operator<(const Point& o) const { return std::tie(c, k, a) < std::tie(o.c, o.k, o.a); }
};

struct Eval {
  double objective = kInfinity;
  std::vector<PathMetrics> metrics;  ///< per scenario (executed)
  std::vector<bool> ok;
};

enum class Objective { kS1, kS2, kS3, kS3Moves, kEnergy, kWeighted };

class Tuner {
 public:
  Tuner(std::vector<Scenario> s, Objective o, const double w[3], unsigned jobs)
      : scenarios_(std::move(s)), objective_(o), jobs_(jobs) {
    for (int i = 0; i < 3; ++i) weights_[i] = w[i];
  }

  /// Evaluates every point not seen yet (in parallel), then returns them.
  std::vector<const Eval*> evaluate(const std::vector<Point>& points, Progress* bar) {
    std::vector<Point> todo;
    for (const Point& p : points) {
      if (cache_.find(p) == cache_.end() &&
          std::find_if(todo.begin(), todo.end(),
                       [&](const Point& q) { return !(q < p) && !(p < q); }) == todo.end()) {
        todo.push_back(p);
      }
    }
    const std::size_t n = scenarios_.size();
    std::vector<PathMetrics> metrics(todo.size() * n);
    std::vector<char> ok(todo.size() * n, 0);
    std::atomic<std::size_t> next{0};
    auto worker = [&]() {
      for (std::size_t job = next++; job < todo.size() * n; job = next++) {
        const Point& p = todo[job / n];
        Scenario s = scenarios_[job % n];
        s.params.c = p.c;
        s.params.k = p.k;
        s.params.a = p.a;
        RunResult r;
        try {
          r = run_scenario(s);
        } catch (const std::bad_alloc&) {
          r.status = RunStatus::kCapacityExceeded;
        }
        if (r.status == RunStatus::kOk && r.executed.has_metrics) {
          metrics[job] = r.executed.metrics;
          ok[job] = 1;
        }
        if (bar != nullptr) bar->advance();
      }
    };
    std::vector<std::thread> pool;
    const unsigned threads = static_cast<unsigned>(
        std::min<std::size_t>(jobs_, std::max<std::size_t>(1, todo.size() * n)));
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
    for (std::size_t i = 0; i < todo.size(); ++i) {
      Eval e;
      double sum = 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const PathMetrics& m = metrics[i * n + j];
        e.metrics.push_back(m);
        e.ok.push_back(ok[i * n + j] != 0);
        sum += ok[i * n + j] != 0 ? value(m) : kInfinity;
      }
      e.objective = std::isfinite(sum) ? sum : kInfinity;
      cache_[todo[i]] = e;
    }
    std::vector<const Eval*> out;
    for (const Point& p : points) out.push_back(&cache_.at(p));
    return out;
  }

  std::size_t runs_per_point() const { return scenarios_.size(); }
  std::size_t evaluated() const { return cache_.size(); }
  const std::vector<Scenario>& scenarios() const { return scenarios_; }

 private:
  double value(const PathMetrics& m) const {
    switch (objective_) {
      case Objective::kS1: return m.S1;
      case Objective::kS2: return m.S2;
      case Objective::kS3: return m.S3;
      case Objective::kS3Moves: return m.S3_moves;
      case Objective::kEnergy: return m.energy;
      case Objective::kWeighted:
        return weights_[0] * m.S1 + weights_[1] * m.S2 + weights_[2] * m.energy;
    }
    return m.S1;
  }

  std::vector<Scenario> scenarios_;
  Objective objective_;
  double weights_[3] = {1.0, 1.0, 1.0};
  unsigned jobs_;
  std::map<Point, Eval> cache_;
};

bool parse_list(const std::string& s, char sep, std::vector<double>& out, std::size_t n) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t end = s.find(sep, start);
    const std::string part =
        s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(part, &used);
    } catch (const std::exception&) {
      return false;
    }
    if (used != part.size() || !std::isfinite(v)) return false;
    out.push_back(v);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out.size() == n;
}

json point_json(const Point& p) { return json{{"c", p.c}, {"k", p.k}, {"a", p.a}}; }

json eval_json(const Tuner& t, const Point& p, const Eval& e) {
  json o = point_json(p);
  o["objective"] = std::isfinite(e.objective) ? json(e.objective) : json(nullptr);
  json per = json::array();
  for (std::size_t i = 0; i < e.metrics.size(); ++i) {
    const PathMetrics& m = e.metrics[i];
    json s = json::object();
    s["scenario"] = t.scenarios()[i].file;
    if (!e.ok[i]) {
      s["status"] = "no_path";
    } else {
      s["L"] = m.L;
      s["num"] = m.num;
      s["turn"] = m.turn;
      s["S1"] = m.S1;
      s["S2"] = m.S2;
      s["S3"] = m.S3;
      s["moves"] = m.moves;
      s["S3_moves"] = m.S3_moves;
      s["energy"] = std::isfinite(m.energy) ? json(m.energy) : json(nullptr);
    }
    per.push_back(s);
  }
  o["scenarios"] = per;
  return o;
}

void print_eval(const char* label, const Point& p, const Eval& e) {
  double sums[6] = {0, 0, 0, 0, 0, 0};
  for (const PathMetrics& m : e.metrics) {
    const double v[6] = {m.L, m.num, m.turn, m.S1, m.S2, m.energy};
    for (int i = 0; i < 6; ++i) sums[i] += v[i];
  }
  std::printf(
      "%-9s c=%-6.4g k=%-6.4g a=%-6.4g objective %-10.4f  (sums: L %.3f num %.0f turn "
      "%.3f S1 %.3f S2 %.3f energy %.3f)\n",
      label, p.c, p.k, p.a, e.objective, sums[0], sums[1], sums[2], sums[3], sums[4], sums[5]);
}

}  // namespace

int tune_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string objective;
  double weights[3] = {1.0, 1.0, 1.0};
  double range[3][2] = {{0.0, 1.0}, {0.0, 1.0}, {0.0, 2.0}};
  Point baseline{0.5, 1.0, 1.0};
  int points = 5;
  int rounds = 3;
  unsigned jobs = std::max(1U, std::thread::hardware_concurrency());
  bool as_json = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << kTuneHelp;
      return 0;
    }
    if (a == "--json") {
      as_json = true;
      continue;
    }
    const bool takes = a == "--objective" || a == "--weights" || a == "--c" || a == "--k" ||
                       a == "--a" || a == "--points" || a == "--rounds" || a == "--baseline" ||
                       a == "--jobs";
    if (takes) {
      if (i + 1 >= args.size()) {
        std::cerr << "auvplan tune: " << a << " needs a value\n";
        return kExitUsage;
      }
      const std::string& v = args[++i];
      std::vector<double> l;
      bool ok = true;
      if (a == "--objective") {
        objective = v;
      } else if (a == "--weights") {
        ok = parse_list(v, ',', l, 3);
        if (ok) std::copy(l.begin(), l.end(), weights);
      } else if (a == "--baseline") {
        ok = parse_list(v, ',', l, 3) && l[0] >= 0 && l[1] >= 0 && l[2] >= 0;
        if (ok) baseline = Point{l[0], l[1], l[2]};
      } else if (a == "--c" || a == "--k" || a == "--a") {
        const int axis = a == "--c" ? 0 : a == "--k" ? 1 : 2;
        ok = parse_list(v, ':', l, 2) && l[0] >= 0.0 && l[1] >= l[0];
        if (ok) {
          range[axis][0] = l[0];
          range[axis][1] = l[1];
        }
      } else {
        ok = parse_list(v, ',', l, 1) && l[0] >= (a == "--rounds" ? 0 : 1) && l[0] <= 1000 &&
             std::floor(l[0]) == l[0];
        if (ok) {
          if (a == "--points") points = static_cast<int>(l[0]);
          if (a == "--rounds") rounds = static_cast<int>(l[0]);
          if (a == "--jobs") jobs = static_cast<unsigned>(l[0]);
        }
      }
      if (!ok) {
        std::cerr << "auvplan tune: bad value for " << a << ": '" << v << "'\n";
        return kExitUsage;
      }
      continue;
    }
    if (!a.empty() && a[0] == '-') {
      std::cerr << "auvplan tune: unknown option " << a << "\n" << kTuneHelp;
      return kExitUsage;
    }
    files.push_back(a);
  }
  Objective obj = Objective::kS1;
  if (objective == "S1") {
    obj = Objective::kS1;
  } else if (objective == "S2") {
    obj = Objective::kS2;
  } else if (objective == "S3") {
    obj = Objective::kS3;
  } else if (objective == "S3_moves") {
    obj = Objective::kS3Moves;
  } else if (objective == "energy") {
    obj = Objective::kEnergy;
  } else if (objective == "weighted") {
    obj = Objective::kWeighted;
  } else {
    std::cerr << "auvplan tune: --objective S1, S2, S3, S3_moves, energy or weighted is required\n"
              << kTuneHelp;
    return kExitUsage;
  }
  if (files.empty()) {
    std::cerr << "auvplan tune: no SCENARIO given\n" << kTuneHelp;
    return kExitUsage;
  }
  std::vector<Scenario> scenarios;
  for (const std::string& f : files) {
    try {
      scenarios.push_back(load_scenario(f));
    } catch (const ScenarioError& e) {
      std::cerr << e.what() << "\n";
      if (as_json)
        std::cout << json_text(json{{"status", "invalid_input"}, {"error", e.what()}}) << "\n";
      return 3;
    }
  }

  Tuner tuner(std::move(scenarios), obj, weights, jobs);
  auto axis_values = [&](int axis) {
    std::vector<double> v;
    const double lo = range[axis][0];
    const double hi = range[axis][1];
    if (points == 1 || hi == lo) return std::vector<double>{0.5 * (lo + hi)};
    for (int i = 0; i < points; ++i) v.push_back(lo + (hi - lo) * i / (points - 1));
    return v;
  };
  std::vector<Point> grid;
  for (const double c : axis_values(0))
    for (const double k : axis_values(1))
      for (const double a : axis_values(2)) grid.push_back(Point{c, k, a});

  Point best;
  double best_value = kInfinity;
  {
    // grid + baseline, then at most rounds * (a few sweeps) of 6 points
    Progress bar("tune grid", (grid.size() + 1) * tuner.runs_per_point());
    std::vector<Point> first = grid;
    first.push_back(baseline);
    const std::vector<const Eval*> evals = tuner.evaluate(first, &bar);
    for (std::size_t i = 0; i < grid.size(); ++i) {
      if (evals[i]->objective < best_value) {
        best_value = evals[i]->objective;
        best = grid[i];
      }
    }
  }
  const int grid_evaluations = static_cast<int>(tuner.evaluated());
  if (std::isfinite(best_value) && rounds > 0) {
    double step[3];
    for (int i = 0; i < 3; ++i) {
      step[i] = points > 1 ? 0.5 * (range[i][1] - range[i][0]) / (points - 1)
                           : 0.25 * (range[i][1] - range[i][0]);
    }
    Progress bar("tune refine", static_cast<std::uint64_t>(rounds) * 6U * tuner.runs_per_point());
    for (int r = 0; r < rounds;) {
      std::vector<Point> cand;
      for (int axis = 0; axis < 3; ++axis) {
        if (step[axis] <= 0.0) continue;
        for (const double sign : {-1.0, 1.0}) {
          Point p = best;
          double* v = axis == 0 ? &p.c : axis == 1 ? &p.k : &p.a;
          *v = std::clamp(*v + sign * step[axis], range[axis][0], range[axis][1]);
          if (p < best || best < p) cand.push_back(p);
        }
      }
      if (cand.empty()) break;
      const std::vector<const Eval*> evals = tuner.evaluate(cand, &bar);
      bool improved = false;
      for (std::size_t i = 0; i < cand.size(); ++i) {
        if (evals[i]->objective < best_value - 1e-9) {
          best_value = evals[i]->objective;
          best = cand[i];
          improved = true;
        }
      }
      if (!improved) {
        for (double& s : step) s *= 0.5;
        ++r;
      }
    }
  }
  const std::vector<const Eval*> final_evals = tuner.evaluate({best, baseline}, nullptr);
  const bool found = std::isfinite(best_value);
  if (as_json) {
    json o = json::object();
    o["status"] = found ? "ok" : "no_path";
    o["objective"] = objective;
    if (obj == Objective::kWeighted)
      o["weights"] = json::array({weights[0], weights[1], weights[2]});
    o["ranges"] = json{{"c", json::array({range[0][0], range[0][1]})},
                       {"k", json::array({range[1][0], range[1][1]})},
                       {"a", json::array({range[2][0], range[2][1]})}};
    o["points_per_axis"] = points;
    o["grid_evaluations"] = grid_evaluations;
    o["evaluations"] = tuner.evaluated();
    o["runs"] = tuner.evaluated() * tuner.runs_per_point();
    o["best"] = eval_json(tuner, best, *final_evals[0]);
    o["baseline"] = eval_json(tuner, baseline, *final_evals[1]);
    std::cout << json_text(o) << "\n";
  } else {
    std::printf(
        "tune: %zu scenarios, objective %s, %zu parameter points (%d on the grid), %zu "
        "runs on %u threads\n",
        tuner.scenarios().size(), objective.c_str(), tuner.evaluated(), grid_evaluations,
        tuner.evaluated() * tuner.runs_per_point(), jobs);
    if (found) {
      print_eval("best", best, *final_evals[0]);
    } else {
      std::printf("best      none: every point left some scenario without a path\n");
    }
    print_eval("baseline", baseline, *final_evals[1]);
  }
  return found ? 0 : 2;
}

}  // namespace auvplan::cli
