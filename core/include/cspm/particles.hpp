// Particle store: structure of arrays, one column/entry per particle (METHOD.md section 1).
// Owned particles are [0, n_owned); ghost/halo particles follow in [n_owned, size()).
#pragma once

#include <cspm/big_vector.hpp>
#include <cspm/execution.hpp>
#include <cspm/types.hpp>
#include <cstdint>
#include <map>
#include <string>

namespace cspm {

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
  /// Extra named per-particle fields a plugin declared it needs (see require_field).
  std::map<std::string, Scalars> fields;
  Index n_owned = 0;

  Index size() const { return m.size(); }

  void resize(Index n) {
    size_for_overwrite(n);
    x.setZero();
    v.setZero();
    for (Scalars* s : {&m, &rho, &u, &p, &c, &h}) s->setZero();
    flags.setZero();
    for (auto& f : fields) f.second.setZero();
  }

  /// resize without zeroing, for a caller that writes every entry next.
  void size_for_overwrite(Index n) {
    resize_big(x, Dim, n);
    resize_big(v, Dim, n);
    for (Scalars* s : {&m, &rho, &u, &p, &c, &h}) resize_big(*s, n, 1);
    resize_big(flags, n, 1);
    for (auto& f : fields) resize_big(f.second, n, 1);
    n_owned = n;
  }

  /// n_owned + g entries in every array, the owned ones kept: room for g ghosts (values
  /// undefined), or none (g = 0). Through realloc: in place when the block can grow.
  void resize_ghosts(Index g) {
    const Index n = n_owned + g;
    conservative_resize_big(x, Dim, n);
    conservative_resize_big(v, Dim, n);
    for (Scalars* s : {&m, &rho, &u, &p, &c, &h}) conservative_resize_big(*s, n, 1);
    conservative_resize_big(flags, n, 1);
    for (auto& f : fields) conservative_resize_big(f.second, n, 1);
  }

  /// Returns the named extra field, creating it (zero) if absent.
  Scalars& require_field(const std::string& name) {
    auto [it, inserted] = fields.try_emplace(name);
    if (inserted) zero_big(it->second, size(), 1);
    return it->second;
  }

  /// Volume V_i = m_i / rho_i.
  double volume(Index i) const { return m[i] / rho[i]; }

  /// Whether this store has n entries and the fields of `o`, so copy_from(o, ...) needs no
  /// allocation.
  bool shaped_like(const Particles& o, Index n) const {
    if (size() != n || fields.size() != o.fields.size()) return false;
    for (const auto& [name, f] : o.fields)
      if (auto it = fields.find(name); it == fields.end() || it->second.size() != n) return false;
    return true;
  }

  /// Copies every array entry [0, n) of `from` into this store (at least n long, with the
  /// fields of `from`), in parallel ranges; n_owned is left alone.
  void copy_from(const Particles& from, Index n) {
    for_each_range(n, [&](Index b, Index e) { copy_range(from, b, e); });
  }

  /// Entries [b, e) of every array from `from` (shaped like this), on the calling thread.
  void copy_range(const Particles& from, Index b, Index e) {
    const Index len = e - b;
    x.middleCols(b, len) = from.x.middleCols(b, len);
    v.middleCols(b, len) = from.v.middleCols(b, len);
    for (auto [to, src] : {std::pair{&m, &from.m},
                           {&rho, &from.rho},
                           {&u, &from.u},
                           {&p, &from.p},
                           {&c, &from.c},
                           {&h, &from.h}})
      to->segment(b, len) = src->segment(b, len);
    flags.segment(b, len) = from.flags.segment(b, len);
    for (auto& [name, f] : fields) f.segment(b, len) = from.fields.at(name).segment(b, len);
  }
};

}  // namespace cspm
