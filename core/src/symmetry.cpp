// Symmetry planes (symmetry.hpp): the checks, the cut of the scene to the side in front of every
// plane, and the full field mirrored back for output.
#include "symmetry.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cspm/errors.hpp>
#include <sstream>

namespace cspm {

namespace {

template <int Dim>
std::string where_is(const Deck& deck, const Wall<Dim>& w) {
  const std::string section = "wall." + w.name;
  return deck.has_section(section) ? deck.where(section)
                                   : deck.where("scene") + " (the scene's wall '" + w.name + "')";
}

template <int Dim>
std::string text(const Vec<Dim>& y) {
  std::ostringstream s;
  s.precision(17);
  s << "(";
  for (int d = 0; d < Dim; ++d) s << (d ? ", " : "") << y[d];
  return s.str() + ")";
}

/// v mirrored through a plane of unit normal n.
template <int Dim>
Vec<Dim> flipped(const Vec<Dim>& v, const Vec<Dim>& n) {
  return v - 2 * v.dot(n) * n;
}

/// Whether walls a and b are the same wall, to rounding (for the symmetry warning).
template <int Dim>
bool same_wall(const Wall<Dim>& a, const Wall<Dim>& b) {
  const double tol = 1e-9 * (1 + a.point.norm() + b.point.norm());
  if (a.two_sided != b.two_sided || std::isinf(a.half_extent) != std::isinf(b.half_extent))
    return false;
  // A two-sided wall is the same wall with its normal reversed.
  const bool parallel =
      (a.normal - b.normal).norm() <= 1e-9 || (a.two_sided && (a.normal + b.normal).norm() <= 1e-9);
  if (!parallel || std::abs(a.distance_at(b.point, Vec<Dim>::Zero())) > tol) return false;
  return std::isinf(a.half_extent) ||
         (std::abs(a.half_extent - b.half_extent) <= tol && (a.point - b.point).norm() <= tol);
}

/// The largest signed distance from `plane` of a point of wall w (infinite if w crosses it).
template <int Dim>
double front_most(const Wall<Dim>& plane, const Wall<Dim>& w) {
  const double c = plane.normal.dot(w.normal);
  const double slant = std::sqrt(std::max(0.0, 1 - c * c));  // |plane normal along the wall|
  const double d = plane.distance_at(w.point, Vec<Dim>::Zero());
  if (std::isinf(w.half_extent)) return slant > 1e-12 ? INFINITY : d;
  return d + w.half_extent * slant;
}

/// n particles with the fields of ps (every value 0).
template <int Dim>
void shaped_like(const Particles<Dim>& ps, Index n, Particles<Dim>& out) {
  out.fields.clear();
  for (const auto& f : ps.fields) out.fields[f.first];
  out.resize(n);
}

/// Row i of `from` into row j of `to`: all but the position and the velocity.
template <int Dim>
void copy_state(const Particles<Dim>& from, Index i, Particles<Dim>& to, Index j) {
  for (auto [a, b] : {std::pair{&to.m, &from.m},
                      {&to.rho, &from.rho},
                      {&to.u, &from.u},
                      {&to.p, &from.p},
                      {&to.c, &from.c},
                      {&to.h, &from.h}})
    (*a)[j] = (*b)[i];
  to.flags[j] = from.flags[i];
  to.id[j] = from.id[i];
  for (auto& [name, f] : to.fields) f[j] = from.fields.at(name)[i];
}

/// The rows `keep` of ps, as its owned particles.
template <int Dim>
void select(Particles<Dim>& ps, const std::vector<Index>& keep) {
  Particles<Dim> out;
  shaped_like(ps, Index(keep.size()), out);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    out.x.col(Index(k)) = ps.x.col(keep[k]);
    out.v.col(Index(k)) = ps.v.col(keep[k]);
    copy_state(ps, keep[k], out, Index(k));
  }
  ps = std::move(out);
}

}  // namespace

