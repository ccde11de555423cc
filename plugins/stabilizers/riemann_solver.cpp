// Riemann-solver pair pressure (METHOD.md section 8.5, Eq. G1-G5; Godunov SPH after Inutsuka 2002,
// JCP 179, 238): each pair's pressure p_i + p_j replaced by 2 p* of an HLLC problem along the pair.
#include <algorithm>
#include <cmath>
#include <cspm/execution.hpp>
#include <cspm/plugin.hpp>
#include <cspm/stabilizer.hpp>

#include "hllc.hpp"

namespace cspm {
namespace {

/// Per pair (i, j), e = (x_j - x_i)/r the axis, the states of i and j (reconstructed to the pair
/// midpoint along e with the gradients the approximation computed this stage, out.grad_v and
/// out.grad_p, and a limited slope: Eq. G1), then HLLC's star pressure p* between them (G2).
/// The pair force becomes -2 p* grad W_ij in place of the pressure sum's -(p_i + p_j) grad W_ij:
/// this plugin adds the difference (G3) and the heating that balances its work, shared by the
/// two particles as the artificial viscosity's is (G4), so that momentum and energy are
/// conserved by the term itself (G5).
template <int Dim>
class RiemannSolverPressure : public Stabilizer<Dim> {
 public:
  static ParamList params() {
    ParamList p;
    p.real("slope_ratio", 1.0,
           "theta of the limiter L(s, d) = sign(d) min(|s|, theta |d|) for s d > 0, else 0: "
           "s the slope from a particle's gradient over the pair, d the pair's difference "
           "(0: first-order Godunov, piecewise-constant states; 1: the midpoint states stay "
           "between each particle's value and the pair mean)")
        .min(0)
        .max(2);
    p.string("reconstruct", "separating",
             "Which pairs get the reconstruction: separating (u_j >= u_i along the pair: "
             "rarefactions and smooth expansion; approaching pairs keep the first-order "
             "solver's full dissipation) or all")
        .choices({"separating", "all"});
    return p;
  }
  explicit RiemannSolverPressure(const Params& p)
      : theta_(p.real("slope_ratio")), all_(p.string("reconstruct") == "all") {}

  void add_rates(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
                 const StepContext<Dim>&) override {
    const Index n = ps.n_owned;
    const Mat<Dim>* grad_v = out.grad_v.data();
    const double theta = theta_;
    const bool all = all_;
    // L(s, d) of Eq. G1: 0 at an extremum (s and d of opposite signs), the slope itself where
    // it is within theta times the pair's difference.
    const auto limited = [theta](double s, double d) {
      if (!(s * d > 0)) return 0.0;
      return std::abs(s) < theta * std::abs(d) ? s : theta * d;
    };
    for_each_particle(n, [&](Index i) {
      const Vec<Dim> vi = ps.v.col(i);
      const double pi = ps.p[i];
      const RiemannSide base_i{ps.rho[i], 0, pi, ps.c[i], gamma(ps, i)};
      Vec<Dim> force = Vec<Dim>::Zero();
      double heat = 0;
      for (const auto pair : nb.row(i)) {
        const Index j = pair.j();
        const Vec<Dim> dx = pair.dx();  // x_i - x_j
        const double r2 = dx.squaredNorm();
        if (j == i || r2 == 0) continue;
        const double r = std::sqrt(r2);
        const Vec<Dim> e = -dx / r;
        const double ui = e.dot(vi), uj = e.dot(ps.v.col(j)), pj = ps.p[j];
        RiemannSide left = base_i, right{ps.rho[j], uj, pj, ps.c[j], gamma(ps, j)};
        left.u = ui;
        // A ghost (j >= n) has no gradient of its own this stage: its pairs keep the
        // particles' own values (first order), the mirror problem of a wall.
        if (j < n && theta > 0 && (all || uj >= ui)) {
          const double du = uj - ui, dp = pj - pi;
          left.u += 0.5 * limited(dx.dot(grad_v[i] * dx) / r, du);
          right.u -= 0.5 * limited(dx.dot(grad_v[j] * dx) / r, du);
          left.p += 0.5 * limited(-dx.dot(out.grad_p.col(i)), dp);
          right.p -= 0.5 * limited(-dx.dot(out.grad_p.col(j)), dp);
        }
        const double excess = hllc_star(left, right).p - 0.5 * (pi + pj);  // p* - pbar
        // w = V_j e . grad_i W_ij >= 0 (grad_i W_ij = dx dW/dr / r points from i to j).
        const double w = -ps.volume(j) * r * pair.dwdr_r();
        force -= 2 * w * excess * e;
        heat += w * excess * (ui - uj);
      }
      out.dv.col(i) += force / ps.rho[i];
      out.du[i] += heat / ps.rho[i];
    });
  }

 private:
  /// rho c^2 / p: the ratio of specific heats of an ideal gas, what HLLC's wave speeds need
  /// (1.4 for a state without pressure, where it only scales a shock's speed estimate).
  static double gamma(const Particles<Dim>& ps, Index i) {
    return ps.p[i] > 0 ? ps.rho[i] * ps.c[i] * ps.c[i] / ps.p[i] : 1.4;
  }

  double theta_;
  bool all_;
};

}  // namespace

CSPM_REGISTER_PLUGIN(
    Stabilizer, RiemannSolverPressure, "riemann_solver",
    "Godunov SPH pair pressure: each pair's p_i + p_j replaced by 2 p* of an "
    "HLLC Riemann problem between limited midpoint reconstructions (Inutsuka 2002)",
    1, 2, 3);

}  // namespace cspm
