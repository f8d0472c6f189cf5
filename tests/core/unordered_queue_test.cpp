// The unordered phase of both D* Lite queues (unordered_buckets.h), against
// a std::map twin: random inserts, payload and bucket changes and removals
// in k1 buckets (keys near the front, below it and far beyond the ring, so
// both clamps are used), with the front advanced now and then; every
// observable (contains, value, size, high water, the front entry's bucket)
// must match the twin. Then the ordering into the heap, sliced as DStarLite
// does it, after which the queue must pop the twin's keys in order, also
// with exact updates and removals mixed in. And a sweep abandoned half way
// (emptied by pop_back, forget_unordered) must leave an exact queue.
#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include <gtest/gtest.h>

#include "test_rng.h"

#include <auvplan/core/arena.h>
#include <auvplan/core/bucket_queue.h>
#include <auvplan/core/indexed_heap.h>
#include <auvplan/core/unordered_buckets.h>

namespace unordered_queue_test {

using auvplan::Arena;
using auvplan::BucketQueue;
using auvplan::IndexedHeap;
using auvplan::Key;
using auvplan::Status;
using auvplan::unordered_detail::bucket_of;
using auvplan::unordered_detail::kBucketsPerUnit;
using auvplan::unordered_detail::kRing;
using auvplan_test::Rng;

struct Item {
  double k1;
  double value;
  std::uint64_t bucket;  // as stored (clamped)
};

template <class Q>
class Holder {
 public:
  Holder(std::uint32_t ids, std::uint32_t capacity)
      : memory_(Q::bytes_required(ids, capacity)), arena_(memory_.data(), memory_.size()) {
    status_ = queue_.init(arena_, ids, capacity);
  }
  Q& queue() { return queue_; }
  Status status() const { return status_; }

