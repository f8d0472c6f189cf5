// D* Lite (Koenig & Likhachev 2002, optimised version of their Fig. 4),
// searching backwards from the goal states so that the moving vehicle is the
// start and replanning after a move only adds h(last, start) to k_m.
//
// The search is generic over a Graph policy (a compile-time interface, no
// virtual calls in the expansion loop):
//   std::uint32_t num_states() const;
//   template <class F> void for_each_successor(std::uint32_t s, F&& f) const;   // f(t, c(s,t),
//   move) template <class F> void for_each_predecessor(std::uint32_t t, F&& f) const; // f(s,
//   c(s,t), move) template <class F> void for_each_goal(F&& f) const;                         //
//   f(goal) bool is_goal(std::uint32_t s) const; double heuristic(std::uint32_t a, std::uint32_t b)
//   const;  // consistent lower bound a -> b
// Edge costs are > 0; absent or infeasible edges are simply not reported.
//
// Memory: one double (g) per state plus the indexed heap; rhs lives in the
// heap entry because a vertex is queued exactly when g != rhs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "auvplan/core/arena.h"
#include "auvplan/core/bucket_queue.h"
#include "auvplan/core/geometry.h"
#include "auvplan/core/indexed_heap.h"
#include "auvplan/core/status.h"
#include "auvplan/core/unordered_buckets.h"

namespace auvplan {

/// A step's work budget, in ticks: kTicksPerUnit ticks are one
/// expansion-equivalent (the unit of step(n)). Every bounded operation is
/// charged before it runs and runs only if the rest of the budget covers
/// it, so `used` never exceeds the budget given.
struct Work {
  static constexpr std::uint64_t kTicksPerUnit = 1024;
  std::uint64_t left = 0;
  std::uint64_t used = 0;
  static Work units(std::uint32_t n) noexcept {
    return Work{static_cast<std::uint64_t>(n) * kTicksPerUnit, 0};
  }
  [[nodiscard]] bool afford(std::uint64_t ticks) const noexcept { return ticks <= left; }
  void charge(std::uint64_t ticks) noexcept {
    left -= ticks;
    used += ticks;
  }
  /// Whole units used, rounded up.
  [[nodiscard]] std::uint32_t used_units() const noexcept {
    return static_cast<std::uint32_t>((used + kTicksPerUnit - 1U) / kTicksPerUnit);
  }
};

struct SearchStats {
  std::uint64_t expansions = 0;            ///< vertices popped since init
  std::uint32_t last_step_expansions = 0;  ///< expansions in the last step()
  std::uint32_t last_step_work = 0;        ///< units of work charged to it (<= its budget)
  std::uint32_t queue_size = 0;
  std::uint32_t queue_capacity = 0;
  /// Largest queue size since the last restart's reset finished (or
  /// reset_high_water()); GridPlanner::Stats::queue_peak keeps the maximum
  /// over all restarts.
  std::uint32_t queue_high_water = 0;
  std::uint32_t overflows = 0;  ///< insertions refused by a full queue
  /// Work a search from scratch never does, since init, one unit each:
  /// underconsistent expansions (raises, and pops of vertices a raise
  /// queued that turn out consistent), the re-derivations of the
  /// overconsistent predecessors whose rhs went through a raised vertex,
  /// and (graphs without kSymmetric) the raised vertex's own rhs.
  std::uint64_t raise_units = 0;
};

namespace dstar_detail {
template <class G, class = void>
struct BucketQueued : std::false_type {};
template <class G>
struct BucketQueued<G, std::enable_if_t<G::kBucketQueue>> : std::true_type {};
template <class G, class = void>
struct Sweeps : std::false_type {};
template <class G>
struct Sweeps<G, std::enable_if_t<G::kSweep>> : std::true_type {};
template <class G, class = void>
struct Symmetric : std::false_type {};
template <class G>
struct Symmetric<G, std::enable_if_t<G::kSymmetric>> : std::true_type {};
}  // namespace dstar_detail

template <class Graph>
class DStarLite {
 public:
  /// The priority queue: BucketQueue where the graph asks for it
  /// (Graph::kBucketQueue; CellGraph does in 3D plain mode, where it is
  /// faster: its heap stays small and in cache), else IndexedHeap.
  using Queue =
      std::conditional_t<dstar_detail::BucketQueued<Graph>::value, BucketQueue, IndexedHeap>;
  /// Whether a search from scratch sweeps (Graph::kSweep): until its start is reached, or a change
  /// arrives, the queue is unordered in buckets of k1 (unordered_buckets.h), then it is ordered
  /// into the heap and the search goes on exactly as D* Lite. Same costs; the vertices it settles
  /// may differ among ties. Only with heuristic weight 1 (keys then never fall: the scaled
  /// heuristic is consistent). docs/design.md, "The first plan's sweep".
  static constexpr bool kSweeps = dstar_detail::Sweeps<Graph>::value;

  static constexpr std::size_t bytes_required(std::uint32_t states,
                                              std::uint32_t queue_capacity) noexcept {
    return arena_bytes_for<double>(states) + Queue::bytes_required(states, queue_capacity);
  }

