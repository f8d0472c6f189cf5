// Fixed-capacity d-ary min-heap with a position index, so that any element
// can have its key changed or be removed in O(log n). Each element carries
// one double of payload (the planner keeps rhs there: a vertex is queued
// exactly when it is inconsistent, so rhs needs no per-cell storage).
//
// Layout (docs/performance.md): 4 children per node; the 16-byte keys in one
// array (the 4 children's keys are adjacent, and the child selection reads
// nothing else), payload and id in a second one. Keys are stored as
// order-preserving integers: the lexicographic (k1, k2) order of doubles is
// the unsigned order of one 128-bit value, compared without a branch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "auvplan/core/arena.h"
#include "auvplan/core/assert.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/heap_keys.h"
#include "auvplan/core/status.h"
#include "auvplan/core/unordered_buckets.h"

namespace auvplan {

class IndexedHeap {
 public:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFU;
  /// Children per node.
  static constexpr std::uint32_t kArity = 4;
  /// The top is always the minimum: no settle() step (BucketQueue has one).
  static constexpr bool kSettles = false;
  /// The unordered phase's bucket heads, then its tails.
  static constexpr std::size_t kRingWords = std::size_t{2} * unordered_detail::kRing;

  /// A queued element as the caller sees it (the heap stores it split up).
  struct Entry {
    Key key;
    double value = 0.0;
    std::uint32_t id = kAbsent;
  };

  /// What travels with a key: the payload and the id (16 bytes, one move).
  struct Cold {
    double value;
    std::uint32_t id;
  };

  static constexpr std::size_t bytes_required(std::uint32_t ids, std::uint32_t capacity) noexcept {
    return arena_bytes_for<std::uint32_t>(ids) +
           arena_bytes_for<heap_detail::KeyBits>(key_slots(capacity)) +
           arena_bytes_for<Cold>(capacity) + arena_bytes_for<std::uint32_t>(kRingWords);
  }

  /// Ids are 0..ids-1; at most `capacity` of them are queued at once.
  [[nodiscard]] Status init(Arena& arena, std::uint32_t ids, std::uint32_t capacity) noexcept {
    if (capacity == 0 || ids == 0) return Status::kInvalidArgument;
    pos_ = arena.take<std::uint32_t>(ids);
    key_ = arena.take<heap_detail::KeyBits>(key_slots(capacity));
    cold_ = arena.take<Cold>(capacity);
    head_ = arena.take<std::uint32_t>(kRingWords);
    if (pos_ == nullptr || key_ == nullptr || cold_ == nullptr || head_ == nullptr) {
      return Status::kCapacityExceeded;
    }
    for (std::uint32_t r = 0; r < unordered_detail::kRing; ++r) head_[r] = kAbsent;
    ids_ = ids;
    capacity_ = capacity;
    for (std::uint32_t i = 0; i < ids; ++i) pos_[i] = kAbsent;
    const heap_detail::KeyBits none = sentinel();
    for (std::uint32_t i = 0; i < key_slots(capacity); ++i) key_[i] = none;
    for (std::uint32_t i = 0; i < capacity; ++i) cold_[i] = Cold{0.0, kAbsent};
    size_ = 0;
    high_water_ = 0;
    return Status::kOk;
  }

  /// Empties the queue. O(size).
  void clear() noexcept {
    const heap_detail::KeyBits none = sentinel();
    for (std::uint32_t i = 0; i < size_; ++i) {
      pos_[cold_[i].id] = kAbsent;
      key_[i] = none;
    }
    size_ = 0;
  }

  [[nodiscard]] bool contains(std::uint32_t id) const noexcept { return pos_[id] != kAbsent; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] std::uint32_t size() const noexcept { return size_; }
  [[nodiscard]] std::uint32_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::uint32_t high_water() const noexcept { return high_water_; }
  void reset_high_water() noexcept { high_water_ = size_; }

  /// Smallest key; {inf, inf} when empty (slot 0 then holds the sentinel). O(1).
  [[nodiscard]] Key top_key() const noexcept { return heap_detail::decode(key_[0]); }
  /// Whether the smallest key is below `k`; false when empty. O(1).
  [[nodiscard]] bool top_below(const Key& k) const noexcept {
    return heap_detail::less(key_[0], heap_detail::encode(k));
  }
  /// Precondition: !empty(). O(1).
  [[nodiscard]] Entry top() const noexcept {
    AUVPLAN_ASSERT(size_ != 0);
    return Entry{heap_detail::decode(key_[0]), cold_[0].value, cold_[0].id};
  }
  /// Payload of a queued id. Precondition: contains(id). O(1).
  [[nodiscard]] double value(std::uint32_t id) const noexcept {
    AUVPLAN_ASSERT(id < ids_ && pos_[id] != kAbsent);
    return cold_[pos_[id]].value;
  }

