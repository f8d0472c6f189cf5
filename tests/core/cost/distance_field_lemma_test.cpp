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
//
// Boundary mode (d to the obstacle cell's square/cube): the same lemma with
// the metric 4 d_b^2 = sum_i max(2 |v_i| - 1, 0)^2 in place of |v|^2 (an
// integer, non-decreasing in every |v_i|, so monotone chains stay inside the
// ball), against kBoundaryCorrections2/3 (2D in full, 3D up to key 50 by
// default; --print-boundary-table DIM prints it, about 2 CPU-minutes in 3D).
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
  int x, y, z, d2;  // d2: the key (centre: |v|^2; boundary: see boundary_key)
  bool operator<(const Off& o) const {
    return std::tie(d2, z, y, x) < std::tie(o.d2, o.z, o.y, o.x);
  }
  bool operator==(const Off& o) const { return x == o.x && y == o.y && z == o.z; }
};

// storage-index order of two offsets (z, then y, then x)
bool index_before(int ax, int ay, int az, int bx, int by, int bz) {
  return std::tie(az, ay, ax) < std::tie(bz, by, bx);
}

using Metric = auvplan::DistanceMetric;

/// The integer order of a metric: |v|^2 (centre), or 4 d_b^2 = sum_i
/// max(2 |v_i| - 1, 0)^2 (boundary: d_b is the distance from the cell centre
/// to the obstacle cell's square/cube).
int metric(Metric m, int x, int y, int z) {
  if (m == Metric::kCentre) return x * x + y * y + z * z;
  auto f = [](int a) {
    const int t = 2 * std::abs(a) - 1;
    return t > 0 ? t * t : 0;
  };
  return f(x) + f(y) + f(z);
}

/// Boundary keys, as the field numbers them: the offsets with 4 d_b^2 <= 900
/// sorted by (4 d_b^2, z, y, x); a key per distinct value, and one more for
/// every further 256 offsets of the same value (the rank is a byte).
/// Written independently of distance_field.h. Indexed by (x+15, y+15, z+15).
std::size_t key_slot(int x, int y, int z) {
  const auto u = [](int a) {
    const int shifted = a + 15;  // 0 to 30
    return static_cast<std::size_t>(shifted);
  };
  return (u(z) * 31U + u(y)) * 31U + u(x);
}

const std::vector<int>& boundary_keys(int dim) {
  static std::vector<int> keys[2];
  std::vector<int>& k = keys[dim - 2];
  if (!k.empty()) return k;
  k.assign(std::size_t{31} * 31U * 31U, -1);
  std::vector<Off> all;
  const int zr = dim == 3 ? 15 : 0;
  for (int z = -zr; z <= zr; ++z)
    for (int y = -15; y <= 15; ++y)
      for (int x = -15; x <= 15; ++x) {
        const int m = metric(Metric::kBoundary, x, y, z);
        if (m <= 900) all.push_back(Off{x, y, z, m});
      }
  std::sort(all.begin(), all.end());
  int key = -1;
  int last = -1;
  int rank = 0;
  for (const Off& o : all) {
    if (o.d2 != last || rank == 256) {
      ++key;
      rank = 0;
      last = o.d2;
    }
    ++rank;
    k[key_slot(o.x, o.y, o.z)] = key;
  }
  return k;
}

int key_of(Metric m, int dim, int x, int y, int z) {
  if (m == Metric::kCentre) return metric(m, x, y, z);
  return boundary_keys(dim)[key_slot(x, y, z)];
}

