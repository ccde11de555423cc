// The HLLC approximate Riemann solver's star state (Toro 2009, ch. 10, Eq. 10.37 and 10.39, with
// the pressure-based wave speeds of sec. 10.5.2), for the pair interaction of riemann_solver.
#pragma once

#include <algorithm>
#include <cmath>

namespace cspm {

/// One side of a 1D Riemann problem: density, velocity along the axis L -> R, pressure, sound
/// speed and the ratio of specific heats (rho c^2 / p for an ideal gas).
struct RiemannSide {
  double rho, u, p, c, gamma;
};

/// The star region of a Riemann problem: pressure p* and contact speed u*.
struct RiemannStar {
  double p, u;
};

/// HLLC's star pressure and contact speed (Toro Eq. 10.37, 10.39). The wave speeds are Toro's
/// pressure-based estimates (Eq. 10.59-10.60), S_L = u_L - c_L q_L and S_R = u_R + c_R q_R with
/// q_K = 1 for a rarefaction (p_pvrs <= p_K) and sqrt(1 + (gamma + 1)/(2 gamma) (p_pvrs/p_K - 1))
/// for a shock, p_pvrs the linearised (PVRS) star pressure; with c_K^2 = gamma p_K / rho_K the
/// mass flux through wave K is rho_K c_K q_K = sqrt(rho_K^2 c_K^2 + (gamma + 1)/2 rho_K (p_pvrs -
/// p_K)), which needs no division by p_K (finite for a cold state). Exact for an isolated
/// contact and, with the exact wave speeds, for an isolated shock; p* is kept >= 0 (a near-vacuum
/// pair). The two expressions of p* (from the left and from the right wave) are equal in exact
/// arithmetic; their mean gives the same result, to round-off, with L and R exchanged and u
/// negated, and equal sides give p* = p and u* = u exactly (a uniform state stays steady bitwise).
inline RiemannStar hllc_star(const RiemannSide& l, const RiemannSide& r) {
  const double p_pvrs =
      std::max(0.0, 0.5 * (l.p + r.p) - 0.125 * (r.u - l.u) * (l.rho + r.rho) * (l.c + r.c));
  const auto flux = [p_pvrs](const RiemannSide& k) {
    const double z2 = k.rho * k.rho * k.c * k.c;
    return std::sqrt(p_pvrs <= k.p ? z2 : z2 + 0.5 * (k.gamma + 1) * k.rho * (p_pvrs - k.p));
  };
  // The mass fluxes through the two waves, rho_K (S_K - u_K): ml < 0 < mr.
  const double ml = -flux(l), mr = flux(r);
  // u* = (p_R - p_L + ml u_L - mr u_R) / (ml - mr), about the mean: exact for equal sides.
  const double u_star = 0.5 * (l.u + r.u) + (r.p - l.p + 0.5 * (ml + mr) * (l.u - r.u)) / (ml - mr);
  const double p_star = 0.5 * (l.p + r.p + ml * (u_star - l.u) + mr * (u_star - r.u));
  return {std::max(p_star, 0.0), u_star};
}

}  // namespace cspm
