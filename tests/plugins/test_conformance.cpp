// Conformance tests over the registry (issue 27 item 5): every registered plugin of a family, in
// every dimension it supports, is checked for the properties its family promises.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cspm/approximation.hpp>
#include <cspm/boundary.hpp>
#include <cspm/deck.hpp>
#include <cspm/eos.hpp>
#include <cspm/integrator.hpp>
#include <cspm/json.hpp>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm/registry.hpp>
#include <cspm/scene.hpp>
#include <cspm/simulation.hpp>
#include <cspm/stabilizer.hpp>
#include <cspm/wall_motion.hpp>
#include <cspm_internal/neighbour_store.hpp>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support.hpp"

// A new plugin is tested by being registered: the cases are the registry's entries, listed when
// the test binary starts (so `ctest -N` shows one case per plugin and dimension). The per-plugin
// files next to this one keep the checks that name a plugin (closed-form values, paper states).
// Plugins are built with their default parameters; a required parameter gets a value derived
// from its declaration (derived_value below), except scenes, which are built from the shipped
// decks that name them. Each tolerance says why it is what it is.

namespace cspm {
namespace {

// ---------------------------------------------------------------------------------------------
// The cases: one per registered entry of a family and dimension it supports.

using test::Case;  // the cases: test::cases(family), named by test::case_name
using test::case_name;
using test::cases;

/// Calls f.template operator()<Dim>() for the runtime dimension.
template <class F>
void for_dim(int dim, F&& f) {
  switch (dim) {
    case 1:
      f.template operator()<1>();
      break;
    case 2:
      f.template operator()<2>();
      break;
    case 3:
      f.template operator()<3>();
      break;
    default:
      FAIL() << "dimension " << dim;
  }
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// A value for a required parameter, derived from its declaration: the middle of a finite range,
/// one above a finite minimum (or one below a finite maximum), else 1; the first of its choices
/// for a string; a one-element list of the same for a list. Empty when nothing can be derived
/// (a string without choices): then the plugin needs a default or a case of its own here.
std::string derived_value(const ParamSpec& s) {
  auto real = [&] {
    const bool lo = std::isfinite(s.min), hi = std::isfinite(s.max);
    double v = lo && hi ? 0.5 * (s.min + s.max) : lo ? s.min + 1 : hi ? s.max - 1 : 1.0;
    if (s.type == ParamType::Integer) v = std::ceil(v);
    return number(v);
  };
  switch (s.type) {
    case ParamType::Real:
    case ParamType::Integer:
    case ParamType::RealList:
      return real();
    case ParamType::Boolean:
      return "false";
    case ParamType::String:
    case ParamType::StringList:
      return s.choices.empty() ? "" : s.choices.front();
  }
  return "";
}

/// "key = value" lines for the required parameters of a plugin (none: its defaults apply).
std::string required_params(const std::string& family, const std::string& name) {
  test::load_plugins();
  std::string lines;
  for (const ParamSpec& s : Registry::instance().find(family, name)->params.specs()) {
    if (!s.required()) continue;
    const std::string v = derived_value(s);
    EXPECT_FALSE(v.empty()) << family << " '" << name << "': no value can be derived for the "
                            << "required parameter '" << s.name << "'";
    lines += s.name + " = " + v + "\n";
  }
  return lines;
}

/// Plugin `name` of Iface's family in Dim, with its defaults and derived required values.
template <template <int> class Iface, int Dim>
std::unique_ptr<Iface<Dim>> build(const std::string& name) {
  return test::make<Iface, Dim>(name, required_params(FamilyOf<Iface>::name, name));
}

// Where a family's check needs a neighbour set: the default model's kernel (core/src/model.cpp)
// and the reference search.
constexpr const char* kKernel = "cubic_spline";
constexpr const char* kSearch = "all_pairs";

// ---------------------------------------------------------------------------------------------
// Families: every family the registry knows has a suite here and at least one plugin.

// The families this file checks. A new family fails EveryFamilyHasASuiteAndAPlugin until its
// suite is added here (as the last one, "Postprocessors", at the end of this file).
const std::set<std::string> kCoveredFamilies = {
    "kernel",     "neighbours", "eos",    "approximation", "integrator",
    "stabilizer", "boundary",   "motion", "scene",         "postprocessor"};

TEST(Conformance, EveryFamilyHasASuiteAndAPlugin) {
  test::load_plugins();
  for (const std::string& f : families()) {
    EXPECT_TRUE(kCoveredFamilies.count(f))
        << "family '" << f << "' has no conformance suite in tests/plugins/test_conformance.cpp";
    EXPECT_FALSE(Registry::instance().names(f).empty()) << "no plugin of family '" << f << "'";
  }
  for (const std::string& f : kCoveredFamilies)
    EXPECT_NE(std::find(families().begin(), families().end(), f), families().end())
        << "suite for unknown family '" << f << "'";
}

// ---------------------------------------------------------------------------------------------
// Kernels: normalisation, symmetry, compact support, dW/dr against a finite difference.

class KernelConformance : public testing::TestWithParam<Case> {};

/// Surface of the sphere of radius r in Dim dimensions (1D: the two end points).
template <int Dim>
double shell(double r) {
  if constexpr (Dim == 1) return 2.0;
  if constexpr (Dim == 2) return 2.0 * std::numbers::pi * r;
  return 4.0 * std::numbers::pi * r * r;
}

/// Integral of W over the ball of radius support*h: composite 5-point Gauss-Legendre in r.
template <int Dim>
double kernel_integral(const Kernel<Dim>& k, double h, int pieces) {
  static const double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                 0.9061798459386640};
  static const double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                   0.4786286704993665, 0.2369268850561891};
  const double len = k.support() * h / pieces;
  std::vector<double> r, hs(std::size_t(5 * pieces), h), w(hs.size()), dw(hs.size());
  for (int p = 0; p < pieces; ++p)
    for (int g = 0; g < 5; ++g) r.push_back((p + 0.5 + 0.5 * node[g]) * len);
  k.evaluate(r.data(), hs.data(), w.data(), dw.data(), Index(r.size()));
  double sum = 0;
  for (std::size_t q = 0; q < r.size(); ++q)
    sum += 0.5 * len * weight[q % 5] * shell<Dim>(r[q]) * w[q];
  return sum;
}

TEST_P(KernelConformance, Normalisation) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto k = build<Kernel, Dim>(GetParam().name);
    ASSERT_TRUE(std::isfinite(k->support()) && k->support() > 0) << k->support();
    // 1024 pieces: exact up to round-off (~1e-13) for a piecewise polynomial whose joins fall
    // on piece ends (both shipped kernels, joins at q = 1), O(piece^4) ~ 1e-11 for a join of a
    // C2 kernel inside a piece; 1e-9 still flags a normalisation constant wrong in 9 digits.
    for (double h : {1.0, 0.37, 2.5})
      EXPECT_NEAR(kernel_integral<Dim>(*k, h, 1024), 1.0, 1e-9) << "h = " << h;
  });
}