/// Offsets v with 0 < key(v) <= max_key that the lemma cannot prove, for
/// the metric. Competitors and chain cells are compared by (metric, index),
/// the canonical order (the boundary keys' split into 256s follows it).
std::vector<Off> unproven(int dim, int max_key, Metric mt = Metric::kCentre) {
  std::vector<Off> out;
  const int zr = dim == 3 ? 15 : 0;
  // centre: |p| - |c| <= |p - c| <= |v - c|; boundary: the cube of p is within
  // sqrt(dim) / 2 of its centre, so |p| <= |c| + d_b(v - c) + sqrt(dim) / 2
  const double slack = mt == Metric::kCentre ? 0.0 : std::sqrt(static_cast<double>(dim)) / 2.0;
  auto dist = [&](int x, int y, int z) {
    const double m = metric(mt, x, y, z);
    return mt == Metric::kCentre ? std::sqrt(m) : std::sqrt(m) / 2.0;
  };
  for (int vz = -zr; vz <= zr; ++vz)
    for (int vy = -15; vy <= 15; ++vy)
      for (int vx = -15; vx <= 15; ++vx) {
        if (metric(mt, vx, vy, vz) > (mt == Metric::kCentre ? 225 : 900)) continue;
        const int key = key_of(mt, dim, vx, vy, vz);
        if (key == 0 || key > max_key) continue;
        const int d = metric(mt, vx, vy, vz);
        // competitors: metric > D, or = D with a larger index; the nearest
        // competitor of a chain cell c lies within |c| + d(c, v) + slack
        const double vn = std::sqrt(static_cast<double>(vx * vx + vy * vy + vz * vz));
        const double lim = vn + dist(vx, vy, vz) + slack + 1.0;
        const int l = static_cast<int>(lim) + 1;
        std::vector<Off> comp;  // d2 here: |p|^2, the order of the early exit
        for (int z = dim == 3 ? -l : 0; z <= (dim == 3 ? l : 0); ++z)
          for (int y = -l; y <= l; ++y)
            for (int x = -l; x <= l; ++x) {
              const int n = x * x + y * y + z * z;
              const int pm = metric(mt, x, y, z);
              if (pm < d || n > lim * lim || (x == vx && y == vy && z == vz)) continue;
              if (pm == d && index_before(x, y, z, vx, vy, vz)) continue;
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
              const int dv = metric(mt, x - vx, y - vy, z - vz);
              const double reach_r = std::sqrt(static_cast<double>(x * x + y * y + z * z)) +
                                     dist(x - vx, y - vy, z - vz) + slack + 1e-9;
              bool safe = true;
              for (const Off& p : comp) {
                if (std::sqrt(static_cast<double>(p.d2)) > reach_r) break;
                const int dp = metric(mt, x - p.x, y - p.y, z - p.z);
                if (dp < dv || (dp == dv && index_before(p.x, p.y, p.z, vx, vy, vz))) {
                  safe = false;
                  break;
                }
              }
              if (safe) reach[at(a, b, c)] = 1;
            }
        if (!q_ok) out.push_back(Off{vx, vy, vz, key});
      }
  std::sort(out.begin(), out.end());
  return out;
}

template <int kDim>
std::vector<Off> table(Metric mt = Metric::kCentre) {
  namespace dd = auvplan::distance_field_detail;
  std::vector<Off> out;
  auto add = [&](const auto& t) {
    for (const auto& c : t) out.push_back(Off{c.dx, c.dy, c.dz, c.d2});
  };
  if (mt == Metric::kCentre) {
    if (kDim == 2) {
      add(dd::kCorrections2);
    } else {
      add(dd::kCorrections3);
    }
  } else if (kDim == 2) {
    add(dd::kBoundaryCorrections2);
  } else {
    add(dd::kBoundaryCorrections3);
  }
  return out;
}

template <int kDim>
void check_table(int max_d2, Metric mt = Metric::kCentre) {
  const std::vector<Off> want = unproven(kDim, max_d2, mt);
  const std::vector<Off> have = table<kDim>(mt);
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
  // every entry's key is the key of its offset (the field compares them
  // with the keys of its codes)
  int wrong_key = 0;
  for (const Off& o : have) wrong_key += key_of(mt, kDim, o.x, o.y, o.z) != o.d2 ? 1 : 0;
  EXPECT_EQ(wrong_key, 0);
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

TEST(CostDistanceFieldLemma, BoundaryTable2D) { check_table<2>(255, Metric::kBoundary); }

// The boundary table up to key 50 (d_b 6.96); all of it (key 208, d_b 15)
// with --full (heavy: minutes, like the centre one).
TEST(CostDistanceFieldLemma, BoundaryTable3D) {
  check_table<3>(g_full ? 255 : 50, Metric::kBoundary);
  // proven exact below key 46 in 3D (d_b sqrt(171) / 2 = 6.54, the offset
  // (3, 6, 3)) and below key 49 in 2D (d_b 10.51, (10, 5))
  EXPECT_EQ(table<3>(Metric::kBoundary).front().d2, 46);
  EXPECT_EQ(key_of(Metric::kBoundary, 3, 3, 6, 3), 46);
  EXPECT_EQ(metric(Metric::kBoundary, 3, 6, 3), 171);
  EXPECT_EQ(table<2>(Metric::kBoundary).front().d2, 49);
  EXPECT_EQ(metric(Metric::kBoundary, 10, 5, 0), 442);
}

// Plain nearest-reference propagation (Dijkstra order, canonical ties) on a
// map: the value the field would have without corrections.
template <int kDim>
int propagated(const auvplan::Grid<kDim>& g, const auvplan::Cell& q, int r2,
               Metric mt = Metric::kCentre) {
  const auvplan::Dims& d = g.dims();
  const auto cells = static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height) *
                     static_cast<std::size_t>(d.depth);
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
          const int nd = metric(mt, n.x - w.x, n.y - w.y, n.z - w.z);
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
  if (best[id(q)] == (1 << 30)) return mt == Metric::kCentre ? 255 : -1;
  return best[id(q)];
}

