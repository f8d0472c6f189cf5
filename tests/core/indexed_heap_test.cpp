// IndexedHeap against a std::set twin: random pushes, key increases and
// decreases, removals, pops (top + remove, pop_top, and pop_back, which
// drops the last slot and must keep the rest a heap) and clears, with the
// capacity often full. Keys come from a small range so that ties in k1 and in
// (k1, k2) are common; among tied entries any may be on top. The planner's
// access pattern (slot / value_at / update_at, top_below) is run on heaps
// deep enough for several 4-ary levels, with negative, signed-zero and
// infinite keys; and the integer key encoding is checked against Key's <.
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/indexed_heap.h>

namespace {

using auvplan::Arena;
using auvplan::IndexedHeap;
using auvplan::Key;
using auvplan::Status;
using auvplan_test::Rng;

struct Twin {
  std::set<std::tuple<double, double, std::uint32_t>> order;
  std::map<std::uint32_t, std::pair<Key, double>> items;
  std::uint32_t high_water = 0;

  void put(std::uint32_t id, const Key& k, double v) {
    erase(id);
    order.insert({k.k1, k.k2, id});
    items[id] = {k, v};
    if (items.size() > high_water) high_water = static_cast<std::uint32_t>(items.size());
  }
  void erase(std::uint32_t id) {
    const auto it = items.find(id);
    if (it == items.end()) return;
    order.erase({it->second.first.k1, it->second.first.k2, id});
    items.erase(it);
  }
};

class HeapFixture {
 public:
  HeapFixture(std::uint32_t ids, std::uint32_t capacity)
      : memory_(IndexedHeap::bytes_required(ids, capacity)),
        arena_(memory_.data(), memory_.size()) {
    status_ = heap_.init(arena_, ids, capacity);
  }
  IndexedHeap& heap() { return heap_; }
  Status status() const { return status_; }