  /// Heap slot of `id`, or kAbsent: with value_at() and update_at(), one
  /// index lookup serves a read and a write of the same id. O(1).
  [[nodiscard]] std::uint32_t slot(std::uint32_t id) const noexcept {
    AUVPLAN_ASSERT(id < ids_);
    return pos_[id];
  }
  /// Payload in slot `p` (from slot(), != kAbsent, no change since). O(1).
  [[nodiscard]] double value_at(std::uint32_t p) const noexcept { return cold_[p].value; }

  /// push_or_update() for an id whose slot() is `p` (kAbsent: not queued).
  [[nodiscard]] Status update_at(std::uint32_t p, std::uint32_t id, const Key& key,
                                 double value) noexcept {
    AUVPLAN_ASSERT(p == kAbsent || (p < size_ && cold_[p].id == id));
    const heap_detail::KeyBits k = heap_detail::encode(key);
    if (p != kAbsent) {
      const bool up = heap_detail::less(k, key_[p]);
      if (up) {
        sift_up(p, k, Cold{value, id});
      } else {
        sift_down(p, k, Cold{value, id});
      }
      return Status::kOk;
    }
    if (size_ == capacity_) return Status::kCapacityExceeded;
    const std::uint32_t at = size_++;
    sift_up(at, k, Cold{value, id});
    if (size_ > high_water_) high_water_ = size_;
    return Status::kOk;
  }

  /// Removes the top. Precondition: !empty(). O(log n).
  void pop_top() noexcept {
    AUVPLAN_ASSERT(size_ != 0);
    pop();
  }

  /// Removes the entry in the last slot, whichever it is (the others keep
  /// the heap order): how a reset empties the queue without a sift per
  /// entry. Precondition: !empty(). O(1).
  void pop_back() noexcept {
    AUVPLAN_ASSERT(size_ != 0);
    const std::uint32_t last = --size_;
    pos_[cold_[last].id] = kAbsent;
    key_[last] = sentinel();
  }

  /// Inserts or updates `id`. kCapacityExceeded (and no change) when a new
  /// id does not fit. O(log n).
  [[nodiscard]] Status push_or_update(std::uint32_t id, const Key& key, double value) noexcept {
    AUVPLAN_ASSERT(id < ids_);
    return update_at(pos_[id], id, key, value);
  }

  /// Removes `id` if queued. O(log n).
  void remove(std::uint32_t id) noexcept {
    AUVPLAN_ASSERT(id < ids_);
    const std::uint32_t p = pos_[id];
    if (p == kAbsent) return;
    if (p == 0) {
      pop();
      return;
    }
    pos_[id] = kAbsent;
    const std::uint32_t last = --size_;
    const heap_detail::KeyBits k = key_[last];
    key_[last] = sentinel();
    if (p == last) return;
    // cold_[last] stays untouched: both sifts write slots below `last` only
    if (heap_detail::less(k, key_[p])) {
      sift_up(p, k, cold_[last]);
    } else {
      sift_down(p, k, cold_[last]);
    }
  }

  // ---- The unordered phase (unordered_buckets.h) ----------------------
  // While DStarLite's search from scratch sweeps, the queue is unordered k1
  // buckets in these same arrays; order_key_at() and heapify_at() then make
  // it this heap. Every method O(1) unless stated.
  using Buckets = unordered_detail::Buckets<Cold>;
  /// Precondition: empty(). O(kRing).
  void begin_unordered(std::uint64_t bucket) noexcept { buckets().begin(bucket); }
  /// The bucket of k1 clamped into the ring's window.
  [[nodiscard]] std::uint64_t window_bucket(double k1) const noexcept {
    return unordered_detail::window_bucket(k1, front_);
  }
  /// The lowest bucket that may hold an entry.
  [[nodiscard]] std::uint64_t front_bucket() const noexcept { return front_; }
  /// The slot of an entry of the lowest non-empty bucket (which becomes the
  /// front), kAbsent when empty. O(kRing), O(1) amortised over a sweep.
  [[nodiscard]] std::uint32_t unordered_front() noexcept { return buckets().first(); }
  [[nodiscard]] std::uint32_t id_at(std::uint32_t p) const noexcept { return cold_[p].id; }
  /// Inserts `id` (p == kAbsent) into `bucket` (from window_bucket()) or
  /// sets its payload and moves it there; kCapacityExceeded (no change)
  /// when a new id does not fit.
  [[nodiscard]] Status unordered_update_at(std::uint32_t p, std::uint32_t id, std::uint64_t bucket,
                                           double value) noexcept {
    return buckets().update_at(p, id, bucket, value);
  }
  /// Removes the entry in slot `p` (< size()).
  void unordered_erase(std::uint32_t p) noexcept { buckets().erase(p, sentinel()); }
  /// Ordering: begin_ordering(), then every slot below unordered_size()
  /// gets its key (order_key_at, which drops its links), then heapify_at(i)
  /// for each inner node i of unordered_size() entries from the last down
  /// to 0 (O(log n) each). The heap is valid after the last.
  void begin_ordering() noexcept {}
  [[nodiscard]] std::uint32_t unordered_size() const noexcept { return size_; }
  /// Always true: the entry stays in slot p.
  bool order_key_at(std::uint32_t p, const Key& key) noexcept {
    AUVPLAN_ASSERT(p < size_);
    key_[p] = heap_detail::encode(key);
    return true;
  }
  /// Inner nodes (with at least one child) of a heap of `n` entries.
  static constexpr std::uint32_t inner_nodes(std::uint32_t n) noexcept {
    return n < 2U ? 0U : (n - 2U) / kArity + 1U;
  }
  void heapify_at(std::uint32_t i) noexcept {
    AUVPLAN_ASSERT(i < size_);
    const Cold c = cold_[i];  // a copy: the sift overwrites slot i
    sift_down(i, key_[i], c);
  }
  /// After a sweep was abandoned and the queue emptied: nothing to do here
  /// (begin_unordered() resets the ring).
  void forget_unordered() noexcept {}

