// The D* Lite priority queue: an exact min-queue on (k1, k2) keys, with the
// interface of IndexedHeap (position index, one double of payload per
// entry, update and removal by id), built as a 4-ary heap plus a ring of
// k1 buckets in front of it (docs/performance.md, "The priority queue").
//
// k1 is cut into buckets of width 1 / bucket_scale (a power of two, so the
// bucket index of a key is exact arithmetic and the same on every target).
// Let `cur` be the bucket of the last minimum. An entry whose bucket lies in
// the window (cur, cur + kBuckets) waits, unsorted, in a doubly linked list
// of its ring slot: insertion, a key change inside the window and removal
// are O(1) with no comparison. Every other entry (the current bucket,
// entries below it, and the far ones above the window) is in the heap,
// which is exact. So D* Lite's non-monotone keys (k_m after a move, cost
// decreases after a change, a re-keyed top) simply land in the heap.
//
// The top of the heap is the minimum of the whole queue once no list holds
// a bucket at or below the top's bucket: a list bucket above it holds only
// larger k1s. settle() restores that by moving the lowest list bucket into
// the heap, a bounded number of entries per call (so a caller with a work
// budget can slice it); top(), top_key(), top_below() and pop_top() need a
// settled queue.
//
// Memory, one array of slots for both parts: the heap fills slots upwards
// from 0, the lists take slots downwards from the top, and an entry leaving
// a list is replaced by the lowest list entry, so the free slots stay one
// gap between the two. The gap is always at least kArity - 1 slots wide and
// holds the sentinel key, so the heap's branch-free child selection never
// reads a list entry. The lists hold at most half the entries (the rest
// go to the heap), so their back links cost 2 bytes per entry: 34 bytes
// per entry (IndexedHeap: 32) plus 4 per ring slot.
#pragma once

#include <cstddef>
#include <cstdint>

#include "auvplan/core/arena.h"
#include "auvplan/core/assert.h"
#include "auvplan/core/indexed_heap.h"
#include "auvplan/core/status.h"
#include "auvplan/core/unordered_buckets.h"

namespace auvplan {

class BucketQueue {
 public:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFU;
  /// Children per heap node.
  static constexpr std::uint32_t kArity = 4;
  /// Ring slots (k1 buckets waiting in lists); a power of two.
  static constexpr std::uint32_t kBuckets = 256;
  /// Buckets per unit of k1 unless init() is told otherwise.
  static constexpr std::uint32_t kDefaultBucketScale = 64;
  /// top() is the minimum only after settle().
  static constexpr bool kSettles = true;

  using Entry = IndexedHeap::Entry;

  /// Payload, id and the list link (unused in the heap), moved together.
  struct Cold {
    double value;
    std::uint32_t id;
    std::uint32_t next;
  };

  static constexpr std::size_t bytes_required(std::uint32_t ids, std::uint32_t capacity) noexcept {
    return arena_bytes_for<std::uint32_t>(ids) +
           arena_bytes_for<heap_detail::KeyBits>(slots(capacity)) +
           arena_bytes_for<Cold>(slots(capacity)) +
           arena_bytes_for<std::uint32_t>(list_cap(capacity)) +
           arena_bytes_for<std::uint32_t>(kBuckets) + arena_bytes_for<std::uint32_t>(kBuckets);
  }