TEST_P(KernelConformance, SymmetricWithOddGradient) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto k = build<Kernel, Dim>(GetParam().name);
    // grad W = W'(r) x / r is continuous (and odd) through x = 0 only if W'(0) = 0.
    for (double h : {1.0, 0.3}) {
      EXPECT_EQ(k->dwdr(0.0, h), 0.0) << "h = " << h;
      EXPECT_TRUE(std::isfinite(k->w(0.0, h))) << "h = " << h;
    }
    // As the rates see it: W_ij = W_ji and grad_i W_ij = -grad_j W_ji for every pair of a
    // random set with varying h. Exact: x_i - x_j = -(x_j - x_i), r and h_ij are symmetric in
    // floating point, so a kernel that depends on (r, h) alone gives bitwise equal values.
    Particles<Dim> ps = test::lattice<Dim>(Dim == 3   ? 5
                                           : Dim == 2 ? 9
                                                      : 30,
                                           0.1, 1.3, 0.4, false, 7);
    for (Index i = 0; i < ps.size(); ++i)
      ps.h[i] = 0.13 * (0.7 + 0.6 * std::abs(std::sin(1.0 + i)));
    NeighbourStore<Dim> nb;
    build_rows(*test::make<NeighbourSearch, Dim>(kSearch), ps.x, ps.h, k->support(), ps.size(), nb);
    ASSERT_GT(nb.entries(), 0);
    NeighbourStore<Dim> values = nb;
    nb.compute_pairs(ps.x, ps.h, *k, PairData::gradients);
    values.compute_pairs(ps.x, ps.h, *k, PairData::values);
    std::map<std::pair<Index, Index>, Index> entry;  // (i, j) -> e
    for (Index i = 0; i < nb.rows(); ++i)
      for (Index e = nb.offset[std::size_t(i)]; e < nb.offset[std::size_t(i) + 1]; ++e)
        entry[{i, Index(nb.j[std::size_t(e)])}] = e;
    Index pairs = 0;
    const Neighbours<Dim> view = nb.view();
    for (const auto& [ij, e] : entry) {
      const auto back = entry.find({ij.second, ij.first});
      ASSERT_NE(back, entry.end()) << ij.first << " " << ij.second;
      EXPECT_EQ(values.w[std::size_t(e)], values.w[std::size_t(back->second)]);
      EXPECT_EQ(NeighbourPair<Dim>(view, ij.first, e).gradw(),
                Vec<Dim>(-NeighbourPair<Dim>(view, ij.second, back->second).gradw()));
      ++pairs;
    }
    EXPECT_GT(pairs, 0);
  });
}

TEST_P(KernelConformance, CompactSupport) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto k = build<Kernel, Dim>(GetParam().name);
    // Zero, not small: the search drops pairs at support*h, so any value there would be a
    // contribution the rates never see (and W would jump where the pair enters the list).
    for (double h : {1.0, 0.05, 7.0}) {
      const double rs = k->support() * h;
      for (int s = 0; s <= 900; ++s) {
        const double r = rs * (1.0 + 0.01 * s);  // from exactly support*h to 10 support*h
        EXPECT_EQ(k->w(r, h), 0.0) << "h = " << h << ", r/h = " << r / h;
        EXPECT_EQ(k->dwdr(r, h), 0.0) << "h = " << h << ", r/h = " << r / h;
      }
    }
  });
}

TEST_P(KernelConformance, DerivativeMatchesFiniteDifference) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto k = build<Kernel, Dim>(GetParam().name);
    for (double h : {1.0, 0.3, 2.7}) {
      const double eps = 1e-7 * h, rs = k->support() * h;
      std::vector<double> r, fd, dw;
      double scale = 0;  // the largest |dW/dr|
      for (int s = 0; s < 1000; ++s) {
        r.push_back((s + 0.5) / 1000.0 * 1.1 * rs);  // (0, 1.1 support*h): across every join
        fd.push_back((k->w(r.back() + eps, h) - k->w(r.back() - eps, h)) / (2 * eps));
        dw.push_back(k->dwdr(r.back(), h));
        scale = std::max(scale, std::abs(dw.back()));
      }
      ASSERT_GT(scale, 0.0);
      // 1e-6 of the largest |dW/dr|: with eps = 1e-7 h the central difference's truncation is
      // O(eps^2) ~ 1e-14 where W is smooth, at most eps/2 |jump of W''| ~ 2e-7 next to a join of
      // a C1 kernel, and its round-off 1e-16 W(0) / eps ~ 1e-9; a wrong factor is O(1).
      for (std::size_t s = 0; s < r.size(); ++s)
        EXPECT_NEAR(dw[s], fd[s], 1e-6 * scale) << "h = " << h << ", r/h = " << r[s] / h;
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, KernelConformance, testing::ValuesIn(cases("kernel")),
                         case_name);

// ---------------------------------------------------------------------------------------------
// Equations of state: round trip, sound speed, an ideal gas's claim, update().

class EosConformance : public testing::TestWithParam<Case> {};

const double kRho[] = {1e-3, 0.25, 1.0, 7.5, 1e3};
const double kU[] = {1e-3, 0.5, 1.795, 2.5, 40.0};

TEST_P(EosConformance, RoundTrip) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto eos = build<EquationOfState, Dim>(GetParam().name);
    // 1e-12 relative: a closed-form inverse is a few operations each way (~1e-16 each); an
    // iterative one must converge to near round-off too, since the scenes set u from (rho, p).
    for (double rho : kRho)
      for (double u : kU) {
        const double p = eos->pressure(rho, u);
        ASSERT_TRUE(std::isfinite(p)) << "rho " << rho << " u " << u;
        EXPECT_NEAR(eos->internal_energy(rho, p), u, 1e-12 * u) << "rho " << rho << " u " << u;
      }
  });
}

TEST_P(EosConformance, SoundSpeedPositiveAndIsentropic) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto eos = build<EquationOfState, Dim>(GetParam().name);
    int checked = 0;
    for (double rho : kRho)
      for (double u : kU) {
        // c^2 = (dp/drho) at constant entropy = p_rho + (p / rho^2) p_u (du = p/rho^2 drho on
        // an isentrope), both by central differences of relative step 1e-5.
        const double dr = 1e-5 * rho, du = 1e-5 * u, p = eos->pressure(rho, u);
        const double p_rho = (eos->pressure(rho + dr, u) - eos->pressure(rho - dr, u)) / (2 * dr);
        const double p_u = (eos->pressure(rho, u + du) - eos->pressure(rho, u - du)) / (2 * du);
        const double c2 = p_rho + p / (rho * rho) * p_u;
        if (!(c2 > 0)) continue;  // no real sound speed here: nothing to compare
        ++checked;
        const double c = eos->sound_speed(rho, u);
        ASSERT_TRUE(std::isfinite(c) && c > 0) << "rho " << rho << " u " << u << ": c = " << c;
        // 1e-7 relative: truncation O(1e-10), round-off 1e-16 / 1e-5 ~ 1e-11, so a margin of
        // 1000; a wrong gamma in c (1.4 for 1.0) is 40 %.
        EXPECT_NEAR(c * c, c2, 1e-7 * c2) << "rho " << rho << " u " << u;
      }
    EXPECT_GT(checked, 0) << "no state with a real sound speed among the samples";
  });
}

