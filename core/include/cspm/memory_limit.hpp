// Sizes checked before anything is built: a scene says how many particles it will make, and a
// count the machine's memory cannot hold is an error naming the keys and the memory it needs.
#pragma once

#include <string>

namespace cspm {

/// Throws InputError "WHERE: would make N particles, needing about X GB (...); this machine
/// has Y GB" when `count` is not finite or the physical memory cannot hold that many particles
/// in `dim` dimensions (with their neighbour lists). Scenes call it from their constructor.
void check_particle_count(double count, int dim, const std::string& where);

}  // namespace cspm