  /// Ids are 0..ids-1; at most `capacity` of them are queued at once.
  /// `bucket_scale` (buckets per unit of k1) must be a power of two in
  /// [1, 2^20]: it only changes speed, never the order. O(ids + capacity).
  [[nodiscard]] Status init(Arena& arena, std::uint32_t ids, std::uint32_t capacity,
                            std::uint32_t bucket_scale = kDefaultBucketScale) noexcept {
    if (capacity == 0 || ids == 0 || capacity > kMaxCapacity) return Status::kInvalidArgument;
    if (bucket_scale == 0 || bucket_scale > (1U << 20U) ||
        (bucket_scale & (bucket_scale - 1U)) != 0U) {
      return Status::kInvalidArgument;
    }
    pos_ = arena.take<std::uint32_t>(ids);
    key_ = arena.take<heap_detail::KeyBits>(slots(capacity));
    cold_ = arena.take<Cold>(slots(capacity));
    prev_ = arena.take<std::uint32_t>(list_cap(capacity));
    head_ = arena.take<std::uint32_t>(kBuckets);
    tail_ = arena.take<std::uint32_t>(kBuckets);
    if (pos_ == nullptr || key_ == nullptr || cold_ == nullptr || prev_ == nullptr ||
        head_ == nullptr || tail_ == nullptr) {
      return Status::kCapacityExceeded;
    }
    ids_ = ids;
    capacity_ = capacity;
    slots_ = slots(capacity);
    list_cap_ = list_cap(capacity);
    scale_ = static_cast<double>(bucket_scale);
    for (std::uint32_t i = 0; i < ids; ++i) pos_[i] = kAbsent;
    const heap_detail::KeyBits none = sentinel();
    for (std::uint32_t i = 0; i < slots(capacity); ++i) {
      key_[i] = none;
      cold_[i] = Cold{0.0, kAbsent, kAbsent};
    }
    for (std::uint32_t i = 0; i < list_cap(capacity); ++i) prev_[i] = kAbsent;
    for (std::uint32_t j = 0; j < kBuckets; ++j) head_[j] = kAbsent;
    for (std::uint64_t& w : bits_) w = 0;
    heap_size_ = 0;
    list_size_ = 0;
    cur_ = 0;
    set_first(kNoList);
    high_water_ = 0;
    return Status::kOk;
  }

  /// Empties the queue. O(size).
  void clear() noexcept {
    while (!empty()) pop_back();
  }

  [[nodiscard]] bool contains(std::uint32_t id) const noexcept { return pos_[id] != kAbsent; }
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  [[nodiscard]] std::uint32_t size() const noexcept { return heap_size_ + list_size_; }
  [[nodiscard]] std::uint32_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] std::uint32_t high_water() const noexcept { return high_water_; }
  void reset_high_water() noexcept { high_water_ = size(); }
  /// Entries in the heap part (the rest wait in bucket lists). O(1).
  [[nodiscard]] std::uint32_t heap_size() const noexcept { return heap_size_; }

  /// Moves list buckets into the heap until its top is the smallest key of
  /// the queue, at most `moves` entries (decremented per entry moved).
  /// True when settled (also when empty). O(kBuckets / 64 + moves * log n).
  [[nodiscard]] bool settle(std::uint64_t& moves) noexcept {
    if (heap_detail::high_bits(key_[0]) < limit_) return true;  // below every list bucket
    for (;;) {
      if (list_size_ == 0) {
        if (heap_size_ != 0) cur_ = bucket_of_top();
        set_first(kNoList);
        return true;
      }
      const std::uint64_t first = first_list_bucket();
      set_first(first);
      if (heap_size_ != 0) {
        const std::uint64_t top = bucket_of_top();
        if (top < first) {
          if (top > cur_) cur_ = top;
          return true;
        }
      }
      const std::uint32_t j = ring(first);
      while (head_[j] != kAbsent) {
        if (moves == 0) return false;
        --moves;
        to_heap(head_[j]);
      }
      cur_ = first;
    }
  }
  /// Whether top() is the minimum. O(kBuckets / 64).
  [[nodiscard]] bool settled() const noexcept {
    if (list_size_ == 0) return true;
    return heap_size_ != 0 && bucket_of_top() < first_list_bucket();
  }

  /// Smallest key; {inf, inf} when empty. Settled queue. O(1).
  [[nodiscard]] Key top_key() const noexcept { return heap_detail::decode(key_[0]); }
  /// Whether the smallest key is below `k`; false when empty. Settled. O(1).
  [[nodiscard]] bool top_below(const Key& k) const noexcept {
    return heap_detail::less(key_[0], heap_detail::encode(k));
  }
  /// Precondition: !empty(), settled. O(1).
  [[nodiscard]] Entry top() const noexcept {
    AUVPLAN_ASSERT(heap_size_ != 0);
    return Entry{heap_detail::decode(key_[0]), cold_[0].value, cold_[0].id};
  }
  /// Payload of a queued id. Precondition: contains(id). O(1).
  [[nodiscard]] double value(std::uint32_t id) const noexcept {
    AUVPLAN_ASSERT(id < ids_ && pos_[id] != kAbsent);
    return cold_[pos_[id]].value;
  }

