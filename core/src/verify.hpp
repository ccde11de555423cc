// Comparison with the exact Riemann solution at t_final (issue 2, item 7): mean absolute
// errors of rho, v, p, u over the particles inside a window, per DESIGN.md summary.json.
#pragma once

#include <cspm/particles.hpp>
#include <cspm/scene.hpp>
#include <map>
#include <string>
#include <vector>

namespace cspm {

struct ExactComparison {
  bool valid = false;
  std::string note;  // why not valid, or how the window was chosen
  double x_min = 0, x_max = 0;
  long particles = 0;
  std::map<std::string, double> errors;  // rho, v, p, u
};

/// Compares the owned particles at time t with the exact solution of `rs`. `window` (x_min x_max)
/// may be empty: then the window is the region the disturbances from the tube's ends have not
/// reached, [x_min + (v_L + c_L) t, x_max + (v_R - c_R) t].
template <int Dim>
ExactComparison compare_with_riemann(const Particles<Dim>& ps, const RiemannSetup& rs, double gamma,
                                     double t, const std::vector<double>& window);

}  // namespace cspm
