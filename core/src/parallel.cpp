// The split of the particle loops among threads (parallel.hpp): equal shares, moved by
// rebalance toward equal busy times when one core runs slower than the other.
#include <algorithm>
#include <cspm/parallel.hpp>
#include <vector>

namespace cspm {

namespace {

// The start of each thread's share as a fraction of [0, 1], for a team of start.size() - 1
// threads; empty: equal shares. Written only between regions (rebalance runs serially).
std::vector<double> g_start;
std::vector<double> g_speed;  // rebalance's scratch: no allocation per call once sized

}  // namespace

Index chunk_begin(Index n, int t, int nt) {
  if (t <= 0) return 0;
  if (t >= nt) return n;
  if (g_start.size() != std::size_t(nt) + 1) return n * t / nt;
  return std::min(n, Index(double(n) * g_start[std::size_t(t)]));
}

void rebalance(const double* seconds, int nt) {
  if (nt < 2) return;
  if (g_start.size() != std::size_t(nt) + 1) {
    g_start.resize(std::size_t(nt) + 1);
    for (int t = 0; t <= nt; ++t) g_start[std::size_t(t)] = double(t) / nt;
  }
  // Speed of thread t: its share over its time. The new shares follow the speeds half-way
  // (the host's speed changes between evaluations too) and within [1/2, 3/2] of equal.
  std::vector<double>& speed = g_speed;
  speed.resize(std::size_t(nt));
  double total = 0;
  for (int t = 0; t < nt; ++t) {
    const double s = g_start[std::size_t(t) + 1] - g_start[std::size_t(t)];
    if (!(seconds[t] > 0)) return;
    speed[std::size_t(t)] = s / seconds[t];
    total += speed[std::size_t(t)];
  }
  double at = 0;
  for (int t = 0; t < nt; ++t) {
    const double old = g_start[std::size_t(t) + 1] - g_start[std::size_t(t)];
    const double next = 0.5 * (old + speed[std::size_t(t)] / total);
    g_start[std::size_t(t)] = at;
    at += std::clamp(next, 0.5 / nt, 1.5 / nt);
  }
  for (int t = 1; t < nt; ++t) g_start[std::size_t(t)] /= at;  // shares summing to 1
  g_start[std::size_t(nt)] = 1;
}

void reset_balance() {
  g_start.clear();
}

}  // namespace cspm
