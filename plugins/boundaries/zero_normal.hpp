// Zero normal relative velocity at a wall (METHOD.md section 3b, Eq. B1): v <- v - ((v - v_B) . n)
// n for boundary particles, optionally u <- u + ((v - v_B) . n)^2 / 2; a particle found behind the
// wall is put back onto its face.
#pragma once

#include <cspm/wall_contact.hpp>
#include <map>
#include <string>
#include <vector>

namespace cspm {

struct ZeroNormalStats {
  double corrected = 0, put_back = 0;
  ZeroNormalStats& operator+=(const ZeroNormalStats& o) {
    corrected += o.corrected;
    put_back += o.put_back;
    return *this;
  }
  std::map<std::string, double> as_map(const std::string& prefix) const {
    return {{prefix + "_normal_velocity_corrections", corrected},
            {prefix + "_particles_put_back_on_wall", put_back}};
  }
};

/// The condition for one contact c. With heat, the kinetic energy the stop takes away in the
/// wall's frame becomes the particle's internal energy (Eq. B1): an inelastic stop that keeps
/// the gas's energy, as a shock would, instead of losing it.
template <int Dim>
void impose_zero_normal_velocity(Particles<Dim>& ps, const WallContact<Dim>& c,
                                 ZeroNormalStats& stats, bool heat) {
  auto v = ps.v.col(c.particle);
  const double vn = (v - c.wall_velocity).dot(c.normal);
  v -= vn * c.normal;
  if (heat) ps.u[c.particle] += 0.5 * vn * vn;
  ps.flags[c.particle] |= kFlagBoundary;
  stats.corrected += 1;
  if (c.distance < 0) {  // crossed within the step: back onto the wall's face
    ps.x.col(c.particle) -= c.distance * c.normal;
    stats.put_back += 1;
  }
}

template <int Dim>
void impose_zero_normal_velocity(Particles<Dim>& ps, const std::vector<WallContact<Dim>>& contacts,
                                 ZeroNormalStats& stats, bool heat) {
  for (const auto& c : contacts) impose_zero_normal_velocity(ps, c, stats, heat);
}

}  // namespace cspm
