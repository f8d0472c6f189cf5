#include "map_data.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "output.h"

namespace auvplan::cli {

using json = nlohmann::ordered_json;

namespace {

void paint(MapData& m, const Box& b, std::vector<std::uint8_t>& grid, std::uint8_t value) {
  for (std::int32_t z = b.lo.z; z <= b.hi.z; ++z) {
    for (std::int32_t y = b.lo.y; y <= b.hi.y; ++y) {
      for (std::int32_t x = b.lo.x; x <= b.hi.x; ++x) grid[m.index(x, y, z)] = value;
    }
  }
}

std::string fnum(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

MapData map_data(const Scenario& s) {
  MapData m;
  m.dim = s.dim;
  m.dims = s.dims;
  const std::size_t n = static_cast<std::size_t>(s.dims.width) *
                        static_cast<std::size_t>(s.dims.height) *
                        static_cast<std::size_t>(s.dims.depth);
  m.occupied.assign(n, 0);
  m.event.assign(n, 0);
  for (const Box& b : s.obstacles) paint(m, b, m.occupied, 1);
  for (const Event& e : s.events) {
    if (e.after_moves != 0) continue;
    for (const Box& b : e.add) paint(m, b, m.occupied, 1);
    for (const Box& b : e.clear) paint(m, b, m.occupied, 0);
  }
  for (const Event& e : s.events) {
    if (e.after_moves == 0) continue;
    for (const Box& b : e.add) paint(m, b, m.event, 1);
    for (const Box& b : e.clear) paint(m, b, m.event, 2);
  }

  // Exact Euclidean distance within the cap, as cost.obstacle.distance
  // measures it: stamp a ball around each occupied cell (squared distances,
  // or 4 d_b^2 = sum max(2 |v_i| - 1, 0)^2 for boundary, then one sqrt per
  // cell).
  const bool boundary = s.params.distance == DistanceMetric::kBoundary;
  const auto r = static_cast<std::int32_t>(kDistanceCap);
  const std::int32_t rz = s.dim == 2 ? 0 : r;
  const std::int32_t cap2 = boundary ? 4 * r * r : r * r;
  auto term = [boundary](std::int32_t v) {
    if (!boundary) return v * v;
    const std::int32_t t = 2 * std::abs(v) - 1;
    return t > 0 ? t * t : 0;
  };
  std::vector<std::int32_t> d2(n, cap2);
  for (std::int32_t z = 0; z < s.dims.depth; ++z) {
    for (std::int32_t y = 0; y < s.dims.height; ++y) {
      for (std::int32_t x = 0; x < s.dims.width; ++x) {
        if (m.occupied[m.index(x, y, z)] == 0) continue;
        for (std::int32_t dz = -rz; dz <= rz; ++dz) {
          const std::int32_t qz = z + dz;
          if (qz < 0 || qz >= s.dims.depth) continue;
          for (std::int32_t dy = -r; dy <= r; ++dy) {
            const std::int32_t qy = y + dy;
            if (qy < 0 || qy >= s.dims.height) continue;
            for (std::int32_t dx = -r; dx <= r; ++dx) {
              const std::int32_t qx = x + dx;
              if (qx < 0 || qx >= s.dims.width) continue;
              const std::int32_t q2 = term(dx) + term(dy) + term(dz);
              std::int32_t& slot = d2[m.index(qx, qy, qz)];
              if (q2 < slot) slot = q2;
            }
          }
        }
      }
    }
  }
  m.distance.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    m.distance[i] = std::sqrt(static_cast<float>(d2[i])) / (boundary ? 2.0F : 1.0F);
  }

  m.u.resize(n);
  m.v.resize(n);
  m.w.resize(n);
  for (std::int32_t z = 0; z < s.dims.depth; ++z) {
    for (std::int32_t y = 0; y < s.dims.height; ++y) {
      for (std::int32_t x = 0; x < s.dims.width; ++x) {
        const std::size_t i = m.index(x, y, z);
        const Vec3 c = s.current.at(Cell{x, y, z});
        m.u[i] = static_cast<float>(c.x());
        m.v[i] = static_cast<float>(c.y());
        m.w[i] = s.dim == 2 ? 0.0F : static_cast<float>(c.z());
      }
    }
  }
  return m;
}

bool write_vtk_grid(const std::string& path, const Scenario& s, const MapData& m,
                    std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot write";
    return false;
  }
  const std::size_t n = m.cells();
  out << "# vtk DataFile Version 3.0\n"
      << "auvplan " << (s.name.empty() ? s.file : s.name) << ": grid " << s.dim << "D\n"
      << "ASCII\nDATASET STRUCTURED_POINTS\n"
      << "DIMENSIONS " << m.dims.width + 1 << " " << m.dims.height + 1 << " "
      << (s.dim == 2 ? 1 : m.dims.depth + 1) << "\n"
      << "ORIGIN -0.5 -0.5 " << (s.dim == 2 ? "0" : "-0.5") << "\n"
      << "SPACING 1 1 1\n"
      << "CELL_DATA " << n << "\n";
  auto scalars = [&](const char* name, const char* type, auto value) {
    out << "SCALARS " << name << " " << type << " 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < n; ++i)
      out << value(i) << ((i + 1) % 16 == 0 || i + 1 == n ? "\n" : " ");
  };
  scalars("occupancy", "unsigned_char", [&](std::size_t i) { return int{m.occupied[i]}; });
  scalars("event", "unsigned_char", [&](std::size_t i) { return int{m.event[i]}; });
  scalars("distance", "float",
          [&](std::size_t i) { return fnum(static_cast<double>(m.distance[i])); });
  scalars("danger", "unsigned_char", [&](std::size_t i) {
    return static_cast<double>(m.distance[i]) <= s.params.r_max + 1e-6 && s.params.r_max > 0.0 ? 1
                                                                                               : 0;
  });
  out << "VECTORS current float\n";
  for (std::size_t i = 0; i < n; ++i) {
    out << fnum(static_cast<double>(m.u[i])) << " " << fnum(static_cast<double>(m.v[i])) << " "
        << fnum(static_cast<double>(m.w[i])) << "\n";
  }
  out.flush();
  if (!out) {
    error = path + ": write error";
    return false;
  }
  return true;
}

bool write_vtk_paths(const std::string& path, const RunResult& r, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot write";
    return false;
  }
  std::vector<const std::vector<Cell>*> paths;
  std::vector<int> kinds;
  auto add = [&](const std::vector<Cell>& p, int kind) {
    if (p.empty()) return;
    paths.push_back(&p);
    kinds.push_back(kind);
  };
  add(r.initial.path, 0);
  for (const ReplanRecord& rp : r.replans) add(rp.plan.path, 1);
  add(r.executed.path, 2);
  std::size_t points = 0;
  for (const auto* p : paths) points += p->size();
  out << "# vtk DataFile Version 3.0\nauvplan paths (kind: 0 initial, 1 replan, 2 executed)\n"
      << "ASCII\nDATASET POLYDATA\nPOINTS " << points << " float\n";
  for (const auto* p : paths) {
    for (const Cell& c : *p) out << c.x << " " << c.y << " " << (r.dim == 2 ? 0 : c.z) << "\n";
  }
  out << "LINES " << paths.size() << " " << points + paths.size() << "\n";
  std::size_t next = 0;
  for (const auto* p : paths) {
    out << p->size();
    for (std::size_t k = 0; k < p->size(); ++k) out << " " << next++;
    out << "\n";
  }
  out << "CELL_DATA " << paths.size() << "\nSCALARS kind int 1\nLOOKUP_TABLE default\n";
  for (const int k : kinds) out << k << "\n";
  out.flush();
  if (!out) {
    error = path + ": write error";
    return false;
  }
  return true;
}