 private:
  Buckets buckets() noexcept {
    return Buckets{pos_,  key_,        cold_,  head_,    head_ + unordered_detail::kRing,
                   size_, high_water_, front_, capacity_};
  }

  // Key slots: the queue plus kArity - 1 spare ones, so that all kArity
  // children of any inner node can be read. Every slot at or above size_
  // holds the sentinel, the largest key, which never wins against a queued
  // key (a tie goes to the lower slot, and queued slots are lower).
  static constexpr std::uint32_t key_slots(std::uint32_t capacity) noexcept {
    return capacity + kArity - 1U;
  }
  static heap_detail::KeyBits sentinel() noexcept {
    return heap_detail::encode(Key{kInfinity, kInfinity});
  }

  // The child with the smallest key (the lowest slot among ties) of the
  // node whose first child is `c`. A tournament of selects, no branch: which
  // child wins is a coin toss, and a mispredicted branch per level was a
  // third of all mispredictions of the search (callgrind --branch-sim).
  std::uint32_t smallest_child(std::uint32_t c) const noexcept {
    const heap_detail::KeyBits* k = key_ + c;
    const std::size_t a = static_cast<std::size_t>(heap_detail::less(k[1], k[0]));
    const std::size_t b = 2U + static_cast<std::size_t>(heap_detail::less(k[3], k[2]));
    // a select on the index, not on the keys (fewer registers than 128-bit
    // selects; the two keys are reloaded from L1). A multiply: GCC turns a
    // masked select back into a branch.
    const std::size_t take_b = static_cast<std::size_t>(heap_detail::less(k[b], k[a]));
    return c + static_cast<std::uint32_t>(a + (b - a) * take_b);
  }

  void place(std::uint32_t i, heap_detail::KeyBits k, const Cold& c) noexcept {
    key_[i] = k;
    cold_[i] = c;
    pos_[c.id] = i;
  }
  void move(std::uint32_t from, std::uint32_t to) noexcept { place(to, key_[from], cold_[from]); }

  // Removing the top (the hot case): walk the hole down along the smallest
  // children to a leaf, then sift the last element up from there. One
  // selection per level and no compare with the element; the last element
  // usually belongs near the bottom anyway (Floyd's bottom-up variant).
  void pop() noexcept {
    pos_[cold_[0].id] = kAbsent;
    const std::uint32_t last = --size_;
    const heap_detail::KeyBits k = key_[last];
    key_[last] = sentinel();
    if (last == 0) return;
    const Cold c = cold_[last];
    std::uint32_t i = 0;
    for (;;) {
      std::uint32_t child = kArity * i + 1U;
      if (child >= last) break;
      child = smallest_child(child);
      move(child, i);
      i = child;
    }
    sift_up(i, k, c);
  }

  // Puts (k, value, id) into the hole at slot i or above it.
  void sift_up(std::uint32_t i, heap_detail::KeyBits k, const Cold& c) noexcept {
    while (i > 0) {
      const std::uint32_t parent = (i - 1U) / kArity;
      if (!heap_detail::less(k, key_[parent])) break;
      move(parent, i);
      i = parent;
    }
    place(i, k, c);
  }

  // Puts (k, value, id) into the hole at slot i or below it.
  void sift_down(std::uint32_t i, heap_detail::KeyBits k, const Cold& c) noexcept {
    for (;;) {
      std::uint32_t child = kArity * i + 1U;
      if (child >= size_) break;
      child = smallest_child(child);
      if (!heap_detail::less(key_[child], k)) break;
      move(child, i);
      i = child;
    }
    place(i, k, c);
  }

  std::uint32_t* pos_ = nullptr;
  heap_detail::KeyBits* key_ = nullptr;  ///< key_slots(capacity_) slots
  Cold* cold_ = nullptr;                 ///< payload and id, moved with the key
  std::uint32_t* head_ = nullptr;        ///< the unordered phase's bucket heads, then tails
  std::uint64_t front_ = 0;              ///< the unordered phase's lowest bucket
  std::uint32_t ids_ = 0;
  std::uint32_t capacity_ = 0;
  std::uint32_t size_ = 0;
  std::uint32_t high_water_ = 0;
};

}  // namespace auvplan
