// Incremental distance-field updates, side by side with DynamicEDT3D (Lau,
// Sprunk, Burgard; Debian libdynamicedt3d-dev) when CMake found it.
//
// Workloads (one run, the same map and the same change for both):
//   box:   a 4x4x4 block added, then removed, in an empty 128^3 map and in a
//          128^3 map with 20% random obstacles, r_max 3 and 15;
//   cell:  one isolated cell blocked, then freed, in an empty 128x128x32 map
//          at r_max 15 (the worst case of the old stamp/rescan: 0.5-0.8 s).
// Per update: median and max wall time over the repeats (each repeat at a
// new random place), the cells whose distance changed, the repair units
// used, and ours / theirs. Each repeat also checks that both fields agree
// on every cell within r_max + 2 of the change (the check is not timed).
// DynamicEDT3D takes its limit as a squared distance in cells
// (DynamicEDT3D(maxdist_squared)); it is given floor(r_max^2), our limit, and
// update(false) (no float distances: we keep none either).
//   BUILD/tools/bench/auvplan-distance-field-bench [--repeats N] [--cpu-time]
//       [--only box3|box3-20|box15|cell15]
// --cpu-time: per update this thread's CPU time instead of wall time.
// Instruction counts (steady on a shared machine), e.g.:
//   valgrind --tool=callgrind BUILD/tools/bench/auvplan-distance-field-bench
//       --only box3 --repeats 10
// then compare the inclusive counts of Bench::ours_add / ours_remove with
// Bench::theirs_add / theirs_remove (callgrind_annotate --inclusive=yes;
// each is the grid/field notes plus the whole repair, or the occupy/clear
// calls plus update(false)).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include "auvplan/core/distance_field.h"
#include "auvplan/core/grid.h"

#ifdef AUVPLAN_HAVE_DYNAMICEDT3D
#include <dynamicEDT3D/dynamicEDT3D.h>
#endif

