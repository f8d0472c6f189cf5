// The counting allocator of counting_alloc.h. One translation unit on
// purpose: a test that uses the counters pulls this object out of the
// static library, and with it every replacement below.
#include "counting_alloc.h"

#if defined(__GLIBC__) || defined(__linux__)
#include <execinfo.h>
#include <unistd.h>
#define AUVPLAN_TEST_HAVE_BACKTRACE 1
#endif

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define AUVPLAN_TEST_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define AUVPLAN_TEST_SANITIZER_ALLOCATOR 1
#endif
#endif

namespace {

std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_deallocations{0};
std::atomic<int> g_paused{0};    // AllocationPause depth
std::atomic<int> g_watchers{0};  // live AllocationCounters (for the trace)

// AUVPLAN_ALLOC_TRACE=1: a backtrace per allocation counted while an
// AllocationCounter is alive. backtrace() may allocate on its first call;
// the flag keeps that from recursing.
void trace() noexcept {
#ifdef AUVPLAN_TEST_HAVE_BACKTRACE
  if (g_watchers.load(std::memory_order_relaxed) == 0) return;
  static const bool on = std::getenv("AUVPLAN_ALLOC_TRACE") != nullptr;
  static thread_local bool in_trace = false;
  if (!on || in_trace) return;
  in_trace = true;
  void* frames[32];
  const int n = backtrace(frames, 32);
  backtrace_symbols_fd(frames, n, STDERR_FILENO);
  (void)!write(STDERR_FILENO, "----\n", 5);
  in_trace = false;
#endif
}

void note_alloc() noexcept {
  if (g_paused.load(std::memory_order_relaxed) != 0) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  trace();
}

void note_free(const volatile void* p) noexcept {
  if (p == nullptr || g_paused.load(std::memory_order_relaxed) != 0) return;
  g_deallocations.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

#if defined(AUVPLAN_TEST_SANITIZER_ALLOCATOR)

// The sanitizer allocator serves malloc, operator new and the rest, and
// calls these hooks for each of them (sanitizer/allocator_interface.h,
// which GCC does not install; the runtime exports the function).
extern "C" int __sanitizer_install_malloc_and_free_hooks(  // NOLINT(bugprone-reserved-identifier)
    void (*malloc_hook)(const volatile void*, std::size_t),
    void (*free_hook)(const volatile void*));

namespace {
void malloc_hook(const volatile void* /*p*/, std::size_t /*size*/) { note_alloc(); }
void free_hook(const volatile void* p) { note_free(p); }
const bool g_hooked = __sanitizer_install_malloc_and_free_hooks(malloc_hook, free_hook) != 0;
constexpr bool kCountsMalloc = true;
constexpr const char* kMethod = "sanitizer hooks";
}  // namespace

#else  // replace the allocation functions

#if defined(__GLIBC__)
extern "C" {
// glibc's own allocator under its internal names.
void* __libc_malloc(std::size_t size);                       // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t n, std::size_t size);        // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void* p, std::size_t size);             // NOLINT(bugprone-reserved-identifier)
void __libc_free(void* p);                                   // NOLINT(bugprone-reserved-identifier)
void* __libc_memalign(std::size_t align, std::size_t size);  // NOLINT(bugprone-reserved-identifier)

void* malloc(std::size_t size) noexcept {
  note_alloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  note_alloc();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  note_alloc();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept {
  note_free(p);
  __libc_free(p);
}
void* memalign(std::size_t align, std::size_t size) noexcept {
  note_alloc();
  return __libc_memalign(align, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) noexcept {
  note_alloc();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) noexcept {
  note_alloc();
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}  // extern "C"

namespace {
constexpr bool kCountsMalloc = true;
constexpr const char* kMethod = "glibc";
void* raw_alloc(std::size_t n) noexcept { return __libc_malloc(n); }
void* raw_aligned(std::size_t n, std::size_t align) noexcept { return __libc_memalign(align, n); }
void raw_free(void* p) noexcept { __libc_free(p); }
}  // namespace

#else  // some other C library: operator new / delete only

namespace {
constexpr bool kCountsMalloc = false;
constexpr const char* kMethod = "operator new only";
void* raw_alloc(std::size_t n) noexcept { return std::malloc(n); }
void* raw_aligned(std::size_t n, std::size_t align) noexcept {
  return std::aligned_alloc(align, (n + align - 1) / align * align);
}
void raw_free(void* p) noexcept { std::free(p); }
}  // namespace

#endif

namespace {
void* counted(std::size_t n) noexcept {
  note_alloc();
  return raw_alloc(n == 0 ? 1 : n);
}
void* counted_aligned(std::size_t n, std::align_val_t align) noexcept {
  note_alloc();
  return raw_aligned(n == 0 ? 1 : n, static_cast<std::size_t>(align));
}
void release(void* p) noexcept {
  note_free(p);
  raw_free(p);
}
void* or_throw(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

// Every replaceable global allocation and deallocation function (C++17).
void* operator new(std::size_t n) { return or_throw(counted(n)); }
void* operator new[](std::size_t n) { return or_throw(counted(n)); }
void* operator new(std::size_t n, const std::nothrow_t& /*tag*/) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t& /*tag*/) noexcept { return counted(n); }
void* operator new(std::size_t n, std::align_val_t a) { return or_throw(counted_aligned(n, a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return or_throw(counted_aligned(n, a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t& /*tag*/) noexcept {
  return counted_aligned(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& /*tag*/) noexcept {
  return counted_aligned(n, a);
}
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t& /*tag*/) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t& /*tag*/) noexcept { release(p); }
void operator delete(void* p, std::size_t /*n*/) noexcept { release(p); }
void operator delete[](void* p, std::size_t /*n*/) noexcept { release(p); }
void operator delete(void* p, std::align_val_t /*a*/) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t /*a*/) noexcept { release(p); }
void operator delete(void* p, std::size_t /*n*/, std::align_val_t /*a*/) noexcept { release(p); }
void operator delete[](void* p, std::size_t /*n*/, std::align_val_t /*a*/) noexcept { release(p); }
void operator delete(void* p, std::align_val_t /*a*/, const std::nothrow_t& /*tag*/) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t /*a*/, const std::nothrow_t& /*tag*/) noexcept {
  release(p);
}

#endif  // AUVPLAN_TEST_SANITIZER_ALLOCATOR

namespace auvplan_test {

AllocCounts alloc_counts() noexcept {
#if defined(AUVPLAN_TEST_SANITIZER_ALLOCATOR)
  (void)g_hooked;
#endif
  AllocCounts c;
  c.allocations = g_allocations.load(std::memory_order_relaxed);
  c.deallocations = g_deallocations.load(std::memory_order_relaxed);
  return c;
}

bool alloc_counts_malloc() noexcept { return kCountsMalloc; }
const char* alloc_counting_method() noexcept { return kMethod; }

AllocationCounter::AllocationCounter() noexcept : start_(alloc_counts()) {
  g_watchers.fetch_add(1, std::memory_order_relaxed);
}
AllocationCounter::~AllocationCounter() { g_watchers.fetch_sub(1, std::memory_order_relaxed); }
std::uint64_t AllocationCounter::count() const noexcept {
  return alloc_counts().allocations - start_.allocations;
}
std::uint64_t AllocationCounter::deallocations() const noexcept {
  return alloc_counts().deallocations - start_.deallocations;
}

AllocationPause::AllocationPause() noexcept { g_paused.fetch_add(1, std::memory_order_relaxed); }
AllocationPause::~AllocationPause() { g_paused.fetch_sub(1, std::memory_order_relaxed); }

}  // namespace auvplan_test
