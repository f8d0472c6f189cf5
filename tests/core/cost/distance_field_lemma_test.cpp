// The exactness argument of the incremental distance field (docs/design.md):
//
// Lemma. Let q be a cell whose canonical nearest obstacle (least squared
// distance D, ties to the smaller storage index) sits at offset v. Call a
// cell c "safe" when, against EVERY obstacle that could coexist with v being
// q's canonical nearest (every lattice point p with |p|^2 > D, and every p
// with |p|^2 = D and a larger index than v), v is still c's canonical
// nearest. If a chain of safe cells joins v to q with monotone 8/26-
// neighbour steps (so it stays inside the box spanned by q and v, hence
// inside the grid), then any field state in which every free cell holds the
// best of its neighbours' references (the repair's fixpoint) gives q exactly
// D: by induction each chain cell holds v.
//
// The offsets for which no such chain exists are the correction offsets of
// distance_field_corrections.h; the field checks those directly. This test
// recomputes the lemma over every offset with |v|^2 <= 225 and checks the
// table covers every offset the lemma cannot prove (3D beyond d2 64 only
// with --full, labelled heavy: minutes). --print-table prints the table.
//
// It also builds the adversarial maps behind the corrections (the whole
// outside of q's D-ball blocked, one obstacle at v) and checks that plain
// nearest-reference propagation really gets them wrong while the field is
// exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <queue>
#include <string>
#include <tuple>
#include <vector>

#include <auvplan/core/arena.h>
#include <auvplan/core/distance_field.h>
#include <auvplan/core/distance_field_corrections.h>
#include <auvplan/core/grid.h>

