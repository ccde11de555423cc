// Walls from the deck: a [wall.NAME] section overrides a scene's wall or adds one (geometry,
// motion, mirror ghosts, probe), and names the boundary treatments that act on it.
#pragma once

#include <cspm/deck.hpp>
#include <cspm/params.hpp>
#include <cspm/particles.hpp>
#include <cspm/wall.hpp>
#include <string>
#include <vector>

namespace cspm {

/// The keys of a [wall.NAME] section in `dim` dimensions.
ParamList wall_params(int dim);

/// Applies the deck's [wall.NAME] sections to the scene's `walls`. A section named after a scene
/// wall changes the keys it gives; any other adds a wall, which must give point and normal.
/// Returns each wall's treatments: its `treatments` key, else every name of `treatments` (the
/// deck's [boundaries] list), none for a symmetry plane (type = symmetry). Throws InputError naming
/// the file and line of what is wrong; an unknown wall name lists the scene's walls and the closest
/// one.
template <int Dim>
std::vector<std::vector<std::string>> apply_wall_sections(
    const Deck& deck, std::vector<Wall<Dim>>& walls, const std::vector<std::string>& treatments);

/// Throws InputError if owned particles start behind a one-sided wall (on the side its normal
/// points away from, within its extent): the gas must be in front. Names the wall's section (or
/// the scene), how many particles and the nearest fix.
template <int Dim>
void check_gas_in_front(const Deck& deck, const Particles<Dim>& ps,
                        const std::vector<Wall<Dim>>& walls);

/// One line per wall, for `cspm check`: geometry, motion, ghosts (`ghosts`: whether the run
/// makes any), probe and treatments.
template <int Dim>
std::string describe_walls(const std::vector<Wall<Dim>>& walls,
                           const std::vector<std::vector<std::string>>& treatments, bool ghosts);

}  // namespace cspm
