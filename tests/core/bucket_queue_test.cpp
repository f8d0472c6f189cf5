// BucketQueue against a std::set twin (a plain ordered set of (k1, k2, id)):
// random operation sequences whose keys are D* Lite-like (mostly a little
// above the last minimum, so that they wait in bucket lists) with
// non-monotone ones mixed in (below the last minimum, far above the window,
// negative, infinite, equal k1 with a different k2, the same bucket with a
// different k1), key increases and decreases of listed and heap entries,
// removals, pops, pop_back, clears and a full queue. settle() is given
// small budgets, so the queue is often observed, and changed, half settled.
// After each operation everything observable must match the twin; once
// settled, the top must hold a smallest key.
#include <cstdint>
#include <iterator>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/bucket_queue.h>

namespace bucket_queue_test {

using auvplan::Arena;
using auvplan::BucketQueue;
using auvplan::Key;
using auvplan::kInfinity;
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
  void clear() {
    order.clear();
    items.clear();
  }
};

class QueueFixture {
 public:
  QueueFixture(std::uint32_t ids, std::uint32_t capacity, std::uint32_t scale)
      : memory_(BucketQueue::bytes_required(ids, capacity)),
        arena_(memory_.data(), memory_.size()) {
    status_ = queue_.init(arena_, ids, capacity, scale);
  }
  BucketQueue& queue() { return queue_; }
  Status status() const { return status_; }

 private:
  std::vector<std::uint8_t> memory_;
  Arena arena_;
  BucketQueue queue_;
  Status status_;
};

// A key near `base` (the last minimum) in units of buckets of width 1/scale.
Key random_key(Rng& rng, double base, double scale) {
  const int kind = rng.range(0, 99);
  const double k2 = static_cast<double>(rng.range(0, 3));
  if (kind < 55) {  // a little above: the window (up to ~1.5x its width)
    const double step = static_cast<double>(rng.range(0, 380)) / scale;
    const double fine = rng.chance(0.3) ? 0.0 : rng.uniform() / scale;  // same bucket, other k1
    return Key{base + step + fine, k2};
  }
  if (kind < 65) return Key{base, k2};                                                  // a k1 tie
  if (kind < 80) return Key{base - static_cast<double>(rng.range(0, 50)) / scale, k2};  // below
  if (kind < 90) return Key{base + static_cast<double>(rng.range(256, 5000)) / scale, k2};
  if (kind < 94) return Key{-static_cast<double>(rng.range(0, 5)), k2};  // negative k1
  if (kind < 96) return Key{kInfinity, rng.chance(0.5) ? kInfinity : k2};
  return Key{static_cast<double>(rng.range(0, 30)), k2};  // anywhere in a small range
}

// Everything observable except the top; the top too when settled.
bool same(const BucketQueue& q, const Twin& twin, std::uint32_t ids, bool settled, int op) {
  EXPECT_EQ(q.size(), twin.items.size()) << "op " << op;
  EXPECT_EQ(q.empty(), twin.items.empty()) << "op " << op;
  EXPECT_EQ(q.high_water(), twin.high_water) << "op " << op;
  for (std::uint32_t id = 0; id < ids; ++id) {
    const auto it = twin.items.find(id);
    EXPECT_EQ(q.contains(id), it != twin.items.end()) << "op " << op << " id " << id;
    if (it != twin.items.end() && q.contains(id)) {
      EXPECT_EQ(q.value(id), it->second.second) << "op " << op << " id " << id;
      EXPECT_EQ(q.value_at(q.slot(id)), it->second.second) << "op " << op << " id " << id;
    }
  }
  if (!settled) return !::testing::Test::HasFailure();
  EXPECT_TRUE(q.settled()) << "op " << op;
  if (twin.order.empty()) {
    EXPECT_EQ(q.top_key().k1, kInfinity) << "op " << op;
    EXPECT_EQ(q.top_key().k2, kInfinity) << "op " << op;
    EXPECT_FALSE(q.top_below(Key{kInfinity, kInfinity})) << "op " << op;
  } else {
    const auto& best = *twin.order.begin();
    const BucketQueue::Entry top = q.top();
    EXPECT_EQ(top.key.k1, std::get<0>(best)) << "op " << op;
    EXPECT_EQ(top.key.k2, std::get<1>(best)) << "op " << op;
    EXPECT_EQ(q.top_key().k1, std::get<0>(best)) << "op " << op;
    EXPECT_EQ(q.top_key().k2, std::get<1>(best)) << "op " << op;
    const auto it = twin.items.find(top.id);
    EXPECT_TRUE(it != twin.items.end() && it->second.first.k1 == std::get<0>(best) &&
                it->second.first.k2 == std::get<1>(best))
        << "op " << op << ": top id " << top.id << " does not hold the smallest key";
    if (it != twin.items.end()) {
      EXPECT_EQ(top.value, it->second.second) << "op " << op;
    }
    const Key k{std::get<0>(best), std::get<1>(best)};
    EXPECT_FALSE(q.top_below(k)) << "op " << op;
  }
  return !::testing::Test::HasFailure();
}

