// Exact reflection of a shock from a slip wall, fixed or moving: METHOD.md sec. 2, Eq. 6 (gas
// velocity behind a shock), Eq. 7 (fixed wall), moving wall via Toro ch. 4 shock relations.
#pragma once

#include "cspm/exact/riemann.hpp"

namespace cspm::exact {

/// Result of reflect_from_wall.
struct ReflectedShock {
  /// false when the wall recedes at V >= the gas velocity behind the incident shock.
  bool exists;
  /// If exists: the state behind the reflected shock (v equals the wall velocity).
  /// If !exists: the state of the gas next to the receding wall:
  ///  - V == v1: the unchanged state `behind` (p1, rho1, v1);
  ///  - v1 < V < v1 + 2 c1/(gamma-1): the tail state of the left-facing rarefaction that
  ///    accelerates the gas to the wall's velocity (p < p1, isentropic rho, v = V);
  ///  - V >= v1 + 2 c1/(gamma-1): the wall outruns the gas; a vacuum opens at the wall: p = rho = 0
  ///    and v = v1 + 2 c1/(gamma-1), the escape speed of the gas front (which lags the wall).
  double p, rho, v;
  /// Lab-frame speed of the reflected shock (negative: moving back into the gas, for a wall on the
  /// right and a stationary or slow wall); NaN if !exists.
  double speed;
};

/// An incident shock has passed: gas at state `behind` (p1, rho1, v1, normally v1 > 0, moving
/// towards a wall on the RIGHT) meets a slip wall that moves with constant velocity V (V = 0 fixed,
/// V > 0 receding, V < 0 advancing is allowed too). Returns the reflected state.
///
/// The reflected shock faces left; the gas crossing it is slowed from v1 to V, so its pressure p2
/// solves Toro's shock branch of the pressure function, v1 - V = f(p2; p1, rho1) =
/// (p2 - p1) sqrt(A1/(p2 + B1)), A1 = 2/((gamma+1) rho1), B1 = (gamma-1)/(gamma+1) p1. Squaring
/// gives a quadratic in q = p2 - p1 whose positive root is taken in closed form (exact, no
/// iteration): q = [W^2 + W sqrt(W^2 + 4 A1 (p1 + B1))]/(2 A1), W = v1 - V > 0. rho2 follows from
/// the Rankine-Hugoniot density ratio (Toro sec. 4.4) and the speed from the mass flux through the
/// shock, Q = rho1 (v1 - S) = rho2 (V - S) = sqrt((p2 + B1)/A1), i.e. S = v1 - Q/rho1.
/// For V >= v1 see ReflectedShock. Throws std::invalid_argument for non-positive or non-finite
/// rho1/p1, non-finite v1 or V, or gamma <= 1.
ReflectedShock reflect_from_wall(const GasState& behind, double wall_velocity, double gamma);

/// Fixed wall closed form, METHOD.md Eq. 7: p2/p1 as function of p1/p0 (p0 ahead of the incident
/// shock, gas ahead at rest):
///   p2/p1 = [((3g-1)/(g+1)) (p1/p0) - (g-1)/(g+1)] / [1 + ((g-1)/(g+1)) (p1/p0)].
/// Throws std::invalid_argument unless p1/p0 >= 1 (a shock) and gamma > 1.
double fixed_wall_pressure_ratio(double p1_over_p0, double gamma);

/// METHOD.md Eq. 6: gas velocity behind a shock of strength x = (p1 - p0)/p0 running into gas at
/// rest with sound speed c0:  u_s = (c0/gamma) x [1 + ((gamma+1)/(2 gamma)) x]^(-1/2).
/// Throws std::invalid_argument unless x >= 0, c0 > 0 and gamma > 1.
double gas_velocity_behind_shock(double x, double c0, double gamma);

}  // namespace cspm::exact
