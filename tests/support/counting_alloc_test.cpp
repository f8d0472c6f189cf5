// The counting allocator itself: each allocation function it covers is
// counted exactly once per call, frees likewise, a pause hides both, and
// counters nest. The allocation tests rely on it (a counter that missed a
// call would let them pass on code that allocates).
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/counting_alloc.h"

namespace auvplan_test {
namespace {

struct alignas(128) Wide {
  unsigned char bytes[128];
};

// The compiler may leave out a new/delete pair whose memory is never used
// (C++14 [expr.new]); a pointer stored here has escaped.
const void* volatile g_sink = nullptr;
template <class T>
T* keep(T* p) {
  g_sink = p;
  return p;
}

// Runs f inside a counter; returns (allocations, deallocations).
template <class F>
AllocCounts counted(F&& f) {
  const AllocationCounter c;
  f();
  AllocCounts out;
  out.allocations = c.count();
  out.deallocations = c.deallocations();
  return out;
}

void expect_counts(const AllocCounts& got, std::uint64_t allocations, std::uint64_t frees,
                   const char* what) {
  EXPECT_EQ(got.allocations, allocations) << what << " (" << alloc_counting_method() << ")";
  EXPECT_EQ(got.deallocations, frees) << what << " (" << alloc_counting_method() << ")";
}

TEST(CountingAlloc, EveryOperatorNewAndDelete) {
  expect_counts(counted([&] {
                  int* p = new int(1);
                  keep(p);
                  delete p;
                }),
                1, 1, "new / delete");
  expect_counts(counted([&] {
                  int* p = new int[7];
                  keep(p);
                  delete[] p;
                }),
                1, 1, "new[] / delete[]");
  expect_counts(counted([&] {
                  int* p = new (std::nothrow) int(2);
                  keep(p);
                  delete p;
                }),
                1, 1, "nothrow new");
  expect_counts(counted([&] {
                  int* p = new (std::nothrow) int[3];
                  keep(p);
                  delete[] p;
                }),
                1, 1, "nothrow new[]");
  expect_counts(counted([&] {
                  Wide* p = new Wide();
                  keep(p);
                  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % alignof(Wide), 0U);
                  delete p;
                }),
                1, 1, "aligned new / delete");
  expect_counts(counted([&] {
                  Wide* p = new Wide[3];
                  keep(p);
                  delete[] p;
                }),
                1, 1, "aligned new[] / delete[]");
  expect_counts(counted([&] {
                  Wide* p = new (std::nothrow) Wide();
                  keep(p);
                  delete p;
                }),
                1, 1, "aligned nothrow new");
  expect_counts(counted([&] {
                  void* p = ::operator new (24, std::align_val_t{64});
                  keep(p);
                  ::operator delete (p, 24, std::align_val_t{64});
                }),
                1, 1, "sized aligned delete");
  expect_counts(counted([&] {
                  int* p = nullptr;
                  delete p;
                }),
                0, 0, "delete nullptr");
}

TEST(CountingAlloc, MallocFamily) {
  ASSERT_TRUE(alloc_counts_malloc()) << "this build counts " << alloc_counting_method();
  expect_counts(counted([&] {
                  void* p = std::malloc(40);
                  keep(p);
                  std::free(p);
                }),
                1, 1, "malloc / free");
  expect_counts(counted([&] {
                  void* p = std::calloc(4, 10);
                  keep(p);
                  std::free(p);
                }),
                1, 1, "calloc");
  expect_counts(counted([&] {
                  void* p = std::aligned_alloc(64, 128);
                  keep(p);
                  std::free(p);
                }),
                1, 1, "aligned_alloc");
  expect_counts(counted([&] {
                  void* p = nullptr;
                  EXPECT_EQ(posix_memalign(&p, 64, 100), 0);
                  keep(p);
                  std::free(p);
                }),
                1, 1, "posix_memalign");
  expect_counts(counted([&] { std::free(nullptr); }), 0, 0, "free(nullptr)");
  // realloc: at least one allocation (the sanitizer's realloc also frees
  // the old block), and the data moves along
  {
    const AllocationCounter c;
    auto* p = keep(static_cast<char*>(std::malloc(8)));
    ASSERT_NE(p, nullptr);
    p[0] = 'x';
    auto* q = keep(static_cast<char*>(std::realloc(p, 4096)));
    ASSERT_NE(q, nullptr);
    EXPECT_EQ(q[0], 'x');
    EXPECT_GE(c.count(), 2U);
    std::free(q);
    EXPECT_GE(c.deallocations(), 1U);
  }
}

TEST(CountingAlloc, LibraryContainersAreSeen) {
  const AllocationCounter c;
  std::vector<double> v(1000, 1.0);
  std::string s(200, 'a');
  keep(v.data());
  keep(s.data());
  EXPECT_GE(c.count(), 2U);
  EXPECT_EQ(c.deallocations(), 0U);
  v.clear();
  v.shrink_to_fit();
  EXPECT_GE(c.deallocations(), 1U);
  EXPECT_EQ(s.size(), 200U);
}

TEST(CountingAlloc, PauseHidesAndCountersNest) {
  const AllocationCounter outer;
  int* a = keep(new int(1));
  {
    const AllocationCounter inner;
    {
      const AllocationPause pause;
      int* hidden = keep(new int(2));
      delete hidden;
      const std::vector<int> also_hidden(100, 3);
      keep(also_hidden.data());
    }
    EXPECT_EQ(inner.count(), 0U);
    EXPECT_EQ(inner.deallocations(), 0U);
    int* b = keep(new int(4));
    EXPECT_EQ(inner.count(), 1U);
    delete b;
    EXPECT_EQ(inner.deallocations(), 1U);
  }
  delete a;
  EXPECT_EQ(outer.count(), 2U);
  EXPECT_EQ(outer.deallocations(), 2U);
  // the totals only grow
  const AllocCounts before = alloc_counts();
  int* c = keep(new int(5));
  delete c;
  const AllocCounts after = alloc_counts();
  EXPECT_EQ(after.allocations - before.allocations, 1U);
  EXPECT_EQ(after.deallocations - before.deallocations, 1U);
}

}  // namespace
}  // namespace auvplan_test