  /// Slot of `id`, or kAbsent: with value_at() and update_at(), one index
  /// lookup serves a read and a write of the same id. O(1).
  [[nodiscard]] std::uint32_t slot(std::uint32_t id) const noexcept {
    AUVPLAN_ASSERT(id < ids_);
    return pos_[id];
  }
  /// Payload in slot `p` (from slot(), != kAbsent, no change since). O(1).
  [[nodiscard]] double value_at(std::uint32_t p) const noexcept { return cold_[p].value; }

  /// push_or_update() for an id whose slot() is `p` (kAbsent: not queued).
  /// O(log n); O(1) when the key lands in the window.
  [[nodiscard]] Status update_at(std::uint32_t p, std::uint32_t id, const Key& key,
                                 double value) noexcept {
    AUVPLAN_ASSERT(p == kAbsent || (p < slots_ && cold_[p].id == id));
    const heap_detail::KeyBits k = heap_detail::encode(key);
    if (p < heap_size_) {
      if (heap_detail::less(k, key_[p])) {
        sift_up(p, k, Cold{value, id, kAbsent});
      } else {
        sift_down(p, k, Cold{value, id, kAbsent});
      }
      return Status::kOk;
    }
    const std::uint64_t b = bucket_of(key.k1);
    // no list to keep in the window: it may move to the minimum (also down)
    if (list_size_ == 0) cur_ = heap_size_ != 0 ? bucket_of_top() : b;
    const bool waits = b - cur_ - 1U < kBuckets - 1U;  // cur < b < cur + kBuckets
    if (p != kAbsent) {
      // in a list
      if (waits) {
        unlink(p);
        key_[p] = k;
        cold_[p].value = value;
        link(p, b);
      } else {
        erase_listed(p);
        heap_push(k, Cold{value, id, kAbsent});
      }
      return Status::kOk;
    }
    if (size() == capacity_) return Status::kCapacityExceeded;
    if (waits && list_size_ < list_cap_) {
      const std::uint32_t at = slots_ - ++list_size_;
      key_[at] = k;
      cold_[at] = Cold{value, id, kAbsent};
      pos_[id] = at;
      link(at, b);
    } else {
      heap_push(k, Cold{value, id, kAbsent});
    }
    if (size() > high_water_) high_water_ = size();
    return Status::kOk;
  }

  /// Removes the top. Precondition: !empty(), settled. O(log n).
  void pop_top() noexcept {
    AUVPLAN_ASSERT(heap_size_ != 0);
    pop();
  }

  /// Removes one entry, whichever is cheapest (the others keep their
  /// order): how a reset empties the queue. Precondition: !empty(). O(1).
  void pop_back() noexcept {
    AUVPLAN_ASSERT(!empty());
    if (list_size_ != 0) {
      erase_listed(slots_ - list_size_);
      return;
    }
    const std::uint32_t last = --heap_size_;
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
    if (p >= heap_size_) {
      erase_listed(p);
      return;
    }
    if (p == 0) {
      pop();
      return;
    }
    pos_[id] = kAbsent;
    const std::uint32_t last = --heap_size_;
    const heap_detail::KeyBits k = key_[last];
    key_[last] = sentinel();
    if (p == last) return;
    if (heap_detail::less(k, key_[p])) {
      sift_up(p, k, cold_[last]);
    } else {
      sift_down(p, k, cold_[last]);
    }
  }

