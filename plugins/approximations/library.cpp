// Plugin library cspm_approximations: the standard SPH and CSPM gradient approximations.
// Registers approximation/sph and approximation/cspm.
#include <cspm/plugin.hpp>

namespace cspm {
void register_sph(Registry& r);
void register_cspm(Registry& r);
}  // namespace cspm

static void register_all(cspm::Registry& r) {
  cspm::register_sph(r);
  cspm::register_cspm(r);
}

CSPM_PLUGIN_LIBRARY("approximation/sph approximation/cspm", register_all)
