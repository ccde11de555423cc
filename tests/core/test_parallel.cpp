// Tests of the thread splits of parallel.hpp: chunk_begin covers [0, n) in order for any team,
// rebalance moves work toward the faster thread, within its bounds, each Split on its own,
// parallel_chunks covers [0, n) once, and TwoEndedRows hands out every row once.
#include <gtest/gtest.h>

#include <chrono>
#include <cspm/parallel.hpp>
#include <thread>
#include <utility>
#include <vector>

namespace {

using cspm::chunk_begin;
using cspm::Index;

void expect_cover(Index n, int nt) {
  EXPECT_EQ(chunk_begin(n, 0, nt), 0);
  EXPECT_EQ(chunk_begin(n, nt, nt), n);
  for (int t = 0; t < nt; ++t) EXPECT_LE(chunk_begin(n, t, nt), chunk_begin(n, t + 1, nt));
}

TEST(ThreadSplit, ChunksCoverTheRangeInOrder) {
  cspm::reset_balance();
  for (int nt = 1; nt <= 4; ++nt)
    for (Index n : {0, 1, 7, 1000}) expect_cover(n, nt);
  EXPECT_EQ(chunk_begin(1000, 1, 2), 500);  // equal shares by default
  const double skewed[3] = {1.0, 3.0, 1.0};
  cspm::rebalance(skewed, 3);
  for (Index n : {0, 1, 7, 1000}) expect_cover(n, 3);
  cspm::reset_balance();
}

TEST(ThreadSplit, RebalanceMovesWorkToTheFasterThread) {
  cspm::reset_balance();
  // Thread 1 runs at half the speed of thread 0: its time is twice its share.
  for (int round = 0; round < 30; ++round) {
    const double share1 = 1.0 - double(chunk_begin(1000000, 1, 2)) / 1e6;
    const double seconds[2] = {1.0 - share1, 2.0 * share1};
    cspm::rebalance(seconds, 2);
  }
  EXPECT_NEAR(double(chunk_begin(1000000, 1, 2)), 2e6 / 3, 1e3);  // equal times: 2/3 and 1/3
  // A far slower thread keeps at least half an equal share.
  for (int round = 0; round < 30; ++round) {
    const double seconds[2] = {1.0, 100.0};
    cspm::rebalance(seconds, 2);
  }
  EXPECT_LE(chunk_begin(1000, 1, 2), 750);
  EXPECT_GE(chunk_begin(1000, 1, 2), 740);
  // No time measured: the split stays.
  const Index before = chunk_begin(1000, 1, 2);
  const double none[2] = {0.0, 1.0};
  cspm::rebalance(none, 2);
  EXPECT_EQ(chunk_begin(1000, 1, 2), before);
  cspm::reset_balance();
  EXPECT_EQ(chunk_begin(1000, 1, 2), 500);
}

TEST(ThreadSplit, EachSplitMovesOnItsOwnAndResetsWithTheShared) {
  cspm::reset_balance();
  cspm::Split a, b;
  for (int round = 0; round < 30; ++round) {  // thread 1 at half the speed of thread 0
    const double share0 = double(a.begin(3000, 1, 2)) / 3000;
    const double seconds[2] = {share0, 2.0 * (1.0 - share0)};
    a.update(seconds, 2);
  }
  EXPECT_NEAR(double(a.begin(3000, 1, 2)), 2000, 5);  // equal times: 2/3 and 1/3
  EXPECT_EQ(b.begin(3000, 1, 2), 1500);               // b and the shared split did not move
  EXPECT_EQ(chunk_begin(3000, 1, 2), 1500);
  cspm::reset_balance();
  EXPECT_EQ(a.begin(3000, 1, 2), 1500);
  const double equal_shares[2] = {0.5, 1.0};
  a.update(equal_shares, 2);  // from equal shares again, half-way to 2/3
  EXPECT_NEAR(double(a.begin(3000, 1, 2)), 1750, 5);
  cspm::reset_balance();
}

TEST(ThreadSplit, ParallelChunksCoverTheRangeOnce) {
  for (const Index n : {0, 1, 7, 100000}) {
    std::vector<int> seen(std::size_t(n), 0);
    for (int round = 0; round < 5; ++round)  // the loop's split may move between rounds
      cspm::parallel_chunks(n, [&](Index b, Index e) {
        for (Index i = b; i < e; ++i) ++seen[std::size_t(i)];
      });
    for (Index i = 0; i < n; ++i) ASSERT_EQ(seen[std::size_t(i)], 5) << i;
  }
}

// Two threads take rows from opposite ends, the high one slowly: every row of [lo, hi) goes to
// exactly one of them, each one's takes are contiguous from its end, they meet at met(), and no
// take but a last one is under the grain. (Which takes more depends on the scheduler: under
// load, one may start late.)
TEST(TwoEndedRows, EveryRowOnceFromBothEnds) {
  for (const Index n : {0, 1, 9, 1000, 100000}) {
    SCOPED_TRACE(n);
    cspm::TwoEndedRows rows;
    const Index lo = 5, grain = 8;
    rows.reset(lo, lo + n);
    std::vector<std::pair<Index, Index>> got[2];
    const auto taker = [&](bool high) {
      Index b, e;
      while (rows.take(high, grain, b, e)) {
        got[high].push_back({b, e});
        if (high) std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
    };
    std::thread a(taker, false), b(taker, true);
    a.join();
    b.join();
    Index low_end = lo, high_begin = lo + n;
    for (const auto& [b, e] : got[0]) {
      EXPECT_EQ(b, low_end);
      EXPECT_TRUE(e - b >= grain || e == lo + n || (!got[1].empty() && e == got[1].back().first));
      low_end = e;
    }
    for (const auto& [b, e] : got[1]) {
      EXPECT_EQ(e, high_begin);
      EXPECT_GT(e, b);
      high_begin = b;
    }
    EXPECT_EQ(low_end, high_begin);
    EXPECT_EQ(rows.met(), low_end);
  }
}

}  // namespace