 private:
  std::vector<std::uint8_t> memory_;
  Arena arena_;
  Q queue_;
  Status status_;
};

// The k1 of a new key: mostly a little above the front, sometimes below it
// or beyond the ring.
double random_k1(Rng& rng, std::uint64_t front) {
  const double base = static_cast<double>(front) / kBucketsPerUnit;
  const int kind = rng.range(0, 99);
  if (kind < 80) return base + rng.uniform() * 4.0;
  if (kind < 90) return std::max(0.0, base - rng.uniform());
  return base + static_cast<double>(kRing) / kBucketsPerUnit + rng.uniform() * 40.0;
}

template <class Q>
void check_same(Q& q, const std::map<std::uint32_t, Item>& twin, std::uint32_t ids) {
  ASSERT_EQ(q.size(), twin.size());
  for (std::uint32_t id = 0; id < ids; ++id) {
    const auto it = twin.find(id);
    ASSERT_EQ(q.contains(id), it != twin.end()) << id;
    if (it != twin.end()) {
      ASSERT_EQ(q.value(id), it->second.value) << id;
    }
  }
}

// Orders the queue as DStarLite::continue_ordering does, `slice` steps at a
// time (checking the entries stay findable in between).
template <class Q>
void order(Q& q, const std::map<std::uint32_t, Item>& twin, std::uint32_t ids, int slice) {
  q.begin_ordering();
  std::uint32_t next = 0;
  int steps = 0;
  while (next < q.unordered_size()) {
    const std::uint32_t id = q.id_at(next);
    const Item& item = twin.at(id);
    if (q.order_key_at(next, Key{item.k1, item.value})) ++next;
    if (++steps % slice == 0) check_same(q, twin, ids);
  }
  for (std::uint32_t i = Q::inner_nodes(q.unordered_size()); i > 0; --i) {
    q.heapify_at(i - 1U);
    if (++steps % slice == 0) check_same(q, twin, ids);
  }
}

template <class Q>
void settle(Q& q) {
  if constexpr (Q::kSettles) {
    std::uint64_t moves = ~0ULL;
    ASSERT_TRUE(q.settle(moves));
  }
}

// Pops everything: keys in (k1, k2) order, the twin's multiset of keys.
template <class Q>
void drain(Q& q, std::map<std::uint32_t, Item>& twin) {
  std::vector<std::pair<double, double>> want;
  for (const auto& [id, item] : twin) want.emplace_back(item.k1, item.value);
  std::sort(want.begin(), want.end());
  for (const auto& k : want) {
    settle(q);
    ASSERT_FALSE(q.empty());
    const auto top = q.top();
    ASSERT_EQ(top.key.k1, k.first);
    ASSERT_EQ(top.key.k2, k.second);
    ASSERT_EQ(twin.at(top.id).k1, k.first);
    twin.erase(top.id);
    q.pop_top();
  }
  ASSERT_TRUE(q.empty());
}

template <class Q>
void run_unordered(Rng& rng, Q& q, std::map<std::uint32_t, Item>& twin, std::uint32_t ids,
                   std::uint32_t capacity, int ops, std::uint32_t& hw) {
  for (int op = 0; op < ops; ++op) {
    const int kind = rng.range(0, 99);
    const auto id = static_cast<std::uint32_t>(rng.range(0, static_cast<int>(ids) - 1));
    const auto it = twin.find(id);
    if (kind < 60) {  // insert or update
      const double k1 = random_k1(rng, q.front_bucket());
      const double value = static_cast<double>(rng.range(0, 50));
      const std::uint64_t b = q.window_bucket(k1);
      const std::uint64_t raw = bucket_of(k1);
      ASSERT_EQ(b, std::clamp(raw, q.front_bucket(), q.front_bucket() + kRing - 1U));
      const Status st = q.unordered_update_at(q.slot(id), id, b, value);
      if (it == twin.end() && twin.size() == capacity) {
        ASSERT_EQ(st, Status::kCapacityExceeded);
        continue;
      }
      ASSERT_EQ(st, Status::kOk);
      twin[id] = Item{k1, value, b};
      hw = std::max(hw, static_cast<std::uint32_t>(twin.size()));
    } else if (kind < 85) {
      if (it == twin.end()) continue;
      q.unordered_erase(q.slot(id));
      twin.erase(it);
    } else {  // the front: the lowest stored bucket
      const std::uint32_t at = q.unordered_front();
      if (twin.empty()) {
        ASSERT_EQ(at, IndexedHeap::kAbsent);
        continue;
      }
      ASSERT_NE(at, IndexedHeap::kAbsent);
      std::uint64_t lowest = ~0ULL;
      for (const auto& [tid, item] : twin) lowest = std::min(lowest, item.bucket);
      ASSERT_EQ(q.front_bucket(), lowest);
      ASSERT_EQ(twin.at(q.id_at(at)).bucket, lowest);
      if (rng.chance(0.5)) {  // expand it, as the sweep does
        twin.erase(q.id_at(at));
        q.unordered_erase(at);
      }
    }
    check_same(q, twin, ids);
    ASSERT_EQ(q.high_water(), hw);
  }
}

template <class Q>
class UnorderedQueue : public ::testing::Test {};
using Queues = ::testing::Types<IndexedHeap, BucketQueue>;
TYPED_TEST_SUITE(UnorderedQueue, Queues, ::testing::internal::DefaultNameGenerator);

TYPED_TEST(UnorderedQueue, SweepThenOrderedHeapMatchesTwin) {
  for (std::uint32_t seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(seed);
    const auto ids = static_cast<std::uint32_t>(rng.range(4, 400));
    const auto capacity = static_cast<std::uint32_t>(rng.range(1, static_cast<int>(ids)));
    Holder<TypeParam> h(ids, capacity);
    ASSERT_EQ(h.status(), Status::kOk);
    TypeParam& q = h.queue();
    std::map<std::uint32_t, Item> twin;
    std::uint32_t hw = 0;
    q.begin_unordered(static_cast<std::uint64_t>(rng.range(0, 5000)));
    run_unordered(rng, q, twin, ids, capacity, rng.range(1, 3000), hw);
    if (::testing::Test::HasFatalFailure()) return;
    order(q, twin, ids, rng.range(1, 9));
    if (::testing::Test::HasFatalFailure()) return;
    check_same(q, twin, ids);
    // exact operations on the ordered queue, then the order of the pops
    for (int op = 0; op < 200; ++op) {
      const auto id = static_cast<std::uint32_t>(rng.range(0, static_cast<int>(ids) - 1));
      if (rng.chance(0.3)) {
        q.remove(id);
        twin.erase(id);
        continue;
      }
      const double k1 =
          static_cast<double>(q.front_bucket()) / kBucketsPerUnit + rng.uniform() * 6.0 - 1.0;
      const double value = static_cast<double>(rng.range(0, 50));
      const Status st = q.push_or_update(id, Key{k1, value}, value);
      if (twin.count(id) == 0 && twin.size() == capacity) {
        ASSERT_EQ(st, Status::kCapacityExceeded);
        continue;
      }
      ASSERT_EQ(st, Status::kOk);
      twin[id] = Item{k1, value, 0};
    }
    check_same(q, twin, ids);
    drain(q, twin);
  }
}

TYPED_TEST(UnorderedQueue, AbandonedSweepLeavesAnExactQueue) {
  for (std::uint32_t seed = 1; seed <= 30; ++seed) {
    SCOPED_TRACE(seed);
    Rng rng(1000 + seed);
    const std::uint32_t ids = 300;
    const std::uint32_t capacity = 200;
    Holder<TypeParam> h(ids, capacity);
    ASSERT_EQ(h.status(), Status::kOk);
    TypeParam& q = h.queue();
    std::map<std::uint32_t, Item> twin;
    std::uint32_t hw = 0;
    q.begin_unordered(0);
    run_unordered(rng, q, twin, ids, capacity, 500, hw);
    if (::testing::Test::HasFatalFailure()) return;
    if (seed % 2 == 0) {  // abandoned half way through the ordering
      q.begin_ordering();
      std::uint32_t next = 0;
      for (int i = 0; i < 40 && next < q.unordered_size(); ++i) {
        const Item& item = twin.at(q.id_at(next));
        if (q.order_key_at(next, Key{item.k1, item.value})) ++next;
      }
    }
    while (!q.empty()) q.pop_back();
    twin.clear();
    q.forget_unordered();
    for (std::uint32_t id = 0; id < ids; ++id) ASSERT_FALSE(q.contains(id));
    for (int op = 0; op < 300; ++op) {
      const auto id = static_cast<std::uint32_t>(rng.range(0, static_cast<int>(ids) - 1));
      const double k1 = rng.uniform() * 8.0;
      const double value = static_cast<double>(rng.range(0, 9));
      const Status st = q.push_or_update(id, Key{k1, value}, value);
      if (twin.count(id) == 0 && twin.size() == capacity) {
        ASSERT_EQ(st, Status::kCapacityExceeded);
        continue;
      }
      ASSERT_EQ(st, Status::kOk);
      twin[id] = Item{k1, value, 0};
    }
    drain(q, twin);
  }
}

}  // namespace unordered_queue_test
