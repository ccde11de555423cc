// Helpers for OpenMP loops over particles whose results must not depend on the thread count:
// contiguous index ranges per thread, per-thread lists joined in index order; no region at all
// on a single thread.
#pragma once

#include <omp.h>

#include <cspm/types.hpp>
#include <vector>

namespace cspm {

/// body(t, nt) on each thread t of the nt of a parallel region; on a single thread body(0, 1)
/// runs without one (worksharing loops and barriers inside body then bind to that thread
/// alone). libgomp ends every region with a barrier, and every barrier makes a futex system
/// call even in a team of one: 1.3 us here, 15 % of the 1D tube's run on one thread.
template <class F>
void parallel_region(F&& body) {
  if (omp_get_max_threads() == 1) {
    body(0, 1);
    return;
  }
#pragma omp parallel
  body(omp_get_thread_num(), omp_get_num_threads());
}

/// Where thread t of nt starts in [0, n): every parallel loop over particles gives thread t
/// [chunk_begin(n, t, nt), chunk_begin(n, t + 1, nt)), so each thread keeps working on the
/// particles whose data it wrote last (reading data another core wrote costs 2.6x more on the
/// test machine, docs/performance.md). Equal shares n t / nt until rebalance moves them; no
/// result depends on the split (every loop is elementwise or joined in index order).
Index chunk_begin(Index n, int t, int nt);
/// Moves the split toward equal times, from the busy seconds[t] of each thread t of nt in a
/// loop split by chunk_begin (call between regions; the Verlet filter does, per evaluation).
/// On a host that runs one core slower than the other, equal shares leave the fast core
/// waiting.
void rebalance(const double* seconds, int nt);
/// Back to equal shares.
void reset_balance();

/// Calls f(begin, end) once per thread, for the contiguous ranges of [0, n) of chunk_begin, in
/// parallel (elementwise work only).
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
/// parallel: each thread fills its own buffer for a contiguous range, then they are joined.
template <class T, class F>
void parallel_collect(Index n, std::vector<T>& out, F&& collect) {
  out.clear();
  if (omp_get_max_threads() == 1) {
    for (Index i = 0; i < n; ++i) collect(i, out);
    return;
  }
  static thread_local std::vector<T> buf;  // per thread and element type, kept between calls
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    buf.clear();
    for (Index i = chunk_begin(n, t, nt), last = chunk_begin(n, t + 1, nt); i < last; ++i)
      collect(i, buf);
#pragma omp for ordered schedule(static, 1)
    for (int k = 0; k < nt; ++k) {
#pragma omp ordered
      out.insert(out.end(), buf.begin(), buf.end());
    }
  }
}

}  // namespace cspm
