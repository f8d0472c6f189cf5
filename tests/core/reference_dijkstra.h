// An independent reference for the planner tests: plain Dijkstra with
// std::priority_queue over a std::vector occupancy map, doubles throughout.
// It implements the move rule of docs/design.md ("Grid") from the text, and shares
// nothing with core (no Grid, no Moves, no constants):
//   - moves go to the 8 (2D) or 26 (3D) neighbours, lengths 1, sqrt 2, sqrt 3;
//   - the destination must be inside the grid and free;
//   - without corner cutting, every cell of the unit box the move spans
//     (source corner to destination corner) must be free as well;
//   - outside the grid is not traversable.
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

struct RefCell {
  int x = 0;
  int y = 0;
  int z = 0;
  friend bool operator==(const RefCell& a, const RefCell& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  friend bool operator!=(const RefCell& a, const RefCell& b) { return !(a == b); }
};

class RefMap {
 public:
  /// `dim` is 2 or 3; in 2D the depth is 1.
  RefMap(int dim, int width, int height, int depth, bool corner_cutting)
      : dim_(dim),
        w_(width),
        h_(height),
        d_(dim == 2 ? 1 : depth),
        corner_cutting_(corner_cutting),
        blocked_(static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_) *
                     static_cast<std::size_t>(d_),
                 0) {}

  int dim() const { return dim_; }
  int width() const { return w_; }
  int height() const { return h_; }
  int depth() const { return d_; }
  bool corner_cutting() const { return corner_cutting_; }
  std::size_t cells() const { return blocked_.size(); }

  bool inside(const RefCell& c) const {
    return c.x >= 0 && c.y >= 0 && c.z >= 0 && c.x < w_ && c.y < h_ && c.z < d_;
  }
  std::size_t index(const RefCell& c) const {
    return (static_cast<std::size_t>(c.z) * static_cast<std::size_t>(h_) +
            static_cast<std::size_t>(c.y)) *
               static_cast<std::size_t>(w_) +
           static_cast<std::size_t>(c.x);
  }
  RefCell cell(std::size_t i) const {
    RefCell c;
    c.x = static_cast<int>(i % static_cast<std::size_t>(w_));
    c.y = static_cast<int>((i / static_cast<std::size_t>(w_)) % static_cast<std::size_t>(h_));
    c.z = static_cast<int>(i / (static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_)));
    return c;
  }
  /// Outside cells count as not free.
  bool free(const RefCell& c) const { return inside(c) && blocked_[index(c)] == 0; }
  void set_blocked(const RefCell& c, bool b) {
    if (inside(c)) blocked_[index(c)] = b ? 1 : 0;
  }

  /// Whether a single move by (dx, dy, dz), each in {-1, 0, 1} and not all
  /// zero, is allowed from `from` (which must itself be free).
  bool move_allowed(const RefCell& from, int dx, int dy, int dz) const {
    if (!free(from)) return false;
    if (dx < -1 || dx > 1 || dy < -1 || dy > 1 || dz < -1 || dz > 1) return false;
    if (dx == 0 && dy == 0 && dz == 0) return false;
    if (dim_ == 2 && dz != 0) return false;
    const RefCell to{from.x + dx, from.y + dy, from.z + dz};
    if (!free(to)) return false;
    if (corner_cutting_) return true;
    // every cell of the unit box: each coordinate is the source's or the
    // destination's
    for (int bz = 0; bz <= (dz != 0 ? 1 : 0); ++bz) {
      for (int by = 0; by <= (dy != 0 ? 1 : 0); ++by) {
        for (int bx = 0; bx <= (dx != 0 ? 1 : 0); ++bx) {
          const RefCell b{from.x + bx * dx, from.y + by * dy, from.z + bz * dz};
          if (!free(b)) return false;
        }
      }
    }
    return true;
  }

  static double move_length(int dx, int dy, int dz) {
    const int axes = (dx != 0 ? 1 : 0) + (dy != 0 ? 1 : 0) + (dz != 0 ? 1 : 0);
    return std::sqrt(static_cast<double>(axes));
  }

 private:
  int dim_;
  int w_;
  int h_;
  int d_;
  bool corner_cutting_;
  std::vector<std::uint8_t> blocked_;
};

struct RefResult {
  bool found = false;
  double cost = std::numeric_limits<double>::infinity();
};

/// Shortest path cost from `start` to `goal`; found is false when the start
/// or goal is not free or no path exists.
inline RefResult reference_dijkstra(const RefMap& map, const RefCell& start, const RefCell& goal) {
  RefResult result;
  if (!map.free(start) || !map.free(goal)) return result;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(map.cells(), inf);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[map.index(start)] = 0.0;
  open.push({0.0, map.index(start)});
  const std::size_t goal_index = map.index(goal);
  const int zr = map.dim() == 3 ? 1 : 0;
  while (!open.empty()) {
    const Item top = open.top();
    open.pop();
    if (top.first > dist[top.second]) continue;  // stale entry
    if (top.second == goal_index) {
      result.found = true;
      result.cost = top.first;
      return result;
    }
    const RefCell u = map.cell(top.second);
    for (int dz = -zr; dz <= zr; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!map.move_allowed(u, dx, dy, dz)) continue;
          const RefCell v{u.x + dx, u.y + dy, u.z + dz};
          const double nd = top.first + RefMap::move_length(dx, dy, dz);
          const std::size_t vi = map.index(v);
          if (nd < dist[vi]) {
            dist[vi] = nd;
            open.push({nd, vi});
          }
        }
      }
    }
  }
  return result;
}

/// Relative comparison with a floor of 1 for costs near zero.
inline bool near_rel(double a, double b, double rel) {
  if (a == b) return true;
  const double scale = std::fabs(a) > std::fabs(b) ? std::fabs(a) : std::fabs(b);
  return std::fabs(a - b) <= rel * (scale < 1.0 ? 1.0 : scale);
}

}  // namespace auvplan_test