// Settles with budgets of 0 to 3 moves per call (the caller's slicing),
// until settled; checks that no call moves more than it was given.
void settle_in_slices(BucketQueue& q, Rng& rng) {
  for (int calls = 0; calls < 1000000; ++calls) {
    const auto budget = static_cast<std::uint64_t>(rng.range(0, 3));
    std::uint64_t moves = budget;
    const bool done = q.settle(moves);
    ASSERT_LE(moves, budget);
    if (done) return;
    ASSERT_EQ(moves, 0U) << "an unsettled queue returned with budget left";
  }
  FAIL() << "settle() made no progress";
}

// clear_odds: the chance of a clear() among the 2 % of operations that may clear
void random_sequence(std::uint64_t seed, std::uint32_t ids, std::uint32_t capacity, int ops,
                     std::uint32_t scale, double clear_odds = 1.0) {
  SCOPED_TRACE(testing::Message() << "seed " << seed << ", ids " << ids << ", capacity " << capacity
                                  << ", scale " << scale);
  QueueFixture fx(ids, capacity, scale);
  ASSERT_EQ(fx.status(), Status::kOk);
  BucketQueue& q = fx.queue();
  EXPECT_EQ(q.capacity(), capacity);
  Twin twin;
  Rng rng(seed);
  const double s = static_cast<double>(scale);
  double base = 10.0;  // the last minimum seen (keys are generated around it)
  int full_refusals = 0;
  bool listed_seen = false;
  for (int op = 0; op < ops; ++op) {
    const int kind = rng.range(0, 99);
    const auto id = static_cast<std::uint32_t>(rng.range(0, static_cast<int>(ids) - 1));
    bool settled = false;
    if (kind < 40) {  // push or update
      const Key k = random_key(rng, base, s);
      const double v = rng.uniform();
      const bool present = twin.items.count(id) != 0;
      const Status st = q.push_or_update(id, k, v);
      if (!present && twin.items.size() == capacity) {
        ASSERT_EQ(st, Status::kCapacityExceeded) << "op " << op;
        ++full_refusals;
      } else {
        ASSERT_EQ(st, Status::kOk) << "op " << op;
        twin.put(id, k, v);
      }
    } else if (kind < 55 && !twin.items.empty()) {  // move a queued id's key up or down
      auto it = twin.items.begin();
      std::advance(it, rng.range(0, static_cast<int>(twin.items.size()) - 1));
      const std::uint32_t qid = it->first;
      Key k = it->second.first;
      if (k.k1 == kInfinity) k.k1 = base;
      k.k1 += static_cast<double>(rng.range(-40, 40)) / s;
      if (rng.chance(0.3)) k.k2 += rng.chance(0.5) ? 1.0 : -1.0;
      const double v = rng.uniform();
      const std::uint32_t at = q.slot(qid);
      ASSERT_NE(at, BucketQueue::kAbsent);
      ASSERT_EQ(q.update_at(at, qid, k, v), Status::kOk) << "op " << op;
      twin.put(qid, k, v);
    } else if (kind < 65) {  // remove, queued or not
      q.remove(id);
      twin.erase(id);
    } else if (kind < 70) {  // pop_back: some entry leaves; find which
      if (twin.items.empty()) continue;
      std::vector<std::uint32_t> before;
      for (const auto& item : twin.items) before.push_back(item.first);
      q.pop_back();
      int gone = 0;
      for (const std::uint32_t qid : before) {
        if (!q.contains(qid)) {
          twin.erase(qid);
          ++gone;
        }
      }
      ASSERT_EQ(gone, 1) << "op " << op;
    } else if (kind < 75) {  // settle in slices, then compare the top
      settle_in_slices(q, rng);
      settled = true;
    } else if (kind < 98 ||
               !rng.chance(
                   clear_odds)) {  // pop the minimum (the planner's pop_top or top + remove)
      settle_in_slices(q, rng);
      if (!same(q, twin, ids, true, op)) return;
      if (twin.items.empty()) continue;
      const BucketQueue::Entry top = q.top();
      if (top.key.k1 > -1e300 && top.key.k1 < 1e300) base = top.key.k1;
      if (rng.chance(0.5)) {
        q.pop_top();
      } else {
        q.remove(top.id);
      }
      twin.erase(top.id);
    } else {
      q.clear();
      twin.clear();
    }
    if (q.heap_size() < q.size()) listed_seen = true;
    if (!same(q, twin, ids, settled, op)) return;
  }
  // drain: non-decreasing keys, each the twin's smallest
  Key previous{-kInfinity, -kInfinity};
  while (!q.empty()) {
    settle_in_slices(q, rng);
    if (!same(q, twin, ids, true, ops)) return;
    const BucketQueue::Entry top = q.top();
    ASSERT_FALSE(top.key < previous);
    previous = top.key;
    q.pop_top();
    twin.erase(top.id);
  }
  if (capacity > 1) {  // a lone entry is always the heap's
    EXPECT_TRUE(listed_seen) << "no entry ever waited in a bucket list";
  }
  if (capacity < ids) {
    EXPECT_GT(full_refusals, 0) << "the sequence never hit the capacity";
  }
}

