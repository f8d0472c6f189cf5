// The unordered phase of D* Lite's queues (IndexedHeap, BucketQueue): while
// a search from scratch sweeps (DStarLite::kSweeps, docs/design.md, "The
// first plan's sweep"), its queue is a set of k1 buckets, each a doubly
// linked first-in first-out list (unsorted), and is ordered into the
// queue's heap when the sweep ends. It lives in the queue's own arrays, so it costs no memory but a
// ring of kRing list heads and tails (2 KiB):
//
// - the position index (id -> slot) and the payload/id array are the
//   heap's, so the queue's slot(), value_at(), contains(), value() and
//   pop_back() keep working;
// - entries fill slots 0..size-1 (a removal moves the last entry into the
//   hole) and every slot above holds the sentinel key, as in the heap, so
//   the ordering is a heapify in place;
// - the key slot of a queued entry holds its bucket number (high half) and
//   its list links (low half: next << 32 | prev).
//
// The ring holds the buckets [front, front + kRing). A bucket number outside
// is clamped into it: an entry in a bucket above its key (below the front)
// is only expanded early, one in a bucket below its key (beyond the ring) is
// re-keyed when its bucket is reached. Neither changes a result: the sweep
// does not rely on the order of its expansions (dstar_lite.h).
#pragma once

#include <cstdint>

#include "auvplan/core/assert.h"
#include "auvplan/core/heap_keys.h"
#include "auvplan/core/status.h"

namespace auvplan {

namespace unordered_detail {

inline constexpr std::uint32_t kAbsent = 0xFFFFFFFFU;
/// Ring slots: buckets [front, front + kRing) are distinct lists.
inline constexpr std::uint32_t kRing = 256;
/// Buckets per unit of k1: a move costs at least 1, so the keys of a
/// plain search span about 2 sqrt 3 units = 56 buckets.
inline constexpr double kBucketsPerUnit = 16.0;

/// The bucket number of a key's k1 (>= 0; huge, inf and NaN go to 2^62),
/// not clamped. O(1).
inline std::uint64_t bucket_of(double k1) noexcept {
  const double scaled = k1 * kBucketsPerUnit;
  return scaled < 0x1p62 ? static_cast<std::uint64_t>(scaled) : (1ULL << 62U);
}

/// bucket_of(k1) clamped into the ring's window [front, front + kRing). O(1).
inline std::uint64_t window_bucket(double k1, std::uint64_t front) noexcept {
  const std::uint64_t b = bucket_of(k1);
  const std::uint64_t last = front + (kRing - 1U);
  return b < front ? front : (b > last ? last : b);
}

/// The operations, on a queue's arrays. `Cold` has `value` and `id`
/// first. Every method O(1) unless stated.
template <class Cold>
struct Buckets {
  std::uint32_t* pos;
  heap_detail::KeyBits* key;
  Cold* cold;
  std::uint32_t* head;  ///< kRing list heads
  std::uint32_t* tail;  ///< kRing list tails (a bucket is a FIFO)
  std::uint32_t& size;
  std::uint32_t& high_water;
  std::uint64_t& front;
  std::uint32_t capacity;

  /// Empty ring, front at `bucket`. O(kRing).
  void begin(std::uint64_t bucket) noexcept {
    AUVPLAN_ASSERT(size == 0);
    for (std::uint32_t r = 0; r < kRing; ++r) {
      head[r] = kAbsent;
      tail[r] = kAbsent;
    }
    front = bucket;
  }
  /// O(kRing): the front only advances, O(1) amortised over a sweep.
  [[nodiscard]] std::uint32_t first() noexcept {
    if (size == 0) return kAbsent;
    for (;;) {
      const std::uint32_t h = head[front & (kRing - 1U)];
      if (h != kAbsent) return h;
      ++front;
    }
  }
  [[nodiscard]] std::uint64_t bucket_at(std::uint32_t p) const noexcept {
    return heap_detail::high_bits(key[p]);
  }
  [[nodiscard]] Status update_at(std::uint32_t p, std::uint32_t id, std::uint64_t bucket,
                                 double value) noexcept {
    if (p == kAbsent) {
      if (size == capacity) return Status::kCapacityExceeded;
      p = size++;
      if (size > high_water) high_water = size;
      cold[p].value = value;
      cold[p].id = id;
      pos[id] = p;
      link(p, bucket);
      return Status::kOk;
    }
    AUVPLAN_ASSERT(p < size && cold[p].id == id);
    cold[p].value = value;
    if (bucket_at(p) != bucket) {
      unlink(p);
      link(p, bucket);
    }
    return Status::kOk;
  }
  void erase(std::uint32_t p, heap_detail::KeyBits sentinel) noexcept {
    AUVPLAN_ASSERT(p < size);
    unlink(p);
    pos[cold[p].id] = kAbsent;
    const std::uint32_t last = --size;
    if (p != last) {  // the last entry fills the hole; its neighbours follow
      key[p] = key[last];
      cold[p] = cold[last];
      pos[cold[p].id] = p;
      const std::uint32_t next = next_of(p);
      const std::uint32_t prev = prev_of(p);
      const std::uint32_t r = static_cast<std::uint32_t>(bucket_at(p)) & (kRing - 1U);
      if (prev != kAbsent) {
        set_links(prev, p, prev_of(prev));
      } else {
        head[r] = p;
      }
      if (next != kAbsent) {
        set_links(next, next_of(next), p);
      } else {
        tail[r] = p;
      }
    }
    key[last] = sentinel;
  }

 private:
  std::uint32_t next_of(std::uint32_t p) const noexcept {
    return static_cast<std::uint32_t>(heap_detail::low_bits(key[p]) >> 32U);
  }
  std::uint32_t prev_of(std::uint32_t p) const noexcept {
    return static_cast<std::uint32_t>(heap_detail::low_bits(key[p]));
  }
  void set_links(std::uint32_t p, std::uint32_t next, std::uint32_t prev) noexcept {
    key[p] = heap_detail::make_bits(bucket_at(p), (static_cast<std::uint64_t>(next) << 32U) | prev);
  }
  // Appends p to its bucket's list (first in, first out: on a plateau of
  // equal keys, open water, the oldest entries, nearer the goal, go first,
  // so fewer states are settled before their best value reaches them; last
  // in, first out was 10 % faster on the bench maps but settled states
  // again and again on open water).
  void link(std::uint32_t p, std::uint64_t bucket) noexcept {
    const std::uint32_t r = static_cast<std::uint32_t>(bucket) & (kRing - 1U);
    const std::uint32_t old = tail[r];
    key[p] = heap_detail::make_bits(bucket, (static_cast<std::uint64_t>(kAbsent) << 32U) | old);
    if (old != kAbsent) {
      set_links(old, p, prev_of(old));
    } else {
      head[r] = p;
    }
    tail[r] = p;
  }
  void unlink(std::uint32_t p) noexcept {
    const std::uint32_t next = next_of(p);
    const std::uint32_t prev = prev_of(p);
    const std::uint32_t r = static_cast<std::uint32_t>(bucket_at(p)) & (kRing - 1U);
    if (prev != kAbsent) {
      set_links(prev, next, prev_of(prev));
    } else {
      head[r] = next;
    }
    if (next != kAbsent) {
      set_links(next, next_of(next), prev);
    } else {
      tail[r] = prev;
    }
  }
};

}  // namespace unordered_detail

}  // namespace auvplan
