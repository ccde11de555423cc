// Wall pressure probe: a scan of the owned particles per probed wall and step; the peak over
// time, when and where it happened go to summary.json, the time series to wall_pressure.csv.
#include "wall_probe.hpp"

#include <algorithm>
#include <cmath>
#include <cspm/parallel.hpp>
#include <cspm/wall_contact.hpp>

#include "number_text.hpp"

namespace cspm {

template <int Dim>
WallPressureProbe<Dim>::WallPressureProbe(const std::vector<Wall<Dim>>& walls) {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].probe) walls_.push_back(w);
  peak_.assign(walls_.size(), 0.0);
  peak_t_.assign(walls_.size(), NAN);
  peak_x_.assign(walls_.size(), Vec<Dim>::Zero());
}

template <int Dim>
void WallPressureProbe<Dim>::observe(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls,
                                     double t) {
  if (walls_.empty()) return;
  // The largest p next to the wall (0 if none is larger) and the first particle that has it.
  struct Largest {
    double p;
    Index i;
  };
  const auto larger = [](Largest a, Largest b) {
    return a.p > b.p || (a.p == b.p && a.i < b.i) ? a : b;
  };
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const Wall<Dim>& w = walls[walls_[k]];
    // The exact test only where screen_near lets a particle through.
    const auto scan = [&](Index b, Index e) {
      Largest best{0.0, -1};
      for (Index i0 = b; i0 < e; i0 += kScreenBlock) {
        const Index len = std::min(kScreenBlock, e - i0);
        double dn[kScreenBlock];
        char near[kScreenBlock] = {};
        const double dn_max = local_spacings(ps, i0, len, dn);
        screen_near(ps, w, t, 2.0, i0, len, dn, dn_max, char(1), near);
        for (Index q = 0; q < len; ++q) {
          if (!near[q]) continue;
          const Index i = i0 + q;
          const Vec<Dim> y = ps.x.col(i);
          const double d = w.distance(y, t);
          if ((w.two_sided ? std::abs(d) : d) >= 2 * dn[q] || !w.covers(y, t, dn[q])) continue;
          if (ps.p[i] > best.p) best = {ps.p[i], i};
        }
      }
      return best;
    };
    const Largest best = parallel_reduce(ps.n_owned, Largest{0.0, -1}, scan, larger);
    p_.push_back(best.p);
    if (best.i >= 0 && best.p > peak_[k]) {
      peak_[k] = best.p;
      peak_t_[k] = t;
      peak_x_[k] = ps.x.col(best.i);
    }
  }
  times_.push_back(t);
}

template <int Dim>
std::string WallPressureProbe<Dim>::csv() const {
  std::string out = "t";
  for (std::size_t k = 0; k < walls_.size(); ++k) out += ",p_max_wall" + std::to_string(walls_[k]);
  out += "\n";
  for (std::size_t s = 0; s < times_.size(); ++s) {
    append_number(out, times_[s]);
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      out += ',';
      append_number(out, p_[s * walls_.size() + k]);
    }
    out += "\n";
  }
  return out;
}

template <int Dim>
void WallPressureProbe<Dim>::write(JsonWriter& j, const std::vector<Wall<Dim>>& walls) const {
  j.begin_array("wall_pressure_probe");
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    j.begin_object();
    j.value("wall", walls[walls_[k]].name);
    j.value("method", "largest p of the particles within 2 local spacings of the wall's face");
    j.value("peak_pressure", peak_[k]);
    j.value("peak_time", peak_t_[k]);
    j.value("peak_position", std::vector<double>(peak_x_[k].data(), peak_x_[k].data() + Dim));
    j.value("series", "wall_pressure.csv");
    j.end_object();
  }
  j.end_array();
}

template class WallPressureProbe<1>;
template class WallPressureProbe<2>;
template class WallPressureProbe<3>;

}  // namespace cspm
