// Mirror ghosts and the plate filter (see mirror_ghosts.hpp); rebuilt at every rate evaluation
// from the stage's state, so the ghosts always mirror the current positions and velocities.
#include "mirror_ghosts.hpp"

#include <algorithm>
#include <cmath>
#include <cspm/execution.hpp>
#include <cspm_internal/chunks.hpp>
#include <cspm_internal/particle_arrays.hpp>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <tuple>

namespace cspm {

template <int Dim>
bool MirrorGhosts<Dim>::keepable(const std::vector<Wall<Dim>>& walls, double t, Index n) const {
  if (!enabled_ || walls.empty() || n != rows_for_ || walls.size() != chosen_shifts_.size())
    return false;
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].shift(t) != chosen_shifts_[w]) return false;
  return true;
}

template <int Dim>
void MirrorGhosts<Dim>::append(Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t,
                               double support, double margin, Rows rows, Scalars* scaled,
                               double scale) {
  const Index n = ps.n_owned;
  shifts_.resize(walls.size());
  plates_.clear();
  sym_.clear();
  sym_of_.assign(walls.size(), -1);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    shifts_[w] = walls[w].shift(t);
    if (walls[w].two_sided) plates_.push_back(w);
    if (walls[w].symmetry && walls[w].mirror_ghosts) {
      sym_of_[w] = int(sym_.size());
      sym_.push_back(w);
    }
  }
  if (sym_.size() > 8) throw std::logic_error("more than 8 symmetry planes");
  // The largest h a pair with a symmetry ghost can have on the owned side (reach).
  sym_h_ = sym_.empty() || n == 0
               ? 0.0
               : reduce(
                     n, 0.0, [&](Index b, Index e) { return ps.h.segment(b, e - b).maxCoeff(); },
                     [](double a, double b) { return std::max(a, b); });
  renewed_ = false;
  if (!enabled_ || walls.empty()) {
    source_.clear();
    wall_.clear();
    mask_.clear();
    spare_.clear();
    rows_for_ = -1;
    internal::resize_ghosts(ps, 0);
    if (scaled) conservative_resize_big(*scaled, n, 1);
    max_h_ = plates_.empty() || n == 0 ? 0.0 : ps.h.head(n).maxCoeff();
    return;
  }
  const int nc = internal::chunk_count();
  if (scans_.size() < std::size_t(nc)) scans_.resize(std::size_t(nc));
  // Unless the rows are kept, each range of the particles is scanned into a list of its own (so
  // the ghosts come by particle, then wall, once the lists are joined in order); with plates,
  // each range also takes its largest h.
  if (rows != Rows::keep || !plates_.empty())
    internal::for_each_chunk(n, nc, [&](int c, Index first, Index end) {
      if (!plates_.empty())
        scans_[std::size_t(c)].max_h =
            end > first ? ps.h.segment(first, end - first).maxCoeff() : 0;
      if (rows != Rows::keep) scan(ps, walls, support, margin, c, first, end);
    });
  if (rows != Rows::keep) choose(walls, n, nc, rows == Rows::renew);
  const Index g = Index(source_.size());
  internal::resize_ghosts(ps, g);  // the owned particles first, then the ghosts
  if (scaled) conservative_resize_big(*scaled, n + g, 1);
  spare_.resize(std::size_t(g));
  // Then the ghost rows, each from its source particle (t is the time here).
  for_each_range(g, [&](Index first, Index last) {
    for (Index k = first; k < last; ++k) {
      const Index i = source_[std::size_t(k)], gi = n + k;
      const std::size_t w = wall_[std::size_t(k)];
      const unsigned mask = mask_[std::size_t(k)];
      const Wall<Dim>& wall = walls[w];
      const Vec<Dim>& nrm = wall.normal;
      const Vec<Dim> y = ps.x.col(i);
      const double d = wall.distance(y, t), r = reach(wall, support, ps.h[i]);
      Vec<Dim> image = y - 2 * d * nrm;
      // Needed at t: within reach of the face the particle is on, over the wall; and its image
      // within reach of each symmetry plane it is mirrored through next.
      const bool spare =
          !((d >= 0 || wall.two_sided) && std::abs(d) < r && wall.covers(y, t, r)) ||
          (mask && (planes_near(walls, w, image, support, ps.h[i], 0, false) & mask) != mask);
      spare_[std::size_t(k)] = spare;
      const Vec<Dim> vb = wall.velocity_at(t);
      Vec<Dim> vel = ps.v.col(i) - 2 * (ps.v.col(i) - vb).dot(nrm) * nrm;
      for (std::size_t a = 0; mask >> a; ++a)  // the symmetry planes stand still
        if (mask >> a & 1u) {
          const Wall<Dim>& plane = walls[sym_[a]];
          image -= 2 * plane.distance(image, t) * plane.normal;
          vel -= 2 * vel.dot(plane.normal) * plane.normal;
        }
      if (spare && rows == Rows::keep)  // hidden now: no search follows (hide_spare)
        ps.x.col(gi).setConstant(INFINITY);
      else
        ps.x.col(gi) = image;
      ps.v.col(gi) = vel;
      for (Scalars* f : {&ps.m, &ps.rho, &ps.u, &ps.p, &ps.c, &ps.h}) (*f)[gi] = (*f)[i];
      ps.flags[gi] = kFlagGhost;
      ps.id[gi] = ps.id[i];  // a ghost stands for its source particle
      for (auto& [name, f] : ps.fields) f[gi] = f[i];
      if (scaled) (*scaled)[gi] = scale * ps.h[i];
    }
  });
  max_h_ = 0;
  for (int m = 0; m < nc && !plates_.empty(); ++m)
    max_h_ = std::max(max_h_, scans_[std::size_t(m)].max_h);
}

