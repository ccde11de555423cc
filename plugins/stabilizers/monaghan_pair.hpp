// Monaghan's artificial viscosity of one approaching pair (METHOD.md Eq. 28-29), shared by
// artificial_viscosity and reconstructed_viscosity: Pi_ij from the pair's approach v_ij . x_ij.
#pragma once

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

}  // namespace cspm