/// q at the centre of a (2h+1)^dim map; v relative to q; everything
/// strictly outside q's |v|-ball blocked, plus q + v. Checks the field after
/// init and after freeing and re-blocking v (the incremental path), and
/// returns what plain propagation gives.
template <int kDim>
int adversarial(int vx, int vy, int vz, int h, Metric mt = Metric::kCentre, double r_max = 15.0) {
  using DF = auvplan::DistanceField<kDim>;
  const auvplan::Dims dims{2 * h + 1, 2 * h + 1, kDim == 3 ? 2 * h + 1 : 1};
  std::vector<std::uint8_t> mem(auvplan::Grid<kDim>::bytes_required(dims) +
                                DF::bytes_required(dims, r_max, mt));
  auvplan::Arena arena(mem.data(), mem.size());
  auvplan::Grid<kDim> g;
  EXPECT_EQ(g.init(arena, dims, false), auvplan::Status::kOk);
  const int d = metric(mt, vx, vy, vz);
  const int key = key_of(mt, kDim, vx, vy, vz);
  const auvplan::Cell q{h, h, kDim == 3 ? h : 0};
  for (int z = 0; z < dims.depth; ++z)
    for (int y = 0; y < dims.height; ++y)
      for (int x = 0; x < dims.width; ++x) {
        const int ex = x - q.x;
        const int ey = y - q.y;
        const int ez = z - q.z;
        if (metric(mt, ex, ey, ez) > d) (void)g.set_blocked(auvplan::Cell{x, y, z}, true);
      }
  const auvplan::Cell o{q.x + vx, q.y + vy, q.z + vz};
  (void)g.set_blocked(o, true);
  DF field;
  EXPECT_EQ(field.init(arena, g, r_max, mt), auvplan::Status::kOk);
  EXPECT_EQ(field.key(g.index(q)), key) << "after init";
  (void)g.set_blocked(o, false);
  field.note_freed(g.index(o));
  while (field.repair_pending()) (void)field.repair(7, [](std::uint32_t) {});
  (void)g.set_blocked(o, true);
  field.note_blocked(g.index(o));
  while (field.repair_pending()) (void)field.repair(2, [](std::uint32_t) {});
  EXPECT_EQ(field.key(g.index(q)), key) << "after freeing and re-blocking v";
  return propagated(g, q, DF::metric_limit(r_max, mt), mt);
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

// The same construction in boundary mode (the outside of q's D-ball in 4
// d_b^2 blocked): propagation finds 529 for a true 522 at (11, -5) in 2D
// (d_b 11.42 for 11.50), 225 for 219 at (3, 3, 7) in 3D.
TEST(CostDistanceFieldLemma, AdversarialBoundary) {
  EXPECT_EQ(adversarial<2>(11, -5, 0, 17, Metric::kBoundary), 529);
  EXPECT_EQ(adversarial<2>(-5, 11, 0, 17, Metric::kBoundary), 529);
  EXPECT_EQ(adversarial<3>(3, 3, 7, 9, Metric::kBoundary, 8.0), 225);
}

}  // namespace
}  // namespace auvplan_test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--full") == 0) auvplan_test::g_full = true;
    if (std::strcmp(argv[i], "--print-table") == 0) auvplan_test::g_print = true;
    // --print-boundary-table DIM: the boundary table (its full recomputation)
    if (std::strcmp(argv[i], "--print-boundary-table") == 0 && i + 1 < argc) {
      const int dim = std::atoi(argv[i + 1]);
      for (const auto& o : auvplan_test::unproven(dim, 255, auvplan_test::Metric::kBoundary))
        std::printf("{%d, %d, %d, %d},\n", o.x, o.y, o.z, o.d2);
      return 0;
    }
  }
  return RUN_ALL_TESTS();
}