namespace auvplan_test {
namespace {

bool g_full = false;
bool g_print = false;

struct Off {
  int x, y, z, d2;
  bool operator<(const Off& o) const {
    return std::tie(d2, z, y, x) < std::tie(o.d2, o.z, o.y, o.x);
  }
  bool operator==(const Off& o) const { return x == o.x && y == o.y && z == o.z; }
};

// storage-index order of two offsets (z, then y, then x)
bool index_before(int ax, int ay, int az, int bx, int by, int bz) {
  return std::tie(az, ay, ax) < std::tie(bz, by, bx);
}

/// Offsets v with 0 < |v|^2 <= max_d2 that the lemma cannot prove.
std::vector<Off> unproven(int dim, int max_d2) {
  std::vector<Off> out;
  const int r = static_cast<int>(std::sqrt(static_cast<double>(max_d2)));
  const int zr = dim == 3 ? r : 0;
  for (int vz = -zr; vz <= zr; ++vz)
    for (int vy = -r; vy <= r; ++vy)
      for (int vx = -r; vx <= r; ++vx) {
        const int d = vx * vx + vy * vy + vz * vz;
        if (d == 0 || d > max_d2) continue;
        // competitors: |p|^2 > D, or = D with a larger index; the nearest
        // competitor of a chain cell c lies within |c| + |c - v| <= 2 sqrt(D)
        const double lim = 2.0 * std::sqrt(static_cast<double>(d)) + 1.0;
        const int l = static_cast<int>(lim) + 1;
        std::vector<Off> comp;
        for (int z = dim == 3 ? -l : 0; z <= (dim == 3 ? l : 0); ++z)
          for (int y = -l; y <= l; ++y)
            for (int x = -l; x <= l; ++x) {
              const int n = x * x + y * y + z * z;
              if (n < d || n > lim * lim || (x == vx && y == vy && z == vz)) continue;
              if (n == d && index_before(x, y, z, vx, vy, vz)) continue;
              comp.push_back(Off{x, y, z, n});
            }
        std::sort(comp.begin(), comp.end(), [](const Off& a, const Off& b) { return a.d2 < b.d2; });
        const int sx = vx >= 0 ? 1 : -1;
        const int sy = vy >= 0 ? 1 : -1;
        const int sz = vz >= 0 ? 1 : -1;
        const int w = std::abs(vx) + 1;
        const int h = std::abs(vy) + 1;
        const int dz = std::abs(vz) + 1;
        std::vector<char> reach(static_cast<std::size_t>(w * h * dz), 0);
        auto at = [&](int a, int b, int c) {
          return (static_cast<std::size_t>(c) * static_cast<std::size_t>(h) +
                  static_cast<std::size_t>(b)) *
                     static_cast<std::size_t>(w) +
                 static_cast<std::size_t>(a);
        };
        reach[at(w - 1, h - 1, dz - 1)] = 1;
        bool q_ok = false;
        for (int c = dz - 1; c >= 0; --c)
          for (int b = h - 1; b >= 0; --b)
            for (int a = w - 1; a >= 0; --a) {
              if (reach[at(a, b, c)] != 0) continue;
              bool from = false;
              for (int ec = 0; ec <= (dim == 3 ? 1 : 0); ++ec)
                for (int eb = 0; eb <= 1; ++eb)
                  for (int ea = 0; ea <= 1; ++ea) {
                    if (ea + eb + ec == 0 || a + ea >= w || b + eb >= h || c + ec >= dz) continue;
                    from |= reach[at(a + ea, b + eb, c + ec)] != 0;
                  }
              if (!from) continue;
              if (a == 0 && b == 0 && c == 0) {
                q_ok = true;
                continue;
              }
              const int x = sx * a;
              const int y = sy * b;
              const int z = sz * c;
              const int dv = (x - vx) * (x - vx) + (y - vy) * (y - vy) + (z - vz) * (z - vz);
              const double reach_r = std::sqrt(static_cast<double>(x * x + y * y + z * z)) +
                                     std::sqrt(static_cast<double>(dv)) + 1e-9;
              bool safe = true;
              for (const Off& p : comp) {
                if (std::sqrt(static_cast<double>(p.d2)) > reach_r) break;
                const int dp =
                    (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y) + (z - p.z) * (z - p.z);
                if (dp < dv || (dp == dv && index_before(p.x, p.y, p.z, vx, vy, vz))) {
                  safe = false;
                  break;
                }
              }
              if (safe) reach[at(a, b, c)] = 1;
            }
        if (!q_ok) out.push_back(Off{vx, vy, vz, d});
      }
  std::sort(out.begin(), out.end());
  return out;
}

template <int kDim>
std::vector<Off> table() {
  std::vector<Off> out;
  if (kDim == 2) {
    for (const auto& c : auvplan::distance_field_detail::kCorrections2)
      out.push_back(Off{c.dx, c.dy, c.dz, c.d2});
  } else {
    for (const auto& c : auvplan::distance_field_detail::kCorrections3)
      out.push_back(Off{c.dx, c.dy, c.dz, c.d2});
  }
  return out;
}

template <int kDim>
void check_table(int max_d2) {
  const std::vector<Off> want = unproven(kDim, max_d2);
  const std::vector<Off> have = table<kDim>();
  if (g_print) {
    for (const Off& o : want) std::printf("{%d, %d, %d, %d},\n", o.x, o.y, o.z, o.d2);
  }
  int missing = 0;
  for (const Off& o : want) {
    if (std::find(have.begin(), have.end(), o) == have.end()) {
      if (missing == 0)
        ADD_FAILURE() << "offset (" << o.x << "," << o.y << "," << o.z << ") d2 " << o.d2
                      << " is unproven but not in the table";
      ++missing;
    }
  }
  EXPECT_EQ(missing, 0);
  int within = 0;
  for (const Off& o : have) within += o.d2 <= max_d2 ? 1 : 0;
  EXPECT_EQ(within, static_cast<int>(want.size())) << "the table lists offsets the lemma proves";
  EXPECT_TRUE(std::is_sorted(have.begin(), have.end(),
                             [](const Off& a, const Off& b) { return a.d2 < b.d2; }));
}

TEST(CostDistanceFieldLemma, Table2D) { check_table<2>(225); }

TEST(CostDistanceFieldLemma, Table3D) {
  check_table<3>(g_full ? 225 : 64);
  // propagation over 26 neighbours is proven exact below d2 49: no
  // corrections (and no correction cost) for r_max < 7
  EXPECT_EQ(table<3>().front().d2, 49);
  EXPECT_EQ(table<2>().front().d2, 169);
}

// Plain nearest-reference propagation (Dijkstra order, canonical ties) on a
// map: the value the field would have without corrections.
template <int kDim>
int propagated(const auvplan::Grid<kDim>& g, const auvplan::Cell& q, int r2) {
  const auvplan::Dims& d = g.dims();
  const auto cells = static_cast<std::size_t>(d.width) * d.height * d.depth;
  auto id = [&](const auvplan::Cell& c) {
    const auto z = static_cast<std::size_t>(c.z);
    const auto y = static_cast<std::size_t>(c.y);
    const auto x = static_cast<std::size_t>(c.x);
    return (z * static_cast<std::size_t>(d.height) + y) * static_cast<std::size_t>(d.width) + x;
  };
  std::vector<int> best(cells, 1 << 30);
  std::vector<long> ref(cells, -1);
  std::vector<auvplan::Cell> where(cells);
  using E = std::tuple<int, long, std::size_t>;
  std::priority_queue<E, std::vector<E>, std::greater<E>> pq;
  for (int z = 0; z < d.depth; ++z)
    for (int y = 0; y < d.height; ++y)
      for (int x = 0; x < d.width; ++x) {
        const auvplan::Cell c{x, y, z};
        if (!g.blocked(g.index(c))) continue;
        best[id(c)] = 0;
        ref[id(c)] = static_cast<long>(g.index(c));
        where[id(c)] = c;
        pq.push(E{0, ref[id(c)], id(c)});
      }
  while (!pq.empty()) {
    const auto [dist, o, i] = pq.top();
    pq.pop();
    if (dist != best[i] || o != ref[i]) continue;
    const auto ci = static_cast<int>(i);
    const auvplan::Cell c{ci % d.width, (ci / d.width) % d.height, ci / (d.width * d.height)};
    for (int dz = kDim == 3 ? -1 : 0; dz <= (kDim == 3 ? 1 : 0); ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auvplan::Cell n{c.x + dx, c.y + dy, c.z + dz};
          if (!g.in_bounds(n) || g.blocked(g.index(n))) continue;
          const auvplan::Cell& w = where[i];
          const int nd =
              (n.x - w.x) * (n.x - w.x) + (n.y - w.y) * (n.y - w.y) + (n.z - w.z) * (n.z - w.z);
          if (nd > r2) continue;
          const std::size_t ni = id(n);
          if (nd < best[ni] || (nd == best[ni] && o < ref[ni])) {
            best[ni] = nd;
            ref[ni] = o;
            where[ni] = w;
            pq.push(E{nd, o, ni});
          }
        }
  }
  return best[id(q)] == (1 << 30) ? 255 : best[id(q)];
}

/// q at the centre of a (2h+1)^dim map; v relative to q; everything
/// strictly outside q's |v|-ball blocked, plus q + v. Checks the field after
/// init and after freeing and re-blocking v (the incremental path), and
/// returns what plain propagation gives.
template <int kDim>
int adversarial(int vx, int vy, int vz, int h) {
  using DF = auvplan::DistanceField<kDim>;
  const auvplan::Dims dims{2 * h + 1, 2 * h + 1, kDim == 3 ? 2 * h + 1 : 1};
  std::vector<std::uint8_t> mem(auvplan::Grid<kDim>::bytes_required(dims) +
                                DF::bytes_required(dims, 15.0));
  auvplan::Arena arena(mem.data(), mem.size());
  auvplan::Grid<kDim> g;
  EXPECT_EQ(g.init(arena, dims, false), auvplan::Status::kOk);
  const int d = vx * vx + vy * vy + vz * vz;
  const auvplan::Cell q{h, h, kDim == 3 ? h : 0};
  for (int z = 0; z < dims.depth; ++z)
    for (int y = 0; y < dims.height; ++y)
      for (int x = 0; x < dims.width; ++x) {
        const int ex = x - q.x;
        const int ey = y - q.y;
        const int ez = z - q.z;
        if (ex * ex + ey * ey + ez * ez > d) (void)g.set_blocked(auvplan::Cell{x, y, z}, true);
      }
  const auvplan::Cell o{q.x + vx, q.y + vy, q.z + vz};
  (void)g.set_blocked(o, true);
  DF field;
  EXPECT_EQ(field.init(arena, g, 15.0), auvplan::Status::kOk);
  EXPECT_EQ(field.d2(g.index(q)), d) << "after init";
  (void)g.set_blocked(o, false);
  field.note_freed(g.index(o));
  while (field.repair_pending()) (void)field.repair(7, [](std::uint32_t) {});
  (void)g.set_blocked(o, true);
  field.note_blocked(g.index(o));
  while (field.repair_pending()) (void)field.repair(2, [](std::uint32_t) {});
  EXPECT_EQ(field.d2(g.index(q)), d) << "after freeing and re-blocking v";
  return propagated(g, q, 225);
}

TEST(CostDistanceFieldLemma, Adversarial2D) {
  // the smallest 2D case: propagation finds 170 for a true 169
  EXPECT_EQ(adversarial<2>(12, 5, 0, 17), 170);
  EXPECT_EQ(adversarial<2>(-5, 12, 0, 17), 170);
}

TEST(CostDistanceFieldLemma, Adversarial3D) {
  // found by the same construction: 206 for 205, and kFar for 225
  EXPECT_EQ(adversarial<3>(13, 6, 0, 16), 206);
  EXPECT_EQ(adversarial<3>(-14, 2, 5, 16), 255);
}

}  // namespace
}  // namespace auvplan_test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--full") == 0) auvplan_test::g_full = true;
    if (std::strcmp(argv[i], "--print-table") == 0) auvplan_test::g_print = true;
  }
  return RUN_ALL_TESTS();
}
