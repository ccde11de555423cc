// Plugin library cspm_kernels: the built-in smoothing kernels (METHOD.md section 4).
// Descriptor only; each kernel lives in its own file (cubic_spline.cpp, wendland_c2.cpp).
#include <cspm/plugin.hpp>

void register_cubic_spline(cspm::Registry& r);
void register_wendland_c2(cspm::Registry& r);

static void register_all(cspm::Registry& r) {
  register_cubic_spline(r);
  register_wendland_c2(r);
}

CSPM_PLUGIN_LIBRARY("kernel/cubic_spline kernel/wendland_c2", register_all)
