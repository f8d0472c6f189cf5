// A DistanceField on its own grid, checked against brute force (shared by
// the distance-field tests): the expected distance of a cell is the least
// distance over the blocked cells near it, centre to centre (squared) or
// centre to the obstacle cell's square/cube (4 d_b^2, boundary mode).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/distance_field.h>
#include <auvplan/core/grid.h>

namespace auvplan_test {

using Metric = auvplan::DistanceMetric;

template <int kDim>
class Standalone {
 public:
  using Cell = auvplan::Cell;
  using Dims = auvplan::Dims;
  using Status = auvplan::Status;
  using DF = auvplan::DistanceField<kDim>;
  Standalone(const Dims& dims, double r_max, std::size_t arena_bytes = 0,
             Metric metric = Metric::kCentre)
      : dims_(dims), r_max_(r_max), metric_(metric) {
    const std::size_t need =
        auvplan::Grid<kDim>::bytes_required(dims) + DF::bytes_required(dims, r_max, metric);
    memory_.assign(arena_bytes == 0 ? need : arena_bytes, 0);
    arena_ = auvplan::Arena(memory_.data(), memory_.size());
    ok_ = grid_.init(arena_, dims, false) == Status::kOk &&
          field_.init(arena_, grid_, r_max, metric) == Status::kOk;
  }
  bool ok() const { return ok_; }
  DF& field() { return field_; }
  auvplan::Grid<kDim>& grid() { return grid_; }

  /// Brute-force expected value of one cell: the least squared centre
  /// distance over the blocked cells of its r_max box (centre mode).
  std::uint8_t expected(const Cell& c) const {
    long best = -1;
    const int r = static_cast<int>(r_max_) + 1;
    for (int z = std::max(c.z - r, 0); z <= std::min(c.z + r, dims_.depth - 1); ++z) {
      for (int y = std::max(c.y - r, 0); y <= std::min(c.y + r, dims_.height - 1); ++y) {
        for (int x = std::max(c.x - r, 0); x <= std::min(c.x + r, dims_.width - 1); ++x) {
          const Cell o{x, y, z};
          if (!grid_.in_bounds(o) || !grid_.blocked(grid_.index(o))) continue;
          const long dx = c.x - o.x;
          const long dy = c.y - o.y;
          const long dz = c.z - o.z;
          const long d2 = dx * dx + dy * dy + dz * dz;
          if (best < 0 || d2 < best) best = d2;
        }
      }
    }
    if (best < 0 || std::sqrt(static_cast<double>(best)) > r_max_) return DF::kFar;
    return static_cast<std::uint8_t>(best);
  }

  template <class F>
  void for_each_cell(F&& f) const {
    for (int z = 0; z < dims_.depth; ++z) {
      for (int y = 0; y < dims_.height; ++y) {
        for (int x = 0; x < dims_.width; ++x) f(Cell{x, y, z});
      }
    }
  }

  std::vector<std::uint8_t> snapshot() const {
    std::vector<std::uint8_t> v;
    for_each_cell([&](const Cell& c) { v.push_back(field_.d2(grid_.index(c))); });
    return v;
  }

  /// Sets the grid bit and notes the change (no repair). Returns whether it
  /// changed anything.
  bool set(const Cell& c, bool blocked) {
    const std::uint32_t i = grid_.index(c);
    if (grid_.blocked(i) == blocked) return false;
    (void)grid_.set_blocked(c, blocked);
    if (blocked) {
      field_.note_blocked(i);
    } else {
      field_.note_freed(i);
    }
    touched_.push_back(c);
    return true;
  }

