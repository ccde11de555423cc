// The memory the scenes' particle-count check allows (memory_limit.hpp): the machine's physical
// memory unless capped, as the deck fuzzer caps it to stay within its rss limit.
#pragma once

namespace cspm::internal {

/// Caps the memory check_particle_count allows at `bytes` (0: the physical memory again).
void set_memory_budget(double bytes);

}  // namespace cspm::internal
