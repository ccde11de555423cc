// Particle store: structure of arrays, one column/entry per particle (METHOD.md section 1).
// Owned particles are [0, n_owned); ghost/halo particles follow in [n_owned, size()), made by
// the core before a plugin is called (a plugin never resizes the store it is given).
#pragma once

#include <cspm/types.hpp>
#include <cstdint>
#include <map>
#include <string>

namespace cspm {

/// A particle's identity: its index in the scene's order, given once by the core when the scene
/// is built and carried through every copy, ghost and output (a ghost has its source's id).
using Ids = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>;

/// Per-particle flag bits, written to output ("flags").
enum ParticleFlag : std::int32_t {
  kFlagNone = 0,
  kFlagBoundary = 1,  // acted on by a boundary treatment this step
  kFlagGhost = 4,     // ghost/halo copy, not integrated
};

template <int Dim>
struct Particles {
  Points<Dim> x;  // position [m]
  Points<Dim> v;  // velocity [m/s]
  Scalars m;      // mass [kg]
  Scalars rho;    // density [kg/m^Dim]
  Scalars u;      // specific internal energy [J/kg]
  Scalars p;      // pressure (from the EOS)
  Scalars c;      // sound speed (from the EOS)
  Scalars h;      // smoothing length [m]
  Eigen::VectorXi flags;
  Ids id;  // identity (see Ids): follows the particle, not its place in the arrays
  /// Extra named per-particle fields a plugin declared it needs (see require_field).
  std::map<std::string, Scalars> fields;
  Index n_owned = 0;

  Index size() const { return m.size(); }

  /// n owned particles, every value 0 and ids 0 .. n-1, no ghosts (for a scene that builds its
  /// particles).
  void resize(Index n) {
    x.setZero(Dim, n);
    v.setZero(Dim, n);
    for (Scalars* s : {&m, &rho, &u, &p, &c, &h}) s->setZero(n);
    flags.setZero(n);
    id = Ids::LinSpaced(n, 0, std::int64_t(n) - 1);
    for (auto& f : fields) f.second.setZero(n);
    n_owned = n;
  }

  /// Returns the named extra field, creating it (zero) if absent.
  Scalars& require_field(const std::string& name) {
    auto [it, inserted] = fields.try_emplace(name);
    if (inserted) it->second.setZero(size());
    return it->second;
  }

  /// Volume V_i = m_i / rho_i.
  double volume(Index i) const { return m[i] / rho[i]; }
};

}  // namespace cspm