template <int Dim>
SymmetryCut cut_to_symmetry(const Deck& deck, Particles<Dim>& ps, std::vector<Wall<Dim>>& walls,
                            std::vector<std::vector<std::string>>& treatments) {
  SymmetryCut cut;
  cut.scene_particles = ps.n_owned;
  cut.kept = ps.n_owned;
  std::vector<std::size_t> planes;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Wall<Dim>& w = walls[k];
    if (!w.symmetry) continue;
    const std::string at = where_is(deck, w) + ": symmetry plane '" + w.name + "' ";
    if (std::isfinite(w.half_extent) || w.two_sided)
      throw InputError(at + "must be infinite and one-sided");
    if (w.motion_law != "fixed") throw InputError(at + "must stand still (motion = fixed)");
    if (!w.mirror_ghosts || w.probe)
      throw InputError(at + "must have its mirror ghosts and no probe");
    for (const std::size_t q : planes)
      if (std::abs(w.normal.dot(walls[q].normal)) > 1e-12)
        throw InputError(at + "is not perpendicular to symmetry plane '" + walls[q].name +
                         "': symmetry planes must be mutually perpendicular (the images of a "
                         "particle through them are then one per subset of planes)");
    planes.push_back(k);
    cut.planes.push_back(w.name);
  }
  if (planes.empty()) return cut;
  const std::vector<Wall<Dim>> scene_walls = walls;
  const Index n = ps.n_owned;
  std::vector<char> kept(std::size_t(n), 1);
  for (const std::size_t q : planes) {
    const Wall<Dim>& plane = walls[q];
    Index front = 0, behind = 0;
    for (Index i = 0; i < n; ++i) {
      const double d = plane.distance_at(ps.x.col(i), Vec<Dim>::Zero());
      if (std::abs(d) <= 1e-9 * ps.h[i])
        throw InputError(where_is(deck, plane) + ": particle " + std::to_string(ps.id[i]) + " at " +
                         text<Dim>(ps.x.col(i)) + " lies on symmetry plane '" + plane.name +
                         "': it would have no mirror partner; use a lattice with no particle "
                         "on the plane");
      (d > 0 ? front : behind) += 1;
      if (d < 0) kept[std::size_t(i)] = 0;
    }
    if (front != behind)
      spdlog::warn(
          "{}: the scene has {} particles in front of symmetry plane '{}' and {} behind "
          "it: it is not symmetric about it, so the run models the mirror image of the "
          "part in front, not the scene",
          where_is(deck, plane), front, plane.name, behind);
    for (const Wall<Dim>& w : scene_walls) {
      if (w.symmetry) continue;
      Wall<Dim> image = w;
      image.point = w.point - 2 * plane.distance_at(w.point, Vec<Dim>::Zero()) * plane.normal;
      image.normal = flipped<Dim>(w.normal, plane.normal);
      bool found = false;
      for (const Wall<Dim>& o : scene_walls) found = found || same_wall(image, o);
      if (!found)
        spdlog::warn(
            "{}: the mirror image of wall '{}' through symmetry plane '{}' is not a wall "
            "of the run: the run models the walls mirrored, not the scene's",
            where_is(deck, plane), w.name, plane.name);
    }
  }
  std::vector<Index> rows;
  for (Index i = 0; i < n; ++i)
    if (kept[std::size_t(i)]) rows.push_back(i);
  select(ps, rows);
  cut.kept = ps.n_owned;
  // The walls wholly behind a plane touch no particle that is kept.
  std::vector<Wall<Dim>> front_walls;
  std::vector<std::vector<std::string>> front_treatments;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    bool behind = false;
    for (const std::size_t q : planes)
      behind = behind || (!walls[k].symmetry && front_most(walls[q], walls[k]) < 0);
    if (behind) {
      cut.dropped_walls.push_back(walls[k].name);
      continue;
    }
    front_walls.push_back(walls[k]);
    front_treatments.push_back(treatments[k]);
  }
  walls = std::move(front_walls);
  treatments = std::move(front_treatments);
  return cut;
}

template <int Dim>
void mirrored_field(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls,
                    std::int64_t id_stride, Particles<Dim>& out) {
  std::vector<const Wall<Dim>*> planes;
  for (const auto& w : walls)
    if (w.symmetry) planes.push_back(&w);
  const Index n = ps.n_owned, copies = Index(1) << planes.size();
  shaped_like(ps, n * copies, out);
  for (Index k = 0; k < copies; ++k)
    for (Index i = 0; i < n; ++i) {
      const Index j = k * n + i;
      Vec<Dim> y = ps.x.col(i), v = ps.v.col(i);
      for (std::size_t a = 0; a < planes.size(); ++a)
        if (k >> a & 1) {
          y -= 2 * planes[a]->distance_at(y, Vec<Dim>::Zero()) * planes[a]->normal;
          v = flipped<Dim>(v, planes[a]->normal);
        }
      out.x.col(j) = y;
      out.v.col(j) = v;
      copy_state(ps, i, out, j);
      out.id[j] += k * id_stride;
    }
}

#define CSPM_SYMMETRY(D)                                                                          \
  template SymmetryCut cut_to_symmetry<D>(const Deck&, Particles<D>&, std::vector<Wall<D>>&,      \
                                          std::vector<std::vector<std::string>>&);                \
  template void mirrored_field<D>(const Particles<D>&, const std::vector<Wall<D>>&, std::int64_t, \
                                  Particles<D>&);
CSPM_SYMMETRY(1)
CSPM_SYMMETRY(2)
CSPM_SYMMETRY(3)
#undef CSPM_SYMMETRY

}  // namespace cspm