  /// Takes bytes_required() from `arena`. `graph` must outlive the planner.
  [[nodiscard]] Status init(Arena& arena, const Graph& graph,
                            std::uint32_t queue_capacity) noexcept {
    graph_ = &graph;
    states_ = graph.num_states();
    g_ = arena.take<double>(states_);
    if (g_ == nullptr) return Status::kCapacityExceeded;
    const Status st = heap_.init(arena, states_, queue_capacity);
    if (st != Status::kOk) return st;
    stats_ = SearchStats{};
    stats_.queue_capacity = queue_capacity;
    ready_ = true;
    return Status::kOk;
  }

  /// Forgets all search state: the next step()s plan from scratch. O(1)
  /// here; emptying the queue (kPopTicks per entry) and clearing g
  /// (reset_ticks_per_state() per state) are done by the following step()s
  /// as part of their budget, so a new goal never stalls a control loop.
  void restart(std::uint32_t start) noexcept {
    overflow_ = false;
    raising_ = false;
    weight_ = pending_weight_;
    over_scale_ = kHeuristicShrink * weight_;
    km_ = 0.0;
    start_ = start;
    last_ = start;
    start_point_ = graph_->point(start);
    reset_next_ = 0;
    resetting_ = true;
    phase_ = Phase::kExact;
    raise_limit_ = kNoRaiseLimit;
    raise_limited_ = false;
  }

  /// Unit costs, in Work ticks (kTicksPerUnit = one expansion, which
  /// relaxes kDegree predecessors: kMoves in plain mode, kHeadings states of
  /// one cell in lattice mode). Removing one queue entry during a reset
  /// (two stores, no sift) is charged 1/kDegree of an expansion; clearing g is a store
  /// of one double, 1/(16 kDegree) of an expansion (2D plain: 128 states per
  /// unit, 3D plain: 416, 3D lattice: 432). Re-deriving one state
  /// (state_changed) costs kDegree successor evaluations: one unit.
  static constexpr int kDegree = Graph::kHeadings == 1 ? Graph::kMoves : Graph::kHeadings;
  static constexpr std::uint64_t kExpansionTicks = Work::kTicksPerUnit;
  static constexpr std::uint64_t kPopTicks = Work::kTicksPerUnit / kDegree;
  /// Moving one entry from a bucket list into the queue's heap
  /// (BucketQueue::settle(): an unlink and a sift-up) is 1/32 of an expansion.
  static constexpr std::uint64_t kMoveTicks = Work::kTicksPerUnit / 32U;
  static constexpr std::uint64_t kResetStatesPerUnit = 16U * static_cast<std::uint64_t>(kDegree);
  /// States cleared per unit of budget (kept under its old name).
  static constexpr std::uint64_t kResetPerExpansion = kResetStatesPerUnit;
  /// Graph::kSymmetric (optional): c(s,t) == c(t,s), bit for bit, for
  /// every edge, and t is a predecessor of s exactly when it is a
  /// successor. A raise then derives its rhs in the same scan that checks
  /// it (continue_raise()).
  static constexpr bool kSymmetricGraph = dstar_detail::Symmetric<Graph>::value;

  /// The vehicle is now at `start`. O(1); the cost is paid in later steps.
  void set_start(std::uint32_t start) noexcept { start_ = start; }

  /// Inflates the heuristic by `weight` >= 1 in the keys of overconsistent
  /// states (underconsistent ones keep the plain heuristic, as in Anytime
  /// D*, so that a raise is never hidden behind an inflated key). 1, the
  /// default, gives optimal paths; w > 1 paths of cost <= w x optimal,
  /// usually after fewer expansions. Takes effect at the next restart()
  /// (stored keys and k_m were computed with the old weight). False, and
  /// nothing changes, for w < 1, w > kMaxHeuristicWeight or NaN. O(1).
  bool set_heuristic_weight(double weight) noexcept {
    if (!(weight >= 1.0) || !(weight <= kMaxHeuristicWeight)) return false;
    pending_weight_ = weight;
    return true;
  }
  /// The weight the current search runs with. O(1).
  [[nodiscard]] double heuristic_weight() const noexcept { return weight_; }
  /// The weight the next restart() takes. O(1).
  [[nodiscard]] double pending_heuristic_weight() const noexcept { return pending_weight_; }
  static constexpr double kMaxHeuristicWeight = 1e6;

  /// The outgoing edges of `s` may have changed: recompute rhs(s). O(degree);
  /// during a first plan's sweep not ordered by order_queue() first, the
  /// whole ordering as well, O(q log q) for q queued states (GridPlanner
  /// always orders first, within its budget).
  /// Returns whether the search had to do it (false while a restart is
  /// pending: the fresh search will see the change anyway).
  bool state_changed(std::uint32_t s) noexcept {
    if (resetting_) return false;
    if (phase_ != Phase::kExact) {
      // a caller that did not order_queue() first: order it now, whole
      Work all{~std::uint64_t{0} / 2U, 0};
      (void)order_queue(all);
    }
    sync_start();
    if (graph_->is_goal(s)) return true;
    set_rhs(s, best_through_successors(s));
    return true;
  }

