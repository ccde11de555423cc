// A rank's part of a distributed run (docs/developer/distributed.md): the particles cut along a
// Morton curve into equal counts, two halo layers from the other ranks, their refresh and the
// gather of the owned particles to rank 0 in id order.
#pragma once

#include <cspm/particles.hpp>
#include <vector>

namespace cspm::mpi {

/// The rank's store holds its owned particles and the halo, all in ascending id order, all
/// "owned" for the plugins ([0, n_owned)): the halo's rows are computed too (redundantly, and
/// wrong at the halo's outer edge), and refreshed from their owners before every rate
/// evaluation. Two layers of cells of side `cell` >= support x h_max around the owned particles'
/// cells: an owned particle's neighbours are in the first, theirs in the second, so every value
/// an owned particle reads of a neighbour (its row's corrections too) is the single process's.
template <int Dim>
class Domain {
 public:
  /// `support`: the kernel's support in h; `skin`: the margin of the halo in support x h_max.
  Domain(double support, double skin);

  /// Cuts the particles anew: the owned ones of every rank (every particle, on every rank, at
  /// the start: `everywhere`) sorted along the curve and cut into equal counts; each rank then
  /// holds its part and halo. h0 and rho0 (per particle, the core's) travel with them.
  void cut(Particles<Dim>& ps, Scalars& h0, Scalars& rho0, bool everywhere = false);
  /// Whether a particle moved or h grew enough since the cut that the halo may miss a neighbour
  /// (a collective: the same answer on every rank).
  bool due(const Particles<Dim>& ps) const;
  /// The halo's values from their owners (a collective).
  void refresh(Particles<Dim>& ps, Scalars& h0, Scalars& rho0);
  /// Rank 0: every rank's owned particles, in id order (n_owned = all); the others: nothing (a
  /// collective). With h0 and rho0 (per local particle), theirs too, into full_h0 and full_rho0.
  void gather(const Particles<Dim>& ps, Particles<Dim>& full, const Scalars* h0 = nullptr,
              const Scalars* rho0 = nullptr, Scalars* full_h0 = nullptr,
              Scalars* full_rho0 = nullptr);
  /// The rank's owned particles alone, in id order.
  void owned(const Particles<Dim>& ps, Particles<Dim>& out) const;
  bool is_owned(Index i) const { return owned_[std::size_t(i)] != 0; }
  Index owned_count() const { return n_owned_; }

  /// Figures for summary.json: the halo's size over the owned particles' (the mean of the
  /// ranks'), the bytes every rank sends per refresh (summed), refreshes and cuts.
  double halo_fraction() const;
  double bytes_per_refresh() const;
  /// The most ranks any rank exchanges halo rows with (a collective).
  int peers() const;
  long refreshes() const { return refreshes_; }
  long cuts() const { return cuts_; }

 private:
  double support_, skin_;
  double cell_ = 0;
  int rank_, size_;
  std::vector<char> owned_;  // per local particle
  Index n_owned_ = 0;
  std::vector<int> peers_;                // the ranks this one exchanges halo rows with
  std::vector<std::vector<Index>> send_;  // per peer: the owned particles it holds a copy of
  std::vector<std::vector<Index>> recv_;  // per peer: the halo particles it owns
  Points<Dim> x_cut_;                     // the positions at the cut
  std::vector<double> out_, in_;          // exchange buffers
  long refreshes_ = 0, cuts_ = 0;
  double sent_ = 0;  // bytes of the last refresh, this rank
};

extern template class Domain<1>;
extern template class Domain<2>;
extern template class Domain<3>;

}  // namespace cspm::mpi
