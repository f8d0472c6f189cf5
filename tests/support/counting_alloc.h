// Counting allocator for the "no allocation after start-up" tests (one
// copy for all of them: CMake target auvplan_test_counting_alloc).
//
// Linking the library replaces the global allocation functions of the test
// executable and counts every allocation and deallocation:
//  - plain glibc build: every replaceable operator new / delete (C++17
//    list) and malloc, calloc, realloc, free, memalign, aligned_alloc and
//    posix_memalign are replaced (forwarded to glibc's __libc_* functions);
//  - AddressSanitizer build (which owns malloc and operator new): nothing is
//    replaced; the sanitizer's allocator hooks count every malloc-family and
//    operator new call, and ASan keeps checking all of them;
//  - any other C library: operator new / delete only (forwarded to
//    std::malloc / std::free), see alloc_counts_malloc().
// Counting is always on, except inside an AllocationPause; the test reads
// the totals before and after the section under test. Nothing here
// allocates. AUVPLAN_ALLOC_TRACE=1 in the environment prints a backtrace of
// each allocation counted while an AllocationCounter is alive.
#pragma once

#include <cstdint>

namespace auvplan_test {

struct AllocCounts {
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;  ///< free(nullptr) / delete nullptr not counted
};

/// Totals since start-up (paused stretches left out). Thread-safe.
AllocCounts alloc_counts() noexcept;

/// Whether the malloc family is counted in this build (glibc or ASan);
/// operator new / delete always are.
bool alloc_counts_malloc() noexcept;

/// How this build counts: "glibc", "sanitizer hooks" or "operator new only".
const char* alloc_counting_method() noexcept;

/// Counts the allocations from its construction on (nestable).
class AllocationCounter {
 public:
  AllocationCounter() noexcept;
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations since construction.
  [[nodiscard]] std::uint64_t count() const noexcept;
  /// Deallocations since construction.
  [[nodiscard]] std::uint64_t deallocations() const noexcept;

 private:
  AllocCounts start_;
};

/// Stops counting while alive (the test's own bookkeeping, e.g. a reference
/// Dijkstra with std::vector, inside an AllocationCounter's scope). It stops
/// counting for every thread: single-threaded tests only.
class AllocationPause {
 public:
  AllocationPause() noexcept;
  ~AllocationPause();
  AllocationPause(const AllocationPause&) = delete;
  AllocationPause& operator=(const AllocationPause&) = delete;
};

}  // namespace auvplan_test