 private:
  std::vector<std::uint8_t> memory_;
  Arena arena_;
  IndexedHeap heap_;
  Status status_;
};

Key random_key(Rng& rng) {
  return Key{static_cast<double>(rng.range(0, 20)), static_cast<double>(rng.range(0, 3))};
}

// Compares everything observable; returns false (with a failure) on the
// first mismatch.
bool same(const IndexedHeap& heap, const Twin& twin, std::uint32_t ids, int op) {
  EXPECT_EQ(heap.size(), twin.items.size()) << "op " << op;
  EXPECT_EQ(heap.empty(), twin.items.empty()) << "op " << op;
  EXPECT_EQ(heap.high_water(), twin.high_water) << "op " << op;
  for (std::uint32_t id = 0; id < ids; ++id) {
    const auto it = twin.items.find(id);
    EXPECT_EQ(heap.contains(id), it != twin.items.end()) << "op " << op << " id " << id;
    if (it != twin.items.end() && heap.contains(id)) {
      EXPECT_EQ(heap.value(id), it->second.second) << "op " << op << " id " << id;
    }
  }
  if (twin.order.empty()) {
    EXPECT_EQ(heap.top_key().k1, auvplan::kInfinity);
    EXPECT_EQ(heap.top_key().k2, auvplan::kInfinity);
  } else {
    const auto& best = *twin.order.begin();
    EXPECT_EQ(heap.top_key().k1, std::get<0>(best)) << "op " << op;
    EXPECT_EQ(heap.top_key().k2, std::get<1>(best)) << "op " << op;
    const IndexedHeap::Entry& top = heap.top();
    EXPECT_EQ(top.key.k1, std::get<0>(best)) << "op " << op;
    EXPECT_EQ(top.key.k2, std::get<1>(best)) << "op " << op;
    // the top's id must be one of the entries with the smallest key
    const auto it = twin.items.find(top.id);
    EXPECT_TRUE(it != twin.items.end() && it->second.first.k1 == std::get<0>(best) &&
                it->second.first.k2 == std::get<1>(best))
        << "op " << op << ": top id " << top.id << " does not hold the smallest key";
    if (it != twin.items.end()) {
      EXPECT_EQ(top.value, it->second.second) << "op " << op;
    }
  }
  return !::testing::Test::HasFailure();
}

// clear_odds: the chance of a clear() among the 3 % of operations that may clear
void random_sequence(std::uint64_t seed, std::uint32_t ids, std::uint32_t capacity, int ops,
                     double clear_odds = 1.0) {
  SCOPED_TRACE(testing::Message() << "seed " << seed << ", ids " << ids << ", capacity "
                                  << capacity);
  HeapFixture fx(ids, capacity);
  ASSERT_EQ(fx.status(), Status::kOk);
  IndexedHeap& heap = fx.heap();
  EXPECT_EQ(heap.capacity(), capacity);
  Twin twin;
  Rng rng(seed);
  int full_refusals = 0;
  for (int op = 0; op < ops; ++op) {
    const int kind = rng.range(0, 99);
    const auto id = static_cast<std::uint32_t>(rng.range(0, static_cast<int>(ids) - 1));
    if (kind < 45) {  // push or update with a random key (larger, smaller or equal)
      const Key k = random_key(rng);
      const double v = rng.uniform();
      const bool present = twin.items.count(id) != 0;
      const Status st = heap.push_or_update(id, k, v);
      if (!present && twin.items.size() == capacity) {
        ASSERT_EQ(st, Status::kCapacityExceeded) << "op " << op;
        ++full_refusals;
      } else {
        ASSERT_EQ(st, Status::kOk) << "op " << op;
        twin.put(id, k, v);
      }
    } else if (kind < 60 && !twin.items.empty()) {  // update a queued id up or down
      auto it = twin.items.begin();
      std::advance(it, rng.range(0, static_cast<int>(twin.items.size()) - 1));
      const std::uint32_t qid = it->first;
      Key k = it->second.first;
      k.k1 += rng.chance(0.5) ? rng.range(1, 5) : -rng.range(1, 5);
      if (rng.chance(0.3)) k.k2 += rng.chance(0.5) ? 1.0 : -1.0;
      const double v = rng.uniform();
      ASSERT_EQ(heap.push_or_update(qid, k, v), Status::kOk) << "op " << op;
      twin.put(qid, k, v);
    } else if (kind < 75) {  // remove, queued or not
      heap.remove(id);
      twin.erase(id);
    } else if (kind < 80) {  // pop_back: whichever entry holds the last slot
      if (twin.items.empty()) continue;
      std::uint32_t last = ids;
      for (const auto& item : twin.items) {
        if (heap.slot(item.first) == heap.size() - 1U) last = item.first;
      }
      ASSERT_LT(last, ids) << "op " << op << ": no queued id holds the last slot";
      heap.pop_back();
      twin.erase(last);
    } else if (kind < 97 || !rng.chance(clear_odds)) {  // pop
      if (twin.items.empty()) continue;
      const std::uint32_t top = heap.top().id;
      heap.remove(top);
      twin.erase(top);
    } else {
      heap.clear();
      twin.order.clear();
      twin.items.clear();
    }
    if (!same(heap, twin, ids, op)) return;
  }
  // drain: pops come out in non-decreasing key order
  Key previous{-auvplan::kInfinity, -auvplan::kInfinity};
  while (!heap.empty()) {
    const IndexedHeap::Entry top = heap.top();
    ASSERT_FALSE(top.key < previous);
    previous = top.key;
    heap.remove(top.id);
    twin.erase(top.id);
    if (!same(heap, twin, ids, ops)) return;
  }
  if (capacity < ids) {
    EXPECT_GT(full_refusals, 0) << "the sequence never hit the capacity";
  }
}

TEST(IndexedHeap, RandomAgainstStdSetRoomy) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) random_sequence(seed, 64, 64, 3000);
}

TEST(IndexedHeap, RandomAgainstStdSetOftenFull) {
  for (std::uint64_t seed = 100; seed <= 120; ++seed) random_sequence(seed, 40, 9, 3000);
  random_sequence(7, 200, 1, 2000);
  random_sequence(8, 300, 100, 8000, 0.02);
}

