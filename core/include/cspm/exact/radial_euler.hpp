// Reference solver for the 2D explosion (METHOD.md sec. 7.5): 1D radial Euler equations of an ideal
// gas, (r^a U)_t + (r^a F(U))_r = (0, a r^(a-1) p, 0), a = 0/1/2 planar/cylindrical/spherical.
#pragma once

#include <vector>

#include "cspm/exact/riemann.hpp"

namespace cspm::exact {

/// Primitive profile at time t, one entry per cell, at the cell centres r (ascending, the midpoints
/// of the cells [i dr, (i+1) dr], dr = r_max / cells).
struct RadialProfile {
  std::vector<double> r, rho, v, p;
  double t;
};

/// A radial Riemann problem: `inner` for r < r0, `outer` for r > r0, between a symmetry axis
/// (centre, or a reflective wall at r = 0 in planar geometry) and a reflective wall at r_max.
/// The defaults are the 2D explosion of METHOD.md sec. 7.5 (the tube's states, disk radius 0.6 m).
struct RadialProblem {
  double r_max = 1.5;  // outer boundary (reflective wall)
  double r0 = 0.6;     // radius of the initial discontinuity, 0 < r0 < r_max
  GasState inner{1, 0, 1}, outer{0.25, 0, 0.1795};
  double gamma = 1.4;
  int geometry = 1;  // a: 0 planar, 1 cylindrical, 2 spherical (r^a in the equations)
  int cells = 4000;  // uniform cells on [0, r_max]
  double cfl = 0.4;  // dt = cfl dr / max(|v| + c)
};

/// Second-order finite-volume solution of the radial Euler equations (the conserved variables
/// U = (rho, rho v, E), E = p/(gamma-1) + rho v^2/2):
///  - MUSCL-Hancock: van Leer-limited slopes of the primitive variables (rho, v, p), a half-step
///    predictor of the face values with the primitive equations including the geometric terms
///    -a rho v / r and -a gamma p v / r, falling back to first order in a cell whose predicted
///    face values lose positivity;
///  - HLLC fluxes (Toro sec. 10.4) with Davis's wave-speed estimates (Toro Eq. 10.48);
///  - the update on the exact cell volumes V_i = (r_{i+1/2}^(a+1) - r_{i-1/2}^(a+1))/(a+1) with
///    face areas A = r^a, the geometric momentum source written as p_i (A_{i+1/2} - A_{i-1/2})
///    and folded into the flux difference, A+ (F+ - p_i) - A- (F- - p_i), so that a uniform
///    state at rest stays at rest exactly (p_i: the cell-centre pressure at the half step);
///  - reflective walls at r = 0 and r = r_max (mirror ghost cells for the slopes; zero mass and
///    energy flux through the walls, so total mass and energy are conserved to round-off);
///  - the initial cell straddling r0 gets the volume-weighted average of the two conserved states;
///  - cells outside an active window (on either side one uniform state at rest, e.g. ahead of the
///    shock) are skipped: they provably do not change, so the result is bit-identical to updating
///    every cell, at a fraction of the cost while the waves cover a small part of the grid.
/// Returns one profile per requested time, in ascending order of time (times are sorted first;
/// the steps are shortened to hit each time exactly; t = 0 gives the initial state).
/// Throws std::invalid_argument for invalid input (r_max <= 0, r0 outside (0, r_max), cells < 4,
/// cfl outside (0, 1], gamma <= 1, geometry not 0/1/2, non-positive rho/p or non-finite states,
/// negative or non-finite times) and std::runtime_error if the solution breaks down (non-finite
/// or non-positive density/pressure, which is not expected for valid input).
std::vector<RadialProfile> solve_radial(const RadialProblem& pb, const std::vector<double>& times);

/// Position of the outermost (outgoing) shock in a profile (this solver's, or any samples sorted by
/// r, e.g. particles along a ray), valid while the gas ahead of it is still at the ambient pressure
/// p_ambient (i.e. before the shock reaches r_max). Definition:
///  1. foot: the outermost sample with p > p_ambient + max(1e-3 |p_ambient|, 0.05 (p_max -
///     p_ambient)), p_max the profile's largest p (5% of the largest excess: above round-off and
///     moderate noise ahead of the shock, below any shock of interest);
///  2. post-shock peak p_peak: the largest p within 8 mean sample spacings behind the foot (the
///     numerically smeared shock is 3-5 cells wide; a window rather than the global maximum, since
///     the pressure near the centre can be far higher than behind the shock);
///  3. the shock radius is the outermost position where p reaches p_ambient + (p_peak -
///     p_ambient)/2 (half the jump), by linear interpolation between neighbouring samples.
/// For a conservative scheme the smeared shock straddles the exact position, so the half-jump
/// crossing is within about a cell of it. Returns NaN if no sample exceeds the foot threshold.
/// Throws std::invalid_argument if the profile's arrays are empty or of different sizes.
double shock_radius(const RadialProfile& prof, double p_ambient);

/// Linear interpolation of (rho, v, p) between the cell centres at radius r, clamped to the range
/// of the centres (r below the first centre, e.g. r = 0, gives the first cell's state).
/// Throws std::invalid_argument for an empty or inconsistent profile or a NaN r.
GasState sample(const RadialProfile& prof, double r);

}  // namespace cspm::exact
