// A rank's part of a distributed run (domain.hpp): the Morton cut of equal counts, the two halo
// layers chosen on a cell grid, the rows of particles exchanged as doubles, the gather to rank 0.
#include "domain.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cspm_internal/particle_arrays.hpp>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace cspm::mpi {

namespace {

constexpr int kHaloTag = 31;

/// A particle as doubles: x, v, m, rho, u, p, c, h, flags, id, h0, rho0, then ps.fields in
/// their (map) order. Ids and flags are exact in a double (|id| < 2^53).
template <int Dim>
int row_width(const Particles<Dim>& ps) {
  return 2 * Dim + 10 + int(ps.fields.size());
}

template <int Dim>
void pack(const Particles<Dim>& ps, const Scalars& h0, const Scalars& rho0, Index i, double* o) {
  for (int d = 0; d < Dim; ++d) *o++ = ps.x(d, i);
  for (int d = 0; d < Dim; ++d) *o++ = ps.v(d, i);
  for (const Scalars* s : {&ps.m, &ps.rho, &ps.u, &ps.p, &ps.c, &ps.h}) *o++ = (*s)[i];
  *o++ = double(ps.flags[i]);
  *o++ = double(ps.id[i]);
  *o++ = h0[i];
  *o++ = rho0[i];
  for (const auto& f : ps.fields) *o++ = f.second[i];
}

template <int Dim>
void unpack(const double* o, Index i, Particles<Dim>& ps, Scalars* h0, Scalars* rho0) {
  for (int d = 0; d < Dim; ++d) ps.x(d, i) = *o++;
  for (int d = 0; d < Dim; ++d) ps.v(d, i) = *o++;
  for (Scalars* s : {&ps.m, &ps.rho, &ps.u, &ps.p, &ps.c, &ps.h}) (*s)[i] = *o++;
  ps.flags[i] = int(*o++);
  ps.id[i] = std::int64_t(*o++);
  if (h0) (*h0)[i] = o[0];
  if (rho0) (*rho0)[i] = o[1];
  o += 2;
  for (auto& f : ps.fields) f.second[i] = *o++;
}

/// The Morton key of a cell: its coordinates' bits interleaved (21 per axis in 3D, 32 in 2D).
template <int Dim>
std::uint64_t morton(const std::int64_t* c) {
  if constexpr (Dim == 1) return std::uint64_t(c[0]);
  constexpr int bits = 64 / Dim;
  std::uint64_t key = 0;
  for (int b = 0; b < bits; ++b)
    for (int d = 0; d < Dim; ++d) key |= ((std::uint64_t(c[d]) >> b) & 1u) << (b * Dim + d);
  return key;
}

/// A cell's coordinates as one hash key (the halo's cell map).
template <int Dim>
std::uint64_t cell_hash(const std::int64_t* c) {
  std::uint64_t h = 0;
  for (int d = 0; d < Dim; ++d) h = h * 0x9E3779B97F4A7C15ull + std::uint64_t(c[d] + (1 << 20));
  return h;
}

std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> displs(counts.size() + 1, 0);
  std::partial_sum(counts.begin(), counts.end(), displs.begin() + 1);
  return displs;
}

/// Each rank's lists to every rank (to[r]), exchanged: what every rank sent this one.
std::vector<std::vector<std::int64_t>> swap_lists(const std::vector<std::vector<std::int64_t>>& to,
                                                  int size) {
  std::vector<int> sc(static_cast<std::size_t>(size)), rc(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r) sc[std::size_t(r)] = int(to[std::size_t(r)].size());
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const std::vector<int> sd = displacements(sc), rd = displacements(rc);
  std::vector<std::int64_t> out(std::size_t(sd.back())), in(std::size_t(rd.back()));
  for (int r = 0; r < size; ++r)
    std::copy(to[std::size_t(r)].begin(), to[std::size_t(r)].end(),
              out.begin() + sd[std::size_t(r)]);
  MPI_Alltoallv(out.data(), sc.data(), sd.data(), MPI_INT64_T, in.data(), rc.data(), rd.data(),
                MPI_INT64_T, MPI_COMM_WORLD);
  std::vector<std::vector<std::int64_t>> from(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r)
    from[std::size_t(r)].assign(in.begin() + rd[std::size_t(r)],
                                in.begin() + rd[std::size_t(r) + 1]);
  return from;
}

}  // namespace