  /// run() stops (kInProgress, raise_limited() true) once
  /// stats().raise_units reaches `units` (a total since init), so that the
  /// caller can restart a repair that costs more than a fresh plan would;
  /// it may pass it by the re-derivations of one raise (kDegree). restart()
  /// lifts it. O(1).
  void set_raise_limit(std::uint64_t units) noexcept { raise_limit_ = units; }
  static constexpr std::uint64_t kNoRaiseLimit = ~std::uint64_t{0};
  /// Whether the last run() stopped at the raise limit. O(1).
  [[nodiscard]] bool raise_limited() const noexcept { return raise_limited_; }

  /// From now on, expansions set bit s of `marks` (s >> 6 word, s & 63 bit)
  /// for every state s whose g they change (one OR per expansion); the
  /// caller clears them. A restart's reset changes every g without marking.
  /// nullptr (the default): no marks. O(1).
  void set_change_marks(std::uint64_t* marks) noexcept { marks_ = marks; }

  /// Orders a sweeping search's queue into the heap within `w` (kPopTicks
  /// per entry, then kPopTicks x (1 + log4 size) per inner node), as a map
  /// change needs before state_changed() (which otherwise does it whole).
  /// True once the queue is an exact heap, at once when it is one already.
  /// O(size log size) in all, sliced by `w`.
  bool order_queue(Work& w) noexcept {
    if constexpr (kSweeps) {
      if (phase_ == Phase::kExact) return true;
      if (phase_ == Phase::kSweep) begin_ordering();
      return continue_ordering(w);
    } else {
      (void)w;
      return true;
    }
  }
  /// Whether the queue is unordered or being ordered (a first plan's
  /// sweep). O(1).
  [[nodiscard]] bool sweeping() const noexcept { return phase_ != Phase::kExact; }

  /// Whether a restart's reset is still pending.
  [[nodiscard]] bool resetting() const noexcept { return resetting_; }
  /// Whether the queue has refused an insertion since the last restart().
  [[nodiscard]] bool overflowed() const noexcept { return overflow_; }
  /// Starts a new high-water mark at the current queue size. O(1).
  void reset_high_water() noexcept { heap_.reset_high_water(); }

  /// At most `max_expansions` expansion-equivalents of work (run()).
  [[nodiscard]] Status step(std::uint32_t max_expansions) noexcept {
    Work w = Work::units(max_expansions);
    return run(w);
  }

  /// Continues a pending reset, a pending raise, then expands vertices, all
  /// charged to `w` (an expansion, and each predecessor an underconsistent
  /// expansion re-derives, is one unit; see the unit costs above). Returns
  /// kOk when the start is consistent (path cost final), kNoPath when it is
  /// consistent and unreachable, kInProgress when the budget ran out first
  /// (or the raise limit was reached: raise_limited()),
  /// and kCapacityExceeded once the queue has refused an insertion (until
  /// restart()). O(budget * degree * log queue); a sweep's expansion is
  /// O(degree) plus the scan of empty buckets to the next entry, at most
  /// IndexedHeap's ring (256 reads, uncharged; O(1) amortised).
  [[nodiscard]] Status run(Work& w) noexcept {
    sync_start();
    const std::uint64_t used0 = w.used;
    std::uint32_t n = 0;
    Status result = Status::kInProgress;
    raise_limited_ = false;
    if (resetting_ && !continue_reset(w)) {
      stats_.last_step_expansions = 0;
      stats_.last_step_work = static_cast<std::uint32_t>(
          (w.used - used0 + Work::kTicksPerUnit - 1U) / Work::kTicksPerUnit);
      return result;
    }
    for (;;) {
      if (overflow_) {
        result = Status::kCapacityExceeded;
        break;
      }
      if constexpr (kSweeps) {
        if (phase_ == Phase::kSweep) {
          const std::uint32_t at = heap_.unordered_front();
          if (at == Queue::kAbsent || sweep_reached_start() ||
              sweep_reopens_ > kReopenFloor + sweep_pops_ / kReopenShare) {
            begin_ordering();
            continue;
          }
          if (!w.afford(kExpansionTicks)) break;
          w.charge(kExpansionTicks);
          ++n;
          sweep_expand(at);
          continue;
        }
        if (phase_ == Phase::kOrdering) {
          if (!continue_ordering(w)) break;
          continue;
        }
      }
      if (raising_) {
        if (!continue_raise(w)) break;
        continue;
      }
      if constexpr (Queue::kSettles) {
        // the queue's top must be its minimum: move waiting buckets into
        // its heap first, kMoveTicks per entry moved
        std::uint64_t moves = w.left / kMoveTicks;
        const std::uint64_t offered = moves;
        const bool settled = heap_.settle(moves);
        w.charge((offered - moves) * kMoveTicks);
        if (!settled) break;
      }
      if (start_consistent()) {
        // the start may stay overconsistent (g > rhs): rhs(start) is its cost
        result = rhs(start_) == kInfinity ? Status::kNoPath : Status::kOk;
        break;
      }
      if (stats_.raise_units >= raise_limit_) {
        raise_limited_ = true;
        break;
      }
      if (!w.afford(kExpansionTicks)) break;
      w.charge(kExpansionTicks);
      ++n;
      expand_top();
    }
    stats_.last_step_expansions = n;
    stats_.last_step_work = static_cast<std::uint32_t>((w.used - used0 + Work::kTicksPerUnit - 1U) /
                                                       Work::kTicksPerUnit);
    stats_.expansions += n;
    stats_.queue_size = heap_.size();
    stats_.queue_high_water = heap_.high_water();
    return result;
  }