  // ---- The unordered phase (unordered_buckets.h) ----------------------
  // While DStarLite's search from scratch sweeps, the queue is unordered k1
  // buckets in the heap part's slots (the lists are empty, the ring heads
  // serve the buckets); order_key_at() and heapify_at() then make all of
  // it the heap part (begin_ordering() takes the ring back for the lists). The same
  // methods as IndexedHeap's, every one O(1) unless stated.
  using Buckets = unordered_detail::Buckets<Cold>;
  /// Precondition: empty(). O(kBuckets).
  void begin_unordered(std::uint64_t bucket) noexcept { buckets().begin(bucket); }
  [[nodiscard]] std::uint64_t window_bucket(double k1) const noexcept {
    return unordered_detail::window_bucket(k1, front_);
  }
  [[nodiscard]] std::uint64_t front_bucket() const noexcept { return front_; }
  /// O(kBuckets), O(1) amortised over a sweep.
  [[nodiscard]] std::uint32_t unordered_front() noexcept { return buckets().first(); }
  [[nodiscard]] std::uint32_t id_at(std::uint32_t p) const noexcept { return cold_[p].id; }
  [[nodiscard]] Status unordered_update_at(std::uint32_t p, std::uint32_t id, std::uint64_t bucket,
                                           double value) noexcept {
    return buckets().update_at(p, id, bucket, value);
  }
  void unordered_erase(std::uint32_t p) noexcept { buckets().erase(p, sentinel()); }
  /// Ordering (IndexedHeap's steps): begin_ordering() empties the ring and
  /// puts cur at the sweep's front; order_key_at(p, key) then lists an
  /// entry whose bucket is in the window (the last unkeyed entry fills slot
  /// p, and it returns false) or keeps it in slot p for the heap part
  /// (true); heapify_at() orders the heap part.
  /// O(kBuckets) / O(1) / O(log n) / O(1).
  void begin_ordering() noexcept {
    for (std::uint32_t j = 0; j < kBuckets; ++j) head_[j] = kAbsent;
    list_size_ = 0;
    set_first(kNoList);
    cur_ = bucket_of(static_cast<double>(front_) / unordered_detail::kBucketsPerUnit);
  }
  [[nodiscard]] std::uint32_t unordered_size() const noexcept { return heap_size_; }
  bool order_key_at(std::uint32_t p, const Key& key) noexcept {
    AUVPLAN_ASSERT(p < heap_size_);
    const heap_detail::KeyBits k = heap_detail::encode(key);
    const std::uint64_t b = bucket_of(key.k1);
    const bool waits = b - cur_ - 1U < kBuckets - 1U;  // cur < b < cur + kBuckets
    if (!waits || list_size_ == list_cap_) {
      key_[p] = k;
      return true;
    }
    const Cold c = cold_[p];
    const std::uint32_t last = --heap_size_;
    if (p != last) {
      key_[p] = key_[last];
      cold_[p] = cold_[last];
      pos_[cold_[p].id] = p;
    }
    key_[last] = sentinel();
    const std::uint32_t at = slots_ - ++list_size_;
    key_[at] = k;
    cold_[at] = c;
    pos_[c.id] = at;
    link(at, b);
    return false;
  }
  static constexpr std::uint32_t inner_nodes(std::uint32_t n) noexcept {
    return n < 2U ? 0U : (n - 2U) / kArity + 1U;
  }
  void heapify_at(std::uint32_t i) noexcept {
    AUVPLAN_ASSERT(i < heap_size_);
    const Cold c = cold_[i];  // a copy: the sift overwrites slot i
    sift_down(i, key_[i], c);
  }
  /// After a sweep was abandoned and the queue emptied: the ring heads are
  /// the lists' again. O(kBuckets).
  void forget_unordered() noexcept {
    AUVPLAN_ASSERT(empty());
    for (std::uint32_t j = 0; j < kBuckets; ++j) head_[j] = kAbsent;
    for (std::uint64_t& w : bits_) w = 0;
    cur_ = 0;
    set_first(kNoList);
  }

 private:
  Buckets buckets() noexcept {
    static_assert(unordered_detail::kRing == kBuckets, "the ring heads serve both");
    return Buckets{pos_, key_, cold_, head_, tail_, heap_size_, high_water_, front_, capacity_};
  }

