// An independent reference for the cost-model tests, written from the
// formulas of docs/design.md ("Grid", "Cost model") and sharing nothing
// with core (no Grid, no Moves, no DistanceField, no constants): Dijkstra
// with std::priority_queue over (cell, incoming heading or "none") states,
// doubles throughout.
//   - moves: the 8 (2D) or 26 (3D) neighbours, length 1, sqrt 2 or sqrt 3;
//     the destination is inside the grid and free; without corner cutting
//     every cell of the move's unit box is free as well;
//   - d: Euclidean distance from the cell centre to the nearest blocked cell
//     centre inside the grid, by brute force over all blocked cells; with
//     `boundary`, to the nearest point of a blocked cell's unit square/cube
//     (per axis max(|delta| - 1/2, 0));
//   - J(d) = c / d for r_min < d <= r_max, impassable for d <= r_min, 0
//     beyond r_max (and with no obstacle at all);
//   - T = (4 k / pi) * angle(incoming, outgoing), 0 from "none";
//   - current: the mean of the currents at the two cell centres; model
//     paper adds a * weights[nearest of the 7 angle classes] (0 in still
//     water), model energy replaces the length by len * V / v_g with
//     v_g = e.w + sqrt(V^2 - |w|^2 + (e.w)^2), infeasible if the root is
//     imaginary or v_g <= 0;
//   - edge = base + J(destination) + a * delta + T.
// The goal must itself be enterable (free, J finite) for a path to exist.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

