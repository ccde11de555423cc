// Kernel "cubic_spline": the cubic B-spline of Monaghan & Lattanzio (1985), support 2h, the
// kernel of the paper (METHOD.md section 4). W = sigma/h^D * [(2-q)_+^3 / 4 - (1-q)_+^3], q = r/h.
#include <algorithm>
#include <cspm/kernel.hpp>
#include <cspm/plugin.hpp>
#include <numbers>

namespace {

/// sigma_D: 2/3 (1D), 10/(7 pi) (2D), 1/pi (3D).
template <int Dim>
constexpr double cubic_sigma() {
  if constexpr (Dim == 1) return 2.0 / 3.0;
  if constexpr (Dim == 2) return 10.0 / (7.0 * std::numbers::pi);
  return 1.0 / std::numbers::pi;
}

template <int Dim>
class CubicSpline : public cspm::Kernel<Dim> {
 public:
  explicit CubicSpline(const cspm::Params&) {}

  double support() const override { return 2.0; }

  // Branch-free form of the piecewise polynomial:
  //   0 <= q < 1: 1 - 3/2 q^2 + 3/4 q^3,   1 <= q < 2: (2 - q)^3 / 4,   q >= 2: 0,
  //   dW/dq = -3/4 (2-q)_+^2 + 3 (1-q)_+^2.
  void evaluate(const double* r, const double* h, double* w, double* dwdr,
                cspm::Index n) const override {
    constexpr double sigma = cubic_sigma<Dim>();
    for (cspm::Index k = 0; k < n; ++k) {
      const double inv_h = 1.0 / h[k];
      double norm = sigma;
      for (int d = 0; d < Dim; ++d) norm *= inv_h;
      const double q = r[k] * inv_h;
      const double a = std::max(0.0, 2.0 - q);
      const double b = std::max(0.0, 1.0 - q);
      w[k] = norm * (0.25 * a * a * a - b * b * b);
      dwdr[k] = norm * inv_h * (3.0 * b * b - 0.75 * a * a);
    }
  }
};

}  // namespace

CSPM_REGISTER_PLUGIN(Kernel, CubicSpline, "cubic_spline",
                     "Cubic B-spline (Monaghan & Lattanzio 1985), support 2h", 1, 2, 3);