  // Slots: the capacity plus kArity - 1 spare ones, so that the gap between
  // the heap and the lists is never narrower than kArity - 1 (the children
  // of the last inner node can be read).
  static constexpr std::uint32_t slots(std::uint32_t capacity) noexcept {
    return capacity + kArity - 1U;
  }
  // prev() of a list's first entry: kHeadTag + its ring slot.
  // Entries the lists may hold (the rest go to the heap): half the queue,
  // so that the links cost 2 bytes per entry, not 4.
  static constexpr std::uint32_t list_cap(std::uint32_t capacity) noexcept {
    return capacity / 2U != 0 ? capacity / 2U : 1U;
  }
  // The list link of a slot: list slots are the top list_cap_ ones.
  std::uint32_t& prev(std::uint32_t slot) noexcept { return prev_[slots_ - 1U - slot]; }

  static constexpr std::uint32_t kHeadTag = 0xFFFFFFFFU - kBuckets;
  static constexpr std::uint32_t kMaxCapacity = kHeadTag - kArity;
  static constexpr std::uint32_t kWords = kBuckets / 64U;
  // Largest bucket index (keys above share it; so do inf and huge k1s).
  static constexpr std::uint64_t kTopBucket = 1ULL << 52U;

  static constexpr std::uint64_t kNoList = ~0ULL;

  // first_ becomes `b`, a lower bound of the lowest listed bucket; limit_ is
  // the k1 (as order bits) where bucket b begins: a top below it is the
  // minimum. b <= kTopBucket < 2^53, so b / scale_ is exact.
  void set_first(std::uint64_t b) noexcept {
    first_ = b;
    limit_ = b == kNoList ? ~0ULL : heap_detail::order_bits(static_cast<double>(b) / scale_);
  }

  static heap_detail::KeyBits sentinel() noexcept {
    return heap_detail::encode(Key{kInfinity, kInfinity});
  }