TEST_P(EosConformance, IdealGammaMeansAnIdealGas) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto eos = build<EquationOfState, Dim>(GetParam().name);
    const auto gamma = eos->ideal_gamma();
    if (!gamma) GTEST_SKIP() << "claims no ideal gamma";
    // The exact Riemann and radial comparisons use gamma alone: an EOS that claims it must be
    // p = (gamma - 1) rho u, c = sqrt(gamma p / rho), up to round-off (1e-14 relative).
    ASSERT_GT(*gamma, 1.0);
    for (double rho : kRho)
      for (double u : kU) {
        const double p = (*gamma - 1) * rho * u;
        EXPECT_NEAR(eos->pressure(rho, u), p, 1e-14 * p) << "rho " << rho << " u " << u;
        EXPECT_NEAR(eos->sound_speed(rho, u), std::sqrt(*gamma * p / rho),
                    1e-14 * std::sqrt(*gamma * p / rho))
            << "rho " << rho << " u " << u;
      }
  });
}

TEST_P(EosConformance, UpdateMatchesPointwiseInItsRange) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto eos = build<EquationOfState, Dim>(GetParam().name);
    Particles<Dim> ps;
    ps.resize(40);
    for (Index i = 0; i < 40; ++i) {
      ps.rho[i] = 0.1 + 0.05 * double(i);
      ps.u[i] = 3.0 - 0.07 * double(i);
      ps.p[i] = ps.c[i] = -1.0;  // sentinels
    }
    eos->update(ps, 7, 33);
    for (Index i = 0; i < 40; ++i) {
      const bool in = i >= 7 && i < 33;
      // update() is the same formula on an array: equal to the scalar calls (EXPECT_DOUBLE_EQ's
      // 4 ulps allow a vectorised form); outside [begin, end) other threads own the entries.
      if (in) {
        EXPECT_DOUBLE_EQ(ps.p[i], eos->pressure(ps.rho[i], ps.u[i])) << i;
        EXPECT_DOUBLE_EQ(ps.c[i], eos->sound_speed(ps.rho[i], ps.u[i])) << i;
      } else {
        EXPECT_EQ(ps.p[i], -1.0) << i;
        EXPECT_EQ(ps.c[i], -1.0) << i;
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, EosConformance, testing::ValuesIn(cases("eos")), case_name);

// ---------------------------------------------------------------------------------------------
// Approximations: zero gradient of a constant field, linear fields exact where claimed.
//
// The Approximation interface declares no accuracy, and the registry entry has only a
// description, so the claims are this table: an approximation listed here is checked to be
// exact (round-off) for linear fields in the interior of a regular lattice; one not listed must
// still give a constant field zero gradient there and a linear field within the lattice's
// consistency error. A new approximation that claims exactness goes into the table.
const std::set<std::string> kLinearExact = {"cspm",                // Eq. 24-27: M_i^-1 b_i
                                            "conservative_cspm"};  // K1-K4, regular lattice
// How many kernel supports from the lattice's edges the interior begins: one for a gradient
// from particle i's own sums; two for one whose pair terms also use the neighbour's correction
// (conservative_cspm's G_ij = (ghat_ij - ghat_ji)/2: a neighbour next to an edge has a
// one-sided support, and in the pairwise pressure sum that reads as the free surface's push).
const std::map<std::string, int> kInteriorDepth = {{"conservative_cspm", 2}};
int interior_depth(const std::string& name) {
  const auto it = kInteriorDepth.find(name);
  return it == kInteriorDepth.end() ? 1 : it->second;
}

TEST(Conformance, ApproximationClaimsNameRegisteredPlugins) {
  test::load_plugins();
  for (const std::string& name : kLinearExact)
    EXPECT_NE(Registry::instance().find("approximation", name), nullptr) << name;
}

class ApproximationConformance : public testing::TestWithParam<Case> {};

/// A regular lattice (spacing 0.1, h = 1.3 spacings as in the decks, uniform density) with its
/// neighbours and pair data, and which particles lie `depth` kernel supports inside it (each
/// further support adds 6 spacings per axis, so the interior keeps as many particles).
template <int Dim>
struct LatticeScene {
  const int per_axis;
  Particles<Dim> ps;
  NeighbourStore<Dim> nb;
  std::vector<bool> interior;

  explicit LatticeScene(int depth = 1)
      : per_axis((Dim == 1   ? 30
                  : Dim == 2 ? 14
                             : 9) +
                 6 * (depth - 1)),
        ps(test::lattice<Dim>(per_axis, 0.1, 1.3)) {
    const auto kernel = test::make<Kernel, Dim>(kKernel);
    build_rows(*test::make<NeighbourSearch, Dim>(kSearch), ps.x, ps.h, kernel->support(), ps.size(),
               nb);
    nb.compute_pairs(ps.x, ps.h, *kernel, PairData::gradients);
    const double reach = depth * kernel->support() * 0.13, x_max = (per_axis - 1) * 0.1;
    for (Index i = 0; i < ps.size(); ++i) {
      bool in = true;
      for (int d = 0; d < Dim; ++d)
        in = in && ps.x(d, i) > reach - 1e-9 && ps.x(d, i) < x_max - reach + 1e-9;
      interior.push_back(in);
    }
  }

  /// Largest |grad p - a| and |grad v - b| over the interior, relative to |a| and |b|, for
  /// p = p0 + a.x and v = v0 + b^T x.
  std::pair<double, double> errors(Approximation<Dim>& approx, double p0, const Vec<Dim>& a,
                                   const Vec<Dim>& v0, const Mat<Dim>& b) {
    for (Index i = 0; i < ps.size(); ++i) {
      ps.p[i] = p0 + a.dot(ps.x.col(i));
      ps.v.col(i) = v0 + b.transpose() * ps.x.col(i);
    }
    Rates<Dim> r;
    r.resize(ps.size());
    approx.gradients(ps, nb, r);
    double ep = 0, ev = 0;
    Index count = 0;
    for (Index i = 0; i < ps.size(); ++i) {
      EXPECT_TRUE(r.grad_p.col(i).allFinite() && r.grad_v[std::size_t(i)].allFinite()) << i;
      if (!interior[std::size_t(i)]) continue;
      ++count;
      ep = std::max(ep, (r.grad_p.col(i) - a).norm() / std::max(a.norm(), 1.0));
      ev = std::max(ev, (r.grad_v[std::size_t(i)] - b).norm() / std::max(b.norm(), 1.0));
    }
    EXPECT_GT(count, 0) << "no interior particle";
    return {ep, ev};
  }
};

TEST_P(ApproximationConformance, ConstantFieldHasZeroGradientInTheInterior) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    LatticeScene<Dim> s(interior_depth(GetParam().name));
    const auto approx = build<Approximation, Dim>(GetParam().name);
    Vec<Dim> v0;
    for (int d = 0; d < Dim; ++d) v0[d] = 0.3 - 0.5 * d;
    const auto [ep, ev] = s.errors(*approx, 2.5, Vec<Dim>::Zero(), v0, Mat<Dim>::Zero());
    // Round-off: the interior's neighbours come in pairs +-dx whose terms cancel to ~1e-15 of
    // terms of size p V |grad W| ~ 10 (3D); 1e-11 is far below any real gradient (O(1) here).
    EXPECT_LT(ep, 1e-11);
    EXPECT_LT(ev, 1e-11);
  });
}