  /// Search values; kInfinity everywhere while a restart is pending.
  [[nodiscard]] double g(std::uint32_t s) const noexcept { return resetting_ ? kInfinity : g_[s]; }
  /// rhs(s) = min over successors t of c(s,t) + g(t) (0 at a goal): O(1)
  /// for a consistent state, O(degree) for a queued one (the queue holds
  /// a bound for some: see continue_raise()).
  [[nodiscard]] double rhs(std::uint32_t s) const noexcept {
    if (resetting_) return kInfinity;
    if (!heap_.contains(s)) return g_[s];
    return graph_->is_goal(s) ? 0.0 : best_through_successors(s);
  }
  [[nodiscard]] std::uint32_t start() const noexcept { return start_; }
  /// Cost-to-go of the start once step() returned kOk: rhs(start), which is
  /// final even while the start itself is still queued.
  [[nodiscard]] double start_cost() const noexcept { return rhs(start_); }
  [[nodiscard]] const SearchStats& stats() const noexcept { return stats_; }
  [[nodiscard]] bool ready() const noexcept { return ready_; }

  /// The successor t of s minimising c(s,t) + g(t), or kNone. O(degree).
  static constexpr std::uint32_t kNone = 0xFFFFFFFFU;
  [[nodiscard]] std::uint32_t best_successor(std::uint32_t s, double& step_cost) const noexcept {
    std::uint32_t best = kNone;
    double best_total = kInfinity;
    graph_->for_each_successor(s, [&](std::uint32_t t, double c, int /*move*/) {
      const double total = c + g_[t];
      if (total < best_total) {
        best_total = total;
        best = t;
        step_cost = c;
      }
    });
    return best;
  }

 private:
  // Empties the queue, then clears the next slice of g; when done, seeds
  // the goals (kHeadings heap insertions, part of the last slice). Returns
  // whether the reset is complete.
  bool continue_reset(Work& w) noexcept {
    while (!heap_.empty()) {
      if (!w.afford(kPopTicks)) return false;
      w.charge(kPopTicks);
      heap_.pop_back();  // O(1): a pop_top would sift through log(size) levels
    }
    const std::uint64_t quota = w.left * kResetStatesPerUnit / Work::kTicksPerUnit;
    const std::uint64_t left = states_ - reset_next_;
    const auto n = static_cast<std::uint32_t>(quota < left ? quota : left);
    for (std::uint32_t i = 0; i < n; ++i) g_[reset_next_ + i] = kInfinity;
    reset_next_ += n;
    w.charge((static_cast<std::uint64_t>(n) * Work::kTicksPerUnit + kResetStatesPerUnit - 1U) /
             kResetStatesPerUnit);
    if (reset_next_ < states_) return false;
    resetting_ = false;
    heap_.forget_unordered();  // an abandoned sweep's ring, O(ring)
    heap_.reset_high_water();
    if constexpr (kSweeps) {
      if (weight_ == 1.0) {
        heap_.begin_unordered(0);
        phase_ = Phase::kSweep;
        sweep_pops_ = 0;
        sweep_reopens_ = 0;
      }
    }
    graph_->for_each_goal([this](std::uint32_t goal) { set_rhs(goal, 0.0); });
    return true;
  }

  // ---- The sweep (a search from scratch, unordered queue) -------------
  // Correctness does not rest on the order of expansions: D* Lite's
  // invariants (rhs(s) is the best one-step value through the successors'
  // g, and the queue holds exactly the inconsistent states) hold after each
  // of them, in any order; and when they hold, every consistent state with
  // a key at or below the queue's smallest one has its exact cost-to-goal
  // (follow the best successors: a state reached through g values that are
  // too low or too high ends at an inconsistent state with a key no larger,
  // by the heuristic's consistency). So the sweep expands the states of the
  // lowest bucket in any order; a state settled too early is reopened when
  // a cheaper value reaches it (overconsistent again, queued again), as in
  // A* with an inconsistent order. Once the lowest bucket reaches the
  // start's key, the queue is ordered into the heap and D* Lite's own
  // loop ends the search with its exact stop test.

