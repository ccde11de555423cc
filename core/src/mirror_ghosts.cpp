// Mirror ghosts and the plate filter (see mirror_ghosts.hpp); rebuilt at every rate evaluation
// from the stage's state, so the ghosts always mirror the current positions and velocities.
#include "mirror_ghosts.hpp"

#include <algorithm>
#include <cmath>

namespace cspm {

template <int Dim>
const Particles<Dim>& MirrorGhosts<Dim>::build(const Particles<Dim>& ps,
                                               const std::vector<Wall<Dim>>& walls, double t,
                                               double support) {
  const Index n = ps.n_owned;
  source_.clear();
  wall_.clear();
  if (!enabled_) return ps;
  for (std::size_t w = 0; w < walls.size(); ++w)
    for (Index i = 0; i < n; ++i) {
      const Vec<Dim> y = ps.x.col(i);
      const double d = walls[w].distance(y, t);
      if ((d < 0 && !walls[w].two_sided) || std::abs(d) >= support * ps.h[i] ||
          !walls[w].covers(y, t, support * ps.h[i]))
        continue;
      source_.push_back(i);
      wall_.push_back(w);
    }
  if (source_ != last_source_ || wall_ != last_wall_) {
    last_source_ = source_;
    last_wall_ = wall_;
    ++layout_;
  }
  if (source_.empty()) return ps;
  const Index g = Index(source_.size());
  ext_.fields = ps.fields;
  if (ext_.size() != n + g) ext_.resize(n + g);  // every entry is written below
  ext_.x.leftCols(n) = ps.x.leftCols(n);
  ext_.v.leftCols(n) = ps.v.leftCols(n);
  for (auto [a, b] : {std::pair{&ext_.m, &ps.m},
                      {&ext_.rho, &ps.rho},
                      {&ext_.u, &ps.u},
                      {&ext_.p, &ps.p},
                      {&ext_.c, &ps.c},
                      {&ext_.h, &ps.h}})
    a->head(n) = b->head(n);
  ext_.flags.head(n) = ps.flags.head(n);
  for (auto& [name, f] : ext_.fields) f.head(n) = ps.fields.at(name).head(n);
  for (Index k = 0; k < g; ++k) {
    const Index i = source_[std::size_t(k)], gi = n + k;
    const Wall<Dim>& wall = walls[wall_[std::size_t(k)]];
    const Vec<Dim>& nrm = wall.normal;
    const double d = wall.distance(ps.x.col(i), t);
    const Vec<Dim> vb = wall.velocity_at(t);
    ext_.x.col(gi) = ps.x.col(i) - 2 * d * nrm;
    ext_.v.col(gi) = ps.v.col(i) - 2 * (ps.v.col(i) - vb).dot(nrm) * nrm;
    for (auto* f : {&ext_.m, &ext_.rho, &ext_.u, &ext_.p, &ext_.c, &ext_.h}) (*f)[gi] = (*f)[i];
    ext_.flags[gi] = kFlagGhost;
    for (auto& [name, f] : ext_.fields) f[gi] = f[i];
  }
  ext_.n_owned = n;
  return ext_;
}

template <int Dim>
bool MirrorGhosts<Dim>::keep(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls,
                             double t, Index i, Index j) const {
  const Index n = ps.n_owned;
  const Vec<Dim> xi = ps.x.col(i), xj = ps.x.col(j);
  if (j >= n && walls[wall_[std::size_t(j - n)]].two_sided) {
    const Wall<Dim>& gw = walls[wall_[std::size_t(j - n)]];
    const bool same_face =
        (gw.distance(xi, t) > 0) == (gw.distance(ps.x.col(source_[std::size_t(j - n)]), t) > 0);
    return same_face && gw.crossed(xi, t, xj, t);
  }
  for (const auto& w : walls)
    if (w.two_sided && w.crossed(xi, t, xj, t)) return false;
  return true;
}

template <int Dim>
void MirrorGhosts<Dim>::drop_pairs_across_plates(const Particles<Dim>& ps,
                                                 const std::vector<Wall<Dim>>& walls, double t,
                                                 double support, Neighbours<Dim>& nb) {
  bool any = false;
  for (const auto& w : walls) any = any || w.two_sided;
  if (!any || ps.size() == 0) return;
  // Only a row i within 2R of a plate (R = support x max h, the longest pair) can hold an
  // entry through it or a plate's ghost (itself within R of the plate): the others are kept.
  const double reach = 2 * support * ps.h.maxCoeff();
  const Index rows = nb.rows();
  kept_.resize(std::size_t(rows));
  Index dropped = 0;
#pragma omp parallel for schedule(static) reduction(+ : dropped)
  for (Index i = 0; i < rows; ++i) {
    const Index b = nb.offset[std::size_t(i)], e = nb.offset[std::size_t(i) + 1];
    bool near = false;
    for (const auto& w : walls)
      near = near || (w.two_sided && std::abs(w.distance(ps.x.col(i), t)) < reach &&
                      w.covers(ps.x.col(i), t, reach));
    Index k = e - b;
    if (near) {
      k = 0;
      for (Index x = b; x < e; ++x) k += keep(ps, walls, t, i, nb.j[std::size_t(x)]);
    }
    kept_[std::size_t(i)] = k;
    dropped += (e - b) - k;
  }
  if (dropped == 0) return;
  // Compact in place (entries only move left).
  Index out = 0;
  for (Index i = 0; i < rows; ++i) {
    const Index b = nb.offset[std::size_t(i)], e = nb.offset[std::size_t(i) + 1];
    nb.offset[std::size_t(i)] = out;
    if (kept_[std::size_t(i)] == e - b) {
      if (out != b) std::copy(nb.j.begin() + b, nb.j.begin() + e, nb.j.begin() + out);
      out += e - b;
    } else {
      for (Index x = b; x < e; ++x)
        if (keep(ps, walls, t, i, nb.j[std::size_t(x)]))
          nb.j[std::size_t(out++)] = nb.j[std::size_t(x)];
    }
  }
  nb.offset[std::size_t(rows)] = out;
  nb.j.resize(std::size_t(out));
}

template <int Dim>
const Particles<Dim>& WallNeighbours<Dim>::build(const Particles<Dim>& owned, double t,
                                                 double scale, Neighbours<Dim>& out) {
  const Particles<Dim>& ps = ghosts_.build(owned, walls_, t, scale * support_);
  const Scalars& h = scale == 1 ? ps.h : (h_ = scale * ps.h);
  verlet_.update(search_, ps.x, h, support_, skin_, ps.n_owned, ghosts_.layout(), out);
  ghosts_.drop_pairs_across_plates(ps, walls_, t, scale * support_, out);
  return ps;
}

template class MirrorGhosts<1>;
template class MirrorGhosts<2>;
template class MirrorGhosts<3>;
template class WallNeighbours<1>;
template class WallNeighbours<2>;
template class WallNeighbours<3>;

}  // namespace cspm