template <int Dim>
void MirrorGhosts<Dim>::scan(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls,
                             double support, double margin, int c, Index b, Index e) {
  Scan& mine = scans_[std::size_t(c)];
  for (typename Scan::List* l : {&mine.needed, &mine.wide}) {
    l->source.clear();
    l->wall.clear();
    l->mask.clear();
  }
  const double* xs = ps.x.data();
  const double* hs = ps.h.data();
  const std::size_t nw = walls.size();
  // Blocks of particles: for each wall whether each particle is within support x h of it
  // (Wall::distance_at and covers_at), and within that x (1 + margin) on either side, with no
  // branch: the loop vectorises (the branches of && kept it scalar); then the (particle, wall)
  // pairs that are, appended in particle order.
  constexpr Index kBlock = kScanBlock;
  mine.need.resize(nw);
  mine.near.resize(nw);
  bool* any = mine.any.data();
  typename Scan::List &block = mine.block_needed, &wide_block = mine.block_wide;
  for (typename Scan::List* l : {&block, &wide_block}) {
    l->source.resize(std::size_t(kBlock) * nw);
    l->wall.resize(std::size_t(kBlock) * nw);
  }
  const auto test = [&](std::size_t w, Index i0, Index len, auto finite) {
    // Locals: nothing of the wall is reloaded in the loop.
    const Wall<Dim>& wall = walls[w];
    double point[Dim], shift[Dim], normal[Dim];
    for (int k = 0; k < Dim; ++k) {
      point[k] = wall.point[k];
      shift[k] = shifts_[w][k];
      normal[k] = wall.normal[k];
    }
    const bool two_sided = wall.two_sided;
    const double half = wall.half_extent, widen = 1 + margin;
    // reach() as a x h + b, without a branch in the loop (b = 0 but for a symmetry plane).
    const double ra = wall.symmetry ? 0.5 * support : support;
    const double rb = wall.symmetry ? 0.5 * support * sym_h_ : 0.0;
    bool need[kBlock], wide[kBlock];  // locals: into the Scan's arrays, the loop did not vectorise
#pragma omp simd
    for (Index q = 0; q < len; ++q) {
      const Index i = i0 + q;
      double r[Dim], d = 0;
      for (int k = 0; k < Dim; ++k) r[k] = xs[Dim * i + k] - point[k] - shift[k];
      for (int k = 0; k < Dim; ++k) d += normal[k] * r[k];
      const double reach = ra * hs[i] + rb, far = widen * reach;
      bool ok = ((d >= 0) | two_sided) & (std::abs(d) < reach), ok_wide = std::abs(d) < far;
      if constexpr (finite) {
        double lat2 = 0;
        for (int k = 0; k < Dim; ++k) lat2 += (r[k] - d * normal[k]) * (r[k] - d * normal[k]);
        const double lat = std::sqrt(lat2);
        ok &= lat <= half + reach;
        ok_wide &= lat <= half + far;
      }
      need[q] = ok;
      wide[q] = ok_wide;
    }
    std::memcpy(mine.need[w].data(), need, std::size_t(len));
    std::memcpy(mine.near[w].data(), wide, std::size_t(len));
    for (Index q = 0; q < len; ++q) any[q] |= wide[q];
  };
  for (Index i0 = b; i0 < e; i0 += kBlock) {
    const Index len = std::min(e - i0, kBlock);
    std::fill(any, any + (len + 7) / 8 * 8, false);
    for (std::size_t w = 0; w < nw; ++w) {
      if (!walls[w].mirror_ghosts) {  // [wall.NAME] mirror_ghosts = false: no ghost through it
        std::fill(mine.need[w].begin(), mine.need[w].begin() + len, false);
        std::fill(mine.near[w].begin(), mine.near[w].begin() + len, false);
      } else if (std::isinf(walls[w].half_extent))
        test(w, i0, len, std::false_type{});
      else
        test(w, i0, len, std::true_type{});
    }
    // The pairs, without a branch per pair, into the block's lists, then appended.
    Index k = 0, kw = 0;
    for (Index q0 = 0; q0 < len; q0 += 8) {  // 8 at a time: most pass nowhere near a wall
      std::uint64_t near;                    // (needed implies wide)
      std::memcpy(&near, any + q0, sizeof near);
      if (!near) continue;
      for (Index q = q0; q < std::min(q0 + 8, len); ++q)
        for (std::size_t w = 0; w < nw; ++w) {
          block.source[std::size_t(k)] = wide_block.source[std::size_t(kw)] = i0 + q;
          block.wall[std::size_t(k)] = wide_block.wall[std::size_t(kw)] = w;
          k += mine.need[w][std::size_t(q)];
          kw += mine.near[w][std::size_t(q)];
        }
    }
    for (auto [to, from, count] :
         {std::tuple{&mine.needed, &block, k}, {&mine.wide, &wide_block, kw}}) {
      to->source.insert(to->source.end(), from->source.begin(), from->source.begin() + count);
      to->wall.insert(to->wall.end(), from->wall.begin(), from->wall.begin() + count);
    }
  }
  for (typename Scan::List* l : {&mine.needed, &mine.wide}) l->mask.assign(l->source.size(), 0);
  if (sym_.empty()) return;
  compose(ps, walls, support, margin, false, mine.needed, mine.composed);
  compose(ps, walls, support, margin, true, mine.wide, mine.composed);
}