TEST_P(ApproximationConformance, LinearFieldInTheInterior) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    LatticeScene<Dim> s(interior_depth(GetParam().name));
    const auto approx = build<Approximation, Dim>(GetParam().name);
    Vec<Dim> a, v0;
    for (int d = 0; d < Dim; ++d) a[d] = 0.7 + d, v0[d] = 0.2 * d;
    Mat<Dim> b = Mat<Dim>::Identity() * 0.5;
    b(0, Dim - 1) += 0.25;
    const auto [ep, ev] = s.errors(*approx, 3.0, a, v0, b);
    if (kLinearExact.count(GetParam().name)) {
      // Claimed exact: round-off of ~10-60 terms of O(1) and of a Dim x Dim solve (1e-15 each).
      EXPECT_LT(ep, 1e-12);
      EXPECT_LT(ev, 1e-12);
    } else {
      // Not claimed exact: first-order consistent in the interior. On this lattice the kernel's
      // discrete second moment differs from the identity by well under 1 % (h = 1.3 spacings);
      // 5 % allows it with margin and still fails a gradient missing a factor or a sign.
      EXPECT_LT(ep, 0.05);
      EXPECT_LT(ev, 0.05);
    }
    std::printf("%s %dD: interior linear-field errors %.2e (grad p), %.2e (grad v)\n",
                GetParam().name.c_str(), Dim, ep, ev);
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, ApproximationConformance,
                         testing::ValuesIn(cases("approximation")), case_name);

// ---------------------------------------------------------------------------------------------
// Neighbour searches: the same pairs as brute force.

class NeighbourConformance : public testing::TestWithParam<Case> {};

/// n random points in [0, 1]^Dim with h varying by a factor 3, every 9th position a duplicate.
template <int Dim>
std::pair<Points<Dim>, Scalars> random_points(Index n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), factor(0.5, 1.5);
  const double spacing = std::pow(double(n), -1.0 / Dim);
  Points<Dim> x(Dim, n);
  Scalars h(n);
  for (Index i = 0; i < n; ++i) {
    for (int d = 0; d < Dim; ++d) x(d, i) = unit(rng);
    h[i] = 1.2 * spacing * factor(rng);
  }
  for (Index i = 9; i < n; i += 9) x.col(i) = x.col(i - 5);
  return {x, h};
}

TEST_P(NeighbourConformance, SamePairsAsBruteForce) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto search = build<NeighbourSearch, Dim>(GetParam().name);
    NeighbourStore<Dim> nb;  // reused across the calls, as the run does
    // Rows for all points, and for the first ones only (the others are ghosts: they are listed
    // as neighbours but get no row); two supports; sizes that shrink and grow.
    struct Round {
      Index n, rows;
      double support;
      unsigned seed;
    };
    for (const Round& rd : {Round{300, 300, 2.0, 1}, Round{200, 150, 2.0, 2},
                            Round{400, 333, 1.5, 3}, Round{60, 60, 3.0, 4}}) {
      SCOPED_TRACE("n = " + std::to_string(rd.n) + ", rows = " + std::to_string(rd.rows) +
                   ", support = " + number(rd.support));
      const auto [x, h] = random_points<Dim>(rd.n, rd.seed);
      build_rows(*search, x, h, rd.support, rd.rows, nb);
      ASSERT_EQ(nb.rows(), rd.rows);
      Index pairs = 0;
      for (Index i = 0; i < rd.rows; ++i) {
        std::vector<Index> got(nb.j.begin() + nb.offset[std::size_t(i)],
                               nb.j.begin() + nb.offset[std::size_t(i) + 1]),
            want;
        for (Index j = 0; j < rd.n; ++j)
          if (j != i && (x.col(i) - x.col(j)).norm() < rd.support * 0.5 * (h[i] + h[j]))
            want.push_back(j);
        std::sort(got.begin(), got.end());  // as sets: the order is the search's own
        ASSERT_EQ(got, want) << "row " << i;
        pairs += Index(want.size());
      }
      EXPECT_GT(pairs, rd.rows);  // not a vacuous comparison: several neighbours per row
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, NeighbourConformance, testing::ValuesIn(cases("neighbours")),
                         case_name);

// ---------------------------------------------------------------------------------------------
// Integrators: constant rates, convergence order, rate evaluations per step, a closed state.

// Claimed orders of accuracy (the interface does not declare one): an integrator not listed is
// held to first order, the least a consistent method has.
const std::map<std::string, int> kOrder = {{"euler", 1}, {"ssp_rk2", 2}, {"ssp_rk3", 3}};

TEST(Conformance, IntegratorOrdersNameRegisteredPlugins) {
  test::load_plugins();
  for (const auto& [name, order] : kOrder)
    EXPECT_NE(Registry::instance().find("integrator", name), nullptr) << name;
}

