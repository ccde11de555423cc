// Tests of the neighbour searches (plugins/neighbours): all_pairs against the criterion of
// neighbours.hpp, cell_list row for row against all_pairs in 1D/2D/3D on awkward layouts, and
// the Verlet list's rows and pair data against a fresh search and compute_pairs.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cspm/neighbours.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <cspm_internal/verlet_list.hpp>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "support.hpp"

namespace {

using cspm::build_rows;
using cspm::Index;
using cspm::NeighbourIndex;
using cspm::NeighbourSearch;
using cspm::NeighbourStore;

constexpr double kSupport = 2.0;

template <int Dim>
struct Layout {
  cspm::Points<Dim> x;
  cspm::Scalars h;
};

/// n particles uniformly in [0, 1]^Dim with h varying by a factor 3 around the mean spacing,
/// `outliers` particles up to 1e4 away, and every 10th position duplicated exactly.
template <int Dim>
Layout<Dim> random_layout(Index n, unsigned seed, int outliers) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), factor(0.5, 1.5);
  const double spacing = std::pow(double(n), -1.0 / Dim);
  Layout<Dim> l;
  l.x.resize(Dim, n);
  l.h.resize(n);
  for (Index i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) l.x(d, i) = unit(rng);
    l.h[i] = 1.2 * spacing * factor(rng);
  }
  for (Index i = 10; i < n; i += 10) l.x.col(i) = l.x.col(i - 7);  // duplicate positions
  for (int o = 0; o < outliers && o < n; ++o) {
    const Index i = Index(rng() % std::uint64_t(n));
    for (int d = 0; d < Dim; ++d) l.x(d, i) = (unit(rng) - 0.5) * 2e4;
  }
  if (outliers > 1 && n > 3) {  // two outliers that are each other's neighbours
    l.x.col(1) = cspm::Vec<Dim>::Constant(-5e3);
    l.x.col(2) = l.x.col(1);
    l.x(0, 2) += 0.5 * l.h[1];
  }
  return l;
}

/// The rows by the definition, written independently of the plugins.
template <int Dim>
void definition_rows(const Layout<Dim>& l, std::vector<Index>& offset,
                     std::vector<NeighbourIndex>& j) {
  const Index n = l.x.cols();
  offset.assign(1, 0);
  j.clear();
  for (Index a = 0; a < n; ++a) {
    for (Index b = 0; b < n; ++b)
      if (b != a && (l.x.col(a) - l.x.col(b)).norm() < kSupport * 0.5 * (l.h[a] + l.h[b]))
        j.push_back(NeighbourIndex(b));
    offset.push_back(Index(j.size()));
  }
}

template <int Dim>
std::unique_ptr<NeighbourSearch<Dim>> search(const std::string& name) {
  return cspm::test::make<NeighbourSearch, Dim>(name);
}

/// Same rows; as sets (sorted) unless `exact`, since cell_list lists a row in scan order. The
/// rows may start at different offset[0] (the Verlet filter's are above 0).
template <int Dim>
void expect_same_rows(const NeighbourStore<Dim>& a, const NeighbourStore<Dim>& b,
                      bool exact = false) {
  ASSERT_EQ(a.offset.size(), b.offset.size());
  ASSERT_EQ(a.entries(), b.entries());
  for (std::size_t i = 0; i + 1 < a.offset.size(); ++i) {
    ASSERT_EQ(a.offset[i + 1] - a.offset[0], b.offset[i + 1] - b.offset[0]) << "row " << i;
    std::vector<Index> ra(a.j.begin() + a.offset[i], a.j.begin() + a.offset[i + 1]),
        rb(b.j.begin() + b.offset[i], b.j.begin() + b.offset[i + 1]);
    if (!exact) {
      std::sort(ra.begin(), ra.end());
      std::sort(rb.begin(), rb.end());
    }
    ASSERT_EQ(ra, rb) << "row " << i;
  }
}

