// Symmetry planes (Wall::symmetry): a run keeps the particles in front of every plane, the mirror
// ghosts stand for the rest (mirror_ghosts.hpp); and the full field, mirrored back, for output.
#pragma once

#include <cspm/deck.hpp>
#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace cspm {

/// What the cut to the kept side did: summary.json's "symmetry" and the log.
struct SymmetryCut {
  std::vector<std::string> planes;         // the symmetry planes' names
  std::vector<std::string> dropped_walls;  // walls wholly behind a plane
  Index scene_particles = 0;               // the scene's, before the cut
  Index kept = 0;                          // in front of every plane
  /// The full field is this many copies of the kept part (2^planes).
  Index copies() const { return Index(1) << planes.size(); }
};

/// Checks the symmetry planes of `walls` (fixed, infinite, one-sided, with ghosts, mutually
/// orthogonal), then drops the particles behind any of them and the walls wholly behind one
/// (with their entry of `treatments`). A particle on a plane (within 1e-9 h) is an error: in the
/// full run it has no mirror partner. Warns when the scene is not symmetric about a plane (as
/// many particles behind as in front, each wall's mirror image a wall too): the run then models
/// the mirrored scene, not the scene. Errors name the plane's [wall.NAME] section, or [scene].
template <int Dim>
SymmetryCut cut_to_symmetry(const Deck& deck, Particles<Dim>& ps, std::vector<Wall<Dim>>& walls,
                            std::vector<std::vector<std::string>>& treatments);

/// The full field for output: the owned particles of ps, then their images through each
/// nonempty subset k (a bit mask) of the symmetry planes of `walls` (positions mirrored, the
/// normal velocity reversed), the images of subset k with ids id + k x id_stride.
template <int Dim>
void mirrored_field(const Particles<Dim>& ps, const std::vector<Wall<Dim>>& walls,
                    std::int64_t id_stride, Particles<Dim>& out);

}  // namespace cspm
