// Plugin library cspm_stabilizers: artificial viscosity (Eq. 28-29).
// Registers stabilizer/artificial_viscosity.
#include <cspm/plugin.hpp>

namespace cspm {
void register_artificial_viscosity(Registry& r);
}  // namespace cspm

static void register_all(cspm::Registry& r) {
  cspm::register_artificial_viscosity(r);
}

CSPM_PLUGIN_LIBRARY("stabilizer/artificial_viscosity", register_all)
