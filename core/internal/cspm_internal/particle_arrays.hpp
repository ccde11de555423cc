// The core's handling of the particle and rate arrays: sized without zeroing and on huge pages,
// ghost rows added behind the owned particles, copies for the last good state. Not installed.
#pragma once

#include <cspm/execution.hpp>
#include <cspm/particles.hpp>
#include <cspm/rates.hpp>
#include <cspm_internal/big_vector.hpp>

namespace cspm::internal {

/// n owned particles, no ghosts, the values undefined (for a caller that writes each next).
template <int Dim>
void size_for_overwrite(Particles<Dim>& ps, Index n) {
  resize_big(ps.x, Dim, n);
  resize_big(ps.v, Dim, n);
  for (Scalars* s : {&ps.m, &ps.rho, &ps.u, &ps.p, &ps.c, &ps.h}) resize_big(*s, n, 1);
  resize_big(ps.flags, n, 1);
  resize_big(ps.id, n, 1);
  for (auto& f : ps.fields) resize_big(f.second, n, 1);
  ps.n_owned = n;
}

/// n_owned + g entries in every array, the owned ones kept: room for g ghosts (values undefined),
/// or none (g = 0). Through realloc: in place when the block can grow. Only between plugin
/// calls: the arrays may move.
template <int Dim>
void resize_ghosts(Particles<Dim>& ps, Index g) {
  const Index n = ps.n_owned + g;
  conservative_resize_big(ps.x, Dim, n);
  conservative_resize_big(ps.v, Dim, n);
  for (Scalars* s : {&ps.m, &ps.rho, &ps.u, &ps.p, &ps.c, &ps.h}) conservative_resize_big(*s, n, 1);
  conservative_resize_big(ps.flags, n, 1);
  conservative_resize_big(ps.id, n, 1);
  for (auto& f : ps.fields) conservative_resize_big(f.second, n, 1);
}

/// `to` becomes a copy of `from` (every entry, ghosts included), reusing its arrays when they have
/// the sizes already (no allocation from step to step), copied in parallel ranges.
template <int Dim>
void copy_particles(const Particles<Dim>& from, Particles<Dim>& to) {
  const Index n = from.size();
  bool shaped = to.size() == n && to.fields.size() == from.fields.size();
  for (const auto& [name, f] : from.fields)
    if (auto it = to.fields.find(name); it == to.fields.end() || it->second.size() != n)
      shaped = false;
  if (!shaped) {
    to.fields = from.fields;
    size_for_overwrite(to, n);
  }
  to.n_owned = from.n_owned;
  for_each_range(n, [&](Index b, Index e) {
    const Index len = e - b;
    to.x.middleCols(b, len) = from.x.middleCols(b, len);
    to.v.middleCols(b, len) = from.v.middleCols(b, len);
    for (auto [a, src] : {std::pair{&to.m, &from.m},
                          {&to.rho, &from.rho},
                          {&to.u, &from.u},
                          {&to.p, &from.p},
                          {&to.c, &from.c},
                          {&to.h, &from.h}})
      a->segment(b, len) = src->segment(b, len);
    to.flags.segment(b, len) = from.flags.segment(b, len);
    to.id.segment(b, len) = from.id.segment(b, len);
    for (auto& [name, f] : to.fields) f.segment(b, len) = from.fields.at(name).segment(b, len);
  });
}

/// Every rate array sized for n particles, without zeroing (the run writes every value before it
/// reads it: the approximation fills grad_v and grad_p, the rates loop the rest).
template <int Dim>
void size_for_overwrite(Rates<Dim>& r, Index n) {
  r.grad_v.resize(std::size_t(n));
  resize_big(r.grad_p, Dim, n);
  resize_big(r.div_v, n, 1);
  resize_big(r.drho, n, 1);
  resize_big(r.du, n, 1);
  resize_big(r.dv, Dim, n);
}

}  // namespace cspm::internal