template <int Dim>
void check_all_pairs_definition() {
  SCOPED_TRACE(std::to_string(Dim) + "D");
  auto ap = search<Dim>("all_pairs");
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto l = random_layout<Dim>(400, seed, 3);
    NeighbourStore<Dim> nb;
    build_rows(*ap, l.x, l.h, kSupport, l.x.cols(), nb);
    std::vector<Index> offset;
    std::vector<NeighbourIndex> j;
    definition_rows(l, offset, j);
    // Squared distances against r: equal except within an ulp of the cut (none in practice).
    EXPECT_EQ(std::vector<Index>(nb.offset.begin(), nb.offset.end()), offset) << "seed " << seed;
    EXPECT_EQ(std::vector<NeighbourIndex>(nb.j.begin(), nb.j.end()), j) << "seed " << seed;
    EXPECT_EQ(nb.rows(), 400);
    // Rows ascending, no self, and symmetric (the criterion is).
    std::size_t entries = 0;
    for (Index i = 0; i < nb.rows(); ++i) {
      for (Index e = nb.offset[std::size_t(i)]; e < nb.offset[std::size_t(i) + 1]; ++e) {
        const Index k = nb.j[std::size_t(e)];
        EXPECT_NE(k, i);
        if (e > nb.offset[std::size_t(i)]) {
          EXPECT_LT(nb.j[std::size_t(e) - 1], k);
        }
        const auto b = nb.j.begin() + nb.offset[std::size_t(k)],
                   en = nb.j.begin() + nb.offset[std::size_t(k) + 1];
        EXPECT_TRUE(std::binary_search(b, en, i)) << i << " -> " << k << " not symmetric";
        ++entries;
      }
    }
    EXPECT_GT(entries, 400u * 2);  // a non-trivial layout
  }
}

TEST(NeighbourAllPairs, MatchesDefinition) {
  check_all_pairs_definition<1>();
  check_all_pairs_definition<2>();
  check_all_pairs_definition<3>();
}

template <int Dim>
void check_cell_list(Index n) {
  auto ap = search<Dim>("all_pairs");
  auto cl = search<Dim>("cell_list");
  for (unsigned seed : {11u, 12u, 13u, 14u}) {
    for (int outliers : {0, 4}) {
      SCOPED_TRACE(std::to_string(Dim) + "D, n = " + std::to_string(n) + ", seed " +
                   std::to_string(seed) + ", outliers " + std::to_string(outliers));
      const auto l = random_layout<Dim>(n, seed, outliers);
      NeighbourStore<Dim> ref, got;
      build_rows(*ap, l.x, l.h, kSupport, l.x.cols(), ref);
      build_rows(*cl, l.x, l.h, kSupport, l.x.cols(), got);
      expect_same_rows(ref, got);
      // A second call with the same search object and output gives the very same rows.
      NeighbourStore<Dim> again = got;
      build_rows(*cl, l.x, l.h, kSupport, l.x.cols(), again);
      expect_same_rows(got, again, true);
      // Rows of the first particles only, their neighbours among all.
      const Index rows = n / 3;
      build_rows(*cl, l.x, l.h, kSupport, rows, again);
      ASSERT_EQ(again.rows(), rows);
      ASSERT_EQ(again.entries(), ref.offset[std::size_t(rows)]);
      for (Index e = 0; e < again.entries(); ++e)
        ASSERT_EQ(again.j[std::size_t(e)], got.j[std::size_t(e)]);
    }
  }
}

TEST(NeighbourCellList, SameRowsAsAllPairs1D) {
  check_cell_list<1>(300);
  check_cell_list<1>(3000);
}
TEST(NeighbourCellList, SameRowsAsAllPairs2D) {
  check_cell_list<2>(300);
  check_cell_list<2>(3000);
}
TEST(NeighbourCellList, SameRowsAsAllPairs3D) {
  check_cell_list<3>(300);
  check_cell_list<3>(3000);
}

template <int Dim>
void check_edge_cases() {
  SCOPED_TRACE(std::to_string(Dim) + "D");
  auto ap = search<Dim>("all_pairs");
  auto cl = search<Dim>("cell_list");
  auto same = [&](const Layout<Dim>& l, double support) {
    NeighbourStore<Dim> ref, got;
    build_rows(*ap, l.x, l.h, support, l.x.cols(), ref);
    build_rows(*cl, l.x, l.h, support, l.x.cols(), got);
    expect_same_rows(ref, got);
    return got;
  };
  Layout<Dim> l;
  // No particle.
  l.x.resize(Dim, 0);
  l.h.resize(0);
  EXPECT_EQ(same(l, kSupport).rows(), 0);
  // One particle: one empty row.
  l.x.setZero(Dim, 1);
  l.h.setConstant(1, 0.1);
  const auto one = same(l, kSupport);
  EXPECT_EQ(one.rows(), 1);
  EXPECT_EQ(one.entries(), 0);
  // All particles at the same point: everyone is everyone's neighbour.
  l.x.setConstant(Dim, 50, 0.25);
  l.h.setConstant(50, 0.1);
  EXPECT_EQ(same(l, kSupport).entries(), 50 * 49);
  // Zero smoothing lengths: nobody is a neighbour, even at distance zero.
  l.h.setZero(50);
  EXPECT_EQ(same(l, kSupport).entries(), 0);
  // On a lattice at exactly the cut distance: |dx| = support * h is not a neighbour.
  l.x.setZero(Dim, 20);
  for (Index i = 0; i < 20; ++i) l.x(0, i) = 0.25 * double(i);
  l.h.setConstant(20, 0.125);
  EXPECT_EQ(same(l, kSupport).entries(), 0);
  l.h.setConstant(20, 0.13);
  EXPECT_EQ(same(l, kSupport).entries(), 2 * 19);
  // Outliers so far away that a grid at the natural cell size would need ~1e30 cells.
  auto big = random_layout<Dim>(500, 99, 0);
  big.x.col(0).setConstant(1e12);
  big.x.col(1).setConstant(-1e12);
  same(big, kSupport);
}

