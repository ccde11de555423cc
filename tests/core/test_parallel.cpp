// Tests of the thread split of parallel.hpp: chunk_begin covers [0, n) in order for any team,
// and rebalance moves work toward the faster thread, within its bounds.
#include <gtest/gtest.h>

#include <cspm/parallel.hpp>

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

}  // namespace