template <int Dim>
Domain<Dim>::Domain(double support, double skin) : support_(support), skin_(skin) {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

template <int Dim>
void Domain<Dim>::cut(Particles<Dim>& ps, Scalars& h0, Scalars& rho0, bool everywhere) {
  const Index n_local = ps.n_owned;
  if (everywhere) {  // every rank holds every particle: any disjoint cover is a set of owners
    owned_.assign(std::size_t(n_local), 0);
    for (Index i = rank_; i < n_local; i += size_) owned_[std::size_t(i)] = 1;
  }
  // 1. Every owned particle's id, position and h, on every rank, with its owner.
  constexpr int w = Dim + 2;
  std::vector<double> mine;
  for (Index i = 0; i < n_local; ++i)
    if (owned_[std::size_t(i)]) {
      mine.push_back(double(ps.id[i]));
      for (int d = 0; d < Dim; ++d) mine.push_back(ps.x(d, i));
      mine.push_back(ps.h[i]);
    }
  std::vector<int> counts(static_cast<std::size_t>(size_));
  const int count = int(mine.size());
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const std::vector<int> displs = displacements(counts);
  std::vector<double> all(std::size_t(displs.back()));
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, MPI_COMM_WORLD);
  const std::size_t n = all.size() / w;
  std::vector<int> old_owner(n);
  for (int r = 0; r < size_; ++r)
    for (int k = displs[std::size_t(r)] / w; k < displs[std::size_t(r) + 1] / w; ++k)
      old_owner[std::size_t(k)] = r;
  // 2. The cell grid: cells of support x h_max x (1 + skin), from the lowest corner.
  double lo[Dim], h_max = 0;
  std::fill(lo, lo + Dim, INFINITY);
  for (std::size_t k = 0; k < n; ++k) {
    for (int d = 0; d < Dim; ++d) lo[d] = std::min(lo[d], all[w * k + 1 + d]);
    h_max = std::max(h_max, all[w * k + 1 + Dim]);
  }
  cell_ = support_ * h_max * (1 + skin_);
  std::vector<std::int64_t> cells(n * Dim);
  for (std::size_t k = 0; k < n; ++k)
    for (int d = 0; d < Dim; ++d)
      cells[Dim * k + d] = std::int64_t(std::floor((all[w * k + 1 + d] - lo[d]) / cell_));
  // 3. The curve cut into equal counts, ties in id order.
  std::vector<std::uint64_t> key(n);
  for (std::size_t k = 0; k < n; ++k) key[k] = morton<Dim>(&cells[Dim * k]);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return key[a] != key[b] ? key[a] < key[b] : all[w * a] < all[w * b];
  });
  std::vector<int> owner(n);
  for (int r = 0; r < size_; ++r)
    for (std::size_t s = n * std::size_t(r) / std::size_t(size_);
         s < n * std::size_t(r + 1) / std::size_t(size_); ++s)
      owner[order[s]] = r;
  // 4. What this rank holds: its particles and every particle within two cells of theirs.
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> in_cell;
  for (std::size_t k = 0; k < n; ++k) in_cell[cell_hash<Dim>(&cells[Dim * k])].push_back(k);
  std::unordered_set<std::uint64_t> seen;
  std::vector<char> held(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (owner[k] != rank_ || !seen.insert(cell_hash<Dim>(&cells[Dim * k])).second) continue;
    std::int64_t c[Dim];
    for (int o = 0; o < int(std::pow(5, Dim)); ++o) {
      for (int d = 0, q = o; d < Dim; ++d, q /= 5) c[d] = cells[Dim * k + d] + q % 5 - 2;
      const auto it = in_cell.find(cell_hash<Dim>(c));
      if (it == in_cell.end()) continue;
      for (std::size_t m : it->second) {
        bool same = true;  // a hash collision holds no particle of this cell
        for (int d = 0; d < Dim; ++d) same = same && cells[Dim * m + d] == c[d];
        if (same) held[m] = 1;
      }
    }
  }
  std::vector<std::size_t> hold;
  for (std::size_t k = 0; k < n; ++k)
    if (held[k]) hold.push_back(k);
  std::sort(hold.begin(), hold.end(),
            [&](std::size_t a, std::size_t b) { return all[w * a] < all[w * b]; });
  // 5. Their rows from their owners before the cut, in id order per owner.
  std::vector<std::vector<std::int64_t>> ask(static_cast<std::size_t>(size_));
  for (std::size_t k : hold) ask[std::size_t(old_owner[k])].push_back(std::int64_t(all[w * k]));
  const auto asked = swap_lists(ask, size_);
  std::unordered_map<std::int64_t, Index> local;
  for (Index i = 0; i < n_local; ++i)
    if (owned_[std::size_t(i)]) local[ps.id[i]] = i;
  const int width = row_width(ps);
  std::vector<int> sc(static_cast<std::size_t>(size_)), rc(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    sc[std::size_t(r)] = int(asked[std::size_t(r)].size()) * width;
    rc[std::size_t(r)] = int(ask[std::size_t(r)].size()) * width;
  }
  const std::vector<int> sd = displacements(sc), rd = displacements(rc);
  out_.resize(std::size_t(sd.back()));
  in_.resize(std::size_t(rd.back()));
  for (int r = 0; r < size_; ++r)
    for (std::size_t q = 0; q < asked[std::size_t(r)].size(); ++q)
      pack(ps, h0, rho0, local.at(asked[std::size_t(r)][q]),
           out_.data() + sd[std::size_t(r)] + std::size_t(width) * q);
  MPI_Alltoallv(out_.data(), sc.data(), sd.data(), MPI_DOUBLE, in_.data(), rc.data(), rd.data(),
                MPI_DOUBLE, MPI_COMM_WORLD);
  Particles<Dim> next;
  next.fields = ps.fields;
  next.resize(Index(hold.size()));
  Scalars next_h0(Index(hold.size())), next_rho0(Index(hold.size()));
  std::vector<int> cursor(rd.begin(), rd.end() - 1);
  owned_.assign(hold.size(), 0);
  send_.assign(std::size_t(size_), {});
  recv_.assign(std::size_t(size_), {});
  std::vector<std::vector<std::int64_t>> want(static_cast<std::size_t>(size_));
  for (std::size_t q = 0; q < hold.size(); ++q) {
    const std::size_t k = hold[q];
    int& at = cursor[std::size_t(old_owner[k])];
    unpack(in_.data() + at, Index(q), next, &next_h0, &next_rho0);
    at += width;
    owned_[q] = owner[k] == rank_;
    if (!owned_[q]) {
      recv_[std::size_t(owner[k])].push_back(Index(q));
      want[std::size_t(owner[k])].push_back(next.id[Index(q)]);
    }
  }
  ps = std::move(next);
  h0 = std::move(next_h0);
  rho0 = std::move(next_rho0);
  // 6. The refresh lists: what each rank holds of this one's particles, in its (id) order.
  local.clear();
  for (Index i = 0; i < ps.n_owned; ++i)
    if (owned_[std::size_t(i)]) local[ps.id[i]] = i;
  const auto wanted = swap_lists(want, size_);
  peers_.clear();
  for (int r = 0; r < size_; ++r) {
    for (std::int64_t id : wanted[std::size_t(r)]) send_[std::size_t(r)].push_back(local.at(id));
    if (!send_[std::size_t(r)].empty() || !recv_[std::size_t(r)].empty()) peers_.push_back(r);
  }
  n_owned_ = Index(std::count(owned_.begin(), owned_.end(), 1));
  x_cut_ = ps.x;
  ++cuts_;
}

