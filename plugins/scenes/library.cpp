// Plugin library cspm_scenes: the scenes of the paper.
// Registers scene/shock_tube.
#include <cspm/plugin.hpp>

namespace cspm {
void register_shock_tube(Registry& r);
}  // namespace cspm

static void register_all(cspm::Registry& r) {
  cspm::register_shock_tube(r);
}

CSPM_PLUGIN_LIBRARY("scene/shock_tube", register_all)
