// Joining neighbour rows built in parallel: each thread fills a contiguous range of rows (thread
// 0 into Neighbours::j itself, the others into buffers of their own), then the buffers follow.
#pragma once

#include <algorithm>
#include <cspm/big_vector.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/parallel.hpp>
#include <vector>

namespace cspm {

/// Call from every thread t of the nt of a parallel region (it holds a barrier), after thread t
/// has written rows [first, last): their entries in buf[0, count) (thread 0: in out.j[0, count)
/// itself, its rows come first; buf is then unused) and out.offset[i + 1] relative to its
/// buffer. Makes the offsets absolute and copies the other threads' entries into out.j. `base`
/// (nt + 1 entries, base[0] = 0) is shared by the threads.
template <int Dim>
void join_thread_rows(int t, int nt, Index first, Index last, const NeighbourIndex* buf,
                      Index count, std::vector<Index>& base, Neighbours<Dim>& out) {
  base[std::size_t(t) + 1] = count;
  region_barrier();
  region_single(t, [&] {  // then every thread sees the sizes
    for (int m = 0; m < nt; ++m) base[std::size_t(m) + 1] += base[std::size_t(m)];
    // Thread 0's entries kept. With just the room they needed, 14 of the 10^4 explosion's 35
    // searches per 5 runs on 2 threads moved them to new memory, on thread 0 alone: 3.2 ms.
    resize_with_room(out.j, std::size_t(base[std::size_t(nt)]));
  });
  if (t == 0) return;
  const Index b = base[std::size_t(t)];
  for (Index i = first; i < last; ++i) out.offset[std::size_t(i) + 1] += b;
  std::copy(buf, buf + count, out.j.begin() + b);
}

}  // namespace cspm