json plot_json(const Scenario& s, const MapData& m, const RunResult& r) {
  json o = json::object();
  o["scenario"] = s.file;
  o["name"] = s.name;
  o["dim"] = s.dim;
  o["size"] = s.dim == 2 ? json::array({s.dims.width, s.dims.height})
                         : json::array({s.dims.width, s.dims.height, s.dims.depth});
  auto cell = [&](const Cell& c) {
    return s.dim == 2 ? json::array({c.x, c.y}) : json::array({c.x, c.y, c.z});
  };
  o["start"] = cell(s.start);
  o["goal"] = cell(s.goal);
  const CostParams& p = s.params;
  const char* model = p.model == CurrentModel::kPaper    ? "paper"
                      : p.model == CurrentModel::kEnergy ? "energy"
                                                         : "none";
  o["params"] = json{{"c", p.c},
                     {"r_min", p.r_min},
                     {"r_max", p.r_max},
                     {"distance", p.distance == DistanceMetric::kBoundary ? "boundary" : "centre"},
                     {"k", p.k},
                     {"mode", p.turn_mode == TurnMode::kLattice ? "lattice" : "greedy"},
                     {"a", p.a},
                     {"model", model},
                     {"speed", p.speed}};
  o["has_current"] = s.current.per_cell() || s.current.uniform.norm() > 0.0;
  o["occupied"] = m.occupied;
  o["event"] = m.event;
  json d = json::array();
  for (const float x : m.distance)
    d.push_back(std::round(static_cast<double>(x) * 1000.0) / 1000.0);
  o["distance"] = d;
  auto vec = [](const std::vector<float>& a) {
    json j = json::array();
    for (const float x : a) j.push_back(std::round(static_cast<double>(x) * 10000.0) / 10000.0);
    return j;
  };
  o["u"] = vec(m.u);
  o["v"] = vec(m.v);
  o["w"] = vec(m.w);
  if (s.seabed) {
    // seabed depth (m, positive down) per column for the plot's shading
    json sb = json::array();
    for (const float x : *s.seabed) {
      if (std::isnan(x)) {
        sb.push_back(nullptr);
      } else {
        sb.push_back(std::round(static_cast<double>(x) * 10.0) / 10.0);
      }
    }
    o["seabed"] = sb;
  }
  o["run"] = run_json(r);
  return o;
}

std::string paths_file_for(const std::string& grid_file) {
  const std::string ext = ".vtk";
  if (grid_file.size() > ext.size() &&
      grid_file.compare(grid_file.size() - ext.size(), ext.size(), ext) == 0) {
    return grid_file.substr(0, grid_file.size() - ext.size()) + "_paths.vtk";
  }
  return grid_file + "_paths.vtk";
}

}  // namespace auvplan::cli

namespace auvplan::cli {

bool load_and_run(const std::string& file, Scenario& s, RunResult& r, int& code,
                  Timeline* timeline) {
  try {
    s = load_scenario(file);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    code = exit_code(RunStatus::kInvalidInput);
    return false;
  }
  try {
    r = run_scenario(s, timeline);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: out of memory for the planner\n", file.c_str());
    code = exit_code(RunStatus::kCapacityExceeded);
    return false;
  }
  code = exit_code(r.status);
  if (r.status != RunStatus::kOk) std::fprintf(stderr, "%s\n", r.error.c_str());
  return !r.executed.path.empty();
}

}  // namespace auvplan::cli
