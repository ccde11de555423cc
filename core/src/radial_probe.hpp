// Probe of the free explosion against the 1D radial finite-volume reference (issue 4): shock
// radius along the x and y axes and the diagonal, and pressure errors along the x axis.
#pragma once

#include <cspm/exact/radial_euler.hpp>
#include <cspm/particles.hpp>
#include <cspm/scene.hpp>
#include <optional>
#include <vector>

#include "json_writer.hpp"

namespace cspm {

/// How it measures, at each output time: the particles in a strip one spacing wide beside a ray
/// (x axis, y axis, diagonal; its counter-clockwise side) sorted by radius form a profile; its
/// shock radius uses the reference's definition (exact::shock_radius: half-jump crossing below the
/// post-shock peak). The pressure error is the mean of |p - p_ref(r)| / p_ref(r) over the x-axis
/// particles more than three smoothing lengths from the reference shock (outside its smeared
/// width).
class RadialProbe {
 public:
  /// Empty when the scene is not radially symmetric. Solves the reference at `times`.
  template <int Dim>
  static std::optional<RadialProbe> create(const SceneSetup<Dim>& setup, double gamma,
                                           const std::vector<double>& times);
  template <int Dim>
  void record(const Particles<Dim>& ps, double t);
  void write(JsonWriter& j) const;

 private:
  struct Sample {
    double t, r_ref, p_ambient;
    std::vector<double> r_rays;  // x, y, diagonal
    double p_rel_error = NAN, rho_rel_error = NAN;
    long particles_x = 0;
  };
  RadialSetup setup_;
  std::vector<exact::RadialProfile> reference_;
  std::vector<Sample> samples_;
};

}  // namespace cspm
