// Reflected-shock probe: exact incident state from the Riemann solver, exact reflected state
// from reflect_from_wall (METHOD.md section 2), measured plateaus as medians over particles.
#include "reflection_probe.hpp"

#include <algorithm>
#include <cmath>
#include <cspm/exact/reflected_shock.hpp>
#include <cspm/exact/riemann.hpp>

namespace cspm {

std::optional<ReflectionProbe> ReflectionProbe::create(const SceneSetup<1>& setup, double gamma,
                                                       double t_end) {
  if (!setup.riemann) return std::nullopt;
  const RiemannSetup& rs = *setup.riemann;
  const exact::RiemannSolver solver(rs.left, rs.right, gamma);
  ReflectionProbe p;
  p.gamma_ = gamma;
  p.t_end_ = t_end;
  p.x0_ = rs.x0;
  // The incident shock runs right (into the right state) or left; find the wall it meets.
  const bool right = !std::isnan(solver.right_shock_speed());
  const double speed = right ? solver.right_shock_speed() : solver.left_shock_speed();
  if (std::isnan(speed)) return std::nullopt;
  for (std::size_t w = 0; w < setup.walls.size(); ++w) {
    const auto& wall = setup.walls[w];
    if ((right && wall.normal[0] < 0 && wall.point[0] > rs.x0) ||
        (!right && wall.normal[0] > 0 && wall.point[0] < rs.x0))
      p.wall_ = int(w);
  }
  if (p.wall_ < 0) return std::nullopt;
  p.x_wall_ = setup.walls[std::size_t(p.wall_)].point[0];
  p.shock_speed_ = speed;
  p.t_arrival_ = (p.x_wall_ - rs.x0) / speed;
  p.p0_ = right ? rs.right.p : rs.left.p;
  p.p_star_ = solver.star().p;
  p.u_star_ = solver.star().v;
  p.rho_star_ = right ? solver.star().rho_right : solver.star().rho_left;
  return p;
}

double ReflectionProbe::mean_pressure(const Particles<1>& ps, double a, double b,
                                      long* count) const {
  double sum = 0;
  *count = 0;
  for (Index i = 0; i < ps.n_owned; ++i)
    if (ps.x(0, i) >= std::min(a, b) && ps.x(0, i) <= std::max(a, b)) {
      sum += ps.p[i];
      ++*count;
    }
  return *count ? sum / double(*count) : NAN;
}

void ReflectionProbe::observe(const Particles<1>& ps, const std::vector<Wall<1>>& walls, double t) {
  const Wall<1>& wall = walls[std::size_t(wall_)];
  if (std::isnan(p1_) && t >= 0.9 * t_arrival_) {
    const double contact = x0_ + u_star_ * t, shock = x0_ + shock_speed_ * t;
    const double q = 0.25 * (shock - contact);
    p1_ = mean_pressure(ps, contact + q, shock - q, &n1_);
    t1_ = t;
  }
  if (t < t_arrival_) return;
  if (std::isnan(wall_start_) || wall_start_ != std::min(wall.start_time, t_arrival_)) {
    // The wall's motion is now known: the exact reflection for the velocity it has.
    wall_velocity_ = std::isinf(wall.start_time) ? 0.0 : -wall.normal[0] * wall.velocity[0];
    wall_start_ = std::min(wall.start_time, t_arrival_);
    const exact::ReflectedShock r =
        exact::reflect_from_wall({rho_star_, std::abs(u_star_), p_star_}, wall_velocity_, gamma_);
    reflected_ = r.exists;
    p2_exact_ = r.p;
    reflected_speed_ = r.speed;
  }
  if (!reflected_) {  // largest pressure next to the receding wall, once it moves
    if (!(t > wall.start_time)) return;
    const double xw = wall.point[0] + wall.shift(t)[0];
    for (Index i = 0; i < ps.n_owned; ++i)
      if (std::abs(ps.x(0, i) - xw) < 5 * ps.volume(i) && !(ps.p[i] <= p_wall_max_))
        p_wall_max_ = ps.p[i];
    return;
  }
  // Reflected plateau between the exact reflected shock and the wall, averaged in time over
  // the second half of [t_arrival, t_end] (the wall rings: a single instant is noisy).
  if (t < 0.5 * (t_arrival_ + t_end_)) return;
  const double xw = wall.point[0] + wall.shift(t)[0];
  const double xs = x_wall_ + wall.normal[0] * std::abs(reflected_speed_) * (t - t_arrival_);
  const double q = 0.25 * (xw - xs);
  long n = 0;
  const double p = mean_pressure(ps, xs + q, xw - q, &n);
  if (n == 0) return;
  p2_sum_ += p;
  n2_ += n;
  ++samples2_;
  p2_ = p2_sum_ / double(samples2_);
  if (std::isnan(t2_)) t2_ = t;
}

void ReflectionProbe::write(JsonWriter& j, double t_final) const {
  j.begin_object("reflection_probe");
  j.value("method",
          "p1: mean p of the particles in the middle half of the exact incident plateau at 0.9 "
          "t_arrival; p2: the same over the exact reflected plateau [reflected shock, wall], "
          "averaged over the steps of the second half of [t_arrival, t_end]");
  j.value("wall", long(wall_));
  j.value("t_arrival_exact", t_arrival_);
  j.value("p0", p0_);
  j.value("p1_exact", p_star_);
  j.value("p1_measured", p1_);
  j.value("p1_time", t1_);
  j.value("p1_particles", n1_);
  j.value("wall_velocity", wall_velocity_);
  j.value("reflected_shock_exists", reflected_);
  if (reflected_) {
    j.value("p2_exact", p2_exact_);
    j.value("p2_over_p1_exact", p2_exact_ / p_star_);
    j.value("reflected_shock_speed_exact", reflected_speed_);
    j.value("p2_measured", p2_);
    j.value("p2_from_time", t2_);
    j.value("p2_samples", samples2_);
    j.value("p2_particles_per_sample", samples2_ ? double(n2_) / double(samples2_) : 0.0);
    j.value("p2_over_p1_measured", p2_ / p1_);
  } else {
    j.value("p_wall_max", p_wall_max_);
    j.value("p_wall_max_over_p1", p_wall_max_ / p1_);
  }
  j.value("valid", t_final >= t_arrival_ && !std::isnan(p1_));
  j.end_object();
}

}  // namespace cspm
