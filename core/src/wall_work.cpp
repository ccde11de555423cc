// Work of the gas on moving walls (see wall_work.hpp): a scan of the owned particles per moving
// wall and step.
#include "wall_work.hpp"

#include <cmath>
#include <cspm/wall_contact.hpp>

namespace cspm {

template <int Dim>
void WallWork<Dim>::observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t,
                            double dt) {
  for (const Wall<Dim>& w : walls) {
    const double vn = w.velocity_at(t).dot(w.normal);
    if (vn == 0) continue;
    moved_ = true;
    double power = 0;
    for (Index i = 0; i < ps.n_owned; ++i) {
      const Vec<Dim> y = ps.x.col(i);
      const double dn = local_spacing(ps, i);
      double d = w.distance(y, t), rate = -vn;  // v_B . (-n), n into the particle's side
      if (w.two_sided && d < 0) {
        d = -d;
        rate = vn;
      }
      if (d < 0 || d >= dn || !w.covers(y, t)) continue;
      power += ps.p[i] * std::pow(dn, Dim - 1) * rate;
    }
    work_ += power * dt;
  }
}

template class WallWork<1>;
template class WallWork<2>;
template class WallWork<3>;

}  // namespace cspm