TEST(IndexedHeap, FullRefusesNewIdsWithoutChange) {
  HeapFixture fx(10, 3);
  ASSERT_EQ(fx.status(), Status::kOk);
  IndexedHeap& heap = fx.heap();
  ASSERT_EQ(heap.push_or_update(4, Key{3.0, 1.0}, 0.5), Status::kOk);
  ASSERT_EQ(heap.push_or_update(1, Key{1.0, 1.0}, 0.25), Status::kOk);
  ASSERT_EQ(heap.push_or_update(7, Key{2.0, 1.0}, 0.75), Status::kOk);
  EXPECT_EQ(heap.push_or_update(2, Key{0.0, 0.0}, 9.0), Status::kCapacityExceeded);
  EXPECT_FALSE(heap.contains(2));
  EXPECT_EQ(heap.size(), 3U);
  EXPECT_EQ(heap.top().id, 1U);
  EXPECT_EQ(heap.top_key().k1, 1.0);
  EXPECT_EQ(heap.high_water(), 3U);
  // updating a queued id still works while full
  EXPECT_EQ(heap.push_or_update(7, Key{0.5, 0.0}, 1.5), Status::kOk);
  EXPECT_EQ(heap.top().id, 7U);
  EXPECT_EQ(heap.value(7), 1.5);
  heap.remove(7);
  EXPECT_EQ(heap.push_or_update(2, Key{0.0, 0.0}, 9.0), Status::kOk);
  EXPECT_EQ(heap.top().id, 2U);
  heap.clear();
  EXPECT_TRUE(heap.empty());
  EXPECT_EQ(heap.high_water(), 3U);  // since init, not since clear
  for (std::uint32_t id = 0; id < 10; ++id) EXPECT_FALSE(heap.contains(id));
  heap.reset_high_water();
  EXPECT_EQ(heap.high_water(), 0U);
}

TEST(IndexedHeap, InitErrors) {
  std::vector<std::uint8_t> memory(IndexedHeap::bytes_required(100, 50));
  {
    Arena arena(memory.data(), memory.size());
    IndexedHeap heap;
    EXPECT_EQ(heap.init(arena, 100, 0), Status::kInvalidArgument);
    EXPECT_EQ(heap.init(arena, 0, 10), Status::kInvalidArgument);
  }
  {
    Arena arena(memory.data(), memory.size() / 2);
    IndexedHeap heap;
    EXPECT_EQ(heap.init(arena, 100, 50), Status::kCapacityExceeded);
  }
  {
    Arena arena(memory.data(), memory.size());
    IndexedHeap heap;
    EXPECT_EQ(heap.init(arena, 100, 50), Status::kOk);
    EXPECT_LE(arena.used(), memory.size());
  }
}

// Keys with the values the integer encoding must order like doubles:
// negatives, -0.0 and +0.0 (equal), infinities, and many k1 ties.
double special_value(Rng& rng) {
  switch (rng.range(0, 9)) {
    case 0: return -0.0;
    case 1: return 0.0;
    case 2: return auvplan::kInfinity;
    case 3: return -auvplan::kInfinity;
    case 4: return std::numeric_limits<double>::denorm_min() * rng.range(-3, 3);
    case 5: return rng.uniform() * 1e300 - 5e299;
    default: return static_cast<double>(rng.range(-6, 6)) * 0.5;
  }
}
Key special_key(Rng& rng) { return Key{special_value(rng), special_value(rng)}; }

bool same_key(const Key& a, const Key& b) { return a.k1 == b.k1 && a.k2 == b.k2; }

