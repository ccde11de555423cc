// The splits of the particle loops among threads (parallel.hpp): equal shares, moved toward
// equal busy times when one core runs slower than the other; and with_team's waiting threads.
#include <algorithm>
#include <atomic>
#include <cspm/parallel.hpp>
#include <cstdint>
#include <exception>
#include <optional>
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

namespace detail {

class Team;

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Spins before a waiting thread sleeps: about 0.1-0.3 ms, longer than the gaps between the
// regions of a step, short enough not to hold a core that another process needs for long.
constexpr int kSpins = 1 << 13;

/// Waits until a != old (and returns the new value): spinning, then asleep in the kernel. A
/// sleeper counts itself in `sleepers` before its last look at a, and whoever changes a looks
/// at the count after (wake_if_asleep): all sequentially consistent, so either the sleeper sees
/// the change or the changer sees the sleeper.
template <class T>
T await_change(const std::atomic<T>& a, T old, std::atomic<int>& sleepers) {
  for (int k = 0; k < kSpins; ++k) {
    const T now = a.load(std::memory_order_acquire);
    if (now != old) return now;
    cpu_relax();
  }
  sleepers.fetch_add(1);
  T now;
  while ((now = a.load()) == old) a.wait(old);
  sleepers.fetch_sub(1);
  return now;
}

template <class T>
void wake_if_asleep(std::atomic<T>& a, const std::atomic<int>& sleepers) {
  if (sleepers.load() > 0) a.notify_all();
}

thread_local Team* t_active = nullptr;  // the team whose thread 0 this thread is
thread_local Team* t_member = nullptr;  // the team this thread runs jobs for

}  // namespace

class Team {
 public:
  Team(int nt, int level) : nt_(nt), level_(level) {}
  /// Whether a body at the calling thread's level runs in this team (not in a region nested
  /// in a job).
  bool here() const { return omp_get_level() == level_; }

  /// Thread 0: fn(arg, t, nt) on every thread, its own share first; returns when all are done.
  void run(void (*fn)(void*, int, int), void* arg) {
    fn_ = fn;
    arg_ = arg;
    done_.store(0, std::memory_order_relaxed);
    job_.fetch_add(1);  // publishes fn_, arg_ and done_ = 0 with every write before it
    wake_if_asleep(job_, workers_asleep_);
    t_active = nullptr;  // a region nested in the job runs alone, as on the other threads
    fn(arg, 0, nt_);
    t_active = this;
    for (int d = done_.load(std::memory_order_acquire); d != nt_ - 1;)
      d = await_change(done_, d, master_asleep_);
  }
  /// Thread 0: the other threads leave serve().
  void dismiss() {
    quit_ = true;
    job_.fetch_add(1);
    wake_if_asleep(job_, workers_asleep_);
  }
  /// Threads 1 ... nt - 1: the jobs of run(), until dismiss().
  void serve(int t) {
    std::uint64_t seen = 0;
    for (;;) {
      seen = await_change(job_, seen, workers_asleep_);
      if (quit_) return;
      fn_(arg_, t, nt_);
      done_.fetch_add(1);  // release: thread 0 sees this thread's writes
      wake_if_asleep(done_, master_asleep_);
    }
  }
  /// Every thread of a job: returns once all have called it (a generation count, so the count
  /// can start again before the last leaves).
  void barrier() {
    const std::uint64_t gen = passed_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == nt_ - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      passed_.fetch_add(1);  // release: the others see every write before the barrier
      wake_if_asleep(passed_, barrier_asleep_);
    } else {
      await_change(passed_, gen, barrier_asleep_);
    }
  }

 private:
  const int nt_, level_;
  // The job and what it is, in one cache line: a worker that sees job_ change has the rest.
  alignas(64) std::atomic<std::uint64_t> job_{0};  // how many jobs thread 0 gave (+1 to quit)
  void (*fn_)(void*, int, int) = nullptr;
  void* arg_ = nullptr;
  bool quit_ = false;
  alignas(64) std::atomic<int> done_{0};  // threads done with the current job
  alignas(64) std::atomic<int> workers_asleep_{0};
  alignas(64) std::atomic<int> master_asleep_{0};
  alignas(64) std::atomic<int> arrived_{0};           // at the current barrier
  alignas(64) std::atomic<std::uint64_t> passed_{0};  // barriers passed
  alignas(64) std::atomic<int> barrier_asleep_{0};
};

bool team_run(void (*fn)(void*, int, int), void* arg) {
  if (!t_active) return false;
  t_active->run(fn, arg);
  return true;
}

void with_team(void (*fn)(void*), void* arg) {
  std::optional<Team> team;
  std::exception_ptr error;
#pragma omp parallel
  {
#pragma omp single
    team.emplace(omp_get_num_threads(), omp_get_level());  // implicit barrier: all see it
    t_member = &*team;
    if (omp_get_thread_num() == 0) {
      t_active = &*team;
      try {
        fn(arg);
      } catch (...) {
        error = std::current_exception();
      }
      t_active = nullptr;
      team->dismiss();
    } else {
      team->serve(omp_get_thread_num());
    }
    t_member = nullptr;  // libgomp reuses its threads for later regions
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace detail

void region_barrier() {
  if (detail::Team* team = detail::t_member; team && team->here()) {
    team->barrier();
    return;
  }
#pragma omp barrier
}

}  // namespace cspm
