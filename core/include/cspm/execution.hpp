// The execution API: loops over particles that the core runs in parallel, with results that do
// not depend on the thread count. Plugins write per-particle or per-range code; the core owns
// the threads (plain OpenMP, a static partition into contiguous ranges).
#pragma once

#include <omp.h>

#include <algorithm>
#include <cspm/types.hpp>
#include <exception>
#include <optional>
#include <utility>
#include <vector>

namespace cspm {

/// f(i) for every i in [0, n), in parallel. f must be elementwise: the call for i may write
/// what belongs to i only (and read anything no call writes). No order is promised.
template <class F>
void for_each_particle(Index n, F&& f);

/// f(b, e) for contiguous ranges [b, e) that cover [0, n) once, in parallel (elementwise work,
/// as for for_each_particle, in blocks: a loop that vectorises, a scratch buffer per range).
/// How [0, n) is cut depends on the thread count: no result may depend on where a range starts.
template <class F>
void for_each_range(Index n, F&& f);

/// join(... join(join(init, chunk(b_0, e_0)), chunk(b_1, e_1)) ..., chunk(b_k, e_k)) for ranges
/// [b_c, e_c) that cover [0, n) in order, computed in parallel. The ranges depend on n only, and
/// the parts are joined in range order: even a floating-point sum is the same on any number of
/// threads. chunk returns a T, join(T, T) returns a T.
template <class T, class Chunk, class Join>
T reduce(Index n, T init, Chunk&& chunk, Join&& join);

/// out = what f(i, list) appends to list for i = 0, 1, ..., n - 1, in that order, computed in
/// parallel (each range into a list of its own, the lists joined in index order).
template <class T, class F>
void collect(Index n, std::vector<T>& out, F&& f);

// Any of these called while the core's loop runs on other threads (inside a parallel loop) runs
// on the calling thread alone. An exception from f, chunk or join is rethrown on the calling
// thread once the loop has ended (the one of the lowest range if several throw).

namespace detail {

/// How many ranges a parallel loop over [0, n) is cut into: one per thread (1 inside a loop).
inline int range_count() {
  return omp_in_parallel() ? 1 : omp_get_max_threads();
}

/// Where range c of nc of [0, n) begins (equal shares).
inline Index range_begin(Index n, int c, int nc) {
  return n * c / nc;
}

/// How many ranges reduce cuts [0, n) into: fixed by n alone, about one per kReduceGrain
/// indices (a range costs a call of chunk and a join), at most kReduceRanges.
inline constexpr Index kReduceRanges = 64, kReduceGrain = 512;
inline Index reduce_ranges(Index n) {
  return std::clamp<Index>(n / kReduceGrain, 1, kReduceRanges);
}

/// run(c) for c = 0 .. nc - 1: on the calling thread in order if nc == 1 (no OpenMP region: its
/// start and end cost more than a small loop), else in one region with a static schedule. An
/// exception is caught in the region and the lowest range's rethrown after it (an exception may
/// not leave an OpenMP region); the other ranges still run.
template <class Run>
void run_ranges(Index nc, Run&& run) {
  if (nc <= 1 || omp_in_parallel() || omp_get_max_threads() == 1) {
    for (Index c = 0; c < nc; ++c) run(c);
    return;
  }
  std::exception_ptr error;
  Index error_at = nc;
#pragma omp parallel for schedule(static)
  for (Index c = 0; c < nc; ++c) {
    try {
      run(c);
    } catch (...) {
#pragma omp critical(cspm_execution_error)
      if (c < error_at) {
        error = std::current_exception();
        error_at = c;
      }
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace detail

template <class F>
void for_each_range(Index n, F&& f) {
  if (n <= 0) return;
  const int nc = detail::range_count();
  if (nc == 1) {  // the common case on one thread: no region, no per-range bookkeeping
    f(Index(0), n);
    return;
  }
  detail::run_ranges(nc, [&](Index c) {
    const Index b = detail::range_begin(n, int(c), nc), e = detail::range_begin(n, int(c) + 1, nc);
    if (b < e) f(b, e);
  });
}

template <class F>
void for_each_particle(Index n, F&& f) {
  for_each_range(n, [&](Index b, Index e) {
    for (Index i = b; i < e; ++i) f(i);
  });
}

namespace detail {

/// reduce with [0, n) cut into nc ranges (1 <= nc <= kReduceRanges, fixed by n alone).
template <class T, class Chunk, class Join>
T reduce_in(Index n, Index nc, T init, Chunk&& chunk, Join&& join) {
  if (n <= 0) return init;
  nc = std::clamp<Index>(nc, 1, std::min(n, kReduceRanges));
  const auto begin = [&](Index c) { return detail::range_begin(n, int(c), int(nc)); };
  if (detail::range_count() == 1) {
    for (Index c = 0; c < nc; ++c) init = join(std::move(init), chunk(begin(c), begin(c + 1)));
    return init;
  }
  std::optional<T> parts[detail::kReduceRanges];
  detail::run_ranges(nc, [&](Index c) { parts[c].emplace(chunk(begin(c), begin(c + 1))); });
  for (Index c = 0; c < nc; ++c) init = join(std::move(init), std::move(*parts[c]));
  return init;
}

}  // namespace detail

template <class T, class Chunk, class Join>
T reduce(Index n, T init, Chunk&& chunk, Join&& join) {
  return detail::reduce_in(n, detail::reduce_ranges(n), std::move(init), chunk, join);
}

template <class T, class F>
void collect(Index n, std::vector<T>& out, F&& f) {
  out.clear();
  const int nc = detail::range_count();
  if (nc == 1 || n <= 1) {
    for (Index i = 0; i < n; ++i) f(i, out);
    return;
  }
  // The first range appends to out itself, the others to lists of the calling thread's, kept
  // between calls (no allocation once they have grown).
  static thread_local std::vector<std::vector<T>> lists;
  if (lists.size() < std::size_t(nc)) lists.resize(std::size_t(nc));
  detail::run_ranges(nc, [&, to = lists.data()](Index c) {
    std::vector<T>& list = c == 0 ? out : to[c];
    if (c > 0) list.clear();
    for (Index i = detail::range_begin(n, int(c), nc), e = detail::range_begin(n, int(c) + 1, nc);
         i < e; ++i)
      f(i, list);
  });
  for (int c = 1; c < nc; ++c)
    out.insert(out.end(), lists[std::size_t(c)].begin(), lists[std::size_t(c)].end());
}

}  // namespace cspm
