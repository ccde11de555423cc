// Plugin library cspm_eos: the built-in equations of state (METHOD.md Eq. 5 and Eq. 30).
// Descriptor only; each equation of state lives in its own file (ideal_gas.cpp).
#include <cspm/plugin.hpp>

void register_ideal_gas(cspm::Registry& r);

static void register_all(cspm::Registry& r) {
  register_ideal_gas(r);
}

CSPM_PLUGIN_LIBRARY("eos/ideal_gas", register_all)
