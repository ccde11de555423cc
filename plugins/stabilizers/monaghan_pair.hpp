// Monaghan's artificial viscosity (METHOD.md Eq. 28-29), shared by artificial_viscosity and
// reconstructed_viscosity: Pi_ij of one approaching pair, and its sums over every particle's pairs.
#pragma once

#include <cspm/execution.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>

namespace cspm {

/// Pi_ij of a pair approaching at vx = v_ij . x_ij < 0 (or its reconstructed value), with
/// r2 = |x_ij|^2, h = h_ij, the mean sound speed and density, and the coefficients a (alpha)
/// and b (beta): phi = h vx / q, q = r2 + eta2 h^2, Pi_ij = (-a cbar phi + b phi^2) / rhobar,
/// with one division (two dependent ones would make the loop wait on the divider).
inline double monaghan_pi(double vx, double r2, double h, double cbar, double rhobar, double a,
                          double b, double eta2) {
  const double q = r2 + eta2 * h * h, hv = h * vx;
  return hv * (b * hv - a * cbar * q) / (q * q * rhobar);
}

/// Adds Eq. 28's sums to out.dv and out.du of every owned particle i: -sum_j m_j Pi_ij grad W
/// and 1/2 sum_j m_j Pi_ij v_ij . grad W over the pairs with v_ij . x_ij < 0, Pi_ij of
/// approach(i, j, x_ij, v_ij . x_ij): the approach the viscosity sees (v_ij . x_ij itself, or a
/// reconstructed one), none where it is >= 0. Coefficients a = alpha, b = beta; Switched, with
/// a switch's per-particle field `alphas` (METHOD.md section 8.3), alpha_ij = (alpha_i +
/// alpha_j) / 2 (symmetric: Pi_ij = Pi_ji keeps momentum and energy conserved) and beta scaled
/// with it; `alphas` null: alpha everywhere (the switch before its field exists). A template, so
/// that the paper's path (no switch, the plain approach) keeps its loop as it was.
template <bool Switched, int Dim, class Approach>
void add_monaghan_viscosity(const Particles<Dim>& ps, const Neighbours<Dim>& nb, Rates<Dim>& out,
                            double alpha, double beta, double eta2, const double* alphas,
                            Approach&& approach) {
  const double beta_per_alpha = alpha > 0 ? beta / alpha : 0;
  for_each_particle(ps.n_owned, [&](Index i) {
    Vec<Dim> dv = Vec<Dim>::Zero();
    double du = 0;
    for (const auto pair : nb.row(i)) {
      const Index j = pair.j();
      const Vec<Dim> vij = ps.v.col(i) - ps.v.col(j);
      const Vec<Dim> dx = pair.dx();
      const double vx = vij.dot(dx);
      // Receding particles: no viscosity (Eq. 28). Requiring the particles themselves to
      // approach also keeps the heating 1/2 m_j Pi_ij v_ij . grad W of every pair >= 0.
      if (vx >= 0) continue;
      const double vxs = approach(i, j, dx, vx);
      if (vxs >= 0) continue;
      const double h = 0.5 * (ps.h[i] + ps.h[j]);
      const double cbar = 0.5 * (ps.c[i] + ps.c[j]), rhobar = 0.5 * (ps.rho[i] + ps.rho[j]);
      double a = alpha, b = beta;
      if constexpr (Switched) {
        a = alphas ? 0.5 * (alphas[i] + alphas[j]) : alpha;
        b = alpha > 0 ? a * beta_per_alpha : beta;
      }
      const double pi_ij = monaghan_pi(vxs, dx.squaredNorm(), h, cbar, rhobar, a, b, eta2);
      const Vec<Dim> g = dx * pair.dwdr_r();
      dv -= ps.m[j] * pi_ij * g;
      // The particles' own v_ij (not a reconstructed one): sum_i m_i (v_i . dv_i + du_i) = 0.
      du += 0.5 * ps.m[j] * pi_ij * vij.dot(g);
    }
    out.dv.col(i) += dv;
    out.du[i] += du;
  });
}

}  // namespace cspm
