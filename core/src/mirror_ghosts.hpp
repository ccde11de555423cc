// Mirror ghost particles behind walls: neighbours only, never integrated, so a particle next to
// a wall has a full kernel support; and no interaction through a finite plate.
#pragma once

#include <array>
#include <cspm/kernel.hpp>
#include <cspm/neighbours.hpp>
#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <cspm_internal/verlet_list.hpp>
#include <cstdint>
#include <optional>
#include <vector>

namespace cspm {

/// Every owned particle within the kernel support of a wall's face is mirrored through it:
/// position x - 2 d n, velocity with its normal relative component reversed, the same m, rho, u,
/// p, c, h. Without them a wall particle's CSPM support is one-sided and sum_j V_j grad W_ij != 0:
/// any offset of its own value from the field of its neighbours (a pinned normal velocity, a wall
/// layer hotter than the gas behind it) reads as a steep gradient, which over-compressed the wall
/// layer (measured: twice the reflected pressure) and then expelled it. The ghosts are rows beyond
/// n_owned; the wall treatments still act on the owned particles.
///
/// A symmetry plane (Wall::symmetry) mirrors the same way, and its ghosts stand for the real
/// particles of a full run across it: so a ghost through another wall or plane is mirrored
/// through each symmetry plane too (the corner of two planes, the box wall's ghosts across a
/// plane), and a particle is mirrored through a plane while it is within support x (h + h_max) / 2
/// of it (h_max of the owned particles): the reach of a pair, |x_i - x_j| < support x h_ij, with
/// any owned particle. The symmetry planes must be mutually perpendicular (cut_to_symmetry,
/// symmetry.hpp): the images then commute, one per subset of planes.
template <int Dim>
class MirrorGhosts {
 public:
  /// enabled = false: no ghosts (the plate filter still applies); [simulation] mirror_ghosts.
  explicit MirrorGhosts(bool enabled = true) : enabled_(enabled) {}

  /// How append treats the ghost rows: check that they hold every ghost needed (else choose
  /// them again), renew them (choose again), or keep them without a look at the particles
  /// (for a caller that knows no particle can need a ghost it has no row for, see keepable;
  /// the spare rows then come hidden, as after hide_spare).
  enum class Rows { check, renew, keep };
  /// The ghosts of ps's owned particles appended to ps, rows [n_owned, size()) (resized to
  /// fit, the owned ones kept; none when disabled or no particle is within support x h of a
  /// wall): nothing of the owned particles is copied. The rows are a list of (particle, wall)
  /// kept from call to call while it holds every particle within support x h of a face of a
  /// wall; chosen again, it takes every particle within support x h x (1 + margin) of the
  /// wall, on either side. So the rows, and the neighbour candidates among them, change far
  /// less often than the ghosts needed (else most Verlet builds would come from a changed
  /// ghost list). Rows not needed at t are spare (hide_spare). `scaled`, if given (scale x h of
  /// the owned particles, at least n_owned entries), is resized with ps and gets scale x h of
  /// the ghosts.
  void append(Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double t, double support,
              double margin = 0, Rows rows = Rows::check, Scalars* scaled = nullptr,
              double scale = 1);
  /// Whether Rows::keep may be asked: the rows were chosen for ps's n owned particles and these
  /// walls, and every wall stands where it stood then (shift(t) the same). With a Verlet list
  /// built at the same positions (skin = margin) and still valid for the owned particles, each
  /// moved less than support/2 ((1 + margin) h0 - h): a particle that had no row was at least
  /// support (1 + margin) h0 from the wall, and is still at least support h from it.
  bool keepable(const std::vector<Wall<Dim>>& walls, double t, Index n) const;
  /// Puts the spare rows at infinity, so that no pair reaches them: call after the neighbour
  /// candidates are searched (among real positions, for the later calls that need them).
  void hide_spare(Particles<Dim>& ps) const;
  /// Whether the last append chose the rows again.
  bool renewed() const { return renewed_; }
  /// Changes whenever the rows (sources and walls) do: the point set's identity.
  long layout() const { return layout_; }
  /// The rows and what they were chosen for, to or from a checkpoint (the rest is the last
  /// append's, made again by the next).
  void state(StateArchive& a);

  /// A two-sided (finite) wall is a solid plate inside the gas: particles on opposite faces do
  /// not interact. Without this the support (2h = 2.6 spacings) reaches through the plate and the
  /// CSPM pressure gradient of a particle on the shocked face sees the unshocked gas behind it.
  /// The filter drops each pair whose segment x_i -> x_j crosses a plate; a plate's ghost is seen
  /// only from its source's face, through the plate. `support` bounds the pair distance
  /// (support x h). Valid while ps, walls and this build are, for the build's t.
  class PlateFilter : public PairFilter {
   public:
    PlateFilter(const MirrorGhosts& g, const Particles<Dim>& ps,
                const std::vector<Wall<Dim>>& walls, double support);
    /// Whether any wall is a plate (else the filter drops nothing).
    bool any() const { return !g_.plates_.empty(); }
    /// The rows within 2R of a plate (R = support x max h of the last append, the longest
    /// pair): only they can hold a pair through it or a plate's ghost (itself within R of the
    /// plate).
    void applies(Index first, Index last, bool* to) const override;
    void keep(Index i, const NeighbourIndex* j, Index count, bool* to) const override;

   private:
    const MirrorGhosts& g_;
    const Particles<Dim>& ps_;
    const std::vector<Wall<Dim>>& walls_;
    double reach_ = 0;
  };