template <int Dim>
bool Domain<Dim>::due(const Particles<Dim>& ps) const {
  // A pair of particles in cells two apart was >= cell apart at the cut; it comes within
  // support x h_ij once the two together moved cell - support x h_max.
  double moved = 0, h_max = 0;
  for (Index i = 0; i < ps.n_owned; ++i) {
    if (!owned_[std::size_t(i)]) continue;
    moved = std::max(moved, (ps.x.col(i) - x_cut_.col(i)).squaredNorm());
    h_max = std::max(h_max, ps.h[i]);
  }
  double reach[2] = {std::sqrt(moved), h_max};
  MPI_Allreduce(MPI_IN_PLACE, reach, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return 2 * reach[0] + support_ * reach[1] >= cell_;
}

template <int Dim>
void Domain<Dim>::refresh(Particles<Dim>& ps, Scalars& h0, Scalars& rho0) {
  const int width = row_width(ps);
  std::size_t out = 0, in = 0;
  for (int r : peers_) {
    out += send_[std::size_t(r)].size();
    in += recv_[std::size_t(r)].size();
  }
  out_.resize(out * std::size_t(width));
  in_.resize(in * std::size_t(width));
  std::vector<MPI_Request> req;
  req.reserve(2 * peers_.size());
  double *o = out_.data(), *i = in_.data();
  for (int r : peers_) {
    const auto& rows = recv_[std::size_t(r)];
    req.emplace_back();
    MPI_Irecv(i, int(rows.size()) * width, MPI_DOUBLE, r, kHaloTag, MPI_COMM_WORLD, &req.back());
    i += rows.size() * std::size_t(width);
  }
  for (int r : peers_) {
    const auto& rows = send_[std::size_t(r)];
    for (std::size_t q = 0; q < rows.size(); ++q)
      pack(ps, h0, rho0, rows[q], o + std::size_t(width) * q);
    req.emplace_back();
    MPI_Isend(o, int(rows.size()) * width, MPI_DOUBLE, r, kHaloTag, MPI_COMM_WORLD, &req.back());
    o += rows.size() * std::size_t(width);
  }
  MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
  i = in_.data();
  for (int r : peers_)
    for (Index q : recv_[std::size_t(r)]) {
      unpack(i, q, ps, &h0, &rho0);
      i += width;
    }
  sent_ = double(out_.size() * sizeof(double));
  ++refreshes_;
}

template <int Dim>
void Domain<Dim>::owned(const Particles<Dim>& ps, Particles<Dim>& out) const {
  out.fields = ps.fields;
  out.resize(n_owned_);
  Index k = 0;
  for (Index i = 0; i < ps.n_owned; ++i) {
    if (!owned_[std::size_t(i)]) continue;
    out.x.col(k) = ps.x.col(i);
    out.v.col(k) = ps.v.col(i);
    for (auto [to, from] : {std::pair{&out.m, &ps.m},
                            {&out.rho, &ps.rho},
                            {&out.u, &ps.u},
                            {&out.p, &ps.p},
                            {&out.c, &ps.c},
                            {&out.h, &ps.h}})
      (*to)[k] = (*from)[i];
    out.flags[k] = ps.flags[i];
    out.id[k] = ps.id[i];
    for (auto& [name, f] : out.fields) f[k] = ps.fields.at(name)[i];
    ++k;
  }
}

template <int Dim>
void Domain<Dim>::gather(const Particles<Dim>& ps, Particles<Dim>& full) {
  const int width = row_width(ps);
  out_.resize(std::size_t(n_owned_) * std::size_t(width));
  const Scalars zero = Scalars::Zero(ps.n_owned);
  Index k = 0;
  for (Index i = 0; i < ps.n_owned; ++i)
    if (owned_[std::size_t(i)]) pack(ps, zero, zero, i, out_.data() + std::size_t(width) * k++);
  std::vector<int> counts(static_cast<std::size_t>(size_));
  const int count = int(out_.size());
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  const std::vector<int> displs = displacements(counts);
  if (rank_ == 0) in_.resize(std::size_t(displs.back()));
  MPI_Gatherv(out_.data(), count, MPI_DOUBLE, in_.data(), counts.data(), displs.data(), MPI_DOUBLE,
              0, MPI_COMM_WORLD);
  full.fields = ps.fields;
  if (rank_ != 0) {
    full.resize(0);
    return;
  }
  const Index n = Index(in_.size()) / width;
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Index(0));
  std::sort(order.begin(), order.end(), [&](Index a, Index b) {
    return in_[std::size_t(width * a + 2 * Dim + 7)] < in_[std::size_t(width * b + 2 * Dim + 7)];
  });
  full.resize(n);
  for (Index q = 0; q < n; ++q)
    unpack<Dim>(in_.data() + std::size_t(width) * std::size_t(order[std::size_t(q)]), q, full,
                nullptr, nullptr);
}

template <int Dim>
double Domain<Dim>::halo_fraction() const {
  double f = n_owned_ ? double(owned_.size() - std::size_t(n_owned_)) / double(n_owned_) : 0;
  MPI_Allreduce(MPI_IN_PLACE, &f, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return f / size_;
}

template <int Dim>
int Domain<Dim>::peers() const {
  int p = int(peers_.size());
  MPI_Allreduce(MPI_IN_PLACE, &p, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return p;
}

template <int Dim>
double Domain<Dim>::bytes_per_refresh() const {
  double b = sent_;
  MPI_Allreduce(MPI_IN_PLACE, &b, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return b;
}

template class Domain<1>;
template class Domain<2>;
template class Domain<3>;

}  // namespace cspm::mpi
