// Tests of the execution API (execution.hpp): every index once, the same results on 1, 2 and 3
// threads, collect in index order, reductions joined in range order, exceptions rethrown.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cspm/execution.hpp>
#include <cspm/types.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using cspm::Index;

/// Runs body(threads) on 1, 2 and 3 threads (more than the cores: the partition, not the host,
/// is under test), then restores the thread count.
template <class Body>
void on_threads(Body&& body) {
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2, 3}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    omp_set_num_threads(threads);
    body(threads);
  }
  omp_set_num_threads(saved);
}

TEST(Execution, ForEachParticleVisitsEveryIndexOnce) {
  on_threads([](int) {
    for (const Index n : {Index(0), Index(1), Index(2), Index(7), Index(1000)}) {
      std::vector<int> seen(std::size_t(n), 0);
      cspm::for_each_particle(n, [&](Index i) { seen[std::size_t(i)] += 1; });
      EXPECT_EQ(seen, std::vector<int>(std::size_t(n), 1)) << n;
    }
  });
}

TEST(Execution, ForEachRangeCoversTheRangeOnceInContiguousPieces) {
  on_threads([](int) {
    for (const Index n : {Index(1), Index(2), Index(5), Index(1001)}) {
      std::vector<int> seen(std::size_t(n), 0);
      long calls = 0;
      cspm::for_each_range(n, [&](Index b, Index e) {
        EXPECT_LT(b, e);  // no empty range
#pragma omp atomic
        ++calls;
        for (Index i = b; i < e; ++i) seen[std::size_t(i)] += 1;
      });
      EXPECT_EQ(seen, std::vector<int>(std::size_t(n), 1)) << n;
      EXPECT_GE(calls, 1);
    }
    cspm::for_each_range(0, [](Index, Index) { ADD_FAILURE() << "called for n = 0"; });
  });
}

// An elementwise loop gives the same figures whatever the thread count.
TEST(Execution, ElementwiseResultsDoNotDependOnTheThreadCount) {
  const Index n = 10007;
  std::vector<double> one;
  on_threads([&](int threads) {
    std::vector<double> out(static_cast<std::size_t>(n));
    cspm::for_each_range(n, [&](Index b, Index e) {
      for (Index i = b; i < e; ++i) out[std::size_t(i)] = std::sin(0.001 * double(i)) / (1.0 + i);
    });
    if (threads == 1)
      one = out;
    else
      EXPECT_EQ(out, one);
  });
}

// A floating-point sum whose value depends on the order of its terms: the parts are joined in
// range order, the ranges depend on n alone, so the sum is bit for bit the same on any number
// of threads; and it is the left fold of the parts over consecutive ranges.
TEST(Execution, ReduceIsTheSameOnAnyNumberOfThreads) {
  const Index n = 100003;
  const auto term = [](Index i) { return (i % 2 ? 1e16 : 1.0) / double(1 + i % 97); };
  const auto sum = [&](Index b, Index e) {
    double s = 0;
    for (Index i = b; i < e; ++i) s += term(i);
    return s;
  };
  const auto plus = [](double a, double b) { return a + b; };
  double first = 0;
  on_threads([&](int threads) {
    const double s = cspm::reduce(n, 0.5, sum, plus);
    if (threads == 1)
      first = s;
    else
      EXPECT_EQ(s, first);  // bit for bit
    // The ranges cover [0, n) in order, each once, joined in that order.
    std::vector<std::pair<Index, Index>> none;
    const auto ranges = cspm::reduce(
        n, none,
        [](Index b, Index e) {
          return std::vector<std::pair<Index, Index>>{{b, e}};
        },
        [](std::vector<std::pair<Index, Index>> a, const std::vector<std::pair<Index, Index>>& b) {
          a.insert(a.end(), b.begin(), b.end());
          return a;
        });
    ASSERT_FALSE(ranges.empty());
    EXPECT_EQ(ranges.front().first, 0);
    EXPECT_EQ(ranges.back().second, n);
    for (std::size_t k = 1; k < ranges.size(); ++k)
      EXPECT_EQ(ranges[k].first, ranges[k - 1].second);
  });
  EXPECT_EQ(cspm::reduce(0, 2.5, sum, plus), 2.5);  // nothing to reduce: init
}

TEST(Execution, CollectAppendsInIndexOrder) {
  on_threads([](int) {
    for (const Index n : {Index(0), Index(1), Index(3), Index(5000)}) {
      std::vector<Index> out = {-1, -2};  // cleared first
      // Index i appends i % 3 copies of i: lists of uneven length.
      cspm::collect(n, out, [](Index i, std::vector<Index>& list) {
        for (Index k = 0; k < i % 3; ++k) list.push_back(i);
      });
      std::vector<Index> want;
      for (Index i = 0; i < n; ++i)
        for (Index k = 0; k < i % 3; ++k) want.push_back(i);
      EXPECT_EQ(out, want) << n;
    }
  });
}

// An exception thrown in a loop body (on any thread) reaches the caller after the loop instead
// of terminating the program; the one of the lowest range if several throw. The API works
// normally afterwards.
TEST(Execution, AnExceptionFromALoopBodyIsRethrownAfterTheLoop) {
  on_threads([](int) {
    const Index n = 1000;
    EXPECT_THROW(cspm::for_each_particle(n,
                                         [](Index i) {
                                           if (i == n - 1) throw std::runtime_error("last");
                                         }),
                 std::runtime_error);
    try {
      cspm::for_each_range(
          n, [](Index b, Index) { throw std::runtime_error("range from " + std::to_string(b)); });
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "range from 0");
    }
    EXPECT_THROW(cspm::reduce(
                     n, 0L,
                     [](Index b, Index e) -> long {
                       if (e == n) throw std::invalid_argument("reduce");
                       return e - b;
                     },
                     [](long a, long b) { return a + b; }),
                 std::invalid_argument);
    std::vector<int> out;
    EXPECT_THROW(cspm::collect(n, out,
                               [](Index i, std::vector<int>&) {
                                 if (i == n / 2) throw std::out_of_range("collect");
                               }),
                 std::out_of_range);
    // Afterwards the loops run as before.
    long total = cspm::reduce(
        n, 0L, [](Index b, Index e) { return long(e - b); }, [](long a, long b) { return a + b; });
    EXPECT_EQ(total, n);
  });
}

// Called from inside a parallel loop, a loop runs on the calling thread alone, completely.
TEST(Execution, ALoopInsideALoopRunsOnItsThread) {
  on_threads([](int) {
    std::vector<long> sums(8, 0);
    cspm::for_each_particle(8, [&](Index i) {
      sums[std::size_t(i)] = cspm::reduce(
          100, 0L, [](Index b, Index e) { return long(e - b); },
          [](long a, long b) { return a + b; });
    });
    EXPECT_EQ(sums, std::vector<long>(8, 100));
  });
}

}  // namespace
