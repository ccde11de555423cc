// Kernel "wendland_c2": Wendland's C2 function, support 2h (METHOD.md section 4, "other kernels").
// 1D: W = 5/(8h) (1-q/2)^3 (3q/2+1); 2D/3D: W = sigma/h^D (1-q/2)^4 (2q+1), q = r/h.
#include <algorithm>
#include <cspm/kernel.hpp>
#include <cspm/plugin.hpp>
#include <numbers>

namespace {

/// sigma_D: 5/8 (1D, the 1D Wendland C2 form), 7/(4 pi) (2D), 21/(16 pi) (3D).
template <int Dim>
constexpr double wendland_sigma() {
  if constexpr (Dim == 1) return 5.0 / 8.0;
  if constexpr (Dim == 2) return 7.0 / (4.0 * std::numbers::pi);
  return 21.0 / (16.0 * std::numbers::pi);
}

template <int Dim>
class WendlandC2 : public cspm::Kernel<Dim> {
 public:
  explicit WendlandC2(const cspm::Params&) {}

  double support() const override { return 2.0; }

  // With t = (1 - q/2)_+:
  //   1D:    W ~ t^3 (1.5 q + 1),  dW/dq ~ -3 q t^2
  //   2D/3D: W ~ t^4 (2 q + 1),    dW/dq ~ -5 q t^3
  void evaluate(const double* r, const double* h, double* w, double* dwdr,
                cspm::Index n) const override {
    constexpr double sigma = wendland_sigma<Dim>();
    for (cspm::Index k = 0; k < n; ++k) {
      const double inv_h = 1.0 / h[k];
      double norm = sigma;
      for (int d = 0; d < Dim; ++d) norm *= inv_h;
      const double q = r[k] * inv_h;
      const double t = std::max(0.0, 1.0 - 0.5 * q);
      const double t2 = t * t;
      if constexpr (Dim == 1) {
        w[k] = norm * t2 * t * (1.5 * q + 1.0);
        dwdr[k] = norm * inv_h * (-3.0 * q * t2);
      } else {
        w[k] = norm * t2 * t2 * (2.0 * q + 1.0);
        dwdr[k] = norm * inv_h * (-5.0 * q * t2 * t);
      }
    }
  }
};

}  // namespace

CSPM_REGISTER_PLUGIN(Kernel, WendlandC2, "wendland_c2", "Wendland C2 (1D: its 1D form), support 2h",
                     1, 2, 3);