namespace auvplan_test {
namespace ref {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRefPi = 3.14159265358979323846;

enum class Model { kNone, kPaper, kEnergy };

struct V3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};
inline double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

struct P3 {
  int x = 0;
  int y = 0;
  int z = 0;
  friend bool operator==(const P3& a, const P3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend bool operator!=(const P3& a, const P3& b) { return !(a == b); }
};

struct Params {
  double c = 0.0;
  double r_min = 0.0;
  double r_max = 0.0;
  bool boundary = false;  ///< d to the blocked cell's square/cube, not its centre
  double k = 0.0;
  double a = 0.0;
  Model model = Model::kNone;
  double weights[7] = {0.0, 2.0, 2.3, 4.0, 3.3, 3.0, 1.0};
  double speed = 1.0;
};

struct Move {
  int dx = 0;
  int dy = 0;
  int dz = 0;
  double len = 1.0;
  V3 unit;
};

class LatticeReference {
 public:
  LatticeReference(int dim, int width, int height, int depth, bool corner_cutting, const Params& p)
      : dim_(dim),
        w_(width),
        h_(height),
        d_(dim == 2 ? 1 : depth),
        corner_cutting_(corner_cutting),
        p_(p),
        blocked_(cells(), 0),
        current_(cells()) {
    const int zlo = dim == 2 ? 0 : -1;
    const int zhi = dim == 2 ? 0 : 1;
    for (int dz = zlo; dz <= zhi; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          Move m;
          m.dx = dx;
          m.dy = dy;
          m.dz = dz;
          m.len = std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz));
          m.unit = V3{dx / m.len, dy / m.len, dz / m.len};
          moves_.push_back(m);
        }
      }
    }
    // the paper's 7 angle classes (0.9553 = acos(1/sqrt 3), 2.1863 = acos(-1/sqrt 3))
    classes_[0] = 0.0;
    classes_[1] = kRefPi / 4.0;
    classes_[2] = std::acos(1.0 / std::sqrt(3.0));
    classes_[3] = kRefPi / 2.0;
    classes_[4] = std::acos(-1.0 / std::sqrt(3.0));
    classes_[5] = 3.0 * kRefPi / 4.0;
    classes_[6] = kRefPi;
  }

  std::size_t cells() const {
    return static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_) *
           static_cast<std::size_t>(d_);
  }
  int num_moves() const { return static_cast<int>(moves_.size()); }
  int no_heading() const { return num_moves(); }
  const Move& move(int m) const { return moves_[static_cast<std::size_t>(m)]; }
  int move_index(int dx, int dy, int dz) const {
    for (int m = 0; m < num_moves(); ++m) {
      const Move& mv = move(m);
      if (mv.dx == dx && mv.dy == dy && mv.dz == dz) return m;
    }
    return -1;
  }
  const Params& params() const { return p_; }
  int dim() const { return dim_; }

  bool inside(const P3& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < w_ && c.y < h_ && c.z < d_;
  }
  std::size_t index(const P3& c) const {
    return (static_cast<std::size_t>(c.z) * static_cast<std::size_t>(h_) +
            static_cast<std::size_t>(c.y)) *
               static_cast<std::size_t>(w_) +
           static_cast<std::size_t>(c.x);
  }
  P3 cell(std::size_t i) const {
    const std::size_t w = static_cast<std::size_t>(w_);
    const std::size_t h = static_cast<std::size_t>(h_);
    return P3{static_cast<int>(i % w), static_cast<int>((i / w) % h),
              static_cast<int>(i / (w * h))};
  }

  void set_blocked(const P3& c, bool b) {
    if (!inside(c)) return;
    blocked_[index(c)] = b ? 1 : 0;
    dirty_ = true;
  }
  bool blocked(const P3& c) const { return blocked_[index(c)] != 0; }
  void set_current(const P3& c, const V3& w) { current_[index(c)] = w; }
  void set_uniform_current(const V3& w) {
    for (V3& v : current_) v = w;
  }
  V3 current(const P3& c) const { return current_[index(c)]; }

  /// Brute-force distance to the nearest blocked cell centre, or its
  /// square/cube with Params::boundary (kInf: none).
  double distance(const P3& c) const {
    refresh();
    return dist_[index(c)];
  }
  double threat(const P3& c) const {
    const double d = distance(c);
    if (d <= p_.r_min) return kInf;
    if (d > p_.r_max) return 0.0;
    return p_.c / d;
  }

  double turn(int incoming, int outgoing) const {
    if (incoming == no_heading()) return 0.0;
    return 4.0 * p_.k / kRefPi * move_angle(move(incoming), move(outgoing));
  }
  // From the integer vectors, so that equal moves give exactly 0 and
  // opposite ones exactly pi (the cosine is then exactly +-1).
  static double move_angle(const Move& a, const Move& b) {
    const int dot_ab = a.dx * b.dx + a.dy * b.dy + a.dz * b.dz;
    const int na = a.dx * a.dx + a.dy * a.dy + a.dz * a.dz;
    const int nb = b.dx * b.dx + b.dy * b.dy + b.dz * b.dz;
    double c = static_cast<double>(dot_ab) / std::sqrt(static_cast<double>(na * nb));
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    return std::acos(c);
  }
  static double angle(const V3& a, const V3& b) {
    double c = dot(a, b);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    return std::acos(c);
  }

  /// Paper delta of a move (unit u) in current w.
  double paper_delta(const V3& u, const V3& w) const {
    const double n = std::sqrt(dot(w, w));
    if (n == 0.0) return 0.0;
    const double theta = angle(u, V3{w.x / n, w.y / n, w.z / n});
    int best = 0;
    for (int i = 1; i < 7; ++i) {
      if (std::fabs(theta - classes_[i]) < std::fabs(theta - classes_[best])) best = i;
    }
    return p_.weights[best];
  }
  /// Energy base of a move of length len along unit u in current w (kInf: infeasible).
  double energy_base(double len, const V3& u, const V3& w) const {
    const double ew = dot(u, w);
    const double rad = p_.speed * p_.speed - dot(w, w) + ew * ew;
    if (rad < 0.0) return kInf;
    const double vg = ew + std::sqrt(rad);
    if (vg <= 0.0) return kInf;
    return len * p_.speed / vg;
  }
  V3 edge_current(const P3& from, const P3& to) const {
    const V3 a = current(from);
    const V3 b = current(to);
    return V3{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0.5 * (a.z + b.z)};
  }

  /// Whether move m from `from` is allowed by the map (inside, free, corner rule).
  bool move_allowed(const P3& from, int m) const {
    const Move& mv = move(m);
    const P3 to{from.x + mv.dx, from.y + mv.dy, from.z + mv.dz};
    if (!inside(from) || !inside(to) || blocked(to) || blocked(from)) return false;
    if (corner_cutting_) return true;
    for (int bz = 0; bz <= (mv.dz != 0 ? 1 : 0); ++bz) {
      for (int by = 0; by <= (mv.dy != 0 ? 1 : 0); ++by) {
        for (int bx = 0; bx <= (mv.dx != 0 ? 1 : 0); ++bx) {
          const P3 q{from.x + bx * mv.dx, from.y + by * mv.dy, from.z + bz * mv.dz};
          if (blocked(q)) return false;
        }
      }
    }
    return true;
  }

  /// Edge cost of move m from `from` without the turn term (kInf: not allowed).
  double edge(const P3& from, int m) const {
    if (!move_allowed(from, m)) return kInf;
    const Move& mv = move(m);
    const P3 to{from.x + mv.dx, from.y + mv.dy, from.z + mv.dz};
    const double j = threat(to);
    if (j == kInf) return kInf;
    const V3 w = edge_current(from, to);
    double base = mv.len;
    double extra = 0.0;
    if (p_.model == Model::kEnergy) base = energy_base(mv.len, mv.unit, w);
    if (p_.model == Model::kPaper) extra = p_.a * paper_delta(mv.unit, w);
    if (base == kInf) return kInf;
    return base + j + extra;
  }

  bool goal_enterable(const P3& goal) const {
    return inside(goal) && !blocked(goal) && threat(goal) != kInf;
  }

  /// Optimal cost from `start` arriving with `heading` (no_heading(): none)
  /// to `goal`; with_turn false drops T. kInf when there is no path.
  double optimum(const P3& start, int heading, const P3& goal, bool with_turn = true) const {
    refresh();
    if (!goal_enterable(goal) || !inside(start) || blocked(start)) return kInf;
    if (start == goal) return 0.0;
    const std::size_t hs = static_cast<std::size_t>(num_moves() + 1);
    std::vector<double> dist(cells() * hs, kInf);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    const std::size_t s0 =
        index(start) * hs + static_cast<std::size_t>(with_turn ? heading : no_heading());
    dist[s0] = 0.0;
    open.push({0.0, s0});
    const std::size_t goal_i = index(goal);
    while (!open.empty()) {
      const Item top = open.top();
      open.pop();
      if (top.first > dist[top.second]) continue;
      const std::size_t ci = top.second / hs;
      const int h = static_cast<int>(top.second % hs);
      if (ci == goal_i) return top.first;
      const P3 c = cell(ci);
      for (int m = 0; m < num_moves(); ++m) {
        const double e = edge(c, m);
        if (e == kInf) continue;
        const Move& mv = move(m);
        const P3 to{c.x + mv.dx, c.y + mv.dy, c.z + mv.dz};
        const double t = with_turn ? turn(h, m) : 0.0;
        const std::size_t next =
            index(to) * hs + static_cast<std::size_t>(with_turn ? m : no_heading());
        const double nd = top.first + e + t;
        if (nd < dist[next]) {
          dist[next] = nd;
          open.push({nd, next});
        }
      }
    }
    return kInf;
  }

  /// Optimal cost without T from `start` to every cell (index()), kInf
  /// where unreachable: the same Dijkstra as optimum(), run to the end.
  std::vector<double> costs_from(const P3& start) const {
    refresh();
    std::vector<double> dist(cells(), kInf);
    if (!inside(start) || blocked(start)) return dist;
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[index(start)] = 0.0;
    open.push({0.0, index(start)});
    while (!open.empty()) {
      const Item top = open.top();
      open.pop();
      if (top.first > dist[top.second]) continue;
      const P3 c = cell(top.second);
      for (int m = 0; m < num_moves(); ++m) {
        const double e = edge(c, m);
        if (e == kInf) continue;
        const Move& mv = move(m);
        const std::size_t next = index(P3{c.x + mv.dx, c.y + mv.dy, c.z + mv.dz});
        const double nd = top.first + e;
        if (nd < dist[next]) {
          dist[next] = nd;
          open.push({nd, next});
        }
      }
    }
    return dist;
  }

  /// Cost of the given path (consecutive cells), starting with `heading`;
  /// kInf when a move is not a neighbour move or is not allowed.
  double path_cost(const std::vector<P3>& path, int heading, bool with_turn = true) const {
    refresh();
    double sum = 0.0;
    int h = heading;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const P3 a = path[i];
      const P3 b = path[i + 1];
      const int m = move_index(b.x - a.x, b.y - a.y, b.z - a.z);
      if (m < 0) return kInf;
      const double e = edge(a, m);
      if (e == kInf) return kInf;
      sum += e + (with_turn ? turn(h, m) : 0.0);
      h = m;
    }
    return sum;
  }

 private:
  void refresh() const {
    if (!dirty_) return;
    dirty_ = false;
    dist_.assign(cells(), kInf);
    std::vector<P3> obstacles;
    for (std::size_t i = 0; i < cells(); ++i) {
      if (blocked_[i] != 0) obstacles.push_back(cell(i));
    }
    for (std::size_t i = 0; i < cells(); ++i) {
      const P3 c = cell(i);
      double best = kInf;
      for (const P3& o : obstacles) {
        double dx = std::fabs(static_cast<double>(c.x - o.x));
        double dy = std::fabs(static_cast<double>(c.y - o.y));
        double dz = std::fabs(static_cast<double>(c.z - o.z));
        if (p_.boundary) {
          dx = dx > 0.5 ? dx - 0.5 : 0.0;
          dy = dy > 0.5 ? dy - 0.5 : 0.0;
          dz = dz > 0.5 ? dz - 0.5 : 0.0;
        }
        const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (d < best) best = d;
      }
      dist_[i] = best;
    }
  }

  int dim_;
  int w_;
  int h_;
  int d_;
  bool corner_cutting_;
  Params p_;
  std::vector<char> blocked_;
  std::vector<V3> current_;
  std::vector<Move> moves_;
  double classes_[7] = {};
  mutable bool dirty_ = true;
  mutable std::vector<double> dist_;
};

}  // namespace ref
}  // namespace auvplan_test
