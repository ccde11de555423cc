// Scene interface: builds the initial particles, the walls, the exact or reference solution the
// postprocessors compare against where it has one, and their default list (METHOD.md section 7).
#pragma once

#include <cspm/discontinuity.hpp>
#include <cspm/eos.hpp>
#include <cspm/exact/riemann.hpp>
#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cspm {

/// A 1D Riemann problem posed by a scene (for the exact comparison).
struct RiemannSetup {
  exact::GasState left, right;
  double x0 = 0;                // position of the initial discontinuity
  double x_min = 0, x_max = 0;  // extent of the gas (ends)
};

/// A radially symmetric problem (the explosion): what the radial reference solver needs.
struct RadialSetup {
  exact::GasState inner, outer;
  double r0 = 0;       // radius of the initial discontinuity
  double r_max = 0;    // distance to the nearest closed boundary
  double spacing = 0;  // particle spacing (the unit of the comparison's tolerances)
};

template <int Dim>
struct SceneSetup {
  Particles<Dim> particles;  // x, v, m, rho, u, h set; p, c are filled by the EOS
  std::vector<Wall<Dim>> walls;
  std::vector<Discontinuity<Dim>> discontinuities;  // initial jumps (for initial smoothing)
  // The exact or reference solution the scene offers the postprocessors, if any.
  std::optional<RiemannSetup> riemann;
  std::optional<RadialSetup> radial;  // set when the scene is radially symmetric (no wall)
  /// The postprocessors a deck without a [postprocessors] list runs, in order.
  std::vector<std::string> postprocessors;
};

/// What a scene needs of the rest of the deck.
template <int Dim>
struct SceneContext {
  const EquationOfState<Dim>* eos = nullptr;
  double h_factor = 1.0;  // h = h_factor * local particle spacing
};

template <int Dim>
class Scene {
 public:
  virtual ~Scene() = default;
  virtual SceneSetup<Dim> build(const SceneContext<Dim>& ctx) const = 0;
};

}  // namespace cspm
