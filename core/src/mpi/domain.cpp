// A rank's part of a distributed run (domain.hpp): the Morton cut of equal counts (its points found
// by bisection on counts, nothing gathered), the two halo layers chosen on a cell grid between
// neighbouring ranks, the rows of particles exchanged as doubles, the gather to rank 0.
#include "domain.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cspm_internal/particle_arrays.hpp>
#include <cstdint>
#include <numeric>
#include <unordered_map>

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

/// A cell's coordinates as a key of the halo's maps (the hash above; equality on the coordinates).
template <int Dim>
struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, Dim>& c) const {
    return std::size_t(cell_hash<Dim>(c.data()));
  }
};

std::vector<int> displacements(const std::vector<int>& counts) {
  std::vector<int> displs(counts.size() + 1, 0);
  std::partial_sum(counts.begin(), counts.end(), displs.begin() + 1);
  return displs;
}

/// Each rank's lists to every rank (to[r]), exchanged: what every rank sent this one.
template <class T>
std::vector<std::vector<T>> swap_lists(const std::vector<std::vector<T>>& to, int size,
                                       MPI_Datatype type) {
  std::vector<int> sc(static_cast<std::size_t>(size)), rc(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r) sc[std::size_t(r)] = int(to[std::size_t(r)].size());
  MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, MPI_COMM_WORLD);
  const std::vector<int> sd = displacements(sc), rd = displacements(rc);
  std::vector<T> out(std::size_t(sd.back())), in(std::size_t(rd.back()));
  for (int r = 0; r < size; ++r)
    std::copy(to[std::size_t(r)].begin(), to[std::size_t(r)].end(),
              out.begin() + sd[std::size_t(r)]);
  MPI_Alltoallv(out.data(), sc.data(), sd.data(), type, in.data(), rc.data(), rd.data(), type,
                MPI_COMM_WORLD);
  std::vector<std::vector<T>> from(static_cast<std::size_t>(size));
  for (int r = 0; r < size; ++r)
    from[std::size_t(r)].assign(in.begin() + rd[std::size_t(r)],
                                in.begin() + rd[std::size_t(r) + 1]);
  return from;
}

/// A particle on the curve: its cell's key, then its id (the order of the cut).
struct CurvePoint {
  std::uint64_t key;
  std::int64_t id;
  bool operator<(const CurvePoint& o) const { return key != o.key ? key < o.key : id < o.id; }
};

