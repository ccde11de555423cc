// Tests of the scenes' particle-count check (memory_limit.hpp) and its cap (memory_budget.hpp,
// the deck fuzzer's): a count the memory cannot hold is an error naming where and how much.
#include <gtest/gtest.h>

#include <cmath>
#include <cspm/errors.hpp>
#include <cspm/memory_limit.hpp>
#include <cspm_internal/memory_budget.hpp>
#include <string>

namespace cspm {
namespace {

std::string message_of(double count, int dim) {
  try {
    check_particle_count(count, dim, "d.ini:3: [scene] particles");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MemoryLimit, RefusesCountsThatAreNotFinite) {
  EXPECT_NE(message_of(NAN, 1).find("expected a finite particle count"), std::string::npos);
  EXPECT_NE(message_of(INFINITY, 2).find("d.ini:3: [scene] particles"), std::string::npos);
  EXPECT_NE(message_of(-1, 3), "");
}

TEST(MemoryLimit, ABudgetCapsTheMemory) {
  // 1 MB holds a few thousand particles in any dimension (hundreds of bytes to a few kB each),
  // not a million; without the cap, the machine's memory holds both.
  internal::set_memory_budget(1e6);
  const std::string refused = message_of(1e6, 2);
  EXPECT_EQ(message_of(100, 3), "");
  internal::set_memory_budget(0);
  EXPECT_NE(refused.find("d.ini:3: [scene] particles: would make 1e+06 particles"),
            std::string::npos)
      << refused;
  EXPECT_NE(refused.find("this machine has 0.001 GB"), std::string::npos) << refused;
  EXPECT_EQ(message_of(1e6, 2), "");
}

}  // namespace
}  // namespace cspm