// The planner's calls: slot() once, then value_at() and update_at() on that
// slot; pops with pop_top(); top_below() against a probe key. Checked
// against the twin after every operation.
void planner_pattern(std::uint64_t seed, std::uint32_t ids, std::uint32_t capacity, int ops) {
  SCOPED_TRACE(testing::Message() << "seed " << seed << ", ids " << ids << ", capacity "
                                  << capacity);
  HeapFixture fx(ids, capacity);
  ASSERT_EQ(fx.status(), Status::kOk);
  IndexedHeap& heap = fx.heap();
  Twin twin;
  Rng rng(seed);
  for (int op = 0; op < ops; ++op) {
    const int kind = rng.range(0, 99);
    const auto id = static_cast<std::uint32_t>(rng.range(0, static_cast<int>(ids) - 1));
    if (kind < 50) {  // update_at through slot(), insert when absent
      const std::uint32_t at = heap.slot(id);
      const bool present = twin.items.count(id) != 0;
      ASSERT_EQ(at != IndexedHeap::kAbsent, present) << "op " << op;
      if (present) {
        ASSERT_EQ(heap.value_at(at), twin.items[id].second) << "op " << op;
      }
      const Key k = special_key(rng);
      const double v = rng.uniform();
      const Status st = heap.update_at(at, id, k, v);
      if (!present && twin.items.size() == capacity) {
        ASSERT_EQ(st, Status::kCapacityExceeded) << "op " << op;
      } else {
        ASSERT_EQ(st, Status::kOk) << "op " << op;
        twin.put(id, k, v);
      }
    } else if (kind < 62) {
      heap.remove(id);
      twin.erase(id);
    } else {  // pop_top, as the planner settles the top
      if (twin.items.empty()) continue;
      const IndexedHeap::Entry top = heap.top();
      heap.pop_top();
      twin.erase(top.id);
    }
    // top_below(k) is top_key() < k, also for an empty heap
    const Key probe = special_key(rng);
    ASSERT_EQ(heap.top_below(probe), heap.top_key() < probe) << "op " << op;
    if (!same(heap, twin, ids, op)) return;
  }
  Key previous{-auvplan::kInfinity, -auvplan::kInfinity};
  while (!heap.empty()) {
    const Key k = heap.top_key();
    ASSERT_FALSE(k < previous);
    previous = k;
    twin.erase(heap.top().id);
    heap.pop_top();
  }
  EXPECT_EQ(heap.top_key().k1, auvplan::kInfinity);
  EXPECT_TRUE(twin.items.empty());
}

TEST(IndexedHeap, PlannerPatternAgainstStdSetDeep) {
  // 1500 queued entries: six levels of four children
  for (std::uint64_t seed = 200; seed <= 203; ++seed) planner_pattern(seed, 2000, 1500, 6000);
  for (std::uint64_t seed = 300; seed <= 310; ++seed) planner_pattern(seed, 80, 37, 4000);
  planner_pattern(9, 5, 5, 500);
}

// Fills a heap and drains it by pop_top: the keys come out sorted.
TEST(IndexedHeap, DrainIsSortedAtEverySize) {
  Rng rng(42);
  for (std::uint32_t n = 1; n <= 70; ++n) {
    HeapFixture fx(n, n);
    ASSERT_EQ(fx.status(), Status::kOk);
    IndexedHeap& heap = fx.heap();
    for (std::uint32_t id = 0; id < n; ++id) {
      ASSERT_EQ(heap.push_or_update(id, special_key(rng), 0.0), Status::kOk);
    }
    Key previous{-auvplan::kInfinity, -auvplan::kInfinity};
    for (std::uint32_t left = n; left > 0; --left) {
      ASSERT_EQ(heap.size(), left);
      const Key k = heap.top_key();
      ASSERT_FALSE(k < previous) << "n " << n;
      previous = k;
      heap.pop_top();
    }
    EXPECT_TRUE(heap.empty());
  }
}

// The stored integer keys order exactly like Key's operator< (signed zeros
// equal, infinities at the ends) and decode to equal doubles.
TEST(IndexedHeap, KeyEncodingMatchesDoubleOrder) {
  using auvplan::heap_detail::decode;
  using auvplan::heap_detail::encode;
  using auvplan::heap_detail::less;
  Rng rng(5);
  for (int i = 0; i < 200000; ++i) {
    const Key a = special_key(rng);
    const Key b = rng.chance(0.2) ? a : special_key(rng);
    ASSERT_EQ(less(encode(a), encode(b)), a < b)
        << a.k1 << "," << a.k2 << " vs " << b.k1 << "," << b.k2;
    const Key back = decode(encode(a));
    ASSERT_TRUE(same_key(back, a));
    ASSERT_FALSE(std::signbit(back.k1) && back.k1 == 0.0);  // -0.0 is stored as +0.0
  }
  EXPECT_FALSE(less(encode(Key{-0.0, 1.0}), encode(Key{0.0, 1.0})));
  EXPECT_FALSE(less(encode(Key{0.0, 1.0}), encode(Key{-0.0, 1.0})));
  EXPECT_TRUE(less(encode(Key{-0.0, 0.5}), encode(Key{0.0, 1.0})));
}

}  // namespace