template <int Dim>
std::uint8_t MirrorGhosts<Dim>::planes_near(const std::vector<Wall<Dim>>& walls, std::size_t w,
                                            const Vec<Dim>& y, double support, double h,
                                            double margin, bool wide) const {
  unsigned m = 0;
  for (std::size_t a = std::size_t(sym_of_[w] + 1); a < sym_.size(); ++a) {
    const Wall<Dim>& plane = walls[sym_[a]];
    const double d = plane.distance_at(y, shifts_[sym_[a]]), r = reach(plane, support, h);
    m |= unsigned(wide ? std::abs(d) < (1 + margin) * r : d >= 0 && d < r) << a;
  }
  return std::uint8_t(m);
}

template <int Dim>
void MirrorGhosts<Dim>::compose(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls,
                                double support, double margin, bool wide, typename Scan::List& l,
                                typename Scan::List& tmp) const {
  tmp.source.clear();
  tmp.wall.clear();
  tmp.mask.clear();
  const unsigned all = 1u << sym_.size();
  for (std::size_t k = 0; k < l.source.size(); ++k) {
    const Index i = l.source[k];
    const std::size_t w = l.wall[k];
    const Vec<Dim> y = ps.x.col(i);
    const Vec<Dim> image = y - 2 * walls[w].distance_at(y, shifts_[w]) * walls[w].normal;
    const unsigned near = planes_near(walls, w, image, support, ps.h[i], margin, wide);
    for (unsigned m = 0; m < all; ++m)  // m = 0: the ghost through w itself
      if ((m & ~near) == 0) {
        tmp.source.push_back(i);
        tmp.wall.push_back(w);
        tmp.mask.push_back(std::uint8_t(m));
      }
  }
  std::swap(l, tmp);
}