TEST(NeighbourCellList, EdgeCases) {
  check_edge_cases<1>();
  check_edge_cases<2>();
  check_edge_cases<3>();
}

// 1D: the search keeps its sorted order between calls (an insertion sort); particles that move
// and swap places, with h growing 4x along x as in the equal-mass tube, still give all_pairs' rows.
TEST(NeighbourCellList, FollowsMovingParticles1D) {
  auto ap = search<1>("all_pairs");
  auto cl = search<1>("cell_list");
  const Index n = 800;
  Layout<1> l;
  l.x.resize(1, n);
  l.h.resize(n);
  for (Index i = 0; i < n; ++i) {
    l.x(0, i) = i < 640 ? 0.001 * double(i) : 0.64 + 0.004 * double(i - 640);
    l.h[i] = i < 640 ? 0.0013 : 0.0052;
  }
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> kick(-0.003, 0.003);
  for (int call = 0; call < 6; ++call) {
    SCOPED_TRACE("call " + std::to_string(call));
    NeighbourStore<1> ref, got;
    build_rows(*ap, l.x, l.h, kSupport, n, ref);
    build_rows(*cl, l.x, l.h, kSupport, n, got);
    expect_same_rows(ref, got);
    for (Index i = 0; i < n; ++i) l.x(0, i) += kick(rng);  // a few spacings: many swaps
  }
}

TEST(NeighbourCellList, ReusedAcrossSizesAndThreads) {
  auto ap = search<2>("all_pairs");
  auto cl = search<2>("cell_list");
  NeighbourStore<2> got;
  for (Index n : {2000, 500, 2000, 10}) {  // shrinking and growing with the same buffers
    const auto l = random_layout<2>(n, unsigned(n), 2);
    NeighbourStore<2> ref;
    build_rows(*ap, l.x, l.h, kSupport, l.x.cols(), ref);
    build_rows(*cl, l.x, l.h, kSupport, l.x.cols(), got);
    expect_same_rows(ref, got);
  }
  // Results do not depend on the number of threads.
  const auto l = random_layout<2>(5000, 7, 3);
  const int threads = omp_get_max_threads();
  NeighbourStore<2> one, many;
  omp_set_num_threads(1);
  build_rows(*cl, l.x, l.h, kSupport, l.x.cols(), one);
  omp_set_num_threads(std::max(threads, 3));
  build_rows(*cl, l.x, l.h, kSupport, l.x.cols(), many);
  omp_set_num_threads(threads);
  expect_same_rows(one, many, true);
}

TEST(NeighbourCellList, RejectsNonFinitePositions) {
  auto cl = search<2>("cell_list");
  auto l = random_layout<2>(100, 5, 0);
  l.x(1, 42) = std::numeric_limits<double>::quiet_NaN();
  NeighbourStore<2> nb;
  try {
    build_rows(*cl, l.x, l.h, kSupport, l.x.cols(), nb);
    FAIL() << "expected an exception";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("particle 42"), std::string::npos) << e.what();
  }
}

/// Row i's pair data by neighbour index: the same pair must get bit-identical data whichever
/// list it comes from (the rows' order differs).
std::map<std::pair<Index, NeighbourIndex>, double> pair_map(const NeighbourStore<2>& nb,
                                                            const cspm::BigVector<double>& d) {
  std::map<std::pair<Index, NeighbourIndex>, double> m;
  for (Index i = 0; i < nb.rows(); ++i)
    for (Index e = nb.offset[std::size_t(i)]; e < nb.offset[std::size_t(i) + 1]; ++e)
      m[{i, nb.j[std::size_t(e)]}] = d[std::size_t(e)];
  return m;
}

/// Drops the pairs (i, j) with i + j divisible by 3 from the rows i < 1000.
struct DropSome : cspm::PairFilter {
  void applies(Index first, Index last, bool* to) const override {
    for (Index i = first; i < last; ++i) to[i - first] = i < 1000;
  }
  void keep(Index i, const cspm::NeighbourIndex* j, Index count, bool* to) const override {
    for (Index c = 0; c < count; ++c) to[c] = kept(i, j[c]);
  }
  static bool kept(Index i, Index j) { return (i + j) % 3 != 0; }
};