namespace {

using auvplan::Arena;
using auvplan::Cell;
using auvplan::Dims;
// Wall time (steady_clock), or with --cpu-time this thread's CPU time
// (CLOCK_THREAD_CPUTIME_ID: preemption on a shared machine is not counted).
bool g_cpu_time = false;

double now_us() {
  if (g_cpu_time) {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
  }
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Stats {
  std::vector<double> ours;
  std::vector<double> theirs;
  std::size_t cells = 0;  // most cells changed by one update
  std::uint32_t units = 0;
  int mismatches = 0;
  void print(const char* what) {
    std::sort(ours.begin(), ours.end());
    std::printf("  %-8s ours   median %9.1f us  max %9.1f us  cells<=%zu units<=%u\n", what,
                ours[ours.size() / 2], ours.back(), cells, units);
    if (theirs.empty()) return;
    std::sort(theirs.begin(), theirs.end());
    const double mo = ours[ours.size() / 2];
    const double mt = theirs[theirs.size() / 2];
    std::printf("  %-8s theirs median %9.1f us  max %9.1f us  ours/theirs %.2f (max %.2f)%s\n", "",
                mt, theirs.back(), mo / mt, ours.back() / theirs.back(),
                mismatches != 0 ? "  DIFFERENT DISTANCES" : "");
  }
};

class Bench {
 public:
  Bench(const Dims& dims, double r_max, double density, unsigned seed)
      : dims_(dims), r_max_(r_max), rng_(seed) {
    memory_.resize(auvplan::Grid<3>::bytes_required(dims) +
                   auvplan::DistanceField<3>::bytes_required(dims, r_max));
    Arena arena(memory_.data(), memory_.size());
    ok_ = grid_.init(arena, dims, false) == auvplan::Status::kOk;
    std::bernoulli_distribution blocked(density);
    if (density > 0.0) {
      for (int z = 0; z < dims.depth; ++z)
        for (int y = 0; y < dims.height; ++y)
          for (int x = 0; x < dims.width; ++x)
            if (blocked(rng_)) (void)grid_.set_blocked(Cell{x, y, z}, true);
    }
    ok_ = ok_ && field_.init(arena, grid_, r_max) == auvplan::Status::kOk;
#ifdef AUVPLAN_HAVE_DYNAMICEDT3D
    theirs_ = std::make_unique<DynamicEDT3D>(auvplan::DistanceField<3>::r2_of(r_max));
    theirs_->initializeEmpty(dims.width, dims.height, dims.depth, true);
    for (int z = 0; z < dims.depth; ++z)
      for (int y = 0; y < dims.height; ++y)
        for (int x = 0; x < dims.width; ++x)
          if (grid_.blocked(grid_.index(Cell{x, y, z}))) theirs_->occupyCell(x, y, z);
    theirs_->update(false);
#endif
  }
  bool ok() const { return ok_; }
  std::uint32_t rebuilds() const { return field_.rebuilds(); }

  /// Sets the box [lo, lo + side) to `blocked` in both fields, timed.
  void change(const Cell& lo, int side, bool blocked, Stats& s) {
    std::vector<std::uint32_t> cells;
    for (int z = lo.z; z < lo.z + side; ++z)
      for (int y = lo.y; y < lo.y + side; ++y)
        for (int x = lo.x; x < lo.x + side; ++x) {
          const std::uint32_t i = grid_.index(Cell{x, y, z});
          if (grid_.blocked(i) != blocked) cells.push_back(i);
        }
    std::size_t changed = 0;
    std::uint32_t units = 0;
    const double t0 = now_us();
    if (blocked) {
      ours_add(cells, changed, units);
    } else {
      ours_remove(cells, changed, units);
    }
    const double t1 = now_us();
    s.ours.push_back(t1 - t0);
    s.cells = std::max(s.cells, changed);
    s.units = std::max(s.units, units);
#ifdef AUVPLAN_HAVE_DYNAMICEDT3D
    const double t2 = now_us();
    if (blocked) {
      theirs_add(cells);
    } else {
      theirs_remove(cells);
    }
    const double t3 = now_us();
    s.theirs.push_back(t3 - t2);
    s.mismatches += compare(lo, side);
#else
    (void)side;
#endif
  }

  Cell random_corner(int side) {
    const int m = static_cast<int>(r_max_) + 3;
    std::uniform_int_distribution<int> x(m, dims_.width - m - side);
    std::uniform_int_distribution<int> y(m, dims_.height - m - side);
    std::uniform_int_distribution<int> z(std::min(m, dims_.depth / 2 - 1),
                                         std::max(dims_.depth - m - side, dims_.depth / 2));
    return Cell{x(rng_), y(rng_), z(rng_)};
  }

 private:
  // One function per timed update, so that callgrind's inclusive counts
  // separate them (ours_add, ours_remove, theirs_add, theirs_remove).
  template <bool kBlocked>
  void ours_update(const std::vector<std::uint32_t>& cells, std::size_t& changed,
                   std::uint32_t& units) {
    for (const std::uint32_t i : cells) {
      (void)grid_.set_blocked(grid_.cell(i), kBlocked);
      if (kBlocked) {
        field_.note_blocked(i);
      } else {
        field_.note_freed(i);
      }
    }
    while (field_.repair_pending())
      units += field_.repair(0xFFFFFFFFU, [&](std::uint32_t) { ++changed; });
  }
  __attribute__((noinline)) void ours_add(const std::vector<std::uint32_t>& cells,
                                          std::size_t& changed, std::uint32_t& units) {
    ours_update<true>(cells, changed, units);
  }
  __attribute__((noinline)) void ours_remove(const std::vector<std::uint32_t>& cells,
                                             std::size_t& changed, std::uint32_t& units) {
    ours_update<false>(cells, changed, units);
  }
#ifdef AUVPLAN_HAVE_DYNAMICEDT3D
  template <bool kBlocked>
  void theirs_update(const std::vector<std::uint32_t>& cells) {
    for (const std::uint32_t i : cells) {
      const Cell c = grid_.cell(i);
      if (kBlocked) {
        theirs_->occupyCell(c.x, c.y, c.z);
      } else {
        theirs_->clearCell(c.x, c.y, c.z);
      }
    }
    theirs_->update(false);
  }
  __attribute__((noinline)) void theirs_add(const std::vector<std::uint32_t>& cells) {
    theirs_update<true>(cells);
  }
  __attribute__((noinline)) void theirs_remove(const std::vector<std::uint32_t>& cells) {
    theirs_update<false>(cells);
  }
  int compare(const Cell& lo, int side) const {
    const int r = static_cast<int>(r_max_) + 2;
    const int r2 = auvplan::DistanceField<3>::r2_of(r_max_);
    int bad = 0;
    for (int z = std::max(0, lo.z - r); z < std::min(dims_.depth, lo.z + side + r); ++z)
      for (int y = std::max(0, lo.y - r); y < std::min(dims_.height, lo.y + side + r); ++y)
        for (int x = std::max(0, lo.x - r); x < std::min(dims_.width, lo.x + side + r); ++x) {
          const int mine = field_.d2(grid_.index(Cell{x, y, z}));
          const int theirs = theirs_->getSQCellDistance(x, y, z);
          const bool mine_far = mine == auvplan::DistanceField<3>::kFar;
          // DynamicEDT3D saturates at maxdist_squared: r2 there is "r2 or far"
          const bool theirs_far = theirs < 0 || theirs > r2;
          if (theirs == r2 && (mine_far || mine == r2)) continue;
          if (mine_far != theirs_far || (!mine_far && mine != theirs)) {
            if (bad == 0 && !reported_) {
              std::printf("  first difference at (%d,%d,%d): ours %d, DynamicEDT3D %d\n", x, y, z,
                          mine, theirs);
              reported_ = true;
            }
            ++bad;
          }
        }
    return bad;
  }
  std::unique_ptr<DynamicEDT3D> theirs_;
  mutable bool reported_ = false;
#endif

  Dims dims_;
  double r_max_;
  std::mt19937 rng_;
  std::vector<std::uint8_t> memory_;
  auvplan::Grid<3> grid_;
  auvplan::DistanceField<3> field_;
  bool ok_ = false;
};

int run_box(const Dims& dims, double r_max, double density, int repeats) {
  Bench b(dims, r_max, density, 7);
  if (!b.ok()) return 1;
  std::printf("%dx%dx%d, %.0f%% obstacles, r_max %.0f: 4x4x4 block, %d repeats\n", dims.width,
              dims.height, dims.depth, density * 100.0, r_max, repeats);
  Stats add;
  Stats remove;
  for (int k = 0; k < repeats; ++k) {
    const Cell lo = b.random_corner(4);
    b.change(lo, 4, true, add);
    b.change(lo, 4, false, remove);
  }
  add.print("add");
  remove.print("remove");
  if (b.rebuilds() > 1) std::printf("  (%u queue-overflow rebuilds)\n", b.rebuilds() - 1);
  return add.mismatches + remove.mismatches != 0 ? 1 : 0;
}

int run_cell(int repeats) {
  const Dims dims{128, 128, 32};
  Bench b(dims, 15.0, 0.0, 11);
  if (!b.ok()) return 1;
  std::printf("128x128x32, empty, r_max 15: one isolated cell, %d repeats\n", repeats);
  Stats block;
  Stats freed;
  for (int k = 0; k < repeats; ++k) {
    const Cell c = b.random_corner(1);
    b.change(c, 1, true, block);
    b.change(c, 1, false, freed);
  }
  block.print("block");
  freed.print("free");
  if (b.rebuilds() > 1) std::printf("  (%u queue-overflow rebuilds)\n", b.rebuilds() - 1);
  return block.mismatches + freed.mismatches != 0 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 50;
  const char* only = "";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cpu-time") == 0) g_cpu_time = true;
  }
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--repeats") == 0) repeats = std::max(1, std::atoi(argv[i + 1]));
    if (std::strcmp(argv[i], "--only") == 0) only = argv[i + 1];
  }
  auto want = [&](const char* name) { return only[0] == '\0' || std::strcmp(only, name) == 0; };
#ifdef AUVPLAN_HAVE_DYNAMICEDT3D
  std::printf("DynamicEDT3D: linked (maxdist_squared = floor(r_max^2), update(false))\n");
#else
  std::printf(
      "**********************************************************************\n"
      "* DynamicEDT3D NOT FOUND at configure time: no side-by-side figures. *\n"
      "* Install libdynamicedt3d-dev and re-run cmake.                      *\n"
      "**********************************************************************\n");
#endif
  std::printf("times: %s\n", g_cpu_time ? "thread CPU time" : "wall time");
  int bad = 0;
  const Dims cube{128, 128, 128};
  if (want("box3")) bad += run_box(cube, 3.0, 0.0, repeats);
  if (want("box3-20")) bad += run_box(cube, 3.0, 0.2, repeats);
  if (want("box15")) bad += run_box(cube, 15.0, 0.0, repeats);
  if (want("cell15")) bad += run_cell(repeats);
  if (bad != 0) std::printf("FIELDS DIFFER from DynamicEDT3D in %d workloads\n", bad);
  return bad != 0 ? 1 : 0;
}