template <int Dim>
void MirrorGhosts<Dim>::choose(const std::vector<Wall<Dim>>& walls, Index n, int nc, bool renew) {
  // One of the ranges' lists, joined in range order: by particle, then wall.
  const auto join = [&](typename Scan::List Scan::*list, std::vector<Index>& source,
                        std::vector<std::size_t>& wall, std::vector<std::uint8_t>& mask) {
    source.clear();
    wall.clear();
    mask.clear();
    for (int m = 0; m < nc; ++m) {
      const typename Scan::List& l = scans_[std::size_t(m)].*list;
      source.insert(source.end(), l.source.begin(), l.source.end());
      wall.insert(wall.end(), l.wall.begin(), l.wall.end());
      mask.insert(mask.end(), l.mask.begin(), l.mask.end());
    }
  };
  join(&Scan::needed, needed_source_, needed_wall_, needed_mask_);
  // The rows stay while they hold every ghost needed (both lists ascend by particle, then wall,
  // then mask).
  const auto hold_needed = [&] {
    std::size_t k = 0;
    for (std::size_t r = 0; r < source_.size() && k < needed_source_.size(); ++r)
      k += source_[r] == needed_source_[k] && wall_[r] == needed_wall_[k] &&
           mask_[r] == needed_mask_[k];
    return k == needed_source_.size();
  };
  if (renew || n != rows_for_ || walls.size() != chosen_shifts_.size() || !hold_needed()) {
    join(&Scan::wide, source_, wall_, mask_);
    rows_for_ = n;
    chosen_shifts_ = shifts_;
    renewed_ = true;
    ++layout_;
  }
}

template <int Dim>
void MirrorGhosts<Dim>::hide_spare(Particles<Dim>& ps) const {
  for (std::size_t k = 0; k < spare_.size(); ++k)
    if (spare_[k]) ps.x.col(ps.n_owned + Index(k)).setConstant(INFINITY);
}

template <int Dim>
MirrorGhosts<Dim>::PlateFilter::PlateFilter(const MirrorGhosts& g, const Particles<Dim>& ps,
                                            const std::vector<Wall<Dim>>& walls, double support)
    : g_(g), ps_(ps), walls_(walls) {
  reach_ = 2 * support * g.max_h_;  // the ghosts' h are their sources'
}

template <int Dim>
void MirrorGhosts<Dim>::PlateFilter::applies(Index first, Index last, bool* to) const {
  std::fill(to, to + (last - first), false);
  // Within reach of the plate's plane and of its extent widened by reach, in squares, without
  // a branch (a screen: keep decides the pairs).
  const double* xs = ps_.x.data();
  // Widened by 1e-9: well beyond the rounding of either square, so no row is missed.
  const double widen = 1 + 1e-9, reach2 = reach_ * reach_ * widen;
  for (const std::size_t p : g_.plates_) {
    const Wall<Dim>& plate = walls_[p];
    const double side = plate.half_extent + reach_, side2 = side * side * widen;
    double c[Dim], nrm[Dim];
    for (int d = 0; d < Dim; ++d) {
      c[d] = plate.point[d] + g_.shifts_[p][d];  // the build's
      nrm[d] = plate.normal[d];
    }
    constexpr Index kChunk = 64;
    for (Index i0 = first; i0 < last; i0 += kChunk) {
      const Index len = std::min(kChunk, last - i0);
      bool hit[kChunk];  // a local: with the flags' |= in the loop, it did not vectorise
#pragma omp simd
      for (Index q = 0; q < len; ++q) {
        double r[Dim], dist = 0, r2 = 0;
        for (int d = 0; d < Dim; ++d) r[d] = xs[Dim * (i0 + q) + d] - c[d];
        for (int d = 0; d < Dim; ++d) dist += nrm[d] * r[d];
        for (int d = 0; d < Dim; ++d) r2 += r[d] * r[d];
        hit[q] = (dist * dist < reach2) & (r2 - dist * dist <= side2);
      }
      for (Index q = 0; q < len; ++q) to[i0 - first + q] |= hit[q];
    }
  }
}

