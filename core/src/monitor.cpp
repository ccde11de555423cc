// Stability monitor: checks every owned particle after each step, in index order, so the report
// (particle, position, reason) does not depend on the thread count.
#include "monitor.hpp"

#include <cmath>
#include <cspm/parallel.hpp>
#include <sstream>

namespace cspm {

template <int Dim>
StabilityMonitor<Dim>::StabilityMonitor(const Particles<Dim>& ps, double speed_factor) {
  double s = 0;
  for (Index i = 0; i < ps.n_owned; ++i) s = std::max(s, ps.c[i] + ps.v.col(i).norm());
  speed_limit_ = speed_factor * s;
}

template <int Dim>
std::optional<Instability<Dim>> StabilityMonitor<Dim>::check(const Particles<Dim>& ps,
                                                             const Points<Dim>& before,
                                                             const std::vector<Wall<Dim>>& walls,
                                                             double t0, double t1) const {
  const Index n = ps.n_owned;
  const auto first_bad = [&](Index b, Index e) {  // the first particle in [b, e) that fails
    for (Index i = b; i < e; ++i) {
      const bool ok = ps.x.col(i).allFinite() && ps.v.col(i).allFinite() &&
                      std::isfinite(ps.rho[i]) && std::isfinite(ps.u[i]) && ps.rho[i] > 0 &&
                      ps.p[i] > 0 && ps.v.col(i).norm() <= speed_limit_;
      bool inside = true;
      for (const auto& w : walls)
        if (w.crossed(before.col(i), t0, ps.x.col(i), t1)) inside = false;
      if (!ok || !inside) return i;
    }
    return n;
  };
  const Index bad =
      parallel_reduce(n, n, first_bad, [](Index a, Index b) { return std::min(a, b); });
  if (bad == n) return std::nullopt;
  Instability<Dim> r;
  r.particle = bad;
  r.position = ps.x.col(bad);
  std::ostringstream why;
  why.precision(6);
  if (!ps.x.col(bad).allFinite() || !ps.v.col(bad).allFinite() || !std::isfinite(ps.rho[bad]) ||
      !std::isfinite(ps.u[bad]))
    why << "non-finite state (NaN or Inf)";
  else if (!(ps.rho[bad] > 0))
    why << "non-positive density rho = " << ps.rho[bad];
  else if (!(ps.p[bad] > 0))
    why << "non-positive pressure p = " << ps.p[bad] << " (u = " << ps.u[bad] << ")";
  else if (ps.v.col(bad).norm() > speed_limit_)
    why << "speed |v| = " << ps.v.col(bad).norm() << " above the limit " << speed_limit_
        << " (max_speed_factor x largest initial signal speed)";
  else
    for (const auto& w : walls)
      if (w.crossed(before.col(bad), t0, ps.x.col(bad), t1)) {
        why << "particle went through wall '" << w.name << "'";
        break;
      }
  r.reason = why.str();
  return r;
}

template class StabilityMonitor<1>;
template class StabilityMonitor<2>;
template class StabilityMonitor<3>;

}  // namespace cspm