  // Whether the front bucket has reached the start's key (rhs(start) +
  // k_m: h(start, start) = 0): every entry in a higher bucket has a larger
  // k1, those in the front bucket are left to the exact heap.
  bool sweep_reached_start() const noexcept {
    const std::uint32_t at = heap_.slot(start_);
    const double rs = at == Queue::kAbsent ? g_[start_] : heap_.value_at(at);
    if (rs == kInfinity) return false;
    return heap_.front_bucket() >= unordered_detail::bucket_of(rs + km_);
  }

  // The sweep gives way to the exact order when more than 1/kReopenShare of
  // its expansions (past kReopenFloor) settle a state again: on open water
  // whole plateaus of equal keys share a bucket, and their arbitrary order
  // then settles states before their best value arrives, over and over
  // (docs/performance.md). The heap's k2 order settles each state once.
  static constexpr std::uint64_t kReopenShare = 16;
  static constexpr std::uint64_t kReopenFloor = 256;

  // An expansion of the sweep: the same arithmetic as expand_top's
  // overconsistent branch (every queued state is overconsistent here: no
  // cost has risen since the restart), with the bucket of k1 for the key.
  void sweep_expand(std::uint32_t at_u) noexcept {
    const std::uint32_t u = heap_.id_at(at_u);
    const double rhs_u = heap_.value_at(at_u);
    const Cell pu = graph_->point(u);
    const std::uint64_t b = heap_.window_bucket(key_at(pu, g_[u], rhs_u).k1);
    if (b > heap_.front_bucket()) {  // its key rose (the start moved): later
      (void)heap_.unordered_update_at(at_u, u, b, rhs_u);
      return;
    }
    ++sweep_pops_;
    if (g_[u] != kInfinity) ++sweep_reopens_;  // settled before, too early
    g_[u] = rhs_u;
    mark_changed(u);
    heap_.unordered_erase(at_u);
    const double gu = rhs_u;
    graph_->for_each_predecessor(u, [&](std::uint32_t p, double c, int move) {
      if (graph_->is_goal(p)) return;
      const double candidate = c + gu;
      const std::uint32_t at = heap_.slot(p);
      const double gp = g_[p];
      const double rhs_p = at == Queue::kAbsent ? gp : heap_.value_at(at);
      if (!(candidate < rhs_p)) return;
      if (candidate == gp) {  // queued (rhs_p < gp), consistent now
        heap_.unordered_erase(at);
        return;
      }
      const Key kp = key_at(MoveTable<Graph::kDims>::before(pu, move), gp, candidate);
      if (heap_.unordered_update_at(at, p, heap_.window_bucket(kp.k1), candidate) != Status::kOk) {
        overflow_ = true;
        ++stats_.overflows;
      }
    });
  }

  void begin_ordering() noexcept {
    phase_ = Phase::kOrdering;
    order_next_ = 0;
    heapify_next_ = kNotStarted;
    heap_.begin_ordering();
  }
  static constexpr std::uint32_t kNotStarted = 0xFFFFFFFFU;

  // Gives every entry its key (the queue may move it out of the slots to
  // heapify: BucketQueue lists the ones in its window), then heapifies
  // (Floyd: sift down each inner node from the last one). False when the
  // budget ran out first.
  bool continue_ordering(Work& w) noexcept {
    while (order_next_ < heap_.unordered_size()) {
      if (!w.afford(kPopTicks)) return false;
      w.charge(kPopTicks);
      const std::uint32_t id = heap_.id_at(order_next_);
      if (heap_.order_key_at(order_next_, key_of(id, g_[id], heap_.value_at(order_next_)))) {
        ++order_next_;  // else the slot holds another unkeyed entry now
      }
    }
    if (heapify_next_ == kNotStarted) {
      const std::uint32_t n = heap_.unordered_size();
      heapify_next_ = Queue::inner_nodes(n);
      std::uint64_t levels = 1;
      for (std::uint64_t span = 1; span < n; span *= Queue::kArity) ++levels;
      sift_ticks_ = kPopTicks * levels;
    }
    while (heapify_next_ > 0) {
      if (!w.afford(sift_ticks_)) return false;
      w.charge(sift_ticks_);
      --heapify_next_;
      heap_.heapify_at(heapify_next_);
    }
    phase_ = Phase::kExact;
    return true;
  }