template <int Dim>
void MirrorGhosts<Dim>::PlateFilter::keep(Index i, const NeighbourIndex* js, Index count,
                                          bool* to) const {
  const Index n = ps_.n_owned;
  const Vec<Dim> xi = ps_.x.col(i);
  // Any j is kept if no plate lies between (x_i's distance from each plate once per row); a
  // plate's ghost, instead, if seen from its source's face, through the plate.
  std::fill(to, to + count, true);
  for (const std::size_t p : g_.plates_) {
    const Wall<Dim>& plate = walls_[p];
    const Vec<Dim>& s = g_.shifts_[p];
    const double d0 = plate.distance_at(xi, s);
    for (Index c = 0; c < count; ++c)
      if (to[c] && plate.crossed_at(xi, d0, ps_.x.col(js[c]), s)) to[c] = false;
  }
  for (Index c = 0; c < count; ++c) {
    const Index j = js[c];
    if (j < n || !walls_[g_.wall_[std::size_t(j - n)]].two_sided) continue;
    const std::size_t w = g_.wall_[std::size_t(j - n)];
    const Wall<Dim>& gw = walls_[w];
    const Vec<Dim>& s = g_.shifts_[w];
    const double d0 = gw.distance_at(xi, s);
    const bool same_face =
        (d0 > 0) == (gw.distance_at(ps_.x.col(g_.source_[std::size_t(j - n)]), s) > 0);
    to[c] = same_face && gw.crossed_at(xi, d0, ps_.x.col(j), s);
  }
}

template <int Dim>
void MirrorGhosts<Dim>::state(StateArchive& a) {
  a.value("ghosts.layout", layout_);
  a.value("ghosts.rows_for", rows_for_);
  a.value("ghosts.chosen_shifts", chosen_shifts_);
  a.value("ghosts.source", source_);
  a.value("ghosts.wall", wall_);
  a.value("ghosts.mask", mask_);
}

template <int Dim>
void WallNeighbours<Dim>::candidates(Particles<Dim>& ps, double t, double scale) {
  using Rows = typename MirrorGhosts<Dim>::Rows;
  const double support = kernel_.support();
  const Index n = ps.n_owned;
  // scale x h: the owned particles' before the ghosts are appended, the ghosts' by append
  // (each by the thread that writes the ghost: a serial pass over them on thread 0 made the
  // other core's next writes of them wait). h_ grows in place and keeps what it holds.
  Scalars* scaled = scale != 1 ? &h_ : nullptr;
  if (scaled) {
    if (h_.size() < n) conservative_resize_big(h_, n, 1);
    for_each_range(
        n, [&](Index b, Index e) { h_.segment(b, e - b) = scale * ps.h.segment(b, e - b); });
  }
  const Scalars* h = scaled ? scaled : &ps.h;  // the ghosts' too, once appended
  // While the owned particles keep the candidates valid and the walls stand where they did when
  // the ghost rows were chosen (with the candidates), no particle can need a ghost it has no
  // row for (MirrorGhosts::Rows::keep); and each ghost moved as its particle did.
  const bool keep = ghosts_.keepable(walls_, t, n) &&
                    verlet_.valid(ps.x, *h, support, skin_, n, ghosts_.layout(), n);
  ghosts_.append(ps, walls_, t, scale * support, skin_, keep ? Rows::keep : Rows::check, scaled,
                 scale);
  if (keep) {
    verlet_.reuse();
  } else {
    // A search is due: the ghost rows too are chosen again, with their full margin.
    if (!ghosts_.renewed() && !verlet_.valid(ps.x, *h, support, skin_, n, ghosts_.layout())) {
      ghosts_.append(ps, walls_, t, scale * support, skin_, Rows::renew, scaled, scale);
    }
    verlet_.prepare(search_, ps.x, *h, support, skin_, n, ghosts_.layout());
  }
  if (!keep) ghosts_.hide_spare(ps);  // append hid them when it kept the rows
  plates_.emplace(ghosts_, ps, walls_, scale * support);
  ps_ = &ps;
  h_used_ = h;
}

template <int Dim>
void WallNeighbours<Dim>::pairs(PairData what, NeighbourStore<Dim>& out) {
  verlet_.filter(ps_->x, *h_used_, kernel_.support(), out, plates_->any() ? &*plates_ : nullptr,
                 &kernel_, what);
}

template <int Dim>
void WallNeighbours<Dim>::build(Particles<Dim>& ps, double t, double scale, PairData what,
                                NeighbourStore<Dim>& out) {
  candidates(ps, t, scale);
  pairs(what, out);
}

template class MirrorGhosts<1>;
template class MirrorGhosts<2>;
template class MirrorGhosts<3>;
template class WallNeighbours<1>;
template class WallNeighbours<2>;
template class WallNeighbours<3>;

}  // namespace cspm