  /// Repairs in slices of `slice` units until done; checks that every slice
  /// stays within its budget, that every cell whose value changed was
  /// reported and lies within r_max of a changed cell. Returns problems.
  int repair(std::uint32_t slice, std::string& why) {
    const std::vector<std::uint8_t> before = snapshot();
    std::vector<char> reported(grid_.storage_cells(), 0);
    int problems = 0;
    long slices = 0;
    while (field_.repair_pending()) {
      const std::uint32_t used = field_.repair(slice, [&](std::uint32_t q) { reported[q] = 1; });
      if (used > slice || used == 0) {
        ++problems;
        why += " slice used " + std::to_string(used) + " of " + std::to_string(slice) + ";";
        break;
      }
      if (++slices > 100000000L) {
        ++problems;
        why += " repair does not finish;";
        break;
      }
    }
    const std::vector<std::uint8_t> after = snapshot();
    std::size_t k = 0;
    for_each_cell([&](const Cell& q) {
      const bool differs = before[k] != after[k];
      ++k;
      if (!differs) return;
      if (reported[grid_.index(q)] == 0) {
        ++problems;
        why += " a changed cell was not reported;";
      }
      bool near = false;
      for (const Cell& c : touched_) {
        const double dx = q.x - c.x;
        const double dy = q.y - c.y;
        const double dz = q.z - c.z;
        auto b = [](double a) { return std::max(std::fabs(a) - 0.5, 0.0); };
        const double d = metric_ == Metric::kCentre
                             ? std::sqrt(dx * dx + dy * dy + dz * dz)
                             : std::sqrt(b(dx) * b(dx) + b(dy) * b(dy) + b(dz) * b(dz));
        near |= d <= r_max_ + 1e-9;
      }
      if (!near && field_.rebuilds() == rebuilds_seen_) {
        ++problems;
        why += " a cell outside every change's r_max ball changed;";
      }
    });
    rebuilds_seen_ = field_.rebuilds();
    touched_.clear();
    return problems;
  }

  /// Brute force, boundary mode: the least 4 d_b^2 = sum_i max(2 |v_i| - 1,
  /// 0)^2 over the obstacle cells, or -1 if d_b > r_max.
  long expected_boundary(const Cell& c, const std::vector<Cell>& obstacles) const {
    long best = -1;
    auto term = [](long a) {
      const long t = 2 * (a < 0 ? -a : a) - 1;
      return t > 0 ? t * t : 0L;
    };
    for (const Cell& o : obstacles) {
      const long m = term(c.x - o.x) + term(c.y - o.y) + term(c.z - o.z);
      if (best < 0 || m < best) best = m;
    }
    if (best < 0 || static_cast<double>(best) > 4.0 * r_max_ * r_max_ + 1e-9) return -1;
    return best;
  }

  /// The field's distance at c against brute force's; "" when they agree.
  std::string compare(const Cell& c, const std::vector<Cell>& obstacles) const {
    const std::uint8_t key = field_.key(grid_.index(c));
    if (metric_ == Metric::kCentre) {
      const std::uint8_t want = expected(c);
      if (key == want) return "";
      return "got " + std::to_string(key) + " want " + std::to_string(want);
    }
    const long want = expected_boundary(c, obstacles);
    const double got_d = key == DF::kFar ? -1.0 : field_.key_distance(key);
    const double want_d = want < 0 ? -1.0 : std::sqrt(static_cast<double>(want)) / 2.0;
    if (got_d == want_d) return "";
    return "got d " + std::to_string(got_d) + " (key " + std::to_string(key) + ") want d " +
           std::to_string(want_d);
  }

  /// Cells whose value differs from brute force.
  int mismatches(std::string& first) const {
    int n = 0;
    std::vector<Cell> obstacles;
    if (metric_ == Metric::kBoundary) {
      for_each_cell([&](const Cell& c) {
        if (grid_.blocked(grid_.index(c))) obstacles.push_back(c);
      });
    }
    for_each_cell([&](const Cell& c) {
      const std::string why = compare(c, obstacles);
      if (!why.empty()) {
        if (n == 0) {
          first = "cell (" + std::to_string(c.x) + "," + std::to_string(c.y) + "," +
                  std::to_string(c.z) + ") " + why;
        }
        ++n;
      }
    });
    return n;
  }

 private:
  Dims dims_;
  double r_max_;
  Metric metric_;
  std::vector<std::uint8_t> memory_;
  auvplan::Arena arena_;
  auvplan::Grid<kDim> grid_;
  DF field_;
  bool ok_ = false;
  std::vector<Cell> touched_;
  std::uint32_t rebuilds_seen_ = 0;
};

}  // namespace auvplan_test
