// Exact Riemann comparison: samples the exact solution at each particle in the window and
// averages |f_i - f_exact(x_i)| over those particles (a particle-mean L1 error).
#include "verify.hpp"

#include <cmath>
#include <cspm/exact/riemann.hpp>

namespace cspm {

template <int Dim>
ExactComparison compare_with_riemann(const Particles<Dim>& ps, const RiemannSetup& rs, double gamma,
                                     double t, const std::vector<double>& window) {
  ExactComparison out;
  if (Dim != 1) {
    out.note = "exact Riemann comparison is for 1D scenes";
    return out;
  }
  if (!(t > 0)) {
    out.note = "t = 0";
    return out;
  }
  const exact::RiemannSolver solver(rs.left, rs.right, gamma);
  const double cl = std::sqrt(gamma * rs.left.p / rs.left.rho);
  const double cr = std::sqrt(gamma * rs.right.p / rs.right.rho);
  if (window.empty()) {
    out.x_min = rs.x_min + (rs.left.v + cl) * t;
    out.x_max = rs.x_max + (rs.right.v - cr) * t;
    out.note = "window: the region the ends have not reached";
    if (rs.x0 + solver.leftmost_speed() * t < out.x_min ||
        rs.x0 + solver.rightmost_speed() * t > out.x_max) {
      out.note = "the waves of the Riemann problem have reached the ends; give [verify] window";
      return out;
    }
  } else {
    out.x_min = window[0];
    out.x_max = window[1];
    out.note = "window from [verify] window";
  }
  double e_rho = 0, e_v = 0, e_p = 0, e_u = 0;
  for (Index i = 0; i < ps.n_owned; ++i) {
    const double x = ps.x(0, i);
    if (x < out.x_min || x > out.x_max) continue;
    const exact::GasState s = solver.sample((x - rs.x0) / t);
    e_rho += std::abs(ps.rho[i] - s.rho);
    e_v += std::abs(ps.v(0, i) - s.v);
    e_p += std::abs(ps.p[i] - s.p);
    e_u += std::abs(ps.u[i] - solver.internal_energy(s));
    ++out.particles;
  }
  if (out.particles == 0) {
    out.note = "no particle inside the window";
    return out;
  }
  const double n = double(out.particles);
  out.errors = {{"rho", e_rho / n}, {"v", e_v / n}, {"p", e_p / n}, {"u", e_u / n}};
  out.valid = true;
  return out;
}

template ExactComparison compare_with_riemann<1>(const Particles<1>&, const RiemannSetup&, double,
                                                 double, const std::vector<double>&);
template ExactComparison compare_with_riemann<2>(const Particles<2>&, const RiemannSetup&, double,
                                                 double, const std::vector<double>&);
template ExactComparison compare_with_riemann<3>(const Particles<3>&, const RiemannSetup&, double,
                                                 double, const std::vector<double>&);

}  // namespace cspm
