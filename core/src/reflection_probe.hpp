// Probe of a shock reflecting from a wall (1D Riemann scenes with a wall in the incident shock's
// path): measured incident plateau p1 and reflected plateau p2 beside the exact values.
#pragma once

#include <cspm/particles.hpp>
#include <cspm/scene.hpp>
#include <optional>
#include <vector>

#include "json_writer.hpp"

namespace cspm {

/// How it measures: p1 is the mean pressure of the particles in the middle half of the exact
/// incident plateau [contact, shock] at t = 0.9 t_arrival; p2 is the mean pressure of the
/// particles in the middle half of the exact reflected plateau [reflected shock, wall], averaged
/// over the steps in the second half of [t_arrival, t_end]. When the wall recedes too fast for a
/// reflected shock, it records instead the largest pressure next to the wall (within 5 local
/// spacings) once the wall moves.
class ReflectionProbe {
 public:
  /// Empty optional when the scene has no Riemann problem or no wall in the shock's path.
  static std::optional<ReflectionProbe> create(const SceneSetup<1>& setup, double gamma,
                                               double t_end);
  template <int Dim>
  static std::optional<ReflectionProbe> create(const SceneSetup<Dim>&, double, double) {
    return std::nullopt;
  }

  /// Called after every completed step.
  void observe(const Particles<1>& ps, const std::vector<Wall<1>>& walls, double t);
  template <int Dim>
  void observe(const Particles<Dim>&, const std::vector<Wall<Dim>>&, double) {}
  void write(JsonWriter& j, double t_final) const;

 private:
  double mean_pressure(const Particles<1>& ps, double a, double b, long* count) const;

  int wall_ = -1;
  double x0_ = 0, x_wall_ = 0, gamma_ = 1.4;
  double p0_ = 0, p_star_ = 0, rho_star_ = 0, u_star_ = 0, shock_speed_ = 0, t_arrival_ = 0;
  double p1_ = NAN, p2_ = NAN, t1_ = NAN, t2_ = NAN, p_wall_max_ = NAN;
  long n1_ = 0, n2_ = 0, samples2_ = 0;
  double p2_sum_ = 0, t_end_ = 0;
  // Exact reflected state for the wall's velocity (computed when the wall's motion is known).
  bool reflected_ = false;
  double p2_exact_ = NAN, reflected_speed_ = NAN, wall_velocity_ = 0, wall_start_ = NAN;
};

}  // namespace cspm
