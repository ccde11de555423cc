// Helpers for OpenMP loops over particles whose results must not depend on the thread count:
// contiguous index ranges per thread, and per-thread lists joined in index order.
#pragma once

#include <omp.h>

#include <cspm/types.hpp>
#include <vector>

namespace cspm {

/// Calls f(begin, end) once per thread, for contiguous equal ranges of [0, n), in parallel
/// (elementwise work only). Every parallel loop over particles splits them like this, so each
/// thread keeps working on the particles whose data it wrote last: reading data another core
/// wrote costs 2.6x more on the test machine (docs/performance.md).
template <class F>
void parallel_chunks(Index n, F&& f) {
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    f(n * t / nt, n * (t + 1) / nt);
  }
}

/// out = what collect(i, out) appends for i = 0, 1, ..., n - 1, in that order, computed in
/// parallel: each thread fills its own buffer for a contiguous range, then they are joined.
template <class T, class F>
void parallel_collect(Index n, std::vector<T>& out, F&& collect) {
  out.clear();
  static thread_local std::vector<T> buf;  // per thread and element type, kept between calls
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    buf.clear();
    for (Index i = n * t / nt, last = n * (t + 1) / nt; i < last; ++i) collect(i, buf);
#pragma omp for ordered schedule(static, 1)
    for (int k = 0; k < nt; ++k) {
#pragma omp ordered
      out.insert(out.end(), buf.begin(), buf.end());
    }
  }
}

}  // namespace cspm