/// Two ODEs, per particle and component: constant rates (dv = g, drho = 0.3, du = -0.2), or
/// linear ones (x'' = -x, rho' = -rho, u' = u / 2). Closes with p = rho u. step() drives an
/// integrator as the run does (take_step).
template <int Dim>
struct OdeSystem {
  bool linear = false;
  Vec<Dim> g;
  int rate_calls = 0;
  OdeSystem() {
    for (int d = 0; d < Dim; ++d) g[d] = 1.0 - 1.5 * d;
  }
  void rates(Particles<Dim>& ps, Rates<Dim>& out) {
    ++rate_calls;
    out.resize(ps.size());
    for (Index i = 0; i < ps.n_owned; ++i) {
      out.dv.col(i) = linear ? Vec<Dim>(-ps.x.col(i)) : g;
      out.drho[i] = linear ? -ps.rho[i] : 0.3;
      out.du[i] = linear ? 0.5 * ps.u[i] : -0.2;
    }
  }
  void close(Particles<Dim>& ps, Index b, Index e) {
    for (Index i = b; i < e; ++i) {
      ps.p[i] = ps.rho[i] * ps.u[i];
      ps.c[i] = 1.0;
    }
  }
  void step(Integrator<Dim>& integ, Particles<Dim>& ps, double dt) {
    take_step(
        integ, ps, dt, rates_, [&](Particles<Dim>& p, Rates<Dim>& r) { rates(p, r); },
        [&](Particles<Dim>& p, Index b, Index e) { close(p, b, e); });
  }
  Rates<Dim> rates_;
};

template <int Dim>
Particles<Dim> ode_start() {
  Particles<Dim> ps;
  ps.resize(23);
  for (Index i = 0; i < ps.size(); ++i) {
    for (int d = 0; d < Dim; ++d) {
      ps.x(d, i) = std::sin(1.0 + double(i) + d);
      ps.v(d, i) = std::cos(2.0 * double(i) - d);
    }
    ps.rho[i] = 1.0 + 0.1 * double(i);
    ps.u[i] = 2.0 + 0.05 * double(i);
    ps.m[i] = 1.0;
    ps.h[i] = 0.1;
  }
  return ps;
}

class IntegratorConformance : public testing::TestWithParam<Case> {
 protected:
  int order() const {
    const auto it = kOrder.find(GetParam().name);
    return it == kOrder.end() ? 1 : it->second;
  }
};

TEST_P(IntegratorConformance, ConstantRatesAndStages) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto integ = build<Integrator, Dim>(GetParam().name);
    ASSERT_GE(integ->stages(), 1);
    OdeSystem<Dim> sys;
    const Particles<Dim> p0 = ode_start<Dim>();
    Particles<Dim> ps = p0;
    const int steps = 16;
    const double dt = 1.0 / steps, t = 1.0;
    for (int s = 0; s < steps; ++s) sys.step(*integ, ps, dt);
    // stages() is what the CFL bound and the cost report count: one rates call each.
    EXPECT_EQ(sys.rate_calls, steps * integ->stages());
    for (Index i = 0; i < ps.size(); ++i) {
      // v, rho and u have constant derivatives: any consistent one-step method (stage weights
      // summing to 1) gets them exactly; 1e-13 is the round-off of 16 steps of O(1) sums.
      EXPECT_NEAR((ps.v.col(i) - (p0.v.col(i) + sys.g * t)).norm(), 0.0, 1e-13) << i;
      EXPECT_NEAR(ps.rho[i], p0.rho[i] + 0.3 * t, 1e-13) << i;
      EXPECT_NEAR(ps.u[i], p0.u[i] - 0.2 * t, 1e-13) << i;
      // x is quadratic in t: exact (round-off) from second order on; a first-order method errs
      // by |g| t dt / 2 (forward and symplectic Euler alike), so allow |g| t dt.
      const Vec<Dim> x = p0.x.col(i) + p0.v.col(i) * t + 0.5 * sys.g * t * t;
      const double tol = order() >= 2 ? 1e-13 : sys.g.norm() * t * dt;
      EXPECT_NEAR((ps.x.col(i) - x).norm(), 0.0, tol) << i;
      // The state the step leaves is closed (p, c from rho, u), as the run's close leaves it.
      EXPECT_DOUBLE_EQ(ps.p[i], ps.rho[i] * ps.u[i]) << i;
    }
  });
}

TEST_P(IntegratorConformance, ConvergesWithItsOrder) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto integ = build<Integrator, Dim>(GetParam().name);
    const Particles<Dim> p0 = ode_start<Dim>();
    // Largest error at t = 1 against x = x0 cos t + v0 sin t, rho0 e^-t, u0 e^(t/2).
    const auto error = [&](int steps) {
      OdeSystem<Dim> sys;
      sys.linear = true;
      Particles<Dim> ps = p0;
      for (int s = 0; s < steps; ++s) sys.step(*integ, ps, 1.0 / steps);
      double e = 0;
      for (Index i = 0; i < ps.size(); ++i) {
        const Vec<Dim> x = p0.x.col(i) * std::cos(1.0) + p0.v.col(i) * std::sin(1.0);
        const Vec<Dim> v = -p0.x.col(i) * std::sin(1.0) + p0.v.col(i) * std::cos(1.0);
        e = std::max({e, (ps.x.col(i) - x).norm(), (ps.v.col(i) - v).norm(),
                      std::abs(ps.rho[i] - p0.rho[i] * std::exp(-1.0)),
                      std::abs(ps.u[i] - p0.u[i] * std::exp(0.5))});
      }
      return e;
    };
    const double e1 = error(40), e2 = error(80);
    const double observed = std::log2(e1 / e2);
    std::printf("%s %dD: errors %.3e (dt = 1/40), %.3e (1/80): order %.2f (claimed %d)\n",
                GetParam().name.c_str(), Dim, e1, e2, observed, order());
    // dt = 1/40 is in the asymptotic range of these smooth ODEs (the next term is ~dt times
    // smaller); 0.2 allows it. The errors (>= 1e-8 at third order) are far above round-off.
    EXPECT_GT(observed, order() - 0.2);
    EXPECT_LT(e2, 0.05);  // and converging to the right answer, not merely at a rate
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, IntegratorConformance, testing::ValuesIn(cases("integrator")),
                         case_name);

// ---------------------------------------------------------------------------------------------
// Boundary treatments: no particle through a wall on a standard scene.
//
// Each treatment alone (its defaults) on a shipped wall deck, run in-process: 1D the paper's
// closed tube through the shock's reflection (t = 0.404) to 0.45, 2D the explosion against an
// infinite wall on a coarse lattice, 3D the same box in 3D, smaller. The stability monitor
// checks every particle's path against every wall after each step (status "unstable" with
// "went through wall" otherwise); final.csv is checked against the scene's walls independently.

class BoundaryConformance : public testing::TestWithParam<Case> {};

struct WallDeck {
  std::string file;
  std::vector<std::string> overrides;
};

WallDeck wall_deck(int dim) {
  if (dim == 1)
    return {"shock_tube_1d_fixed_wall.ini",
            {"simulation.t_end=0.45", "boundary.modified_equations.zero_normal_velocity="}};
  if (dim == 2)
    return {"explosion_2d_infinite_wall.ini", {"simulation.t_end=0.25", "scene.spacing=0.1"}};
  return {"explosion_2d_infinite_wall.ini",
          {"simulation.dimension=3", "simulation.t_end=0.15", "scene.spacing=0.125",
           "scene.half_width=1", "scene.radius=0.4", "scene.wall_x=0.5"}};
}

