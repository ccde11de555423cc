// Mirror ghosts and the plate filter (see mirror_ghosts.hpp); rebuilt at every rate evaluation
// from the stage's state, so the ghosts always mirror the current positions and velocities.
#include "mirror_ghosts.hpp"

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
  if (source_.empty()) return ps;
  const Index g = Index(source_.size());
  ext_.fields = ps.fields;
  ext_.resize(n + g);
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
void MirrorGhosts<Dim>::drop_pairs_across_plates(const Particles<Dim>& ps,
                                                 const std::vector<Wall<Dim>>& walls, double t,
                                                 Neighbours<Dim>& nb) const {
  bool any = false;
  for (const auto& w : walls) any = any || w.two_sided;
  if (!any) return;
  const Index rows = nb.rows(), n = ps.n_owned;
  std::vector<Index> off(std::size_t(rows) + 1, 0), jj;
  jj.reserve(nb.j.size());
  for (Index i = 0; i < rows; ++i) {
    off[std::size_t(i)] = Index(jj.size());
    const Vec<Dim> xi = ps.x.col(i);
    for (Index e = nb.offset[std::size_t(i)]; e < nb.offset[std::size_t(i) + 1]; ++e) {
      const Index j = nb.j[std::size_t(e)];
      const Vec<Dim> xj = ps.x.col(j);
      if (j >= n && i < n && walls[wall_[std::size_t(j - n)]].two_sided) {
        const Wall<Dim>& gw = walls[wall_[std::size_t(j - n)]];
        const bool same_face =
            (gw.distance(xi, t) > 0) == (gw.distance(ps.x.col(source_[std::size_t(j - n)]), t) > 0);
        if (same_face && gw.crossed(xi, t, xj, t)) jj.push_back(j);
        continue;
      }
      bool blocked = false;
      for (const auto& w : walls)
        if (w.two_sided && w.crossed(xi, t, xj, t)) blocked = true;
      if (!blocked) jj.push_back(j);
    }
  }
  off[std::size_t(rows)] = Index(jj.size());
  nb.offset = std::move(off);
  nb.j = std::move(jj);
}

template <int Dim>
const Particles<Dim>& WallNeighbours<Dim>::build(const Particles<Dim>& owned, double t,
                                                 double scale, Neighbours<Dim>& out) {
  const Particles<Dim>& ps = ghosts_.build(owned, walls_, t, scale * support_);
  h_ = scale * ps.h;
  search_.build(ps.x, h_, support_, out);
  ghosts_.drop_pairs_across_plates(ps, walls_, t, out);
  out.compute_geometry(ps.x, h_);
  return ps;
}

template class MirrorGhosts<1>;
template class MirrorGhosts<2>;
template class MirrorGhosts<3>;
template class WallNeighbours<1>;
template class WallNeighbours<2>;
template class WallNeighbours<3>;

}  // namespace cspm