  // The second half of an underconsistent expansion of raise_u_ (g now
  // inf): every predecessor p whose rhs went through it is told, then u's
  // own rhs is derived, one unit. A consistent p is queued as
  // underconsistent without re-deriving it (its key is g + h whatever its
  // rhs; its pop re-derives it, and finds a tie if it has one); an
  // underconsistent p needs nothing; an overconsistent p is re-derived
  // here, one unit each. u's rhs comes last, so that with skip_doomed() it
  // leaves out the vertices just queued for a raise (the predecessors that
  // went through u: their old g would hand u a value that is raised again
  // at once, and the same for their predecessors, down the whole region).
  // The walk resumes in the next step when the budget runs out; the
  // predecessors done so far are a bit mask (bit: move in plain mode, the
  // predecessor's heading in lattice mode), so a map change in between
  // that adds or drops predecessors cannot make the walk skip one (the
  // changed ones are re-derived by the planner anyway).
  bool continue_raise(Work& w) noexcept {
    bool done = true;
    const std::uint32_t u = raise_u_;
    const double g_old = raise_g_old_;
    const Cell pu = graph_->point(u);
    graph_->for_each_predecessor(u, [&](std::uint32_t p, double c, int move) {
      if (!done) return;
      const int bit = Graph::kHeadings == 1 ? move : graph_->heading_of(p);
      const std::uint32_t mask = 1U << static_cast<unsigned>(bit);
      if ((raise_done_ & mask) != 0U) return;
      const std::uint32_t at = heap_.slot(p);
      const double gp = g_[p];
      const double stored = at == Queue::kAbsent ? gp : heap_.value_at(at);
      if (graph_->is_goal(p) || stored != c + g_old || gp < stored) {
        raise_done_ |= mask;  // not through u, or underconsistent already
        return;
      }
      if (stored == gp) {
        // consistent (or queued with rhs = g): underconsistent from now on
        const Key kp = raise_key(MoveTable<Graph::kDims>::before(pu, move), gp, kInfinity);
        if (heap_.update_at(at, p, kp, kInfinity) != Status::kOk) {
          overflow_ = true;
          ++stats_.overflows;
        }
        raise_done_ |= mask;
        return;
      }
      if (!w.afford(kExpansionTicks)) {
        done = false;
        return;
      }
      w.charge(kExpansionTicks);
      ++stats_.raise_units;
      raise_done_ |= mask;
      set_rhs(p, gp == kInfinity ? raised_rhs(p) : best_through_successors(p));
    });
    if (!done) return false;
    if (!raise_rhs_pending_) {
      raising_ = false;
      return true;
    }
    if (!w.afford(kExpansionTicks)) return false;
    w.charge(kExpansionTicks);
    ++stats_.raise_units;
    const double r = raised_rhs(u);
    const std::uint32_t at = heap_.slot(u);
    if (r == kInfinity) {
      if (at != Queue::kAbsent) heap_.remove(u);  // g = rhs = inf: consistent
    } else if (heap_.update_at(at, u, raise_key(pu, kInfinity, r), r) != Status::kOk) {
      overflow_ = true;
      ++stats_.overflows;
    }
    raising_ = false;
    return true;
  }

  // Whether a raised vertex's rhs leaves out its successors that are queued
  // as underconsistent (raised_rhs()). Each such t is popped (key g(t) + h)
  // before the key u would have through it (c + g(t) + h at least, the
  // heuristic being consistent and scaled by 1 - 2^-26), or lowered first
  // (only with weight 1 is its lower key sure to come first), and then
  // either is raised (so u's rhs never went through it), or offers its g
  // to u as a lowered vertex does: popped consistent, or made consistent
  // by a candidate or a map change while queued (it then stays queued,
  // rhs = g, until its pop offers it; set_rhs(), expand_top()).
  bool skip_doomed() const noexcept { return weight_ == 1.0; }

  // rhs of a raised vertex (g = inf).
  double raised_rhs(std::uint32_t s) const noexcept {
    if (graph_->is_goal(s)) return 0.0;
    if (!skip_doomed()) return best_through_successors(s);
    double best = kInfinity;
    for_each_finite_successor(s, [&](std::uint32_t t, double c, int /*move*/) {
      const std::uint32_t at = heap_.slot(t);
      if (at != Queue::kAbsent && g_[t] < heap_.value_at(at)) return;
      const double total = c + g_[t];
      if (total < best) best = total;
    });
    return best;
  }

  Key key_of(std::uint32_t s, double g, double rhs) const noexcept {
    return key_at(graph_->point(s), g, rhs);
  }
  // The same key from the state's grid cell (the heuristic is a function of
  // cells; point() costs two divisions, so the loop derives it instead).
  [[gnu::always_inline]] Key key_at(const Cell& pt, double g, double rhs) const noexcept {
    const double m = g < rhs ? g : rhs;
    const double scale = g > rhs ? over_scale_ : kHeuristicShrink;
    return Key{m + graph_->heuristic(start_point_, pt) * scale + km_, m};
  }

  // key_at() for the raise path, out of line: inlined there as well, it
  // made GCC stop inlining the heuristic into the lowering loop (+4 %
  // instructions on a first plan).
  [[gnu::noinline]] Key raise_key(const Cell& pt, double g, double rhs) const noexcept {
    return key_at(pt, g, rhs);
  }

  // The heuristic in the keys, and in k_m, is scaled by 1 - 2^-26. With the
  // exact one, k1(s) == k1(t) in exact arithmetic whenever the edge s -> t
  // points straight away from the start (h(t) = h(s) + c(s,t)), and only k2
  // orders t (the vertex s's value came from) first; but the two k1 sums
  // round independently, so t came out one ulp above s about as often as
  // not, s was settled on t's stale g during a raise, and was raised and
  // lowered again (a 6.5x replan on a maze, docs/performance.md). Scaled,
  // k1(s) - k1(t) >= 2^-26 c(s,t) in exact arithmetic: over 64 ulps of k1
  // while k1 < 2^20 c(s,t), so rounding no longer inverts the order. The
  // scaled heuristic is still consistent: path costs stay optimal.
  static constexpr double kHeuristicShrink = 1.0 - 0x1p-26;

