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
#include "auvplan/core/status.h"

namespace auvplan {

/// Lexicographic priority (k1, k2) as in D* Lite. The comparison evaluates
/// both parts and combines them without branches: k1 ties are rare and
/// unpredictable, and a mispredicted branch costs more than the extra
/// compare (callgrind and perf, docs/performance.md).
struct Key {
  double k1 = kInfinity;
  double k2 = kInfinity;
  friend constexpr bool operator<(const Key& a, const Key& b) noexcept {
    return (a.k1 < b.k1) | ((a.k1 == b.k1) & (a.k2 < b.k2));
  }
};

namespace heap_detail {

constexpr std::uint64_t kSign = 0x8000000000000000ULL;

/// A double as an unsigned integer with the same order: the sign bit is
/// flipped for x >= 0, all bits for x < 0. -0.0 becomes +0.0 first (they
/// compare equal as doubles). NaN has no place in the order (not a key).
inline std::uint64_t order_bits(double x) noexcept {
  const double canonical = x + 0.0;  // -0.0 + 0.0 == +0.0 (round to nearest)
  std::uint64_t u = 0;
  std::memcpy(&u, &canonical, sizeof u);
  const std::uint64_t negative = 0U - (u >> 63U);  // all ones for x < 0
  return u ^ (negative | kSign);
}

inline double from_order_bits(std::uint64_t b) noexcept {
  const std::uint64_t was_negative = 0U - ((b >> 63U) ^ 1U);
  const std::uint64_t u = b ^ (was_negative | kSign);
  double x = 0.0;
  std::memcpy(&x, &u, sizeof x);
  return x;
}

#if defined(__SIZEOF_INT128__)
// (k1, k2) as one 128-bit unsigned value: one compare-and-borrow pair.
__extension__ using KeyBits = unsigned __int128;
inline KeyBits encode(const Key& k) noexcept {
  return (static_cast<KeyBits>(order_bits(k.k1)) << 64U) | order_bits(k.k2);
}
inline Key decode(KeyBits b) noexcept {
  return Key{from_order_bits(static_cast<std::uint64_t>(b >> 64U)),
             from_order_bits(static_cast<std::uint64_t>(b))};
}
inline bool less(KeyBits a, KeyBits b) noexcept { return a < b; }
/// The k1 half, as order bits.
inline std::uint64_t high_bits(KeyBits b) noexcept { return static_cast<std::uint64_t>(b >> 64U); }
#else
// 32-bit targets (Cortex-M): the same order on two 64-bit words.
struct KeyBits {
  std::uint64_t hi;
  std::uint64_t lo;
};
inline KeyBits encode(const Key& k) noexcept { return KeyBits{order_bits(k.k1), order_bits(k.k2)}; }
inline Key decode(KeyBits b) noexcept { return Key{from_order_bits(b.hi), from_order_bits(b.lo)}; }
inline bool less(KeyBits a, KeyBits b) noexcept {
  return (a.hi < b.hi) | ((a.hi == b.hi) & (a.lo < b.lo));
}
inline std::uint64_t high_bits(KeyBits b) noexcept { return b.hi; }
#endif

}  // namespace heap_detail

class IndexedHeap {
 public:
  static constexpr std::uint32_t kAbsent = 0xFFFFFFFFU;
  /// Children per node.
  static constexpr std::uint32_t kArity = 4;
  /// The top is always the minimum: no settle() step (BucketQueue has one).
  static constexpr bool kSettles = false;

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
           arena_bytes_for<Cold>(capacity);
  }

  /// Ids are 0..ids-1; at most `capacity` of them are queued at once.
  [[nodiscard]] Status init(Arena& arena, std::uint32_t ids, std::uint32_t capacity) noexcept {
    if (capacity == 0 || ids == 0) return Status::kInvalidArgument;
    pos_ = arena.take<std::uint32_t>(ids);
    key_ = arena.take<heap_detail::KeyBits>(key_slots(capacity));
    cold_ = arena.take<Cold>(capacity);
    if (pos_ == nullptr || key_ == nullptr || cold_ == nullptr) {
      return Status::kCapacityExceeded;
    }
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

 private:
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
  std::uint32_t ids_ = 0;
  std::uint32_t capacity_ = 0;
  std::uint32_t size_ = 0;
  std::uint32_t high_water_ = 0;
};

}  // namespace auvplan