TEST_P(BoundaryConformance, NoParticleThroughAWall) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const std::string& name = GetParam().name;
    WallDeck wd = wall_deck(Dim);
    wd.overrides.push_back("boundaries.list=" + name);
    wd.overrides.push_back("output.times=");
    wd.overrides.push_back("output.frames=false");
    for (const ParamSpec& s : Registry::instance().find("boundary", name)->params.specs())
      if (s.required())
        wd.overrides.push_back("boundary." + name + "." + s.name + "=" + derived_value(s));
    const Deck deck =
        Deck::load(std::string(CSPM_SOURCE_DIR) + "/share/decks/" + wd.file, wd.overrides);
    RunOptions opts;
    opts.output_dir = test::scratch_dir("run");
    opts.progress = false;
    const auto level = spdlog::get_level();
    spdlog::set_level(spdlog::level::err);  // no per-run info lines, no "output time ignored"
    const RunResult res = run_deck(deck, opts);
    spdlog::set_level(level);
    EXPECT_EQ(res.status, "completed") << wd.file << ": " << res.message;
    EXPECT_EQ(res.message.find("through wall"), std::string::npos) << res.message;
    // The walls as the scene builds them from the same deck; the final positions on their gas
    // side (signed distance >= 0, the monitor's own test). Two-sided walls are left to the
    // monitor: a side is a matter of the path, not of the end point.
    const auto eos = test::make<EquationOfState, Dim>("ideal_gas");
    const auto& se = Registry::instance().lookup("scene", *deck.raw("scene", "type"), Dim, "test");
    const auto scene =
        Registry::instance().create<Scene, Dim>(se, deck.params("scene", se.params, {"type"}));
    const SceneSetup<Dim> setup = scene->build({eos.get(), 1.0});
    const auto rows = test::csv_rows(opts.output_dir + "/final.csv");
    ASSERT_EQ(Index(rows.size()), setup.particles.size());
    Index behind = 0;
    for (const auto& row : rows) {
      Vec<Dim> y;
      for (int d = 0; d < Dim; ++d) y[d] = row[std::size_t(d)];
      for (const Wall<Dim>& w : setup.walls)
        if (!w.two_sided && w.covers(y, res.t_final) && w.distance(y, res.t_final) < 0) {
          ++behind;
          ADD_FAILURE() << "a particle at " << y.transpose() << " is behind wall '" << w.name
                        << "' at t = " << res.t_final;
        }
    }
    EXPECT_EQ(behind, 0);
    std::printf("%s %dD: %s at t = %g after %ld steps, %ld particles (%.2f s)\n", name.c_str(), Dim,
                res.status.c_str(), res.t_final, res.steps, res.particles, res.wall_seconds);
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, BoundaryConformance, testing::ValuesIn(cases("boundary")),
                         case_name);

// ---------------------------------------------------------------------------------------------
// Scenes: the built setup is consistent.
//
// A scene is built from its defaults when it has no required parameter, and from every shipped
// deck (share/decks/*.ini) of that dimension that names it; the required lists of a scene
// (edges, densities, ...) depend on each other, which no declaration tells.

class SceneConformance : public testing::TestWithParam<Case> {};

template <int Dim>
void check_setup(const SceneSetup<Dim>& s, const EquationOfState<Dim>& eos) {
  const auto& ps = s.particles;
  ASSERT_GT(ps.size(), 0);
  EXPECT_EQ(ps.n_owned, ps.size());  // a scene makes no ghosts
  for (Index i = 0; i < ps.size(); ++i) {
    ASSERT_TRUE(ps.x.col(i).allFinite() && ps.v.col(i).allFinite()) << i;
    ASSERT_TRUE(ps.m[i] > 0 && std::isfinite(ps.m[i])) << i << ": m = " << ps.m[i];
    ASSERT_TRUE(ps.rho[i] > 0 && std::isfinite(ps.rho[i])) << i << ": rho = " << ps.rho[i];
    ASSERT_TRUE(ps.h[i] > 0 && std::isfinite(ps.h[i])) << i << ": h = " << ps.h[i];
    // The monitor stops a run at the first non-positive pressure: the initial state has none.
    const double p = eos.pressure(ps.rho[i], ps.u[i]);
    ASSERT_TRUE(p > 0 && std::isfinite(p)) << i << ": p = " << p << " (u = " << ps.u[i] << ")";
  }
  for (const Wall<Dim>& w : s.walls) {
    SCOPED_TRACE("wall '" + w.name + "'");
    EXPECT_FALSE(w.name.empty());
    EXPECT_NEAR(w.normal.norm(), 1.0, 1e-12);  // distances are normal . (y - point)
    EXPECT_TRUE(w.point.allFinite());
    EXPECT_GT(w.half_extent, 0.0);
    // Gas side: strictly in front of a one-sided wall (on it would be a zero distance, which
    // the one-sided differences divide by), off the plane of a two-sided one where it covers,
    // and off a symmetry plane (the core keeps the particles in front of it: symmetry.hpp).
    Index bad = 0;
    for (Index i = 0; i < ps.size(); ++i) {
      const Vec<Dim> y = ps.x.col(i);
      if (!w.covers(y, 0.0)) continue;
      const double d = w.distance(y, 0.0);
      if (w.two_sided || w.symmetry ? d == 0.0 : !(d > 0.0)) {
        if (++bad <= 5) ADD_FAILURE() << "particle " << i << " at distance " << d;
      }
    }
    EXPECT_EQ(bad, 0);
  }
  for (const auto& dc : s.discontinuities) {
    EXPECT_TRUE(bool(dc.distance));
    EXPECT_TRUE(dc.rho_in > 0 && dc.rho_out > 0);
    EXPECT_TRUE(dc.spacing_in > 0 && dc.spacing_out > 0);  // initial smoothing's width
  }
  if (s.riemann) {
    EXPECT_LT(s.riemann->x_min, s.riemann->x0);
    EXPECT_LT(s.riemann->x0, s.riemann->x_max);
  }
}