  void sync_start() noexcept {
    if (start_ != last_) {
      // the larger scale: every stored key stays a lower bound of its
      // key from the new start (triangle inequality), whichever scale it has
      km_ += graph_->heuristic(last_, start_) * over_scale_;
      last_ = start_;
      start_point_ = graph_->point(start_);
    }
  }

  // The loop condition of D* Lite, made safe for rounding: g + h sums that
  // are equal in exact arithmetic (a vertex on an optimal path and the start)
  // may differ by an ulp, and the k2 tie-break that decides such ties
  // exactly is then lost. So keys within a relative 1e-10 of the start's
  // count as not above it; this only expands a few extra near-tied vertices.
  bool start_consistent() const noexcept {
    const double gs = g_[start_];
    const std::uint32_t at = heap_.slot(start_);
    const double rs = at == Queue::kAbsent ? gs : heap_.value_at(at);
    if (rs > gs) return false;
    const Key top = heap_.top_key();
    if (top.k1 == kInfinity) return true;
    // key_of(start_): h(start, start) is exactly 0
    const double m = gs < rs ? gs : rs;
    const Key ks{m + km_, m};
    if (ks.k1 == kInfinity) return false;
    const double slack = 1e-10 * (ks.k1 < 1.0 ? 1.0 : ks.k1);
    return top.k1 > ks.k1 + slack;
  }

  // min over successors t of c(s,t) + g(t): only those with a finite g can
  // contribute, so a graph with for_each_successor_if reads no occupancy
  // and no edge cost for the others (most re-derived states after a
  // discovery lie outside the searched region: all their successors are
  // at inf). The same value either way.
  double best_through_successors(std::uint32_t s) const noexcept {
    double best = kInfinity;
    for_each_finite_successor(s, [&](std::uint32_t t, double c, int /*move*/) {
      const double total = c + g_[t];
      if (total < best) best = total;
    });
    return best;
  }

  // Calls f(t, c(s,t), move) for the successors t of s with g(t) < inf, in
  // the graph's order. O(degree); with a graph that has
  // for_each_successor_if, no edge cost is computed for the others.
  template <class F>
  void for_each_finite_successor(std::uint32_t s, F&& f) const {
    if (resetting_) return;
    successors_if(
        *graph_, s, [this](std::uint32_t t) { return g_[t] != kInfinity; }, f, 0);
  }

  template <class G, class K, class F>
  static auto successors_if(const G& g, std::uint32_t s, K&& keep, F&& f, int)
      -> decltype(g.for_each_successor_if(s, keep, f), void()) {
    g.for_each_successor_if(s, keep, f);
  }
  template <class G, class K, class F>
  static void successors_if(const G& g, std::uint32_t s, K&& keep, F&& f, long) {
    g.for_each_successor(s, [&](std::uint32_t t, double c, int move) {
      if (keep(t)) f(t, c, move);
    });
  }

  // UpdateVertex with the new rhs: queued iff inconsistent, except that an
  // underconsistent s made consistent stays queued (rhs = g): a raise may
  // have left it out (raised_rhs()), and its pop offers its g.
  void set_rhs(std::uint32_t s, double value) noexcept {
    if constexpr (kSweeps) {
      if (phase_ == Phase::kSweep) {  // seeding the goals
        const std::uint32_t at = heap_.slot(s);
        if (value != g_[s]) {
          const std::uint64_t b = heap_.window_bucket(key_of(s, g_[s], value).k1);
          if (heap_.unordered_update_at(at, s, b, value) != Status::kOk) {
            overflow_ = true;
            ++stats_.overflows;
          }
        } else if (at != Queue::kAbsent) {
          heap_.unordered_erase(at);
        }
        return;
      }
    }
    const std::uint32_t at = heap_.slot(s);
    const bool keep = value == g_[s] && at != Queue::kAbsent && g_[s] < heap_.value_at(at);
    if (value != g_[s] || keep) {
      if (heap_.update_at(at, s, key_of(s, g_[s], value), value) != Status::kOk) {
        overflow_ = true;
        ++stats_.overflows;
      }
    } else if (at != Queue::kAbsent) {
      heap_.remove(s);
    }
  }

  void mark_changed(std::uint32_t s) noexcept {
    if (marks_ != nullptr) marks_[s >> 6U] |= 1ULL << (s & 63U);
  }

