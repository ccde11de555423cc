// Helpers for OpenMP loops over particles whose results must not depend on the thread count:
// contiguous index ranges per thread, per-thread lists joined in index order; no region at all
// on a single thread, and one region for a whole run's loop (with_team) on more.
#pragma once

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cspm/types.hpp>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace cspm {

namespace detail {  // with_team's threads (parallel.cpp)
/// fn(arg, t, nt) on each thread t of the calling thread's with_team, itself as thread 0;
/// false (and nothing run) outside with_team or inside one of its jobs.
bool team_run(void (*fn)(void*, int, int), void* arg);
/// fn(arg) on the calling thread inside one OpenMP region whose other threads wait for work.
void with_team(void (*fn)(void*), void* arg);
}  // namespace detail

/// A barrier of the threads running a parallel_region's body (inside with_team: a spinning one,
/// one cache-line round trip where libgomp's makes a futex call).
void region_barrier();

/// f() on thread 0 of a parallel_region's body, then region_barrier (so every thread sees it).
template <class F>
void region_single(int t, F&& f) {
  if (t == 0) f();
  region_barrier();
}

/// body(t, nt) on each thread t of the nt of a parallel region; on a single thread body(0, 1)
/// runs without one (worksharing loops and barriers inside body then bind to that thread
/// alone). libgomp ends every region with a barrier, and every barrier makes a futex system
/// call even in a team of one: 1.3 us here, 15 % of the 1D tube's run on one thread. Inside
/// with_team, body goes to its waiting threads instead (OpenMP barriers in body bind to them).
/// As in any OpenMP region, body must not throw.
template <class F>
void parallel_region(F&& body) {
  if (omp_get_max_threads() == 1) {
    body(0, 1);
    return;
  }
  using Body = std::remove_reference_t<F>;
  if (detail::team_run([](void* b, int t, int nt) { (*static_cast<Body*>(b))(t, nt); },
                       const_cast<void*>(static_cast<const void*>(&body))))
    return;
#pragma omp parallel
  body(omp_get_thread_num(), omp_get_num_threads());
}

/// body() on the calling thread, inside one OpenMP region whose other threads wait, spinning,
/// for the work of each parallel_region that body calls: a parallel_region then costs two
/// cache-line round trips between the cores (0.13 us here when they share a cache, 1.5-2.5 us
/// when not) instead of libgomp's start and end of a region (3.4-5 us, two futex calls).
/// Outside any region, on more than one thread; otherwise body() alone. An exception from body
/// is rethrown after the region.
template <class F>
void with_team(F&& body) {
  if (omp_get_max_threads() == 1 || omp_in_parallel()) {
    body();
    return;
  }
  using Body = std::remove_reference_t<F>;
  detail::with_team([](void* b) { (*static_cast<Body*>(b))(); },
                    const_cast<void*>(static_cast<const void*>(&body)));
}

/// A split of [0, n) among the nt threads of a team: contiguous ranges in thread order, equal
/// shares n t / nt until update moves them toward equal busy times. On a host that runs one
/// core slower than the other, equal shares leave the fast core waiting; and the cores need not
/// differ alike in every loop (on the test machine, at the split that equalised the Verlet
/// filter, core 1 took 33-95 % longer than core 0 in the loops that stream the particle arrays).
class Split {
 public:
  /// Where thread t of nt starts.
  Index begin(Index n, int t, int nt) const;
  /// Moves the split toward equal times, from the busy seconds[t] of each thread t of nt in a
  /// loop split by begin (call between regions); or, given shares, in a loop where thread t did
  /// shares[t] of the work (summing to 1) whatever the split said.
  void update(const double* seconds, int nt, const double* shares = nullptr);

 private:
  std::vector<double> start_;  // thread t's start as a fraction of [0, 1]; empty: equal shares
  std::vector<double> speed_;  // update's scratch
  long generation_ = 0;        // of reset_balance: older ones are equal shares
};

/// Each thread's busy seconds in one region, for Split::update after it: a loop that balances
/// its split records them per thread (record), then updates (nothing on one thread).
class BusyTimes {
 public:
  /// Thread t of nt was busy from `start` (omp_get_wtime) until now.
  void record(int t, int nt, double start) {
    if (nt <= kMax) seconds_[t] = omp_get_wtime() - start;
    if (t == 0) team_ = nt;
  }
  /// shares: as Split::update's (given for a team of 2 only).
  void update(Split& split, const double* shares = nullptr) const {
    if (team_ > 1 && team_ <= kMax) split.update(seconds_, team_, team_ == 2 ? shares : nullptr);
  }

 private:
  static constexpr int kMax = 64;
  double seconds_[kMax];
  int team_ = 1;
};

/// Where thread t of nt starts in [0, n) in the shared split: the particle loops (the Verlet
/// filter, the ghosts, smoothing, parallel_chunks) give thread t [chunk_begin(n, t, nt),
/// chunk_begin(n, t + 1, nt)), so each thread keeps working on the rows whose pairs it wrote
/// (see parallel_chunks). No result depends on the split (every loop is elementwise or joined
/// in index order).
Index chunk_begin(Index n, int t, int nt);
/// f(b, e) for the points thread t of nt takes among n owned particles and their ghosts (all
/// points, the owned first): its owned rows in the shared split, then that share of the ghosts
/// (which come by particle). A split of all the points in one piece gave thread 0 the first
/// ghost-count x share of thread 1's particles (602 of the 10^4 explosion's 10^4).
template <class F>
void points_of(Index n, Index all, int t, int nt, F&& f) {
  f(chunk_begin(n, t, nt), chunk_begin(n, t + 1, nt));
  if (all > n) f(n + chunk_begin(all - n, t, nt), n + chunk_begin(all - n, t + 1, nt));
}
/// Split::update of the shared split (the Verlet filter calls it, per evaluation).
void rebalance(const double* seconds, int nt, const double* shares = nullptr);
/// Back to equal shares: the shared split and every loop's own.
void reset_balance();

/// Rows [lo, hi) that two threads take from opposite ends, a quarter of what is left (at least
/// `grain` rows) per take, until the takes meet: the owner of the rows walks them from one end,
/// and the other thread, done with rows of its own, helps from the far end. One compare-exchange
/// per take, about 25 per thread and call where a static split leaves one core waiting whenever
/// the host slows the other for a moment.
class TwoEndedRows {
 public:
  TwoEndedRows() = default;
  TwoEndedRows(const TwoEndedRows& o) : both_(o.both_.load(std::memory_order_relaxed)) {}
  TwoEndedRows& operator=(const TwoEndedRows& o) {
    both_.store(o.both_.load(std::memory_order_relaxed), std::memory_order_relaxed);
    return *this;
  }
  /// Rows [lo, hi) left (0 <= lo <= hi < 2^32); call outside a region, or before a barrier.
  void reset(Index lo, Index hi) { both_.store(pack(lo, hi), std::memory_order_relaxed); }
  /// The next rows [b, e) from the low end (high: from the high end); false once none are left.
  bool take(bool high, Index grain, Index& b, Index& e) {
    std::uint64_t now = both_.load(std::memory_order_relaxed);
    for (;;) {
      const Index lo = Index(now >> 32), hi = Index(now & 0xffffffffu);
      if (lo >= hi) return false;
      const Index n = std::min(hi - lo, std::max(grain, (hi - lo) / 4));
      b = high ? hi - n : lo;
      e = b + n;
      // Relaxed: the rows' inputs and outputs are ordered by the region's start and end.
      if (both_.compare_exchange_weak(now, high ? pack(lo, b) : pack(e, hi),
                                      std::memory_order_relaxed))
        return true;
    }
  }
  /// Where the takes met (once none are left).
  Index met() const { return Index(both_.load(std::memory_order_relaxed) >> 32); }

 private:
  static std::uint64_t pack(Index lo, Index hi) {
    return std::uint64_t(lo) << 32 | std::uint64_t(hi);
  }
  alignas(64) std::atomic<std::uint64_t> both_{0};  // lo << 32 | hi, a cache line of its own
};

/// Rows [0, n) of a loop on 2 threads, split at `split`: thread 0 owns [0, split) and thread 1
/// [split, n). Inward (the default), each walks its own rows toward the split, then helps with
/// the other's from the split outward (the rows either thread may own next time); outward, each
/// walks its own away from the split, then helps from the other's far end (the Verlet filter,
/// whose rows' layout grows from the split). f(b, e) per take of rows [b, e).
class TwoThreadRows {
 public:
  explicit TwoThreadRows(bool outward = false) : outward_(outward) {}
  void reset(Index n, Index split) {
    side_[0].reset(0, split);
    side_[1].reset(split, n);
    n_ = n;
    split_ = split;
  }
  /// For thread t (0 or 1) of the team; own_done() between its own rows and the other's.
  template <class F, class Done = void (*)()>
  void run(
      int t, Index grain, F&& f, Done own_done = [] {}) {
    const bool high = outward_ == (t == 0);  // which end of either side thread t takes from
    Index b, e;
    while (side_[t].take(high, grain, b, e)) f(b, e);
    own_done();
    while (side_[1 - t].take(high, grain, b, e)) f(b, e);
  }
  /// Where the takes met in thread t's own rows, once the loop is done.
  Index met(int t) const { return side_[t].met(); }
  /// Thread t's share of the rows it took (for Split::update), once the loop is done.
  double share(int t) const {
    const Index m0 = side_[0].met(), m1 = side_[1].met();
    const Index zero = outward_ ? split_ - m0 + n_ - m1 : m0 + m1 - split_;
    const double s = n_ > 0 ? double(zero) / double(n_) : 0.5;
    return t == 0 ? s : 1 - s;
  }

 private:
  bool outward_;
  TwoEndedRows side_[2];
  Index n_ = 0, split_ = 0;
};

/// Calls f(begin, end) once per thread, for contiguous ranges of [0, n) in thread order, in
/// parallel (elementwise work only): the ranges of the shared split (chunk_begin), so that each
/// thread writes the rows it wrote and read in the other loops. A line that the other core read
/// since this one last wrote it costs 10-16x a line only this core held (`cspm_microbench
/// --benchmark_filter=HostWriteAfter`: 10.5-11.5 ns against 0.65-1.0). With a split of its own
/// per loop, balanced by the loop's own times, the splits of the 10^4 explosion lay a median
/// 1 776 rows apart.
template <class F>
void parallel_chunks(Index n, F&& f) {
  parallel_region([&](int t, int nt) { f(chunk_begin(n, t, nt), chunk_begin(n, t + 1, nt)); });
}

/// f(i) for every i in [0, n), over the ranges of parallel_chunks.
template <class F>
void parallel_for(Index n, F&& f) {
  parallel_chunks(n, [&](Index b, Index e) {
    for (Index i = b; i < e; ++i) f(i);
  });
}

/// join(... join(value, chunk(b0, e0)) ..., chunk(bk, ek)) over the ranges of parallel_chunks,
/// joined in the order the threads finish: join must not care (min, max, integer sums).
template <class T, class Chunk, class Join>
T parallel_reduce(Index n, T value, Chunk&& chunk, Join&& join) {
  parallel_chunks(n, [&](Index b, Index e) {
    const T part = chunk(b, e);
#pragma omp critical(cspm_parallel_reduce)
    value = join(value, part);
  });
  return value;
}

/// out = what collect(i, out) appends for i = 0, 1, ..., n - 1, in that order, computed in
/// parallel: each thread fills its own buffer for a contiguous range, and the calling thread
/// joins them after the region, in thread order. (Joined in the region by an ordered loop,
/// libgomp's ordered section and barrier, the wall contacts of the 10^4 explosion took 7.9-9.4
/// ms per 5 runs on 2 threads, 5.5-5.7 ms joined after it.)
template <class T, class F>
void parallel_collect(Index n, std::vector<T>& out, F&& collect) {
  out.clear();
  if (omp_get_max_threads() == 1) {
    for (Index i = 0; i < n; ++i) collect(i, out);
    return;
  }
  static thread_local std::vector<T> buf;  // per thread and element type, kept between calls
  static thread_local std::vector<std::vector<T>*> parts;  // the calling thread's
  parts.assign(std::size_t(omp_get_max_threads()), nullptr);
  parallel_region([&, of = parts.data()](int t, int nt) {
    buf.clear();
    for (Index i = chunk_begin(n, t, nt), last = chunk_begin(n, t + 1, nt); i < last; ++i)
      collect(i, buf);
    of[t] = &buf;
  });
  for (const std::vector<T>* b : parts)
    if (b) out.insert(out.end(), b->begin(), b->end());
}

}  // namespace cspm
