// Plugin library cspm_scenes: the scenes of the paper.
// Registers scene/shock_tube and scene/explosion.
#include <cspm/plugin.hpp>

namespace cspm {
void register_shock_tube(Registry& r);
void register_explosion(Registry& r);
}  // namespace cspm

static void register_all(cspm::Registry& r) {
  cspm::register_shock_tube(r);
  cspm::register_explosion(r);
}

CSPM_PLUGIN_LIBRARY("scene/shock_tube scene/explosion", register_all)