  void expand_top() noexcept {
    const typename Queue::Entry top = heap_.top();
    const std::uint32_t u = top.id;
    double rhs_u = top.value;
    const Cell pu = graph_->point(u);
    const Key k_new = key_at(pu, g_[u], rhs_u);
    if (heap_.top_below(k_new)) {                 // top.key < k_new, on the stored integer key
      (void)heap_.update_at(0, u, k_new, rhs_u);  // already queued: cannot fail
      return;
    }
    if (!(g_[u] > rhs_u)) {
      // underconsistent, or consistent (queued by a raise without being
      // re-derived, or left queued by set_rhs()): the stored rhs is only
      // known to be >= g, so re-derive it first
      const double g_old = g_[u];
      ++stats_.raise_units;
      const bool goal = graph_->is_goal(u);
      double r = goal ? 0.0 : kInfinity;
      double r_raised = r;  // rhs once raised (raised_rhs())
      if (kSymmetricGraph && !goal && skip_doomed()) {
        // one scan for both: the successors that went through u are the
        // predecessors continue_raise() queues (same edges, same costs)
        for_each_finite_successor(u, [&](std::uint32_t t, double c, int /*move*/) {
          const double gt = g_[t];
          const double total = c + gt;
          if (total < r) r = total;
          if (!(total < r_raised)) return;
          const std::uint32_t at = heap_.slot(t);
          const double stored = at == Queue::kAbsent ? gt : heap_.value_at(at);
          if (gt < stored || (stored == gt && gt == c + g_old)) return;
          r_raised = total;
        });
      } else if (!goal) {
        r = best_through_successors(u);
        r_raised = r;
      }
      if (r > g_old) {
        // raise u; without kSymmetricGraph and with skip_doomed(), its
        // entry waits for continue_raise() to derive its rhs
        g_[u] = kInfinity;
        mark_changed(u);
        raise_rhs_pending_ = !kSymmetricGraph && skip_doomed();
        if (!raise_rhs_pending_) {
          if (r_raised == kInfinity) {
            heap_.pop_top();  // g = rhs = inf: consistent
          } else {
            (void)heap_.update_at(0, u, raise_key(pu, kInfinity, r_raised), r_raised);
          }
        }
        raising_ = true;
        raise_u_ = u;
        raise_g_old_ = g_old;
        raise_done_ = 0;
        return;
      }
      if (r < g_old || !skip_doomed()) {
        if (r < g_old) {
          (void)heap_.update_at(0, u, raise_key(pu, g_old, r), r);
        } else {
          heap_.pop_top();  // consistent
        }
        return;
      }
      // consistent: a raise may have left it out (raised_rhs()), so it
      // offers its g to its predecessors as a settled vertex does
      rhs_u = g_old;
    }
    // overconsistent: settle u and offer it to its predecessors. One slot
    // lookup per predecessor serves both the rhs read and the update.
    g_[u] = rhs_u;
    mark_changed(u);
    heap_.pop_top();
    const double gu = rhs_u;
    graph_->for_each_predecessor(u, [&](std::uint32_t p, double c, int move) {
      if (graph_->is_goal(p)) return;
      const double candidate = c + gu;
      const std::uint32_t at = heap_.slot(p);
      const double gp = g_[p];
      const double rhs_p = at == Queue::kAbsent ? gp : heap_.value_at(at);
      if (!(candidate < rhs_p)) return;
      // candidate == gp: consistent now, but it stays queued (rhs = g), so
      // that its pop offers g to the raised vertices that left it out
      const Key kp = key_at(MoveTable<Graph::kDims>::before(pu, move), gp, candidate);
      if (heap_.update_at(at, p, kp, candidate) != Status::kOk) {
        overflow_ = true;
        ++stats_.overflows;
      }
    });
  }

  const Graph* graph_ = nullptr;
  std::uint32_t states_ = 0;
  double* g_ = nullptr;
  std::uint64_t* marks_ = nullptr;  ///< see set_change_marks()
  Queue heap_;
  double km_ = 0.0;
  double weight_ = 1.0;                   ///< heuristic weight of the current search
  double pending_weight_ = 1.0;           ///< the one the next restart() takes
  double over_scale_ = kHeuristicShrink;  ///< kHeuristicShrink x weight_
  std::uint32_t start_ = 0;
  std::uint32_t last_ = 0;
  Cell start_point_{};  ///< graph_->point(start_), kept with start_
  bool overflow_ = false;
  bool ready_ = false;
  bool resetting_ = false;
  std::uint32_t reset_next_ = 0;
  enum class Phase : std::uint8_t { kExact, kSweep, kOrdering };
  Phase phase_ = Phase::kExact;      ///< see kSweeps
  std::uint32_t order_next_ = 0;     ///< next slot to give its key
  std::uint32_t heapify_next_ = 0;   ///< inner nodes left to sift down
  std::uint64_t sift_ticks_ = 0;     ///< charge of one sift-down
  std::uint64_t sweep_pops_ = 0;     ///< the sweep's expansions so far
  std::uint64_t sweep_reopens_ = 0;  ///< of which settled a state again
  bool raising_ = false;             ///< an underconsistent expansion is half done
  bool raise_rhs_pending_ = false;   ///< continue_raise() derives raise_u_'s rhs last
  std::uint32_t raise_u_ = 0;
  double raise_g_old_ = 0.0;
  std::uint32_t raise_done_ = 0;
  std::uint64_t raise_limit_ = kNoRaiseLimit;  ///< see set_raise_limit()
  bool raise_limited_ = false;
  SearchStats stats_;
};

}  // namespace auvplan
