// Plugin library cspm_integrators: forward Euler (the paper's), SSP-RK2 and SSP-RK3.
// Registers integrator/euler, integrator/ssp_rk2 and integrator/ssp_rk3.
#include <cspm/plugin.hpp>

namespace cspm {
void register_euler(Registry& r);
void register_ssp_rk(Registry& r);
}  // namespace cspm

static void register_all(cspm::Registry& r) {
  cspm::register_euler(r);
  cspm::register_ssp_rk(r);
}

CSPM_PLUGIN_LIBRARY("integrator/euler integrator/ssp_rk2 integrator/ssp_rk3", register_all)