TEST_P(SceneConformance, SetupIsConsistent) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const std::string& name = GetParam().name;
    const PluginEntry& e = *Registry::instance().find("scene", name);
    const auto eos = test::make<EquationOfState, Dim>("ideal_gas");
    int built = 0;
    if (std::none_of(e.params.specs().begin(), e.params.specs().end(),
                     [](const ParamSpec& s) { return s.required(); })) {
      SCOPED_TRACE("defaults");
      check_setup<Dim>(test::make<Scene, Dim>(name)->build({eos.get(), 1.5}), *eos);
      ++built;
    }
    namespace fs = std::filesystem;
    std::vector<fs::path> decks;
    for (const auto& f : fs::directory_iterator(fs::path(CSPM_SOURCE_DIR) / "share" / "decks"))
      if (f.path().extension() == ".ini") decks.push_back(f.path());
    std::sort(decks.begin(), decks.end());
    for (const auto& path : decks) {
      const Deck deck = Deck::load(path.string());
      if (deck.raw("scene", "type") != name ||
          deck.raw("simulation", "dimension") != std::to_string(Dim))
        continue;
      SCOPED_TRACE(path.filename().string());
      const double h_factor =
          deck.raw("simulation", "h_factor") ? std::stod(*deck.raw("simulation", "h_factor")) : 1.5;
      const auto scene =
          Registry::instance().create<Scene, Dim>(e, deck.params("scene", e.params, {"type"}));
      check_setup<Dim>(scene->build({eos.get(), h_factor}), *eos);
      ++built;
    }
    EXPECT_GT(built, 0) << "scene '" << name << "' in " << Dim
                        << "D has required parameters and no shipped deck to build it from";
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, SceneConformance, testing::ValuesIn(cases("scene")),
                         case_name);

// ---------------------------------------------------------------------------------------------
// Stabilizers: build in every dimension; a uniform gas at rest is left as it is.
//
// A uniform state at rest is a steady solution of the Euler equations: a stabilizer damps or
// smooths departures from it, so it must add no rate there (artificial viscosity acts on
// approaching pairs only, Eq. 28; a smoothing of a constant field is that constant), and its
// corrections after a step and of the initial state (here across a discontinuity whose two
// sides are the same state) must leave it unchanged.

class StabilizerConformance : public testing::TestWithParam<Case> {};

