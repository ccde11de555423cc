// Plugin library cspm_stabilizers: artificial viscosity (Eq. 28-29), velocity field smoothing
// (Eq. 31) and initial smoothing (Eq. 32). Registers the stabilizer/ names listed below.
#include <cspm/plugin.hpp>

namespace cspm {
void register_artificial_viscosity(Registry& r);
void register_velocity_smoothing(Registry& r);
void register_initial_smoothing(Registry& r);
}  // namespace cspm

static void register_all(cspm::Registry& r) {
  cspm::register_artificial_viscosity(r);
  cspm::register_velocity_smoothing(r);
  cspm::register_initial_smoothing(r);
}

CSPM_PLUGIN_LIBRARY(
    "stabilizer/artificial_viscosity stabilizer/velocity_smoothing stabilizer/initial_smoothing",
    register_all)