/// The points at global positions t[r] of every rank's sorted points together, on every rank,
/// without gathering them: the key, then the id among that key's points, by bisection on the
/// counts below a candidate (one allreduce of every target's count per round; as many rounds as
/// the largest key and the largest id have bits).
std::vector<CurvePoint> points_at(const std::vector<CurvePoint>& sorted,
                                  const std::vector<long long>& t) {
  const std::size_t m = t.size();
  std::vector<long long> count(m);
  // The largest v in [lo, hi] with below(v) <= t for every target, below(v) summed over ranks.
  const auto bisect = [&](std::vector<std::uint64_t> lo, std::vector<std::uint64_t> hi,
                          const auto& local_below, const std::vector<long long>& target) {
    for (;;) {
      std::vector<std::uint64_t> mid(m);
      bool open = false;
      for (std::size_t r = 0; r < m; ++r) {
        mid[r] = hi[r] > lo[r] ? lo[r] + (hi[r] - lo[r]) / 2 + 1 : lo[r];
        open = open || hi[r] > lo[r];
      }
      if (!open) return lo;
      for (std::size_t r = 0; r < m; ++r) count[r] = local_below(r, mid[r]);
      MPI_Allreduce(MPI_IN_PLACE, count.data(), int(m), MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
      for (std::size_t r = 0; r < m; ++r) {
        if (hi[r] <= lo[r]) continue;
        if (count[r] <= target[r])
          lo[r] = mid[r];
        else
          hi[r] = mid[r] - 1;
      }
    }
  };
  const auto below_key = [&](std::size_t, std::uint64_t k) {
    return long(std::lower_bound(sorted.begin(), sorted.end(), CurvePoint{k, INT64_MIN}) -
                sorted.begin());
  };
  // The bounds: the largest key and id of any rank (a few tens of rounds, not 127).
  std::uint64_t top[2] = {0, 0};
  for (const CurvePoint& p : sorted) {
    top[0] = std::max(top[0], p.key);
    top[1] = std::max(top[1], std::uint64_t(p.id));
  }
  MPI_Allreduce(MPI_IN_PLACE, top, 2, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  const std::vector<std::uint64_t> keys =
      bisect(std::vector<std::uint64_t>(m, 0), std::vector<std::uint64_t>(m, top[0]), below_key, t);
  // Among the points of that key, the (t - below) th in id order.
  std::vector<long long> before(m);
  for (std::size_t r = 0; r < m; ++r) before[r] = below_key(r, keys[r]);
  MPI_Allreduce(MPI_IN_PLACE, before.data(), int(m), MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  std::vector<long long> within(m);
  for (std::size_t r = 0; r < m; ++r) within[r] = t[r] - before[r];
  const auto below_id = [&](std::size_t r, std::uint64_t id) {
    return long(
        std::lower_bound(sorted.begin(), sorted.end(), CurvePoint{keys[r], std::int64_t(id)}) -
        std::lower_bound(sorted.begin(), sorted.end(), CurvePoint{keys[r], INT64_MIN}));
  };
  const std::vector<std::uint64_t> ids = bisect(
      std::vector<std::uint64_t>(m, 0), std::vector<std::uint64_t>(m, top[1]), below_id, within);
  std::vector<CurvePoint> at(m);
  for (std::size_t r = 0; r < m; ++r) at[r] = {keys[r], std::int64_t(ids[r])};
  return at;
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
  // 1. The cell grid: cells of support x h_max x (1 + skin), from the lowest corner of every
  // rank's particles.
  double lo[Dim + 1];  // the corner, and -h_max
  std::fill(lo, lo + Dim + 1, INFINITY);
  for (Index i = 0; i < n_local; ++i)
    if (owned_[std::size_t(i)]) {
      for (int d = 0; d < Dim; ++d) lo[d] = std::min(lo[d], ps.x(d, i));
      lo[Dim] = std::min(lo[Dim], -ps.h[i]);
    }
  MPI_Allreduce(MPI_IN_PLACE, lo, Dim + 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  cell_ = support_ * -lo[Dim] * (1 + skin_);
  const auto cell_of = [&](const Particles<Dim>& p, Index i, std::int64_t* c) {
    for (int d = 0; d < Dim; ++d) c[d] = std::int64_t(std::floor((p.x(d, i) - lo[d]) / cell_));
  };
  // 2. The curve cut into equal counts, ties in id order: rank r takes the points from global
  // position n r / N on, as if every point were sorted in one place.
  std::vector<CurvePoint> mine;
  std::vector<Index> which;
  for (Index i = 0; i < n_local; ++i)
    if (owned_[std::size_t(i)]) {
      std::int64_t c[Dim];
      cell_of(ps, i, c);
      mine.push_back({morton<Dim>(c), ps.id[i]});
      which.push_back(i);
    }
  long long n = (long long)mine.size();
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  std::vector<CurvePoint> sorted = mine;
  std::sort(sorted.begin(), sorted.end());
  std::vector<long long> starts;
  for (int r = 1; r < size_; ++r) starts.push_back(n * r / size_);
  const std::vector<CurvePoint> first = points_at(sorted, starts);
  // 3. Each particle to its owner (rows in id order per sender).
  const int width = row_width(ps);
  std::vector<std::vector<double>> to(static_cast<std::size_t>(size_));
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const int owner = int(std::upper_bound(first.begin(), first.end(), mine[k]) - first.begin());
    auto& rows = to[std::size_t(owner)];
    rows.resize(rows.size() + std::size_t(width));
    pack(ps, h0, rho0, which[k], rows.data() + rows.size() - std::size_t(width));
  }
  Particles<Dim> own;
  own.fields = ps.fields;
  Scalars own_h0, own_rho0;
  const auto unpack_all = [&](const std::vector<std::vector<double>>& from, Particles<Dim>& out,
                              Scalars& out_h0, Scalars& out_rho0, std::vector<int>* sender) {
    std::size_t rows = 0;
    for (const auto& f : from) rows += f.size() / std::size_t(width);
    out.resize(Index(rows));
    out_h0.resize(Index(rows));
    out_rho0.resize(Index(rows));
    Index q = 0;
    for (std::size_t r = 0; r < from.size(); ++r)
      for (std::size_t o = 0; o < from[r].size(); o += std::size_t(width), ++q) {
        unpack(from[r].data() + o, q, out, &out_h0, &out_rho0);
        if (sender) sender->push_back(int(r));
      }
  };
  unpack_all(swap_lists(to, size_, MPI_DOUBLE), own, own_h0, own_rho0, nullptr);
  // 4. The halo: every particle of another rank within two cells of one of this rank's cells.
  // Each rank shows its occupied cells to the ranks whose cells' box, two cells wider, meets
  // its own; they send back their particles next to them.
  using Cell = std::array<std::int64_t, Dim>;
  std::unordered_map<Cell, std::vector<Index>, CellHash<Dim>> in_cell;  // own, in id order
  std::vector<Index> by_id(static_cast<std::size_t>(own.n_owned));
  std::iota(by_id.begin(), by_id.end(), Index(0));
  std::sort(by_id.begin(), by_id.end(), [&](Index a, Index b) { return own.id[a] < own.id[b]; });
  std::vector<std::int64_t> occupied;
  std::int64_t box[2 * Dim];  // this rank's cells: the lowest, then minus the highest, per axis
  std::fill(box, box + 2 * Dim, INT64_MAX);
  for (const Index i : by_id) {
    Cell c;
    cell_of(own, i, c.data());
    auto& list = in_cell[c];
    if (list.empty())
      for (int d = 0; d < Dim; ++d) {
        occupied.push_back(c[std::size_t(d)]);
        box[d] = std::min(box[d], c[std::size_t(d)]);
        box[Dim + d] = std::min(box[Dim + d], -c[std::size_t(d)]);
      }
    list.push_back(i);
  }
  std::vector<std::int64_t> boxes(std::size_t(2 * Dim * size_));
  MPI_Allgather(box, 2 * Dim, MPI_INT64_T, boxes.data(), 2 * Dim, MPI_INT64_T, MPI_COMM_WORLD);
  const auto near = [&](int q) {  // q's box, two cells wider, meets this rank's (both occupied)
    const std::int64_t* b = &boxes[std::size_t(2 * Dim * q)];
    if (q == rank_ || b[0] == INT64_MAX || box[0] == INT64_MAX) return false;
    for (int d = 0; d < Dim; ++d)
      if (b[d] - 2 > -box[Dim + d] || box[d] > -b[Dim + d] + 2) return false;
    return true;
  };
  std::vector<std::vector<std::int64_t>> show(static_cast<std::size_t>(size_));
  for (int q = 0; q < size_; ++q)
    if (near(q)) show[std::size_t(q)] = occupied;
  const auto shown = swap_lists(show, size_, MPI_INT64_T);
  std::vector<std::vector<double>> halo_to(static_cast<std::size_t>(size_));
  std::vector<std::vector<std::int64_t>> sent(static_cast<std::size_t>(size_));  // their ids
  std::vector<char> next_to(static_cast<std::size_t>(own.n_owned));
  for (int q = 0; q < size_; ++q) {
    const auto& cells = shown[std::size_t(q)];
    if (cells.empty()) continue;
    std::fill(next_to.begin(), next_to.end(), 0);
    for (std::size_t k = 0; k < cells.size(); k += Dim)
      for (int o = 0; o < int(std::pow(5, Dim)); ++o) {
        Cell c;
        for (int d = 0, v = o; d < Dim; ++d, v /= 5)
          c[std::size_t(d)] = cells[k + std::size_t(d)] + v % 5 - 2;
        const auto it = in_cell.find(c);
        if (it != in_cell.end())
          for (const Index i : it->second) next_to[std::size_t(i)] = 1;
      }
    for (const Index i : by_id) {  // in id order: the order q stores them in
      if (!next_to[std::size_t(i)]) continue;
      auto& rows = halo_to[std::size_t(q)];
      rows.resize(rows.size() + std::size_t(width));
      pack(own, own_h0, own_rho0, i, rows.data() + rows.size() - std::size_t(width));
      sent[std::size_t(q)].push_back(own.id[i]);
    }
  }
  Particles<Dim> halo;
  halo.fields = ps.fields;
  Scalars halo_h0, halo_rho0;
  std::vector<int> from;
  unpack_all(swap_lists(halo_to, size_, MPI_DOUBLE), halo, halo_h0, halo_rho0, &from);
  // 5. Owned and halo together in id order; the refresh lists by peer.
  std::vector<std::pair<std::int64_t, Index>> order;  // (id, index: own, or halo after own)
  for (Index i = 0; i < own.n_owned; ++i) order.push_back({own.id[i], i});
  for (Index i = 0; i < halo.n_owned; ++i) order.push_back({halo.id[i], own.n_owned + i});
  std::sort(order.begin(), order.end());
  Particles<Dim> next;
  next.fields = ps.fields;
  next.resize(Index(order.size()));
  Scalars next_h0(Index(order.size())), next_rho0(Index(order.size()));
  owned_.assign(order.size(), 0);
  send_.assign(std::size_t(size_), {});
  recv_.assign(std::size_t(size_), {});
  std::unordered_map<std::int64_t, Index> local;
  std::vector<double> row(static_cast<std::size_t>(width));
  for (std::size_t q = 0; q < order.size(); ++q) {
    const Index i = order[q].second;
    const bool is_own = i < own.n_owned;
    if (is_own) {
      pack(own, own_h0, own_rho0, i, row.data());
      local[own.id[i]] = Index(q);
    } else {
      pack(halo, halo_h0, halo_rho0, i - own.n_owned, row.data());
      recv_[std::size_t(from[std::size_t(i - own.n_owned)])].push_back(Index(q));
    }
    unpack(row.data(), Index(q), next, &next_h0, &next_rho0);
    owned_[q] = is_own;
  }
  peers_.clear();
  for (int r = 0; r < size_; ++r) {
    for (std::int64_t id : sent[std::size_t(r)]) send_[std::size_t(r)].push_back(local.at(id));
    if (!send_[std::size_t(r)].empty() || !recv_[std::size_t(r)].empty()) peers_.push_back(r);
  }
  ps = std::move(next);
  h0 = std::move(next_h0);
  rho0 = std::move(next_rho0);
  n_owned_ = own.n_owned;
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
void Domain<Dim>::gather(const Particles<Dim>& ps, Particles<Dim>& full, const Scalars* h0,
                         const Scalars* rho0, Scalars* full_h0, Scalars* full_rho0) {
  const int width = row_width(ps);
  out_.resize(std::size_t(n_owned_) * std::size_t(width));
  const Scalars zero = h0 && rho0 ? Scalars() : Scalars::Zero(ps.n_owned);
  Index k = 0;
  for (Index i = 0; i < ps.n_owned; ++i)
    if (owned_[std::size_t(i)])
      pack(ps, h0 ? *h0 : zero, rho0 ? *rho0 : zero, i, out_.data() + std::size_t(width) * k++);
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
  if (full_h0) full_h0->resize(n);
  if (full_rho0) full_rho0->resize(n);
  for (Index q = 0; q < n; ++q)
    unpack<Dim>(in_.data() + std::size_t(width) * std::size_t(order[std::size_t(q)]), q, full,
                full_h0, full_rho0);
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
