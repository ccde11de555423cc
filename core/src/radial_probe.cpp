// Radial probe: the reference is computed once at the output times (4000 cells, second order);
// particle profiles along rays are compared with it at each of those times.
#include "radial_probe.hpp"

#include <algorithm>
#include <cmath>

namespace cspm {

template <int Dim>
std::optional<RadialProbe> RadialProbe::create(const SceneSetup<Dim>& setup, double gamma,
                                               const std::vector<double>& times) {
  if (!setup.radial || Dim < 2) return std::nullopt;
  RadialProbe p;
  p.setup_ = *setup.radial;
  exact::RadialProblem pb;
  pb.r_max = p.setup_.r_max;
  pb.r0 = p.setup_.r0;
  pb.inner = p.setup_.inner;
  pb.outer = p.setup_.outer;
  pb.gamma = gamma;
  pb.geometry = Dim - 1;
  pb.cells = 4000;
  p.reference_ = exact::solve_radial(pb, times);
  return p;
}

template <int Dim>
void RadialProbe::record(const Particles<Dim>& ps, double t) {
  if constexpr (Dim < 2) return;
  const auto ref = std::min_element(reference_.begin(), reference_.end(), [&](auto& a, auto& b) {
    return std::abs(a.t - t) < std::abs(b.t - t);
  });
  if (ref == reference_.end() || std::abs(ref->t - t) > 1e-9) return;
  Sample s{t, exact::shock_radius(*ref, setup_.outer.p), setup_.outer.p, {}};
  const double half = 0.5 * setup_.spacing;
  std::vector<Vec<Dim>> rays(3, Vec<Dim>::Zero());
  rays[0][0] = 1;
  rays[1][1] = 1;
  rays[2][0] = rays[2][1] = std::sqrt(0.5);
  for (std::size_t k = 0; k < rays.size(); ++k) {
    std::vector<std::pair<double, Index>> on;
    for (Index i = 0; i < ps.n_owned; ++i) {
      const Vec<Dim> y = ps.x.col(i);
      const double along = y.dot(rays[k]);
      // A strip one spacing wide on the ray's counter-clockwise side (in 2D; 3D: around it), so
      // a lattice row at half a spacing from an axis is taken once, not with its mirror image.
      const double side = Dim == 2 ? rays[k][0] * y[1] - rays[k][1] * y[0] : 0.0;
      const bool in_strip =
          Dim == 2 ? side >= 0 && side < 2 * half : (y - along * rays[k]).norm() < 2 * half;
      if (along > 0 && in_strip) on.push_back({along, i});
    }
    std::sort(on.begin(), on.end());
    exact::RadialProfile prof;
    for (const auto& [r, i] : on) {
      prof.r.push_back(r);
      prof.rho.push_back(ps.rho[i]);
      prof.v.push_back(ps.v.col(i).dot(rays[k]));
      prof.p.push_back(ps.p[i]);
    }
    s.r_rays.push_back(prof.r.empty() ? NAN : exact::shock_radius(prof, setup_.outer.p));
    if (k != 0) continue;
    double ep = 0, er = 0;
    for (const auto& [r, i] : on) {
      if (std::abs(r - s.r_ref) < 3 * ps.h[i]) continue;
      const exact::GasState g = exact::sample(*ref, r);
      ep += std::abs(ps.p[i] - g.p) / g.p;
      er += std::abs(ps.rho[i] - g.rho) / g.rho;
      ++s.particles_x;
    }
    if (s.particles_x) {
      s.p_rel_error = ep / double(s.particles_x);
      s.rho_rel_error = er / double(s.particles_x);
    }
  }
  samples_.push_back(s);
}

void RadialProbe::write(JsonWriter& j) const {
  j.begin_object("radial_probe");
  j.value("method",
          "reference: 1D radial MUSCL-Hancock/HLLC, 4000 cells; shock radius: half-jump crossing "
          "below the post-shock peak, along rays (a strip one spacing wide beside each); errors: "
          "mean |f - f_ref|/f_ref along the x axis outside 3 h of the shock");
  j.value("spacing", setup_.spacing);
  j.begin_array("times");
  for (const auto& s : samples_) {
    j.begin_object();
    j.value("t", s.t);
    j.value("shock_radius_reference", s.r_ref);
    j.value("shock_radius_x", s.r_rays[0]);
    j.value("shock_radius_y", s.r_rays[1]);
    j.value("shock_radius_diagonal", s.r_rays[2]);
    double worst = 0;
    for (double r : s.r_rays) worst = std::max(worst, std::abs(r - s.r_ref));
    j.value("worst_radius_error_in_spacings", worst / setup_.spacing);
    j.value("pressure_mean_relative_error_x", s.p_rel_error);
    j.value("density_mean_relative_error_x", s.rho_rel_error);
    j.value("particles_compared_x", s.particles_x);
    j.end_object();
  }
  j.end_array();
  j.end_object();
}

template std::optional<RadialProbe> RadialProbe::create<1>(const SceneSetup<1>&, double,
                                                           const std::vector<double>&);
template std::optional<RadialProbe> RadialProbe::create<2>(const SceneSetup<2>&, double,
                                                           const std::vector<double>&);
template std::optional<RadialProbe> RadialProbe::create<3>(const SceneSetup<3>&, double,
                                                           const std::vector<double>&);
template void RadialProbe::record<1>(const Particles<1>&, double);
template void RadialProbe::record<2>(const Particles<2>&, double);
template void RadialProbe::record<3>(const Particles<3>&, double);

}  // namespace cspm