TEST(BucketQueue, RandomAgainstStdSetRoomy) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) random_sequence(seed, 64, 64, 3000, 64);
  for (std::uint64_t seed = 13; seed <= 16; ++seed) random_sequence(seed, 64, 64, 3000, 1);
  random_sequence(17, 64, 64, 3000, 1U << 20U);
}

TEST(BucketQueue, RandomAgainstStdSetOftenFull) {
  for (std::uint64_t seed = 100; seed <= 110; ++seed) random_sequence(seed, 40, 9, 3000, 64);
  random_sequence(7, 200, 1, 2000, 64);
  random_sequence(8, 300, 40, 8000, 16, 0.02);
}

// Keys that rise like a D* Lite search (each push a little above the last
// pop), then fall below it (a replan): the lists are used, and the order is
// kept across the fall.
TEST(BucketQueue, MonotoneRunThenKeysBelowTheMinimum) {
  QueueFixture fx(5000, 5000, 64);
  ASSERT_EQ(fx.status(), Status::kOk);
  BucketQueue& q = fx.queue();
  Twin twin;
  Rng rng(42);
  std::uint32_t next = 0;
  double last = 100.0;
  std::uint64_t plenty = ~0ULL;
  for (int round = 0; round < 3000 && next < 4990; ++round) {
    for (int i = 0; i < 2; ++i) {
      const Key k{last + rng.uniform() * 2.8, rng.uniform()};
      ASSERT_EQ(q.push_or_update(next, k, 0.0), Status::kOk);
      twin.put(next++, k, 0.0);
    }
    if (round == 1500) {
      EXPECT_LT(q.heap_size(), q.size() / 2) << "the rising keys should wait in lists";
      for (int i = 0; i < 40; ++i) {  // a replan: keys below everything popped
        const Key k{last - 50.0 + rng.uniform(), rng.uniform()};
        ASSERT_EQ(q.push_or_update(next, k, 1.0), Status::kOk);
        twin.put(next++, k, 1.0);
      }
    }
    ASSERT_TRUE(q.settle(plenty));
    ASSERT_TRUE(same(q, twin, next, true, round));
    const BucketQueue::Entry top = q.top();
    last = top.key.k1 > last ? top.key.k1 : last;
    q.pop_top();
    twin.erase(top.id);
  }
}

TEST(BucketQueue, FullRefusesNewIdsWithoutChange) {
  QueueFixture fx(10, 3, 64);
  ASSERT_EQ(fx.status(), Status::kOk);
  BucketQueue& q = fx.queue();
  ASSERT_EQ(q.push_or_update(4, Key{3.0, 1.0}, 0.5), Status::kOk);   // the first one: heap
  ASSERT_EQ(q.push_or_update(1, Key{3.5, 1.0}, 0.25), Status::kOk);  // listed
  ASSERT_EQ(q.push_or_update(7, Key{1.0, 1.0}, 0.75), Status::kOk);  // below: heap
  EXPECT_EQ(q.push_or_update(2, Key{0.5, 0.0}, 1.0), Status::kCapacityExceeded);
  EXPECT_FALSE(q.contains(2));
  EXPECT_EQ(q.size(), 3U);
  ASSERT_EQ(q.push_or_update(1, Key{0.5, 0.0}, 2.0), Status::kOk);  // an update still works
  std::uint64_t moves = ~0ULL;
  ASSERT_TRUE(q.settle(moves));
  EXPECT_EQ(q.top().id, 1U);
  EXPECT_EQ(q.top().value, 2.0);
}

TEST(BucketQueue, InitErrors) {
  std::vector<std::uint8_t> memory(BucketQueue::bytes_required(100, 50));
  for (const std::uint32_t scale : {0U, 3U, 48U, 1U << 21U}) {
    Arena arena(memory.data(), memory.size());
    BucketQueue q;
    EXPECT_EQ(q.init(arena, 100, 50, scale), Status::kInvalidArgument) << scale;
  }
  {
    Arena arena(memory.data(), memory.size());
    BucketQueue q;
    EXPECT_EQ(q.init(arena, 0, 50), Status::kInvalidArgument);
    EXPECT_EQ(q.init(arena, 100, 0), Status::kInvalidArgument);
  }
  {
    Arena arena(memory.data(), memory.size() / 2);
    BucketQueue q;
    EXPECT_EQ(q.init(arena, 100, 50), Status::kCapacityExceeded);
  }
  {
    Arena arena(memory.data(), memory.size());
    BucketQueue q;
    EXPECT_EQ(q.init(arena, 100, 50), Status::kOk);
  }
}

}  // namespace bucket_queue_test
