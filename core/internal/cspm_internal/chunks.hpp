// Parallel loops whose ranges keep state of their own (a buffer per range, joined in range
// order): the core's neighbour passes and mirror ghosts. Not installed: plugins use execution.hpp.
#pragma once

#include <cspm/execution.hpp>
#include <cspm/types.hpp>
#include <vector>

namespace cspm::internal {

/// How many ranges a loop cut here would have (one per thread, 1 inside a parallel loop): what
/// per-range state is sized by, and what for_each_chunk is then given.
inline int chunk_count() {
  return detail::range_count();
}

/// Where range c of nc of [0, n) begins.
inline Index chunk_begin(Index n, int c, int nc) {
  return detail::range_begin(n, c, nc);
}

/// f(c, b, e) for each range c of nc, [b, e) = [chunk_begin(n, c, nc), chunk_begin(n, c + 1, nc)),
/// empty ones too, in parallel (on the calling thread alone if nc is 1); exceptions as in
/// execution.hpp.
template <class F>
void for_each_chunk(Index n, int nc, F&& f) {
  detail::run_ranges(Index(nc), [&](Index c) {
    f(int(c), chunk_begin(n, int(c), nc), chunk_begin(n, int(c) + 1, nc));
  });
}

/// Joins rows [0, rows) that for_each_chunk(rows, nc, ...) built range by range: range c wrote
/// count[c] entries into a buffer of its own (range 0: into the rows' array itself) and, for
/// each of its rows i, offset[i + 1] relative to the buffer's start. Makes the offsets absolute
/// (offset[0] = 0), calls resize(total), then copy(c, at) for each range c > 0 to put its
/// entries at `at`, in parallel. `base` is scratch (nc + 1 entries).
template <class Resize, class Copy>
void join_chunk_rows(Index rows, int nc, const Index* count, std::vector<Index>& base,
                     Index* offset, Resize&& resize, Copy&& copy) {
  base.assign(std::size_t(nc) + 1, 0);
  for (int c = 0; c < nc; ++c) base[std::size_t(c) + 1] = base[std::size_t(c)] + count[c];
  offset[0] = 0;
  resize(base[std::size_t(nc)]);
  if (nc == 1) return;
  for_each_chunk(rows, nc, [&](int c, Index b, Index e) {
    if (c == 0) return;
    const Index at = base[std::size_t(c)];
    for (Index i = b; i < e; ++i) offset[i + 1] += at;
    copy(c, at);
  });
}

}  // namespace cspm::internal
