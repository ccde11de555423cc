// Plugin library cspm_neighbours: the built-in neighbour searches (rows of neighbours.hpp).
// Descriptor only; each search lives in its own file (all_pairs.cpp, cell_list.cpp).
#include <cspm/plugin.hpp>

void register_all_pairs(cspm::Registry& r);
void register_cell_list(cspm::Registry& r);

static void register_all(cspm::Registry& r) {
  register_all_pairs(r);
  register_cell_list(r);
}

CSPM_PLUGIN_LIBRARY("neighbours/all_pairs neighbours/cell_list", register_all)