// The Verlet list's update (candidates reused while the particles move less than the skin
// allows, then searched again) gives the rows of a fresh search, through a pair filter, and
// the same pair data as compute_pairs bit for bit, on 1, 2 and 3 threads alike.
TEST(VerletList, SameRowsAndPairDataAsAFreshSearch) {
  auto cl = search<2>("cell_list");
  const auto kernel = cspm::test::make<cspm::Kernel, 2>("cubic_spline");
  auto l = random_layout<2>(3000, 11, 0);
  const Index rows = 2500;  // the last 500 points are seen, like ghosts, but have no row
  const double skin = 0.2;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> kick(-1.0, 1.0);
  cspm::VerletList<2> verlet;
  const DropSome drop;
  const int threads = omp_get_max_threads();
  for (int call = 0; call < 8; ++call) {
    SCOPED_TRACE("call " + std::to_string(call));
    NeighbourStore<2> ref;
    build_rows(*cl, l.x, l.h, kSupport, rows, ref);
    // The filter, applied to the reference rows by hand.
    NeighbourStore<2> kept;
    kept.offset.assign(1, 0);
    for (Index i = 0; i < rows; ++i) {
      for (Index e = ref.offset[std::size_t(i)]; e < ref.offset[std::size_t(i) + 1]; ++e)
        if (i >= 1000 || DropSome::kept(i, ref.j[std::size_t(e)]))
          kept.j.push_back(ref.j[std::size_t(e)]);
      kept.offset.push_back(Index(kept.j.size()));
    }
    kept.compute_pairs(l.x, l.h, *kernel, cspm::PairData::gradients);
    for (const int nt : {1, 2, 3, 2}) {
      omp_set_num_threads(nt);
      NeighbourStore<2> got;
      verlet.update(*cl, l.x, l.h, kSupport, skin, rows, 0, got, &drop, kernel.get(),
                    cspm::PairData::gradients);
      expect_same_rows(kept, got);
      EXPECT_EQ(pair_map(kept, kept.dwdr_r), pair_map(got, got.dwdr_r)) << nt << " threads";
      EXPECT_EQ(got.x, &l.x);
    }
    omp_set_num_threads(threads);
    NeighbourStore<2> values;
    verlet.update(*cl, l.x, l.h, kSupport, skin, rows, 0, values, nullptr, kernel.get(),
                  cspm::PairData::values);
    ref.compute_pairs(l.x, l.h, *kernel, cspm::PairData::values);
    expect_same_rows(ref, values);
    EXPECT_EQ(pair_map(ref, ref.w), pair_map(values, values.w));
    // Small moves (a tenth of what the skin allows) keep the candidates; every third call
    // moves a few points by several smoothing lengths, which must force a new search.
    for (Index i = 0; i < l.x.cols(); ++i)
      for (int d = 0; d < 2; ++d) l.x(d, i) += 0.1 * skin * l.h[i] * kick(rng);
    if (call % 3 == 2)
      for (Index i = 0; i < l.x.cols(); i += 97) l.x(0, i) += 3 * l.h[i];
  }
  EXPECT_EQ(verlet.updates(), 8 * 5);
  EXPECT_GT(verlet.builds(), 2);                 // the big moves searched again
  EXPECT_LT(verlet.builds(), verlet.updates());  // the small ones did not
}

// A new search with a few more candidates writes its rows where the last ones were: the rows
// and pair data got room to grow when they were last moved (each move maps and faults anew).
TEST(VerletList, RowsHaveRoomForSomeMoreCandidates) {
  auto cl = search<2>("cell_list");
  const auto kernel = cspm::test::make<cspm::Kernel, 2>("cubic_spline");
  auto l = random_layout<2>(3000, 11, 0);
  cspm::VerletList<2> verlet;
  NeighbourStore<2> got;
  verlet.update(*cl, l.x, l.h, kSupport, 0.2, 3000, 0, got, nullptr, kernel.get(),
                cspm::PairData::gradients);
  const Index before = got.entries();
  const auto* rows_at = got.j.data();
  const double* data_at = got.dwdr_r.data();
  l.h *= 1.03;  // about 6 % more candidates, searched again (a new layout)
  verlet.update(*cl, l.x, l.h, kSupport, 0.2, 3000, 1, got, nullptr, kernel.get(),
                cspm::PairData::gradients);
  EXPECT_GT(got.entries(), before);
  EXPECT_EQ(got.j.data(), rows_at);
  EXPECT_EQ(got.dwdr_r.data(), data_at);
  NeighbourStore<2> ref;
  build_rows(*cl, l.x, l.h, kSupport, 3000, ref);
  expect_same_rows(ref, got);
}

}  // namespace
