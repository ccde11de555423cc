// Stability monitor: checks every owned particle after each step, in index order, so the report
// (particle, position, reason) does not depend on the thread count.
#include "monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cspm/execution.hpp>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace cspm {
namespace {

/// Whether a particle whose straight path from y0 (speed s0, time t0) to y1 (speed s1, t1) cuts
/// a finite wall could have gone round its rim instead: one end of the path lies past the rim
/// (its projection off the wall), the cut lies within the particle's smoothing length h of the
/// rim (deeper, the chord is not that of a path bent round the end: the scheme resolves no
/// bend sharper than its kernel), and the way through the rim point nearest the cut is no longer
/// than the larger speed carries it in the step. A step of an explicit integrator is one chord
/// of a curved path: a particle sliding along a plate's face past its end and turning round it
/// within one large step has a chord that cuts the plate near the end although no stage of the
/// step went through it (docs/validation/accuracy_tube.md, "Stability at CFL 1 and beyond in
/// 2D"). A path through the plate's middle, or one that ends on the plate's other side within
/// its extent, still is a crossing.
template <int Dim>
bool went_round_the_rim(const Wall<Dim>& w, const Vec<Dim>& y0, double s0, double t0,
                        const Vec<Dim>& y1, double s1, double t1, double h) {
  if (std::isinf(w.half_extent) || (w.covers(y0, t0) && w.covers(y1, t1))) return false;
  const double d0 = w.distance(y0, t0), d1 = w.distance(y1, t1);
  const double f = d0 / (d0 - d1);  // the cut, as Wall::crossed finds it
  const double t = t0 + f * (t1 - t0);
  const Vec<Dim> centre = w.point + w.shift(t), cut = y0 + f * (y1 - y0);
  Vec<Dim> lateral = cut - centre;
  lateral -= w.normal.dot(lateral) * w.normal;
  if (!(lateral.norm() > 0)) return false;  // through the centre: no rim point is nearest
  if (w.half_extent - lateral.norm() > h) return false;
  const Vec<Dim> rim = centre + w.half_extent / lateral.norm() * lateral;
  return (rim - y0).norm() + (y1 - rim).norm() <= std::max(s0, s1) * (t1 - t0);
}

}  // namespace

template <int Dim>
StabilityMonitor<Dim>::StabilityMonitor(const Particles<Dim>& ps, double speed_factor) {
  double s = 0;
  for (Index i = 0; i < ps.n_owned; ++i) s = std::max(s, ps.c[i] + ps.v.col(i).norm());
  speed_limit_ = speed_factor * s;
}

template <int Dim>
std::optional<Instability<Dim>> StabilityMonitor<Dim>::check(const Particles<Dim>& ps,
                                                             const Particles<Dim>& before,
                                                             const std::vector<Wall<Dim>>& walls,
                                                             double t0, double t1) const {
  const Index n = ps.n_owned;
  // The first particle in [b, e) that fails, a block at a time: the state's tests without a
  // branch (they vectorise), the walls' only when there are walls, then the first failure.
  const double *xs = ps.x.data(), *vs = ps.v.data(), *rho = ps.rho.data(), *u = ps.u.data();
  const double* p = ps.p.data();
  const double limit = speed_limit_;
  const auto through = [&](const Wall<Dim>& w, Index i) {
    return w.crossed(before.x.col(i), t0, ps.x.col(i), t1) &&
           !(w.two_sided &&
             went_round_the_rim<Dim>(w, before.x.col(i), before.v.col(i).norm(), t0, ps.x.col(i),
                                     ps.v.col(i).norm(), t1, before.h[i]));
  };
  const auto first_bad = [&](Index b, Index e) {
    constexpr Index kBlock = 256;
    bool ok[kBlock], maybe[kBlock];
    double d0[kBlock], d1[kBlock];
    for (Index i0 = b; i0 < e; i0 += kBlock) {
      const Index len = std::min(kBlock, e - i0);
      for (Index k = 0; k < len; ++k) {
        const Index i = i0 + k;
        bool good = std::isfinite(rho[i]) & std::isfinite(u[i]) & (rho[i] > 0) & (p[i] > 0);
        double v2 = 0;
        for (int d = 0; d < Dim; ++d) {
          good &= std::isfinite(xs[Dim * i + d]) & std::isfinite(vs[Dim * i + d]);
          v2 += vs[Dim * i + d] * vs[Dim * i + d];
        }
        ok[k] = good & (std::sqrt(v2) <= limit);
      }
      // Wall by wall, the exact test only where the signed distances before and after (to the
      // wall then and now) allow a crossing (every particle through the exact test would cost
      // more than the screen).
      for (const auto& w : walls) {
        const Vec<Dim> s0 = w.shift(t0), s1 = w.shift(t1);
        const double tol = std::max(w.screen_tolerance(s0, 0), w.screen_tolerance(s1, 0));
        w.distances_at(xs + Dim * i0, len, s1, d1);
        if (w.two_sided) w.distances_at(before.x.data() + Dim * i0, len, s0, d0);
        for (Index k = 0; k < len; ++k)
          maybe[k] = w.two_sided
                         ? !((d0[k] > tol) & (d1[k] > tol)) & !((d0[k] < -tol) & (d1[k] < -tol))
                         : d1[k] < tol;
        std::fill(maybe + len, maybe + (len + 7) / 8 * 8, false);
        for (Index k0 = 0; k0 < len; k0 += 8) {  // 8 at a time: most are nowhere near
          std::uint64_t any;
          std::memcpy(&any, maybe + k0, sizeof any);
          for (Index k = k0; any != 0 && k < std::min(len, k0 + 8); ++k)
            if (maybe[k] && ok[k]) ok[k] = !through(w, i0 + k);
        }
      }
      for (Index k = 0; k < len; ++k)
        if (!ok[k]) return i0 + k;
    }
    return n;
  };
  const Index bad = reduce(n, n, first_bad, [](Index a, Index b) { return std::min(a, b); });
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
      if (through(w, bad)) {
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
