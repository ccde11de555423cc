// Plugin library cspm_boundaries: the paper's three wall treatments (METHOD.md section 3).
// Registers boundary/modified_equations, boundary/zero_normal_velocity, boundary/elastic_impact.
#include <cspm/plugin.hpp>

namespace cspm {
void register_modified_equations(Registry& r);
void register_zero_normal_velocity(Registry& r);
void register_elastic_impact(Registry& r);
}  // namespace cspm

static void register_all(cspm::Registry& r) {
  cspm::register_modified_equations(r);
  cspm::register_zero_normal_velocity(r);
  cspm::register_elastic_impact(r);
}

CSPM_PLUGIN_LIBRARY(
    "boundary/modified_equations boundary/zero_normal_velocity boundary/elastic_impact",
    register_all)