  // Monotone in k1 (a power-of-two scale is exact, truncation and the
  // clamps keep the order), so a lower bucket never holds a larger k1.
  std::uint64_t bucket_of(double k1) const noexcept {
    double x = k1 * scale_;
    x = x > 0.0 ? x : 0.0;
    x = x < static_cast<double>(kTopBucket) ? x : static_cast<double>(kTopBucket);
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(x));
  }
  std::uint64_t bucket_of_top() const noexcept {
    return bucket_of(heap_detail::decode(key_[0]).k1);
  }
  static std::uint32_t ring(std::uint64_t b) noexcept {
    return static_cast<std::uint32_t>(b) & (kBuckets - 1U);
  }

  // The lowest bucket index that a list holds. Precondition: list_size_ != 0.
  std::uint64_t first_list_bucket() const noexcept {
    const std::uint32_t s = ring(cur_ + 1U);
    std::uint32_t w = s >> 6U;
    std::uint64_t word = bits_[w] & (~0ULL << (s & 63U));
    for (std::uint32_t n = 0; word == 0U && n < kWords; ++n) {
      w = (w + 1U) & (kWords - 1U);
      word = bits_[w];
    }
    AUVPLAN_ASSERT(word != 0U);
    const std::uint32_t j = w * 64U + static_cast<std::uint32_t>(__builtin_ctzll(word));
    return cur_ + 1U + ((j - s) & (kBuckets - 1U));
  }

  void link(std::uint32_t at, std::uint64_t b) noexcept {
    if (b < first_) set_first(b);
    const std::uint32_t j = ring(b);
    const std::uint32_t n = head_[j];
    cold_[at].next = n;
    prev(at) = kHeadTag + j;
    if (n != kAbsent) {
      prev(n) = at;
    } else {
      bits_[j >> 6U] |= 1ULL << (j & 63U);
    }
    head_[j] = at;
  }
  void unlink(std::uint32_t at) noexcept {
    const std::uint32_t p = prev(at);
    const std::uint32_t n = cold_[at].next;
    if (p >= kHeadTag) {
      const std::uint32_t j = p - kHeadTag;
      head_[j] = n;
      if (n == kAbsent) bits_[j >> 6U] &= ~(1ULL << (j & 63U));
    } else {
      cold_[p].next = n;
    }
    if (n != kAbsent) prev(n) = p;
  }
  // Takes the listed entry at slot `at` out of the queue; the lowest list
  // entry moves into its slot.
  void erase_listed(std::uint32_t at) noexcept {
    unlink(at);
    pos_[cold_[at].id] = kAbsent;
    const std::uint32_t low = slots_ - list_size_--;
    if (at != low) {
      key_[at] = key_[low];
      cold_[at] = cold_[low];
      const std::uint32_t p = prev(low);
      const std::uint32_t n = cold_[low].next;
      prev(at) = p;
      if (p >= kHeadTag) {
        head_[p - kHeadTag] = at;
      } else {
        cold_[p].next = at;
      }
      if (n != kAbsent) prev(n) = at;
      pos_[cold_[at].id] = at;
    }
    key_[low] = sentinel();
  }
  // A listed entry joins the heap (settle()).
  void to_heap(std::uint32_t at) noexcept {
    const heap_detail::KeyBits k = key_[at];
    const Cold c = cold_[at];
    erase_listed(at);
    heap_push(k, c);
  }
  void heap_push(heap_detail::KeyBits k, const Cold& c) noexcept { sift_up(heap_size_++, k, c); }

  // The child with the smallest key (the lowest slot among ties) of the
  // node whose first child is `c`, without a branch (IndexedHeap).
  std::uint32_t smallest_child(std::uint32_t c) const noexcept {
    const heap_detail::KeyBits* k = key_ + c;
    const std::size_t a = static_cast<std::size_t>(heap_detail::less(k[1], k[0]));
    const std::size_t b = 2U + static_cast<std::size_t>(heap_detail::less(k[3], k[2]));
    const std::size_t take_b = static_cast<std::size_t>(heap_detail::less(k[b], k[a]));
    return c + static_cast<std::uint32_t>(a + (b - a) * take_b);
  }

  void place(std::uint32_t i, heap_detail::KeyBits k, const Cold& c) noexcept {
    key_[i] = k;
    cold_[i] = c;
    pos_[c.id] = i;
  }
  void move(std::uint32_t from, std::uint32_t to) noexcept { place(to, key_[from], cold_[from]); }

  // Removes the heap top: Floyd's walk to a leaf, then the last heap entry
  // sifts up from there.
  void pop() noexcept {
    pos_[cold_[0].id] = kAbsent;
    const std::uint32_t last = --heap_size_;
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

  void sift_up(std::uint32_t i, heap_detail::KeyBits k, const Cold& c) noexcept {
    while (i > 0) {
      const std::uint32_t parent = (i - 1U) / kArity;
      if (!heap_detail::less(k, key_[parent])) break;
      move(parent, i);
      i = parent;
    }
    place(i, k, c);
  }

  void sift_down(std::uint32_t i, heap_detail::KeyBits k, const Cold& c) noexcept {
    for (;;) {
      std::uint32_t child = kArity * i + 1U;
      if (child >= heap_size_) break;
      child = smallest_child(child);
      if (!heap_detail::less(key_[child], k)) break;
      move(child, i);
      i = child;
    }
    place(i, k, c);
  }

  std::uint32_t* pos_ = nullptr;
  heap_detail::KeyBits* key_ = nullptr;  ///< slots_ keys
  Cold* cold_ = nullptr;                 ///< payload, id and next link per slot
  std::uint32_t* prev_ =
      nullptr;  ///< per list slot, top down: previous slot, or kHeadTag + ring slot
  std::uint32_t* head_ = nullptr;    ///< first slot of each ring slot's list
  std::uint32_t* tail_ = nullptr;    ///< the unordered phase's list tails
  std::uint64_t bits_[kWords] = {};  ///< ring slots whose list is not empty
  double scale_ = kDefaultBucketScale;
  std::uint64_t cur_ = 0;          ///< bucket of the last settled top
  std::uint64_t front_ = 0;        ///< the unordered phase's lowest bucket
  std::uint64_t first_ = kNoList;  ///< <= the lowest listed bucket (kNoList: none)
  std::uint64_t limit_ = ~0ULL;    ///< order bits of first_'s lowest k1
  std::uint32_t ids_ = 0;
  std::uint32_t capacity_ = 0;
  std::uint32_t slots_ = 0;
  std::uint32_t list_cap_ = 0;
  std::uint32_t heap_size_ = 0;
  std::uint32_t list_size_ = 0;
  std::uint32_t high_water_ = 0;
};

}  // namespace auvplan