TEST_P(StabilizerConformance, UniformGasAtRestIsLeftAlone) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto st = build<Stabilizer, Dim>(GetParam().name);
    const int per_axis = Dim == 1 ? 40 : Dim == 2 ? 14 : 8;
    Particles<Dim> ps = test::lattice<Dim>(per_axis, 0.1, 1.3);
    const auto eos = test::make<EquationOfState, Dim>("ideal_gas");
    for (Index i = 0; i < ps.size(); ++i) {
      ps.u[i] = 2.5;
      ps.p[i] = eos->pressure(ps.rho[i], ps.u[i]);
      ps.c[i] = eos->sound_speed(ps.rho[i], ps.u[i]);
    }
    const auto kernel = test::make<Kernel, Dim>(kKernel);
    const auto search = test::make<NeighbourSearch, Dim>("cell_list");
    NeighbourStore<Dim> nb;
    build_rows(*search, ps.x, ps.h, kernel->support(), ps.size(), nb);
    nb.compute_pairs(ps.x, ps.h, *kernel, PairData::gradients);
    const std::vector<Wall<Dim>> walls;
    Discontinuity<Dim> same;  // a plane through the middle with the same state on both sides
    const double mid = 0.05 * (per_axis - 1) + 0.0123;
    same.distance = [mid](const Vec<Dim>& y) { return y[0] - mid; };
    same.rho_in = same.rho_out = 1.0;
    same.u_in = same.u_out = 2.5;
    same.spacing_in = same.spacing_out = 0.1;
    const std::vector<Discontinuity<Dim>> discs{same};
    StepContext<Dim> ctx;
    ctx.dt = 1e-3;
    ctx.walls = &walls;
    ctx.discontinuities = &discs;
    ctx.kernel = kernel.get();

    Rates<Dim> r;
    r.resize(ps.size());
    for (Index i = 0; i < ps.size(); ++i) {  // what the rates held before: must stay bitwise
      r.du[i] = std::sin(double(i));
      r.drho[i] = std::cos(double(i));
      for (int d = 0; d < Dim; ++d) r.dv(d, i) = std::sin(3.0 * double(i) + d);
    }
    const Rates<Dim> before = r;
    st->add_rates(ps, nb, r, ctx);
    for (Index i = 0; i < ps.size(); ++i) {
      EXPECT_EQ(r.du[i], before.du[i]) << i;
      EXPECT_EQ(r.drho[i], before.drho[i]) << i;
      EXPECT_EQ(r.dv.col(i), before.dv.col(i)) << i;
    }

    // After a step and initially: v stays zero and rho, u within 1e-14 relative (a Shepard
    // average of a constant over ~10-60 neighbours; a blend of two equal states).
    const Particles<Dim> start = ps;
    for (const char* hook : {"after_step", "initialize"}) {
      SCOPED_TRACE(hook);
      if (hook[0] == 'a')
        test::after_step(*st, ps, *search, ctx);
      else
        st->initialize(ps, ctx);
      ASSERT_EQ(ps.size(), start.size());
      for (Index i = 0; i < ps.size(); ++i) {
        EXPECT_LT(ps.v.col(i).norm(), 1e-14) << i;
        EXPECT_EQ(ps.x.col(i), start.x.col(i)) << i;
        EXPECT_NEAR(ps.rho[i], 1.0, 1e-14) << i;
        EXPECT_NEAR(ps.u[i], 2.5, 2.5e-14) << i;
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, StabilizerConformance, testing::ValuesIn(cases("stabilizer")),
                         case_name);

// ---------------------------------------------------------------------------------------------
// Postprocessors: valid summary.json, well-formed CSV files, declared study columns present.
//
// Each postprocessor alone (`[postprocessors] list = <name>`, its defaults) on the standard
// scenes of its dimension: 1D the free tube (a Riemann problem) and the closed one (probed walls),
// 2D and 3D the free explosion (a radial reference) and the explosion against an infinite wall, on
// coarse lattices and briefly. A postprocessor finds nothing to do on some of them (no exact
// solution, no wall), so a declared column may be empty (NaN) in a run, but not in all of them.

class PostprocessorConformance : public testing::TestWithParam<Case> {};

std::vector<WallDeck> postprocessor_decks(int dim) {
  if (dim == 1) return {{"shock_tube_1d.ini", {}}, wall_deck(1)};
  const std::vector<std::string> coarse =
      dim == 2 ? std::vector<std::string>{"simulation.t_end=0.1", "scene.spacing=0.1"}
               : std::vector<std::string>{"simulation.dimension=3", "simulation.t_end=0.06",
                                          "scene.spacing=0.15",     "scene.half_width=1",
                                          "scene.radius=0.4",       "scene.wall_x=0.5"};
  std::vector<std::string> free = coarse;
  if (dim == 3) free.pop_back();  // no wall: wall_x is not used
  std::vector<WallDeck> decks{{"explosion_2d_free.ini", free},
                              {"explosion_2d_infinite_wall.ini", coarse}};
  // A finite wall in 2D: its ends are where the void probe measures by default.
  if (dim == 2) decks.push_back({"explosion_2d_finite_wall.ini", coarse});
  return decks;
}

TEST_P(PostprocessorConformance, ValidSummaryAndDeclaredColumns) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const std::string& name = GetParam().name;
    const PluginEntry& e = *Registry::instance().find("postprocessor", name);
    std::set<std::string> headers;
    for (const StudyColumn& c : e.study_columns) {
      EXPECT_FALSE(c.name.empty());
      EXPECT_FALSE(c.doc.empty()) << c.name;
      EXPECT_TRUE(bool(c.value)) << c.name;
      EXPECT_TRUE(headers.insert(c.name).second) << "column '" << c.name << "' declared twice";
    }
    std::map<std::string, int> filled;  // column -> runs in which it has a value
    int run = 0;
    for (WallDeck wd : postprocessor_decks(Dim)) {
      SCOPED_TRACE(wd.file);
      wd.overrides.push_back("postprocessors.list=" + name);
      wd.overrides.push_back("output.frames=false");
      for (const ParamSpec& s : e.params.specs())
        if (s.required())
          wd.overrides.push_back("postprocessor." + name + "." + s.name + "=" + derived_value(s));
      const Deck deck =
          Deck::load(std::string(CSPM_SOURCE_DIR) + "/share/decks/" + wd.file, wd.overrides);
      RunOptions opts;
      opts.output_dir = test::scratch_dir("run" + std::to_string(run++));
      opts.progress = false;
      const auto level = spdlog::get_level();
      spdlog::set_level(spdlog::level::err);  // no per-run info lines, no "output time ignored"
      const RunResult res = run_deck(deck, opts);
      spdlog::set_level(level);
      EXPECT_EQ(res.status, "completed") << res.message;
      // summary.json: JSON (Json::parse throws on the first error), an object.
      Json summary;
      ASSERT_NO_THROW(summary = Json::parse(test::read_text(opts.output_dir + "/summary.json")));
      ASSERT_TRUE(summary.is_object());
      // Every CSV file of the run: a header, then rows of numbers as many as the header's names.
      for (const auto& f : std::filesystem::directory_iterator(opts.output_dir)) {
        if (f.path().extension() != ".csv") continue;
        SCOPED_TRACE(f.path().filename().string());
        std::ifstream in(f.path());
        std::string line;
        ASSERT_TRUE(bool(std::getline(in, line))) << "empty";
        const auto fields = [](const std::string& l) {
          std::vector<std::string> out;
          std::stringstream s(l);
          for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
          return out;
        };
        const std::size_t columns = fields(line).size();
        EXPECT_GT(columns, 0u);
        for (int row = 1; std::getline(in, line); ++row) {
          const auto cells = fields(line);
          ASSERT_EQ(cells.size(), columns) << "row " << row << ": " << line;
          for (const auto& cell : cells) {
            std::size_t used = 0;
            EXPECT_NO_THROW((void)std::stod(cell, &used)) << "row " << row << ": " << cell;
          }
        }
      }
      // The declared columns read this summary: a number, or NaN where the run has no result.
      for (const StudyColumn& c : e.study_columns) {
        const double v = c.value(summary);
        EXPECT_FALSE(std::isinf(v)) << c.name;
        if (std::isfinite(v)) ++filled[c.name];
      }
    }
    // Not in 3D: its lattices here are too coarse for some results (the radial comparison
    // leaves out 3 h around the shock, which is then most of the axis); 1D and 2D have them all.
    if (Dim < 3) {
      for (const StudyColumn& c : e.study_columns)
        EXPECT_GT(filled[c.name], 0) << "column '" << c.name << "' is empty in every standard run";
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, PostprocessorConformance,
                         testing::ValuesIn(cases("postprocessor")), case_name);

// ---------------------------------------------------------------------------------------------
// Motion laws: the wall starts at its point, its velocity is the derivative of its shift (also
// across a coupled law's steps), the answers do not change the law, a uniform law says what it
// does.

class MotionConformance : public testing::TestWithParam<Case> {};

/// "key = value" lines for a motion law's required parameters: a list gets one number per
/// dimension (a vector); a table needs rows, which have no default.
std::string motion_params(const std::string& name, int dim) {
  if (name == "table") {
    const auto row = [&](const char* v) {
      std::string s;
      for (int d = 0; d < dim; ++d) s += std::string(" ") + v;
      return s;
    };
    return "times = 0.1 0.3 0.3 0.5\nvelocities =" + row("0.5") + row("-1") + row("2") + row("0") +
           "\n";
  }
  std::string lines;
  for (const ParamSpec& s : Registry::instance().find("motion", name)->params.specs()) {
    if (!s.required()) continue;
    std::string v = derived_value(s);
    if (s.type == ParamType::RealList)
      for (int d = 1; d < dim; ++d) v += " " + derived_value(s);
    lines += s.name + " = " + v + "\n";
  }
  return lines;
}

TEST_P(MotionConformance, VelocityIsTheShiftsDerivative) {
  for_dim(GetParam().dim, [&]<int Dim>() {
    const auto law =
        test::make<WallMotion, Dim>(GetParam().name, motion_params(GetParam().name, Dim));
    EXPECT_FALSE(law->describe().empty());
    EXPECT_EQ(law->shift(0), Vec<Dim>::Zero()) << "the wall starts at its point";
    const double dt = 0.01, delta = 1e-6;
    for (int step = 0; step < 60; ++step) {
      const double t0 = step * dt;
      if (law->coupled()) {  // the gas pushes: front and back pressures that vary
        WallLoad<Dim> load;
        load.t = t0;
        load.normal = Vec<Dim>::Unit(0);
        load.p_front = 1 + 0.5 * std::sin(10 * t0);
        load.p_back = step % 2 ? NAN : 0.2;
        const Vec<Dim> before = law->shift(t0 - 0.5 * dt);
        law->advance(load);
        EXPECT_EQ(law->shift(t0 - 0.5 * dt), before) << "advance changed the past, t = " << t0;
      }
      for (const double f : {0.25, 0.5, 0.75}) {  // inside the step, away from its ends
        const double t = t0 + f * dt;
        const Vec<Dim> slope = (law->shift(t + delta) - law->shift(t - delta)) / (2 * delta);
        const Vec<Dim> v = law->velocity(t);
        EXPECT_LT((slope - v).norm(), 1e-6 * (1 + v.norm())) << "t = " << t;
        EXPECT_EQ(law->velocity(t), v) << "asking changed the law";
      }
    }
    if (const auto u = law->uniform()) {
      for (const double t : {0.05, 0.2, 0.45}) {
        EXPECT_EQ(law->velocity(t), t >= u->start ? u->velocity : Vec<Dim>::Zero()) << t;
      }
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Conformance, MotionConformance, testing::ValuesIn(cases("motion")),
                         case_name);

}  // namespace
}  // namespace cspm
