// Tests of the kernel plugins (plugins/kernels): normalisation in 1D/2D/3D, dW/dr against finite
// differences, compact support, positivity, known values (METHOD.md section 4).
#include <gtest/gtest.h>

#include <cmath>
#include <cspm/kernel.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "support.hpp"

namespace {

using cspm::Kernel;

constexpr double kPi = std::numbers::pi;

/// Measure of the unit sphere's surface in Dim dimensions: 2 (1D: both sides), 2 pi r, 4 pi r^2.
template <int Dim>
double shell(double r) {
  if constexpr (Dim == 1) return 2.0;
  if constexpr (Dim == 2) return 2.0 * kPi * r;
  return 4.0 * kPi * r * r;
}

/// Integral of W over the ball of radius support*h by 5-point Gauss-Legendre on each unit of q
/// (q in [0,1], [1,2]): the kernels are polynomials of degree <= 5 on each piece, so with the
/// shell factor (degree <= 2) the rule is exact up to round-off.
template <int Dim>
double radial_integral(const Kernel<Dim>& k, double h) {
  static const double node[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                 0.9061798459386640};
  static const double weight[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                   0.4786286704993665, 0.2369268850561891};
  double sum = 0.0;
  const int pieces = int(std::lround(k.support()));
  for (int p = 0; p < pieces; ++p) {
    const double a = p * h, b = (p + 1) * h;
    for (int g = 0; g < 5; ++g) {
      const double r = 0.5 * (a + b) + 0.5 * (b - a) * node[g];
      sum += 0.5 * (b - a) * weight[g] * shell<Dim>(r) * k.w(r, h);
    }
  }
  return sum;
}

/// Sum of W(|y|) dV over a Cartesian lattice of spacing s (offset by s/3 from the origin so that
/// the kernel's centre is not a node): the discrete normalisation a particle sum sees.
template <int Dim>
double lattice_sum(const Kernel<Dim>& k, double h, double s) {
  const int m = int(std::ceil(k.support() * h / s)) + 1;
  std::vector<double> r, hs, w, dw;
  int idx[3] = {-m, -m, -m};
  for (;;) {
    double r2 = 0.0;
    for (int d = 0; d < Dim; ++d) {
      const double y = (idx[d] + 1.0 / 3.0) * s;
      r2 += y * y;
    }
    r.push_back(std::sqrt(r2));
    int d = 0;
    while (d < Dim && ++idx[d] > m) idx[d++] = -m;
    if (d == Dim) break;
  }
  hs.assign(r.size(), h);
  w.resize(r.size());
  dw.resize(r.size());
  k.evaluate(r.data(), hs.data(), w.data(), dw.data(), cspm::Index(r.size()));
  double sum = 0.0;
  for (double v : w) sum += v;
  return sum * std::pow(s, Dim);
}

class KernelTest : public ::testing::TestWithParam<std::string> {};

template <int Dim>
void check_normalisation(const std::string& name) {
  SCOPED_TRACE(name + " in " + std::to_string(Dim) + "D");
  const auto k = cspm::test::make<Kernel, Dim>(name);
  EXPECT_EQ(k->support(), 2.0);
  for (double h : {1.0, 0.37, 2.5}) {
    // Exact quadrature: only round-off remains.
    EXPECT_NEAR(radial_integral<Dim>(*k, h), 1.0, 1e-12) << "h = " << h;
    // Lattice with 20 points per h: the particle-sum normalisation error of a C2 kernel.
    EXPECT_NEAR(lattice_sum<Dim>(*k, h, h / 20.0), 1.0, 1e-4) << "h = " << h;
  }
}

TEST_P(KernelTest, Normalisation) {
  check_normalisation<1>(GetParam());
  check_normalisation<2>(GetParam());
  check_normalisation<3>(GetParam());
}

template <int Dim>
void check_derivative(const std::string& name) {
  SCOPED_TRACE(name + " in " + std::to_string(Dim) + "D");
  const auto k = cspm::test::make<Kernel, Dim>(name);
  for (double h : {1.0, 0.3}) {
    const double scale = 1.0 / std::pow(h, Dim + 1);  // size of dW/dr
    const double eps = 1e-5 * h;
    // Many r over (0, 2.2h): across the joins at q = 1 and q = 2 (both kernels are C2 there,
    // so the central difference stays second-order accurate).
    for (int s = 1; s < 440; ++s) {
      const double r = s * 0.005 * h;
      const double fd = (k->w(r + eps, h) - k->w(r - eps, h)) / (2.0 * eps);
      EXPECT_NEAR(k->dwdr(r, h), fd, 1e-7 * scale) << "r/h = " << r / h;
    }
    EXPECT_EQ(k->dwdr(0.0, h), 0.0);
  }
}

TEST_P(KernelTest, DerivativeMatchesFiniteDifferences) {
  check_derivative<1>(GetParam());
  check_derivative<2>(GetParam());
  check_derivative<3>(GetParam());
}

template <int Dim>
void check_support(const std::string& name) {
  SCOPED_TRACE(name + " in " + std::to_string(Dim) + "D");
  const auto k = cspm::test::make<Kernel, Dim>(name);
  for (double h : {1.0, 0.05, 7.0}) {
    const double rs = k->support() * h;
    for (int s = 0; s <= 1000; ++s) {
      const double r = rs * (1.0 + 0.01 * s);  // from exactly support*h to 11 support*h
      EXPECT_EQ(k->w(r, h), 0.0) << "r/h = " << r / h;
      EXPECT_EQ(k->dwdr(r, h), 0.0) << "r/h = " << r / h;
    }
    double previous = k->w(0.0, h);
    for (int s = 0; s <= 2000; ++s) {
      const double r = rs * s / 2000.0;
      const double w = k->w(r, h);
      EXPECT_GE(w, 0.0) << "r/h = " << r / h;
      EXPECT_LE(w, previous) << "not monotone at r/h = " << r / h;
      EXPECT_LE(k->dwdr(r, h), 0.0) << "r/h = " << r / h;
      previous = w;
    }
  }
}

TEST_P(KernelTest, CompactSupportAndPositive) {
  check_support<1>(GetParam());
  check_support<2>(GetParam());
  check_support<3>(GetParam());
}

template <int Dim>
void check_arrays(const std::string& name) {
  SCOPED_TRACE(name + " in " + std::to_string(Dim) + "D");
  const auto k = cspm::test::make<Kernel, Dim>(name);
  std::vector<double> r, h;
  for (int s = 0; s < 97; ++s) {
    r.push_back(0.031 * s);
    h.push_back(0.5 + 0.013 * s);
  }
  std::vector<double> w(r.size()), dw(r.size());
  k->evaluate(r.data(), h.data(), w.data(), dw.data(), cspm::Index(r.size()));
  for (std::size_t s = 0; s < r.size(); ++s) {
    EXPECT_EQ(w[s], k->w(r[s], h[s]));
    EXPECT_EQ(dw[s], k->dwdr(r[s], h[s]));
  }
}

TEST_P(KernelTest, ArrayEvaluationMatchesScalar) {
  check_arrays<1>(GetParam());
  check_arrays<2>(GetParam());
  check_arrays<3>(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest, ::testing::Values("cubic_spline", "wendland_c2"),
                         [](const auto& info) { return info.param; });

// Closed-form values at q = 0, 1, 1.5 with h = 0.5 (W scales as h^-Dim).
TEST(KernelValues, CubicSpline) {
  const double h = 0.5;
  const auto k1 = cspm::test::make<Kernel, 1>("cubic_spline");
  const auto k2 = cspm::test::make<Kernel, 2>("cubic_spline");
  const auto k3 = cspm::test::make<Kernel, 3>("cubic_spline");
  const double s1 = 2.0 / 3.0 / h, s2 = 10.0 / (7.0 * kPi) / (h * h), s3 = 1.0 / kPi / (h * h * h);
  EXPECT_NEAR(k1->w(0.0, h), s1, 1e-14);
  EXPECT_NEAR(k2->w(0.0, h), s2, 1e-14);
  EXPECT_NEAR(k3->w(0.0, h), s3, 1e-14);
  EXPECT_NEAR(k2->w(h, h), 0.25 * s2, 1e-14);
  EXPECT_NEAR(k3->w(1.5 * h, h), s3 * 0.125 / 4.0, 1e-14);
  // dW/dr = sigma/h^(D+1) (-3 q + 9/4 q^2) at q = 0.5
  EXPECT_NEAR(k1->dwdr(0.5 * h, h), s1 / h * (-1.5 + 2.25 * 0.25), 1e-13);
}

TEST(KernelValues, WendlandC2) {
  const double h = 0.5;
  const auto k1 = cspm::test::make<Kernel, 1>("wendland_c2");
  const auto k2 = cspm::test::make<Kernel, 2>("wendland_c2");
  const auto k3 = cspm::test::make<Kernel, 3>("wendland_c2");
  const double s1 = 5.0 / 8.0 / h, s2 = 7.0 / (4.0 * kPi) / (h * h),
               s3 = 21.0 / (16.0 * kPi) / (h * h * h);
  EXPECT_NEAR(k1->w(0.0, h), s1, 1e-14);
  EXPECT_NEAR(k2->w(0.0, h), s2, 1e-14);
  EXPECT_NEAR(k3->w(0.0, h), s3, 1e-14);
  EXPECT_NEAR(k1->w(h, h), s1 * 0.125 * 2.5, 1e-14);          // (1/2)^3 (3/2 + 1)
  EXPECT_NEAR(k2->w(h, h), s2 * 0.0625 * 3.0, 1e-14);         // (1/2)^4 (2 + 1)
  EXPECT_NEAR(k3->dwdr(h, h), -s3 / h * 5.0 * 0.125, 1e-13);  // -5 q (1 - q/2)^3
}

TEST(KernelRegistry, BothKernelsInAllDimensions) {
  cspm::test::load_plugins();
  const auto& reg = cspm::Registry::instance();
  for (const char* name : {"cubic_spline", "wendland_c2"}) {
    const auto* e = reg.find("kernel", name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_EQ(e->dimensions(), "1, 2, 3");
    EXPECT_TRUE(e->params.specs().empty());
    EXPECT_FALSE(e->description.empty());
  }
}

}  // namespace
