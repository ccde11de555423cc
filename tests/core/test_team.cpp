// Tests of with_team (parallel.hpp): inside it every parallel_region runs once on each thread
// of its team, the caller as thread 0, region_barrier holds them together, the threads wake
// after sleeping, an exception comes out, and a region nested in a job runs alone.
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <cspm/parallel.hpp>
#include <stdexcept>
#include <thread>
#include <vector>

namespace {

using cspm::Index;

/// Runs the test body with 3 threads, then restores the count.
class WithTeam : public ::testing::Test {
 protected:
  void SetUp() override {
    saved_ = omp_get_max_threads();
    omp_set_num_threads(3);  // more threads than the test machine's cores: they must sleep
  }
  void TearDown() override { omp_set_num_threads(saved_); }
  int saved_ = 1;
};

TEST_F(WithTeam, EveryRegionRunsOnceOnEachThreadAndTheBarrierHolds) {
  const auto caller = std::this_thread::get_id();
  const int rounds = 300;
  std::vector<long> runs(3, 0), stamp(3, -1);
  long bad_reads = 0, caller_not_zero = 0, team_size = 0;
  cspm::with_team([&] {
    for (long r = 0; r < rounds; ++r)
      cspm::parallel_region([&](int t, int nt) {
        if (t == 0) team_size = nt;
        if ((t == 0) != (std::this_thread::get_id() == caller)) {
#pragma omp atomic
          ++caller_not_zero;
        }
        ++runs[std::size_t(t)];
        stamp[std::size_t(t)] = r;
        cspm::region_barrier();  // every thread has stamped round r
        if (stamp[std::size_t((t + 1) % nt)] != r) {
#pragma omp atomic
          ++bad_reads;
        }
        cspm::region_barrier();  // nobody stamps round r + 1 before all have read
      });
  });
  EXPECT_EQ(team_size, 3);
  EXPECT_EQ(caller_not_zero, 0);
  EXPECT_EQ(bad_reads, 0);
  for (long n : runs) EXPECT_EQ(n, rounds);
}

TEST_F(WithTeam, ThreadsWakeAfterSleeping) {
  // Gaps and jobs longer than the spins: the workers, then thread 0, wait asleep.
  std::vector<Index> sum(3, 0);
  cspm::with_team([&] {
    for (int r = 0; r < 4; ++r) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      cspm::parallel_region([&](int t, int) {
        if (t == 1) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        sum[std::size_t(t)] += 1;
      });
    }
  });
  EXPECT_EQ(sum, std::vector<Index>(3, 4));
}

TEST_F(WithTeam, AnExceptionComesOutAndTheThreadsAreFree) {
  EXPECT_THROW(cspm::with_team([] {
                 cspm::parallel_region([](int, int) {});
                 throw std::runtime_error("breakdown");
               }),
               std::runtime_error);
  // After it, regions use libgomp's team again, and with_team works.
  std::vector<int> seen(3, 0);
  cspm::parallel_region([&](int t, int) { seen[std::size_t(t)] = 1; });
  cspm::with_team([&] { cspm::parallel_region([&](int t, int) { seen[std::size_t(t)] += 1; }); });
  EXPECT_EQ(seen, std::vector<int>(3, 2));
}

TEST_F(WithTeam, ARegionNestedInAJobRunsOnItsThreadAlone) {
  std::vector<int> inner(3, 0);
  cspm::with_team([&] {
    cspm::parallel_region([&](int t, int) {
      cspm::parallel_region([&](int, int nt) {
        cspm::region_barrier();  // of the inner team of one: must not wait for the outer team
        inner[std::size_t(t)] = nt;
      });
    });
  });
  EXPECT_EQ(inner, std::vector<int>(3, 1));
}

TEST_F(WithTeam, CollectJoinsInIndexOrder) {
  std::vector<Index> out;
  cspm::with_team([&] {
    cspm::parallel_collect(1000, out, [](Index i, std::vector<Index>& o) {
      if (i % 3 == 0) o.push_back(i);
    });
  });
  ASSERT_EQ(out.size(), 334u);
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k], Index(3 * k));
}

}  // namespace
