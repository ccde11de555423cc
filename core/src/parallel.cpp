// The splits of the particle loops among threads (parallel.hpp): equal shares, moved toward
// equal busy times when one core runs slower than the other.
#include <algorithm>
#include <cspm/parallel.hpp>
#include <vector>

namespace cspm {

namespace {

Split g_shared;         // chunk_begin's
long g_generation = 0;  // of reset_balance

}  // namespace

Index Split::begin(Index n, int t, int nt) const {
  if (t <= 0) return 0;
  if (t >= nt) return n;
  if (generation_ != g_generation || start_.size() != std::size_t(nt) + 1) return n * t / nt;
  return std::min(n, Index(double(n) * start_[std::size_t(t)]));
}

void Split::update(const double* seconds, int nt, const double* shares) {
  if (nt < 2) return;
  if (generation_ != g_generation || start_.size() != std::size_t(nt) + 1) {
    generation_ = g_generation;
    start_.resize(std::size_t(nt) + 1);
    for (int t = 0; t <= nt; ++t) start_[std::size_t(t)] = double(t) / nt;
  }
  // Speed of thread t: its share over its time. The new shares follow the speeds half-way
  // (the host's speed changes between evaluations too) and within [1/2, 3/2] of equal.
  speed_.resize(std::size_t(nt));
  double total = 0;
  for (int t = 0; t < nt; ++t) {
    const double s = shares ? shares[t] : start_[std::size_t(t) + 1] - start_[std::size_t(t)];
    if (!(seconds[t] > 0)) return;
    speed_[std::size_t(t)] = s / seconds[t];
    total += speed_[std::size_t(t)];
  }
  double at = 0;
  for (int t = 0; t < nt; ++t) {
    const double old = start_[std::size_t(t) + 1] - start_[std::size_t(t)];
    const double next = 0.5 * (old + speed_[std::size_t(t)] / total);
    start_[std::size_t(t)] = at;
    at += std::clamp(next, 0.5 / nt, 1.5 / nt);
  }
  for (int t = 1; t < nt; ++t) start_[std::size_t(t)] /= at;  // shares summing to 1
  start_[std::size_t(nt)] = 1;
}

Index chunk_begin(Index n, int t, int nt) {
  return g_shared.begin(n, t, nt);
}

void rebalance(const double* seconds, int nt, const double* shares) {
  g_shared.update(seconds, nt, shares);
}

void reset_balance() {
  ++g_generation;
}

}  // namespace cspm