 private:
  bool enabled_;
  long layout_ = 0;
  bool renewed_ = false;
  Index rows_for_ = -1;                  // n_owned when the rows were chosen
  std::vector<Vec<Dim>> chosen_shifts_;  // the walls' displacements then
  std::vector<Vec<Dim>> shifts_;         // wall displacements at the build's t
  std::vector<std::size_t> plates_;      // the two-sided walls
  std::vector<std::size_t> sym_;         // the symmetry planes (bit k of a row's mask: sym_[k])
  std::vector<int> sym_of_;              // per wall: its place in sym_, or -1
  double sym_h_ = 0;                     // the largest h of the owned particles (with sym_)
  double max_h_ = 0;                     // of the owned particles at the last append (plates)
  // One range's (particle, wall) pairs of ghosts needed, and within the margin, in particle
  // order; and its scan's masks and lists of a block of particles (need and near per wall, any
  // wall). A cache line of its own, so that two threads never write the same line.
  static constexpr Index kScanBlock = 256;
  struct alignas(64) Scan {
    struct List {
      std::vector<Index> source;
      std::vector<std::size_t> wall;
      std::vector<std::uint8_t> mask;  // symmetry planes mirrored through after the wall
    };
    List needed, wide, composed;    // composed: compose's scratch
    List block_needed, block_wide;  // a block's: at most kScanBlock x walls pairs
    double max_h = 0;               // of the range's owned particles (with plates only)
    std::vector<std::array<bool, kScanBlock>> need, near;
    std::array<bool, kScanBlock + 8> any;
  };
  std::vector<Scan> scans_;
  std::vector<Index> source_;         // ghost row k mirrors owned particle source_[k]
  std::vector<std::size_t> wall_;     // through walls[wall_[k]]
  std::vector<std::uint8_t> mask_;    // then through the symmetry planes of mask_[k]
  std::vector<char> spare_;           // whether row k was not needed at the last append's t
  std::vector<Index> needed_source_;  // the ghosts needed at that t
  std::vector<std::size_t> needed_wall_;
  std::vector<std::uint8_t> needed_mask_;

  /// The owned particles [b, e) (range c of nc) tested against every wall, into scans_[c].
  void scan(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double support,
            double margin, int c, Index b, Index e);
  /// The ranges' scans (nc) joined; the rows chosen again if renew or they miss a ghost needed.
  void choose(const std::vector<Wall<Dim>>& walls, Index n, int nc, bool renew);
  /// How far from wall w a particle of smoothing length h is mirrored through it.
  double reach(const Wall<Dim>& w, double support, double h) const {
    return w.symmetry ? support * 0.5 * (h + sym_h_) : support * h;
  }
  /// The symmetry planes (a mask) that y, the image of a particle of smoothing length h through
  /// wall w, is near enough to be mirrored through next: within reach of the plane in front of
  /// it (wide: within reach x (1 + margin) on either side). Only the planes after w when w is one.
  std::uint8_t planes_near(const std::vector<Wall<Dim>>& walls, std::size_t w, const Vec<Dim>& y,
                           double support, double h, double margin, bool wide) const;
  /// The list l with the images of its ghosts through the symmetry planes after each of them
  /// (in particle, wall, mask order).
  void compose(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls, double support,
               double margin, bool wide, typename Scan::List& l, typename Scan::List& tmp) const;
};

/// The run's neighbours with the walls applied: the ghosts and the plate filter over the run's
/// neighbour search, with a Verlet list of its own. The rates use one (scale 1); a stabilizer's
/// own neighbour set (Stabilizer::step_neighbours, velocity smoothing) another. One
/// smoothing-length scale per instance (the Verlet list keeps it).
template <int Dim>
class WallNeighbours {
 public:
  WallNeighbours(bool ghosts, NeighbourSearch<Dim>& search, const Kernel<Dim>& kernel, double skin,
                 const std::vector<Wall<Dim>>& walls)
      : ghosts_(ghosts), search_(search), kernel_(kernel), skin_(skin), walls_(walls) {}
  /// candidates, then pairs: the ghosts of ps's owned particles at t appended to ps (the arrays
  /// may move), and the rows of the owned particles among them all over scale x h, with the
  /// pair data `what`, into out.
  void build(Particles<Dim>& ps, double t, double scale, PairData what, NeighbourStore<Dim>& out);
  /// The search half: the ghosts of ps's owned particles at t appended to ps
  /// (MirrorGhosts::append) and the Verlet candidates (searched again if needed), with
  /// smoothing lengths scale x h.
  void candidates(Particles<Dim>& ps, double t, double scale);
  /// The pair half, after candidates: the exact rows, through the plate filter, with their
  /// pair data.
  void pairs(PairData what, NeighbourStore<Dim>& out);
  const VerletList<Dim>& verlet() const { return verlet_; }
  /// The next candidates search again and choose the ghost rows again (the points were replaced).
  void invalidate() { verlet_.invalidate(); }
  /// The ghost rows and the Verlet list, to or from a checkpoint.
  void state(StateArchive& a) {
    ghosts_.state(a);
    verlet_.state(a);
  }

 private:
  MirrorGhosts<Dim> ghosts_;
  NeighbourSearch<Dim>& search_;
  const Kernel<Dim>& kernel_;
  double skin_;
  const std::vector<Wall<Dim>>& walls_;
  VerletList<Dim> verlet_;
  Scalars h_;
  const Particles<Dim>* ps_ = nullptr;  // of the last candidates
  const Scalars* h_used_ = nullptr;
  std::optional<typename MirrorGhosts<Dim>::PlateFilter> plates_;
};

extern template class MirrorGhosts<1>;
extern template class MirrorGhosts<2>;
extern template class MirrorGhosts<3>;
extern template class WallNeighbours<1>;
extern template class WallNeighbours<2>;
extern template class WallNeighbours<3>;

}  // namespace cspm
